//! The design pipeline on the shared meshes (issue: rosy crate and the design pipeline):
//! Poincaré–Hopf-valid specs of several kinds and symmetry orders give fields whose topology,
//! measured independently in the embedding, is exactly the prescribed one.

use metrosy_mesh::{SurfaceMesh, VertexId};
use metrosy_rosy::compensation::vertex_targets;
use metrosy_rosy::{DesignStatus, MetricSource, MetricView, RosySpec, design, io as rosy_io};
use metrosy_tests::{load_shared_mesh, shared_file};

fn spread_out(mesh: &SurfaceMesh, count: usize) -> Vec<VertexId> {
    metrosy_tests::spread_out(mesh, count, 7)
}

/// The three spec kinds of the issue: minimal (|χ|·N singularities of index ±1/N), single (one
/// of index χ) and pairs (minimal plus three ±1/N pairs).
fn specs(mesh: &SurfaceMesh, n: u32) -> Vec<(&'static str, Vec<(VertexId, i32)>)> {
    let chi = mesh.euler_characteristic();
    let count = chi.unsigned_abs() as usize * n as usize;
    let sign = if chi > 0 { 1 } else { -1 };
    let pts = spread_out(mesh, count + 6);
    let minimal: Vec<_> = pts[..count].iter().map(|&v| (v, sign)).collect();
    let mut pairs = minimal.clone();
    pairs.extend(pts[count..].iter().enumerate().map(|(i, &v)| (v, if i % 2 == 0 { 1 } else { -1 })));
    let mut out = vec![("minimal", minimal), ("pairs", pairs)];
    if chi != 0 {
        out.push(("single", vec![(pts[0], (chi * i64::from(n)) as i32)]));
    }
    out
}

/// Which symmetry orders and spec kinds run on a mesh: every one on the small meshes, a few on
/// the two large ones to keep the test short: botijo (82k faces, genus 5) N = 4 with its single
/// index −32/4 (forced curves given index), venus (100k faces, forced valence-3 vertices) N = 4
/// minimal and pairs and N = 6 minimal.
fn runs(mesh: &str, n: u32, kind: &str) -> bool {
    match mesh {
        "botijo.obj" => n == 4,
        "venus_100k.obj" => (n == 4 && kind != "single") || (n == 6 && kind == "minimal"),
        _ => true,
    }
}

