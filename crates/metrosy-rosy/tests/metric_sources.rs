//! The design's metric sources: Ricci flow where it converges, vertex scaling with flips where
//! it cannot (the reason in the report), and the flat cone metric on a mesh whose input
//! triangulation cannot carry it.

use metrosy_mesh::{SurfaceMesh, VertexData, VertexId, shapes};
use metrosy_metric::{Flips, NewtonOptions};
use metrosy_rosy::design::FallbackReason;
use metrosy_rosy::{DesignOptions, DesignStatus, MetricSource, RosySpec, design, design_with};
use metrosy_testkit::Rng;
use nalgebra::Point3;

/// An icosphere whose vertices are pushed around on the sphere (deterministically).
fn jittered_sphere(level: u32, amount: f64) -> SurfaceMesh {
    let mesh = shapes::icosphere(level);
    let mut rng = Rng::new(21);
    let mut next = move || amount * rng.signed();
    let moved: Vec<Point3<f64>> = mesh
        .vertices()
        .map(|v| {
            let p = mesh.position(v);
            Point3::from((p.coords + nalgebra::Vector3::new(next(), next(), next())).normalize())
        })
        .collect();
    mesh.with_positions(VertexData::from_vec(moved)).unwrap()
}

/// A cone of angle 4π (index −4/4) at vertex 0, twelve of +1/4 around it.
fn strong(mesh: &SurfaceMesh) -> Vec<(VertexId, i32)> {
    let _ = mesh;
    [(VertexId::new(0), -4)].into_iter().chain((1..13).map(|i| (VertexId::new(i), 1))).collect()
}

#[test]
fn ricci_flow_is_used_where_it_converges() {
    let mesh = shapes::icosphere(2);
    let cones: Vec<_> = (0..8).map(|i| (VertexId::new(i), 1)).collect();
    let d = design(&mesh, &RosySpec::new(4, cones).with_source(MetricSource::RicciFlow)).unwrap();
    assert_eq!(d.source, MetricSource::RicciFlow, "{:?}", d.fallback);
    assert!(d.fallback.is_none());
    assert_eq!(d.metric.as_ref().unwrap().method, metrosy_metric::Method::RicciFlow);
    assert!(d.is_exact(), "{:?}", d.comparison);
}

#[test]
fn ricci_flow_with_flips_reaches_what_the_input_triangulation_cannot() {
    // On the input triangulation the triangles of this spec degenerate; with weighted Delaunay
    // (hyperideal) flips Ricci flow converges, and the design stays on it.
    let mesh = jittered_sphere(2, 0.15);
    let spec = RosySpec::new(4, strong(&mesh)).with_source(MetricSource::RicciFlow);
    let d = design(&mesh, &spec).unwrap();
    assert_eq!(d.source, MetricSource::RicciFlow, "{:?}", d.fallback);
    assert!(d.fallback.is_none());
    let metric = d.metric.as_ref().unwrap();
    assert_eq!(metric.method, metrosy_metric::Method::RicciFlow);
    assert!(metric.max_residual <= 1e-10);
    // k = −4 at a vertex of valence 5 is more than its ring can show in 3D: spread (with the
    // clusters its neighbourhood forces), and said so; refined, exact.
    assert!(matches!(d.status(), DesignStatus::Spread | DesignStatus::Forced), "{:?}", d.comparison);
    let r = design_with(&mesh, &spec, &DesignOptions::default().with_refine(true), |_| {}).unwrap();
    assert!(r.is_exact(), "{:?}", r.comparison);
    assert_eq!(r.source, MetricSource::RicciFlow, "{:?}", r.fallback);
}

#[test]
fn without_flips_ricci_flow_falls_back_with_the_reason() {
    // The paper's setting, the input triangulation kept: Ricci flow's triangles degenerate, the
    // design says so and takes the next source.
    let mesh = jittered_sphere(2, 0.15);
    let spec = RosySpec::new(4, strong(&mesh)).with_source(MetricSource::RicciFlow);
    let options = DesignOptions::default().with_newton(NewtonOptions::default().with_flips(Flips::None));
    let d = design_with(&mesh, &spec, &options, |_| {}).unwrap();
    assert_ne!(d.source, MetricSource::RicciFlow);
    let fallback = d.fallback.as_ref().expect("the fallback is reported");
    // The metric crate's error is kept, typed, and the sentence says which solver failed.
    assert!(matches!(fallback.reasons.first(), Some(FallbackReason::RicciFlow(_))), "{fallback:?}");
    assert_eq!(fallback.used, d.source);
    assert!(fallback.to_string().starts_with("Ricci flow:"), "{fallback}");
}

#[test]
fn the_flat_cone_metric_reaches_a_design_through_folded_faces() {
    // The 4π cone's faces fold in the flat metric: the design reads them through their signed
    // corner angles and stays on the flat cone source.
    let mesh = jittered_sphere(2, 0.15);
    let d = design(&mesh, &RosySpec::new(4, strong(&mesh))).unwrap();
    assert_eq!(d.source, MetricSource::FlatCone, "{:?}", d.fallback);
    let metric = d.metric.as_ref().unwrap();
    assert!(!metric.folded_faces.is_empty() && metric.corner_angles.is_some());
    assert!(matches!(d.status(), DesignStatus::Spread | DesignStatus::Forced), "{:?}", d.comparison);
    // Refined around the cone, the same spec is exact, still through folded faces.
    let r = design_with(&mesh, &RosySpec::new(4, strong(&mesh)), &DesignOptions::default().with_refine(true), |_| {})
        .unwrap();
    assert!(r.is_exact(), "{:?}", r.comparison);
    assert_eq!(r.source, MetricSource::FlatCone, "{:?}", r.fallback);
    assert!(r.refinement.is_some());
}
