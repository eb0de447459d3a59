//! Locating intrinsic points on the input surface.
//!
//! With Euclidean flips only (the input metric's own intrinsic Delaunay triangulation) the map
//! from each intrinsic triangle to the surface is an isometry: 3D distances between located
//! points equal intrinsic distances wherever both land in one input face, intrinsic vertices land
//! on their input vertices, unflipped edges map to straight segments. With a cone metric
//! (Ptolemy flips), vertices still land on their input vertices, points along every intrinsic
//! edge move continuously (bounded by the largest stretch of the affine face maps), and
//! input → intrinsic → input round trips close.

use metrosy_mesh::intrinsic::{corner_angles, curvatures};
use metrosy_mesh::{SurfaceMesh, VertexData, VertexId, shapes};
use metrosy_metric::{Boundary, ConeMetric, ConeSpec, NewtonOptions, Triangulation, vertex_scaling};
use metrosy_remesh::locate::{IntrinsicLocator, IntrinsicPoint, LocateError, SurfacePoint};
use metrosy_testkit::Rng;
use nalgebra::{Point2, Point3, Vector3};

/// An icosphere with its vertices moved at random along the surface (so its triangulation is
/// far from Delaunay).
fn jittered_sphere(level: u32, amount: f64, seed: u64) -> SurfaceMesh {
    let sphere = shapes::icosphere(level);
    let mut rng = Rng::new(seed);
    let moved: VertexData<Point3<f64>> = sphere
        .vertices()
        .map(|v| {
            let p = sphere.position(v).coords;
            let j = Vector3::new(rng.signed(), rng.signed(), rng.signed()) * amount;
            Point3::from((p + j).normalize())
        })
        .collect();
    sphere.with_positions(moved).unwrap()
}

/// The input metric itself, solved with flips: its intrinsic Delaunay triangulation.
fn own_metric(mesh: &SurfaceMesh) -> ConeMetric {
    let k = curvatures(mesh, &corner_angles(mesh, &mesh.edge_lengths()).unwrap());
    let spec = ConeSpec::new(mesh, k, Boundary::FixedLengths).unwrap();
    vertex_scaling(mesh, &mesh.edge_lengths(), &spec, &NewtonOptions::default()).unwrap()
}

/// The intrinsic triangle's corners laid out in the plane from its lengths.
fn layout(lengths: [f64; 3]) -> [Point2<f64>; 3] {
    let [a, b, c] = lengths; // sides h0, h1, h2
    let x = (a * a + c * c - b * b) / (2.0 * a);
    [Point2::origin(), Point2::new(a, 0.0), Point2::new(x, (c * c - x * x).max(0.0).sqrt())]
}

fn random_bary(rng: &mut Rng) -> [f64; 3] {
    let (mut s, mut t) = (rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0));
    if s + t > 1.0 {
        (s, t) = (1.0 - s, 1.0 - t);
    }
    [1.0 - s - t, s, t]
}

fn at(p: &[Point2<f64>; 3], b: [f64; 3]) -> Point2<f64> {
    Point2::from(p[0].coords * b[0] + p[1].coords * b[1] + p[2].coords * b[2])
}

struct Fixture {
    mesh: SurfaceMesh,
    metric: ConeMetric,
    locator: IntrinsicLocator,
}

