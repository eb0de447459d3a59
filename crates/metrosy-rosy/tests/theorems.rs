//! Property tests of the index and turning number (DESIGN §2, §4) on random meshes and fields.

mod common;

use common::{Rng, cube, jitter, octahedron, random_field, shape};
use metrosy_mesh::{FaceData, HalfedgeId, SurfaceMesh};
use metrosy_rosy::{
    MetricView, PropagationOptions, RosyField, TopologyReport, index_by_defect, jumps, parallel_field, red_n,
    turning_number, vertex_indices,
};
use proptest::prelude::*;
use std::f64::consts::{PI, TAU};

fn mesh_for(kind: u8, seed: u64) -> SurfaceMesh {
    jitter(&shape(kind), 0.2, &mut Rng(seed))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Poincaré–Hopf: Σ ind = χ for every field on a closed surface; the literal formula
    /// (K + Σδ)/2π agrees with the holonomy-based count.
    #[test]
    fn indices_sum_to_euler_characteristic(kind in 0u8..3, seed in any::<u64>(), n in 1u32..7) {
        let mesh = mesh_for(kind, seed);
        let metric = MetricView::of_embedding(&mesh).unwrap();
        let field = random_field(&mesh, n, &mut Rng(seed ^ 1));
        let ind = vertex_indices(&mesh, &field, &metric).unwrap();
        let total: i64 = ind.k.as_slice().iter().map(|k| k.unwrap() as i64).sum();
        prop_assert_eq!(total, n as i64 * mesh.euler_characteristic());
        prop_assert!(ind.max_rounding_error < 1e-9);
        for v in mesh.vertices() {
            let literal = index_by_defect(&mesh, &field, &metric, v).unwrap().unwrap();
            prop_assert!((literal - ind.k[v].unwrap() as f64).abs() < 1e-8, "{v}: {literal} vs {:?}", ind.k[v]);
        }
        let report = TopologyReport::new(&mesh, &field, &metric).unwrap();
        prop_assert!(report.poincare_hopf_holds());
        prop_assert!(report.max_jump <= PI / n as f64);
    }

    /// Around a vertex, T = 2π (ind − 1): the turning number counts the same thing from the
    /// loop's own turning instead of the angle defect. Cyclic shifts leave T alone; reversing
    /// the loop negates it.
    #[test]
    fn turning_number_around_vertex_is_index_minus_one(kind in 0u8..3, seed in any::<u64>(), n in 1u32..7) {
        let mesh = mesh_for(kind, seed);
        let metric = MetricView::of_embedding(&mesh).unwrap();
        let field = random_field(&mesh, n, &mut Rng(seed ^ 2));
        let ind = vertex_indices(&mesh, &field, &metric).unwrap();
        for v in mesh.vertices() {
            let around: Vec<HalfedgeId> = mesh.incoming(v).collect();
            let t = turning_number(&mesh, &field, &metric, &around).unwrap();
            prop_assert!(t.rounding_error < 1e-9);
            prop_assert_eq!(t.t + n as i64, ind.k[v].unwrap() as i64, "{}", v);
            let mut shifted = around.clone();
            shifted.rotate_left(1);
            prop_assert_eq!(turning_number(&mesh, &field, &metric, &shifted).unwrap().t, t.t);
            let reversed: Vec<HalfedgeId> = around.iter().rev().map(|&h| mesh.twin(h)).collect();
            prop_assert_eq!(turning_number(&mesh, &field, &metric, &reversed).unwrap().t, -t.t);
        }
    }

    /// Principal matching is antisymmetric: δ(twin h) = −δ(h), and red_N applied on the twin's
    /// side directly gives the same except exactly at ±π/N.
    #[test]
    fn jumps_are_antisymmetric(kind in 0u8..3, seed in any::<u64>(), n in 1u32..7) {
        let mesh = mesh_for(kind, seed);
        let metric = MetricView::of_embedding(&mesh).unwrap();
        let rho = metric.connection();
        let field = random_field(&mesh, n, &mut Rng(seed ^ 3));
        let delta = jumps(&mesh, &field, rho).unwrap();
        for h in mesh.halfedges() {
            let t = mesh.twin(h);
            prop_assert!((rho.angle(h) + rho.angle(t)).abs() < 1e-12);
            prop_assert_eq!(delta[h], -delta[t]);
            if let (Some(f), Some(g)) = (mesh.face(h), mesh.face(t)) {
                let direct = red_n(field.angle(g) - field.angle(f) - rho.angle(h), n);
                if direct.abs() < PI / n as f64 - 1e-12 {
                    prop_assert!((direct - delta[h]).abs() < 1e-12);
                }
            }
        }
    }

    /// Rotating a field by a single-valued function changes no index, wherever no jump is pushed
    /// across ±π/N (principal matching reads the rotation then as part of the jump).
    #[test]
    fn rotation_by_a_function_changes_no_index(kind in 0u8..3, seed in any::<u64>(), n in 1u32..7) {
        let mesh = mesh_for(kind, seed);
        let metric = MetricView::of_embedding(&mesh).unwrap();
        let field = random_field(&mesh, n, &mut Rng(seed ^ 4));
        let mut rng = Rng(seed ^ 5);
        let (a, b, c) = (rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0), rng.uniform(-20.0, 20.0));
        // Smooth on the mesh: a small gradient plus an arbitrary constant.
        let s: FaceData<f64> = mesh
            .faces()
            .map(|f| {
                let [p, q, r] = mesh.face_vertices(f).map(|v| mesh.position(v).coords);
                let centre = (p + q + r) / 3.0;
                c + 0.05 * (a * centre.x + b * centre.y).sin()
            })
            .collect();
        let turned = field.rotated(&s).unwrap();
        let d0 = jumps(&mesh, &field, metric.connection()).unwrap();
        let k0 = vertex_indices(&mesh, &field, &metric).unwrap();
        let k1 = vertex_indices(&mesh, &turned, &metric).unwrap();
        let limit = PI / n as f64;
        let mut checked = 0;
        for v in mesh.vertices() {
            // A jump can only wrap if |δ| + |Δs| reaches π/N on some edge around v.
            let safe = mesh.incoming(v).all(|h| {
                let (f, g) = (mesh.face(h).unwrap(), mesh.opposite_face(h).unwrap());
                d0[h].abs() + (s[g] - s[f]).abs() < limit - 1e-9
            });
            if safe {
                prop_assert_eq!(k0.k[v], k1.k[v], "{}", v);
                checked += 1;
            }
        }
        prop_assert!(checked * 3 > mesh.num_vertices(), "only {checked} vertices checked");
    }

    /// The parallel field of the embedding's own connection: jumps vanish on the dual tree, and
    /// where the jumps around v add up to less than π/N in magnitude, the index is K(v) rounded
    /// to the nearest multiple of 2π/N (Σδ ≡ −K mod 2π/N always; inside the window it is −red_N(K)).
    #[test]
    fn parallel_field_index_is_rounded_defect(kind in 0u8..3, seed in any::<u64>(), n in 1u32..7) {
        let mesh = mesh_for(kind, seed);
        let metric = MetricView::of_embedding(&mesh).unwrap();
        let base = Rng(seed).uniform(-PI, PI);
        let p = parallel_field(&mesh, metric.connection(), n, &PropagationOptions::default().with_default_angle(base))
            .unwrap();
        let delta = jumps(&mesh, &p.field, metric.connection()).unwrap();
        for (g, h) in p.tree.iter() {
            if let Some(h) = h {
                prop_assert_eq!(mesh.opposite_face(*h), Some(g));
                prop_assert!(delta[*h].abs() < 1e-12);
            }
        }
        let ind = vertex_indices(&mesh, &p.field, &metric).unwrap();
        let mut inside = 0;
        for v in mesh.vertices() {
            let sum: f64 = mesh.incoming(v).map(|h| delta[h]).sum();
            let kv = metric.defects()[v];
            let r = red_n(sum + kv, n);
            prop_assert!(r.abs() < 1e-9 || (r.abs() - PI / n as f64).abs() < 1e-9);
            if sum.abs() < PI / n as f64 - 1e-9 {
                inside += 1;
                prop_assert!((sum + red_n(kv, n)).abs() < 1e-9);
                prop_assert_eq!(ind.k[v].unwrap() as f64, (kv * n as f64 / TAU).round(), "{}", v);
            }
        }
        prop_assert!(inside * 2 > mesh.num_vertices());
    }
}

