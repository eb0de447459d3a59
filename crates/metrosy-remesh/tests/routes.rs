//! The routes of `remesh` beyond the input triangulation: a genus-0 mesh whose flat cone metric
//! needs intrinsic flips (bimba_1k), and genus ≥ 1 with cones, compensated (a torus with ±1/4
//! pairs, amphora with the peers' 8 cones of −π/2, fertility_9k). Everything checked here is
//! counted from the output's face list and the quantized corners, not from the pipeline's own
//! bookkeeping: closed manifold, χ of the input, valence `4 − k` at a cone of curvature `kπ/2`
//! and 4 elsewhere, no flipped parameter triangle (exact `orient2d`), every seam transition a
//! lattice rotation with an integer translation.

use metrosy_mesh::{HalfedgeId, SurfaceMesh, VertexId, io, shapes};
use metrosy_remesh::lattice::apply;
use metrosy_remesh::route::RouteKind;
use metrosy_remesh::{Lattice, RemeshError, RemeshOptions, Size, remesh};
use metrosy_rosy::cones::{ConeOptions, ConeStrategy, auto_cones};
use nalgebra::Vector2;
use std::collections::{HashMap, HashSet};

mod common;

/// Independent checks of a remesh; prints and returns nothing.
fn check(mesh: &SurfaceMesh, r: &metrosy_remesh::Remesh, lattice: Lattice, label: &str) {
    // The face list: closed, oriented, χ, valences.
    let mut uses: HashMap<(u32, u32), usize> = HashMap::new();
    let mut directed: HashSet<(u32, u32)> = HashSet::new();
    for f in &r.mesh.faces {
        assert_eq!(f.len(), lattice.face_sides(), "{label}: face sides");
        for i in 0..f.len() {
            let (a, b) = (f[i], f[(i + 1) % f.len()]);
            assert_ne!(a, b, "{label}: degenerate edge");
            *uses.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            assert!(directed.insert((a, b)), "{label}: inconsistent orientation at {a}–{b}");
        }
    }
    assert!(uses.values().all(|&u| u == 2), "{label}: not a closed manifold");
    let mut nbrs: HashMap<u32, HashSet<u32>> = HashMap::new();
    for &(a, b) in uses.keys() {
        nbrs.entry(a).or_default().insert(b);
        nbrs.entry(b).or_default().insert(a);
    }
    assert_eq!(nbrs.len(), r.mesh.positions.len(), "{label}: every output vertex is used");
    let chi = nbrs.len() as i64 - uses.len() as i64 + r.mesh.faces.len() as i64;
    assert_eq!(chi, mesh.euler_characteristic(), "{label}: Euler characteristic");
    let regular = lattice.regular_valence() as usize;
    let irregular = nbrs.values().filter(|n| n.len() != regular).count();
    let real_cones = r.cones.iter().filter(|c| lattice.cone_valence(c.1) != regular as i64).count();
    assert_eq!(irregular, real_cones, "{label}: irregular vertices are exactly the cones");
    // Each cone's output vertex: the one nearest the cone's input position (found here by
    // position, not by the extraction's labels), on it, of valence order − k.
    let diagonal = mesh.bounding_diagonal();
    for &(v, k) in &r.cones {
        let p = mesh.position(v);
        let (o, d) = r
            .mesh
            .positions
            .iter()
            .enumerate()
            .map(|(i, q)| (i as u32, (q - p).norm()))
            .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        assert!(d <= 1e-9 * diagonal, "{label}: the output vertex nearest cone {v} is {d:e} from it");
        assert_eq!(nbrs[&o].len() as i64, lattice.cone_valence(k), "{label}: valence at cone {v}");
    }
    // Parameter triangles, exact orientation; seam transitions from the corners alone.
    let t = &r.flat.connectivity;
    let uv = |h: HalfedgeId| r.quantized.copy_uv[r.layout.copy_of_corner[h.index()] as usize];
    let lat = |h: HalfedgeId| r.quantized.copy_lattice[r.layout.copy_of_corner[h.index()] as usize];
    let p = |v: Vector2<f64>| robust::Coord { x: v.x, y: v.y };
    for f in t.faces() {
        let [a, b, c] = t.face_halfedges(f).map(uv);
        assert!(robust::orient2d(p(a), p(b), p(c)) > 0.0, "{label}: parameter triangle {f} flipped");
    }
    let mut seams = 0;
    for e in t.edges() {
        let h = t.edge_halfedge(e);
        let g = t.twin(h);
        let (a, b) = (lat(h), lat(t.next(h)));
        let (b2, a2) = (lat(g), lat(t.next(g)));
        if (a - a2).norm() + (b - b2).norm() < 1e-9 {
            continue;
        }
        seams += 1;
        let r_ok = (0..i64::from(lattice.order())).find(|&k| {
            let m = lattice.rotation(k);
            (apply(m, b - a) - (b2 - a2)).norm() < 1e-9 && {
                let tr = a2 - apply(m, a);
                (tr.x - tr.x.round()).abs() < 1e-9 && (tr.y - tr.y.round()).abs() < 1e-9
            }
        });
        assert!(r_ok.is_some(), "{label}: seam edge {e} is not a lattice symmetry");
    }
    let m = &r.measures;
    let route = r.route.as_ref().expect("remesh reports its route");
    println!(
        "{label}: route {:?}, flips {}, loops {}, residuals cones {:.1e} loops {:?}, folded {}; F = {}, V = {}, seam edges {seams}, \
         angle {:.2}/{:.2}°, spread {:.3}, Hausdorff {:.4}, time {:.2} s (metric {:.2})",
        route.kind,
        route.flips,
        route.loops,
        route.max_angle_residual,
        route.max_loop_residual,
        route.folded_input_faces,
        m.faces,
        m.vertices,
        m.angle_error_mean,
        m.angle_error_p95,
        m.edge_length_spread,
        m.hausdorff(),
        r.timings.metric + r.timings.layout + r.timings.quantize + r.timings.extract,
        r.timings.metric,
    );
    assert!(route.max_angle_residual <= 1e-10, "{label}: cone residual {}", route.max_angle_residual);
    if let Some(l) = route.max_loop_residual {
        assert!(l <= 1e-10, "{label}: loop residual {l}");
    }
}

