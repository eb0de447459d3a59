//! A path across a fixed triangulation as a polyline — the mesh vertices it passes and the points
//! where it crosses edges — and one straightening round on it: the strip of triangles it runs
//! through, opened at every vertex it passes on the side it turns to, developed into the plane,
//! and its shortest path ([`super::funnel`]).
//!
//! Why a polyline and not an edge path between rounds: a geodesic may lie many triangles away
//! from the first edge path, and each round moves the path by about one ring of triangles. As
//! edge paths every round would split edges, and the splits of the early rounds would stay in the
//! mesh as needles where the path no longer is. As a polyline the mesh stays fixed until the
//! path is straight; only its final crossings become vertices.

use super::StraightenFailure;
use super::funnel::{self, Point, Portal};
use super::splitmesh::SplitMesh;
use std::collections::HashMap;

/// One point of a polyline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Ev {
    /// A mesh vertex.
    V(u32),
    /// The edge `(a, b)` crossed at fraction `t` from `a` (strictly inside).
    X(u32, u32, f64),
}

/// A failure and the mesh vertex it is at.
pub(crate) type Fail = (u32, StraightenFailure);

/// How a polyline passes an interior vertex.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Turn {
    /// Index of the vertex in the polyline.
    pub(crate) at: usize,
    /// The angle on the left (counter-clockwise from the outgoing to the incoming direction)
    /// and on the right.
    pub(crate) sides: [f64; 2],
    /// The triangles around the vertex from the incoming direction to the outgoing one, going
    /// clockwise (the left side) and counter-clockwise (the right side).
    fans: [Vec<u32>; 2],
}

/// The vertex's ring: its neighbours counter-clockwise, their angles from the first, and the
/// total angle.
struct Ring {
    nbrs: Vec<u32>,
    theta: Vec<f64>,
    total: f64,
}

fn ring(mesh: &SplitMesh, v: u32, first: u32) -> Result<Ring, Fail> {
    let bad = (v, StraightenFailure::Degenerate);
    let nbrs = mesh.ring_from(v, first, 4096);
    if nbrs.len() < 3 || mesh.apex(v, *nbrs.last().ok_or(bad)?) != Some(first) {
        return Err(bad);
    }
    let mut theta = Vec::with_capacity(nbrs.len());
    let mut sum = 0.0;
    for k in 0..nbrs.len() {
        theta.push(sum);
        sum += mesh.corner(v, nbrs[k], nbrs[(k + 1) % nbrs.len()]).ok_or(bad)?;
    }
    Ok(Ring { nbrs, theta, total: sum })
}

impl Ring {
    /// The direction from the centre `v` towards the polyline point `e` (which lies on an edge
    /// or at a vertex of a triangle at `v`), as an angle.
    fn direction(&self, mesh: &SplitMesh, v: u32, e: Ev) -> Option<f64> {
        let k_of = |w: u32| self.nbrs.iter().position(|&x| x == w);
        match e {
            Ev::V(w) => Some(self.theta[k_of(w)?]),
            Ev::X(a, b, t) => {
                let (ka, kb) = (k_of(a)?, k_of(b)?);
                let n = self.nbrs.len();
                // The triangle (v, c1, c2) counter-clockwise, the point at fraction s from c1.
                let (k1, s) = if (ka + 1) % n == kb {
                    (ka, t)
                } else if (kb + 1) % n == ka {
                    (kb, 1.0 - t)
                } else {
                    return None;
                };
                let (c1, c2) = (self.nbrs[k1], self.nbrs[(k1 + 1) % n]);
                let (l1, l2, l12) = (mesh.length(v, c1)?, mesh.length(v, c2)?, mesh.length(c1, c2)?);
                let sq = (1.0 - s) * l1 * l1 + s * l2 * l2 - s * (1.0 - s) * l12 * l12;
                let lp = (sq > 0.0).then(|| sq.sqrt())?;
                let a = metrosy_mesh::intrinsic::triangle_angles(s * l12, lp, l1)?[0];
                Some(self.theta[k1] + a)
            }
        }
    }

    /// The face index (in ring order) whose angular span holds `d`; `open_low` decides a
    /// direction exactly along an edge: the face on its clockwise side (`true`) or
    /// counter-clockwise side.
    fn face_at(&self, d: f64, clockwise_side: bool) -> usize {
        let n = self.nbrs.len();
        for k in 0..n {
            let lo = self.theta[k];
            let hi = if k + 1 < n { self.theta[k + 1] } else { self.total };
            let inside = if clockwise_side { lo < d && d <= hi } else { lo <= d && d < hi };
            if inside {
                return k;
            }
        }
        if clockwise_side { n - 1 } else { 0 }
    }
}

