//! `metrosy remesh --polyhedron`: the obelisk on the built-in sphere end to end, and refusals.

mod common;
use common::{metrosy, scratch, scratch_dir};

/// The obelisk on builtin:sphere (icosphere level 3): bottom square 421 528 605 268 (seen from
/// below), top ring 296 167 573 427, apex 25 — the vertices nearest the obelisk's directions.
const OBELISK: &str = r#"{"faces": [[421, 528, 605, 268], [421, 268, 167, 296], [296, 167, 25], [268, 605, 573, 167], [167, 573, 25], [605, 528, 427, 573], [573, 427, 25], [528, 421, 296, 427], [427, 296, 25]]}"#;

#[test]
fn the_obelisk_on_the_sphere() {
    let dir = scratch_dir("polyhedron_cli", "obelisk");
    let spec = dir.0.join("obelisk.json");
    std::fs::write(&spec, OBELISK).unwrap();
    let out = dir.0.join("out");
    let o = metrosy(&[
        "remesh",
        "builtin:sphere",
        "--polyhedron",
        spec.to_str().unwrap(),
        "--size",
        "0.2",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["remesh.obj", "report.json", "remesh.png", "field.png", "field_remesh.txt", "field_input.txt"] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    // n: the class of the triangles' edges (edge 0 is the bottom square's first side, joined to
    // the triangles through the side quads); m: the other class.
    let classes = report["classes"].as_array().unwrap();
    assert_eq!(classes.len(), 2);
    let n = report["edges"][0]["steps"].as_u64().unwrap() as usize;
    let m = classes.iter().map(|c| c["steps"].as_u64().unwrap() as usize).find(|&s| s != n).unwrap_or(n);
    // Faces counted from the OBJ itself.
    let obj = std::fs::read_to_string(out.join("remesh.obj")).unwrap();
    let sides: Vec<usize> =
        obj.lines().filter(|l| l.starts_with("f ")).map(|l| l.split_whitespace().count() - 1).collect();
    let quads = sides.iter().filter(|&&s| s == 4).count();
    let triangles = sides.iter().filter(|&&s| s == 3).count();
    assert_eq!(quads + triangles, sides.len());
    assert_eq!((quads, triangles), (4 * n * m + n * n, 4 * n * n));
    let cones = report["cones"].as_array().unwrap();
    let twelfths: Vec<i64> = cones.iter().map(|c| c["twelfths_of_2pi"].as_i64().unwrap()).collect();
    assert_eq!(twelfths.iter().filter(|&&k| k == 4).count(), 1, "one apex of K = 2π/3");
    assert_eq!(twelfths.iter().filter(|&&k| k == 2).count(), 4, "four top vertices of K = π/3");
    assert_eq!(twelfths.iter().filter(|&&k| k == 3).count(), 4, "four bottom vertices of K = π/2");
    let field = std::fs::read_to_string(out.join("field_remesh.txt")).unwrap();
    let ns: Vec<&str> =
        field.lines().filter(|l| !l.starts_with('#')).skip(1).map(|l| l.split(' ').next().unwrap()).collect();
    assert_eq!(ns.len(), sides.len());
    assert!(ns.iter().zip(&sides).all(|(n, &s)| (*n == "4") == (s == 4) && (*n == "6") == (s == 3)));
    // `metrosy render` draws the mixed field on the input mesh, and refuses it on another mesh.
    let (drawn, bare) = (dir.0.join("drawn.png"), dir.0.join("bare.png"));
    let field = out.join("field_input.txt");
    let o = metrosy(&[
        "render",
        "builtin:sphere",
        field.to_str().unwrap(),
        "--out",
        drawn.to_str().unwrap(),
        "--size",
        "320x160",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = metrosy(&["render", "builtin:sphere", "--out", bare.to_str().unwrap(), "--size", "320x160"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_ne!(std::fs::read(&drawn).unwrap(), std::fs::read(&bare).unwrap(), "the glyphs changed nothing");
    let on_remesh = out.join("field_remesh.txt");
    let o = metrosy(&["render", "builtin:sphere", on_remesh.to_str().unwrap(), "--out", drawn.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains(&format!("the field has {} faces, the mesh 1280", sides.len())), "{err}");
}

#[test]
fn a_bad_polyhedron_is_refused_with_its_face() {
    let dir = scratch_dir("polyhedron_cli", "bad");
    let spec = dir.0.join("bad.json");
    std::fs::write(&spec, r#"{"faces": [[0, 1, 2, 3, 4]]}"#).unwrap();
    let out = scratch("polyhedron_cli", "bad_out");
    let o = metrosy(&[
        "remesh",
        "builtin:sphere",
        "--polyhedron",
        spec.to_str().unwrap(),
        "--out",
        out.0.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("face 0") && err.contains("5 corners"), "{err}");
    assert!(!out.0.exists(), "no output for a refused spec");
}

#[test]
fn the_report_tells_the_straightening_and_edge_paths_turn_it_off() {
    let dir = scratch_dir("polyhedron_cli", "straighten");
    let spec = dir.0.join("obelisk.json");
    std::fs::write(&spec, OBELISK).unwrap();
    let run = |name: &str, extra: &[&str]| -> serde_json::Value {
        let out = dir.0.join(name);
        let mut args =
            vec!["remesh", "builtin:sphere", "--polyhedron", spec.to_str().unwrap(), "--size", "0.2", "--quiet"];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--out", out.to_str().unwrap()]);
        let o = metrosy(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap()
    };
    let geodesic = run("geodesic", &[]);
    let s = &geodesic["flat_corners"]["straightening"];
    let min = s["min_side_angle"].as_f64().unwrap();
    assert!(min >= std::f64::consts::PI - 1e-9, "{min}");
    assert!(s["length_after"].as_f64().unwrap() < s["length_before"].as_f64().unwrap());
    // Nine faces of P, each with its corners' angles in the flat metric.
    let faces = geodesic["flat_corners"]["faces"].as_array().unwrap();
    assert_eq!(faces.len(), 9);
    assert!(geodesic["output"]["angle_error"]["quads_vs_90"]["p95_deg"].as_f64().is_some());
    let edge_paths = run("edge_paths", &["--edge-paths"]);
    assert!(edge_paths["flat_corners"]["straightening"].is_null());
}
