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
    let _ = writeln!(md, "## Goals\n\n| goal | measured | met |\n|---|---|---|");
    for (goal, measured, met) in &goals {
        let _ = writeln!(md, "| {goal} | {measured} | {} |", if *met { "yes" } else { "**no**" });
    }
    let out = root.join("docs/BENCHMARKS.md");
    std::fs::write(&out, md).expect("docs/ is writable");
    println!("wrote {} ({} groups)", out.display(), groups.len());
}
