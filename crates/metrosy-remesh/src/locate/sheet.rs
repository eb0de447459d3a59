//! A triangulation of the surface with a flat cone metric, laid out triangle by triangle: the
//! one structure on which both the intrinsic triangulation and the input triangulation (with
//! the chords as its sides) are walked.
//!
//! Directions at a vertex are *angular coordinates*: the angle from a reference direction at the
//! vertex, counter-clockwise, modulo the vertex's total angle. Both sheets of a locator share
//! the intrinsic triangulation's reference directions, so a point given as (vertex, direction,
//! distance) — a straight segment from the vertex, inside one triangle of one sheet, hence free
//! of cones — names the same point in the other sheet, where it is found by tracing the segment
//! across triangles (unfolding each next one across the edge the segment leaves through).

use metrosy_metric::ChordStart;

pub(crate) const NONE: u32 = u32::MAX;

/// Why a sheet could not be built or walked (the caller names which sheet).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum SheetError {
    /// The trace met a blocked face (lengths that are no triangle, or a corner that does not fit
    /// between its sides' directions: folded chords).
    Blocked(usize),
    /// The traced segment left through a boundary edge, or did not end within the step limit.
    Trace(usize),
}

/// A triangulation with lengths and angular coordinates.
#[derive(Clone, Debug)]
pub(crate) struct Sheet {
    pub next: Vec<u32>,
    pub twin: Vec<u32>,
    pub tail: Vec<u32>,
    /// Face of each halfedge, [`NONE`] on the boundary.
    pub face: Vec<u32>,
    pub face_halfedge: Vec<u32>,
    /// Length of each halfedge's edge.
    pub length: Vec<f64>,
    /// The angle of `face(h)` at `tail(h)`.
    corner: Vec<f64>,
    /// Angular coordinate of `h`'s direction at `tail(h)`.
    pub theta: Vec<f64>,
    /// Total angle of each vertex.
    pub total: Vec<f64>,
    /// Per vertex, the halfedges leaving it that have a face.
    outgoing: Vec<Vec<u32>>,
    interior: Vec<bool>,
    /// Faces that are no positive triangle fitting between their sides' directions (folded
    /// chords): a trace that meets one stops there.
    pub blocked: Vec<bool>,
}