impl Fixture {
    fn new(mesh: SurfaceMesh, metric: ConeMetric) -> Self {
        let locator = IntrinsicLocator::new(&mesh, &metric).unwrap();
        Self { mesh, metric, locator }
    }
    fn tri(&self) -> &metrosy_metric::IntrinsicTriangulation {
        self.metric.intrinsic.as_deref().unwrap()
    }
    fn face_lengths(&self, f: usize) -> [f64; 3] {
        let u = self.metric.u.as_slice();
        self.tri().face_halfedges(f).map(|h| self.tri().length((h >> 1) as usize, u))
    }
    fn position(&self, face: usize, bary: [f64; 3]) -> (SurfacePoint, Point3<f64>) {
        let s = self.locator.locate(IntrinsicPoint { face, bary }).unwrap();
        (s, self.locator.position(&s).unwrap())
    }
    /// Every intrinsic corner lands on its input vertex.
    fn check_vertices(&self) {
        for f in 0..self.tri().num_faces() {
            for (k, v) in self.tri().face_vertices(f).into_iter().enumerate() {
                let mut b = [0.0; 3];
                b[k] = 1.0;
                let (_, p) = self.position(f, b);
                let d = (p - self.mesh.position(VertexId::new(v))).norm();
                assert!(d <= 1e-9, "face {f} corner {k}: {d:e} from vertex {v}");
            }
        }
    }
    /// Round trips from sampled points of every intrinsic triangle: intrinsic → input →
    /// intrinsic → input closes in 3D, and in barycentric coordinates when it comes back to the
    /// same intrinsic face.
    fn check_round_trips(&self, rng: &mut Rng, per_face: usize) -> f64 {
        let mut worst: f64 = 0.0;
        for f in 0..self.tri().num_faces() {
            for _ in 0..per_face {
                let b = random_bary(rng);
                let (s, p) = self.position(f, b);
                assert!(s.bary.iter().all(|&x| x >= 0.0) && (s.bary.iter().sum::<f64>() - 1.0).abs() < 1e-12);
                let back = self.locator.locate_intrinsic(s).unwrap();
                let (_, q) = self.position(back.face, back.bary);
                worst = worst.max((p - q).norm());
                if back.face == f {
                    let db = (0..3).map(|i| (back.bary[i] - b[i]).abs()).fold(0.0, f64::max);
                    assert!(db <= 1e-9, "face {f}: bary {b:?} came back as {:?}", back.bary);
                }
            }
        }
        assert!(worst <= 1e-9, "round trip off by {worst:e}");
        worst
    }
}

#[test]
fn euclidean_flips_locate_isometrically() {
    let mesh = jittered_sphere(3, 0.06, 7);
    let metric = own_metric(&mesh);
    let Triangulation::IntrinsicDelaunay { flips } = metric.triangulation else { panic!("no flips") };
    assert!(flips > 20, "only {flips} flips: the test needs a non-Delaunay input");
    assert!(metric.u.iter().all(|(_, &u)| u.abs() < 1e-9), "the input metric is its own solution");
    let fx = Fixture::new(mesh, metric);
    fx.check_vertices();
    let mut rng = Rng::new(1);
    // Pairs of points of one intrinsic triangle landing in one input face: 3D distance equals
    // intrinsic distance.
    let (mut same, mut worst) = (0, 0.0f64);
    for f in 0..fx.tri().num_faces() {
        let p = layout(fx.face_lengths(f));
        for _ in 0..6 {
            let (a, b) = (random_bary(&mut rng), random_bary(&mut rng));
            let ((sa, pa), (sb, pb)) = (fx.position(f, a), fx.position(f, b));
            if sa.face == sb.face {
                same += 1;
                worst = worst.max(((pa - pb).norm() - (at(&p, a) - at(&p, b)).norm()).abs());
            }
        }
    }
    assert!(same > fx.tri().num_faces(), "only {same} same-face pairs");
    assert!(worst <= 1e-9, "isometry off by {worst:e}");
    // Points along every intrinsic edge: unflipped edges are straight 3D segments; along flipped
    // ones, 3D steps within one input face are the intrinsic steps, and no step is longer.
    let tri = fx.tri();
    let mut crossing_edges = 0;
    for f in 0..tri.num_faces() {
        let hs = tri.face_halfedges(f);
        let vs = tri.face_vertices(f);
        let l = fx.face_lengths(f);
        for k in 0..3 {
            let n = 50;
            let mut prev: Option<(SurfacePoint, Point3<f64>)> = None;
            let (xa, xb) = (fx.mesh.position(VertexId::new(vs[k])), fx.mesh.position(VertexId::new(vs[(k + 1) % 3])));
            let straight = (xa - xb).norm();
            let mut faces_seen = std::collections::BTreeSet::new();
            for i in 0..=n {
                let t = i as f64 / n as f64;
                let mut b = [0.0; 3];
                b[k] = 1.0 - t;
                b[(k + 1) % 3] = t;
                let (s, p) = fx.position(f, b);
                faces_seen.insert(s.face);
                if (straight - l[k]).abs() < 1e-12 {
                    // An edge as long as its endpoints' distance is the straight segment.
                    let d = (p - Point3::from(xa.coords * (1.0 - t) + xb.coords * t)).norm();
                    assert!(d <= 1e-9, "edge {} point {t}: {d:e} off the segment", hs[k] >> 1);
                }
                if let Some((ps, pp)) = prev {
                    let step = l[k] / n as f64;
                    let d = (p - pp).norm();
                    assert!(d <= step + 1e-9, "edge {}: 3D step {d} longer than {step}", hs[k] >> 1);
                    if ps.face == s.face {
                        assert!((d - step).abs() <= 1e-9, "edge {}: 3D step {d} vs {step}", hs[k] >> 1);
                    }
                }
                prev = Some((s, p));
            }
            if faces_seen.len() > 2 {
                crossing_edges += 1;
            }
        }
    }
    assert!(crossing_edges > 0, "no intrinsic edge crosses input faces");
    let rt = fx.check_round_trips(&mut rng, 3);
    eprintln!(
        "Euclidean flips: {flips} flips, isometry {worst:.1e}, round trip {rt:.1e}, {crossing_edges} edge sides cross input edges"
    );
}

