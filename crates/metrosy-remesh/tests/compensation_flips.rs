//! Metric compensation with intrinsic Ptolemy flips: on random cone specs (curvatures in
//! (π/2)Z) where the no-flip version blocks, the compensated metric has the cone angles and the
//! input's handle loops turn by multiples of π/2 — measured here on the *input* mesh, from the
//! final intrinsic triangulation's own lengths: the test lays out the intrinsic corners, reads
//! the directions in which the input edges (their chords) leave each vertex, takes the input
//! corners between them and metrosy-holonomy's connection of those corners. Nothing of the
//! compensation's loop bookkeeping (its forms, the loops carried through flips) is used.

use metrosy_holonomy::{
    BasisOptions, Connection, DualLoop, HomologyBasis, Tessellation, check_tessellation, develop_disk, holonomy,
};
use metrosy_mesh::intrinsic::{edge_angles, triangle_angles};
use metrosy_mesh::{HalfedgeData, HalfedgeMesh, SurfaceMesh, VertexId, shapes};
use metrosy_metric::{ConeSpec, Flips, IntrinsicTriangulation, NewtonOptions, vertex_scaling};
use metrosy_remesh::compensation::{
    CompensationError, CompensationOptions, IntrinsicCompensation, LoopTargets, Pull, compensate,
    compensate_with_flips, compensate_with_flips_toward,
};
use metrosy_testkit::Rng;
use nalgebra::Vector2;
use std::f64::consts::TAU;

mod common;
use common::{lattice_distance, random_cones};

/// The input corners in the metric of `tri` (at `u = 0`): the counter-clockwise angle at each
/// input corner between the chords of its two sides, from the intrinsic triangles' layout.
/// Also each vertex's total angle in the intrinsic triangulation. (Where an input face folds, a
/// corner comes out as the reflex gap, off by the vertex's total angle: that moves a loop's
/// rotation by a multiple of the total angle, so by a multiple of π/2 when the cone angles are.)
fn input_corners(mesh: &HalfedgeMesh, tri: &IntrinsicTriangulation) -> (HalfedgeData<f64>, Vec<f64>) {
    let zeros = vec![0.0; mesh.num_vertices()];
    let nh = 2 * tri.num_edges() as u32;
    let mut corner = vec![0.0; nh as usize];
    for f in 0..tri.num_faces() {
        let hs = tri.face_halfedges(f);
        let l = hs.map(|h| tri.length((h >> 1) as usize, &zeros));
        let a = triangle_angles(l[0], l[1], l[2]).expect("a Delaunay triangulation's triangles are valid");
        for i in 0..3 {
            corner[hs[i] as usize] = a[(i + 1) % 3];
        }
    }
    // Angular coordinates of the intrinsic halfedges around each vertex.
    let mut theta = vec![f64::NAN; nh as usize];
    let mut total = vec![0.0; mesh.num_vertices()];
    for h0 in 0..nh {
        let v = tri.halfedge_tail(h0);
        if total[v] > 0.0 {
            continue;
        }
        let (mut g, mut t) = (h0, 0.0);
        loop {
            theta[g as usize] = t;
            t += corner[g as usize];
            g = tri.next_halfedge(tri.next_halfedge(g)) ^ 1;
            if g == h0 {
                break;
            }
        }
        total[v] = t;
    }
    let chords = tri.input_chords(&zeros);
    let direction = |h: metrosy_mesh::HalfedgeId| {
        let e = mesh.edge(h);
        let s = chords[e.index()].1[usize::from(mesh.edge_halfedge(e) != h)];
        theta[s.wedge as usize] + s.angle
    };
    let mut out = mesh.halfedge_data(0.0);
    for f in mesh.faces() {
        for h in mesh.face_halfedges(f) {
            let v = mesh.tail(h).index();
            let other = mesh.twin(mesh.prev(h));
            out[h] = (direction(other) - direction(h)).rem_euclid(total[v]);
        }
    }
    (out, total)
}

