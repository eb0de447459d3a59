//! Writes `docs/BENCHMARKS.md` from criterion's results in `target/criterion`: every group as a
//! table of medians, each as a ratio to the group's baseline (its "unit" entry, or tobj's parse
//! for loading), and the goals checked against those ratios. Run after the benches:
//! `cargo bench -p metrosy-benches && cargo run -p metrosy-benches --bin bench_report`.

use serde_json::Value;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

struct Entry {
    function: String,
    median_ns: f64,
}

fn read_json(path: &Path) -> Option<Value> {
    serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()
}

/// Every `new/` result below `dir`: (group, function, median).
fn collect(dir: &Path, out: &mut BTreeMap<String, Vec<Entry>>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let path = entry.path();
        if !path.is_dir() {
            continue;
        }
        if path.file_name().is_some_and(|n| n == "new") {
            let (Some(bench), Some(est)) =
                (read_json(&path.join("benchmark.json")), read_json(&path.join("estimates.json")))
            else {
                continue;
            };
            let group = bench["group_id"].as_str().unwrap_or("?").to_string();
            let function = bench["function_id"].as_str().unwrap_or("?").to_string();
            if let Some(median) = est["median"]["point_estimate"].as_f64() {
                out.entry(group).or_default().push(Entry { function, median_ns: median });
            }
        } else {
            collect(&path, out);
        }
    }
}

fn human(ns: f64) -> String {
    match ns {
        x if x >= 1e9 => format!("{:.2} s", x / 1e9),
        x if x >= 1e6 => format!("{:.2} ms", x / 1e6),
        x => format!("{:.1} µs", x / 1e3),
    }
}

fn command(cmd: &str, args: &[&str]) -> String {
    std::process::Command::new(cmd)
        .args(args)
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default()
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut groups = BTreeMap::new();
    collect(&root.join("target/criterion"), &mut groups);
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let mut md = String::new();
    let _ = writeln!(md, "# Benchmarks\n");
    let _ = writeln!(
        md,
        "Made by `benches/src/bin/bench_report.rs` from criterion's results of one session; every number below comes from that run.\n"
    );
    let _ = writeln!(md, "- machine: {cpu}, {cores} cores; `{}`", command("uname", &["-sm"]));
    let _ = writeln!(md, "- date: {}", command("date", &["-u", "+%Y-%m-%d %H:%M UTC"]));
    let _ = writeln!(
        md,
        "- reproduce: `cargo bench -p metrosy-benches && cargo run -p metrosy-benches --bin bench_report`"
    );
    let _ = writeln!(
        md,
        "- the shared machine has 2 cores and other work running: compare ratios within a table, not absolute times across runs.\n"
    );
    let mut goals: Vec<(String, String, bool)> = Vec::new();
    for (group, entries) in &groups {
        let base = entries
            .iter()
            .find(|e| e.function.starts_with("unit"))
            .or_else(|| entries.iter().find(|e| e.function == "tobj parse"));
        let _ = writeln!(md, "## {group}\n");
        let _ = writeln!(
            md,
            "| operation | median | ratio to {} |",
            base.map_or("—".to_string(), |b| format!("`{}`", b.function))
        );
        let _ = writeln!(md, "|---|---|---|");
        for e in entries {
            let ratio = base.map_or("—".to_string(), |b| format!("{:.2}", e.median_ns / b.median_ns));
            let _ = writeln!(md, "| {} | {} | {ratio} |", e.function, human(e.median_ns));
        }
        let _ = writeln!(md);
        let ratio = |name: &str| {
            base.and_then(|b| entries.iter().find(|e| e.function == name).map(|e| e.median_ns / b.median_ns))
        };
        let time = |name: &str| entries.iter().find(|e| e.function.starts_with(name)).map(|e| e.median_ns);
        if let Some(r) = ratio("CETM") {
            goals.push((format!("{group}: exact vertex scaling ≤ 8 units"), format!("{r:.2} units"), r <= 8.0));
        }
        if let Some(r) = ratio("load (read + validate + build)") {
            goals.push((format!("{group}: load + build ≤ 1.5 × tobj parse"), format!("{r:.2}×"), r <= 1.5));
        }
        if let Some(r) = ratio("basis") {
            goals.push((
                format!("{group}: homology basis under one factorization unit"),
                format!("{r:.2} units"),
                r < 1.0,
            ));
        }
        if let (true, Some(t)) = (group.starts_with("design/amphora"), time("design")) {
            goals.push(("amphora: design ≤ 0.2 s".into(), human(t), t <= 0.2e9));
        }
        if let (true, Some(t)) = (group.starts_with("editor/"), time("move a constraint")) {
            goals.push((format!("{group}: one edit ≤ 5 ms"), human(t), t <= 5e6));
        }
    }
    memory(&root, &mut md);
    let _ = writeln!(md, "## Goals\n\n| goal | measured | met |\n|---|---|---|");
    for (goal, measured, met) in &goals {
        let _ = writeln!(md, "| {goal} | {measured} | {} |", if *met { "yes" } else { "**no**" });
    }
    let out = root.join("docs/BENCHMARKS.md");
    std::fs::write(&out, md).expect("docs/ is writable");
    println!("wrote {} ({} groups)", out.display(), groups.len());
}

