//! The patch maps: every patch mapped onto its convex target in lattice coordinates — the
//! rectangle `[0, n] × [0, m]` for a quad, the triangle `(0,0), (n,0), (0,n)` for a triangle
//! (lattice coordinates `(i, j)` of `i e₁ + j e₂`, an affine image of the equilateral triangle
//! of side `n`) — by a Tutte map with positive symmetric weights.
//!
//! Why Tutte: with the boundary on a convex polygon and positive weights the map is a bijection
//! (Tutte 1963, Floater 2003) as long as no edge joins two vertices of one straight side — the
//! pipeline splits those chords first. Tutte maps commute with affine maps of the target, so
//! solving in lattice coordinates is solving on the equilateral triangle. The weights are the
//! cotangent weights of the flat cone metric (vertex-scaled lengths) clamped below at a small
//! positive value: near-harmonic, hence low distortion, yet positive. (On bimba, spot and the
//! bunny they give the same corner-angle errors within 0.1° as the 3D cotangent weights: the
//! distortion that remains comes from the sides — edge paths placed by arc length on straight
//! sides — and from the cones.) Every side is placed linearly by its path's arc length in the flat
//! cone metric, so the two patches of an edge of P agree on where each of its lattice points
//! lies; and since the flat metric is conformal to the surface's and makes each patch a square
//! or an equilateral triangle, a harmonic map with that boundary correspondence is close to the
//! patch's developed flat metric (it would be exactly for geodesic sides and exact harmonic
//! weights).

use super::patches::Patch;
use super::{Classes, Polyhedron, PolyhedronError};
use metrosy_mesh::{FaceId, SurfaceMesh, VertexId};
use metrosy_sparse::{LaplacianPattern, SpdSolver};
use std::collections::HashMap;

/// Smallest weight of an edge: keeps the map a Tutte map where a cotangent weight is ≤ 0.
const MIN_WEIGHT: f64 = 0.05;

/// A patch's map to its target.
#[derive(Clone, Debug)]
pub struct Chart {
    /// Lattice steps along sides 0 and 1 (a triangle has `m = n`).
    pub n: usize,
    /// See `n`.
    pub m: usize,
    /// Whether the target is a triangle.
    pub triangle: bool,
    /// Image of every patch vertex, in lattice coordinates.
    pub uv: HashMap<VertexId, [f64; 2]>,
}

impl Chart {
    /// The target's corners in lattice coordinates.
    pub fn corners(&self) -> Vec<[f64; 2]> {
        let (n, m) = (self.n as f64, self.m as f64);
        if self.triangle { vec![[0.0, 0.0], [n, 0.0], [0.0, n]] } else { vec![[0.0, 0.0], [n, 0.0], [n, m], [0.0, m]] }
    }
}

/// The arc-length fractions (0 to 1) along a path's vertices, from segment lengths.
pub(crate) fn fractions(segments: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut s = vec![0.0];
    for d in segments {
        s.push(s.last().copied().unwrap_or(0.0) + d);
    }
    let total = s.last().copied().unwrap_or(0.0);
    s.iter().map(|&x| if total > 0.0 { x / total } else { 0.0 }).collect()
}

/// The fractions along side `k` of face `f` (from its corner `k`), from the per-edge `arc`
/// (from each edge's `a`).
pub(crate) fn side_fractions(poly: &Polyhedron, arc: &[Vec<f64>], f: usize, k: usize) -> Vec<f64> {
    let (e, forward) = poly.face_edges[f][k];
    if forward { arc[e].clone() } else { arc[e].iter().rev().map(|t| 1.0 - t).collect() }
}

