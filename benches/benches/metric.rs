//! Flat cone metric solvers against the cost of one sparse Cholesky factorization and solve of
//! the same cotan Laplacian (the "unit"), on real meshes (`METROSY_MESHES` or the shared folder
//! beside the workspace) or, when they are absent, on a built-in genus-2 surface.

use criterion::{Criterion, criterion_group, criterion_main};
use metrosy_mesh::nalgebra::Point3;
use metrosy_mesh::{SurfaceMesh, VertexId, intrinsic, shapes};
use metrosy_metric::{
    ConeSpec, LaplacianPattern, NewtonOptions, SpdSolver, linear_scaling, ricci_flow, vertex_scaling,
};
use std::path::PathBuf;

// TODO: replace by metrosy_mesh::io once merged.
fn load(name: &str) -> Option<SurfaceMesh> {
    let dir = std::env::var_os("METROSY_MESHES")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/meshes"));
    let text = std::fs::read_to_string(dir.join(name)).ok()?;
    let (mut points, mut tris) = (Vec::new(), Vec::new());
    for line in text.lines() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let c: Vec<f64> = it.take(3).filter_map(|x| x.parse().ok()).collect();
                points.push(Point3::new(c[0], c[1], c[2]));
            }
            Some("f") => {
                let idx: Vec<u32> =
                    it.filter_map(|x| x.split('/').next()?.parse::<u32>().ok().map(|i| i - 1)).collect();
                for k in 1..idx.len().saturating_sub(1) {
                    tris.push([idx[0], idx[k], idx[k + 1]]);
                }
            }
            _ => {}
        }
    }
    SurfaceMesh::new(points, tris).ok()
}

/// `count` cones of index `k/4`, spread by farthest-point sampling over the vertices whose
/// one-ring triangles are all acute (so that no flips are needed).
fn cones(mesh: &SurfaceMesh, count: usize, k: i32) -> ConeSpec {
    let angles = intrinsic::corner_angles(mesh, &mesh.edge_lengths()).unwrap();
    let acute: Vec<VertexId> = mesh
        .vertices()
        .filter(|&v| mesh.vertex_faces(v).flat_map(|f| mesh.face_halfedges(f)).all(|h| angles[h] < 1.5))
        .collect();
    let p = mesh.positions();
    let mut dist: Vec<f64> = acute.iter().map(|&v| (p[v] - p[acute[0]]).norm()).collect();
    let mut chosen = vec![(acute[0], k)];
    while chosen.len() < count {
        let far = (0..dist.len()).max_by(|&a, &b| dist[a].total_cmp(&dist[b])).unwrap();
        chosen.push((acute[far], k));
        for (d, &w) in dist.iter_mut().zip(&acute) {
            *d = d.min((p[w] - p[acute[far]]).norm());
        }
    }
    ConeSpec::from_cones(mesh, &chosen, 4).unwrap()
}

/// The curvature of `e^{(u_i+u_j)/2} ℓ_ij` for a smooth `u` of amplitude 0.5 over the mesh.
fn smooth_factor_target(mesh: &SurfaceMesh) -> ConeSpec {
    let l = mesh.edge_lengths();
    let d = mesh.bounding_diagonal();
    let u: Vec<f64> = mesh.vertices().map(|v| 0.5 * (3.0 * mesh.position(v).x / d).sin()).collect();
    let scaled: metrosy_mesh::EdgeData<f64> = mesh
        .edges()
        .map(|e| {
            let [i, j] = mesh.edge_vertices(e);
            (0.5 * (u[i.index()] + u[j.index()])).exp() * l[e]
        })
        .collect();
    let k = intrinsic::curvatures(mesh, &intrinsic::corner_angles(mesh, &scaled).unwrap());
    ConeSpec::new(mesh, k, metrosy_metric::Boundary::FixedLengths).unwrap()
}

fn bench_mesh(c: &mut Criterion, name: &str, mesh: &SurfaceMesh, spec: &ConeSpec) {
    let lengths = mesh.edge_lengths();
    let options = NewtonOptions::default();
    let angles = intrinsic::corner_angles(mesh, &lengths).unwrap();
    let mut pattern = LaplacianPattern::new(mesh);
    pattern.fill(&intrinsic::cotan_weights(mesh, &angles));
    let rhs: Vec<f64> = (0..mesh.num_vertices()).map(|i| (i as f64).sin()).collect();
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
    group.bench_function("unit: symbolic + numeric Cholesky + solve", |b| {
        b.iter(|| {
            let mut solver = SpdSolver::new(pattern.matrix().symbolic(), &[0]).unwrap();
            solver.factorize_values(pattern.values()).unwrap();
            solver.solve(&rhs).unwrap()
        })
    });
    group.bench_function("linear scaling", |b| b.iter(|| linear_scaling(mesh, &lengths, spec).unwrap()));
    group.bench_function("CETM", |b| b.iter(|| vertex_scaling(mesh, &lengths, spec, &options)));
    group.bench_function("Ricci flow", |b| b.iter(|| ricci_flow(mesh, &lengths, spec, &options)));
    group.finish();
}

fn metric(c: &mut Criterion) {
    match load("amphora.obj") {
        // Genus 2: eight cones of index −1/4 sum to 2πχ = −4π.
        Some(mesh) => bench_mesh(c, "amphora", &mesh, &cones(&mesh, 8, -1)),
        None => {
            let mesh = shapes::genus_surface(2, 4);
            bench_mesh(c, "genus_surface(2, 4)", &mesh, &cones(&mesh, 8, -1));
        }
    }
    if let Some(mesh) = load("venus_100k.obj") {
        // Flattening venus_100k to cones is blocked by its caps (corner angles near 170°) until
        // intrinsic flips exist; time instead the recovery of a smooth conformal factor, a full
        // Newton solve at the same size.
        bench_mesh(c, "venus_100k (smooth conformal factor)", &mesh, &smooth_factor_target(&mesh));
    }
}

criterion_group!(benches, metric);
criterion_main!(benches);
