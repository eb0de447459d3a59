//! [`MetricError`]: why no metric was returned.

use crate::metric::ConeMetric;
use crate::spec::SpecError;
use metrosy_mesh::{FaceId, GeometryError};
use metrosy_sparse::SolverError;

/// A failure of a metric solver.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MetricError {
    /// The spec does not fit the mesh (found before solving).
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// The input lengths are not a valid metric.
    #[error("input metric: {0}")]
    Input(#[from] GeometryError),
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
    /// The linear system could not be solved.
    #[error(transparent)]
    Solver(#[from] SolverError),
    /// No step along the Newton direction keeps every triangle valid: the target metric needs
    /// a different triangulation (only with [`crate::Flips::None`]).
    #[error(
        "after {iterations} iterations (max |K̂ − K| = {residual:e}) every step breaks the triangle inequality in {} faces, first {:?}; the target needs intrinsic edge flips (Flips::Delaunay)",
        .faces.len(), .faces.first()
    )]
    DegenerateTriangles {
        /// Faces that became invalid at the shortest step tried.
        faces: Vec<FaceId>,
        /// The residual reached.
        residual: f64,
        /// Iterations done.
        iterations: usize,
    },
    /// The Delaunay flips did not terminate (a rounding cycle).
    #[error("intrinsic Delaunay flips did not terminate within {flips} flips")]
    FlipLimit {
        /// The limit.
        flips: usize,
    },
    /// The metric was found on an intrinsic triangulation but some input faces are not
    /// triangles in it (their edges' chords break the triangle inequality), so it cannot be
    /// carried to the input triangulation as lengths.
    #[error(
        "the flat cone metric (after {flips} flips, max |K̂ − K| = {residual:e}) folds {} input faces, first {:?}",
        .faces.len(), .faces.first()
    )]
    InvertedInputFaces {
        /// The input faces.
        faces: Vec<FaceId>,
        /// Flips made.
        flips: usize,
        /// The residual reached on the intrinsic triangulation.
        residual: f64,
    },
    /// Ricci flow on weighted Delaunay triangulations did not reach the target. The
    /// inversive-distance flow has no convexity guarantee here that vertex scaling has
    /// (Bobenko–Pinkall–Springborn), so use [`crate::vertex_scaling`] with its default
    /// [`crate::Flips::Delaunay`] instead: it converges for every Gauss–Bonnet-valid spec.
    #[error(
        "Ricci flow did not reach the target: {cause}; use vertex scaling with Delaunay flips instead, which converges for every valid spec"
    )]
    RicciFlow {
        /// What stopped it: [`MetricError::NotConverged`] (carrying the last metric),
        /// [`MetricError::Solver`] (a Hessian that lost definiteness), [`MetricError::FlipLimit`],
        /// or [`MetricError::InvertedInputFaces`].
        cause: Box<MetricError>,
    },
    /// The iteration limit was reached, or the line search found no decrease, with the residual
    /// above both its round-off bound and [`crate::STALL_ACCEPTANCE`].
    #[error("not converged after {iterations} iterations: max |K̂ − K| = {residual:e}")]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// The residual reached.
        residual: f64,
        /// The last metric (valid triangles, residual above the tolerance).
        metric: Box<ConeMetric>,
    },
}
