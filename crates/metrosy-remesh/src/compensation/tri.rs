//! The connectivity the compensation works on, as plain arrays: the input mesh's, or an
//! intrinsic triangulation's (which may have loops and multi-edges), with halfedges as `u32`.

use metrosy_mesh::HalfedgeMesh;
use metrosy_metric::IntrinsicTriangulation;

/// A closed triangulation: halfedge `h` has a face, a next halfedge and an edge; every face
/// lists its three halfedges; every vertex the halfedges leaving it (its corners).
#[derive(Clone, Debug)]
pub(crate) struct Tri {
    pub next: Vec<u32>,
    pub twin: Vec<u32>,
    pub edge: Vec<u32>,
    pub face: Vec<u32>,
    /// Whether `h` is its edge's own halfedge (where the connection's `ρ` is defined; its
    /// twin's is `−ρ`).
    pub canonical: Vec<bool>,
    pub faces: Vec<[u32; 3]>,
    /// Per vertex, the halfedges leaving it.
    pub corners: Vec<Vec<u32>>,
    pub num_edges: usize,
}

impl Tri {
    /// The input mesh (closed: every halfedge has a face).
    pub(super) fn of_mesh(mesh: &HalfedgeMesh) -> Self {
        let hs = mesh.halfedges();
        let mut corners = vec![Vec::new(); mesh.num_vertices()];
        for h in mesh.halfedges() {
            corners[mesh.tail(h).index()].push(h.index() as u32);
        }
        let (mut next, mut twin, mut edge, mut face, mut canonical) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for h in hs {
            next.push(mesh.next(h).index() as u32);
            twin.push(mesh.twin(h).index() as u32);
            edge.push(mesh.edge(h).index() as u32);
            face.push(mesh.face(h).map_or(u32::MAX, |f| f.index() as u32));
            canonical.push(mesh.edge_halfedge(mesh.edge(h)) == h);
        }
        let faces = mesh.faces().map(|f| mesh.face_halfedges(f).map(|h| h.index() as u32)).collect();
        Self { next, twin, edge, face, canonical, faces, corners, num_edges: mesh.num_edges() }
    }

    /// An intrinsic triangulation (closed), halfedges `2e` and `2e + 1` on edge `e`.
    pub(super) fn of_intrinsic(tri: &IntrinsicTriangulation) -> Self {
        let nh = 2 * tri.num_edges() as u32;
        let mut corners = vec![Vec::new(); tri.num_vertices()];
        for h in 0..nh {
            corners[tri.halfedge_tail(h)].push(h);
        }
        Self {
            next: (0..nh).map(|h| tri.next_halfedge(h)).collect(),
            twin: (0..nh).map(|h| h ^ 1).collect(),
            edge: (0..nh).map(|h| h >> 1).collect(),
            face: (0..nh).map(|h| tri.halfedge_face(h).map_or(u32::MAX, |f| f as u32)).collect(),
            canonical: (0..nh).map(|h| h & 1 == 0).collect(),
            faces: (0..tri.num_faces()).map(|f| tri.face_halfedges(f)).collect(),
            corners,
            num_edges: tri.num_edges(),
        }
    }

    #[inline]
    pub(super) fn prev(&self, h: u32) -> u32 {
        self.next[self.next[h as usize] as usize]
    }
    #[inline]
    pub(super) fn edge_of(&self, h: u32) -> usize {
        self.edge[h as usize] as usize
    }
}
