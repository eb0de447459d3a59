//! Harmonic editing (DESIGN §3.5) on ~20k-face meshes: a built-in genus-2 surface, and the
//! shared amphora (20k faces, genus 2) when found (`METROSY_MESHES` or `../shared/meshes`
//! beside the workspace). An edit that moves a constraint is a solve; adding or removing one is
//! a numeric refactorization and a solve. Goal: an edit within 5 ms on 20k faces.

use criterion::{Criterion, criterion_group, criterion_main};
use metrosy_benches::load_shared_mesh;
use metrosy_mesh::{FaceId, SurfaceMesh, shapes};
use metrosy_rosy::editor::EditorOptions;
use metrosy_rosy::propagate::{PropagationOptions, parallel_field};
use metrosy_rosy::{Editor, MetricView};
use std::hint::black_box;

fn bench_mesh(c: &mut Criterion, name: &str, mesh: &SurfaceMesh) {
    let metric = MetricView::of_embedding(mesh).unwrap();
    let field = parallel_field(mesh, metric.connection(), 4, &PropagationOptions::default()).unwrap().field;
    let options = EditorOptions::default();
    let nf = mesh.num_faces();
    let constrained: Vec<FaceId> = (0..5).map(|i| FaceId((i * nf / 5) as u32)).collect();
    let mut group = c.benchmark_group(format!("editor/{name} ({nf} faces)"));
    group.sample_size(20);
    group.bench_function("new (Laplacian + symbolic analysis)", |b| {
        b.iter(|| Editor::new(mesh, field.clone(), metric.connection(), &options).unwrap())
    });
    let mut editor = Editor::new(mesh, field.clone(), metric.connection(), &options).unwrap();
    for (i, &f) in constrained.iter().enumerate() {
        editor.set_orientation_angle(f, i as f64).unwrap();
    }
    editor.field().unwrap();
    let mut angle = 0.0;
    group.bench_function("move a constraint (solve + edited field + topology check)", |b| {
        b.iter(|| {
            angle += 0.01;
            editor.set_orientation_angle(constrained[0], angle).unwrap();
            black_box(editor.field().unwrap())
        })
    });
    let extra = FaceId((nf / 2 + 7) as u32);
    group.bench_function("add or remove a constraint (refactor + solve + field)", |b| {
        b.iter(|| {
            if !editor.remove_orientation(extra).unwrap() {
                editor.set_orientation_angle(extra, 0.3).unwrap();
            }
            black_box(editor.field().unwrap())
        })
    });
    for (i, &f) in constrained.iter().enumerate() {
        editor.set_length(f, 1.0 + i as f64).unwrap();
    }
    editor.field().unwrap();
    group.bench_function("move orientation and length (two solves)", |b| {
        b.iter(|| {
            angle += 0.01;
            editor.set_orientation_angle(constrained[1], angle).unwrap();
            editor.set_length(constrained[1], 1.0 + angle.sin().abs()).unwrap();
            black_box(editor.field().unwrap())
        })
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    let genus2 = shapes::subdivide(&shapes::genus_surface(2, 8));
    bench_mesh(c, "genus2", &genus2);
    if let Some(mesh) = load_shared_mesh("amphora.obj") {
        bench_mesh(c, "amphora", &mesh);
    }
}

criterion_group!(editor, benches);
criterion_main!(editor);
