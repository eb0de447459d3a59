//! Farthest-point sampling of vertices: each sample is the candidate farthest from those before,
//! which spreads a few vertices well over a mesh (for singularities, cones or benchmark
//! sources). Two distances: straight lines in space ([`farthest_points`]), or shortest paths
//! along the edges with given lengths ([`farthest_points_along_edges`]), which follows the
//! surface and never jumps across a gap. Both are deterministic: ties go the same way on every
//! run. The cost is `count` passes over the candidates (and, along edges, `count` Dijkstra
//! searches that stop where the distances no longer drop), so it is meant for a few samples.
//!
//! ```
//! use metrosy_mesh::{sampling, shapes};
//! let sphere = shapes::icosphere(2);
//! let all: Vec<_> = sphere.vertices().collect();
//! let four = sampling::farthest_points(&sphere, &all, all[0], 4).unwrap();
//! assert_eq!(four.len(), 4);
//! // On the unit sphere the second sample is the antipode of the first.
//! assert!((sphere.position(four[0]) - sphere.position(four[1])).norm() > 1.99);
//! // Asking for more samples than candidates is an error, not a shorter list.
//! assert!(matches!(
//!     sampling::farthest_points(&sphere, &all[..3], all[0], 4),
//!     Err(sampling::SamplingError::TooFew { requested: 4, available: 3 })
//! ));
//! ```

use crate::dijkstra::lower_distances;
use crate::halfedge::HalfedgeMesh;
use crate::ids::{EdgeData, EdgeId, VertexId};
use crate::mesh::SurfaceMesh;

/// Why vertices could not be sampled.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SamplingError {
    /// A candidate is not a vertex of the mesh.
    #[error("candidate {vertex} is out of range (the mesh has {vertices} vertices)")]
    VertexOutOfRange {
        /// The candidate.
        vertex: VertexId,
        /// Vertices of the mesh.
        vertices: usize,
    },
    /// A vertex is listed twice among the candidates.
    #[error("{vertex} is a candidate twice")]
    DuplicateCandidate {
        /// The vertex.
        vertex: VertexId,
    },
    /// The first sample asked for is not a candidate.
    #[error("the start {vertex} is not among the candidates")]
    StartNotCandidate {
        /// The start asked for.
        vertex: VertexId,
    },
    /// Fewer distinct samples exist than were asked for: fewer candidates, or (along edges)
    /// fewer reachable at a positive distance from the samples before.
    #[error("{requested} samples asked for, but only {available} distinct candidates can be sampled")]
    TooFew {
        /// Samples asked for.
        requested: usize,
        /// Samples that exist.
        available: usize,
    },
    /// The edge lengths are not one per edge.
    #[error("{found} edge lengths for a mesh with {edges} edges")]
    LengthCount {
        /// Lengths given.
        found: usize,
        /// Edges of the mesh.
        edges: usize,
    },
    /// An edge length is negative or not finite.
    #[error("{edge} has length {length}; lengths must be finite and non-negative")]
    BadLength {
        /// The edge.
        edge: EdgeId,
        /// Its length.
        length: f64,
    },
}

/// Checks that the candidates are distinct vertices of `mesh`.
fn check_candidates(mesh: &HalfedgeMesh, candidates: &[VertexId]) -> Result<(), SamplingError> {
    let mut seen = vec![false; mesh.num_vertices()];
    for &v in candidates {
        let slot = seen
            .get_mut(v.index())
            .ok_or(SamplingError::VertexOutOfRange { vertex: v, vertices: mesh.num_vertices() })?;
        if std::mem::replace(slot, true) {
            return Err(SamplingError::DuplicateCandidate { vertex: v });
        }
    }
    Ok(())
}

