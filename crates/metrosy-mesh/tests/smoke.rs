//! Smoke test of the built-in shapes' topology and Gauss–Bonnet.

use metrosy_mesh::{intrinsic, shapes};

#[test]
fn builtin_topology() {
    let s = shapes::icosphere(2);
    assert_eq!((s.num_faces(), s.euler_characteristic(), s.genus()), (320, 2, 0));
    let t = shapes::torus(3.0, 1.0, 20, 10);
    assert_eq!((t.euler_characteristic(), t.genus(), t.num_boundary_loops()), (0, 1, 0));
    for g in 1..=5 {
        let m = shapes::genus_surface(g, 2);
        assert_eq!(m.genus(), g as i64, "genus {g}");
        assert!(m.warnings().is_empty());
        let k = intrinsic::curvatures(&m, &intrinsic::corner_angles(&m, &m.edge_lengths()).unwrap());
        assert!(intrinsic::gauss_bonnet_defect(&m, &k).abs() < 1e-9);
        println!("genus {g}: {} faces", m.num_faces());
    }
    let sub = shapes::subdivide(&t);
    assert_eq!((sub.num_faces(), sub.genus()), (4 * t.num_faces(), 1));
    // Disks and rings: χ = 1 with one boundary loop, χ = 0 with two; flat, so all curvature
    // sits on the boundary (four right angles; two circles turning ±2π).
    let g = shapes::grid(6);
    assert_eq!((g.num_faces(), g.euler_characteristic(), g.num_boundary_loops()), (72, 1, 1));
    let a = shapes::annulus(1.0, 2.0, 24, 3);
    assert_eq!((a.num_faces(), a.euler_characteristic(), a.num_boundary_loops()), (144, 0, 2));
    for m in [&g, &a] {
        assert!(m.warnings().is_empty());
        let k = intrinsic::curvatures(m, &intrinsic::corner_angles(m, &m.edge_lengths()).unwrap());
        assert!(intrinsic::gauss_bonnet_defect(m, &k).abs() < 1e-9);
        assert!(m.vertices().filter(|&v| m.is_interior_vertex(v)).all(|v| k[v].abs() < 1e-12));
    }
    // A plate with 5 × 5 holes: 26 boundary loops, χ = 1 − 25, cells counted by hand:
    // (2·5 + 1)² · 2² cells less 25 holes of 2² cells, two triangles each.
    let p = shapes::perforated_plane(5, 2);
    assert_eq!((p.num_boundary_loops(), p.euler_characteristic()), (26, -24));
    assert_eq!(p.num_faces(), 2 * (22 * 22 - 25 * 4));
    assert!(p.warnings().is_empty());
}
