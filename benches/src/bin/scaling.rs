//! Scaling of the pipeline's stages on 0…3 loop subdivisions of a shared mesh (amphora: 20k to
//! 1.3M faces): load + halfedge build, cotan Laplacian assembly, one Cholesky analysis +
//! factorization + solve, CETM to a smooth conformal-factor target, basis + holonomy, and the
//! whole design. Fits the log-log slope of time against faces per stage and writes
//! `docs/SCALING.md` and `docs/images/scaling.png`. A report tool, not a test.
//!
//! `cargo run --release -p metrosy-benches --bin scaling -- [MESH.obj] [LEVELS]`

use metrosy_benches::{cholesky_unit, meshes_dir, smooth_factor_target, spread_out};
use metrosy_holonomy::{BasisOptions, Connection, HomologyBasis, holonomy};
use metrosy_mesh::{SurfaceMesh, intrinsic, io, shapes};
use metrosy_metric::{NewtonOptions, vertex_scaling};
use metrosy_rosy::{RosySpec, design};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

const STAGES: [&str; 6] = [
    "load + build",
    "Laplacian assembly",
    "Cholesky + solve",
    "CETM (smooth factor)",
    "basis + holonomy",
    "whole design",
];
const COLOURS: [[u8; 3]; 6] =
    [[31, 119, 180], [255, 127, 14], [44, 160, 44], [214, 39, 40], [148, 103, 189], [0, 0, 0]];
const COLOUR_NAMES: [&str; 6] = ["blue", "orange", "green", "red", "purple", "black"];

/// Median seconds of `reps` calls (no warm-up when a single call is asked for: the big levels).
fn time<T>(reps: usize, f: impl FnMut() -> T) -> f64 {
    time_last(reps, f).0
}

/// [`time`], with the last call's result.
fn time_last<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut last = None;
    let mut times: Vec<f64> = (0..reps.max(1))
        .map(|_| {
            let t = Instant::now();
            last = Some(std::hint::black_box(f()));
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], last.expect("one call at least"))
}

fn stage_times(mesh: &SurfaceMesh, obj: &Path, reps: usize) -> ([f64; 6], String) {
    let load = time(reps, || io::load(obj).expect("mesh loads"));
    let lengths = mesh.edge_lengths();
    let lap = time(reps, || {
        let angles = intrinsic::corner_angles(mesh, &mesh.edge_lengths()).expect("valid triangles");
        metrosy_mesh::cotan_laplacian(mesh, &intrinsic::cotan_weights(mesh, &angles))
    });
    let mut unit = cholesky_unit(mesh, &lengths);
    let chol = time(reps, &mut unit);
    let target = smooth_factor_target(mesh);
    let options = NewtonOptions::default();
    let cetm = time(reps, || vertex_scaling(mesh, &lengths, &target, &options).expect("CETM converges"));
    let basis = time(reps, || {
        let basis = HomologyBasis::new(mesh, &lengths, &BasisOptions::default()).expect("basis");
        let rho = Connection::from_lengths(mesh, &lengths).expect("valid triangles");
        basis.generators.iter().map(|g| holonomy(&rho, &g.dual_loop).expect("sizes")).sum::<f64>()
    });
    let chi = mesh.euler_characteristic();
    let sign = if chi > 0 { 1 } else { -1 };
    let sings: Vec<_> = spread_out(mesh, 4 * chi.unsigned_abs() as usize).into_iter().map(|v| (v, sign)).collect();
    let spec = RosySpec::new(4, sings);
    let (whole, d) = time_last(reps, || design(mesh, &spec).expect("design"));
    let source = match &d.fallback {
        Some(_) => "input metric (flat cone needs flips)".to_string(),
        None => format!("{:?}", d.source),
    };
    let exact = if d.is_exact() { "exact" } else { "NOT exact" };
    ([load, lap, chol, cetm, basis, whole], format!("{source}, {exact}"))
}

