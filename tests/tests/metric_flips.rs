//! Exact metrics on every manifold mesh (issue: robustness): with intrinsic Delaunay flips,
//! vertex scaling meets random valid cone specs for N = 4 and N = 6 on every manifold mesh of
//! the shared folder and on the repaired teapot and Stanford bunny, to 1e-10 on the input
//! triangulation; the designs built on those metrics use them (no fallback) and are exact.

use metrosy_mesh::SurfaceMesh;
use metrosy_metric::{ConeSpec, NewtonOptions, Triangulation, vertex_scaling};
use metrosy_rosy::{DesignOptions, MetricSource, RosySpec, design_with};
use metrosy_tests::{Rng, load_shared_mesh, meshes_dir, random_spec, read_index, repaired_shared_mesh};

/// Every good mesh of `INDEX.md` in its order, then the repaired teapot and Stanford bunny.
fn manifold_meshes(dir: &std::path::Path) -> Option<Vec<(String, SurfaceMesh)>> {
    let mut out = Vec::new();
    for row in read_index(dir).into_iter().filter(|r| r.file.ends_with(".obj") && !r.file.starts_with("bad/")) {
        out.push((row.file.clone(), load_shared_mesh(&row.file)?));
    }
    for name in ["teapot.obj", "stanford_bunny.obj"] {
        out.push((format!("bad/{name} (repaired)"), repaired_shared_mesh(name)?));
    }
    Some(out)
}

#[test]
fn every_manifold_mesh_gets_its_exact_cone_metric_and_an_exact_design() {
    let Some(meshes) = meshes_dir().and_then(|dir| manifold_meshes(&dir)) else { return };
    assert!(meshes.len() >= 15, "{} meshes", meshes.len());
    let mut rng = Rng::new(2026);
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
