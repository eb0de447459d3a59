//! Spreading what one vertex cannot carry over the smallest ball of vertex rings around it
//! (DESIGN §2 "what one vertex can carry", §3.4a forced vertices).
//!
//! With principal matching every jump is below π/N, so a vertex of valence d whose demand
//! `|2πk/N − K(v)|` reaches `d·π/N` cannot have index k/N. Its k is then distributed as whole
//! numbers over the vertices of a ball of rings around it, each within what its own ring can
//! turn, summing to k: a large index becomes a cluster of smaller ones, and a forced regular
//! vertex (k = 0) a zero-sum cluster. Every vertex keeps an explicit target, so the compensation
//! meets them all and the field is exact away from the balls.

use metrosy_mesh::{HalfedgeMesh, VertexData, VertexId};
use std::f64::consts::TAU;

/// What one vertex could not carry, spread over a ball; or a cluster that the 3D re-solve formed
/// around a group-forced vertex set (see `ForcedVertex::group`), merged with any ball it touches.
#[derive(Clone, Debug, PartialEq)]
pub struct SpreadBall {
    /// The vertex whose demand exceeded its ring (for a cluster of the re-solve, the first vertex
    /// a unit of k was moved from).
    pub vertex: VertexId,
    /// The k prescribed there (0 for a forced regular vertex), plus any prescribed singularity
    /// the ball swallowed.
    pub k: i32,
    /// Number of rings of the ball (0 for a cluster formed by the re-solve alone).
    pub rings: usize,
    /// The vertices of the ball and the k given to each (summing to `k`).
    pub distribution: Vec<(VertexId, i32)>,
}

/// The whole-number range of k a vertex can carry: `|2πk/N − K| < load · valence · π/N`.
fn range(defect: f64, valence: usize, n: f64, load: f64) -> (i64, i64) {
    let reach = load * valence as f64 * std::f64::consts::PI / n;
    let lo = (n * (defect - reach) / TAU).floor() as i64 + 1;
    let hi = (n * (defect + reach) / TAU).ceil() as i64 - 1;
    (lo, hi)
}

/// Distributes `k` over `members` within their ranges, closest to each one's natural index
/// `N K/2π`; `None` when the ranges cannot sum to `k`.
fn distribute(
    members: &[VertexId],
    ring: &[usize],
    k: i64,
    defects: &VertexData<f64>,
    valence: impl Fn(VertexId) -> usize,
    n: f64,
    load: f64,
) -> Option<Vec<(VertexId, i32)>> {
    let ranges: Vec<(i64, i64)> = members.iter().map(|&v| range(defects[v], valence(v), n, load)).collect();
    if ranges.iter().any(|r| r.0 > r.1) {
        return None;
    }
    let (lo, hi): (i64, i64) = ranges.iter().fold((0, 0), |a, r| (a.0 + r.0, a.1 + r.1));
    if k < lo || k > hi {
        return None;
    }
    let natural: Vec<f64> = members.iter().map(|&v| n * defects[v] / TAU).collect();
    let mut ks: Vec<i64> = natural.iter().zip(&ranges).map(|(x, r)| (x.round() as i64).clamp(r.0, r.1)).collect();
    let mut sum: i64 = ks.iter().sum();
    // One unit at a time to the innermost ring that can take it (the centre first, so that it
    // carries all its own ring can), within a ring to the vertex that ends up least far from its
    // natural index relative to its reach, so that a ring's load stays even.
    while sum != k {
        let step = (k - sum).signum();
        let best = (0..members.len()).filter(|&i| (ranges[i].0..=ranges[i].1).contains(&(ks[i] + step))).min_by(
            |&a, &b| {
                let cost =
                    |i: usize| ((ks[i] + step) as f64 - natural[i]).abs() / (ranges[i].1 - ranges[i].0 + 1) as f64;
                ring[a].cmp(&ring[b]).then(cost(a).total_cmp(&cost(b))).then(a.cmp(&b))
            },
        )?;
        ks[best] += step;
        sum += step;
    }
    Some(members.iter().zip(ks).map(|(&v, k)| (v, k as i32)).collect())
}

/// The metric and bounds a spread works with.
#[derive(Clone, Copy)]
pub(crate) struct SpreadLimits<'a> {
    /// Angle defects in the embedding.
    pub(crate) defects: &'a VertexData<f64>,
    /// N.
    pub(crate) n: u32,
    /// Share of a ring's turning a vertex may be given.
    pub(crate) load: f64,
    /// Most rings.
    pub(crate) max_rings: usize,
}

/// The smallest ball (at most `max_rings` rings) around `v`, avoiding `taken` vertices and the
/// boundary, over which `k` can be distributed; `None` if there is none.
pub(crate) fn spread(
    mesh: &HalfedgeMesh,
    v: VertexId,
    k: i32,
    limits: &SpreadLimits<'_>,
    taken: &[bool],
) -> Option<SpreadBall> {
    let SpreadLimits { defects, n, load, max_rings } = *limits;
    let mut inside = vec![false; mesh.num_vertices()];
    inside[v.index()] = true;
    let mut members = vec![v];
    let mut ring = vec![0usize];
    let mut frontier = vec![v];
    for rings in 1..=max_rings {
        let mut next = Vec::new();
        for &u in &frontier {
            for w in mesh.vertex_neighbors(u) {
                if !inside[w.index()] && !taken[w.index()] && mesh.is_interior_vertex(w) {
                    inside[w.index()] = true;
                    members.push(w);
                    ring.push(rings);
                    next.push(w);
                }
            }
        }
        if next.is_empty() {
            return None;
        }
        frontier = next;
        // What the whole ball turns must cross the edges leaving it, each under the limit.
        let leaving: usize =
            members.iter().map(|&u| mesh.vertex_neighbors(u).filter(|w| !inside[w.index()]).count()).sum();
        let demand = (TAU * f64::from(k) / f64::from(n) - members.iter().map(|&u| defects[u]).sum::<f64>()).abs();
        if demand >= load * leaving as f64 * std::f64::consts::PI / f64::from(n) {
            continue;
        }
        if let Some(distribution) =
            distribute(&members, &ring, i64::from(k), defects, |u| mesh.valence(u), f64::from(n), load)
        {
            return Some(SpreadBall { vertex: v, k, rings, distribution });
        }
    }
    None
}

/// Distributes `k` over exactly these vertices (used when a ball swallowed other prescribed
/// singularities and its total changed).
pub(crate) fn spread_exact(
    mesh: &HalfedgeMesh,
    members: &[VertexId],
    k: i32,
    defects: &VertexData<f64>,
    n: u32,
    load: f64,
) -> Option<Vec<(VertexId, i32)>> {
    // The members come in ring order from the ball they were taken from; their rings are lost, so
    // the one at the front (the ball's centre) goes first and the others after it alike.
    let ring: Vec<usize> = (0..members.len()).map(|i| usize::from(i > 0)).collect();
    distribute(members, &ring, i64::from(k), defects, |u| mesh.valence(u), f64::from(n), load)
}
