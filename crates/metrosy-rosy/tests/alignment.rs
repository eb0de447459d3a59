//! Boundary alignment: one of the N directions runs along the boundary on every boundary face,
//! with exactly the prescribed interior singularities, and Poincaré–Hopf for aligned fields
//! (`Σ k + Σ m = N χ`, m the corners) holds.

mod common;

use common::Rng;
use metrosy_mesh::nalgebra::Vector3;
use metrosy_mesh::{FaceId, SurfaceMesh, VertexId, shapes};
use metrosy_rosy::align::AlignmentError;
use metrosy_rosy::{DesignError, RosySpec, design};
use proptest::prelude::*;

/// A flat ring (two boundary circles), `nu` segments around and `nv` across.
fn ring(nu: usize, nv: usize) -> SurfaceMesh {
    shapes::annulus(1.0, 2.0, nu, nv)
}

/// The angle between the field's nearest direction and each boundary edge of its face, largest
/// over the boundary faces that have one boundary edge, measured from the 3D vectors.
fn misalignment(mesh: &SurfaceMesh, field: &metrosy_rosy::RosyField) -> f64 {
    let sector = std::f64::consts::TAU / f64::from(field.n());
    let mut worst = 0.0f64;
    for b in mesh.boundary_halfedges() {
        let t = mesh.twin(b);
        let f = mesh.face(t).unwrap();
        if mesh.face_halfedges(f).iter().filter(|&&h| mesh.is_boundary_edge(mesh.edge(h))).count() != 1 {
            continue;
        }
        let frame = mesh.face_frame(f).unwrap();
        let (x, y) = (frame.x, frame.y);
        let edge: Vector3<f64> = mesh.position(mesh.head(t)) - mesh.position(mesh.tail(t));
        let alpha = edge.dot(&y).atan2(edge.dot(&x));
        let d = (field.angle(f) - alpha).rem_euclid(sector);
        worst = worst.max(d.min(sector - d));
    }
    worst
}

#[test]
fn a_square_gets_the_grid_field_with_four_corners() {
    let mesh = shapes::bumpy_square(8, 0.0);
    let d = design(&mesh, &RosySpec::new(4, vec![]).with_boundary_alignment()).unwrap();
    assert!(d.is_exact(), "{:?}", d.comparison);
    let a = d.alignment.as_ref().unwrap();
    // 32 boundary edges; at two corners one triangle holds both edges (an ear), aligned with one.
    assert!(a.is_aligned() && a.faces == 30, "{a:?}");
    // The four corners turn the field a quarter each (Σ m = Nχ = 4); an ear's turn is counted at
    // the vertex after it.
    assert_eq!(a.corners.len(), 4, "{a:?}");
    assert!(a.corners.iter().all(|c| c.1 == 1));
    let near_corner = |v: u32| {
        let (i, j) = (v / 9, v % 9);
        (i == 0 || i == 8) && (j <= 1 || j >= 7) || (j == 0 || j == 8) && (i <= 1 || i >= 7)
    };
    assert!(a.corners.iter().all(|c| near_corner(c.0.0)), "{a:?}");
    assert!(misalignment(&mesh, &d.field) < 1e-9);
    // Flat with straight sides: the field is the grid's own (no ω needed).
    assert!(d.max_omega < 1e-9, "{}", d.max_omega);
}

#[test]
fn two_boundary_loops_are_aligned_together() {
    let mesh = ring(24, 4);
    for n in [1, 2, 4, 6] {
        let d = design(&mesh, &RosySpec::new(n, vec![]).with_boundary_alignment()).unwrap();
        assert!(d.is_exact(), "N = {n}: {:?} {:?}", d.comparison, d.alignment);
        assert!(misalignment(&mesh, &d.field) < 1e-9, "N = {n}");
        // χ = 0 and no singularities: the corners cancel.
        let m: i32 = d.alignment.as_ref().unwrap().corners.iter().map(|c| c.1).sum();
        assert_eq!(m, 0, "N = {n}");
    }
}

#[test]
fn without_alignment_the_boundary_is_free() {
    let mesh = shapes::bumpy_square(8, 0.3);
    let d = design(&mesh, &RosySpec::new(4, vec![])).unwrap();
    assert!(d.alignment.is_none());
    assert!(misalignment(&mesh, &d.field) > 1e-3, "a free field happens to be aligned");
}

#[test]
fn a_base_direction_and_alignment_exclude_each_other() {
    let mesh = shapes::bumpy_square(4, 0.0);
    let spec = RosySpec::new(4, vec![]).with_boundary_alignment().with_base(FaceId(0), Vector3::x());
    assert!(matches!(design(&mesh, &spec), Err(DesignError::Alignment(AlignmentError::BaseGiven))));
}

