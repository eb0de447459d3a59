//! The globally smoothest N-RoSy field of a surface (Knöppel, Crane, Pinkall, Schröder 2013,
//! "Globally optimal direction fields"), face-based: the N-th power `z_f = e^{iNθ_f}` of the
//! field as one complex number per face, the least eigenvector of the connection Laplacian
//! `E(z) = Σ_e w_e |z_g − e^{iNρ_e} z_f|²` against the face areas, found by inverse iteration on
//! one sparse factorization (the 2F × 2F real form of the Hermitian matrix).
//!
//! Aligned to curvature ([`CurvatureAlignment`], the paper's §6 "with curvature alignment"): the
//! power field `q_f = a_f e^{iNφ_f}` of the principal directions `φ_f` on the most anisotropic
//! faces (`a_f` the anisotropy `|κ₁ − κ₂|` over the largest, 0 elsewhere) pulls the field by
//! solving `(A − t λ₀ M) z = M q` on the same pattern (λ₀ the smoothest field's eigenvalue,
//! `t` the smoothness): t → 1 is the smoothest field, smaller t follows the curvature more.

use super::{ConeError, CurvatureAlignment};
use crate::energy::dirichlet_weights;
use crate::field::RosyField;
use crate::metric_view::MetricView;
use metrosy_mesh::{FaceData, FaceId, SurfaceMesh, intrinsic};
use metrosy_sparse::SpdSolver;

/// Inverse iterations at most, and when to stop: the change of the normalized iterate.
const MAX_ITERATIONS: usize = 60;
const CONVERGED: f64 = 1e-10;

/// The smoothest N-RoSy field of `mesh` in its embedding (aligned to curvature by `alignment`),
/// with its Rayleigh quotient (the energy `E(z)/|z|²_M` of the power field, 0 only where a
/// parallel field exists).
pub(crate) fn smoothest_field(
    mesh: &SurfaceMesh,
    view: &MetricView,
    n: u32,
    alignment: Option<&CurvatureAlignment>,
) -> Result<(RosyField, f64), ConeError> {
    let faces = mesh.num_faces();
    let weights = dirichlet_weights(mesh, view.lengths())?;
    let areas = intrinsic::face_areas(mesh, view.lengths())?;
    // Per face, its neighbours across interior edges with the edge's weight and transport.
    let mut nbrs: Vec<Vec<(usize, f64, f64)>> = vec![Vec::new(); faces];
    for e in mesh.edges() {
        let h = mesh.edge_halfedge(e);
        if let (Some(f), Some(g)) = (mesh.face(h), mesh.opposite_face(h)) {
            let rho = f64::from(n) * view.connection().angle(h);
            nbrs[f.index()].push((g.index(), weights[e], rho));
            nbrs[g.index()].push((f.index(), weights[e], -rho));
        }
    }
    // The pattern: 2×2 blocks for every face and each neighbour, both triangles.
    let mut col_ptr = vec![0usize];
    let mut row_idx = Vec::new();
    let mut values = Vec::new();
    let trace: f64 = nbrs.iter().flatten().map(|&(_, w, _)| w).sum();
    let total_area: f64 = areas.iter().map(|(_, a)| a).sum();
    // A shift far below the smallest positive eigenvalue keeps the matrix definite where a
    // parallel field exists (the flat torus), and changes nothing else measurably.
    let shift = 1e-9 * trace / total_area.max(f64::MIN_POSITIVE);
    // Where each column's diagonal entry sits in `values` (for the aligned solve's shift).
    let mut diagonal = Vec::with_capacity(2 * faces);
    for f in 0..faces {
        let mut block: Vec<(usize, f64, f64)> = nbrs[f].clone();
        block.sort_by_key(|b| b.0);
        let diag: f64 = nbrs[f].iter().map(|b| b.1).sum::<f64>() + shift * areas[FaceId::new(f)];
        for comp in 0..2 {
            // Rows in increasing order: the neighbours' blocks and the face's own, merged.
            let mut entries: Vec<(usize, f64)> = Vec::with_capacity(2 * block.len() + 2);
            entries.push((2 * f, if comp == 0 { diag } else { 0.0 }));
            entries.push((2 * f + 1, if comp == 1 { diag } else { 0.0 }));
            for &(g, w, rho) in &block {
                // z_g − r z_f with r = e^{iρ}: column (a_f, b_f) of rows (a_g, b_g) is
                // [[−w c, w s], [−w s, −w c]].
                let (s, c) = rho.sin_cos();
                let (upper, lower) = if comp == 0 { (-w * c, -w * s) } else { (w * s, -w * c) };
                entries.push((2 * g, upper));
                entries.push((2 * g + 1, lower));
            }
            entries.sort_by_key(|e| e.0);
            for (r, v) in entries {
                if r == 2 * f + comp {
                    diagonal.push(values.len());
                }
                row_idx.push(r);
                values.push(v);
            }
            col_ptr.push(row_idx.len());
        }
    }
    let mut solver = SpdSolver::from_columns(2 * faces, col_ptr, row_idx, &[]).map_err(|_| ConeError::Factorization)?;
    solver.factorize_values(&values).map_err(|_| ConeError::Factorization)?;
    let mass = |x: &[f64]| -> f64 {
        (0..faces).map(|f| areas[FaceId::new(f)] * (x[2 * f].powi(2) + x[2 * f + 1].powi(2))).sum()
    };
    // Start from a field of one direction per face frame: generic, not orthogonal to the answer.
    let mut x: Vec<f64> =
        (0..faces).flat_map(|f| [1.0 + 0.1 * (f as f64).sin(), 0.3 * (f as f64 * 0.7).cos()]).collect();
    let norm = mass(&x).sqrt();
    x.iter_mut().for_each(|v| *v /= norm);
    for _ in 0..MAX_ITERATIONS {
        let rhs: Vec<f64> = (0..2 * faces).map(|i| areas[FaceId::new(i / 2)] * x[i]).collect();
        let mut y = solver.solve(&rhs).map_err(|_| ConeError::Factorization)?;
        let norm = mass(&y).sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(ConeError::Factorization);
        }
        y.iter_mut().for_each(|v| *v /= norm);
        // The eigenvector is defined up to a phase: compare up to sign of the overlap.
        let overlap: f64 = (0..2 * faces).map(|i| areas[FaceId::new(i / 2)] * x[i] * y[i]).sum();
        let change = (2.0 - 2.0 * overlap.abs()).max(0.0).sqrt();
        x = y;
        if change < CONVERGED {
            break;
        }
    }
    if let Some(a) = alignment {
        let lambda = rayleigh(&nbrs, &x);
        if let Some(q) = curvature_power(mesh, n, a.fraction) {
            // A − t λ₀ M stays definite for t < 1 (λ₀ is the least eigenvalue).
            let mut shifted = values.clone();
            for (i, &p) in diagonal.iter().enumerate() {
                shifted[p] -= a.smoothness * lambda * areas[FaceId::new(i / 2)];
            }
            solver.factorize_values(&shifted).map_err(|_| ConeError::Factorization)?;
            let rhs: Vec<f64> = (0..2 * faces).map(|i| areas[FaceId::new(i / 2)] * q[i]).collect();
            let mut y = solver.solve(&rhs).map_err(|_| ConeError::Factorization)?;
            let norm = mass(&y).sqrt();
            if !(norm.is_finite() && norm > 0.0) {
                return Err(ConeError::Factorization);
            }
            y.iter_mut().for_each(|v| *v /= norm);
            x = y;
        }
    }
    let energy = rayleigh(&nbrs, &x);
    let angles: FaceData<f64> = (0..faces).map(|f| x[2 * f + 1].atan2(x[2 * f]) / f64::from(n)).collect();
    Ok((RosyField::new(n, angles)?, energy))
}

