//! Halfedge connectivity of an oriented manifold triangle mesh, and its navigation.

use crate::ids::{EdgeData, EdgeId, FaceData, FaceId, HalfedgeData, HalfedgeId, VertexData, VertexId};

pub(crate) const INVALID: u32 = u32::MAX;

/// Connectivity of an oriented manifold triangle mesh, possibly with boundary.
///
/// Face `f` owns halfedges `3f`, `3f + 1`, `3f + 2`, running from its corner 0 to 1, 1 to 2 and
/// 2 to 0, so a face's first halfedge (its frame origin) is `3f`. Boundary halfedges, which have
/// no face, follow; around a boundary loop they run with the hole on their left.
#[derive(Clone, Debug)]
pub struct HalfedgeMesh {
    pub(crate) n_vertices: usize,
    pub(crate) n_faces: usize,
    /// Tail vertex of every halfedge.
    pub(crate) tail: Vec<u32>,
    pub(crate) twin: Vec<u32>,
    pub(crate) edge: Vec<u32>,
    /// Next and previous of boundary halfedges, indexed by `h - 3F`.
    pub(crate) boundary_next: Vec<u32>,
    pub(crate) boundary_prev: Vec<u32>,
    /// One halfedge per edge: the face halfedge of lowest index.
    pub(crate) edge_halfedge: Vec<u32>,
    /// An outgoing halfedge per vertex: the outgoing boundary halfedge on the boundary,
    /// `INVALID` for unreferenced vertices.
    pub(crate) vertex_halfedge: Vec<u32>,
    /// The connected components, found on first use: the connectivity never changes, and the
    /// metric, the homology basis and the field each ask for them.
    pub(crate) components: std::sync::OnceLock<crate::mesh::Components>,
}

impl HalfedgeMesh {
    /// Number of vertices, unreferenced ones included.
    #[inline]
    pub fn num_vertices(&self) -> usize {
        self.n_vertices
    }
    /// Number of faces.
    #[inline]
    pub fn num_faces(&self) -> usize {
        self.n_faces
    }
    /// Number of edges.
    #[inline]
    pub fn num_edges(&self) -> usize {
        self.edge_halfedge.len()
    }
    /// Number of halfedges, boundary halfedges included.
    #[inline]
    pub fn num_halfedges(&self) -> usize {
        self.tail.len()
    }
    /// Number of boundary halfedges (= boundary edges).
    #[inline]
    pub fn num_boundary_halfedges(&self) -> usize {
        self.boundary_next.len()
    }

    /// All vertex handles.
    pub fn vertices(&self) -> impl ExactSizeIterator<Item = VertexId> + use<> {
        (0..self.n_vertices).map(VertexId::new)
    }
    /// All face handles.
    pub fn faces(&self) -> impl ExactSizeIterator<Item = FaceId> + use<> {
        (0..self.n_faces).map(FaceId::new)
    }
    /// All edge handles.
    pub fn edges(&self) -> impl ExactSizeIterator<Item = EdgeId> + use<> {
        (0..self.num_edges()).map(EdgeId::new)
    }
    /// All halfedge handles, face halfedges first.
    pub fn halfedges(&self) -> impl ExactSizeIterator<Item = HalfedgeId> + use<> {
        (0..self.num_halfedges()).map(HalfedgeId::new)
    }
    /// The boundary halfedges.
    pub fn boundary_halfedges(&self) -> impl ExactSizeIterator<Item = HalfedgeId> + use<> {
        (3 * self.n_faces..self.num_halfedges()).map(HalfedgeId::new)
    }

