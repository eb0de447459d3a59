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
//! The line search tests Armijo's condition on `E` while the predicted decrease is above the
//! rounding error of `E` (a sum over all faces); closer to the solution, where energy
//! differences drown in rounding, it tests sufficient decrease of the residual norm instead.
//! Every trial step keeps all triangles valid; when the triangle inequality keeps cutting the
//! step short (the minimiser lies where some triangle degenerates), the solver stops with
//! [`MetricError::DegenerateTriangles`] naming the blocking faces: such targets need intrinsic
//! Delaunay edge flips, which are not implemented yet.

use crate::error::MetricError;
use crate::lobachevsky::lobachevsky;
use crate::metric::{ConeMetric, IterationRecord, Method};
use crate::newton::{Scheme, Setup, newton};
use crate::options::{Flips, NewtonOptions};
use crate::spec::ConeSpec;
use metrosy_mesh::intrinsic::{check_triangles, triangle_area};
use metrosy_mesh::{EdgeData, HalfedgeMesh};
use std::f64::consts::FRAC_PI_2;

/// The vertex-scaling scheme on input lengths `ℓ`.
pub(crate) struct VertexScaling<'a> {
    pub lengths: &'a EdgeData<f64>,
    /// Whether to compute the energy (its Lobachevsky terms dominate a face pass; linear
    /// scaling does not need them).
    pub energy: bool,
}

impl Scheme for VertexScaling<'_> {
    const METHOD: Method = Method::VertexScaling;
    const HAS_ENERGY: bool = true;

    fn lengths(&self, mesh: &HalfedgeMesh, u: &[f64], out: &mut EdgeData<f64>) {
        for e in mesh.edges() {
            let [i, j] = mesh.edge_vertices(e);
            out[e] = (0.5 * (u[i.index()] + u[j.index()])).exp() * self.lengths[e];
        }
    }

    fn face(&self, _: [usize; 3], _: [f64; 3], l: [f64; 3], opposite: [f64; 3]) -> ([f64; 3], f64) {
        face_terms(l, l.map(|x| 2.0 * x.ln()), opposite, self.energy)
    }
}

/// A valid triangle's cotan weights `½ cot α_k` (per side `k`) and energy term, from its lengths
/// `l`, log-lengths `λ̃ = 2 log l` and opposite angles.
pub(crate) fn face_terms(l: [f64; 3], log_l: [f64; 3], opposite: [f64; 3], with_energy: bool) -> ([f64; 3], f64) {
    let mut energy = 0.0;
    let mut w = [0.0; 3];
    // ½ cot α_k = (ℓ_i² + ℓ_j² − ℓ_k²) / (8 A): no trigonometry for the weights.
    let sq = l.map(|x| x * x);
    let inv_8a = triangle_area(l[0], l[1], l[2]).map_or(f64::NAN, |a| 0.125 / a);
    for k in 0..3 {
        w[k] = (sq[(k + 1) % 3] + sq[(k + 2) % 3] - sq[k]) * inv_8a;
        if with_energy {
            energy += (opposite[k] - FRAC_PI_2) * log_l[k] + 2.0 * lobachevsky(opposite[k]);
        }
    }
    (w, if with_energy { energy } else { f64::NAN })
}

/// Exact vertex scaling: the metric conformal to `lengths` (by vertex scaling) whose curvature
/// is the spec's, to `options.tolerance`.
///
/// Fails with [`MetricError::DegenerateTriangles`] when the line search finds no step that keeps
/// every triangle valid (the target needs intrinsic edge flips), and with
/// [`MetricError::NotConverged`] (carrying the last metric) at the iteration limit.
pub fn vertex_scaling(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    spec: &ConeSpec,
    options: &NewtonOptions,
) -> Result<ConeMetric, MetricError> {
    vertex_scaling_with_progress(mesh, lengths, spec, options, |_| {})
}

/// [`vertex_scaling`], calling `progress` with the initial state and after every Newton step.
pub fn vertex_scaling_with_progress(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    spec: &ConeSpec,
    options: &NewtonOptions,
    mut progress: impl FnMut(&IterationRecord),
) -> Result<ConeMetric, MetricError> {
    spec.validate(mesh)?;
    check_triangles(mesh, lengths)?;
    let setup = Setup::new(mesh, spec);
    match options.flips {
        Flips::None => newton(&VertexScaling { lengths, energy: true }, mesh, &setup, options, &mut progress),
        Flips::Delaunay => crate::delaunay::vertex_scaling_with_flips(mesh, lengths, &setup, options, &mut progress),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::newton::evaluate;
    use crate::newton::tests::{closed_setup, hessian_error, pseudo_random};
    use metrosy_mesh::shapes;

    #[test]
    fn hessian_is_the_cotan_laplacian_of_the_current_metric() {
        let mesh = shapes::icosphere(2);
        let lengths = mesh.edge_lengths();
        let (_, setup) = closed_setup(&mesh);
        let scheme = VertexScaling { lengths: &lengths, energy: true };
        let n = mesh.num_vertices();
        let u = pseudo_random(n, 1, 0.2);
        let dir = pseudo_random(n, 2, 1.0);
        let err = hessian_error(&scheme, &mesh, &setup, &u, &dir);
        assert!(err < 1e-6, "relative error {err}");
    }

    #[test]
    fn energy_gradient_is_the_angle_sum_error() {
        let mesh = shapes::icosphere(1);
        let lengths = mesh.edge_lengths();
        let (_, setup) = closed_setup(&mesh);
        let scheme = VertexScaling { lengths: &lengths, energy: true };
        let n = mesh.num_vertices();
        let u = pseudo_random(n, 3, 0.3);
        let dir = pseudo_random(n, 4, 1.0);
        let h = 1e-5;
        let e = |s: f64| {
            let v: Vec<f64> = u.iter().zip(&dir).map(|(a, b)| a + s * b).collect();
            evaluate(&scheme, &mesh, &setup, v).energy
        };
        let fd = (e(h) - e(-h)) / (2.0 * h);
        let state = evaluate(&scheme, &mesh, &setup, u.clone());
        // ∂E/∂u_i = Θ̂_i − Θ_i at every vertex with a target (all of them on a closed mesh).
        let exact: f64 = (0..n).map(|i| (setup.target_angle[i] - state.angle_sum[i]) * dir[i]).sum();
        assert!((fd - exact).abs() < 1e-6 * (1.0 + exact.abs()), "fd {fd} exact {exact}");
    }
}