/// Places `c` left of `a → b` with `|ac| = ac`, `|bc| = bc`.
fn place_left(a: [f64; 2], b: [f64; 2], ac: f64, bc: f64) -> [f64; 2] {
    let d = [b[0] - a[0], b[1] - a[1]];
    let ab2 = d[0] * d[0] + d[1] * d[1];
    let ab = ab2.sqrt();
    let x = (ac * ac - bc * bc + ab2) / (2.0 * ab);
    let y = (ac * ac - x * x).max(0.0).sqrt();
    let (ex, ey) = ([d[0] / ab, d[1] / ab], [-d[1] / ab, d[0] / ab]);
    [a[0] + x * ex[0] + y * ey[0], a[1] + x * ex[1] + y * ey[1]]
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

impl Sheet {
    /// A sheet from its connectivity and lengths; angular coordinates are then set by
    /// [`Sheet::walk_coordinates`] or [`Sheet::set_coordinates`]. A face whose lengths are no
    /// triangle is blocked.
    pub(super) fn new(
        num_vertices: usize,
        next: Vec<u32>,
        twin: Vec<u32>,
        tail: Vec<u32>,
        face: Vec<u32>,
        face_halfedge: Vec<u32>,
        length: Vec<f64>,
    ) -> Self {
        let nh = next.len();
        let mut corner = vec![0.0; nh];
        let mut blocked = vec![false; face_halfedge.len()];
        for (f, &h0) in face_halfedge.iter().enumerate() {
            let hs = [h0, next[h0 as usize], next[next[h0 as usize] as usize]];
            let l = hs.map(|h| length[h as usize]);
            // The angle at tail(h_i) is opposite side h_{i+1}.
            let Some(opposite) = metrosy_mesh::intrinsic::triangle_angles(l[0], l[1], l[2]) else {
                blocked[f] = true;
                continue;
            };
            for i in 0..3 {
                corner[hs[i] as usize] = opposite[(i + 1) % 3];
            }
        }
        let mut outgoing = vec![Vec::new(); num_vertices];
        let mut interior = vec![true; num_vertices];
        for h in 0..nh {
            let v = tail[h] as usize;
            if face[h] == NONE {
                interior[v] = false;
            } else {
                outgoing[v].push(h as u32);
            }
        }
        for h in 0..nh {
            if face[h] == NONE {
                // The head of a boundary halfedge is on the boundary too.
                interior[tail[twin[h] as usize] as usize] = false;
            }
        }
        Self {
            next,
            twin,
            tail,
            face,
            face_halfedge,
            length,
            corner,
            theta: vec![f64::NAN; nh],
            total: vec![0.0; num_vertices],
            outgoing,
            interior,
            blocked,
        }
    }

    /// Angular coordinates by walking counter-clockwise around each vertex from a reference
    /// halfedge (the first one leaving it, or at a boundary vertex the one with no face before
    /// it), adding corners.
    pub(super) fn walk_coordinates(&mut self) {
        for v in 0..self.outgoing.len() {
            let Some(&first) = self.outgoing[v].first() else { continue };
            // Start where the boundary is, if any: the halfedge whose clockwise neighbour has no face.
            let start = self.outgoing[v]
                .iter()
                .copied()
                .find(|&g| self.face[self.twin[g as usize] as usize] == NONE)
                .unwrap_or(first);
            let (mut g, mut t) = (start, 0.0);
            for _ in 0..=self.outgoing[v].len() {
                self.theta[g as usize] = t;
                t += self.corner[g as usize];
                // The next halfedge out of v counter-clockwise: the twin of the one coming in.
                let back = self.twin[self.next[self.next[g as usize] as usize] as usize];
                if back == start || self.face[back as usize] == NONE {
                    break;
                }
                g = back;
            }
            self.total[v] = t;
        }
    }

    /// Angular coordinates given by the other sheet's (`reference`): each halfedge leaves its
    /// tail along a chord starting at `start` (a halfedge of `reference` and an angle from it).
    /// A face whose corners do not fit between its sides' directions is blocked.
    pub(super) fn set_coordinates(&mut self, reference: &Sheet, start: impl Fn(u32) -> ChordStart, tolerance: f64) {
        self.total.clone_from(&reference.total);
        for h in 0..self.next.len() {
            let s = start(h as u32);
            self.theta[h] = reference.theta.get(s.wedge as usize).copied().unwrap_or(f64::NAN) + s.angle;
        }
        for f in 0..self.face_halfedge.len() {
            if self.blocked[f] {
                continue;
            }
            let h0 = self.face_halfedge[f];
            for h in [h0, self.next[h0 as usize], self.next[self.next[h0 as usize] as usize]] {
                let v = self.tail[h as usize] as usize;
                // The next side counter-clockwise at v is the twin of the side coming in.
                let other = self.twin[self.next[self.next[h as usize] as usize] as usize];
                let gap = self.theta[other as usize] - self.theta[h as usize] - self.corner[h as usize];
                let off = if self.interior[v] { gap - self.total[v] * (gap / self.total[v]).round() } else { gap };
                if off.is_nan() || off.abs() > tolerance {
                    self.blocked[f] = true;
                }
            }
        }
    }

    /// The three halfedges of face `f`.
    pub(super) fn halfedges(&self, f: usize) -> [u32; 3] {
        let h0 = self.face_halfedge[f];
        let h1 = self.next[h0 as usize];
        [h0, h1, self.next[h1 as usize]]
    }

    /// The face's corners laid out: `tail(h0)` at the origin, `h0` along +x.
    fn layout(&self, f: usize) -> [[f64; 2]; 3] {
        let [h0, h1, h2] = self.halfedges(f);
        let l = |h: u32| self.length[h as usize];
        let (p0, p1) = ([0.0, 0.0], [l(h0), 0.0]);
        [p0, p1, place_left(p0, p1, l(h2), l(h1))]
    }

    /// A point of face `f` with barycentric coordinates `bary` (over the tails of its halfedges
    /// in order) as a segment from one of its corners: `(vertex, direction, distance)`.
    pub(super) fn polar(&self, f: usize, bary: [f64; 3]) -> (usize, f64, f64) {
        // From the corner of largest weight: the segment stays far from the other corners.
        let k = (0..3).fold(0, |k, i| if bary[i] > bary[k] { i } else { k });
        self.polar_from(f, bary, k)
    }

    /// [`Sheet::polar`] from corner `k` (0, 1 or 2) of the face.
    pub(super) fn polar_from(&self, f: usize, bary: [f64; 3], k: usize) -> (usize, f64, f64) {
        let p = self.layout(f);
        let hs = self.halfedges(f);
        let q = [0, 1].map(|c| bary[0] * p[0][c] + bary[1] * p[1][c] + bary[2] * p[2][c]);
        let d = sub(q, p[k]);
        let r = d[0].hypot(d[1]);
        let h = hs[k];
        let v = self.tail[h as usize] as usize;
        if r == 0.0 {
            return (v, self.theta[h as usize], 0.0);
        }
        let side = sub(p[(k + 1) % 3], p[k]);
        let phi = cross(side, d).atan2(side[0] * d[0] + side[1] * d[1]).clamp(0.0, self.corner[h as usize]);
        (v, self.theta[h as usize] + phi, r)
    }

    /// The point at distance `r` from vertex `v` in direction `theta`: its face and barycentric
    /// coordinates, by tracing the segment across faces.
    pub(super) fn trace(&self, v: usize, theta: f64, r: f64) -> Result<(usize, [f64; 3]), SheetError> {
        if r == 0.0 {
            // The vertex itself: the same point in every face around it, whatever the direction
            // and whether or not the face folds (a cone next to a folded face was otherwise
            // traced from another corner, around the fold, and could land an edge away).
            let &h = self.outgoing[v].first().ok_or(SheetError::Trace(usize::MAX))?;
            let f = self.face[h as usize] as usize;
            let k = self.halfedges(f).iter().position(|&g| g == h).unwrap_or(0);
            let mut bary = [0.0; 3];
            bary[k] = 1.0;
            return Ok((f, bary));
        }
        // The face whose corner at v holds the direction (the least excess, for round-off).
        let offset = |h: u32| {
            let d = theta - self.theta[h as usize];
            if self.interior[v] { d.rem_euclid(self.total[v]) } else { d }
        };
        let excess = |h: u32| {
            let o = offset(h);
            (-o).max(o - self.corner[h as usize]).max(0.0)
        };
        let open = |h: &&u32| !self.blocked[self.face[**h as usize] as usize];
        let Some(&h) = self.outgoing[v].iter().filter(open).min_by(|&&a, &&b| excess(a).total_cmp(&excess(b))) else {
            let f = self.outgoing[v].first().map_or(usize::MAX, |&h| self.face[h as usize] as usize);
            return Err(SheetError::Blocked(f));
        };
        if excess(h) > 1e-9 {
            // The direction points into a blocked face's corner.
            let f = self.outgoing[v].iter().find(|h| !open(h)).map_or(usize::MAX, |&h| self.face[h as usize] as usize);
            return Err(SheetError::Blocked(f));
        }
        let mut f = self.face[h as usize] as usize;
        let phi = offset(h).clamp(0.0, self.corner[h as usize]);
        let [h0, h1, h2] = self.halfedges(f);
        let local = self.layout(f);
        // Rotate the layout so that h's tail is at the origin and h runs along +x.
        let k = [h0, h1, h2].iter().position(|&g| g == h).unwrap_or(0);
        let (o, x) = (local[k], sub(local[(k + 1) % 3], local[k]));
        let (c, s) = (x[0] / x[0].hypot(x[1]), x[1] / x[0].hypot(x[1]));
        let to_frame = |p: [f64; 2]| {
            let d = sub(p, o);
            [c * d[0] + s * d[1], -s * d[0] + c * d[1]]
        };
        let mut pos = local.map(to_frame);
        let target = [r * phi.cos(), r * phi.sin()];
        let mut entry = NONE;
        let scale = self.length[h as usize].max(r);
        for _ in 0..=self.face_halfedge.len() {
            let bary = barycentric(pos, target);
            if bary.iter().all(|&b| b >= -1e-12) {
                return Ok((f, bary));
            }
            // Leave through the side whose tail is right of the ray and head left of it.
            let hs = self.halfedges(f);
            let mut best = (f64::NEG_INFINITY, 0);
            for i in 0..3 {
                if hs[i] == entry {
                    continue;
                }
                let (a, b) = (pos[i], pos[(i + 1) % 3]);
                let score = (-cross(target, a)).min(cross(target, b));
                if score > best.0 {
                    best = (score, i);
                }
            }
            let i = best.1;
            // Stop when the segment ends before that side (rounding at a side): project inside.
            let (a, b) = (pos[i], pos[(i + 1) % 3]);
            if cross(sub(b, a), sub(target, a)) >= -1e-13 * scale * scale {
                let clamped = bary.map(|x| x.max(0.0));
                let sum: f64 = clamped.iter().sum();
                return Ok((f, clamped.map(|x| x / sum)));
            }
            let t = self.twin[hs[i] as usize];
            if self.face[t as usize] == NONE {
                return Err(SheetError::Trace(f));
            }
            let g = self.face[t as usize] as usize;
            if self.blocked[g] {
                return Err(SheetError::Blocked(g));
            }
            // t runs b → a; the third corner of its face is left of it.
            let third = place_left(
                b,
                a,
                self.length[self.next[self.next[t as usize] as usize] as usize],
                self.length[self.next[t as usize] as usize],
            );
            let gs = self.halfedges(g);
            let j = gs.iter().position(|&x| x == t).unwrap_or(0);
            let mut next_pos = [[0.0; 2]; 3];
            next_pos[j] = b;
            next_pos[(j + 1) % 3] = a;
            next_pos[(j + 2) % 3] = third;
            pos = next_pos;
            f = g;
            entry = t;
        }
        Err(SheetError::Trace(f))
    }
}

/// Barycentric coordinates of `q` in the triangle `p` (counter-clockwise).
fn barycentric(p: [[f64; 2]; 3], q: [f64; 2]) -> [f64; 3] {
    let area = cross(sub(p[1], p[0]), sub(p[2], p[0]));
    let w = |i: usize| cross(sub(p[(i + 1) % 3], q), sub(p[(i + 2) % 3], q)) / area;
    [w(0), w(1), w(2)]
}
