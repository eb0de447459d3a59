//! Flat metrics: on a flat torus (lengths of a periodic planar grid, not of its 3D embedding)
//! and on a polycube (flat with cones of curvature in (π/2)Z), homotopic loops have the same
//! general holonomy, homologous loops the same holonomy, and Theorem 3.5 holds.

mod common;

use common::{flat_torus, polycube_ring, reroute_across_vertex, unwrapped, with_spike};
use metrosy_holonomy::{
    BasisOptions, Connection, DiskLayout, DualLoop, HomologyBasis, RigidMotion, Tessellation, check_tessellation,
    develop, develop_disk, holonomy, reduce_angle,
};
use metrosy_mesh::{EdgeData, FaceId, HalfedgeMesh, VertexData, VertexId, intrinsic};
use nalgebra::{Point2, Rotation2, Vector2};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, TAU};

struct Torus {
    label: String,
    mesh: metrosy_mesh::SurfaceMesh,
    lengths: EdgeData<f64>,
    planar: VertexData<Vector2<f64>>,
    nu: usize,
    nv: usize,
    u: Vector2<f64>,
    w: Vector2<f64>,
}

impl std::fmt::Debug for Torus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.label)
    }
}

impl Torus {
    fn new(nu: usize, nv: usize, u: Vector2<f64>, w: Vector2<f64>, jitter: f64, seed: u64) -> Self {
        let (mesh, lengths, planar) = flat_torus(nu, nv, u, w, jitter, seed);
        let label = format!("{nu}×{nv} torus, u = {u:?}, w = {w:?}, jitter {jitter}, seed {seed}");
        Self { label, mesh, lengths, planar, nu, nv, u, w }
    }
    /// The motion from the canonical layout of `f` to its place in the plane (one periodic copy).
    fn chart(&self, f: FaceId) -> RigidMotion {
        let [a, b, _] = self.mesh.face_vertices(f);
        let pa = self.planar[a];
        let pb = unwrapped(&self.planar, a, b, self.nu, self.nv, self.u, self.w);
        RigidMotion::between_frames(Point2::origin(), Vector2::x(), Point2::from(pa), pb - pa)
    }
    fn periods(&self) -> [Vector2<f64>; 2] {
        [self.u * self.nu as f64, self.w * self.nv as f64]
    }
    /// Integer coordinates of `t` in the period lattice, if it is a lattice vector.
    fn lattice_coordinates(&self, t: &Vector2<f64>) -> Option<[i64; 2]> {
        let [p, q] = self.periods();
        let det = p.perp(&q);
        let (a, b) = (t.perp(&q) / det, p.perp(t) / det);
        let ok = (a - a.round()).abs() < 1e-7 && (b - b.round()).abs() < 1e-7;
        ok.then(|| [a.round() as i64, b.round() as i64])
    }
    fn id(&self, i: usize, j: usize) -> VertexId {
        VertexId::new((i % self.nu) * self.nv + j % self.nv)
    }
}

fn torus_strategy() -> impl Strategy<Value = Torus> {
    (4usize..9, 4usize..9, 0.6..1.6f64, 0.6..1.6f64, -0.4..0.4f64, 0.0..0.08f64, any::<u64>()).prop_map(
        |(nu, nv, a, b, s, jitter, seed)| Torus::new(nu, nv, Vector2::new(a, 0.0), Vector2::new(s, b), jitter, seed),
    )
}

fn same_motion(a: &RigidMotion, b: &RigidMotion, tol: f64) -> bool {
    reduce_angle(a.rotation - b.rotation).abs() < tol && (a.translation - b.translation).norm() < tol
}

