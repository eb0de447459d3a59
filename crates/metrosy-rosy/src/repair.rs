//! The exact bounded re-solve behind [`crate::bounded_compensation`] (DESIGN §3.4a): where the
//! reweighting heuristic leaves edges over the bound, a dual potential is added that brings every
//! |ω_e| under it, or a proof that none exists.
//!
//! Adding `p_f` around every face f (on its three halfedges) changes no vertex sum and no sum
//! along a closed dual loop: each face around a vertex, or on a loop, gives its `p_f` once in and
//! once out. On a closed mesh these face potentials reach every ω with the same vertex and loop
//! sums, so the feasibility problem `|ω⁰_e + p_a − p_b| ≤ B_e` (a, b the faces of e) is the whole
//! problem, and it is a system of difference constraints: `p_b ≤ p_a + (B_e + ω⁰_e)` and
//! `p_a ≤ p_b + (B_e − ω⁰_e)`. Shortest paths on the dual graph with those arc lengths solve it
//! (Bellman–Ford, queue-based), starting from p = 0 so that only the neighbourhood of the
//! violating edges moves; a negative cycle of the dual graph is a closed dual curve whose
//! enclosed demand exceeds what its crossing edges can carry under the bound, and then no ω
//! exists.

use metrosy_mesh::{HalfedgeId, HalfedgeMesh};
use std::collections::VecDeque;

/// Why no dual potential fits.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum RepairFailure {
    /// A closed dual curve whose edges cannot carry the flux across it: the halfedges it crosses,
    /// each in the face the curve leaves, with `Σ ω(h) < −Σ bound`.
    Infeasible(Vec<HalfedgeId>),
    /// The relaxation budget ran out before a proof either way.
    Budget,
}

/// Adds a face potential to `omega` (per edge, on canonical halfedges) so that every interior
/// edge e has `|ω_e| ≤ bound[e]`; boundary edges are left alone. Returns the number of
/// relaxations.
pub(crate) fn repair(mesh: &HalfedgeMesh, omega: &mut [f64], bound: &[f64]) -> Result<usize, RepairFailure> {
    let nf = mesh.num_faces();
    // Arcs of the constraint graph, in CSR by tail face.
    let mut degree = vec![0usize; nf + 1];
    let mut arcs: Vec<(usize, usize, f64, usize)> = Vec::new();
    for e in mesh.edges() {
        if mesh.is_boundary_edge(e) {
            continue;
        }
        let h = mesh.edge_halfedge(e);
        let (Some(a), Some(b)) = (mesh.face(h), mesh.face(mesh.twin(h))) else { continue };
        if a == b {
            continue;
        }
        let (a, b, w, c) = (a.index(), b.index(), omega[e.index()], bound[e.index()]);
        arcs.push((a, b, c + w, h.index()));
        arcs.push((b, a, c - w, mesh.twin(h).index()));
    }
    for &(a, ..) in &arcs {
        degree[a + 1] += 1;
    }
    for i in 0..nf {
        degree[i + 1] += degree[i];
    }
    let mut fill = degree.clone();
    let mut adj = vec![(0usize, 0.0f64, 0usize); arcs.len()];
    for &(a, b, w, e) in &arcs {
        adj[fill[a]] = (b, w, e);
        fill[a] += 1;
    }
    let mut dist = vec![0.0f64; nf];
    let mut parent = vec![usize::MAX; nf];
    let mut parent_edge = vec![usize::MAX; nf];
    let mut queued = vec![false; nf];
    let mut queue = VecDeque::new();
    for &(a, _, w, _) in &arcs {
        if w < 0.0 && !queued[a] {
            queued[a] = true;
            queue.push_back(a);
        }
    }
    // Rounding must not keep improving a distance forever.
    let eps = 1e-12;
    let budget = 400 * nf + 1_000_000;
    let (mut relaxations, mut next_check) = (0usize, nf.max(16));
    while let Some(u) = queue.pop_front() {
        queued[u] = false;
        for &(v, w, e) in &adj[degree[u]..degree[u + 1]] {
            if dist[u] + w < dist[v] - eps {
                dist[v] = dist[u] + w;
                parent[v] = u;
                parent_edge[v] = e;
                relaxations += 1;
                if !queued[v] {
                    queued[v] = true;
                    queue.push_back(v);
                }
            }
        }
        if relaxations >= next_check {
            if let Some(cycle) = parent_cycle(&parent) {
                return Err(RepairFailure::Infeasible(
                    cycle.into_iter().map(|f| HalfedgeId::new(parent_edge[f])).collect(),
                ));
            }
            if relaxations > budget {
                return Err(RepairFailure::Budget);
            }
            next_check = relaxations + nf.max(16);
        }
    }
    for e in mesh.edges() {
        if mesh.is_boundary_edge(e) {
            continue;
        }
        let h = mesh.edge_halfedge(e);
        if let (Some(a), Some(b)) = (mesh.face(h), mesh.face(mesh.twin(h))) {
            omega[e.index()] += dist[a.index()] - dist[b.index()];
        }
    }
    Ok(relaxations)
}

/// A cycle of the parent pointers (a negative cycle of the constraint graph), if there is one.
fn parent_cycle(parent: &[usize]) -> Option<Vec<usize>> {
    // 0 unvisited, 1 on the current walk, 2 done.
    let mut state = vec![0u8; parent.len()];
    let mut walk = Vec::new();
    for start in 0..parent.len() {
        let mut u = start;
        walk.clear();
        while u != usize::MAX && state[u] == 0 {
            state[u] = 1;
            walk.push(u);
            u = parent[u];
        }
        if u != usize::MAX && state[u] == 1 {
            let at = walk.iter().position(|&x| x == u).unwrap_or(0);
            return Some(walk[at..].to_vec());
        }
        for &x in &walk {
            state[x] = 2;
        }
    }
    None
}
