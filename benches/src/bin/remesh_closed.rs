//! Every closed shared mesh remeshed without a spec (automatic cones) into quads and triangles
//! at two sizes, as a user runs `metrosy remesh`, each output counted here from its files — not
//! from the report: every edge in two faces once each way, the Euler characteristic, every face
//! of the lattice's sides, each cone of `spec.sings` at valence `order − k` (found by position),
//! and no other irregular vertex. Writes the section between `<!-- closed:begin -->` and
//! `<!-- closed:end -->` of docs/REMESH.md.
//! Run: `cargo build --release -p metrosy-cli && cargo run --release -p metrosy-benches --bin
//! remesh_closed [FACES FACES]` (default 2000 and 5000).

use metrosy_benches::mesh_file;
use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The closed meshes of the shared INDEX.md: rows with 0 boundary loops, outside `bad/`.
fn closed_meshes(index: &str) -> Vec<(String, i64)> {
    index
        .lines()
        .filter_map(|l| {
            let cols: Vec<&str> = l.split('|').map(str::trim).collect();
            // | file | source | license | V | F | boundary loops | χ | genus | …
            let (file, loops, chi) = (cols.get(1)?, cols.get(6)?, cols.get(7)?);
            (file.ends_with(".obj") && !file.starts_with("bad/") && *loops == "0")
                .then(|| Some((file.trim_end_matches(".obj").to_string(), chi.parse().ok()?)))?
        })
        .collect()
}

/// What the files of one remesh say, counted here.
struct Counted {
    faces: usize,
    chi: i64,
    irregular: usize,
    cones: usize,
    problems: Vec<String>,
}

fn parse_v(l: &str) -> [f64; 3] {
    let t: Vec<f64> = l.split_whitespace().skip(1).take(3).map(|x| x.parse().unwrap_or(f64::NAN)).collect();
    [t[0], t[1], t[2]]
}

