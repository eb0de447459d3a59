//! Ricci flow on the shared meshes (issue "Exact means exact", item 6): with weighted Delaunay
//! flips, the inversive-distance Ricci flow meets random valid cone specs for N = 4 and N = 6 on
//! every manifold mesh of the shared folder (closed, and with a fixed boundary), to 1e-10 on the
//! input triangulation, where on the input triangulation alone it stops at a degenerate face.
//!
//! The specs are drawn as in `metric_flips.rs` (`metrosy_tests::random_spec`, the same stream).

use metrosy_mesh::{SurfaceMesh, VertexId, io};
use metrosy_metric::{
    ConeMetric, ConeSpec, Convergence, Flips, Method, MetricError, NewtonOptions, Triangulation, ricci_flow,
};
use metrosy_tests::{Rng, meshes_dir, random_spec};

/// Every manifold mesh of the shared folder (`INDEX.md` without `bad/`).
const MESHES: [&str; 14] = [
    "bob_small.obj",
    "spot_low.obj",
    "bimba_1k.obj",
    "rocker_arm_1250.obj",
    "eight_1536.obj",
    "genus3_3572.obj",
    "fertility_9k.obj",
    "amphora.obj",
    "botijo.obj",
    "venus_100k.obj",
    "cat_head.obj",
    "half_torus.obj",
    "chipped_torus.obj",
    "bunny.obj",
];

/// Checks an exact Ricci-flow metric: residual on the input triangulation, every curvature at
/// its target (read from the signed corner angles where input faces fold), Gauss–Bonnet.
fn check(case: &str, mesh: &SurfaceMesh, spec: &ConeSpec, metric: &ConeMetric) {
    assert_eq!(metric.method, Method::RicciFlow, "{case}");
    assert!(metric.max_residual <= 1e-10, "{case}: residual {:e} ({:?})", metric.max_residual, metric.convergence);
    assert!(
        matches!(metric.convergence, Convergence::Tolerance | Convergence::RoundOff),
        "{case}: {:?}",
        metric.convergence
    );
    if metric.folded_faces.is_empty() {
        metric.check_triangles(mesh).unwrap_or_else(|e| panic!("{case}: {e}"));
    }
    for v in mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)) {
        let (k, target) = (metric.curvature[v], spec.target()[v]);
        assert!((k - target).abs() <= 1e-10, "{case}: {v} has curvature {k}, target {target}");
    }
    let total: f64 = metric.curvature.as_slice().iter().sum();
    let expected = std::f64::consts::TAU * mesh.euler_characteristic() as f64;
    assert!((total - expected).abs() < 1e-8, "{case}: Σ K = {total}, 2πχ = {expected}");
}

#[test]
fn ricci_flow_meets_random_cone_specs_on_every_manifold_mesh() {
    let Some(dir) = meshes_dir() else { return };
    let mut rng = Rng::new(2026);
    let mut flipped = 0;
    for name in MESHES {
        let mesh = io::load(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        for n in [4, 6] {
            let sings = random_spec(&mesh, n, &mut rng);
            let case = format!("{name} N = {n} {sings:?}");
            let spec = ConeSpec::from_cones(&mesh, &sings, n).unwrap();
            let clock = std::time::Instant::now();
            let metric = ricci_flow(&mesh, &mesh.edge_lengths(), &spec, &NewtonOptions::default())
                .unwrap_or_else(|e| panic!("{case}: {e}"));
            let seconds = clock.elapsed().as_secs_f64();
            check(&case, &mesh, &spec, &metric);
            let Triangulation::IntrinsicDelaunay { flips } = metric.triangulation else {
                panic!("{case}: {:?}", metric.triangulation)
            };
            flipped += usize::from(flips > 0);
            println!(
                "{name} N = {n}: {} singularities, {} iterations, residual {:.1e} (bound {:.1e}, {:?}), {flips} flips, {} folded faces, {seconds:.2} s",
                sings.len(),
                metric.iterations,
                metric.max_residual,
                metric.round_off,
                metric.convergence,
                metric.folded_faces.len()
            );
        }
    }
    assert!(flipped > 0);
}

/// Directional's `.sings` format: `N count`, then `vertex k` lines.
fn read_sings(relative: &str) -> Option<(u32, Vec<(VertexId, i32)>)> {
    let text = std::fs::read_to_string(metrosy_tests::shared_file(relative)?).unwrap();
    let mut numbers = text.split_whitespace().map(|x| x.parse::<i64>().unwrap());
    let (n, count) = (numbers.next().unwrap() as u32, numbers.next().unwrap() as usize);
    let cones = (0..count).map(|_| (VertexId::new(numbers.next().unwrap() as usize), numbers.next().unwrap() as i32));
    Some((n, cones.collect()))
}

#[test]
fn corner_specs_need_the_flips_and_converge_with_them() {
    let Some(dir) = meshes_dir() else { return };
    let relative = "specs/bimba_1k_corners.sings";
    let Some((n, cones)) = read_sings(relative) else {
        assert!(!std::env::var("CI").is_ok_and(|v| v == "true"), "{relative} not found; required under CI=true");
        eprintln!("skipping: {relative} not found beside the shared meshes");
        return;
    };
    let mesh = io::load(dir.join("bimba_1k.obj")).unwrap();
    let spec = ConeSpec::from_cones(&mesh, &cones, n).unwrap();
    let lengths = mesh.edge_lengths();
    // On the input triangulation a triangle next to a cone is pushed past its triangle inequality.
    let plain = ricci_flow(&mesh, &lengths, &spec, &NewtonOptions::default().with_flips(Flips::None));
    match plain {
        Err(MetricError::DegenerateTriangles { faces, residual, .. }) => assert!(!faces.is_empty() && residual > 1e-3),
        other => panic!("without flips: {:?}", other.map(|m| m.max_residual)),
    }
    let metric = ricci_flow(&mesh, &lengths, &spec, &NewtonOptions::default()).unwrap();
    check("bimba_1k corners", &mesh, &spec, &metric);
}
