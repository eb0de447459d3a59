//! Where the input edges run in an intrinsic triangulation, kept through every flip, and what
//! they measure in its metric.
//!
//! Each input edge is stored as its normal path: either along one intrinsic edge, or as the
//! sequence of intrinsic halfedges it crosses (each the halfedge of the triangle it leaves).
//! Only this combinatorial class matters: away from the vertices the flat cone metric is flat,
//! so developing the strip of triangles an input edge crosses places its far end relative to
//! its near end the same way for every curve of the class. That *chord* is the input edge's
//! length in the new metric; with the chords as lengths the input triangulation carries the
//! same flat cone metric (checked by the caller: valid triangles, the same angle sums).

use super::triangulation::{IntrinsicTriangulation, NONE, edge, twin};

/// An input edge in the intrinsic triangulation.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Path {
    /// Along an intrinsic halfedge running from the input edge's first vertex.
    Along(u32),
    /// Crossing these halfedges in order, from the vertex opposite the first one in its
    /// triangle to the vertex opposite the last one's twin.
    Crossing(Vec<u32>),
}

#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Correspondence {
    paths: Vec<Path>,
    /// Per intrinsic face, the input edges whose path passes through it (with repeats).
    visits: Vec<Vec<u32>>,
    /// Per intrinsic edge, the input edge along it.
    along: Vec<u32>,
}

/// Where a path enters or leaves the quad of a flip, relative to the new diagonal `r–s`: on the
/// arc `r, p, s` (sides `rp`, `ps`, corner `p`), on the arc `s, q, r`, or at `r` or `s`.
#[derive(Clone, Copy, PartialEq, Eq)]
enum End {
    ArcP,
    ArcQ,
    R,
    S,
}

/// The halfedges of a flip's quad before the flip: `a: p→q, a1: q→r, a2: r→p`,
/// `b: q→p, b1: p→s` (and `s→q`, the rest).
struct Quad {
    a: u32,
    b: u32,
    a1: u32,
    a2: u32,
    b1: u32,
    faces: [u32; 2],
}

impl Quad {
    fn of(tri: &IntrinsicTriangulation, e: usize) -> Self {
        let a = 2 * e as u32;
        let b = twin(a);
        let n = |h: u32| tri.next[h as usize];
        Self { a, b, a1: n(a), a2: n(n(a)), b1: n(b), faces: [tri.face[a as usize], tri.face[b as usize]] }
    }
    fn contains(&self, f: u32) -> bool {
        f != NONE && (f == self.faces[0] || f == self.faces[1])
    }
    /// The corner at the tail of quad halfedge `h`.
    fn corner(&self, h: u32) -> End {
        if h == self.a || h == self.b1 {
            End::ArcP
        } else if h == self.a1 || h == self.b {
            End::ArcQ
        } else if h == self.a2 {
            End::R
        } else {
            End::S
        }
    }
    /// The side of quad halfedge `h` (one of `a1, a2, b1, b2`).
    fn side(&self, h: u32) -> End {
        if h == self.a2 || h == self.b1 { End::ArcP } else { End::ArcQ }
    }
}

impl Correspondence {
    /// Every input edge along itself.
    pub(crate) fn new(num_edges: usize, num_faces: usize) -> Self {
        Self {
            paths: (0..num_edges as u32).map(|e| Path::Along(2 * e)).collect(),
            visits: vec![Vec::new(); num_faces],
            along: (0..num_edges as u32).collect(),
        }
    }

    /// Crossings of an input edge with an intrinsic one.
    pub(crate) fn crossings(&self) -> usize {
        self.paths
            .iter()
            .map(|p| match p {
                Path::Along(_) => 0,
                Path::Crossing(c) => c.len(),
            })
            .sum()
    }

