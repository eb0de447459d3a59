//! Theorem 3.4 through rotation compensation on the 3D connection: the parallel field of
//! `ρ₃ + ω` has exactly the prescribed singularities and turning numbers when every |ω| < π/N.

mod common;

use metrosy_holonomy::Connection;
use metrosy_mesh::nalgebra::Vector3;
use metrosy_mesh::{HalfedgeId, VertexId, shapes};
use metrosy_rosy::compensation::{CompensationError, LoopConstraint, compensation, vertex_targets};
use metrosy_rosy::index::{least_turning, loop_target, turning_number};
use metrosy_rosy::propagate::{PropagationOptions, parallel_field};
use metrosy_rosy::{MetricView, TopologyReport};
use std::f64::consts::PI;

#[test]
fn eight_quarter_singularities_on_a_sphere() {
    let mesh = shapes::icosphere(2);
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let n = 4;
    // The vertices nearest the cube's corners.
    let mut spec: Vec<(VertexId, i32)> = Vec::new();
    for c in 0..8 {
        let corner = Vector3::new([-1.0, 1.0][c & 1], [-1.0, 1.0][(c >> 1) & 1], [-1.0, 1.0][c >> 2]).normalize();
        let v = mesh
            .vertices()
            .max_by(|&a, &b| mesh.position(a).coords.dot(&corner).total_cmp(&mesh.position(b).coords.dot(&corner)))
            .unwrap();
        spec.push((v, 1));
    }
    spec.sort();
    spec.dedup();
    assert_eq!(spec.len(), 8);
    let targets = vertex_targets(&mesh, &metric, n, &spec).unwrap();
    let comp = compensation(&mesh, &targets, &[]).unwrap();
    assert!(comp.residual < 1e-9, "residual {}", comp.residual);
    assert!(comp.fits(n), "max |ω| = {} on {:?} ≥ π/4: principal matching cannot read it", comp.max_abs, comp.max_edge);
    for h in mesh.halfedges() {
        assert_eq!(comp.omega[h], -comp.omega[mesh.twin(h)]);
    }
    let rho = metric.connection().compensated(&comp.omega);
    let p = parallel_field(&mesh, &rho, n, &PropagationOptions::default()).unwrap();
    let report = TopologyReport::new(&mesh, &p.field, &metric).unwrap();
    let cmp = report.compare(&spec);
    assert!(cmp.is_exact(), "{cmp:?}");
    // A spec that breaks Poincaré–Hopf is refused.
    let bad = vertex_targets(&mesh, &metric, n, &spec[..7]).unwrap();
    assert!(matches!(compensation(&mesh, &bad, &[]), Err(CompensationError::Unbalanced { .. })));
}

/// The two dual loops of a torus grid: around the tube (fixed i) and around the hole (fixed j).
fn torus_loops(nu: usize, nv: usize) -> [Vec<HalfedgeId>; 2] {
    let a = |i: usize, j: usize| 3 * 2 * ((i % nu) * nv + j % nv) as u32;
    let b = |i: usize, j: usize| a(i, j) + 3;
    let meridian = (0..nv).flat_map(|j| [HalfedgeId(a(0, j) + 2), HalfedgeId(b(0, j) + 1)]).collect();
    let longitude = (0..nu).flat_map(|i| [HalfedgeId(b(i, 0)), HalfedgeId(a(i, 0) + 1)]).collect();
    [meridian, longitude]
}

