//! Property tests of the halfedge structure and of discrete theorems on random meshes, and
//! validation of crafted soups (one per kind of problem).

use metrosy_mesh::nalgebra::{Point3, Vector3};
use metrosy_mesh::repair::{self, Soup};
use metrosy_mesh::{EdgeData, HalfedgeId, Problem, SurfaceMesh, cotan_laplacian, intrinsic, shapes, validate};
use metrosy_testkit::Rng;
use proptest::prelude::*;
use std::collections::HashMap;
use std::f64::consts::TAU;

#[derive(Clone, Debug)]
enum Shape {
    Torus { nu: usize, nv: usize },
    Icosphere(u32),
    Genus(usize),
}

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (3usize..14, 3usize..10).prop_map(|(nu, nv)| Shape::Torus { nu, nv }),
        (0u32..3).prop_map(Shape::Icosphere),
        (1usize..=3).prop_map(Shape::Genus),
    ]
}

fn base(shape: &Shape) -> SurfaceMesh {
    match *shape {
        Shape::Torus { nu, nv } => shapes::torus(3.0, 1.0, nu, nv),
        Shape::Icosphere(level) => shapes::icosphere(level),
        Shape::Genus(g) => shapes::genus_surface(g, 1),
    }
}

/// The base mesh jittered (by a fraction of its shortest edge), optionally with one face
/// removed (a hole), with vertices relabelled, faces reordered and corners rotated.
fn random_mesh(shape: &Shape, seed: u64, hole: bool) -> (SurfaceMesh, SurfaceMesh) {
    let mesh = base(shape);
    let mut rng = Rng::new(seed);
    let h = mesh.edge_lengths().as_slice().iter().copied().fold(f64::INFINITY, f64::min);
    let jitter = |p: &Point3<f64>, rng: &mut Rng| p + 0.1 * h * Vector3::new(rng.signed(), rng.signed(), rng.signed());
    let positions: Vec<Point3<f64>> = mesh.positions().as_slice().iter().map(|p| jitter(p, &mut rng)).collect();
    let mut tris = mesh.triangles();
    if hole {
        tris.remove(rng.below(tris.len()));
    }
    let original = SurfaceMesh::new(positions.clone(), tris.clone()).expect("jitter keeps a valid mesh");
    let relabel = rng.permutation(positions.len());
    let mut new_positions = positions.clone();
    for (old, &new) in relabel.iter().enumerate() {
        new_positions[new] = positions[old];
    }
    let order = rng.permutation(tris.len());
    let new_tris: Vec<[u32; 3]> = order
        .iter()
        .map(|&f| {
            let t = tris[f].map(|v| relabel[v as usize] as u32);
            let r = rng.below(3);
            [t[r], t[(r + 1) % 3], t[(r + 2) % 3]]
        })
        .collect();
    let relabelled = SurfaceMesh::new(new_positions, new_tris).expect("relabelling keeps a valid mesh");
    (original, relabelled)
}

fn check_halfedges(m: &SurfaceMesh) -> Result<(), TestCaseError> {
    let nf = m.num_faces();
    let mut tails = vec![0usize; m.num_vertices()];
    for h in m.halfedges() {
        let t = m.twin(h);
        prop_assert_ne!(t, h);
        prop_assert_eq!(m.twin(t), h);
        prop_assert_eq!(m.prev(m.next(h)), h);
        prop_assert_eq!(m.next(m.prev(h)), h);
        prop_assert_eq!(m.head(h), m.tail(m.next(h)));
        prop_assert_eq!(m.head(h), m.tail(t));
        prop_assert_eq!(m.edge(h), m.edge(t));
        prop_assert!(m.face(h).is_some() || m.face(t).is_some(), "an edge with no face");
        if h.index() < 3 * nf {
            prop_assert_eq!(m.next(m.next(m.next(h))), h);
            prop_assert_eq!(m.face(h).map(|f| f.index()), Some(h.index() / 3));
        } else {
            prop_assert!(m.is_boundary_halfedge(h) && m.face(h).is_none());
        }
        tails[m.tail(h).index()] += 1;
    }
    for e in m.edges() {
        let h = m.edge_halfedge(e);
        prop_assert_eq!(m.edge(h), e);
        prop_assert!(m.face(h).is_some());
    }
    for f in m.faces() {
        for (h, v) in m.face_halfedges(f).into_iter().zip(m.face_vertices(f)) {
            prop_assert_eq!(m.tail(h), v);
            prop_assert_eq!(m.face(h), Some(f));
        }
    }
    for v in m.vertices() {
        let out: Vec<HalfedgeId> = m.outgoing(v).collect();
        prop_assert_eq!(out.len(), m.valence(v));
        prop_assert_eq!(out.len(), tails[v.index()], "the circulator visits every outgoing halfedge of {:?}", v);
        for &h in &out {
            prop_assert_eq!(m.tail(h), v);
        }
        for h in m.incoming(v) {
            prop_assert_eq!(m.head(h), v);
        }
    }
    Ok(())
}

