//! The aligned N = 2 designs random seeds once found wrong (a plate corner with one interior
//! edge must carry π/2, a full π/N; the boundary snap could not move the unit elsewhere): their
//! singularities counted here, from the field's vectors by the tests' own index count, are the
//! prescribed ones, and the design reports no mismatched corner.

use metrosy_mesh::{VertexId, shapes};
use metrosy_rosy::{RosySpec, design};
use metrosy_testkit::Rng;
use metrosy_tests::count;

#[test]
fn tight_plate_corners_keep_the_prescribed_singularities() {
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
        let mut want: Vec<(VertexId, i32)> =
            picked.iter().enumerate().map(|(i, &v)| (v, if i % 2 == 0 { 1 } else { -1 })).collect();
        let d = design(&mesh, &RosySpec::new(2, want.clone()).with_boundary_alignment()).unwrap();
        let mut counted = count::singularities(&mesh, &d.field.vectors(&mesh).unwrap(), 2);
        counted.sort_unstable();
        want.sort_unstable();
        assert_eq!(counted, want, "seed {seed}: counted singularities");
        assert!(d.alignment.as_ref().unwrap().mismatched_corners.is_empty(), "seed {seed}");
    }
}