#[test]
fn closed_meshes_get_exactly_the_prescribed_topology() {
    let meshes = metrosy_tests::CLOSED_MESHES;
    let (mut designs, mut grouped, mut exact) = (0, 0, 0);
    for name in meshes {
        let Some(mesh) = load_shared_mesh(name) else { return };
        for n in [1u32, 2, 3, 4, 6] {
            for (kind, sings) in specs(&mesh, n) {
                if !runs(name, n, kind) {
                    continue;
                }
                let d = design(&mesh, &RosySpec::new(n, sings.clone()))
                    .unwrap_or_else(|e| panic!("{name} N={n} {kind}: {e}"));
                // Without refinement a spec that no vertex or region can carry is spread (or
                // carries clusters at forced places) and says so; every prescribed sum holds.
                let status = d.status();
                assert_ne!(status, DesignStatus::NotExact, "{name} N={n} {kind}");
                if status == DesignStatus::Exact {
                    exact += 1;
                    let vectors = d.field.vectors(&mesh).unwrap();
                    let mut counted = metrosy_tests::count::singularities(&mesh, &vectors, n);
                    let mut want: Vec<_> = sings.iter().copied().filter(|s| s.1 != 0).collect();
                    counted.sort_unstable();
                    want.sort_unstable();
                    assert_eq!(counted, want, "{name} N={n} {kind}: exact by the report, not by the count");
                } else {
                    assert!(!d.spread.is_empty(), "{name} N={n} {kind}: not exact without a reported cluster");
                }
                assert!(
                    d.spread.iter().all(|s| s.measured == s.ball.k),
                    "{name} N={n} {kind}: {:?}, spread {:?}, max |ω| {} (π/N {})",
                    d.comparison,
                    d.spread.iter().map(|s| (s.ball.k, s.measured)).collect::<Vec<_>>(),
                    d.max_omega,
                    std::f64::consts::PI / f64::from(n)
                );
                // Independently of the pipeline's own bookkeeping: every measured singularity is
                // prescribed or inside a spread ball, and Poincaré–Hopf holds.
                assert!(d.report.poincare_hopf_holds(), "{name} N={n} {kind}");
                let total: i64 = d.report.singularities.iter().map(|s| i64::from(s.k)).sum();
                assert_eq!(total, mesh.euler_characteristic() * i64::from(n), "{name} N={n} {kind}");
                // Vertex sets the bound forced to carry index are reported, with a flux their
                // curve could not carry, and lie in the clusters the comparison left out.
                for f in d.forced.iter().filter(|f| !f.group.is_empty()) {
                    assert!(f.demand >= f.capacity, "{name} N={n} {kind}: {f:?}");
                    assert!(
                        f.group.iter().any(|&v| d.spread.iter().any(|s| s.ball.distribution.iter().any(|u| u.0 == v))),
                        "{name} N={n} {kind}: group-forced set outside every cluster"
                    );
                    grouped += 1;
                }
                designs += 1;
            }
        }
    }
    assert!(designs > 100, "only {designs} designs ran");
    assert!(exact * 3 > designs * 2, "only {exact} of {designs} designs are exact without refinement");
    // bimba N = 6, fertility's single singularity and others need group-forced sets.
    assert!(grouped > 0, "no design needed a group-forced set");
}

#[test]
fn boundary_meshes_get_exactly_the_prescribed_topology() {
    for name in ["cat_head.obj", "half_torus.obj", "chipped_torus.obj"] {
        let Some(mesh) = load_shared_mesh(name) else { return };
        for n in [1u32, 2, 4] {
            let pts = spread_out(&mesh, 4);
            let sings = vec![(pts[1], 1), (pts[2], -1), (pts[3], 1)];
            let d = design(&mesh, &RosySpec::new(n, sings)).unwrap_or_else(|e| panic!("{name} N={n}: {e}"));
            assert!(
                d.is_exact(),
                "{name} N={n}: {:?} loops {:?}",
                d.comparison,
                d.loops.iter().map(|l| (l.kind, l.target, l.measured)).collect::<Vec<_>>()
            );
            let boundaries = d.loops.iter().filter(|l| l.kind == metrosy_rosy::design::LoopKind::Boundary).count();
            assert_eq!(
                boundaries,
                mesh.num_boundary_loops().saturating_sub(1),
                "{name}: b − 1 boundary loops carry turning numbers"
            );
        }
    }
}

#[test]
fn bimba_corner_spec_is_exact_where_least_norm_is_not() {
    let (Some(mesh), Some(spec_path)) = (load_shared_mesh("bimba_1k.obj"), shared_file("specs/bimba_1k_corners.sings"))
    else {
        return;
    };
    let sings = rosy_io::read_sings(&spec_path, Some(&mesh)).unwrap();
    // The plain least-norm compensation leaves excess singularities here (DESIGN §3.4a) …
    let view = MetricView::of_embedding(&mesh).unwrap();
    let targets = vertex_targets(&mesh, &view, sings.n, &sings.singularities).unwrap();
    let least = metrosy_rosy::compensation::compensation(&mesh, &targets, &[]).unwrap();
    assert!(least.max_abs > std::f64::consts::PI / 4.0, "least-norm ω fits: {}", least.max_abs);
    // … the pipeline's bounded re-solve is exact.
    let d = design(&mesh, &RosySpec::new(sings.n, sings.singularities.clone())).unwrap();
    assert!(d.is_exact(), "{:?}", d.comparison);
    assert!(d.max_omega < std::f64::consts::PI / 4.0);
}

