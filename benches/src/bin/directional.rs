//! metrosy's `design` beside Directional's index prescription (Crane, Desbrun, Schröder 2010) on
//! the peers' meshes and specs, in one run, interleaved (this machine's speed drifts between
//! processes): time, exactness by the test crate's own index count, and the Dirichlet energy by
//! the test crate's own formula. Writes the section between the `directional` markers of
//! docs/PEERS.md. A report tool, not a test.
//!
//! `cargo run --release -p metrosy-benches --bin directional -- [REPS] [MESH ...]`
//! (the binary from `../shared/peers`, or `METROSY_DIRECTIONAL`).

use metrosy_benches::{load_shared_mesh, machine};
use metrosy_mesh::SurfaceMesh;
use metrosy_mesh::nalgebra::Vector3;
use metrosy_rosy::design::FieldObjective;
use metrosy_rosy::io::read_sings;
use metrosy_rosy::{Design, DesignOptions, MetricSource, RosySpec, design_with};
use metrosy_tests::{count, energy, shared_file};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// Directional's run: its `tangent_bundle + prescription` milliseconds and its field's first
/// vector per face.
fn directional(binary: &Path, mesh: &Path, spec: &Path, out: &Path) -> (f64, Vec<Vector3<f64>>) {
    let run = Command::new(binary)
        .args([mesh.as_os_str(), spec.as_os_str(), out.as_os_str()])
        .arg("1")
        .output()
        .unwrap_or_else(|e| panic!("{}: {e}", binary.display()));
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).expect("one JSON object");
    let ms = json["median_ms"]["bundle_plus_prescription"].as_f64().expect("bundle_plus_prescription");
    let text = std::fs::read_to_string(out).expect("Directional wrote its field");
    let mut numbers = text.split_whitespace().map(|x| x.parse::<f64>().expect("a number"));
    let n = numbers.next().expect("N") as usize;
    let faces = numbers.next().expect("F") as usize;
    let all: Vec<f64> = numbers.collect();
    assert_eq!(all.len(), 3 * n * faces, "{}: not N·F vectors", out.display());
    let vectors = (0..faces).map(|f| Vector3::new(all[3 * n * f], all[3 * n * f + 1], all[3 * n * f + 2])).collect();
    (ms, vectors)
}

