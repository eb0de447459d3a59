//! [`RemeshError`]: why no remesh was made. Every variant names the element and the value.

use crate::compensation::CompensationError;
use crate::lattice::ConeNotInLattice;
use crate::locate::LocateError;
use metrosy_holonomy::BasisError;
use metrosy_mesh::{FaceId, GluingError, VertexId};
use metrosy_metric::{MetricError, SpecError};
use metrosy_sparse::SolverError;

/// A failure of the remeshing pipeline.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RemeshError {
    /// The spec does not fit the mesh.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// A cone's curvature is not a multiple of the lattice's rotation angle.
    #[error(transparent)]
    Cone(#[from] ConeNotInLattice),
    /// A cone so curved that its vertex would have fewer than two edges in the remesh (valence
    /// `order − k`): no manifold polygon mesh has such a vertex.
    #[error(
        "{vertex} has a cone of k = {k} lattice steps: its valence in the remesh would be {valence}, and a vertex of \
         a manifold polygon mesh has at least 2 edges (split its curvature over several vertices)"
    )]
    ConeValence {
        /// The vertex.
        vertex: VertexId,
        /// Its curvature in lattice steps (π/2 or π/3).
        k: i32,
        /// `order − k`.
        valence: i64,
    },
    /// Boundaries are not aligned by this crate yet: refused rather than trimmed.
    #[error(
        "the mesh has {loops} boundary loops; remeshing needs a closed surface (boundary alignment is not implemented)"
    )]
    Boundary {
        /// Boundary loops of the input.
        loops: usize,
    },
    /// The surface has several components: each needs its own layout (not implemented).
    #[error("the mesh has {count} components; remeshing takes one closed surface")]
    Components {
        /// Components of the input.
        count: usize,
    },
    /// The flat cone metric could not be solved on the input triangulation (no flips): the
    /// intrinsic route (an intrinsic triangulation with flips, and locating its points on the
    /// input surface) is needed.
    #[error(
        "the flat cone metric needs the intrinsic route (flips and point location): on the input triangulation {0}"
    )]
    IntrinsicRouteNeeded(MetricError),
    /// The flat cone metric failed for another reason.
    #[error("flat cone metric: {0}")]
    Metric(MetricError),
    /// The flat cone metric was found but misses the spec by more than the layout can take.
    #[error("the flat cone metric misses its targets by {residual:e} (limit {limit:e})")]
    MetricResidual {
        /// `max |K̂ − K|`.
        residual: f64,
        /// The limit.
        limit: f64,
    },
    /// Edge lengths that do not fit the triangulation or break the triangle inequality.
    #[error("face {face} has lengths {lengths:?}, not a triangle")]
    InvalidTriangle {
        /// The face.
        face: FaceId,
        /// Its lengths.
        lengths: [f64; 3],
    },
    /// The edge lengths given are not one per edge.
    #[error("{got} edge lengths for a triangulation with {expected} edges")]
    LengthCount {
        /// Given.
        got: usize,
        /// Edges.
        expected: usize,
    },
    /// Tree-cotree failed.
    #[error(transparent)]
    Basis(#[from] BasisError),
    /// The developed corners of a vertex do not meet: the metric is not flat there although the
    /// vertex is not a cut vertex.
    #[error("the developed corners at {vertex} are {spread:e} apart: the metric is not flat there")]
    NotFlat {
        /// The vertex.
        vertex: VertexId,
        /// Largest distance between its corners in one chart.
        spread: f64,
    },
    /// A seam arc's rotation is not a lattice rotation: the holonomy is not in `G_T`.
    #[error(
        "seam arc {arc} (from {from}) rotates by {angle} rad, {distance:e} from the nearest lattice rotation (tolerance {tolerance:e}): the metric needs compensation (Theorem 3.5)"
    )]
    RotationNotInLattice {
        /// The arc's index.
        arc: usize,
        /// Its first vertex.
        from: VertexId,
        /// Its rotation.
        angle: f64,
        /// Distance to the nearest multiple of `2π/order`.
        distance: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// The extracted mesh is not the remesh promised (not manifold, a face of other sides, a cone
    /// of the wrong valence, an irregular vertex that is no cone): refused, naming the element.
    #[error("the extracted mesh is not a valid remesh: {0}")]
    InvalidOutput(#[from] crate::validate::OutputProblem),
    /// Faces with non-positive signed area in a layout (the development or the quantized map).
    #[error("{stage}: {} parameter triangles are flipped or degenerate, first {:?}", .faces.len(), .faces.first())]
    FlippedTriangles {
        /// Which layout.
        stage: &'static str,
        /// The faces, in increasing order.
        faces: Vec<FaceId>,
    },
    /// A linear constraint of the quantization could not be eliminated with integer
    /// coefficients (it is not unimodular in its integer unknowns).
    #[error("quantization constraint {constraint} has no unit pivot among its integer unknowns")]
    NonUnimodular {
        /// The constraint's index.
        constraint: usize,
    },
    /// Two linear constraints of the quantization contradict each other.
    #[error("quantization constraint {constraint} contradicts the others by {residual:e}")]
    InconsistentConstraints {
        /// The constraint's index.
        constraint: usize,
        /// What is left of it.
        residual: f64,
    },
    /// Extraction could not follow the quantized map (a degenerate or inconsistent parameter
    /// triangulation near this face).
    #[error("extraction failed in face {face}: {reason}")]
    Extraction {
        /// The face.
        face: FaceId,
        /// What went wrong.
        reason: &'static str,
    },
    /// The quantization's integer problem is degenerate.
    #[error("quantization: {reason}")]
    Quantization {
        /// What is wrong.
        reason: &'static str,
    },
    /// The intrinsic triangulation's triangles do not glue into a closed surface.
    #[error("intrinsic triangulation: {0}")]
    Gluing(#[from] GluingError),
    /// An output vertex could not be placed on the input surface (the intrinsic route).
    #[error("placing a vertex on the input surface: {0}")]
    Locate(#[from] LocateError),
    /// Splitting the edges of the faces that fold in the metric ([`crate::unfold`]) failed (only
    /// possible for an invalid mesh).
    #[error("refining the {faces} faces that fold in the metric: {reason}")]
    Unfold {
        /// Folded faces that were to be split.
        faces: usize,
        /// The refinement's error.
        reason: String,
    },
    /// Metric compensation of the handle loops' rotations failed (genus ≥ 1 with cones).
    #[error("metric compensation of the handle loops: {0}")]
    Compensation(#[from] CompensationError),
    /// The loops' turning numbers cannot be given to the compensation.
    #[error("loop turning numbers: {0}")]
    LoopTurning(#[from] crate::loop_turning::LoopTurningError),
    /// The T-mesh quantization (QGP) failed.
    #[error("T-mesh quantization: {0}")]
    Qgp(#[from] crate::quantize::qgp::QgpError),
    /// The sparse solver failed.
    #[error(transparent)]
    Solver(#[from] SolverError),
    /// An option is out of range.
    #[error("option {name} = {value} is out of range ({range})")]
    Option {
        /// The option.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        range: &'static str,
    },
}
