//! Dijkstra's algorithm on the edge graph of a mesh: the priority-queue entry that every search
//! in the workspace shares, and the incremental search behind geodesic farthest-point sampling.

use crate::halfedge::HalfedgeMesh;
use crate::ids::{EdgeData, VertexId};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// An entry of a Dijkstra queue on [`BinaryHeap`] (a max-heap): the smallest distance is the
/// greatest entry, and among equal distances the lowest vertex, so that a search visits vertices
/// in an order fixed by the input alone. Distances compare by [`f64::total_cmp`].
///
/// ```
/// use metrosy_mesh::VertexId;
/// use metrosy_mesh::dijkstra::HeapEntry;
/// let mut heap = std::collections::BinaryHeap::new();
/// heap.push(HeapEntry { distance: 2.0, vertex: VertexId(0) });
/// heap.push(HeapEntry { distance: 1.0, vertex: VertexId(5) });
/// heap.push(HeapEntry { distance: 1.0, vertex: VertexId(3) });
/// let order: Vec<_> = std::iter::from_fn(|| heap.pop()).map(|e| e.vertex.0).collect();
/// assert_eq!(order, [3, 5, 0]);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct HeapEntry {
    /// Tentative distance from the sources.
    pub distance: f64,
    /// The vertex reached.
    pub vertex: VertexId,
}

impl PartialEq for HeapEntry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for HeapEntry {}
impl PartialOrd for HeapEntry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for HeapEntry {
    fn cmp(&self, other: &Self) -> Ordering {
        other.distance.total_cmp(&self.distance).then_with(|| other.vertex.cmp(&self.vertex))
    }
}

/// The vertices within `radius` of `source` along edge paths (`lengths`), each with its
/// distance, in the order reached (nearest first): a Dijkstra bounded by the radius, which
/// visits only the disc it returns (`O(k log k)` for `k` vertices in it). `lengths` must be
/// finite and non-negative (checked by the callers).
///
/// ```
/// use metrosy_mesh::{shapes, VertexId};
/// use metrosy_mesh::dijkstra::within;
/// // A corner of the unit square in quads of side 1/4, split along a diagonal of length 0.35.
/// let grid = shapes::grid(4);
/// let disc = within(&grid, &grid.edge_lengths(), VertexId(0), 0.3);
/// assert_eq!(disc.len(), 3); // the corner and its two neighbours along the sides
/// assert_eq!(disc[0], (VertexId(0), 0.0));
/// ```
pub fn within(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>, source: VertexId, radius: f64) -> Vec<(VertexId, f64)> {
    let mut dist: std::collections::HashMap<VertexId, f64> = std::collections::HashMap::from([(source, 0.0)]);
    let mut heap = BinaryHeap::from([HeapEntry { distance: 0.0, vertex: source }]);
    let mut out = Vec::new();
    while let Some(HeapEntry { distance: d, vertex: v }) = heap.pop() {
        if d > dist[&v] {
            continue;
        }
        out.push((v, d));
        for h in mesh.outgoing(v) {
            let (w, nd) = (mesh.head(h), d + lengths[mesh.edge(h)]);
            if nd <= radius && dist.get(&w).is_none_or(|&old| nd < old) {
                dist.insert(w, nd);
                heap.push(HeapEntry { distance: nd, vertex: w });
            }
        }
    }
    out
}

/// Lowers `dist` (one per vertex) to the edge-path distance from `source` wherever that is
/// shorter, and sets `dist[source]` to 0: called once per source, it leaves the distance to the
/// nearest source so far, visiting only the vertices whose distance drops. `lengths` must be
/// finite and non-negative (checked by the callers).
pub(crate) fn lower_distances(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>, source: VertexId, dist: &mut [f64]) {
    let mut heap = BinaryHeap::new();
    dist[source.index()] = 0.0;
    heap.push(HeapEntry { distance: 0.0, vertex: source });
    while let Some(HeapEntry { distance: d, vertex: v }) = heap.pop() {
        if d > dist[v.index()] {
            continue;
        }
        for h in mesh.outgoing(v) {
            let w = mesh.head(h);
            let nd = d + lengths[mesh.edge(h)];
            if nd < dist[w.index()] {
                dist[w.index()] = nd;
                heap.push(HeapEntry { distance: nd, vertex: w });
            }
        }
    }
}
