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

use metrosy_mesh::{FaceId, HalfedgeId, HalfedgeMesh};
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
/// edge e has `|ω_e| ≤ bound[e]`; boundary edges are left alone. The faces in `tied` share one
/// potential (their relative rotation is prescribed: boundary alignment), which may make the
/// problem infeasible. Returns the number of relaxations.
pub(crate) fn repair(
    mesh: &HalfedgeMesh,
    omega: &mut [f64],
    bound: &[f64],
    tied: &[FaceId],
) -> Result<usize, RepairFailure> {
    let nf = mesh.num_faces();
    // Node of every face: tied faces are one node (the first of them).
    let mut node: Vec<usize> = (0..nf).collect();
    if let Some(first) = tied.first() {
        for f in tied {
            node[f.index()] = first.index();
        }
    }
    // Arcs of the constraint graph, in CSR by tail face.
    let mut degree = vec![0usize; nf + 1];
    let mut arcs: Vec<(usize, usize, f64, usize)> = Vec::new();
    for e in mesh.edges() {
        if mesh.is_boundary_edge(e) {
            continue;
        }
        let h = mesh.edge_halfedge(e);
        let (Some(a), Some(b)) = (mesh.face(h), mesh.face(mesh.twin(h))) else { continue };
        let (a, b, w, c) = (node[a.index()], node[b.index()], omega[e.index()], bound[e.index()]);
        if a == b {
            // Within one node nothing moves: the edge must already fit.
            if w.abs() > c {
                return Err(RepairFailure::Infeasible(vec![h]));
            }
            continue;
        }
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
            omega[e.index()] += dist[node[a.index()]] - dist[node[b.index()]];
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::MetricView;
    use crate::compensation::{compensation, vertex_targets};
    use metrosy_mesh::{VertexId, shapes};
    use proptest::prelude::*;

    fn per_edge(mesh: &HalfedgeMesh, omega: &metrosy_mesh::HalfedgeData<f64>) -> Vec<f64> {
        mesh.edges().map(|e| omega[mesh.edge_halfedge(e)]).collect()
    }

    fn sum(mesh: &HalfedgeMesh, omega: &[f64], hs: impl Iterator<Item = HalfedgeId>) -> f64 {
        hs.map(|h| {
            let e = mesh.edge(h);
            if mesh.edge_halfedge(e) == h { omega[e.index()] } else { -omega[e.index()] }
        })
        .sum()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        /// A feasible ω buried under a large dual potential is brought back under the bound with
        /// every vertex sum and every loop sum (here: the dual loops around each vertex and a
        /// torus' two generators through the face cycles) unchanged.
        #[test]
        fn feasible_problems_are_repaired(seed in 0u64..1000, scale in 0.1f64..3.0) {
            let mesh = shapes::torus(2.0, 0.7, 12, 8);
            let view = MetricView::of_embedding(&mesh).unwrap();
            let sings = [(VertexId(5), 1), (VertexId(50), -1)];
            let targets = vertex_targets(&mesh, &view, 4, &sings).unwrap();
            let fit = per_edge(&mesh, &compensation(&mesh, &targets, &[]).unwrap().omega);
            let bound = 1.01 * fit.iter().fold(0.0f64, |a, w| a.max(w.abs()));
            // A deterministic pseudo-random face potential.
            let p: Vec<f64> = (0..mesh.num_faces())
                .map(|f| {
                    let x = (f as u64 + 1).wrapping_mul(6364136223846793005).wrapping_add(seed.wrapping_mul(1442695040888963407));
                    scale * ((x >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
                })
                .collect();
            let mut omega: Vec<f64> = mesh
                .edges()
                .map(|e| {
                    let h = mesh.edge_halfedge(e);
                    let (a, b) = (mesh.face(h).unwrap().index(), mesh.face(mesh.twin(h)).unwrap().index());
                    fit[e.index()] + p[a] - p[b]
                })
                .collect();
            let before = omega.clone();
            repair(&mesh, &mut omega, &vec![bound; mesh.num_edges()], &[]).unwrap();
            for w in &omega {
                prop_assert!(w.abs() <= bound + 1e-9, "{} > {}", w, bound);
            }
            for v in mesh.vertices() {
                let (s0, s1) = (sum(&mesh, &before, mesh.incoming(v)), sum(&mesh, &omega, mesh.incoming(v)));
                prop_assert!((s0 - s1).abs() < 1e-9);
            }
            // Both generators of the torus grid (two triangles per quad, as in shapes::torus).
            let (nu, nv) = (12usize, 8usize);
            let a = |i: usize, j: usize| 3 * 2 * ((i % nu) * nv + j % nv) as u32;
            let meridian: Vec<HalfedgeId> =
                (0..nv).flat_map(|j| [HalfedgeId(a(0, j) + 2), HalfedgeId(a(0, j) + 3 + 1)]).collect();
            let longitude: Vec<HalfedgeId> = (0..nu).flat_map(|i| [HalfedgeId(a(i, 0) + 3), HalfedgeId(a(i, 0) + 1)]).collect();
            for l in [meridian, longitude] {
                crate::index::check_loop(&mesh, &l).unwrap();
                let (s0, s1) = (sum(&mesh, &before, l.iter().copied()), sum(&mesh, &omega, l.iter().copied()));
                prop_assert!((s0 - s1).abs() < 1e-9);
            }
        }
    }

    /// A vertex asked to turn more than its ring can carry: the repair fails with a closed dual
    /// curve around it whose flux certifies that no ω fits.
    #[test]
    fn infeasible_problems_give_a_certificate() {
        let mesh = shapes::icosphere(2);
        let view = MetricView::of_embedding(&mesh).unwrap();
        let n = 4;
        let sings: Vec<_> = [(VertexId(0), 5)].into_iter().chain((1..4).map(|v| (VertexId(v * 20), 1))).collect();
        let targets = vertex_targets(&mesh, &view, n, &sings).unwrap();
        let mut omega = per_edge(&mesh, &compensation(&mesh, &targets, &[]).unwrap().omega);
        let bound = 0.9 * std::f64::consts::PI / f64::from(n);
        let Err(RepairFailure::Infeasible(cut)) = repair(&mesh, &mut omega, &vec![bound; mesh.num_edges()], &[]) else {
            panic!("a vertex of valence {} cannot turn 5·π/2", mesh.valence(VertexId(0)));
        };
        assert!(sum(&mesh, &omega, cut.iter().copied()) < -(cut.len() as f64) * bound);
        for i in 0..cut.len() {
            let prev = cut[(i + cut.len() - 1) % cut.len()];
            assert_eq!(mesh.face(mesh.twin(cut[i])), mesh.face(prev), "not a closed dual curve");
        }
    }
}
