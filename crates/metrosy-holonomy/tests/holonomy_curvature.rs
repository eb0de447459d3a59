//! Invariant 2 (DESIGN §4): the holonomy around a vertex, and around a disk, is the enclosed
//! curvature modulo 2π; and the rotation of the general holonomy is the holonomy.

mod common;

use common::{Rng, scramble, shape};
use metrosy_holonomy::{Connection, DualLoop, develop, holonomy, reduce_angle};
use metrosy_mesh::{EdgeData, FaceId, HalfedgeMesh, SurfaceMesh, VertexData, VertexId, intrinsic};
use proptest::prelude::*;
use std::collections::HashSet;

fn curvature(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> VertexData<f64> {
    intrinsic::curvatures(mesh, &intrinsic::corner_angles(mesh, lengths).unwrap())
}

/// `ℓ̃ = e^{(u_i + u_j)/2} ℓ` with `u` uniform in [−amplitude, amplitude].
fn conformal(mesh: &SurfaceMesh, seed: u64, amplitude: f64) -> EdgeData<f64> {
    let mut rng = Rng::new(seed);
    let u: Vec<f64> = (0..mesh.num_vertices()).map(|_| amplitude * rng.signed()).collect();
    let l = mesh.edge_lengths();
    mesh.edges()
        .map(|e| {
            let [a, b] = mesh.edge_vertices(e);
            ((u[a.index()] + u[b.index()]) / 2.0).exp() * l[e]
        })
        .collect()
}

fn check_vertices(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Result<(), TestCaseError> {
    let rho = Connection::from_lengths(mesh, lengths).unwrap();
    let k = curvature(mesh, lengths);
    let mut interior = 0;
    for v in mesh.vertices() {
        if !mesh.is_interior_vertex(v) {
            prop_assert!(DualLoop::around_vertex(mesh, v).is_err());
            continue;
        }
        interior += 1;
        let l = DualLoop::around_vertex(mesh, v).unwrap();
        let hol = holonomy(&rho, &l).unwrap();
        prop_assert!(reduce_angle(hol - k[v]).abs() < 1e-10, "{v}: hol {hol} vs K {}", k[v]);
        // The loop is the same when given by its faces.
        let again = DualLoop::from_faces(mesh, &l.faces().collect::<Vec<_>>()).unwrap();
        prop_assert_eq!(&again, &l);
    }
    prop_assert!(interior > 0);
    Ok(())
}

/// The faces of the stars of the vertices within `k − 1` rings of `v`, if they form a disk.
fn ball_faces(mesh: &HalfedgeMesh, v: VertexId, k: usize) -> Option<(HashSet<FaceId>, HashSet<VertexId>)> {
    let mut ball: HashSet<VertexId> = [v].into();
    let mut front = vec![v];
    for _ in 1..k {
        let mut next = Vec::new();
        for &w in &front {
            for n in mesh.vertex_neighbors(w) {
                if ball.insert(n) {
                    next.push(n);
                }
            }
        }
        front = next;
    }
    if ball.iter().any(|&w| !mesh.is_interior_vertex(w)) {
        return None;
    }
    let faces: HashSet<FaceId> = ball.iter().flat_map(|&w| mesh.vertex_faces(w)).collect();
    Some((faces, ball))
}

/// The boundary of a face region as a vertex cycle with the region on its left, if it is one
/// simple cycle.
fn region_boundary(mesh: &HalfedgeMesh, faces: &HashSet<FaceId>) -> Option<Vec<VertexId>> {
    let mut from = std::collections::HashMap::new();
    for &f in faces {
        for h in mesh.face_halfedges(f) {
            if mesh.opposite_face(h).is_none_or(|g| !faces.contains(&g)) && from.insert(mesh.tail(h), h).is_some() {
                return None;
            }
        }
    }
    let start = *from.values().next()?;
    let mut cycle = vec![mesh.tail(start)];
    let mut h = start;
    loop {
        h = *from.get(&mesh.head(h))?;
        if h == start {
            break;
        }
        cycle.push(mesh.tail(h));
    }
    (cycle.len() == from.len()).then_some(cycle)
}

fn check_disks(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>, seed: u64) -> Result<(), TestCaseError> {
    let rho = Connection::from_lengths(mesh, lengths).unwrap();
    let k = curvature(mesh, lengths);
    let mut rng = Rng::new(seed);
    for _ in 0..8 {
        let v = VertexId::new(rng.below(mesh.num_vertices()));
        let rings = 1 + rng.below(3);
        let Some((faces, ball)) = ball_faces(mesh, v, rings) else { continue };
        let Some(boundary) = region_boundary(mesh, &faces) else { continue };
        // A disk: V − E + F = 1 on the region.
        let verts: HashSet<_> = faces.iter().flat_map(|&f| mesh.face_vertices(f)).collect();
        let edges: HashSet<_> = faces.iter().flat_map(|&f| mesh.face_edges(f)).collect();
        if verts.len() as i64 - edges.len() as i64 + faces.len() as i64 != 1 {
            continue;
        }
        // Pushed off to the left, into the region: it encloses exactly the ball.
        let l = DualLoop::from_vertex_cycle(mesh, &boundary).unwrap();
        prop_assert!(l.faces().all(|f| faces.contains(&f)));
        let enclosed: f64 = ball.iter().map(|&w| k[w]).sum();
        let hol = holonomy(&rho, &l).unwrap();
        prop_assert!(reduce_angle(hol - enclosed).abs() < 1e-9, "ball of {v}: hol {hol} vs {enclosed}");
        // From its faces, the same loop.
        let again = DualLoop::from_faces(mesh, &l.faces().collect::<Vec<_>>()).unwrap();
        prop_assert!(reduce_angle(holonomy(&rho, &again).unwrap() - enclosed).abs() < 1e-9);
    }
    Ok(())
}

fn check_develop(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Result<(), TestCaseError> {
    let rho = Connection::from_lengths(mesh, lengths).unwrap();
    for v in mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)).step_by(7) {
        let l = DualLoop::around_vertex(mesh, v).unwrap();
        let d = develop(mesh, lengths, &l).unwrap();
        let hol = holonomy(&rho, &l).unwrap();
        prop_assert!(reduce_angle(d.holonomy.rotation - hol).abs() < 1e-9, "{v}: {} vs {hol}", d.holonomy.rotation);
        // Around a vertex the motion is a rotation about that vertex: it fixes its position.
        let first = l.halfedges()[0];
        let corner = mesh.next(first).index() % 3; // head(h_1) = v
        let p = d.layouts[0][corner];
        prop_assert!((d.holonomy.apply(&p) - p).norm() < 1e-9);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn holonomy_around_vertices_is_curvature(which in 0usize..6, seed in any::<u64>(), jitter in 0.0..0.2f64) {
        let mesh = scramble(&shape(which), seed, jitter);
        check_vertices(&mesh, &mesh.edge_lengths())?;
        let scaled = conformal(&mesh, seed ^ 1, 0.15);
        prop_assume!(intrinsic::check_triangles(&mesh, &scaled).is_ok());
        check_vertices(&mesh, &scaled)?;
    }

    #[test]
    fn holonomy_around_disks_is_enclosed_curvature(which in 0usize..6, seed in any::<u64>(), jitter in 0.0..0.2f64) {
        let mesh = scramble(&shape(which), seed, jitter);
        check_disks(&mesh, &mesh.edge_lengths(), seed)?;
        let scaled = conformal(&mesh, seed ^ 2, 0.15);
        prop_assume!(intrinsic::check_triangles(&mesh, &scaled).is_ok());
        check_disks(&mesh, &scaled, seed)?;
    }

    #[test]
    fn development_rotation_is_holonomy(which in 0usize..6, seed in any::<u64>(), jitter in 0.0..0.2f64) {
        let mesh = scramble(&shape(which), seed, jitter);
        check_develop(&mesh, &mesh.edge_lengths())?;
        let scaled = conformal(&mesh, seed ^ 3, 0.15);
        prop_assume!(intrinsic::check_triangles(&mesh, &scaled).is_ok());
        check_develop(&mesh, &scaled)?;
    }
}
