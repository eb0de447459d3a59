//! The local length unit of a knot's widths and offsets ([`crate::Sizing::Local`]): at each
//! station the spacing of the strands through it, and never more than 2.5 times the radius to
//! which the surface bends there. A conformal remesh's quads differ in size several times over, so one
//! width for all would be dashes on the big quads and overlaps on the small ones.

use crate::chart::FaceChart;
use crate::polygon::PolygonMesh;
use metrosy_mesh::HalfedgeId;

/// The local length unit at the midpoint of `h`'s edge in `h`'s face: the mean distance from it
/// to the midpoints of the face's two neighbouring edges (where the strands through it go), over
/// that distance in the regular polygon of unit side (sin of half its interior angle). On a
/// mesh of regular polygons of side s it is s; on a stretched or skewed face it follows the
/// spacing of the strands rather than the face's size, which is what the tubes must fit.
pub fn local_unit(mesh: &PolygonMesh, h: HalfedgeId) -> f64 {
    let n = mesh.face_vertices(mesh.face(h)).len();
    let mid = mesh.midpoint(mesh.edge(h));
    let chord = |g: HalfedgeId| (mesh.midpoint(mesh.edge(g)) - mid).norm();
    let regular = (std::f64::consts::PI * (n as f64 - 2.0) / n as f64 / 2.0).sin();
    0.5 * (chord(mesh.prev(h)) + chord(mesh.next(h))) / regular
}

/// The radius to which the surface bends around `h`'s station, estimated from the face planes:
/// over the faces across `h`'s edge and its two neighbouring edges (the faces the strands
/// through the station reach), the smallest distance between the face centres over the angle
/// between the normals; infinite where the faces are coplanar.
pub fn bending_radius(mesh: &PolygonMesh, charts: &[FaceChart], h: HalfedgeId) -> f64 {
    let here = &charts[mesh.face(h).index()];
    [mesh.prev(h), h, mesh.next(h)]
        .into_iter()
        .filter_map(|g| mesh.twin(g))
        .map(|t| {
            let there = &charts[mesh.face(t).index()];
            let angle = here.normal.angle(&there.normal);
            if angle > 1e-9 { (there.origin - here.origin).norm() / angle } else { f64::INFINITY }
        })
        .fold(f64::INFINITY, f64::min)
}

/// Per halfedge, the unit of its station: [`local_unit`], at most 2.5 times [`bending_radius`].
/// Where a face is large against the surface's bending (a coarse quad of spot_low's remesh at
/// 1000 quads turns the normal by 70° from one station to the next) the strands, raised and
/// lowered along normals that fan out or converge, come closer than the face's size says; the
/// cap (reached at 59 of 4072 stations of that remesh, 66 of 5860 at 1500 quads, 42 of 7804 on
/// amphora's at 2000) keeps every crossing there clear. 2.5: a cube's edges (normals turning by
/// 90° between faces whose centres are 0.71 sides apart, a radius of 0.45 sides) stay uncapped,
/// so the knot on a subdivided cube is unchanged; a factor of 1 would cap 5–10% of the stations.
pub(crate) fn station_units(mesh: &PolygonMesh, charts: &[FaceChart]) -> Vec<f64> {
    (0..mesh.num_halfedges())
        .map(|h| {
            let h = HalfedgeId::new(h);
            local_unit(mesh, h).min(2.5 * bending_radius(mesh, charts, h))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chart::{ChartSource, FacePlanes};
    use crate::shapes::{plane_grid, torus_grid};

    #[test]
    fn squares_have_their_side_and_flat_faces_no_cap() {
        let g = plane_grid(3, 2).unwrap();
        let charts: Vec<FaceChart> = g.faces().map(|f| FacePlanes.chart(&g, f).unwrap()).collect();
        for h in 0..g.num_halfedges() {
            let h = HalfedgeId::new(h);
            assert!((local_unit(&g, h) - 1.0).abs() < 1e-12);
            assert_eq!(bending_radius(&g, &charts, h), f64::INFINITY);
        }
        // A 4 × 3 torus bends hard: its units are capped well below the edge lengths.
        let t = torus_grid(4, 3, 3.0, 1.0).unwrap();
        let charts: Vec<FaceChart> = t.faces().map(|f| FacePlanes.chart(&t, f).unwrap()).collect();
        let units = station_units(&t, &charts);
        assert!((0..t.num_halfedges()).any(|h| units[h] < local_unit(&t, HalfedgeId::new(h)) - 1e-9));
    }
}
