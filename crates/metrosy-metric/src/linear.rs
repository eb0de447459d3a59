//! Linear curvature-prescribed scaling (Ben-Chen, Gotsman, Bunin 2008, "conformal flattening by
//! curvature prescription and metric scaling"): one cotan-Laplacian solve `L u = K̂ − K` with the
//! Laplacian of the input, then `ℓ̃_ij = e^{(u_i+u_j)/2} ℓ_ij`.
//!
//! It is exactly the first Newton step of [`crate::vertex_scaling`] from `u = 0` (same gauge,
//! same Hessian), without the line search: an approximation that reports the residual it leaves,
//! and the faces it breaks, if any.

use crate::cetm::VertexScaling;
use crate::error::MetricError;
use crate::metric::{ConeMetric, IterationRecord, Method};
use crate::newton::{Hessian, Setup, evaluate, finish};
use crate::spec::ConeSpec;
use metrosy_mesh::intrinsic::check_triangles;
use metrosy_mesh::{EdgeData, HalfedgeMesh};

/// Linear scaling of `lengths` towards the spec's curvature.
///
/// The result may leave invalid triangles (listed in [`ConeMetric::invalid_faces`], with
/// `max_residual = ∞`); it is never an error for the result to be approximate.
pub fn linear_scaling(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    spec: &ConeSpec,
) -> Result<ConeMetric, MetricError> {
    spec.validate(mesh)?;
    check_triangles(mesh, lengths)?;
    let setup = Setup::new(mesh, spec);
    let scheme = VertexScaling { lengths, energy: false };
    let start = evaluate(&scheme, mesh, &setup, vec![0.0; mesh.num_vertices()]);
    let u = Hessian::new(mesh, &setup)?.step(&start, &setup)?;
    let state = evaluate(&scheme, mesh, &setup, u);
    let residual = if state.invalid.is_empty() { state.max_free_residual(&setup) } else { f64::INFINITY };
    let record = IterationRecord { iteration: 1, max_residual: residual, energy: f64::NAN, step: 1.0 };
    Ok(finish(mesh, &setup, state, 1, vec![record], Method::LinearScaling))
}
