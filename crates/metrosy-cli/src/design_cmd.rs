//! `metrosy design`: a field with the spec's topology, its report and pictures.

use crate::metric_cmd::{IterationJson, TriangulationJson};
use crate::outputs::{self, Outputs};
use crate::picture::{self, FieldLayer, PictureArgs};
use crate::progress::Progress;
use crate::{CliError, demo, input, spec};
use metrosy::mesh::{SurfaceMesh, VertexId};
use metrosy::rosy::{
    AlignmentReport, Comparison, Design, DesignOptions, DesignStatus, ForcedVertex, LoopKind, MetricSource,
    RefineRound, RosySpec, Timings, TopologyReport, design_with, io,
};
use metrosy_render::Image;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `metrosy design`.
#[derive(clap::Args)]
pub(crate) struct DesignArgs {
    /// The mesh (OBJ, OFF, PLY or builtin:NAME); without it, the built-in demo mesh and spec.
    mesh: Option<String>,
    /// The spec: Directional `.sings` (`N count`, then `vertex k` lines: index k/N) or a JSON
    /// spec {"n", "singularities": [{"vertex", "k"}], "loops": [{"faces" | "vertices",
    /// "turning"}], "base": {"face", "direction"}, "metric": "flat_cone" | "ricci_flow" | "linear_scaling" |
    /// "input", "align_boundary": true | false}.
    #[arg(long)]
    spec: Option<PathBuf>,
    /// Align the field with the boundary (as `"align_boundary": true` in a JSON spec).
    #[arg(long)]
    align_boundary: bool,
    /// Refine the mesh where a vertex or a region cannot carry the spec, so that the field is
    /// exact vertex by vertex (as `"refine": true` in a JSON spec). The field then lives on the
    /// refined mesh, written as mesh.obj (the input's vertices first, with their ids), with
    /// refinement.json giving the input face of every face.
    #[arg(long)]
    refine: bool,
    /// Output folder (created): field.rawfield, singularities.sings, report.json, field.png,
    /// field.svg, streamlines.obj. A folder of an earlier design is replaced whole (its
    /// `edited/` too), once the new design has succeeded; a folder holding anything else is
    /// refused before the design starts.
    #[arg(long)]
    out: PathBuf,
    /// Print the report JSON to stdout.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    picture: PictureArgs,
    /// Also write a pen-and-ink hatching of the field (hatch.svg, hatch.png, hatch.json) as
    /// `metrosy hatch` makes it, with the same views.
    #[arg(long)]
    hatch: bool,
    #[command(flatten)]
    hatch_style: crate::hatch_cmd::HatchStyle,
}

/// A spread singularity in the report.
#[derive(Serialize)]
struct SpreadJson {
    vertex: u32,
    k: i32,
    rings: usize,
    /// The ball's vertices and the k given to each.
    distribution: Vec<(u32, i32)>,
    measured: i32,
}

/// A designed loop in the report.
#[derive(Serialize)]
struct LoopJson {
    kind: LoopKind,
    faces: Vec<u32>,
    target: i64,
    measured: Option<i64>,
    holonomy_source: f64,
    holonomy_input: f64,
}

#[derive(Serialize)]
struct MetricJson {
    method: String,
    max_residual: f64,
    /// How the solve ended: `Tolerance`, `RoundOff` (stalled within the round-off bound) or
    /// `Stalled` (stalled above it but at most 1e-8).
    convergence: String,
    /// The round-off bound of the residual.
    round_off: f64,
    iterations: usize,
    #[serde(flatten)]
    triangulation: TriangulationJson,
    history: Vec<IterationJson>,
}

#[derive(Serialize)]
struct Moved {
    max: f64,
    mean: f64,
}

