//! Theorems the solvers must satisfy, over built-in shapes with random small perturbations.

use metrosy_mesh::nalgebra::Point3;
use metrosy_mesh::{EdgeData, SurfaceMesh, VertexData, VertexId, intrinsic, shapes};
use metrosy_metric::{
    Boundary, ConeMetric, ConeSpec, Flips, LineSearch, Merit, Method, MetricError, NewtonOptions, SpecError,
    linear_scaling, ricci_flow, vertex_scaling,
};
use proptest::prelude::*;
use std::f64::consts::TAU;

/// A bumpy square grid: a disk with a boundary.
fn disk(n: usize) -> SurfaceMesh {
    let flat = shapes::grid(n);
    let lifted = flat.positions().map(|p| Point3::new(p.x, p.y, 0.2 * (3.0 * p.x).sin() * (2.0 * p.y).cos()));
    flat.with_positions(lifted).unwrap()
}

fn shape(which: usize) -> SurfaceMesh {
    match which % 4 {
        0 => shapes::icosphere(1),
        1 => shapes::torus(3.0, 1.0, 12, 8),
        2 => shapes::genus_surface(2, 1),
        _ => disk(6),
    }
}

/// Moves every vertex by up to `amount` times the mean edge length.
fn perturbed(mesh: &SurfaceMesh, jitter: &[f64], amount: f64) -> SurfaceMesh {
    let l = mesh.edge_lengths();
    let mean = l.as_slice().iter().sum::<f64>() / l.len() as f64;
    let moved = mesh
        .positions()
        .iter()
        .map(|(v, p)| {
            let k = 3 * v.index();
            let d = |i: usize| amount * mean * jitter[(k + i) % jitter.len()];
            Point3::new(p.x + d(0), p.y + d(1), p.z + d(2))
        })
        .collect();
    mesh.with_positions(moved).unwrap()
}

fn curvature(mesh: &SurfaceMesh, lengths: &EdgeData<f64>) -> VertexData<f64> {
    intrinsic::curvatures(mesh, &intrinsic::corner_angles(mesh, lengths).unwrap())
}

/// The spec whose targets are the curvature of `lengths` (interior only, fixed boundary).
fn spec_of(mesh: &SurfaceMesh, lengths: &EdgeData<f64>) -> Option<ConeSpec> {
    intrinsic::check_triangles(mesh, lengths).ok()?;
    let mut k = curvature(mesh, lengths);
    for v in mesh.vertices() {
        if mesh.is_boundary_vertex(v) {
            k[v] = 0.0;
        }
    }
    Some(ConeSpec::new(mesh, k, Boundary::FixedLengths).unwrap())
}

/// A random conformal factor, 0 on the boundary.
fn factor(mesh: &SurfaceMesh, values: &[f64]) -> VertexData<f64> {
    mesh.vertices().map(|v| if mesh.is_boundary_vertex(v) { 0.0 } else { values[v.index() % values.len()] }).collect()
}

fn scaled(mesh: &SurfaceMesh, lengths: &EdgeData<f64>, u: &VertexData<f64>) -> EdgeData<f64> {
    metrosy_mesh::intrinsic::scale_conformally(mesh, lengths, u.as_slice()).expect("one factor per vertex")
}

