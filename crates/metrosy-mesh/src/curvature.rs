//! Principal curvature directions of an embedded surface, per face: a per-face estimate of the
//! second fundamental form (Rusinkiewicz 2004: the change of the vertex normals along the three
//! edges, fitted in the face's frame by least squares), averaged with the edge neighbours' and
//! read as the angle of a principal direction in the face's frame
//! ([`SurfaceMesh::face_frame`]) and the anisotropy `|κ₁ − κ₂|`. For fields that follow the
//! shape: the hatching's editing and the smoothest field's curvature alignment.
//!
//! ```
//! use metrosy_mesh::{curvature::principal_directions, shapes};
//!
//! // On a torus the principal directions run along and around the tube.
//! let torus = shapes::torus(3.0, 1.0, 48, 16);
//! let d = principal_directions(&torus);
//! assert!(d.anisotropy.iter().all(|(_, a)| *a > 0.1));
//! ```

use crate::{FaceData, SurfaceMesh};
use nalgebra::{Matrix2x3, Matrix3, Vector3};

/// Principal curvature directions and how distinct the two curvatures are, per face.
#[derive(Clone, Debug, PartialEq)]
pub struct PrincipalDirections {
    /// Angle of a principal direction in the face's frame (the other is a quarter turn away).
    pub angle: FaceData<f64>,
    /// `|κ₁ − κ₂|` (inverse length), 0 on faces without a frame.
    pub anisotropy: FaceData<f64>,
}

/// The per-face principal directions of `mesh`.
pub fn principal_directions(mesh: &SurfaceMesh) -> PrincipalDirections {
    let normals = mesh.vertex_normals().into_vec();
    let nf = mesh.num_faces();
    // The fitted tensor of every face as a 3×3 matrix in space, to average across frames.
    let mut tensors = vec![Matrix3::zeros(); nf];
    let frames: Vec<_> = mesh.faces().map(|f| mesh.face_frame(f)).collect();
    for f in mesh.faces() {
        let Some(frame) = frames[f.index()] else { continue };
        let vs = mesh.face_vertices(f);
        let (mut m, mut rhs) = (Matrix3::zeros(), Vector3::zeros());
        for i in 0..3 {
            let (a, b) = (vs[(i + 1) % 3], vs[(i + 2) % 3]);
            let e = mesh.position(b) - mesh.position(a);
            let dn = normals[b.index()] - normals[a.index()];
            let (u, v) = (e.dot(&frame.x), e.dot(&frame.y));
            let (p, q) = (dn.dot(&frame.x), dn.dot(&frame.y));
            m += Matrix3::new(u * u, u * v, 0.0, u * v, u * u + v * v, u * v, 0.0, u * v, v * v);
            rhs += Vector3::new(u * p, v * p + u * q, v * q);
        }
        let Some(sol) = m.lu().solve(&rhs) else { continue };
        let basis = Matrix2x3::from_rows(&[frame.x.transpose(), frame.y.transpose()]);
        let second = nalgebra::Matrix2::new(sol.x, sol.y, sol.y, sol.z);
        tensors[f.index()] = basis.transpose() * second * basis;
    }
    let mut angle = mesh.face_data(0.0);
    let mut anisotropy = mesh.face_data(0.0);
    for f in mesh.faces() {
        let Some(frame) = frames[f.index()] else { continue };
        let mut t = tensors[f.index()] * mesh.face_area_vector(f).norm();
        let mut w = mesh.face_area_vector(f).norm();
        for h in mesh.face_halfedges(f) {
            if let Some(g) = mesh.opposite_face(h) {
                let a = mesh.face_area_vector(g).norm();
                t += tensors[g.index()] * a;
                w += a;
            }
        }
        if w <= 0.0 {
            continue;
        }
        t /= w;
        let (e, fxy, g) = ((t * frame.x).dot(&frame.x), (t * frame.y).dot(&frame.x), (t * frame.y).dot(&frame.y));
        angle[f] = 0.5 * (2.0 * fxy).atan2(e - g);
        anisotropy[f] = 2.0 * (0.25 * (e - g).powi(2) + fxy * fxy).sqrt();
    }
    PrincipalDirections { angle, anisotropy }
}
