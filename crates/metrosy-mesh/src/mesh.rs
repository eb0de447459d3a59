//! [`SurfaceMesh`]: connectivity plus vertex positions, and its topology.

use crate::build::analyse;
use crate::halfedge::HalfedgeMesh;
use crate::ids::{FaceData, HalfedgeId, VertexData, VertexId};
use crate::problem::{MeshError, Problem};
use nalgebra::Point3;
use petgraph::unionfind::UnionFind;
use std::ops::Deref;

/// An oriented manifold triangle mesh (possibly with boundary and several components) embedded
/// in space.
///
/// Navigation comes from [`HalfedgeMesh`], which `SurfaceMesh` dereferences to.
#[derive(Clone, Debug)]
pub struct SurfaceMesh {
    connectivity: HalfedgeMesh,
    positions: VertexData<Point3<f64>>,
    warnings: Vec<Problem>,
}

impl Deref for SurfaceMesh {
    type Target = HalfedgeMesh;
    fn deref(&self) -> &HalfedgeMesh {
        &self.connectivity
    }
}

/// One boundary loop: its halfedges (boundary halfedges, hole on their left) in order.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundaryLoop {
    /// The boundary halfedges in order along the loop.
    pub halfedges: Vec<HalfedgeId>,
    /// Index of the component it bounds.
    pub component: usize,
}

/// One connected component and its topology.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Component {
    /// Number of faces.
    pub faces: usize,
    /// Number of (referenced) vertices.
    pub vertices: usize,
    /// Number of edges.
    pub edges: usize,
    /// Number of boundary loops.
    pub boundary_loops: usize,
    /// Euler characteristic V − E + F.
    pub euler_characteristic: i64,
    /// Genus (2 − χ − b) / 2.
    pub genus: i64,
}

/// Per-face component labels and the components.
#[derive(Clone, Debug)]
pub struct Components {
    /// Component index of every face.
    pub face_component: FaceData<u32>,
    /// The components, ordered by their lowest face.
    pub components: Vec<Component>,
}

impl SurfaceMesh {
    /// Builds a mesh from vertex positions and counter-clockwise triangles.
    ///
    /// Fails with every problem found when the input is not an oriented manifold triangle mesh;
    /// non-fatal problems (unreferenced vertices, zero-area faces) are kept in
    /// [`warnings`](Self::warnings). Nothing is repaired: see [`crate::repair`].
    ///
    /// ```
    /// use metrosy_mesh::SurfaceMesh;
    /// use nalgebra::Point3;
    /// let p = vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)];
    /// let mesh = SurfaceMesh::new(p, vec![[0, 1, 2]]).unwrap();
    /// assert_eq!((mesh.num_edges(), mesh.euler_characteristic()), (3, 1));
    /// ```
    pub fn new(positions: Vec<Point3<f64>>, triangles: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        match analyse(&positions, &triangles) {
            Ok((connectivity, warnings)) => {
                Ok(Self { connectivity, positions: VertexData::from_vec(positions), warnings })
            }
            Err(report) => Err(MeshError { report }),
        }
    }

    /// The connectivity.
    pub fn connectivity(&self) -> &HalfedgeMesh {
        &self.connectivity
    }
    /// Vertex positions.
    pub fn positions(&self) -> &VertexData<Point3<f64>> {
        &self.positions
    }
    /// Position of `v`.
    #[inline]
    pub fn position(&self, v: VertexId) -> &Point3<f64> {
        &self.positions[v]
    }
    /// The same connectivity with other positions (for example a deformation).
    ///
    /// Fails with [`Problem::NonFiniteCoordinate`] for non-finite positions, and with
    /// [`Problem::Empty`] when the number of positions does not match.
    pub fn with_positions(&self, positions: VertexData<Point3<f64>>) -> Result<Self, MeshError> {
        let mut problems = Vec::new();
        if positions.len() != self.num_vertices() {
            problems.push(Problem::Empty { vertices: positions.len(), faces: self.num_faces() });
        }
        for (v, p) in positions.iter() {
            if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
                problems.push(Problem::NonFiniteCoordinate { vertex: v, position: [p.x, p.y, p.z] });
            }
        }
        if !problems.is_empty() {
            return Err(MeshError { report: crate::ValidationReport { problems } });
        }
        Ok(Self { connectivity: self.connectivity.clone(), positions, warnings: self.warnings.clone() })
    }
    /// Non-fatal problems found when building.
    pub fn warnings(&self) -> &[Problem] {
        &self.warnings
    }
    /// Vertices that no face uses.
    pub fn unreferenced_vertices(&self) -> &[VertexId] {
        self.warnings
            .iter()
            .find_map(|p| match p {
                Problem::UnreferencedVertices { vertices } => Some(vertices.as_slice()),
                _ => None,
            })
            .unwrap_or(&[])
    }
}

