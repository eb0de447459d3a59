//! Farthest-point sampling of vertices along edge paths: well spread, deterministic seeds for the
//! built-in demo spec.

use metrosy_mesh::{SurfaceMesh, VertexId};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

#[derive(PartialEq)]
struct Entry(f64, u32);
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    // Smallest distance first (BinaryHeap is a max-heap), ties by vertex for determinism.
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

/// Lowers `dist` to the edge-path distance from `source` where that is shorter.
fn relax_from(mesh: &SurfaceMesh, lengths: &metrosy_mesh::EdgeData<f64>, source: VertexId, dist: &mut [f64]) {
    let mut heap = BinaryHeap::new();
    dist[source.index()] = 0.0;
    heap.push(Entry(0.0, source.0));
    while let Some(Entry(d, v)) = heap.pop() {
        if d > dist[v as usize] {
            continue;
        }
        for h in mesh.outgoing(VertexId(v)) {
            let w = mesh.head(h);
            let nd = d + lengths[mesh.edge(h)];
            if nd < dist[w.index()] {
                dist[w.index()] = nd;
                heap.push(Entry(nd, w.0));
            }
        }
    }
}

/// `count` interior vertices, each the farthest (along edges) from those before; the first is
/// the one farthest from vertex 0.
pub(crate) fn farthest_points(mesh: &SurfaceMesh, count: usize) -> Vec<VertexId> {
    let lengths = mesh.edge_lengths();
    let mut dist = vec![f64::INFINITY; mesh.num_vertices()];
    let farthest = |dist: &[f64]| {
        mesh.vertices()
            .filter(|&v| mesh.is_interior_vertex(v) && dist[v.index()].is_finite())
            .max_by(|a, b| dist[a.index()].total_cmp(&dist[b.index()]).then(b.0.cmp(&a.0)))
    };
    let Some(start) = mesh.vertices().find(|&v| mesh.is_interior_vertex(v)) else {
        return Vec::new();
    };
    relax_from(mesh, &lengths, start, &mut dist);
    let mut picked = Vec::with_capacity(count);
    let Some(first) = farthest(&dist) else {
        return picked;
    };
    dist.fill(f64::INFINITY);
    let mut next = first;
    while picked.len() < count {
        picked.push(next);
        relax_from(mesh, &lengths, next, &mut dist);
        match farthest(&dist) {
            Some(v) if dist[v.index()] > 0.0 => next = v,
            _ => break,
        }
    }
    picked
}

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy_mesh::shapes;

    #[test]
    fn samples_are_distinct_deterministic_and_spread() {
        let mesh = shapes::icosphere(3);
        let a = farthest_points(&mesh, 8);
        assert_eq!(a, farthest_points(&mesh, 8));
        let set: std::collections::HashSet<_> = a.iter().collect();
        assert_eq!(set.len(), 8);
        // Eight points on the unit sphere, farthest-point sampled, are far apart (a cube's
        // vertices are 1.15 apart; random points would come much closer).
        let mut min = f64::INFINITY;
        for (i, p) in a.iter().enumerate() {
            for q in &a[i + 1..] {
                min = min.min((mesh.position(*p) - mesh.position(*q)).norm());
            }
        }
        assert!(min > 0.8, "closest pair {min}");
    }

    #[test]
    fn never_more_samples_than_vertices() {
        let mesh = shapes::icosphere(0);
        assert_eq!(farthest_points(&mesh, 100).len(), mesh.num_vertices());
    }
}
