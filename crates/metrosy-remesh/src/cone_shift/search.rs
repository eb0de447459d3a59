//! The greedy search over cone moves: each move takes one cone to a vertex of its disc (within
//! the allowed distance of where it started) and is the one that most lowers the cost
//! `Σ r_γ² + DEFECT_WEIGHT · Σ_v (K_v − K̂_v)²` — the loops' rotations off the lattice (each
//! reduced into `(−q/2, q/2]`, `q = 2π/N`) as the linear model predicts them, and the curvature
//! the cones leave without a cone.

use super::model::LoopModel;
use metrosy_mesh::{HalfedgeMesh, VertexId};

/// `x` reduced modulo `q` into `(−q/2, q/2]`.
pub(super) fn off_lattice(x: f64, q: f64) -> f64 {
    let r = x - q * (x / q).round();
    if r <= -0.5 * q { r + q } else { r }
}

/// What a search runs on: the mesh, its angle defects (one per vertex), the lattice angle
/// `q`, the tolerance and the largest number of moves.
#[derive(Clone, Copy)]
pub(super) struct Search<'a> {
    pub(super) mesh: &'a HalfedgeMesh,
    pub(super) defects: &'a [f64],
    pub(super) q: f64,
    pub(super) tolerance: f64,
    pub(super) max_moves: usize,
}

/// One cone of the search.
pub(super) struct Cone {
    /// Curvature κ.
    pub(super) kappa: f64,
    /// Where it is now.
    pub(super) at: VertexId,
    /// The vertices it may go to (within the radius of where it started), with their distances.
    pub(super) disc: Vec<(VertexId, f64)>,
}

/// The weight of the curvature left without a cone, `Σ_v (K_v − K̂_v)²` (angle defects `K`,
/// target curvatures `K̂`), against `Σ r²`: moving a cone of π/2 off a vertex of defect 1.15
/// (fertility_9k's tip) costs as much as a loop 0.19 rad off the lattice; on a fine mesh, where
/// no vertex carries much curvature, it hardly matters.
const DEFECT_WEIGHT: f64 = 0.01;

/// The search's outcome: the predicted residuals and the moves made.
pub(super) struct Moves {
    pub(super) residuals: Vec<f64>,
    pub(super) count: usize,
}

/// Greedy moves from `residuals` (measured), at most `max_moves`, until the predicted largest
/// residual is at most `tolerance` or no move lowers the cost. A cone never goes onto another cone
/// or next to one (two cones one edge apart are what the quantization folds).
pub(super) fn greedy(search: &Search<'_>, model: &LoopModel, cones: &mut [Cone], residuals: &[f64]) -> Moves {
    let Search { mesh, defects, q, tolerance, max_moves } = *search;
    let mut r = residuals.to_vec();
    // How many cones' closed 1-rings contain each vertex.
    let mut near = vec![0u32; mesh.num_vertices()];
    let ring = |v: VertexId| std::iter::once(v).chain(mesh.outgoing(v).map(|h| mesh.head(h)));
    for c in cones.iter() {
        for w in ring(c.at) {
            near[w.index()] += 1;
        }
    }
    let cost = |r: &[f64]| r.iter().map(|x| x * x).sum::<f64>();
    let mut count = 0;
    let mut penalty = 0.0;
    let mut trial = vec![0.0; r.len()];
    while count < max_moves && r.iter().any(|x| x.abs() > tolerance) {
        let now = cost(&r) + penalty;
        let mut best: Option<(usize, VertexId, f64)> = None;
        for (j, c) in cones.iter().enumerate() {
            let own: Vec<VertexId> = ring(c.at).collect();
            for &(b, _) in &c.disc {
                if b == c.at || near[b.index()] > u32::from(own.contains(&b)) {
                    continue;
                }
                for ((t, x), d) in trial.iter_mut().zip(&r).zip(model.turn(c.kappa, c.at, b)) {
                    *t = off_lattice(x + d, q);
                }
                // Σ_v (K_v − K̂_v)² changes by 2κ (K_a − K_b): a cone leaving the vertex whose
                // own curvature it carries (a sharp tip) leaves that curvature without a cone.
                let value = cost(&trial) + DEFECT_WEIGHT * 2.0 * c.kappa * (defects[c.at.index()] - defects[b.index()]);
                let value = value + penalty;
                if value < best.map_or(now - 1e-9 * now.abs(), |b| b.2) {
                    best = Some((j, b, value));
                }
            }
        }
        let Some((j, b, _)) = best else { break };
        let c = &cones[j];
        penalty += DEFECT_WEIGHT * 2.0 * c.kappa * (defects[c.at.index()] - defects[b.index()]);
        for (x, d) in r.iter_mut().zip(model.turn(cones[j].kappa, cones[j].at, b).collect::<Vec<_>>()) {
            *x = off_lattice(*x + d, q);
        }
        for w in ring(cones[j].at) {
            near[w.index()] -= 1;
        }
        cones[j].at = b;
        for w in ring(b) {
            near[w.index()] += 1;
        }
        count += 1;
    }
    Moves { residuals: r, count }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn off_lattice_is_half_open() {
        let q = FRAC_PI_2;
        assert!((off_lattice(q / 2.0, q) - q / 2.0).abs() < 1e-15);
        assert!((off_lattice(-q / 2.0, q) - q / 2.0).abs() < 1e-15);
        assert!((off_lattice(3.0 * q + 0.1, q) - 0.1).abs() < 1e-12);
        assert!((off_lattice(-5.0 * q - 0.2, q) + 0.2).abs() < 1e-12);
    }
}
