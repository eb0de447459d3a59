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

/// The strands as polylines over `surface`, `pixels` wide: raised above the surface so that the
/// depth test keeps them, cut around every under crossing.
pub fn scene<'a>(knot: &Knot, surface: &'a SurfaceMesh, pixels: f32) -> Scene<'a> {
    let per = knot.options.samples;
    let width = knot.options.width * knot.unit;
    // Just above the surface where a strand is lowest (an under crossing, cut out anyway).
    let lift = knot.options.offset * knot.unit + 0.15 * width;
    let mut scene = Scene::new(surface);
    for (s, curve) in knot.curves.iter().enumerate() {
        let mut points: Vec<Point3<f64>> = Vec::new();
        for seg in &curve.segments {
            for i in 0..per {
                let t = i as f64 / per as f64;
                points.push(seg.point(t) + seg.normal(t).0 * lift);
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
            for dir in [1isize, -1] {
                let (mut at, mut run) = (centre, 0.0);
                while run < 0.9 * width {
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
        for (piece, closed) in pieces(&points, &keep) {
            scene = scene
                .with_polyline(Polyline {
                    points: piece.clone(),
                    color: Rgba::rgb(30, 30, 30),
                    width: pixels + 2.5,
                    closed,
                })
                .with_polyline(Polyline { points: piece, color: colour, width: pixels, closed });
        }
    }
    scene
}

/// The runs of kept points of a closed polyline; the whole loop when nothing is cut.
fn pieces(points: &[Point3<f64>], keep: &[bool]) -> Vec<(Vec<Point3<f64>>, bool)> {
    let n = points.len();
    let Some(cut) = keep.iter().position(|k| !k) else {
        return vec![(points.to_vec(), true)];
    };
    let mut out = Vec::new();
    let mut run: Vec<Point3<f64>> = Vec::new();
    for i in 1..=n {
        let j = (cut + i) % n;
        if keep[j] {
            run.push(points[j]);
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
