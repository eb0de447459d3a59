//! The strands' centre lines: cubic Hermite curves through the stations where a strand meets an
//! edge, lifted from the charts to space and raised or lowered along the surface normal at
//! crossings, over or under. A station is the edge's midpoint at a crossing, its tangent
//! bisecting the chords to the neighbouring stations (the 45° diagonal on square quads; where the
//! chords fold back, the mean of the two faces' lifted 45° directions), or a point set into the
//! face at a wall, its tangent along the edge.
//!
//! Tangent continuity: each station has one tangent, which the segments on both sides use, and
//! the height and normal blends have zero slope at the ends, so that the curve's derivative at a
//! station is its station tangent from either side.
//!
//! Sizes are local: each station carries its own tube width and offset, in units of the local
//! edge length there (the mean of the two faces' at a crossing, the face's own at a wall), and
//! the width is blended like the height, so that the tube's radius is continuous with zero slope
//! at stations (its surface has no kink there either).

use crate::chart::FaceChart;
use crate::polygon::PolygonMesh;
use crate::strands::{Port, Side, Strands};
use crate::walls::Walls;
use crate::weave::Weave;
use nalgebra::{Point3, Vector3};

/// Where a strand meets an edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Station {
    /// Position on the surface (before the over/under offset).
    pub point: Point3<f64>,
    /// Unit tangent, in the direction of travel.
    pub tangent: Vector3<f64>,
    /// Unit surface normal there.
    pub normal: Vector3<f64>,
    /// Offset along the normal: + over, − under, 0 at a wall.
    pub height: f64,
    /// Tube diameter (ribbon width) here, in model units.
    pub width: f64,
}

/// One corner segment of a strand: from one station to the next.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Start.
    pub from: Station,
    /// End.
    pub to: Station,
    /// Length of the Hermite end tangents (the chord's length).
    pub speed: f64,
}

/// The blend of heights and normals from one station to the next, and its derivative: the
/// quintic smootherstep `6t⁵ − 15t⁴ + 10t³`, flat to second order at both ends, so that a strand
/// keeps its height near a crossing (with a cubic blend the height drops quadratically and the
/// two strands of a crossing on a short segment come closer than twice the offset).
fn blend(t: f64) -> (f64, f64) {
    let t2 = t * t;
    (t2 * t * (t * (6.0 * t - 15.0) + 10.0), 30.0 * t2 * (t - 1.0) * (t - 1.0))
}

impl Segment {
    fn hermite(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (p0, p1) = (self.from.point.coords, self.to.point.coords);
        let (m0, m1) = (self.from.tangent * self.speed, self.to.tangent * self.speed);
        let (t2, t3) = (t * t, t * t * t);
        let p =
            p0 * (2.0 * t3 - 3.0 * t2 + 1.0) + m0 * (t3 - 2.0 * t2 + t) + p1 * (-2.0 * t3 + 3.0 * t2) + m1 * (t3 - t2);
        let d = p0 * (6.0 * t2 - 6.0 * t)
            + m0 * (3.0 * t2 - 4.0 * t + 1.0)
            + p1 * (6.0 * t - 6.0 * t2)
            + m1 * (3.0 * t2 - 2.0 * t);
        (p, d)
    }
    /// The blended unit normal at `t` and its derivative.
    pub fn normal(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (w, dw) = blend(t);
        let m = self.from.normal * (1.0 - w) + self.to.normal * w;
        let len = m.norm().max(1e-300);
        let n = m / len;
        let dm = (self.to.normal - self.from.normal) * dw;
        (n, (dm - n * n.dot(&dm)) / len)
    }
    /// The centre line at `t ∈ [0, 1]`.
    pub fn point(&self, t: f64) -> Point3<f64> {
        let (p, _) = self.hermite(t);
        let (w, _) = blend(t);
        let h = self.from.height * (1.0 - w) + self.to.height * w;
        Point3::from(p + self.normal(t).0 * h)
    }
    /// The tube diameter (ribbon width) at `t`: the stations' widths blended like the heights.
    pub fn width(&self, t: f64) -> f64 {
        let (w, _) = blend(t);
        self.from.width * (1.0 - w) + self.to.width * w
    }
    /// The centre line's derivative at `t`.
    pub fn derivative(&self, t: f64) -> Vector3<f64> {
        let (_, d) = self.hermite(t);
        let (w, dw) = blend(t);
        let h = self.from.height * (1.0 - w) + self.to.height * w;
        let dh = (self.to.height - self.from.height) * dw;
        let (n, dn) = self.normal(t);
        d + n * dh + dn * h
    }
}