#[test]
fn venus_forced_vertices_are_reported_and_carry_zero_sum_clusters() {
    let (Some(mesh), Some(spec_path)) =
        (load_shared_mesh("venus_100k.obj"), shared_file("specs/venus_100k_corners.sings"))
    else {
        return;
    };
    let sings = rosy_io::read_sings(&spec_path, Some(&mesh)).unwrap();
    let spec = RosySpec::new(sings.n, sings.singularities.clone()).with_source(MetricSource::Input);
    let d = design(&mesh, &spec).unwrap();
    assert_eq!(d.forced.len(), 3, "three forced valence-3 vertices: {:?}", d.forced);
    for f in &d.forced {
        assert_eq!(f.valence, 3);
        // Each forced vertex is the centre of a zero-sum cluster, and nothing else is off.
        let ball = d.spread.iter().find(|s| s.ball.vertex == f.vertex).expect("forced vertex spread");
        assert_eq!((ball.ball.k, ball.measured), (0, 0));
    }
    // Not exact, and said so: the clusters are the only difference.
    assert_eq!(d.status(), DesignStatus::Forced, "{:?}", d.comparison);
}

#[test]
fn spot_low_flat_cone_and_input_sources_agree() {
    let Some(mesh) = load_shared_mesh("spot_low.obj") else { return };
    let sings: Vec<_> = spread_out(&mesh, 8).into_iter().map(|v| (v, 1)).collect();
    let flat = design(&mesh, &RosySpec::new(4, sings.clone())).unwrap();
    assert_eq!(flat.source, MetricSource::FlatCone, "{:?}", flat.fallback);
    let metric = flat.metric.as_ref().expect("flat cone metric");
    assert!(metric.max_residual <= 1e-10);
    // On the flat cone metric nothing is left for the co-exact part: every vertex target is
    // within the metric's residual of zero (genus 0: no handles either).
    let view = MetricView::from_lengths(&mesh, &metric.lengths).unwrap();
    let targets = vertex_targets(&mesh, &view, 4, &sings).unwrap();
    let worst = targets.as_slice().iter().flatten().fold(0.0f64, |a, t| a.max(t.abs()));
    assert!(worst <= 1e-9, "co-exact source {worst}");
    // The report also reads the output in the source metric and lists where the two disagree.
    assert!(flat.report.differences.is_some());
    let input = design(&mesh, &RosySpec::new(4, sings).with_source(MetricSource::Input)).unwrap();
    assert!(input.report.differences.is_none());
    assert!(flat.is_exact() && input.is_exact());
    assert_eq!(flat.report.singularities, input.report.singularities);
}

#[test]
fn boundary_meshes_align_exactly() {
    // With boundary alignment the field runs along every boundary edge; its corners complete
    // Poincaré–Hopf (Σ k + Σ m = Nχ) for the interior spec, here none and a ± pair.
    for name in ["cat_head.obj", "half_torus.obj", "chipped_torus.obj"] {
        let Some(mesh) = load_shared_mesh(name) else { return };
        let pair = spread_out(&mesh, 2);
        for n in [2u32, 4, 6] {
            for sings in [vec![], vec![(pair[0], 1), (pair[1], -1)]] {
                let d = design(&mesh, &RosySpec::new(n, sings.clone()).with_boundary_alignment()).unwrap();
                let a = d.alignment.as_ref().unwrap();
                println!(
                    "{name} N = {n} {sings:?}: {} faces, max error {:.1e}, corners {:?}, max ω {:.3}",
                    a.faces, a.max_error, a.corners, d.max_omega
                );
                assert!(d.is_exact(), "{name} N = {n} {sings:?}: {:?} {a:?}", d.comparison);
                let k: i32 = sings.iter().map(|s| s.1).sum();
                let m: i32 = a.corners.iter().map(|c| c.1).sum();
                assert_eq!(i64::from(k + m), i64::from(n) * mesh.euler_characteristic());
            }
        }
    }
}
