//! A closed surface given as triangles glued along their sides: the connectivity of an intrinsic
//! triangulation, where an edge may join a vertex to itself and two edges may join the same two
//! vertices (which a vertex-indexed triangle list cannot say).

use crate::halfedge::{HalfedgeMesh, INVALID};

/// Why a gluing is not a closed oriented surface.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum GluingError {
    /// The twin map does not have one entry per face side.
    #[error("{got} twins for {expected} face sides")]
    TwinCount {
        /// Given.
        got: usize,
        /// Three per face.
        expected: usize,
    },
    /// A side's twin is out of range, the side itself, or not twinned back.
    #[error("side {side} has twin {twin}, which is not a side twinned back to it")]
    Twin {
        /// The side (halfedge `3f + i`).
        side: usize,
        /// Its twin.
        twin: u32,
    },
    /// A corner names a vertex beyond the vertex count.
    #[error("side {side} starts at vertex {vertex}, beyond the {vertices} vertices")]
    Vertex {
        /// The side.
        side: usize,
        /// Its tail.
        vertex: u32,
        /// Vertices.
        vertices: usize,
    },
    /// A side and its twin do not run between the same vertices in opposite directions.
    #[error("side {side} and its twin do not join the same vertices in opposite directions")]
    Orientation {
        /// The side.
        side: usize,
    },
    /// The faces around a vertex make several fans (the vertex is not a manifold point).
    #[error("the faces around vertex {vertex} make more than one fan")]
    NonManifoldVertex {
        /// The vertex.
        vertex: u32,
    },
}

impl HalfedgeMesh {
    /// The closed surface made of triangles `corners[f]` (counter-clockwise), side `3f + i` (from
    /// corner `i` to corner `i + 1`) glued to side `twin[3f + i]`. Edges are numbered by their
    /// lowest side, as in every [`HalfedgeMesh`]. Self-loops and multiple edges are allowed; each
    /// vertex must be one fan of faces.
    pub fn from_gluing(num_vertices: usize, corners: &[[u32; 3]], twin: Vec<u32>) -> Result<Self, GluingError> {
        let nh = 3 * corners.len();
        if twin.len() != nh {
            return Err(GluingError::TwinCount { got: twin.len(), expected: nh });
        }
        let tail: Vec<u32> = corners.iter().flat_map(|c| c.iter().copied()).collect();
        for (h, &t) in twin.iter().enumerate() {
            if t as usize >= nh || t as usize == h || twin[t as usize] as usize != h {
                return Err(GluingError::Twin { side: h, twin: t });
            }
            if tail[h] as usize >= num_vertices {
                return Err(GluingError::Vertex { side: h, vertex: tail[h], vertices: num_vertices });
            }
        }
        let next = |h: usize| h - h % 3 + (h + 1) % 3;
        for h in 0..nh {
            // The twin starts where h ends.
            if tail[twin[h] as usize] != tail[next(h)] {
                return Err(GluingError::Orientation { side: h });
            }
        }
        let mut vertex_halfedge = vec![INVALID; num_vertices];
        let mut outgoing = vec![0usize; num_vertices];
        for h in 0..nh {
            vertex_halfedge[tail[h] as usize] = h as u32;
            outgoing[tail[h] as usize] += 1;
        }
        // One fan per vertex: circulating from its halfedge meets all its outgoing sides.
        for (v, &start) in vertex_halfedge.iter().enumerate() {
            if start == INVALID {
                continue;
            }
            let (mut h, mut count) = (start as usize, 0);
            loop {
                count += 1;
                h = twin[next(next(h))] as usize;
                if h == start as usize || count > outgoing[v] {
                    break;
                }
            }
            if count != outgoing[v] {
                return Err(GluingError::NonManifoldVertex { vertex: v as u32 });
            }
        }
        let mut edge = vec![INVALID; nh];
        let mut edge_halfedge = Vec::with_capacity(nh / 2);
        for h in 0..nh {
            if edge[h] == INVALID {
                let e = edge_halfedge.len() as u32;
                edge[h] = e;
                edge[twin[h] as usize] = e;
                edge_halfedge.push(h as u32);
            }
        }
        Ok(HalfedgeMesh {
            n_vertices: num_vertices,
            n_faces: corners.len(),
            tail,
            twin,
            edge,
            boundary_next: Vec::new(),
            boundary_prev: Vec::new(),
            edge_halfedge,
            vertex_halfedge,
            components: Default::default(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn a_mesh_glued_from_its_own_sides_is_the_same() {
        let m = shapes::icosphere(1);
        let corners: Vec<[u32; 3]> = m.faces().map(|f| m.face_vertices(f).map(|v| v.0)).collect();
        let twin: Vec<u32> = (0..3 * m.num_faces()).map(|h| m.twin(crate::HalfedgeId::new(h)).0).collect();
        let g = HalfedgeMesh::from_gluing(m.num_vertices(), &corners, twin).unwrap();
        assert_eq!(g.num_edges(), m.num_edges());
        for v in m.vertices() {
            assert_eq!(g.valence(v), m.valence(v));
        }
    }

    #[test]
    fn a_torus_of_two_triangles_with_one_vertex() {
        // The square torus: two triangles, one vertex, three edges (all self-loops).
        // Sides: 0:(a) 1:(b) 2:(c) of face 0, 3..6 of face 1; glue a–d, b–e, c–f crosswise.
        let corners = [[0, 0, 0], [0, 0, 0]];
        let g = HalfedgeMesh::from_gluing(1, &corners, vec![3, 4, 5, 0, 1, 2]).unwrap();
        assert_eq!((g.num_edges(), g.valence(crate::VertexId(0))), (3, 6));
        assert!(matches!(
            HalfedgeMesh::from_gluing(1, &corners, vec![3, 4, 5, 0, 1, 1]),
            Err(GluingError::Twin { side: 2, twin: 5 })
        ));
    }
}
