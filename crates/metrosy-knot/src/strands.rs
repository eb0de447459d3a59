//! Strands by the medial-graph rule (Kaplan and Cohen 2003): a strand segment runs through one
//! corner of a face between the midpoints of its two edges; at a crossing edge the strand goes
//! on through the corner across (in the other face, at the edge's other end), at a wall it turns
//! back into its own face through the edge's other corner. Strands are the cycles of that map.

use crate::polygon::PolygonMesh;
use crate::walls::Walls;
use metrosy_mesh::{EdgeId, HalfedgeId};

/// Which corner of its face a strand came through to reach a halfedge's midpoint: the one at the
/// halfedge's origin or at its target.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// Through the corner at the halfedge's origin (coming from the previous halfedge).
    Origin,
    /// Through the corner at the halfedge's target (coming from the next halfedge).
    Target,
}

/// A strand arriving at the midpoint of a halfedge's edge, inside the halfedge's face.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Port {
    /// The halfedge reached, in the face the strand is in.
    pub halfedge: HalfedgeId,
    /// The corner it came through.
    pub side: Side,
}

impl Port {
    fn index(self) -> usize {
        2 * self.halfedge.index() + usize::from(self.side == Side::Target)
    }
    fn from_index(i: usize) -> Self {
        let side = if i % 2 == 0 { Side::Origin } else { Side::Target };
        Self { halfedge: HalfedgeId::new(i / 2), side }
    }
    /// The port after this one along the strand.
    pub fn step(self, mesh: &PolygonMesh, walls: &Walls) -> Port {
        let h = self.halfedge;
        let twin = mesh.twin(h).filter(|_| !walls.is_wall(mesh.edge(h)));
        match (self.side, twin) {
            // Across the edge, through the corner at its other end.
            (Side::Origin, Some(t)) => Port { halfedge: mesh.prev(t), side: Side::Target },
            (Side::Target, Some(t)) => Port { halfedge: mesh.next(t), side: Side::Origin },
            // Back into the face, through the edge's other corner.
            (Side::Origin, None) => Port { halfedge: mesh.next(h), side: Side::Origin },
            (Side::Target, None) => Port { halfedge: mesh.prev(h), side: Side::Target },
        }
    }
    /// The port that ends the segment leading here, walked the other way.
    pub fn reverse(self, mesh: &PolygonMesh) -> Port {
        match self.side {
            Side::Origin => Port { halfedge: mesh.prev(self.halfedge), side: Side::Target },
            Side::Target => Port { halfedge: mesh.next(self.halfedge), side: Side::Origin },
        }
    }
}

/// One strand: the cyclic sequence of ports it reaches, and which of them are crossings.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Strand {
    /// Ports in order; the segment from `ports[k]` to `ports[k + 1]` runs through one corner.
    pub ports: Vec<Port>,
    /// Indices into `ports` of the crossings (ports on crossing edges), in order.
    pub crossings: Vec<usize>,
}

/// All strands of a mesh with its walls.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Strands {
    /// The strands, in order of their first halfedge.
    pub strands: Vec<Strand>,
    /// Per crossing edge, its two passes as (strand, index into its `crossings`); empty for walls.
    pub passes: Vec<Vec<(usize, usize)>>,
}

impl Strands {
    /// Traces every strand: each corner segment is walked once, in one of its two directions.
    pub fn trace(mesh: &PolygonMesh, walls: &Walls) -> Self {
        const NONE: u32 = u32::MAX;
        let mut owner = vec![NONE; 2 * mesh.num_halfedges()];
        let mut strands = Vec::new();
        for start in 0..owner.len() {
            if owner[start] != NONE {
                continue;
            }
            let id = strands.len() as u32;
            let mut ports = Vec::new();
            let mut p = Port::from_index(start);
            // A permutation's orbit returns to its start; owner marks stop a corrupt walk early.
            while owner[p.index()] == NONE {
                owner[p.index()] = id;
                ports.push(p);
                p = p.step(mesh, walls);
            }
            // The same strand walked backwards is not another strand.
            for q in &ports {
                let r = q.reverse(mesh).index();
                if owner[r] == NONE {
                    owner[r] = id;
                }
            }
            let crossings = (0..ports.len()).filter(|&k| !walls.is_wall(mesh.edge(ports[k].halfedge))).collect();
            strands.push(Strand { ports, crossings });
        }
        let mut passes = vec![Vec::new(); mesh.num_edges()];
        for (s, strand) in strands.iter().enumerate() {
            for (c, &k) in strand.crossings.iter().enumerate() {
                passes[mesh.edge(strand.ports[k].halfedge).index()].push((s, c));
            }
        }
        Self { strands, passes }
    }
    /// Number of strands.
    pub fn len(&self) -> usize {
        self.strands.len()
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.strands.is_empty()
    }
    /// The edge of a strand's `c`-th crossing.
    pub fn crossing_edge(&self, mesh: &PolygonMesh, strand: usize, c: usize) -> EdgeId {
        let s = &self.strands[strand];
        mesh.edge(s.ports[s.crossings[c]].halfedge)
    }
}