/// The largest stretch of the affine map from a chord triangle (the metric's lengths) onto its
/// 3D triangle, over every input face.
fn max_stretch(mesh: &SurfaceMesh, metric: &ConeMetric) -> f64 {
    mesh.faces()
        .map(|f| {
            let l = mesh.face_edges(f).map(|e| metric.lengths[e]);
            let p = layout(l);
            let v = mesh.face_vertices(f).map(|v| mesh.position(v).coords);
            // Columns: 3D images of the plane's basis.
            let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
            let (x1, x2) = (v[1] - v[0], v[2] - v[0]);
            let det = e1.x * e2.y - e1.y * e2.x;
            let a = (x1 * e2.y - x2 * e1.y) / det;
            let b = (x2 * e1.x - x1 * e2.x) / det;
            // Largest singular value of [a b].
            let (aa, bb, ab) = (a.dot(&a), b.dot(&b), a.dot(&b));
            (0.5 * (aa + bb + ((aa - bb).powi(2) + 4.0 * ab * ab).sqrt())).sqrt()
        })
        .fold(0.0, f64::max)
}

#[test]
fn cone_metric_locates_continuously() {
    let mesh = jittered_sphere(3, 0.06, 3);
    let euclidean = match own_metric(&mesh).triangulation {
        Triangulation::IntrinsicDelaunay { flips } => flips,
        _ => 0,
    };
    // Eight cones of π/2 (a cube's metric) and four of π (a tetrahedron's), with Ptolemy flips.
    let cube: Vec<_> = [0, 100, 200, 300, 400, 500, 600, 640].iter().map(|&i| (VertexId::new(i), 1)).collect();
    let tetrahedron: Vec<_> = [5, 150, 330, 610].iter().map(|&i| (VertexId::new(i), 2)).collect();
    for (label, cones) in [("cube", cube), ("tetrahedron", tetrahedron)] {
        let spec = ConeSpec::from_cones(&mesh, &cones, 4).unwrap();
        let metric = vertex_scaling(&mesh, &mesh.edge_lengths(), &spec, &NewtonOptions::default()).unwrap();
        check_cone_metric(label, mesh.clone(), metric, euclidean);
    }
}

