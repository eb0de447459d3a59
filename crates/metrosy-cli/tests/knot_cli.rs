//! `metrosy knot` (issue 16): the files it writes on a mixed polygon mesh and on built-in
//! shapes, the JSON's weave read back, and bad input refused with exit code 2.

use common::metrosy;
use serde_json::Value;
use std::collections::HashMap;
use std::path::Path;

mod common;

fn scratch(name: &str) -> common::Scratch {
    common::scratch_dir("knot", name)
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// A 3 × 2 grid of unit squares whose top middle square is split into two triangles: quads,
/// triangles and a boundary.
const MIXED: &str = "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\nv 3 1 0\nv 0 2 0\nv 1 2 0\nv 2 2 0\nv 3 2 0\n\
f 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 5 6 10 9\nf 6 7 11\nf 6 11 10\nf 7 8 12 11\n";

/// Reads knot.json back: alternation along each strand, one over one under at each edge.
fn check_weave(json: &Value) -> usize {
    let strands = json["strands"].as_array().unwrap();
    let mut at_edge: HashMap<u64, Vec<bool>> = HashMap::new();
    for strand in strands {
        let crossings = strand["crossings"].as_array().unwrap();
        let over: Vec<bool> = crossings.iter().map(|c| c["over"].as_bool().unwrap()).collect();
        for (k, c) in crossings.iter().enumerate() {
            assert_ne!(over[k], over[(k + 1) % over.len()], "not alternating");
            at_edge.entry(c["edge"].as_u64().unwrap()).or_default().push(over[k]);
        }
        assert!(strand["length"].as_f64().unwrap() > 0.0);
    }
    for (e, o) in &at_edge {
        assert!(o.len() == 2 && o[0] != o[1], "edge {e}: {o:?}");
    }
    strands.len()
}

#[test]
fn a_mixed_mesh_and_builtins_write_their_files() {
    let dir = scratch("mixed");
    let mesh = dir.0.join("mixed.obj");
    std::fs::write(&mesh, MIXED).unwrap();
    let out = dir.0.join("out");
    let o = metrosy(&["knot", s(&mesh), "--out", s(&out), "--size", "400x300", "--style", "ribbon"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: Value = serde_json::from_slice(&std::fs::read(out.join("knot.json")).unwrap()).unwrap();
    assert_eq!(json["faces"], 7);
    let n = check_weave(&json);
    assert_eq!(json["num_strands"].as_u64(), Some(n as u64));
    let obj = std::fs::read_to_string(out.join("knot.obj")).unwrap();
    assert_eq!(obj.lines().filter(|l| l.starts_with("g strand_")).count(), n);
    assert!(std::fs::read(out.join("knot.png")).unwrap().starts_with(b"\x89PNG"));
    assert!(std::fs::read_to_string(out.join("knot.svg")).unwrap().starts_with("<svg"));

    // A 6 × 4 torus grid: 2·gcd(6, 4) strands.
    let out = dir.0.join("torus");
    let o = metrosy(&["knot", "builtin:torus-6x4", "--out", s(&out), "--size", "400x200", "--walls", "none"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: Value = serde_json::from_slice(&std::fs::read(out.join("knot.json")).unwrap()).unwrap();
    assert_eq!(check_weave(&json), 4);

    // Rings around the cube's corners, one view magnified: still woven, one over one under.
    let out = dir.0.join("rings");
    let o = metrosy(&[
        "knot",
        "builtin:cube-3",
        "--out",
        s(&out),
        "--size",
        "300x300",
        "--walls",
        "rings-2",
        "--view",
        "1,1,1",
        "--front-only",
        "--zoom",
        "2",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rings: Value = serde_json::from_slice(&std::fs::read(out.join("knot.json")).unwrap()).unwrap();
    check_weave(&rings);
    assert!(rings["walls"].as_u64().unwrap() > 0);
    assert_eq!(rings["sizing"], "local");

    // A wall file on the plait: the listed edges are walls too.
    let walls = dir.0.join("walls.txt");
    std::fs::write(&walls, "# two walls\n1 5\n5 6\n").unwrap();
    let out = dir.0.join("walled");
    let o = metrosy(&["knot", s(&mesh), "--out", s(&out), "--size", "400x300", "--wall-file", s(&walls)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let walled: Value = serde_json::from_slice(&std::fs::read(out.join("knot.json")).unwrap()).unwrap();
    check_weave(&walled);
    let boundary = 10;
    assert_eq!(walled["walls"], boundary + 2);
}

#[test]
fn bad_knot_input_is_refused() {
    let dir = scratch("bad");
    let mesh = dir.0.join("mixed.obj");
    std::fs::write(&mesh, MIXED).unwrap();
    let not_an_edge = dir.0.join("bad_walls.txt");
    std::fs::write(&not_an_edge, "0 10\n").unwrap();
    let broken = dir.0.join("broken.obj");
    std::fs::write(&broken, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3\n").unwrap();
    let out = dir.0.join("out");
    for (args, says) in [
        (vec![s(&mesh), "--offset", "0.01"], "offset"),
        (vec![s(&mesh), "--walls", "none"], "boundary edges"),
        (vec![s(&mesh), "--walls", "every-0"], "wall rule"),
        (vec![s(&mesh), "--walls", "rings-0"], "wall rule"),
        (vec![s(&mesh), "--zoom", "0.5"], "zoom factor"),
        (vec![s(&mesh), "--front-only"], "--view"),
        (vec![s(&mesh), "--wall-file", s(&not_an_edge)], "not an edge"),
        (vec![s(&broken)], "edge 0–1"),
        (vec!["builtin:torus-2x9"], "unknown built-in"),
    ] {
        let mut all = vec!["knot"];
        all.extend(args.iter().copied());
        all.extend(["--out", s(&out)]);
        let o = metrosy(&all);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    assert!(!out.join("knot.json").exists());
}
