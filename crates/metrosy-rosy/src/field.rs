//! [`RosyField`]: an N-RoSy field given by one representative angle per face.

use metrosy_mesh::{FaceData, FaceId, HalfedgeMesh, SurfaceMesh, VertexData};
use nalgebra::{Unit, UnitQuaternion, Vector3};
use std::f64::consts::TAU;

/// A field does not fit its mesh, or holds values that are not a field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FieldError {
    /// The symmetry order N is 0.
    #[error("symmetry order N = 0; an N-RoSy field needs N ≥ 1")]
    ZeroOrder,
    /// The number of angles (or magnitudes) does not match the faces of the mesh.
    #[error("{what}: {got} values given for a mesh with {expected} faces")]
    Count {
        /// Which values ("angles", "magnitudes").
        what: &'static str,
        /// Values given.
        got: usize,
        /// Faces of the mesh.
        expected: usize,
    },
    /// A representative angle is not finite.
    #[error("{face}: angle {value} is not finite")]
    NonFiniteAngle {
        /// The face.
        face: FaceId,
        /// The value.
        value: f64,
    },
    /// A magnitude is negative or not finite.
    #[error("{face}: magnitude {value} is not a finite non-negative number")]
    BadMagnitude {
        /// The face.
        face: FaceId,
        /// The value.
        value: f64,
    },
    /// A face has zero area in the embedding, so it has no tangent plane.
    #[error("{face} has zero area: it has no tangent frame")]
    DegenerateFace {
        /// The face.
        face: FaceId,
    },
}

/// An N-RoSy field on the faces of a mesh (DESIGN §2).
///
/// In face `f` the field is the set of N directions `angles[f] + 2πk/N`, angles measured
/// counter-clockwise from the face's first halfedge `3f` in the face's own layout. Which of the
/// N is the representative carries no meaning: only the set does.
#[derive(Clone, Debug, PartialEq)]
pub struct RosyField {
    n: u32,
    angles: FaceData<f64>,
    magnitudes: Option<FaceData<f64>>,
}

impl RosyField {
    /// A field of unit directions; fails unless `n ≥ 1` and every angle is finite.
    pub fn new(n: u32, angles: FaceData<f64>) -> Result<Self, FieldError> {
        if n == 0 {
            return Err(FieldError::ZeroOrder);
        }
        if let Some((face, &value)) = angles.iter().find(|(_, a)| !a.is_finite()) {
            return Err(FieldError::NonFiniteAngle { face, value });
        }
        Ok(Self { n, angles, magnitudes: None })
    }
    /// The same field with a length per face (finite, ≥ 0).
    pub fn with_magnitudes(mut self, magnitudes: FaceData<f64>) -> Result<Self, FieldError> {
        if magnitudes.len() != self.angles.len() {
            return Err(FieldError::Count { what: "magnitudes", got: magnitudes.len(), expected: self.angles.len() });
        }
        if let Some((face, &value)) = magnitudes.iter().find(|(_, m)| !(m.is_finite() && **m >= 0.0)) {
            return Err(FieldError::BadMagnitude { face, value });
        }
        self.magnitudes = Some(magnitudes);
        Ok(self)
    }
    /// Fails unless the field has one value per face of `mesh`.
    pub fn check_mesh(&self, mesh: &HalfedgeMesh) -> Result<(), FieldError> {
        if self.angles.len() != mesh.num_faces() {
            return Err(FieldError::Count { what: "angles", got: self.angles.len(), expected: mesh.num_faces() });
        }
        Ok(())
    }
    /// The symmetry order N.
    pub fn n(&self) -> u32 {
        self.n
    }
    /// The representative angle of every face.
    pub fn angles(&self) -> &FaceData<f64> {
        &self.angles
    }
    /// The representative angle of `f`.
    #[inline]
    pub fn angle(&self, f: FaceId) -> f64 {
        self.angles[f]
    }
    /// Lengths per face, if the field has them (unit length otherwise).
    pub fn magnitudes(&self) -> Option<&FaceData<f64>> {
        self.magnitudes.as_ref()
    }
    /// The length of the field at `f` (1 without magnitudes).
    #[inline]
    pub fn magnitude(&self, f: FaceId) -> f64 {
        self.magnitudes.as_ref().map_or(1.0, |m| m[f])
    }
    /// The same field rotated at every face by `rotation[f]` (DESIGN §3.5); fails on a count
    /// mismatch or a non-finite result.
    pub fn rotated(&self, rotation: &FaceData<f64>) -> Result<Self, FieldError> {
        if rotation.len() != self.angles.len() {
            return Err(FieldError::Count { what: "rotations", got: rotation.len(), expected: self.angles.len() });
        }
        let angles = self.angles.iter().map(|(f, a)| a + rotation[f]).collect();
        let mut out = Self::new(self.n, angles)?;
        out.magnitudes = self.magnitudes.clone();
        Ok(out)
    }

