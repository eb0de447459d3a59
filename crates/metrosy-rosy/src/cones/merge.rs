//! Merging opposite cones away: the candidate pairs, nearest first, and how many of them the
//! energy budget allows, found by bisection on the least-energy field of each trial (one
//! factorization of the compensation system serves every trial).

use super::ConeError;
use crate::compensation::{BoundOptions, CompensationError, Compensator, OpenConstraints, vertex_targets};
use crate::energy::dirichlet_weights;
use crate::metric_view::MetricView;
use metrosy_mesh::{EdgeData, SurfaceMesh, VertexId};
use std::collections::VecDeque;

/// Every pair `(v, k)`, `(u, −k)` of `cones` at most `rings` rings apart, as `(rings, v, u)`,
/// nearest first.
pub(super) fn opposite_pairs(
    mesh: &SurfaceMesh,
    cones: &[(VertexId, i32)],
    rings: usize,
) -> Vec<(usize, VertexId, VertexId)> {
    let mut k = mesh.vertex_data(0i32);
    for &(v, kv) in cones {
        k[v] = kv;
    }
    let mut pairs = Vec::new();
    if rings == 0 {
        return pairs;
    }
    let mut seen = mesh.vertex_data(usize::MAX);
    for (i, &(v, kv)) in cones.iter().enumerate() {
        if kv <= 0 {
            continue;
        }
        let mut queue = VecDeque::from([(v, 0usize)]);
        seen[v] = i;
        while let Some((u, d)) = queue.pop_front() {
            if u != v && k[u] == -kv {
                pairs.push((d, v, u));
            }
            if d < rings {
                for w in mesh.vertex_neighbors(u) {
                    if seen[w] != i {
                        seen[w] = i;
                        queue.push_back((w, d + 1));
                    }
                }
            }
        }
    }
    pairs.sort_unstable();
    pairs
}

/// `cones` without the first `m` disjoint pairs of `pairs`, and how many were merged.
fn without(
    mesh: &SurfaceMesh,
    cones: &[(VertexId, i32)],
    pairs: &[(usize, VertexId, VertexId)],
    m: usize,
) -> (Vec<(VertexId, i32)>, usize) {
    let mut k = mesh.vertex_data(0i32);
    for &(v, kv) in cones {
        k[v] = kv;
    }
    let mut merged = 0;
    for &(_, v, u) in pairs {
        if merged == m {
            break;
        }
        if k[v] != 0 && k[u] == -k[v] {
            k[v] = 0;
            k[u] = 0;
            merged += 1;
        }
    }
    (cones.iter().copied().filter(|&(v, _)| k[v] != 0).collect(), merged)
}

/// `cones` without every disjoint pair of `pairs` (nearest first), and how many were merged.
pub(super) fn without_all(
    mesh: &SurfaceMesh,
    cones: &[(VertexId, i32)],
    pairs: &[(usize, VertexId, VertexId)],
) -> (Vec<(VertexId, i32)>, usize) {
    without(mesh, cones, pairs, usize::MAX)
}

/// The most pairs (nearest first) whose merging keeps the least energy `Σ w_e ω_e²` of a field
/// with the remaining cones at most `budget` (and its jumps under the margin), by bisection; the
/// cones left and the pairs merged. With no merge within the budget, none.
pub(super) fn merge_within(
    mesh: &SurfaceMesh,
    view: &MetricView,
    n: u32,
    cones: &[(VertexId, i32)],
    pairs: &[(usize, VertexId, VertexId)],
    budget: f64,
) -> Result<(Vec<(VertexId, i32)>, usize), ConeError> {
    let disjoint = without(mesh, cones, pairs, usize::MAX).1;
    if disjoint == 0 {
        return Ok((cones.to_vec(), 0));
    }
    let weights = dirichlet_weights(mesh, view.lengths())?;
    let mut compensator = Compensator::new(mesh);
    // A trial may not turn an edge further than the jump margin, or than the unmerged cones do
    // if they already need more.
    let margin = 0.95 * std::f64::consts::PI / f64::from(n);
    let mut solve = |cones: &[(VertexId, i32)]| {
        least_energy(mesh, view, n, cones, &weights, &mut compensator).map_err(|_| ConeError::Factorization)
    };
    let limit = solve(cones)?.1.max(margin);
    let mut energy = |cones: &[(VertexId, i32)]| -> Result<f64, ConeError> {
        let (e, max) = solve(cones)?;
        Ok(if max > limit { f64::INFINITY } else { e })
    };
    let (mut lo, mut hi) = (0usize, disjoint);
    if energy(&without(mesh, cones, pairs, hi).0)? <= budget {
        lo = hi;
    }
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if energy(&without(mesh, cones, pairs, mid).0)? <= budget {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(without(mesh, cones, pairs, lo))
}

/// The least `Σ w_e ω_e²` of a compensation with these cones (loops free, no bound), and its
/// largest |ω| (a merge that needs more than the jump margin would cost the design a reweighted,
/// rougher field or a refinement).
fn least_energy(
    mesh: &SurfaceMesh,
    view: &MetricView,
    n: u32,
    cones: &[(VertexId, i32)],
    weights: &EdgeData<f64>,
    compensator: &mut Compensator<'_>,
) -> Result<(f64, f64), CompensationError> {
    let targets = vertex_targets(mesh, view, n, cones)?;
    // A bound no jump reaches: neither reweighting nor repair, the plain weighted least norm.
    let free = BoundOptions::for_order(n).with_bound(1e3).with_max_rounds(0);
    let c = compensator.smoothest_with(&targets, &[], &OpenConstraints::default(), weights, &free)?;
    let energy = mesh
        .edges()
        .map(|e| {
            let w = c.compensation.omega[mesh.edge_halfedge(e)];
            weights[e] * w * w
        })
        .sum();
    Ok((energy, c.compensation.max_abs))
}
