//! Pictures of a knot: the surface shaded, each strand a coloured band with a dark outline, and
//! a gap in the under strand at every crossing (the drawing convention of knot diagrams).

use crate::knot::Knot;
use crate::polygon::PolygonMesh;
use metrosy_mesh::{MeshError, SurfaceMesh};
use metrosy_render::{Polyline, Rgba, Scene};
use nalgebra::Point3;

/// Strand colours, cycled.
pub const PALETTE: [Rgba; 10] = [
    Rgba::rgb(214, 39, 40),
    Rgba::rgb(31, 119, 180),
    Rgba::rgb(44, 160, 44),
    Rgba::rgb(255, 127, 14),
    Rgba::rgb(148, 103, 189),
    Rgba::rgb(23, 190, 207),
    Rgba::rgb(188, 189, 34),
    Rgba::rgb(227, 119, 194),
    Rgba::rgb(140, 86, 75),
    Rgba::rgb(127, 127, 127),
];

/// The surface to shade under the strands: the polygons fan-triangulated.
pub fn surface(mesh: &PolygonMesh) -> Result<SurfaceMesh, MeshError> {
    SurfaceMesh::new(mesh.positions().to_vec(), mesh.fan_triangles())
}

/// The strands as polylines over `surface`, each as wide on screen as its tube (`pixels` per
/// model unit, at least 1.5 and at most 24 pixels): raised above the surface so that the depth
/// test keeps them, cut around every under crossing. Where the tube's width changes along a
/// strand the polyline is split into pieces of nearly constant width.
pub fn scene<'a>(knot: &Knot, surface: &'a SurfaceMesh, pixels: f32) -> Scene<'a> {
    let per = knot.options.samples;
    // Just above the surface where a strand is lowest (an under crossing, cut out anyway), in
    // units of the local width.
    let lift = knot.up * (knot.options.offset / knot.options.width + 0.15);
    let mut scene = Scene::new(surface);
    for (s, curve) in knot.curves.iter().enumerate() {
        let mut points: Vec<Point3<f64>> = Vec::new();
        let mut widths: Vec<f64> = Vec::new();
        for seg in &curve.segments {
            for i in 0..per {
                let t = i as f64 / per as f64;
                let w = seg.width(t);
                points.push(seg.point(t) + seg.normal(t).0 * lift * w);
                widths.push(w);
            }
        }
        let n = points.len();
        // Cumulative arc length to find what lies within the gap of an under crossing.
        let mut keep = vec![true; n];
        let strand = &knot.strands.strands[s];
        for (c, &k) in strand.crossings.iter().enumerate() {
            if knot.weave.over[s][c] {
                continue;
            }
            let centre = k * per;
            let gap = 0.9 * widths[centre];
            for dir in [1isize, -1] {
                let (mut at, mut run) = (centre, 0.0);
                while run < gap {
                    keep[at] = false;
                    let next = (at as isize + dir).rem_euclid(n as isize) as usize;
                    run += (points[next] - points[at]).norm();
                    at = next;
                    if at == centre {
                        break;
                    }
                }
            }
        }
        let colour = PALETTE[s % PALETTE.len()];
        let on_screen = |w: f64| (f64::from(pixels) * w).clamp(1.5, 24.0) as f32;
        let mut lines = Vec::new();
        for (piece, closed) in pieces(n, &keep) {
            for (run, closed) in even_widths(&piece, closed, &widths) {
                let width = on_screen(run.iter().map(|&i| widths[i]).sum::<f64>() / run.len() as f64);
                lines.push((run.iter().map(|&i| points[i]).collect::<Vec<_>>(), width, closed));
            }
        }
        // All outlines of a strand first, then its colour: the joints of its pieces do not show.
        for (points, width, closed) in &lines {
            scene = scene.with_polyline(Polyline {
                points: points.clone(),
                color: Rgba::rgb(30, 30, 30),
                width: width + 2.5,
                closed: *closed,
            });
        }
        for (points, width, closed) in lines {
            scene = scene.with_polyline(Polyline { points, color: colour, width, closed });
        }
    }
    scene
}

/// Splits a run of sample indices where the width has changed by more than 4% since the piece
/// began; consecutive pieces share their end sample so that the line stays connected.
fn even_widths(run: &[usize], closed: bool, widths: &[f64]) -> Vec<(Vec<usize>, bool)> {
    let Some(&first) = run.first() else { return Vec::new() };
    let mut out = Vec::new();
    let mut piece = vec![first];
    for &i in &run[1..] {
        piece.push(i);
        if (widths[i] / widths[piece[0]] - 1.0).abs() > 0.04 {
            out.push((std::mem::replace(&mut piece, vec![i]), false));
        }
    }
    if out.is_empty() {
        return vec![(piece, closed)];
    }
    if closed {
        // Close the loop through the first sample.
        piece.push(first);
    }
    if piece.len() > 1 {
        out.push((piece, false));
    }
    out
}

/// The runs of kept sample indices of a closed polyline of `n` points; the whole loop when
/// nothing is cut.
fn pieces(n: usize, keep: &[bool]) -> Vec<(Vec<usize>, bool)> {
    let Some(cut) = keep.iter().position(|k| !k) else {
        return vec![((0..n).collect(), true)];
    };
    let mut out = Vec::new();
    let mut run: Vec<usize> = Vec::new();
    for i in 1..=n {
        let j = (cut + i) % n;
        if keep[j] {
            run.push(j);
        } else if run.len() > 1 {
            out.push((std::mem::take(&mut run), false));
        } else {
            run.clear();
        }
    }
    if run.len() > 1 {
        out.push((run, false));
    }
    out
}
