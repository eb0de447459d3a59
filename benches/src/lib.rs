//! Shared pieces of the criterion benches: finding the shared meshes, and the baseline unit —
//! one sparse Cholesky factorization and solve of a mesh's cotan Laplacian — that every stage's
//! time is compared with.

use metrosy_mesh::{EdgeData, SurfaceMesh, intrinsic};
use metrosy_metric::{LaplacianPattern, SpdSolver};

/// Where the shared meshes are and how a shared mesh is loaded: the tests' own helpers (a note
/// on stderr when absent, a failure under `CI=true`).
pub use metrosy_tests::{load_shared_mesh, mesh_file, meshes_dir};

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

/// Median wall-clock seconds of `reps` calls of `f` (after one warm-up call), with the last result.
pub fn median_time<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut out = f();
    let mut times = Vec::with_capacity(reps.max(1));
    for _ in 0..reps.max(1) {
        let t = std::time::Instant::now();
        out = std::hint::black_box(f());
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], out)
}

/// `count` interior vertices spread by farthest-point sampling in space, from the 8th
/// ([`metrosy_mesh::sampling::farthest_points`]).
pub fn spread_out(mesh: &SurfaceMesh, count: usize) -> Vec<metrosy_mesh::VertexId> {
    let interior: Vec<_> = mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)).collect();
    let start = interior[7 % interior.len()];
    metrosy_mesh::sampling::farthest_points(mesh, &interior, start, count)
        .unwrap_or_else(|e| panic!("spreading {count} singularities: {e}"))
}

/// The curvature of `e^{(u_i+u_j)/2} ℓ_ij` for a smooth `u` of amplitude 0.5 over the mesh: a
/// CETM target that a full Newton solve recovers without flips.
pub fn smooth_factor_target(mesh: &SurfaceMesh) -> metrosy_metric::ConeSpec {
    let l = mesh.edge_lengths();
    let d = mesh.bounding_diagonal();
    let u: Vec<f64> = mesh.vertices().map(|v| 0.5 * (3.0 * mesh.position(v).x / d).sin()).collect();
    let scaled = intrinsic::scale_conformally(mesh, &l, &u).expect("one factor per vertex");
    let k = intrinsic::curvatures(mesh, &intrinsic::corner_angles(mesh, &scaled).expect("valid triangles"));
    metrosy_metric::ConeSpec::new(mesh, k, metrosy_metric::Boundary::FixedLengths).expect("curvature per vertex")
}

/// The CPU model (from `/proc/cpuinfo`) and the number of cores, for the reports' headers.
pub fn machine() -> (String, usize) {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into());
    (cpu, std::thread::available_parallelism().map_or(0, |n| n.get()))
}

/// The current date and time in UTC (`date -u`), for the reports' headers.
pub fn utc_now() -> String {
    std::process::Command::new("date")
        .args(["-u", "+%Y-%m-%d %H:%M UTC"])
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default()
}

/// Replaces the section `<!-- NAME:begin -->` … `<!-- NAME:end -->` of the document at `doc` with
/// `section` (which carries both markers), or appends it when the document has none: how every
/// generated table gets into docs/.
pub fn write_section(doc: &std::path::Path, name: &str, section: &str) {
    let (begin, end) = (format!("<!-- {name}:begin -->"), format!("<!-- {name}:end -->"));
    let text = std::fs::read_to_string(doc).unwrap_or_default();
    let updated = match (text.find(&begin), text.find(&end)) {
        (Some(a), Some(b)) if a < b => format!("{}{section}{}", &text[..a], &text[b + end.len()..]),
        _ => format!("{}\n\n{section}\n", text.trim_end()),
    };
    std::fs::write(doc, updated).unwrap_or_else(|e| panic!("{} is not writable: {e}", doc.display()));
}