/// Corollary 3.3 on exact flat cone metrics: the cube (8 cones of π/2, N = 4) and the regular
/// octahedron (6 cones of 2π/3, N = 3) have a parallel field without any jump, singular exactly
/// at the cones with index K/2π.
#[test]
fn parallel_field_on_polyhedra_has_no_jump() {
    for (mesh, n, cones) in [(cube(2), 4u32, 8usize), (octahedron(), 3, 6), (cube(0), 4, 8)] {
        let volume: f64 = mesh
            .faces()
            .map(|f| {
                let [a, b, c] = mesh.face_vertices(f).map(|v| mesh.position(v).coords);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum();
        assert!(volume > 0.0, "outward orientation");
        let metric = MetricView::of_embedding(&mesh).unwrap();
        let p = parallel_field(&mesh, metric.connection(), n, &PropagationOptions::default()).unwrap();
        let delta = jumps(&mesh, &p.field, metric.connection()).unwrap();
        let worst = delta.as_slice().iter().fold(0.0f64, |m, d| m.max(d.abs()));
        assert!(worst < 1e-9, "largest jump {worst}");
        let report = TopologyReport::new(&mesh, &p.field, &metric).unwrap();
        assert_eq!(report.singularities.len(), cones);
        for s in &report.singularities {
            let v = metrosy_mesh::VertexId(s.vertex);
            assert_eq!(s.k, 1);
            assert!((metric.defects()[v] - TAU / n as f64).abs() < 1e-9);
        }
    }
}

/// The turning number of any dual loop is a multiple of 2π/N, and frame-independent: rotating
/// every face's field by a multiple of 2π/N (another representative) changes nothing.
#[test]
fn turning_number_ignores_the_representative() {
    let mesh = jitter(&shape(1), 0.2, &mut Rng(7));
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let n = 4;
    let field = random_field(&mesh, n, &mut Rng(8));
    let mut rng = Rng(9);
    let shift: FaceData<f64> = mesh.faces().map(|_| (rng.next_u64() % 4) as f64 * TAU / n as f64).collect();
    let other = field.rotated(&shift).unwrap();
    // A loop around the tube of the torus: walk faces along one meridian strip by crossing
    // edges; take the dual loop around a vertex and a longer one from two adjacent vertex loops.
    for v in mesh.vertices().take(50) {
        let around: Vec<HalfedgeId> = mesh.incoming(v).collect();
        let a = turning_number(&mesh, &field, &metric, &around).unwrap();
        let b = turning_number(&mesh, &other, &metric, &around).unwrap();
        assert_eq!(a.t, b.t);
        assert!(a.rounding_error < 1e-9);
    }
}

#[test]
fn bad_loops_are_rejected() {
    let mesh = shape(0);
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let field = RosyField::new(4, mesh.face_data(0.0)).unwrap();
    use metrosy_rosy::TopologyError as E;
    assert_eq!(turning_number(&mesh, &field, &metric, &[]), Err(E::EmptyLoop));
    let h = HalfedgeId(0);
    assert!(matches!(turning_number(&mesh, &field, &metric, &[h, mesh.twin(h)]), Err(E::Backtrack { .. })));
    assert!(matches!(turning_number(&mesh, &field, &metric, &[h, h]), Err(E::NotClosed { .. })));
    let far = HalfedgeId(u32::MAX - 3);
    assert!(matches!(turning_number(&mesh, &field, &metric, &[far]), Err(E::NotInterior { position: 0, .. })));
    let wrong = RosyField::new(4, FaceData::filled(3, 0.0)).unwrap();
    assert!(matches!(vertex_indices(&mesh, &wrong, &metric), Err(E::Field(_))));
    // Defects of another mesh's metric do not fit.
    let other = MetricView::of_embedding(&shape(1)).unwrap();
    assert!(vertex_indices(&mesh, &field, &other).is_err());
}
