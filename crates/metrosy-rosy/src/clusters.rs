//! Group-forced vertex sets (DESIGN §3.4a): where the exact repair ([`crate::repair`]) proves
//! that no ω fits the bound, a closed dual curve encloses a vertex set S whose demand
//! `|Σ_S (2πk/N − K)|` is more than its crossing edges can carry. The set is then given index:
//! whole units of 2π/N are moved across the curve, each from an inside vertex to the outside
//! vertex of one crossing edge (adding the unit to that edge's ω keeps every vertex sum met),
//! until the curve can carry the rest. The vertices that moved form zero-sum (or, around a
//! spread singularity, k-sum) clusters; the repair is tried again until it succeeds.

use crate::repair::{RepairFailure, repair};
use metrosy_mesh::{EdgeId, HalfedgeId, HalfedgeMesh, VertexData, VertexId};
use std::f64::consts::TAU;

/// A set that the bound forced to carry index: the vertices inside a closed dual curve and what
/// they demand.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ForcedSet {
    /// The vertices enclosed (the smaller side); empty for a curve that does not separate.
    pub(crate) vertices: Vec<VertexId>,
    /// The flux across the curve before units were moved (`Σ_S (2πk/N − K)` up to sign for a
    /// separating curve).
    pub(crate) demand: f64,
    /// Edges crossing the curve.
    pub(crate) crossing: usize,
    /// What they can carry under the bound, `crossing · bound`.
    pub(crate) capacity: f64,
    /// The unit moves `(from, to, 1)`: k one less at `from`, one more at `to`.
    pub(crate) moves: Vec<(VertexId, VertexId, i32)>,
}

/// The bound and the effort of [`resolve`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct ResolveLimits {
    /// N.
    pub(crate) n: u32,
    /// Every |ω_e| is brought to at most this.
    pub(crate) bound: f64,
    /// Most forced curves resolved before giving up.
    pub(crate) max_sets: usize,
}

/// Repairs `omega` (per edge, canonical halfedges) for the vertex `targets`, moving units of k
/// across curves that cannot carry their demand. `k` and `targets` are updated with the moves;
/// edges with `on_loop` (crossed by a loop with a prescribed sum) are moved along only when
/// nothing else crosses the curve.
/// Returns the forced sets, or `None` when a curve could not be resolved (a non-separating curve,
/// or `max_sets` exhausted).
pub(crate) fn resolve(
    mesh: &HalfedgeMesh,
    omega: &mut [f64],
    targets: &mut VertexData<Option<f64>>,
    k: &mut VertexData<i32>,
    on_loop: &[bool],
    limits: &ResolveLimits,
) -> Option<Vec<ForcedSet>> {
    let ResolveLimits { n, bound, max_sets } = *limits;
    let caps = vec![bound; mesh.num_edges()];
    let unit = TAU / f64::from(n);
    let mut sets = Vec::new();
    loop {
        let mut trial = omega.to_vec();
        // Boundary alignment is not kept here: the design measures it afterwards.
        match repair(mesh, &mut trial, &caps, &[]) {
            Ok(_) => {
                omega.copy_from_slice(&trial);
                return Some(sets);
            }
            Err(RepairFailure::Budget) => return None,
            Err(RepairFailure::Infeasible(cut)) => {
                if sets.len() >= max_sets {
                    return None;
                }
                // The curve crosses `cut` (each halfedge in the face it leaves) and must carry a
                // flux F = Σ ω(h) < −(crossing)·bound: units are moved along crossing halfedges,
                // tail to head, each adding one unit to F, until F is well within the bound.
                let edges: Vec<EdgeId> = cut.iter().map(|&h| mesh.edge(h)).collect();
                let flux: f64 = cut.iter().map(|&h| value(mesh, omega, h)).sum();
                let capacity = cut.len() as f64 * bound;
                let s = if flux < 0.0 { 1 } else { -1 };
                let mut units = 1;
                while (flux + f64::from(s * units) * unit).abs() >= 0.9 * capacity
                    && f64::from(units) * unit <= flux.abs()
                {
                    units += 1;
                }
                // Crossing halfedges oriented so that a move along them adds to |F|'s deficit side.
                let candidates: Vec<HalfedgeId> = cut
                    .iter()
                    .map(|&h| if s > 0 { h } else { mesh.twin(h) })
                    .filter(|&h| targets[mesh.tail(h)].is_some() && targets[mesh.head(h)].is_some())
                    .collect();
                // Edges that a designed loop crosses keep their ω, so that no turning number moves.
                let free: Vec<HalfedgeId> =
                    candidates.iter().copied().filter(|&h| !on_loop[mesh.edge(h).index()]).collect();
                let candidates = if free.is_empty() { candidates } else { free };
                if candidates.is_empty() {
                    return None;
                }
                let load = |t: f64, v: VertexId| t.abs() / (mesh.valence(v) as f64 * bound);
                let mut moves = Vec::new();
                for _ in 0..units {
                    // The crossing halfedge whose two ends stay least loaded after the move.
                    let (_, h) = candidates
                        .iter()
                        .map(|&h| {
                            let (a, b) = (mesh.tail(h), mesh.head(h));
                            let ta = targets[a].unwrap_or(0.0) - unit;
                            let tb = targets[b].unwrap_or(0.0) + unit;
                            (load(ta, a).max(load(tb, b)), h)
                        })
                        .min_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)))?;
                    let (a, b) = (mesh.tail(h), mesh.head(h));
                    k[a] -= 1;
                    k[b] += 1;
                    targets[a] = targets[a].map(|t| t - unit);
                    targets[b] = targets[b].map(|t| t + unit);
                    let e = mesh.edge(h);
                    omega[e.index()] += if mesh.edge_halfedge(e) == h { unit } else { -unit };
                    moves.push((a, b, 1));
                }
                let vertices = enclose(mesh, &edges).unwrap_or_default();
                sets.push(ForcedSet { vertices, demand: flux, crossing: cut.len(), capacity, moves });
            }
        }
    }
}