/// `E(z)` of the power field `x` (two reals per face), its Rayleigh quotient when `|x|_M = 1`.
fn rayleigh(nbrs: &[Vec<(usize, f64, f64)>], x: &[f64]) -> f64 {
    let mut energy = 0.0;
    for (f, list) in nbrs.iter().enumerate() {
        for &(g, w, rho) in list {
            let (s, c) = rho.sin_cos();
            let (af, bf) = (x[2 * f], x[2 * f + 1]);
            let (ag, bg) = (x[2 * g], x[2 * g + 1]);
            energy += 0.5 * w * ((ag - (c * af - s * bf)).powi(2) + (bg - (s * af + c * bf)).powi(2));
        }
    }
    energy
}

/// The principal directions' N-th power `a_f e^{iNφ_f}` on the `fraction` most anisotropic
/// faces (two reals per face, `a_f` over the largest anisotropy), or `None` where no face has
/// any. N is even (a principal direction is a line: φ and φ + π give the same power).
fn curvature_power(mesh: &SurfaceMesh, n: u32, fraction: f64) -> Option<Vec<f64>> {
    let d = metrosy_mesh::curvature::principal_directions(mesh);
    let mut order: Vec<FaceId> = mesh.faces().filter(|&f| d.anisotropy[f] > 0.0).collect();
    order.sort_by(|a, b| d.anisotropy[*b].total_cmp(&d.anisotropy[*a]));
    let keep = ((fraction * mesh.num_faces() as f64).ceil() as usize).min(order.len());
    let largest = order.first().map(|&f| d.anisotropy[f])?;
    let mut q = vec![0.0; 2 * mesh.num_faces()];
    for &f in &order[..keep] {
        let (s, c) = (f64::from(n) * d.angle[f]).sin_cos();
        let a = d.anisotropy[f] / largest;
        q[2 * f.index()] = a * c;
        q[2 * f.index() + 1] = a * s;
    }
    Some(q)
}
