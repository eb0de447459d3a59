//! Flat cone metric solvers against the cost of one sparse Cholesky factorization and solve of
//! the same cotan Laplacian (the "unit"), on real meshes (`METROSY_MESHES` or the shared folder
//! beside the workspace) or, when they are absent, on a built-in genus-2 surface.

use criterion::{Criterion, criterion_group, criterion_main};
use metrosy_benches::{cholesky_unit, load_shared_mesh, smooth_factor_target};
use metrosy_mesh::{SurfaceMesh, VertexId, intrinsic, sampling, shapes};
use metrosy_metric::{ConeSpec, NewtonOptions, linear_scaling, ricci_flow, vertex_scaling};

/// `count` cones of index `k/4`, spread by farthest-point sampling over the vertices whose
/// one-ring triangles are all acute (so that no flips are needed).
fn cones(mesh: &SurfaceMesh, count: usize, k: i32) -> ConeSpec {
    let angles = intrinsic::corner_angles(mesh, &mesh.edge_lengths()).unwrap();
    let acute: Vec<VertexId> = mesh
        .vertices()
        .filter(|&v| mesh.vertex_faces(v).flat_map(|f| mesh.face_halfedges(f)).all(|h| angles[h] < 1.5))
        .collect();
    let spread = sampling::farthest_points(mesh, &acute, acute[0], count).expect("enough acute vertices");
    let chosen: Vec<_> = spread.into_iter().map(|v| (v, k)).collect();
    ConeSpec::from_cones(mesh, &chosen, 4).unwrap()
}

fn bench_mesh(c: &mut Criterion, name: &str, mesh: &SurfaceMesh, spec: &ConeSpec) {
    let lengths = mesh.edge_lengths();
    let options = NewtonOptions::default();
    let mut unit = cholesky_unit(mesh, &lengths);
    match (vertex_scaling(mesh, &lengths, spec, &options), ricci_flow(mesh, &lengths, spec, &options)) {
        (Ok(a), Ok(b)) => eprintln!(
            "{name}: V = {}, CETM {} iterations ({:e}), Ricci flow {} iterations ({:e})",
            mesh.num_vertices(),
            a.iterations,
            a.max_residual,
            b.iterations,
            b.max_residual
        ),
        (a, b) => eprintln!("{name}: CETM {:?}, Ricci flow {:?}", a.err(), b.err()),
    }
    let mut group = c.benchmark_group(format!("metric/{name}"));
    group.sample_size(10);
    group.bench_function("unit: symbolic + numeric Cholesky + solve", |b| b.iter(&mut unit));
    group.bench_function("linear scaling", |b| b.iter(|| linear_scaling(mesh, &lengths, spec).unwrap()));
    group.bench_function("CETM", |b| b.iter(|| vertex_scaling(mesh, &lengths, spec, &options)));
    group.bench_function("Ricci flow", |b| b.iter(|| ricci_flow(mesh, &lengths, spec, &options)));
    group.finish();
}

fn metric(c: &mut Criterion) {
    match load_shared_mesh("amphora.obj") {
        // Genus 2: eight cones of index −1/4 sum to 2πχ = −4π.
        Some(mesh) => bench_mesh(c, "amphora", &mesh, &cones(&mesh, 8, -1)),
        None => {
            let mesh = shapes::genus_surface(2, 4);
            bench_mesh(c, "genus_surface(2, 4)", &mesh, &cones(&mesh, 8, -1));
        }
    }
    if let Some(mesh) = load_shared_mesh("venus_100k.obj") {
        // Flattening venus_100k to cones is blocked by its caps (corner angles near 170°) until
        // intrinsic flips exist; time instead the recovery of a smooth conformal factor, a full
        // Newton solve at the same size.
        bench_mesh(c, "venus_100k (smooth conformal factor)", &mesh, &smooth_factor_target(&mesh));
    }
}

criterion_group!(benches, metric);
criterion_main!(benches);
