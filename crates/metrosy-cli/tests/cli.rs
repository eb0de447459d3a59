//! The `metrosy` binary on the shared meshes and on bad input: exit codes, files written (and not
//! written), reports that match the references.

use common::metrosy;
use metrosy_tests::{meshes_dir, shared_file};
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Output;

mod common;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn scratch(name: &str) -> common::Scratch {
    common::scratch("cli", name)
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// `(vertex, k)` pairs of a `.sings` text.
fn sings_set(text: &str) -> BTreeSet<(u64, i64)> {
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let t: Vec<i64> = l.split_whitespace().map(|x| x.parse().expect("integer")).collect();
            (t[0] as u64, t[1])
        })
        .collect()
}

const DESIGN_FILES: [&str; 6] =
    ["field.rawfield", "singularities.sings", "report.json", "field.png", "field.svg", "streamlines.obj"];

fn assert_design_files(dir: &Path) {
    for f in DESIGN_FILES {
        let p = dir.join(f);
        let len = std::fs::metadata(&p).unwrap_or_else(|_| panic!("{} missing", p.display())).len();
        assert!(len > 0, "{} is empty", p.display());
    }
    let png = std::fs::read(dir.join("field.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let svg = std::fs::read_to_string(dir.join("field.svg")).unwrap();
    assert!(svg.contains("<svg"), "field.svg is not SVG");
    let leftovers: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left behind: {leftovers:?}");
}

/// `metrosy --quiet design` of bimba_1k with the shared corner spec into `out`, with `extra`
/// options; the meshes folder and the spec, or `None` (said by the helpers) without shared data.
fn design_bimba_corners(out: &Path, extra: &[&str]) -> Option<(Output, PathBuf, PathBuf)> {
    let meshes = meshes_dir()?;
    let spec = shared_file("specs/bimba_1k_corners.sings")?;
    let mesh = meshes.join("bimba_1k.obj");
    let mut args = vec!["--quiet", "design", s(&mesh), "--spec", s(&spec), "--out", s(out)];
    args.extend_from_slice(extra);
    Some((metrosy(&args), meshes, spec))
}

#[test]
fn bimba_corners_design_is_exact_and_writes_every_file() {
    let out = scratch("bimba");
    let Some((o, meshes, spec)) = design_bimba_corners(&out, &["--json", "--size", "400x200"]) else { return };
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), stderr(&o));
    // bimba's cone metric falls back to the input metric: under --quiet even that note is silent.
    assert_eq!(stderr(&o), "", "--quiet prints nothing for an exact design");
    assert_design_files(&out);
    let stdout: Value = serde_json::from_slice(&o.stdout).expect("--json prints JSON");
    let file: Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(stdout, file, "stdout and report.json differ");
    assert_eq!(file["exact"], Value::Bool(true));
    // The detected singularities written are exactly the prescribed ones.
    let written = sings_set(&std::fs::read_to_string(out.join("singularities.sings")).unwrap());
    assert_eq!(written, sings_set(&std::fs::read_to_string(&spec).unwrap()));
    let obj = std::fs::read_to_string(out.join("streamlines.obj")).unwrap();
    assert!(obj.lines().any(|l| l.starts_with("l ")) && obj.lines().any(|l| l.starts_with("v ")));
    // The written field, checked against the written singularities, is exact.
    let c = metrosy(&[
        "check",
        s(&meshes.join("bimba_1k.obj")),
        s(&out.join("field.rawfield")),
        s(&out.join("singularities.sings")),
    ]);
    assert!(c.status.success(), "{}", stderr(&c));
}

#[test]
fn bumpy_reference_spec_designs_exactly() {
    let (Some(mesh), Some(spec)) =
        (shared_file("reference/directional/bumpy.obj"), shared_file("reference/directional/bumpy.sings"))
    else {
        return;
    };
    let out = scratch("bumpy");
    let o = metrosy(&["--quiet", "design", s(&mesh), "--spec", s(&spec), "--out", s(&out), "--size", "300x150"]);
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), stderr(&o));
    assert_design_files(&out);
}

