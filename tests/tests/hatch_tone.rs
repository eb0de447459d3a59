//! Hatching (issue 17) measured on its pictures: ink coverage follows the target tone and stays
//! off highlights, no stroke where the depth buffer hides the surface, strokes of a family evenly
//! spaced, and the SVG a real XML document with one path per stroke.
//!
//! The target tone is recomputed here from the mesh alone: at every pixel the face the depth
//! buffer shows, with vertex normals computed here interpolated at the pixel, under the light
//! read in the camera's axes.

use metrosy_hatch::{HatchOptions, Hatching, StrokeKind, hatch};
use metrosy_mesh::nalgebra::Vector3;
use metrosy_mesh::{SurfaceMesh, VertexId, shapes};
use metrosy_render::{Camera, RenderOptions, View, Views, depth_buffer};
use metrosy_rosy::{RosySpec, design};
use metrosy_tests::{load_shared_mesh, spread_out};

/// A designed cross field hatched with `options`: on a sphere-like mesh eight singularities of
/// index +1/4 spread out (Σk = 4χ = 8), on a torus two ± pairs.
fn hatched(mesh: &SurfaceMesh, options: &HatchOptions) -> Hatching {
    let chi = mesh.euler_characteristic();
    let spec: Vec<(VertexId, i32)> = if chi == 2 {
        spread_out(mesh, 8, 0).into_iter().map(|v| (v, 1)).collect()
    } else {
        spread_out(mesh, 4, 0).into_iter().zip([1, -1, 1, -1]).collect()
    };
    let d = design(mesh, &RosySpec::new(4, spec)).expect("design");
    let singular: Vec<VertexId> = d.report.singularities.iter().map(|s| s.vertex).collect();
    hatch(mesh, &d.field, &singular, options).expect("hatch")
}

fn options(width: u32, height: u32) -> HatchOptions {
    HatchOptions::default().with_render(RenderOptions::default().with_size(width, height))
}

/// The light of `camera` for `light` in its axes (x right, y up, z towards the viewer).
fn light_in_space(camera: &Camera, light: [f64; 3]) -> Vector3<f64> {
    (camera.right() * light[0] + camera.up() * light[1] - camera.forward() * light[2]).normalize()
}

/// Darkness per pixel (NaN off the surface): the face the depth buffer shows there, its vertex
/// normals (area-weighted, computed here) interpolated at the pixel centre, two-sided.
fn smooth_tone(mesh: &SurfaceMesh, h: &Hatching, light: [f64; 3]) -> Vec<f64> {
    let mut vn = vec![Vector3::zeros(); mesh.num_vertices()];
    for f in mesh.faces() {
        let [a, b, c] = mesh.face_vertices(f).map(|v| mesh.position(v).coords);
        let area = (b - a).cross(&(c - a));
        for v in mesh.face_vertices(f) {
            vn[v.index()] += area;
        }
    }
    let mut out = vec![f64::NAN; h.width * h.height];
    for camera in &h.cameras {
        let l = light_in_space(camera, light);
        let (x0, _, w, _) = camera.viewport();
        for y in 0..h.height {
            for x in x0 as usize..((x0 + w) as usize).min(h.width) {
                let i = y * h.width + x;
                let Some(f) = h.depth.face[i] else { continue };
                let vs = mesh.face_vertices(f);
                let [a, b, c] = vs.map(|v| camera.project(mesh.position(v)));
                let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
                let w0 = ((b[0] - px) * (c[1] - py) - (b[1] - py) * (c[0] - px)) / area;
                let w1 = ((c[0] - px) * (a[1] - py) - (c[1] - py) * (a[0] - px)) / area;
                let w2 = 1.0 - w0 - w1;
                let n = (vn[vs[0].index()].normalize() * w0
                    + vn[vs[1].index()].normalize() * w1
                    + vn[vs[2].index()].normalize() * w2)
                    .normalize();
                let n = if n.dot(&camera.forward()) > 0.0 { -n } else { n };
                out[i] = 1.0 - n.dot(&l).max(0.0);
            }
        }
    }
    out
}

fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

/// Tiles of `tile` pixels fully on the surface: (mean target tone, ink coverage of the picture,
/// whether the tile and a 2-pixel margin are all highlight).
fn tiles(mesh: &SurfaceMesh, h: &Hatching, options: &HatchOptions, tile: usize) -> Vec<(f64, f64, bool)> {
    let tone = smooth_tone(mesh, h, options.light);
    let image = h.image();
    let mut out = Vec::new();
    for ty in 0..h.height / tile {
        for tx in 0..h.width / tile {
            let (mut t, mut ink, mut on) = (0.0, 0.0, true);
            for y in ty * tile..(ty + 1) * tile {
                for x in tx * tile..(tx + 1) * tile {
                    let v = tone[y * h.width + x];
                    on &= v.is_finite();
                    t += v;
                    ink += 1.0 - f64::from(image.pixel(x as u32, y as u32)[0]) / 255.0;
                }
            }
            if !on {
                continue;
            }
            let mut highlight = true;
            for y in (ty * tile).saturating_sub(2)..((ty + 1) * tile + 2).min(h.height) {
                for x in (tx * tile).saturating_sub(2)..((tx + 1) * tile + 2).min(h.width) {
                    let v = tone[y * h.width + x];
                    highlight &= v.is_finite() && v < options.highlight - 0.03;
                }
            }
            let area = (tile * tile) as f64;
            out.push((t / area, ink / area, highlight));
        }
    }
    out
}

fn check_tone(name: &str, mesh: &SurfaceMesh, size: (u32, u32)) {
    let options = options(size.0, size.1);
    let h = hatched(mesh, &options);
    // Tiles of four stroke spacings: smaller ones hold too few strokes of the light tones (up to
    // four spacings apart) for their coverage to mean anything.
    let tile = (4.0 * options.stroke_spacing).round() as usize;
    let tiles = tiles(mesh, &h, &options, tile);
    let (tone, ink): (Vec<f64>, Vec<f64>) = tiles.iter().map(|t| (t.0, t.1)).unzip();
    let r = pearson(&tone, &ink);
    let highlight: Vec<f64> = tiles.iter().filter(|t| t.2).map(|t| t.1).collect();
    let worst = highlight.iter().copied().fold(0.0, f64::max);
    eprintln!(
        "{name}: {} tiles on the surface, correlation of ink coverage with target tone {r:.3}; {} highlight tiles, most ink there {worst:.4}",
        tiles.len(),
        highlight.len()
    );
    assert!(tiles.len() > 50, "{name}: too few tiles to measure");
    assert!(r >= 0.9, "{name}: correlation {r:.3} < 0.9");
    assert!(!highlight.is_empty(), "{name}: no highlight tile: the test would not test anything");
    assert_eq!(worst, 0.0, "{name}: ink in a highlight tile");
}

#[test]
fn ink_coverage_follows_tone_on_a_sphere() {
    check_tone("icosphere(4)", &shapes::icosphere(4), (800, 400));
}

#[test]
fn ink_coverage_follows_tone_on_venus() {
    let Some(mesh) = load_shared_mesh("venus_100k.obj") else {
        eprintln!("venus_100k.obj absent: skipped");
        return;
    };
    check_tone("venus_100k", &mesh, (800, 400));
}

#[test]
fn ink_coverage_follows_tone_on_bimba() {
    let Some(mesh) = load_shared_mesh("bimba_1k.obj") else {
        eprintln!("bimba_1k.obj absent: skipped");
        return;
    };
    check_tone("bimba_1k", &mesh, (800, 400));
}

