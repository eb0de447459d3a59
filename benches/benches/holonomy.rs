//! Tree-cotree basis, holonomy and development of its loops on ~100k-face meshes: a subdivided
//! built-in genus-2 surface, and the shared venus_100k and botijo when found (`METROSY_MESHES`
//! or `../shared/meshes` beside the workspace).

use criterion::{Criterion, criterion_group, criterion_main};
use metrosy_benches::{cholesky_unit, load_shared_mesh};
use metrosy_holonomy::{BasisOptions, Connection, HomologyBasis, develop, holonomy};
use metrosy_mesh::{SurfaceMesh, shapes};
use std::hint::black_box;

fn bench_mesh(c: &mut Criterion, name: &str, mesh: &SurfaceMesh) {
    let lengths = mesh.edge_lengths();
    let options = BasisOptions::default();
    let mut group = c.benchmark_group(format!("holonomy/{name} ({} faces)", mesh.num_faces()));
    group.sample_size(10);
    let mut unit = cholesky_unit(mesh, &lengths);
    group.bench_function("unit: symbolic + numeric Cholesky + solve", |b| b.iter(&mut unit));
    group.bench_function("basis", |b| b.iter(|| HomologyBasis::new(mesh, &lengths, &options).unwrap()));
    let basis = HomologyBasis::new(mesh, &lengths, &options).unwrap();
    group.bench_function("connection + holonomy of the basis", |b| {
        b.iter(|| {
            let rho = Connection::from_lengths(mesh, &lengths).unwrap();
            basis.generators.iter().map(|g| holonomy(&rho, &g.dual_loop).unwrap()).sum::<f64>()
        })
    });
    group.bench_function("develop the basis", |b| {
        b.iter(|| {
            for g in &basis.generators {
                black_box(develop(mesh, &lengths, &g.dual_loop).unwrap());
            }
        })
    });
    group.bench_function("develop_disk (tree-cotree cut)", |b| {
        b.iter(|| metrosy_holonomy::develop_disk(mesh, &lengths, basis.cut_graph()).unwrap())
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    let genus2 = shapes::subdivide(&shapes::subdivide(&shapes::genus_surface(2, 8)));
    bench_mesh(c, "genus2", &genus2);
    for name in ["venus_100k.obj", "botijo.obj"] {
        if let Some(mesh) = load_shared_mesh(name) {
            bench_mesh(c, name, &mesh);
        }
    }
}

criterion_group!(holonomy_benches, benches);
criterion_main!(holonomy_benches);
