//! Exact vertex scaling (Springborn, Schröder, Pinkall 2008, "conformal equivalence of triangle
//! meshes"; the discrete Yamabe problem): `ℓ̃_ij = e^{(u_i+u_j)/2} ℓ_ij`, Newton on a convex energy.
//!
//! With `λ̃_ij = 2 log ℓ̃_ij = λ_ij + u_i + u_j`, the energy is
//! `E(u) = Σ_t [Σ_k α_k λ̃_k + 2 Σ_k Л(α_k) − (π/2) Σ_k λ̃_k] + Σ_i Θ̂_i u_i`
//! (sums over the three edges `k` of each triangle `t`, `α_k` the angle opposite edge `k`, `Л`
//! Milnor's Lobachevsky function, `Θ̂_i = 2π − K̂_i` the target angle sum). Because
//! `∂/∂λ̃_k (½Σ α λ̃ + Σ Л(α)) = α_k / 2`, its gradient is `∂E/∂u_i = Θ̂_i − Θ_i = K_i − K̂_i` and its
//! Hessian is the cotan Laplacian of the current metric, `w_ij = ½(cot α + cot β)`; `E` is
//! convex on the set of `u` where every triangle is valid, so Newton with a backtracking
//! line search on `E` converges wherever the solution keeps every triangle valid.
//!
//! The line search tests sufficient decrease of the residual norm (the default
//! [`crate::Merit::Residual`]: a trial then needs only the angles, not the energy's Lobachevsky
//! terms, and on the shared meshes it takes the steps the energy takes); an iteration where
//! that finds no step is searched again on `E` — Armijo's condition while the predicted decrease
//! is above the rounding error of `E` (a sum over all faces), the residual below it — which
//! [`crate::Merit::Energy`] does throughout.
//! Without flips ([`Flips::None`]) every trial step keeps all triangles of the input valid; when
//! the triangle inequality keeps cutting the step short (the minimiser lies where some triangle
//! degenerates), the solver stops with [`MetricError::DegenerateTriangles`] naming the blocking
//! faces. With flips ([`Flips::Delaunay`], the default) the triangulation is kept Delaunay for
//! the decorated surface at every trial `u` (Gillespie, Springborn, Crane 2021): Bobenko, Pinkall
//! and Springborn show the energy is then convex and C² on all of `ℝⁿ`, so Newton with a line
//! search converges for every Gauss–Bonnet-valid target; the metric is carried back to the
//! input triangulation ([`crate::IntrinsicTriangulation`]).

use crate::delaunay::{FlipKind, IntrinsicTriangulation, carry_back};
use crate::error::MetricError;
use crate::finish::on_input;
use crate::lobachevsky::lobachevsky;
use crate::metric::{ConeMetric, IterationRecord, Method};
use crate::newton::{Run, Solve, newton};
use crate::options::{Flips, NewtonOptions};
use crate::scheme::{FaceState, Model};
use crate::setup::Setup;
use crate::spec::ConeSpec;
use metrosy_mesh::intrinsic::check_triangles;
use metrosy_mesh::{EdgeData, HalfedgeMesh};
use std::f64::consts::FRAC_PI_2;

/// Delaunay test slack (relative): cocircular quads are left alone instead of flipped back and forth.
pub(crate) const DELAUNAY_TOLERANCE: f64 = 1e-12;

/// The vertex-scaling scheme: `ℓ̃_ij = e^{(λ_ij + u_i + u_j)/2}` on the triangulation's
/// coordinates `λ = 2 log ℓ`, Ptolemy flips.
pub(crate) struct VertexScaling {
    /// Whether the scheme offers its energy to the line search (linear scaling, one Newton
    /// step, does not need it).
    pub energy: bool,
}

impl Model for VertexScaling {
    fn has_energy(&self) -> bool {
        self.energy
    }

    fn edge(&self, tri: &IntrinsicTriangulation, e: usize, u: &[f64]) -> (f64, f64) {
        let log_l = tri.scaled_log_length(e, u);
        ((0.5 * log_l).exp(), log_l)
    }

    fn face(&self, face: &FaceState, with_energy: bool) -> ([f64; 3], f64) {
        face_terms(face.log_l, face.opposite, face.cot, with_energy)
    }

    fn flip(&self, tri: &IntrinsicTriangulation, e: usize, u: &[f64]) -> Option<f64> {
        (tri.delaunay_value(e, u) < -DELAUNAY_TOLERANCE).then(|| tri.flipped_coordinate(e, FlipKind::Ptolemy))
    }

    fn make_delaunay(&self, tri: &mut IntrinsicTriangulation, u: &[f64], max_flips: usize) -> Option<usize> {
        tri.make_delaunay_scaled(u, DELAUNAY_TOLERANCE, max_flips)
    }
}

