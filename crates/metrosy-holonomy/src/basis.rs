//! A homology basis of dual loops by tree-cotree (Eppstein 2003), with a shortest-path primal
//! tree so that the loops are short (Erickson & Whittlesey 2005), plus a loop along every
//! boundary and around every cone.

use crate::develop::CutGraph;
use crate::dual_loop::{DualLoop, LoopError, midpoint_length};
use crate::primal_tree::shortest_path_tree;
use metrosy_mesh::{EdgeData, EdgeId, FaceId, HalfedgeId, HalfedgeMesh, VertexId};
use petgraph::unionfind::UnionFind;
use std::collections::VecDeque;

/// Options of [`HomologyBasis::new`].
#[derive(Clone, Debug, Default, PartialEq)]
#[non_exhaustive]
pub struct BasisOptions {
    /// Root of the shortest-path tree in its component (default: the lowest referenced vertex of
    /// every component).
    pub base: Option<VertexId>,
    /// Vertices that get a loop around them (the cones of a cone metric), in this order.
    pub cones: Vec<VertexId>,
}

impl BasisOptions {
    /// Sets the root of the shortest-path tree.
    pub fn with_base(mut self, base: VertexId) -> Self {
        self.base = Some(base);
        self
    }
    /// Sets the cones.
    pub fn with_cones(mut self, cones: impl IntoIterator<Item = VertexId>) -> Self {
        self.cones = cones.into_iter().collect();
        self
    }
}

/// Why no basis could be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BasisError {
    /// The number of lengths does not match the number of edges.
    #[error("{got} edge lengths given for a mesh with {expected} edges")]
    LengthCount {
        /// Lengths given.
        got: usize,
        /// Edges of the mesh.
        expected: usize,
    },
    /// A length that is not positive and finite.
    #[error("{edge} has length {value}; lengths must be positive and finite")]
    InvalidLength {
        /// The edge.
        edge: EdgeId,
        /// Its length.
        value: f64,
    },
    /// The base vertex is not a vertex used by a face.
    #[error("base {vertex} is not used by any face of the mesh ({vertices} vertices)")]
    InvalidBase {
        /// The vertex.
        vertex: VertexId,
        /// Vertices of the mesh.
        vertices: usize,
    },
    /// A cone for which there is no loop around it.
    #[error("cone {vertex}: {source}")]
    Cone {
        /// The cone vertex.
        vertex: VertexId,
        /// Why.
        source: LoopError,
    },
    /// The loop along a boundary could not be formed (a broken mesh).
    #[error("boundary loop {boundary_loop}: {source}")]
    BoundaryLoop {
        /// Index into `mesh.boundary_loops()`.
        boundary_loop: usize,
        /// Why.
        source: LoopError,
    },
    /// Tree-cotree left another number of edges than `2 − χ − b` (a bug or a broken mesh).
    #[error("component {component}: tree-cotree left {leftover} edges, but 2 − χ − b = {expected}")]
    Topology {
        /// The component.
        component: usize,
        /// Edges left over.
        leftover: usize,
        /// `2 − χ − b`.
        expected: i64,
    },
}

/// What a generator goes around.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GeneratorKind {
    /// A handle generator, closed by this leftover edge of tree-cotree.
    Handle {
        /// The leftover edge (crossed first).
        edge: EdgeId,
    },
    /// The loop along a boundary (through the faces at the boundary, interior on its left).
    Boundary {
        /// Index into `mesh.boundary_loops()`.
        boundary_loop: usize,
        /// Whether it belongs to the independent set: all but the longest boundary loop of each
        /// component (their sum is homologous to zero).
        independent: bool,
    },
    /// The counter-clockwise loop around a cone.
    Cone {
        /// The cone vertex.
        vertex: VertexId,
    },
}

/// One loop of the basis.
#[derive(Clone, Debug, PartialEq)]
pub struct Generator {
    /// What it goes around.
    pub kind: GeneratorKind,
    /// The component it lies in.
    pub component: usize,
    /// The loop.
    pub dual_loop: DualLoop,
    /// Its length in the metric the basis was computed with (see [`DualLoop::length`]).
    pub length: f64,
}

