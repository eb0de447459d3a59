//! The whole design against the baseline unit (one Cholesky factorization + solve of the same
//! cotan Laplacian), on the shared amphora (the paper's Table 1: 20k faces, genus 2, the paper
//! spends 0.27 s on compensation) and venus_100k: design end to end, the compensation alone.

use criterion::{Criterion, criterion_group, criterion_main};
use metrosy_benches::{cholesky_unit, load_shared_mesh, spread_out};
use metrosy_mesh::SurfaceMesh;
use metrosy_rosy::compensation::{BoundOptions, bounded_compensation, vertex_targets};
use metrosy_rosy::{MetricView, RosySpec, design};
use std::hint::black_box;

fn bench_mesh(c: &mut Criterion, name: &str, mesh: &SurfaceMesh) {
    let chi = mesh.euler_characteristic();
    let sign = if chi > 0 { 1 } else { -1 };
    let sings: Vec<_> = spread_out(mesh, 4 * chi.unsigned_abs() as usize).into_iter().map(|v| (v, sign)).collect();
    let spec = RosySpec::new(4, sings.clone());
    let d = design(mesh, &spec).expect("design");
    eprintln!(
        "{name}: source {:?}{}, exact {}, stages {:?}",
        d.source,
        d.fallback.as_ref().map(|f| format!(" ({f})")).unwrap_or_default(),
        d.is_exact(),
        d.timings
    );
    let mut group = c.benchmark_group(format!("design/{name} ({} faces)", mesh.num_faces()));
    group.sample_size(10);
    let mut unit = cholesky_unit(mesh, &mesh.edge_lengths());
    group.bench_function("unit: symbolic + numeric Cholesky + solve", |b| b.iter(&mut unit));
    group.bench_function("design, 4-RoSy minimal spec", |b| b.iter(|| black_box(design(mesh, &spec).unwrap())));
    let view = MetricView::of_embedding(mesh).unwrap();
    let targets = vertex_targets(mesh, &view, 4, &sings).unwrap();
    group.bench_function("bounded compensation in 3D (no loops)", |b| {
        b.iter(|| black_box(bounded_compensation(mesh, &targets, &[], &BoundOptions::for_order(4)).unwrap()))
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    for name in ["amphora.obj", "venus_100k.obj"] {
        if let Some(mesh) = load_shared_mesh(name) {
            bench_mesh(c, name, &mesh);
        }
    }
}

criterion_group!(design_benches, benches);
criterion_main!(design_benches);