#[test]
fn turning_numbers_on_a_torus() {
    let (nu, nv) = (24, 12);
    let mesh = shapes::torus(3.0, 1.2, nu, nv);
    let metric = MetricView::of_embedding(&mesh).unwrap();
    assert_eq!(metric.connection(), &Connection::of_embedding(&mesh).unwrap());
    let n = 4;
    let loops = torus_loops(nu, nv);
    let targets = vertex_targets(&mesh, &metric, n, &[]).unwrap();
    for shift in [0i64, 1, -1] {
        let t: Vec<i64> = loops.iter().map(|l| least_turning(&mesh, &metric, l, n).unwrap()).collect();
        let wanted = [t[0] + shift, t[1]];
        let constraints: Vec<LoopConstraint<'_>> = loops
            .iter()
            .zip(wanted)
            .map(|(l, t)| LoopConstraint { halfedges: l, target: loop_target(&mesh, &metric, l, n, t).unwrap() })
            .collect();
        let comp = compensation(&mesh, &targets, &constraints).unwrap();
        assert!(comp.residual < 1e-9, "residual {}", comp.residual);
        assert!(comp.fits(n), "shift {shift}: max |ω| = {} ≥ π/4", comp.max_abs);
        let rho = metric.connection().compensated(&comp.omega);
        let p = parallel_field(&mesh, &rho, n, &PropagationOptions::default()).unwrap();
        let report = TopologyReport::new(&mesh, &p.field, &metric).unwrap();
        assert!(report.singularities.is_empty(), "shift {shift}: {:?}", report.singularities);
        for (l, t) in loops.iter().zip(wanted) {
            let got = turning_number(&mesh, &p.field, &metric, l).unwrap();
            assert_eq!(got.t, t, "shift {shift}");
        }
        // Homologous loops: every other meridian and longitude turns as the constrained ones.
        for i in 1..nu {
            let a = |i: usize, j: usize| 3 * 2 * ((i % nu) * nv + j % nv) as u32;
            let meridian: Vec<HalfedgeId> =
                (0..nv).flat_map(|j| [HalfedgeId(a(i, j) + 2), HalfedgeId(a(i, j) + 3 + 1)]).collect();
            assert_eq!(turning_number(&mesh, &p.field, &metric, &meridian).unwrap().t, wanted[0], "meridian {i}");
        }
        for j in 1..nv {
            let a = |i: usize, j: usize| 3 * 2 * ((i % nu) * nv + j % nv) as u32;
            let longitude: Vec<HalfedgeId> =
                (0..nu).flat_map(|i| [HalfedgeId(a(i, j) + 3), HalfedgeId(a(i, j) + 1)]).collect();
            assert_eq!(turning_number(&mesh, &p.field, &metric, &longitude).unwrap().t, wanted[1], "longitude {j}");
        }
        let slices: Vec<&[HalfedgeId]> = loops.iter().map(|l| l.as_slice()).collect();
        let report = report.with_turning_numbers(&mesh, &p.field, &metric, &slices).unwrap();
        let listed: Vec<i64> = report.turning_numbers.unwrap().iter().map(|l| l.t).collect();
        assert_eq!(listed, wanted);
        assert!(comp.max_abs < PI / n as f64);
    }
    // A loop around a constrained vertex adds nothing new: refused as dependent.
    let v = VertexId(5);
    let around: Vec<HalfedgeId> = mesh.incoming(v).collect();
    let c = [LoopConstraint { halfedges: &around, target: 0.1 }];
    assert_eq!(compensation(&mesh, &targets, &c), Err(CompensationError::DependentLoops));
    let bad = [LoopConstraint { halfedges: &[], target: 0.0 }];
    assert!(matches!(compensation(&mesh, &targets, &bad), Err(CompensationError::Loop { index: 0, .. })));
}

#[test]
fn bad_specs_are_named() {
    let mesh = shapes::icosphere(1);
    let metric = MetricView::of_embedding(&mesh).unwrap();
    assert_eq!(vertex_targets(&mesh, &metric, 0, &[]), Err(CompensationError::ZeroOrder));
    assert!(matches!(
        vertex_targets(&mesh, &metric, 4, &[(VertexId(9999), 1)]),
        Err(CompensationError::VertexOutOfRange { vertex: VertexId(9999), .. })
    ));
    assert!(matches!(
        vertex_targets(&mesh, &metric, 4, &[(VertexId(1), 1), (VertexId(1), 1)]),
        Err(CompensationError::Duplicate { .. })
    ));
    let mut t = vertex_targets(&mesh, &metric, 4, &[]).unwrap();
    t[VertexId(2)] = Some(f64::NAN);
    assert!(matches!(compensation(&mesh, &t, &[]), Err(CompensationError::NonFinite { .. })));
    let short = metrosy_mesh::VertexData::filled(3, None);
    assert!(matches!(compensation(&mesh, &short, &[]), Err(CompensationError::TargetCount { .. })));
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(16))]

    /// Random Poincaré–Hopf-valid specs on a jittered sphere: the least-norm ω meets every
    /// vertex sum, stays under π/N (singularities kept out of each other's 1-rings on this
    /// fine mesh), and the compensated parallel field has exactly the spec's singularities.
    #[test]
    fn random_specs_on_a_sphere(seed in proptest::prelude::any::<u64>(), dipoles in 0usize..3) {
        let mut rng = common::Rng::new(seed);
        let mesh = common::jitter(&shapes::icosphere(3), 0.15, &mut rng);
        let metric = MetricView::of_embedding(&mesh).unwrap();
        let n = 4;
        let mut spec: Vec<(VertexId, i32)> = Vec::new();
        let mut used = std::collections::HashSet::new();
        // 8 + d of index +1/4 and d of index −1/4: Σ = 2 = χ.
        while spec.len() < 8 + 2 * dipoles {
            let v = VertexId((rng.next_u64() % mesh.num_vertices() as u64) as u32);
            if used.contains(&v) || mesh.vertex_neighbors(v).any(|w| used.contains(&w)) {
                continue;
            }
            used.insert(v);
            spec.push((v, if spec.len() < 8 + dipoles { 1 } else { -1 }));
        }
        let targets = vertex_targets(&mesh, &metric, n, &spec).unwrap();
        let comp = compensation(&mesh, &targets, &[]).unwrap();
        proptest::prop_assert!(comp.residual < 1e-9);
        proptest::prop_assert!(comp.fits(n), "max |ω| = {} ≥ π/N", comp.max_abs);
        let rho = metric.connection().compensated(&comp.omega);
        let p = parallel_field(&mesh, &rho, n, &PropagationOptions::default()).unwrap();
        let report = TopologyReport::new(&mesh, &p.field, &metric).unwrap();
        let cmp = report.compare(&spec);
        proptest::prop_assert!(cmp.is_exact(), "{:?}", cmp);
    }
}

