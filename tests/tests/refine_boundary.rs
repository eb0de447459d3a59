//! Boundaries as exact as closed surfaces (issue "Exact means exact", item 8): a plate with 25
//! holes and the three shared boundary meshes, with interior ±1/N singularities, free and aligned
//! with the boundary, design strictly exact with refinement — singularities counted in this test
//! independently of the design's report — and aligned fields are within 1e-9 rad of every
//! boundary edge.

use metrosy_mesh::{SurfaceMesh, VertexId, io, shapes};
use metrosy_rosy::{Design, DesignOptions, DesignStatus, RosySpec, design_with};
use metrosy_tests::{count, meshes_dir, spread_out};

/// `count` interior vertices well apart, with signs alternating (Σ k = 0 for even counts).
fn pairs(mesh: &SurfaceMesh, count: usize, start: usize) -> Vec<(VertexId, i32)> {
    spread_out(mesh, count, start).into_iter().enumerate().map(|(i, v)| (v, if i % 2 == 0 { 1 } else { -1 })).collect()
}

fn check(label: &str, mesh: &SurfaceMesh, spec: &RosySpec) -> Design {
    let options = DesignOptions::default().with_refine(true);
    let d = design_with(mesh, spec, &options, |_| {}).unwrap_or_else(|e| panic!("{label}: {e}"));
    let on = d.refinement.as_ref().map_or(mesh, |r| r.mesh());
    let vectors = d.field.vectors(on).unwrap();
    let mut counted = count::singularities(on, &vectors, spec.n);
    let mut want: Vec<_> = spec.singularities.clone();
    counted.sort_unstable();
    want.sort_unstable();
    assert_eq!(counted, want, "{label}: counted singularities");
    assert_eq!(d.status(), DesignStatus::Exact, "{label}: {:?}", d.alignment);
    if spec.align_boundary {
        let a = d.alignment.as_ref().expect("alignment measured");
        assert!(a.max_error <= 1e-9, "{label}: {:.2e} rad off the boundary", a.max_error);
    }
    if let Some(r) = &d.refinement {
        for v in mesh.vertices() {
            assert_eq!(r.mesh().position(v), mesh.position(v), "{label}: {v} moved");
        }
    }
    d
}

#[test]
fn a_plate_with_25_holes_is_exact_free_and_aligned() {
    let plate = shapes::perforated_plane(5, 6);
    assert_eq!(plate.num_boundary_loops(), 26);
    for start in [3, 11] {
        let sings = pairs(&plate, 12, start);
        for align in [false, true] {
            let mut spec = RosySpec::new(4, sings.clone());
            spec.align_boundary = align;
            let d = check(&format!("plate start {start} aligned {align}"), &plate, &spec);
            println!(
                "plate start {start} aligned {align}: {} faces, refined {:?}",
                plate.num_faces(),
                d.refinement.as_ref().map(|r| (r.rounds.len(), r.mesh().num_faces()))
            );
        }
    }
}

#[test]
fn shared_boundary_meshes_are_exact_free_and_aligned() {
    let Some(dir) = meshes_dir() else { return };
    for name in ["cat_head.obj", "half_torus.obj", "chipped_torus.obj"] {
        let mesh = io::load(dir.join(name)).expect("shared mesh loads");
        for n in [2u32, 4, 6] {
            for align in [false, true] {
                let mut spec = RosySpec::new(n, pairs(&mesh, 4, 5));
                spec.align_boundary = align;
                check(&format!("{name} N = {n} aligned {align}"), &mesh, &spec);
            }
        }
    }
}