fn check_cone_metric(label: &str, mesh: SurfaceMesh, metric: ConeMetric, euclidean: usize) {
    assert!(metric.folded_faces.is_empty(), "{label}: folded input faces {:?}", metric.folded_faces);
    let Triangulation::IntrinsicDelaunay { flips } = metric.triangulation else { panic!("no flips") };
    assert!(flips > euclidean, "{label}: {flips} flips, no Ptolemy flip after the {euclidean} Euclidean ones");
    let stretch = max_stretch(&mesh, &metric);
    let fx = Fixture::new(mesh, metric);
    fx.check_vertices();
    let tri = fx.tri();
    let mut worst_ratio: f64 = 0.0;
    for f in 0..tri.num_faces() {
        let l = fx.face_lengths(f);
        for k in 0..3 {
            let n = 40;
            let mut prev: Option<Point3<f64>> = None;
            for i in 0..=n {
                let t = i as f64 / n as f64;
                let mut b = [0.0; 3];
                b[k] = 1.0 - t;
                b[(k + 1) % 3] = t;
                let (_, p) = fx.position(f, b);
                if let Some(pp) = prev {
                    let bound = stretch * l[k] / n as f64;
                    let d = (p - pp).norm();
                    worst_ratio = worst_ratio.max(d / bound);
                    assert!(d <= bound * (1.0 + 1e-9) + 1e-12, "{label}: face {f} side {k} at {t}: jump {d} > {bound}");
                }
                prev = Some(p);
            }
        }
    }
    let mut rng = Rng::new(2);
    let rt = fx.check_round_trips(&mut rng, 3);
    eprintln!(
        "{label}: {flips} flips ({euclidean} Euclidean), {} crossings, max stretch {stretch:.3}, worst step / bound {worst_ratio:.3}, round trip {rt:.1e}",
        fx.tri().crossings()
    );
}

#[test]
fn shared_meshes_round_trip() {
    for name in ["bimba_1k.obj", "spot_low.obj"] {
        let Some(path) = metrosy_testkit::mesh_file(name) else {
            eprintln!("{name} absent: skipped");
            continue;
        };
        let mesh = metrosy_mesh::io::load(path).unwrap();
        let metric = own_metric(&mesh);
        let euclidean = match metric.triangulation {
            Triangulation::IntrinsicDelaunay { flips } => flips,
            _ => 0,
        };
        let fx = Fixture::new(mesh, metric);
        fx.check_vertices();
        let rt = fx.check_round_trips(&mut Rng::new(5), 2);
        eprintln!("{name}: own metric, {} crossings, round trip {rt:.1e}", fx.tri().crossings());
        // Eight cones of π/2 spread over the mesh (every n/8-th vertex).
        let mesh = fx.mesh;
        let step = mesh.num_vertices() / 8;
        let cones: Vec<_> = (0..8).map(|i| (VertexId::new(i * step), 1)).collect();
        let spec = ConeSpec::from_cones(&mesh, &cones, 4).unwrap();
        let metric = vertex_scaling(&mesh, &mesh.edge_lengths(), &spec, &NewtonOptions::default()).unwrap();
        if metric.folded_faces.is_empty() {
            check_cone_metric(name, mesh, metric, euclidean);
        } else {
            check_folded(name, &mesh, &metric);
        }
    }
}

