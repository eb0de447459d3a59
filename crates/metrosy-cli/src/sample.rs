//! `metrosy sample`: a `.sings` spec of well-spread singularities (farthest-point sampling along
//! edges, deterministic), for trying a mesh without choosing vertices by hand.

use crate::{CliError, input, sampling};
use metrosy::mesh::sampling::SamplingError;
use metrosy::rosy::io::format_sings;
use std::process::ExitCode;

/// Arguments of `metrosy sample`.
#[derive(clap::Args)]
pub(crate) struct SampleArgs {
    /// The mesh (OBJ, OFF, PLY or builtin:NAME).
    mesh: String,
    /// Symmetry order N.
    #[arg(long, default_value_t = 4)]
    n: u32,
    /// The k of every singularity (index k/N); default the sign of N·χ.
    #[arg(long, allow_hyphen_values = true)]
    k: Option<i32>,
    /// How many; default N·χ / k, so that Poincaré–Hopf holds on a closed mesh.
    #[arg(long)]
    count: Option<usize>,
}

pub(crate) fn run(args: &SampleArgs) -> Result<ExitCode, CliError> {
    let (_, mesh) = input::load_mesh(&args.mesh)?;
    if args.n == 0 {
        return Err(CliError::input("--n must be at least 1"));
    }
    let total = mesh.euler_characteristic() * i64::from(args.n);
    let k = args.k.unwrap_or(if total < 0 { -1 } else { 1 });
    if k == 0 {
        return Err(CliError::input("--k must not be 0 (a singularity has a non-zero index)"));
    }
    let count = match args.count {
        Some(c) => c,
        None if total % i64::from(k) == 0 && total / i64::from(k) >= 0 => (total / i64::from(k)) as usize,
        None => {
            return Err(CliError::input(format!(
                "N·χ = {total} is not a non-negative multiple of k = {k}; give --count (Poincaré–Hopf will then \
                 not hold on a closed mesh) or another --k"
            )));
        }
    };
    let vertices = sampling::farthest_points(&mesh, count).map_err(|e| match e {
        SamplingError::TooFew { available, .. } => {
            CliError::input(format!("the mesh has only {available} distinct interior vertices to sample"))
        }
        e => CliError::input(e.to_string()),
    })?;
    let sings: Vec<_> = vertices.into_iter().map(|v| (v, k)).collect();
    print!("{}", format_sings(args.n, &sings));
    Ok(ExitCode::SUCCESS)
}