/// `(singularities beyond or short of the spec, counted independently)`.
fn off_spec(mesh: &SurfaceMesh, vectors: &[Vector3<f64>], spec: &RosySpec) -> usize {
    let mut got = count::singularities(mesh, vectors, spec.n);
    let mut want: Vec<_> = spec.singularities.iter().copied().filter(|s| s.1 != 0).collect();
    got.sort();
    want.sort();
    got.iter().filter(|s| !want.contains(s)).count() + want.iter().filter(|s| !got.contains(s)).count()
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

struct Row {
    name: String,
    faces: usize,
    theirs_ms: f64,
    ours_ms: f64,
    input_ms: f64,
    theirs_off: usize,
    ours_off: usize,
    theirs_e: f64,
    ours_e: f64,
    near_e: f64,
    input_e: f64,
    /// Where the default design is not exact: with refinement, (off, faces, ms).
    refined: Option<(usize, usize, f64)>,
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let reps: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(10);
    let names: Vec<String> = match args
        .iter()
        .skip(usize::from(args.first().is_some_and(|a| a.parse::<usize>().is_ok())))
        .cloned()
        .collect::<Vec<_>>()
    {
        v if v.is_empty() => ["bimba_1k", "fertility_9k", "amphora", "venus_100k", "botijo"].map(String::from).to_vec(),
        v => v,
    };
    let binary = std::env::var_os("METROSY_DIRECTIONAL")
        .map(PathBuf::from)
        .or_else(|| shared_file("peers/directional_prescription"))
        .expect("the Directional binary (../shared/peers or METROSY_DIRECTIONAL)");
    let scratch = std::env::temp_dir().join(format!("metrosy-directional-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).expect("scratch folder");
    let mut rows = Vec::new();
    for name in &names {
        let (Some(mesh), Some(spec_path)) =
            (load_shared_mesh(&format!("{name}.obj")), shared_file(&format!("peers/{name}.sings")))
        else {
            eprintln!("{name}: mesh or spec missing; skipped");
            continue;
        };
        let mesh_path = metrosy_benches::mesh_file(&format!("{name}.obj")).expect("mesh file");
        let sings = read_sings(&spec_path, Some(&mesh)).expect("peers spec reads");
        let spec = RosySpec::new(sings.n, sings.singularities.clone());
        let input = spec.clone().with_source(MetricSource::Input);
        let out = scratch.join(format!("{name}.rawfield"));
        let run = |spec: &RosySpec, options: &DesignOptions| -> (f64, Design) {
            let t = Instant::now();
            let d = design_with(&mesh, spec, options, |_| {}).expect("design");
            (t.elapsed().as_secs_f64() * 1e3, d)
        };
        let defaults = DesignOptions::default();
        let (mut theirs, mut ours, mut fast) = (Vec::new(), Vec::new(), Vec::new());
        let (mut their_field, mut our_design, mut input_design) = (Vec::new(), None, None);
        for _ in 0..reps.max(1) {
            let (ms, field) = directional(&binary, &mesh_path, &spec_path, &out);
            theirs.push(ms);
            their_field = field;
            let (ms, d) = run(&spec, &defaults);
            ours.push(ms);
            our_design = Some(d);
            let (ms, d) = run(&input, &defaults);
            fast.push(ms);
            input_design = Some(d);
        }
        let (ours_d, input_d) = (our_design.expect("ran"), input_design.expect("ran"));
        let near = run(&spec, &defaults.clone().with_objective(FieldObjective::NearSource)).1;
        let ours_off = off_spec(&mesh, &ours_d.field.vectors(&mesh).expect("field fits"), &spec);
        let refined = (ours_off > 0).then(|| {
            let (ms, d) = run(&spec, &defaults.clone().with_refine(true));
            let on = d.refinement.as_ref().map_or(&mesh, |r| r.mesh());
            (off_spec(on, &d.field.vectors(on).expect("field fits"), &spec), on.num_faces(), ms)
        });
        let vectors = |d: &Design| d.field.vectors(&mesh).expect("field fits");
        let e = |v: &[Vector3<f64>]| energy::dirichlet_energy(&mesh, v, spec.n);
        let row = Row {
            name: name.clone(),
            faces: mesh.num_faces(),
            theirs_ms: median(theirs),
            ours_ms: median(ours),
            input_ms: median(fast),
            theirs_off: off_spec(&mesh, &their_field, &spec),
            ours_off,
            theirs_e: e(&their_field),
            ours_e: e(&vectors(&ours_d)),
            near_e: e(&vectors(&near)),
            input_e: e(&vectors(&input_d)),
            refined,
        };
        eprintln!(
            "{name}: Directional {:.1} ms, design {:.1} ms, input route {:.1} ms; E {:.1} / {:.1}",
            row.theirs_ms, row.ours_ms, row.input_ms, row.theirs_e, row.ours_e
        );
        rows.push(row);
    }
    let _ = std::fs::remove_dir_all(&scratch);
    write_section(&rows, reps, &names);
}

fn exact(off: usize) -> String {
    if off == 0 { "yes".into() } else { format!("no ({off} off)") }
}

fn write_section(rows: &[Row], reps: usize, names: &[String]) {
    let (cpu, cores) = machine();
    let mut md = vec![
        "<!-- directional:begin -->".to_string(),
        "## Beside Directional: index prescription".to_string(),
        String::new(),
        format!(
            "Generated by `cargo run --release -p metrosy-benches --bin directional -- {reps} {}` \
             (`benches/src/bin/directional.rs`), one run on {cpu} ({cores} cores), one thread each, medians of \
             {reps}, Directional and metrosy interleaved. Directional: `../shared/peers/directional_prescription` \
             (its README), `tangent_bundle + prescription`; metrosy: `metrosy_rosy::design_with` as a downstream \
             crate calls it (default options: the flat cone metric, the smoothest exact field), and the input-metric \
             route (`MetricSource::Input`). Exact: the test crate's own index count (`metrosy_tests::count`) equals \
             the spec vertex by vertex. E: the face-based Dirichlet energy `Σ w_e δ_e²`, `w_e = |e|²/(A_f + A_g)`, \
             by the test crate's own formula (`metrosy_tests::energy`).",
            names.join(" ")
        ),
        String::new(),
        "| mesh | faces | Directional, ms | `design`, ms | ratio | input route, ms | ratio | Directional exact? | metrosy exact? |".to_string(),
        "|---|---|---|---|---|---|---|---|---|".to_string(),
    ];
    for r in rows {
        md.push(format!(
            "| {} | {} | {:.1} | {:.1} | {:.2} | {:.1} | {:.2} | {} | {} |",
            r.name,
            r.faces,
            r.theirs_ms,
            r.ours_ms,
            r.ours_ms / r.theirs_ms,
            r.input_ms,
            r.input_ms / r.theirs_ms,
            exact(r.theirs_off),
            exact(r.ours_off)
        ));
    }
    for r in rows {
        if let Some((off, faces, ms)) = r.refined {
            md.push(String::new());
            md.push(format!(
                "{}: not exact by default (forced vertices, DESIGN §3.4a); with `DesignOptions::with_refine(true)`: \
                 {} on {faces} faces, {ms:.1} ms (one run).",
                r.name,
                if off == 0 { "exact".to_string() } else { format!("still {off} off") }
            ));
        }
    }
    md.push(String::new());
    md.push("| mesh | Directional E | metrosy default E | ratio | near source E | input route E |".to_string());
    md.push("|---|---|---|---|---|---|".to_string());
    for r in rows {
        md.push(format!(
            "| {} | {:.1}{} | {:.1} | {:.3} | {:.1} | {:.1} |",
            r.name,
            r.theirs_e,
            if r.theirs_off == 0 { "" } else { " (not exact)" },
            r.ours_e,
            r.ours_e / r.theirs_e,
            r.near_e,
            r.input_e
        ));
    }
    md.push("<!-- directional:end -->".to_string());
    let section = md.join("\n");
    metrosy_benches::write_section(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/PEERS.md"),
        "directional",
        &section,
    );
    println!("{section}");
}
