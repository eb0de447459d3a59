//! Loop turning numbers given to the remesh (genus 1): for two different choices on the same
//! loops, the lattice frame of the output's parametrization turns along each loop by exactly the
//! prescribed turning number, measured here from the quantized per-corner coordinates (what
//! `param.obj` holds) with this file's own code: the parametrization's triangles are the metric,
//! the frame is the lattice axis e₁ in every triangle, and `T = Σ δ − Σ red_1(α_{i+1} − α_i − ρ)`
//! (DESIGN §2) along the loop as the compensation carried it onto the laid-out triangulation. The
//! output is checked from its face list: closed, χ = 0, irregular vertices exactly the cones.
//! Typed refusals: genus 0, too many loops, a dependent loop, a turning the lattice cannot hold.

use metrosy_holonomy::{BasisOptions, DualLoop, HomologyBasis};
use metrosy_mesh::{HalfedgeId, HalfedgeMesh, SurfaceMesh, VertexId, io, shapes};
use metrosy_remesh::{
    Lattice, LoopTurning, LoopTurningError, Remesh, RemeshError, RemeshOptions, Size, remesh_with_loops,
};
use nalgebra::Vector2;
use std::collections::{HashMap, HashSet};
use std::f64::consts::{PI, TAU};

/// `x` reduced modulo `2π/n` into (−π/n, π/n].
fn red(x: f64, n: f64) -> f64 {
    let p = TAU / n;
    let r = x - p * (x / p).round();
    if r <= -PI / n { r + p } else { r }
}

/// The turning number (units of 2π/4) of the lattice frame e₁ along the dual loop `hs` of `t`,
/// in the metric of the per-corner coordinates `uv` (DESIGN §2's formula, frames at each face's
/// first halfedge).
fn measured_turning(t: &HalfedgeMesh, uv: &dyn Fn(HalfedgeId) -> Vector2<f64>, hs: &[HalfedgeId]) -> f64 {
    let dir = |h: HalfedgeId| {
        let d = uv(t.next(h)) - uv(h);
        d.y.atan2(d.x)
    };
    let base = |h: HalfedgeId| dir(t.face_halfedge(t.face(h).expect("interior")));
    // Edge angle in its face's frame, connection, field angle.
    let phi = |h: HalfedgeId| dir(h) - base(h);
    let rho = |h: HalfedgeId| phi(t.twin(h)) + PI - phi(h);
    let theta = |h: HalfedgeId| -base(h);
    let mid = |h: HalfedgeId| (uv(h) + uv(t.next(h))) / 2.0;
    let m = hs.len();
    let alpha = |i: usize| {
        let (h, enter) = (hs[i], t.twin(hs[(i + m - 1) % m]));
        let d = mid(h) - mid(enter);
        d.y.atan2(d.x) - base(h)
    };
    let mut total = 0.0;
    for (i, &h) in hs.iter().enumerate() {
        let jump = red(theta(t.twin(h)) - theta(h) - rho(h), 4.0);
        total += jump - red(alpha((i + 1) % m) - alpha(i) - rho(h), 1.0);
    }
    total * 4.0 / TAU
}

