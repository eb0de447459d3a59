//! Streamlines of an N-RoSy field traced across faces, evenly spaced, for drawing.

use crate::field::RosyField;
use metrosy_holonomy::Connection;
use metrosy_mesh::{FaceData, FaceId, HalfedgeId, SurfaceMesh, VertexId};
use nalgebra::{Point3, Vector2, Vector3};
use std::collections::HashMap;
use std::f64::consts::TAU;
use std::hash::{BuildHasherDefault, Hasher};

/// How to trace streamlines.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct StreamlineOptions {
    /// Distance between neighbouring lines, as a fraction of the bounding box diagonal.
    pub spacing: f64,
    /// A line stops when it comes closer than `spacing · stop_ratio` to another line.
    pub stop_ratio: f64,
    /// Longest line, as a multiple of the bounding box diagonal.
    pub max_length: f64,
    /// Seed faces tried at most (every face when larger than the mesh).
    pub max_seeds: usize,
}

impl Default for StreamlineOptions {
    fn default() -> Self {
        Self { spacing: 0.02, stop_ratio: 0.5, max_length: 3.0, max_seeds: 200_000 }
    }
}

impl StreamlineOptions {
    /// With this spacing (fraction of the bounding box diagonal).
    pub fn with_spacing(mut self, spacing: f64) -> Self {
        self.spacing = spacing;
        self
    }
    /// With lines stopped when closer than `spacing · ratio` to another.
    pub fn with_stop_ratio(mut self, ratio: f64) -> Self {
        self.stop_ratio = ratio;
        self
    }
    /// With lines at most this long (a multiple of the bounding box diagonal).
    pub fn with_max_length(mut self, length: f64) -> Self {
        self.max_length = length;
        self
    }
    /// With at most this many seed faces tried.
    pub fn with_max_seeds(mut self, seeds: usize) -> Self {
        self.max_seeds = seeds;
        self
    }
}

/// One traced line: its points on the surface and the faces it crosses.
#[derive(Clone, Debug, PartialEq)]
pub struct Streamline {
    /// Points on the surface (edge crossings, seed in between).
    pub points: Vec<Point3<f64>>,
    /// Which of the field's N directions family it follows at its seed (0 … N−1).
    pub family: u32,
}

/// Why streamlines could not be traced.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StreamlineError {
    /// Spacing or lengths not positive and finite.
    #[error("streamline option {name} = {value} must be positive and finite")]
    Option {
        /// The option.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The field does not fit the mesh.
    #[error("the field has {got} faces, the mesh {expected}")]
    FaceCount {
        /// Faces of the field.
        got: usize,
        /// Faces of the mesh.
        expected: usize,
    },
}

/// A point of a traced line, its unit tangent and the line it belongs to.
type Sample = (Point3<f64>, Vector3<f64>, u32);

/// A uniform hash grid of line points, for the spacing test.
struct Grid {
    cell: f64,
    cells: HashMap<[i64; 3], Vec<Sample>, BuildHasherDefault<CellHasher>>,
}

/// A multiply–rotate hash for grid cells: the keys are our own, so SipHash's resistance to
/// chosen keys buys nothing, and with it hashing was a fifth of the tracing (27 lookups per
/// spacing test).
#[derive(Clone, Copy, Debug, Default)]
struct CellHasher(u64);

impl Hasher for CellHasher {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
    fn write_i64(&mut self, x: i64) {
        self.write_u64(x as u64);
    }
    fn write_usize(&mut self, x: usize) {
        self.write_u64(x as u64);
    }
    fn finish(&self) -> u64 {
        self.0
    }
}

impl Grid {
    fn key(&self, p: &Point3<f64>) -> [i64; 3] {
        [p.x, p.y, p.z].map(|x| (x / self.cell).floor() as i64)
    }
    fn insert(&mut self, p: Point3<f64>, direction: Vector3<f64>, line: u32) {
        self.cells.entry(self.key(&p)).or_default().push((p, direction, line));
    }
    /// Whether a point of another line running roughly parallel to `direction` (lines of the
    /// other families may cross) lies within `r`.
    fn near(&self, p: &Point3<f64>, direction: &Vector3<f64>, r: f64, line: u32) -> bool {
        let r2 = r * r;
        // Squared distances: no square root per sample.
        let hit = |cell: &[i64; 3]| {
            self.cells.get(cell).is_some_and(|points| {
                points.iter().any(|(q, d, l)| (q - p).norm_squared() < r2 && *l != line && d.dot(direction).abs() > 0.7)
            })
        };
        // The cell of p first: most seeds near a line are rejected there, before the others.
        let k = self.key(p);
        if hit(&k) {
            return true;
        }
        // Only the cells the ball's bounding box meets (a stop test's ball, half a cell wide,
        // meets 1 to 8 of them, not 27).
        let lo = self.key(&(p - Vector3::repeat(r)));
        let hi = self.key(&(p + Vector3::repeat(r)));
        for x in lo[0]..=hi[0] {
            for y in lo[1]..=hi[1] {
                for z in lo[2]..=hi[2] {
                    let c = [x, y, z];
                    if c != k && hit(&c) {
                        return true;
                    }
                }
            }
        }
        false
    }
}

