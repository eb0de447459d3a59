//! `metrosy loops`: the homology basis of a mesh, with lengths and holonomies, and with a spec
//! also the holonomies in its flat cone metric and the default turning numbers.

use crate::progress::Progress;
use crate::{CliError, input, spec};
use metrosy::holonomy::{BasisOptions, Connection, Generator, GeneratorKind, HomologyBasis, holonomy, reduce_angle};
use metrosy::metric::{ConeSpec, Method, NewtonOptions, cone_metric};
use metrosy::rosy::MetricView;
use metrosy::rosy::index::loop_turning;
use serde::Serialize;
use std::f64::consts::TAU;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `metrosy loops`.
#[derive(clap::Args)]
pub(crate) struct LoopsArgs {
    /// The mesh (OBJ, OFF, PLY or builtin:NAME).
    mesh: String,
    /// A spec: adds each loop's holonomy in the flat cone metric and its default turning number.
    #[arg(long)]
    spec: Option<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct LoopJson {
    component: usize,
    faces: Vec<u32>,
    length: f64,
    /// Σ ρ along the loop in the input metric (radians, not reduced).
    holonomy: f64,
    /// The same reduced to (−π, π]: the rotation a vector comes back with.
    holonomy_reduced: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    holonomy_cone_metric: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    default_turning: Option<i64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    independent: Option<bool>,
}

#[derive(Serialize)]
struct LoopsJson {
    mesh: String,
    n: Option<u32>,
    generators: Vec<LoopJson>,
    boundary_loops: Vec<LoopJson>,
}

/// The flat cone metric's view, when a spec was given.
struct ConeView {
    n: u32,
    connection: Connection,
    view: MetricView,
}

pub(crate) fn run(args: &LoopsArgs, quiet: bool) -> Result<ExitCode, CliError> {
    let (name, mesh) = input::load_mesh(&args.mesh)?;
    let lengths = mesh.edge_lengths();
    let basis = HomologyBasis::new(&mesh, &lengths, &BasisOptions::default())?;
    let input_connection = Connection::of_embedding(&mesh)?;
    let cone = match &args.spec {
        Some(path) => {
            let spec = spec::read(path, &mesh)?;
            let cones = ConeSpec::from_cones(&mesh, &spec.singularities, spec.n)
                .map_err(|e| CliError::input(format!("spec {}: {e}", path.display())))?;
            let mut progress = Progress::new(quiet);
            let options = NewtonOptions::default();
            let metric = cone_metric(Method::VertexScaling, &mesh, &lengths, &cones, &options, |r| {
                progress
                    .note(&format!("flat cone metric: iteration {}, max residual {:.3e}", r.iteration, r.max_residual))
            })
            .map_err(|e| CliError::input(format!("the flat cone metric of {} failed: {e}", path.display())))?;
            let view = MetricView::of_metric(&mesh, &metric)?;
            Some(ConeView { n: spec.n, connection: view.connection().clone(), view })
        }
        None => None,
    };
    let describe = |g: &Generator| -> Result<LoopJson, CliError> {
        let (holonomy_cone_metric, default_turning) = match &cone {
            Some(c) => {
                let a = loop_turning(&mesh, &c.view, g.dual_loop.halfedges())?;
                let sector = TAU / f64::from(c.n);
                (Some(holonomy(&c.connection, &g.dual_loop)?), Some((-a / sector).round() as i64))
            }
            None => (None, None),
        };
        let input_holonomy = holonomy(&input_connection, &g.dual_loop)?;
        Ok(LoopJson {
            component: g.component,
            faces: g.dual_loop.faces().map(|f| f.0).collect(),
            length: g.length,
            holonomy: input_holonomy,
            holonomy_reduced: reduce_angle(input_holonomy),
            holonomy_cone_metric,
            default_turning,
            independent: match g.kind {
                GeneratorKind::Boundary { independent, .. } => Some(independent),
                _ => None,
            },
        })
    };
    let generators = basis.handles().map(describe).collect::<Result<Vec<_>, _>>()?;
    let boundary_loops = basis.boundaries().map(describe).collect::<Result<Vec<_>, _>>()?;
    let out = LoopsJson { mesh: name, n: cone.as_ref().map(|c| c.n), generators, boundary_loops };
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        print_text(&out);
    }
    Ok(ExitCode::SUCCESS)
}

fn print_text(out: &LoopsJson) {
    outln!("mesh              {}", out.mesh);
    outln!("handle generators {}", out.generators.len());
    outln!("boundary loops    {}", out.boundary_loops.len());
    let with_cone = out.n.is_some();
    if with_cone {
        outln!("holonomies in radians; cone metric of the spec (N = {}); turning in units of 2π/N", out.n.unwrap_or(0));
    }
    for (label, list) in [("generator", &out.generators), ("boundary", &out.boundary_loops)] {
        for (i, l) in list.iter().enumerate() {
            print!(
                "{label} {i:>2}  component {}  {:>5} faces  length {:>10.4}  holonomy {:>10.5} (reduced {:>8.5})",
                l.component,
                l.faces.len(),
                l.length,
                l.holonomy,
                l.holonomy_reduced
            );
            if let (Some(h), Some(t)) = (l.holonomy_cone_metric, l.default_turning) {
                print!("  cone-metric holonomy {h:>9.5}  default turning {t}");
            }
            outln!();
        }
    }
}