/// ω on a halfedge from its per-edge value (on canonical halfedges).
pub(crate) fn value(mesh: &HalfedgeMesh, omega: &[f64], h: HalfedgeId) -> f64 {
    let e = mesh.edge(h);
    if mesh.edge_halfedge(e) == h { omega[e.index()] } else { -omega[e.index()] }
}

/// The vertices on the smaller side of the curve crossing `cut`; `None` when it does not
/// separate its component.
pub(crate) fn enclose(mesh: &HalfedgeMesh, cut: &[EdgeId]) -> Option<Vec<VertexId>> {
    let mut blocked = vec![false; mesh.num_edges()];
    for &e in cut {
        blocked[e.index()] = true;
    }
    let [start, _] = mesh.edge_vertices(*cut.first()?);
    // Components of the curve's mesh component without the cut edges, from the cut's ends.
    let mut label = vec![usize::MAX; mesh.num_vertices()];
    let mut sides: Vec<Vec<VertexId>> = Vec::new();
    let mut seeds = vec![start];
    for &e in cut {
        let [a, b] = mesh.edge_vertices(e);
        seeds.push(a);
        seeds.push(b);
    }
    for seed in seeds {
        if label[seed.index()] != usize::MAX {
            continue;
        }
        let id = sides.len();
        label[seed.index()] = id;
        let mut side = vec![seed];
        let mut i = 0;
        while i < side.len() {
            let u = side[i];
            i += 1;
            for h in mesh.outgoing(u) {
                let w = mesh.head(h);
                if !blocked[mesh.edge(h).index()] && label[w.index()] == usize::MAX {
                    label[w.index()] = id;
                    side.push(w);
                }
            }
        }
        sides.push(side);
    }
    if sides.len() < 2 {
        return None;
    }
    let largest = (0..sides.len()).max_by_key(|&i| (sides[i].len(), std::cmp::Reverse(i)))?;
    let mut set: Vec<VertexId> =
        sides.into_iter().enumerate().filter(|(i, _)| *i != largest).flat_map(|(_, s)| s).collect();
    set.sort_unstable();
    Some(set)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::MetricView;
    use crate::compensation::{compensation, vertex_targets};
    use metrosy_mesh::shapes;

    /// An index no ring can carry (5/4 at one vertex of an icosphere): units move off it until
    /// every |ω| fits, each vertex sum meets the moved k, and the total k is kept.
    #[test]
    fn a_forced_vertex_is_resolved_into_a_cluster() {
        let mesh = shapes::icosphere(2);
        let view = MetricView::of_embedding(&mesh).unwrap();
        let n = 4;
        let sings: Vec<_> = [(VertexId(0), 5)].into_iter().chain((1..4).map(|v| (VertexId(v * 20), 1))).collect();
        let mut targets = vertex_targets(&mesh, &view, n, &sings).unwrap();
        let mut omega: Vec<f64> = {
            let c = compensation(&mesh, &targets, &[]).unwrap();
            mesh.edges().map(|e| c.omega[mesh.edge_halfedge(e)]).collect()
        };
        let mut k = mesh.vertex_data(0);
        for &(v, kv) in &sings {
            k[v] = kv;
        }
        let bound = 0.9 * std::f64::consts::PI / f64::from(n);
        let on_loop = vec![false; mesh.num_edges()];
        let limits = ResolveLimits { n, bound, max_sets: 50 };
        let sets = resolve(&mesh, &mut omega, &mut targets, &mut k, &on_loop, &limits).expect("resolved");
        assert!(!sets.is_empty() && sets.iter().all(|s| !s.moves.is_empty() && s.demand.abs() >= s.capacity));
        assert!(sets[0].vertices.contains(&VertexId(0)), "the first curve encloses the forced vertex");
        assert_eq!(k.as_slice().iter().sum::<i32>(), 8);
        assert!(k[VertexId(0)] < 5);
        for w in &omega {
            assert!(w.abs() <= bound + 1e-9);
        }
        for v in mesh.vertices() {
            let t = TAU * f64::from(k[v]) / f64::from(n) - view.defects()[v];
            assert!((targets[v].unwrap() - t).abs() < 1e-9);
            let s: f64 = mesh
                .incoming(v)
                .map(|h| {
                    let e = mesh.edge(h);
                    if mesh.edge_halfedge(e) == h { omega[e.index()] } else { -omega[e.index()] }
                })
                .sum();
            assert!((s - t).abs() < 1e-9, "{v}: {s} vs {t}");
        }
    }
}
