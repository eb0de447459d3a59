//! Local refinement by edge splits (red–green): split chosen edges at their midpoints and
//! re-triangulate every face with one, two or three split edges, so that the surface stays the
//! same point set, every original vertex keeps its id and position, and every new face knows the
//! input face it lies in.
//!
//! Why edge splits: a new vertex on an edge has angle sum 2π (π in each of its two faces, both
//! flat), so it adds no curvature, and the old vertices keep their angle sums exactly — only the
//! connectivity gains room. Splitting the edges *opposite* a vertex in its faces raises its
//! valence (each split adds one edge at it); splitting the edges across a closed curve adds one
//! crossing edge per face the curve passes through. A face with one split edge is bisected, with
//! two it is cut into three (the remaining quadrilateral by its shorter diagonal), with three it
//! is cut into four similar triangles (the "red" refinement), so triangles stay well shaped.
//!
//! ```
//! use metrosy_mesh::{refine, shapes, VertexId};
//!
//! let sphere = shapes::icosphere(1);
//! let v = VertexId(0);
//! // The edges opposite v in its faces: splitting them doubles v's valence.
//! let link = refine::link_edges(&sphere, v);
//! let r = refine::split_edges(&sphere, &link).unwrap();
//! assert_eq!(r.mesh.valence(v), 2 * sphere.valence(v));
//! assert_eq!(r.mesh.position(v), sphere.position(v));
//! assert_eq!(r.mesh.euler_characteristic(), 2);
//! assert!(r.parent.iter().all(|(_, p)| p.index() < sphere.num_faces()));
//! ```

use crate::{EdgeId, FaceData, FaceId, MeshError, SurfaceMesh, VertexId};
use nalgebra::Point3;

/// Why a refinement could not be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RefineError {
    /// An edge id beyond the mesh.
    #[error("{edge} does not exist: the mesh has {edges} edges")]
    NoSuchEdge {
        /// The edge.
        edge: EdgeId,
        /// The number of edges.
        edges: usize,
    },
    /// The refined triangles do not make a valid mesh (only possible for an invalid input).
    #[error("the refined mesh is invalid: {0}")]
    Mesh(#[from] MeshError),
}

/// A refined mesh and where its faces come from.
#[derive(Clone, Debug)]
pub struct Refinement {
    /// The refined mesh. Its first vertices are the input's, with the same ids and positions;
    /// each new vertex (an edge midpoint) follows them. Face `f` of the input keeps id `f` for
    /// its first piece; the other pieces follow the input's faces.
    pub mesh: SurfaceMesh,
    /// The input face every face lies in.
    pub parent: FaceData<FaceId>,
    /// Vertices of the input mesh (those below this count are the input's).
    pub input_vertices: usize,
}

impl Refinement {
    /// The identity refinement of `mesh` (nothing split).
    pub fn identity(mesh: &SurfaceMesh) -> Self {
        Self {
            mesh: mesh.clone(),
            parent: FaceData::from_vec(mesh.faces().collect()),
            input_vertices: mesh.num_vertices(),
        }
    }

    /// Refines this refinement's mesh further by splitting `edges` (of `self.mesh`); parents and
    /// the input vertex count still refer to the first input.
    pub fn then_split(&self, edges: &[EdgeId]) -> Result<Self, RefineError> {
        let next = split_edges(&self.mesh, edges)?;
        let parent = next.parent.iter().map(|(_, &p)| self.parent[p]).collect();
        Ok(Self { mesh: next.mesh, parent: FaceData::from_vec(parent), input_vertices: self.input_vertices })
    }

    /// Whether anything was split.
    pub fn is_identity(&self) -> bool {
        self.mesh.num_vertices() == self.input_vertices
    }
}

/// The edges opposite `v` in its faces (its link). Splitting them raises `v`'s valence by one
/// per face.
pub fn link_edges(mesh: &SurfaceMesh, v: VertexId) -> Vec<EdgeId> {
    mesh.outgoing(v).filter(|&h| mesh.face(h).is_some()).map(|h| mesh.edge(mesh.next(h))).collect()
}

/// Splits every edge of `edges` (a set: repeats count once) at its midpoint and re-triangulates
/// the faces around them; see the module docs.
pub fn split_edges(mesh: &SurfaceMesh, edges: &[EdgeId]) -> Result<Refinement, RefineError> {
    let ne = mesh.num_edges();
    let mut midpoint: Vec<Option<u32>> = vec![None; ne];
    let mut positions: Vec<Point3<f64>> = mesh.positions().as_slice().to_vec();
    for &e in edges {
        if e.index() >= ne {
            return Err(RefineError::NoSuchEdge { edge: e, edges: ne });
        }
        if midpoint[e.index()].is_none() {
            let [a, b] = mesh.edge_vertices(e);
            midpoint[e.index()] = Some(positions.len() as u32);
            positions.push(nalgebra::center(mesh.position(a), mesh.position(b)));
        }
    }
    let nf = mesh.num_faces();
    // First piece of every face in its own slot, the others after all faces.
    let mut first: Vec<[u32; 3]> = Vec::with_capacity(nf);
    let mut rest: Vec<[u32; 3]> = Vec::new();
    let mut rest_parent: Vec<FaceId> = Vec::new();
    let dist = |a: u32, b: u32| (positions[a as usize] - positions[b as usize]).norm_squared();
    for f in mesh.faces() {
        let v = mesh.face_vertices(f).map(|v| v.0);
        let m = mesh.face_edges(f).map(|e| midpoint[e.index()]);
        let pieces = pieces(v, m, dist);
        first.push(pieces[0]);
        for &p in &pieces[1..] {
            rest.push(p);
            rest_parent.push(f);
        }
    }
    let parent: Vec<FaceId> = mesh.faces().chain(rest_parent).collect();
    first.extend(rest);
    let refined = SurfaceMesh::new(positions, first)?;
    Ok(Refinement { mesh: refined, parent: FaceData::from_vec(parent), input_vertices: mesh.num_vertices() })
}

