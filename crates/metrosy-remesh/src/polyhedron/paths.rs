//! P's edges as curves on the surface: shortest edge paths of the mesh's edge graph in the flat
//! cone metric (edge lengths `e^{(u_i+u_j)/2} ℓ_ij`), made one after another so that they meet
//! only at their ends (a path may not pass through a cone or an earlier path's vertex), and
//! checked to leave every cone in P's counter-clockwise order.
//!
//! These are shortest *edge paths*, not straightened geodesics: the metric's geodesics would cross
//! faces (FlipOut, Sharp and Crane 2020, would make them edges of an intrinsic triangulation).
//! The patch maps below only need disjoint simple curves in the right order, which edge paths are.
//! When the metric needed intrinsic flips, `e^{(u_i+u_j)/2} ℓ_ij` is the discrete conformal length
//! of an input edge, not the distance between its ends in the flipped triangulation's metric: the
//! paths are then shortest for that edge weighting, which only steers them.

use super::{Polyhedron, PolyhedronError};
use metrosy_mesh::dijkstra::HeapEntry;
use metrosy_mesh::{EdgeData, HalfedgeMesh, VertexId};
use std::collections::{BinaryHeap, HashMap};

/// One path per edge of P, from its `a` to its `b`, made in order of `euclid` (the cones'
/// straight distance per edge); `refinements` is only reported in the error.
pub(crate) fn shortest_paths(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    euclid: &[f64],
    poly: &Polyhedron,
    refinements: usize,
) -> Result<Vec<Vec<VertexId>>, PolyhedronError> {
    let nv = mesh.num_vertices();
    let mut blocked = vec![false; nv];
    for c in &poly.cones {
        blocked[c.vertex as usize] = true;
    }
    // Shortest first: short paths have the fewest ways to go wrong, and long ones then route
    // around them.
    let mut order: Vec<usize> = (0..poly.edges.len()).collect();
    order.sort_by(|&x, &y| euclid[x].total_cmp(&euclid[y]).then(x.cmp(&y)));
    let mut paths: Vec<Vec<VertexId>> = vec![Vec::new(); poly.edges.len()];
    let mut dist = vec![f64::INFINITY; nv];
    let mut prev: Vec<u32> = vec![u32::MAX; nv];
    let mut touched: Vec<usize> = Vec::new();
    for (made, &e) in order.iter().enumerate() {
        let (a, b) = (VertexId(poly.edges[e].a), VertexId(poly.edges[e].b));
        for &t in &touched {
            dist[t] = f64::INFINITY;
            prev[t] = u32::MAX;
        }
        touched.clear();
        let mut heap = BinaryHeap::new();
        dist[a.index()] = 0.0;
        touched.push(a.index());
        heap.push(HeapEntry { distance: 0.0, vertex: a });
        while let Some(HeapEntry { distance, vertex }) = heap.pop() {
            if distance > dist[vertex.index()] {
                continue;
            }
            if vertex == b {
                break;
            }
            if vertex != a && blocked[vertex.index()] {
                continue;
            }
            for h in mesh.outgoing(vertex) {
                let w = mesh.head(h);
                if blocked[w.index()] && w != b {
                    continue;
                }
                let d = distance + lengths[mesh.edge(h)];
                if d < dist[w.index()] {
                    if dist[w.index()].is_infinite() {
                        touched.push(w.index());
                    }
                    dist[w.index()] = d;
                    prev[w.index()] = vertex.0;
                    heap.push(HeapEntry { distance: d, vertex: w });
                }
            }
        }
        if dist[b.index()].is_infinite() {
            return Err(PolyhedronError::PathBlocked { edge: e, from: a.0, to: b.0, earlier: made, refinements });
        }
        let mut path = vec![b];
        let mut x = b;
        while x != a {
            x = VertexId(prev[x.index()]);
            path.push(x);
        }
        path.reverse();
        for v in &path[1..path.len() - 1] {
            blocked[v.index()] = true;
        }
        paths[e] = path;
    }
    Ok(paths)
}

/// Checks that the paths leave every cone in P's counter-clockwise order of neighbours.
pub(crate) fn check_order(
    mesh: &HalfedgeMesh,
    poly: &Polyhedron,
    paths: &[Vec<VertexId>],
) -> Result<(), PolyhedronError> {
    // For every cone, the first path vertex after it → the neighbour cone at the path's far end.
    let mut first: Vec<HashMap<u32, u32>> = vec![HashMap::new(); poly.cones.len()];
    for (e, p) in paths.iter().enumerate() {
        let (a, b) = (poly.edges[e].a, poly.edges[e].b);
        if let (Some(ia), Some(ib)) = (poly.cone(a), poly.cone(b)) {
            first[ia].insert(p[1].0, b);
            first[ib].insert(p[p.len() - 2].0, a);
        }
    }
    for (i, cone) in poly.cones.iter().enumerate() {
        let found: Vec<u32> =
            mesh.outgoing(VertexId(cone.vertex)).filter_map(|h| first[i].get(&mesh.head(h).0).copied()).collect();
        let expected = &poly.rotation[i];
        if !same_cycle(&found, expected) {
            return Err(PolyhedronError::ConeOrder { vertex: cone.vertex, found, expected: expected.clone() });
        }
    }
    Ok(())
}

/// Whether `a` is a rotation of `b`.
fn same_cycle(a: &[u32], b: &[u32]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    let Some(start) = a.iter().position(|&x| Some(&x) == b.first()) else {
        return a.is_empty();
    };
    (0..a.len()).all(|k| a[(start + k) % a.len()] == b[k])
}

#[cfg(test)]
mod tests {
    use super::same_cycle;

    #[test]
    fn cycles_compare_up_to_rotation_only() {
        assert!(same_cycle(&[1, 2, 3], &[2, 3, 1]));
        assert!(!same_cycle(&[1, 2, 3], &[3, 2, 1]));
        assert!(!same_cycle(&[1, 2], &[1, 2, 3]));
    }
}