/// Counts `remesh.obj` against `spec.sings` and the input's positions (module docs).
fn count(out: &Path, input: &Path, order: usize, expected_chi: i64) -> Counted {
    let obj = std::fs::read_to_string(out.join("remesh.obj")).expect("remesh.obj");
    let positions: Vec<[f64; 3]> = obj.lines().filter(|l| l.starts_with("v ")).map(parse_v).collect();
    let faces: Vec<Vec<usize>> = obj
        .lines()
        .filter(|l| l.starts_with("f "))
        .map(|l| {
            l.split_whitespace().skip(1).map(|t| t.split('/').next().unwrap().parse::<usize>().unwrap() - 1).collect()
        })
        .collect();
    let mut problems = Vec::new();
    let sides = if order == 4 { 4 } else { 3 };
    if let Some(f) = faces.iter().position(|f| f.len() != sides) {
        problems.push(format!("face {f} has {} sides", faces[f].len()));
    }
    let mut uses: HashMap<(usize, usize), usize> = HashMap::new();
    let mut directed: HashSet<(usize, usize)> = HashSet::new();
    for f in &faces {
        for i in 0..f.len() {
            let (a, b) = (f[i], f[(i + 1) % f.len()]);
            *uses.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            if !directed.insert((a, b)) {
                problems.push(format!("edge {a}→{b} twice"));
            }
        }
    }
    let open = uses.values().filter(|&&u| u != 2).count();
    if open > 0 {
        problems.push(format!("{open} edges not in two faces"));
    }
    let mut valence: HashMap<usize, usize> = HashMap::new();
    for &(a, b) in uses.keys() {
        *valence.entry(a).or_insert(0) += 1;
        *valence.entry(b).or_insert(0) += 1;
    }
    let chi = valence.len() as i64 - uses.len() as i64 + faces.len() as i64;
    if chi != expected_chi {
        problems.push(format!("χ = {chi}, input {expected_chi}"));
    }
    let sings = std::fs::read_to_string(out.join("spec.sings")).expect("spec.sings");
    let cones: Vec<(usize, i64)> = sings
        .lines()
        .skip(1)
        .filter_map(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            Some((t.first()?.parse().ok()?, t.get(1)?.parse().ok()?))
        })
        .collect();
    let input_text = std::fs::read_to_string(input).expect("input");
    let input_pos: Vec<[f64; 3]> = input_text.lines().filter(|l| l.starts_with("v ")).map(parse_v).collect();
    let mut on_cone = HashSet::new();
    for &(v, k) in &cones {
        let p = input_pos[v];
        let nearest = (0..positions.len())
            .min_by(|&a, &b| {
                let d = |q: [f64; 3]| (0..3).map(|c| (q[c] - p[c]).powi(2)).sum::<f64>();
                d(positions[a]).total_cmp(&d(positions[b]))
            })
            .expect("an output vertex");
        let d: f64 = (0..3).map(|c| (positions[nearest][c] - p[c]).powi(2)).sum::<f64>().sqrt();
        let got = valence.get(&nearest).copied().unwrap_or(0) as i64;
        if d > 1e-6 {
            problems.push(format!("cone v{v}: no output vertex on it ({d:.1e} away)"));
        } else if got != order as i64 - k {
            problems.push(format!("cone v{v} (k = {k}): valence {got}, not {}", order as i64 - k));
        }
        on_cone.insert(nearest);
    }
    let irregular = valence.values().filter(|&&d| d != order).count();
    let stray = valence.iter().filter(|e| *e.1 != order && !on_cone.contains(e.0)).count();
    if stray > 0 {
        problems.push(format!("{stray} irregular vertices off the cones"));
    }
    Counted { faces: faces.len(), chi, irregular, cones: cones.len(), problems }
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let bin = root.join("target/release/metrosy");
    assert!(bin.is_file(), "build the binary first: cargo build --release -p metrosy-cli");
    let args: Vec<String> = std::env::args().skip(1).collect();
    let sizes: Vec<usize> = if args.is_empty() {
        vec![2000, 5000]
    } else {
        args.iter().map(|a| a.parse().expect("a face count")).collect()
    };
    let Some(index) = mesh_file("INDEX.md") else {
        eprintln!("remesh_closed: the shared meshes are not there; nothing measured");
        return;
    };
    let meshes = closed_meshes(&std::fs::read_to_string(&index).expect("INDEX.md"));
    let out = std::env::temp_dir().join(format!("metrosy-remesh-closed-{}", std::process::id()));
    let mut md = String::from("<!-- closed:begin -->\n");
    let sizes_text: Vec<String> = sizes.iter().map(usize::to_string).collect();
    let _ = writeln!(
        md,
        "Generated by `cargo run --release -p metrosy-benches --bin remesh_closed -- {}` (`benches/src/bin/remesh_closed.rs`): \
         every closed mesh of the shared INDEX.md, `metrosy remesh MESH --lattice quad|triangle --faces F` without a spec \
         (automatic low-distortion cones, shifted on genus ≥ 1, the default bounds, the metric pulled toward the input's lengths as by default), each output counted by the bench from \
         remesh.obj and spec.sings — every edge in two faces once each way, χ, every face of the lattice's sides, each cone \
         at valence order − k, no other irregular vertex. A refusal is the command's own error (exit 1): no output. One \
         run on this 2-core machine; time: the command's wall time.\n",
        sizes_text.join(" ")
    );
    let _ = writeln!(md, "| mesh (χ) | lattice | F asked | F out | χ out | irregular = cones | checks | wall (s) |");
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
    let (mut made, mut refused, mut wrong) = (0, 0, 0);
    for (name, chi) in &meshes {
        let Some(input) = mesh_file(&format!("{name}.obj")) else { continue };
        for (lattice, order) in [("quad", 4usize), ("triangle", 6)] {
            for &faces in &sizes {
                let _ = std::fs::remove_dir_all(&out);
                let start = std::time::Instant::now();
                let o = Command::new(&bin)
                    .args(["--quiet", "remesh"])
                    .arg(&input)
                    .args(["--lattice", lattice, "--faces", &faces.to_string(), "--out"])
                    .arg(&out)
                    .output()
                    .expect("metrosy runs");
                let wall = start.elapsed().as_secs_f64();
                if !o.status.success() {
                    let err = String::from_utf8_lossy(&o.stderr);
                    let line = err.lines().find(|l| l.starts_with("error:")).unwrap_or("no message");
                    let _ = writeln!(
                        md,
                        "| {name} ({chi}) | {lattice} | {faces} | | | | refused (exit {}): {} | {wall:.1} |",
                        o.status.code().unwrap_or(-1),
                        line.trim_start_matches("error: ").replace('|', "\\|")
                    );
                    refused += 1;
                    continue;
                }
                let c = count(&out, &input, order, *chi);
                let checks = if c.problems.is_empty() { "all hold".to_string() } else { c.problems.join("; ") };
                if c.problems.is_empty() {
                    made += 1
                } else {
                    wrong += 1
                }
                let _ = writeln!(
                    md,
                    "| {name} ({chi}) | {lattice} | {faces} | {} | {} | {} = {} | {checks} | {wall:.1} |",
                    c.faces, c.chi, c.irregular, c.cones
                );
                eprintln!("{name} {lattice} {faces}: {checks}");
            }
        }
    }
    let _ = std::fs::remove_dir_all(&out);
    let _ = writeln!(
        md,
        "\n{made} remeshes made with every check holding, {wrong} made with a check failing, {refused} refused."
    );
    md.push_str("<!-- closed:end -->");
    metrosy_benches::write_section(&root.join("docs/REMESH.md"), "closed", &md);
    println!("{md}");
}
