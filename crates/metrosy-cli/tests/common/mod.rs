//! What the binary's test files share: running `metrosy`, and scratch folders that are removed
//! when dropped (also when the test fails).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `metrosy` binary of this build.
pub(crate) fn metrosy(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_metrosy")).args(args).output().expect("the binary runs")
}

/// A scratch folder, removed with everything in it when dropped.
pub(crate) struct Scratch(pub(crate) PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

/// A scratch folder for the test `name` of the file `file`, not created (a command makes it).
pub(crate) fn scratch(file: &str, name: &str) -> Scratch {
    let d = std::env::temp_dir().join(format!("metrosy-{file}-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    Scratch(d)
}

/// [`scratch`], created empty (for files the test writes itself).
#[allow(dead_code)] // not every test file writes its own inputs
pub(crate) fn scratch_dir(file: &str, name: &str) -> Scratch {
    let d = scratch(file, name);
    std::fs::create_dir_all(&d.0).expect("scratch folder");
    d
}
