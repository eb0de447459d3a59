//! [`MetricError`]: why no metric was returned.

use crate::metric::ConeMetric;
use crate::solver::SolverError;
use crate::spec::SpecError;
use metrosy_mesh::{FaceId, GeometryError};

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
    /// a different triangulation (intrinsic Delaunay edge flips, not implemented yet).
    #[error(
        "after {iterations} iterations (max |K̂ − K| = {residual:e}) every step breaks the triangle inequality in {} faces, first {:?}; the target needs intrinsic edge flips",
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
    /// The iteration limit was reached, or the line search found no decrease.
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