/// Topology of one component, as found by tree-cotree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ComponentTopology {
    /// Genus g.
    pub genus: usize,
    /// Number of boundary loops b.
    pub boundary_loops: usize,
    /// Euler characteristic χ (checked: `2g = 2 − χ − b`).
    pub euler_characteristic: i64,
    /// Root of the shortest-path tree.
    pub base: VertexId,
}

/// Generators of the first homology: per component, 2g handle loops (shortest first), then b
/// boundary loops (of which b − 1 are independent), then the loops around the cones.
#[derive(Clone, Debug, PartialEq)]
pub struct HomologyBasis {
    /// The loops: handles of all components, then boundaries, then cones.
    pub generators: Vec<Generator>,
    /// The topology of every component, in the order of `mesh.components()`.
    pub components: Vec<ComponentTopology>,
    cut: CutGraph,
}

impl HomologyBasis {
    /// Tree-cotree on the metric `lengths`.
    ///
    /// 1. A shortest-path tree T from the base vertex (Dijkstra, weights `lengths`), each
    ///    boundary loop contracted to a point, so that T contains all boundary edges but one
    ///    per loop.
    /// 2. A dual spanning tree C on the interior edges not in T: a maximum spanning tree by the
    ///    length `d(a) + ℓ(ab) + d(b)` of the primal cycle the edge closes, so that the edges left
    ///    over close the shortest primal cycles (Erickson–Whittlesey's greedy choice).
    /// 3. The 2g interior edges in neither tree, each closing a dual loop: the edge, then the
    ///    dual-tree path from the face it enters back to the face it leaves (through their
    ///    lowest common ancestor).
    ///
    /// The faces at a boundary loop whose tree path is left out would be the leaf of C through
    /// the virtual face capping the hole; on the capped (closed) surface the count is
    /// `E − (V − 1) − (F + b − 1) = 2 − χ − b = 2g`, checked per component. O(F log F).
    ///
    /// Boundary loops that cross nothing (a component that is a single triangle) are omitted.
    pub fn new(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>, options: &BasisOptions) -> Result<Self, BasisError> {
        if lengths.len() != mesh.num_edges() {
            return Err(BasisError::LengthCount { got: lengths.len(), expected: mesh.num_edges() });
        }
        if let Some((edge, &value)) = lengths.iter().find(|(_, l)| !(l.is_finite() && **l > 0.0)) {
            return Err(BasisError::InvalidLength { edge, value });
        }
        if let Some(b) = options.base
            && (b.index() >= mesh.num_vertices() || !mesh.is_referenced(b))
        {
            return Err(BasisError::InvalidBase { vertex: b, vertices: mesh.num_vertices() });
        }
        let comps = mesh.components();
        let label = &comps.face_component;
        let vertex_component = |v: VertexId| mesh.vertex_faces(v).next().map(|f| label[f] as usize);
        // Roots: the requested base in its component, the lowest vertex elsewhere.
        let mut bases: Vec<Option<VertexId>> = vec![None; comps.components.len()];
        if let Some(b) = options.base {
            bases[vertex_component(b).expect("referenced")] = Some(b);
        }
        for v in mesh.vertices() {
            if let Some(c) = vertex_component(v)
                && bases[c].is_none()
            {
                bases[c] = Some(v);
            }
        }
        let bases: Vec<VertexId> = bases.into_iter().map(|b| b.expect("every component has a vertex")).collect();
        let tree = shortest_path_tree(mesh, lengths, bases.iter().copied());

        let dual = dual_tree(mesh, lengths, &tree.in_tree, &tree.distance);
        let mut leftover_count = vec![0usize; comps.components.len()];
        let mut generators = Vec::new();
        let mut cut_edges = Vec::new();
        for e in mesh.edges() {
            if tree.in_tree[e] {
                cut_edges.push(e);
                continue;
            }
            if mesh.is_boundary_edge(e) || dual.in_tree[e] {
                continue;
            }
            cut_edges.push(e);
            let h = mesh.edge_halfedge(e);
            let component = label[mesh.face(h).expect("canonical halfedge has a face")] as usize;
            leftover_count[component] += 1;
            let crossings = dual.close(mesh, h);
            let length = midpoint_length(mesh, lengths, &crossings);
            let dual_loop = DualLoop::new(mesh, crossings).expect("tree-cotree loops are valid by construction");
            generators.push(Generator { kind: GeneratorKind::Handle { edge: e }, component, dual_loop, length });
        }
        let mut components = Vec::with_capacity(comps.components.len());
        for (i, c) in comps.components.iter().enumerate() {
            let expected = 2 - c.euler_characteristic - c.boundary_loops as i64;
            if leftover_count[i] as i64 != expected {
                return Err(BasisError::Topology { component: i, leftover: leftover_count[i], expected });
            }
            components.push(ComponentTopology {
                genus: leftover_count[i] / 2,
                boundary_loops: c.boundary_loops,
                euler_characteristic: c.euler_characteristic,
                base: bases[i],
            });
        }
        generators.sort_by(|a, b| a.component.cmp(&b.component).then(a.length.total_cmp(&b.length)));

        let mut boundary = boundary_generators(mesh, lengths, label.as_slice())?;
        boundary.sort_by(|a, b| a.component.cmp(&b.component).then(a.length.total_cmp(&b.length)));
        // All but the longest of each component are independent.
        for i in 0..boundary.len() {
            let last_of_component = boundary.get(i + 1).is_none_or(|n| n.component != boundary[i].component);
            if let GeneratorKind::Boundary { independent, .. } = &mut boundary[i].kind {
                *independent = !last_of_component;
            }
        }
        generators.extend(boundary);

        for &vertex in &options.cones {
            let dual_loop =
                DualLoop::around_vertex(mesh, vertex).map_err(|source| BasisError::Cone { vertex, source })?;
            let component = vertex_component(vertex).expect("interior vertices are referenced");
            let length = midpoint_length(mesh, lengths, dual_loop.halfedges());
            generators.push(Generator { kind: GeneratorKind::Cone { vertex }, component, dual_loop, length });
        }
        let cut = CutGraph::from_edges(mesh, cut_edges).expect("edges of the mesh");
        Ok(Self { generators, components, cut })
    }