/// How the polyline passes each of its interior vertices.
pub(crate) fn turns(mesh: &SplitMesh, line: &[Ev]) -> Result<Vec<Turn>, Fail> {
    let mut out = Vec::new();
    for i in 1..line.len().saturating_sub(1) {
        let Ev::V(v) = line[i] else { continue };
        let bad = (v, StraightenFailure::Degenerate);
        let first = match line[i - 1] {
            Ev::V(w) => w,
            Ev::X(a, _, _) => a,
        };
        let r = ring(mesh, v, first)?;
        let din = r.direction(mesh, v, line[i - 1]).ok_or(bad)?;
        let dout = r.direction(mesh, v, line[i + 1]).ok_or(bad)?;
        let left = (din - dout).rem_euclid(r.total);
        let right = r.total - left;
        let n = r.nbrs.len();
        let face = |k: usize| mesh.face_of(v, r.nbrs[k]).ok_or(bad);
        // Left: clockwise from the incoming direction to the outgoing one.
        let (s, e) = (r.face_at(din, true), r.face_at(dout, false));
        let mut steps = (s + n - e) % n;
        if steps == 0 && left > r.theta_span(s) {
            steps = n;
        }
        let left_fan = (0..=steps).map(|j| face((s + n - j % n) % n)).collect::<Result<Vec<_>, _>>()?;
        // Right: counter-clockwise.
        let (s, e) = (r.face_at(din, false), r.face_at(dout, true));
        let mut steps = (e + n - s) % n;
        if steps == 0 && right > r.theta_span(s) {
            steps = n;
        }
        let right_fan = (0..=steps).map(|j| face((s + j) % n)).collect::<Result<Vec<_>, _>>()?;
        out.push(Turn { at: i, sides: [left, right], fans: [left_fan, right_fan] });
    }
    Ok(out)
}

impl Ring {
    fn theta_span(&self, k: usize) -> f64 {
        let hi = if k + 1 < self.nbrs.len() { self.theta[k + 1] } else { self.total };
        hi - self.theta[k]
    }
}

/// The triangle holding the straight piece from `a` to `b` (not both vertices).
fn piece_face(mesh: &SplitMesh, a: Ev, b: Ev) -> Option<u32> {
    let holds = |f: u32, e: Ev| {
        let c = mesh.face(f);
        match e {
            Ev::V(v) => c.contains(&v),
            Ev::X(p, q, _) => c.contains(&p) && c.contains(&q),
        }
    };
    let (p, q) = match (a, b) {
        (Ev::X(p, q, _), _) | (_, Ev::X(p, q, _)) => (p, q),
        _ => return None,
    };
    [mesh.face_of(p, q), mesh.face_of(q, p)].into_iter().flatten().find(|&f| holds(f, a) && holds(f, b))
}