    /// The N tangent vectors of every face in 3D, read in the embedding's face frames: the
    /// representative first, then its rotations by `2πk/N` counter-clockwise about the face
    /// normal; scaled by the magnitude if the field has one. Flat: face `f` owns entries
    /// `N f .. N f + N`.
    pub fn vectors(&self, mesh: &SurfaceMesh) -> Result<Vec<Vector3<f64>>, FieldError> {
        self.check_mesh(mesh)?;
        let n = self.n as usize;
        let mut out = Vec::with_capacity(n * mesh.num_faces());
        for f in mesh.faces() {
            let frame = mesh.face_frame(f).ok_or(FieldError::DegenerateFace { face: f })?;
            let m = self.magnitude(f);
            for k in 0..n {
                out.push(m * frame.direction(self.angles[f] + TAU * k as f64 / n as f64));
            }
        }
        Ok(out)
    }

    /// A field per vertex, for display and export: at every referenced vertex the
    /// corner-angle-weighted average of the incident faces' fields, taken in the N-th power
    /// representation `e^{iNθ}` (so that the N-fold ambiguity cancels). Each face's direction is
    /// first rotated into the vertex tangent plane (normal: the angle-weighted face normal) by
    /// the smallest rotation taking the face normal to the vertex normal, then read against the
    /// projection of the vertex's first outgoing edge. `None` where the average vanishes
    /// (below `1e-12` of the weight), i.e. at a perfect singularity.
    pub fn vertex_directions(&self, mesh: &SurfaceMesh) -> Result<VertexData<Option<VertexDirection>>, FieldError> {
        self.check_mesh(mesh)?;
        // Corner angle at tail(h), between h and the reversed previous halfedge.
        let corner = |h| {
            let p = mesh.position(mesh.tail(h));
            let a = mesh.position(mesh.head(h)) - p;
            let b = mesh.position(mesh.tail(mesh.prev(h))) - p;
            a.cross(&b).norm().atan2(a.dot(&b))
        };
        let mut frames = Vec::with_capacity(mesh.num_faces());
        for f in mesh.faces() {
            frames.push(mesh.face_frame(f).ok_or(FieldError::DegenerateFace { face: f })?);
        }
        let n = self.n as f64;
        let mut out = mesh.vertex_data(None);
        for v in mesh.vertices() {
            let mut normal = Vector3::zeros();
            for h in mesh.outgoing(v) {
                if let Some(f) = mesh.face(h) {
                    normal += corner(h) * frames[f.index()].normal;
                }
            }
            let Some(normal) = Unit::try_new(normal, 1e-300) else { continue };
            let Some(h0) = mesh.vertex_halfedge(v) else { continue };
            let edge = mesh.position(mesh.head(h0)) - mesh.position(v);
            let Some(x) = Unit::try_new(edge - normal.dot(&edge) * normal.into_inner(), 1e-300) else { continue };
            let y = normal.cross(&x);
            let (mut sum, mut weight) = (nalgebra::Complex::new(0.0, 0.0), 0.0);
            for h in mesh.outgoing(v) {
                let Some(f) = mesh.face(h) else { continue };
                let frame = &frames[f.index()];
                let turn = UnitQuaternion::rotation_between(&frame.normal, &normal).unwrap_or_else(|| {
                    UnitQuaternion::from_axis_angle(&Unit::new_normalize(frame.x), std::f64::consts::PI)
                });
                let d = turn * frame.direction(self.angles[f]);
                let psi = d.dot(&y).atan2(d.dot(&x.into_inner()));
                let w = corner(h);
                sum += nalgebra::Complex::from_polar(w, n * psi);
                weight += w;
            }
            if weight > 0.0 && sum.norm() > 1e-12 * weight {
                let psi = sum.arg() / n;
                out[v] = Some(VertexDirection {
                    normal: normal.into_inner(),
                    direction: x.into_inner() * psi.cos() + y * psi.sin(),
                    coherence: sum.norm() / weight,
                });
            }
        }
        Ok(out)
    }
}

/// The field averaged at one vertex (see [`RosyField::vertex_directions`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VertexDirection {
    /// Unit normal of the vertex tangent plane.
    pub normal: Vector3<f64>,
    /// The representative unit direction in that plane; the others follow by `2πk/N` about `normal`.
    pub direction: Vector3<f64>,
    /// `|average of e^{iNθ}|` in `[0, 1]`: 1 where the incident faces agree, near 0 at a singularity.
    pub coherence: f64,
}
