//! P's net: the patch maps laid out in one plane, every face of P placed next to its parent in a
//! breadth-first spanning tree of P's faces (from face 0) by the rigid motion that glues their
//! shared edge — the flat pieces of the obelisk unfolded, for pictures. Chart coordinates are
//! Cartesian here (a triangle's `(i, j)` is `i e₁ + j e₂`, `e₂ = (1/2, √3/2)`), in lattice units.
//! Faces of P may overlap in the net when P is not unfoldable from that tree (the net is drawn,
//! not used).

use super::MixedRemesh;
use metrosy_mesh::nalgebra::{Point2, Rotation2, Vector2};
use std::collections::VecDeque;

/// The unfolded charts.
#[derive(Clone, Debug, Default)]
pub struct Net {
    /// Every patch's mesh triangles in the plane: three points each, counter-clockwise.
    pub triangles: Vec<[Point2<f64>; 3]>,
    /// The face of P of every triangle.
    pub triangle_face: Vec<usize>,
    /// Every face of P's corners in the plane.
    pub outlines: Vec<Vec<Point2<f64>>>,
    /// The edges of P along which the net is glued (a spanning tree of P's faces).
    pub glued: Vec<usize>,
    /// The tessellation's lattice lines in the plane, with the face of P of each.
    pub lattice: Vec<([Point2<f64>; 2], usize)>,
}

/// The lattice lines of a chart, in lattice coordinates: the output's edges in the target.
fn lattice_lines(triangle: bool, n: usize, m: usize) -> Vec<[[f64; 2]; 2]> {
    let (nf, mf) = (n as f64, m as f64);
    let mut out = Vec::new();
    if triangle {
        for s in 0..=n {
            let s = s as f64;
            out.push([[0.0, s], [nf - s, s]]);
            out.push([[s, 0.0], [s, nf - s]]);
            out.push([[s, 0.0], [0.0, s]]);
        }
    } else {
        for j in 0..=m {
            out.push([[0.0, j as f64], [nf, j as f64]]);
        }
        for i in 0..=n {
            out.push([[i as f64, 0.0], [i as f64, mf]]);
        }
    }
    out
}

/// Lattice coordinates to the plane: the identity on squares, `e₁, e₂` on triangles.
fn cartesian(triangle: bool, uv: [f64; 2]) -> Point2<f64> {
    if triangle { Point2::new(uv[0] + 0.5 * uv[1], uv[1] * 3f64.sqrt() / 2.0) } else { Point2::new(uv[0], uv[1]) }
}

/// A rigid motion of the plane: `p ↦ R p + t`.
#[derive(Clone, Copy, Debug)]
struct Motion {
    r: Rotation2<f64>,
    t: Vector2<f64>,
}

impl Motion {
    fn apply(&self, p: Point2<f64>) -> Point2<f64> {
        self.r * p + self.t
    }
    /// The motion taking `a → pa` with `b − a` turned onto `pb − pa`.
    fn gluing(a: Point2<f64>, b: Point2<f64>, pa: Point2<f64>, pb: Point2<f64>) -> Self {
        let r = Rotation2::rotation_between(&(b - a), &(pb - pa));
        Self { r, t: pa.coords - r * a.coords }
    }
}

/// Unfolds the charts of `r` into a net.
pub fn net(r: &MixedRemesh) -> Net {
    let poly = &r.polyhedron;
    let nf = poly.faces.len();
    let corner = |f: usize, k: usize| -> Point2<f64> {
        let c = r.charts[f].corners();
        cartesian(r.charts[f].triangle, c[k % c.len()])
    };
    let mut placed: Vec<Option<Motion>> = vec![None; nf];
    let mut out = Net::default();
    if nf == 0 || r.charts.len() != nf {
        return out;
    }
    placed[0] = Some(Motion { r: Rotation2::identity(), t: Vector2::zeros() });
    let mut queue = VecDeque::from([0usize]);
    while let Some(f) = queue.pop_front() {
        let Some(mf) = placed[f] else { continue };
        for (k, &(e, _)) in poly.face_edges[f].iter().enumerate() {
            let pe = poly.edges[e];
            let g = if pe.left == f { pe.right } else { pe.left };
            if placed[g].is_some() {
                continue;
            }
            // The edge runs corner k → k+1 in f and the other way round in g.
            let Some(j) = poly.face_edges[g].iter().position(|&(eg, _)| eg == e) else { continue };
            let (px, py) = (mf.apply(corner(f, k)), mf.apply(corner(f, k + 1)));
            placed[g] = Some(Motion::gluing(corner(g, j), corner(g, j + 1), py, px));
            out.glued.push(e);
            queue.push_back(g);
        }
    }
    let conn = r.refinement.mesh.connectivity();
    for (f, (patch, chart)) in r.patches.iter().zip(&r.charts).enumerate() {
        let Some(m) = placed[f] else { continue };
        out.outlines.push((0..poly.faces[f].len()).map(|k| m.apply(corner(f, k))).collect());
        for [a, b] in lattice_lines(chart.triangle, chart.n, chart.m) {
            out.lattice.push(([a, b].map(|uv| m.apply(cartesian(chart.triangle, uv))), f));
        }
        for &g in &patch.faces {
            let q = super::chart::image(chart, conn.face_vertices(g));
            out.triangles.push(q.map(|uv| m.apply(cartesian(chart.triangle, uv))));
            out.triangle_face.push(f);
        }
    }
    out
}
