//! An intrinsic triangulation of the input's vertices: its own connectivity (edges may join a
//! vertex to itself, two edges may join the same pair), one coordinate per edge from which a
//! scheme reads its length (Penner coordinates for vertex scaling, inversive distances for Ricci
//! flow), and flips that keep the scheme's decorated surface while changing the triangulation.

use super::correspondence::{Correspondence, place_left};
use metrosy_mesh::{EdgeData, HalfedgeMesh};

pub(crate) const NONE: u32 = u32::MAX;

/// An intrinsic triangulation with the same vertices as the input mesh (Gillespie, Springborn,
/// Crane 2021): one log-length `λ_e = 2 log ℓ_e` per edge at `u = 0`, changed by Ptolemy flips.
///
/// In a metric made by Ricci flow ([`crate::ricci_flow`]) the log-lengths are those of the
/// metric itself: read its lengths at `u = 0`, not at [`crate::ConeMetric::u`] (which are the
/// circle radii's factors there).
///
/// Edge `e` has halfedges `2e` and `2e + 1`; edge `e < E` starts as input edge `e` (halfedge
/// `2e` runs like the input's `edge_halfedge(e)`), so before any flip the triangulation *is*
/// the input. The lengths at factors `u` are `ℓ̃_ij = e^{(λ_ij + u_i + u_j)/2}`: Ptolemy's
/// relation commutes with this scaling, so a flip made at any `u` is valid at every `u`.
/// Input edges are tracked through the flips ([`IntrinsicTriangulation::crossings`]).
#[derive(Clone, Debug, PartialEq)]
pub struct IntrinsicTriangulation {
    pub(crate) num_vertices: usize,
    pub(crate) next: Vec<u32>,
    pub(crate) tail: Vec<u32>,
    /// Face of each halfedge, [`NONE`] on the boundary.
    pub(crate) face: Vec<u32>,
    /// One halfedge of each face.
    pub(crate) face_halfedge: Vec<u32>,
    /// The scheme's coordinate of each edge: `λ_e = 2 log ℓ_e` at `u = 0` for vertex scaling
    /// (what the public length methods read), the inversive distance `I_e` for Ricci flow.
    pub(crate) coordinate: Vec<f64>,
    pub(crate) flips: usize,
    pub(crate) correspondence: Correspondence,
}

#[inline]
pub(crate) fn twin(h: u32) -> u32 {
    h ^ 1
}

#[inline]
pub(crate) fn edge(h: u32) -> usize {
    (h >> 1) as usize
}

/// How a flip sets the new diagonal's length.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum FlipKind {
    /// Ptolemy's relation: the same decorated hyperbolic surface (Penner coordinates).
    Ptolemy,
    /// The Euclidean diagonal at `u = 0`: the same Euclidean metric.
    Euclidean,
}

/// `log(e^x + e^y)` without overflow.
fn log_add(x: f64, y: f64) -> f64 {
    let (hi, lo) = if x > y { (x, y) } else { (y, x) };
    hi + (lo - hi).exp().ln_1p()
}

