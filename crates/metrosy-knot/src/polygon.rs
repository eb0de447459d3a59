//! Polygon meshes with edge adjacency: the canvas of a knot. Quads, triangles and mixed meshes,
//! with or without boundary; every face keeps its polygon (no triangulation).

use metrosy_mesh::io::PolygonSoup;
use metrosy_mesh::{EdgeId, FaceId, HalfedgeId, VertexId};
use nalgebra::Point3;
use std::collections::HashMap;

/// Why a polygon soup does not make a polygon mesh a knot can be laid on.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PolygonMeshError {
    /// A face with fewer than three corners.
    #[error("face {face} has {corners} corners (at least 3 are needed)")]
    TooFewCorners {
        /// The face.
        face: usize,
        /// Its number of corners.
        corners: usize,
    },
    /// A face refers to a vertex that does not exist.
    #[error("face {face} refers to vertex {vertex}, but there are {count} vertices")]
    VertexOutOfRange {
        /// The face.
        face: usize,
        /// The vertex index.
        vertex: u32,
        /// Number of vertices.
        count: usize,
    },
    /// A face visits one vertex twice.
    #[error("face {face} visits vertex {vertex} twice")]
    RepeatedCorner {
        /// The face.
        face: usize,
        /// The vertex.
        vertex: u32,
    },
    /// A vertex position that is not finite.
    #[error("vertex {vertex} has a non-finite position")]
    NonFinitePosition {
        /// The vertex.
        vertex: usize,
    },
    /// An edge used by more than two faces, or twice in the same direction (the faces around it
    /// are not consistently oriented, or the surface is non-orientable there).
    #[error("edge {a}–{b} is used {uses} times ({same_direction} in the same direction): not an oriented 2-manifold")]
    NonManifoldEdge {
        /// One endpoint.
        a: u32,
        /// The other.
        b: u32,
        /// Faces using it.
        uses: usize,
        /// Largest number of faces using it in one direction.
        same_direction: usize,
    },
    /// The mesh has no faces.
    #[error("the mesh has no faces")]
    Empty,
    /// More elements than 32-bit ids can name.
    #[error("too many elements ({0}) for 32-bit ids")]
    TooLarge(usize),
}

/// An oriented polygon mesh: face `f` owns halfedges `face_start[f] .. face_start[f + 1]`, the
/// `i`-th going from its `i`-th corner to the next; each edge has one or two halfedges.
#[derive(Clone, Debug)]
pub struct PolygonMesh {
    positions: Vec<Point3<f64>>,
    face_start: Vec<usize>,
    origin: Vec<VertexId>,
    face_of: Vec<FaceId>,
    twin: Vec<Option<HalfedgeId>>,
    edge_of: Vec<EdgeId>,
    edge_halfedge: Vec<HalfedgeId>,
}