/// `count` of the `candidates`, the first `start` and each next one the candidate farthest in
/// space (Euclidean distance between positions) from all before it; among equally far ones, the
/// last in `candidates`.
///
/// Errors: a candidate out of range or listed twice, `start` not a candidate, or `count` larger
/// than the number of candidates ([`SamplingError::TooFew`]). `count = 0` gives no samples.
pub fn farthest_points(
    mesh: &SurfaceMesh,
    candidates: &[VertexId],
    start: VertexId,
    count: usize,
) -> Result<Vec<VertexId>, SamplingError> {
    check_candidates(mesh, candidates)?;
    if count > candidates.len() {
        return Err(SamplingError::TooFew { requested: count, available: candidates.len() });
    }
    let first =
        candidates.iter().position(|&v| v == start).ok_or(SamplingError::StartNotCandidate { vertex: start })?;
    if count == 0 {
        return Ok(Vec::new());
    }
    let p = mesh.positions();
    let mut dist: Vec<f64> = candidates.iter().map(|&v| (p[v] - p[start]).norm()).collect();
    // A sample is never chosen again, even when candidates share a position.
    dist[first] = f64::NEG_INFINITY;
    let mut chosen = Vec::with_capacity(count);
    chosen.push(start);
    while chosen.len() < count {
        // `max_by` keeps the last of equal maxima.
        let far = (0..dist.len()).max_by(|&a, &b| dist[a].total_cmp(&dist[b])).expect("count ≤ candidates");
        let v = candidates[far];
        chosen.push(v);
        for (d, &w) in dist.iter_mut().zip(candidates) {
            *d = d.min((p[w] - p[v]).norm());
        }
        dist[far] = f64::NEG_INFINITY;
    }
    Ok(chosen)
}

