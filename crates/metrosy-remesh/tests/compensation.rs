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
use metrosy_remesh::compensation::{
    Compensation, CompensationError, CompensationOptions, LoopTargets, compensate,
};
use metrosy_testkit::Rng;
use nalgebra::Vector2;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Distance of `x` from `(2π/n)Z`.
fn lattice_distance(x: f64, n: u32) -> f64 {
    let step = TAU / f64::from(n);
    (x - step * (x / step).round()).abs()
}

/// `count` distinct random vertices with curvatures `k_i · π/2` adding up to `2πχ`: random
/// `k_i ∈ {−1, 1}` (and `−2` sometimes), the last ones fixing the sum.
fn random_cones(mesh: &SurfaceMesh, rng: &mut Rng, count: usize) -> Vec<(VertexId, i32)> {
    let total = 4 * mesh.euler_characteristic() as i32; // Σ k in units of π/2
    let order = rng.permutation(mesh.num_vertices());
    let mut ks: Vec<i32> = (0..count).map(|_| if rng.below(2) == 0 { 1 } else { -1 }).collect();
    let mut sum: i32 = ks.iter().sum();
    let mut i = 0;
    while sum != total {
        let k = &mut ks[i % count];
        if sum < total && *k < 1 {
            *k += 1;
            sum += 1;
        } else if sum > total && *k > -2 {
            *k -= 1;
            sum -= 1;
        }
        i += 1;
    }
    order.into_iter().take(count).map(|v| VertexId::new(v)).zip(ks).filter(|c| c.1 != 0).collect()
}

struct Case {
    label: String,
    compensation: Compensation,
    curvature: metrosy_mesh::VertexData<f64>,
}

/// Vertex scaling on the input triangulation, then compensation of the handles of a basis.
fn compensate_cones(mesh: &SurfaceMesh, cones: &[(VertexId, i32)], label: &str) -> (Case, HomologyBasis) {
    let spec = ConeSpec::from_cones(mesh, cones, 4).unwrap();
    let options = NewtonOptions::default().with_flips(Flips::None);
    let metric = vertex_scaling(mesh, &mesh.edge_lengths(), &spec, &options).unwrap();
    let basis = HomologyBasis::new(mesh, &metric.lengths, &BasisOptions::default()).unwrap();
    let loops: Vec<DualLoop> = basis.handles().map(|g| g.dual_loop.clone()).collect();
    let genus: usize = basis.components.iter().map(|c| c.genus).sum();
    assert_eq!(loops.len(), 2 * genus);
    // Before: some loop is off the lattice (else compensation would have nothing to do).
    let rho = Connection::from_lengths(mesh, &metric.lengths).unwrap();
    let before = loops.iter().map(|l| lattice_distance(holonomy(&rho, l).unwrap(), 4)).fold(0.0, f64::max);
    assert!(before > 1e-3, "{label}: the loops are already on the lattice ({before:e})");
    let compensation = compensate(
        mesh,
        &metric.lengths,
        spec.target(),
        &loops,
        &LoopTargets::Nearest,
        &CompensationOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{label}: {e}"));
    eprintln!(
        "{label}: {} cones, {} loops off by up to {before:.3} rad; {} iterations, max |Δλ| = {:.4}, rms {:.4}, residuals {:.1e} / {:.1e}",
        cones.len(),
        loops.len(),
        compensation.iterations,
        compensation.max_log_change,
        compensation.rms_log_change,
        compensation.max_angle_residual,
        compensation.max_loop_residual
    );
    (Case { label: label.to_owned(), compensation, curvature: spec.target().clone() }, basis)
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

#[test]
fn torus_random_cones_compensated() {
    let torus = shapes::torus(3.0, 1.0, 36, 16);
    for seed in 0..4 {
        let mut rng = Rng::new(seed);
        let cones = random_cones(&torus, &mut rng, 2 + 2 * seed as usize);
        let (case, basis) = compensate_cones(&torus, &cones, &format!("torus seed {seed}"));
        check(&torus, &case, &basis);
    }
}

#[test]
fn genus_two_random_cones_compensated() {
    let surface = shapes::genus_surface(2, 4);
    assert_eq!(surface.genus(), 2);
    for seed in 0..3 {
        let mut rng = Rng::new(100 + seed);
        let cones = random_cones(&surface, &mut rng, 8 + 2 * seed as usize);
        let (case, basis) = compensate_cones(&surface, &cones, &format!("genus 2 seed {seed}"));
        check(&surface, &case, &basis);
    }
}

#[test]
fn given_targets_are_met() {
    // Targets given modulo 2π (as turning numbers would give them): one quarter turn more than
    // the nearest for the first loop.
    let torus = shapes::torus(3.0, 1.0, 30, 14);
    let cones = [(VertexId::new(3), 1), (VertexId::new(200), -1)];
    let spec = ConeSpec::from_cones(&torus, &cones, 4).unwrap();
    let metric = vertex_scaling(&torus, &torus.edge_lengths(), &spec, &NewtonOptions::default().with_flips(Flips::None))
        .unwrap();
    let basis = HomologyBasis::new(&torus, &metric.lengths, &BasisOptions::default()).unwrap();
    let loops: Vec<DualLoop> = basis.handles().map(|g| g.dual_loop.clone()).collect();
    let rho = Connection::from_lengths(&torus, &metric.lengths).unwrap();
    let nearest: Vec<f64> = loops.iter().map(|l| FRAC_PI_2 * (holonomy(&rho, l).unwrap() / FRAC_PI_2).round()).collect();
    let given = vec![nearest[0] + FRAC_PI_2 - 4.0 * TAU, nearest[1]];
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
    assert!(matches!(
        compensate(&torus, &bad, &flat, &[], &none, &opts),
        Err(CompensationError::InvalidLength { .. })
    ));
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