/// The triangles of face `v` (counter-clockwise) whose edge `i` (from `v[i]` to `v[i+1]`) has
/// midpoint `m[i]` when split; orientation is kept.
fn pieces(v: [u32; 3], m: [Option<u32>; 3], dist: impl Fn(u32, u32) -> f64) -> Vec<[u32; 3]> {
    let split = m.iter().filter(|x| x.is_some()).count();
    match split {
        0 => vec![v],
        1 => {
            // Rotate so that the split edge is edge 0: (a, b) with midpoint p, apex c.
            let i = m.iter().position(Option::is_some).expect("one split");
            let (a, b, c) = (v[i], v[(i + 1) % 3], v[(i + 2) % 3]);
            let p = m[i].expect("split");
            vec![[a, p, c], [p, b, c]]
        }
        2 => {
            // The unsplit edge is edge i: (a, b); the split ones (b, c) with p and (c, a) with q.
            let i = m.iter().position(Option::is_none).expect("one unsplit");
            let (a, b, c) = (v[i], v[(i + 1) % 3], v[(i + 2) % 3]);
            let (p, q) = (m[(i + 1) % 3].expect("split"), m[(i + 2) % 3].expect("split"));
            // Corner c is cut off; the quadrilateral (a, b, p, q) by its shorter diagonal.
            let corner = [q, p, c];
            if dist(a, p) <= dist(b, q) {
                vec![[a, b, p], corner, [a, p, q]]
            } else {
                vec![[a, b, q], corner, [b, p, q]]
            }
        }
        _ => {
            let (a, b, c) = (v[0], v[1], v[2]);
            let (p, q, r) = (m[0].expect("split"), m[1].expect("split"), m[2].expect("split"));
            vec![[p, q, r], [a, p, r], [p, b, q], [r, q, c]]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{intrinsic, shapes};

    /// Splitting any set of edges keeps the surface: old vertices keep their angle sums, new
    /// ones are flat, areas per input face add up, and parents cover every input face.
    #[test]
    fn splits_keep_the_surface() {
        let torus = shapes::torus(3.0, 1.0, 12, 8);
        let edges: Vec<EdgeId> = torus.edges().filter(|e| e.index() % 3 != 1).collect();
        let r = split_edges(&torus, &edges).unwrap();
        assert_eq!(r.mesh.num_vertices(), torus.num_vertices() + edges.len());
        assert_eq!(r.mesh.euler_characteristic(), torus.euler_characteristic());
        let k0 = intrinsic::curvatures(&torus, &intrinsic::corner_angles(&torus, &torus.edge_lengths()).unwrap());
        let k1 = intrinsic::curvatures(&r.mesh, &intrinsic::corner_angles(&r.mesh, &r.mesh.edge_lengths()).unwrap());
        for v in r.mesh.vertices() {
            let want = if v.index() < torus.num_vertices() { k0[v] } else { 0.0 };
            assert!((k1[v] - want).abs() < 1e-9, "{v}: {} vs {want}", k1[v]);
        }
        let area = |m: &SurfaceMesh, f: FaceId| m.face_area_vector(f).norm() / 2.0;
        let mut sums = vec![0.0; torus.num_faces()];
        for f in r.mesh.faces() {
            sums[r.parent[f].index()] += area(&r.mesh, f);
        }
        for f in torus.faces() {
            assert!((sums[f.index()] - area(&torus, f)).abs() < 1e-12, "{f}");
        }
        // Unsplit faces keep their id and corners.
        for f in torus.faces() {
            if torus.face_edges(f).iter().all(|e| e.index() % 3 == 1) {
                assert_eq!(r.mesh.face_vertices(f), torus.face_vertices(f));
            }
        }
    }

    #[test]
    fn refinements_compose_and_unknown_edges_are_refused() {
        let sphere = shapes::icosphere(1);
        let v = VertexId(3);
        let once = Refinement::identity(&sphere).then_split(&link_edges(&sphere, v)).unwrap();
        let twice = once.then_split(&link_edges(&once.mesh, v)).unwrap();
        assert_eq!(twice.mesh.valence(v), 4 * sphere.valence(v));
        assert_eq!(twice.input_vertices, sphere.num_vertices());
        assert!(twice.parent.iter().all(|(_, p)| p.index() < sphere.num_faces()));
        let bad = split_edges(&sphere, &[EdgeId(sphere.num_edges() as u32)]);
        assert!(matches!(bad, Err(RefineError::NoSuchEdge { .. })));
    }

    /// A boundary edge can be split: the new vertex is on the boundary and the mesh stays valid.
    #[test]
    fn boundary_edges_split() {
        let grid = shapes::grid(3);
        let boundary: Vec<EdgeId> = grid.edges().filter(|&e| grid.is_boundary_edge(e)).collect();
        let r = split_edges(&grid, &boundary).unwrap();
        assert_eq!(r.mesh.num_boundary_loops(), 1);
        assert!((grid.num_vertices()..r.mesh.num_vertices()).all(|v| r.mesh.is_boundary_vertex(VertexId::new(v))));
    }
}
