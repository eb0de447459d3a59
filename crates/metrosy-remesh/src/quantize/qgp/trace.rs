//! The cones' separatrices in the unquantized seamless map `s·u⁰`, traced together as a
//! motorcycle graph (Campen, Bommes, Kobbelt 2015, §4): every cone of curvature `kπ/2` sends
//! `4 − k` iso-lines, one per lattice direction in its corner sectors; all are advanced one
//! triangle at a time in order of the length they have travelled, and each stops where it meets
//! one already traced (a T-junction). Crossing a seam applies the layout's transition.
//!
//! Directions are lattice axes (`±e₁`, `±e₂`), so which side of an iso-line a point lies on is
//! the sign of one coordinate difference — exact in floating point. A line through a vertex is
//! taken to pass on the vertex's left (symbolic perturbation), and after entering a triangle only
//! its third vertex is tested, so a trace never leaves through the edge it came in by.

use super::error::QgpError;
use crate::layout::SeamlessLayout;
use metrosy_mesh::nalgebra::Vector2;
use metrosy_mesh::{FaceId, HalfedgeId, HalfedgeMesh, VertexId};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// The lattice directions `e₁, e₂, −e₁, −e₂`, counter-clockwise: direction `d` is `d · π/2`.
pub(crate) fn direction(d: u8) -> Vector2<f64> {
    match d % 4 {
        0 => Vector2::new(1.0, 0.0),
        1 => Vector2::new(0.0, 1.0),
        2 => Vector2::new(-1.0, 0.0),
        _ => Vector2::new(0.0, -1.0),
    }
}

/// `w` rotated by `r · π/2` (exact).
pub(crate) fn rotate(r: u8, w: Vector2<f64>) -> Vector2<f64> {
    match r % 4 {
        0 => w,
        1 => Vector2::new(-w.y, w.x),
        2 => -w,
        _ => Vector2::new(w.y, -w.x),
    }
}

/// The coordinate of `w` across direction `d` (`cross(d, w)`: positive on the left), exact.
fn across(d: u8, w: Vector2<f64>) -> f64 {
    let e = direction(d);
    e.x * w.y - e.y * w.x
}

/// The coordinate of `w` along direction `d`, exact.
fn along(d: u8, w: Vector2<f64>) -> f64 {
    direction(d).dot(&w)
}

/// A seam crossed: the cut-graph arc and whether from its left side to its right.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Seam {
    /// The seam arc.
    pub arc: u32,
    /// From the arc's left side (its halfedges' faces) to its right.
    pub to_right: bool,
}

/// The map from a face's chart to its neighbour's across one halfedge: `x ↦ R^rot x + t`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Across {
    pub(crate) rot: u8,
    pub(crate) t: Vector2<f64>,
    pub(crate) seam: Option<Seam>,
}

/// The charts are turned by this angle (radians) before tracing. A rotated seamless map is
/// seamless (the transitions' rotations are lattice rotations, which commute with it), and its
/// T-mesh has the same combinatorics wherever the map is in general position; but the layout is
/// not: its root edge lies exactly on `e₁` from the pinned cone, and symmetric shapes put other
/// edges and cones exactly on iso-lines, where a separatrix along an edge meets a vertex within
/// round-off on the wrong side in a neighbouring chart and the traced graph stops being planar.
const GENERIC_ROTATION: f64 = 3.3e-7;

/// The scaled layout: corner positions per halfedge and the maps across every halfedge.
#[derive(Clone, Debug)]
pub(crate) struct Charts {
    pub(crate) corner: Vec<Vector2<f64>>,
    pub(crate) across: Vec<Across>,
}

impl Charts {
    /// `s·u⁰` of `layout` (square lattice: lattice coordinates are Cartesian), turned by
    /// [`GENERIC_ROTATION`].
    pub(crate) fn new(mesh: &HalfedgeMesh, layout: &SeamlessLayout, s: f64) -> Self {
        let n = 3 * mesh.num_faces();
        let turn = metrosy_mesh::nalgebra::Rotation2::new(GENERIC_ROTATION);
        let corner = (0..n).map(|h| turn * (layout.copy_uv[layout.copy_of_corner[h] as usize] * s)).collect();
        let id = Across { rot: 0, t: Vector2::zeros(), seam: None };
        let mut across = vec![id; n];
        for (a, arc) in layout.cut.arcs.iter().enumerate() {
            let tr = layout.transitions[a];
            let r = tr.rotation.rem_euclid(4) as u8;
            let t = turn * (tr.translation * s);
            for &h in &arc.halfedges {
                // u_left = R^r u_right + t, so u_right = R^{−r} (u_left − t).
                let inv = (4 - r) % 4;
                across[h.index()] =
                    Across { rot: inv, t: -rotate(inv, t), seam: Some(Seam { arc: a as u32, to_right: true }) };
                across[mesh.twin(h).index()] =
                    Across { rot: r, t, seam: Some(Seam { arc: a as u32, to_right: false }) };
            }
        }
        Self { corner, across }
    }
}