/// `count` of the `candidates` spread along the surface: distances are shortest paths along the
/// edges of `mesh` with `lengths` (through any vertex, candidate or not). The first sample is
/// the candidate farthest from `candidates[0]`, each next one the candidate farthest from all
/// samples before it; among equally far ones, the lowest-numbered. Candidates that no path
/// reaches from the first sample (another component) are never sampled.
///
/// Errors: a candidate out of range or listed twice, lengths not one per edge or negative or not
/// finite, and [`SamplingError::TooFew`] (with the number that could be sampled) when fewer than
/// `count` candidates are reachable at a positive distance from the samples before them.
pub fn farthest_points_along_edges(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    candidates: &[VertexId],
    count: usize,
) -> Result<Vec<VertexId>, SamplingError> {
    check_candidates(mesh, candidates)?;
    if lengths.len() != mesh.num_edges() {
        return Err(SamplingError::LengthCount { found: lengths.len(), edges: mesh.num_edges() });
    }
    if let Some((edge, &length)) = lengths.iter().find(|(_, l)| !(l.is_finite() && **l >= 0.0)) {
        return Err(SamplingError::BadLength { edge, length });
    }
    let mut picked = Vec::with_capacity(count);
    let Some(&origin) = candidates.first() else {
        return if count == 0 { Ok(picked) } else { Err(SamplingError::TooFew { requested: count, available: 0 }) };
    };
    let mut dist = vec![f64::INFINITY; mesh.num_vertices()];
    let farthest = |dist: &[f64]| {
        candidates
            .iter()
            .copied()
            .filter(|v| dist[v.index()].is_finite())
            .max_by(|a, b| dist[a.index()].total_cmp(&dist[b.index()]).then(b.cmp(a)))
    };
    // Start from the candidate farthest from the first one: an end of the surface, not a
    // vertex that happens to be numbered first.
    lower_distances(mesh, lengths, origin, &mut dist);
    let mut next = farthest(&dist).expect("the origin itself is at distance 0");
    dist.fill(f64::INFINITY);
    while picked.len() < count {
        picked.push(next);
        lower_distances(mesh, lengths, next, &mut dist);
        match farthest(&dist) {
            Some(v) if dist[v.index()] > 0.0 => next = v,
            _ => break,
        }
    }
    if picked.len() < count {
        return Err(SamplingError::TooFew { requested: count, available: picked.len() });
    }
    Ok(picked)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    fn interior(mesh: &SurfaceMesh) -> Vec<VertexId> {
        mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)).collect()
    }

    #[test]
    fn euclidean_samples_are_distinct_and_spread() {
        let mesh = shapes::icosphere(3);
        let all: Vec<_> = mesh.vertices().collect();
        let a = farthest_points(&mesh, &all, all[7], 8).unwrap();
        assert_eq!(a[0], all[7]);
        let set: std::collections::HashSet<_> = a.iter().collect();
        assert_eq!(set.len(), 8);
        assert_eq!(farthest_points(&mesh, &all, all[7], all.len()).unwrap().len(), all.len());
    }

    #[test]
    fn geodesic_samples_are_distinct_deterministic_and_spread() {
        let mesh = shapes::icosphere(3);
        let l = mesh.edge_lengths();
        let a = farthest_points_along_edges(&mesh, &l, &interior(&mesh), 8).unwrap();
        assert_eq!(a, farthest_points_along_edges(&mesh, &l, &interior(&mesh), 8).unwrap());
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
    fn never_more_samples_than_candidates() {
        let mesh = shapes::icosphere(0);
        let all = interior(&mesh);
        let l = mesh.edge_lengths();
        assert_eq!(farthest_points_along_edges(&mesh, &l, &all, all.len()).unwrap().len(), 12);
        assert_eq!(
            farthest_points_along_edges(&mesh, &l, &all, 100),
            Err(SamplingError::TooFew { requested: 100, available: 12 })
        );
        assert_eq!(
            farthest_points(&mesh, &all, all[0], 13),
            Err(SamplingError::TooFew { requested: 13, available: 12 })
        );
        assert_eq!(farthest_points(&mesh, &all, all[0], 0), Ok(vec![]));
        assert_eq!(farthest_points_along_edges(&mesh, &l, &[], 0), Ok(vec![]));
        assert_eq!(
            farthest_points_along_edges(&mesh, &l, &[], 1),
            Err(SamplingError::TooFew { requested: 1, available: 0 })
        );
    }

    #[test]
    fn coincident_candidates_are_each_sampled_once() {
        // Two vertices at one position (an unwelded seam): both are sampled, neither twice.
        let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]];
        let p: Vec<_> = p.iter().map(|c| nalgebra::Point3::from(*c)).collect();
        let mesh = SurfaceMesh::new(p, vec![[0, 1, 2], [3, 2, 1]]).unwrap_or_else(|e| panic!("{e}"));
        let all: Vec<_> = mesh.vertices().collect();
        let s = farthest_points(&mesh, &all, all[0], 4).unwrap();
        let set: std::collections::HashSet<_> = s.iter().collect();
        assert_eq!(set.len(), 4, "{s:?}");
    }

    #[test]
    fn bad_input_is_named() {
        let mesh = shapes::icosphere(0);
        let all: Vec<_> = mesh.vertices().collect();
        let l = mesh.edge_lengths();
        let out = VertexId(12);
        assert_eq!(
            farthest_points(&mesh, &[all[0], out], all[0], 1),
            Err(SamplingError::VertexOutOfRange { vertex: out, vertices: 12 })
        );
        assert_eq!(
            farthest_points(&mesh, &[all[0], all[3], all[3]], all[0], 1),
            Err(SamplingError::DuplicateCandidate { vertex: all[3] })
        );
        assert_eq!(
            farthest_points(&mesh, &all[1..], all[0], 1),
            Err(SamplingError::StartNotCandidate { vertex: all[0] })
        );
        let mut bad = l.clone();
        bad[EdgeId(4)] = f64::NAN;
        assert!(matches!(
            farthest_points_along_edges(&mesh, &bad, &all, 2),
            Err(SamplingError::BadLength { edge: EdgeId(4), .. })
        ));
        let short: EdgeData<f64> = l.as_slice()[1..].iter().copied().collect();
        assert_eq!(
            farthest_points_along_edges(&mesh, &short, &all, 2),
            Err(SamplingError::LengthCount { found: 29, edges: 30 })
        );
    }
}