fn assert_gauss_bonnet(mesh: &SurfaceMesh, m: &ConeMetric) {
    let k = curvature(mesh, &m.lengths);
    assert!(intrinsic::gauss_bonnet_defect(mesh, &k).abs() < 1e-9);
    assert!(intrinsic::gauss_bonnet_defect(mesh, &m.curvature).abs() < 1e-9);
}

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::with_cases(24) })]

    #[test]
    fn conformal_factor_is_recovered_up_to_the_gauge(
        which in 0usize..4,
        jitter in prop::collection::vec(-1.0f64..1.0, 64),
        values in prop::collection::vec(-0.3f64..0.3, 61),
    ) {
        let mesh = perturbed(&shape(which), &jitter, 0.05);
        let l = mesh.edge_lengths();
        let u_true = factor(&mesh, &values);
        // A factor that breaks a triangle has no curvature to aim at: such cases are skipped.
        let spec = spec_of(&mesh, &scaled(&mesh, &l, &u_true));
        prop_assume!(spec.is_some());
        let spec = spec.unwrap();
        let options = NewtonOptions::default();
        // Uniqueness holds within one triangulation: the input's, so no flips here.
        let fixed = options.with_flips(Flips::None);

        let m = vertex_scaling(&mesh, &l, &spec, &fixed).unwrap();
        // The tolerance (1e-10) holds at the free vertices; the gauge vertex of a closed mesh
        // carries the sum of their residuals (Gauss–Bonnet), so `max_residual` may be a few
        // times larger there.
        prop_assert!(m.max_residual <= 1e-9, "{}", m.max_residual);
        m.check_triangles(&mesh).unwrap();
        assert_gauss_bonnet(&mesh, &m);
        // Closed: u is pinned at one vertex, so it matches u_true up to a constant; with a
        // fixed boundary it matches exactly.
        let closed = mesh.num_boundary_halfedges() == 0;
        let gauge = VertexId::new(0); // the lowest vertex of the (single) component
        let shift = if closed { u_true[gauge] - m.u[gauge] } else { 0.0 };
        for v in mesh.vertices() {
            prop_assert!((m.u[v] + shift - u_true[v]).abs() < 1e-8, "{}: {} vs {}", v, m.u[v] + shift, u_true[v]);
        }

        // With Delaunay flips (a different triangulation, so other factors) the curvature is
        // met too, carried back onto the input triangulation.
        let d = vertex_scaling(&mesh, &l, &spec, &options).unwrap();
        prop_assert!(d.max_residual <= 1e-9, "flips: residual {}", d.max_residual);
        d.check_triangles(&mesh).unwrap();
        assert_gauss_bonnet(&mesh, &d);

        // Ricci flow meets the same curvature (with its own lengths).
        let r = ricci_flow(&mesh, &l, &spec, &options).unwrap();
        prop_assert!(r.max_residual <= 1e-9, "{}", r.max_residual);
        r.check_triangles(&mesh).unwrap();
        assert_gauss_bonnet(&mesh, &r);
        // The tolerance holds at the free vertices; the gauge vertex carries their sum (as above).
        for (v, &k) in r.curvature.iter().filter(|(v, _)| mesh.is_interior_vertex(*v)) {
            let tolerance = if closed && v == gauge { 1e-9 } else { 1e-10 };
            prop_assert!((k - spec.target()[v]).abs() <= tolerance, "{v}: {:e}", k - spec.target()[v]);
        }
    }

    #[test]
    fn linear_scaling_is_the_first_newton_step(
        which in 0usize..4,
        jitter in prop::collection::vec(-1.0f64..1.0, 64),
        values in prop::collection::vec(-0.2f64..0.2, 61),
    ) {
        let mesh = perturbed(&shape(which), &jitter, 0.05);
        let l = mesh.edge_lengths();
        let spec = spec_of(&mesh, &scaled(&mesh, &l, &factor(&mesh, &values)));
        prop_assume!(spec.is_some());
        let spec = spec.unwrap();
        let linear = linear_scaling(&mesh, &l, &spec).unwrap();
        // Linear scaling linearises the input triangulation's energy: no flips.
        let one = NewtonOptions::default().with_max_iterations(1).with_flips(Flips::None);
        let first = match vertex_scaling(&mesh, &l, &spec, &one) {
            Ok(m) => m,
            Err(MetricError::NotConverged { metric, .. }) => *metric,
            Err(e) => panic!("{e}"),
        };
        // The claim holds for a full first step, which a small factor gives.
        prop_assume!(first.history.last().is_some_and(|r| r.step == 1.0));
        for v in mesh.vertices() {
            prop_assert!((first.u[v] - linear.u[v]).abs() <= 1e-12 * (1.0 + linear.u[v].abs()));
        }
        prop_assert!(linear.invalid_faces.is_empty());
        prop_assert_eq!(linear.max_residual, first.max_residual);
        assert_gauss_bonnet(&mesh, &linear);
    }

    #[test]
    fn current_curvature_as_target_leaves_the_metric(
        which in 0usize..4,
        jitter in prop::collection::vec(-1.0f64..1.0, 64),
    ) {
        let mesh = perturbed(&shape(which), &jitter, 0.1);
        let l = mesh.edge_lengths();
        let spec = spec_of(&mesh, &l).unwrap();
        for m in [
            vertex_scaling(&mesh, &l, &spec, &NewtonOptions::default()).unwrap(),
            ricci_flow(&mesh, &l, &spec, &NewtonOptions::default()).unwrap(),
        ] {
            prop_assert!(m.iterations <= 1);
            prop_assert!(m.u.as_slice().iter().all(|u| u.abs() < 1e-12));
            for (e, &x) in m.lengths.iter() {
                prop_assert!((x - l[e]).abs() <= 1e-12 * l[e]);
            }
        }
    }

    #[test]
    fn specs_breaking_gauss_bonnet_are_rejected_before_solving(
        which in 0usize..3,
        vertex in 0usize..40,
        excess in prop_oneof![-1.0f64..-1e-6, 1e-6f64..1.0],
    ) {
        let mesh = shape(which);
        let l = mesh.edge_lengths();
        let mut k = curvature(&mesh, &l);
        let v = VertexId::new(vertex % mesh.num_vertices());
        k[v] += excess;
        let expected = TAU * mesh.euler_characteristic() as f64;
        match ConeSpec::new(&mesh, k, Boundary::FixedLengths) {
            Err(SpecError::GaussBonnet { sum, expected: e, component: 0, .. }) => {
                prop_assert!((e - expected).abs() < 1e-12);
                prop_assert!((sum - expected - excess).abs() < 1e-9);
            }
            other => prop_assert!(false, "{:?}", other),
        }
        // A spec valid for another mesh is checked again by the solvers.
        let other = shapes::icosphere(2);
        let spec = spec_of(&other, &other.edge_lengths()).unwrap();
        let is_spec_error = |r: Result<ConeMetric, MetricError>| matches!(r, Err(MetricError::Spec(_)));
        prop_assert!(is_spec_error(vertex_scaling(&mesh, &l, &spec, &NewtonOptions::default())));
        prop_assert!(is_spec_error(ricci_flow(&mesh, &l, &spec, &NewtonOptions::default())));
        prop_assert!(is_spec_error(linear_scaling(&mesh, &l, &spec)));
    }
}

