use super::triangulation::{FlipKind, IntrinsicTriangulation};
use crate::newton::tests::pseudo_random;
use crate::{ConeSpec, Flips, MetricError, NewtonOptions, Triangulation, vertex_scaling};
use metrosy_mesh::nalgebra::Point3;
use metrosy_mesh::{SurfaceMesh, VertexData, VertexId, shapes};

/// An icosphere whose vertices are pushed around on the sphere: valid triangles, many of them
/// far from Delaunay.
pub(crate) fn jittered_sphere(level: u32, amount: f64, seed: u64) -> SurfaceMesh {
    let mesh = shapes::icosphere(level);
    let n = mesh.num_vertices();
    let d = pseudo_random(3 * n, seed, amount);
    let moved: Vec<Point3<f64>> = mesh
        .vertices()
        .map(|v| {
            let p = mesh.position(v);
            let i = v.index();
            let q = Point3::new(p.x + d[3 * i], p.y + d[3 * i + 1], p.z + d[3 * i + 2]);
            Point3::from(q.coords.normalize())
        })
        .collect();
    mesh.with_positions(VertexData::from_vec(moved)).unwrap()
}

fn zeros(mesh: &SurfaceMesh) -> Vec<f64> {
    vec![0.0; mesh.num_vertices()]
}

#[test]
fn euclidean_delaunay_flips_keep_every_input_edge_length() {
    let mesh = jittered_sphere(3, 0.12, 7);
    let lengths = mesh.edge_lengths();
    let mut tri = IntrinsicTriangulation::new(&mesh, &lengths);
    let u = zeros(&mesh);
    let flips = tri.make_delaunay(&u, FlipKind::Euclidean, 1e-12, 1_000_000).unwrap();
    assert!(flips > 20, "the jittered sphere should be far from Delaunay ({flips} flips)");
    assert!((0..tri.num_edges()).all(|e| !tri.flippable(e) || tri.delaunay_value(e, &u) >= -1e-12));
    // The metric is unchanged, so every input edge's chord is its straight length.
    let chords = tri.correspondence.chords(&tri, &u);
    for e in mesh.edges() {
        let (c, l) = (chords[e.index()], lengths[e]);
        assert!((c - l).abs() <= 1e-12 * l, "{e}: chord {c} vs length {l}");
    }
    assert!(tri.crossings() > 0, "some input edges now cross intrinsic ones");
}

#[test]
fn flipping_twice_restores_lengths_and_connectivity() {
    let mesh = jittered_sphere(2, 0.05, 3);
    let lengths = mesh.edge_lengths();
    for kind in [FlipKind::Ptolemy, FlipKind::Euclidean] {
        let mut tri = IntrinsicTriangulation::new(&mesh, &lengths);
        let before = tri.clone();
        for e in (0..tri.num_edges()).step_by(7) {
            tri.flip(e, kind);
            tri.flip(e, kind);
            let sorted = |mut v: [usize; 2]| {
                v.sort_unstable();
                v
            };
            assert_eq!(sorted(tri.edge_vertices(e)), sorted(before.edge_vertices(e)));
            let (a, b) = (tri.coordinate[e], before.coordinate[e]);
            assert!((a - b).abs() < 1e-12, "{kind:?} edge {e}: {a} vs {b}");
        }
        let u = zeros(&mesh);
        let chords = tri.correspondence.chords(&tri, &u);
        assert!(mesh.edges().all(|e| (chords[e.index()] - lengths[e]).abs() < 1e-12 * lengths[e]));
    }
}