/// Maps `patch` onto its target.
pub(crate) fn chart(
    mesh: &SurfaceMesh,
    flat: &metrosy_mesh::EdgeData<f64>,
    poly: &Polyhedron,
    classes: &Classes,
    paths: &[Vec<VertexId>],
    arc: &[Vec<f64>],
    patch: &Patch,
) -> Result<Chart, PolyhedronError> {
    let f = patch.face;
    let sides = &poly.face_edges[f];
    let n = classes.steps_of(sides[0].0);
    let m = classes.steps_of(sides[1].0);
    let mut chart = Chart { n, m, triangle: sides.len() == 3, uv: HashMap::new() };
    let corners = chart.corners();
    // Boundary: every side by arc length between its corners.
    let mut local: HashMap<VertexId, usize> = HashMap::new();
    let mut pinned_uv: Vec<[f64; 2]> = Vec::new();
    for k in 0..sides.len() {
        let side = super::patches::side_path(poly, paths, f, k);
        let t = side_fractions(poly, arc, f, k);
        let (c0, c1) = (corners[k], corners[(k + 1) % corners.len()]);
        for (v, &t) in side.iter().zip(&t).take(side.len() - 1) {
            local.insert(*v, pinned_uv.len());
            pinned_uv.push([c0[0] + t * (c1[0] - c0[0]), c0[1] + t * (c1[1] - c0[1])]);
        }
    }
    let nb = pinned_uv.len();
    let conn = mesh.connectivity();
    let mut edges: Vec<[usize; 2]> = Vec::new();
    let mut weights: Vec<f64> = Vec::new();
    let mut edge_slot: HashMap<(usize, usize), usize> = HashMap::new();
    for &g in &patch.faces {
        let vs = conn.face_vertices(g);
        let hs = conn.face_halfedges(g);
        // Side lengths in the flat metric, the side k from corner k to k+1.
        let l: Vec<f64> = hs.iter().map(|&h| flat[conn.edge(h)]).collect();
        let area = metrosy_mesh::intrinsic::triangle_area(l[0], l[1], l[2]).unwrap_or(0.0);
        for k in 0..3 {
            let next = local.len();
            let i = *local.entry(vs[k]).or_insert(next);
            let next = local.len();
            let j = *local.entry(vs[(k + 1) % 3]).or_insert(next);
            // Half the cotangent of the angle opposite this side, in the flat metric: cotangent
            // weights reproduce a flat triangulation's own development (linear precision), so
            // the map is the patch's development up to its sides' placement.
            let (a, b, c) = (l[k], l[(k + 1) % 3], l[(k + 2) % 3]);
            let cot = if area > 0.0 { (b * b + c * c - a * a) / (4.0 * area) } else { f64::NAN };
            let key = (i.min(j), i.max(j));
            let slot = *edge_slot.entry(key).or_insert_with(|| {
                edges.push([key.0, key.1]);
                weights.push(0.0);
                weights.len() - 1
            });
            weights[slot] += 0.5 * cot;
        }
    }
    for w in &mut weights {
        *w = w.max(MIN_WEIGHT);
    }
    let size = local.len();
    let mut pattern = LaplacianPattern::from_edges(size, &edges);
    pattern.fill_slice(&weights);
    let pinned: Vec<usize> = (0..nb).collect();
    let solver_err = |source| PolyhedronError::Solver { face: f, source };
    let mut solver = SpdSolver::new(pattern.matrix().symbolic(), &pinned).map_err(solver_err)?;
    solver.factorize(pattern.matrix().as_ref()).map_err(solver_err)?;
    let zeros = vec![0.0; size];
    let mut xs = vec![0.0; size];
    let mut ys = vec![0.0; size];
    for (i, uv) in pinned_uv.iter().enumerate() {
        xs[i] = uv[0];
        ys[i] = uv[1];
    }
    let sol = solver.solve_many_with_pinned(&[&zeros, &zeros], &[&xs, &ys]).map_err(solver_err)?;
    for (v, &i) in &local {
        chart.uv.insert(*v, [sol[0][i], sol[1][i]]);
    }
    // Bijective by construction; checked exactly in floating point.
    for &g in &patch.faces {
        let q = image(&chart, conn.face_vertices(g));
        let o = robust::orient2d(
            robust::Coord { x: q[0][0], y: q[0][1] },
            robust::Coord { x: q[1][0], y: q[1][1] },
            robust::Coord { x: q[2][0], y: q[2][1] },
        );
        if o.is_nan() || o <= 0.0 {
            return Err(PolyhedronError::Fold { face: f, mesh_face: g.0, orientation: o });
        }
    }
    Ok(chart)
}

/// The image of a face's corners (all in the chart: only called on the patch's faces).
pub(crate) fn image(chart: &Chart, vs: [VertexId; 3]) -> [[f64; 2]; 3] {
    vs.map(|v| chart.uv.get(&v).copied().unwrap_or([f64::NAN; 2]))
}

/// The 3D direction of the chart's `e₁` on face `g` (the inverse Jacobian applied to `(1, 0)`),
/// unit length; `None` on a degenerate face.
pub(crate) fn e1_on_face(mesh: &SurfaceMesh, chart: &Chart, g: FaceId) -> Option<metrosy_mesh::nalgebra::Vector3<f64>> {
    let vs = mesh.connectivity().face_vertices(g);
    let q = image(chart, vs);
    let (a, b) = ([q[1][0] - q[0][0], q[1][1] - q[0][1]], [q[2][0] - q[0][0], q[2][1] - q[0][1]]);
    let det = a[0] * b[1] - a[1] * b[0];
    if det.abs() < 1e-300 || !det.is_finite() {
        return None;
    }
    // Solve α a + β b = (1, 0).
    let (alpha, beta) = (b[1] / det, -a[1] / det);
    let p = vs.map(|v| *mesh.position(v));
    let d = (p[1] - p[0]) * alpha + (p[2] - p[0]) * beta;
    let len = d.norm();
    (len > 0.0 && len.is_finite()).then(|| d / len)
}
