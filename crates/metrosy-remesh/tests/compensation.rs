//! Metric compensation (Theorem 3.5's rotational part): after compensation, every vertex has its
//! target angle sum and every handle loop's rotation is a multiple of π/2, measured here by
//! metrosy-holonomy's own connection and development (not by the compensation's linear forms),
//! on the basis the compensation was given and on a second basis built from another root.

use metrosy_holonomy::{
    BasisOptions, Connection, DualLoop, HomologyBasis, Tessellation, check_tessellation, develop, develop_disk,
    holonomy,
};
use metrosy_mesh::{EdgeData, SurfaceMesh, VertexId, intrinsic, shapes};
use metrosy_metric::{ConeSpec, Flips, NewtonOptions, vertex_scaling};
use metrosy_remesh::compensation::{Compensation, CompensationError, CompensationOptions, LoopTargets, compensate};
use metrosy_testkit::Rng;
use nalgebra::Vector2;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

mod common;
use common::{lattice_distance, random_cones};

struct Case {
    label: String,
    compensation: Compensation,
    curvature: metrosy_mesh::VertexData<f64>,
}

/// A cone metric (vertex scaling, with or without intrinsic flips; its carried-back lengths when
/// no input face folds), then compensation of the handles of a basis. `None` when the metric
/// cannot be used (it needs flips, or folds); the compensation's typed refusal as `Err`.
fn attempt(
    mesh: &SurfaceMesh,
    cones: &[(VertexId, i32)],
    flips: Flips,
    label: &str,
) -> Option<Result<(Case, HomologyBasis), CompensationError>> {
    let spec = ConeSpec::from_cones(mesh, cones, 4).unwrap();
    let options = NewtonOptions::default().with_flips(flips);
    let metric = vertex_scaling(mesh, &mesh.edge_lengths(), &spec, &options).ok()?;
    if !metric.folded_faces.is_empty() {
        return None;
    }
    let basis = HomologyBasis::new(mesh, &metric.lengths, &BasisOptions::default()).unwrap();
    let loops: Vec<DualLoop> = basis.handles().map(|g| g.dual_loop.clone()).collect();
    let genus: usize = basis.components.iter().map(|c| c.genus).sum();
    assert_eq!(loops.len(), 2 * genus);
    let rho = Connection::from_lengths(mesh, &metric.lengths).unwrap();
    let before = loops.iter().map(|l| lattice_distance(holonomy(&rho, l).unwrap(), 4)).fold(0.0, f64::max);
    let result = compensate(
        mesh,
        &metric.lengths,
        spec.target(),
        &loops,
        &LoopTargets::Nearest,
        &CompensationOptions::default(),
    );
    match &result {
        Ok(c) => eprintln!(
            "{label}: {} cones, loops off by up to {before:.3} rad; {} iterations, max |Δλ| = {:.4}, rms {:.4}, residuals {:.1e} / {:.1e}",
            cones.len(),
            c.iterations,
            c.max_log_change,
            c.rms_log_change,
            c.max_angle_residual,
            c.max_loop_residual
        ),
        Err(e) => eprintln!("{label}: {} cones, loops off by up to {before:.3} rad; refused: {e}", cones.len()),
    }
    Some(
        result.map(|compensation| {
            (Case { label: label.to_owned(), compensation, curvature: spec.target().clone() }, basis)
        }),
    )
}

