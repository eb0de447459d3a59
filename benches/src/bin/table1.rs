//! The paper's Table 1 redone: per model, the paper's times (Core2Duo 2 GHz, 2008) for the flat
//! metric, the rotational compensation and an edit, beside ours from this run, and the ratio.
//! Writes `docs/TABLE1.md`. A report tool, not a test.
//!
//! `cargo run --release -p metrosy-benches --bin table1`

use metrosy_benches::{median_time, meshes_dir, spread_out};
use metrosy_mesh::{FaceId, SurfaceMesh, io, shapes};
use metrosy_metric::Triangulation;
use metrosy_rosy::editor::EditorOptions;
use metrosy_rosy::{Design, Editor, MetricView, RosySpec, design};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// One row: the paper's model, ours, and the singularity indices k (index k/4) we prescribe.
struct Row {
    paper: &'static str,
    /// F, g, s, metric (s), compensation (s), edit (s); `None` where the paper has no such model.
    paper_row: Option<(u32, u32, u32, f64, f64, Option<f64>)>,
    file: &'static str,
    subdivisions: usize,
    ks: &'static [i32],
}

const ROWS: [Row; 6] = [
    Row {
        paper: "kitten",
        paper_row: Some((19350, 1, 0, 100.0, 0.078, Some(0.410))),
        file: "rocker_arm_1250.obj",
        subdivisions: 2,
        ks: &[],
    },
    Row {
        paper: "amphora",
        paper_row: Some((20078, 2, 1, 169.0, 0.266, Some(0.452))),
        file: "amphora.obj",
        subdivisions: 0,
        ks: &[-8],
    },
    Row {
        paper: "venus",
        paper_row: Some((20308, 0, 5, 126.0, 0.087, Some(0.453))),
        file: "venus_100k.obj",
        subdivisions: 0,
        ks: &[2, 2, 2, 1, 1],
    },
    Row {
        paper: "bimba",
        paper_row: Some((22412, 0, 6, 67.0, 0.098, Some(0.522))),
        file: "bimba_1k.obj",
        subdivisions: 2,
        ks: &[2, 2, 1, 1, 1, 1],
    },
    Row {
        paper: "3holes",
        paper_row: Some((3514, 3, 4, 4.0, 0.157, None)),
        file: "genus3_3572.obj",
        subdivisions: 0,
        ks: &[-4, -4, -4, -4],
    },
    Row { paper: "— (fertility)", paper_row: None, file: "fertility_9k.obj", subdivisions: 0, ks: &[-4; 6] },
];

fn secs(t: f64) -> String {
    if t >= 1.0 { format!("{t:.2}") } else { format!("{t:.3}") }
}

/// Median over `reps` designs of each stage's time, with the last design.
fn timed_design(mesh: &SurfaceMesh, spec: &RosySpec, reps: usize) -> ([f64; 5], Design) {
    let mut runs: Vec<[f64; 5]> = Vec::new();
    let mut last = None;
    for _ in 0..reps {
        let t = Instant::now();
        let d = design(mesh, spec).expect("design");
        let total = t.elapsed().as_secs_f64();
        let s = &d.timings;
        runs.push([s.metric, s.basis, s.compensation, s.field, total]);
        last = Some(d);
    }
    let median = std::array::from_fn(|i| {
        let mut col: Vec<f64> = runs.iter().map(|r| r[i]).collect();
        col.sort_by(f64::total_cmp);
        col[col.len() / 2]
    });
    (median, last.expect("one run at least"))
}

/// Median seconds of adding or removing one orientation constraint (refactorization, solve and
/// the edited field with its topology check), with five constraints already in place.
fn edit_time(mesh: &SurfaceMesh, d: &Design) -> f64 {
    let metric = MetricView::of_embedding(mesh).expect("valid triangles");
    let mut editor =
        Editor::new(mesh, d.field.clone(), metric.connection(), &EditorOptions::default()).expect("editor");
    let nf = mesh.num_faces();
    for i in 0..5 {
        editor.set_orientation_angle(FaceId((i * nf / 5) as u32), i as f64).expect("constraint");
    }
    editor.field().expect("edited field");
    let extra = FaceId((nf / 2 + 7) as u32);
    median_time(9, || {
        if !editor.remove_orientation(extra).expect("face exists") {
            editor.set_orientation_angle(extra, 0.3).expect("constraint");
        }
        editor.field().expect("edited field")
    })
    .0
}

/// The source of a design's metric, with the flips and folded faces of its triangulation.
fn our_metric(d: &Design) -> String {
    match (&d.metric, &d.fallback) {
        (_, Some(reason)) => format!("input metric, fully compensated ({reason})"),
        (Some(m), None) => match m.triangulation {
            Triangulation::IntrinsicDelaunay { flips } => {
                format!(
                    "{:?}, {} Newton steps, {flips} flips, {} folded faces",
                    m.method,
                    m.iterations,
                    m.folded_faces.len()
                )
            }
            _ => format!("{:?}, {} Newton steps, input triangulation", m.method, m.iterations),
        },
        (None, None) => format!("{:?}", d.source),
    }
}

