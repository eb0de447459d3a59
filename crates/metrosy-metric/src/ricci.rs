//! Discrete Ricci flow with inversive-distance circle packings (Chow–Luo 2003; Jin, Kim, Luo,
//! Gu 2008; Yang, Guo, Luo, Hu, Gu 2009), solved by Newton's method.
//!
//! Every vertex carries a circle of radius `r_i = e^{u_i} γ_i`; an edge's length is that of two
//! circles at fixed inversive distance, `ℓ_ij² = r_i² + r_j² + 2 r_i r_j I_ij`, with
//! `I_ij = (ℓ_ij² − γ_i² − γ_j²) / (2 γ_i γ_j)` from the input lengths so that `u = 0` reproduces
//! them. The initial radii are `γ_i = ⅓ min_j ℓ_ij` (a third of the shortest incident edge):
//! neighbouring circles are then disjoint, `I_ij > 1`, the regime where inversive-distance
//! packings are locally rigid (Guo 2011) and the flow's Jacobian is positive definite.
//!
//! The Jacobian of the curvature is a Laplacian: `∂K_i/∂u_j = −w_ij`, `∂K_i/∂u_i = Σ_j w_ij`,
//! with the power-centre weights `w_ij = (d_ij^k + d_ij^l) / ℓ_ij`, `d_ij^k` the signed distance
//! from the power centre of triangle `ijk` (the point of equal power with respect to its three
//! circles) to edge `ij`. It is symmetric, so `K − K̂` is the gradient of the Ricci energy
//! `∫ Σ (K_i − K̂_i) du_i`, which has no closed form here: the line search is a backtracking on
//! the residual norm, accepting `‖r(u + tδ)‖₂ ≤ (1 − c t) ‖r(u)‖₂` (the Newton direction
//! decreases `‖r‖²` at rate `−2‖r‖²`, so this holds for small `t` whenever the Jacobian is
//! non-singular), and keeping every triangle valid.

use crate::error::MetricError;
use crate::metric::{ConeMetric, IterationRecord, Method};
use crate::newton::{Scheme, Setup, newton};
use crate::options::NewtonOptions;
use crate::spec::ConeSpec;
use metrosy_mesh::intrinsic::{check_triangles, triangle_area};
use metrosy_mesh::{EdgeData, HalfedgeMesh};

/// Initial radii and inversive distances of an inversive-distance circle packing that
/// reproduces given lengths at `u = 0`.
#[derive(Clone, Debug)]
pub(crate) struct InversiveDistance {
    pub gamma: Vec<f64>,
    pub inversive: EdgeData<f64>,
}

impl InversiveDistance {
    pub fn new(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Self {
        let mut gamma = vec![f64::INFINITY; mesh.num_vertices()];
        for e in mesh.edges() {
            for v in mesh.edge_vertices(e) {
                gamma[v.index()] = gamma[v.index()].min(lengths[e] / 3.0);
            }
        }
        for g in &mut gamma {
            if !g.is_finite() {
                *g = 1.0; // unreferenced: no edge uses it
            }
        }
        let inversive = mesh
            .edges()
            .map(|e| {
                let [i, j] = mesh.edge_vertices(e).map(|v| gamma[v.index()]);
                (lengths[e] * lengths[e] - i * i - j * j) / (2.0 * i * j)
            })
            .collect();
        Self { gamma, inversive }
    }
}

/// Signed distances from the power centre of a triangle to its three edges (positive inside),
/// for corners with radii `r` and lengths `l` (halfedge `k` runs from corner `k` to `k + 1`).
pub(crate) fn power_distances(r: [f64; 3], l: [f64; 3]) -> Option<[f64; 3]> {
    let area = triangle_area(l[0], l[1], l[2])?;
    // Lay out corner 0 at the origin, corner 1 on the x axis, corner 2 above it.
    let x2 = (l[0] * l[0] + l[2] * l[2] - l[1] * l[1]) / (2.0 * l[0]);
    let y2 = 2.0 * area / l[0];
    let p = [[0.0, 0.0], [l[0], 0.0], [x2, y2]];
    // Equal power: |c − p_i|² − r_i² is the same for all corners.
    let cx = (l[0] * l[0] - r[1] * r[1] + r[0] * r[0]) / (2.0 * l[0]);
    let cy = (0.5 * (x2 * x2 + y2 * y2 - r[2] * r[2] + r[0] * r[0]) - x2 * cx) / y2;
    let mut d = [0.0; 3];
    for k in 0..3 {
        let (a, b) = (p[k], p[(k + 1) % 3]);
        let cross = (b[0] - a[0]) * (cy - a[1]) - (b[1] - a[1]) * (cx - a[0]);
        d[k] = cross / l[k];
    }
    Some(d)
}

impl Scheme for InversiveDistance {
    const METHOD: Method = Method::RicciFlow;
    const HAS_ENERGY: bool = false;

