//! Exact metrics on every manifold mesh (issue: robustness): with intrinsic Delaunay flips,
//! vertex scaling meets random valid cone specs for N = 4 and N = 6 on every manifold mesh of
//! the shared folder and on the repaired teapot and Stanford bunny, to 1e-10 on the input
//! triangulation; the designs built on those metrics use them (no fallback) and are exact.

use metrosy_mesh::repair;
use metrosy_mesh::{SurfaceMesh, VertexId, io};
use metrosy_metric::{ConeSpec, NewtonOptions, Triangulation, vertex_scaling};
use metrosy_rosy::{DesignOptions, MetricSource, RosySpec, design_with};
use metrosy_tests::meshes_dir;

/// A SplitMix64 stream: reproducible "random" specs.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// A random valid spec: on a closed mesh Σk = χN, made of |χ|N singularities of the sign of χ
/// at random interior vertices plus random ± pairs (and, for χ < 0, sometimes all of it at one
/// vertex); on a mesh with boundary (lengths fixed there) random ± singularities inside.
fn random_spec(mesh: &SurfaceMesh, n: u32, rng: &mut Rng) -> Vec<(VertexId, i32)> {
    let interior: Vec<VertexId> = mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)).collect();
    let mut taken = std::collections::HashSet::new();
    let mut pick = |rng: &mut Rng| loop {
        let v = interior[rng.below(interior.len())];
        if taken.insert(v) {
            return v;
        }
    };
    let closed = mesh.num_boundary_halfedges() == 0;
    let chi = mesh.euler_characteristic();
    let mut spec = Vec::new();
    if closed && chi < 0 && rng.below(3) == 0 {
        spec.push((pick(rng), (chi * i64::from(n)) as i32));
    } else if closed {
        let sign = if chi > 0 { 1 } else { -1 };
        for _ in 0..chi.unsigned_abs() as usize * n as usize {
            spec.push((pick(rng), sign));
        }
    }
    for i in 0..2 * (1 + rng.below(3)) {
        spec.push((pick(rng), if i % 2 == 0 { 1 } else { -1 }));
    }
    spec
}

fn manifold_meshes(dir: &std::path::Path) -> Vec<(String, SurfaceMesh)> {
    let index = std::fs::read_to_string(dir.join("INDEX.md")).unwrap();
    let mut out: Vec<(String, SurfaceMesh)> = index
        .lines()
        .filter_map(|l| l.strip_prefix("| ")?.split(" |").next())
        .filter(|f| f.ends_with(".obj") && !f.starts_with("bad/"))
        .map(|f| (f.to_string(), io::load(dir.join(f)).unwrap()))
        .collect();
    for name in ["teapot.obj", "stanford_bunny.obj"] {
        let soup: repair::Soup = io::read_source(dir.join("bad").join(name)).unwrap().into();
        let (soup, _) = repair::weld(&soup, 0.0);
        let (soup, _) = repair::split_pinched_vertices(&soup);
        let (soup, _) = repair::drop_unreferenced(&soup);
        out.push((format!("bad/{name} (repaired)"), soup.build().unwrap()));
    }
    out
}

#[test]
fn every_manifold_mesh_gets_its_exact_cone_metric_and_an_exact_design() {
    let Some(dir) = meshes_dir() else { return };
    let meshes = manifold_meshes(&dir);
    assert!(meshes.len() >= 15, "{} meshes", meshes.len());
    let mut rng = Rng(2026);
    let mut flipped = 0;
    for (name, mesh) in &meshes {
        for n in [4, 6] {
            let sings = random_spec(mesh, n, &mut rng);
            let cones = ConeSpec::from_cones(mesh, &sings, n).unwrap();
            let metric = vertex_scaling(mesh, &mesh.edge_lengths(), &cones, &NewtonOptions::default())
                .unwrap_or_else(|e| panic!("{name} N = {n} {sings:?}: {e}"));
            assert!(metric.max_residual <= 1e-10, "{name} N = {n}: residual {}", metric.max_residual);
            if let Triangulation::IntrinsicDelaunay { flips } = metric.triangulation {
                flipped += usize::from(flips > 0);
            }
            println!(
                "{name} N = {n}: {} singularities, {} iterations, residual {:.1e}, {:?}, {} folded faces",
                sings.len(),
                metric.iterations,
                metric.max_residual,
                metric.triangulation,
                metric.folded_faces.len()
            );
            // Refined where a vertex or region of the embedding cannot carry the spec, the design
            // is exact vertex by vertex, on the flat cone source.
            let options = DesignOptions::default().with_refine(true);
            let d = design_with(mesh, &RosySpec::new(n, sings.clone()), &options, |_| {}).unwrap();
            assert_eq!(d.source, MetricSource::FlatCone, "{name} N = {n}: {:?}", d.fallback);
            assert!(d.is_exact(), "{name} N = {n}: {:?}", d.comparison);
        }
    }
    assert!(flipped > 0, "some spec needs flips");
}