impl HalfedgeMesh {
    /// Number of vertices used by a face.
    pub fn num_referenced_vertices(&self) -> usize {
        self.vertices().filter(|&v| self.is_referenced(v)).count()
    }
    /// Euler characteristic V − E + F, over referenced vertices.
    pub fn euler_characteristic(&self) -> i64 {
        self.num_referenced_vertices() as i64 - self.num_edges() as i64 + self.num_faces() as i64
    }
    /// Every boundary loop, each starting at its lowest boundary halfedge.
    pub fn boundary_loops(&self) -> Vec<BoundaryLoop> {
        let labels = &self.cached_components().face_component;
        let mut seen = vec![false; self.num_boundary_halfedges()];
        let base = 3 * self.num_faces();
        let mut loops = Vec::new();
        for b in self.boundary_halfedges() {
            if seen[b.index() - base] {
                continue;
            }
            let halfedges: Vec<HalfedgeId> = self.boundary_loop_from(b).collect();
            for h in &halfedges {
                seen[h.index() - base] = true;
            }
            let f = self.face(self.twin(b)).expect("boundary halfedge's twin has a face");
            loops.push(BoundaryLoop { halfedges, component: labels[f] as usize });
        }
        loops
    }
    /// Number of boundary loops.
    pub fn num_boundary_loops(&self) -> usize {
        self.boundary_loops().len()
    }
    fn face_components(&self) -> (Vec<u32>, usize) {
        let mut uf = UnionFind::<u32>::new(self.num_faces());
        for h in 0..3 * self.num_faces() {
            let t = self.twin[h] as usize;
            if t < 3 * self.num_faces() {
                uf.union((h / 3) as u32, (t / 3) as u32);
            }
        }
        let mut label = vec![u32::MAX; self.num_faces()];
        let mut roots = vec![u32::MAX; self.num_faces()];
        let mut n = 0u32;
        for (f, l) in label.iter_mut().enumerate() {
            let r = uf.find_mut(f as u32) as usize;
            if roots[r] == u32::MAX {
                roots[r] = n;
                n += 1;
            }
            *l = roots[r];
        }
        (label, n as usize)
    }
    /// Connected components with their counts, χ and genus.
    pub fn components(&self) -> Components {
        self.cached_components().clone()
    }
    fn cached_components(&self) -> &Components {
        self.components.get_or_init(|| self.find_components())
    }
    fn find_components(&self) -> Components {
        let (label, n) = self.face_components();
        let mut comps =
            vec![
                Component { faces: 0, vertices: 0, edges: 0, boundary_loops: 0, euler_characteristic: 0, genus: 0 };
                n
            ];
        for &c in &label {
            comps[c as usize].faces += 1;
        }
        for e in self.edges() {
            let f = self.face(self.edge_halfedge(e)).expect("canonical halfedge has a face");
            comps[label[f.index()] as usize].edges += 1;
        }
        for v in self.vertices() {
            if let Some(f) = self.vertex_faces(v).next() {
                comps[label[f.index()] as usize].vertices += 1;
            }
        }
        let mut seen = vec![false; self.num_boundary_halfedges()];
        let base = 3 * self.num_faces();
        for b in self.boundary_halfedges() {
            if !seen[b.index() - base] {
                for h in self.boundary_loop_from(b) {
                    seen[h.index() - base] = true;
                }
                let f = self.face(self.twin(b)).expect("boundary halfedge's twin has a face");
                comps[label[f.index()] as usize].boundary_loops += 1;
            }
        }
        for c in &mut comps {
            c.euler_characteristic = c.vertices as i64 - c.edges as i64 + c.faces as i64;
            c.genus = (2 - c.euler_characteristic - c.boundary_loops as i64) / 2;
        }
        Components { face_component: FaceData::from_vec(label), components: comps }
    }
    /// Total genus: the sum over components.
    pub fn genus(&self) -> i64 {
        self.cached_components().components.iter().map(|c| c.genus).sum()
    }
}