/// Closed, χ = 0, and the irregular vertices exactly the cones (valence 4 − k), from the faces.
fn check_output(r: &Remesh, label: &str) {
    let mut uses: HashMap<(u32, u32), usize> = HashMap::new();
    for f in &r.mesh.faces {
        assert_eq!(f.len(), 4, "{label}: quads");
        for i in 0..4 {
            let (a, b) = (f[i], f[(i + 1) % 4]);
            *uses.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    assert!(uses.values().all(|&u| u == 2), "{label}: closed manifold");
    let mut nbrs: HashMap<u32, HashSet<u32>> = HashMap::new();
    for &(a, b) in uses.keys() {
        nbrs.entry(a).or_default().insert(b);
        nbrs.entry(b).or_default().insert(a);
    }
    let chi = nbrs.len() as i64 - uses.len() as i64 + r.mesh.faces.len() as i64;
    assert_eq!(chi, 0, "{label}: Euler characteristic");
    let irregular = nbrs.values().filter(|n| n.len() != 4).count();
    assert_eq!(irregular, r.cones.iter().filter(|c| c.1 != 0).count(), "{label}: irregular = cones");
    for &(v, k) in &r.cones {
        let o = r.mesh.on_vertex.iter().position(|&w| w == Some(v)).expect("cone in output") as u32;
        assert_eq!(nbrs[&o].len() as i64, 4 - i64::from(k), "{label}: valence at cone {v}");
    }
}

/// Remeshes with `turning` on `loops` and returns the measured turning numbers.
fn run(mesh: &SurfaceMesh, sings: &[(VertexId, i32)], loops: &[DualLoop], turning: &[i64], faces: usize) -> Vec<f64> {
    let (spec, _) = Lattice::Square.spec_from_sings(mesh, 4, sings).unwrap();
    let given: Vec<LoopTurning> =
        loops.iter().zip(turning).map(|(l, &t)| LoopTurning { dual_loop: l.clone(), turning: t, n: 4 }).collect();
    let options = RemeshOptions::default().with_size(Size::Faces(faces)).with_hausdorff_samples(0);
    let r = remesh_with_loops(mesh, &spec, &given, &options).unwrap_or_else(|e| panic!("{turning:?}: {e}"));
    let label = format!("turning {turning:?}");
    check_output(&r, &label);
    let route = r.route.as_ref().expect("route");
    println!("{label}: route {:?}, natural {:?}", route.kind, route.loop_turning);
    let t = &r.flat.connectivity;
    let uv = |h: HalfedgeId| r.quantized.copy_uv[r.layout.copy_of_corner[h.index()] as usize];
    (0..loops.len())
        .map(|i| {
            let hs = &route.layout_loops[i];
            // The carried loop is a closed dual loop of the laid-out triangulation.
            DualLoop::new(t, hs.clone()).unwrap_or_else(|e| panic!("{label}: loop {i} on the layout: {e}"));
            measured_turning(t, &uv, hs)
        })
        .collect()
}

/// The given choices of turning numbers on the handle loops of the input's own basis (not the
/// remesher's, which is built on the start metric): each measured exactly as prescribed, and the
/// choices differ. The metric's own turning is read from a refusal (3 turns is out of reach).
fn choices(mesh: &SurfaceMesh, sings: &[(VertexId, i32)], faces: usize, choices: &[[i64; 2]], label: &str) {
    let basis = HomologyBasis::new(mesh, &mesh.edge_lengths(), &BasisOptions::default()).unwrap();
    let loops: Vec<DualLoop> = basis.handles().map(|g| g.dual_loop.clone()).collect();
    assert_eq!(loops.len(), 2, "{label}: genus 1");
    let (spec, _) = Lattice::Square.spec_from_sings(mesh, 4, sings).unwrap();
    let options = RemeshOptions::default().with_size(Size::Faces(faces)).with_hausdorff_samples(0);
    for (i, l) in loops.iter().enumerate() {
        let given = [LoopTurning { dual_loop: l.clone(), turning: 12, n: 4 }];
        match remesh_with_loops(mesh, &spec, &given, &options) {
            Err(RemeshError::LoopTurning(LoopTurningError::OutOfReach { index: 0, natural, .. })) => {
                println!("{label}: loop {i}: the metric's own turning {natural:.4}");
            }
            other => panic!("{label}: loop {i}: expected out of reach, got {:?}", other.map(|_| ())),
        }
    }
    for choice in choices {
        let measured = run(mesh, sings, &loops, choice, faces);
        println!("{label}: prescribed {choice:?}, measured {measured:?}");
        for (i, (&m, &t)) in measured.iter().zip(choice.iter()).enumerate() {
            assert!((m - t as f64).abs() < 1e-6, "{label}: loop {i}: measured {m}, prescribed {t}");
        }
    }
    let distinct: HashSet<_> = choices.iter().collect();
    assert_eq!(distinct.len(), choices.len(), "{label}: the choices differ");
}

fn torus_cones() -> (SurfaceMesh, Vec<(VertexId, i32)>) {
    let t = shapes::torus(3.0, 1.0, 48, 16);
    let v = |i: u32, j: u32| VertexId(i * 16 + j);
    (t, vec![(v(0, 0), 1), (v(24, 0), 1), (v(12, 8), -1), (v(36, 8), -1)])
}

#[test]
fn torus_turning_numbers_are_the_prescribed_ones() {
    let (t, sings) = torus_cones();
    choices(&t, &sings, 600, &[[1, 0], [0, 1]], "torus");
}

/// Loops that are not the remesher's: a reversed loop (its turning negated), and one loop alone
/// (the basis completed by an independent handle loop).
#[test]
fn torus_reversed_and_single_loops() {
    let (t, sings) = torus_cones();
    let basis = HomologyBasis::new(&t, &t.edge_lengths(), &BasisOptions::default()).unwrap();
    let loops: Vec<DualLoop> = basis.handles().map(|g| g.dual_loop.clone()).collect();
    let reversed = [loops[0].reversed(&t), loops[1].clone()];
    let m = run(&t, &sings, &reversed, &[-1, 0], 600);
    assert!((m[0] + 1.0).abs() < 1e-6 && m[1].abs() < 1e-6, "reversed: measured {m:?}");
    let m = run(&t, &sings, &loops[1..], &[1], 600);
    assert!((m[0] - 1.0).abs() < 1e-6, "single loop: measured {m:?}");
}

#[test]
fn rocker_arm_turning_numbers_are_the_prescribed_ones() {
    let Some(path) = metrosy_testkit::mesh_file("rocker_arm_1250.obj") else { return };
    let mesh = io::load(path).unwrap();
    let options =
        metrosy_rosy::cones::ConeOptions::for_order(4).with_strategy(metrosy_rosy::cones::ConeStrategy::LowDistortion);
    let sings = metrosy_rosy::cones::auto_cones(&mesh, &options).unwrap().singularities;
    // Its own turning is (0.011, −0.743): [0, −2] is 1.26 quarter turns from it.
    choices(&mesh, &sings, 800, &[[0, -1], [-1, -1], [0, -2]], "rocker_arm_1250");
}

#[test]
fn bob_small_turning_numbers_are_the_prescribed_ones() {
    let Some(path) = metrosy_testkit::mesh_file("bob_small.obj") else { return };
    let mesh = io::load(path).unwrap();
    let options =
        metrosy_rosy::cones::ConeOptions::for_order(4).with_strategy(metrosy_rosy::cones::ConeStrategy::LowDistortion);
    let sings = metrosy_rosy::cones::auto_cones(&mesh, &options).unwrap().singularities;
    choices(&mesh, &sings, 800, &[[0, -1], [0, 0]], "bob_small");
}

#[test]
fn bad_loops_are_refused_with_the_loop_named() {
    let (t, sings) = torus_cones();
    let (spec, _) = Lattice::Square.spec_from_sings(&t, 4, &sings).unwrap();
    let basis = HomologyBasis::new(&t, &t.edge_lengths(), &BasisOptions::default()).unwrap();
    let loops: Vec<DualLoop> = basis.handles().map(|g| g.dual_loop.clone()).collect();
    let options = RemeshOptions::default().with_size(Size::Faces(300)).with_hausdorff_samples(0);
    let given = |ls: &[&DualLoop], t: i64, n: u32| -> Vec<LoopTurning> {
        ls.iter().map(|l| LoopTurning { dual_loop: (*l).clone(), turning: t, n }).collect()
    };
    let err = |g: &[LoopTurning]| match remesh_with_loops(&t, &spec, g, &options) {
        Err(RemeshError::LoopTurning(e)) => e,
        other => panic!("expected a loop refusal, got {:?}", other.map(|_| ())),
    };
    assert_eq!(
        err(&given(&[&loops[0], &loops[1], &loops[0]], 0, 4)),
        LoopTurningError::TooMany { given: 3, genus: 1, max: 2 }
    );
    assert_eq!(err(&given(&[&loops[0], &loops[0]], 0, 4)), LoopTurningError::Dependent { index: 1 });
    let around = DualLoop::around_vertex(&t, VertexId(5)).unwrap();
    assert_eq!(err(&given(&[&around], 0, 4)), LoopTurningError::Dependent { index: 0 });
    // A quarter turn in units of 2π/8 is 1/8 of a turn: not a lattice rotation.
    assert_eq!(
        err(&given(&[&loops[1]], 1, 8)),
        LoopTurningError::NotInLattice { index: 0, turning: 1, n: 8, order: 4 }
    );
    // Without cones the frame comes back unturned: a quarter turn is refused.
    let (flat, _) = Lattice::Square.spec_from_sings(&t, 4, &[]).unwrap();
    match remesh_with_loops(&t, &flat, &given(&[&loops[0]], 1, 4), &options) {
        Err(RemeshError::LoopTurning(LoopTurningError::NoCones { index: 0, turning: 1, n: 4 })) => {}
        other => panic!("no cones: {:?}", other.map(|_| ())),
    }
    let sphere = shapes::icosphere(2);
    let cube: Vec<_> = [0, 3, 5, 7, 12, 20, 30, 40].iter().map(|&i| (VertexId(i), 1)).collect();
    let (sspec, _) = Lattice::Square.spec_from_sings(&sphere, 4, &cube).unwrap();
    let l = DualLoop::around_vertex(&sphere, VertexId(1)).unwrap();
    let g = [LoopTurning { dual_loop: l, turning: 0, n: 4 }];
    match remesh_with_loops(&sphere, &sspec, &g, &options) {
        Err(RemeshError::LoopTurning(LoopTurningError::GenusZero { count: 1 })) => {}
        other => panic!("genus 0: {:?}", other.map(|_| ())),
    }
}