/// Samples of the hatch strokes every half pixel, with depth interpolated along the segments.
fn dense_samples(h: &Hatching) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for s in h.hatches() {
        for i in 1..s.points.len() {
            let (a, b) = (s.points[i - 1], s.points[i]);
            let (za, zb) = (s.depths[i - 1], s.depths[i]);
            let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            let k = ((2.0 * len).ceil() as usize).max(1);
            for j in 0..k {
                let t = j as f64 / k as f64;
                out.push([a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, za + (zb - za) * t]);
            }
        }
    }
    out
}

#[test]
fn no_stroke_where_the_depth_buffer_hides_the_surface() {
    // A torus seen at a grazing angle hides part of its far side behind its near side.
    let torus = shapes::torus(3.0, 1.0, 192, 96);
    let view = View::new(Vector3::new(0.0, 1.0, -0.45), Vector3::z());
    let render = RenderOptions::default().with_size(800, 400).with_views(Views::Custom(vec![view]));
    let tolerance = 0.004 * torus.bounding_diagonal();
    // Hidden: the face the depth buffer shows at the sample's pixel, its plane evaluated at the
    // sample itself (not at the pixel centre: on steep faces the two differ), is in front of the
    // sample by more than twice the library's tolerance.
    let hidden = |h: &Hatching| {
        let depth = depth_buffer(&torus, &h.cameras, h.width, h.height);
        let camera = &h.cameras[0];
        let samples = dense_samples(h);
        let hidden = samples
            .iter()
            .filter(|p| {
                let Some(i) = depth.index(p[0], p[1]) else { return true };
                let Some(g) = depth.face[i] else { return false };
                let [a, b, c] = torus.face_vertices(g).map(|v| camera.project(torus.position(v)));
                let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
                let w0 = ((b[0] - p[0]) * (c[1] - p[1]) - (b[1] - p[1]) * (c[0] - p[0])) / area;
                let w1 = ((c[0] - p[0]) * (a[1] - p[1]) - (c[1] - p[1]) * (a[0] - p[0])) / area;
                let z = w0 * a[2] + w1 * b[2] + (1.0 - w0 - w1) * c[2];
                p[2] > z + 2.0 * tolerance
            })
            .count();
        (hidden, samples.len())
    };
    let h = hatched(&torus, &HatchOptions::default().with_render(render));
    let (bad, total) = hidden(&h);
    // Control: the view does hide surface that faces the viewer (where strokes could go).
    let depth = depth_buffer(&torus, &h.cameras, h.width, h.height);
    let camera = &h.cameras[0];
    let mut normal = vec![Vector3::zeros(); torus.num_vertices()];
    for f in torus.faces() {
        let [a, b, c] = torus.face_vertices(f).map(|v| torus.position(v).coords);
        for v in torus.face_vertices(f) {
            normal[v.index()] += (b - a).cross(&(c - a));
        }
    }
    let occluded_front = torus
        .vertices()
        .filter(|&v| {
            let p = camera.project(torus.position(v));
            normal[v.index()].dot(&camera.forward()) < 0.0
                && depth.index(p[0], p[1]).is_some()
                && !depth.is_visible(p[0], p[1], p[2], 2.0 * tolerance)
        })
        .count();
    eprintln!(
        "torus: {bad} of {total} stroke samples hidden; {occluded_front} front-facing vertices hidden by the torus"
    );
    assert!(total > 10_000, "too few strokes: {total}");
    assert!(occluded_front > 100, "the view does not occlude front-facing surface: the test tests nothing");
    assert_eq!(bad, 0, "stroke samples behind the surface");
}

/// A stroke point in a grid cell: its stroke, position and unit tangent.
type Located = (usize, [f64; 2], [f64; 2]);

#[test]
fn neighbouring_strokes_of_a_family_keep_their_spacing_on_a_sphere() {
    check_spacing("icosphere(4)", &shapes::icosphere(4));
}

#[test]
fn neighbouring_strokes_of_a_family_keep_their_spacing_on_bimba() {
    let Some(mesh) = load_shared_mesh("bimba_1k.obj") else {
        eprintln!("bimba_1k.obj absent: skipped");
        return;
    };
    check_spacing("bimba_1k", &mesh);
}

