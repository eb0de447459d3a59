//! Quantization on the regression shapes: integer translations, cones on lattice points, no flip.

mod common;

use metrosy_mesh::{SurfaceMesh, VertexId, shapes};
use metrosy_remesh::Lattice;
use metrosy_remesh::layout::SeamlessLayout;
use metrosy_remesh::quantize::{QuantizeOptions, Quantized, quantize};

fn run(mesh: &SurfaceMesh, lattice: Lattice, cones: &[(VertexId, i32)], faces: f64) -> (SeamlessLayout, Quantized) {
    let (layout, vs, h) = common::layout_for(mesh, lattice, cones, faces);
    let q = quantize(mesh, &layout, &vs, &QuantizeOptions::default().with_size(h))
        .unwrap_or_else(|e| panic!("{lattice:?} {} cones: {e}", cones.len()));
    (layout, q)
}

/// Independent checks of an integer-grid map: cones at lattice points, transitions integral
/// and satisfied, every parameter triangle positively oriented.
fn check(mesh: &SurfaceMesh, layout: &SeamlessLayout, q: &Quantized, cones: &[VertexId]) {
    let einv = layout.lattice.inverse_basis_matrix();
    for (c, v) in layout.copy_vertex.iter().enumerate() {
        if cones.contains(v) {
            let l = einv * q.copy_uv[c];
            assert!((l.x - l.x.round()).abs() < 1e-9 && (l.y - l.y.round()).abs() < 1e-9, "cone {v} at {l:?}");
        }
    }
    assert!(q.max_integer_error < 1e-9, "{}", q.max_integer_error);
    assert!(q.max_transition_residual < 1e-9, "{}", q.max_transition_residual);
    let corners = q.corners(mesh, layout);
    for f in mesh.faces() {
        let [a, b, c] = corners[f];
        let area = (b - a).perp(&(c - a));
        assert!(area > 0.0, "face {f} flipped: {area}");
    }
}

#[test]
fn cube_and_torus_quantize_on_the_square_lattice() {
    let (m, c) = common::cube_cones(3);
    let cones: Vec<_> = c.iter().map(|&v| (v, 1)).collect();
    for faces in [24.0, 54.0, 96.0, 150.0, 600.0] {
        let (l, q) = run(&m, Lattice::Square, &cones, faces);
        check(&m, &l, &q, &c);
        println!(
            "cube {faces}: {} integer unknowns, {} rounds, energy {:.3}",
            q.integer_unknowns, q.rounds, q.relative_energy
        );
    }
    let t = shapes::torus(3.0, 1.0, 48, 16);
    let (l, q) = run(&t, Lattice::Square, &[], 200.0);
    check(&t, &l, &q, &[]);
}

#[test]
fn octahedron_and_icosahedron_quantize_on_the_triangular_lattice() {
    let (m, c) = common::octahedron_cones(3);
    let cones: Vec<_> = c.iter().map(|&v| (v, 2)).collect();
    let (l, q) = run(&m, Lattice::Triangular, &cones, 200.0);
    check(&m, &l, &q, &c);
    let (m, c) = common::icosahedron_cones(3);
    let cones: Vec<_> = c.iter().map(|&v| (v, 1)).collect();
    let (l, q) = run(&m, Lattice::Triangular, &cones, 320.0);
    check(&m, &l, &q, &c);
}
