//! `metrosy`: design, check and look at RoSy fields with prescribed topology.

mod builtin;
mod info;
mod input;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Metric-driven N-RoSy field design on triangle meshes.
#[derive(Parser)]
#[command(name = "metrosy", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// No progress output on stderr.
    #[arg(long, global = true)]
    quiet: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Print the topology of a mesh (V, E, F, components, boundary loops, χ, genus) and every
    /// validation problem. MESH is an OBJ, OFF or PLY file, or `builtin:NAME`
    /// (genus2 … genus5, torus, sphere); without it, a built-in genus-2 surface.
    Info(info::InfoArgs),
}

/// An error for the user: one paragraph, no backtrace.
pub(crate) struct CliError(String);

impl<E: std::error::Error> From<E> for CliError {
    fn from(e: E) -> Self {
        CliError(e.to_string())
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Info(args) => info::run(&args),
    };
    match result {
        Ok(code) => code,
        Err(CliError(message)) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}
