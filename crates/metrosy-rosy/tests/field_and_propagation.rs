//! RosyField validation and 3D vectors, vertex directions, parallel propagation, and the
//! comparison of one field's indices in two metrics.

mod common;

use common::{Rng, cube, jitter, random_field, shape};
use metrosy_mesh::nalgebra::{Point3, Vector3};
use metrosy_mesh::{FaceData, FaceId, SurfaceMesh, VertexId};
use metrosy_rosy::field::FieldError;
use metrosy_rosy::index::vertex_indices;
use metrosy_rosy::matching::jumps;
use metrosy_rosy::propagate::{BaseDirection, PropagationError, PropagationOptions, parallel_field};
use metrosy_rosy::transfer::source_form;
use metrosy_rosy::{MetricView, RosyField, TopologyReport};
use std::f64::consts::{PI, TAU};

#[test]
fn field_validation_names_the_face() {
    assert_eq!(RosyField::new(0, FaceData::filled(2, 0.0)), Err(FieldError::ZeroOrder));
    let bad = FaceData::from_vec(vec![0.0, f64::NAN]);
    assert!(matches!(RosyField::new(4, bad), Err(FieldError::NonFiniteAngle { face: FaceId(1), .. })));
    let f = RosyField::new(4, FaceData::filled(2, 0.0)).unwrap();
    assert!(matches!(
        f.clone().with_magnitudes(FaceData::filled(3, 1.0)),
        Err(FieldError::Count { got: 3, expected: 2, .. })
    ));
    assert!(matches!(
        f.clone().with_magnitudes(FaceData::from_vec(vec![1.0, -1.0])),
        Err(FieldError::BadMagnitude { face: FaceId(1), .. })
    ));
    let mesh = shape(0);
    assert!(matches!(f.vectors(&mesh), Err(FieldError::Count { got: 2, .. })));
    assert!(matches!(f.check_mesh(&mesh), Err(FieldError::Count { .. })));
}

#[test]
fn vectors_are_counter_clockwise_tangent_and_unit() {
    let mesh = jitter(&shape(2), 0.2, &mut Rng::new(3));
    for n in [1u32, 3, 4] {
        let field = random_field(&mesh, n, &mut Rng::new(4));
        let v = field.vectors(&mesh).unwrap();
        assert_eq!(v.len(), n as usize * mesh.num_faces());
        for f in mesh.faces() {
            let frame = mesh.face_frame(f).unwrap();
            let face = &v[n as usize * f.index()..n as usize * (f.index() + 1)];
            assert!(
                (frame.angle_of(&face[0]) - field.angle(f))
                    .rem_euclid(TAU)
                    .min(TAU - (frame.angle_of(&face[0]) - field.angle(f)).rem_euclid(TAU))
                    < 1e-12
            );
            for (k, w) in face.iter().enumerate() {
                assert!((w.norm() - 1.0).abs() < 1e-12);
                assert!(w.dot(&frame.normal).abs() < 1e-12);
                let next = &face[(k + 1) % n as usize];
                if n > 1 {
                    // Each vector turns by 2π/N counter-clockwise about the normal to the next.
                    let turn = w.cross(next).dot(&frame.normal).atan2(w.dot(next));
                    assert!((turn.rem_euclid(TAU) - TAU / n as f64).abs() < 1e-9, "{turn}");
                }
            }
        }
    }
}

#[test]
fn vertex_directions_agree_with_a_flat_neighbourhood() {
    // On the cube the parallel field is the same 3D direction across each flat side.
    let mesh = cube(2);
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let p =
        parallel_field(&mesh, metric.connection(), 4, &PropagationOptions::default().with_default_angle(0.4)).unwrap();
    let vd = p.field.vertex_directions(&mesh).unwrap();
    let vectors = p.field.vectors(&mesh).unwrap();
    let mut flat = 0;
    for v in mesh.vertices() {
        let normals: Vec<_> = mesh.vertex_faces(v).map(|f| mesh.face_frame(f).unwrap().normal).collect();
        if normals.iter().any(|n| (n - normals[0]).norm() > 1e-12) {
            continue;
        }
        flat += 1;
        let d = vd[v].expect("coherent field");
        assert!((d.coherence - 1.0).abs() < 1e-9);
        assert!((d.normal - normals[0]).norm() < 1e-12);
        let f = mesh.vertex_faces(v).next().unwrap();
        let best =
            vectors[4 * f.index()..4 * f.index() + 4].iter().map(|w| (w - d.direction).norm()).fold(9.0, f64::min);
        assert!(best < 1e-9, "{v}: {best}");
    }
    assert!(flat > mesh.num_vertices() / 2);
}

