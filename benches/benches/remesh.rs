//! Remeshing end to end (flat cone metric without flips, cut, layout, quantization, extraction;
//! the Hausdorff measure left out) on subdivided spheres with the eight cones of a cube, into
//! about 5000 quads.

use criterion::{Criterion, criterion_group, criterion_main};
use metrosy_mesh::nalgebra::Vector3;
use metrosy_mesh::{SurfaceMesh, VertexId, shapes};
use metrosy_remesh::{Lattice, RemeshOptions, Size, remesh};

/// The vertices nearest to a cube's corners.
fn cube_cones(mesh: &SurfaceMesh) -> Vec<(VertexId, i32)> {
    let mut out = Vec::new();
    for s in 0..8 {
        let d = Vector3::new([-1.0, 1.0][s & 1], [-1.0, 1.0][(s >> 1) & 1], [-1.0, 1.0][s >> 2]);
        let v = mesh
            .vertices()
            .max_by(|&a, &b| mesh.position(a).coords.dot(&d).total_cmp(&mesh.position(b).coords.dot(&d)))
            .expect("vertices");
        out.push((v, 1));
    }
    out
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("remesh");
    group.sample_size(10);
    for level in [5, 6] {
        let mesh = shapes::icosphere(level);
        let (spec, _) = Lattice::Square.spec_from_sings(&mesh, 4, &cube_cones(&mesh)).unwrap();
        let options = RemeshOptions::default().with_size(Size::Faces(5000)).with_hausdorff_samples(0);
        let r = remesh(&mesh, &spec, &options).unwrap();
        eprintln!(
            "icosphere({level}): {} faces in, {} quads out, {} irregular, {:?}",
            mesh.num_faces(),
            r.measures.faces,
            r.measures.irregular_vertices,
            r.timings
        );
        group.bench_function(format!("icosphere({level}) {} faces -> 5000 quads", mesh.num_faces()), |b| {
            b.iter(|| remesh(&mesh, &spec, &options).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
