//! Why metric compensation failed.

use metrosy_mesh::{EdgeId, FaceId, VertexId};
use metrosy_sparse::SolverError;

/// A failure of [`crate::compensation::compensate`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CompensationError {
    /// The number of lengths does not match the number of edges.
    #[error("{got} edge lengths given for a mesh with {expected} edges")]
    LengthCount {
        /// Lengths given.
        got: usize,
        /// Edges of the mesh.
        expected: usize,
    },
    /// The number of target curvatures does not match the number of vertices.
    #[error("{got} target curvatures given for a mesh with {expected} vertices")]
    TargetCount {
        /// Targets given.
        got: usize,
        /// Vertices of the mesh.
        expected: usize,
    },
    /// A length that is not positive and finite.
    #[error("{edge} has length {value}; lengths must be positive and finite")]
    InvalidLength {
        /// The edge.
        edge: EdgeId,
        /// Its length.
        value: f64,
    },
    /// Compensation is defined here for closed surfaces only.
    #[error("the mesh has a boundary ({edge}); metric compensation needs a closed surface")]
    Boundary {
        /// A boundary edge.
        edge: EdgeId,
    },
    /// The lattice order must be at least 1.
    #[error("the lattice order must be at least 1, got {order}")]
    Order {
        /// The order given.
        order: u32,
    },
    /// A target curvature that is not a multiple of `2π/order`: then the loops' rotations modulo
    /// `2π/order` would depend on the loop, not only on its homology class.
    #[error("{vertex} has target curvature {curvature}, not a multiple of 2π/{order}")]
    ConeNotInLattice {
        /// The vertex.
        vertex: VertexId,
        /// Its target curvature.
        curvature: f64,
        /// The lattice order.
        order: u32,
    },
    /// A cone angle `2π − K̂` that is not positive.
    #[error("{vertex} has target curvature {curvature} ≥ 2π: its cone angle would not be positive")]
    ConeAngle {
        /// The vertex.
        vertex: VertexId,
        /// Its target curvature.
        curvature: f64,
    },
    /// The targets of a component do not add up to `2πχ`.
    #[error("component {component}: target curvatures add up to {sum}, but 2πχ = {expected}")]
    GaussBonnet {
        /// The component (in the order of the lowest face of each).
        component: usize,
        /// `Σ K̂`.
        sum: f64,
        /// `2πχ`.
        expected: f64,
    },
    /// A loop built on another mesh.
    #[error("loop {index} was built on a mesh with {dual_loop} halfedges, this one has {mesh}")]
    LoopOfOtherMesh {
        /// Index of the loop.
        index: usize,
        /// Halfedges of the loop's mesh.
        dual_loop: usize,
        /// Halfedges of this mesh.
        mesh: usize,
    },
    /// Given loop targets of the wrong count.
    #[error("{got} loop targets given for {expected} loops")]
    LoopTargetCount {
        /// Targets given.
        got: usize,
        /// Loops.
        expected: usize,
    },
    /// A given loop target that is not a multiple of `2π/order`.
    #[error("loop {index}: target rotation {target} is not a multiple of 2π/{order}")]
    LoopTargetNotInLattice {
        /// Index of the loop.
        index: usize,
        /// The target given.
        target: f64,
        /// The lattice order.
        order: u32,
    },
    /// A triangle of the input lengths breaks the triangle inequality.
    #[error("{face} of the input lengths is not a valid triangle")]
    InvalidInput {
        /// The face.
        face: FaceId,
    },
    /// Every step of the line search made this triangle degenerate: the target needs another
    /// triangulation (intrinsic flips, not done here).
    #[error("{face} degenerates on every step after {iterations} iterations (residual {residual:e})")]
    DegenerateTriangle {
        /// The first face that broke the triangle inequality on the shortest step tried.
        face: FaceId,
        /// `max |F|` at the last accepted iterate.
        residual: f64,
        /// Iterations accepted.
        iterations: usize,
    },
    /// The iteration stopped above the tolerance.
    #[error("not converged after {iterations} iterations: residual {residual:e} (tolerance {tolerance:e})")]
    NotConverged {
        /// Iterations accepted.
        iterations: usize,
        /// `max |F|` at the last accepted iterate.
        residual: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
    /// Delaunay flips did not end (rounding cycles).
    #[error("intrinsic Delaunay flips did not terminate within {flips} flips")]
    FlipLimit {
        /// The cap.
        flips: usize,
    },
    /// A loop carried through the flip of this intrinsic edge vanished (it was contractible).
    #[error("a loop vanished when intrinsic edge {edge} was flipped: it was contractible")]
    LoopVanished {
        /// The intrinsic edge.
        edge: usize,
    },
    /// A [`super::Pull`] option out of its range (`max_weight` in [0, 1], `levels` ≥ 1,
    /// `max_corner_distortion` ≥ 0, `tolerance` ≥ 0).
    #[error("pull option {name} = {value} is out of its range")]
    PullOption {
        /// The option.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The normal equations `J Jᵀ y = F` could not be solved (the constraints are dependent:
    /// e.g. two loops of the same homology class).
    #[error("the normal equations failed at iteration {iteration}: {source}")]
    Solver {
        /// The iteration.
        iteration: usize,
        /// Why.
        source: SolverError,
    },
}