    /// The new paths of every input edge the flip of `e` touches, computed on the triangulation
    /// before the flip. The new diagonal's halfedges keep the ids `a` (`s→r`, in the triangle
    /// on `p`'s side) and `b` (`r→s`).
    pub(crate) fn rewrite_for_flip(&self, tri: &IntrinsicTriangulation, e: usize) -> Vec<(u32, Path)> {
        let quad = Quad::of(tri, e);
        let mut ids: Vec<u32> = quad.faces.iter().flat_map(|&f| self.visits[f as usize].iter().copied()).collect();
        ids.sort_unstable();
        ids.dedup();
        // Lists may hold stale ids (a cancelled backtrack leaves a face behind): such a path
        // is rewritten unchanged, or skipped when it now lies along an edge.
        let mut out: Vec<(u32, Path)> = ids
            .into_iter()
            .filter_map(|id| match &self.paths[id as usize] {
                Path::Crossing(c) => Some((id, rewrite(tri, &quad, c))),
                Path::Along(_) => None,
            })
            .collect();
        let id = self.along[e];
        if id != NONE {
            let Path::Along(h) = self.paths[id as usize] else { unreachable!("along is kept in sync") };
            out.push((id, Path::Crossing(vec![if h == quad.a { quad.a } else { quad.b }])));
        }
        out
    }

    /// Installs the paths of [`Correspondence::rewrite_for_flip`] after the flip of `e`.
    pub(crate) fn apply_flip(&mut self, tri: &IntrinsicTriangulation, e: usize, rewritten: Vec<(u32, Path)>) {
        let faces = [tri.face[2 * e], tri.face[2 * e + 1]];
        for f in faces {
            self.visits[f as usize].clear();
        }
        self.along[e] = NONE;
        for (id, path) in rewritten {
            match &path {
                Path::Along(h) => self.along[edge(*h)] = id,
                Path::Crossing(c) => {
                    for f in visited(tri, c) {
                        if faces.contains(&f) {
                            self.visits[f as usize].push(id);
                        }
                    }
                }
            }
            self.paths[id as usize] = path;
        }
    }
}

/// The faces a crossing path passes through, in order.
fn visited<'a>(tri: &'a IntrinsicTriangulation, c: &'a [u32]) -> impl Iterator<Item = u32> + 'a {
    c.first().map(|&h| tri.face[h as usize]).into_iter().chain(c.iter().map(|&h| tri.face[twin(h) as usize]))
}

/// A crossing path's new crossings once the quad's diagonal is flipped: each maximal run of the
/// path inside the quad is replaced by a crossing of the new diagonal when it enters and leaves
/// on opposite arcs, by nothing otherwise; a path running corner to corner becomes the diagonal.
fn rewrite(tri: &IntrinsicTriangulation, quad: &Quad, c: &[u32]) -> Path {
    let k = c.len();
    let face_at = |i: usize| if i == 0 { tri.face[c[0] as usize] } else { tri.face[twin(c[i - 1]) as usize] };
    let prev = |h: u32| tri.next[tri.next[h as usize] as usize];
    let mut out = Vec::with_capacity(k + 1);
    let mut i = 0;
    while i <= k {
        if !quad.contains(face_at(i)) {
            if i < k {
                out.push(c[i]);
            }
            i += 1;
            continue;
        }
        let mut j = i;
        while j < k && quad.contains(face_at(j + 1)) {
            j += 1;
        }
        let entry = if i == 0 { quad.corner(prev(c[0])) } else { quad.side(twin(c[i - 1])) };
        let exit = if j == k { quad.corner(prev(twin(c[k - 1]))) } else { quad.side(c[j]) };
        match (entry, exit) {
            (End::ArcP, End::ArcQ) => out.push(quad.a),
            (End::ArcQ, End::ArcP) => out.push(quad.b),
            (End::R, End::S) if i == 0 && j == k => return Path::Along(quad.b),
            (End::S, End::R) if i == 0 && j == k => return Path::Along(quad.a),
            _ => {}
        }
        if j < k {
            out.push(c[j]);
        }
        i = j + 1;
    }
    // A normal path never backtracks; cancel any `h, twin(h)` all the same.
    let mut reduced: Vec<u32> = Vec::with_capacity(out.len());
    for h in out {
        if reduced.last() == Some(&twin(h)) {
            reduced.pop();
        } else {
            reduced.push(h);
        }
    }
    Path::Crossing(reduced)
}

/// Places the point `c` left of `a → b` with `|ac| = ac`, `|bc| = bc`.
pub(crate) fn place_left(a: [f64; 2], b: [f64; 2], ac: f64, bc: f64) -> [f64; 2] {
    let d = [b[0] - a[0], b[1] - a[1]];
    let ab2 = d[0] * d[0] + d[1] * d[1];
    let ab = ab2.sqrt();
    let x = (ac * ac - bc * bc + ab2) / (2.0 * ab);
    let y = (ac * ac - x * x).max(0.0).sqrt();
    let (ex, ey) = ([d[0] / ab, d[1] / ab], [-d[1] / ab, d[0] / ab]);
    [a[0] + x * ex[0] + y * ey[0], a[1] + x * ex[1] + y * ey[1]]
}

