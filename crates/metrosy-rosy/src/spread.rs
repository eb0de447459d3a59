//! Spreading a singularity that one vertex cannot carry over the smallest ball of vertex rings
//! around it (DESIGN §2, "what one vertex can carry").
//!
//! With principal matching every jump is below π/N, so a ring of d edges turns less than dπ/N.
//! A singularity whose demand `|2πk/N − K(v)|` exceeds that is spread: the vertex constraints
//! inside a ball B are replaced by one constraint on the dual loop around B, which asks for the
//! whole index, `Σ_∂B ω = 2πk/N − Σ_B K`. Inside B the field may then split it among vertices,
//! whose indices sum to k/N.

use metrosy_holonomy::DualLoop;
use metrosy_mesh::{HalfedgeId, HalfedgeMesh, VertexId};

/// A singularity spread over a ball of vertices.
#[derive(Clone, Debug, PartialEq)]
pub struct SpreadBall {
    /// The prescribed singular vertex.
    pub vertex: VertexId,
    /// Its k (index k/N).
    pub k: i32,
    /// The vertices of the ball (the vertex and its rings).
    pub vertices: Vec<VertexId>,
    /// Number of rings.
    pub rings: usize,
    /// The counter-clockwise dual loop around the ball.
    pub dual_loop: DualLoop,
}

/// The vertices within `rings` rings of `v`, or `None` if the ball reaches the boundary.
fn ball(mesh: &HalfedgeMesh, v: VertexId, rings: usize, inside: &mut [bool]) -> Option<Vec<VertexId>> {
    let mut members = vec![v];
    inside[v.index()] = true;
    let mut frontier = vec![v];
    for _ in 0..rings {
        let mut next = Vec::new();
        for &u in &frontier {
            for w in mesh.vertex_neighbors(u) {
                if !inside[w.index()] {
                    inside[w.index()] = true;
                    members.push(w);
                    next.push(w);
                }
            }
        }
        frontier = next;
    }
    // The loop around the ball must stay off the boundary: no member on it, and no neighbour.
    let ok = members
        .iter()
        .all(|&u| mesh.is_interior_vertex(u) && mesh.vertex_neighbors(u).all(|w| mesh.is_interior_vertex(w)));
    ok.then_some(members)
}

/// The counter-clockwise dual loop around the vertex set marked `inside`, starting from an
/// edge that enters it at `start`.
fn loop_around(mesh: &HalfedgeMesh, inside: &[bool], start: VertexId) -> Option<DualLoop> {
    let first = mesh.incoming(start).find(|&h| !inside[mesh.tail(h).index()] && mesh.face(h).is_some())?;
    let mut halfedges = vec![first];
    let mut h = first;
    for _ in 0..mesh.num_halfedges() {
        let t = mesh.twin(h);
        mesh.face(t)?;
        let n = mesh.next(t);
        // Leave the face through the other edge that enters the set.
        let next = if inside[mesh.head(n).index()] { n } else { mesh.prev(t) };
        if next == first {
            return DualLoop::new(mesh, halfedges).ok();
        }
        halfedges.push(next);
        h = next;
    }
    None
}

/// The ball of `rings` rings around `v` that the loop around it can carry `demand` with every
/// jump under `limit` (the smallest such ball, at most `max_rings`), or `None`.
pub(crate) fn spread_ball(
    mesh: &HalfedgeMesh,
    v: VertexId,
    k: i32,
    demand: impl Fn(&[VertexId]) -> f64,
    limit: f64,
    max_rings: usize,
) -> Option<SpreadBall> {
    let mut inside = vec![false; mesh.num_vertices()];
    for rings in 1..=max_rings {
        inside.iter_mut().for_each(|x| *x = false);
        let vertices = ball(mesh, v, rings, &mut inside)?;
        let boundary = vertices.iter().rev().find(|&&u| mesh.vertex_neighbors(u).any(|w| !inside[w.index()]))?;
        let dual_loop = loop_around(mesh, &inside, *boundary)?;
        // A simple closed loop crosses every edge leaving the ball exactly once.
        let leaving: usize =
            vertices.iter().map(|&u| mesh.vertex_neighbors(u).filter(|w| !inside[w.index()]).count()).sum();
        if dual_loop.len() != leaving {
            return None;
        }
        if demand(&vertices).abs() < dual_loop.len() as f64 * limit {
            return Some(SpreadBall { vertex: v, k, vertices, rings, dual_loop });
        }
    }
    None
}

/// The halfedges of a ball's loop.
impl SpreadBall {
    /// The halfedges its loop crosses.
    pub fn halfedges(&self) -> &[HalfedgeId] {
        self.dual_loop.halfedges()
    }
}
