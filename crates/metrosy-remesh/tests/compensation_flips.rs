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
    CompensationError, CompensationOptions, LoopTargets, compensate, compensate_with_flips,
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

/// Compensates with flips and checks on the input mesh; returns max |Δλ| over the input edges,
/// or `None` when the compensation stopped above its tolerance (a typed refusal, with its
/// residual).
fn check_spec(mesh: &SurfaceMesh, cones: &[(VertexId, i32)], label: &str) -> Option<f64> {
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
    let c = match compensate_with_flips(mesh, &start, spec.target(), &loops, &LoopTargets::Nearest, &options) {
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
    Some(c.max_log_change)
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
                ok += usize::from(check_spec(mesh, &cones, &format!("{name}, {count} draws, seed {seed}")).is_some());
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
        assert!(check_spec(&mesh, &cones, name).is_some(), "{name}: not compensated");
    }
}