/// Remeshes a shared mesh with the peers' spec at the given sizes; `None` when absent.
fn shared(name: &str, sizes: &[usize], expected: RouteKind) {
    let (Some(path), Some(spec_path)) = (
        metrosy_testkit::mesh_file(&format!("{name}.obj")),
        metrosy_testkit::shared_file(&format!("peers/{name}.sings")),
    ) else {
        println!("{name}: mesh or peers spec absent, skipped");
        return;
    };
    let mesh = io::load(path).unwrap();
    let (n, sings) = common::read_sings(&spec_path);
    let (spec, _) = Lattice::Square.spec_from_sings(&mesh, n, &sings).unwrap();
    for &faces in sizes {
        let options = RemeshOptions::default().with_size(Size::Faces(faces));
        let r = remesh(&mesh, &spec, &options).unwrap_or_else(|e| panic!("{name} {faces}: {e}"));
        assert_eq!(r.route.as_ref().map(|x| x.kind), Some(expected), "{name}: route");
        check(&mesh, &r, Lattice::Square, &format!("{name} {faces}"));
    }
}

#[test]
fn bimba_needs_the_intrinsic_route() {
    shared("bimba_1k", &[1000, 4000], RouteKind::Intrinsic);
}

#[test]
fn torus_with_quarter_cone_pairs_is_compensated() {
    let t = shapes::torus(3.0, 1.0, 48, 16);
    // Two +1/4, two −1/4: on the outer and inner equators.
    let v = |i: u32, j: u32| VertexId(i * 16 + j);
    let sings = [(v(0, 0), 1), (v(24, 0), 1), (v(12, 8), -1), (v(36, 8), -1)];
    let (spec, _) = Lattice::Square.spec_from_sings(&t, 4, &sings).unwrap();
    for faces in [600, 2400] {
        let r = remesh(&t, &spec, &RemeshOptions::default().with_size(Size::Faces(faces))).unwrap();
        assert_eq!(r.route.as_ref().map(|x| x.kind), Some(RouteKind::Compensated));
        check(&t, &r, Lattice::Square, &format!("torus ±1/4 {faces}"));
    }
}

