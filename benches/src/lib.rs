//! Shared pieces of the criterion benches: finding the shared meshes, and the baseline unit —
//! one sparse Cholesky factorization and solve of a mesh's cotan Laplacian — that every stage's
//! time is compared with.

use metrosy_mesh::{EdgeData, SurfaceMesh, intrinsic, io};
use metrosy_metric::{LaplacianPattern, SpdSolver};
use std::path::PathBuf;

/// The shared meshes (`METROSY_MESHES`, or `../shared/meshes` beside the workspace), if present.
pub fn meshes_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("METROSY_MESHES")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/meshes"));
    dir.join("INDEX.md").is_file().then_some(dir)
}

/// A shared mesh by file name, or `None` (with a note) when the folder or file is absent.
pub fn shared_mesh(name: &str) -> Option<SurfaceMesh> {
    let Some(dir) = meshes_dir() else {
        eprintln!("skipping {name}: shared meshes not found (set METROSY_MESHES)");
        return None;
    };
    io::load(dir.join(name)).map_err(|e| eprintln!("skipping {name}: {e}")).ok()
}

/// The baseline unit on `lengths`: returns a closure that analyses, factorizes and solves the
/// cotan Laplacian (pinned at vertex 0) once per call.
pub fn cholesky_unit(mesh: &SurfaceMesh, lengths: &EdgeData<f64>) -> impl FnMut() -> Vec<f64> + use<> {
    let angles = intrinsic::corner_angles(mesh, lengths).expect("valid triangles");
    let mut pattern = LaplacianPattern::new(mesh);
    pattern.fill(&intrinsic::cotan_weights(mesh, &angles));
    let rhs: Vec<f64> = (0..mesh.num_vertices()).map(|i| (i as f64).sin()).collect();
    move || {
        let mut solver = SpdSolver::new(pattern.matrix().symbolic(), &[0]).expect("square pattern");
        solver.factorize_values(pattern.values()).expect("positive definite");
        solver.solve(&rhs).expect("factorized")
    }
}
