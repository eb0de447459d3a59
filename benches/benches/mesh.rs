//! Loading meshes: our OBJ reader plus validation and halfedge construction, next to tobj's
//! parse alone of the same file.

use criterion::{Criterion, criterion_group, criterion_main};
use metrosy_benches::mesh_file;
use metrosy_mesh::{io, shapes};
use std::hint::black_box;
use std::path::Path;

fn tobj_parse(path: &Path) -> usize {
    let opts = tobj::LoadOptions { single_index: false, triangulate: true, ..Default::default() };
    let (models, _) = tobj::load_obj(path, &opts).expect("tobj parses the file");
    models.iter().map(|m| m.mesh.indices.len()).sum()
}

fn bench_file(c: &mut Criterion, name: &str, path: &Path) {
    let mut g = c.benchmark_group(name);
    g.sample_size(10);
    g.bench_function("tobj parse", |b| b.iter(|| black_box(tobj_parse(path))));
    g.bench_function("read_source", |b| b.iter(|| black_box(io::read_source(path).unwrap().triangles.len())));
    g.bench_function("load (read + validate + build)", |b| b.iter(|| black_box(io::load(path).unwrap().num_edges())));
    g.finish();
}

fn loading(c: &mut Criterion) {
    if let Some(path) = mesh_file("venus_100k.obj") {
        bench_file(c, "venus_100k", &path);
    }
    // 2 · 250 · 500 quads' triangles, subdivided once: 1M faces.
    let big = shapes::subdivide(&shapes::torus(3.0, 1.0, 250, 500));
    let path = std::env::temp_dir().join(format!("metrosy-bench-{}-1m.obj", std::process::id()));
    io::save(&path, big.positions().as_slice(), &big.triangles()).expect("temp file is writable");
    bench_file(c, &format!("subdivided_{}k", big.num_faces() / 1000), &path);
    let _ = std::fs::remove_file(&path);
}

criterion_group!(benches, loading);
criterion_main!(benches);
