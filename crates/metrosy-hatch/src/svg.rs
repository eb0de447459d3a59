//! The strokes as SVG: one `<path>` per stroke along its centre line (pen-plotter ready: no
//! raster, no fills), simplified to within a quarter pixel, its width the stroke's nominal
//! width (a plotter's pen has one width; the taper shows in the PNG).

use crate::stroke::{Stroke, StrokeKind};
use std::fmt::Write;

/// Douglas–Peucker: the indices of `points` kept within `tolerance` of the polyline.
fn simplify(points: &[[f64; 2]], tolerance: f64) -> Vec<usize> {
    let n = points.len();
    if n <= 2 {
        return (0..n).collect();
    }
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    let mut stack = vec![(0usize, n - 1)];
    while let Some((i, j)) = stack.pop() {
        let (a, b) = (points[i], points[j]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len = (dx * dx + dy * dy).sqrt();
        let mut worst = (0.0, i);
        for (k, p) in points.iter().enumerate().take(j).skip(i + 1) {
            let d = if len > 0.0 {
                ((p[0] - a[0]) * dy - (p[1] - a[1]) * dx).abs() / len
            } else {
                ((p[0] - a[0]).powi(2) + (p[1] - a[1]).powi(2)).sqrt()
            };
            if d > worst.0 {
                worst = (d, k);
            }
        }
        if worst.0 > tolerance {
            keep[worst.1] = true;
            stack.push((i, worst.1));
            stack.push((worst.1, j));
        }
    }
    (0..n).filter(|&k| keep[k]).collect()
}

fn class(kind: StrokeKind) -> &'static str {
    match kind {
        StrokeKind::Hatch { family: 0 } => "hatch hatch0",
        StrokeKind::Hatch { .. } => "hatch hatch1",
        StrokeKind::Silhouette => "silhouette",
        StrokeKind::Boundary => "boundary",
        StrokeKind::Crease => "crease",
    }
}

/// The SVG document of `strokes` on a white `width × height` page.
pub fn strokes_svg(strokes: &[Stroke], width: usize, height: usize) -> String {
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}">"#
    );
    let _ = writeln!(svg, r##"<rect width="100%" height="100%" fill="#ffffff"/>"##);
    let _ = writeln!(svg, r##"<g fill="none" stroke="#000000" stroke-linecap="round" stroke-linejoin="round">"##);
    for s in strokes.iter().filter(|s| s.points.len() >= 2) {
        let mut d = String::new();
        for (i, k) in simplify(&s.points, 0.25).into_iter().enumerate() {
            let p = s.points[k];
            let _ = write!(d, "{}{:.2},{:.2}", if i == 0 { "M" } else { " L" }, p[0], p[1]);
        }
        let _ = writeln!(svg, r#"<path class="{}" stroke-width="{:.2}" d="{d}"/>"#, class(s.kind), s.nominal_width());
    }
    svg.push_str("</g>\n</svg>\n");
    svg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_straight_run_simplifies_to_its_ends() {
        let pts: Vec<[f64; 2]> = (0..10).map(|i| [f64::from(i), 0.0]).collect();
        assert_eq!(simplify(&pts, 0.25), vec![0, 9]);
        let bent = [[0.0, 0.0], [5.0, 3.0], [10.0, 0.0]];
        assert_eq!(simplify(&bent, 0.25), vec![0, 1, 2]);
    }
}
