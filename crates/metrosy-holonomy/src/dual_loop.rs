//! Dual loops: closed paths of faces, recorded by the halfedges they cross (DESIGN §2).

use metrosy_mesh::{EdgeData, FaceId, HalfedgeId, HalfedgeMesh, VertexId};

/// Why a sequence of halfedges, faces or vertices is not a dual loop.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum LoopError {
    /// No halfedge (or a face sequence that crosses nothing).
    #[error("a dual loop needs at least one crossing")]
    Empty,
    /// A halfedge index beyond the mesh.
    #[error("{halfedge} at position {position} is not in the mesh ({halfedges} halfedges)")]
    HalfedgeOutOfRange {
        /// Position in the sequence.
        position: usize,
        /// The halfedge.
        halfedge: HalfedgeId,
        /// Halfedges of the mesh.
        halfedges: usize,
    },
    /// A crossing of a boundary edge: there is no face on one side.
    #[error("{halfedge} at position {position} lies on the boundary: a dual loop cannot cross it")]
    BoundaryHalfedge {
        /// Position in the sequence.
        position: usize,
        /// The halfedge.
        halfedge: HalfedgeId,
    },
    /// `face(twin h_i) ≠ face(h_{i+1})`.
    #[error("{halfedge} at position {position} enters {entered}, but the next crossing {next} leaves {left}")]
    NotConsecutive {
        /// Position in the sequence.
        position: usize,
        /// The halfedge at that position.
        halfedge: HalfedgeId,
        /// The face it enters.
        entered: FaceId,
        /// The next halfedge (cyclically).
        next: HalfedgeId,
        /// The face that one leaves.
        left: FaceId,
    },
    /// A face index beyond the mesh.
    #[error("{face} at position {position} is not in the mesh ({faces} faces)")]
    FaceOutOfRange {
        /// Position in the sequence.
        position: usize,
        /// The face.
        face: FaceId,
        /// Faces of the mesh.
        faces: usize,
    },
    /// Consecutive faces of a face sequence that share no edge.
    #[error("faces {face} (position {position}) and {next} share no edge")]
    FacesNotAdjacent {
        /// Position in the sequence.
        position: usize,
        /// The face at that position.
        face: FaceId,
        /// The next face (cyclically).
        next: FaceId,
    },
    /// A vertex index beyond the mesh.
    #[error("{vertex} at position {position} is not in the mesh ({vertices} vertices)")]
    VertexOutOfRange {
        /// Position in the sequence (0 for a single vertex).
        position: usize,
        /// The vertex.
        vertex: VertexId,
        /// Vertices of the mesh.
        vertices: usize,
    },
    /// A loop around a vertex that is on the boundary or used by no face.
    #[error("{vertex} is not an interior vertex: no dual loop goes around it")]
    NotInterior {
        /// The vertex.
        vertex: VertexId,
    },
    /// Consecutive vertices of a primal cycle that share no edge.
    #[error("vertices {from} (position {position}) and {to} share no edge")]
    VerticesNotAdjacent {
        /// Position in the sequence.
        position: usize,
        /// The vertex at that position.
        from: VertexId,
        /// The next vertex (cyclically).
        to: VertexId,
    },
    /// A primal cycle of fewer than two vertices.
    #[error("a primal cycle needs at least two vertices, got {got}")]
    ShortCycle {
        /// Vertices given.
        got: usize,
    },
    /// A primal path with no face on its left at a vertex (it runs along the boundary with the
    /// hole on its left).
    #[error("the primal path has no face on its left at {vertex} (position {position})")]
    NoFaceOnLeft {
        /// Position in the vertex sequence.
        position: usize,
        /// The vertex.
        vertex: VertexId,
    },
    /// The loop was built on a mesh with another number of halfedges.
    #[error("the loop was built on a mesh with {dual_loop} halfedges, this one has {mesh}")]
    OtherMesh {
        /// Halfedges of the loop's mesh.
        dual_loop: usize,
        /// Halfedges of the mesh given.
        mesh: usize,
    },
    /// Per-edge data of the wrong size.
    #[error("{got} edge values given for a mesh with {expected} edges")]
    EdgeDataSize {
        /// Values given.
        got: usize,
        /// Edges of the mesh.
        expected: usize,
    },
}

