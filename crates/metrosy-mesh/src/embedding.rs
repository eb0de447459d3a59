//! Geometry of the embedding: edge lengths, normals, face frames.

use crate::ids::{EdgeData, FaceData, FaceId, VertexData};
use crate::mesh::SurfaceMesh;
use nalgebra::{Unit, Vector3};

/// An orthonormal tangent frame of a face: `x` along its first halfedge, `normal` by the
/// counter-clockwise orientation, `y = normal × x`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceFrame {
    /// Along the face's first halfedge.
    pub x: Vector3<f64>,
    /// In the face plane, a quarter turn counter-clockwise from `x`.
    pub y: Vector3<f64>,
    /// Unit normal.
    pub normal: Vector3<f64>,
}

impl FaceFrame {
    /// The unit tangent vector at angle `theta` (counter-clockwise from `x`).
    #[inline]
    pub fn direction(&self, theta: f64) -> Vector3<f64> {
        self.x * theta.cos() + self.y * theta.sin()
    }
    /// The angle of the projection of `v` onto the face plane.
    #[inline]
    pub fn angle_of(&self, v: &Vector3<f64>) -> f64 {
        v.dot(&self.y).atan2(v.dot(&self.x))
    }
}

impl SurfaceMesh {
    /// Euclidean edge lengths of the embedding.
    pub fn edge_lengths(&self) -> EdgeData<f64> {
        self.edges()
            .map(|e| {
                let [a, b] = self.edge_vertices(e);
                (self.position(b) - self.position(a)).norm()
            })
            .collect()
    }
    /// `cross(p1 − p0, p2 − p0)`: twice the area times the unit normal.
    #[inline]
    pub fn face_area_vector(&self, f: FaceId) -> Vector3<f64> {
        let [a, b, c] = self.face_vertices(f).map(|v| self.position(v));
        (b - a).cross(&(c - a))
    }
    /// Unit face normals; `None` for zero-area faces.
    pub fn face_normals(&self) -> FaceData<Option<Unit<Vector3<f64>>>> {
        self.faces().map(|f| Unit::try_new(self.face_area_vector(f), 0.0)).collect()
    }
    /// Area-weighted unit vertex normals (the sum of the incident faces' area vectors,
    /// normalized); `+z` where that sum vanishes (an unreferenced vertex, or faces that cancel).
    pub fn vertex_normals(&self) -> VertexData<Vector3<f64>> {
        let mut n = self.vertex_data(Vector3::zeros());
        for f in self.faces() {
            let a = self.face_area_vector(f);
            for v in self.face_vertices(f) {
                n[v] += a;
            }
        }
        n.map(|x| x.try_normalize(0.0).unwrap_or_else(Vector3::z))
    }
    /// The tangent frame of `f`; `None` for a zero-area face.
    pub fn face_frame(&self, f: FaceId) -> Option<FaceFrame> {
        let [a, b, _] = self.face_vertices(f).map(|v| self.position(v));
        let normal = Unit::try_new(self.face_area_vector(f), 0.0)?.into_inner();
        let x = Unit::try_new(b - a, 0.0)?.into_inner();
        Some(FaceFrame { x, y: normal.cross(&x), normal })
    }
    /// Length of the bounding box diagonal.
    pub fn bounding_diagonal(&self) -> f64 {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for v in self.vertices().filter(|&v| self.is_referenced(v)) {
            let p = self.position(v).coords;
            lo = lo.inf(&p);
            hi = hi.sup(&p);
        }
        (hi - lo).norm()
    }
}
