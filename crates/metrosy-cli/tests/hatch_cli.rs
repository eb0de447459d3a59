//! `metrosy hatch` and `metrosy design … --hatch` (issue 17): the files they write, the report of
//! `--follow-curvature`, and bad options refused with exit code 2.

use serde_json::Value;
use std::path::Path;

mod common;

use common::metrosy;

fn scratch(name: &str) -> common::Scratch {
    common::scratch("hatch-test", name)
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

#[test]
fn design_hatch_and_follow_curvature_write_their_files() {
    let dir = scratch("design");
    std::fs::create_dir_all(&dir.0).unwrap();
    let spec = dir.0.join("sphere.sings");
    let sample = metrosy(&["sample", "builtin:sphere", "--n", "4", "--quiet"]);
    assert!(sample.status.success());
    std::fs::write(&spec, &sample.stdout).unwrap();
    let design = dir.0.join("design");
    let o = metrosy(&[
        "design",
        "builtin:sphere",
        "--spec",
        s(&spec),
        "--out",
        s(&design),
        "--size",
        "400x200",
        "--hatch",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["hatch.svg", "hatch.png", "hatch.json", "field.rawfield"] {
        assert!(design.join(f).is_file(), "{f} missing");
    }
    let svg = std::fs::read_to_string(design.join("hatch.svg")).unwrap();
    let json: Value = serde_json::from_str(&std::fs::read_to_string(design.join("hatch.json")).unwrap()).unwrap();
    let paths = svg.matches("<path ").count() as u64;
    assert_eq!(paths, json["strokes"].as_u64().unwrap(), "one path per stroke");
    assert_eq!(json["singularities"].as_array().unwrap().len(), 8);

    let out = dir.0.join("hatch");
    let o = metrosy(&[
        "hatch",
        "builtin:sphere",
        s(&design.join("field.rawfield")),
        "--out",
        s(&out),
        "--size",
        "400x200",
        "--light",
        "1,1,1",
        "--follow-curvature",
        "0.2",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: Value = serde_json::from_str(&std::fs::read_to_string(out.join("hatch.json")).unwrap()).unwrap();
    let follow = &json["follow_curvature"];
    assert_eq!(follow["singularities_unchanged"], Value::Bool(true), "{json}");
    assert!(follow["mean_angle_after_deg"].as_f64().unwrap() <= follow["mean_angle_before_deg"].as_f64().unwrap());
    assert!(out.join("hatch_field.rawfield").is_file());
    assert!(String::from_utf8_lossy(&o.stdout).contains("following curvature"));
}

#[test]
fn bad_hatch_options_are_input_errors() {
    let dir = scratch("bad");
    std::fs::create_dir_all(&dir.0).unwrap();
    let design = dir.0.join("d");
    let o = metrosy(&["design", "--out", s(&design), "--size", "64x32", "--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let field = design.join("field.rawfield");
    let out = dir.0.join("h");
    for extra in [&["--stroke-width", "9"][..], &["--light", "0,0,0"][..], &["--follow-curvature", "2"][..]] {
        let mut args = vec!["hatch", "builtin:genus2", s(&field), "--out", s(&out), "--size", "64x32"];
        args.extend_from_slice(extra);
        let o = metrosy(&args);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(!String::from_utf8_lossy(&o.stderr).is_empty());
    }
    assert!(!out.exists(), "a refused run writes nothing");
}
