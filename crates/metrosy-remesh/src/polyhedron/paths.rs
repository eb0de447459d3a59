//! P's edges as curves on the surface: shortest edge paths of the mesh's edge graph in the flat
//! cone metric (edge lengths `e^{(u_i+u_j)/2} ℓ_ij`), made one after another so that they meet
//! only at their ends (a path may not pass through a cone or an earlier path's vertex), each
//! leaving and entering its cones inside the sector P's rotation gives it between the paths
//! already there (as in Praun et al. 2001's consistent parametrization: this keeps the paths'
//! order at every cone P's by construction, so a short path cannot take a long path's side), and
//! checked again at the end.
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
use std::collections::{BinaryHeap, HashMap, HashSet};

/// Why no path could be made, with the paths made before it (indexed by P's edges, empty where
/// not made): the pipeline splits the chords between them and goes on from there.
#[derive(Debug)]
pub(crate) struct Blocked {
    /// The error naming the edge.
    pub(crate) error: PolyhedronError,
    /// The paths made.
    pub(crate) made: Vec<Vec<VertexId>>,
}

/// One path per edge of P, from its `a` to its `b`, in [`path_order`] (`euclid`: the cones'
/// straight distance per edge), keeping the paths of `prefix` (indexed by edge, empty where not
/// made; a prefix of that order); `refinements` is only reported in the error.
pub(crate) fn shortest_paths(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    euclid: &[f64],
    poly: &Polyhedron,
    prefix: &[Vec<VertexId>],
    refinements: usize,
) -> Result<Vec<Vec<VertexId>>, Box<Blocked>> {
    let nv = mesh.num_vertices();
    let mut blocked = vec![false; nv];
    for c in &poly.cones {
        blocked[c.vertex as usize] = true;
    }
    let order = path_order(poly, euclid);
    let mut paths: Vec<Vec<VertexId>> = vec![Vec::new(); poly.edges.len()];
    let mut dist = vec![f64::INFINITY; nv];
    let mut prev: Vec<u32> = vec![u32::MAX; nv];
    let mut touched: Vec<usize> = Vec::new();
    // For every cone, its placed paths: neighbour cone → first mesh vertex of the path.
    let mut placed: Vec<HashMap<u32, u32>> = vec![HashMap::new(); poly.cones.len()];
    for (made, &e) in order.iter().enumerate() {
        let (a, b) = (VertexId(poly.edges[e].a), VertexId(poly.edges[e].b));
        if let Some(p) = prefix.get(e).filter(|p| p.len() >= 2) {
            keep(p, &mut blocked, &mut placed, poly);
            paths[e] = p.clone();
            continue;
        }
        let sector_a = sector(mesh, poly, &placed, a.0, b.0);
        let sector_b = sector(mesh, poly, &placed, b.0, a.0);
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
                if (vertex == a && !sector_a.contains(&w.0)) || (w == b && !sector_b.contains(&vertex.0)) {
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
            let error = PolyhedronError::PathBlocked { edge: e, from: a.0, to: b.0, earlier: made, refinements };
            return Err(Box::new(Blocked { error, made: paths }));
        }
        let mut path = vec![b];
        let mut x = b;
        while x != a {
            x = VertexId(prev[x.index()]);
            path.push(x);
        }
        path.reverse();
        keep(&path, &mut blocked, &mut placed, poly);
        paths[e] = path;
    }
    Ok(paths)
}

/// Marks a made path: its inner vertices blocked, its first steps at both cones placed.
fn keep(path: &[VertexId], blocked: &mut [bool], placed: &mut [HashMap<u32, u32>], poly: &Polyhedron) {
    for v in &path[1..path.len() - 1] {
        blocked[v.index()] = true;
    }
    let (a, b) = (path[0].0, path[path.len() - 1].0);
    if let (Some(ia), Some(ib)) = (poly.cone(a), poly.cone(b)) {
        placed[ia].insert(b, path[1].0);
        placed[ib].insert(a, path[path.len() - 2].0);
    }
}

/// The order the paths are made in: first a spanning tree of P's edges grown from one cone
/// (Prim's, shortest edge to a new cone first), then the other edges shortest first. Why: while
/// the paths made so far are connected and leave every cone in P's order, their faces on the
/// surface are P's faces merged (the embedding of a connected graph with a given rotation is
/// unique on the sphere), so every new edge's two sectors open into one face and its path exists;
/// a disconnected set of paths could sit in the wrong face of another (Praun et al. 2001).
fn path_order(poly: &Polyhedron, euclid: &[f64]) -> Vec<usize> {
    let nc = poly.cones.len();
    let mut at: Vec<Vec<usize>> = vec![Vec::new(); nc];
    for (e, pe) in poly.edges.iter().enumerate() {
        for v in [pe.a, pe.b] {
            if let Some(i) = poly.cone(v) {
                at[i].push(e);
            }
        }
    }
    let mut reached = vec![false; nc];
    let mut used = vec![false; poly.edges.len()];
    let mut order = Vec::with_capacity(poly.edges.len());
    let mut heap = BinaryHeap::new();
    let key = |e: usize| std::cmp::Reverse((euclid[e].to_bits(), e));
    if nc > 0 {
        reached[0] = true;
        heap.extend(at[0].iter().map(|&e| key(e)));
    }
    while let Some(std::cmp::Reverse((_, e))) = heap.pop() {
        let pe = poly.edges[e];
        let (Some(ia), Some(ib)) = (poly.cone(pe.a), poly.cone(pe.b)) else { continue };
        let new = if !reached[ia] {
            ia
        } else if !reached[ib] {
            ib
        } else {
            continue;
        };
        reached[new] = true;
        used[e] = true;
        order.push(e);
        heap.extend(at[new].iter().map(|&f| key(f)));
    }
    // Lengths are non-negative, so their bit patterns order like the numbers.
    let mut rest: Vec<usize> = (0..poly.edges.len()).filter(|&e| !used[e]).collect();
    rest.sort_by(|&x, &y| euclid[x].total_cmp(&euclid[y]).then(x.cmp(&y)));
    order.extend(rest);
    order
}

/// The mesh neighbours of cone `c` through which its path to neighbour cone `x` may leave: those
/// strictly between the placed paths that P's rotation puts just before and just after `x`
/// (counter-clockwise), or all of them when none is placed.
fn sector(mesh: &HalfedgeMesh, poly: &Polyhedron, placed: &[HashMap<u32, u32>], c: u32, x: u32) -> HashSet<u32> {
    let ring: Vec<u32> = mesh.outgoing(VertexId(c)).map(|h| mesh.head(h).0).collect();
    let Some(i) = poly.cone(c) else { return ring.into_iter().collect() };
    let (rot, here) = (&poly.rotation[i], &placed[i]);
    if here.is_empty() {
        return ring.into_iter().collect();
    }
    let k = rot.iter().position(|&y| y == x).unwrap_or(0);
    let n = rot.len();
    let before = (1..n).map(|d| rot[(k + n - d) % n]).find_map(|y| here.get(&y).copied());
    let after = (1..n).map(|d| rot[(k + d) % n]).find_map(|y| here.get(&y).copied());
    let (Some(before), Some(after)) = (before, after) else { return ring.into_iter().collect() };
    let Some(start) = ring.iter().position(|&w| w == before) else { return HashSet::new() };
    // Counter-clockwise from `before` (exclusive) up to `after` (exclusive; all the way round
    // when they are the same path).
    (1..ring.len()).map(|d| ring[(start + d) % ring.len()]).take_while(|&w| w != after).collect()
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
