//! Charts: where the knot's curves are laid out in each element. A chart places a face's
//! corners in a plane and lifts plane directions back to space. The face's own best-fit plane is
//! the chart of any polygon mesh ([`FacePlanes`]). A lattice remesh's parametrization maps every
//! face onto one cell of its lattice — a unit square, or a unit equilateral triangle — so its
//! chart of a face is the regular polygon, placed in the face's plane as close to the face as a
//! rotation and a scale allow ([`LatticeCells`]); other sources plug in through [`ChartSource`].

use crate::polygon::PolygonMesh;
use metrosy_mesh::FaceId;
use nalgebra::{Point2, Point3, Vector2, Vector3};

/// One face's chart: its corners in the plane, and the affine map of that plane into space.
#[derive(Clone, Debug, PartialEq)]
pub struct FaceChart {
    /// The face's corners in the chart, in face order (counter-clockwise).
    pub corners: Vec<Point2<f64>>,
    /// Where the chart's origin lies in space.
    pub origin: Point3<f64>,
    /// The images of the chart's unit axes (orthonormal).
    pub axes: [Vector3<f64>; 2],
    /// The unit normal, `axes[0] × axes[1]`, on the side the face is counter-clockwise from.
    pub normal: Vector3<f64>,
}

impl FaceChart {
    /// A chart point in space.
    pub fn lift(&self, p: &Point2<f64>) -> Point3<f64> {
        self.origin + self.axes[0] * p.x + self.axes[1] * p.y
    }
    /// A chart direction in space.
    pub fn lift_vector(&self, v: &Vector2<f64>) -> Vector3<f64> {
        self.axes[0] * v.x + self.axes[1] * v.y
    }
    /// The unit direction of the chart edge from corner `i` to corner `i + 1`, and the unit
    /// normal pointing into the face (to its left, the face being counter-clockwise).
    pub fn edge_frame(&self, i: usize) -> Option<(Vector2<f64>, Vector2<f64>)> {
        let n = self.corners.len();
        let d = (self.corners[(i + 1) % n] - self.corners[i]).try_normalize(1e-300)?;
        Some((d, Vector2::new(-d.y, d.x)))
    }
}

/// A source of face charts.
pub trait ChartSource: std::fmt::Debug {
    /// The chart of face `f`, `None` when the face is degenerate (no plane, or a zero-length
    /// edge in the chart).
    fn chart(&self, mesh: &PolygonMesh, f: FaceId) -> Option<FaceChart>;
}

/// Each face's own best-fit plane: through the corners' centroid, normal by Newell's method
/// (exact for planar polygons, the area-weighted normal otherwise), corners projected onto it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FacePlanes;

impl ChartSource for FacePlanes {
    fn chart(&self, mesh: &PolygonMesh, f: FaceId) -> Option<FaceChart> {
        let pts: Vec<Point3<f64>> = mesh.face_vertices(f).iter().map(|&v| *mesh.position(v)).collect();
        let n = pts.len();
        let mut newell = Vector3::zeros();
        for i in 0..n {
            newell += pts[i].coords.cross(&pts[(i + 1) % n].coords);
        }
        let scale: f64 = (0..n).map(|i| (pts[(i + 1) % n] - pts[i]).norm_squared()).sum();
        // Relative to the face's size: a sliver of zero area has no plane.
        let normal = newell.try_normalize(1e-12 * scale.max(f64::MIN_POSITIVE))?;
        let centroid = Point3::from(pts.iter().map(|p| p.coords).sum::<Vector3<f64>>() / n as f64);
        let e0 = pts[1] - pts[0];
        let x = (e0 - normal * normal.dot(&e0)).try_normalize(1e-300)?;
        let y = normal.cross(&x);
        let corners: Vec<Point2<f64>> =
            pts.iter().map(|p| Point2::new((p - centroid).dot(&x), (p - centroid).dot(&y))).collect();
        let chart = FaceChart { corners, origin: centroid, axes: [x, y], normal };
        (0..n).all(|i| chart.edge_frame(i).is_some()).then_some(chart)
    }
}