fn check_spacing(name: &str, mesh: &SurfaceMesh) {
    // Measured in the image: the distance from a stroke point to the nearest roughly parallel
    // point of another stroke of its family, over the target spacing of the local tone.
    let options = options(800, 400);
    let h = hatched(mesh, &options);
    let mut ratios = Vec::new();
    for family in [0u8, 1] {
        let strokes: Vec<_> = h.hatches().filter(|s| s.kind == StrokeKind::Hatch { family }).collect();
        let cell = 8.0;
        let mut grid: std::collections::HashMap<(i64, i64), Vec<Located>> = Default::default();
        let tangent = |s: &metrosy_hatch::Stroke, i: usize| {
            let (a, b) = (s.points[i.saturating_sub(1)], s.points[(i + 1).min(s.points.len() - 1)]);
            let l = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt().max(1e-12);
            [(b[0] - a[0]) / l, (b[1] - a[1]) / l]
        };
        for (k, s) in strokes.iter().enumerate() {
            for i in 0..s.points.len() {
                let p = s.points[i];
                grid.entry(((p[0] / cell).floor() as i64, (p[1] / cell).floor() as i64)).or_default().push((
                    k,
                    p,
                    tangent(s, i),
                ));
            }
        }
        for (k, s) in strokes.iter().enumerate() {
            let n = s.points.len();
            // Interior points only: a stroke's ends are where it stopped near another.
            for i in n / 5..n - n / 5 {
                let (p, t, target) = (s.points[i], tangent(s, i), s.spacing[i]);
                let reach = (2.0 * target / cell).ceil() as i64;
                let (cx, cy) = ((p[0] / cell).floor() as i64, (p[1] / cell).floor() as i64);
                let mut best = f64::INFINITY;
                for gy in cy - reach..=cy + reach {
                    for gx in cx - reach..=cx + reach {
                        for (j, q, u) in grid.get(&(gx, gy)).into_iter().flatten() {
                            if *j != k && (t[0] * u[0] + t[1] * u[1]).abs() > 0.8 {
                                best = best.min(((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt());
                            }
                        }
                    }
                }
                if best <= 2.0 * target {
                    ratios.push(best / target);
                }
            }
        }
    }
    ratios.sort_by(f64::total_cmp);
    let within = ratios.iter().filter(|r| (0.7..=1.6).contains(*r)).count() as f64 / ratios.len() as f64;
    let q = |f: f64| ratios[((ratios.len() - 1) as f64 * f) as usize];
    eprintln!(
        "{name}: spacing (image): {} interior samples with a neighbour; ratio to target: 5% {:.2}, median {:.2}, 95% {:.2}; {:.1}% within [0.7, 1.6]",
        ratios.len(),
        q(0.05),
        q(0.5),
        q(0.95),
        100.0 * within
    );
    assert!(ratios.len() > 5000, "too few samples: {}", ratios.len());
    assert!(within >= 0.9, "only {:.1}% within [0.7, 1.6]", 100.0 * within);
}

#[test]
fn the_svg_is_xml_with_one_path_per_stroke() {
    let h = hatched(&shapes::icosphere(3), &options(400, 200));
    let svg = h.svg();
    let doc = roxmltree::Document::parse(&svg).expect("the SVG parses");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    let paths: Vec<_> = doc.descendants().filter(|n| n.tag_name().name() == "path").collect();
    assert_eq!(paths.len(), h.strokes.iter().filter(|s| s.points.len() >= 2).count());
    assert!(paths.len() > 20);
    for p in &paths {
        let d = p.attribute("d").expect("a path has d");
        assert!(d.starts_with('M') && !d[1..].contains('M'), "one stroke per path: {d}");
    }
    assert!(doc.descendants().all(|n| n.tag_name().name() != "image"), "no raster inside");
}
