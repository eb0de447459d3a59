//! Tracing a line of the field on the surface: straight within each face (the field is constant
//! per face), carried across edges by the connection, snapped in every face to the nearest of
//! the field's directions, with samples close enough together for the tests made along it.

use metrosy_mesh::{FaceId, HalfedgeId, SurfaceMesh};
use metrosy_rosy::streamlines::exit_side;
use metrosy_rosy::{MetricView, RosyField};
use nalgebra::{Point3, Vector2, Vector3};
use std::f64::consts::FRAC_PI_2;

/// A face laid out in the plane of its frame.
struct Flat {
    origin: Point3<f64>,
    x: Vector3<f64>,
    y: Vector3<f64>,
    corners: [Vector2<f64>; 3],
    /// Twice the signed area in the layout (positive).
    area2: f64,
}

/// The surface a line walks on: face layouts, vertex normals, the field.
pub(crate) struct Surface<'a> {
    pub(crate) mesh: &'a SurfaceMesh,
    field: &'a RosyField,
    metric: &'a MetricView,
    flats: Vec<Option<Flat>>,
    /// Area-weighted unit vertex normals.
    pub(crate) normals: Vec<Vector3<f64>>,
    /// Faces near a singularity: lines stop on entering them.
    pub(crate) blocked: Vec<bool>,
}

/// A point of a traced line.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sample {
    pub(crate) position: Point3<f64>,
    pub(crate) face: FaceId,
    /// Interpolated unit normal.
    pub(crate) normal: Vector3<f64>,
    /// Heading angle in the face's frame.
    pub(crate) heading: f64,
}

