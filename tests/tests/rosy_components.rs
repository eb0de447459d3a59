//! Several components in one mesh: Poincaré–Hopf per component, each component designed.

use metrosy_mesh::nalgebra::Vector3;
use metrosy_mesh::{SurfaceMesh, VertexId, shapes};
use metrosy_rosy::{DesignError, RosySpec, design};

/// A sphere and a genus-2 surface side by side in one mesh, and the vertex offset of the second.
fn two_pieces() -> (SurfaceMesh, u32) {
    let a = shapes::icosphere(3);
    let b = shapes::genus_surface(2, 3);
    let offset = a.num_vertices() as u32;
    let mut positions = a.positions().as_slice().to_vec();
    positions.extend(b.positions().as_slice().iter().map(|p| p + Vector3::new(10.0, 0.0, 0.0)));
    let mut triangles = a.triangles();
    triangles.extend(b.triangles().iter().map(|t| t.map(|v| v + offset)));
    (SurfaceMesh::new(positions, triangles).unwrap(), offset)
}

#[test]
fn each_component_gets_its_own_singularities() {
    let (mesh, offset) = two_pieces();
    assert_eq!(mesh.components().components.len(), 2);
    // Sphere: χ = 2 → eight +1/4; genus 2: χ = −2 → eight −1/4.
    let mut sings: Vec<_> = [0u32, 100, 200, 300, 400, 500, 600, 641].map(|v| (VertexId(v), 1)).to_vec();
    sings.extend((0..8).map(|i| (VertexId(offset + 50 * i), -1)));
    let d = design(&mesh, &RosySpec::new(4, sings)).unwrap();
    assert!(d.is_exact(), "{:?}", d.comparison);
    assert_eq!(d.report.components.len(), 2);
    assert!(d.report.poincare_hopf_holds());
    assert_eq!(d.loops.len(), 4, "2g = 4 handle loops, all on the second piece");
}

#[test]
fn poincare_hopf_is_checked_per_component() {
    let (mesh, offset) = two_pieces();
    // Σ k = 0 = N·χ for the whole mesh, but −8 on the sphere (needs +8) and +8 on the other piece.
    let mut sings: Vec<_> = [0u32, 100, 200, 300, 400, 500, 600, 641].map(|v| (VertexId(v), -1)).to_vec();
    sings.extend((0..8).map(|i| (VertexId(offset + 50 * i), 1)));
    match design(&mesh, &RosySpec::new(4, sings)) {
        Err(DesignError::PoincareHopf { component: 0, sum: -8, n: 4, chi: 2 }) => {}
        other => panic!("expected Poincaré–Hopf on component 0, got {other:?}"),
    }
}