/// Compensates with flips (pulled toward the input's lengths by `pull`, if given) and checks on
/// the input mesh; returns the compensation, or `None` when it stopped above its tolerance (a
/// typed refusal, with its residual).
fn check_spec(
    mesh: &SurfaceMesh,
    cones: &[(VertexId, i32)],
    label: &str,
    pull: Option<&Pull>,
) -> Option<IntrinsicCompensation> {
    let spec = ConeSpec::from_cones(mesh, cones, 4).unwrap();
    // Start from the cone metric on the input triangulation when there is one, else from the
    // input's own lengths (the cone constraints are solved together with the loops').
    let start = vertex_scaling(mesh, &mesh.edge_lengths(), &spec, &NewtonOptions::default().with_flips(Flips::None))
        .map(|m| m.lengths);
    let from_cone_metric = start.is_ok();
    let start = start.unwrap_or_else(|_| mesh.edge_lengths());
    let basis = HomologyBasis::new(mesh, &start, &BasisOptions::default()).unwrap();
    let loops: Vec<DualLoop> = basis.handles().map(|g| g.dual_loop.clone()).collect();
    let rho0 = Connection::from_lengths(mesh, &start).unwrap();
    let before = loops.iter().map(|l| lattice_distance(holonomy(&rho0, l).unwrap(), 4)).fold(0.0, f64::max);
    let options = CompensationOptions::default();
    let without = compensate(mesh, &start, spec.target(), &loops, &LoopTargets::Nearest, &options);
    let input = mesh.edge_lengths();
    let c = match pull {
        Some(p) => compensate_with_flips_toward(
            mesh,
            &start,
            &input,
            spec.target(),
            &loops,
            &LoopTargets::Nearest,
            &options,
            p,
        ),
        None => compensate_with_flips(mesh, &start, spec.target(), &loops, &LoopTargets::Nearest, &options),
    };
    let c = match c {
        Ok(c) => c,
        Err(CompensationError::NotConverged { residual, .. }) => {
            assert!(residual > options.tolerance);
            eprintln!(
                "{label}: {} cones, loops off by {before:.3}: not converged, residual {residual:.1e}",
                cones.len()
            );
            return None;
        }
        Err(e) => panic!("{label}: {e}"),
    };
    let (corners, total) = input_corners(mesh, &c.triangulation);
    // Cone angles, from the test's own layout of the intrinsic triangles; the input corners
    // around each vertex close up (once, or more times where faces fold).
    let mut wraps = 0;
    for v in mesh.vertices() {
        let r = (total[v.index()] - (TAU - spec.target()[v])).abs();
        assert!(r <= 1e-10, "{label}: vertex {v:?} angle sum off by {r:e}");
        let sum: f64 = mesh.outgoing(v).map(|h| corners[h]).sum();
        let turns = sum / total[v.index()];
        assert!((turns - turns.round()).abs() < 1e-9, "{label}: the corners at {v:?} do not close");
        wraps += usize::from(turns.round() != 1.0);
    }
    assert!(wraps == 0 || !c.folded_faces.is_empty(), "{label}: corners fold at {wraps} vertices, no face reported");
    // The input's handle loops, and those of a second basis from another root.
    let rho = Connection::from_edge_angles(mesh, &edge_angles(mesh, &corners));
    let other =
        HomologyBasis::new(mesh, &start, &BasisOptions::default().with_base(VertexId::new(mesh.num_vertices() / 2)))
            .unwrap();
    let mut worst: f64 = 0.0;
    for l in loops.iter().chain(other.handles().map(|g| &g.dual_loop)) {
        worst = worst.max(lattice_distance(holonomy(&rho, l).unwrap(), 4));
    }
    assert!(worst <= 1e-9, "{label}: a loop is {worst:e} off (π/2)Z");
    if c.folded_faces.is_empty() {
        // The chords alone carry the metric: Theorem 3.5's rotational part by the holonomy
        // crate's own check, on the input triangulation.
        let chart = develop_disk(mesh, &c.lengths, basis.cut_graph()).unwrap();
        let square = Tessellation::new(4, [Vector2::x(), Vector2::y()]).unwrap();
        let checks = check_tessellation(mesh, &c.lengths, &chart, &loops, &square).unwrap();
        assert!(checks.iter().all(|k| k.rotation_ok), "{label}: {checks:?}");
    }
    eprintln!(
        "{label}: {} cones, from {}, loops off by {before:.3}; without flips {}; with flips {} iterations, {} flips, max |Δλ| {:.3}, {} folded input faces, {wraps} vertices with folds, loops within {worst:.1e}",
        cones.len(),
        if from_cone_metric { "the cone metric" } else { "the input metric" },
        if without.is_ok() { "compensated" } else { "refused" },
        c.iterations,
        c.flips,
        c.max_log_change,
        c.folded_faces.len()
    );
    Some(c)
}

#[test]
fn flips_compensate_random_specs() {
    let meshes = [("torus 72×32", shapes::torus(3.0, 1.0, 72, 32)), ("genus-2 slab", shapes::genus_surface(2, 4))];
    let (mut ok, mut tried) = (0, 0);
    for (name, mesh) in &meshes {
        for count in [8usize, 16] {
            for seed in 0..3 {
                let cones = random_cones(mesh, &mut Rng::new(seed * 31 + count as u64), count);
                tried += 1;
                ok += usize::from(
                    check_spec(mesh, &cones, &format!("{name}, {count} draws, seed {seed}"), None).is_some(),
                );
            }
        }
    }
    eprintln!("with flips: {ok} of {tried} specs compensated");
    assert!(ok + 1 >= tried, "only {ok} of {tried} specs compensated");
}

#[test]
fn flips_compensate_shared_meshes() {
    for name in ["rocker_arm_1250.obj", "eight_1536.obj", "amphora.obj"] {
        let Some(path) = metrosy_testkit::mesh_file(name) else {
            eprintln!("{name} absent: skipped");
            continue;
        };
        let mesh = metrosy_mesh::io::load(path).unwrap();
        let count = (-2 * mesh.euler_characteristic()).max(8) as usize;
        let cones = random_cones(&mesh, &mut Rng::new(7), count);
        assert!(check_spec(&mesh, &cones, name, None).is_some(), "{name}: not compensated");
    }
}