/// One strand's closed centre line.
#[derive(Clone, Debug, PartialEq)]
pub struct StrandCurve {
    /// Its segments in order; segment `k` starts at the strand's port `k`.
    pub segments: Vec<Segment>,
}

impl StrandCurve {
    /// Points along the closed curve, `per` per segment (the last joins the first).
    pub fn samples(&self, per: usize) -> Vec<Point3<f64>> {
        let per = per.max(1);
        self.segments.iter().flat_map(|s| (0..per).map(move |i| s.point(i as f64 / per as f64))).collect()
    }
    /// Arc length, by the closed polyline of `per` samples per segment.
    pub fn length(&self, per: usize) -> f64 {
        let pts = self.samples(per);
        (0..pts.len()).map(|i| (pts[(i + 1) % pts.len()] - pts[i]).norm()).sum()
    }
    /// The largest angle (radians) between the derivatives at the end of one segment and the
    /// start of the next.
    pub fn max_tangent_jump(&self) -> f64 {
        let n = self.segments.len();
        (0..n)
            .map(|k| self.segments[k].derivative(1.0).angle(&self.segments[(k + 1) % n].derivative(0.0)))
            .fold(0.0, f64::max)
    }
}

/// Everything the stations are made from.
#[derive(Debug)]
pub(crate) struct Layout<'a> {
    pub(crate) mesh: &'a PolygonMesh,
    pub(crate) charts: &'a [FaceChart],
    pub(crate) walls: &'a Walls,
    /// Per halfedge, the local length unit of its edge's station in its face (model units).
    pub(crate) scale: &'a [f64],
    /// Tube diameter in local units.
    pub(crate) width: f64,
    /// Over/under offset in local units.
    pub(crate) offset: f64,
    /// +1, or −1 where the faces turn inwards: over is always outside.
    pub(crate) up: f64,
    /// Wall inset as a fraction of the edge's length.
    pub(crate) inset: f64,
}

