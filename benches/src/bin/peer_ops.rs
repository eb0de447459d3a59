//! Times metrosy's counterparts of the operations that libigl and potpourri3d offer, on the shared
//! meshes named on the command line, and writes what `benches/peers/compare.py` needs to check
//! that the results agree: the cotan Laplacian's entries, the angle defects, the solve, and a
//! 4-RoSy `.rawfield` with our singularities. Prints one JSON object. A report tool, not a test.
//!
//! `cargo run --release -p metrosy-benches --bin peer_ops -- OUT_DIR REPS MESH.obj...`

use metrosy_benches::{median_time, meshes_dir, spread_out};
use metrosy_holonomy::Connection;
use metrosy_mesh::{FaceData, SurfaceMesh, intrinsic, io};
use metrosy_metric::SpdSolver;
use metrosy_rosy::index::vertex_indices;
use metrosy_rosy::propagate::{PropagationOptions, parallel_field};
use metrosy_rosy::{MetricView, RosyField, RosySpec, design};
use serde_json::{Value, json};
use std::fmt::Write as _;
use std::path::Path;

fn cotan(mesh: &SurfaceMesh) -> faer::sparse::SparseColMat<usize, f64> {
    let weights = intrinsic::cotan_weights_from_lengths(mesh, &mesh.edge_lengths()).expect("valid triangles");
    metrosy_mesh::cotan_laplacian(mesh, &weights)
}

fn write_lines(path: &Path, text: String) {
    std::fs::write(path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

/// The singular vertices of `field` as `[vertex, k]` pairs, and the time of measuring them.
fn singularities(mesh: &SurfaceMesh, field: &RosyField, reps: usize) -> (f64, Vec<[i64; 2]>) {
    let (t, ind) = median_time(reps, || {
        let metric = MetricView::of_embedding(mesh).expect("valid triangles");
        vertex_indices(mesh, field, &metric).expect("field fits")
    });
    (t, ind.singularities().into_iter().map(|(v, k)| [v.index() as i64, k as i64]).collect())
}

fn mesh_ops(dir: &Path, out: &Path, name: &str, reps: usize) -> Value {
    let stem = name.trim_end_matches(".obj");
    let (t_load, mesh) = median_time(reps.min(3), || io::load(dir.join(name)).expect("mesh loads"));
    let (t_lap, lap) = median_time(reps, || cotan(&mesh));
    let mut text = String::new();
    let (cols, rows, vals) = (lap.symbolic().col_ptr(), lap.symbolic().row_idx(), lap.val());
    for j in 0..lap.ncols() {
        for p in cols[j]..cols[j + 1] {
            let _ = writeln!(text, "{} {j} {:.17e}", rows[p], vals[p]);
        }
    }
    write_lines(&out.join(format!("{stem}.laplacian.txt")), text);

    // The solve both sides do: L x = b with x₀ = 0, b_i = sin i.
    let rhs: Vec<f64> = (0..mesh.num_vertices()).map(|i| (i as f64).sin()).collect();
    let (t_solve, x) = median_time(reps, || {
        let mut solver = SpdSolver::new(lap.symbolic(), &[0]).expect("square");
        solver.factorize(lap.as_ref()).expect("positive definite");
        solver.solve(&rhs).expect("factorized")
    });
    write_lines(&out.join(format!("{stem}.solve.txt")), x.iter().map(|v| format!("{v:.17e}\n")).collect());

    let (t_defects, k) = median_time(reps, || {
        let angles = intrinsic::corner_angles(&mesh, &mesh.edge_lengths()).expect("valid triangles");
        intrinsic::curvatures(&mesh, &angles)
    });
    write_lines(&out.join(format!("{stem}.defects.txt")), k.iter().map(|(_, v)| format!("{v:.17e}\n")).collect());

    // Transporting a direction: the connection and the parallel field along the dual tree.
    let (t_conn, rho) = median_time(reps, || Connection::of_embedding(&mesh).expect("valid triangles"));
    let (t_transport, _) =
        median_time(reps, || parallel_field(&mesh, &rho, 1, &PropagationOptions::default()).expect("transport"));

    // Singularities of two 4-RoSy fields: the designed one (minimal spec) and a noisy one.
    let chi = mesh.euler_characteristic();
    let sign = if chi > 0 { 1 } else { -1 };
    let sings: Vec<_> = spread_out(&mesh, 4 * chi.unsigned_abs() as usize).into_iter().map(|v| (v, sign)).collect();
    let designed = design(&mesh, &RosySpec::new(4, sings)).expect("design").field;
    let noisy = RosyField::new(
        4,
        FaceData::from_vec((0..mesh.num_faces()).map(|f| ((f as f64) * 12.9898).sin() * 43758.5453 % 6.3).collect()),
    )
    .expect("finite angles");
    let mut fields = Vec::new();
    for (kind, field) in [("designed", &designed), ("noisy", &noisy)] {
        let path = out.join(format!("{stem}.{kind}.rawfield"));
        metrosy_rosy::io::write_rawfield(&path, field, &mesh).expect("rawfield written");
        let (t, s) = singularities(&mesh, field, reps);
        fields.push(json!({ "kind": kind, "rawfield": path, "time": t, "singularities": s }));
    }
    json!({
        "mesh": name, "vertices": mesh.num_vertices(), "faces": mesh.num_faces(),
        "load": t_load,
        "cotan_laplacian": t_lap,
        "cholesky_solve": t_solve,
        "angle_defects": t_defects,
        "connection": t_conn,
        "transport": t_transport,
        "fields": fields,
    })
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(out), Some(reps)) = (args.first(), args.get(1).and_then(|r| r.parse::<usize>().ok())) else {
        eprintln!("usage: peer_ops OUT_DIR REPS MESH.obj...");
        std::process::exit(2);
    };
    // meshes_dir has said why when it is absent.
    let Some(dir) = meshes_dir() else { std::process::exit(2) };
    let out = Path::new(out);
    std::fs::create_dir_all(out).expect("output folder");
    let meshes: Vec<Value> = args[2..].iter().map(|name| mesh_ops(&dir, out, name, reps)).collect();
    println!("{}", serde_json::to_string_pretty(&json!({ "reps": reps, "meshes": meshes })).expect("json"));
}