#[test]
fn energy_gradient_holds_across_flips() {
    // Along a segment of u's the Delaunay triangulation changes; central differences of the
    // energy must still match the angle-sum gradient (the energy is C¹ through flips).
    let mesh = jittered_sphere(2, 0.05, 11);
    let lengths = mesh.edge_lengths();
    let n = mesh.num_vertices();
    let angles = metrosy_mesh::intrinsic::corner_angles(&mesh, &lengths).unwrap();
    let k = metrosy_mesh::intrinsic::curvatures(&mesh, &angles);
    let spec = ConeSpec::new(&mesh, k, crate::Boundary::FixedLengths).unwrap();
    let setup = crate::setup::Setup::new(&mesh, &spec);
    let dir = pseudo_random(n, 5, 1.0);
    let mut tri = IntrinsicTriangulation::new(&mesh, &lengths);
    let mut flips_seen = 0;
    for step in 0..8 {
        let s = 0.15 * step as f64;
        let at = |tri: &mut IntrinsicTriangulation, t: f64| {
            let u: Vec<f64> = dir.iter().map(|d| t * d).collect();
            tri.make_delaunay(&u, FlipKind::Ptolemy, 1e-12, 1_000_000).unwrap();
            let e = crate::scheme::evaluate(&crate::cetm::VertexScaling { energy: true }, tri, &setup, u);
            let grad: Vec<f64> = e
                .angle_sum
                .iter()
                .zip(&setup.target_angle)
                .map(|(s, t)| if t.is_nan() { 0.0 } else { t - s })
                .collect();
            (e.energy, grad)
        };
        let before = tri.flips();
        let h = 1e-6;
        let plus = at(&mut tri, s + h).0;
        let minus = at(&mut tri, s - h).0;
        let (_, grad) = at(&mut tri, s);
        flips_seen += tri.flips() - before;
        let fd = (plus - minus) / (2.0 * h);
        let exact: f64 = grad.iter().zip(&dir).map(|(g, d)| g * d).sum();
        assert!((fd - exact).abs() < 1e-5 * (1.0 + exact.abs()), "s = {s}: fd {fd} exact {exact}");
    }
    assert!(flips_seen > 0, "the segment should cross flips");
}

/// A cone of angle 4π (index −4/4) at vertex 0 of a coarse jittered sphere, twelve of +1/4 around.
fn strong_spec(mesh: &SurfaceMesh) -> ConeSpec {
    let cones: Vec<_> = [(VertexId::new(0), -4)].into_iter().chain((1..13).map(|i| (VertexId::new(i), 1))).collect();
    ConeSpec::from_cones(mesh, &cones, 4).unwrap()
}

#[test]
fn flips_solve_a_spec_the_input_triangulation_cannot_carry() {
    let mesh = jittered_sphere(2, 0.05, 21);
    let lengths = mesh.edge_lengths();
    let spec = strong_spec(&mesh);
    // (On this mesh the input triangulation can carry the metric once found; see
    // `folded_input_faces_are_reported` for one where it cannot.)
    let plain = vertex_scaling(&mesh, &lengths, &spec, &NewtonOptions::default().with_flips(Flips::None));
    assert!(matches!(plain, Err(MetricError::DegenerateTriangles { .. })), "{:?}", plain.map(|m| m.max_residual));
    let metric = vertex_scaling(&mesh, &lengths, &spec, &NewtonOptions::default()).unwrap();
    let Triangulation::IntrinsicDelaunay { flips } = metric.triangulation else { panic!("{:?}", metric.triangulation) };
    assert!(flips > 0);
    // Carried back: the input triangulation with the chords has the target curvature.
    assert!(metric.max_residual <= 1e-9, "residual on the input {}", metric.max_residual);
    metric.check_triangles(&mesh).unwrap();
    for (v, &k) in metric.curvature.iter() {
        assert!((k - spec.target()[v]).abs() <= 1e-9, "{v}: {k} vs {}", spec.target()[v]);
    }
}