/// The face in the plane: 2D corners in the face's 3D frame.
struct Flat {
    origin: Point3<f64>,
    x: Vector3<f64>,
    y: Vector3<f64>,
    corners: [Vector2<f64>; 3],
}

fn flatten(mesh: &SurfaceMesh, f: FaceId) -> Option<Flat> {
    let frame = mesh.face_frame(f)?;
    let vs = mesh.face_vertices(f).map(|v| *mesh.position(v));
    let to2 = |p: &Point3<f64>| Vector2::new((p - vs[0]).dot(&frame.x), (p - vs[0]).dot(&frame.y));
    Some(Flat { origin: vs[0], x: frame.x, y: frame.y, corners: [to2(&vs[0]), to2(&vs[1]), to2(&vs[2])] })
}

fn cross2(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Where the ray `q + t·d` leaves the triangle `corners` (laid out in its plane): the least
/// `t > min_t` at which it meets a side `i` (from corner `i` to `i + 1`, its ends included up to
/// 1e-9 of the side), skipping the side `entered`, as `(max(t, 0), i)`. `None` when no side is
/// ahead (a ray along a side, or a point outside the triangle).
///
/// Every tracer on a face-constant field steps from face to face this way (this module's and
/// the hatching's).
pub fn exit_side(
    corners: &[Vector2<f64>; 3],
    q: Vector2<f64>,
    d: Vector2<f64>,
    entered: Option<usize>,
    min_t: f64,
) -> Option<(f64, usize)> {
    let mut best: Option<(f64, usize)> = None;
    for i in (0..3).filter(|&i| Some(i) != entered) {
        let (a, b) = (corners[i], corners[(i + 1) % 3]);
        let e = b - a;
        let denom = cross2(d, e);
        if denom.abs() < 1e-300 {
            continue;
        }
        let t = cross2(a - q, e) / denom;
        let s = cross2(a - q, d) / denom;
        if t > min_t && (-1e-9..=1.0 + 1e-9).contains(&s) && best.is_none_or(|(bt, _)| t < bt) {
            best = Some((t, i));
        }
    }
    best.map(|(t, i)| (t.max(0.0), i))
}

/// Traces evenly spaced streamlines of `field`: lines follow the nearest of the N directions
/// from face to face (transport by the embedding's connection), stop at the boundary, in the
/// 1-ring of a singular vertex, near another line and at the maximal length.
pub fn trace_streamlines(
    mesh: &SurfaceMesh,
    field: &RosyField,
    singular: &[VertexId],
    options: &StreamlineOptions,
) -> Result<Vec<Streamline>, StreamlineError> {
    for (name, value) in
        [("spacing", options.spacing), ("stop_ratio", options.stop_ratio), ("max_length", options.max_length)]
    {
        if !(value > 0.0 && value.is_finite()) {
            return Err(StreamlineError::Option { name, value });
        }
    }
    if field.angles().len() != mesh.num_faces() {
        return Err(StreamlineError::FaceCount { got: field.angles().len(), expected: mesh.num_faces() });
    }
    let connection = match Connection::of_embedding(mesh) {
        Ok(c) => c,
        // Invalid embedded triangles: nothing sensible to trace.
        Err(_) => return Ok(Vec::new()),
    };
    let diag = mesh.bounding_diagonal();
    let spacing = options.spacing * diag;
    let max_len = options.max_length * diag;
    let n = field.n().max(1);
    let sector = TAU / f64::from(n);
    let mut blocked: FaceData<bool> = mesh.face_data(false);
    for &v in singular {
        if v.index() < mesh.num_vertices() {
            for f in mesh.vertex_faces(v) {
                blocked[f] = true;
            }
        }
    }
    let flats: Vec<Option<Flat>> = mesh.faces().map(|f| flatten(mesh, f)).collect();
    let mut grid = Grid { cell: spacing.max(1e-300), cells: HashMap::default() };
    let mut lines: Vec<Streamline> = Vec::new();
    // Seeds in a fixed scrambled order, so that lines spread evenly and output is reproducible.
    let nf = mesh.num_faces();
    let stride = (0..).map(|k| nf / 2 + 1 + k).find(|&s| gcd(s, nf) == 1).unwrap_or(1);
    let families = if n % 2 == 0 { n / 2 } else { n };
    for s in 0..nf.min(options.max_seeds) {
        let f = FaceId::new((s * stride) % nf);
        let Some(flat) = &flats[f.index()] else { continue };
        if blocked[f] {
            continue;
        }
        let centroid2 = (flat.corners[0] + flat.corners[1] + flat.corners[2]) / 3.0;
        let centroid = flat.origin + flat.x * centroid2.x + flat.y * centroid2.y;
        for family in 0..families {
            let theta = field.angle(f) + sector * f64::from(family);
            if grid.near(&centroid, &(flat.x * theta.cos() + flat.y * theta.sin()), spacing, u32::MAX) {
                continue;
            }
            let id = lines.len() as u32;
            let mut halves = Vec::new();
            let directions: &[f64] = if n % 2 == 0 || n == 1 { &[0.0, std::f64::consts::PI] } else { &[0.0] };
            for &turn in directions {
                let ctx = Trace { mesh, field, connection: &connection, flats: &flats, blocked: &blocked, sector };
                halves.push(ctx.run(
                    f,
                    centroid2,
                    theta + turn,
                    spacing * options.stop_ratio,
                    max_len / 2.0,
                    &grid,
                    id,
                ));
            }
            let mut points: Vec<Point3<f64>> =
                halves.get(1).map(|h| h.iter().rev().copied().collect()).unwrap_or_default();
            points.push(centroid);
            points.extend(halves[0].iter().copied());
            if points.len() < 3 {
                continue;
            }
            for (i, p) in points.iter().enumerate() {
                let (a, b) = (points[i.saturating_sub(1)], points[(i + 1).min(points.len() - 1)]);
                grid.insert(*p, (b - a).try_normalize(0.0).unwrap_or_else(Vector3::zeros), id);
            }
            lines.push(Streamline { points, family });
        }
    }
    Ok(lines)
}

/// Streamlines as OBJ text: per line its points as `v x y z` records, then one `l` record
/// through them (1-based, counted over all lines), for any OBJ viewer. Shortest round-trip
/// digits (a 20k-face field's streamlines are about 70k numbers).
///
/// ```
/// use metrosy_rosy::streamlines::{Streamline, streamlines_obj};
/// use nalgebra::Point3;
/// let line = |n: usize| Streamline { points: (0..n).map(|i| Point3::new(i as f64, 0.5, 0.0)).collect(), family: 0 };
/// let obj = streamlines_obj(&[line(3), line(2)]);
/// let ls: Vec<&str> = obj.lines().filter(|l| l.starts_with("l ")).collect();
/// assert_eq!(ls, ["l 1 2 3", "l 4 5"]);
/// assert_eq!(obj.lines().nth(2), Some("v 1.0 0.5 0.0"));
/// ```
pub fn streamlines_obj(lines: &[Streamline]) -> String {
    use std::fmt::Write;
    let mut s = String::from("# metrosy streamlines: one `l` polyline per line\n");
    let mut digits = zmij::Buffer::new();
    let mut next = 1usize;
    for line in lines {
        for p in &line.points {
            s.push('v');
            for x in [p.x, p.y, p.z] {
                s.push(' ');
                s.push_str(digits.format(x));
            }
            s.push('\n');
        }
        if line.points.len() >= 2 {
            s.push('l');
            for i in 0..line.points.len() {
                let _ = write!(s, " {}", next + i);
            }
            s.push('\n');
        }
        next += line.points.len();
    }
    s
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 { a } else { gcd(b, a % b) }
}

struct Trace<'a> {
    mesh: &'a SurfaceMesh,
    field: &'a RosyField,
    connection: &'a Connection,
    flats: &'a [Option<Flat>],
    blocked: &'a FaceData<bool>,
    sector: f64,
}

