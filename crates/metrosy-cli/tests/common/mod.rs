//! What the binary's test files share: running `metrosy`, and scratch folders that are removed
//! when dropped (also when the test fails).

use std::collections::{HashMap, HashSet};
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

/// χ and the valence histogram of a quad OBJ, from its lines.
#[allow(dead_code)] // for the remesh test files
pub(crate) fn quad_counts(obj: &str) -> (i64, HashMap<usize, usize>) {
    let nv = obj.lines().filter(|l| l.starts_with("v ")).count();
    let faces: Vec<Vec<usize>> = obj
        .lines()
        .filter(|l| l.starts_with("f "))
        .map(|l| l.split_whitespace().skip(1).map(|t| t.parse().unwrap()).collect())
        .collect();
    let mut nbrs: HashMap<usize, HashSet<usize>> = HashMap::new();
    let mut edges: HashMap<(usize, usize), usize> = HashMap::new();
    for f in &faces {
        assert_eq!(f.len(), 4);
        for i in 0..4 {
            let (a, b) = (f[i], f[(i + 1) % 4]);
            *edges.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            nbrs.entry(a).or_default().insert(b);
            nbrs.entry(b).or_default().insert(a);
        }
    }
    assert!(edges.values().all(|&u| u == 2), "not a closed manifold");
    assert_eq!(nbrs.len(), nv);
    let mut hist = HashMap::new();
    for n in nbrs.values() {
        *hist.entry(n.len()).or_insert(0) += 1;
    }
    (nv as i64 - edges.len() as i64 + faces.len() as i64, hist)
}