    /// Whether `h` has no face.
    #[inline]
    pub fn is_boundary_halfedge(&self, h: HalfedgeId) -> bool {
        h.index() >= 3 * self.n_faces
    }
    /// The face on the left of `h`, `None` on the boundary.
    #[inline]
    pub fn face(&self, h: HalfedgeId) -> Option<FaceId> {
        (h.index() < 3 * self.n_faces).then_some(FaceId(h.0 / 3))
    }
    /// The next halfedge counter-clockwise in `face(h)` (or along the boundary loop).
    #[inline]
    pub fn next(&self, h: HalfedgeId) -> HalfedgeId {
        let i = h.index();
        if i < 3 * self.n_faces {
            HalfedgeId::new(i - i % 3 + (i + 1) % 3)
        } else {
            HalfedgeId(self.boundary_next[i - 3 * self.n_faces])
        }
    }
    /// The previous halfedge in `face(h)` (or along the boundary loop).
    #[inline]
    pub fn prev(&self, h: HalfedgeId) -> HalfedgeId {
        let i = h.index();
        if i < 3 * self.n_faces {
            HalfedgeId::new(i - i % 3 + (i + 2) % 3)
        } else {
            HalfedgeId(self.boundary_prev[i - 3 * self.n_faces])
        }
    }
    /// The opposite halfedge of the same edge.
    #[inline]
    pub fn twin(&self, h: HalfedgeId) -> HalfedgeId {
        HalfedgeId(self.twin[h.index()])
    }
    /// The vertex `h` starts at.
    #[inline]
    pub fn tail(&self, h: HalfedgeId) -> VertexId {
        VertexId(self.tail[h.index()])
    }
    /// The vertex `h` ends at.
    #[inline]
    pub fn head(&self, h: HalfedgeId) -> VertexId {
        VertexId(self.tail[self.twin[h.index()] as usize])
    }
    /// The edge of `h`.
    #[inline]
    pub fn edge(&self, h: HalfedgeId) -> EdgeId {
        EdgeId(self.edge[h.index()])
    }
    /// The canonical halfedge of `e` (always has a face).
    #[inline]
    pub fn edge_halfedge(&self, e: EdgeId) -> HalfedgeId {
        HalfedgeId(self.edge_halfedge[e.index()])
    }
    /// Both end points of `e`, tail of its canonical halfedge first.
    #[inline]
    pub fn edge_vertices(&self, e: EdgeId) -> [VertexId; 2] {
        let h = self.edge_halfedge(e);
        [self.tail(h), self.head(h)]
    }
    /// Whether `e` has a face on one side only.
    #[inline]
    pub fn is_boundary_edge(&self, e: EdgeId) -> bool {
        self.is_boundary_halfedge(self.twin(self.edge_halfedge(e)))
    }
    /// The first halfedge of `f`: the origin of its angle frame.
    #[inline]
    pub fn face_halfedge(&self, f: FaceId) -> HalfedgeId {
        HalfedgeId(3 * f.0)
    }
    /// The three halfedges of `f`, counter-clockwise from its first.
    #[inline]
    pub fn face_halfedges(&self, f: FaceId) -> [HalfedgeId; 3] {
        let h = 3 * f.0;
        [HalfedgeId(h), HalfedgeId(h + 1), HalfedgeId(h + 2)]
    }
    /// The three corners of `f`, in input order.
    #[inline]
    pub fn face_vertices(&self, f: FaceId) -> [VertexId; 3] {
        let h = 3 * f.index();
        [VertexId(self.tail[h]), VertexId(self.tail[h + 1]), VertexId(self.tail[h + 2])]
    }
    /// The three edges of `f`, in the order of its halfedges.
    #[inline]
    pub fn face_edges(&self, f: FaceId) -> [EdgeId; 3] {
        self.face_halfedges(f).map(|h| self.edge(h))
    }
    /// An outgoing halfedge of `v` (the boundary one for boundary vertices); `None` if no face uses `v`.
    #[inline]
    pub fn vertex_halfedge(&self, v: VertexId) -> Option<HalfedgeId> {
        let h = self.vertex_halfedge[v.index()];
        (h != INVALID).then_some(HalfedgeId(h))
    }
    /// Whether `v` is used by a face.
    #[inline]
    pub fn is_referenced(&self, v: VertexId) -> bool {
        self.vertex_halfedge[v.index()] != INVALID
    }
    /// Whether `v` lies on the boundary.
    #[inline]
    pub fn is_boundary_vertex(&self, v: VertexId) -> bool {
        self.vertex_halfedge(v).is_some_and(|h| self.is_boundary_halfedge(h))
    }
    /// Whether `v` is used by a face and does not lie on the boundary.
    #[inline]
    pub fn is_interior_vertex(&self, v: VertexId) -> bool {
        self.vertex_halfedge(v).is_some_and(|h| !self.is_boundary_halfedge(h))
    }