impl Trace<'_> {
    /// Follows the field from `start` (2D in face `f`) with heading `theta`, returning the edge
    /// crossings.
    #[allow(clippy::too_many_arguments)]
    fn run(
        &self,
        mut f: FaceId,
        mut q: Vector2<f64>,
        mut theta: f64,
        stop: f64,
        max_len: f64,
        grid: &Grid,
        id: u32,
    ) -> Vec<Point3<f64>> {
        let mut out = Vec::new();
        let mut length = 0.0;
        let mut last: Option<Point3<f64>> = None;
        let mut entered: Option<usize> = None;
        let max_steps = 4 * self.mesh.num_faces() + 16;
        for _ in 0..max_steps {
            let Some(flat) = &self.flats[f.index()] else { break };
            // Snap the heading to the nearest field direction in this face.
            let base = self.field.angle(f);
            theta = base + ((theta - base) / self.sector).round() * self.sector;
            let d = Vector2::new(theta.cos(), theta.sin());
            let Some((t, i)) = exit_side(&flat.corners, q, d, entered, 1e-12) else { break };
            let exit = q + d * t;
            let p = flat.origin + flat.x * exit.x + flat.y * exit.y;
            if let Some(l) = last {
                length += (p - l).norm();
            }
            let heading = flat.x * d.x + flat.y * d.y;
            if length > max_len || grid.near(&p, &heading, stop, id) {
                break;
            }
            out.push(p);
            last = Some(p);
            let h = HalfedgeId::new(3 * f.index() + i);
            let twin = self.mesh.twin(h);
            let Some(g) = self.mesh.face(twin) else { break };
            if self.blocked[g] {
                break;
            }
            let Some(gflat) = &self.flats[g.index()] else { break };
            theta += self.connection.angle(h);
            let j = twin.index() - 3 * g.index();
            // Same point expressed in g: along the shared edge at the same fraction.
            let (a, b) = (flat.corners[i], flat.corners[(i + 1) % 3]);
            let frac = ((exit - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
            let (ga, gb) = (gflat.corners[j], gflat.corners[(j + 1) % 3]);
            q = gb + (ga - gb) * frac;
            entered = Some(j);
            f = g;
        }
        out
    }
}
