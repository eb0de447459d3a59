//! Harmonic editing (DESIGN §3.5, invariant 8): constraints are met exactly at their faces, the
//! rotation is harmonic elsewhere, the topology is kept whenever the editor says so, and moving
//! a constraint costs a solve, not a factorization.

mod common;

use common::{Rng, shape};
use metrosy_holonomy::{BasisOptions, DualLoop, HomologyBasis};
use metrosy_mesh::nalgebra::{Point3, Vector3};
use metrosy_mesh::{FaceId, HalfedgeId, SurfaceMesh, VertexId, shapes};
use metrosy_rosy::editor::{ConstraintChange, DualWeights, EditResult, EditorError, EditorOptions};
use metrosy_rosy::matching::{jumps, red_n};
use metrosy_rosy::propagate::{PropagationOptions, parallel_field};
use metrosy_rosy::{Editor, MetricView, RosyField, TopologyReport};
use proptest::prelude::*;
use std::f64::consts::PI;

fn parallel(mesh: &SurfaceMesh, metric: &MetricView, n: u32, base: f64) -> RosyField {
    let options = PropagationOptions::default().with_default_angle(base);
    parallel_field(mesh, metric.connection(), n, &options).unwrap().field
}

fn editor(mesh: &SurfaceMesh, metric: &MetricView, field: &RosyField) -> Editor {
    Editor::new(mesh, field.clone(), metric.connection(), &EditorOptions::default()).unwrap()
}

/// The field along the parallels of a torus of revolution about z: smooth, no singularity, and
/// jumps far below π/N, so that moderate edits keep its topology.
fn parallels_field(mesh: &SurfaceMesh, n: u32) -> RosyField {
    let angles = mesh
        .faces()
        .map(|f| {
            let [a, b, c] = mesh.face_vertices(f).map(|v| mesh.position(v).coords);
            let p = (a + b + c) / 3.0;
            mesh.face_frame(f).unwrap().angle_of(&Vector3::new(-p.y, p.x, 0.0))
        })
        .collect();
    RosyField::new(n, angles).unwrap()
}

/// Loops whose turning numbers must survive an edit: around a few vertices, and the handles.
fn test_loops(mesh: &SurfaceMesh) -> Vec<Vec<HalfedgeId>> {
    let step = (mesh.num_vertices() / 5).max(1);
    let mut loops: Vec<Vec<HalfedgeId>> = (0..mesh.num_vertices())
        .step_by(step)
        .map(|v| DualLoop::around_vertex(mesh, VertexId(v as u32)).unwrap().halfedges().to_vec())
        .collect();
    let basis = HomologyBasis::new(mesh, &mesh.edge_lengths(), &BasisOptions::default()).unwrap();
    loops.extend(basis.handles().map(|g| g.dual_loop.halfedges().to_vec()));
    loops
}

fn report(mesh: &SurfaceMesh, field: &RosyField, metric: &MetricView, loops: &[Vec<HalfedgeId>]) -> TopologyReport {
    let refs: Vec<&[HalfedgeId]> = loops.iter().map(|l| l.as_slice()).collect();
    TopologyReport::new(mesh, field, metric).unwrap().with_turning_numbers(mesh, field, metric, &refs).unwrap()
}

/// Indices of every vertex and turning numbers, the parts of a report an edit must keep.
fn topology(r: &TopologyReport) -> (Vec<(metrosy_mesh::VertexId, i32)>, Vec<i64>) {
    let sing = r.singularities.iter().map(|s| (s.vertex, s.k)).collect();
    let t = r.turning_numbers.as_ref().unwrap().iter().map(|t| t.t).collect();
    (sing, t)
}

