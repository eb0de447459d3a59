//! The shared bad meshes that can be repaired (teapot: weld and split its pinch vertex;
//! stanford_bunny: drop its unreferenced vertices) design exactly after the repair.

use metrosy_mesh::{SurfaceMesh, VertexId};
use metrosy_rosy::{RosySpec, design};
use metrosy_tests::repaired_shared_mesh;

fn spread_out(mesh: &SurfaceMesh, count: usize) -> Vec<VertexId> {
    metrosy_tests::spread_out(mesh, count, 0)
}

#[test]
fn repaired_teapot_and_bunny_design_exactly() {
    for name in ["teapot.obj", "stanford_bunny.obj"] {
        let Some(mesh) = repaired_shared_mesh(name) else { return };
        // Every component of both has boundary, so any interior spec is admissible.
        let pts = spread_out(&mesh, 6);
        let sings: Vec<_> = pts.iter().enumerate().map(|(i, &v)| (v, if i % 2 == 0 { 1 } else { -1 })).collect();
        for n in [1u32, 4] {
            let d = design(&mesh, &RosySpec::new(n, sings.clone())).unwrap_or_else(|e| panic!("{name} N={n}: {e}"));
            assert!(d.is_exact(), "{name} N={n}: {:?}", d.comparison);
        }
    }
}
