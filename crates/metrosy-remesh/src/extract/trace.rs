//! Ports and their tracing (QEx's second step): every lattice point has one port per lattice
//! direction leaving it into the parameter triangulation (4 or 6 at regular points, `order − k`
//! at a cone of curvature `k · 2π/order`); a port's unit lattice segment is traced across
//! triangles, through vertices and over seams (applying the exact transitions) to the lattice
//! point it ends at, where it arrives through that point's opposite port.

use super::points::{Location, Points, locate, orient, to_location_chart};
use super::snap::{Affine, ExactParam};
use crate::RemeshError;
use crate::lattice::Lattice;
use metrosy_mesh::nalgebra::Vector2;
use metrosy_mesh::{FaceId, HalfedgeId, HalfedgeMesh};

/// A port: a lattice direction leaving a lattice point into a face, in that face's chart.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Port {
    /// The face the direction points into (closed).
    pub face: FaceId,
    /// The direction, in lattice coordinates of the face's chart.
    pub dir: [i64; 2],
}

/// The unit lattice directions, counter-clockwise from `e₁`.
pub fn directions(lattice: Lattice) -> &'static [[i64; 2]] {
    match lattice {
        Lattice::Square => &[[1, 0], [0, 1], [-1, 0], [0, -1]],
        Lattice::Triangular => &[[1, 0], [0, 1], [-1, 1], [-1, 0], [0, -1], [1, -1]],
    }
}

fn v(p: [i64; 2]) -> Vector2<f64> {
    Vector2::new(p[0] as f64, p[1] as f64)
}

fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    orient(Vector2::zeros(), a, b)
}

/// The corner of `face` at the tail of which `vertex` is.
fn corner_in(mesh: &HalfedgeMesh, face: FaceId, vertex: metrosy_mesh::VertexId) -> Option<HalfedgeId> {
    mesh.face_halfedges(face).into_iter().find(|&h| mesh.tail(h) == vertex)
}

/// Whether `d` is in the half-open sector `[next − p, prev − p)` of corner `c`.
fn in_sector(mesh: &HalfedgeMesh, param: &ExactParam, c: HalfedgeId, d: Vector2<f64>) -> bool {
    let p = param.corner[c.index()];
    let a = param.corner[mesh.next(c).index()] - p;
    let b = param.corner[mesh.prev(c).index()] - p;
    // Each sector is a triangle's corner (< π), so these two signs decide.
    let ca = cross(a, d);
    (ca > 0.0 || (ca == 0.0 && a.dot(&d) > 0.0)) && cross(d, b) > 0.0
}

/// Rotates counter-clockwise around the vertex of corner `c` until the corner whose half-open
/// sector contains `d` (given in the chart of `face(c)`); returns it, `d` in its chart and the map
/// from the chart of `face(c)` to it.
pub fn sector_of(
    mesh: &HalfedgeMesh,
    param: &ExactParam,
    mut c: HalfedgeId,
    mut d: [i64; 2],
) -> Option<(HalfedgeId, [i64; 2], Affine)> {
    let mut map = Affine::IDENTITY;
    for _ in 0..=mesh.valence(mesh.tail(c)) {
        if in_sector(mesh, param, c, v(d)) {
            return Some((c, d, map));
        }
        let n = mesh.twin(mesh.prev(c));
        let step = param.across[n.index()];
        d = step.dir(d);
        map = step.after(&map);
        c = n;
    }
    None
}

/// The port at a lattice point of `location` for direction `d` into the closed face `f`
/// (chart of `f`).
pub fn canonical_port(
    mesh: &HalfedgeMesh,
    param: &ExactParam,
    location: Location,
    f: FaceId,
    d: [i64; 2],
) -> Option<Port> {
    match location {
        Location::Face(_) => Some(Port { face: f, dir: d }),
        Location::Edge(h) => {
            let fh = mesh.face(h)?;
            let dh = if fh == f { d } else { param.across[h.index()].dir(d) };
            let a = param.corner[h.index()];
            let b = param.corner[mesh.next(h).index()];
            let s = cross(b - a, v(dh));
            if s > 0.0 || (s == 0.0 && (b - a).dot(&v(dh)) > 0.0) {
                Some(Port { face: fh, dir: dh })
            } else {
                let t = mesh.twin(h);
                Some(Port { face: mesh.face(t)?, dir: param.across[t.index()].dir(dh) })
            }
        }
        Location::Vertex { vertex, .. } => {
            let c = corner_in(mesh, f, vertex)?;
            let (c, d, _) = sector_of(mesh, param, c, d)?;
            Some(Port { face: mesh.face(c)?, dir: d })
        }
    }
}

