//! `metrosy check`: the topology of any field, optionally against a spec.

use crate::{CliError, input, spec};
use metrosy::mesh::SurfaceMesh;
use metrosy::rosy::io::{self, RawfieldOptions};
use metrosy::rosy::report::Comparison;
use metrosy::rosy::{MetricView, RosyField, TopologyReport};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `metrosy check`.
#[derive(clap::Args)]
pub(crate) struct CheckArgs {
    /// The mesh (OBJ, OFF, PLY or builtin:NAME).
    mesh: String,
    /// The field, in Directional's `.rawfield` format.
    field: PathBuf,
    /// Expected singularities (`.sings` or JSON spec): compare, exit 1 if they differ.
    spec: Option<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct CheckJson<'a> {
    mesh: &'a str,
    field: String,
    topology: &'a TopologyReport,
    comparison: Option<&'a Comparison>,
    exact: Option<bool>,
}

/// Reads a `.rawfield` for `mesh`.
pub(crate) fn read_field(path: &Path, mesh: &SurfaceMesh) -> Result<RosyField, CliError> {
    io::read_rawfield(path, mesh, &RawfieldOptions::default()).map_err(|e| {
        CliError::input(format!(
            "{e}. A .rawfield has a header `N F` and one line of 3N numbers per face, in the mesh's face order."
        ))
    })
}

/// The report of `field` on `mesh`, measured in the embedding.
pub(crate) fn report(mesh: &SurfaceMesh, field: &RosyField) -> Result<TopologyReport, CliError> {
    let view = MetricView::of_embedding(mesh)?;
    Ok(TopologyReport::new(mesh, field, &view)?)
}

pub(crate) fn run(args: &CheckArgs) -> Result<ExitCode, CliError> {
    let (name, mesh) = input::load_mesh(&args.mesh)?;
    let field = read_field(&args.field, &mesh)?;
    let report = report(&mesh, &field)?;
    let comparison = match &args.spec {
        Some(path) => {
            let sings = spec::read_sings(path, &mesh)?;
            if sings.n != field.n() {
                return Err(CliError::input(format!(
                    "the spec {} is for N = {}, the field {} has N = {}",
                    path.display(),
                    sings.n,
                    args.field.display(),
                    field.n()
                )));
            }
            Some(report.compare(&sings.singularities))
        }
        None => None,
    };
    let exact = comparison.as_ref().map(Comparison::is_exact);
    if args.json {
        let out = CheckJson {
            mesh: &name,
            field: args.field.display().to_string(),
            topology: &report,
            comparison: comparison.as_ref(),
            exact,
        };
        outln!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        print_text(&name, &report, comparison.as_ref());
    }
    if exact == Some(false) {
        eprintln!("the field's singularities differ from the spec (see the comparison above)");
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

fn print_text(name: &str, r: &TopologyReport, c: Option<&Comparison>) {
    outln!("mesh              {name}");
    outln!("N                 {}", r.n);
    outln!("singularities     {}", r.singularities.len());
    for s in &r.singularities {
        outln!("  vertex {:>7}  k = {:>3}  index {}/{}", s.vertex, s.k, s.k, r.n);
    }
    for b in &r.components {
        let ph = match b.poincare_hopf {
            Some(true) => "holds",
            Some(false) => "FAILS",
            None => "n/a (boundary)",
        };
        outln!(
            "component {}       Σk = {}, N·χ = {}, Poincaré–Hopf {ph}",
            b.component,
            b.index_sum_k,
            i64::from(r.n) * b.euler_characteristic
        );
    }
    outln!(
        "max |jump|        {:.4} (limit π/N = {:.4}; {} edges at the limit)",
        r.max_jump,
        r.jump_limit,
        r.edges_at_jump_limit
    );
    if let Some(c) = c {
        if c.is_exact() {
            outln!("spec              matched exactly");
        } else {
            let fmt = |v: &[(metrosy::mesh::VertexId, i32)]| {
                v.iter().map(|(v, k)| format!("{}:{k}", v.0)).collect::<Vec<_>>().join(" ")
            };
            outln!("spec              NOT matched");
            outln!("  excess          {}", fmt(&c.excess));
            outln!("  missing         {}", fmt(&c.missing));
            outln!(
                "  wrong index     {}",
                c.wrong.iter().map(|(v, e, f)| format!("{v}:{e}→{f}")).collect::<Vec<_>>().join(" ")
            );
        }
    }
}