#[test]
fn folded_input_faces_carry_the_metric_by_their_signed_angles() {
    // With 0.1 jitter the 4π cone's five faces cannot all be positive triangles of the flat
    // metric: their chords fold, and the signed corner angles carry the metric instead.
    let mesh = jittered_sphere(2, 0.1, 21);
    let spec = strong_spec(&mesh);
    let metric = vertex_scaling(&mesh, &mesh.edge_lengths(), &spec, &NewtonOptions::default()).unwrap();
    assert!(!metric.folded_faces.is_empty());
    assert!(metric.folded_faces.iter().any(|&f| mesh.face_vertices(f).contains(&VertexId::new(0))));
    let angles = metric.corner_angles.as_ref().expect("folded faces come with signed angles");
    assert!(metric.max_residual <= 1e-9, "{}", metric.max_residual);
    let k = metrosy_mesh::intrinsic::curvatures(&mesh, angles);
    for v in mesh.vertices() {
        assert!((k[v] - spec.target()[v]).abs() <= 1e-9, "{v}: {} vs {}", k[v], spec.target()[v]);
    }
    // Unfolded faces' signed angles are their chord triangles' angles.
    let from_lengths = |f: metrosy_mesh::FaceId| {
        let l = metrosy_mesh::intrinsic::face_lengths(&mesh, &metric.lengths, f);
        metrosy_mesh::intrinsic::triangle_angles(l[0], l[1], l[2])
    };
    for f in mesh.faces().filter(|f| !metric.folded_faces.contains(f)) {
        let opp = from_lengths(f).unwrap();
        let hs = mesh.face_halfedges(f);
        for i in 0..3 {
            assert!((angles[hs[i]] - opp[(i + 1) % 3]).abs() < 1e-9, "{f}");
        }
    }
}

#[test]
fn flips_at_overflowing_factors_leave_a_triangulation_that_recovers() {
    // A rejected trial step may be absurdly long: lengths overflow and the Delaunay test reads
    // NaN. Flipping there stops at the cap without harm, and flipping at sane factors afterwards
    // gives a Delaunay triangulation of valid triangles again (Gillespie–Springborn–Crane).
    let mesh = jittered_sphere(2, 0.05, 9);
    let mut tri = IntrinsicTriangulation::new(&mesh, &mesh.edge_lengths());
    let wild: Vec<f64> = pseudo_random(mesh.num_vertices(), 4, 3000.0);
    let _ = tri.make_delaunay(&wild, FlipKind::Ptolemy, 1e-12, 10 * tri.num_edges());
    let u = zeros(&mesh);
    tri.make_delaunay(&u, FlipKind::Ptolemy, 1e-12, 1_000_000).expect("terminates at sane factors");
    for f in 0..tri.num_faces() {
        let l = tri.face_halfedges(f).map(|h| tri.length(super::triangulation::edge(h), &u));
        assert!(metrosy_mesh::intrinsic::triangle_angles(l[0], l[1], l[2]).is_some(), "face {f}: {l:?}");
    }
    assert!(tri.coordinate.iter().all(|x| x.is_finite()));
}

/// Ptolemy flips to the Delaunay triangulation of a strongly scaled metric: lengths computed once
/// per pass flip exactly the edges the edge-by-edge test flips, and leave a Delaunay triangulation.
#[test]
fn scaled_lengths_once_flip_as_the_edge_by_edge_test() {
    let mesh = jittered_sphere(3, 0.08, 3);
    let u = pseudo_random(mesh.num_vertices(), 9, 1.5);
    let mut once = IntrinsicTriangulation::new(&mesh, &mesh.edge_lengths());
    let mut each = once.clone();
    let a = once.make_delaunay_scaled(&u, 1e-12, 1_000_000).unwrap();
    let b = each.make_delaunay(&u, FlipKind::Ptolemy, 1e-12, 1_000_000).unwrap();
    assert!(a > 50, "a strong scaling should flip ({a} flips)");
    assert_eq!(a, b);
    assert_eq!(once.next, each.next);
    assert_eq!(once.coordinate, each.coordinate);
    assert!((0..once.num_edges()).all(|e| !once.flippable(e) || once.delaunay_value(e, &u) >= -1e-12));
}
