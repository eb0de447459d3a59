//! `metrosy remesh`: a quad or triangle mesh whose only irregular vertices are the spec's cones
//! (Theorem 3.5), with its parametrization, a report and a picture. Without a spec the cones are
//! placed automatically (`metrosy::rosy::cones`, low distortion by default) at the lattice's order
//! and written as `spec.sings`.

use crate::design_cmd::ConeArg;
use crate::{CliError, input, outputs::Outputs, spec};
use metrosy::mesh::SurfaceMesh;
use metrosy::mesh::nalgebra::Point3;
use metrosy::remesh::compensation::Pull;
use metrosy::remesh::cone_shift::{ConeShift, ShiftOptions, shift_cones};
use metrosy::remesh::quantize::Quantization;
use metrosy::remesh::{Lattice, LoopTurning, RemeshError, RemeshOptions, Size, output, remesh_with_loops};
use metrosy::rosy::cones::{AutoCones, ConeOptions, ConeStrategy, auto_cones};
use metrosy::rosy::io::format_sings;
use metrosy_render::{Marker, Polyline, RenderOptions, Rgba, Scene, Views, render};
use std::collections::HashSet;
use std::path::PathBuf;
use std::process::ExitCode;

/// `--max-log-scale` when not given, tried in turn while the quantization folds: chosen by
/// measurement at 5000 quads (docs/REMESH.md, automatic cones). With the cones' least-squares
/// rounding, 0.4 gives the smallest Hausdorff distance of 0.3–0.5 on amphora, fertility_9k and
/// botijo together (0.0090 / 0.0058 / 0.0103 against 0.0110 / 0.0070 / 0.0120 at 0.5; at 0.3
/// 0.0130 / 0.0059 / 0.0082, one run each; bimba_1k is worse at 0.4, 0.0248 against 0.0121);
/// before it, 0.5 brought fertility_9k from 0.0229 (at 1) to 0.0078, and botijo folded there.
const DEFAULT_MAX_LOG_SCALES: [f64; 4] = [0.4, 0.5, 0.8, 1.0];
/// `--isometric` when not given.
const DEFAULT_ISOMETRIC: f64 = 1.0;
/// Stiffening rounds of a try that is not the last (the successes measured needed at most 5).
const EARLY_STIFFENING: usize = 5;

/// The lattice of `--lattice`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub(crate) enum LatticeArg {
    /// Square lattice: quads, cones of curvature kπ/2 (a `.sings` with N = 4).
    Quad,
    /// Triangular lattice: triangles, cones of curvature kπ/3 (a `.sings` with N = 6).
    Triangle,
}

/// The quantization of `--quantization`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub(crate) enum QuantizationArg {
    /// QGP for quads with cones, greedy otherwise (triangles, no cones).
    Auto,
    /// Greedy rounding with re-solves (mixed-integer quadrangulation); quads and triangles.
    Greedy,
    /// Integer lengths of the cones' separatrix T-mesh (QGP): cannot collapse two cones; quads
    /// only, at least one cone.
    Qgp,
}

impl QuantizationArg {
    fn strategy(self) -> Quantization {
        match self {
            QuantizationArg::Auto => Quantization::Auto,
            QuantizationArg::Greedy => Quantization::Greedy,
            QuantizationArg::Qgp => Quantization::Qgp,
        }
    }
}

