//! `metrosy remesh` beyond the input triangulation: a genus-2 surface with cones (the metric
//! compensated on an intrinsic triangulation) and, when the shared meshes are present, bimba_1k
//! (the flat cone metric needs flips). Counts are made here from the OBJ's lines; report.json
//! must name the route and its residuals.

use std::collections::HashMap;
use std::path::Path;

mod common;

use common::metrosy;

fn scratch(name: &str) -> common::Scratch {
    common::scratch_dir("remesh-routes", name)
}

/// Remeshes (with `extra` arguments) and checks the counts against the spec's cones; returns
/// report.json.
fn remesh_and_check(mesh: &str, spec: &Path, out: &Path, chi: i64, extra: &[&str]) -> serde_json::Value {
    let mut args =
        vec!["remesh", mesh, "--spec", spec.to_str().unwrap(), "--lattice", "quad", "--faces", "1500", "--out"];
    args.push(out.to_str().unwrap());
    args.extend_from_slice(extra);
    let o = metrosy(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (euler, hist) = common::quad_counts(&std::fs::read_to_string(out.join("remesh.obj")).unwrap());
    assert_eq!(euler, chi);
    // Expected valences from the spec file: 4 − k at a cone of index k/4.
    let text = std::fs::read_to_string(spec).unwrap();
    let mut expected: HashMap<usize, usize> = HashMap::new();
    for l in text.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let k: i64 = l.split_whitespace().nth(1).unwrap().parse().unwrap();
        if k != 0 {
            *expected.entry((4 - k) as usize).or_insert(0) += 1;
        }
    }
    for (&valence, &n) in &hist {
        if valence != 4 {
            assert_eq!(expected.get(&valence), Some(&n), "valence {valence}");
        }
    }
    assert_eq!(hist.len() - usize::from(hist.contains_key(&4)), expected.len());
    serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap()
}

#[test]
fn genus_two_with_cones_is_compensated() {
    let dir = scratch("genus2");
    let design = dir.0.join("design");
    let o = metrosy(&[
        "design",
        "builtin:genus2",
        "--auto-cones",
        "--cones",
        "low-distortion",
        "--n",
        "4",
        "--out",
        design.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report = remesh_and_check("builtin:genus2", &design.join("spec.sings"), &dir.0.join("out"), -2, &[]);
    let route = &report["route"];
    assert_eq!(route["kind"], "Compensated");
    assert_eq!(route["loops"], 4);
    assert!(route["max_angle_residual"].as_f64().unwrap() <= 1e-10);
    assert!(route["max_loop_residual"].as_f64().unwrap() <= 1e-10);
    assert!(route["flips"].as_u64().unwrap() > 0);
    // The default's pull toward the input's lengths: from the cone metric, never leaving the
    // corners worse than the budget or than the compensation left them.
    let pull = &route["pull"];
    let f = |k: &str| pull[k].as_f64().unwrap_or_else(|| panic!("{k} in {pull}"));
    let bound = f("max_corner_distortion_deg").max(f("start_corner_distortion_deg"));
    assert!(f("corner_distortion_deg") <= bound, "{pull}");
    let kept = pull["levels"].as_array().unwrap().iter().filter(|l| l["kept"] == true).count();
    assert_eq!(kept > 0, f("weight") > 0.0, "{pull}");
}

#[test]
fn bimba_takes_the_intrinsic_route() {
    let Some(mesh) = metrosy_tests::mesh_file("bimba_1k.obj") else { return };
    let dir = scratch("bimba");
    let sings = metrosy(&["sample", mesh.to_str().unwrap(), "--n", "4"]);
    assert!(sings.status.success());
    let spec = dir.0.join("bimba.sings");
    std::fs::write(&spec, &sings.stdout).unwrap();
    // The conformal cone metric (no pull): vertex scaling needs flips here.
    let report = remesh_and_check(mesh.to_str().unwrap(), &spec, &dir.0.join("out"), 2, &["--isometric", "0"]);
    let route = &report["route"];
    assert_eq!(route["kind"], "Intrinsic");
    assert!(route["input_triangulation_refused"].is_string());
    assert!(route["max_angle_residual"].as_f64().unwrap() <= 1e-10);
    assert!(route["flips"].as_u64().unwrap() > 0);
    assert!(route["pull"].is_null());
    // The default asks for a pull toward the input's lengths, which starts from the flat cone
    // metric on the input triangulation: there is none here, so the route is the same, and the
    // report says why it was not pulled.
    let report = remesh_and_check(mesh.to_str().unwrap(), &spec, &dir.0.join("default"), 2, &[]);
    let route = &report["route"];
    assert_eq!(route["kind"], "Intrinsic");
    assert!(route["pull"].is_null());
    assert!(route["pull_skipped"].as_str().unwrap().contains("no flat cone metric on the input triangulation"));
}