/// Whether `jumps` (principal matching) of the edited field reads `δ + ψ_g − ψ_f` everywhere.
fn reads_right(mesh: &SurfaceMesh, metric: &MetricView, base: &RosyField, edit: &EditResult) -> bool {
    let before = jumps(mesh, base, metric.connection()).unwrap();
    let after = jumps(mesh, &edit.field, metric.connection()).unwrap();
    mesh.edges().all(|e| {
        let h = mesh.edge_halfedge(e);
        let (Some(f), Some(g)) = (mesh.face(h), mesh.opposite_face(h)) else { return true };
        (after[h] - (before[h] + edit.rotation[g] - edit.rotation[f])).abs() < 1e-9
    })
}

fn weight(mesh: &SurfaceMesh, h: HalfedgeId) -> f64 {
    let centroid = |f: FaceId| {
        let [a, b, c] = mesh.face_vertices(f).map(|v| mesh.position(v).coords);
        (a + b + c) / 3.0
    };
    let (f, g) = (mesh.face(h).unwrap(), mesh.opposite_face(h).unwrap());
    let (a, b) = (mesh.position(mesh.tail(h)), mesh.position(mesh.head(h)));
    (b - a).norm() / (centroid(g) - centroid(f)).norm()
}

/// Largest `|Σ_g w (x_g − x_f)|` over the faces not in `fixed`, relative to `max |x|`.
fn harmonic_residual(mesh: &SurfaceMesh, x: &[f64], fixed: &[FaceId]) -> f64 {
    let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
    let mut worst = 0.0f64;
    for f in mesh.faces().filter(|f| !fixed.contains(f)) {
        let mut r = 0.0;
        for h in mesh.face_halfedges(f) {
            if let Some(g) = mesh.opposite_face(h) {
                r += weight(mesh, h) * (x[g.index()] - x[f.index()]);
            }
        }
        worst = worst.max(r.abs() / scale);
    }
    worst
}

/// A direction at `face` rotated by `by` from the field's representative there.
fn rotated_direction(mesh: &SurfaceMesh, field: &RosyField, face: FaceId, by: f64) -> Vector3<f64> {
    mesh.face_frame(face).unwrap().direction(field.angle(face) + by)
}

/// A `k × k` grid of the square `[0, 3]²` lifted to the graph of `z = 0.3 sin x cos y`: a
/// curved disk with boundary.
fn wavy_grid(k: usize) -> SurfaceMesh {
    let flat = shapes::grid(k);
    let lifted = flat.positions().map(|p| {
        let (x, y) = (3.0 * p.x, 3.0 * p.y);
        Point3::new(x, y, 0.3 * x.sin() * y.cos())
    });
    flat.with_positions(lifted).unwrap()
}

/// The projection of the x axis into every face.
fn x_field(mesh: &SurfaceMesh, n: u32) -> RosyField {
    let angles = mesh.faces().map(|f| mesh.face_frame(f).unwrap().angle_of(&Vector3::x())).collect();
    RosyField::new(n, angles).unwrap()
}

