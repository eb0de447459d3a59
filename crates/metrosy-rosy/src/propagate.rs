//! Parallel propagation (DESIGN §3.3): transport a base direction over a spanning tree of the
//! dual graph, `θ_g = θ_f + ρ'(h)`, one base per connected component.

use crate::field::{FieldError, RosyField};
use crate::matching::{ConnectionCountError, check_connection};
use metrosy_holonomy::Connection;
use metrosy_mesh::{FaceData, FaceId, HalfedgeId, SurfaceMesh};
use nalgebra::Vector3;
use std::collections::VecDeque;

/// The starting direction of a component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BaseDirection {
    /// An angle in the base face's frame.
    Angle(f64),
    /// A 3D vector, projected into the base face's plane of the embedding.
    Vector(Vector3<f64>),
}

/// Where propagation starts.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct PropagationOptions {
    /// Explicit bases, at most one per component. Components without one start at their
    /// lowest face with [`default_angle`](Self::default_angle).
    pub bases: Vec<(FaceId, BaseDirection)>,
    /// Base angle of components without an explicit base.
    pub default_angle: f64,
}

impl Default for PropagationOptions {
    fn default() -> Self {
        Self { bases: Vec::new(), default_angle: 0.0 }
    }
}

impl PropagationOptions {
    /// Adds a base.
    pub fn with_base(mut self, face: FaceId, direction: BaseDirection) -> Self {
        self.bases.push((face, direction));
        self
    }
    /// Sets the base angle of components without an explicit base.
    pub fn with_default_angle(mut self, angle: f64) -> Self {
        self.default_angle = angle;
        self
    }
}

/// Propagation cannot start as asked.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PropagationError {
    /// The connection does not fit the mesh.
    #[error(transparent)]
    Connection(#[from] ConnectionCountError),
    /// The resulting field is invalid (N = 0, non-finite angle).
    #[error(transparent)]
    Field(#[from] FieldError),
    /// A base face is not a face of the mesh.
    #[error("base {face} is out of range (mesh has {faces} faces)")]
    FaceOutOfRange {
        /// The face.
        face: FaceId,
        /// Faces of the mesh.
        faces: usize,
    },
    /// Two bases lie in the same component.
    #[error("bases {first} and {second} lie in the same component {component}")]
    TwoBases {
        /// The earlier base.
        first: FaceId,
        /// The later base.
        second: FaceId,
        /// The component.
        component: usize,
    },
    /// A base vector has no component in its face's plane (or the face has no plane).
    #[error("base vector {vector:?} has no direction in the plane of {face}")]
    NormalBase {
        /// The face.
        face: FaceId,
        /// The vector.
        vector: [f64; 3],
    },
    /// A base angle is not finite.
    #[error("base angle {angle} of {face} is not finite")]
    NonFiniteBase {
        /// The face.
        face: FaceId,
        /// The angle.
        angle: f64,
    },
}

/// A parallel field and the dual tree it was transported along.
#[derive(Clone, Debug, PartialEq)]
pub struct ParallelField {
    /// The field.
    pub field: RosyField,
    /// The halfedge each face was reached across (in the face it came from); `None` at bases.
    pub tree: FaceData<Option<HalfedgeId>>,
    /// The base face of every component, in component order.
    pub bases: Vec<FaceId>,
}

/// The parallel N-RoSy field of `connection` (ρ, or a compensated `ρ + ω`): breadth-first over
/// the faces from each component's base, `θ_g = θ_f + ρ(h)` across the halfedge h from f to g.
/// Its jumps are 0 on the tree edges; across the others they read the holonomy of the loop the
/// edge closes.
///
/// ```
/// use metrosy_holonomy::Connection;
/// use metrosy_mesh::shapes;
/// use metrosy_rosy::propagate::{PropagationOptions, parallel_field};
/// let torus = shapes::torus(3.0, 1.0, 16, 8);
/// let rho = Connection::of_embedding(&torus).unwrap();
/// let p = parallel_field(&torus, &rho, 4, &PropagationOptions::default()).unwrap();
/// assert_eq!(p.bases.len(), 1);
/// ```
pub fn parallel_field(
    mesh: &SurfaceMesh,
    connection: &Connection,
    n: u32,
    options: &PropagationOptions,
) -> Result<ParallelField, PropagationError> {
    check_connection(mesh, connection)?;
    if n == 0 {
        return Err(FieldError::ZeroOrder.into());
    }
    let mut angles = mesh.face_data(f64::NAN);
    let mut tree = mesh.face_data(None);
    let mut reached = mesh.face_data(false);
    let mut queue = VecDeque::new();
    let mut spread = |f0: FaceId, a0: f64, angles: &mut FaceData<f64>, reached: &mut FaceData<bool>| {
        angles[f0] = a0;
        reached[f0] = true;
        queue.push_back(f0);
        while let Some(f) = queue.pop_front() {
            for h in mesh.face_halfedges(f) {
                if let Some(g) = mesh.opposite_face(h)
                    && !reached[g]
                {
                    reached[g] = true;
                    angles[g] = connection.transport(h, angles[f]);
                    tree[g] = Some(h);
                    queue.push_back(g);
                }
            }
        }
    };
    let mut bases = Vec::new();
    if options.bases.is_empty() {
        // Every component from its lowest face: the first unreached face in face order.
        for f in mesh.faces() {
            if !reached[f] {
                bases.push(f);
                spread(f, options.default_angle, &mut angles, &mut reached);
            }
        }
        let field = RosyField::new(n, angles)?;
        return Ok(ParallelField { field, tree, bases });
    }
    let comps = mesh.components();
    let mut base_of: Vec<Option<(FaceId, f64)>> = vec![None; comps.components.len()];
    for &(face, dir) in &options.bases {
        if face.index() >= mesh.num_faces() {
            return Err(PropagationError::FaceOutOfRange { face, faces: mesh.num_faces() });
        }
        let component = comps.face_component[face] as usize;
        if let Some((first, _)) = base_of[component] {
            return Err(PropagationError::TwoBases { first, second: face, component });
        }
        let angle = match dir {
            BaseDirection::Angle(a) => a,
            BaseDirection::Vector(v) => {
                let frame = mesh.face_frame(face);
                let planar = frame.map(|fr| v - fr.normal * fr.normal.dot(&v));
                match (frame, planar) {
                    (Some(fr), Some(p)) if p.norm() > 1e-12 * v.norm() && p.norm() > 0.0 => fr.angle_of(&p),
                    _ => return Err(PropagationError::NormalBase { face, vector: [v.x, v.y, v.z] }),
                }
            }
        };
        if !angle.is_finite() {
            return Err(PropagationError::NonFiniteBase { face, angle });
        }
        base_of[component] = Some((face, angle));
    }
    // Components are numbered by their lowest face, so the first face of a component in face
    // order is its lowest one.
    let mut lowest: Vec<Option<FaceId>> = vec![None; base_of.len()];
    for f in mesh.faces() {
        let c = comps.face_component[f] as usize;
        lowest[c].get_or_insert(f);
    }
    for (c, base) in base_of.iter().enumerate() {
        let Some((f0, a0)) = base.or(lowest[c].map(|f| (f, options.default_angle))) else { continue };
        bases.push(f0);
        spread(f0, a0, &mut angles, &mut reached);
    }
    let field = RosyField::new(n, angles)?;
    Ok(ParallelField { field, tree, bases })
}