impl Layout<'_> {
    /// The direction in which a strand at `port` leaves its face across the edge, lifted from
    /// the chart: 45° between the edge (towards the end it heads for) and the outward normal.
    fn outgoing(&self, port: Port) -> Vector3<f64> {
        let h = port.halfedge;
        let chart = &self.charts[self.mesh.face(h).index()];
        let (d, inward) = chart.edge_frame(self.mesh.corner_index(h)).unwrap_or_default();
        let along = if port.side == Side::Origin { d } else { -d };
        chart.lift_vector(&((along - inward) * std::f64::consts::FRAC_1_SQRT_2))
    }

    /// The station at `port`; `over` is `Some` at a crossing (over or under), `None` at a wall.
    fn station(&self, port: Port, over: Option<bool>) -> Station {
        let (mesh, h) = (self.mesh, port.halfedge);
        let e = mesh.edge(h);
        let mid = mesh.midpoint(e);
        let chart = &self.charts[mesh.face(h).index()];
        let here = self.scale[h.index()];
        match (over, mesh.twin(h)) {
            (Some(over), Some(t)) => {
                // Both strands of the crossing use this one unit: the same offset up and down.
                let unit = 0.5 * (here + self.scale[t.index()]);
                let height = self.up * if over { self.offset * unit } else { -self.offset * unit };
                // The same strand walked backwards arrives at the twin through the corner at the
                // same end (the corner across): it leaves the other face the opposite way.
                let back = Port { halfedge: t, side: port.side };
                let other = self.charts[mesh.face(t).index()].normal;
                // Two faces folded flat onto each other have no mean normal: take this face's.
                let normal = (chart.normal + other).try_normalize(1e-9).unwrap_or(chart.normal);
                let along = self.mesh.position(mesh.target(h)) - self.mesh.position(mesh.origin(h));
                let tangent = self.outgoing(port) - self.outgoing(back);
                let tangent = (tangent - normal * normal.dot(&tangent))
                    .try_normalize(1e-9)
                    .or_else(|| along.try_normalize(1e-300))
                    .unwrap_or_else(Vector3::x);
                Station { point: mid, tangent, normal, height, width: self.width * unit }
            }
            _ => {
                let (d, inward) = chart.edge_frame(mesh.corner_index(h)).unwrap_or_default();
                let [a, b] = [mesh.origin(h), mesh.target(h)];
                let len = (mesh.position(b) - mesh.position(a)).norm();
                let along = if port.side == Side::Origin { d } else { -d };
                // Into the face by a fraction of the edge, but never as far as the corner segment
                // opposite (in a flat triangle that one runs close to the edge): twice the
                // distance to the centroid is the edge length on a square, 2/3 of the height on
                // a triangle.
                let corner = chart.corners[mesh.corner_index(h)];
                let depth = 2.0 * (-inward.dot(&corner.coords)).max(0.0);
                Station {
                    point: mid + chart.lift_vector(&inward) * (self.inset * len.min(depth)),
                    tangent: chart.lift_vector(&along),
                    normal: chart.normal,
                    height: 0.0,
                    width: self.width * here,
                }
            }
        }
    }

    /// The centre line of every strand.
    pub(crate) fn curves(&self, strands: &Strands, weave: &Weave) -> Vec<StrandCurve> {
        strands
            .strands
            .iter()
            .zip(&weave.over)
            .map(|(strand, over)| {
                let mut c = 0;
                let stations: Vec<Station> = strand
                    .ports
                    .iter()
                    .enumerate()
                    .map(|(k, &port)| {
                        let over = (strand.crossings.get(c) == Some(&k)).then(|| {
                            c += 1;
                            over[c - 1]
                        });
                        self.station(port, over.filter(|_| !self.walls.is_wall(self.mesh.edge(port.halfedge))))
                    })
                    .collect();
                let n = stations.len();
                let mut stations = stations;
                // At a crossing the tangent bisects the chords to the stations before and after
                // (Catmull–Rom on the surface): on a square grid exactly the 45° diagonal, and it
                // follows the element's shape on triangles and skewed quads, where a fixed 45°
                // would overshoot. The 45° direction stays where the chords fold back.
                for k in 0..n {
                    if stations[k].height == 0.0 && self.walls.is_wall(self.mesh.edge(strand.ports[k].halfedge)) {
                        continue;
                    }
                    let p = stations[k].point;
                    let before = (p - stations[(k + n - 1) % n].point).try_normalize(1e-300);
                    let after = (stations[(k + 1) % n].point - p).try_normalize(1e-300);
                    let normal = stations[k].normal;
                    if let (Some(b), Some(a)) = (before, after) {
                        let t = a + b;
                        if let Some(t) = (t - normal * normal.dot(&t)).try_normalize(1e-6) {
                            stations[k].tangent = t;
                        }
                    }
                }
                let segments = (0..n)
                    .map(|k| {
                        let (from, to) = (stations[k], stations[(k + 1) % n]);
                        Segment { from, to, speed: (to.point - from.point).norm() }
                    })
                    .collect();
                StrandCurve { segments }
            })
            .collect()
    }
}