/// A closed sequence of crossings `h_1 … h_m` with `face(twin h_i) = face(h_{i+1})` (cyclically):
/// crossing `h` leaves `face(h)` through the edge of `h` into `face(twin h)`.
///
/// Always valid for the mesh it was built on; it remembers that mesh's halfedge count so that
/// data of another mesh is rejected rather than misread.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DualLoop {
    halfedges: Vec<HalfedgeId>,
    mesh_halfedges: usize,
}

impl DualLoop {
    /// Validates a crossing sequence.
    pub fn new(mesh: &HalfedgeMesh, halfedges: Vec<HalfedgeId>) -> Result<Self, LoopError> {
        if halfedges.is_empty() {
            return Err(LoopError::Empty);
        }
        let n = mesh.num_halfedges();
        for (position, &h) in halfedges.iter().enumerate() {
            if h.index() >= n {
                return Err(LoopError::HalfedgeOutOfRange { position, halfedge: h, halfedges: n });
            }
            if mesh.is_boundary_halfedge(h) || mesh.is_boundary_halfedge(mesh.twin(h)) {
                return Err(LoopError::BoundaryHalfedge { position, halfedge: h });
            }
        }
        for (position, &h) in halfedges.iter().enumerate() {
            let next = halfedges[(position + 1) % halfedges.len()];
            let entered = mesh.opposite_face(h).expect("checked: interior");
            let left = mesh.face(next).expect("checked: interior");
            if entered != left {
                return Err(LoopError::NotConsecutive { position, halfedge: h, entered, next, left });
            }
        }
        Ok(Self { halfedges, mesh_halfedges: n })
    }

    /// The counter-clockwise loop around interior vertex `v`: it crosses the halfedges pointing
    /// into `v`, in counter-clockwise order (`mesh.incoming(v)`).
    pub fn around_vertex(mesh: &HalfedgeMesh, v: VertexId) -> Result<Self, LoopError> {
        if v.index() >= mesh.num_vertices() {
            return Err(LoopError::VertexOutOfRange { position: 0, vertex: v, vertices: mesh.num_vertices() });
        }
        if !mesh.is_interior_vertex(v) {
            return Err(LoopError::NotInterior { vertex: v });
        }
        Self::new(mesh, mesh.incoming(v).collect())
    }

    /// The loop through the faces `f_1 … f_k` in order (closed: `f_k` is followed by `f_1`);
    /// consecutive faces must share an edge (the first shared edge in `f_i`'s order is crossed).
    pub fn from_faces(mesh: &HalfedgeMesh, faces: &[FaceId]) -> Result<Self, LoopError> {
        if faces.is_empty() {
            return Err(LoopError::Empty);
        }
        for (position, &face) in faces.iter().enumerate() {
            if face.index() >= mesh.num_faces() {
                return Err(LoopError::FaceOutOfRange { position, face, faces: mesh.num_faces() });
            }
        }
        let mut halfedges = Vec::with_capacity(faces.len());
        for (position, &face) in faces.iter().enumerate() {
            let next = faces[(position + 1) % faces.len()];
            let h = mesh
                .face_halfedges(face)
                .into_iter()
                .find(|&h| mesh.opposite_face(h) == Some(next))
                .ok_or(LoopError::FacesNotAdjacent { position, face, next })?;
            halfedges.push(h);
        }
        Self::new(mesh, halfedges)
    }

