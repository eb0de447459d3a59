//! Group-forced vertex sets (DESIGN §3.4a): where the exact repair ([`crate::repair`]) proves
//! that no ω fits the bound, a closed dual curve encloses a vertex set S whose demand
//! `|Σ_S (2πk/N − K)|` is more than its crossing edges can carry. The set is then given index:
//! whole units of 2π/N are moved across the curve, each from an inside vertex to the outside
//! vertex of one crossing edge (adding the unit to that edge's ω keeps every vertex sum met),
//! until the curve can carry the rest. The vertices that moved form zero-sum (or, around a
//! spread singularity, k-sum) clusters; the repair is tried again until it succeeds.

use crate::repair::{RepairFailure, repair};
use metrosy_mesh::{EdgeId, HalfedgeMesh, VertexData, VertexId};
use std::f64::consts::TAU;

/// A set that the bound forced to carry index: the vertices inside a closed dual curve and what
/// they demand.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ForcedSet {
    /// The vertices enclosed (the smaller side).
    pub(crate) vertices: Vec<VertexId>,
    /// `Σ_S (2πk/N − K)` before units were moved.
    pub(crate) demand: f64,
    /// Edges crossing the curve.
    pub(crate) crossing: usize,
    /// The unit moves, `(from, to)`, each of +1 (or −1 when the demand is negative) in k.
    pub(crate) moves: Vec<(VertexId, VertexId, i32)>,
}

/// Repairs `omega` (per edge, canonical halfedges) for the vertex `targets`, moving units of k
/// across curves that cannot carry their demand. `k` and `targets` are updated with the moves.
/// Returns the forced sets, or `None` when a curve could not be resolved (a non-separating curve,
/// or `max_sets` exhausted).
pub(crate) fn resolve(
    mesh: &HalfedgeMesh,
    omega: &mut [f64],
    targets: &mut VertexData<Option<f64>>,
    k: &mut VertexData<i32>,
    n: u32,
    bound: f64,
    max_sets: usize,
) -> Option<Vec<ForcedSet>> {
    let caps = vec![bound; mesh.num_edges()];
    let unit = TAU / f64::from(n);
    let mut sets = Vec::new();
    loop {
        let mut trial = omega.to_vec();
        match repair(mesh, &mut trial, &caps) {
            Ok(_) => {
                omega.copy_from_slice(&trial);
                return Some(sets);
            }
            Err(RepairFailure::Budget) => return None,
            Err(RepairFailure::Infeasible(cut)) => {
                if sets.len() >= max_sets {
                    return None;
                }
                let set = enclose(mesh, &cut)?;
                let mut inside = vec![false; mesh.num_vertices()];
                for &v in &set {
                    inside[v.index()] = true;
                }
                let demand: f64 = set.iter().filter_map(|&v| targets[v]).sum();
                // Crossing edges, oriented from inside to outside.
                let crossing: Vec<(EdgeId, VertexId, VertexId)> = cut
                    .iter()
                    .filter_map(|&e| {
                        let [a, b] = mesh.edge_vertices(e);
                        match (inside[a.index()], inside[b.index()]) {
                            (true, false) => Some((e, a, b)),
                            (false, true) => Some((e, b, a)),
                            _ => None,
                        }
                    })
                    .filter(|&(_, a, b)| targets[a].is_some() && targets[b].is_some())
                    .collect();
                if crossing.is_empty() {
                    return None;
                }
                let capacity = crossing.len() as f64 * bound;
                // Units out of S: the fewest that bring the demand well within the capacity.
                let s = if demand > 0.0 { 1 } else { -1 };
                let mut units = 0;
                while (demand - f64::from(s * units) * unit).abs() >= 0.9 * capacity
                    && f64::from(units) * unit <= demand.abs() + unit
                {
                    units += 1;
                }
                let units = units.max(1);
                let mut moves = Vec::new();
                let load = |t: f64, v: VertexId| t.abs() / (mesh.valence(v) as f64 * bound);
                for _ in 0..units {
                    // The crossing edge whose two ends stay least loaded after the move.
                    let best = crossing
                        .iter()
                        .map(|&(e, a, b)| {
                            let ta = targets[a].unwrap_or(0.0) - f64::from(s) * unit;
                            let tb = targets[b].unwrap_or(0.0) + f64::from(s) * unit;
                            (load(ta, a).max(load(tb, b)), e, a, b)
                        })
                        .min_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)))?;
                    let (_, e, a, b) = best;
                    k[a] -= s;
                    k[b] += s;
                    targets[a] = targets[a].map(|t| t - f64::from(s) * unit);
                    targets[b] = targets[b].map(|t| t + f64::from(s) * unit);
                    // The canonical halfedge points into its head: one unit more into b.
                    let h = mesh.edge_halfedge(e);
                    let into_b = if mesh.head(h) == b { 1.0 } else { -1.0 };
                    omega[e.index()] += into_b * f64::from(s) * unit;
                    moves.push((a, b, s));
                }
                sets.push(ForcedSet { vertices: set, demand, crossing: crossing.len(), moves });
            }
        }
    }
}

/// The vertices on the smaller side of the curve crossing `cut`; `None` when it does not
/// separate its component.
fn enclose(mesh: &HalfedgeMesh, cut: &[EdgeId]) -> Option<Vec<VertexId>> {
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
