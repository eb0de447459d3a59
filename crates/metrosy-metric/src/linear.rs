//! Linear curvature-prescribed scaling (Ben-Chen, Gotsman, Bunin 2008, "conformal flattening by
//! curvature prescription and metric scaling"): one cotan-Laplacian solve `L u = K̂ − K` with the
//! Laplacian of the input, then `ℓ̃_ij = e^{(u_i+u_j)/2} ℓ_ij`.
//!
//! It is exactly the first Newton step of [`crate::vertex_scaling`] without flips from `u = 0`
//! (same gauge, same Hessian), without the line search: an approximation that reports the
//! residual it leaves, and the faces it breaks, if any.

use crate::cetm::VertexScaling;
use crate::delaunay::IntrinsicTriangulation;
use crate::error::MetricError;
use crate::finish::on_input;
use crate::metric::{ConeMetric, Convergence, IterationRecord, Method};
use crate::newton::{Solve, newton_step};
use crate::setup::Setup;
use crate::spec::ConeSpec;
use metrosy_mesh::intrinsic::check_triangles;
use metrosy_mesh::{EdgeData, HalfedgeMesh};

/// Linear scaling of `lengths` towards the spec's curvature.
///
/// The result may leave invalid triangles (listed in [`ConeMetric::invalid_faces`], with
/// `max_residual = ∞`); it is never an error for the result to be approximate
/// ([`Convergence::SingleStep`]).
pub fn linear_scaling(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    spec: &ConeSpec,
) -> Result<ConeMetric, MetricError> {
    spec.validate(mesh)?;
    check_triangles(mesh, lengths)?;
    let setup = Setup::new(mesh, spec);
    let solve =
        Solve { tri: IntrinsicTriangulation::new(mesh, lengths), model: VertexScaling { energy: false }, flips: false };
    let start = solve.evaluate(&setup, vec![0.0; mesh.num_vertices()]);
    let u = newton_step(&solve, &start, &setup)?;
    let state = solve.evaluate(&setup, u);
    let residual = if state.invalid.is_empty() { state.max_free_residual(&setup) } else { f64::INFINITY };
    let round_off = state.round_off(&setup).all;
    let mut metric = on_input(mesh, &setup, state, Method::LinearScaling);
    metric.iterations = 1;
    metric.convergence = Convergence::SingleStep;
    metric.history =
        vec![IterationRecord { iteration: 1, max_residual: residual, energy: f64::NAN, step: 1.0, round_off }];
    Ok(metric)
}
