//! Boundaries as exact as closed surfaces (issue "Exact means exact", item 8): a plate with 25
//! holes, a rough one (N = 2, 4, 6), an octagon whose fans cannot turn, and the three shared
//! boundary meshes, with interior ±1/N singularities, free and aligned with the boundary, design
//! strictly exact with refinement — singularities counted in this test independently of the
//! design's report — and aligned fields are within 1e-9 rad of every boundary edge.

use metrosy_mesh::{SurfaceMesh, VertexId, shapes};
use metrosy_rosy::{Design, DesignOptions, DesignStatus, RosySpec, design_with};
use metrosy_tests::{count, load_shared_mesh, spread_out};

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
        // Measured here too, from the field's 3D vectors: on every face with one boundary edge, one
        // of its N directions runs along that edge.
        let n = spec.n as usize;
        let mut worst = 0.0f64;
        for b in on.boundary_halfedges() {
            let t = on.twin(b);
            let Some(f) = on.face(t) else { continue };
            if on.face_halfedges(f).iter().filter(|&&h| on.is_boundary_edge(on.edge(h))).count() != 1 {
                continue;
            }
            let edge = (on.position(on.head(t)) - on.position(on.tail(t))).normalize();
            // Angle between the edge's line and the nearest field direction.
            let off = vectors[n * f.index()..n * (f.index() + 1)]
                .iter()
                .map(|u| u.cross(&edge).norm().atan2(u.dot(&edge).abs()))
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(off);
        }
        assert!(
            worst <= 1e-9,
            "{label}: a boundary face's field is {worst:.2e} rad off its edge (measured in the test)"
        );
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
    for name in ["cat_head.obj", "half_torus.obj", "chipped_torus.obj"] {
        let Some(mesh) = load_shared_mesh(name) else { return };
        for n in [2u32, 4, 6] {
            for align in [false, true] {
                let mut spec = RosySpec::new(n, pairs(&mesh, 4, 5));
                spec.align_boundary = align;
                check(&format!("{name} N = {n} aligned {align}"), &mesh, &spec);
            }
        }
    }
}

/// A rough plate: the perforated plate with every quad split along a diagonal chosen by a hash,
/// so that valences range from 4 to 8, and heights from another hash, so that defects are large:
/// the forced vertices and regions of a scan, with many boundary loops.
fn rough_plate(holes: usize, resolution: usize) -> SurfaceMesh {
    let plate = shapes::perforated_plane(holes, resolution);
    let hash = |x: f64| ((x * 12.9898).sin() * 43758.5453).fract().abs();
    let tris = plate.triangles();
    // The plate's triangles come in quad pairs (a, b, c), (a, c, d): flip the shared diagonal.
    let mut out = Vec::with_capacity(tris.len());
    for (q, pair) in tris.chunks(2).enumerate() {
        let ([a, b, c], [_, _, d]) = (pair[0], pair[1]);
        if hash(q as f64) < 0.5 {
            out.push([a, b, d]);
            out.push([b, c, d]);
        } else {
            out.extend_from_slice(pair);
        }
    }
    let positions: Vec<_> = plate
        .vertices()
        .map(|v| {
            let p = plate.position(v);
            metrosy_mesh::nalgebra::Point3::new(p.x, p.y, p.z + 0.03 * (hash(v.0 as f64 + 0.5) - 0.5))
        })
        .collect();
    SurfaceMesh::new(positions, out).expect("flipping quad diagonals keeps the plate manifold")
}

#[test]
fn a_rough_plate_with_25_holes_is_exact_free_and_aligned() {
    let plate = rough_plate(5, 6);
    let valences: Vec<usize> =
        plate.vertices().filter(|&v| plate.is_interior_vertex(v)).map(|v| plate.valence(v)).collect();
    assert!(valences.iter().any(|&d| d <= 4) && valences.iter().any(|&d| d >= 8), "not rough enough");
    // Without refinement some of it cannot carry the spec: the plate is a real test of refinement.
    let plain =
        design_with(&plate, &RosySpec::new(4, pairs(&plate, 12, 1)), &DesignOptions::default(), |_| {}).unwrap();
    println!("rough plate without refinement: {:?}, {} forced", plain.status(), plain.forced.len());
    for align in [false, true] {
        let mut spec = RosySpec::new(4, pairs(&plate, 12, 1));
        spec.align_boundary = align;
        let d = check(&format!("rough plate aligned {align}"), &plate, &spec);
        println!(
            "rough plate aligned {align}: {} faces, refined {:?}",
            plate.num_faces(),
            d.refinement.as_ref().map(|r| (r.rounds.len(), r.mesh().num_faces()))
        );
    }
}

#[test]
fn rough_plates_at_n_2_and_6_are_exact_aligned() {
    let plate = rough_plate(5, 6);
    for n in [2u32, 6] {
        let spec = RosySpec::new(n, pairs(&plate, 12, 1)).with_boundary_alignment();
        let d = check(&format!("rough plate N = {n} aligned"), &plate, &spec);
        println!(
            "rough plate N = {n} aligned: refined {:?}",
            d.refinement.as_ref().map(|r| (r.rounds.len(), r.mesh().num_faces()))
        );
    }
}

/// A regular octagon fanned from its centre: every boundary vertex turns the tangent by π/4 and
/// has one interior edge (its spoke), so an aligned 4-RoSy field must turn ±π/4 across one edge
/// at each of them, which principal matching cannot read.
fn octagon_fan() -> SurfaceMesh {
    use metrosy_mesh::nalgebra::Point3;
    let mut positions = vec![Point3::origin()];
    for i in 0..8 {
        let a = std::f64::consts::TAU * f64::from(i) / 8.0;
        positions.push(Point3::new(a.cos(), a.sin(), 0.0));
    }
    let triangles: Vec<[u32; 3]> = (0..8u32).map(|i| [0, 1 + i, 1 + (i + 1) % 8]).collect();
    SurfaceMesh::new(positions, triangles).expect("a fan is a disk")
}

#[test]
fn boundary_fans_that_cannot_turn_are_refined() {
    let mesh = octagon_fan();
    let spec = RosySpec::new(4, vec![]).with_boundary_alignment();
    let plain = design_with(&mesh, &spec, &DesignOptions::default(), |_| {}).unwrap();
    println!("octagon without refinement: {:?}, max |ω| {:.4}, {:?}", plain.status(), plain.max_omega, plain.alignment);
    assert!(plain.max_omega >= std::f64::consts::PI / 4.0 * (1.0 - 1e-6));
    assert_eq!(plain.status(), DesignStatus::NotExact, "a field that matching cannot read is not exact");
    let d = check("octagon", &mesh, &spec);
    let r = d.refinement.as_ref().expect("refined");
    let boundary: Vec<metrosy_mesh::VertexId> = r.rounds[0]
        .reasons
        .iter()
        .filter_map(|reason| match reason {
            metrosy_rosy::design::RefineReason::Vertex { vertex, edges, .. } => Some((*vertex, *edges)),
            _ => None,
        })
        .map(|(v, edges)| {
            assert_eq!(edges, 1, "{v}: a boundary vertex's fan has one interior edge");
            v
        })
        .collect();
    assert_eq!(
        boundary,
        (1..=8).map(metrosy_mesh::VertexId).collect::<Vec<_>>(),
        "every boundary vertex's fan is refined first"
    );
    println!("octagon refined: {} rounds, {} faces", r.rounds.len(), r.mesh().num_faces());
}
