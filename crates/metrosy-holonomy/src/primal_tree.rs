//! The shortest-path primal spanning tree of tree-cotree, with every boundary loop contracted to
//! a point (as if each hole were capped by a cone over a virtual vertex).

use metrosy_mesh::dijkstra::HeapEntry;
use metrosy_mesh::{EdgeData, HalfedgeMesh, VertexData, VertexId};
use std::collections::BinaryHeap;

/// A spanning forest of the referenced vertices (one tree per component).
pub(crate) struct PrimalTree {
    /// Whether each edge is a tree edge.
    pub in_tree: EdgeData<bool>,
    /// Distance from the root of the vertex's component along the tree.
    pub distance: VertexData<f64>,
}

/// Dijkstra from `roots` (the first unsettled one of each component is used), weights
/// `lengths` (positive, checked by the caller). When the search first reaches a boundary loop,
/// the whole loop is settled at that distance and all its edges but one join the tree: the tree
/// then restricts to a path on every boundary loop, which is what lets every hole be treated as
/// one virtual vertex.
pub(crate) fn shortest_path_tree(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    roots: impl IntoIterator<Item = VertexId>,
) -> PrimalTree {
    let nv = mesh.num_vertices();
    let mut in_tree = mesh.edge_data(false);
    let mut distance = mesh.vertex_data(f64::INFINITY);
    let mut settled = vec![false; nv];
    // The tree edge through which each vertex was last improved.
    let mut via = vec![u32::MAX; nv];
    let mut heap = BinaryHeap::new();
    let mut loop_done = vec![false; mesh.num_boundary_halfedges()];
    let base = 3 * mesh.num_faces();
    let mut newly = Vec::new();
    for root in roots.into_iter().chain(mesh.vertices()) {
        if settled[root.index()] || !mesh.is_referenced(root) {
            continue;
        }
        distance[root] = 0.0;
        heap.push(HeapEntry { distance: 0.0, vertex: root });
        while let Some(HeapEntry { distance: d, vertex: v }) = heap.pop() {
            if settled[v.index()] || d > distance[v] {
                continue;
            }
            newly.clear();
            settled[v.index()] = true;
            if via[v.index()] != u32::MAX {
                in_tree[metrosy_mesh::EdgeId(via[v.index()])] = true;
            }
            newly.push(v);
            if mesh.is_boundary_vertex(v) {
                let hb = mesh.vertex_halfedge(v).expect("referenced");
                if !loop_done[hb.index() - base] {
                    let hs: Vec<_> = mesh.boundary_loop_from(hb).collect();
                    for h in &hs {
                        loop_done[h.index() - base] = true;
                    }
                    // Tree path along the loop from v, leaving out the edge back into v.
                    for &h in &hs[..hs.len() - 1] {
                        let w = mesh.head(h);
                        in_tree[mesh.edge(h)] = true;
                        settled[w.index()] = true;
                        distance[w] = d;
                        newly.push(w);
                    }
                }
            }
            for &u in &newly {
                for h in mesh.outgoing(u) {
                    let w = mesh.head(h);
                    let nd = d + lengths[mesh.edge(h)];
                    if !settled[w.index()] && nd < distance[w] {
                        distance[w] = nd;
                        via[w.index()] = mesh.edge(h).0;
                        heap.push(HeapEntry { distance: nd, vertex: w });
                    }
                }
            }
        }
    }
    PrimalTree { in_tree, distance }
}