    /// The handle generators (2g per component).
    pub fn handles(&self) -> impl Iterator<Item = &Generator> {
        self.generators.iter().filter(|g| matches!(g.kind, GeneratorKind::Handle { .. }))
    }
    /// The boundary loops (b per component).
    pub fn boundaries(&self) -> impl Iterator<Item = &Generator> {
        self.generators.iter().filter(|g| matches!(g.kind, GeneratorKind::Boundary { .. }))
    }
    /// The loops around the cones.
    pub fn cones(&self) -> impl Iterator<Item = &Generator> {
        self.generators.iter().filter(|g| matches!(g.kind, GeneratorKind::Cone { .. }))
    }
    /// An independent set spanning the homology of the surface: the handles and the independent
    /// boundary loops (2g + max(b − 1, 0) per component).
    pub fn independent(&self) -> impl Iterator<Item = &Generator> {
        self.generators.iter().filter(|g| match g.kind {
            GeneratorKind::Handle { .. } => true,
            GeneratorKind::Boundary { independent, .. } => independent,
            GeneratorKind::Cone { .. } => false,
        })
    }
    /// The tree-cotree cut: the primal tree and the leftover edges. Cutting along it opens every
    /// component into one disk (see [`crate::develop_disk`]).
    pub fn cut_graph(&self) -> &CutGraph {
        &self.cut
    }
}

/// The dual spanning tree, rooted per component, with what is needed to close loops.
struct DualTree {
    in_tree: EdgeData<bool>,
    /// The halfedge of each face that leads to its parent (`None` at roots).
    up: Vec<Option<HalfedgeId>>,
    depth: Vec<u32>,
}