    fn lengths(&self, mesh: &HalfedgeMesh, u: &[f64], out: &mut EdgeData<f64>) {
        for e in mesh.edges() {
            let [i, j] = mesh.edge_vertices(e).map(|v| v.index());
            let (ri, rj) = (u[i].exp() * self.gamma[i], u[j].exp() * self.gamma[j]);
            let sq = ri * ri + rj * rj + 2.0 * ri * rj * self.inversive[e];
            // A negative square is an invalid edge; NaN makes its faces invalid.
            out[e] = if sq > 0.0 { sq.sqrt() } else { f64::NAN };
        }
    }

    fn face(&self, v: [usize; 3], u: [f64; 3], l: [f64; 3], _: [f64; 3]) -> ([f64; 3], f64) {
        let r = [0, 1, 2].map(|k| u[k].exp() * self.gamma[v[k]]);
        let d = power_distances(r, l).unwrap_or([f64::NAN; 3]);
        ([d[0] / l[0], d[1] / l[1], d[2] / l[2]], f64::NAN)
    }
}

/// Discrete Ricci flow: the inversive-distance circle packing metric (same inversive distances
/// as the input) whose curvature is the spec's, to `options.tolerance`.
///
/// `ConeMetric::u` holds `log(r_i / γ_i)`. Errors as for [`crate::vertex_scaling`].
pub fn ricci_flow(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    spec: &ConeSpec,
    options: &NewtonOptions,
) -> Result<ConeMetric, MetricError> {
    ricci_flow_with_progress(mesh, lengths, spec, options, |_| {})
}

/// [`ricci_flow`], calling `progress` with the initial state and after every Newton step.
pub fn ricci_flow_with_progress(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    spec: &ConeSpec,
    options: &NewtonOptions,
    mut progress: impl FnMut(&IterationRecord),
) -> Result<ConeMetric, MetricError> {
    spec.validate(mesh)?;
    check_triangles(mesh, lengths)?;
    let setup = Setup::new(mesh, spec);
    newton(&InversiveDistance::new(mesh, lengths), mesh, &setup, options, &mut progress)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::newton::evaluate;
    use crate::newton::tests::{closed_setup, hessian_error, pseudo_random};
    use metrosy_mesh::shapes;

    #[test]
    fn zero_factor_reproduces_the_input() {
        let mesh = shapes::torus(3.0, 1.0, 16, 8);
        let lengths = mesh.edge_lengths();
        let (_, setup) = closed_setup(&mesh);
        let scheme = InversiveDistance::new(&mesh, &lengths);
        let state = evaluate(&scheme, &mesh, &setup, vec![0.0; mesh.num_vertices()]);
        for (e, &l) in lengths.iter() {
            assert!((state.lengths[e] - l).abs() <= 1e-12 * l);
        }
        assert!(scheme.inversive.as_slice().iter().all(|&i| i > 1.0));
    }

    #[test]
    fn power_distances_of_zero_radii_are_circumcentre_distances() {
        let l = [3.0, 4.0, 5.0];
        let d = power_distances([0.0; 3], l).unwrap();
        let a = metrosy_mesh::intrinsic::triangle_angles(l[0], l[1], l[2]).unwrap();
        for k in 0..3 {
            assert!((d[k] - 0.5 * l[k] / a[k].tan()).abs() < 1e-12, "{d:?}");
        }
    }

    #[test]
    fn hessian_is_the_power_centre_laplacian() {
        // dK_i/du_j = −w_ij and dK_i/du_i = Σ_j w_ij, checked by central differences.
        for (mesh, seed) in [(shapes::icosphere(2), 5), (shapes::torus(3.0, 1.2, 14, 9), 6)] {
            let lengths = mesh.edge_lengths();
            let (_, setup) = closed_setup(&mesh);
            let scheme = InversiveDistance::new(&mesh, &lengths);
            let n = mesh.num_vertices();
            let u = pseudo_random(n, seed, 0.2);
            let dir = pseudo_random(n, seed + 10, 1.0);
            let err = hessian_error(&scheme, &mesh, &setup, &u, &dir);
            assert!(err < 1e-6, "relative error {err}");
        }
    }
}