/// A metric in which some input faces fold: points are located except those whose segment meets
/// a folded face, which are refused naming it; located points land on vertices and round-trip.
fn check_folded(name: &str, mesh: &SurfaceMesh, metric: &ConeMetric) {
    let locator = IntrinsicLocator::new(mesh, metric).unwrap();
    let folded = locator.folded_faces();
    for f in &metric.folded_faces {
        assert!(folded.contains(f), "{name}: folded {f} not blocked");
    }
    let tri = metric.intrinsic.as_deref().unwrap();
    let (mut located, mut refused, mut worst) = (0, 0, 0.0f64);
    let (mut rescued, mut worst_rescued) = (0, 0.0f64);
    let mut rng = Rng::new(9);
    for f in 0..tri.num_faces() {
        let corners = tri.face_vertices(f).into_iter().enumerate().map(|(k, v)| {
            let mut b = [0.0; 3];
            b[k] = 1.0;
            (b, Some(v))
        });
        let samples: Vec<([f64; 3], Option<usize>)> =
            corners.chain((0..3).map(|_| (random_bary(&mut rng), None))).collect();
        for (bary, vertex) in samples {
            match locator.locate(IntrinsicPoint { face: f, bary }) {
                Ok(s) => {
                    located += 1;
                    let p = locator.position(&s).unwrap();
                    if let Some(v) = vertex {
                        let d = (p - mesh.position(VertexId::new(v))).norm();
                        assert!(d <= 1e-9, "{name}: face {f} vertex {v} off by {d:e}");
                    }
                    if let Ok(back) = locator.locate_intrinsic(s) {
                        if let Ok(q) = locator.intrinsic_position(back) {
                            worst = worst.max((p - q).norm());
                        }
                    }
                }
                Err(LocateError::FoldedInputFace { face }) => {
                    assert!(folded.contains(&face), "{name}: refused through {face}, not a folded face");
                    refused += 1;
                    // From the other corners: where that finds the point, tracing back from the
                    // input face gives the intrinsic point started from.
                    match locator.locate_around_folds(IntrinsicPoint { face: f, bary }) {
                        Ok(s) => {
                            rescued += 1;
                            if let Ok(back) = locator.locate_intrinsic(s) {
                                if back.face == f {
                                    let d = back.bary.iter().zip(&bary).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                                    worst_rescued = worst_rescued.max(d);
                                }
                            }
                        }
                        Err(LocateError::FoldedInputFace { face }) => {
                            assert!(folded.contains(&face), "{name}: refused through {face}, not a folded face");
                        }
                        Err(e) => panic!("{name}: face {f}: {e}"),
                    }
                }
                Err(e) => panic!("{name}: face {f}: {e}"),
            }
        }
    }
    assert!(worst <= 1e-9, "{name}: round trip off by {worst:e}");
    assert!(worst_rescued <= 1e-9, "{name}: points found from another corner trace back {worst_rescued:e} off");
    eprintln!("{name}: {rescued} of {refused} refused points found from another corner");
    assert!(refused * 20 < located, "{name}: {refused} refused, {located} located");
    eprintln!(
        "{name}: {} folded input faces ({} blocked); {located} points located, {refused} refused; round trip {worst:.1e}",
        metric.folded_faces.len(),
        folded.len()
    );
}

#[test]
fn typed_errors() {
    let mesh = jittered_sphere(2, 0.03, 1);
    let fx = Fixture::new(mesh.clone(), own_metric(&mesh));
    let n = fx.tri().num_faces();
    assert!(matches!(
        fx.locator.locate(IntrinsicPoint { face: n, bary: [1.0, 0.0, 0.0] }),
        Err(LocateError::FaceOutOfRange { face, .. }) if face == n
    ));
    for bary in [[0.5, 0.6, 0.0], [-0.1, 0.6, 0.5], [f64::NAN, 0.5, 0.5]] {
        assert!(matches!(
            fx.locator.locate(IntrinsicPoint { face: 0, bary }),
            Err(LocateError::InvalidBarycentric { .. })
        ));
    }
    let far = SurfacePoint { face: metrosy_mesh::FaceId::new(mesh.num_faces()), bary: [1.0, 0.0, 0.0] };
    assert!(matches!(fx.locator.locate_intrinsic(far), Err(LocateError::FaceOutOfRange { .. })));
    assert!(matches!(fx.locator.position(&far), Err(LocateError::FaceOutOfRange { .. })));
}
