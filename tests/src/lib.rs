//! Shared helpers of the integration tests: where the shared meshes are, and loading them.

pub mod count;
mod index;

pub use index::{IndexRow, first_number, number_before, read_index};

use std::path::PathBuf;

/// The folder of the shared meshes: `METROSY_MESHES`, or `../shared/meshes` beside the
/// workspace. `None` (with a note on stderr) when it is absent; under `CI=true` its absence
/// is a failure, so that CI never passes by skipping.
pub fn meshes_dir() -> Option<PathBuf> {
    let dir = match std::env::var_os("METROSY_MESHES") {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/meshes"),
    };
    if dir.join("INDEX.md").is_file() {
        return Some(dir);
    }
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("shared meshes not found at {} (set METROSY_MESHES); required under CI=true", dir.display());
    }
    eprintln!("skipping: shared meshes not found at {} (set METROSY_MESHES)", dir.display());
    None
}

/// A file of the shared folder beside the meshes (`reference/…`, `specs/…`), if present.
pub fn shared_file(relative: &str) -> Option<PathBuf> {
    let p = meshes_dir()?.join("..").join(relative);
    p.exists().then_some(p)
}

/// `count` interior vertices of `mesh` spread out by farthest-point sampling, starting from the
/// `start`-th interior vertex (deterministic), for well-separated singularities.
pub fn spread_out(mesh: &metrosy_mesh::SurfaceMesh, count: usize, start: usize) -> Vec<metrosy_mesh::VertexId> {
    let interior: Vec<_> = mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)).collect();
    if interior.is_empty() {
        return Vec::new();
    }
    let first = interior[start % interior.len()];
    let mut chosen = vec![first];
    let mut dist: Vec<f64> = interior.iter().map(|&v| (mesh.position(v) - mesh.position(first)).norm()).collect();
    while chosen.len() < count.min(interior.len()) {
        let (i, _) = dist.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).expect("interior vertices");
        let v = interior[i];
        chosen.push(v);
        for (d, &w) in dist.iter_mut().zip(&interior) {
            *d = d.min((mesh.position(w) - mesh.position(v)).norm());
        }
    }
    chosen
}