#[test]
fn geodesic_curvature_boundary_flattens_a_disk_into_a_round_polygon() {
    let mesh = disk(6);
    let l = mesh.edge_lengths();
    let boundary: Vec<_> = mesh.vertices().filter(|&v| mesh.is_boundary_vertex(v)).collect();
    let mut k = mesh.vertex_data(0.0);
    for &v in &boundary {
        k[v] = TAU / boundary.len() as f64;
    }
    let spec = ConeSpec::new(&mesh, mesh.vertex_data(0.0), Boundary::GeodesicCurvature(k.clone())).unwrap();
    for m in [
        vertex_scaling(&mesh, &l, &spec, &NewtonOptions::default()).unwrap(),
        ricci_flow(&mesh, &l, &spec, &NewtonOptions::default()).unwrap(),
    ] {
        assert!(m.max_residual <= 1e-10);
        m.check_triangles(&mesh).unwrap();
        for v in mesh.vertices() {
            let want = if mesh.is_boundary_vertex(v) { k[v] } else { 0.0 };
            assert!((m.curvature[v] - want).abs() <= 1e-10, "{v}: {} vs {want}", m.curvature[v]);
        }
        // The boundary moved: u is free there (the gauge vertex excepted).
        assert!(boundary.iter().any(|&v| m.u[v].abs() > 1e-3));
    }
}

#[test]
fn extreme_cones_leave_invalid_triangles_in_linear_scaling_and_typed_errors_in_newton() {
    let mesh = shapes::icosphere(1);
    let l = mesh.edge_lengths();
    // Cone angles of π/4 at two neighbours and 3π/2 at a third vertex.
    let [a, b] = mesh.edge_vertices(metrosy_mesh::EdgeId::new(0));
    let c = mesh.vertices().find(|&v| v != a && v != b && !mesh.vertex_neighbors(a).any(|w| w == v)).unwrap();
    let spec = ConeSpec::from_cones(&mesh, &[(a, 7), (b, 7), (c, 2)], 8).unwrap();
    let linear = linear_scaling(&mesh, &l, &spec).unwrap();
    println!("linear: {} invalid faces, residual {}", linear.invalid_faces.len(), linear.max_residual);
    assert!(!linear.invalid_faces.is_empty());
    assert_eq!(linear.max_residual, f64::INFINITY);
    assert_eq!(linear.check_triangles(&mesh).unwrap_err().faces, linear.invalid_faces);
    for result in [
        vertex_scaling(&mesh, &l, &spec, &NewtonOptions::default()),
        ricci_flow(&mesh, &l, &spec, &NewtonOptions::default()),
    ] {
        match result {
            Ok(m) => {
                assert!(m.max_residual <= 1e-10);
                m.check_triangles(&mesh).unwrap();
            }
            Err(MetricError::DegenerateTriangles { faces, residual, .. }) => {
                println!("blocked by {faces:?} at {residual}");
                assert!(!faces.is_empty() && residual > 1e-10);
            }
            Err(e) => panic!("{e}"),
        }
    }
}

