//! Screen polylines with the points dropped that the picture cannot show (Douglas–Peucker).
//!
//! A streamline has a point on every mesh edge it crosses: on a 20k-face mesh at the default
//! picture size its segments are a few working pixels long, and every segment is drawn with
//! anti-aliasing margins that overlap its neighbours'. A point that lies within a fraction of
//! a pixel of the chord through its neighbours, and within a fraction of the depth bias of the
//! chord's depth, changes neither where the line is drawn nor where it is hidden (only the
//! anti-aliased joints between segments, where two segments' coverage overlapped), and dropping
//! it leaves fewer segments to draw (amphora's field picture, with the culling of hidden
//! segments: 61756 → 16893).

/// The points of `points` (screen `x`, `y` in working pixels, depth `z`) that keep every dropped
/// point within `tol_xy` pixels of the kept chord over it and within `tol_z` of the chord's depth
/// there; the first and the last point are kept. For a closed polyline the closing segment is
/// treated as part of it (the first point is kept and not repeated).
pub(crate) fn simplified(points: &[[f64; 3]], closed: bool, tol_xy: f64, tol_z: f64) -> Vec<[f64; 3]> {
    let n = points.len();
    if n <= 2 {
        return points.to_vec();
    }
    let at = |i: usize| points[i % n];
    let last = if closed { n } else { n - 1 };
    let mut keep = vec![false; last + 1];
    keep[0] = true;
    keep[last] = true;
    let mut stack = vec![(0, last)];
    while let Some((i, j)) = stack.pop() {
        if j <= i + 1 {
            continue;
        }
        let (a, b) = (at(i), at(j));
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        let mut worst = (1.0, None);
        for k in i + 1..j {
            let p = at(k);
            let t = if len2 > 0.0 { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
            let (qx, qy, qz) = (a[0] + t * dx, a[1] + t * dy, a[2] + t * (b[2] - a[2]));
            let off_xy = ((p[0] - qx).powi(2) + (p[1] - qy).powi(2)).sqrt() / tol_xy;
            let off_z = (p[2] - qz).abs() / tol_z;
            // NaN (a point that does not project) is kept.
            let off = if off_xy.is_nan() || off_z.is_nan() { f64::INFINITY } else { off_xy.max(off_z) };
            if off > worst.0 {
                worst = (off, Some(k));
            }
        }
        if let (_, Some(k)) = worst {
            keep[k] = true;
            stack.push((i, k));
            stack.push((k, j));
        }
    }
    (0..n).filter(|&i| keep[i]).map(|i| points[i]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every dropped point lies within the tolerances of the kept chord over it (checked here by
    /// brute force over the kept segments), a kink is kept, and a straight run collapses.
    #[test]
    fn dropped_points_are_within_the_tolerances() {
        let wave: Vec<[f64; 3]> =
            (0..200).map(|i| [i as f64 * 0.7, (i as f64 * 0.05).sin() * 3.0, (i as f64 * 0.03).cos()]).collect();
        let (tx, tz) = (0.3, 0.01);
        let kept = simplified(&wave, false, tx, tz);
        assert!(kept.len() < wave.len() / 2 && kept.len() > 2, "{} of {}", kept.len(), wave.len());
        assert_eq!((kept[0], *kept.last().unwrap()), (wave[0], wave[199]));
        // Each point against the kept segment over its x (the wave runs left to right), with the
        // chord parameter of the point's projection onto it, as drawn.
        for p in &wave {
            let seg = kept.windows(2).position(|w| w[1][0] >= p[0]).unwrap();
            let (a, b) = (kept[seg], kept[seg + 1]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
            let d = ((p[0] - (a[0] + t * dx)).powi(2) + (p[1] - (a[1] + t * dy)).powi(2)).sqrt();
            assert!(d <= tx + 1e-9, "{p:?} is {d} from its chord");
            assert!((p[2] - (a[2] + t * (b[2] - a[2]))).abs() <= tz + 1e-9, "{p:?} off in depth");
        }
        let line: Vec<[f64; 3]> = (0..10).map(|i| [i as f64, 2.0 * i as f64, 0.5]).collect();
        assert_eq!(simplified(&line, false, tx, tz), vec![line[0], line[9]]);
        let kink = [[0.0, 0.0, 0.0], [5.0, 0.0, 0.0], [5.0, 5.0, 0.0]];
        assert_eq!(simplified(&kink, false, tx, tz).len(), 3);
        // A closed square keeps its four corners, not the points along its sides.
        let mut square = Vec::new();
        for side in 0..4 {
            for s in 0..5 {
                let t = s as f64;
                square.push(match side {
                    0 => [t, 0.0, 0.0],
                    1 => [5.0, t, 0.0],
                    2 => [5.0 - t, 5.0, 0.0],
                    _ => [0.0, 5.0 - t, 0.0],
                });
            }
        }
        assert_eq!(
            simplified(&square, true, tx, tz),
            vec![[0.0, 0.0, 0.0], [5.0, 0.0, 0.0], [5.0, 5.0, 0.0], [0.0, 5.0, 0.0]]
        );
    }
}
