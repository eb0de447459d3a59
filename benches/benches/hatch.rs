//! Pen-and-ink hatching (issue 17) of the shared venus_100k (100k faces) in an 800×400 picture
//! of two views, with a designed cross field (eight +1/4 singularities spread out). Baseline of
//! the same run: rendering the shaded mesh at the same size (one z-buffer pass per view).

use criterion::{Criterion, criterion_group, criterion_main};
use metrosy_benches::load_shared_mesh;
use metrosy_hatch::{HatchOptions, hatch};
use metrosy_mesh::VertexId;
use metrosy_render::{RenderOptions, Scene, render};
use metrosy_rosy::{RosySpec, design};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let Some(mesh) = load_shared_mesh("venus_100k.obj") else {
        eprintln!("venus_100k.obj absent: hatch benchmark skipped");
        return;
    };
    let spec: Vec<(VertexId, i32)> = metrosy_tests::spread_out(&mesh, 8, 0).into_iter().map(|v| (v, 1)).collect();
    let d = design(&mesh, &RosySpec::new(4, spec)).expect("design");
    let singular: Vec<VertexId> = d.report.singularities.iter().map(|s| s.vertex).collect();
    let render_options = RenderOptions::default().with_size(800, 400);
    let options = HatchOptions::default().with_render(render_options.clone());
    let mut group = c.benchmark_group(format!("hatch/venus_100k ({} faces)", mesh.num_faces()));
    group.sample_size(10);
    group.bench_function("unit: render the shaded mesh", |b| {
        b.iter(|| black_box(render(&Scene::new(&mesh), &render_options).unwrap()))
    });
    group.bench_function("hatch (strokes + outlines)", |b| {
        b.iter(|| black_box(hatch(&mesh, &d.field, &singular, &options).unwrap()))
    });
    let h = hatch(&mesh, &d.field, &singular, &options).unwrap();
    group.bench_function("SVG and PNG of the strokes", |b| b.iter(|| black_box((h.svg(), h.image()))));
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
