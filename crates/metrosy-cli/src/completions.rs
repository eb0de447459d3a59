//! `metrosy completions SHELL`: the shell's completion script for `metrosy`, on stdout.

use crate::CliError;
use clap::CommandFactory;
use std::io::Write as _;
use std::process::ExitCode;

/// Arguments of `metrosy completions`.
#[derive(clap::Args)]
pub(crate) struct CompletionsArgs {
    /// The shell: bash, zsh, fish, elvish or powershell.
    shell: clap_complete::Shell,
}

/// The completion script of `shell`.
pub(crate) fn script(shell: clap_complete::Shell) -> Vec<u8> {
    let mut script = Vec::new();
    // Into memory first: the generator panics on a failed write, a closed pipe must not.
    clap_complete::generate(shell, &mut crate::Cli::command(), "metrosy", &mut script);
    script
}

pub(crate) fn run(args: &CompletionsArgs) -> Result<ExitCode, CliError> {
    let mut out = std::io::stdout().lock();
    match out.write_all(&script(args.shell)).and_then(|()| out.flush()) {
        Ok(()) => Ok(ExitCode::SUCCESS),
        // A reader going away (`metrosy completions bash | head`) is not an error of ours.
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(ExitCode::SUCCESS),
        Err(e) => Err(CliError::input(format!("cannot write the completion script: {e}"))),
    }
}