#[test]
fn propagation_bases() {
    let mesh = shape(0);
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let rho = metric.connection();
    let f = FaceId(7);
    let frame = mesh.face_frame(f).unwrap();
    let target = frame.direction(1.1);
    let p = parallel_field(
        &mesh,
        rho,
        4,
        &PropagationOptions::default().with_base(f, BaseDirection::Vector(target + 3.0 * frame.normal)),
    )
    .unwrap();
    assert_eq!(p.bases, vec![f]);
    assert!((p.field.angle(f) - 1.1).abs() < 1e-12);
    assert!(p.tree[f].is_none());
    assert_eq!(p.tree.as_slice().iter().filter(|t| t.is_none()).count(), 1);
    let normal = PropagationOptions::default().with_base(f, BaseDirection::Vector(frame.normal));
    assert!(matches!(parallel_field(&mesh, rho, 4, &normal), Err(PropagationError::NormalBase { .. })));
    let two = PropagationOptions::default()
        .with_base(f, BaseDirection::Angle(0.0))
        .with_base(FaceId(9), BaseDirection::Angle(1.0));
    assert!(matches!(parallel_field(&mesh, rho, 4, &two), Err(PropagationError::TwoBases { .. })));
    let out = PropagationOptions::default().with_base(FaceId(100_000), BaseDirection::Angle(0.0));
    assert!(matches!(parallel_field(&mesh, rho, 4, &out), Err(PropagationError::FaceOutOfRange { .. })));
    let nan = PropagationOptions::default().with_base(f, BaseDirection::Angle(f64::NAN));
    assert!(matches!(parallel_field(&mesh, rho, 4, &nan), Err(PropagationError::NonFiniteBase { .. })));
    assert!(matches!(
        parallel_field(&mesh, rho, 0, &PropagationOptions::default()),
        Err(PropagationError::Field(FieldError::ZeroOrder))
    ));
    let other = MetricView::of_embedding(&shape(1)).unwrap();
    assert!(matches!(
        parallel_field(&mesh, other.connection(), 4, &PropagationOptions::default()),
        Err(PropagationError::Connection(_))
    ));
}

/// Two spheres in one mesh: one base each, each closed component balances on its own.
#[test]
fn one_base_per_component() {
    let a = shape(0);
    let mut p: Vec<Point3<f64>> = a.positions().as_slice().to_vec();
    p.extend(a.positions().as_slice().iter().map(|q| q + Vector3::new(5.0, 0.0, 0.0)));
    let nv = a.num_vertices() as u32;
    let mut t = a.triangles();
    t.extend(a.triangles().iter().map(|f| f.map(|i| i + nv)));
    let mesh = SurfaceMesh::new(p, t).unwrap();
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let second = FaceId::new(a.num_faces() + 3);
    let opts = PropagationOptions::default().with_base(second, BaseDirection::Angle(0.5));
    let par = parallel_field(&mesh, metric.connection(), 4, &opts).unwrap();
    assert_eq!(par.bases, vec![FaceId(0), second]);
    assert_eq!(par.field.angle(second), 0.5);
    let report = TopologyReport::new(&mesh, &par.field, &metric).unwrap();
    assert_eq!(report.components.len(), 2);
    for c in &report.components {
        assert_eq!((c.closed, c.euler_characteristic, c.index_sum_k, c.poincare_hopf), (true, 2, 8, Some(true)));
    }
}

/// Theorem 3.1, edge by edge: a field's index at v is the same in a conformally deformed metric
/// unless some jump around v lies within the change of ρ of the limit π/N.
#[test]
fn indices_in_two_metrics() {
    let mesh = jitter(&shape(0), 0.2, &mut Rng::new(11));
    let m3 = MetricView::of_embedding(&mesh).unwrap();
    let u = mesh.positions().map(|p| 0.3 * (2.0 * p.x).sin() + 0.2 * p.z);
    let lengths = metrosy_mesh::intrinsic::scale_conformally(&mesh, m3.lengths(), u.as_slice()).unwrap();
    let src = MetricView::from_lengths(&mesh, &lengths).unwrap();
    let n = 4;
    let field = random_field(&mesh, n, &mut Rng::new(12));
    let report = TopologyReport::new(&mesh, &field, &src).unwrap().with_comparison(&mesh, &field, &src, &m3).unwrap();
    let diffs = report.differences.clone().unwrap();
    // The one-pass constructor reads the same.
    assert_eq!(TopologyReport::compared(&mesh, &field, &src, &m3).unwrap(), report);
    let delta = jumps(&mesh, &field, src.connection()).unwrap();
    let drho = |h| (src.connection().angle(h) - m3.connection().angle(h)).abs();
    for v in mesh.vertices() {
        let stable = mesh.incoming(v).all(|h| delta[h].abs() + drho(h) < PI / n as f64 - 1e-9);
        if stable {
            assert!(!diffs.iter().any(|d| d.vertex == v), "{v} changed though stable");
        }
    }
    let ks = vertex_indices(&mesh, &field, &src).unwrap();
    let k3 = vertex_indices(&mesh, &field, &m3).unwrap();
    let expected: Vec<VertexId> = mesh.vertices().filter(|&v| ks.k[v] != k3.k[v]).collect();
    assert_eq!(diffs.iter().map(|d| d.vertex).collect::<Vec<_>>(), expected);
    // Each metric balances on its own.
    let total = |k: &metrosy_rosy::index::VertexIndices| k.k.as_slice().iter().map(|x| x.unwrap()).sum::<i32>();
    assert_eq!(total(&ks), 8);
    assert_eq!(total(&k3), 8);
    let same = TopologyReport::new(&mesh, &field, &m3).unwrap().with_comparison(&mesh, &field, &m3, &m3).unwrap();
    assert_eq!(same.differences, Some(vec![]));
}