fn distinct_faces(mesh: &SurfaceMesh, count: usize, rng: &mut Rng) -> Vec<FaceId> {
    let mut faces = Vec::new();
    while faces.len() < count {
        let f = FaceId((rng.next_u64() % mesh.num_faces() as u64) as u32);
        if !faces.contains(&f) {
            faces.push(f);
        }
    }
    faces
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Constraints met exactly; ψ harmonic at the free faces; the topology unchanged whenever the
    /// editor reports it kept, and the report agrees with principal matching.
    #[test]
    fn edits_meet_constraints_and_keep_topology(
        kind in 0u8..3, seed in any::<u64>(), n in 1u32..5, count in 1usize..5, spread in 0.0f64..0.5,
    ) {
        let mesh = shape(kind);
        let metric = MetricView::of_embedding(&mesh).unwrap();
        let mut rng = Rng::new(seed);
        let base = parallel(&mesh, &metric, n, rng.uniform(-3.0, 3.0));
        let mut ed = editor(&mesh, &metric, &base);
        let faces = distinct_faces(&mesh, count, &mut rng);
        let mut desired = Vec::new();
        for &f in &faces {
            let d = rotated_direction(&mesh, &base, f, rng.uniform(-spread, spread));
            prop_assert_eq!(ed.set_orientation(f, d).unwrap(), ConstraintChange::Added);
            desired.push(mesh.face_frame(f).unwrap().angle_of(&d));
            let len = rng.uniform(0.2, 5.0);
            ed.set_length(f, len).unwrap();
        }
        let edit = ed.field().unwrap();
        for (i, &f) in faces.iter().enumerate() {
            let off = red_n(edit.field.angle(f) - desired[i], n).abs();
            prop_assert!(off < 1e-12, "{f}: off by {off}");
        }
        for (f, len) in ed.length_constraints().collect::<Vec<_>>() {
            prop_assert!((edit.field.magnitude(f) - len).abs() < 1e-12 * len);
        }
        prop_assert!(harmonic_residual(&mesh, edit.rotation.as_slice(), &faces) < 1e-9);
        let logs: Vec<f64> = edit.field.magnitudes().unwrap().as_slice().iter().map(|m| m.ln()).collect();
        prop_assert!(harmonic_residual(&mesh, &logs, &faces) < 1e-9);
        prop_assert_eq!(edit.preserved, reads_right(&mesh, &metric, &base, &edit));
        if edit.preserved {
            let loops = test_loops(&mesh);
            prop_assert_eq!(topology(&report(&mesh, &base, &metric, &loops)),
                topology(&report(&mesh, &edit.field, &metric, &loops)));
        }
        // A single constraint on a closed surface rotates everything by the same angle.
        if count == 1 {
            prop_assert!(edit.preserved);
        }
    }

    /// On a smooth field with small jumps, moderate edits keep every index and turning number.
    #[test]
    fn moderate_edits_of_a_smooth_field_keep_topology(seed in any::<u64>(), n in 1u32..5, count in 2usize..6) {
        let mesh = shapes::torus(3.0, 1.0, 36, 14);
        let metric = MetricView::of_embedding(&mesh).unwrap();
        let base = parallels_field(&mesh, n);
        let mut ed = editor(&mesh, &metric, &base);
        let mut rng = Rng::new(seed);
        let limit = 0.3 * PI / n as f64;
        for f in distinct_faces(&mesh, count, &mut rng) {
            ed.set_orientation(f, rotated_direction(&mesh, &base, f, rng.uniform(-limit, limit))).unwrap();
        }
        let edit = ed.field().unwrap();
        prop_assert!(edit.preserved, "max jump {} of {}", edit.max_jump, edit.jump_limit);
        prop_assert!(edit.max_jump < edit.jump_limit);
        let loops = test_loops(&mesh);
        let before = topology(&report(&mesh, &base, &metric, &loops));
        prop_assert_eq!(&before, &topology(&report(&mesh, &edit.field, &metric, &loops)));
        prop_assert!(before.1.len() >= 5, "vertex loops and the two handles");
        prop_assert_eq!(ed.preserving_field().unwrap(), edit.field);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// With boundary: the rotation is harmonic with natural (Neumann) boundary rows, and
    /// moderate edits keep the index of every interior vertex.
    #[test]
    fn edits_of_a_disk_keep_interior_indices(seed in any::<u64>(), n in 1u32..5, count in 2usize..6) {
        let mesh = wavy_grid(20);
        let metric = MetricView::of_embedding(&mesh).unwrap();
        let base = x_field(&mesh, n);
        let mut ed = editor(&mesh, &metric, &base);
        let mut rng = Rng::new(seed);
        let limit = 0.3 * PI / n as f64;
        let faces = distinct_faces(&mesh, count, &mut rng);
        let mut desired = Vec::new();
        for &f in &faces {
            let d = rotated_direction(&mesh, &base, f, rng.uniform(-limit, limit));
            ed.set_orientation(f, d).unwrap();
            desired.push(mesh.face_frame(f).unwrap().angle_of(&d));
        }
        let edit = ed.field().unwrap();
        prop_assert!(edit.preserved, "max jump {} of {}", edit.max_jump, edit.jump_limit);
        for (i, &f) in faces.iter().enumerate() {
            prop_assert!(red_n(edit.field.angle(f) - desired[i], n).abs() < 1e-12);
        }
        prop_assert!(harmonic_residual(&mesh, edit.rotation.as_slice(), &faces) < 1e-9);
        let interior: Vec<Vec<HalfedgeId>> = mesh
            .vertices()
            .filter(|&v| mesh.is_interior_vertex(v))
            .step_by(37)
            .map(|v| DualLoop::around_vertex(&mesh, v).unwrap().halfedges().to_vec())
            .collect();
        prop_assert_eq!(topology(&report(&mesh, &base, &metric, &interior)),
            topology(&report(&mesh, &edit.field, &metric, &interior)));
    }
}

#[test]
fn moving_a_constraint_only_solves() {
    let mesh = shapes::genus_surface(2, 3);
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let base = parallel(&mesh, &metric, 4, 0.0);
    let mut ed = editor(&mesh, &metric, &base);
    assert_eq!(ed.stats().factorizations(), 0);
    ed.set_orientation_angle(FaceId(3), 0.4).unwrap();
    ed.set_length(FaceId(7), 2.0).unwrap();
    ed.field().unwrap();
    let after_add = ed.stats();
    assert_eq!((after_add.orientation_factorizations, after_add.length_factorizations), (1, 1));
    // Move both: same faces, new values.
    assert_eq!(ed.set_orientation_angle(FaceId(3), -0.2).unwrap(), ConstraintChange::Moved);
    assert_eq!(ed.set_length(FaceId(7), 0.5).unwrap(), ConstraintChange::Moved);
    let edit = ed.field().unwrap();
    let moved = ed.stats();
    assert_eq!(moved.factorizations(), after_add.factorizations());
    assert_eq!(moved.solves, after_add.solves + 2);
    assert!(red_n(edit.field.angle(FaceId(3)) + 0.2, 4).abs() < 1e-12);
    assert!((edit.field.magnitude(FaceId(7)) - 0.5).abs() < 1e-12);
    // Removing and re-adding at the same face before solving leaves the factored set as it was.
    ed.remove_orientation(FaceId(3)).unwrap();
    ed.set_orientation_angle(FaceId(3), 1.0).unwrap();
    ed.field().unwrap();
    assert_eq!(ed.stats().factorizations(), after_add.factorizations());
    assert_eq!(ed.stats().symbolic_analyses, 1);
}

#[test]
fn adding_and_removing_refactors_numerically() {
    let mesh = shapes::icosphere(3);
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let base = parallel(&mesh, &metric, 3, 0.5);
    let mut ed = editor(&mesh, &metric, &base);
    ed.set_orientation_angle(FaceId(0), 0.1).unwrap();
    ed.field().unwrap();
    ed.set_orientation_angle(FaceId(500), 0.3).unwrap();
    let edit = ed.field().unwrap();
    assert_eq!(ed.stats().orientation_factorizations, 2);
    assert!(red_n(edit.field.angle(FaceId(500)) - 0.3, 3).abs() < 1e-12);
    assert!(red_n(edit.field.angle(FaceId(0)) - 0.1, 3).abs() < 1e-12);
    assert!(ed.remove_orientation(FaceId(0)).unwrap());
    assert!(!ed.remove_orientation(FaceId(0)).unwrap());
    let edit = ed.field().unwrap();
    assert_eq!(ed.stats().orientation_factorizations, 3);
    assert_eq!(ed.stats().length_factorizations, 0);
    assert_eq!(ed.stats().symbolic_analyses, 1);
    // One constraint left on a sphere: the harmonic rotation is constant.
    let psi = edit.rotation[FaceId(500)];
    assert!(edit.rotation.as_slice().iter().all(|r| (r - psi).abs() < 1e-9));
    assert!(edit.preserved);
}

#[test]
fn removing_every_constraint_restores_the_field() {
    for kind in 0..3 {
        let mesh = shape(kind);
        let metric = MetricView::of_embedding(&mesh).unwrap();
        let base = parallel(&mesh, &metric, 4, 1.0);
        let mut ed = editor(&mesh, &metric, &base);
        for f in [1u32, 20, 40] {
            ed.set_orientation_angle(FaceId(f), f as f64).unwrap();
            ed.set_length(FaceId(f), 1.5).unwrap();
        }
        let edit = ed.field().unwrap();
        assert_ne!(edit.field, base);
        for f in [1u32, 20, 40] {
            assert!(ed.remove_orientation(FaceId(f)).unwrap());
            assert!(ed.remove_length(FaceId(f)).unwrap());
        }
        let edit = ed.field().unwrap();
        assert_eq!(edit.field, base);
        assert!(edit.preserved);
        ed.set_orientation_angle(FaceId(2), 0.0).unwrap();
        ed.clear();
        assert_eq!(ed.field().unwrap().field, base);
    }
}

#[test]
fn components_without_constraints_stay_unchanged() {
    let (a, b) = (shapes::icosphere(2), shapes::torus(3.0, 1.0, 12, 6));
    let mut p: Vec<Point3<f64>> = a.positions().as_slice().to_vec();
    let off = p.len() as u32;
    p.extend(b.positions().as_slice().iter().map(|q| q + Vector3::new(10.0, 0.0, 0.0)));
    let mut t: Vec<[u32; 3]> = a.faces().map(|f| a.face_vertices(f).map(|v| v.0)).collect();
    t.extend(b.faces().map(|f| b.face_vertices(f).map(|v| v.0 + off)));
    let mesh = SurfaceMesh::new(p, t).unwrap();
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let magnitudes = mesh.faces().map(|f| 1.0 + f.0 as f64 * 1e-3).collect();
    let base = parallel(&mesh, &metric, 2, 0.3).with_magnitudes(magnitudes).unwrap();
    let mut ed = editor(&mesh, &metric, &base);
    let first_torus_face = a.num_faces() as u32;
    ed.set_orientation_angle(FaceId(first_torus_face + 5), 2.0).unwrap();
    ed.set_orientation_angle(FaceId(first_torus_face + 50), -1.0).unwrap();
    ed.set_length(FaceId(3), 4.0).unwrap();
    let edit = ed.field().unwrap();
    for f in mesh.faces() {
        if f.0 < first_torus_face {
            assert_eq!(edit.field.angle(f), base.angle(f), "{f} on the sphere was rotated");
            assert!((edit.field.magnitude(f) - 4.0).abs() < 1e-12);
        } else {
            assert_eq!(edit.field.magnitude(f), base.magnitude(f), "{f} on the torus changed length");
        }
    }
    assert!(red_n(edit.field.angle(FaceId(first_torus_face + 5)) - 2.0, 2).abs() < 1e-12);
}

#[test]
fn uniform_weights_give_a_graph_harmonic_rotation() {
    let mesh = shapes::torus(3.0, 1.0, 16, 8);
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let base = parallel(&mesh, &metric, 4, 0.0);
    let options = EditorOptions::default().with_weights(DualWeights::Uniform);
    let mut ed = Editor::new(&mesh, base.clone(), metric.connection(), &options).unwrap();
    let fixed = [FaceId(0), FaceId(100)];
    ed.set_orientation_angle(fixed[0], base.angle(fixed[0]) + 0.5).unwrap();
    ed.set_orientation_angle(fixed[1], base.angle(fixed[1]) - 0.5).unwrap();
    let psi = ed.field().unwrap().rotation;
    for f in mesh.faces().filter(|f| !fixed.contains(f)) {
        let nb: Vec<f64> =
            mesh.face_halfedges(f).into_iter().filter_map(|h| mesh.opposite_face(h)).map(|g| psi[g]).collect();
        assert!((nb.iter().sum::<f64>() / nb.len() as f64 - psi[f]).abs() < 1e-12);
    }
    assert!((psi[fixed[0]] - 0.5).abs() < 1e-12 && (psi[fixed[1]] + 0.5).abs() < 1e-12);
}

#[test]
fn an_edit_that_breaks_matching_is_reported() {
    let mesh = shapes::torus(3.0, 1.0, 24, 12);
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let base = parallels_field(&mesh, 4);
    let mut ed = editor(&mesh, &metric, &base);
    // Opposite rotations of 0.7 < π/4 on the two sides of one edge: its jump moves by 1.4.
    let h = mesh.edge_halfedge(metrosy_mesh::EdgeId(30));
    let (f, g) = (mesh.face(h).unwrap(), mesh.opposite_face(h).unwrap());
    ed.set_orientation(f, rotated_direction(&mesh, &base, f, 0.7)).unwrap();
    ed.set_orientation(g, rotated_direction(&mesh, &base, g, -0.7)).unwrap();
    let edit = ed.field().unwrap();
    assert!(!edit.preserved);
    assert!(edit.violations >= 1);
    assert!(edit.max_jump > PI / 4.0);
    assert!(!reads_right(&mesh, &metric, &base, &edit));
    match ed.preserving_field() {
        Err(EditorError::WouldChangeTopology { jump, limit, .. }) => {
            assert!(jump.abs() > limit);
            assert_eq!(limit, PI / 4.0);
        }
        other => panic!("expected WouldChangeTopology, got {other:?}"),
    }
    // Here the indices really change.
    let before = TopologyReport::new(&mesh, &base, &metric).unwrap();
    let after = TopologyReport::new(&mesh, &edit.field, &metric).unwrap();
    assert_ne!(before.singularities, after.singularities);
}

#[test]
fn bad_constraints_are_rejected() {
    let mesh = shapes::icosphere(1);
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let base = parallel(&mesh, &metric, 4, 0.0);
    let mut ed = editor(&mesh, &metric, &base);
    let faces = mesh.num_faces();
    let out = FaceId(faces as u32);
    assert_eq!(ed.set_orientation(out, Vector3::x()), Err(EditorError::FaceOutOfRange { face: out, faces }));
    assert!(matches!(ed.set_length(out, 1.0), Err(EditorError::FaceOutOfRange { .. })));
    assert!(matches!(ed.remove_orientation(out), Err(EditorError::FaceOutOfRange { .. })));
    assert!(matches!(ed.remove_length(out), Err(EditorError::FaceOutOfRange { .. })));
    assert!(matches!(ed.set_orientation_angle(out, 0.0), Err(EditorError::FaceOutOfRange { .. })));
    let normal = mesh.face_frame(FaceId(2)).unwrap().normal;
    for bad in [
        normal,
        3.0 * normal + 1e-12 * Vector3::x(),
        Vector3::zeros(),
        Vector3::new(f64::NAN, 0.0, 0.0),
        Vector3::new(f64::INFINITY, 0.0, 0.0),
    ] {
        assert!(
            matches!(ed.set_orientation(FaceId(2), bad), Err(EditorError::BadDirection { face: FaceId(2), .. })),
            "{bad:?}"
        );
    }
    assert!(matches!(ed.set_orientation_angle(FaceId(2), f64::NAN), Err(EditorError::BadAngle { .. })));
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(ed.set_length(FaceId(1), bad), Err(EditorError::BadLength { face: FaceId(1), .. })));
    }
    // Nothing was stored by the failed calls.
    assert_eq!(ed.orientation_constraints().count() + ed.length_constraints().count(), 0);
    assert_eq!(ed.field().unwrap().field, base);
    // A field or connection of another mesh.
    let other = shapes::icosphere(2);
    assert!(matches!(
        Editor::new(&other, base.clone(), metric.connection(), &EditorOptions::default()),
        Err(EditorError::Field(_))
    ));
    let other_metric = MetricView::of_embedding(&other).unwrap();
    assert!(matches!(
        Editor::new(&mesh, base, other_metric.connection(), &EditorOptions::default()),
        Err(EditorError::Connection(_))
    ));
}