impl PolygonMesh {
    /// Builds the mesh from positions and faces (corners counter-clockwise seen from outside,
    /// consistently); fails on the first problem found, naming it.
    pub fn new(positions: Vec<Point3<f64>>, faces: &[Vec<u32>]) -> Result<Self, PolygonMeshError> {
        if faces.is_empty() {
            return Err(PolygonMeshError::Empty);
        }
        if let Some(vertex) = positions.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
            return Err(PolygonMeshError::NonFinitePosition { vertex });
        }
        let total: usize = faces.iter().map(Vec::len).sum();
        if total >= u32::MAX as usize || positions.len() >= u32::MAX as usize {
            return Err(PolygonMeshError::TooLarge(total.max(positions.len())));
        }
        let mut face_start = Vec::with_capacity(faces.len() + 1);
        let mut origin = Vec::with_capacity(total);
        let mut face_of = Vec::with_capacity(total);
        for (f, face) in faces.iter().enumerate() {
            if face.len() < 3 {
                return Err(PolygonMeshError::TooFewCorners { face: f, corners: face.len() });
            }
            for (i, &v) in face.iter().enumerate() {
                if v as usize >= positions.len() {
                    return Err(PolygonMeshError::VertexOutOfRange { face: f, vertex: v, count: positions.len() });
                }
                if face[..i].contains(&v) {
                    return Err(PolygonMeshError::RepeatedCorner { face: f, vertex: v });
                }
            }
            face_start.push(origin.len());
            origin.extend(face.iter().map(|&v| VertexId(v)));
            face_of.extend(std::iter::repeat_n(FaceId::new(f), face.len()));
        }
        face_start.push(origin.len());
        let mut mesh = Self {
            positions,
            face_start,
            origin,
            face_of,
            twin: vec![None; total],
            edge_of: vec![EdgeId(0); total],
            edge_halfedge: Vec::new(),
        };
        // Directed (origin, target) → halfedge; a second use in one direction is an error.
        let mut directed: HashMap<(u32, u32), HalfedgeId> = HashMap::with_capacity(total);
        for h in (0..total).map(HalfedgeId::new) {
            let key = (mesh.origin(h).0, mesh.target(h).0);
            if directed.insert(key, h).is_some() {
                let uses = 2 + usize::from(directed.contains_key(&(key.1, key.0)));
                return Err(PolygonMeshError::NonManifoldEdge { a: key.0, b: key.1, uses, same_direction: 2 });
            }
        }
        for h in (0..total).map(HalfedgeId::new) {
            let (a, b) = (mesh.origin(h).0, mesh.target(h).0);
            let twin = directed.get(&(b, a)).copied();
            mesh.twin[h.index()] = twin;
            if twin.is_none_or(|t| h < t) {
                let e = EdgeId::new(mesh.edge_halfedge.len());
                mesh.edge_halfedge.push(h);
                mesh.edge_of[h.index()] = e;
                if let Some(t) = twin {
                    mesh.edge_of[t.index()] = e;
                }
            }
        }
        Ok(mesh)
    }

    /// Builds the mesh of a polygon soup read from a file.
    pub fn from_soup(soup: &PolygonSoup) -> Result<Self, PolygonMeshError> {
        Self::new(soup.positions.clone(), &soup.faces)
    }

    /// Number of faces.
    pub fn num_faces(&self) -> usize {
        self.face_start.len() - 1
    }
    /// Number of halfedges (face corners).
    pub fn num_halfedges(&self) -> usize {
        self.origin.len()
    }
    /// Number of edges.
    pub fn num_edges(&self) -> usize {
        self.edge_halfedge.len()
    }
    /// Number of vertices (referenced or not).
    pub fn num_vertices(&self) -> usize {
        self.positions.len()
    }
    /// Vertex positions.
    pub fn positions(&self) -> &[Point3<f64>] {
        &self.positions
    }
    /// Position of a vertex.
    pub fn position(&self, v: VertexId) -> &Point3<f64> {
        &self.positions[v.index()]
    }
    /// Faces.
    pub fn faces(&self) -> impl ExactSizeIterator<Item = FaceId> + use<> {
        (0..self.num_faces()).map(FaceId::new)
    }
    /// Edges.
    pub fn edges(&self) -> impl ExactSizeIterator<Item = EdgeId> + use<> {
        (0..self.num_edges()).map(EdgeId::new)
    }
    /// The halfedges of a face, in order.
    pub fn face_halfedges(&self, f: FaceId) -> impl ExactSizeIterator<Item = HalfedgeId> + use<> {
        (self.face_start[f.index()]..self.face_start[f.index() + 1]).map(HalfedgeId::new)
    }
    /// The corners (vertices) of a face, in order.
    pub fn face_vertices(&self, f: FaceId) -> &[VertexId] {
        &self.origin[self.face_start[f.index()]..self.face_start[f.index() + 1]]
    }
    /// The position of a halfedge in its face (0 for the face's first).
    pub fn corner_index(&self, h: HalfedgeId) -> usize {
        h.index() - self.face_start[self.face(h).index()]
    }
    /// The face of a halfedge.
    pub fn face(&self, h: HalfedgeId) -> FaceId {
        self.face_of[h.index()]
    }
    /// The next halfedge around its face.
    pub fn next(&self, h: HalfedgeId) -> HalfedgeId {
        let f = self.face(h).index();
        let i = h.index() + 1;
        HalfedgeId::new(if i == self.face_start[f + 1] { self.face_start[f] } else { i })
    }
    /// The previous halfedge around its face.
    pub fn prev(&self, h: HalfedgeId) -> HalfedgeId {
        let f = self.face(h).index();
        let i = h.index();
        HalfedgeId::new(if i == self.face_start[f] { self.face_start[f + 1] - 1 } else { i - 1 })
    }
    /// The opposite halfedge, `None` on the boundary.
    pub fn twin(&self, h: HalfedgeId) -> Option<HalfedgeId> {
        self.twin[h.index()]
    }
    /// The vertex a halfedge leaves.
    pub fn origin(&self, h: HalfedgeId) -> VertexId {
        self.origin[h.index()]
    }
    /// The vertex a halfedge reaches.
    pub fn target(&self, h: HalfedgeId) -> VertexId {
        self.origin[self.next(h).index()]
    }
    /// The edge of a halfedge.
    pub fn edge(&self, h: HalfedgeId) -> EdgeId {
        self.edge_of[h.index()]
    }
    /// One halfedge of an edge (the one of lower index).
    pub fn edge_halfedge(&self, e: EdgeId) -> HalfedgeId {
        self.edge_halfedge[e.index()]
    }
    /// The endpoints of an edge.
    pub fn edge_vertices(&self, e: EdgeId) -> [VertexId; 2] {
        let h = self.edge_halfedge(e);
        [self.origin(h), self.target(h)]
    }
    /// Whether an edge has a single face.
    pub fn is_boundary_edge(&self, e: EdgeId) -> bool {
        self.twin(self.edge_halfedge(e)).is_none()
    }
    /// The edge joining two vertices, if any (a linear scan of one vertex's faces is avoided by
    /// building the map once: use [`PolygonMesh::edge_map`] for many look-ups).
    pub fn edge_map(&self) -> HashMap<(u32, u32), EdgeId> {
        self.edges()
            .map(|e| {
                let [a, b] = self.edge_vertices(e);
                ((a.0.min(b.0), a.0.max(b.0)), e)
            })
            .collect()
    }
    /// The mean edge length.
    pub fn mean_edge_length(&self) -> f64 {
        let sum: f64 = self
            .edges()
            .map(|e| {
                let [a, b] = self.edge_vertices(e);
                (self.position(b) - self.position(a)).norm()
            })
            .sum();
        sum / self.num_edges().max(1) as f64
    }
    /// The mean length of a face's edges: the local length unit of a knot there.
    pub fn face_mean_edge_length(&self, f: FaceId) -> f64 {
        let c = self.face_vertices(f);
        let n = c.len();
        (0..n).map(|i| (self.position(c[(i + 1) % n]) - self.position(c[i])).norm()).sum::<f64>() / n.max(1) as f64
    }
    /// The signed volume enclosed by the fan-triangulated faces (positive when a closed mesh's
    /// faces turn outwards; meaningless for an open one).
    pub fn signed_volume(&self) -> f64 {
        self.fan_triangles()
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|v| self.positions[v as usize].coords);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum()
    }
    /// The midpoint of an edge.
    pub fn midpoint(&self, e: EdgeId) -> Point3<f64> {
        let [a, b] = self.edge_vertices(e);
        nalgebra::center(self.position(a), self.position(b))
    }
    /// Diagonal of the bounding box.
    pub fn bounding_diagonal(&self) -> f64 {
        let mut lo = Point3::from([f64::INFINITY; 3]);
        let mut hi = Point3::from([f64::NEG_INFINITY; 3]);
        for f in self.faces() {
            for v in self.face_vertices(f) {
                let p = self.position(*v);
                lo = lo.inf(p);
                hi = hi.sup(p);
            }
        }
        (hi - lo).norm()
    }
    /// Euler characteristic V − E + F over referenced vertices.
    pub fn euler_characteristic(&self) -> i64 {
        let mut used = vec![false; self.num_vertices()];
        for v in &self.origin {
            used[v.index()] = true;
        }
        used.iter().filter(|&&u| u).count() as i64 - self.num_edges() as i64 + self.num_faces() as i64
    }
    /// The faces as vertex lists (for writing and rendering).
    pub fn polygons(&self) -> Vec<Vec<u32>> {
        self.faces().map(|f| self.face_vertices(f).iter().map(|v| v.0).collect()).collect()
    }
    /// Fan triangles of every face (for shading in pictures).
    pub fn fan_triangles(&self) -> Vec<[u32; 3]> {
        let mut out = Vec::new();
        for f in self.faces() {
            let c = self.face_vertices(f);
            for i in 2..c.len() {
                out.push([c[0].0, c[i - 1].0, c[i].0]);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square_pair() -> (Vec<Point3<f64>>, Vec<Vec<u32>>) {
        let p = [[0., 0.], [1., 0.], [2., 0.], [0., 1.], [1., 1.], [2., 1.]];
        let pos = p.iter().map(|q| Point3::new(q[0], q[1], 0.0)).collect();
        (pos, vec![vec![0, 1, 4, 3], vec![1, 2, 5], vec![1, 5, 4]])
    }

    #[test]
    fn adjacency_of_a_mixed_mesh() {
        let (p, f) = square_pair();
        let m = PolygonMesh::new(p, &f).unwrap();
        assert_eq!((m.num_faces(), m.num_halfedges(), m.num_edges()), (3, 10, 8));
        assert_eq!(m.euler_characteristic(), 1);
        let h = m.face_halfedges(FaceId(0)).nth(1).unwrap();
        assert_eq!((m.origin(h), m.target(h)), (VertexId(1), VertexId(4)));
        let t = m.twin(h).unwrap();
        assert_eq!((m.face(t), m.origin(t), m.target(t)), (FaceId(2), VertexId(4), VertexId(1)));
        assert_eq!(m.next(m.prev(h)), h);
        assert_eq!(m.edges().filter(|&e| m.is_boundary_edge(e)).count(), 6);
    }

    #[test]
    fn bad_soups_are_named() {
        let (p, _) = square_pair();
        let e = PolygonMesh::new(p.clone(), &[vec![0, 1]]).unwrap_err();
        assert_eq!(e, PolygonMeshError::TooFewCorners { face: 0, corners: 2 });
        let e = PolygonMesh::new(p.clone(), &[vec![0, 1, 9]]).unwrap_err();
        assert!(matches!(e, PolygonMeshError::VertexOutOfRange { vertex: 9, .. }));
        let e = PolygonMesh::new(p.clone(), &[vec![0, 1, 4, 1]]).unwrap_err();
        assert!(matches!(e, PolygonMeshError::RepeatedCorner { vertex: 1, .. }));
        let e = PolygonMesh::new(p.clone(), &[vec![0, 1, 4], vec![0, 1, 3]]).unwrap_err();
        assert!(matches!(e, PolygonMeshError::NonManifoldEdge { a: 0, b: 1, .. }), "{e}");
        assert_eq!(PolygonMesh::new(p, &[]).unwrap_err(), PolygonMeshError::Empty);
        let e = PolygonMesh::new(vec![Point3::new(f64::NAN, 0., 0.)], &[vec![0, 0, 0]]).unwrap_err();
        assert_eq!(e, PolygonMeshError::NonFinitePosition { vertex: 0 });
    }
}
