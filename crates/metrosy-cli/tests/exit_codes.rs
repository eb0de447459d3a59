//! The design's exit codes (issue "Exact means exact"): 0 exact, 3 when the prescribed sums hold
//! but a singularity is spread (or a forced place carries a cluster), and what `--refine` makes of
//! the same spec.

use serde_json::Value;
use std::process::Command;

/// A scratch folder removed when dropped.
struct Scratch(std::path::PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("metrosy-exit-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        Self(dir)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn a_spread_design_exits_3_and_says_how_to_make_it_exact() {
    let scratch = Scratch::new("spread");
    std::fs::create_dir_all(&scratch.0).unwrap();
    // One singularity carrying the whole χ = −2 of the built-in genus-2 surface as a cross field:
    // k = −8 at a vertex of valence 6, whose ring can show |k| ≤ 2.
    let spec = scratch.0.join("single.json");
    let mesh = metrosy::mesh::shapes::genus_surface(2, 3);
    let v = mesh.vertices().find(|&v| mesh.valence(v) == 6).unwrap();
    std::fs::write(&spec, format!(r#"{{"n": 4, "singularities": [{{"vertex": {}, "k": -8}}]}}"#, v.0)).unwrap();
    let out = scratch.0.join("out");
    let run = |extra: &[&str], dir: &std::path::Path| {
        Command::new(env!("CARGO_BIN_EXE_metrosy"))
            .args(["design", "builtin:genus2", "--spec", spec.to_str().unwrap(), "--out", dir.to_str().unwrap()])
            .args(extra)
            .output()
            .unwrap()
    };
    let o = run(&[], &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("not exact:") && err.contains("run with --refine"), "{err}");
    let report: Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["exact"], false);
    assert_eq!(report["status"], "spread");
    assert!(report["extra_singularities"].as_u64().unwrap() > 0);
    // Refined, the same spec is exact: the refined mesh and the face map are written.
    let refined = scratch.0.join("refined");
    let o = run(&["--refine"], &refined);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let report: Value = serde_json::from_str(&std::fs::read_to_string(refined.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["status"], "exact");
    let sings = std::fs::read_to_string(refined.join("singularities.sings")).unwrap();
    assert_eq!(sings.lines().nth(1).map(str::trim), Some(format!("{} -8", v.0).as_str()), "{sings}");
    let faces = metrosy::mesh::io::load(refined.join("mesh.obj")).unwrap().num_faces();
    let map: Value = serde_json::from_str(&std::fs::read_to_string(refined.join("refinement.json")).unwrap()).unwrap();
    assert_eq!(map["parent_face"].as_array().unwrap().len(), faces);
    assert!(faces > mesh.num_faces());
}
