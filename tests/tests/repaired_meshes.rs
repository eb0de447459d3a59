//! The shared bad meshes that can be repaired (teapot: weld and split its pinch vertex;
//! stanford_bunny: drop its unreferenced vertices) design exactly after the repair.

use metrosy_mesh::repair::{self, Soup};
use metrosy_mesh::{SurfaceMesh, VertexId, io};
use metrosy_rosy::{RosySpec, design};
use metrosy_tests::meshes_dir;

fn repaired(name: &str) -> Option<SurfaceMesh> {
    let dir = meshes_dir()?;
    let soup: Soup = io::read_source(dir.join("bad").join(name)).expect("readable").into();
    let before = metrosy_mesh::validate(&soup.positions, &soup.triangles);
    assert!(!before.problems.is_empty(), "{name} has problems before the repair");
    let (soup, _) = repair::weld(&soup, 0.0);
    let (soup, pinch) = repair::split_pinched_vertices(&soup);
    let (soup, _) = repair::drop_unreferenced(&soup);
    eprintln!("{name}: {} pinch vertices split", pinch.split.len());
    let mesh = soup.build().expect("repaired mesh builds");
    assert!(mesh.warnings().is_empty(), "{name}: {:?}", mesh.warnings());
    Some(mesh)
}

fn spread_out(mesh: &SurfaceMesh, count: usize) -> Vec<VertexId> {
    metrosy_tests::spread_out(mesh, count, 0)
}

#[test]
fn repaired_teapot_and_bunny_design_exactly() {
    for name in ["teapot.obj", "stanford_bunny.obj"] {
        let Some(mesh) = repaired(name) else { return };
        // Every component of both has boundary, so any interior spec is admissible.
        let pts = spread_out(&mesh, 6);
        let sings: Vec<_> = pts.iter().enumerate().map(|(i, &v)| (v, if i % 2 == 0 { 1 } else { -1 })).collect();
        for n in [1u32, 4] {
            let d = design(&mesh, &RosySpec::new(n, sings.clone())).unwrap_or_else(|e| panic!("{name} N={n}: {e}"));
            assert!(d.is_exact(), "{name} N={n}: {:?}", d.comparison);
        }
    }
}