/// `report.json`.
#[derive(Serialize)]
pub(crate) struct DesignReport<'a> {
    mesh: &'a str,
    vertices: usize,
    faces: usize,
    n: u32,
    exact: bool,
    /// `exact`, `spread` or `forced` (prescribed sums honoured, with reported clusters), or
    /// `not_exact`.
    status: DesignStatus,
    /// Singularities beyond the prescribed ones, inside the reported clusters.
    extra_singularities: usize,
    /// Why not exact, if not.
    problems: Vec<String>,
    prescribed: Vec<(u32, i32)>,
    topology: &'a TopologyReport,
    comparison: &'a Comparison,
    spread: Vec<SpreadJson>,
    loops: Vec<LoopJson>,
    source: MetricSource,
    fallback: Option<&'a str>,
    max_omega: f64,
    moved: Moved,
    rounds: usize,
    forced: &'a [ForcedVertex],
    #[serde(skip_serializing_if = "Option::is_none")]
    alignment: Option<&'a AlignmentReport>,
    metric: Option<MetricJson>,
    timings: &'a Timings,
    streamlines: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    refinement: Option<RefinementJson<'a>>,
}

/// The refinement, in `report.json`: what was refined and why (the face map is in
/// `refinement.json`).
#[derive(Serialize)]
struct RefinementJson<'a> {
    input_vertices: usize,
    input_faces: usize,
    vertices: usize,
    faces: usize,
    rounds: &'a [RefineRound],
}

/// `refinement.json`: the input face of every face of the refined mesh.
#[derive(Serialize)]
struct FaceMapJson {
    input_vertices: usize,
    input_faces: usize,
    parent_face: Vec<u32>,
}

/// Why a design is not exact, one sentence per problem.
pub(crate) fn problems(d: &Design) -> Vec<String> {
    let mut out = Vec::new();
    let c = &d.comparison;
    let list = |v: &[(VertexId, i32)]| {
        v.iter().take(6).map(|(v, k)| format!("v{} (k={k})", v.0)).collect::<Vec<_>>().join(", ")
    };
    if !c.excess.is_empty() {
        out.push(format!("{} unwanted singularities: {}", c.excess.len(), list(&c.excess)));
    }
    if !c.missing.is_empty() {
        out.push(format!("{} prescribed singularities missing: {}", c.missing.len(), list(&c.missing)));
    }
    for &(v, want, got) in c.wrong.iter().take(6) {
        out.push(format!("v{v} has k = {got} instead of {want}"));
    }
    if !c.duplicates.is_empty() {
        out.push(format!("vertices listed twice in the spec: {:?}", c.duplicates));
    }
    for s in d.spread.iter().filter(|s| s.measured != s.ball.k) {
        out.push(format!(
            "the singularity k = {} at {} spread over {} rings sums to {} there",
            s.ball.k, s.ball.vertex, s.ball.rings, s.measured
        ));
    }
    for l in d.loops.iter().filter(|l| l.measured != Some(l.target)) {
        out.push(format!("a {} loop turns {:?} instead of {}", l.kind, l.measured, l.target));
    }
    if let Some(a) = d.alignment.as_ref().filter(|a| !a.is_aligned()) {
        out.push(format!("the field is {:.2e} rad off the boundary on some of its {} faces", a.max_error, a.faces));
    }
    if d.status() != DesignStatus::Exact && !d.forced.is_empty() {
        out.push(format!(
            "{} vertices cannot carry their angle defect without a singularity (forced): {}",
            d.forced.len(),
            d.forced.iter().take(6).map(|f| format!("v{}", f.vertex)).collect::<Vec<_>>().join(", ")
        ));
    }
    out
}

/// Everything a design writes, in memory; and the picture.
pub(crate) struct Rendered {
    pub outputs: Outputs,
    pub image: Image,
    pub report_json: String,
    pub status: DesignStatus,
    pub problems: Vec<String>,
}