/// Every check made independently of the compensation's own bookkeeping.
fn check(mesh: &SurfaceMesh, case: &Case, basis: &HomologyBasis) {
    let label = &case.label;
    let lengths: &EdgeData<f64> = &case.compensation.lengths;
    // Angle sums, from the mesh crate's corner angles.
    let angles = intrinsic::corner_angles(mesh, lengths).unwrap();
    let sums = intrinsic::angle_sums(mesh, &angles);
    for v in mesh.vertices() {
        let r = (sums[v] - (TAU - case.curvature[v])).abs();
        assert!(r <= 1e-10, "{label}: vertex {v:?} angle residual {r:e}");
    }
    let rho = Connection::from_lengths(mesh, lengths).unwrap();
    let handles: Vec<DualLoop> = basis.handles().map(|g| g.dual_loop.clone()).collect();
    for (i, l) in handles.iter().enumerate() {
        let by_connection = holonomy(&rho, l).unwrap();
        assert!(lattice_distance(by_connection, 4) <= 1e-9, "{label}: loop {i} rotation {by_connection}");
        // The development's rotation is the holonomy modulo 2π.
        let by_development = develop(mesh, lengths, l).unwrap().holonomy.rotation;
        assert!(lattice_distance(by_development, 4) <= 1e-9, "{label}: loop {i} developed {by_development}");
    }
    // Theorem 3.5's rotational part, by the holonomy crate's own check.
    let chart = develop_disk(mesh, lengths, basis.cut_graph()).unwrap();
    let square = Tessellation::new(4, [Vector2::x(), Vector2::y()]).unwrap();
    let checks = check_tessellation(mesh, lengths, &chart, &handles, &square).unwrap();
    assert!(checks.iter().all(|c| c.rotation_ok), "{label}: {checks:?}");
    // Another basis (another root, so other loops): its handles are on the lattice too.
    let far = VertexId::new(mesh.num_vertices() / 2);
    let other = HomologyBasis::new(mesh, lengths, &BasisOptions::default().with_base(far)).unwrap();
    let mut differ = false;
    for (g, h) in other.handles().zip(basis.handles()) {
        differ |= g.dual_loop != h.dual_loop;
        let x = holonomy(&rho, &g.dual_loop).unwrap();
        assert!(lattice_distance(x, 4) <= 1e-9, "{label}: other basis loop rotation {x}");
    }
    assert!(differ, "{label}: the second basis has the same loops");
}

/// Random specs on `mesh`: each one is either compensated (and checked) or refused with a typed
/// error naming a degenerating face or the residual; returns (compensated, refused).
fn random_specs(mesh: &SurfaceMesh, name: &str, counts: &[usize], seeds: u64, flips: Flips) -> (usize, usize) {
    let (mut ok, mut refused) = (0, 0);
    for &count in counts {
        for seed in 0..seeds {
            let mut rng = Rng::new(seed * 31 + count as u64);
            let cones = random_cones(mesh, &mut rng, count);
            let label = format!("{name}, {count} draws, seed {seed}");
            match attempt(mesh, &cones, flips, &label) {
                None => eprintln!("{label}: no unfolded cone metric"),
                Some(Ok((case, basis))) => {
                    check(mesh, &case, &basis);
                    ok += 1;
                }
                Some(Err(CompensationError::DegenerateTriangle { face, residual, .. })) => {
                    assert!(face.index() < mesh.num_faces() && residual > 1e-10);
                    refused += 1;
                }
                Some(Err(CompensationError::NotConverged { residual, .. })) => {
                    assert!(residual > 1e-10);
                    refused += 1;
                }
                Some(Err(e)) => panic!("{label}: {e}"),
            }
        }
    }
    eprintln!("{name}: {ok} compensated, {refused} refused");
    (ok, refused)
}

#[test]
fn torus_random_cones_compensated() {
    let torus = shapes::torus(3.0, 1.0, 72, 32);
    let (ok, _) = random_specs(&torus, "torus 72×32", &[16, 32], 4, Flips::None);
    assert!(ok >= 2, "only {ok} specs compensated");
}

#[test]
fn genus_two_random_cones_compensated() {
    let surface = shapes::genus_surface(2, 4);
    assert_eq!(surface.genus(), 2);
    let (ok, _) = random_specs(&surface, "genus-2 slab", &[16, 32], 4, Flips::None);
    assert!(ok >= 1, "only {ok} specs compensated");
}

#[test]
fn shared_meshes_random_cones() {
    // Genus 1 and 2 meshes, with the flipped metric's chords (when no face folds).
    for (name, counts, need) in
        [("rocker_arm_1250.obj", &[16usize, 32][..], 1), ("eight_1536.obj", &[16][..], 1), ("amphora.obj", &[8][..], 0)]
    {
        let Some(path) = metrosy_testkit::mesh_file(name) else {
            eprintln!("{name} absent: skipped");
            continue;
        };
        let mesh = metrosy_mesh::io::load(path).unwrap();
        let (ok, _) = random_specs(&mesh, name, counts, 3, Flips::Delaunay);
        assert!(ok >= need, "{name}: only {ok} specs compensated");
    }
}

