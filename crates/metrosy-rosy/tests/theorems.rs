//! Property tests of the paper's theorems as DESIGN §4 states them (items 3, 4 and 5).

use metrosy_mesh::{SurfaceMesh, VertexId, shapes};
use metrosy_metric::{ConeSpec, NewtonOptions, vertex_scaling};
use metrosy_rosy::matching::jumps;
use metrosy_rosy::propagate::{PropagationOptions, parallel_field};
use metrosy_rosy::{MetricSource, MetricView, RosySpec, TopologyReport, design};
use proptest::prelude::*;
use std::f64::consts::PI;

/// Distinct vertices picked by `picks` (indices reduced modulo the vertex count).
fn distinct(mesh: &SurfaceMesh, picks: &[usize], count: usize) -> Vec<VertexId> {
    let mut out: Vec<VertexId> = Vec::new();
    for &p in picks {
        let v = VertexId::new(p % mesh.num_vertices());
        if !out.contains(&v) && out.iter().all(|&u| mesh.vertex_neighbors(u).all(|w| w != v)) {
            out.push(v);
        }
        if out.len() == count {
            break;
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// Corollary 3.3: on a genus-0 closed surface whose flat cone metric has cone curvatures in
    /// (2π/N)Z, the parallel field of that metric has no jump at all.
    #[test]
    fn corollary_3_3_parallel_field_of_flat_cone_metric_is_smooth(picks in prop::collection::vec(0usize..10_000, 24), n in prop::sample::select(vec![2u32, 3, 4])) {
        let mesh = shapes::icosphere(2);
        // Σ k = Nχ = 2N: 2N cones of k = 1.
        let cones = distinct(&mesh, &picks, 2 * n as usize);
        prop_assume!(cones.len() == 2 * n as usize);
        let sings: Vec<_> = cones.iter().map(|&v| (v, 1)).collect();
        let spec = ConeSpec::from_cones(&mesh, &sings, n).unwrap();
        let metric = vertex_scaling(&mesh, &mesh.edge_lengths(), &spec, &NewtonOptions::default());
        prop_assume!(metric.is_ok()); // a cone pair too close can need intrinsic flips
        let metric = metric.unwrap();
        let view = MetricView::from_lengths(&mesh, &metric.lengths).unwrap();
        let field = parallel_field(&mesh, view.connection(), n, &PropagationOptions::default()).unwrap().field;
        let delta = jumps(&mesh, &field, view.connection()).unwrap();
        let worst = delta.as_slice().iter().fold(0.0f64, |a, d| a.max(d.abs()));
        prop_assert!(worst < 1e-8, "largest jump {worst}");
        // And its singularities are exactly the cones.
        let report = TopologyReport::new(&mesh, &field, &view).unwrap();
        prop_assert!(report.compare(&sings).is_exact());
    }

    /// Theorem 3.4: after compensation, every index is the prescribed one (0 elsewhere), every
    /// generator has its turning number, and the indices sum to χ.
    #[test]
    fn theorem_3_4_compensation_prescribes_indices_and_turning_numbers(picks in prop::collection::vec(0usize..10_000, 32), n in prop::sample::select(vec![1u32, 2, 3, 4, 6]), genus in 1usize..=3, source in prop::sample::select(vec![MetricSource::FlatCone, MetricSource::Input])) {
        let mesh = shapes::genus_surface(genus, 3);
        let chi = mesh.euler_characteristic();
        let count = (chi.unsigned_abs() as usize) * n as usize;
        let cones = distinct(&mesh, &picks, count + 2);
        prop_assume!(cones.len() == count + 2);
        let mut sings: Vec<_> = cones[..count].iter().map(|&v| (v, -1)).collect();
        sings.push((cones[count], 1));
        sings.push((cones[count + 1], -1));
        let d = design(&mesh, &RosySpec::new(n, sings.clone()).with_source(source)).unwrap();
        // The theorem's setting: a mesh fine enough that every vertex can carry its index (no
        // forced vertex; those become reported clusters, tested elsewhere).
        prop_assume!(d.forced.is_empty() && d.spread.is_empty());
        prop_assert!(d.comparison.is_exact(), "{:?}", d.comparison);
        prop_assert_eq!(d.loops.len(), 2 * genus);
        for l in &d.loops {
            prop_assert_eq!(l.measured, Some(l.target));
        }
        let total: i64 = d.report.singularities.iter().map(|s| i64::from(s.k)).sum();
        prop_assert_eq!(total, chi * i64::from(n));
    }

    /// Theorem 3.1: indices are conformal invariants — a field's indices read in a conformally
    /// deformed metric (same angles in the face frames) are the same, on meshes fine enough
    /// that every |ρ_deformed − ρ₃| plus every jump stays under π/N (the condition is checked).
    #[test]
    fn theorem_3_1_indices_survive_conformal_deformation(u in prop::collection::vec(-0.15f64..0.15, 642), picks in prop::collection::vec(0usize..10_000, 16)) {
        let mesh = shapes::icosphere(3);
        let n = 4;
        let cones = distinct(&mesh, &picks, 8);
        prop_assume!(cones.len() == 8);
        let sings: Vec<_> = cones.iter().map(|&v| (v, 1)).collect();
        let d = design(&mesh, &RosySpec::new(n, sings.clone()).with_source(MetricSource::Input)).unwrap();
        prop_assert!(d.is_exact());
        let base = mesh.edge_lengths();
        // A smooth conformal factor: average the random values over each vertex's ring.
        let smooth: Vec<f64> = mesh.vertices().map(|v| {
            let ring: Vec<f64> = mesh.vertex_neighbors(v).map(|w| u[w.index() % u.len()]).collect();
            ring.iter().sum::<f64>() / ring.len().max(1) as f64
        }).collect();
        let lengths = metrosy_mesh::intrinsic::scale_conformally(&mesh, &base, &smooth).unwrap();
        let view3 = MetricView::of_embedding(&mesh).unwrap();
        let deformed = MetricView::from_lengths(&mesh, &lengths).unwrap();
        let delta = jumps(&mesh, &d.field, view3.connection()).unwrap();
        let margin = mesh.halfedges().filter(|&h| !mesh.is_boundary_halfedge(h)).map(|h| {
            (deformed.connection().angle(h) - view3.connection().angle(h)).abs() + delta[h].abs()
        }).fold(0.0f64, f64::max);
        prop_assume!(margin < PI / f64::from(n));
        let report = TopologyReport::new(&mesh, &d.field, &deformed).unwrap();
        prop_assert!(report.compare(&sings).is_exact(), "{:?}", report.compare(&sings));
    }
}