/// One triangle crossed by a separatrix, in that triangle's chart.
#[derive(Clone, Copy, Debug)]
pub struct TraceStep {
    /// The triangle.
    pub face: FaceId,
    /// Where the separatrix enters it (the cone for the first step).
    pub from: Vector2<f64>,
    /// Where it leaves it (or stops).
    pub to: Vector2<f64>,
    /// Its direction in the triangle's chart.
    pub dir: u8,
    /// Length travelled at `from` (lattice units).
    pub start: f64,
    /// The seam crossed on leaving, if the edge left through is cut.
    pub seam_after: Option<Seam>,
}

/// A separatrix: from a cone to where it met another one.
#[derive(Clone, Debug)]
pub struct Separatrix {
    /// The cone's index in the cone list.
    pub cone: usize,
    /// Its port at the cone, counter-clockwise from the first (`0..4 − k`).
    pub port: usize,
    /// The cone's corner (halfedge whose tail is the cone) it leaves through.
    pub corner: HalfedgeId,
    /// The triangles crossed.
    pub steps: Vec<TraceStep>,
    /// The junction it ends at.
    pub end: usize,
}

/// Where a separatrix stopped on another (or on itself).
#[derive(Clone, Copy, Debug)]
pub struct Junction {
    /// The triangle.
    pub face: FaceId,
    /// The point, in the triangle's chart.
    pub point: Vector2<f64>,
    /// The separatrix met, and its step in this triangle.
    pub on: usize,
    /// That step.
    pub on_step: usize,
    /// Length along `on` at the point.
    pub on_at: f64,
    /// The separatrix that stopped here.
    pub by: usize,
}

/// The traced motorcycle graph.
#[derive(Clone, Debug)]
pub struct Motorcycles {
    /// The separatrices.
    pub separatrices: Vec<Separatrix>,
    /// Their junctions.
    pub junctions: Vec<Junction>,
    /// Ports per cone (`4 − k`).
    pub ports: Vec<usize>,
}

/// The ports of cone `v` counter-clockwise: `(corner, direction in the corner's face chart)`.
///
/// The corners' angles are unwrapped into one frame around the cone (the first corner's chart;
/// the charts of the others differ from it by the seams' lattice rotations, carried exactly), and
/// the ports are the multiples of π/2 in `[θ₀, θ₀ + total)`, `total / (π/2)` of them, each in the
/// corner whose half-open sector holds it. Testing every corner in its own chart instead can lose
/// or double a port lying along a seam edge, whose two sides' coordinates differ by round-off.
fn cone_ports(mesh: &HalfedgeMesh, charts: &Charts, v: VertexId) -> Vec<(HalfedgeId, u8)> {
    let quarter = std::f64::consts::FRAC_PI_2;
    let Some(start) = mesh.vertex_halfedge(v) else { return Vec::new() };
    // (corner, its chart's rotation from the first, frame angle of its first edge)
    let mut corners: Vec<(HalfedgeId, u8, f64)> = Vec::new();
    let (mut c, mut rho) = (start, 0u8);
    let mut theta = {
        let a = charts.corner[mesh.next(c).index()] - charts.corner[c.index()];
        a.y.atan2(a.x)
    };
    for _ in 0..=mesh.valence(v) {
        corners.push((c, rho, theta));
        let p = charts.corner[c.index()];
        let a = charts.corner[mesh.next(c).index()] - p;
        let b = charts.corner[mesh.prev(c).index()] - p;
        theta += (a.x * b.y - a.y * b.x).atan2(a.dot(&b));
        let step = charts.across[mesh.prev(c).index()];
        rho = (rho + step.rot) % 4;
        c = mesh.twin(mesh.prev(c));
        if c == start {
            break;
        }
    }
    let total = theta - corners[0].2;
    let count = (total / quarter).round().max(0.0) as i64;
    // The first multiple of π/2 at or after θ₀ (one within round-off of θ₀ is θ₀'s).
    let q0 = corners[0].2 / quarter;
    let n0 = if (q0 - q0.round()).abs() <= 1e-9 { q0.round() } else { q0.ceil() } as i64;
    let mut out = Vec::with_capacity(count as usize);
    let mut i = 0;
    for n in n0..n0 + count {
        let phi = n as f64 * quarter;
        // The last corner whose first edge is at or before φ (within round-off).
        while i + 1 < corners.len() && corners[i + 1].2 <= phi + 1e-12 {
            i += 1;
        }
        let (corner, rho, _) = corners[i];
        out.push((corner, (n.rem_euclid(4) as u8 + rho) % 4));
    }
    out
}

/// A separatrix being traced.
struct Rider {
    face: FaceId,
    p: Vector2<f64>,
    dir: u8,
    entry: Option<HalfedgeId>,
    length: f64,
}