/// Homotopies across vertices and into faces keep the general holonomy where the metric is flat,
/// and change its rotation by K(v) across a cone.
/// Returns how many moves were across flat vertices and across cones.
fn check_homotopies(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    loops: &[DualLoop],
) -> Result<(usize, usize), TestCaseError> {
    let k = intrinsic::curvatures(mesh, &intrinsic::corner_angles(mesh, lengths).unwrap());
    let (mut across_flat, mut across_cones) = (0, 0);
    for l in loops {
        let base = develop(mesh, lengths, l).unwrap().holonomy;
        for i in 0..l.len() {
            if let Some(moved) = reroute_across_vertex(mesh, l, i) {
                let v = mesh.head(l.halfedges()[i]);
                let m = develop(mesh, lengths, &moved).unwrap().holonomy;
                prop_assert!(reduce_angle(base.rotation - m.rotation - k[v]).abs() < 1e-9);
                if k[v].abs() < 1e-9 {
                    prop_assert!(same_motion(&base, &m, 1e-9), "across flat {v}: {base:?} vs {m:?}");
                    across_flat += 1;
                } else {
                    across_cones += 1;
                }
            }
            let spiked = with_spike(mesh, l, i, i).unwrap();
            prop_assert!(same_motion(&base, &develop(mesh, lengths, &spiked).unwrap().holonomy, 1e-9));
        }
    }
    Ok((across_flat, across_cones))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn flat_torus_generators_are_lattice_translations(t in torus_strategy()) {
        let (mesh, lengths) = (&t.mesh, &t.lengths);
        let k = intrinsic::curvatures(mesh, &intrinsic::corner_angles(mesh, lengths).unwrap());
        prop_assert!(k.as_slice().iter().all(|x| x.abs() < 1e-9));
        let basis = HomologyBasis::new(mesh, lengths, &BasisOptions::default()).unwrap();
        let handles: Vec<_> = basis.handles().collect();
        prop_assert_eq!(handles.len(), 2);
        let mut coords = Vec::new();
        for g in &handles {
            let d = develop(mesh, lengths, &g.dual_loop).unwrap();
            prop_assert!(d.holonomy.rotation.abs() < 1e-9, "rotation {}", d.holonomy.rotation);
            let first = mesh.face(g.dual_loop.halfedges()[0]).unwrap();
            let planar = d.deck.conjugated(&t.chart(first));
            prop_assert!(planar.rotation.abs() < 1e-9);
            let c = t.lattice_coordinates(&planar.translation);
            prop_assert!(c.is_some(), "translation {:?} not a period", planar.translation);
            coords.push(c.unwrap());
        }
        // The two translations generate the period lattice.
        prop_assert_eq!((coords[0][0] * coords[1][1] - coords[0][1] * coords[1][0]).abs(), 1);

        // Theorem 3.5 in the chart of the tree-cotree disk, whose origin is a grid vertex.
        let disk = develop_disk(mesh, lengths, basis.cut_graph()).unwrap();
        let to_chart = t.chart(disk.roots[0]).inverse();
        let lattice = t.periods().map(|p| to_chart.apply_vector(&p));
        let loops: Vec<_> = handles.iter().map(|g| g.dual_loop.clone()).collect();
        let ok = check_tessellation(mesh, lengths, &disk, &loops, &Tessellation::new(1, lattice).unwrap()).unwrap();
        prop_assert!(ok.iter().all(|c| c.is_symmetry()), "{ok:?}");
        let finer = lattice.map(|p| p / 2f64.sqrt());
        let bad = check_tessellation(mesh, lengths, &disk, &loops, &Tessellation::new(1, finer).unwrap()).unwrap();
        prop_assert!(bad.iter().any(|c| !c.translation_ok && c.translation_distance > 1e-3));
        let (flat, _) = check_homotopies(mesh, lengths, &loops)?;
        prop_assert!(flat > 0);
    }

    #[test]
    fn homologous_primal_cycles_have_the_same_holonomy(t in torus_strategy()) {
        let (mesh, lengths) = (&t.mesh, &t.lengths);
        let rho = Connection::from_lengths(mesh, lengths).unwrap();
        // Every row i of the grid, walked along w, is the same class; pushed off to the left it
        // develops to the translation by the period nv·w, and to −nv·w walked backwards.
        // The edges of a column (along u at fixed j): the row loops cross it once, mod 2.
        let column_edges = |j: usize| -> Vec<metrosy_mesh::EdgeId> {
            (0..t.nu)
                .map(|i| {
                    let (a, b) = (t.id(i, j), t.id(i + 1, j));
                    mesh.edge(mesh.outgoing(a).find(|&h| mesh.head(h) == b).unwrap())
                })
                .collect()
        };
        for i in 0..t.nu {
            let row: Vec<VertexId> = (0..t.nv).map(|j| t.id(i, j)).collect();
            let l = DualLoop::from_vertex_cycle(mesh, &row).unwrap();
            for j in [0, t.nv / 2] {
                let column = column_edges(j);
                let crossings = l.halfedges().iter().filter(|&&h| column.contains(&mesh.edge(h))).count();
                prop_assert_eq!(crossings % 2, 1, "row {} vs column {}", i, j);
            }
            // Another row is parallel: an even number of crossings.
            let other: Vec<_> = (0..t.nv)
                .map(|j| {
                    let (a, b) = (t.id(i + 2, j), t.id(i + 2, j + 1));
                    mesh.edge(mesh.outgoing(a).find(|&h| mesh.head(h) == b).unwrap())
                })
                .collect();
            let crossings = l.halfedges().iter().filter(|&&h| other.contains(&mesh.edge(h))).count();
            prop_assert_eq!(crossings % 2, 0);
            for (cycle, sign) in [(row.clone(), 1.0), (row.iter().rev().copied().collect::<Vec<_>>(), -1.0)] {
                let l = DualLoop::from_vertex_cycle(mesh, &cycle).unwrap();
                prop_assert!(reduce_angle(holonomy(&rho, &l).unwrap()).abs() < 1e-9);
                let d = develop(mesh, lengths, &l).unwrap();
                let first = mesh.face(l.halfedges()[0]).unwrap();
                let planar = d.deck.conjugated(&t.chart(first));
                let expected = t.w * (t.nv as f64) * sign;
                prop_assert!((planar.translation - expected).norm() < 1e-9, "{:?} vs {expected:?}", planar.translation);
            }
        }
    }
}