/// Arguments of `metrosy remesh`.
#[derive(clap::Args)]
pub(crate) struct RemeshArgs {
    /// The mesh (OBJ, OFF, PLY or builtin:NAME); closed.
    mesh: String,
    /// The cones: a `.sings` (index k/N is curvature 2πk/N) or a JSON spec, whose `loops`
    /// (`{"faces" | "vertices", "turning"}`, turning in units of 2π/N) give the turning number of
    /// the lattice frame along each loop (genus ≥ 1; at most 2g independent loops, each within
    /// half a turn of the metric's own, report.json `route.loop_turning`). Without it the cones
    /// are placed automatically at the lattice's order (N = 4 for quads, 6 for triangles) and
    /// written as spec.sings.
    #[arg(long)]
    spec: Option<PathBuf>,
    /// How the cones are placed when no --spec is given: few cones where the flat metric would
    /// otherwise distort most (the default: remeshing wants a small scale factor), or the
    /// smoothest field's singularities.
    #[arg(long, value_enum, default_value = "low-distortion", conflicts_with = "spec")]
    cones: ConeArg,
    /// Low-distortion cones: add cones until the flat metric's |log scale| is at most this (the
    /// cone metric's quads then differ in size by at most e^bound from the cones'). A list is
    /// tried in order: the next bound when the quantization folds (closer cones fold more often),
    /// the earlier tries with few stiffening rounds so that a fold is found fast.
    #[arg(long, value_delimiter = ',', default_values_t = DEFAULT_MAX_LOG_SCALES, conflicts_with = "spec")]
    max_log_scale: Vec<f64>,
    /// Automatic cones on genus ≥ 1 are moved (each within about two output edges) so that the
    /// handle loops turn by lattice rotations in the flat cone metric, which leaves the metric
    /// compensation little to change (report.json `auto_cones.shift`); this keeps them where
    /// the strategy put them.
    #[arg(long, conflicts_with = "spec")]
    no_cone_shift: bool,
    /// How far the flat metric may be pulled from conformal (square quads, whose size varies
    /// with the cone metric's scale) toward the input's own edge lengths (quads of uniform
    /// size, less square): the largest weight w of the aim (1 − w)·conformal + w·input, 0 to 1,
    /// reached in levels while --max-corner-distortion holds; 0 keeps the conformal cone metric
    /// (report.json `route.pull`). When the pulled metric's remesh is refused, it is remeshed
    /// once more without the pull (`route.pull_refused`).
    #[arg(long, default_value_t = DEFAULT_ISOMETRIC)]
    isometric: f64,
    /// The pull toward the input's lengths stops before the metric's mean corner distortion (a
    /// right angle on the input, in the metric, averaged over orientations and area) exceeds
    /// this many degrees.
    #[arg(long, default_value_t = Pull::DEFAULT.max_corner_distortion)]
    max_corner_distortion: f64,
    /// The lattice.
    #[arg(long, value_enum, default_value = "quad")]
    lattice: LatticeArg,
    /// How the quantization chooses the integer unknowns (seam translations, cone positions).
    #[arg(long, value_enum, default_value = "auto")]
    quantization: QuantizationArg,
    /// Target edge length, in the mesh's units.
    #[arg(long, conflicts_with = "faces")]
    size: Option<f64>,
    /// Target number of faces instead of an edge length.
    #[arg(long)]
    faces: Option<usize>,
    /// A polyhedron P, `{"faces": [[a, b, c, d], [a, d, e], …]}` of mesh vertex ids (its cones),
    /// counter-clockwise: a mixed triangle–quad remesh face by face of P (the paper's obelisk,
    /// Fig. 1 c–d) instead of a lattice remesh; writes remesh.obj, report.json, remesh.png,
    /// field.png, net.png, field_remesh.txt and field_input.txt.
    #[arg(long, conflicts_with_all = ["spec", "lattice", "cones"])]
    polyhedron: Option<PathBuf>,
    /// With --polyhedron: keep P's edges as shortest edge paths of the mesh instead of
    /// straightening them into geodesics of the flat cone metric.
    #[arg(long, requires = "polyhedron")]
    edge_paths: bool,
    /// Output folder: remesh.obj, param.obj, report.json, remesh.png (and spec.sings without --spec).
    #[arg(long)]
    out: PathBuf,
}

/// The pull of `--isometric` (`None` at 0), or a usage error for a weight outside [0, 1].
fn pull(args: &RemeshArgs) -> Result<Option<Pull>, CliError> {
    let w = args.isometric;
    if !(0.0..=1.0).contains(&w) {
        return Err(CliError { message: format!("remesh: --isometric {w} is not within [0, 1]"), code: 2 });
    }
    let budget = args.max_corner_distortion;
    if !(budget.is_finite() && budget >= 0.0) {
        let message = format!("remesh: --max-corner-distortion {budget} is not a non-negative number of degrees");
        return Err(CliError { message, code: 2 });
    }
    Ok((w > 0.0).then(|| Pull::DEFAULT.with_max_weight(w).with_max_corner_distortion(budget)))
}

