//! `metrosy remesh --spec SPEC.json` with the spec's `loops`: each loop's turning number goes to
//! the compensation (report.json `route.loop_turning`), and the output is a closed quad mesh with
//! χ = 0 whose irregular vertices are the cones (counted here from the OBJ's lines). That the
//! lattice frame really turns by the prescribed numbers is measured in
//! `crates/metrosy-remesh/tests/loop_turning.rs`; here: two choices on builtin:torus, and the
//! refusal of an unreachable turning number with exit code 2 and the loop named (genus 0 and the
//! other refusals: the library test).

use std::path::Path;

mod common;

use common::metrosy;

/// Cones on builtin:torus (48 × 24): two +1/4 on the outer equator, two −1/4 on the inner one.
const CONES: &str =
    r#"[{"vertex": 0, "k": 1}, {"vertex": 576, "k": 1}, {"vertex": 300, "k": -1}, {"vertex": 876, "k": -1}]"#;

/// The faces of the handle loops of `mesh`, from `metrosy loops --json`.
fn handle_faces(mesh: &str) -> Vec<Vec<u64>> {
    let o = metrosy(&["loops", mesh, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    v["generators"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g["faces"].as_array().unwrap().iter().map(|f| f.as_u64().unwrap()).collect())
        .collect()
}

fn write_spec(path: &Path, cones: &str, loops: &[(Vec<u64>, i64)]) {
    let loops: Vec<String> = loops.iter().map(|(f, t)| format!(r#"{{"faces": {f:?}, "turning": {t}}}"#)).collect();
    std::fs::write(path, format!(r#"{{"n": 4, "singularities": {cones}, "loops": [{}]}}"#, loops.join(", "))).unwrap();
}

/// χ and the number of vertices of valence ≠ 4, from the OBJ's lines.
fn counts(obj: &str) -> (i64, usize) {
    let (chi, hist) = common::quad_counts(obj);
    (chi, hist.iter().filter(|(v, _)| **v != 4).map(|(_, n)| n).sum())
}

#[test]
fn torus_spec_loops_give_the_turning_numbers() {
    let dir = common::scratch_dir("remesh-loops", "torus");
    let loops = handle_faces("builtin:torus");
    assert_eq!(loops.len(), 2);
    for (name, choice) in [("a", [1, 0]), ("b", [0, 1])] {
        let spec = dir.0.join(format!("spec_{name}.json"));
        write_spec(&spec, CONES, &[(loops[0].clone(), choice[0]), (loops[1].clone(), choice[1])]);
        let out = dir.0.join(name);
        let o = metrosy(&[
            "remesh",
            "builtin:torus",
            "--spec",
            spec.to_str().unwrap(),
            "--faces",
            "600",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
        let (chi, irregular) = counts(&std::fs::read_to_string(out.join("remesh.obj")).unwrap());
        assert_eq!((chi, irregular), (0, 4), "{name}");
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
        let route = &report["route"];
        assert_eq!(route["kind"], "Compensated");
        let given: Vec<i64> =
            route["loop_turning"].as_array().unwrap().iter().map(|l| l["prescribed"].as_i64().unwrap()).collect();
        assert_eq!(given, choice.to_vec(), "{name}");
        assert!(route["max_loop_residual"].as_f64().unwrap() <= 1e-10);
        // The default's pull toward the input's lengths: made, or its remesh refused and the
        // conformal metric remeshed instead, said in the report.
        let refused = route["pull_refused"]["error"].is_string();
        assert!(route["pull"].is_object() != refused, "{name}: {route}");
    }
}

#[test]
fn unreachable_turning_is_refused() {
    let dir = common::scratch_dir("remesh-loops", "refused");
    let loops = handle_faces("builtin:torus");
    let spec = dir.0.join("far.json");
    write_spec(&spec, CONES, &[(loops[1].clone(), 12)]);
    let out = dir.0.join("far");
    let o = metrosy(&["remesh", "builtin:torus", "--spec", spec.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("loop 0") && err.contains("turning 12"), "{err}");
}
