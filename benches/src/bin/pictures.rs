//! What pictures cost: the whole `metrosy design` process (load, design, pictures, streamlines,
//! outputs) against load + design measured in this process, on the 20k-face amphora with the
//! peers' spec, at the default picture size. Writes the section between
//! `<!-- pictures:begin -->` and `<!-- pictures:end -->` of docs/BENCHMARKS.md (bench_report keeps
//! it). Run: `cargo build --release -p metrosy-cli && cargo run --release -p metrosy-benches --bin
//! pictures` (medians of 7, the process runs interleaved).

use metrosy_benches::{median_time, mesh_file};
use metrosy_rosy::{RosySpec, design, io};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const REPS: usize = 7;

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let bin = root.join("target/release/metrosy");
    assert!(bin.is_file(), "build the binary first: cargo build --release -p metrosy-cli");
    let Some(mesh_path) = mesh_file("amphora.obj") else {
        eprintln!("pictures: the shared meshes are not there; nothing measured");
        return;
    };
    let spec_path = mesh_path.parent().and_then(Path::parent).map(|p| p.join("peers/amphora.sings")).expect("peers");
    // In this process: what the command does before its pictures.
    let (load_design, d) = median_time(REPS, || {
        let mesh = metrosy_mesh::io::load(&mesh_path).expect("amphora loads");
        let sings = io::read_sings(&spec_path, Some(&mesh)).expect("the peers' spec");
        let spec = RosySpec::from(sings);
        let d = design(&mesh, &spec).expect("designs");
        (mesh.num_faces(), d.is_exact())
    });
    let (faces, exact) = d;
    let out = std::env::temp_dir().join(format!("metrosy-pictures-{}", std::process::id()));
    let run = |extra: &[&str], threads: Option<&str>| {
        let _ = std::fs::remove_dir_all(&out);
        let mut cmd = Command::new(&bin);
        cmd.args(["--quiet", "design"]).arg(&mesh_path).arg("--spec").arg(&spec_path).arg("--out").arg(&out);
        cmd.args(extra);
        if let Some(t) = threads {
            cmd.env("RAYON_NUM_THREADS", t);
        }
        let t = Instant::now();
        let status = cmd.status().expect("metrosy runs");
        assert!(status.success(), "metrosy design failed: {status}");
        t.elapsed().as_secs_f64()
    };
    let (mut bare, mut drawn, mut one) = (Vec::new(), Vec::new(), Vec::new());
    run(&[], None);
    for _ in 0..REPS {
        bare.push(run(&["--no-pictures"], None));
        drawn.push(run(&[], None));
        one.push(run(&[], Some("1")));
    }
    let _ = std::fs::remove_dir_all(&out);
    let (bare, drawn, one) = (median(bare), median(drawn), median(one));
    let mut md = String::from("<!-- pictures:begin -->\n## Pictures (`--bin pictures`)\n\n");
    let _ = writeln!(
        md,
        "`metrosy design` of amphora ({faces} faces, `shared/peers/amphora.sings`, exact: {exact}) at the default \
         picture size (1600×800, supersampling 2: field.png, field.svg, streamlines.obj), medians of {REPS} \
         interleaved runs on this 2-core machine; the baseline is load + design measured in one process.\n"
    );
    let _ = writeln!(md, "| run | median | ratio to load + design |\n|---|---|---|");
    let _ = writeln!(md, "| load + design (in process) | {:.0} ms | 1.00 |", load_design * 1e3);
    for (what, t) in [
        ("whole process, `--no-pictures`", bare),
        ("whole process with pictures", drawn),
        ("whole process with pictures, `RAYON_NUM_THREADS=1`", one),
    ] {
        let _ = writeln!(md, "| {what} | {:.0} ms | {:.2} |", t * 1e3, t / load_design);
    }
    let ratio = drawn / load_design;
    let _ = writeln!(
        md,
        "\nGoal (issue 18): whole process ≤ 1.5 × (load + design): {ratio:.2}, **{}**.\n<!-- pictures:end -->",
        if ratio <= 1.5 { "met" } else { "not met" }
    );
    metrosy_benches::write_section(&root.join("docs/BENCHMARKS.md"), "pictures", &md);
    print!("{md}");
}