#[test]
fn closed_meshes_have_nothing_to_align() {
    let mesh = shapes::torus(3.0, 1.0, 16, 8);
    let d = design(&mesh, &RosySpec::new(4, vec![]).with_boundary_alignment()).unwrap();
    assert_eq!(d.alignment.as_ref().map(|a| a.faces), Some(0));
    assert!(d.is_exact());
}

// Random seeds once found, in some hundred cases, aligned N = 2 designs with two ± pairs whose
// corner at a valence-2 plate corner was off by one unit, with an excess +1 nearby: the boundary
// snap could not move the unit to a corner with room (`aligned_designs_with_tight_corners`).
proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Random bumps and random interior singularities: the field is aligned, exact, and its
    /// corners complete Poincaré–Hopf. (Not N = 3: a right-angle corner is a quarter of 2π/3
    /// off either whole unit, and Σ m = 3 over four corners leaves one of them turning the whole
    /// 90° through its two or three edges, beyond what principal matching reads.)
    #[test]
    fn aligned_designs_are_exact(seed in any::<u64>(), n in prop::sample::select(vec![1u32, 2, 4, 6]), pairs in 0usize..3) {
        let mut rng = Rng::new(seed);
        let mesh = shapes::bumpy_square(10, rng.uniform(-0.4, 0.4));
        let interior: Vec<VertexId> = mesh.vertices().filter(|&v| {
            // Two rings away from the boundary, so that singularities are not crowded there.
            let (i, j) = (v.index() / 11, v.index() % 11);
            (2..=8).contains(&i) && (2..=8).contains(&j)
        }).collect();
        let mut picked: Vec<VertexId> = Vec::new();
        while picked.len() < 2 * pairs {
            let v = interior[(rng.next_u64() % interior.len() as u64) as usize];
            if !picked.contains(&v) && picked.iter().all(|&p| !mesh.vertex_neighbors(p).any(|q| q == v)) {
                picked.push(v);
            }
        }
        let sings: Vec<(VertexId, i32)> = picked.iter().enumerate().map(|(i, &v)| (v, if i % 2 == 0 { 1 } else { -1 })).collect();
        let d = design(&mesh, &RosySpec::new(n, sings.clone()).with_boundary_alignment()).unwrap();
        prop_assert!(d.is_exact(), "{:?} {:?} max ω {}", d.comparison, d.alignment, d.max_omega);
        prop_assert!(misalignment(&mesh, &d.field) < 1e-8);
        let a = d.alignment.as_ref().unwrap();
        let k: i32 = sings.iter().map(|s| s.1).sum();
        let m: i32 = a.corners.iter().map(|c| c.1).sum();
        prop_assert_eq!(i64::from(k + m), i64::from(n) * mesh.euler_characteristic());
    }
}

/// The cases random seeds found (N = 2, two ± pairs). At a plate corner with one triangle pair
/// (one interior edge) the corner's turn is π/2 either way, a full π/N: the reference field's
/// snap must put the corner's unit where a fan has room. It once could not — the nearest snaps
/// of faces where the reference turns fast were already a unit apart, and the snap could move a
/// face one unit only — and the corner at v120 came out off by one with an excess +1 at v108.
#[test]
fn aligned_designs_with_tight_corners() {
    for seed in [15045529945581288370, 7736962809548151109] {
        let mut rng = Rng::new(seed);
        let mesh = shapes::bumpy_square(10, rng.uniform(-0.4, 0.4));
        let interior: Vec<VertexId> = mesh
            .vertices()
            .filter(|&v| {
                let (i, j) = (v.index() / 11, v.index() % 11);
                (2..=8).contains(&i) && (2..=8).contains(&j)
            })
            .collect();
        let mut picked: Vec<VertexId> = Vec::new();
        while picked.len() < 4 {
            let v = interior[(rng.next_u64() % interior.len() as u64) as usize];
            if !picked.contains(&v) && picked.iter().all(|&p| !mesh.vertex_neighbors(p).any(|q| q == v)) {
                picked.push(v);
            }
        }
        let sings: Vec<(VertexId, i32)> =
            picked.iter().enumerate().map(|(i, &v)| (v, if i % 2 == 0 { 1 } else { -1 })).collect();
        let d = design(&mesh, &RosySpec::new(2, sings).with_boundary_alignment()).unwrap();
        assert!(d.is_exact(), "seed {seed}: {:?} {:?} max ω {}", d.comparison, d.alignment, d.max_omega);
        assert!(misalignment(&mesh, &d.field) < 1e-8, "seed {seed}");
        let a = d.alignment.as_ref().unwrap();
        assert!(a.mismatched_corners.is_empty(), "seed {seed}: {:?}", a.mismatched_corners);
        assert!(d.max_omega < std::f64::consts::FRAC_PI_2, "seed {seed}: max ω {}", d.max_omega);
    }
}