/// The peers' minimal genus-2 spec (8 cones of −π/2): the compensated metric meets its
/// residuals, but the flat cone metric of so few cones scales edges by up to e^8.5, and greedy
/// rounding folds parameter triangles at every size tried; the run is refused with the flipped
/// faces named, not hidden. (QGP quantizes it without a fold: tests/qgp.rs.)
#[test]
fn amphora_peers_spec_is_compensated_then_refused_by_quantization() {
    let Some((mesh, spec, sings)) = common::amphora_peers() else { return };
    let routed = metrosy_remesh::route::flat_metric(&mesh, &spec, Lattice::Square, true, 1e-9).unwrap();
    let report = &routed.report;
    println!("amphora peers spec: {report:?}");
    assert_eq!(report.kind, RouteKind::Compensated);
    assert_eq!(report.loops, 4);
    assert!(report.max_angle_residual <= 1e-10 && report.max_loop_residual.is_some_and(|l| l <= 1e-10));
    let options = RemeshOptions::default()
        .with_size(Size::Faces(2000))
        .with_hausdorff_samples(0)
        .with_quantization(metrosy_remesh::quantize::Quantization::Greedy);
    match metrosy_remesh::remesh_flat(&mesh, routed.flat, &routed.surface, &sings, &options) {
        Err(RemeshError::FlippedTriangles { stage, faces }) => println!("refused: {stage}, {} faces", faces.len()),
        Ok(r) => check(&mesh, &r, Lattice::Square, "amphora peers spec"),
        Err(e) => panic!("amphora peers spec: {e}"),
    }
}

/// Low-distortion cones (rosy's `auto_cones`), N = 4.
fn low_distortion(mesh: &SurfaceMesh) -> Vec<(VertexId, i32)> {
    let options = ConeOptions::for_order(4).with_strategy(ConeStrategy::LowDistortion);
    auto_cones(mesh, &options).unwrap().singularities
}

/// The low-distortion cones of `metrosy remesh`'s try at the bound 0.5 (its first until the
/// list began at 0.4): no cone above k = 2, N = 4.
fn cli_cones_at_half(mesh: &SurfaceMesh) -> Vec<(VertexId, i32)> {
    let options =
        ConeOptions::for_order(4).with_strategy(ConeStrategy::LowDistortion).with_max_log_scale(0.5).with_max_k(2);
    auto_cones(mesh, &options).unwrap().singularities
}

/// A shared mesh of genus ≥ 1 with low-distortion cones, compensated, at the given sizes.
fn genus_with_low_distortion_cones(name: &str, sizes: &[usize]) {
    let Some(path) = metrosy_testkit::mesh_file(&format!("{name}.obj")) else {
        println!("{name}: absent, skipped");
        return;
    };
    let mesh = io::load(path).unwrap();
    assert!(mesh.genus() >= 1);
    let sings = low_distortion(&mesh);
    let (spec, _) = Lattice::Square.spec_from_sings(&mesh, 4, &sings).unwrap();
    for &faces in sizes {
        let r = remesh(&mesh, &spec, &RemeshOptions::default().with_size(Size::Faces(faces)))
            .unwrap_or_else(|e| panic!("{name} {faces}: {e}"));
        assert_eq!(r.route.as_ref().map(|x| x.kind), Some(RouteKind::Compensated), "{name}: route");
        check(&mesh, &r, Lattice::Square, &format!("{name} ({} cones) {faces}", sings.len()));
    }
}

#[test]
fn amphora_genus_2_low_distortion_cones_at_two_sizes() {
    genus_with_low_distortion_cones("amphora", &[2000, 6000]);
}

#[test]
fn fertility_genus_4_low_distortion_cones_at_two_sizes() {
    genus_with_low_distortion_cones("fertility_9k", &[2000, 6000]);
}