/// Traces the separatrices of `cones` in `charts` (as many per cone as its corners hold lattice
/// directions: `4 − k` at a cone of curvature `kπ/2`).
pub(crate) fn trace_motorcycles(
    mesh: &HalfedgeMesh,
    charts: &Charts,
    cones: &[VertexId],
) -> Result<Motorcycles, QgpError> {
    let mut separatrices = Vec::new();
    let mut riders = Vec::new();
    let mut ports = Vec::with_capacity(cones.len());
    for (i, &v) in cones.iter().enumerate() {
        let found = cone_ports(mesh, charts, v);
        if found.len() < 2 {
            return Err(QgpError::Ports { vertex: v, found: found.len() });
        }
        ports.push(found.len());
        for (port, &(corner, dir)) in found.iter().enumerate() {
            let face = mesh.face(corner).ok_or(QgpError::Ports { vertex: v, found: 0 })?;
            separatrices.push(Separatrix { cone: i, port, corner, steps: Vec::new(), end: usize::MAX });
            riders.push(Rider { face, p: charts.corner[corner.index()], dir, entry: None, length: 0.0 });
        }
    }
    // Per face, the steps traced through it: (separatrix, step).
    let mut in_face: Vec<Vec<(u32, u32)>> = vec![Vec::new(); mesh.num_faces()];
    let mut junctions = Vec::new();
    let limit = 4 * mesh.num_faces() + 16;
    // Shortest travelled first; lengths are non-negative, so their bits order like the values.
    let mut heap: BinaryHeap<Reverse<(u64, usize)>> = (0..riders.len()).map(|i| Reverse((0u64, i))).collect();
    while let Some(Reverse((_, i))) = heap.pop() {
        let r = &riders[i];
        let (f, p, d) = (r.face, r.p, r.dir);
        let exit = match r.entry {
            None => mesh.next(separatrices[i].corner),
            Some(e) => {
                // Only the third vertex decides: the edge entered by has its tail on the left.
                let z = charts.corner[mesh.prev(e).index()];
                if across(d, z - p) > 0.0 { mesh.next(e) } else { mesh.prev(e) }
            }
        };
        let a = charts.corner[exit.index()];
        let b = charts.corner[mesh.next(exit).index()];
        let den = across(d, b - a);
        let lambda = if den > 0.0 { (across(d, p - a) / den).clamp(0.0, 1.0) } else { 0.5 };
        if !lambda.is_finite() {
            return Err(QgpError::Lost { separatrix: i, face: f });
        }
        // The exit point on the line's own iso-value.
        let e = direction(d);
        let q_along = along(d, a) + lambda * (along(d, b) - along(d, a));
        let q = e * q_along + rotate(1, e) * across(d, p);
        let len = (q_along - along(d, p)).max(0.0);
        // The nearest perpendicular step already traced through this face.
        let mut hit: Option<(f64, u32, u32)> = None;
        for &(j, s) in &in_face[f.index()] {
            let st = &separatrices[j as usize].steps[s as usize];
            if st.dir % 2 == d % 2 {
                continue;
            }
            let t = along(d, st.from - p);
            let (lo, hi) = {
                let (x, y) = (across(d, st.from - p), across(d, st.to - p));
                (x.min(y), x.max(y))
            };
            if t > 0.0 && t <= len && lo <= 0.0 && 0.0 <= hi && hit.is_none_or(|h| t < h.0) {
                hit = Some((t, j, s));
            }
        }
        let start = r.length;
        let step_index = separatrices[i].steps.len();
        if let Some((t, j, s)) = hit {
            let point = p + e * t;
            let st = separatrices[j as usize].steps[s as usize];
            let on_at = st.start + along(st.dir, point - st.from);
            separatrices[i].steps.push(TraceStep { face: f, from: p, to: point, dir: d, start, seam_after: None });
            in_face[f.index()].push((i as u32, step_index as u32));
            separatrices[i].end = junctions.len();
            junctions.push(Junction { face: f, point, on: j as usize, on_step: s as usize, on_at, by: i });
            continue;
        }
        let map = charts.across[exit.index()];
        separatrices[i].steps.push(TraceStep { face: f, from: p, to: q, dir: d, start, seam_after: map.seam });
        in_face[f.index()].push((i as u32, step_index as u32));
        if step_index + 1 >= limit {
            let sep = &separatrices[i];
            return Err(QgpError::Unterminated { separatrix: i, cone: cones[sep.cone], steps: step_index + 1 });
        }
        let t = mesh.twin(exit);
        let g = mesh.face(t).ok_or(QgpError::Lost { separatrix: i, face: f })?;
        let r = &mut riders[i];
        r.face = g;
        r.p = rotate(map.rot, q) + map.t;
        r.dir = (d + map.rot) % 4;
        r.entry = Some(t);
        r.length = start + len;
        heap.push(Reverse((r.length.to_bits(), i)));
    }
    Ok(Motorcycles { separatrices, junctions, ports })
}