/// Centered RMS of `log(ℓ / ℓ_input)` over the input edges: how far a metric's sizes vary
/// against the input's.
fn size_spread(mesh: &SurfaceMesh, lengths: &metrosy_mesh::EdgeData<f64>) -> f64 {
    let input = mesh.edge_lengths();
    let d: Vec<f64> = mesh.edges().map(|e| (lengths[e] / input[e]).ln()).collect();
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / d.len() as f64).sqrt()
}

/// The test's own mean corner distortion of `new` against the input: per face, both triangles
/// laid out by their lengths, the linear map between them applied to the two sides of a right
/// angle at 1024 orientations in the input's frame (the library integrates in the map's principal
/// frame, by a closed form of the angle), the image angle read by `atan2`, area-weighted over the faces.
fn corner_distortion(mesh: &SurfaceMesh, new: &metrosy_mesh::EdgeData<f64>) -> f64 {
    let input = mesh.edge_lengths();
    let lay = |l: [f64; 3]| -> Option<nalgebra::Matrix2<f64>> {
        // Vertex 0 at the origin, vertex 1 on the x axis; columns: vertices 1 and 2.
        let x = (l[0] * l[0] + l[2] * l[2] - l[1] * l[1]) / (2.0 * l[0]);
        let y = (l[2] * l[2] - x * x).sqrt();
        (y > 0.0).then(|| nalgebra::Matrix2::new(l[0], x, 0.0, y))
    };
    let (mut sum, mut area) = (0.0, 0.0);
    for f in mesh.faces() {
        let a = mesh.face_edges(f).map(|e| input[e]);
        let b = mesh.face_edges(f).map(|e| new[e]);
        let (Some(p), Some(q)) = (lay(a), lay(b)) else { continue };
        let m = q * p.try_inverse().unwrap();
        let mut err = 0.0;
        for i in 0..1024 {
            let t = std::f64::consts::PI * (i as f64 + 0.5) / 1024.0;
            let u = m * Vector2::new(t.cos(), t.sin());
            let v = m * Vector2::new(-t.sin(), t.cos());
            let angle = (u.x * v.y - u.y * v.x).atan2(u.dot(&v));
            err += (angle.to_degrees().abs() - 90.0).abs() / 1024.0;
        }
        let w = 0.5 * p.determinant();
        sum += w * err;
        area += w;
    }
    sum / area
}

#[test]
fn the_pull_keeps_the_constraints_and_evens_the_sizes_within_its_corner_budget() {
    // A torus and 8 + 8 cones: the constraints (every angle sum, the loops in (π/2)Z) are checked
    // by check_spec from the test's own layout, with the pull as without it.
    let mesh = shapes::torus(3.0, 1.0, 72, 32);
    let cones = random_cones(&mesh, &mut Rng::new(7 * 31 + 16), 16);
    let plain = check_spec(&mesh, &cones, "torus, no pull", None).expect("compensated");
    // The budget: 2° more than what the compensation itself costs the corners.
    let start = corner_distortion(&mesh, &plain.lengths);
    let budget = start + 2.0;
    let pull = Pull::DEFAULT.with_max_corner_distortion(budget);
    let pulled = check_spec(&mesh, &cones, "torus, pulled", Some(&pull)).expect("compensated");
    let report = pulled.pull.as_ref().expect("a pull report");
    assert!(report.weight() > 0.0, "no level kept: {report:?}");
    // Sizes: closer to the input's than without the pull.
    let (before, after) = (size_spread(&mesh, &plain.lengths), size_spread(&mesh, &pulled.lengths));
    eprintln!("size spread {before:.4} -> {after:.4}, weight {}, {report:?}", report.weight());
    assert!(after < 0.8 * before, "size spread {before:.4} -> {after:.4}");
    // The budget, by the test's own measure, and the report agrees with it.
    let measured = corner_distortion(&mesh, &pulled.lengths);
    assert!(measured <= budget + 1e-3, "corner distortion {measured:.3}° above the budget {budget}°");
    assert!((measured - report.corner_distortion()).abs() < 1e-3, "{measured} vs {}", report.corner_distortion());
    assert!((start - report.start_distortion).abs() < 1e-3, "{start} vs {}", report.start_distortion);
    // A level beyond the budget is undone: budget 0 keeps the compensated metric itself.
    let none = Pull::DEFAULT.with_max_corner_distortion(0.0);
    let kept = check_spec(&mesh, &cones, "torus, budget 0", Some(&none)).expect("compensated");
    assert_eq!(kept.pull.as_ref().map(|r| r.weight()), Some(0.0));
    let max_diff = mesh.edges().map(|e| (kept.lengths[e] - plain.lengths[e]).abs()).fold(0.0, f64::max);
    assert!(max_diff < 1e-12, "budget 0 changed the metric by {max_diff:e}");
}