    /// A dual loop homotopic to the closed primal path `v_0 → v_1 → … → v_{k−1} → v_0`.
    ///
    /// Convention: the path is pushed off to its **left**. At each `v_i` the loop passes through
    /// the faces on the left of the path, between the outgoing edge `v_i → v_{i+1}` and the
    /// incoming edge `v_{i−1} → v_i` (turning clockwise about `v_i`), so it crosses the edges at
    /// `v_i` that point into the left side. It therefore runs parallel to the path, in the same
    /// direction, and crosses every primal cycle as the path does. A path that goes straight back
    /// (`v_{i−1} = v_{i+1}`) is wrapped all the way round `v_i` on its left. Fails when a face on
    /// the left is missing (the path runs along the boundary with the hole on its left) or when
    /// the path bounds a single face on its left (nothing to cross).
    pub fn from_vertex_cycle(mesh: &HalfedgeMesh, vertices: &[VertexId]) -> Result<Self, LoopError> {
        let k = vertices.len();
        if k < 2 {
            return Err(LoopError::ShortCycle { got: k });
        }
        for (position, &vertex) in vertices.iter().enumerate() {
            if vertex.index() >= mesh.num_vertices() {
                return Err(LoopError::VertexOutOfRange { position, vertex, vertices: mesh.num_vertices() });
            }
        }
        // The halfedge v_i → v_{i+1} for every i.
        let mut path = Vec::with_capacity(k);
        for (position, &from) in vertices.iter().enumerate() {
            let to = vertices[(position + 1) % k];
            let h = mesh.outgoing(from).find(|&h| mesh.head(h) == to).ok_or(LoopError::VerticesNotAdjacent {
                position,
                from,
                to,
            })?;
            path.push(h);
        }
        let mut halfedges = Vec::new();
        for i in 0..k {
            let incoming = path[(i + k - 1) % k];
            let outgoing = path[i];
            // Outgoing halfedges o_0 = outgoing, o_1, … counter-clockwise until o_j = twin(incoming);
            // the faces face(o_0) … face(o_{j−1}) are on the left; walking them from the incoming
            // side crosses o_{j−1}, …, o_1.
            let stop = mesh.twin(incoming);
            let mut sweep = Vec::new();
            let mut o = outgoing;
            loop {
                if mesh.is_boundary_halfedge(o) {
                    return Err(LoopError::NoFaceOnLeft { position: i, vertex: vertices[i] });
                }
                // Next outgoing counter-clockwise.
                o = mesh.twin(mesh.prev(o));
                if o == stop {
                    break;
                }
                sweep.push(o);
            }
            halfedges.extend(sweep.into_iter().rev());
        }
        // Where the path turns sharply the sweeps can step into a face and straight back out;
        // cancelling those pairs keeps the homotopy class and leaves a loop without backtracks.
        Self::new(mesh, cancel_backtracks(mesh, halfedges))
    }

    /// The same loop with every backtrack (crossing `h` then straight back across `twin h`)
    /// cancelled, cyclically; homotopic to this one. `None` if nothing is left (the loop was
    /// contractible by backtracks alone).
    pub fn without_backtracks(&self, mesh: &HalfedgeMesh) -> Option<Self> {
        let reduced = cancel_backtracks(mesh, self.halfedges.clone());
        (!reduced.is_empty()).then_some(Self { halfedges: reduced, mesh_halfedges: self.mesh_halfedges })
    }

