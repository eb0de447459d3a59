//! The cut graph of the seamless layout: through every cone and around every handle, cut into
//! seam arcs.
//!
//! Tree-cotree (metrosy-holonomy's [`HomologyBasis`], rooted at a cone) gives a shortest-path
//! tree from the root plus the 2g leftover edges; cutting along all of it opens the surface into
//! a disk. Branches that end at a vertex which is not a cone are pruned (a flat vertex needs no
//! cut), so what is left is the Dijkstra paths to the cones and the handle loops. Its vertices of
//! cut-degree ≠ 2 and its cones are the nodes; the chains of cut edges between nodes are the
//! seam arcs, each of which gets one transition.

use crate::RemeshError;
use metrosy_holonomy::{BasisOptions, HomologyBasis};
use metrosy_mesh::{EdgeData, EdgeId, HalfedgeId, HalfedgeMesh, VertexId};

/// The cut graph and its seam arcs.
#[derive(Clone, Debug)]
pub struct Cut {
    /// Whether each edge is cut.
    pub cut: EdgeData<bool>,
    /// The seam arcs; each runs along its halfedges, its "left" side being their faces.
    pub arcs: Vec<SeamArc>,
    /// The arc (and position in it) of every cut edge.
    pub arc_of_edge: EdgeData<Option<(u32, u32)>>,
    /// Nodes of the cut graph: cones and vertices of cut-degree other than 2.
    pub nodes: Vec<VertexId>,
}

/// A chain of cut edges between two nodes.
#[derive(Clone, Debug, PartialEq)]
pub struct SeamArc {
    /// Halfedges in order, head to tail; their faces are the arc's left side.
    pub halfedges: Vec<HalfedgeId>,
}

impl SeamArc {
    /// The vertices along the arc, `halfedges.len() + 1` of them.
    pub fn vertices(&self, mesh: &HalfedgeMesh) -> Vec<VertexId> {
        let mut out: Vec<VertexId> = self.halfedges.iter().map(|&h| mesh.tail(h)).collect();
        if let Some(&last) = self.halfedges.last() {
            out.push(mesh.head(last));
        }
        out
    }
}

impl Cut {
    /// The cut of a closed mesh through `cones` (tree-cotree rooted at the first cone, pruned).
    pub fn new(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>, cones: &[VertexId]) -> Result<Self, RemeshError> {
        let mut options = BasisOptions::default();
        if let Some(&c) = cones.first() {
            options = options.with_base(c);
        }
        let basis = HomologyBasis::new(mesh, lengths, &options)?;
        let mut cut = basis.cut_graph().flags().clone();
        let mut is_cone = mesh.vertex_data(false);
        for &c in cones {
            is_cone[c] = true;
        }
        prune(mesh, &mut cut, &is_cone);
        let (arcs, arc_of_edge, nodes) = arcs(mesh, &cut, &is_cone);
        Ok(Self { cut, arcs, arc_of_edge, nodes })
    }

    /// Whether `e` is cut.
    pub fn is_cut(&self, e: EdgeId) -> bool {
        self.cut[e]
    }
}

/// The cut-degree of every vertex.
fn degrees(mesh: &HalfedgeMesh, cut: &EdgeData<bool>) -> Vec<u32> {
    let mut deg = vec![0u32; mesh.num_vertices()];
    for e in mesh.edges() {
        if cut[e] {
            for v in mesh.edge_vertices(e) {
                deg[v.index()] += 1;
            }
        }
    }
    deg
}

/// Removes, repeatedly, the cut edge at a non-cone vertex of cut-degree 1.
fn prune(mesh: &HalfedgeMesh, cut: &mut EdgeData<bool>, is_cone: &metrosy_mesh::VertexData<bool>) {
    let mut deg = degrees(mesh, cut);
    let mut stack: Vec<VertexId> = mesh.vertices().filter(|&v| deg[v.index()] == 1 && !is_cone[v]).collect();
    while let Some(v) = stack.pop() {
        if deg[v.index()] != 1 {
            continue;
        }
        let Some(h) = mesh.outgoing(v).find(|&h| cut[mesh.edge(h)]) else { continue };
        cut[mesh.edge(h)] = false;
        deg[v.index()] -= 1;
        let w = mesh.head(h);
        deg[w.index()] -= 1;
        if deg[w.index()] == 1 && !is_cone[w] {
            stack.push(w);
        }
    }
}

type Arcs = (Vec<SeamArc>, EdgeData<Option<(u32, u32)>>, Vec<VertexId>);

/// Splits the cut into arcs between nodes.
fn arcs(mesh: &HalfedgeMesh, cut: &EdgeData<bool>, is_cone: &metrosy_mesh::VertexData<bool>) -> Arcs {
    let deg = degrees(mesh, cut);
    let mut is_node: Vec<bool> =
        mesh.vertices().map(|v| deg[v.index()] > 0 && (deg[v.index()] != 2 || is_cone[v])).collect();
    let mut arc_of_edge = mesh.edge_data(None);
    let mut arcs = Vec::new();
    // A closed cycle of cut edges without a node gets one at its lowest vertex.
    let mut starts: Vec<VertexId> = mesh.vertices().filter(|v| is_node[v.index()]).collect();
    let mut next_start = 0;
    loop {
        while next_start < starts.len() {
            let v = starts[next_start];
            next_start += 1;
            for h in mesh.outgoing(v).collect::<Vec<_>>() {
                if !cut[mesh.edge(h)] || arc_of_edge[mesh.edge(h)].is_some() {
                    continue;
                }
                let id = arcs.len() as u32;
                let mut halfedges = Vec::new();
                let mut cur = h;
                loop {
                    arc_of_edge[mesh.edge(cur)] = Some((id, halfedges.len() as u32));
                    halfedges.push(cur);
                    let w = mesh.head(cur);
                    if is_node[w.index()] {
                        break;
                    }
                    // The other cut edge at a cut-degree-2 vertex.
                    match mesh.outgoing(w).find(|&g| cut[mesh.edge(g)] && arc_of_edge[mesh.edge(g)].is_none()) {
                        Some(g) => cur = g,
                        None => break,
                    }
                }
                arcs.push(SeamArc { halfedges });
            }
        }
        match mesh.edges().find(|&e| cut[e] && arc_of_edge[e].is_none()) {
            Some(e) => {
                let v = mesh.edge_vertices(e)[0];
                is_node[v.index()] = true;
                starts.push(v);
            }
            None => break,
        }
    }
    let nodes = mesh.vertices().filter(|v| is_node[v.index()]).collect();
    (arcs, arc_of_edge, nodes)
}