/// The output files of a finished design on `input` (the field lives on the refined mesh when
/// the design refined).
pub(crate) fn render_design(
    name: &str,
    input: &SurfaceMesh,
    spec: &RosySpec,
    d: &Design,
    args: &PictureArgs,
) -> Result<Rendered, CliError> {
    let mesh = d.refinement.as_ref().map_or(input, |r| r.mesh());
    let singularities: Vec<(VertexId, i32)> = d.report.singularities.iter().map(|s| (s.vertex, s.k)).collect();
    let layer = FieldLayer {
        field: &d.field,
        singularities: singularities.clone(),
        loops: d.loops.iter().map(|l| &l.dual_loop).collect(),
    };
    let (scene, streamlines) = picture::scene(mesh, Some(&layer), args)?;
    let (image, png) = picture::png(&scene, args)?;
    let svg = picture::svg(&scene, args)?;
    let problems = problems(d);
    let status = d.status();
    let report = DesignReport {
        status,
        extra_singularities: d.extra_singularities(),
        refinement: d.refinement.as_ref().map(|r| RefinementJson {
            input_vertices: input.num_vertices(),
            input_faces: input.num_faces(),
            vertices: mesh.num_vertices(),
            faces: mesh.num_faces(),
            rounds: &r.rounds,
        }),
        mesh: name,
        vertices: mesh.num_vertices(),
        faces: mesh.num_faces(),
        n: spec.n,
        exact: status == DesignStatus::Exact,
        problems: problems.clone(),
        prescribed: spec.singularities.iter().map(|(v, k)| (v.0, *k)).collect(),
        topology: &d.report,
        comparison: &d.comparison,
        spread: d
            .spread
            .iter()
            .map(|s| SpreadJson {
                vertex: s.ball.vertex.0,
                k: s.ball.k,
                rings: s.ball.rings,
                distribution: s.ball.distribution.iter().map(|&(v, k)| (v.0, k)).collect(),
                measured: s.measured,
            })
            .collect(),
        loops: d
            .loops
            .iter()
            .map(|l| LoopJson {
                kind: l.kind,
                faces: l.dual_loop.faces().map(|f| f.0).collect(),
                target: l.target,
                measured: l.measured,
                holonomy_source: l.holonomy_source,
                holonomy_input: l.holonomy_input,
            })
            .collect(),
        source: d.source,
        fallback: d.fallback.as_deref(),
        max_omega: d.max_omega,
        moved: Moved { max: d.moved.0, mean: d.moved.1 },
        rounds: d.rounds,
        forced: &d.forced,
        alignment: d.alignment.as_ref(),
        metric: d.metric.as_ref().map(|m| MetricJson {
            method: format!("{:?}", m.method),
            convergence: format!("{:?}", m.convergence),
            round_off: m.round_off,
            max_residual: m.max_residual,
            iterations: m.iterations,
            triangulation: TriangulationJson::from(m),
            history: m.history.iter().map(IterationJson::from).collect(),
        }),
        timings: &d.timings,
        streamlines: streamlines.len(),
    };
    let report_json = serde_json::to_string_pretty(&report)? + "\n";
    let rawfield =
        io::format_rawfield(&d.field, mesh).map_err(|e| CliError::input(format!("cannot write the field: {e}")))?;
    let mut outputs = Outputs::default();
    outputs.add("field.rawfield", rawfield);
    outputs.add("singularities.sings", io::format_sings(d.field.n(), &singularities));
    outputs.add("report.json", report_json.clone());
    outputs.add("field.png", png);
    outputs.add("field.svg", svg);
    outputs.add("streamlines.obj", picture::streamlines_obj(&streamlines));
    if let Some(r) = &d.refinement {
        let mut obj = Vec::new();
        metrosy::mesh::io::write_obj(&mut obj, mesh.positions().as_slice(), &mesh.triangles())
            .map_err(|e| CliError::input(format!("cannot write the refined mesh: {e}")))?;
        outputs.add("mesh.obj", obj);
        let map = FaceMapJson {
            input_vertices: input.num_vertices(),
            input_faces: input.num_faces(),
            parent_face: r.refinement.parent.iter().map(|(_, p)| p.0).collect(),
        };
        outputs.add("refinement.json", serde_json::to_string(&map)? + "\n");
    }
    Ok(Rendered { outputs, image, report_json, status, problems })
}

/// Runs the design with progress on stderr, refining where needed if `refine`.
pub(crate) fn run_design(mesh: &SurfaceMesh, spec: &RosySpec, refine: bool, quiet: bool) -> Result<Design, CliError> {
    let mut progress = Progress::new(quiet);
    let options = DesignOptions::default().with_refine(refine);
    design_with(mesh, spec, &options, |m| progress.note(m))
        .map_err(|e| CliError::input(format!("the design failed: {e}{}", spec::design_hint(mesh, &e))))
}

