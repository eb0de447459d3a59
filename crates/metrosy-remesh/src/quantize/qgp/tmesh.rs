//! The T-mesh of a motorcycle graph: nodes (cones and T-junctions), T-arcs (the separatrices
//! split at the junctions on them) and T-faces, walked like QEx's faces — after arriving at a
//! node, leave through the end clockwise of the one arrived through. Every corner of a T-face is
//! 90° or 180° (a cone's separatrices are π/2 apart, a junction has ends at 0, π/2, π), so a
//! disk has exactly four 90° corners; its sides are the runs between them.

use super::error::QgpError;
use super::trace::{Motorcycles, Seam, Separatrix};
use metrosy_mesh::{FaceId, HalfedgeId, VertexId};

/// A node of the T-mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TNode {
    /// A cone (index in the cone list).
    Cone {
        /// The cone's vertex.
        vertex: VertexId,
        /// Its index.
        index: usize,
    },
    /// A separatrix's end on another one, in a triangle.
    Junction {
        /// The triangle whose chart the node's position is in.
        face: FaceId,
    },
}

/// A T-arc: a piece of one separatrix between two nodes.
#[derive(Clone, Debug, PartialEq)]
pub struct TArc {
    /// The node it starts at.
    pub from: usize,
    /// The node it ends at.
    pub to: usize,
    /// Its end's angle at `from` (units of π/2, counter-clockwise).
    pub from_angle: u8,
    /// Its end's angle at `to`.
    pub to_angle: u8,
    /// Its length in the unquantized map (lattice units).
    pub length: f64,
    /// Its direction at `from`, in the chart of `from` (0..4: `e₁, e₂, −e₁, −e₂`).
    pub dir: u8,
    /// The cone corner it leaves through, when `from` is a cone.
    pub from_corner: Option<HalfedgeId>,
    /// The seams crossed from `from` to `to`, in order.
    pub seams: Vec<Seam>,
    /// The separatrix it is part of.
    pub separatrix: usize,
}

/// A rectangular T-face: its four sides, counter-clockwise, as `(arc, forward)`.
#[derive(Clone, Debug, PartialEq)]
pub struct TFace {
    /// Sides 0 and 2 are opposite, as are 1 and 3.
    pub sides: [Vec<(usize, bool)>; 4],
}

/// The T-mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct TMesh {
    /// Nodes: the cones first (node `i` is cone `i`), then the junctions in order.
    pub nodes: Vec<TNode>,
    /// T-arcs.
    pub arcs: Vec<TArc>,
    /// T-faces.
    pub faces: Vec<TFace>,
}

impl TMesh {
    /// Builds the T-mesh of `graph` (`cones` as given to the tracing).
    pub(crate) fn new(graph: &Motorcycles, cones: &[VertexId]) -> Result<Self, QgpError> {
        let nc = cones.len();
        let mut nodes: Vec<TNode> =
            cones.iter().enumerate().map(|(i, c)| TNode::Cone { vertex: *c, index: i }).collect();
        nodes.extend(graph.junctions.iter().map(|j| TNode::Junction { face: j.face }));
        // The junctions on every separatrix, by position along it.
        let mut on: Vec<Vec<usize>> = vec![Vec::new(); graph.separatrices.len()];
        for (k, j) in graph.junctions.iter().enumerate() {
            on[j.on].push(k);
        }
        let mut arcs = Vec::new();
        for (i, sep) in graph.separatrices.iter().enumerate() {
            let list = &mut on[i];
            list.sort_by(|&a, &b| graph.junctions[a].on_at.total_cmp(&graph.junctions[b].on_at));
            // (node, length along, step, angle of the end pointing forward)
            let first = sep.steps.first().ok_or(QgpError::Lost { separatrix: i, face: FaceId(0) })?;
            if sep.end >= graph.junctions.len() {
                return Err(QgpError::Lost { separatrix: i, face: first.face });
            }
            let mut cur = (sep.cone, 0.0, 0usize, sep.port as u8, Some(sep.corner), first.dir);
            for &k in list.iter() {
                let j = &graph.junctions[k];
                let d = sep.steps[j.on_step].dir;
                arcs.push(arc(sep, i, cur, nc + k, (d + 2) % 4, j.on_at, j.on_step));
                cur = (nc + k, j.on_at, j.on_step, d, None, d);
            }
            let last = sep.steps.len() - 1;
            let step = sep.steps[last];
            let end_at = step.start + super::trace::direction(step.dir).dot(&(step.to - step.from));
            arcs.push(arc(sep, i, cur, nc + sep.end, (step.dir + 2) % 4, end_at, last));
        }
        let faces = walk_faces(&nodes, &arcs, &graph.ports)?;
        Ok(Self { nodes, arcs, faces })
    }

