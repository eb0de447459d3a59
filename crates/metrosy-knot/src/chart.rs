//! Charts: where the knot's curves are laid out in each element. A chart places a face's
//! corners in a plane and lifts plane directions back to space. The face's own best-fit plane is
//! the chart of any polygon mesh ([`FacePlanes`]); a remesh's parametrization can stand in for
//! it later through [`ChartSource`].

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