/// Peak resident memory of `metrosy` runs (from `/usr/bin/time -v`), when both are available.
fn memory(root: &Path, md: &mut String) {
    let bin = root.join("target/release/metrosy");
    if !bin.is_file() || !Path::new("/usr/bin/time").is_file() {
        let _ = writeln!(
            md,
            "## Peak memory\n\nnot measured: needs `/usr/bin/time` and `cargo build --release -p metrosy-cli`.\n"
        );
        return;
    }
    let tmp = std::env::temp_dir().join(format!("metrosy-bench-report-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&tmp);
    // A 1M-face mesh: a torus of 2 · 250 · 500 triangles, subdivided once.
    let big = metrosy_mesh::shapes::subdivide(&metrosy_mesh::shapes::torus(3.0, 1.0, 250, 500));
    let big_path = tmp.join("torus_1m.obj");
    if metrosy_mesh::io::save(&big_path, big.positions().as_slice(), &big.triangles()).is_err() {
        return;
    }
    let peak = |args: &[&str]| -> Option<(f64, f64)> {
        let out = std::process::Command::new("/usr/bin/time").arg("-v").arg(&bin).args(args).output().ok()?;
        let err = String::from_utf8_lossy(&out.stderr);
        let kb: f64 = err
            .lines()
            .find_map(|l| l.trim().strip_prefix("Maximum resident set size (kbytes): "))?
            .trim()
            .parse()
            .ok()?;
        let wall = err.lines().find_map(|l| l.trim().strip_prefix("Elapsed (wall clock) time (h:mm:ss or m:ss): "))?;
        let secs = wall.rsplit(':').next()?.parse::<f64>().ok()?
            + wall.split(':').rev().nth(1).and_then(|m| m.parse::<f64>().ok()).unwrap_or(0.0) * 60.0;
        Some((kb / 1024.0, secs))
    };
    let _ = writeln!(md, "## Peak memory\n\n| run | peak RSS | wall time |\n|---|---|---|");
    let big_str = big_path.to_string_lossy().into_owned();
    let mut runs: Vec<(String, Vec<String>)> = vec![(
        format!("`metrosy info` of a {}-face torus (load, validate, build)", big.num_faces()),
        vec!["info".into(), big_str.clone()],
    )];
    let spec = tmp.join("torus_1m.sings");
    // A torus (χ = 0) takes two ±1/4 pairs.
    let _ = std::fs::write(&spec, "4 4\n10 1\n250000 -1\n125000 1\n375000 -1\n");
    runs.push((
        format!(
            "`metrosy design` of the {}-face torus, two ±1/4 pairs (whole design with its files, 64×32 pictures)",
            big.num_faces()
        ),
        vec![
            "--quiet".into(),
            "design".into(),
            big_str,
            "--spec".into(),
            spec.to_string_lossy().into_owned(),
            "--out".into(),
            tmp.join("out").to_string_lossy().into_owned(),
            "--size".into(),
            "64x32".into(),
        ],
    ));
    if let Some(dir) = metrosy_benches::meshes_dir() {
        let venus = dir.join("venus_100k.obj").to_string_lossy().into_owned();
        runs.insert(0, ("`metrosy info` of venus_100k".into(), vec!["info".into(), venus]));
    }
    for (what, args) in runs {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        match peak(&args) {
            Some((mib, secs)) => {
                let _ = writeln!(md, "| {what} | {mib:.0} MiB | {secs:.2} s |");
            }
            None => {
                let _ = writeln!(md, "| {what} | failed | — |");
            }
        }
    }
    let _ = writeln!(md);
    let _ = std::fs::remove_dir_all(&tmp);
}
