//! `metrosy repair`: the explicit repairs of `metrosy::mesh::repair`, each reporting what it
//! changed, and the repaired mesh written to a new file (vertex and face numbers change).

use crate::{CliError, input, outputs};
use metrosy::mesh::io::{write_obj, write_off, write_ply};
use metrosy::mesh::repair::{self, Soup};
use metrosy::mesh::validate;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `metrosy repair`.
#[derive(clap::Args)]
pub(crate) struct RepairArgs {
    /// The mesh (OBJ, OFF, PLY or builtin:NAME).
    mesh: String,
    /// The repaired mesh: OBJ, OFF or PLY by its extension.
    #[arg(long)]
    out: PathBuf,
    /// Merge vertices closer than this (0: exactly equal positions only).
    #[arg(long, default_value_t = 0.0)]
    weld: f64,
    /// Keep only the component with the most faces.
    #[arg(long)]
    largest: bool,
}

pub(crate) fn run(args: &RepairArgs, quiet: bool) -> Result<ExitCode, CliError> {
    let read = input::read(&args.mesh)?;
    let mut soup = Soup { positions: read.positions, triangles: read.triangles };
    let say = |line: String| {
        if !quiet {
            outln!("{line}");
        }
    };
    if !(args.weld.is_finite() && args.weld >= 0.0) {
        return Err(CliError::input(format!("--weld {} must be a finite distance ≥ 0", args.weld)));
    }
    let (next, weld) = repair::weld(&soup, args.weld);
    say(format!("weld (tolerance {}): {} vertices merged", args.weld, weld.merged));
    soup = next;
    let (next, degenerate) = repair::drop_degenerate_faces(&soup);
    say(format!(
        "degenerate faces: {} with a repeated vertex, {} of zero area removed",
        degenerate.repeated_index.len(),
        degenerate.zero_area.len()
    ));
    soup = next;
    let (next, duplicates) = repair::drop_duplicate_faces(&soup);
    say(format!("duplicate faces: {} removed", duplicates.removed.len()));
    soup = next;
    if args.largest {
        let (next, comps) = repair::keep_largest_component(&soup);
        say(format!(
            "components: {} found, kept the largest ({} faces), {} faces removed",
            comps.components,
            comps.kept,
            comps.removed.len()
        ));
        soup = next;
    }
    let (next, pinch) = repair::split_pinched_vertices(&soup);
    say(format!(
        "pinch vertices: {} split into one vertex per fan ({} new vertices)",
        pinch.split.len(),
        pinch.split.iter().map(|s| s.1.len()).sum::<usize>()
    ));
    soup = next;
    match repair::orient_consistently(&soup) {
        Ok((next, orient)) => {
            say(format!("orientation: {} faces flipped", orient.flipped.len()));
            soup = next;
        }
        Err(e) => say(format!("orientation: not changed ({e})")),
    }
    let (next, unreferenced) = repair::drop_unreferenced(&soup);
    say(format!("unreferenced vertices: {} removed", unreferenced.removed.len()));
    soup = next;
    let report = validate(&soup.positions, &soup.triangles);
    if report.has_fatal() {
        let problems: Vec<String> = report.fatal().take(8).map(|p| p.to_string()).collect();
        return Err(CliError::input(format!(
            "{} still is not a manifold, consistently oriented triangle mesh after the repairs ({} problems: {}); \
             nothing was written. Non-manifold edges need editing by hand or --largest.",
            args.mesh,
            report.fatal().count(),
            problems.join("; ")
        )));
    }
    let mut bytes = Vec::new();
    let ext = args.out.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let written = match ext.as_str() {
        "obj" => write_obj(&mut bytes, &soup.positions, &soup.triangles),
        "off" => write_off(&mut bytes, &soup.positions, &soup.triangles),
        "ply" => {
            write_ply(&mut bytes, &soup.positions, &soup.triangles, metrosy::mesh::io::PlyEncoding::BinaryLittleEndian)
        }
        _ => {
            return Err(CliError::input(format!(
                "{}: the repaired mesh's file name must end in .obj, .off or .ply",
                args.out.display()
            )));
        }
    };
    written.map_err(|e| CliError::input(format!("cannot encode {}: {e}", args.out.display())))?;
    outputs::write_atomic(&args.out, &bytes)?;
    say(format!(
        "wrote {} ({} vertices, {} faces); vertex and face numbers differ from {}",
        args.out.display(),
        soup.positions.len(),
        soup.triangles.len(),
        args.mesh
    ));
    Ok(ExitCode::SUCCESS)
}
