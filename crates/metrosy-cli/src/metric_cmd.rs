//! `metrosy metric`: the flat cone metric of a spec by one of the three methods, with its solver
//! report and, on request, the conformal factor and lengths as files.

use crate::outputs::Outputs;
use crate::progress::Progress;
use crate::{CliError, input, spec};
use metrosy::metric::{
    ConeMetric, ConeSpec, Convergence, Flips, LineSearch, Merit, Method, MetricError, NewtonOptions, cone_metric,
};
use metrosy::rosy::design::{IterationSummary, TriangulationSummary};
use serde::Serialize;
use std::fmt::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// The solver.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub(crate) enum MethodArg {
    /// Linear scaling: one solve, approximate.
    Linear,
    /// Exact vertex scaling (CETM), Newton.
    Cetm,
    /// Discrete Ricci flow (inversive distance circle packing), Newton.
    Ricci,
}

/// Arguments of `metrosy metric`.
#[derive(clap::Args)]
pub(crate) struct MetricArgs {
    /// The mesh (OBJ, OFF, PLY or builtin:NAME).
    mesh: String,
    /// The spec (`.sings` or JSON): its singularities are the cones.
    #[arg(long)]
    spec: PathBuf,
    /// The solver.
    #[arg(long, value_enum, default_value = "cetm")]
    method: MethodArg,
    /// Keep the input triangulation (no intrinsic Delaunay flips) in vertex scaling, as the
    /// paper's solver does; such a solve stops where a triangle would degenerate.
    #[arg(long)]
    no_flips: bool,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// Write conformal_factor.csv, edge_lengths.csv and mesh_u.ply into this folder.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// One Newton iteration in a JSON report (also used by `design`'s report).
#[derive(Serialize)]
struct MetricJson {
    mesh: String,
    method: String,
    cones: usize,
    converged: bool,
    /// How the solve ended: `Tolerance`, `RoundOff`, `Stalled`, `SingleStep` or `NotConverged`.
    convergence: String,
    max_residual: f64,
    /// The round-off bound of the residual.
    round_off: f64,
    iterations: usize,
    invalid_faces: usize,
    #[serde(flatten)]
    triangulation: TriangulationSummary,
    history: Vec<IterationSummary>,
}

pub(crate) fn run(args: &MetricArgs, quiet: bool) -> Result<ExitCode, CliError> {
    let (name, mesh) = input::load_mesh(&args.mesh)?;
    let spec = spec::read(&args.spec, &mesh)?;
    let cones = ConeSpec::from_cones(&mesh, &spec.singularities, spec.n)
        .map_err(|e| CliError::input(format!("spec {}: {e}", args.spec.display())))?;
    let lengths = mesh.edge_lengths();
    let flips = if args.no_flips { Flips::None } else { Flips::Delaunay };
    // The energy's line search: this command shows the energy of every iteration.
    let options =
        NewtonOptions::default().with_flips(flips).with_line_search(LineSearch::default().with_merit(Merit::Energy));
    let mut progress = Progress::new(quiet);
    let method = match args.method {
        MethodArg::Linear => Method::LinearScaling,
        MethodArg::Cetm => Method::VertexScaling,
        MethodArg::Ricci => Method::RicciFlow,
    };
    let result = cone_metric(method, &mesh, &lengths, &cones, &options, |r| {
        progress.note(&format!("iteration {}, max residual {:.3e}", r.iteration, r.max_residual))
    });
    // A metric that stopped at the iteration limit is still reported (and written).
    // Ricci flow with flips wraps its failures, with advice; the partial metric is inside.
    let result = match result {
        Err(MetricError::RicciFlow { cause }) => Err(*cause),
        other => other,
    };
    let (metric, failure): (ConeMetric, Option<String>) = match result {
        Ok(m) => (m, None),
        Err(MetricError::NotConverged { metric, .. }) => {
            (*metric, Some(format!("{:?} did not converge in {} iterations", args.method, options.max_iterations)))
        }
        Err(e) => {
            return Err(CliError::input(format!(
                "the {:?} solve for the cones of {} failed: {e}. Try another --method (linear always returns, \
                 possibly with invalid triangles) or cones away from small or sliver triangles",
                args.method,
                args.spec.display()
            )));
        }
    };
    let report = MetricJson {
        mesh: name,
        method: format!("{:?}", metric.method),
        cones: spec.singularities.len(),
        // Converged: the tolerance met, or stalled at round-off (as exact as f64 allows), or
        // stalled below 1e-8; a linear solve is converged only when it meets the tolerance.
        converged: metric.invalid_faces.is_empty()
            && match metric.convergence {
                Convergence::Tolerance | Convergence::RoundOff | Convergence::Stalled => true,
                _ => metric.converged(options.tolerance),
            },
        convergence: format!("{:?}", metric.convergence),
        max_residual: metric.max_residual,
        round_off: metric.round_off,
        iterations: metric.iterations,
        invalid_faces: metric.invalid_faces.len(),
        triangulation: TriangulationSummary::from(&metric),
        history: metric.history.iter().map(IterationSummary::from).collect(),
    };
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        outln!("mesh              {}", report.mesh);
        outln!("method            {}", report.method);
        outln!("cones             {}", report.cones);
        outln!("max residual      {:.3e}", report.max_residual);
        outln!("iterations        {}", report.iterations);
        outln!("invalid triangles {}", report.invalid_faces);
        match report.triangulation.flips {
            Some(f) => outln!("intrinsic flips   {f} ({} input faces folded)", report.triangulation.folded_faces),
            None => outln!("intrinsic flips   none (input triangulation)"),
        }
        for r in &report.history {
            outln!(
                "  {:>3}  residual {:.3e}  energy {:.6e}  step {:.3}",
                r.iteration,
                r.max_residual,
                r.energy,
                r.step
            );
        }
    }
    if let Some(dir) = &args.out {
        let mut out = Outputs::default();
        let mut u = String::from("vertex,u\n");
        for v in mesh.vertices() {
            let _ = writeln!(u, "{},{}", v.0, metric.u[v]);
        }
        out.add("conformal_factor.csv", u);
        let mut l = String::from("edge,v0,v1,length\n");
        for e in mesh.edges() {
            let [a, b] = mesh.edge_vertices(e);
            let _ = writeln!(l, "{},{},{},{}", e.0, a.0, b.0, metric.lengths[e]);
        }
        out.add("edge_lengths.csv", l);
        out.add("mesh_u.ply", ply_with_u(&mesh, &metric));
        out.commit(dir)?;
    }
    if let Some(f) = failure {
        eprintln!("{f}; the report shows the last iterate");
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

/// ASCII PLY with a per-vertex `u` property.
fn ply_with_u(mesh: &metrosy::mesh::SurfaceMesh, metric: &ConeMetric) -> String {
    let mut s = format!(
        "ply\nformat ascii 1.0\ncomment metrosy conformal factor u\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nproperty double u\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        mesh.num_vertices(),
        mesh.num_faces()
    );
    for v in mesh.vertices() {
        let p = mesh.position(v);
        let _ = writeln!(s, "{} {} {} {}", p.x, p.y, p.z, metric.u[v]);
    }
    for f in mesh.faces() {
        let [a, b, c] = mesh.face_vertices(f);
        let _ = writeln!(s, "3 {} {} {}", a.0, b.0, c.0);
    }
    s
}