#[test]
fn botijo_genus_5_low_distortion_cones() {
    genus_with_low_distortion_cones("botijo", &[5000]);
}

/// Shifted cones (`cone_shift`): amphora's low-distortion cones moved so that its four handle
/// loops turn by nearly lattice rotations in the flat cone metric (within a quarter of their
/// distance before; measured here, with the metric and holonomy crates, not read from the
/// shift) leave the compensation less than half the change
/// of log edge lengths of the cones as placed, and the remesh's only irregular vertices are the
/// moved cones (the independent checks above).
#[test]
fn shifted_cones_leave_the_compensation_less_to_change() {
    use metrosy_holonomy::{BasisOptions, Connection, HomologyBasis, holonomy};
    use metrosy_metric::{ConeSpec, Flips, NewtonOptions, vertex_scaling};
    use metrosy_remesh::cone_shift::{ShiftOptions, shift_cones};
    let Some(path) = metrosy_testkit::mesh_file("amphora.obj") else {
        println!("amphora: absent, skipped");
        return;
    };
    let mesh = io::load(path).unwrap();
    let placed = cli_cones_at_half(&mesh);
    let shift = shift_cones(&mesh, &placed, &ShiftOptions::DEFAULT).unwrap();
    assert!(shift.skipped.is_none() && shift.moves > 0, "{shift:?}");
    let basis = HomologyBasis::new(&mesh, &mesh.edge_lengths(), &BasisOptions::default()).unwrap();
    let off_lattice = |cones: &[(VertexId, i32)]| {
        let spec = ConeSpec::from_cones(&mesh, cones, 4).unwrap();
        let options = NewtonOptions::default().with_flips(Flips::None);
        let metric = vertex_scaling(&mesh, &mesh.edge_lengths(), &spec, &options).unwrap();
        let rho = Connection::from_lengths(&mesh, &metric.lengths).unwrap();
        basis.handles().map(|g| common::lattice_distance(holonomy(&rho, &g.dual_loop).unwrap(), 4)).fold(0.0, f64::max)
    };
    let (before, after) = (off_lattice(&placed), off_lattice(&shift.cones));
    println!("amphora: {} cones, {} moves, loops off the lattice {before:.4} → {after:.4}", placed.len(), shift.moves);
    assert!(before > 0.1 && after < 0.25 * before, "{before} → {after}");
    let mut changes = Vec::new();
    for (label, cones) in [("placed", &placed), ("shifted", &shift.cones)] {
        let (spec, _) = Lattice::Square.spec_from_sings(&mesh, 4, cones).unwrap();
        let r = remesh(&mesh, &spec, &RemeshOptions::default().with_size(Size::Faces(5000)))
            .unwrap_or_else(|e| panic!("amphora {label}: {e}"));
        let route = r.route.as_ref().unwrap();
        assert_eq!(route.kind, RouteKind::Compensated);
        check(&mesh, &r, Lattice::Square, &format!("amphora {label}"));
        changes.push(route.max_log_change);
    }
    println!("amphora: compensation max |Δ log ℓ| {:.3} placed, {:.3} shifted", changes[0], changes[1]);
    assert!(changes[1] < 0.5 * changes[0], "{changes:?}");
}

/// A cone next to an input face that folds in the compensated metric is located at its own
/// vertex: fertility_9k with the CLI's cones at the bound 0.5 (k ≤ 2) at 2000 quads,
/// where 4 input faces fold; three cones' output vertices were once traced from another corner
/// around the fold and landed up to 3.2 (an input edge) away (the checks above find each cone
/// by position).
#[test]
fn cones_next_to_folded_faces_sit_on_their_vertices() {
    let Some(path) = metrosy_testkit::mesh_file("fertility_9k.obj") else {
        println!("fertility_9k: absent, skipped");
        return;
    };
    let mesh = io::load(path).unwrap();
    let sings = cli_cones_at_half(&mesh);
    let (spec, _) = Lattice::Square.spec_from_sings(&mesh, 4, &sings).unwrap();
    let r = remesh(&mesh, &spec, &RemeshOptions::default().with_size(Size::Faces(2000))).unwrap();
    let route = r.route.as_ref().unwrap();
    assert!(route.folded_input_faces > 0, "the case needs folded input faces");
    check(&mesh, &r, Lattice::Square, "fertility_9k next to folds");
}