impl IntrinsicTriangulation {
    /// The input mesh as an intrinsic triangulation with the given (valid) lengths.
    pub(crate) fn new(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Self {
        let ne = mesh.num_edges();
        // Input halfedge → intrinsic halfedge.
        let mut of_input = vec![NONE; mesh.num_halfedges()];
        for e in mesh.edges() {
            let h = mesh.edge_halfedge(e);
            of_input[h.index()] = 2 * e.0;
            of_input[mesh.twin(h).index()] = 2 * e.0 + 1;
        }
        let mut next = vec![NONE; 2 * ne];
        let mut tail = vec![NONE; 2 * ne];
        let mut face = vec![NONE; 2 * ne];
        for h in mesh.halfedges() {
            let i = of_input[h.index()] as usize;
            next[i] = of_input[mesh.next(h).index()];
            tail[i] = mesh.tail(h).0;
            face[i] = mesh.face(h).map_or(NONE, |f| f.0);
        }
        let face_halfedge = mesh.faces().map(|f| of_input[mesh.face_halfedges(f)[0].index()]).collect();
        let coordinate = mesh.edges().map(|e| 2.0 * lengths[e].ln()).collect();
        Self {
            num_vertices: mesh.num_vertices(),
            next,
            tail,
            face,
            face_halfedge,
            coordinate,
            flips: 0,
            correspondence: Correspondence::new(ne, mesh.num_faces()),
        }
    }

    /// Number of vertices (those of the input).
    pub fn num_vertices(&self) -> usize {
        self.num_vertices
    }
    /// Number of edges (that of the input: a flip replaces an edge).
    pub fn num_edges(&self) -> usize {
        self.coordinate.len()
    }
    /// Number of faces (that of the input).
    pub fn num_faces(&self) -> usize {
        self.face_halfedge.len()
    }
    /// Flips made since the input triangulation.
    pub fn flips(&self) -> usize {
        self.flips
    }
    /// The two vertices of edge `e` (tail and head of halfedge `2e`).
    pub fn edge_vertices(&self, e: usize) -> [usize; 2] {
        [self.tail[2 * e] as usize, self.tail[2 * e + 1] as usize]
    }
    /// The three halfedges of face `f`, in order.
    pub fn face_halfedges(&self, f: usize) -> [u32; 3] {
        let h0 = self.face_halfedge[f];
        let h1 = self.next[h0 as usize];
        [h0, h1, self.next[h1 as usize]]
    }
    /// The three vertices of face `f` (tails of its halfedges), counter-clockwise.
    pub fn face_vertices(&self, f: usize) -> [usize; 3] {
        self.face_halfedges(f).map(|h| self.tail[h as usize] as usize)
    }
    /// Whether edge `e` lies on the boundary.
    pub fn is_boundary_edge(&self, e: usize) -> bool {
        self.face[2 * e] == NONE || self.face[2 * e + 1] == NONE
    }
    /// The log-length `λ̃_e = λ_e + u_i + u_j` of edge `e` at factors `u`.
    #[inline]
    pub fn scaled_log_length(&self, e: usize, u: &[f64]) -> f64 {
        let [i, j] = self.edge_vertices(e);
        self.coordinate[e] + u[i] + u[j]
    }
    /// The length of edge `e` at factors `u`.
    #[inline]
    pub fn length(&self, e: usize, u: &[f64]) -> f64 {
        (0.5 * self.scaled_log_length(e, u)).exp()
    }
    /// The halfedge after `h` in its face, counter-clockwise (halfedges of edge `e` are `2e` and
    /// `2e + 1`, twins of each other).
    pub fn next_halfedge(&self, h: u32) -> u32 {
        self.next[h as usize]
    }
    /// The vertex halfedge `h` leaves.
    pub fn halfedge_tail(&self, h: u32) -> usize {
        self.tail[h as usize] as usize
    }
    /// The face of halfedge `h`, `None` on the boundary.
    pub fn halfedge_face(&self, h: u32) -> Option<usize> {
        let f = self.face[h as usize];
        (f != NONE).then_some(f as usize)
    }
    /// Per input edge at vertex-scaling factors `u` (one per vertex): the length of its chord
    /// (the straight segment its normal path develops to in the strip of intrinsic triangles it
    /// crosses; this is its length in [`crate::ConeMetric::lengths`]) and how the chord leaves
    /// its first and its second vertex (those of the input's `edge_vertices`). For locating
    /// points of the input faces, whose sides are these chords, in the intrinsic triangulation.
    pub fn input_chords(&self, u: &[f64]) -> Vec<(f64, [super::correspondence::ChordStart; 2])> {
        let lengths: Vec<f64> = (0..self.num_edges()).map(|e| self.length(e, u)).collect();
        self.correspondence.chord_ends(self, &lengths)
    }
    /// Crossings of an input edge with an intrinsic edge (0 before any flip).
    pub fn crossings(&self) -> usize {
        self.correspondence.crossings()
    }

    /// Angular coordinates for the given edge lengths: for every halfedge with a face, the angle
    /// at its tail from a reference halfedge leaving the same vertex, counter-clockwise (from the
    /// first boundary edge at a boundary vertex); and each vertex's total angle. `None` when a
    /// face is not a triangle.
    pub(crate) fn angle_coordinates(&self, lengths: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
        let nh = self.next.len();
        // Angle of face(g) at tail(g).
        let mut corner = vec![0.0; nh];
        for f in 0..self.num_faces() {
            let hs = self.face_halfedges(f);
            let l = hs.map(|h| lengths[edge(h)]);
            let opposite = metrosy_mesh::intrinsic::triangle_angles(l[0], l[1], l[2])?;
            for i in 0..3 {
                corner[hs[i] as usize] = opposite[(i + 1) % 3];
            }
        }
        let mut start = vec![NONE; self.num_vertices];
        for g in 0..nh as u32 {
            let v = self.tail[g as usize] as usize;
            if self.face[g as usize] == NONE {
                continue;
            }
            if start[v] == NONE || self.face[twin(g) as usize] == NONE {
                start[v] = g;
            }
        }
        let mut theta = vec![f64::NAN; nh];
        let mut total = vec![0.0; self.num_vertices];
        for (v, &g0) in start.iter().enumerate() {
            if g0 == NONE {
                continue;
            }
            let (mut g, mut t) = (g0, 0.0);
            // Counter-clockwise: the next halfedge out of v is the twin of the one coming in. At
            // a boundary vertex the walk ends on the faceless halfedge out, at the total angle.
            for _ in 0..nh {
                theta[g as usize] = t;
                if self.face[g as usize] == NONE {
                    break;
                }
                t += corner[g as usize];
                g = twin(self.next[self.next[g as usize] as usize]);
                if g == g0 {
                    break;
                }
            }
            total[v] = t;
        }
        Some((theta, total))
    }

    /// Whether edge `e` can be flipped: interior, with two distinct triangles whose four other
    /// sides are four distinct edges. (A quad glued to itself along a side, around a vertex of
    /// degree one or two, is left alone: the correspondence is only tracked through flips of
    /// embedded quads.)
    pub(crate) fn flippable(&self, e: usize) -> bool {
        let (a, b) = (2 * e as u32, 2 * e as u32 + 1);
        if self.face[a as usize] == NONE
            || self.face[b as usize] == NONE
            || self.face[a as usize] == self.face[b as usize]
        {
            return false;
        }
        let n = |h: u32| self.next[h as usize];
        let sides = [edge(n(a)), edge(n(n(a))), edge(n(b)), edge(n(n(b)))];
        (0..4).all(|i| sides[i] != e && (i + 1..4).all(|j| sides[i] != sides[j]))
    }

    /// The Delaunay test of Gillespie–Springborn–Crane on Penner coordinates: with `γ`, `δ` the
    /// corners opposite `e`, `(a² + b² − c²)/(ab) + (d² + f² − c²)/(df)` (= `2 cos γ + 2 cos δ`
    /// for Euclidean triangles) must not be negative. Lengths are taken relative to `e`'s, so
    /// nothing overflows. Returns the value (scale-free).
    pub(crate) fn delaunay_value(&self, e: usize, u: &[f64]) -> f64 {
        let a = 2 * e as u32;
        let b = twin(a);
        let c = self.scaled_log_length(e, u);
        let rel = |h: u32| (0.5 * (self.scaled_log_length(edge(h), u) - c)).exp();
        let side = |h: u32| {
            let x = rel(self.next[h as usize]);
            let y = rel(self.next[self.next[h as usize] as usize]);
            (x * x + y * y - 1.0) / (x * y)
        };
        side(a) + side(b)
    }

    /// Flips interior edge `e` (which must be [`IntrinsicTriangulation::flippable`]) for vertex
    /// scaling: the new diagonal's length by Ptolemy's relation `ℓ_rs ℓ_pq = ℓ_ps ℓ_qr + ℓ_sq ℓ_rp`
    /// (which keeps the decorated surface), or as the Euclidean diagonal of the quad laid out at
    /// `u = 0` (which keeps the Euclidean metric; its triangles must be valid).
    #[cfg(test)]
    pub(crate) fn flip(&mut self, e: usize, kind: FlipKind) {
        self.flip_to(e, self.flipped_coordinate(e, kind));
    }

    /// The coordinate [`IntrinsicTriangulation::flip`] gives the new diagonal of `e`.
    pub(crate) fn flipped_coordinate(&self, e: usize, kind: FlipKind) -> f64 {
        let [a, a1, a2, _, b1, b2] = self.quad(e);
        // a: p→q, a1: q→r, a2: r→p; b: q→p, b1: p→s, b2: s→q.
        let lam = |h: u32| self.coordinate[edge(h)];
        match kind {
            FlipKind::Ptolemy => {
                let x = 0.5 * (lam(b1) + lam(a1));
                let y = 0.5 * (lam(b2) + lam(a2));
                2.0 * log_add(x, y) - self.coordinate[e]
            }
            FlipKind::Euclidean => {
                let l = |h: u32| (0.5 * lam(h)).exp();
                let (p, q) = ([0.0, 0.0], [l(a), 0.0]);
                let r = place_left(p, q, l(a2), l(a1));
                let s = place_left(q, p, l(b2), l(b1));
                ((r[0] - s[0]).powi(2) + (r[1] - s[1]).powi(2)).ln()
            }
        }
    }

    /// The halfedges of the quad of interior edge `e`: `[a, a1, a2, b, b1, b2]` with `a: p→q`,
    /// `a1: q→r`, `a2: r→p`, `b: q→p`, `b1: p→s`, `b2: s→q` (the new diagonal of a flip joins `r`
    /// and `s`).
    pub(crate) fn quad(&self, e: usize) -> [u32; 6] {
        let a = 2 * e as u32;
        let b = twin(a);
        let n = |h: u32| self.next[h as usize];
        [a, n(a), n(n(a)), b, n(b), n(n(b))]
    }

    /// Flips interior edge `e` (which must be [`IntrinsicTriangulation::flippable`]), giving the
    /// new diagonal the coordinate `coordinate`; the correspondence with the input follows.
    pub(crate) fn flip_to(&mut self, e: usize, coordinate: f64) {
        let [a, a1, a2, b, b1, b2] = self.quad(e);
        let mut correspondence = std::mem::take(&mut self.correspondence);
        let rewritten = correspondence.rewrite_for_flip(self, e);
        self.coordinate[e] = coordinate;
        let (r, s) = (self.tail[a2 as usize], self.tail[b2 as usize]);
        let (f1, f2) = (self.face[a as usize], self.face[b as usize]);
        // New faces: f1 = (a: s→r, a2: r→p, b1: p→s), f2 = (b: r→s, b2: s→q, a1: q→r).
        self.tail[a as usize] = s;
        self.tail[b as usize] = r;
        for (h, n, f) in [(a, a2, f1), (a2, b1, f1), (b1, a, f1), (b, b2, f2), (b2, a1, f2), (a1, b, f2)] {
            self.next[h as usize] = n;
            self.face[h as usize] = f;
        }
        self.face_halfedge[f1 as usize] = a;
        self.face_halfedge[f2 as usize] = b;
        self.flips += 1;
        correspondence.apply_flip(self, e, rewritten);
        self.correspondence = correspondence;
    }

    /// Flips until every interior edge passes the Delaunay test at `u` (up to `tolerance`), at
    /// most `max_flips` flips. Returns the number of flips, or `None` at the limit.
    pub(crate) fn make_delaunay(
        &mut self,
        u: &[f64],
        kind: FlipKind,
        tolerance: f64,
        max_flips: usize,
    ) -> Option<usize> {
        self.flip_while(max_flips, |tri, e| {
            (tri.delaunay_value(e, u) < -tolerance).then(|| tri.flipped_coordinate(e, kind))
        })
    }

    /// Flips every flippable edge for which `test` gives the new diagonal's coordinate, and then
    /// the edges around it, until no test asks for a flip (at most `max_flips` flips; `None` at
    /// the limit).
    pub(crate) fn flip_while(
        &mut self,
        max_flips: usize,
        mut test: impl FnMut(&Self, usize) -> Option<f64>,
    ) -> Option<usize> {
        let mut stack: Vec<usize> = (0..self.num_edges()).rev().collect();
        let mut queued = vec![true; self.num_edges()];
        let mut done = 0;
        while let Some(e) = stack.pop() {
            queued[e] = false;
            if !self.flippable(e) {
                continue;
            }
            let Some(coordinate) = test(self, e) else { continue };
            if done == max_flips {
                return None;
            }
            self.flip_to(e, coordinate);
            done += 1;
            let [_, a1, a2, _, b1, b2] = self.quad(e);
            for h in [a1, a2, b1, b2] {
                let g = edge(h);
                if !queued[g] {
                    queued[g] = true;
                    stack.push(g);
                }
            }
        }
        Some(done)
    }
}

/// Editing for metric optimisation in Penner coordinates (vertex-scaling triangulations: the
/// coordinate of an edge is `2 log ℓ` at `u = 0`), as metrosy-remesh's metric compensation does:
/// start on the input, change log lengths, flip by Ptolemy's relation (which keeps the decorated
/// surface and tracks the input edges).
impl IntrinsicTriangulation {
    /// The input triangulation with the given lengths, or the first face that breaks the
    /// triangle inequality.
    pub fn from_input(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Result<Self, metrosy_mesh::GeometryError> {
        metrosy_mesh::intrinsic::check_triangles(mesh, lengths)?;
        Ok(Self::new(mesh, lengths))
    }
    /// `log ℓ_e` at `u = 0`.
    pub fn log_length(&self, e: usize) -> f64 {
        0.5 * self.coordinate[e]
    }
    /// Sets `log ℓ_e` at `u = 0`.
    pub fn set_log_length(&mut self, e: usize, value: f64) {
        self.coordinate[e] = 2.0 * value;
    }
    /// Whether interior edge `e` can be flipped (two distinct triangles, four distinct sides).
    pub fn is_flippable(&self, e: usize) -> bool {
        self.flippable(e)
    }
    /// The Delaunay test of edge `e` at factors `u` (`2 cos γ + 2 cos δ` of the corners
    /// opposite it; negative when the edge is not Delaunay).
    pub fn delaunay_test(&self, e: usize, u: &[f64]) -> f64 {
        self.delaunay_value(e, u)
    }
    /// Flips edge `e` by Ptolemy's relation, if it [`IntrinsicTriangulation::is_flippable`];
    /// the new diagonal keeps the id `e` (halfedge `2e` in the triangle that keeps `e`'s old
    /// face id on the side of `tail(2e)`'s old position).
    pub fn flip_ptolemy(&mut self, e: usize) -> bool {
        if !self.flippable(e) {
            return false;
        }
        self.flip_to(e, self.flipped_coordinate(e, FlipKind::Ptolemy));
        true
    }
}