fn gauss_bonnet(m: &SurfaceMesh, lengths: &EdgeData<f64>) -> f64 {
    let angles = intrinsic::corner_angles(m, lengths).expect("valid triangles");
    intrinsic::gauss_bonnet_defect(m, &intrinsic::curvatures(m, &angles))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn halfedge_invariants_and_topology(shape in shape(), seed in any::<u64>(), hole in any::<bool>()) {
        let (original, relabelled) = random_mesh(&shape, seed, hole);
        check_halfedges(&original)?;
        check_halfedges(&relabelled)?;
        prop_assert_eq!(relabelled.euler_characteristic(), original.euler_characteristic());
        prop_assert_eq!(relabelled.genus(), original.genus());
        prop_assert_eq!(relabelled.num_boundary_loops(), original.num_boundary_loops());
        prop_assert_eq!(original.num_boundary_loops(), usize::from(hole));
        prop_assert_eq!(original.euler_characteristic(), base(&shape).euler_characteristic() - i64::from(hole));
        prop_assert_eq!(original.genus(), base(&shape).genus());
    }

    #[test]
    fn gauss_bonnet_for_embedding_and_conformal_lengths(
        shape in shape(), seed in any::<u64>(), hole in any::<bool>(), scale in 0.0f64..0.3,
    ) {
        let (_, m) = random_mesh(&shape, seed, hole);
        let tol = 1e-9;
        prop_assert!(gauss_bonnet(&m, &m.edge_lengths()).abs() < tol);
        let mut rng = Rng::new(seed ^ 0x5eed);
        let u: Vec<f64> = (0..m.num_vertices()).map(|_| scale * rng.signed()).collect();
        let lengths: EdgeData<f64> = m
            .edges()
            .map(|e| {
                let [a, b] = m.edge_vertices(e);
                let l = (m.position(b) - m.position(a)).norm();
                l * ((u[a.index()] + u[b.index()]) / 2.0).exp()
            })
            .collect();
        prop_assume!(intrinsic::check_triangles(&m, &lengths).is_ok());
        let defect = gauss_bonnet(&m, &lengths);
        prop_assert!(defect.abs() < tol, "defect {defect:e}");
    }

    #[test]
    fn cotan_laplacian_is_symmetric_and_kills_constants(shape in shape(), seed in any::<u64>(), hole in any::<bool>()) {
        let (_, m) = random_mesh(&shape, seed, hole);
        let angles = intrinsic::corner_angles(&m, &m.edge_lengths()).unwrap();
        let l = cotan_laplacian(&m, &intrinsic::cotan_weights(&m, &angles));
        let mut entries: HashMap<(usize, usize), f64> = HashMap::new();
        let mut row_sum = vec![0.0; m.num_vertices()];
        let mut scale = 0.0f64;
        for t in l.triplet_iter() {
            *entries.entry((t.row, t.col)).or_default() += *t.val;
            row_sum[t.row] += *t.val;
            scale = scale.max(t.val.abs());
        }
        for (&(i, j), &v) in &entries {
            let w = entries.get(&(j, i)).copied().unwrap_or(0.0);
            prop_assert!((v - w).abs() <= 1e-12 * scale, "L[{i},{j}] = {v} but L[{j},{i}] = {w}");
        }
        for (i, s) in row_sum.iter().enumerate() {
            prop_assert!(s.abs() <= 1e-10 * scale, "row {i} of L·1 is {s:e}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Flipping random faces of a connected mesh and orienting again gives back the mesh or
    /// its reverse, with the smaller set of faces flipped.
    #[test]
    fn orienting_undoes_random_flips(shape in shape(), seed in any::<u64>()) {
        let (_, m) = random_mesh(&shape, seed, false);
        let mut rng = Rng::new(seed ^ 0xf1_1b);
        let mut soup = Soup::from(&m);
        let flipped: Vec<bool> = (0..soup.triangles.len()).map(|_| rng.below(4) == 0).collect();
        for (t, &f) in soup.triangles.iter_mut().zip(&flipped) {
            if f {
                t.swap(1, 2);
            }
        }
        let (fixed, report) = repair::orient_consistently(&soup).unwrap();
        let n = flipped.iter().filter(|&&f| f).count();
        prop_assert_eq!(report.flipped.len(), n.min(flipped.len() - n));
        let same = fixed.triangles == m.triangles();
        let reversed = fixed.triangles.iter().zip(m.triangles()).all(|(a, b)| *a == [b[0], b[2], b[1]] || *a == b);
        prop_assert!(same || reversed);
        let built = fixed.build().unwrap();
        prop_assert_eq!(built.genus(), m.genus());
    }

    /// A soup in which every face has its own three vertices welds back to the mesh.
    #[test]
    fn welding_an_exploded_mesh_restores_it(shape in shape(), seed in any::<u64>(), hole in any::<bool>()) {
        let (_, m) = random_mesh(&shape, seed, hole);
        let mut soup = Soup::default();
        for f in m.faces() {
            let base = soup.positions.len() as u32;
            soup.positions.extend(m.face_vertices(f).map(|v| *m.position(v)));
            soup.triangles.push([base, base + 1, base + 2]);
        }
        let exploded = soup.clone().build().unwrap();
        prop_assert_eq!(exploded.components().components.len(), m.num_faces());
        let (welded, report) = repair::weld(&soup, 0.0);
        prop_assert_eq!(report.merged, 3 * m.num_faces() - m.num_vertices());
        let w = welded.build().unwrap();
        prop_assert_eq!((w.num_vertices(), w.num_edges()), (m.num_vertices(), m.num_edges()));
        prop_assert_eq!((w.euler_characteristic(), w.genus()), (m.euler_characteristic(), m.genus()));
        let (_, tolerant) = repair::weld(&soup, 1e-9);
        prop_assert_eq!(tolerant.merged, report.merged);
    }
}

fn p(x: f64, y: f64, z: f64) -> Point3<f64> {
    Point3::new(x, y, z)
}

fn kinds(positions: &[Point3<f64>], tris: &[[u32; 3]]) -> Vec<&'static str> {
    validate(positions, tris).problems.iter().map(Problem::kind).collect()
}

/// A Möbius band: `n` quads in a ring, the ends glued with a half twist.
fn moebius(n: u32) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    let mut pos = Vec::new();
    for i in 0..n {
        let a = TAU * f64::from(i) / f64::from(n);
        pos.extend([p(a.cos(), a.sin(), -0.3), p(a.cos(), a.sin(), 0.3)]);
    }
    let mut tris = Vec::new();
    for i in 0..n {
        let (b0, t0) = (2 * i, 2 * i + 1);
        let (b1, t1) = if i + 1 < n { (2 * i + 2, 2 * i + 3) } else { (1, 0) };
        tris.extend([[b0, b1, t1], [b0, t1, t0]]);
    }
    (pos, tris)
}

#[test]
fn crafted_soups_give_each_problem() {
    let quad = vec![p(0.0, 0.0, 0.0), p(1.0, 0.0, 0.0), p(1.0, 1.0, 0.0), p(0.0, 1.0, 0.0), p(0.5, 0.5, 1.0)];
    assert_eq!(kinds(&quad[..3], &[[0, 1, 2]]), Vec::<&str>::new());
    assert_eq!(kinds(&quad[..3], &[[0, 1, 5]]), ["index_out_of_range", "unreferenced_vertices"]);
    assert_eq!(kinds(&quad[..3], &[[0, 0, 1]]), ["repeated_vertex", "unreferenced_vertices"]);
    assert_eq!(kinds(&quad[..4], &[[0, 1, 2], [0, 2, 3], [0, 3, 2]]), ["duplicate_face"]);
    // Three faces on edge 0–1: its end points are non-manifold too (three fans each).
    let r = validate(&quad, &[[0, 1, 2], [1, 0, 3], [0, 1, 4]]);
    assert!(
        matches!(
            r.problems[..],
            [
                Problem::NonManifoldEdge { .. },
                Problem::NonManifoldVertex { fans: 3, .. },
                Problem::NonManifoldVertex { fans: 3, .. }
            ]
        ),
        "{r}"
    );
    // Two fans meeting at vertex 0 only.
    let bowtie = [p(0.0, 0.0, 0.0), p(1.0, 0.0, 0.0), p(1.0, 1.0, 0.0), p(-1.0, 0.0, 0.0), p(-1.0, -1.0, 0.0)];
    let r = validate(&bowtie, &[[0, 1, 2], [0, 3, 4]]);
    assert!(matches!(r.problems[..], [Problem::NonManifoldVertex { fans: 2, .. }]), "{r}");
    assert_eq!(kinds(&quad[..4], &[[0, 1, 2], [0, 3, 2]]), ["inconsistent_orientation"]);
    let (mp, mt) = moebius(5);
    assert_eq!(kinds(&mp, &mt), ["non_orientable"]);
    let mut nan = quad[..3].to_vec();
    nan[1].y = f64::NAN;
    assert_eq!(kinds(&nan, &[[0, 1, 2]]), ["non_finite_coordinate", "zero_area_face"]);
    assert_eq!(kinds(&quad, &[]), ["empty"]);
    assert_eq!(kinds(&[], &[]), ["empty"]);
    assert_eq!(kinds(&quad[..4], &[[0, 1, 2]]), ["unreferenced_vertices"]);
    let line = [p(0.0, 0.0, 0.0), p(1.0, 0.0, 0.0), p(2.0, 0.0, 0.0)];
    assert_eq!(kinds(&line, &[[0, 1, 2]]), ["zero_area_face"]);
    // Non-fatal problems still build.
    let m = SurfaceMesh::new(quad[..4].to_vec(), vec![[0, 1, 2]]).unwrap();
    assert_eq!(m.unreferenced_vertices().len(), 1);
    assert!(SurfaceMesh::new(mp, mt).is_err());
}