    /// The crossings `h_1 … h_m`.
    pub fn halfedges(&self) -> &[HalfedgeId] {
        &self.halfedges
    }
    /// Number of crossings (= number of faces visited, with repetition).
    pub fn len(&self) -> usize {
        self.halfedges.len()
    }
    /// Always `false`: a dual loop has at least one crossing.
    pub fn is_empty(&self) -> bool {
        self.halfedges.is_empty()
    }
    /// Number of halfedges of the mesh the loop was built on.
    pub fn mesh_halfedges(&self) -> usize {
        self.mesh_halfedges
    }
    /// The faces visited: `face(h_i)` for every crossing, in order.
    pub fn faces(&self) -> impl ExactSizeIterator<Item = FaceId> + '_ {
        // Crossed halfedges are face halfedges, and face f owns halfedges 3f..3f+3.
        self.halfedges.iter().map(|&h| FaceId(h.0 / 3))
    }
    /// The face the loop starts in, `face(h_1)`.
    pub fn first_face(&self) -> FaceId {
        FaceId(self.halfedges[0].0 / 3)
    }
    /// The same loop in the opposite direction.
    pub fn reversed(&self, mesh: &HalfedgeMesh) -> Self {
        Self {
            halfedges: self.halfedges.iter().rev().map(|&h| mesh.twin(h)).collect(),
            mesh_halfedges: self.mesh_halfedges,
        }
    }
    /// The same loop started at crossing `start` (mod its length).
    pub fn rotated(&self, start: usize) -> Self {
        let mut halfedges = self.halfedges.clone();
        halfedges.rotate_left(start % self.halfedges.len());
        Self { halfedges, mesh_halfedges: self.mesh_halfedges }
    }

    /// Length in the metric `lengths`: the polygon through the midpoints of the crossed edges,
    /// straight inside each face. In a triangle the segment between the midpoints of two sides is
    /// half the third side, so no layout is needed; a crossing straight back costs 0.
    pub fn length(&self, mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Result<f64, LoopError> {
        if lengths.len() != mesh.num_edges() {
            return Err(LoopError::EdgeDataSize { got: lengths.len(), expected: mesh.num_edges() });
        }
        if mesh.num_halfedges() != self.mesh_halfedges {
            return Err(LoopError::OtherMesh { dual_loop: self.mesh_halfedges, mesh: mesh.num_halfedges() });
        }
        Ok(midpoint_length(mesh, lengths, &self.halfedges))
    }
}

/// The midpoint-polygon length of a (validated) crossing sequence.
pub(crate) fn midpoint_length(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>, halfedges: &[HalfedgeId]) -> f64 {
    let m = halfedges.len();
    (0..m)
        .map(|i| {
            let entered = mesh.twin(halfedges[i]);
            let leaving = halfedges[(i + 1) % m];
            if entered == leaving {
                0.0
            } else {
                // The third side of the face: neither the entered nor the left one.
                let third = if mesh.next(entered) == leaving { mesh.prev(entered) } else { mesh.next(entered) };
                0.5 * lengths[mesh.edge(third)]
            }
        })
        .sum()
}

/// Cancels consecutive pairs `h, twin h` (also across the end of the cycle).
fn cancel_backtracks(mesh: &HalfedgeMesh, halfedges: Vec<HalfedgeId>) -> Vec<HalfedgeId> {
    let mut stack: Vec<HalfedgeId> = Vec::with_capacity(halfedges.len());
    for h in halfedges {
        if stack.last().is_some_and(|&top| mesh.twin(top) == h) {
            stack.pop();
        } else {
            stack.push(h);
        }
    }
    // Cyclic ends: the last crossing undone by the first.
    let mut start = 0;
    while stack.len() - start >= 2 && mesh.twin(stack[stack.len() - 1]) == stack[start] {
        stack.pop();
        start += 1;
    }
    stack.drain(..start);
    stack
}

#[cfg(test)]
mod backtrack_tests {
    use super::*;
    use metrosy_mesh::shapes;

    #[test]
    fn backtracks_cancel_cyclically() {
        let mesh = shapes::icosphere(1);
        let around = DualLoop::around_vertex(&mesh, VertexId(0)).unwrap();
        let mut h = around.halfedges().to_vec();
        // Step into the next face and straight back, in the middle and across the end.
        let detour = mesh.next(mesh.twin(h[2]));
        h.insert(3, detour);
        h.insert(4, mesh.twin(detour));
        let with = DualLoop::new(&mesh, h).unwrap();
        assert_eq!(with.without_backtracks(&mesh).unwrap().halfedges(), around.halfedges());
        let there_and_back = DualLoop::new(&mesh, vec![detour, mesh.twin(detour)]).unwrap();
        assert!(there_and_back.without_backtracks(&mesh).is_none());
    }
}