    /// Outgoing halfedges of `v`, counter-clockwise; on the boundary it starts with the outgoing
    /// boundary halfedge. Empty for unreferenced vertices.
    pub fn outgoing(&self, v: VertexId) -> Outgoing<'_> {
        let start = self.vertex_halfedge(v);
        Outgoing { mesh: self, start, current: start }
    }
    /// Incoming halfedges of `v`, counter-clockwise: the halfedges crossed, in order, by the
    /// counter-clockwise dual loop around `v` (only the face ones matter for interior vertices).
    pub fn incoming(&self, v: VertexId) -> impl Iterator<Item = HalfedgeId> + '_ {
        self.outgoing(v).map(|h| self.prev(h))
    }
    /// Faces around `v`, counter-clockwise.
    pub fn vertex_faces(&self, v: VertexId) -> impl Iterator<Item = FaceId> + '_ {
        self.outgoing(v).filter_map(|h| self.face(h))
    }
    /// Neighbouring vertices of `v`, counter-clockwise.
    pub fn vertex_neighbors(&self, v: VertexId) -> impl Iterator<Item = VertexId> + '_ {
        self.outgoing(v).map(|h| self.head(h))
    }
    /// Number of edges at `v`.
    pub fn valence(&self, v: VertexId) -> usize {
        self.outgoing(v).count()
    }
    /// The halfedges of the boundary loop through boundary halfedge `h`, starting at `h`.
    pub fn boundary_loop_from(&self, h: HalfedgeId) -> impl Iterator<Item = HalfedgeId> + '_ {
        let mut cur = Some(h);
        std::iter::from_fn(move || {
            let c = cur?;
            let n = self.next(c);
            cur = (n != h).then_some(n);
            Some(c)
        })
    }
    /// The face across halfedge `h` (the face of its twin), if any.
    #[inline]
    pub fn opposite_face(&self, h: HalfedgeId) -> Option<FaceId> {
        self.face(self.twin(h))
    }

    /// Per-vertex data filled with `value`.
    pub fn vertex_data<T: Clone>(&self, value: T) -> VertexData<T> {
        VertexData::filled(self.n_vertices, value)
    }
    /// Per-face data filled with `value`.
    pub fn face_data<T: Clone>(&self, value: T) -> FaceData<T> {
        FaceData::filled(self.n_faces, value)
    }
    /// Per-edge data filled with `value`.
    pub fn edge_data<T: Clone>(&self, value: T) -> EdgeData<T> {
        EdgeData::filled(self.num_edges(), value)
    }
    /// Per-halfedge data filled with `value`.
    pub fn halfedge_data<T: Clone>(&self, value: T) -> HalfedgeData<T> {
        HalfedgeData::filled(self.num_halfedges(), value)
    }
    /// The triangles as vertex triples, in face order.
    pub fn triangles(&self) -> Vec<[u32; 3]> {
        self.faces().map(|f| self.face_vertices(f).map(|v| v.0)).collect()
    }
}

/// Counter-clockwise circulator over the outgoing halfedges of a vertex.
#[derive(Clone)]
pub struct Outgoing<'a> {
    mesh: &'a HalfedgeMesh,
    start: Option<HalfedgeId>,
    current: Option<HalfedgeId>,
}

impl Iterator for Outgoing<'_> {
    type Item = HalfedgeId;
    #[inline]
    fn next(&mut self) -> Option<HalfedgeId> {
        let h = self.current?;
        let n = self.mesh.twin(self.mesh.prev(h));
        self.current = (Some(n) != self.start).then_some(n);
        Some(h)
    }
}

impl std::fmt::Debug for Outgoing<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Outgoing").field("start", &self.start).field("current", &self.current).finish_non_exhaustive()
    }
}
