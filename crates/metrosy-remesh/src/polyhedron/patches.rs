//! The patches: the mesh faces cut apart by the paths (a flood fill that never crosses a path
//! edge), each checked to be a disk bounded by exactly one face of P, its boundary the face's
//! sides in counter-clockwise order.

use super::{Polyhedron, PolyhedronError};
use metrosy_mesh::{FaceId, HalfedgeId, HalfedgeMesh, VertexId};
use std::collections::HashSet;

/// One face of P on the surface.
#[derive(Clone, Debug)]
pub struct Patch {
    /// The face of P.
    pub face: usize,
    /// The mesh faces inside it.
    pub faces: Vec<FaceId>,
    /// Its boundary, counter-clockwise (the patch on the left), from corner 0 once around.
    pub boundary: Vec<VertexId>,
    /// Where each side starts in `boundary` (side `k` runs from `boundary[sides[k]]` to the next
    /// side's start).
    pub sides: Vec<usize>,
}

/// The halfedge from `a` to `b`, if they are joined.
pub(crate) fn halfedge_between(mesh: &HalfedgeMesh, a: VertexId, b: VertexId) -> Option<HalfedgeId> {
    mesh.outgoing(a).find(|&h| mesh.head(h) == b)
}

/// The vertices of side `k` of face `f`, from its corner `k` to corner `k + 1`.
pub(crate) fn side_path(poly: &Polyhedron, paths: &[Vec<VertexId>], f: usize, k: usize) -> Vec<VertexId> {
    let (e, forward) = poly.face_edges[f][k];
    let mut p = paths[e].clone();
    if !forward {
        p.reverse();
    }
    p
}

/// Cuts the mesh along the paths into one disk per face of P.
pub(crate) fn patches(
    mesh: &HalfedgeMesh,
    poly: &Polyhedron,
    paths: &[Vec<VertexId>],
) -> Result<Vec<Patch>, PolyhedronError> {
    let bad = |face: usize, why: String| PolyhedronError::Patch { face, why };
    let mut cut = vec![false; mesh.num_edges()];
    for p in paths {
        for w in p.windows(2) {
            // Paths follow mesh edges by construction.
            if let Some(h) = halfedge_between(mesh, w[0], w[1]) {
                cut[mesh.edge(h).index()] = true;
            }
        }
    }
    // Regions by flood fill across uncut edges.
    let mut region = vec![u32::MAX; mesh.num_faces()];
    let mut regions = 0u32;
    for f0 in mesh.faces() {
        if region[f0.index()] != u32::MAX {
            continue;
        }
        region[f0.index()] = regions;
        let mut stack = vec![f0];
        while let Some(f) = stack.pop() {
            for h in mesh.face_halfedges(f) {
                if cut[mesh.edge(h).index()] {
                    continue;
                }
                if let Some(g) = mesh.opposite_face(h) {
                    if region[g.index()] == u32::MAX {
                        region[g.index()] = regions;
                        stack.push(g);
                    }
                }
            }
        }
        regions += 1;
    }
    let mut members: Vec<Vec<FaceId>> = vec![Vec::new(); regions as usize];
    for f in mesh.faces() {
        members[region[f.index()] as usize].push(f);
    }
    if regions as usize != poly.faces.len() {
        return Err(bad(0, format!("the paths cut the mesh into {regions} regions, P has {} faces", poly.faces.len())));
    }
    let mut owner = vec![usize::MAX; regions as usize];
    let mut out = Vec::with_capacity(poly.faces.len());
    for f in 0..poly.faces.len() {
        let mut boundary = Vec::new();
        let mut sides = Vec::new();
        let mut halfedges = HashSet::new();
        let mut r = None;
        for k in 0..poly.faces[f].len() {
            let side = side_path(poly, paths, f, k);
            sides.push(boundary.len());
            boundary.extend_from_slice(&side[..side.len() - 1]);
            for w in side.windows(2) {
                let h = halfedge_between(mesh, w[0], w[1]).ok_or_else(|| {
                    bad(f, format!("path vertices {} and {} are not joined by an edge", w[0].0, w[1].0))
                })?;
                let g = mesh.face(h).ok_or_else(|| bad(f, "a path runs along the mesh's boundary".into()))?;
                let here = region[g.index()];
                if *r.get_or_insert(here) != here {
                    return Err(bad(f, "its sides border different regions (the paths do not close it off)".into()));
                }
                halfedges.insert(h);
            }
        }
        let r = r.unwrap_or(0) as usize;
        if owner[r] != usize::MAX {
            return Err(bad(f, format!("its region is also face {}'s", owner[r])));
        }
        owner[r] = f;
        // Every cut halfedge of the region must be one of the face's sides, and χ = 1.
        let mut verts = HashSet::new();
        let mut edges = HashSet::new();
        for &g in &members[r] {
            for h in mesh.face_halfedges(g) {
                verts.insert(mesh.tail(h));
                edges.insert(mesh.edge(h));
                if cut[mesh.edge(h).index()] && !halfedges.contains(&h) {
                    return Err(bad(
                        f,
                        format!(
                            "the path edge {} → {} inside it is not one of its sides",
                            mesh.tail(h).0,
                            mesh.head(h).0
                        ),
                    ));
                }
            }
        }
        let chi = verts.len() as i64 - edges.len() as i64 + members[r].len() as i64;
        if chi != 1 {
            return Err(bad(f, format!("its region has χ = {chi}, a disk has 1")));
        }
        out.push(Patch { face: f, faces: std::mem::take(&mut members[r]), boundary, sides });
    }
    Ok(out)
}

/// The edges joining two path vertices that are not path edges (chords): the patch maps would
/// squash a chord with both ends on one straight side, so the pipeline splits them all.
pub(crate) fn chords(mesh: &HalfedgeMesh, paths: &[Vec<VertexId>]) -> Vec<metrosy_mesh::EdgeId> {
    let mut on = vec![false; mesh.num_vertices()];
    let mut path_edges = HashSet::new();
    for p in paths {
        for v in p {
            on[v.index()] = true;
        }
        for w in p.windows(2) {
            if let Some(h) = halfedge_between(mesh, w[0], w[1]) {
                path_edges.insert(mesh.edge(h));
            }
        }
    }
    mesh.edges()
        .filter(|&e| {
            let [a, b] = mesh.edge_vertices(e);
            on[a.index()] && on[b.index()] && !path_edges.contains(&e)
        })
        .collect()
}