#[test]
fn given_targets_are_met() {
    // Targets given modulo 2π (as turning numbers give them): the nearest multiples of π/2,
    // written with other multiples of 2π added; each loop must reach its target modulo 2π.
    let torus = shapes::torus(3.0, 1.0, 72, 32);
    let cones = random_cones(&torus, &mut Rng::new(31 + 16), 16);
    let spec = ConeSpec::from_cones(&torus, &cones, 4).unwrap();
    let metric =
        vertex_scaling(&torus, &torus.edge_lengths(), &spec, &NewtonOptions::default().with_flips(Flips::None))
            .unwrap();
    let basis = HomologyBasis::new(&torus, &metric.lengths, &BasisOptions::default()).unwrap();
    let loops: Vec<DualLoop> = basis.handles().map(|g| g.dual_loop.clone()).collect();
    let rho = Connection::from_lengths(&torus, &metric.lengths).unwrap();
    let nearest: Vec<f64> =
        loops.iter().map(|l| FRAC_PI_2 * (holonomy(&rho, l).unwrap() / FRAC_PI_2).round()).collect();
    let given = vec![nearest[0] - 4.0 * TAU, nearest[1] + 3.0 * TAU];
    let c = compensate(
        &torus,
        &metric.lengths,
        spec.target(),
        &loops,
        &LoopTargets::Given(given.clone()),
        &CompensationOptions::default(),
    )
    .unwrap();
    let rho = Connection::from_lengths(&torus, &c.lengths).unwrap();
    for (i, l) in loops.iter().enumerate() {
        let x = holonomy(&rho, l).unwrap();
        let off = (x - given[i]).rem_euclid(TAU);
        assert!(off.min(TAU - off) <= 1e-9, "loop {i}: rotation {x}, target {}", given[i]);
        assert!((c.loop_targets[i] - nearest[i]).abs() < 1e-12, "loop {i}: representative {}", c.loop_targets[i]);
    }
    eprintln!("given targets: max |Δλ| = {:.4}", c.max_log_change);
}

#[test]
fn typed_errors() {
    let torus = shapes::torus(3.0, 1.0, 12, 8);
    let l = torus.edge_lengths();
    let flat = torus.vertex_data(0.0);
    let opts = CompensationOptions::default();
    let none = LoopTargets::Nearest;
    // Curvature off the lattice, naming the vertex.
    let mut k = flat.clone();
    k[VertexId::new(5)] = 0.3;
    k[VertexId::new(6)] = -0.3;
    assert!(matches!(
        compensate(&torus, &l, &k, &[], &none, &opts),
        Err(CompensationError::ConeNotInLattice { vertex, .. }) if vertex == VertexId::new(5)
    ));
    // Gauss–Bonnet.
    let mut k = flat.clone();
    k[VertexId::new(5)] = PI;
    assert!(matches!(compensate(&torus, &l, &k, &[], &none, &opts), Err(CompensationError::GaussBonnet { .. })));
    // Sizes, lengths, boundaries.
    assert!(matches!(
        compensate(&torus, &EdgeData::from_vec(vec![1.0]), &flat, &[], &none, &opts),
        Err(CompensationError::LengthCount { .. })
    ));
    let mut bad = l.clone();
    bad[metrosy_mesh::EdgeId::new(2)] = -1.0;
    assert!(matches!(compensate(&torus, &bad, &flat, &[], &none, &opts), Err(CompensationError::InvalidLength { .. })));
    let disk = shapes::grid(4);
    assert!(matches!(
        compensate(&disk, &disk.edge_lengths(), &disk.vertex_data(0.0), &[], &none, &opts),
        Err(CompensationError::Boundary { .. })
    ));
    // A loop target off the lattice, a target count mismatch, a loop of another mesh.
    let basis = HomologyBasis::new(&torus, &l, &BasisOptions::default()).unwrap();
    let loops: Vec<DualLoop> = basis.handles().map(|g| g.dual_loop.clone()).collect();
    assert!(matches!(
        compensate(&torus, &l, &flat, &loops, &LoopTargets::Given(vec![0.1, 0.0]), &opts),
        Err(CompensationError::LoopTargetNotInLattice { index: 0, .. })
    ));
    assert!(matches!(
        compensate(&torus, &l, &flat, &loops, &LoopTargets::Given(vec![0.0]), &opts),
        Err(CompensationError::LoopTargetCount { .. })
    ));
    let sphere = shapes::icosphere(1);
    let foreign = DualLoop::around_vertex(&sphere, VertexId::new(0)).unwrap();
    assert!(matches!(
        compensate(&torus, &l, &flat, &[foreign], &none, &opts),
        Err(CompensationError::LoopOfOtherMesh { index: 0, .. })
    ));
    // No iterations allowed: not converged, with the residual.
    let opts0 = opts.with_max_iterations(0);
    assert!(matches!(
        compensate(&torus, &l, &flat, &loops, &none, &opts0),
        Err(CompensationError::NotConverged { residual, .. }) if residual > 1e-3
    ));
}