/// RMS of `ℓ / mean − 1` over the output's edges, from its face list.
fn edge_spread(r: &metrosy_remesh::Remesh) -> f64 {
    let mut edges = HashSet::new();
    for f in &r.mesh.faces {
        for i in 0..f.len() {
            let (a, b) = (f[i], f[(i + 1) % f.len()]);
            edges.insert((a.min(b), a.max(b)));
        }
    }
    let p = &r.mesh.positions;
    let l: Vec<f64> = edges.iter().map(|&(a, b)| (p[a as usize] - p[b as usize]).norm()).collect();
    let mean = l.iter().sum::<f64>() / l.len() as f64;
    (l.iter().map(|x| (x / mean - 1.0).powi(2)).sum::<f64>() / l.len() as f64).sqrt()
}

#[test]
fn a_pulled_metric_remeshes_with_more_even_edges_on_genus_0_and_1() {
    // An ellipsoid (a sphere stretched 2 : 1 : 1) with the 8 cones of a cube, and the torus with
    // ±1/4 pairs: with the pull, the compensated route on both, every check of `check` holds,
    // and the output's edges vary less in length than the conformal metric's.
    let sphere = shapes::icosphere(4);
    let stretched = sphere.positions().iter().map(|(_, p)| nalgebra::Point3::new(2.0 * p.x, p.y, p.z)).collect();
    let ellipsoid = sphere.with_positions(metrosy_mesh::VertexData::from_vec(stretched)).unwrap();
    let corners: Vec<(VertexId, i32)> = [[1.0, 1.0, 1.0f64]; 8]
        .iter()
        .enumerate()
        .map(|(i, _)| {
            let s = |b: usize| if i >> b & 1 == 1 { 1.0 } else { -1.0 };
            let target = nalgebra::Point3::new(2.0 * s(0), s(1), s(2)) / 3f64.sqrt();
            let v = ellipsoid
                .vertices()
                .min_by(|a, b| {
                    let d = |v: VertexId| (ellipsoid.position(v) - target).norm();
                    d(*a).total_cmp(&d(*b))
                })
                .unwrap();
            (v, 1)
        })
        .collect();
    let torus = shapes::torus(3.0, 1.0, 48, 16);
    // Two +1/4 on the outer equator, two −1/4 on the inner one.
    let v = |i: u32, j: u32| VertexId(i * 16 + j);
    let pairs = vec![(v(0, 0), 1), (v(24, 0), 1), (v(12, 8), -1), (v(36, 8), -1)];
    for (label, mesh, cones) in [("ellipsoid", &ellipsoid, corners), ("torus", &torus, pairs)] {
        let (spec, _) = Lattice::Square.spec_from_sings(mesh, 4, &cones).unwrap();
        let plain = RemeshOptions::default().with_size(Size::Faces(800));
        let pulled = plain.with_pull(Some(metrosy_remesh::compensation::Pull::DEFAULT));
        let a = remesh(mesh, &spec, &plain).unwrap_or_else(|e| panic!("{label}: {e}"));
        let b = remesh(mesh, &spec, &pulled).unwrap_or_else(|e| panic!("{label} pulled: {e}"));
        check(mesh, &a, Lattice::Square, label);
        check(mesh, &b, Lattice::Square, &format!("{label} pulled"));
        let route = b.route.as_ref().unwrap();
        assert_eq!(route.kind, RouteKind::Compensated, "{label}: route");
        let (_, report) = route.pull.as_ref().expect("a pull report");
        let (sa, sb) = (edge_spread(&a), edge_spread(&b));
        println!("{label}: edge spread {sa:.4} -> {sb:.4} (weight {}, {report:?})", report.weight());
        assert!(report.weight() > 0.0, "{label}: no level kept");
        assert!(sb < sa, "{label}: edge spread {sa:.4} -> {sb:.4}");
    }
}
