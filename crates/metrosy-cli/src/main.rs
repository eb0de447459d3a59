//! `metrosy`: design, check and look at RoSy fields with prescribed topology.
//!
//! Exit codes: 0 success (a design exactly the prescribed topology, vertex by vertex), 3 a design
//! whose prescribed sums hold but with reported clusters (a spread singularity, a forced place;
//! `--refine` makes it exact), 1 any other topology (or an invalid mesh for `info`), 2 bad input
//! (unreadable or invalid mesh, spec or field; a spec the design rejects).

// Unit-test builds see the dev-dependencies too, which the library does not use: lint the library alone.
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

/// `println!` that ends the process quietly when standard output is closed early
/// (`metrosy info mesh.obj | head`): a reader going away is not an error of ours.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = writeln!(std::io::stdout(), $($arg)*) {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                std::process::exit(0);
            }
        }
    }};
}

mod builtin;
mod check;
mod completions;
mod demo;
mod design_cmd;
mod edit;
mod hatch_cmd;
mod info;
mod input;
mod knot_cmd;
mod loops;
mod metric_cmd;
mod outputs;
mod picture;
mod polyhedron_cmd;
mod progress;
mod remesh_cmd;
mod render_cmd;
mod repair_cmd;
mod sample;
mod sampling;
mod spec;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Metric-driven N-RoSy field design on triangle meshes.
#[derive(Parser)]
#[command(name = "metrosy", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// No progress or summary lines (errors and warnings still print).
    #[arg(long, global = true)]
    quiet: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Print the topology of a mesh (V, E, F, components, boundary loops, χ, genus) and every
    /// validation problem. MESH is an OBJ, OFF or PLY file, or `builtin:NAME`
    /// (genus2 … genus5, torus, sphere, square, annulus); without it, a built-in genus-2 surface.
    Info(info::InfoArgs),
    /// Design a field with the singularities (and turning numbers) of a spec; writes the field,
    /// its singularities, a report and pictures into a folder.
    Design(design_cmd::DesignArgs),
    /// The built-in demo: eight −1/4 singularities and one single singularity on a genus-2 surface.
    Demo(demo::DemoArgs),
    /// The homology basis loops of a mesh with their lengths and holonomies.
    Loops(loops::LoopsArgs),
    /// Solve for the flat cone metric of a spec and report the solver.
    Metric(metric_cmd::MetricArgs),
    /// The topology (singularities) of any field, optionally compared with a spec.
    Check(check::CheckArgs),
    /// Print a `.sings` spec of well-spread singularities (farthest-point sampling).
    Sample(sample::SampleArgs),
    /// Remesh into quads or triangles whose only irregular vertices are the spec's cones
    /// (cones of curvature kπ/2 or kπ/3; without --spec, automatic cones, written as spec.sings);
    /// writes remesh.obj, param.obj, report.json and remesh.png.
    Remesh(remesh_cmd::RemeshArgs),
    /// Render a mesh, alone or with a field's streamlines and singularities, to PNG or SVG.
    Render(render_cmd::RenderArgs),
    /// A pen-and-ink illustration of a mesh along a cross field (the paper's Figs. 14–15):
    /// hatches whose density follows the shading, silhouettes, to SVG (one path per stroke) and PNG.
    Hatch(hatch_cmd::HatchArgs),
    /// A woven Celtic knot on a polygon mesh (quads, triangles, mixed): strands by the medial-graph
    /// rule, alternating over and under, swept into tubes or ribbons; OBJ, PNG, SVG and JSON.
    Knot(knot_cmd::KnotArgs),
    /// Apply orientation and length constraints at chosen faces to a designed field (harmonic
    /// interpolation; the topology does not change).
    Edit(edit::EditArgs),
    /// Apply the explicit repairs (weld, drop degenerate and duplicate faces, split pinch vertices,
    /// orient, drop unreferenced vertices, optionally keep the largest component) and write the
    /// repaired mesh to a new file.
    Repair(repair_cmd::RepairArgs),
    /// Print the completion script for a shell: bash, zsh, fish, elvish or powershell.
    ///
    /// Install it where the shell looks, e.g.
    /// `metrosy completions bash > ~/.local/share/bash-completion/completions/metrosy`,
    /// `metrosy completions zsh > ~/.zfunc/_metrosy` (with ~/.zfunc on $fpath), or
    /// `metrosy completions fish > ~/.config/fish/completions/metrosy.fish`.
    Completions(completions::CompletionsArgs),
}

/// An error for the user: one paragraph, no backtrace, and the exit code it ends with.
pub(crate) struct CliError {
    message: String,
    code: u8,
}

impl CliError {
    /// Bad input (exit code 2).
    pub(crate) fn input(message: impl Into<String>) -> Self {
        Self { message: message.into(), code: 2 }
    }
    /// The message.
    pub(crate) fn message(&self) -> &str {
        &self.message
    }
}

impl<E: std::error::Error> From<E> for CliError {
    fn from(e: E) -> Self {
        CliError::input(e.to_string())
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let quiet = cli.quiet;
    let result = match cli.command {
        Command::Info(args) => info::run(&args),
        Command::Design(args) => design_cmd::run(&args, quiet),
        Command::Demo(args) => demo::run(&args, quiet),
        Command::Loops(args) => loops::run(&args, quiet),
        Command::Metric(args) => metric_cmd::run(&args, quiet),
        Command::Check(args) => check::run(&args),
        Command::Render(args) => render_cmd::run(&args, quiet),
        Command::Remesh(args) => remesh_cmd::run(&args, quiet),
        Command::Sample(args) => sample::run(&args),
        Command::Edit(args) => edit::run(&args, quiet),
        Command::Hatch(args) => hatch_cmd::run(&args, quiet),
        Command::Knot(args) => knot_cmd::run(&args, quiet),
        Command::Repair(args) => repair_cmd::run(&args, quiet),
        Command::Completions(args) => completions::run(&args),
    };
    match result {
        Ok(code) => code,
        Err(CliError { message, code }) => {
            eprintln!("error: {message}");
            ExitCode::from(code)
        }
    }
}