fn cross2(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

impl<'a> Surface<'a> {
    pub(crate) fn new(
        mesh: &'a SurfaceMesh,
        field: &'a RosyField,
        metric: &'a MetricView,
        normals: Vec<Vector3<f64>>,
        blocked: Vec<bool>,
    ) -> Self {
        let flats = mesh
            .faces()
            .map(|f| {
                let frame = mesh.face_frame(f)?;
                let vs = mesh.face_vertices(f).map(|v| *mesh.position(v));
                let to2 = |p: &Point3<f64>| Vector2::new((p - vs[0]).dot(&frame.x), (p - vs[0]).dot(&frame.y));
                let corners = [to2(&vs[0]), to2(&vs[1]), to2(&vs[2])];
                let area2 = cross2(corners[1] - corners[0], corners[2] - corners[0]);
                (area2 > 0.0).then_some(Flat { origin: vs[0], x: frame.x, y: frame.y, corners, area2 })
            })
            .collect();
        Self { mesh, field, metric, flats, normals, blocked }
    }

    /// The face layout coordinates of the point with barycentric coordinates `b` in `f`.
    pub(crate) fn layout_point(&self, f: FaceId, b: [f64; 3]) -> Option<Vector2<f64>> {
        let flat = self.flats[f.index()].as_ref()?;
        Some(flat.corners[0] * b[0] + flat.corners[1] * b[1] + flat.corners[2] * b[2])
    }

    /// The sample at layout point `q` of face `f` heading along `heading` (`None` for a face
    /// without layout).
    pub(crate) fn sample_at(&self, f: FaceId, q: Vector2<f64>, heading: f64) -> Option<Sample> {
        let flat = self.flats[f.index()].as_ref()?;
        Some(self.sample(f, flat, q, heading))
    }

    /// The sample at layout point `q` of face `f` heading along `heading`.
    fn sample(&self, f: FaceId, flat: &Flat, q: Vector2<f64>, heading: f64) -> Sample {
        let c = &flat.corners;
        let b1 = cross2(q - c[0], c[2] - c[0]) / flat.area2;
        let b2 = cross2(c[1] - c[0], q - c[0]) / flat.area2;
        let b0 = 1.0 - b1 - b2;
        let vs = self.mesh.face_vertices(f);
        let n = self.normals[vs[0].index()] * b0 + self.normals[vs[1].index()] * b1 + self.normals[vs[2].index()] * b2;
        Sample {
            position: flat.origin + flat.x * q.x + flat.y * q.y,
            face: f,
            normal: n.try_normalize(0.0).unwrap_or_else(Vector3::z),
            heading,
        }
    }

    /// Walks from layout point `q` of face `f` along `heading` (snapped to the field), with
    /// samples at most `step` apart, until `keep` refuses a sample, the line leaves the
    /// surface or enters a blocked face, or `max_samples` are taken. Returns the kept samples.
    pub(crate) fn walk(
        &self,
        mut f: FaceId,
        mut q: Vector2<f64>,
        mut heading: f64,
        step: f64,
        max_samples: usize,
        mut keep: impl FnMut(&Sample) -> bool,
    ) -> Vec<Sample> {
        let mut out = Vec::new();
        let sector = std::f64::consts::TAU / f64::from(self.field.n().max(1));
        let mut entered: Option<usize> = None;
        let mut faces_left = 4 * self.mesh.num_faces() + 16;
        // Crossings without progress: a line through a vertex can hop around it from face to
        // face at the same point; a few such hops pass the vertex, many mean it is stuck.
        let mut stalled = 0;
        while faces_left > 0 && out.len() < max_samples && stalled < 12 {
            faces_left -= 1;
            let Some(flat) = &self.flats[f.index()] else { break };
            let base = self.field.angle(f);
            heading = base + ((heading - base) / sector).round() * sector;
            let d = Vector2::new(heading.cos(), heading.sin());
            let Some((t_exit, i)) = exit_side(&flat.corners, q, d, entered, -1e-12) else { break };
            if t_exit < 1e-9 * step {
                stalled += 1;
            } else {
                stalled = 0;
            }
            // Samples along the chord inside this face (the first at the entry point).
            let pieces = ((t_exit / step).ceil() as usize).max(1);
            for k in 0..pieces {
                if k == 0 && stalled > 0 {
                    continue; // the same point again
                }
                let s = self.sample(f, flat, q + d * (t_exit * k as f64 / pieces as f64), heading);
                if out.len() >= max_samples || !keep(&s) {
                    return out;
                }
                out.push(s);
            }
            let exit = q + d * t_exit;
            let h = HalfedgeId::new(3 * f.index() + i);
            let twin = self.mesh.twin(h);
            let Some(g) = self.mesh.face(twin) else {
                let s = self.sample(f, flat, exit, heading);
                if keep(&s) {
                    out.push(s);
                }
                break;
            };
            if self.blocked[g.index()] {
                break;
            }
            let Some(gflat) = &self.flats[g.index()] else { break };
            heading += self.metric.connection().angle(h);
            let j = twin.index() - 3 * g.index();
            let (a, b) = (flat.corners[i], flat.corners[(i + 1) % 3]);
            let frac = ((exit - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
            let (ga, gb) = (gflat.corners[j], gflat.corners[(j + 1) % 3]);
            q = gb + (ga - gb) * frac;
            entered = Some(j);
            f = g;
        }
        out
    }

    /// Both halves of the line through layout point `q` of `f` along `heading`, joined at the
    /// seed (first half reversed).
    pub(crate) fn line(
        &self,
        f: FaceId,
        q: Vector2<f64>,
        heading: f64,
        step: f64,
        max_samples: usize,
        mut keep: impl FnMut(&Sample, bool) -> bool,
    ) -> Vec<Sample> {
        let forward = self.walk(f, q, heading, step, max_samples / 2, |s| keep(s, true));
        if forward.is_empty() {
            return forward;
        }
        let back = self.walk(f, q, heading + 2.0 * FRAC_PI_2, step, max_samples / 2, |s| keep(s, false));
        let mut out: Vec<Sample> = back.into_iter().skip(1).rev().collect();
        out.extend(forward);
        out
    }
}