#[test]
fn check_reports_exactly_the_reference_singularities() {
    for name in ["eight", "bumpy"] {
        let (Some(mesh), Some(field), Some(sings)) = (
            shared_file(&format!("reference/directional/{name}.obj")),
            shared_file(&format!("reference/directional/{name}.rawfield")),
            shared_file(&format!("reference/directional/{name}.sings")),
        ) else {
            return;
        };
        let o = metrosy(&["check", s(&mesh), s(&field), s(&sings), "--json"]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let v: Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["exact"], Value::Bool(true), "{name}");
        let found: BTreeSet<(u64, i64)> = v["topology"]["singularities"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| (s["vertex"].as_u64().unwrap(), s["k"].as_i64().unwrap()))
            .collect();
        assert_eq!(found, sings_set(&std::fs::read_to_string(&sings).unwrap()), "{name}");
    }
}

#[test]
fn check_against_a_wrong_spec_exits_1() {
    let (Some(mesh), Some(field)) =
        (shared_file("reference/directional/bumpy.obj"), shared_file("reference/directional/bumpy.rawfield"))
    else {
        return;
    };
    let dir = scratch("wrong-spec");
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("wrong.sings");
    std::fs::write(&spec, "4 2\n1 1\n2 1\n").unwrap();
    let o = metrosy(&["check", s(&mesh), s(&field), s(&spec)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
}

#[test]
fn every_bad_mesh_is_refused_with_code_2_and_a_message_but_warnings_only_warn() {
    let Some(meshes) = meshes_dir() else { return };
    let dir = scratch("bad");
    let mut seen = 0;
    for entry in std::fs::read_dir(meshes.join("bad")).unwrap() {
        let path = entry.unwrap().path();
        for args in [vec!["render", s(&path), "--out", s(&dir.join("x.png"))], vec!["loops", s(&path)]] {
            let o = metrosy(&args);
            let err = stderr(&o);
            if path.ends_with("stanford_bunny.obj") {
                // Only non-fatal problems: used as it is, with the 1113 unreferenced vertices reported.
                assert!(o.status.success(), "{}: {err}", path.display());
                assert!(err.contains("1113 unreferenced vertices"), "{err}");
                let _ = std::fs::remove_file(dir.join("x.png"));
                continue;
            }
            assert_eq!(o.status.code(), Some(2), "{}: {err}", path.display());
            assert!(err.starts_with("error: ") && err.contains(s(&path)), "{}: {err}", path.display());
            assert_eq!(err.matches(s(&path)).count(), 1, "the path once: {err}");
            if err.contains("is not a manifold") {
                // The fix is the command, not the library module behind it.
                assert!(err.contains("`metrosy repair MESH --out FIXED.obj`"), "{err}");
                assert!(!err.contains("metrosy::mesh"), "{err}");
            }
            assert!(!err.contains("panicked") && !err.contains("RUST_BACKTRACE"), "{err}");
            assert_eq!(err.trim_end().lines().count(), 1, "one paragraph: {err}");
        }
        seen += 1;
    }
    assert!(seen >= 5, "expected the bad meshes, found {seen}");
    assert!(!dir.join("x.png").exists());
}

#[test]
fn a_failing_design_leaves_no_files() {
    let Some(meshes) = meshes_dir() else { return };
    let dir = scratch("failing");
    let spec_dir = scratch("failing-spec");
    std::fs::create_dir_all(&spec_dir).unwrap();
    // Σ k = 2 on a sphere-like mesh, where Poincaré–Hopf needs N χ = 8.
    let spec = spec_dir.join("ph.sings");
    std::fs::write(&spec, "4 2\n0 1\n5 1\n").unwrap();
    let o = metrosy(&["design", s(&meshes.join("bimba_1k.obj")), "--spec", s(&spec), "--out", s(&dir)]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("Poincaré–Hopf") && !err.contains("panicked"), "{err}");
    assert!(!dir.exists() || std::fs::read_dir(&dir).unwrap().next().is_none(), "partial files in {}", dir.display());
    // The folder of an earlier design keeps exactly what it had.
    std::fs::create_dir_all(dir.join("edited")).unwrap();
    std::fs::write(dir.join("report.json"), "earlier").unwrap();
    std::fs::write(dir.join("edited/field.png"), "earlier").unwrap();
    let o = metrosy(&["design", s(&meshes.join("bimba_1k.obj")), "--spec", s(&spec), "--out", s(&dir)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("Poincaré–Hopf"), "{}", stderr(&o));
    let names: BTreeSet<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, ["edited", "report.json"].into_iter().map(std::ffi::OsString::from).collect());
    assert_eq!(std::fs::read_to_string(dir.join("report.json")).unwrap(), "earlier");
    assert_eq!(std::fs::read_to_string(dir.join("edited/field.png")).unwrap(), "earlier");
}

#[test]
fn bad_specs_and_fields_are_input_errors() {
    let Some(meshes) = meshes_dir() else { return };
    let dir = scratch("bad-input");
    std::fs::create_dir_all(&dir).unwrap();
    let mesh = meshes.join("bimba_1k.obj");
    let cases = [
        ("broken.json", "{\n  \"n\": 4,\n  \"singularities\": [ { \"vertex\": 1 \"k\": 1 } ]\n}\n", "line 3"),
        ("range.sings", "4 1\n999999 8\n", "line 2"),
        ("unknown-field.json", "{ \"n\": 4, \"singularities\": [ { \"vertex\": 3, \"k\": 1 } ], \"oops\": 1 }", "oops"),
        ("negative.sings", "4 1\n-3 1\n", "line 2: vertex -3 is negative"),
    ];
    for (name, text, needle) in cases {
        let spec = dir.join(name);
        std::fs::write(&spec, text).unwrap();
        let o = metrosy(&["design", s(&mesh), "--spec", s(&spec), "--out", s(&dir.join("out"))]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(needle) && err.contains(name), "{name}: {err}");
        assert!(!dir.join("out").exists());
    }
    let field = dir.join("short.rawfield");
    std::fs::write(&field, "4 3\n1 0 0 0 1 0 -1 0 0 0 -1 0\n").unwrap();
    let o = metrosy(&["check", s(&mesh), s(&field)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"));
    let o = metrosy(&["info", "builtin:nothing"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn demo_writes_both_designs_and_the_overview() {
    let out = scratch("demo");
    let o = metrosy(&["--quiet", "demo", "--out", s(&out), "--size", "400x200"]);
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), stderr(&o));
    for sub in ["eight", "single"] {
        assert_design_files(&out.join(sub));
        let r: Value =
            serde_json::from_str(&std::fs::read_to_string(out.join(sub).join("report.json")).unwrap()).unwrap();
        assert_eq!(r["exact"], Value::Bool(true), "{sub}");
    }
    let eight = std::fs::read_to_string(out.join("eight/singularities.sings")).unwrap();
    let set = sings_set(&eight);
    assert_eq!(set.len(), 8);
    assert!(set.iter().all(|&(_, k)| k == -1));
    let single = std::fs::read_to_string(out.join("single/report.json")).unwrap();
    let r: Value = serde_json::from_str(&single).unwrap();
    assert_eq!(r["prescribed"].as_array().unwrap().len(), 1);
    let png = std::fs::read(out.join("demo.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn loops_of_a_torus_are_two_generators() {
    let o = metrosy(&["loops", "builtin:torus", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let g = v["generators"].as_array().unwrap();
    assert_eq!(g.len(), 2);
    assert!(v["boundary_loops"].as_array().unwrap().is_empty());
    for l in g {
        assert!(l["faces"].as_array().unwrap().len() >= 3);
        assert!(l["length"].as_f64().unwrap() > 0.0);
        assert!(l["holonomy"].as_f64().unwrap().is_finite());
    }
}

#[test]
fn loops_with_a_spec_add_cone_metric_holonomy() {
    let Some(meshes) = meshes_dir() else { return };
    let dir = scratch("loops-spec");
    std::fs::create_dir_all(&dir).unwrap();
    // bob_small is a torus (χ = 0): one +1/4 and one −1/4 cone.
    let spec = dir.join("pair.sings");
    std::fs::write(&spec, "4 2\n10 1\n200 -1\n").unwrap();
    let o = metrosy(&["loops", s(&meshes.join("bob_small.obj")), "--spec", s(&spec), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["n"], 4);
    for l in v["generators"].as_array().unwrap() {
        assert!(l["holonomy_cone_metric"].as_f64().unwrap().is_finite());
        assert!(l["default_turning"].is_i64());
    }
}

#[test]
fn metric_writes_factor_lengths_and_a_readable_ply() {
    let (Some(mesh), Some(spec)) =
        (shared_file("reference/directional/bumpy.obj"), shared_file("reference/directional/bumpy.sings"))
    else {
        return;
    };
    let out = scratch("metric");
    for method in ["linear", "cetm", "ricci"] {
        let o = metrosy(&["metric", s(&mesh), "--spec", s(&spec), "--method", method, "--json", "--out", s(&out)]);
        assert!(o.status.success(), "{method}: {}", stderr(&o));
        let v: Value = serde_json::from_slice(&o.stdout).unwrap();
        assert!(v["max_residual"].as_f64().is_some(), "{method}");
        if method != "linear" {
            assert!(v["max_residual"].as_f64().unwrap() < 1e-6, "{method}: {v}");
            assert!(!v["history"].as_array().unwrap().is_empty());
        }
    }
    let ply = metrosy::mesh::io::load(out.join("mesh_u.ply")).expect("mesh_u.ply reads back");
    let input = metrosy::mesh::io::load(&mesh).unwrap();
    assert_eq!((ply.num_vertices(), ply.num_faces()), (input.num_vertices(), input.num_faces()));
    let u = std::fs::read_to_string(out.join("conformal_factor.csv")).unwrap();
    assert_eq!(u.lines().count(), input.num_vertices() + 1);
    let l = std::fs::read_to_string(out.join("edge_lengths.csv")).unwrap();
    assert_eq!(l.lines().count(), input.num_edges() + 1);
}

#[test]
fn render_writes_png_and_svg() {
    let out = scratch("render");
    std::fs::create_dir_all(&out).unwrap();
    let o = metrosy(&["render", "builtin:torus", "--out", s(&out.join("t.png")), "--size", "200x100"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(&std::fs::read(out.join("t.png")).unwrap()[1..4], b"PNG");
    let o = metrosy(&["render", "builtin:torus", "--out", s(&out.join("t.svg"))]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read_to_string(out.join("t.svg")).unwrap().contains("<svg"));
}

#[test]
fn edit_meets_its_constraints_and_keeps_the_topology() {
    let out = scratch("edit");
    let design = out.join("design");
    let o = metrosy(&["--quiet", "design", "--out", s(&design), "--size", "400x200"]);
    assert!(o.status.success(), "design: {}", stderr(&o));
    let constraints = out.join("constraints.json");
    std::fs::write(
        &constraints,
        r#"{"orientation": [{"face": 10, "direction": [1, 0, 0]}], "length": [{"face": 10, "length": 2.5}, {"face": 300, "length": 0.5}]}"#,
    )
    .unwrap();
    let o = metrosy(&["--quiet", "edit", s(&design), "--constraints", s(&constraints), "--json", "--size", "400x200"]);
    assert!(o.status.success(), "edit: exit {:?}: {}", o.status.code(), stderr(&o));
    let r: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(r["preserved"], Value::Bool(true));
    assert_eq!(r["singularities_unchanged"], Value::Bool(true));
    let before = sings_set(&std::fs::read_to_string(design.join("singularities.sings")).unwrap());
    let after: BTreeSet<(u64, i64)> = r["topology"]["singularities"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| (s["vertex"].as_u64().unwrap(), s["k"].as_i64().unwrap()))
        .collect();
    assert_eq!(before, after);
    // The edited field has the prescribed length at face 10: its rawfield vectors have norm 2.5.
    let raw = std::fs::read_to_string(design.join("edited/field.rawfield")).unwrap();
    let line: Vec<f64> = raw.lines().nth(11).unwrap().split_whitespace().map(|x| x.parse().unwrap()).collect();
    let norm = (line[0] * line[0] + line[1] * line[1] + line[2] * line[2]).sqrt();
    assert!((norm - 2.5).abs() < 1e-9, "length at face 10: {norm}");
    // A constraint on a face that does not exist is an input error.
    std::fs::write(&constraints, r#"{"orientation": [{"face": 99999999, "direction": [1, 0, 0]}]}"#).unwrap();
    let o = metrosy(&["--quiet", "edit", s(&design), "--constraints", s(&constraints)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"));
    // A new design into the folder replaces it whole: the earlier edit's `edited/` goes.
    assert!(design.join("edited/field.rawfield").exists());
    let o = metrosy(&["--quiet", "design", "--out", s(&design), "--size", "400x200"]);
    assert!(o.status.success(), "redesign: {}", stderr(&o));
    assert_design_files(&design);
    let names: BTreeSet<String> =
        std::fs::read_dir(&design).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(names, DESIGN_FILES.iter().map(|f| f.to_string()).collect(), "only this run's outputs");
    // A file the design did not write is refused before designing, and kept.
    std::fs::write(design.join("notes.txt"), "mine").unwrap();
    let before = std::fs::read(design.join("field.rawfield")).unwrap();
    let o = metrosy(&["--quiet", "design", "--out", s(&design), "--size", "400x200"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("notes.txt") && stderr(&o).contains("--out"), "{}", stderr(&o));
    assert_eq!(std::fs::read(design.join("field.rawfield")).unwrap(), before);
    assert!(design.join("notes.txt").exists());
}

#[test]
fn repair_writes_a_mesh_that_builds_and_refuses_what_it_cannot_fix() {
    let Some(meshes) = meshes_dir() else { return };
    let out = scratch("repair");
    std::fs::create_dir_all(&out).unwrap();
    let fixed = out.join("teapot.obj");
    let o = metrosy(&["repair", s(&meshes.join("bad/teapot.obj")), "--out", s(&fixed)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report = String::from_utf8_lossy(&o.stdout);
    assert!(report.contains("403 vertices merged") && report.contains("1 split"), "{report}");
    let o = metrosy(&["info", s(&fixed), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["components"], 4);
    // A Möbius band cannot be oriented: nothing is written.
    let moebius = out.join("moebius.obj");
    let o = metrosy(&["repair", s(&meshes.join("bad/moebius.obj")), "--out", s(&moebius)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("non-orientable"), "{}", stderr(&o));
    assert!(!moebius.exists());
}

#[test]
fn align_boundary_reports_an_aligned_field_with_its_corners() {
    let dir = scratch("align");
    let spec = dir.join("none.sings");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(&spec, "4 0\n").unwrap();
    for (mesh, corners) in [("builtin:square", 4), ("builtin:annulus", 0)] {
        let out = dir.join(mesh.trim_start_matches("builtin:"));
        let o = metrosy(&["design", mesh, "--spec", s(&spec), "--align-boundary", "--out", s(&out), "--quiet"]);
        assert!(o.status.success(), "{mesh}: {}", stderr(&o));
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
        let a = &report["alignment"];
        assert!(a["max_error"].as_f64().unwrap() < 1e-9, "{mesh}: {a}");
        let m: i64 = a["corners"].as_array().unwrap().iter().map(|c| c[1].as_i64().unwrap()).sum();
        assert_eq!(m, corners, "{mesh}: Σ m = Nχ");
        assert_eq!(report["exact"], true);
    }
    // Without the flag there is no alignment in the report.
    let out = dir.join("free");
    let o = metrosy(&["design", "builtin:square", "--spec", s(&spec), "--out", s(&out), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert!(report.get("alignment").is_none());
}

#[test]
fn a_singularity_on_the_boundary_is_named_as_such() {
    let dir = scratch("boundary-spec");
    std::fs::create_dir_all(&dir).unwrap();
    // builtin:square is a 24×24 grid: its vertex 0 is a corner; its middle one is interior.
    let corner = dir.join("corner.sings");
    std::fs::write(&corner, "4 1\n0 1\n").unwrap();
    let o = metrosy(&["design", "builtin:square", "--spec", s(&corner), "--out", s(&dir.join("out"))]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("vertex 0 (k = 1) is on the boundary") && err.contains("interior vertices"), "{err}");
    assert!(!err.contains("N·χ"), "no hint about closed surfaces: {err}");
    assert!(!dir.join("out").exists());
}

#[test]
fn a_missing_mesh_is_named_once() {
    let dir = scratch("missing-mesh");
    let path = dir.join("no-such-mesh.obj");
    let o = metrosy(&["info", s(&path)]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.matches("no-such-mesh.obj").count(), 1, "{err}");
}

#[test]
fn render_says_what_it_wrote() {
    let out = scratch("render-says");
    std::fs::create_dir_all(&out).unwrap();
    let png = out.join("t.png");
    let o = metrosy(&["render", "builtin:torus", "--out", s(&png), "--size", "200x100"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let said = String::from_utf8_lossy(&o.stdout);
    let len = std::fs::metadata(&png).unwrap().len();
    assert!(said.contains(s(&png)) && said.contains("200x100 PNG"), "{said}");
    assert!(
        said.contains(&format!("{:.1} KiB", len as f64 / 1024.0)) || said.contains(&format!("{len} bytes")),
        "{said}"
    );
    let o = metrosy(&["--quiet", "render", "builtin:torus", "--out", s(&png), "--size", "200x100"]);
    assert!(o.status.success() && o.stdout.is_empty(), "--quiet: {}", String::from_utf8_lossy(&o.stdout));
}

#[test]
fn the_size_option_states_and_checks_its_range() {
    let o = metrosy(&["render", "--help"]);
    let help = String::from_utf8_lossy(&o.stdout);
    assert!(help.contains("each side from 16 to 4096") && help.contains("[default: 1600x800]"), "{help}");
    let dir = scratch("size");
    let png = dir.join("never-written.png");
    for bad in ["8x8", "5000x100", "100", "axb"] {
        let o = metrosy(&["render", "builtin:torus", "--out", s(&png), "--size", bad]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{bad}: {err}");
        assert!(err.contains("16 to 4096"), "{bad}: {err}");
        assert!(!png.exists());
    }
}

#[test]
fn completions_cover_every_subcommand() {
    let o = metrosy(&["completions", "bash"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let script = String::from_utf8_lossy(&o.stdout);
    assert!(script.contains("complete") && script.contains("metrosy"), "{script}");
    let words: BTreeSet<&str> = script.split(|c: char| !(c.is_ascii_alphanumeric() || c == '-')).collect();
    for sub in [
        "info",
        "design",
        "demo",
        "loops",
        "metric",
        "check",
        "sample",
        "render",
        "edit",
        "repair",
        "knot",
        "completions",
    ] {
        assert!(words.contains(sub), "no {sub} in the bash script");
    }
    assert!(words.contains("--spec") && words.contains("--align-boundary"), "design's options");
    for shell in ["zsh", "fish", "elvish", "powershell"] {
        let o = metrosy(&["completions", shell]);
        assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).contains("design"), "{shell}");
    }
    assert_eq!(metrosy(&["completions", "tcsh"]).status.code(), Some(2));
}

#[test]
fn scratch_folders_are_removed_when_dropped() {
    let path = {
        let dir = scratch("guard");
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        std::fs::write(dir.join("sub/file"), "x").unwrap();
        dir.to_path_buf()
    };
    assert!(!path.exists(), "{} left behind", path.display());
}

#[test]
fn auto_cones_write_their_spec_and_the_design_has_exactly_those() {
    let Some(meshes) = meshes_dir() else { return };
    let out = scratch("auto-cones");
    let mesh = meshes.join("spot_low.obj");
    let o =
        metrosy(&["--quiet", "design", s(&mesh), "--auto-cones", "--n", "6", "--out", s(&out), "--size", "300x150"]);
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), stderr(&o));
    assert_design_files(&out);
    let spec_text = std::fs::read_to_string(out.join("spec.sings")).expect("spec.sings written");
    assert!(spec_text.starts_with("6 "), "the spec's order: {spec_text:.20}");
    let chosen = sings_set(&spec_text);
    // Poincaré–Hopf on the genus-0 spot: Σ k = N χ = 12.
    assert_eq!(chosen.iter().map(|s| s.1).sum::<i64>(), 12);
    let measured = sings_set(&std::fs::read_to_string(out.join("singularities.sings")).unwrap());
    assert_eq!(measured, chosen, "the design's singularities are not the chosen cones");
    let report: Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["auto_cones"]["strategy"], "smoothest_field");
    assert_eq!(report["auto_cones"]["cones"].as_u64(), Some(chosen.len() as u64));
    // A spec and --auto-cones together are refused before anything is written.
    let both = scratch("auto-cones-both");
    let o = metrosy(&["design", s(&mesh), "--auto-cones", "--spec", s(&mesh), "--out", s(&both)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!both.exists());
    // Aligned to curvature: the design has exactly the aligned field's cones, the report says so;
    // alignment asked of another strategy is refused.
    let aligned = scratch("auto-cones-aligned");
    let o = metrosy(&[
        "--quiet",
        "design",
        s(&mesh),
        "--auto-cones",
        "--align-curvature",
        "--no-pictures",
        "--out",
        s(&aligned),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let chosen = sings_set(&std::fs::read_to_string(aligned.join("spec.sings")).unwrap());
    let measured = sings_set(&std::fs::read_to_string(aligned.join("singularities.sings")).unwrap());
    assert_eq!(measured, chosen);
    let report: Value = serde_json::from_str(&std::fs::read_to_string(aligned.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["auto_cones"]["alignment"]["fraction"].as_f64(), Some(0.1));
    let refused = scratch("auto-cones-aligned-minimal");
    let o =
        metrosy(&["design", s(&mesh), "--auto-cones", "--align-curvature", "--cones", "minimal", "--out", s(&refused)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--align-curvature"), "{}", stderr(&o));
}

#[test]
fn no_pictures_writes_the_field_and_report_only() {
    let out = scratch("no-pictures");
    let Some((o, _, _)) = design_bimba_corners(&out, &["--no-pictures"]) else { return };
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), stderr(&o));
    let mut names: Vec<String> =
        std::fs::read_dir(&*out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    assert_eq!(names, ["field.rawfield", "report.json", "singularities.sings"]);
    let report: Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["exact"], Value::Bool(true));
    assert!(report.get("streamlines").is_none(), "no streamlines were drawn");
}

#[test]
fn threads_change_the_time_not_the_design() {
    let (one, two) = (scratch("threads-1"), scratch("threads-2"));
    for (out, threads) in [(&one, "1"), (&two, "2")] {
        let o = metrosy(&["--quiet", "design", "--no-pictures", "--threads", threads, "--out", s(out)]);
        assert!(o.status.success(), "exit {:?}: {}", o.status.code(), stderr(&o));
    }
    let read = |dir: &Path, name: &str| std::fs::read_to_string(dir.join(name)).unwrap();
    // The same singularities; the same field up to the rounding of faer's parallel factorization.
    assert_eq!(read(&one, "singularities.sings"), read(&two, "singularities.sings"));
    let numbers = |text: String| text.split_whitespace().map(|x| x.parse::<f64>().unwrap()).collect::<Vec<_>>();
    let (a, b) = (numbers(read(&one, "field.rawfield")), numbers(read(&two, "field.rawfield")));
    assert_eq!(a.len(), b.len());
    assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() <= 1e-9), "the fields differ beyond rounding");
    let o = metrosy(&["design", "--threads", "0", "--out", s(&scratch("threads-0"))]);
    assert_eq!(o.status.code(), Some(2), "--threads 0 is refused: {}", stderr(&o));
}