    /// The length of a side under `lengths` (one value per arc).
    pub fn side_length<T: Copy + std::iter::Sum<T>>(&self, side: &[(usize, bool)], lengths: &[T]) -> T {
        side.iter().map(|&(a, _)| lengths[a]).sum()
    }

    /// The largest difference of opposite sides' lengths under `lengths`.
    pub fn max_imbalance(&self, lengths: &[f64]) -> (usize, f64) {
        let mut worst = (0, 0.0f64);
        for (k, f) in self.faces.iter().enumerate() {
            for s in 0..2 {
                let d = (self.side_length(&f.sides[s], lengths) - self.side_length(&f.sides[s + 2], lengths)).abs();
                if d > worst.1 {
                    worst = (k, d);
                }
            }
        }
        worst
    }
}

/// The arc of separatrix `sep` from `cur` to `to`.
fn arc(
    sep: &Separatrix,
    i: usize,
    cur: (usize, f64, usize, u8, Option<HalfedgeId>, u8),
    to: usize,
    to_angle: u8,
    at: f64,
    to_step: usize,
) -> TArc {
    let (from, from_at, from_step, from_angle, from_corner, dir) = cur;
    let seams = sep.steps[from_step..to_step].iter().filter_map(|s| s.seam_after).collect();
    TArc { from, to, from_angle, to_angle, length: (at - from_at).max(0.0), dir, from_corner, seams, separatrix: i }
}

/// The T-faces: darts `2a` (arc `a` forward) and `2a + 1` (backward).
fn walk_faces(nodes: &[TNode], arcs: &[TArc], ports: &[usize]) -> Result<Vec<TFace>, QgpError> {
    // Per node: (angle, dart leaving through it), by angle.
    let mut ends: Vec<Vec<(u8, usize)>> = vec![Vec::new(); nodes.len()];
    for (a, arc) in arcs.iter().enumerate() {
        ends[arc.from].push((arc.from_angle, 2 * a));
        ends[arc.to].push((arc.to_angle, 2 * a + 1));
    }
    for e in &mut ends {
        e.sort();
    }
    let modulus = |n: usize| match nodes[n] {
        TNode::Cone { index, .. } => ports[index].max(1) as i64,
        TNode::Junction { .. } => 4,
    };
    // Where dart d arrives: node and the angle it arrives through.
    let arrival = |d: usize| {
        let arc = &arcs[d / 2];
        if d % 2 == 0 { (arc.to, arc.to_angle) } else { (arc.from, arc.from_angle) }
    };
    let mut used = vec![false; 2 * arcs.len()];
    let mut faces = Vec::new();
    for s in 0..used.len() {
        if used[s] {
            continue;
        }
        // (dart, whether a 90° corner follows it)
        let mut walk: Vec<(usize, bool)> = Vec::new();
        let mut d = s;
        loop {
            used[d] = true;
            let (n, r) = arrival(d);
            let list = &ends[n];
            let pos = list.iter().position(|&(angle, dart)| angle == r && dart == (d ^ 1)).unwrap_or(0);
            let (angle, next) = list[(pos + list.len() - 1) % list.len()];
            let sector = (i64::from(r) - i64::from(angle)).rem_euclid(modulus(n));
            walk.push((d, sector == 1 || list.len() == 1));
            d = next;
            if d == s {
                break;
            }
            if used[d] || walk.len() > used.len() {
                return Err(QgpError::NotRectangle { face: faces.len(), corners: 0, arc: s / 2 });
            }
        }
        let corners = walk.iter().filter(|w| w.1).count();
        if corners != 4 {
            return Err(QgpError::NotRectangle { face: faces.len(), corners, arc: s / 2 });
        }
        // Start right after a corner.
        let k = walk.iter().position(|w| w.1).unwrap_or(0);
        walk.rotate_left(k + 1);
        let mut sides: [Vec<(usize, bool)>; 4] = Default::default();
        let mut side = 0;
        for (dart, corner) in walk {
            sides[side.min(3)].push((dart / 2, dart % 2 == 0));
            if corner {
                side += 1;
            }
        }
        faces.push(TFace { sides });
    }
    Ok(faces)
}
