//! Remeshing a 100k-face mesh: `metrosy remesh` of venus_100k (100 000 faces) into about 5000
//! quads, with the peers' spec (8 cones of π/2; the intrinsic route) and without a spec (automatic
//! cones), as a user runs it: wall time and peak memory of the whole process (`/usr/bin/time -v`),
//! the stages from its report.json, and the output's counts. Writes the section between
//! `<!-- remesh:begin -->` and `<!-- remesh:end -->` of docs/BENCHMARKS.md (bench_report keeps it).
//! Run: `cargo build --release -p metrosy-cli && cargo run --release -p metrosy-benches --bin
//! remesh_100k` (medians of 3).

use metrosy_benches::mesh_file;
use serde_json::Value;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

const REPS: usize = 3;

/// One run: (wall s, peak MiB, report.json), or the command's error line when it refused.
fn run(bin: &Path, args: &[&str], out: &Path) -> Result<(f64, f64, Value), String> {
    let _ = std::fs::remove_dir_all(out);
    let o = Command::new("/usr/bin/time")
        .arg("-v")
        .arg(bin)
        .args(["--quiet", "remesh"])
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .expect("/usr/bin/time and metrosy run");
    let err = String::from_utf8_lossy(&o.stderr);
    if !o.status.success() {
        let line = err.lines().find(|l| l.starts_with("error:")).unwrap_or("no message");
        return Err(format!(
            "refused (exit {}): {}",
            o.status.code().unwrap_or(-1),
            line.trim_start_matches("error: ")
        ));
    }
    let field = |name: &str| err.lines().find_map(|l| l.trim().strip_prefix(name).map(str::trim).map(str::to_string));
    let kb: f64 = field("Maximum resident set size (kbytes):").and_then(|x| x.parse().ok()).expect("peak RSS");
    let wall = field("Elapsed (wall clock) time (h:mm:ss or m:ss):").expect("wall time");
    let mut secs = 0.0;
    for part in wall.split(':') {
        secs = secs * 60.0 + part.parse::<f64>().expect("a time");
    }
    let report =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).expect("report")).expect("json");
    Ok((secs, kb / 1024.0, report))
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let bin = root.join("target/release/metrosy");
    assert!(bin.is_file(), "build the binary first: cargo build --release -p metrosy-cli");
    assert!(Path::new("/usr/bin/time").is_file(), "needs /usr/bin/time (GNU time) for the peak memory");
    let Some(mesh) = mesh_file("venus_100k.obj") else {
        eprintln!("remesh_100k: the shared meshes are not there; nothing measured");
        return;
    };
    let spec = mesh.parent().and_then(Path::parent).map(|p| p.join("peers/venus_100k.sings")).expect("peers");
    let out = std::env::temp_dir().join(format!("metrosy-remesh-100k-{}", std::process::id()));
    let (mesh_s, spec_s) = (mesh.to_string_lossy().into_owned(), spec.to_string_lossy().into_owned());
    let cases: [(&str, Vec<&str>); 2] = [
        ("`shared/peers/venus_100k.sings` (8 cones)", vec![&mesh_s, "--spec", &spec_s]),
        ("no spec (automatic low-distortion cones)", vec![&mesh_s]),
    ];
    let mut md = String::from("<!-- remesh:begin -->\n## Remeshing a 100k-face mesh (`--bin remesh_100k`)\n\n");
    let _ = writeln!(
        md,
        "`metrosy remesh venus_100k.obj … --lattice quad --faces 5000` (100 000 faces in), the whole process as a \
         user runs it (load, metric, layout, quantization, extraction, its own measures and picture), medians of \
         {REPS} runs on this 2-core machine; stages from the median run's report.json.\n"
    );
    let _ = writeln!(
        md,
        "| spec | wall | peak memory | stages (s) | quads out | irregular vertices = cones |\n|---|---|---|---|---|---|"
    );
    for (what, args) in &cases {
        let mut args = args.clone();
        args.extend(["--lattice", "quad", "--faces", "5000"]);
        let mut runs: Vec<(f64, f64, Value)> = match (0..REPS).map(|_| run(&bin, &args, &out)).collect() {
            Ok(runs) => runs,
            Err(refused) => {
                let _ = writeln!(md, "| {what} | | | | | {refused} |");
                continue;
            }
        };
        runs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (wall, _, report) = &runs[REPS / 2];
        let peak = runs.iter().map(|r| r.1).fold(0.0, f64::max);
        let stages: Vec<String> = report["timings_s"]
            .as_object()
            .map(|t| t.iter().filter_map(|(k, v)| Some(format!("{k} {:.2}", v.as_f64()?))).collect())
            .unwrap_or_default();
        let o = &report["output"];
        let cones = report["cones"].as_array().map_or(0, Vec::len);
        let _ = writeln!(
            md,
            "| {what} | {wall:.1} s | {peak:.0} MiB | {} | {} | {} = {cones} |",
            stages.join(", "),
            o["faces"],
            o["irregular_vertices"]
        );
    }
    let _ = std::fs::remove_dir_all(&out);
    md.push_str("<!-- remesh:end -->");
    metrosy_benches::write_section(&root.join("docs/BENCHMARKS.md"), "remesh", &md);
    println!("{md}");
}