/// The ports of a lattice point, counter-clockwise.
pub fn ports(mesh: &HalfedgeMesh, param: &ExactParam, location: Location) -> Vec<Port> {
    let dirs = directions(param.lattice);
    match location {
        Location::Face(f) => dirs.iter().map(|&dir| Port { face: f, dir }).collect(),
        Location::Edge(h) => {
            let Some(fh) = mesh.face(h) else { return Vec::new() };
            dirs.iter().filter_map(|&d| canonical_port(mesh, param, location, fh, d)).collect()
        }
        Location::Vertex { corner, .. } => {
            let mut out = Vec::new();
            let start = corner;
            let mut c = corner;
            while let Some(f) = mesh.face(c) {
                let p = param.corner[c.index()];
                let a = param.corner[mesh.next(c).index()] - p;
                let mut here: Vec<(f64, [i64; 2])> = dirs
                    .iter()
                    .filter(|&&d| in_sector(mesh, param, c, v(d)))
                    .map(|&d| {
                        let e = param.lattice.basis_matrix();
                        let (ea, ed) = (e * a, e * v(d));
                        ((ea.x * ed.y - ea.y * ed.x).atan2(ea.dot(&ed)).rem_euclid(std::f64::consts::TAU), d)
                    })
                    .collect();
                here.sort_by(|x, y| x.0.total_cmp(&y.0));
                out.extend(here.into_iter().map(|(_, dir)| Port { face: f, dir }));
                c = mesh.twin(mesh.prev(c));
                if c == start {
                    break;
                }
            }
            out
        }
    }
}

/// Where a traced port ends: the lattice point and its port the segment arrives through.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Arrival {
    /// The point's index.
    pub point: u32,
    /// The port at that point pointing back along the segment.
    pub port: Port,
}

/// Traces the unit segment of `port` from the point `start` (chart of `port.face`).
pub fn trace(
    mesh: &HalfedgeMesh,
    param: &ExactParam,
    points: &Points,
    port: Port,
    start: [i64; 2],
) -> Result<Arrival, RemeshError> {
    let mut f = port.face;
    let mut d = port.dir;
    let mut p = v(start);
    let mut passed = None;
    let limit = 4 * mesh.num_faces() + 16;
    let fail = |face: FaceId| RemeshError::Extraction { face, reason: "a traced lattice segment is lost" };
    for _ in 0..limit {
        let q = p + v(d);
        let qi = [q.x as i64, q.y as i64];
        if let Some(location) = locate(mesh, param, f, qi) {
            let at = to_location_chart(mesh, param, location, f, qi);
            let point = points.find(location, at).ok_or_else(|| fail(f))?;
            let back = canonical_port(mesh, param, location, f, [-d[0], -d[1]]).ok_or_else(|| fail(f))?;
            return Ok(Arrival { point, port: back });
        }
        let hs = mesh.face_halfedges(f);
        let c = param.face(mesh, f);
        let s = [orient(p, q, c[0]), orient(p, q, c[1]), orient(p, q, c[2])];
        // Through a vertex strictly ahead on the segment (not the one just passed, which is
        // still ahead of the segment's start).
        if let Some(i) =
            (0..3).find(|&i| s[i] == 0.0 && (c[i] - p).dot(&v(d)) > 0.0 && Some(mesh.tail(hs[i])) != passed)
        {
            passed = Some(mesh.tail(hs[i]));
            let (c2, d2, map) = sector_of(mesh, param, hs[i], d).ok_or_else(|| fail(f))?;
            p = map.point(p);
            d = d2;
            f = mesh.face(c2).ok_or_else(|| fail(f))?;
            continue;
        }
        // Out through the edge X → Y with X right of the segment and Y left of it.
        let Some(i) = (0..3).find(|&i| s[i] < 0.0 && s[(i + 1) % 3] > 0.0) else { return Err(fail(f)) };
        let h = hs[i];
        passed = None;
        let t = mesh.twin(h);
        let g = mesh.face(t).ok_or_else(|| fail(f))?;
        let map = param.across[t.index()];
        p = map.point(p);
        d = map.dir(d);
        f = g;
    }
    Err(fail(f))
}
