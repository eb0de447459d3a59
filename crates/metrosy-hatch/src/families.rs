//! The two families of hatches of a cross field: in every face, which of its two line directions
//! (θ and θ + π/2, each up to sign) is the first family (single hatching) and which the second
//! (cross-hatching).
//!
//! The choice is carried from face to face by the connection across a breadth-first tree, so it
//! is consistent wherever it can be. Around a singularity of odd k (index k/4) the two line
//! directions swap, so no consistent choice exists: the labels must switch across a seam, where
//! single hatching changes direction (as in a hand-drawn illustration of such a field); strokes
//! of the first family stop there instead of turning into the second. The seams are made short:
//! shortest edge paths pairing the odd singularities, which the tree does not cross (on a genus-0
//! surface the labels are then consistent everywhere else).

use metrosy_mesh::dijkstra::HeapEntry;
use metrosy_mesh::{FaceData, SurfaceMesh, VertexId};
use metrosy_rosy::{MetricView, RosyField, TopologyReport};
use std::collections::{BinaryHeap, VecDeque};
use std::f64::consts::FRAC_PI_2;

/// The angle of the first family in every face (defined modulo π), for a field of order N = 4
/// (for other N the representative direction is the first family everywhere).
pub fn first_family(mesh: &SurfaceMesh, field: &RosyField, metric: &MetricView) -> FaceData<f64> {
    let mut out: FaceData<f64> = field.angles().clone();
    if field.n() != 4 {
        return out;
    }
    let connection = metric.connection();
    let odd: Vec<VertexId> = TopologyReport::new(mesh, field, metric)
        .map(|r| r.singularities.iter().filter(|s| s.k % 2 != 0).map(|s| s.vertex).collect())
        .unwrap_or_default();
    let cut = seams(mesh, &odd);
    let mut seen = vec![false; mesh.num_faces()];
    let mut queue = VecDeque::new();
    for root in mesh.faces() {
        if seen[root.index()] {
            continue;
        }
        seen[root.index()] = true;
        queue.push_back(root);
        while let Some(f) = queue.pop_front() {
            for h in mesh.face_halfedges(f) {
                let Some(g) = mesh.opposite_face(h) else { continue };
                if seen[g.index()] || cut[mesh.edge(h).index()] {
                    continue;
                }
                seen[g.index()] = true;
                // The first family's direction carried into g, then the nearest of g's two lines.
                let carried = out[f] + connection.angle(h);
                let k = ((carried - field.angle(g)) / FRAC_PI_2).round();
                out[g] = field.angle(g) + FRAC_PI_2 * k.rem_euclid(2.0);
                queue.push_back(g);
            }
        }
    }
    out
}

/// The edges of shortest edge paths pairing up `odd` greedily (each with its nearest unpaired
/// one); one left over (an odd count, on a surface with boundary) gets no seam.
fn seams(mesh: &SurfaceMesh, odd: &[VertexId]) -> Vec<bool> {
    let mut cut = vec![false; mesh.num_edges()];
    let mut unpaired = vec![false; mesh.num_vertices()];
    for &v in odd {
        unpaired[v.index()] = true;
    }
    let lengths = mesh.edge_lengths();
    let mut dist = vec![f64::INFINITY; mesh.num_vertices()];
    let mut via: Vec<Option<metrosy_mesh::HalfedgeId>> = vec![None; mesh.num_vertices()];
    let mut touched = Vec::new();
    for &s in odd {
        if !unpaired[s.index()] {
            continue;
        }
        unpaired[s.index()] = false;
        for v in touched.drain(..) {
            dist[v] = f64::INFINITY;
            via[v] = None;
        }
        let mut heap = BinaryHeap::new();
        dist[s.index()] = 0.0;
        touched.push(s.index());
        heap.push(HeapEntry { distance: 0.0, vertex: s });
        let mut found = None;
        while let Some(HeapEntry { distance: d, vertex: v }) = heap.pop() {
            if d > dist[v.index()] {
                continue;
            }
            if unpaired[v.index()] {
                found = Some(v);
                break;
            }
            for h in mesh.outgoing(v) {
                let w = mesh.head(h);
                let nd = d + lengths[mesh.edge(h)];
                if nd < dist[w.index()] {
                    if dist[w.index()].is_infinite() {
                        touched.push(w.index());
                    }
                    dist[w.index()] = nd;
                    via[w.index()] = Some(h);
                    heap.push(HeapEntry { distance: nd, vertex: w });
                }
            }
        }
        let Some(mut v) = found else { continue };
        unpaired[v.index()] = false;
        while let Some(h) = via[v.index()] {
            cut[mesh.edge(h).index()] = true;
            v = mesh.tail(h);
        }
    }
    cut
}

/// Which family (0 first, 1 second) the heading `theta` (an angle in face `f`'s frame, along
/// one of the field's directions) belongs to, given the first family's angle `first` there.
#[inline]
pub(crate) fn family_of(theta: f64, first: f64) -> u8 {
    let k = ((theta - first) / FRAC_PI_2).round();
    k.rem_euclid(2.0) as u8
}

/// The angle of family `family` in a face whose first family has angle `first`.
#[inline]
pub(crate) fn family_angle(first: f64, family: u8) -> f64 {
    first + FRAC_PI_2 * f64::from(family)
}

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy_mesh::shapes;
    use metrosy_rosy::{RosySpec, design};

    #[test]
    fn without_odd_singularities_the_first_family_is_consistent_across_every_edge() {
        // Four singularities of index +1/2 on a sphere: the two line directions never swap.
        let sphere = shapes::icosphere(3);
        let spec = RosySpec::new(4, [0, 3, 6, 9].map(|v| (VertexId(v), 2)).to_vec());
        let d = design(&sphere, &spec).unwrap();
        let metric = MetricView::of_embedding(&sphere).unwrap();
        let report = TopologyReport::new(&sphere, &d.field, &metric).unwrap();
        assert!(report.singularities.iter().all(|s| s.k % 2 == 0), "{:?}", report.singularities);
        let first = first_family(&sphere, &d.field, &metric);
        for h in sphere.halfedges() {
            let (Some(f), Some(g)) = (sphere.face(h), sphere.opposite_face(h)) else { continue };
            let carried = first[f] + metric.connection().angle(h);
            assert_eq!(family_of(carried, first[g]), 0, "{h:?}");
        }
    }
}
