//! Why a compensation problem cannot be solved as posed.

use crate::index::TopologyError;
use metrosy_mesh::{EdgeId, FaceId, HalfedgeId, VertexId};

/// A compensation problem that cannot be solved as posed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CompensationError {
    /// N = 0.
    #[error("symmetry order N = 0")]
    ZeroOrder,
    /// A singular vertex is not a vertex of the mesh.
    #[error("singularity at {vertex} out of range (mesh has {vertices} vertices)")]
    VertexOutOfRange {
        /// The vertex.
        vertex: VertexId,
        /// Vertices of the mesh.
        vertices: usize,
    },
    /// A singularity sits on the boundary or at an unreferenced vertex (or a vertex target at a
    /// vertex without an interior edge, whose fan has nothing to turn).
    #[error("{vertex} is not an interior vertex; it cannot carry a singularity")]
    NotInterior {
        /// The vertex.
        vertex: VertexId,
    },
    /// A vertex is listed twice.
    #[error("{vertex} is listed twice")]
    Duplicate {
        /// The vertex.
        vertex: VertexId,
    },
    /// The vertex targets do not fit the mesh.
    #[error("{got} vertex targets for a mesh with {expected} vertices")]
    TargetCount {
        /// Targets given.
        got: usize,
        /// Vertices of the mesh.
        expected: usize,
    },
    /// A target is not finite.
    #[error("{vertex}: target {value} is not finite")]
    NonFinite {
        /// The vertex.
        vertex: VertexId,
        /// The value.
        value: f64,
    },
    /// A closed component's vertex targets do not sum to 0 (the spec breaks Poincaré–Hopf).
    #[error("component {component}: vertex targets sum to {sum}, not 0 (Poincaré–Hopf fails)")]
    Unbalanced {
        /// Component index.
        component: usize,
        /// The sum.
        sum: f64,
    },
    /// A loop is not a closed dual loop, or the metric does not fit.
    #[error("loop {index}: {source}")]
    Loop {
        /// Which loop.
        index: usize,
        /// What is wrong.
        source: TopologyError,
    },
    /// An open path of [`OpenConstraints`](super::OpenConstraints) is not a walk across interior edges from face to face.
    #[error("path {index}: {halfedge} at position {position} does not continue the path")]
    Path {
        /// Which path.
        index: usize,
        /// Where.
        position: usize,
        /// The halfedge.
        halfedge: HalfedgeId,
    },
    /// A tied face is not a face of the mesh.
    #[error("tied {face} out of range (mesh has {faces} faces)")]
    TiedFace {
        /// The face.
        face: FaceId,
        /// Faces of the mesh.
        faces: usize,
    },
    /// A loop target is not finite.
    #[error("loop {index}: target {value} is not finite")]
    NonFiniteLoop {
        /// Which loop.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The loops are not independent of each other and of the vertex constraints (e.g. a loop
    /// around a constrained vertex, or two homologous loops).
    #[error("the loop constraints are dependent")]
    DependentLoops,
    /// The base form is not finite.
    #[error("base form on {edge} is {value}, not finite")]
    NonFiniteBase {
        /// The edge.
        edge: EdgeId,
        /// Its value.
        value: f64,
    },
    /// An energy weight is not a positive number.
    #[error("the weight {value} of {edge} is not a positive number")]
    BadWeight {
        /// The edge.
        edge: EdgeId,
        /// Its weight.
        value: f64,
    },
    /// The bound of a bounded compensation is not a positive number.
    #[error("bound {bound} is not a positive number")]
    BadBound {
        /// The bound.
        bound: f64,
    },
    /// Start weights of [`super::Compensator::smoothest_from`] that are not one finite,
    /// non-negative number per edge.
    #[error(
        "start weights: {got} given for {expected} edges{}",
        match .edge { Some(e) => format!(", edge {e} has {value}"), None => String::new() }
    )]
    StartWeights {
        /// Weights given.
        got: usize,
        /// Edges of the mesh.
        expected: usize,
        /// The first edge whose weight is not positive and finite, if any.
        edge: Option<usize>,
        /// Its weight (NaN when `edge` is `None`).
        value: f64,
    },
    /// The vertex system could not be factored.
    #[error("the vertex Laplacian is not positive definite")]
    Factorization,
}