/// One round: the strip with every turn's fan on its side (`left[k]` for `turns[k]`), its
/// shortest path, as a new polyline (bends and crossings).
pub(crate) fn round(mesh: &SplitMesh, line: &[Ev], turns: &[Turn], left: &[bool], snap: f64) -> Result<Vec<Ev>, Fail> {
    let (start, end) = match (line.first(), line.last()) {
        (Some(&Ev::V(a)), Some(&Ev::V(b))) => (a, b),
        _ => return Err((0, StraightenFailure::Degenerate)),
    };
    let mut faces: Vec<u32> = Vec::new();
    let push = |f: u32, faces: &mut Vec<u32>| {
        if faces.last() != Some(&f) {
            faces.push(f);
        }
    };
    let fan_at: HashMap<usize, usize> = turns.iter().enumerate().map(|(k, t)| (t.at, k)).collect();
    for i in 0..line.len() - 1 {
        if !matches!((line[i], line[i + 1]), (Ev::V(_), Ev::V(_))) {
            let f = piece_face(mesh, line[i], line[i + 1]).ok_or((start, StraightenFailure::Degenerate))?;
            push(f, &mut faces);
        }
        if let Some(&k) = fan_at.get(&(i + 1)) {
            for &f in &turns[k].fans[if left[k] { 0 } else { 1 }] {
                push(f, &mut faces);
            }
        }
    }
    let (s, portals, e) = develop(mesh, &faces, start, end)?;
    let bends = funnel::funnel(s, &portals, e);
    let mut corners = vec![(s, None::<usize>)];
    corners.extend(bends.iter().map(|b| (b.at, Some(b.portal))));
    corners.push((e, None));
    let mut out = vec![Ev::V(start)];
    let add = |ev: Ev, out: &mut Vec<Ev>| {
        if out.last() != Some(&ev) {
            out.push(ev);
        }
    };
    for k in 0..corners.len() - 1 {
        let ((a, ia), (b, ib)) = (corners[k], corners[k + 1]);
        add(Ev::V(a.v), &mut out);
        let from = ia.map_or(0, |i| i + 1);
        let to = ib.unwrap_or(portals.len());
        for portal in portals.get(from..to).unwrap_or(&[]) {
            let ends = [portal.left.v, portal.right.v];
            if ends.contains(&a.v) || ends.contains(&b.v) {
                continue;
            }
            let t = funnel::crossing(a.p, b.p, portal).ok_or((portal.right.v, StraightenFailure::Degenerate))?;
            let ev = if t <= snap {
                Ev::V(portal.right.v)
            } else if t >= 1.0 - snap {
                Ev::V(portal.left.v)
            } else {
                Ev::X(portal.right.v, portal.left.v, t)
            };
            add(ev, &mut out);
        }
    }
    add(Ev::V(end), &mut out);
    Ok(out)
}

/// The strip developed into the plane: the start and end points and the portals between
/// consecutive triangles (left and right as seen travelling).
fn develop(mesh: &SplitMesh, strip: &[u32], start: u32, end: u32) -> Result<(Point, Vec<Portal>, Point), Fail> {
    let bad = |v: u32| (v, StraightenFailure::Degenerate);
    let first = *strip.first().ok_or(bad(start))?;
    let [a, b, c] = mesh.face(first);
    let lab = mesh.length(a, b).ok_or(bad(a))?;
    let alpha = mesh.corner(a, b, c).ok_or(bad(a))?;
    let lac = mesh.length(a, c).ok_or(bad(a))?;
    let mut pos: [(u32, [f64; 2]); 3] = [(a, [0.0, 0.0]), (b, [lab, 0.0]), (c, [lac * alpha.cos(), lac * alpha.sin()])];
    let at = |pos: &[(u32, [f64; 2]); 3], v: u32| pos.iter().find(|x| x.0 == v).map(|x| x.1);
    let start_p = Point { p: at(&pos, start).ok_or(bad(start))?, v: start };
    let mut portals = Vec::with_capacity(strip.len());
    for w in strip.windows(2) {
        let (f, g) = (mesh.face(w[0]), mesh.face(w[1]));
        // F = (o, x, y) counter-clockwise with (x, y) shared: right x, left y; G = (y, x, z).
        let k = (0..3).find(|&k| !g.contains(&f[k])).ok_or(bad(f[0]))?;
        let (x, y) = (f[(k + 1) % 3], f[(k + 2) % 3]);
        if !(g.contains(&x) && g.contains(&y)) {
            return Err(bad(x));
        }
        let (px, py) = (at(&pos, x).ok_or(bad(x))?, at(&pos, y).ok_or(bad(y))?);
        portals.push(Portal { left: Point { p: py, v: y }, right: Point { p: px, v: x } });
        let z = *g.iter().find(|&&v| v != x && v != y).ok_or(bad(y))?;
        // z is left of y → x, at the corner angle of G at y.
        let angle = mesh.corner(y, x, z).ok_or(bad(y))?;
        let d = mesh.length(y, z).ok_or(bad(y))?;
        let (ux, uy) = (px[0] - py[0], px[1] - py[1]);
        let n = ux.hypot(uy);
        if !(n > 0.0 && n.is_finite()) {
            return Err(bad(y));
        }
        let (ux, uy) = (ux / n, uy / n);
        let (s, co) = angle.sin_cos();
        let pz = [py[0] + d * (co * ux - s * uy), py[1] + d * (s * ux + co * uy)];
        pos = [(x, px), (y, py), (z, pz)];
    }
    let end_p = Point { p: at(&pos, end).ok_or(bad(end))?, v: end };
    Ok((start_p, portals, end_p))
}