impl DualTree {
    /// The crossings of the loop closed by `h`: `h`, then up from `face(twin h)` to the common
    /// ancestor, then down to `face(h)`.
    fn close(&self, mesh: &HalfedgeMesh, h: HalfedgeId) -> Vec<HalfedgeId> {
        let parent = |x: FaceId, up: HalfedgeId| -> FaceId {
            debug_assert_eq!(mesh.face(up), Some(x));
            mesh.opposite_face(up).expect("dual tree edges are interior")
        };
        let mut a = mesh.opposite_face(h).expect("leftover edges are interior");
        let mut b = mesh.face(h).expect("face halfedge");
        let (mut up, mut down) = (Vec::new(), Vec::new());
        while a != b {
            if self.depth[a.index()] >= self.depth[b.index()] {
                let u = self.up[a.index()].expect("deeper than the root");
                up.push(u);
                a = parent(a, u);
            } else {
                let u = self.up[b.index()].expect("deeper than the root");
                down.push(u);
                b = parent(b, u);
            }
        }
        let mut out = Vec::with_capacity(1 + up.len() + down.len());
        out.push(h);
        out.extend(up);
        out.extend(down.into_iter().rev().map(|u| mesh.twin(u)));
        out
    }
}

/// Maximum spanning tree (Kruskal) of the dual graph on interior edges not in the primal tree,
/// weighted by the length of the primal cycle through each edge; then rooted by BFS.
fn dual_tree(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    primal: &EdgeData<bool>,
    distance: &metrosy_mesh::VertexData<f64>,
) -> DualTree {
    let mut candidates: Vec<(f64, EdgeId)> = mesh
        .edges()
        .filter(|&e| !primal[e] && !mesh.is_boundary_edge(e))
        .map(|e| {
            let [a, b] = mesh.edge_vertices(e);
            (distance[a] + lengths[e] + distance[b], e)
        })
        .collect();
    candidates.sort_unstable_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    let mut sets = UnionFind::<u32>::new(mesh.num_faces());
    let mut in_tree = mesh.edge_data(false);
    for (_, e) in candidates {
        let h = mesh.edge_halfedge(e);
        let f = mesh.face(h).expect("face halfedge").index();
        let g = mesh.opposite_face(h).expect("interior").index();
        if sets.union(f as u32, g as u32) {
            in_tree[e] = true;
        }
    }
    let nf = mesh.num_faces();
    let mut up = vec![None; nf];
    let mut depth = vec![u32::MAX; nf];
    let mut queue = VecDeque::new();
    for root in 0..nf {
        if depth[root] != u32::MAX {
            continue;
        }
        depth[root] = 0;
        queue.push_back(FaceId::new(root));
        while let Some(f) = queue.pop_front() {
            for h in mesh.face_halfedges(f) {
                if !in_tree[mesh.edge(h)] {
                    continue;
                }
                let g = mesh.opposite_face(h).expect("interior");
                if depth[g.index()] == u32::MAX {
                    depth[g.index()] = depth[f.index()] + 1;
                    up[g.index()] = Some(mesh.twin(h));
                    queue.push_back(g);
                }
            }
        }
    }
    DualTree { in_tree, up, depth }
}

/// The loop along each boundary loop, through the faces at the boundary with the interior on its
/// left (so that it runs like the boundary orientation of the surface).
fn boundary_generators(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    label: &[u32],
) -> Result<Vec<Generator>, BasisError> {
    let mut out = Vec::new();
    for (i, b) in mesh.boundary_loops().into_iter().enumerate() {
        // Boundary halfedges have the hole on their left: walk their tails backwards.
        let vertices: Vec<VertexId> = b.halfedges.iter().rev().map(|&h| mesh.tail(h)).collect();
        let dual_loop = match DualLoop::from_vertex_cycle(mesh, &vertices) {
            Ok(l) => l,
            Err(LoopError::Empty) => continue,
            Err(source) => return Err(BasisError::BoundaryLoop { boundary_loop: i, source }),
        };
        let f = mesh.opposite_face(b.halfedges[0]).expect("boundary halfedge's twin has a face");
        let length = midpoint_length(mesh, lengths, dual_loop.halfedges());
        out.push(Generator {
            kind: GeneratorKind::Boundary { boundary_loop: i, independent: false },
            component: label[f.index()] as usize,
            dual_loop,
            length,
        });
    }
    Ok(out)
}