/// The chart a lattice remesh's parametrization gives each face: the regular polygon with as
/// many corners (the lattice cell the face is the image of; exact for the faces of
/// `metrosy remesh`, whose corners are the integer points of the layout), in the face's best-fit
/// plane, rotated and scaled to fit the face's corners best (least squares). Directions at 45° in
/// this chart are the cell's diagonals: on a skewed quad they follow the parametrization rather
/// than the face's own angles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LatticeCells;

impl ChartSource for LatticeCells {
    fn chart(&self, mesh: &PolygonMesh, f: FaceId) -> Option<FaceChart> {
        let plane = FacePlanes.chart(mesh, f)?;
        let n = plane.corners.len();
        // The corners are relative to their centroid already (the plane's origin); so is the
        // regular polygon. The best similarity is then one complex factor z = Σ conj(q)·p / Σ|q|²
        // (rotation and scale, orientation kept), both polygons counter-clockwise.
        let q: Vec<Vector2<f64>> = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                Vector2::new(a.cos(), a.sin())
            })
            .collect();
        let (mut re, mut im) = (0.0, 0.0);
        for (qi, p) in q.iter().zip(&plane.corners) {
            re += qi.x * p.x + qi.y * p.y;
            im += qi.x * p.y - qi.y * p.x;
        }
        let (re, im) = (re / n as f64, im / n as f64);
        if re.hypot(im) <= 1e-12 * plane.corners.iter().map(|p| p.coords.norm()).fold(0.0, f64::max) {
            return None;
        }
        let corners = q.iter().map(|v| Point2::new(re * v.x - im * v.y, im * v.x + re * v.y)).collect();
        let chart = FaceChart { corners, ..plane };
        (0..n).all(|i| chart.edge_frame(i).is_some()).then_some(chart)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::subdivided_cube;

    #[test]
    fn cube_faces_chart_outward_and_counter_clockwise() {
        let cube = subdivided_cube(2).unwrap();
        for f in cube.faces() {
            let c = FacePlanes.chart(&cube, f).unwrap();
            let centre = c.origin.coords;
            // Outward: the normal points away from the cube's centre.
            assert!(c.normal.dot(&centre) > 0.0, "face {f:?}");
            for (i, v) in cube.face_vertices(f).iter().enumerate() {
                assert!((c.lift(&c.corners[i]) - cube.position(*v)).norm() < 1e-12);
            }
            // Counter-clockwise: the inward normal of edge 0 points to the chart centroid.
            let (d, inward) = c.edge_frame(0).unwrap();
            let mid = nalgebra::center(&c.corners[0], &c.corners[1]);
            assert!(inward.dot(&(Point2::origin() - mid)) > 0.0 && d.dot(&inward).abs() < 1e-12);
        }
    }
}

#[cfg(test)]
mod lattice_tests {
    use super::*;
    use crate::shapes::plane_grid;

    /// On unit squares the lattice chart is the face plane's; on a skewed quad it is a square.
    #[test]
    fn squares_keep_their_chart_and_a_rhombus_becomes_a_square() {
        let g = plane_grid(2, 2).unwrap();
        for f in g.faces() {
            let (a, b) = (FacePlanes.chart(&g, f).unwrap(), LatticeCells.chart(&g, f).unwrap());
            for (p, q) in a.corners.iter().zip(&b.corners) {
                assert!((p - q).norm() < 1e-12, "{f:?}: {p} vs {q}");
            }
        }
        let rhombus = PolygonMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(1.5, 0.8, 0.0),
                Point3::new(0.5, 0.8, 0.0),
            ],
            &[vec![0, 1, 2, 3]],
        )
        .unwrap();
        let c = LatticeCells.chart(&rhombus, FaceId(0)).unwrap();
        let sides: Vec<f64> = (0..4).map(|i| (c.corners[(i + 1) % 4] - c.corners[i]).norm()).collect();
        let d = c.corners[1] - c.corners[0];
        let e = c.corners[2] - c.corners[1];
        assert!(sides.iter().all(|s| (s - sides[0]).abs() < 1e-12) && d.dot(&e).abs() < 1e-12, "{sides:?}");
        // Counter-clockwise still: positive area.
        assert!(d.perp(&e) > 0.0);
    }
}