/// An input edge's chord seen from one of its ends ([`IntrinsicTriangulation::input_chords`]):
/// the intrinsic halfedge leaving that vertex that bounds the wedge the chord leaves through (on
/// its clockwise side), and the chord's angle from it, counter-clockwise (0 for an input edge
/// along an intrinsic one).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChordStart {
    /// The intrinsic halfedge (leaving the end vertex) on the chord's clockwise side.
    pub wedge: u32,
    /// The chord's angle from `wedge`, counter-clockwise, in `[0, corner)`.
    pub angle: f64,
}

/// The signed angle from `reference` to `v`, counter-clockwise.
fn angle_from(reference: [f64; 2], v: [f64; 2]) -> f64 {
    let cross = reference[0] * v[1] - reference[1] * v[0];
    let dot = reference[0] * v[0] + reference[1] * v[1];
    cross.atan2(dot)
}

/// The chord of a crossing path: lay out the first triangle, then each next one across the
/// crossed edge; its length and how it leaves each end (the layout seen from the far end is the
/// same plane, so one development serves both).
fn develop(tri: &IntrinsicTriangulation, lengths: &[f64], c: &[u32]) -> (f64, [ChordStart; 2]) {
    let len = |h: u32| lengths[edge(h)];
    let next = |h: u32| tri.next[h as usize];
    let h0 = c[0];
    let (mut pt, mut ph) = ([0.0, 0.0], [len(h0), 0.0]);
    let start = place_left(pt, ph, len(next(next(h0))), len(next(h0)));
    let reference = [pt[0] - start[0], pt[1] - start[1]];
    let mut end = start;
    for (i, &h) in c.iter().enumerate() {
        // Across h: the triangle of twin(h) = (head h → tail h), its third vertex on h's right;
        // next(t) runs tail(h) → d, next(next(t)) runs d → head(h).
        let t = twin(h);
        let d = place_left(ph, pt, len(next(next(t))), len(next(t)));
        match c.get(i + 1) {
            Some(&g) if g == next(t) => ph = d,
            Some(_) => pt = d,
            None => end = d,
        }
    }
    let chord = [end[0] - start[0], end[1] - start[1]];
    // Seen from the end, the path starts across twin(h_k), whose tail is head(h_k) at `ph`.
    let last = twin(c[c.len() - 1]);
    let back = [ph[0] - end[0], ph[1] - end[1]];
    let ends = [
        ChordStart { wedge: next(next(h0)), angle: angle_from(reference, chord) },
        ChordStart { wedge: next(next(last)), angle: angle_from(back, [-chord[0], -chord[1]]) },
    ];
    ((chord[0] * chord[0] + chord[1] * chord[1]).sqrt(), ends)
}

impl Correspondence {
    /// The chord of every input edge at vertex-scaling factors `u`.
    #[cfg(test)]
    pub(crate) fn chords(&self, tri: &IntrinsicTriangulation, u: &[f64]) -> Vec<f64> {
        let lengths: Vec<f64> = (0..tri.num_edges()).map(|e| tri.length(e, u)).collect();
        self.chord_ends(tri, &lengths).into_iter().map(|c| c.0).collect()
    }

    /// Per input edge, for the given intrinsic edge lengths: its chord's length, and how the
    /// chord leaves each end (the edge's first vertex, then its second).
    pub(crate) fn chord_ends(&self, tri: &IntrinsicTriangulation, lengths: &[f64]) -> Vec<(f64, [ChordStart; 2])> {
        self.paths
            .iter()
            .map(|p| match p {
                Path::Along(h) => {
                    let l = lengths[edge(*h)];
                    (l, [ChordStart { wedge: *h, angle: 0.0 }, ChordStart { wedge: twin(*h), angle: 0.0 }])
                }
                Path::Crossing(c) if c.is_empty() => {
                    let none = ChordStart { wedge: NONE, angle: f64::NAN };
                    (f64::NAN, [none, none])
                }
                Path::Crossing(c) => develop(tri, lengths, c),
            })
            .collect()
    }
}
