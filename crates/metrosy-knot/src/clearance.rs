//! Measured clearances between centre lines: at each crossing between its two passes, and over
//! all pairs of strand pieces that are not neighbours along one strand.

use crate::curve::StrandCurve;
use crate::strands::Strands;
use nalgebra::Point3;
use std::collections::HashMap;

/// Smallest distances between centre lines (model units).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Clearance {
    /// The smallest, over crossings, of the distance between its two passes (the two segments
    /// either side of the crossing, on each strand). Infinite without crossings.
    pub crossing_min: f64,
    /// Crossings whose two passes come closer than the tube diameter.
    pub crossings_below_diameter: usize,
    /// The smallest distance between samples of different strands, or of one strand more than
    /// two segments apart along it, found within `radius`; infinite when none is that close.
    pub other_min: f64,
    /// The search radius of `other_min`.
    pub radius: f64,
}

fn min_distance(a: &[Point3<f64>], b: &[Point3<f64>]) -> f64 {
    a.iter().flat_map(|p| b.iter().map(move |q| (p - q).norm())).fold(f64::INFINITY, f64::min)
}

/// Measures the clearances with `per` samples per segment, the search radius twice the diameter.
pub(crate) fn measure(strands: &Strands, curves: &[StrandCurve], per: usize, diameter: f64) -> Clearance {
    let radius = 2.0 * diameter;
    let around = |s: usize, c: usize| -> Vec<Point3<f64>> {
        let segs = &curves[s].segments;
        let k = strands.strands[s].crossings[c];
        let prev = &segs[(k + segs.len() - 1) % segs.len()];
        let next = &segs[k];
        (0..=per)
            .flat_map(|i| {
                let t = i as f64 / per as f64;
                [prev.point(t), next.point(t)]
            })
            .collect()
    };
    let mut crossing_min = f64::INFINITY;
    let mut crossings_below_diameter = 0;
    for pair in &strands.passes {
        if let [(s0, c0), (s1, c1)] = pair[..] {
            let d = min_distance(&around(s0, c0), &around(s1, c1));
            crossings_below_diameter += usize::from(d < diameter);
            crossing_min = crossing_min.min(d);
        }
    }
    // Spatial hash of all samples, cells of the search radius.
    let mut points = Vec::new();
    for (s, curve) in curves.iter().enumerate() {
        for (i, p) in curve.samples(per).into_iter().enumerate() {
            points.push((s, i, p));
        }
    }
    let cell = |p: &Point3<f64>| {
        let c = p.coords / radius;
        (c.x.floor() as i64, c.y.floor() as i64, c.z.floor() as i64)
    };
    let mut grid: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
    for (k, (_, _, p)) in points.iter().enumerate() {
        grid.entry(cell(p)).or_default().push(k);
    }
    let mut other_min = f64::INFINITY;
    for (k, &(s, i, p)) in points.iter().enumerate() {
        let (x, y, z) = cell(&p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    for &m in grid.get(&(x + dx, y + dy, z + dz)).map(Vec::as_slice).unwrap_or_default() {
                        let (t, j, q) = points[m];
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
                        other_min = other_min.min((p - q).norm());
                    }
                }
            }
        }
    }
    Clearance { crossing_min, crossings_below_diameter, other_min, radius }
}