/// Whether the remesher refused the user's input itself (spec, cones, boundary, components, an
/// option, loops) rather than failing on the way.
fn input_error(e: &RemeshError) -> bool {
    matches!(
        e,
        RemeshError::Spec(_)
            | RemeshError::Cone(_)
            | RemeshError::Boundary { .. }
            | RemeshError::Components { .. }
            | RemeshError::Option { .. }
            | RemeshError::LoopTurning(_)
    )
}

fn failure(e: RemeshError) -> CliError {
    let code = if input_error(&e) { 2 } else { 1 };
    CliError { message: format!("remesh: {e}"), code }
}

pub(crate) fn run(args: &RemeshArgs, quiet: bool) -> Result<ExitCode, CliError> {
    if let Some(p) = &args.polyhedron {
        let size = match (args.size, args.faces) {
            (Some(h), _) => Size::Length(h),
            (None, Some(n)) => Size::Faces(n),
            (None, None) => Size::Faces(2000),
        };
        return crate::polyhedron_cmd::run(&args.mesh, p, size, !args.edge_paths, &args.out, quiet);
    }
    let (_, mesh) = input::load_mesh(&args.mesh)?;
    let lattice = match args.lattice {
        LatticeArg::Quad => Lattice::Square,
        LatticeArg::Triangle => Lattice::Triangular,
    };
    let size = match (args.size, args.faces) {
        (Some(h), _) => Size::Length(h),
        (None, Some(n)) => Size::Faces(n),
        (None, None) => Size::Faces(2000),
    };
    let (r, auto, pull_refused) = match &args.spec {
        Some(path) => {
            // A .sings or a JSON spec; the JSON spec's loops (turning numbers in units of 2π/N)
            // become the compensation's loop targets (metrosy::remesh::loop_turning).
            let design = spec::read(path, &mesh)?;
            let (cone_spec, _) = lattice.spec_from_sings(&mesh, design.n, &design.singularities).map_err(failure)?;
            let loops: Vec<LoopTurning> = design
                .turning
                .iter()
                .map(|c| LoopTurning { dual_loop: c.dual_loop.clone(), turning: c.turning, n: design.n })
                .collect();
            let options = RemeshOptions::default()
                .with_lattice(lattice)
                .with_size(size)
                .with_quantization(args.quantization.strategy())
                .with_pull(pull(args)?);
            let (r, refusal) = remesh_pulled(&mesh, &cone_spec, &loops, &options, quiet).map_err(failure)?;
            (r, None, refusal)
        }
        None => {
            let (r, mut auto) = remesh_auto(&mesh, lattice, size, args, quiet)?;
            let refusal = auto.pull_refused.take();
            (r, Some(auto), refusal)
        }
    };
    let mut out = Outputs::default();
    out.add("remesh.obj", output::remesh_obj(&r.mesh));
    // On the mesh the remesh ran on: the input, or the input split where the metric folded it.
    out.add("param.obj", output::param_obj_on(r.surface(&mesh), &r.flat.connectivity, &r.layout, &r.quantized));
    let mut report = report(&mesh, &r, lattice);
    if let Some(refusal) = &pull_refused {
        report["route"]["pull_refused"] = serde_json::to_value(refusal)?;
    }
    if let Some(tried) = &auto {
        let a = &tried.cones;
        report["auto_cones"] = serde_json::to_value(a.summary())?;
        report["auto_cones"]["max_log_scale_bound"] = serde_json::json!(tried.bound);
        report["auto_cones"]["refused_tries"] = serde_json::to_value(&tried.refused)?;
        report["auto_cones"]["shift"] = tried.shift.as_ref().map_or(serde_json::Value::Null, |s| {
            serde_json::json!({
                "moves": s.moves,
                "rounds": s.rounds,
                "max_distance": s.max_distance,
                "measured": s.measured,
                "skipped": s.skipped.map(|k| k.to_string()),
                "loops_off_lattice_before": s.before,
                "loops_off_lattice_after": s.after,
            })
        });
        report["timings_s"]["auto_cones"] = serde_json::json!(tried.cones_time);
        report["timings_s"]["refused_tries"] = serde_json::json!(tried.refused.iter().fold(0.0, |s, t| s + t.seconds));
        out.add("spec.sings", format_sings(a.n, &a.singularities));
    }
    let problems = problems(&mesh, &report);
    report["problems"] = serde_json::json!(problems);
    out.add("report.json", serde_json::to_string_pretty(&report)?);
    out.add("remesh.png", picture(&mesh, &r)?);
    out.commit(&args.out)?;
    if !problems.is_empty() {
        // Written for inspection, but not a remesh whose only irregular vertices are the cones.
        return Err(CliError {
            message: format!(
                "remesh: the output is not a valid remesh: {} (written to {} for inspection)",
                problems.join("; "),
                args.out.display()
            ),
            code: 1,
        });
    }
    if !quiet {
        let m = &r.measures;
        outln!(
            "remesh: {} faces, {} vertices, {} irregular ({} cones), χ = {}, angle error {:.2}° mean / {:.2}° p95, edge spread {:.3}, Hausdorff {:.4} of the diagonal",
            m.faces,
            m.vertices,
            m.irregular_vertices,
            r.cones.len(),
            m.euler_characteristic,
            m.angle_error_mean,
            m.angle_error_p95,
            m.edge_length_spread,
            m.hausdorff()
        );
        outln!("wrote {}", args.out.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// The automatic cones a remesh was made with, and the tries refused before.
struct AutoTried {
    /// The cones used.
    cones: AutoCones,
    /// Their distortion bound (low-distortion cones only).
    bound: Option<f64>,
    /// Seconds placing them.
    cones_time: f64,
    /// Tries with tighter bounds whose remesh was refused.
    refused: Vec<RefusedTry>,
    /// How the cones were moved for the handle loops (genus ≥ 1, unless `--no-cone-shift`).
    shift: Option<ConeShift>,
    /// The pulled metric's remesh refused, remeshed without the pull ([`remesh_pulled`]).
    pull_refused: Option<PullRefused>,
}

/// A remesh of the pulled metric that was refused; the command remeshed without the pull.
#[derive(serde::Serialize)]
struct PullRefused {
    /// Why.
    error: String,
    /// Seconds it took.
    seconds: f64,
}

/// Remeshes with `options` (their pull toward the input's lengths, if any); when a pulled
/// metric's remesh is refused for anything but the input itself (a fold, a point that cannot be
/// located, an invalid output: the pull makes the metric less conformal and can fold input
/// faces), once more without the pull — the paper's conformal metric — and the refusal beside.
fn remesh_pulled(
    mesh: &SurfaceMesh,
    spec: &metrosy::metric::ConeSpec,
    loops: &[LoopTurning],
    options: &RemeshOptions,
    quiet: bool,
) -> Result<(metrosy::remesh::Remesh, Option<PullRefused>), RemeshError> {
    let start = std::time::Instant::now();
    match remesh_with_loops(mesh, spec, loops, options) {
        Err(e) if options.pull.is_some() && !input_error(&e) => {
            if !quiet {
                outln!("remesh: with the metric pulled toward the input's lengths: {e}: remeshing without the pull");
            }
            let refused = PullRefused { error: e.to_string(), seconds: start.elapsed().as_secs_f64() };
            let r = remesh_with_loops(mesh, spec, loops, &options.with_pull(None))?;
            Ok((r, Some(refused)))
        }
        other => other.map(|r| (r, None)),
    }
}

/// A try of `--max-log-scale` refused by the remesher.
#[derive(serde::Serialize)]
struct RefusedTry {
    /// The bound.
    max_log_scale: f64,
    /// How many cones it gave.
    cones: usize,
    /// Why the remesher refused.
    error: String,
    /// Seconds spent (cones and remesh).
    seconds: f64,
}

/// Remeshes with automatic cones, trying the bounds of `--max-log-scale` in order: a fold of the
/// quantization, or an extracted mesh that is not a valid remesh (the refusals that closer cones
/// make more likely), moves on to the next bound; any other refusal, or one at the last bound,
/// is the command's error.
fn remesh_auto(
    mesh: &SurfaceMesh,
    lattice: Lattice,
    size: Size,
    args: &RemeshArgs,
    quiet: bool,
) -> Result<(metrosy::remesh::Remesh, AutoTried), CliError> {
    let mut refused = Vec::new();
    // The bound only matters to the low-distortion greedy: the smoothest field's cones are tried
    // once.
    let low = matches!(args.cones, ConeArg::LowDistortion);
    let bounds = if low { &args.max_log_scale[..] } else { &args.max_log_scale[..args.max_log_scale.len().min(1)] };
    for (i, &bound) in bounds.iter().enumerate() {
        let last = i + 1 == bounds.len();
        let start = std::time::Instant::now();
        let mut auto = automatic_cones(mesh, lattice, args.cones, bound)?;
        if !quiet {
            outln!("cones: {} by {:?} ({})", auto.singularities.len(), auto.strategy, auto.summary().why);
        }
        let shift = if mesh.genus() > 0 && !args.no_cone_shift {
            let s = shift_cones(mesh, &auto.singularities, &ShiftOptions::DEFAULT.with_lattice(lattice))
                .map_err(|e| CliError::input(format!("remesh: shifting the automatic cones: {e}")))?;
            if let (Some(skip), false) = (s.skipped, quiet) {
                outln!("cones not shifted: {skip}");
            } else if !quiet {
                outln!(
                    "cones shifted: {} moves in {} rounds (at most {:.3} from where they were), handle loops off the lattice by at most {:.4} rad (before {:.4}, {})",
                    s.moves,
                    s.rounds,
                    s.max_distance,
                    s.max_after(),
                    s.max_before(),
                    if s.measured { "measured" } else { "predicted" }
                );
            }
            auto.singularities = s.cones.clone();
            Some(s)
        } else {
            None
        };
        let cones_time = start.elapsed().as_secs_f64();
        // Index k/N at the lattice's own order is curvature 2πk/N, a multiple of π/2 (π/3): the
        // check cannot refuse automatic cones, and still names the vertex if it ever did.
        let (cone_spec, _) = lattice.spec_from_sings(mesh, auto.n, &auto.singularities).map_err(failure)?;
        let mut options = RemeshOptions::default()
            .with_lattice(lattice)
            .with_size(size)
            .with_quantization(args.quantization.strategy())
            .with_pull(pull(args)?);
        if !last {
            options = options.with_quantize(options.quantize.with_stiffening(EARLY_STIFFENING));
        }
        match remesh_pulled(mesh, &cone_spec, &[], &options, quiet) {
            Ok((r, pull_refused)) => {
                let bound = low.then_some(bound);
                return Ok((r, AutoTried { cones: auto, bound, cones_time, refused, shift, pull_refused }));
            }
            Err(e @ (RemeshError::FlippedTriangles { .. } | RemeshError::InvalidOutput(_))) if !last => {
                if !quiet {
                    outln!("remesh: {e}: trying the next --max-log-scale");
                }
                let cones = auto.singularities.len();
                let seconds = start.elapsed().as_secs_f64();
                refused.push(RefusedTry { max_log_scale: bound, cones, error: e.to_string(), seconds });
            }
            Err(e) => return Err(failure(e)),
        }
    }
    Err(CliError::input("remesh: --max-log-scale needs at least one bound"))
}

/// Cones for `lattice` by the strategy of `--cones`, at the lattice's order N (4 or 6), so that
/// every cone's index k/N is a lattice curvature.
fn automatic_cones(
    mesh: &SurfaceMesh,
    lattice: Lattice,
    cones: ConeArg,
    max_log_scale: f64,
) -> Result<AutoCones, CliError> {
    let strategy = match cones {
        ConeArg::Smoothest => ConeStrategy::SmoothestField,
        ConeArg::LowDistortion => ConeStrategy::LowDistortion,
        ConeArg::Minimal => ConeStrategy::Minimal,
    };
    let n = lattice.order();
    // No cone of valence below 2 in the remesh (order − k ≥ 2): venus_100k's rounding once made a
    // cone of 3π/2, a vertex of valence 1, and the output was not manifold.
    let options =
        ConeOptions::for_order(n).with_strategy(strategy).with_max_log_scale(max_log_scale).with_max_k(n as i32 - 2);
    let auto = auto_cones(mesh, &options).map_err(|e| CliError::input(format!("remesh: automatic cones: {e}")))?;
    if auto.n != n {
        return Err(CliError::input(format!("remesh: automatic cones of order {} for a lattice of order {n}", auto.n)));
    }
    Ok(auto)
}

/// What makes a written remesh not the one promised, read from its report: edges not in exactly
/// two faces, faces that disagree on orientation, another Euler characteristic than the input's,
/// a cone of another valence than `order − k`, irregular vertices that are not cones.
fn problems(mesh: &SurfaceMesh, report: &serde_json::Value) -> Vec<String> {
    let o = &report["output"];
    let count = |v: &serde_json::Value| v.as_i64().unwrap_or(-1);
    let mut out = Vec::new();
    for (key, what) in [("non_manifold_edges", "non-manifold edges"), ("misoriented_edges", "misoriented edges")] {
        if count(&o[key]) != 0 {
            out.push(format!("{} {what}", o[key]));
        }
    }
    if count(&o["euler_characteristic"]) != mesh.euler_characteristic() {
        out.push(format!("χ = {} (the input's is {})", o["euler_characteristic"], mesh.euler_characteristic()));
    }
    let cones = report["cones"].as_array().map_or(&[][..], Vec::as_slice);
    for c in cones.iter().filter(|c| c["valence"] != c["expected_valence"]) {
        out.push(format!(
            "the cone at v{} (k = {}) has valence {} instead of {}",
            c["vertex"], c["k"], c["valence"], c["expected_valence"]
        ));
    }
    if count(&o["irregular_vertices"]) != cones.len() as i64 {
        out.push(format!("{} irregular vertices for {} cones", o["irregular_vertices"], cones.len()));
    }
    out
}

fn report(mesh: &SurfaceMesh, r: &metrosy::remesh::Remesh, lattice: Lattice) -> serde_json::Value {
    let m = &r.measures;
    let hist = |h: &std::collections::BTreeMap<usize, usize>| {
        serde_json::Value::Object(h.iter().map(|(k, v)| (k.to_string(), serde_json::json!(v))).collect())
    };
    // The valence each cone's output vertex has, counted from the faces.
    let mut neighbours: std::collections::HashMap<u32, HashSet<u32>> = std::collections::HashMap::new();
    for f in &r.mesh.faces {
        for i in 0..f.len() {
            let (a, b) = (f[i], f[(i + 1) % f.len()]);
            neighbours.entry(a).or_default().insert(b);
            neighbours.entry(b).or_default().insert(a);
        }
    }
    let cones: Vec<serde_json::Value> = r
        .cones
        .iter()
        .map(|&(v, k)| {
            let out = r.mesh.on_vertex.iter().position(|&w| w == Some(v));
            serde_json::json!({
                "vertex": v.0,
                "k": k,
                "expected_valence": lattice.cone_valence(k),
                "valence": out.and_then(|o| neighbours.get(&(o as u32)).map(HashSet::len)),
            })
        })
        .collect();
    serde_json::json!({
        "input": { "vertices": mesh.num_vertices(), "faces": mesh.num_faces(), "euler_characteristic": mesh.euler_characteristic() },
        "lattice": format!("{lattice:?}"),
        "size": r.size,
        "output": {
            "vertices": m.vertices, "edges": m.edges, "faces": m.faces,
            "euler_characteristic": m.euler_characteristic,
            "face_sides": hist(&m.face_sides), "valences": hist(&m.valences),
            "irregular_vertices": m.irregular_vertices,
            "non_manifold_edges": m.non_manifold_edges, "misoriented_edges": m.misoriented_edges,
        },
        "cones": cones,
        "geometry": {
            "angle_error_mean_deg": m.angle_error_mean, "angle_error_p95_deg": m.angle_error_p95,
            "edge_length_spread_rms": m.edge_length_spread,
            "hausdorff_to_input": m.hausdorff_to_input, "hausdorff_from_input": m.hausdorff_from_input,
            "hausdorff": m.hausdorff(),
        },
        "route": route(r),
        "residuals": {
            "metric_max_curvature_error": r.flat.max_residual,
            "layout_max_rotation_error": r.layout.max_rotation_error(),
            "layout_max_transition_residual": r.layout.max_transition_residual(),
            "quantized_max_integer_error": r.quantized.max_integer_error,
            "quantized_max_transition_residual": r.quantized.max_transition_residual,
            "quantized_relative_energy": r.quantized.relative_energy,
        },
        "quantization": quantization(r),
        "timings_s": {
            "metric": r.timings.metric, "layout": r.timings.layout, "quantize": r.timings.quantize,
            "extract": r.timings.extract, "measure": r.timings.measure, "unfold": r.timings.unfold,
        },
    })
}

/// The quantization's counts, and with QGP its T-mesh's.
fn quantization(r: &metrosy::remesh::Remesh) -> serde_json::Value {
    let q = &r.quantized;
    let mut v = serde_json::json!({
        "strategy": if q.qgp.is_some() { "qgp" } else { "greedy" },
        "integer_unknowns": q.integer_unknowns, "solves": q.rounds, "stiffening_rounds": q.stiffening,
        "seam_arcs": r.layout.cut.arcs.len(),
        "qgp_refusal": q.qgp_refusal.as_ref().map(|e| e.to_string()),
    });
    if let Some(t) = &q.qgp {
        let zero = t.lengths.lengths.iter().filter(|&&l| l == 0).count();
        v["tmesh"] = serde_json::json!({
            "separatrices": t.separatrices, "triangle_steps": t.steps, "nodes": t.tmesh.nodes.len(),
            "arcs": t.tmesh.arcs.len(), "faces": t.tmesh.faces.len(), "zero_length_arcs": zero,
            "free_lengths": t.lengths.free, "repair_rounds": t.lengths.repairs,
            "max_unquantized_imbalance": t.max_imbalance, "skipped_rows": t.skipped_rows,
        });
    }
    v
}

/// How the flat metric was made: input triangulation / intrinsic / compensated, with residuals.
fn route(r: &metrosy::remesh::Remesh) -> serde_json::Value {
    let Some(t) = &r.route else { return serde_json::Value::Null };
    serde_json::json!({
        "kind": format!("{:?}", t.kind),
        "input_triangulation_refused": t.input_refusal,
        "max_angle_residual": t.max_angle_residual,
        "loops": t.loops,
        "max_loop_residual": t.max_loop_residual,
        "loop_rotations_before_after": t.loop_rotations,
        "compensation_start": t.compensation_start.map(|s| format!("{s:?}")),
        "iterations": t.iterations,
        "flips": t.flips,
        "max_log_change": t.max_log_change,
        "folded_input_faces": t.folded_input_faces,
        // The pull toward the input's lengths (--isometric): the weight kept, the corner
        // distortion before and after, and per level its weight, the RMS log-length distance to
        // its aim after each round, its corner distortion and whether it was kept.
        "pull": t.pull.as_ref().map(|(p, r)| serde_json::json!({
            "max_weight": p.max_weight,
            "max_corner_distortion_deg": p.max_corner_distortion,
            "weight": r.weight(),
            "start_corner_distortion_deg": r.start_distortion,
            "corner_distortion_deg": r.corner_distortion(),
            "levels": r.levels.iter().map(|l| serde_json::json!({
                "weight": l.weight, "rms_to_aim": l.rms_to_aim, "iterations": l.iterations,
                "corner_distortion_deg": l.corner_distortion, "kept": l.kept,
            })).collect::<Vec<_>>(),
        })),
        // Why a pull asked for was not made (it starts from the flat cone metric on the input
        // triangulation), if it was not.
        "pull_skipped": t.pull_skipped,
        // The input split where its faces folded in the metric (metrosy::remesh::unfold): the
        // faces of the mesh remeshed, and per round what asked for it and what was split.
        "unfold": {
            "faces_remeshed": r.refinement.as_ref().map(|m| m.mesh.num_faces()),
            "rounds": r.unfold.iter().map(|u| serde_json::json!({
                "refusal": u.refusal, "folded_faces": u.folded_faces, "split_edges": u.split_edges,
                "faces_after": u.faces_after,
            })).collect::<Vec<_>>(),
        },
        // Per spec loop: the turning number asked for and the start metric's own, in units of
        // 2π/order (the lattice's).
        "loop_turning": t.loop_turning.iter().map(|&(p, n)| serde_json::json!({"prescribed": p, "metric_own": n})).collect::<Vec<_>>(),
    })
}

/// The remesh, shaded, with its edges drawn and its cones marked (over the input surface when the
/// remesh's fan triangulation is not a valid mesh to shade).
fn picture(input: &SurfaceMesh, r: &metrosy::remesh::Remesh) -> Result<Vec<u8>, CliError> {
    let tris: Vec<[u32; 3]> =
        r.mesh.faces.iter().flat_map(|f| (1..f.len().saturating_sub(1)).map(move |i| [f[0], f[i], f[i + 1]])).collect();
    let own = SurfaceMesh::new(r.mesh.positions.clone(), tris).ok();
    let mut scene = Scene::new(own.as_ref().unwrap_or(input));
    let mut seen = HashSet::new();
    for f in &r.mesh.faces {
        for i in 0..f.len() {
            let (a, b) = (f[i], f[(i + 1) % f.len()]);
            if seen.insert((a.min(b), a.max(b))) {
                let points: Vec<Point3<f64>> = vec![r.mesh.positions[a as usize], r.mesh.positions[b as usize]];
                scene =
                    scene.with_polyline(Polyline { points, color: Rgba::rgb(30, 30, 40), width: 1.2, closed: false });
            }
        }
    }
    for (i, v) in r.mesh.on_vertex.iter().enumerate() {
        if let Some(k) = v.and_then(|v| r.cones.iter().find(|c| c.0 == v).map(|c| c.1)) {
            let color = if k > 0 { Rgba::rgb(220, 40, 40) } else { Rgba::rgb(40, 80, 220) };
            scene = scene.with_marker(Marker { position: r.mesh.positions[i], color, radius: 6.0 });
        }
    }
    // The input's views, so that remeshes of one mesh are drawn from the same sides.
    let views = Views::auto_for(input);
    let image = render(&scene, &RenderOptions::default().with_size(1600, 800).with_views(views))
        .map_err(|e| CliError::input(format!("cannot render: {e}")))?;
    image.to_png().map_err(|e| CliError::input(format!("cannot encode the picture: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What the venus_100k run without a spec wrote before cones were capped at k = 2: a cone
    /// of valence 1, a non-manifold edge, χ = 3 — each named, so that the command fails.
    #[test]
    fn an_invalid_remesh_is_named_by_each_of_its_problems() {
        let mesh = metrosy::mesh::shapes::icosphere(1);
        let report = serde_json::json!({
            "output": { "non_manifold_edges": 1, "misoriented_edges": 2, "euler_characteristic": 3, "irregular_vertices": 3 },
            "cones": [
                { "vertex": 5, "k": 3, "expected_valence": 1, "valence": 2 },
                { "vertex": 9, "k": 1, "expected_valence": 3, "valence": 3 },
            ],
        });
        let p = problems(&mesh, &report);
        assert_eq!(p.len(), 5, "{p:?}");
        assert!(p[0].contains("1 non-manifold edges") && p[1].contains("2 misoriented edges"), "{p:?}");
        assert!(p[2].contains("χ = 3 (the input's is 2)"), "{p:?}");
        assert!(p[3].contains("v5") && p[3].contains("valence 2 instead of 1"), "{p:?}");
        assert!(p[4].contains("3 irregular vertices for 2 cones"), "{p:?}");
        let good = serde_json::json!({
            "output": { "non_manifold_edges": 0, "misoriented_edges": 0, "euler_characteristic": 2, "irregular_vertices": 1 },
            "cones": [{ "vertex": 9, "k": 1, "expected_valence": 3, "valence": 3 }],
        });
        assert!(problems(&mesh, &good).is_empty());
    }
}
