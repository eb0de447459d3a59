//! Measured clearances between centre lines: at each crossing between its two passes, and over
//! all pairs of strand pieces that are not neighbours along one strand.
//!
//! Tubes are as wide as their local unit, so a distance is judged against the local diameter:
//! two round tubes of radii r(p) and r(q) keep apart where the centre points p and q are at
//! least r(p) + r(q) apart, the mean of the two local diameters. The ratio of the distance to
//! that mean is reported; below 1 the tubes overlap.

use crate::curve::StrandCurve;
use crate::strands::Strands;
use nalgebra::Point3;
use std::collections::HashMap;

/// Smallest distances between centre lines (model units), and the smallest ratios of distance
/// to local diameter.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Clearance {
    /// The smallest, over crossings, of the distance between its two passes (the two segments
    /// either side of the crossing, on each strand). Infinite without crossings.
    pub crossing_min: f64,
    /// The smallest, over crossings and their pairs of samples, of the distance divided by the
    /// mean of the two samples' local diameters (≥ 1: the tubes do not touch). Infinite without
    /// crossings.
    pub crossing_ratio: f64,
    /// Crossings whose two passes come closer than the local diameter (ratio below 1).
    pub crossings_below_diameter: usize,
    /// The smallest distance between samples of different strands, or of one strand more than
    /// two segments apart along it, found within `radius`; infinite when none is that close.
    pub other_min: f64,
    /// The smallest ratio of such a distance to the mean local diameter of its two samples, over
    /// the pairs within `radius` (a pair farther apart has a ratio above 2); infinite when none.
    pub other_ratio: f64,
    /// The search radius of `other_min`: twice the largest diameter.
    pub radius: f64,
}

/// A centre-line sample and the local diameter there.
type Sample = (Point3<f64>, f64);

/// The smallest distance and the smallest distance-to-mean-diameter ratio between two sets.
fn closest(a: &[Sample], b: &[Sample]) -> (f64, f64) {
    let mut out = (f64::INFINITY, f64::INFINITY);
    for (p, wp) in a {
        for (q, wq) in b {
            let d = (p - q).norm();
            out = (out.0.min(d), out.1.min(d / (0.5 * (wp + wq))));
        }
    }
    out
}

/// Measures the clearances with `per` samples per segment.
pub(crate) fn measure(strands: &Strands, curves: &[StrandCurve], per: usize) -> Clearance {
    let around = |s: usize, c: usize| -> Vec<Sample> {
        let segs = &curves[s].segments;
        let k = strands.strands[s].crossings[c];
        let prev = &segs[(k + segs.len() - 1) % segs.len()];
        let next = &segs[k];
        (0..=per)
            .flat_map(|i| {
                let t = i as f64 / per as f64;
                [(prev.point(t), prev.width(t)), (next.point(t), next.width(t))]
            })
            .collect()
    };
    let (mut crossing_min, mut crossing_ratio) = (f64::INFINITY, f64::INFINITY);
    let mut crossings_below_diameter = 0;
    for pair in &strands.passes {
        if let [(s0, c0), (s1, c1)] = pair[..] {
            let (d, r) = closest(&around(s0, c0), &around(s1, c1));
            crossings_below_diameter += usize::from(r < 1.0);
            crossing_min = crossing_min.min(d);
            crossing_ratio = crossing_ratio.min(r);
        }
    }
    // Spatial hash of all samples, cells of the search radius.
    let mut points = Vec::new();
    for (s, curve) in curves.iter().enumerate() {
        let per = per.max(1);
        for (k, seg) in curve.segments.iter().enumerate() {
            for i in 0..per {
                let t = i as f64 / per as f64;
                points.push((s, k * per + i, seg.point(t), seg.width(t)));
            }
        }
    }
    let widest = points.iter().map(|p| p.3).fold(0.0, f64::max);
    let radius = 2.0 * widest;
    let cell = |p: &Point3<f64>| {
        let c = p.coords / radius.max(f64::MIN_POSITIVE);
        (c.x.floor() as i64, c.y.floor() as i64, c.z.floor() as i64)
    };
    let mut grid: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
    for (k, (_, _, p, _)) in points.iter().enumerate() {
        grid.entry(cell(p)).or_default().push(k);
    }
    let (mut other_min, mut other_ratio) = (f64::INFINITY, f64::INFINITY);
    for (k, &(s, i, p, wp)) in points.iter().enumerate() {
        let (x, y, z) = cell(&p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    for &m in grid.get(&(x + dx, y + dy, z + dz)).map(Vec::as_slice).unwrap_or_default() {
                        let (t, j, q, wq) = points[m];
                        if m <= k {
                            continue;
                        }
                        if s == t {
                            let n = curves[s].segments.len() * per;
                            let gap = i.abs_diff(j).min(n - i.abs_diff(j));
                            if gap <= 2 * per {
                                continue;
                            }
                        }
                        let d = (p - q).norm();
                        if d < radius {
                            other_min = other_min.min(d);
                            other_ratio = other_ratio.min(d / (0.5 * (wp + wq)));
                        }
                    }
                }
            }
        }
    }
    Clearance { crossing_min, crossing_ratio, crossings_below_diameter, other_min, other_ratio, radius }
}