/// Prints the summary of a finished design on stderr.
pub(crate) fn summary(label: &str, d: &Design, r: &Rendered, dir: &Path, quiet: bool) {
    if let (Some(refined), false) = (&d.refinement, quiet) {
        eprintln!(
            "{label}: refined in {} rounds to {} faces (mesh.obj; refinement.json maps faces to input faces)",
            refined.rounds.len(),
            refined.mesh().num_faces()
        );
    }
    if matches!(r.status, DesignStatus::Spread | DesignStatus::Forced) {
        let again = if d.refinement.is_some() { "" } else { "; run with --refine to make it exact" };
        eprintln!(
            "{label}: not exact: {} clusters ({} extra singularities){again}. The prescribed sums hold in each \
             cluster (report.json lists them); outputs in {}.",
            d.spread.len(),
            d.extra_singularities(),
            dir.display()
        );
    } else if r.status == DesignStatus::Exact {
        if !quiet {
            eprintln!(
                "{label}: exact: {}, {}, source {:?}; written to {}",
                plural(d.report.singularities.len(), "singularity", "singularities"),
                plural(d.loops.len(), "loop", "loops"),
                d.source,
                dir.display()
            );
        }
    } else {
        eprintln!(
            "{label}: the field's topology is not the prescribed one: {}. The outputs in {} show the field as it is.",
            r.problems.join("; "),
            dir.display()
        );
    }
    if let (Some(reason), false) = (&d.fallback, quiet) {
        eprintln!("{label}: note: {reason}");
    }
    if !quiet {
        const SHOWN: usize = 4;
        for f in d.forced.iter().take(SHOWN) {
            let what = if f.k == 0 && f.group.is_empty() { "a zero-sum cluster there" } else { "spread there" };
            eprintln!(
                "{label}: note: forced at vertex {} (turning {:.3} ≥ {:.3} its edges can carry; {what}): {}",
                f.vertex, f.demand, f.capacity, f.fix
            );
        }
        if d.forced.len() > SHOWN {
            eprintln!(
                "{label}: note: … and {} more forced places (report.json lists them all)",
                d.forced.len() - SHOWN
            );
        }
    }
}

pub(crate) fn run(args: &DesignArgs, quiet: bool) -> Result<ExitCode, CliError> {
    let (name, mesh, spec) = match (&args.mesh, &args.spec) {
        (Some(m), Some(s)) => {
            let (name, mesh) = input::load_mesh(m)?;
            let spec = spec::read_with_refine(s, &mesh)?;
            (name, mesh, spec)
        }
        (Some(_), None) => return Err(CliError::input("give the spec with --spec SPEC (.sings or .json)")),
        (None, None) => {
            let mesh = demo::mesh();
            let spec = demo::eight_spec(&mesh);
            (demo::MESH_NAME.to_string(), mesh, (spec, false))
        }
        (None, Some(_)) => {
            return Err(CliError::input("--spec needs a mesh: metrosy design MESH --spec SPEC --out DIR"));
        }
    };
    let (mut spec, refine) = spec;
    spec.align_boundary |= args.align_boundary;
    // Refused before the design rather than after it.
    outputs::DESIGN_FOLDER.check(&args.out)?;
    let d = run_design(&mesh, &spec, refine || args.refine, quiet)?;
    let mut r = render_design(&name, &mesh, &spec, &d, &args.picture)?;
    if args.hatch {
        let on = d.refinement.as_ref().map_or(&mesh, |r| r.mesh());
        let line = crate::hatch_cmd::hatch_files(on, &d.field, &args.hatch_style, &args.picture, None, &mut r.outputs)?;
        if !quiet {
            eprintln!("design: hatched: {line}");
        }
    }
    r.outputs.replace(&args.out, &outputs::DESIGN_FOLDER)?;
    if args.json {
        print!("{}", r.report_json);
    }
    summary("design", &d, &r, &args.out, quiet);
    Ok(exit_code(r.status))
}

/// `count` and the noun in the right number.
fn plural(count: usize, one: &str, many: &str) -> String {
    format!("{count} {}", if count == 1 { one } else { many })
}

/// The exit code of a design: 0 exact, 3 prescribed sums honoured with reported clusters
/// (spread or forced), 1 any other topology.
pub(crate) fn exit_code(status: DesignStatus) -> ExitCode {
    match status {
        DesignStatus::Exact => ExitCode::SUCCESS,
        DesignStatus::Spread | DesignStatus::Forced => ExitCode::from(3),
        DesignStatus::NotExact => ExitCode::from(1),
    }
}
