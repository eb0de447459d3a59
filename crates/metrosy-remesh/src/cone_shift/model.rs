//! The linear model of the handle loops' rotations as functions of where the cones are.
//!
//! Under vertex scaling `ℓ̃_ij = e^{(u_i + u_j)/2} ℓ_ij` a loop's rotation `hol(γ) = Σ ρ(h)` is a
//! sum of corner angles with integer coefficients, so its differential is `g_γ · du`, with the
//! corner angles' differentials `∂θ_p/∂u_q = ½ cot θ_r` (q ≠ p, r the third corner) and
//! `∂θ_p/∂u_p = −½ (cot θ_q + cot θ_r)`. The angle defects move by `dK = L du` (the cotan
//! Laplacian), so a change `dK̂` of the target curvatures moves the rotation by
//! `g_γ · L⁻¹ dK̂ = s_γ · dK̂`, `s_γ = L⁻¹ g_γ`: moving a cone of curvature κ from `a` to `b` turns
//! the loop by `κ (s_γ(b) − s_γ(a))`. In the smooth setting the flat cone metric's conformal
//! factor solves a linear equation (`Δu = K − K̂`), so the model is exact there up to
//! discretization; `s_γ` is a discrete harmonic function with a unit jump across the loop
//! (moving a cone across the loop turns it by κ, invisible modulo a lattice rotation) — the
//! rotations are the cones' Abel–Jacobi sum.

use metrosy_holonomy::DualLoop;
use metrosy_mesh::{EdgeData, GeometryError, HalfedgeData, HalfedgeId, HalfedgeMesh, VertexId, intrinsic};
use metrosy_sparse::{SolverError, SpdSolver};

/// Per loop, `s_γ` at every vertex (module docs).
#[derive(Clone, Debug)]
pub(super) struct LoopModel {
    pub(super) sensitivity: Vec<Vec<f64>>,
}

/// Why the model could not be built.
#[derive(Debug)]
pub(super) enum ModelError {
    Geometry(GeometryError),
    Solver(SolverError),
}

impl LoopModel {
    /// The model linearized at the metric `lengths` (one factorization, one solve per loop).
    /// Negative cotan weights would make `L` indefinite; they are floored at a small positive
    /// value as for the low-distortion cones (the measured rotations correct the model).
    pub(super) fn new(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>, loops: &[DualLoop]) -> Result<Self, ModelError> {
        let angles = intrinsic::corner_angles(mesh, lengths).map_err(ModelError::Geometry)?;
        let weights = intrinsic::floored_cotan_weights(mesh, &angles, 1e-3);
        let solver = SpdSolver::laplacian(mesh, &weights, &[0]).map_err(ModelError::Solver)?;
        let gradients: Vec<Vec<f64>> = loops.iter().map(|l| rotation_gradient(mesh, &angles, l)).collect();
        let rhs: Vec<&[f64]> = gradients.iter().map(Vec::as_slice).collect();
        let sensitivity = solver.solve_many(&rhs).map_err(ModelError::Solver)?;
        Ok(Self { sensitivity })
    }

    /// The turn of every loop when a cone of curvature `kappa` moves from `a` to `b`.
    pub(super) fn turn(&self, kappa: f64, a: VertexId, b: VertexId) -> impl Iterator<Item = f64> + '_ {
        self.sensitivity.iter().map(move |s| kappa * (s[b.index()] - s[a.index()]))
    }
}

/// `∂ hol(γ) / ∂u` at the metric whose corner angles are `angles` (module docs).
pub(super) fn rotation_gradient(mesh: &HalfedgeMesh, angles: &HalfedgeData<f64>, dual_loop: &DualLoop) -> Vec<f64> {
    let mut g = vec![0.0; mesh.num_vertices()];
    // hol = Σ_h (φ(twin h) + π − φ(h)), and per face [h0, h1, h2]: φ(h0) = 0,
    // φ(h1) = π − θ(h1), φ(h2) = θ(h0) − π (`intrinsic::edge_angles`).
    let mut add_phi = |x: HalfedgeId, sign: f64| {
        let Some(f) = mesh.face(x) else { return };
        let [h0, h1, h2] = mesh.face_halfedges(f);
        if x == h1 {
            add_corner(mesh, angles, h1, -sign, &mut g);
        } else if x == h2 {
            add_corner(mesh, angles, h0, sign, &mut g);
        }
    };
    for &h in dual_loop.halfedges() {
        add_phi(mesh.twin(h), 1.0);
        add_phi(h, -1.0);
    }
    g
}

/// Adds `sign · ∂θ/∂u` of the corner at `tail(c)` in `face(c)` to `g`.
fn add_corner(mesh: &HalfedgeMesh, angles: &HalfedgeData<f64>, c: HalfedgeId, sign: f64, g: &mut [f64]) {
    let (p, q, r) = (mesh.tail(c), mesh.head(c), mesh.tail(mesh.prev(c)));
    let half_cot_q = 0.5 / angles[mesh.next(c)].tan();
    let half_cot_r = 0.5 / angles[mesh.prev(c)].tan();
    g[q.index()] += sign * half_cot_r;
    g[r.index()] += sign * half_cot_q;
    g[p.index()] -= sign * (half_cot_q + half_cot_r);
}

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy_holonomy::{BasisOptions, Connection, HomologyBasis, holonomy};
    use metrosy_mesh::shapes;

    /// The gradient is the rotation's derivative: a small conformal change turns every handle
    /// loop by `g · du` to second order (checked against the connection's own holonomy).
    #[test]
    fn the_gradient_is_the_derivative_of_the_rotation() {
        let mesh = shapes::torus(3.0, 1.0, 24, 12);
        let lengths = mesh.edge_lengths();
        let basis = HomologyBasis::new(&mesh, &lengths, &BasisOptions::default()).unwrap();
        let angles = intrinsic::corner_angles(&mesh, &lengths).unwrap();
        let du: Vec<f64> = (0..mesh.num_vertices()).map(|i| ((i * 7919 % 997) as f64 / 997.0 - 0.5) * 1e-4).collect();
        let scaled = intrinsic::scale_conformally(&mesh, &lengths, &du).unwrap();
        let (before, after) =
            (Connection::from_lengths(&mesh, &lengths).unwrap(), Connection::from_lengths(&mesh, &scaled).unwrap());
        let mut checked = 0;
        for generator in basis.handles() {
            let l = &generator.dual_loop;
            let g = rotation_gradient(&mesh, &angles, l);
            let predicted: f64 = g.iter().zip(&du).map(|(a, b)| a * b).sum();
            let measured = holonomy(&after, l).unwrap() - holonomy(&before, l).unwrap();
            assert!(measured.abs() > 1e-7, "the test's change must turn the loop: {measured:e}");
            assert!(
                (predicted - measured).abs() <= 1e-3 * measured.abs(),
                "predicted {predicted:e}, measured {measured:e}"
            );
            checked += 1;
        }
        assert_eq!(checked, 2);
    }
}