fn main() {
    // meshes_dir has said why when it is absent.
    let Some(dir) = meshes_dir() else { std::process::exit(2) };
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let started = Instant::now();
    let mut table = String::new();
    let mut notes = String::new();
    for row in &ROWS {
        let mut mesh = io::load(dir.join(row.file)).expect("mesh loads");
        for _ in 0..row.subdivisions {
            mesh = shapes::subdivide(&mesh);
        }
        let places = spread_out(&mesh, row.ks.len().max(1));
        let sings: Vec<_> = places.into_iter().zip(row.ks.iter().copied()).collect();
        let spec = RosySpec::new(4, sings);
        let reps = if mesh.num_faces() > 50_000 { 1 } else { 3 };
        let (t, d) = timed_design(&mesh, &spec, reps);
        let edit = edit_time(&mesh, &d);
        let ours_name = if row.subdivisions > 0 {
            format!("{} ×{} subdivided", row.file.trim_end_matches(".obj"), row.subdivisions)
        } else {
            row.file.trim_end_matches(".obj").to_string()
        };
        let genus = (2 - mesh.euler_characteristic()) / 2;
        let ratio = |ours: f64, theirs: f64| format!("{:.4}", ours / theirs);
        let (pf, pg, ps, pm, pc, pe) = match row.paper_row {
            Some((f, g, s, m, c, e)) => {
                (f.to_string(), g.to_string(), s.to_string(), secs(m), secs(c), e.map_or("—".into(), secs))
            }
            None => ("—".into(), "—".into(), "—".into(), "—".into(), "—".into(), "—".into()),
        };
        let (rm, rc, re) = match row.paper_row {
            Some((_, _, _, m, c, e)) => (ratio(t[0], m), ratio(t[2], c), e.map_or("—".into(), |e| ratio(edit, e))),
            None => ("—".into(), "—".into(), "—".into()),
        };
        let _ = writeln!(
            table,
            "| {} | {pf} | {pg} | {ps} | {ours_name} | {} | {genus} | {} | {pm} | {} | {rm} | {pc} | {} | {rc} | {pe} | {} | {re} | {} | {} | {} |",
            row.paper,
            mesh.num_faces(),
            row.ks.len(),
            secs(t[0]),
            secs(t[2]),
            secs(edit),
            secs(t[4]),
            if d.is_exact() { "yes" } else { "no" },
            our_metric(&d),
        );
        let _ = writeln!(
            notes,
            "- {ours_name}: k = {:?} (index k/4); source {:?}{}; stages metric {} s, basis {} s, compensation {} s, field {} s; median of {reps} design(s)",
            row.ks,
            d.source,
            d.fallback.as_ref().map(|f| format!(" (fallback: {f})")).unwrap_or_default(),
            secs(t[0]),
            secs(t[1]),
            secs(t[2]),
            secs(t[3]),
        );
        eprintln!("{} done ({:.0} s)", row.file, started.elapsed().as_secs_f64());
    }
    let (cpu, cores) = metrosy_benches::machine();
    let date = metrosy_benches::utc_now();
    let mut md = String::from("# The paper's Table 1, redone\n\n");
    let _ = writeln!(
        md,
        "Generated by `benches/src/bin/table1.rs`; our numbers come from one run. The paper's columns are copied from \
         Lai et al. 2008, Table 1 (C++ on an Intel Core2Duo 2 GHz laptop with 2 GB): \"Metric\" is the flat cone \
         metric, \"Comp.\" the rotational compensation, \"Edit\" the feedback to one edit. Ours: the metric and \
         compensation stages of `metrosy_rosy::design` (its `Timings`), and for an edit the median time of adding or \
         removing one orientation constraint in `metrosy_rosy::Editor` (numeric refactorization, solve, the edited \
         field and its topology check) with five constraints in place. Ratio = ours / paper's: different machines \
         17 years apart, and not the same meshes (the paper's models are not public; ours are the shared meshes, \
         subdivided to the paper's size where they are smaller, and venus is 5× the paper's size). The \
         column \"our metric\" says how the flat cone metric was reached: vertex scaling (Newton) on an intrinsic \
         Delaunay triangulation that many Ptolemy flips away from the input, carried back to the input faces (the \
         paper's solver keeps the input triangulation, on which several of these cone specs have no solution).\n"
    );
    let _ = writeln!(
        md,
        "- machine: {cpu}, {} cores, shared with other work\n- date: {date}\n- command: `cargo run --release -p metrosy-benches --bin table1` ({:.0} s in all)\n",
        cores,
        started.elapsed().as_secs_f64()
    );
    md.push_str(
        "| paper's model | F | g | s | our mesh | F | g | s | Metric (s), paper | ours | ratio | Comp. (s), paper | ours | ratio | Edit (s), paper | ours | ratio | our whole design (s) | exact | our metric |\n",
    );
    md.push_str(&format!("|{}\n", "---|".repeat(20)));
    md.push_str(&table);
    md.push_str("\nPer row:\n\n");
    md.push_str(&notes);
    md.push_str(
        "\nThe kitten is not public: the stand-in is another genus-1 mesh of the same size. The paper has no fertility \
         row (its genus-3 \"3holes\" is matched by genus3_3572); fertility is timed for the genus-4 case.\n",
    );
    std::fs::write(root.join("docs/TABLE1.md"), md).expect("docs/TABLE1.md written");
}