/// Cut edges of a disk layout: the two copies of the edge differ by a motion of the developed
/// plane; Theorem 3.5 says it is a symmetry of the tessellation.
fn seam_motions(mesh: &HalfedgeMesh, disk: &DiskLayout) -> Vec<RigidMotion> {
    let mut out = Vec::new();
    for e in mesh.edges() {
        let h = mesh.edge_halfedge(e);
        let Some(g) = mesh.opposite_face(h) else { continue };
        let f = mesh.face(h).unwrap();
        let t = mesh.twin(h);
        let (a_f, b_f) = (disk.corners[f][h.index() % 3], disk.corners[f][mesh.next(h).index() % 3]);
        let (a_g, b_g) = (disk.corners[g][mesh.next(t).index() % 3], disk.corners[g][t.index() % 3]);
        out.push(RigidMotion::between_frames(a_g, b_g - a_g, a_f, b_f - a_f));
    }
    out
}

#[test]
fn polycube_rotations_are_quarter_turns() {
    for r in [1, 2, 3] {
        let mesh = polycube_ring(r);
        let lengths = mesh.edge_lengths();
        let k = intrinsic::curvatures(&mesh, &intrinsic::corner_angles(&mesh, &lengths).unwrap());
        let cones: Vec<VertexId> = mesh.vertices().filter(|&v| k[v].abs() > 1e-9).collect();
        assert!(cones.len() >= 8);
        for &c in &cones {
            assert!(((k[c] / FRAC_PI_2) - (k[c] / FRAC_PI_2).round()).abs() < 1e-9);
        }
        let basis = HomologyBasis::new(&mesh, &lengths, &BasisOptions::default().with_cones(cones.clone())).unwrap();
        assert_eq!((basis.handles().count(), basis.cones().count()), (2, cones.len()));
        let disk = develop_disk(&mesh, &lengths, basis.cut_graph()).unwrap();
        let root = disk.roots[0];
        let first = lengths[mesh.face_edges(root)[0]] * r as f64;
        // The chart's x axis runs along a grid line or a diagonal of the root square.
        let lattice = if (first - 1.0).abs() < 1e-9 {
            [Vector2::new(1.0, 0.0), Vector2::new(0.0, 1.0)]
        } else {
            let c = 0.5f64.sqrt();
            [Vector2::new(c, -c), Vector2::new(c, c)]
        }
        .map(|v| v / r as f64);
        let tessellation = Tessellation::new(4, lattice).unwrap();
        let loops: Vec<_> = basis.generators.iter().map(|g| g.dual_loop.clone()).collect();
        for c in check_tessellation(&mesh, &lengths, &disk, &loops, &tessellation).unwrap() {
            assert!(c.is_symmetry(), "r = {r}: {c:?}");
        }
        // The seams of the disk too.
        for m in seam_motions(&mesh, &disk) {
            assert!(tessellation.check_motion(&m).is_symmetry(), "seam {m:?}");
        }
        // But not a hexagonal tessellation: some rotation is a quarter turn.
        let hex = Tessellation::new(6, [lattice[0], Rotation2::new(TAU / 6.0) * lattice[0]]).unwrap();
        let checks = check_tessellation(&mesh, &lengths, &disk, &loops, &hex).unwrap();
        assert!(checks.iter().any(|c| !c.rotation_ok));
        // Homotopies: nothing changes across flat vertices, the rotation changes by K across cones.
        let handles: Vec<_> = basis.handles().map(|g| g.dual_loop.clone()).collect();
        let (flat, across_cones) = check_homotopies(&mesh, &lengths, &handles).unwrap();
        assert!(flat > 0 && across_cones > 0, "r = {r}: {flat} flat, {across_cones} cone moves");
    }
}

#[test]
fn flat_torus_seams_are_lattice_translations() {
    let t = Torus::new(7, 5, Vector2::new(1.0, 0.0), Vector2::new(0.3, 1.2), 0.05, 9);
    let basis = HomologyBasis::new(&t.mesh, &t.lengths, &BasisOptions::default()).unwrap();
    let disk = develop_disk(&t.mesh, &t.lengths, basis.cut_graph()).unwrap();
    let to_chart = t.chart(disk.roots[0]).inverse();
    let lattice = t.periods().map(|p| to_chart.apply_vector(&p));
    let tessellation = Tessellation::new(1, lattice).unwrap();
    let seams = seam_motions(&t.mesh, &disk);
    let moved = seams.iter().filter(|m| m.translation.norm() > 1e-9).count();
    assert!(moved > 0);
    for m in seams {
        assert!(m.rotation.abs() < 1e-9);
        assert!(tessellation.check_motion(&m).translation_ok, "{m:?}");
    }
}