#[test]
fn progress_sees_every_iteration() {
    let mesh = shapes::torus(3.0, 1.0, 16, 8);
    let l = mesh.edge_lengths();
    let spec = ConeSpec::from_cones(&mesh, &[], 4).unwrap();
    // The default line search (on the residual) records no energy; the energy's does.
    let mut plain = Vec::new();
    let m = metrosy_metric::cone_metric(Method::VertexScaling, &mesh, &l, &spec, &NewtonOptions::default(), |r| {
        plain.push(*r)
    })
    .unwrap();
    assert_eq!(plain.len(), m.iterations + 1);
    assert!(plain.iter().zip(&m.history).all(|(a, b)| a.max_residual == b.max_residual && a.energy.is_nan()));
    let mut seen = Vec::new();
    let options = NewtonOptions::default().with_line_search(LineSearch::default().with_merit(Merit::Energy));
    let m = metrosy_metric::cone_metric(Method::VertexScaling, &mesh, &l, &spec, &options, |r| seen.push(*r)).unwrap();
    assert!(m.iterations >= 2);
    assert_eq!(seen, m.history);
    assert_eq!(seen.len(), m.iterations + 1);
    // Both searches take the same steps here.
    assert_eq!(seen.iter().map(|r| r.step).collect::<Vec<_>>(), plain.iter().map(|r| r.step).collect::<Vec<_>>());
    // The energy decreases, up to its rounding error in the last steps (where the line search
    // tests the residual instead).
    assert!(seen.windows(2).all(|w| w[1].energy < w[0].energy + 1e-12 * w[0].energy.abs()));
    assert!(seen[1].energy < seen[0].energy);
    let err = vertex_scaling(&mesh, &l, &spec, &NewtonOptions::default().with_tolerance(-1.0)).unwrap_err();
    assert!(matches!(err, MetricError::Option { name: "tolerance", .. }));
}

#[test]
fn unreferenced_vertices_keep_u_zero() {
    let torus = shapes::torus(3.0, 1.0, 12, 8);
    let mut p = torus.positions().as_slice().to_vec();
    p.push(Point3::new(10.0, 0.0, 0.0));
    let mesh = SurfaceMesh::new(p, torus.triangles()).unwrap();
    let stray = VertexId::new(mesh.num_vertices() - 1);
    let l = mesh.edge_lengths();
    let bump: Vec<f64> = (0..mesh.num_vertices()).map(|i| 0.1 * (i as f64).sin()).collect();
    let mut u = factor(&mesh, &bump);
    u[stray] = 0.0;
    let spec = spec_of(&mesh, &scaled(&mesh, &l, &u)).unwrap();
    assert_eq!(
        ConeSpec::from_cones(&mesh, &[(stray, 0)], 4).unwrap_err(),
        SpecError::UnknownVertex { vertex: stray, out_of_range: false, value: 0.0 }
    );
    for m in [
        vertex_scaling(&mesh, &l, &spec, &NewtonOptions::default()).unwrap(),
        ricci_flow(&mesh, &l, &spec, &NewtonOptions::default()).unwrap(),
        linear_scaling(&mesh, &l, &spec).unwrap(),
    ] {
        assert_eq!(m.u[stray], 0.0);
        assert_eq!(m.curvature[stray], 0.0);
        assert_gauss_bonnet(&mesh, &m);
    }
}

/// A full Newton step that raises the residual but lowers the energy (the first step of a
/// k = 3 cone on a torus): with no backtracking allowed, the residual's search finds nothing,
/// and the iteration is searched again on the energy, which takes it — as the energy's own
/// search does, step for step.
#[test]
fn a_step_the_residual_rejects_is_searched_again_on_the_energy() {
    let mesh = shapes::torus(3.0, 1.0, 24, 12);
    let l = mesh.edge_lengths();
    let spec = ConeSpec::from_cones(&mesh, &[(VertexId(0), 3), (VertexId(144), -3)], 4).unwrap();
    let strict = LineSearch::default().with_max_backtracks(0);
    let on =
        |merit| vertex_scaling(&mesh, &l, &spec, &NewtonOptions::default().with_line_search(strict.with_merit(merit)));
    let residual = on(Merit::Residual).unwrap();
    let energy = on(Merit::Energy).unwrap();
    assert!(residual.max_residual <= 1e-10);
    let steps = |m: &ConeMetric| m.history.iter().map(|r| r.step).collect::<Vec<_>>();
    assert_eq!(steps(&residual), steps(&energy));
    // With backtracking, the residual's search halves the first step instead.
    let free = vertex_scaling(&mesh, &l, &spec, &NewtonOptions::default()).unwrap();
    assert_eq!(free.history[1].step, 0.5);
}