/// The regular tetrahedron has defect π at valence-3 vertices: a 4-RoSy face field cannot be
/// regular there (its 3 jumps turn at most 3π/4), but index 1/2 (k = 2) fits exactly.
#[test]
fn forced_vertices_of_a_tetrahedron() {
    use metrosy_mesh::nalgebra::Point3;
    let p = vec![
        Point3::new(1.0, 1.0, 1.0),
        Point3::new(1.0, -1.0, -1.0),
        Point3::new(-1.0, 1.0, -1.0),
        Point3::new(-1.0, -1.0, 1.0),
    ];
    let mesh = metrosy_mesh::SurfaceMesh::new(p, vec![[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]).unwrap();
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let none = metrosy_rosy::forced::forced_vertices(&mesh, &metric, 4, &[]).unwrap();
    assert_eq!(none.len(), 4);
    for f in &none {
        assert_eq!((f.k, f.valence), (0, 3));
        assert!((f.demand - PI).abs() < 1e-9 && (f.capacity - 0.75 * PI).abs() < 1e-12);
    }
    let halves: Vec<(VertexId, i32)> = mesh.vertices().map(|v| (v, 2)).collect();
    assert!(metrosy_rosy::forced::forced_vertices(&mesh, &metric, 4, &halves).unwrap().is_empty());
    // And then the compensated parallel field has exactly those indices.
    let targets = vertex_targets(&mesh, &metric, 4, &halves).unwrap();
    let comp = compensation(&mesh, &targets, &[]).unwrap();
    assert!(comp.max_abs < 1e-9 && comp.fits(4));
    let pf = parallel_field(&mesh, &metric.connection().compensated(&comp.omega), 4, &PropagationOptions::default())
        .unwrap();
    assert!(TopologyReport::new(&mesh, &pf.field, &metric).unwrap().compare(&halves).is_exact());
}

/// With boundary, boundary vertices are unconstrained and carry no index, and no Poincaré–Hopf
/// balance is demanded: any interior spec is met.
#[test]
fn a_disk_takes_any_interior_spec() {
    let sphere = shapes::icosphere(3);
    // Remove the southern cap: a disk whose long boundary can absorb the curvature.
    let tris: Vec<[u32; 3]> = sphere
        .faces()
        .filter(|&f| sphere.face_vertices(f).iter().map(|&v| sphere.position(v).z).sum::<f64>() > -0.9)
        .map(|f| sphere.face_vertices(f).map(|v| v.0))
        .collect();
    let mesh = metrosy_mesh::SurfaceMesh::new(sphere.positions().as_slice().to_vec(), tris).unwrap();
    assert_eq!(mesh.num_boundary_loops(), 1);
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let far = mesh.vertices().max_by(|&a, &b| mesh.position(a).z.total_cmp(&mesh.position(b).z)).unwrap();
    let near_hole = mesh
        .vertices()
        .filter(|&v| mesh.is_interior_vertex(v) && mesh.vertex_neighbors(v).all(|w| mesh.is_interior_vertex(w)))
        .min_by(|&a, &b| mesh.position(a).z.total_cmp(&mesh.position(b).z))
        .unwrap();
    assert!(mesh.is_boundary_vertex(mesh.vertices().find(|&v| mesh.is_boundary_vertex(v)).unwrap()));
    for spec in [vec![(far, 1)], vec![(far, -1)], vec![(far, 1), (near_hole, 1)], vec![]] {
        let spec: Vec<(VertexId, i32)> = spec.into_iter().filter(|(v, _)| mesh.is_interior_vertex(*v)).collect();
        let targets = vertex_targets(&mesh, &metric, 4, &spec).unwrap();
        let comp = compensation(&mesh, &targets, &[]).unwrap();
        assert!(comp.residual < 1e-9);
        assert!(comp.fits(4), "{}", comp.max_abs);
        for b in mesh.boundary_halfedges() {
            assert_eq!(comp.omega[b], 0.0);
        }
        let p = parallel_field(&mesh, &metric.connection().compensated(&comp.omega), 4, &PropagationOptions::default())
            .unwrap();
        let report = TopologyReport::new(&mesh, &p.field, &metric).unwrap();
        assert!(report.compare(&spec).is_exact(), "{spec:?}: {:?}", report.compare(&spec));
        assert_eq!(report.components[0].poincare_hopf, None);
        assert!(!report.components[0].closed);
    }
    let boundary = mesh.vertices().find(|&v| mesh.is_boundary_vertex(v)).unwrap();
    assert!(matches!(vertex_targets(&mesh, &metric, 4, &[(boundary, 1)]), Err(CompensationError::NotInterior { .. })));
}

/// Bounded compensation: where the least-norm ω already fits it is returned unchanged; on a
/// coarse sphere with crowded singularities it lowers the largest |ω| while keeping every
/// constraint; bad options are refused.
#[test]
fn bounded_compensation_keeps_constraints() {
    use metrosy_rosy::compensation::{BoundOptions, bounded_compensation};
    let mesh = shapes::icosphere(1);
    let metric = MetricView::of_embedding(&mesh).unwrap();
    // Eight +1/4 on icosahedron vertices; then two neighbouring +1/2 and four +1/4, whose
    // least-norm ω reaches 0.64.
    let easy: Vec<(VertexId, i32)> = (0..8u32).map(|i| (VertexId(i), 1)).collect();
    let hard: Vec<(VertexId, i32)> =
        [(VertexId(0), 2)].into_iter().chain((1..7u32).map(|i| (VertexId(i), 1))).collect();
    let targets = vertex_targets(&mesh, &metric, 4, &easy).unwrap();
    let crowded = vertex_targets(&mesh, &metric, 4, &hard).unwrap();
    for (t, spec) in [(&targets, &easy), (&crowded, &hard)] {
        let plain = compensation(&mesh, t, &[]).unwrap();
        // A tight bound τ = 0.6, under the least-norm maximum of the second spec.
        let opts = BoundOptions::for_order(4).with_bound(0.6).with_max_rounds(50);
        let b = bounded_compensation(&mesh, t, &[], &opts).unwrap();
        assert!(b.compensation.residual < 1e-9);
        assert!(b.compensation.max_abs <= plain.max_abs + 1e-12);
        if plain.max_abs < opts.bound {
            assert_eq!(b.rounds, 0);
            assert_eq!(b.compensation, plain);
        } else {
            assert!(b.rounds > 0 && !b.reweighted.is_empty());
            assert!(b.within_bound, "{} vs {}", b.compensation.max_abs, plain.max_abs);
        }
        assert!(b.within_bound);
        {
            let rho = metric.connection().compensated(&b.compensation.omega);
            let p = parallel_field(&mesh, &rho, 4, &PropagationOptions::default()).unwrap();
            assert!(TopologyReport::new(&mesh, &p.field, &metric).unwrap().compare(spec).is_exact());
        }
    }
    assert!(matches!(
        bounded_compensation(&mesh, &targets, &[], &BoundOptions::for_order(4).with_bound(-1.0)),
        Err(CompensationError::BadBound { .. })
    ));
    assert!(matches!(
        bounded_compensation(&mesh, &targets, &[], &BoundOptions::for_order(0)),
        Err(CompensationError::ZeroOrder)
    ));
}

/// A [`Compensator`] reused across targets, loops, bases and weights gives what a fresh
/// compensation gives, from one analysis while the unknowns stay, one factorization while the
/// weights stay, and one solve per loop while the factorization stays.
#[test]
fn a_reused_compensator_matches_fresh_solves() {
    use metrosy_rosy::compensation::{BoundOptions, Compensator, bounded_compensation, bounded_compensation_near};
    let (nu, nv) = (24, 12);
    let mesh = shapes::torus(3.0, 1.2, nu, nv);
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let n = 4;
    let loops = torus_loops(nu, nv);
    let constraints = |shift: i64| -> Vec<LoopConstraint<'_>> {
        loops
            .iter()
            .map(|l| {
                let t = least_turning(&mesh, &metric, l, n).unwrap() + shift;
                LoopConstraint { halfedges: l, target: loop_target(&mesh, &metric, l, n, t).unwrap() }
            })
            .collect()
    };
    let a = vertex_targets(&mesh, &metric, n, &[]).unwrap();
    let b = vertex_targets(&mesh, &metric, n, &[(VertexId(3), 1), (VertexId(150), -1)]).unwrap();
    let mut comp = Compensator::new(&mesh);
    let close = |x: &metrosy_rosy::compensation::Compensation, y: &metrosy_rosy::compensation::Compensation| {
        mesh.halfedges().map(|h| (x.omega[h] - y.omega[h]).abs()).fold(0.0f64, f64::max)
    };
    let wa = comp.compensation(&a, &constraints(0)).unwrap();
    assert!(close(&wa, &compensation(&mesh, &a, &constraints(0)).unwrap()) < 1e-12);
    assert_eq!(comp.stats().solves, 3, "the vertex system and both loops in one pass");
    // Other targets and loop targets on the same loops: no new analysis, factorization or loop solve.
    let wb = comp.compensation(&b, &constraints(1)).unwrap();
    assert!(close(&wb, &compensation(&mesh, &b, &constraints(1)).unwrap()) < 1e-12);
    assert!(wb.residual < 1e-9);
    assert_eq!((comp.stats().analyses, comp.stats().factorizations, comp.stats().solves), (1, 1, 4));
    // Near a base: the first round reuses the factorization too.
    let opts = BoundOptions::for_order(n);
    let near = comp.bounded_near(&b, &constraints(1), &wa.omega, &opts).unwrap();
    let fresh = bounded_compensation_near(&mesh, &b, &constraints(1), &wa.omega, &opts).unwrap();
    assert_eq!(near.rounds, fresh.rounds);
    assert!(close(&near.compensation, &fresh.compensation) < 1e-12);
    assert!(near.compensation.residual < 1e-9);
    assert_eq!((comp.stats().analyses, comp.stats().factorizations), (1, 1));
    // The probe of design's user loops: independent loops pass, a loop around a vertex does not.
    comp.check_loops(&a, &constraints(0)).unwrap();
    let around: Vec<HalfedgeId> = mesh.incoming(VertexId(5)).collect();
    let dependent = [LoopConstraint { halfedges: &around, target: 0.0 }];
    assert_eq!(comp.check_loops(&a, &dependent), Err(CompensationError::DependentLoops));
    assert_eq!(comp.compensation(&a, &dependent), Err(CompensationError::DependentLoops));
    // Fewer unknowns (a vertex without a target) need a new analysis, and still match.
    let mut partial = a.clone();
    partial[VertexId(40)] = None;
    let wp = comp.compensation(&partial, &constraints(0)).unwrap();
    assert!(close(&wp, &compensation(&mesh, &partial, &constraints(0)).unwrap()) < 1e-12);
    assert_eq!(comp.stats().analyses, 2);
    // Reweighting rounds refactorize on the same analysis and match fresh ones.
    let crowded: Vec<(VertexId, i32)> =
        std::iter::once(VertexId(0)).chain(mesh.vertex_neighbors(VertexId(0))).map(|v| (v, 1)).collect();
    let mut sings = crowded.clone();
    sings.extend((0..crowded.len()).map(|i| (VertexId(100 + 13 * i as u32), -1)));
    let c = vertex_targets(&mesh, &metric, n, &sings).unwrap();
    let tight = BoundOptions::for_order(n).with_bound(0.3).with_max_rounds(4);
    let before = comp.stats();
    let reused = comp.bounded(&c, &[], &tight).unwrap();
    let fresh = bounded_compensation(&mesh, &c, &[], &tight).unwrap();
    assert!(reused.rounds > 0, "the spec needs reweighting");
    assert_eq!(
        (reused.rounds, reused.within_bound, reused.repaired),
        (fresh.rounds, fresh.within_bound, fresh.repaired)
    );
    assert!(close(&reused.compensation, &fresh.compensation) < 1e-12);
    assert_eq!(comp.stats().analyses, before.analyses + 1, "all targets again: the first unknown set");
    assert_eq!(comp.stats().factorizations, before.factorizations + 1 + reused.rounds);
}