/// A valid triangle's cotan weights `½ cot α_k` (per side `k`) and energy term, from its
/// log-lengths `λ̃ = 2 log l`, opposite angles and their cotangents.
pub(crate) fn face_terms(log_l: [f64; 3], opposite: [f64; 3], cot: [f64; 3], with_energy: bool) -> ([f64; 3], f64) {
    let w = cot.map(|c| 0.5 * c);
    if !with_energy {
        return (w, f64::NAN);
    }
    let energy = (0..3).map(|k| (opposite[k] - FRAC_PI_2) * log_l[k] + 2.0 * lobachevsky(opposite[k])).sum();
    (w, energy)
}

/// Exact vertex scaling: the metric conformal to `lengths` (by vertex scaling) whose curvature
/// is the spec's, to `options.tolerance`. [`cone_metric`](crate::cone_metric) with
/// [`Method::VertexScaling`] does the same and reports every Newton step.
///
/// A solve whose residual stalls within its round-off bound is converged
/// ([`crate::Convergence::RoundOff`]); one that stalls or reaches the iteration limit above it
/// returns its metric flagged [`crate::Convergence::Stalled`] when `max |K̂ − K| ≤`
/// [`crate::STALL_ACCEPTANCE`], and fails with [`MetricError::NotConverged`] (carrying the last
/// metric) otherwise. Without flips it fails with [`MetricError::DegenerateTriangles`] when the
/// line search finds no step that keeps every triangle valid (the target needs intrinsic edge
/// flips).
pub fn vertex_scaling(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    spec: &ConeSpec,
    options: &NewtonOptions,
) -> Result<ConeMetric, MetricError> {
    solve(mesh, lengths, spec, options, &mut |_| {})
}

/// [`vertex_scaling`], calling `progress` with the initial state and after every Newton step.
pub(crate) fn solve(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    spec: &ConeSpec,
    options: &NewtonOptions,
    progress: &mut dyn FnMut(&IterationRecord),
) -> Result<ConeMetric, MetricError> {
    spec.validate(mesh)?;
    check_triangles(mesh, lengths)?;
    let setup = Setup::new(mesh, spec);
    let mut tri = IntrinsicTriangulation::new(mesh, lengths);
    let flips = options.flips == Flips::Delaunay;
    if flips {
        // Start from the input metric's own intrinsic Delaunay triangulation (Euclidean flips keep
        // the metric); only there do its lengths define the decorated surface of the input
        // (Bobenko, Pinkall, Springborn 2015), which Ptolemy flips then keep.
        let cap = 100 * tri.num_edges() + 1000;
        let zeros = vec![0.0; mesh.num_vertices()];
        tri.make_delaunay(&zeros, FlipKind::Euclidean, DELAUNAY_TOLERANCE, cap)
            .ok_or(MetricError::FlipLimit { flips: cap })?;
    }
    let solve = Solve { tri, model: VertexScaling { energy: true }, flips };
    let Run { solve, state, record } = newton(solve, &setup, options, progress)?;
    let metric = if flips {
        carry_back(mesh, &setup, solve.tri, state, Method::VertexScaling)?
    } else {
        on_input(mesh, &setup, state, Method::VertexScaling)
    };
    record.conclude(metric)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::newton::tests::{closed_setup, hessian_error, pseudo_random};
    use crate::scheme::evaluate;
    use metrosy_mesh::shapes;

    #[test]
    fn hessian_is_the_cotan_laplacian_of_the_current_metric() {
        let mesh = shapes::icosphere(2);
        let (_, setup) = closed_setup(&mesh);
        let scheme = VertexScaling { energy: true };
        let n = mesh.num_vertices();
        let u = pseudo_random(n, 1, 0.2);
        let dir = pseudo_random(n, 2, 1.0);
        let err = hessian_error(&scheme, &mesh, &setup, &u, &dir);
        assert!(err < 1e-6, "relative error {err}");
    }

    #[test]
    fn energy_gradient_is_the_angle_sum_error() {
        let mesh = shapes::icosphere(1);
        let tri = IntrinsicTriangulation::new(&mesh, &mesh.edge_lengths());
        let (_, setup) = closed_setup(&mesh);
        let scheme = VertexScaling { energy: true };
        let n = mesh.num_vertices();
        let u = pseudo_random(n, 3, 0.3);
        let dir = pseudo_random(n, 4, 1.0);
        let h = 1e-5;
        let e = |s: f64| {
            let v: Vec<f64> = u.iter().zip(&dir).map(|(a, b)| a + s * b).collect();
            evaluate(&scheme, &tri, &setup, v).energy
        };
        let fd = (e(h) - e(-h)) / (2.0 * h);
        let state = evaluate(&scheme, &tri, &setup, u.clone());
        // ∂E/∂u_i = Θ̂_i − Θ_i at every vertex with a target (all of them on a closed mesh).
        let exact: f64 = (0..n).map(|i| (setup.target_angle[i] - state.angle_sum[i]) * dir[i]).sum();
        assert!((fd - exact).abs() < 1e-6 * (1.0 + exact.abs()), "fd {fd} exact {exact}");
    }
}