#[test]
fn compare_lists_excess_missing_wrong() {
    let mesh = shape(0);
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let p = parallel_field(&mesh, metric.connection(), 4, &PropagationOptions::default()).unwrap();
    let report = TopologyReport::new(&mesh, &p.field, &metric).unwrap();
    let found: Vec<(VertexId, i32)> = report.singularities.iter().map(|s| (s.vertex, s.k)).collect();
    assert!(!found.is_empty());
    assert!(report.compare(&found).is_exact());
    let mut spec = found.clone();
    let dropped = spec.remove(0);
    spec[0].1 += 1;
    let free = mesh.vertices().find(|v| !found.iter().any(|(w, _)| w == v)).unwrap();
    spec.push((free, -1));
    spec.push((spec[1].0, spec[1].1));
    let cmp = report.compare(&spec);
    assert!(!cmp.is_exact());
    assert_eq!(cmp.excess, vec![(dropped.0, dropped.1)]);
    assert_eq!(cmp.wrong, vec![(found[1].0, found[1].1 + 1, found[1].1)]);
    assert_eq!(cmp.missing, vec![(free, -1)]);
    assert_eq!(cmp.duplicates, vec![found[2].0]);
}

/// DESIGN §3.6: the parallel field of ρ_src, read in the 3D frames, is the parallel field of
/// ρ₃ + red_1(ρ_src − ρ₃) along the same tree, face by face up to whole turns.
#[test]
fn source_form_reproduces_the_source_field() {
    let mesh = jitter(&shape(2), 0.2, &mut Rng::new(21));
    let m3 = MetricView::of_embedding(&mesh).unwrap();
    let u = mesh.positions().map(|p| 0.4 * p.x.sin() + 0.1 * p.y);
    let lengths = metrosy_mesh::intrinsic::scale_conformally(&mesh, m3.lengths(), u.as_slice()).unwrap();
    let src = MetricView::from_lengths(&mesh, &lengths).unwrap();
    let omega = source_form(&mesh, src.connection(), m3.connection()).unwrap();
    let opts = PropagationOptions::default().with_default_angle(0.7);
    let a = parallel_field(&mesh, src.connection(), 4, &opts).unwrap();
    let b = parallel_field(&mesh, &m3.connection().compensated(&omega), 4, &opts).unwrap();
    assert_eq!(a.tree, b.tree);
    for f in mesh.faces() {
        let d = a.field.angle(f) - b.field.angle(f);
        assert!((d - TAU * (d / TAU).round()).abs() < 1e-9, "{f}: {d}");
    }
    for h in mesh.halfedges() {
        assert!(omega[h].abs() <= PI);
        assert_eq!(omega[h], -omega[mesh.twin(h)]);
    }
    // The 3D jump is red_N(δ_src + ω_src): where |δ_src| + |ω_src| < π/N on every edge around
    // v, the index at v in 3D is the source's (Theorem 3.1 edge by edge). A smooth source field
    // (δ_src = 0) thus keeps its topology wherever every |ω_src| < π/N.
    let ks = vertex_indices(&mesh, &a.field, &src).unwrap();
    let k3 = vertex_indices(&mesh, &b.field, &m3).unwrap();
    let d_src = jumps(&mesh, &a.field, src.connection()).unwrap();
    let mut checked = 0;
    for v in mesh.vertices() {
        if mesh.incoming(v).all(|h| d_src[h].abs() + omega[h].abs() < PI / 4.0 - 1e-9) {
            assert_eq!(ks.k[v], k3.k[v], "{v}");
            checked += 1;
        }
    }
    assert!(checked * 2 > mesh.num_vertices(), "{checked}");
    assert!(source_form(&mesh, src.connection(), MetricView::of_embedding(&shape(0)).unwrap().connection()).is_err());
}
