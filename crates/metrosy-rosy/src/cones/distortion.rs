//! Low-distortion cones (Ben-Chen, Gotsman, Bunin 2008, greedy): the flat metric with cones at
//! the vertices chosen so far is the linear scaling `L u = −K` with `u = 0` at the cones (the
//! cotan Laplacian `L`, angle defects `K`); the next cone goes where `|u|` — the log of the
//! length scaling, the distortion — is largest, until it is at most the bound. The cones'
//! curvatures `K̂_c = K_c + (L u)_c` (they sum to 2πχ) are then rounded to multiples of 2π/N with
//! Gauss–Bonnet kept exactly.

use super::ConeError;
use crate::metric_view::MetricView;
use metrosy_mesh::{EdgeData, SurfaceMesh, VertexId, intrinsic};
use metrosy_sparse::{LaplacianPattern, SpdSolver};
use std::f64::consts::TAU;

/// The cones `(v, k)` (curvature `2πk/N`), in vertex order, and the largest |u| left.
pub(crate) fn low_distortion(
    mesh: &SurfaceMesh,
    view: &MetricView,
    n: u32,
    max_log_scale: f64,
    max_cones: usize,
) -> Result<(Vec<(VertexId, i32)>, f64), ConeError> {
    let angles = intrinsic::corner_angles(mesh, view.lengths())?;
    // Negative cotan weights (non-Delaunay edges) would make L indefinite; for choosing where the
    // distortion is, a small positive floor is as good and keeps the solve definite.
    let w = intrinsic::cotan_weights(mesh, &angles);
    let mean = w.iter().map(|(_, x)| x.abs()).sum::<f64>() / w.len().max(1) as f64;
    let weights: EdgeData<f64> = w.iter().map(|(_, &x)| x.max(1e-3 * mean)).collect();
    let mut pattern = LaplacianPattern::new(mesh);
    pattern.fill(&weights);
    let defects = view.defects();
    let interior: Vec<VertexId> = mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)).collect();
    let Some(&first) = interior.iter().max_by(|a, b| defects[**a].abs().total_cmp(&defects[**b].abs())) else {
        return Ok((Vec::new(), 0.0));
    };
    // Boundary vertices are free (natural boundary): only interior vertices become cones.
    let mut cones = vec![first];
    let mut is_cone = mesh.vertex_data(false);
    is_cone[first] = true;
    let rhs: Vec<f64> = mesh.vertices().map(|v| if mesh.is_interior_vertex(v) { -defects[v] } else { 0.0 }).collect();
    let (u, worst) = loop {
        let pinned: Vec<usize> = cones.iter().map(|c| c.index()).collect();
        let mut solver = SpdSolver::new(pattern.matrix().symbolic(), &pinned).map_err(|_| ConeError::Factorization)?;
        solver.factorize_values(pattern.values()).map_err(|_| ConeError::Factorization)?;
        let u = solver.solve(&rhs).map_err(|_| ConeError::Factorization)?;
        let next = interior
            .iter()
            .copied()
            .filter(|&v| !is_cone[v])
            .max_by(|a, b| u[a.index()].abs().total_cmp(&u[b.index()].abs()));
        let worst = next.map_or(0.0, |v| u[v.index()].abs());
        match next {
            Some(v) if worst > max_log_scale && cones.len() < max_cones => {
                is_cone[v] = true;
                cones.push(v);
            }
            _ => break (u, worst),
        }
    };
    // K̂_c = K_c + (L u)_c at the cones.
    let mut lu = mesh.vertex_data(0.0);
    for e in mesh.edges() {
        let h = mesh.edge_halfedge(e);
        let (i, j) = (mesh.tail(h), mesh.head(h));
        let d = weights[e] * (u[i.index()] - u[j.index()]);
        lu[i] += d;
        lu[j] -= d;
    }
    let unit = TAU / f64::from(n);
    let mut rounded: Vec<(VertexId, i32, f64)> = cones
        .iter()
        .map(|&c| {
            let x = (defects[c] + lu[c]) / unit;
            (c, x.round() as i32, x - x.round())
        })
        .collect();
    // Gauss–Bonnet exactly on a closed surface: Σ k = N χ, moving the cones whose rounding left
    // the most behind.
    if mesh.boundary_loops().is_empty() {
        let want = i64::from(n) * mesh.euler_characteristic();
        let mut have: i64 = rounded.iter().map(|r| i64::from(r.1)).sum();
        while have != want {
            let up = want > have;
            let pick = rounded
                .iter_mut()
                .max_by(|a, b| if up { a.2.total_cmp(&b.2) } else { b.2.total_cmp(&a.2) })
                .expect("at least one cone");
            pick.1 += if up { 1 } else { -1 };
            pick.2 -= if up { 1.0 } else { -1.0 };
            have += if up { 1 } else { -1 };
        }
    }
    let mut out: Vec<(VertexId, i32)> = rounded.into_iter().filter(|r| r.1 != 0).map(|r| (r.0, r.1)).collect();
    out.sort();
    Ok((out, worst))
}
