//! Lattice points of the exact parameter triangulation, each assigned to exactly one vertex,
//! edge or face of it (QEx's first step): a point at a corner belongs to the input vertex, one
//! inside an edge to the edge's canonical halfedge (the lower of the pair, in that face's chart),
//! one inside a face to the face.

use super::snap::ExactParam;
use metrosy_mesh::nalgebra::Vector2;
use metrosy_mesh::{FaceId, HalfedgeId, HalfedgeMesh, VertexId};
use std::collections::HashMap;

/// Exact orientation of `a, b, c` (positive when counter-clockwise).
pub fn orient(a: Vector2<f64>, b: Vector2<f64>, c: Vector2<f64>) -> f64 {
    let p = |q: Vector2<f64>| robust::Coord { x: q.x, y: q.y };
    robust::orient2d(p(a), p(b), p(c))
}

/// Where a lattice point lies in the parameter triangulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Location {
    /// At an input vertex; the point is given in the chart of `face(corner)`.
    Vertex {
        /// The vertex.
        vertex: VertexId,
        /// One corner (face halfedge leaving it).
        corner: HalfedgeId,
    },
    /// Inside an edge: its canonical halfedge, the point in the chart of its face.
    Edge(HalfedgeId),
    /// Inside a face.
    Face(FaceId),
}

/// The canonical halfedge of an edge: the lower index of the pair.
pub fn canonical(mesh: &HalfedgeMesh, h: HalfedgeId) -> HalfedgeId {
    let t = mesh.twin(h);
    if t.index() < h.index() { t } else { h }
}

/// A lattice point of the output: its location and its coordinates in that location's chart.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LatticePoint {
    /// Where it lies.
    pub location: Location,
    /// Lattice coordinates (integers) in the chart of the location's face.
    pub point: [i64; 2],
}

/// The lattice points and a lookup from (location, point) to their index.
#[derive(Clone, Debug, Default)]
pub struct Points {
    /// The points.
    pub points: Vec<LatticePoint>,
    by_vertex: HashMap<VertexId, u32>,
    by_key: HashMap<(Location, [i64; 2]), u32>,
}

impl Points {
    /// Every lattice point of `param`.
    pub fn new(mesh: &HalfedgeMesh, param: &ExactParam) -> Self {
        let mut out = Points::default();
        for f in mesh.faces() {
            let c = param.face(mesh, f);
            let hs = mesh.face_halfedges(f);
            let lo = c[0].inf(&c[1]).inf(&c[2]);
            let hi = c[0].sup(&c[1]).sup(&c[2]);
            for i in (lo.x.ceil() as i64)..=(hi.x.floor() as i64) {
                for j in (lo.y.ceil() as i64)..=(hi.y.floor() as i64) {
                    if let Some(location) = locate(mesh, param, f, [i, j]) {
                        let own = match location {
                            Location::Face(_) => true,
                            Location::Edge(h) => hs.contains(&h),
                            Location::Vertex { corner, .. } => hs.contains(&corner),
                        };
                        if own {
                            out.insert(location, [i, j]);
                        }
                    }
                }
            }
        }
        out
    }

    fn insert(&mut self, location: Location, point: [i64; 2]) {
        if let Location::Vertex { vertex, .. } = location {
            if self.by_vertex.contains_key(&vertex) {
                return;
            }
            self.by_vertex.insert(vertex, self.points.len() as u32);
        } else {
            if self.by_key.contains_key(&(location, point)) {
                return;
            }
            self.by_key.insert((location, point), self.points.len() as u32);
        }
        self.points.push(LatticePoint { location, point });
    }

    /// The index of the point at `location` with coordinates `point` (ignored for vertices).
    pub fn find(&self, location: Location, point: [i64; 2]) -> Option<u32> {
        match location {
            Location::Vertex { vertex, .. } => self.by_vertex.get(&vertex).copied(),
            _ => self.by_key.get(&(location, point)).copied(),
        }
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}

/// The location of the integer point `p` (chart of `f`) in the closed face `f`, `None` outside;
/// an edge point is returned on its canonical halfedge with its coordinates in that chart (see
/// [`to_location_chart`]).
pub fn locate(mesh: &HalfedgeMesh, param: &ExactParam, f: FaceId, p: [i64; 2]) -> Option<Location> {
    let c = param.face(mesh, f);
    let hs = mesh.face_halfedges(f);
    let q = Vector2::new(p[0] as f64, p[1] as f64);
    let s = [orient(c[0], c[1], q), orient(c[1], c[2], q), orient(c[2], c[0], q)];
    if s.iter().any(|&x| x < 0.0) {
        return None;
    }
    for i in 0..3 {
        if c[i] == q {
            return Some(Location::Vertex { vertex: mesh.tail(hs[i]), corner: hs[i] });
        }
    }
    for i in 0..3 {
        if s[i] == 0.0 {
            return Some(Location::Edge(canonical(mesh, hs[i])));
        }
    }
    Some(Location::Face(f))
}

/// The coordinates, in the chart of the location's face, of `p` given in the chart of `f`
/// (`f` one of the faces at the location).
pub fn to_location_chart(
    mesh: &HalfedgeMesh,
    param: &ExactParam,
    location: Location,
    f: FaceId,
    p: [i64; 2],
) -> [i64; 2] {
    match location {
        Location::Edge(h) if mesh.face(h) != Some(f) => {
            let m = param.across[h.index()];
            let y = m.point(Vector2::new(p[0] as f64, p[1] as f64));
            [y.x as i64, y.y as i64]
        }
        _ => p,
    }
}