/// Least-squares slope of log t against log F.
fn slope(faces: &[f64], times: &[f64]) -> f64 {
    let x: Vec<f64> = faces.iter().map(|f| f.ln()).collect();
    let y: Vec<f64> = times.iter().map(|t| t.ln()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

/// 3×5 glyphs for axis labels: digits, 'e' and '-'.
fn glyph(c: char) -> [u8; 5] {
    match c {
        '0' => [7, 5, 5, 5, 7],
        '1' => [2, 6, 2, 2, 7],
        '2' => [7, 1, 7, 4, 7],
        '3' => [7, 1, 7, 1, 7],
        '4' => [5, 5, 7, 1, 1],
        '5' => [7, 4, 7, 1, 7],
        '6' => [7, 4, 7, 5, 7],
        '7' => [7, 1, 1, 1, 1],
        '8' => [7, 5, 7, 5, 7],
        '9' => [7, 5, 7, 1, 7],
        'e' => [0, 7, 7, 4, 7],
        '-' => [0, 0, 7, 0, 0],
        _ => [0; 5],
    }
}

struct Canvas {
    w: usize,
    h: usize,
    rgb: Vec<u8>,
}

impl Canvas {
    fn put(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.w && (y as usize) < self.h {
            let i = 3 * (y as usize * self.w + x as usize);
            self.rgb[i..i + 3].copy_from_slice(&c);
        }
    }
    fn disc(&mut self, x: f64, y: f64, r: i64, c: [u8; 3]) {
        for dy in -r..=r {
            for dx in -r..=r {
                if dx * dx + dy * dy <= r * r {
                    self.put(x.round() as i64 + dx, y.round() as i64 + dy, c);
                }
            }
        }
    }
    fn line(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), width: i64, c: [u8; 3]) {
        let steps = ((x1 - x0).abs().max((y1 - y0).abs()).ceil() as usize).max(1);
        for s in 0..=steps {
            let t = s as f64 / steps as f64;
            self.disc(x0 + t * (x1 - x0), y0 + t * (y1 - y0), width, c);
        }
    }
    fn text(&mut self, x: i64, y: i64, s: &str, scale: i64) {
        for (k, ch) in s.chars().enumerate() {
            for (row, bits) in glyph(ch).iter().enumerate() {
                for col in 0..3 {
                    if bits >> (2 - col) & 1 == 1 {
                        for dy in 0..scale {
                            for dx in 0..scale {
                                self.put(x + (4 * k as i64 + col) * scale + dx, y + row as i64 * scale + dy, [0; 3]);
                            }
                        }
                    }
                }
            }
        }
    }
}

fn plot(path: &Path, faces: &[f64], times: &[[f64; 6]]) {
    let (w, h, left, right, top, bottom) = (900usize, 600usize, 90.0, 30.0, 20.0, 60.0);
    let mut cv = Canvas { w, h, rgb: vec![255; 3 * w * h] };
    let all: Vec<f64> = times.iter().flatten().copied().filter(|t| *t > 0.0).collect();
    let (ty0, ty1) = (
        all.iter().copied().fold(f64::INFINITY, f64::min).log10().floor(),
        all.iter().copied().fold(0.0, f64::max).log10().ceil(),
    );
    let (tx0, tx1) = (faces[0].log10().floor(), faces[faces.len() - 1].log10().ceil());
    let px = |f: f64| left + (f.log10() - tx0) / (tx1 - tx0) * (w as f64 - left - right);
    let py = |t: f64| top + (ty1 - t.log10()) / (ty1 - ty0) * (h as f64 - top - bottom);
    for d in tx0 as i64..=tx1 as i64 {
        let x = px(10f64.powi(d as i32));
        cv.line((x, top), (x, h as f64 - bottom), 0, [220; 3]);
        cv.text(x as i64 - 12, h as i64 - bottom as i64 + 12, &format!("1e{d}"), 3);
    }
    for d in ty0 as i64..=ty1 as i64 {
        let y = py(10f64.powi(d as i32));
        cv.line((left, y), (w as f64 - right, y), 0, [220; 3]);
        cv.text(8, y as i64 - 7, &format!("1e{d}"), 3);
    }
    cv.line((left, top), (left, h as f64 - bottom), 0, [0; 3]);
    cv.line((left, h as f64 - bottom), (w as f64 - right, h as f64 - bottom), 0, [0; 3]);
    for (s, colour) in COLOURS.iter().enumerate() {
        let pts: Vec<(f64, f64)> = faces.iter().zip(times).map(|(&f, t)| (px(f), py(t[s]))).collect();
        for pair in pts.windows(2) {
            cv.line(pair[0], pair[1], 1, *colour);
        }
        for &(x, y) in &pts {
            cv.disc(x, y, 4, *colour);
        }
        // Legend: the stage's row number in docs/SCALING.md beside a stroke of its colour.
        let y = top + 14.0 + 24.0 * s as f64;
        cv.line((left + 20.0, y), (left + 50.0, y), 1, *colour);
        cv.text(left as i64 + 60, y as i64 - 7, &(s + 1).to_string(), 3);
    }
    let file = std::fs::File::create(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w as u32, h as u32);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header().expect("png header");
    writer.write_image_data(&cv.rgb).expect("png data");
}

fn human(t: f64) -> String {
    if t >= 1.0 { format!("{t:.2} s") } else { format!("{:.1} ms", t * 1e3) }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args.first().map_or("amphora.obj", String::as_str);
    let levels: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(4);
    // meshes_dir has said why when it is absent.
    let Some(dir) = meshes_dir() else { std::process::exit(2) };
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let scratch = root.join("target/scaling");
    std::fs::create_dir_all(&scratch).expect("scratch folder");
    let started = Instant::now();
    let mut mesh = io::load(dir.join(name)).expect("mesh loads");
    let (mut faces, mut times, mut sources) = (Vec::new(), Vec::new(), Vec::new());
    for level in 0..levels {
        if level > 0 {
            mesh = shapes::subdivide(&mesh);
        }
        let obj = scratch.join(format!("level{level}.obj"));
        let positions: Vec<_> = mesh.vertices().map(|v| *mesh.position(v)).collect();
        let triangles: Vec<[u32; 3]> = mesh.faces().map(|f| mesh.face_vertices(f).map(|v| v.0)).collect();
        io::save(&obj, &positions, &triangles).expect("OBJ written");
        let reps = if mesh.num_faces() > 200_000 { 1 } else { 3 };
        let (t, source) = stage_times(&mesh, &obj, reps);
        sources.push(source);
        eprintln!("level {level}: {} faces, {t:?} ({:.0} s so far)", mesh.num_faces(), started.elapsed().as_secs_f64());
        faces.push(mesh.num_faces() as f64);
        times.push(t);
    }
    std::fs::create_dir_all(root.join("docs/images")).expect("docs/images");
    plot(&root.join("docs/images/scaling.png"), &faces, &times);
    let mut md = String::from("# Scaling\n\n");
    let _ = writeln!(
        md,
        "Generated by `benches/src/bin/scaling.rs` from one run: the stages of the pipeline on {name} and its loop \
         subdivisions (each ×4 faces), median of 3 runs below 200k faces and a single run above. The slope is the \
         least-squares fit of log t against log F: 1 is linear, 1.5 is what sparse Cholesky of a planar-like \
         pattern is expected to approach.\n"
    );
    let (cpu, cores) = metrosy_benches::machine();
    let date = metrosy_benches::utc_now();
    let _ = writeln!(
        md,
        "- machine: {cpu}, {} cores, shared with other work\n- date: {date}\n- command: `cargo run --release -p metrosy-benches --bin scaling -- {name} {levels}` ({:.0} s in all)\n- the whole design uses the minimal spec (4|χ| singularities of k = ±1, spread by farthest-point sampling); CETM recovers the smooth conformal factor of `benches/benches/metric.rs`\n",
        cores,
        started.elapsed().as_secs_f64()
    );
    md.push_str("| # | stage | colour |");
    for f in &faces {
        let _ = write!(md, " {f} F |");
    }
    md.push_str(" log-log slope |\n|---|---|---|");
    md.push_str(&"---|".repeat(faces.len() + 1));
    md.push('\n');
    // Also as JSON, for the goals table of BENCHMARKS.md (bench_report).
    let mut slopes = String::from("{");
    for s in 0..STAGES.len() {
        let _ = write!(md, "| {} | {} | {} |", s + 1, STAGES[s], COLOUR_NAMES[s]);
        for t in &times {
            let _ = write!(md, " {} |", human(t[s]));
        }
        let column: Vec<f64> = times.iter().map(|t| t[s]).collect();
        let k = slope(&faces, &column);
        let _ = writeln!(md, " {k:.2} |");
        let _ = write!(slopes, "{}\"{}\": {k:.4}", if s == 0 { "" } else { ", " }, STAGES[s]);
    }
    let _ = write!(
        slopes,
        ", \"largest faces\": {}, \"design seconds at largest\": {:.3}}}",
        faces[faces.len() - 1],
        times[times.len() - 1][STAGES.len() - 1]
    );
    std::fs::write(scratch.join("slopes.json"), slopes + "\n").expect("slopes written");
    md.push_str("| | design's metric | |");
    for s in &sources {
        let _ = write!(md, " {s} |");
    }
    md.push_str(" |\n");
    md.push_str("\n![time per stage against faces, log-log](images/scaling.png)\n\nAxes: faces (x) and seconds (y), both logarithmic; colours and legend numbers as in the table.\n");
    std::fs::write(root.join("docs/SCALING.md"), md).expect("docs/SCALING.md written");
}
