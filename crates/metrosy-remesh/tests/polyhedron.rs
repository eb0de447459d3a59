//! The mixed triangle–quad remesh from a user polyhedron (the paper's obelisk, Fig. 1 c–d):
//! counts, angle sums, valences, manifoldness and χ, all made here from the output's face list.

use metrosy_mesh::nalgebra::{Point3, Vector3};
use metrosy_mesh::{SurfaceMesh, shapes};
use metrosy_remesh::Size;
use metrosy_remesh::polyhedron::{MixedOptions, MixedRemesh, Polyhedron, PolyhedronError, mixed_remesh};
use std::collections::BTreeMap;
use std::collections::{HashMap, HashSet};

/// The mesh vertex whose direction from the bounding box's centre, in box-normalised
/// coordinates, is nearest `d`.
fn nearest(mesh: &SurfaceMesh, d: Vector3<f64>) -> u64 {
    let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
    for v in mesh.vertices() {
        lo = lo.inf(&mesh.position(v).coords);
        hi = hi.sup(&mesh.position(v).coords);
    }
    let (c, half) = ((lo + hi) / 2.0, (hi - lo) / 2.0);
    let d = d.normalize();
    let score = |v| {
        let p = (mesh.position(v).coords - c).component_div(&half);
        p.normalize().dot(&d)
    };
    mesh.vertices().max_by(|&a, &b| score(a).total_cmp(&score(b))).unwrap().0 as u64
}

/// An octahedron P on `mesh`: its six cones at the vertices nearest ±x, ±y, ±z (in that order),
/// and its eight triangles, counter-clockwise from outside.
fn octahedron(mesh: &SurfaceMesh) -> ([u64; 6], Vec<Vec<u64>>) {
    let d = [(1., 0., 0.), (-1., 0., 0.), (0., 1., 0.), (0., -1., 0.), (0., 0., 1.), (0., 0., -1.)];
    let cones = d.map(|(x, y, z)| nearest(mesh, Vector3::new(x, y, z)));
    let [px, mx, py, my, pz, mz] = cones;
    let faces = vec![
        vec![px, py, pz],
        vec![py, mx, pz],
        vec![mx, my, pz],
        vec![my, px, pz],
        vec![py, px, mz],
        vec![mx, py, mz],
        vec![my, mx, mz],
        vec![px, my, mz],
    ];
    (cones, faces)
}

/// The obelisk: a square prism (bottom b0..b3, top t0..t3) capped by a pyramid of four
/// triangles with apex a, along the box's axis `axis` (0, 1, 2). Returns the faces and the
/// expected K̂ in twelfths of 2π per cone: apex 4, top ring 2, bottom ring 3.
fn obelisk(mesh: &SurfaceMesh, axis: usize) -> (Vec<Vec<u64>>, HashMap<u64, i32>) {
    let frame = |x: f64, y: f64, z: f64| {
        let mut v = Vector3::zeros();
        v[(axis + 1) % 3] = x;
        v[(axis + 2) % 3] = y;
        v[axis] = z;
        v
    };
    let ring = |z: f64| -> Vec<u64> {
        (0..4)
            .map(|k| {
                let t = std::f64::consts::FRAC_PI_2 * k as f64 + std::f64::consts::FRAC_PI_4;
                nearest(mesh, frame(t.cos(), t.sin(), z))
            })
            .collect()
    };
    let (b, t, a) = (ring(-0.8), ring(0.35), nearest(mesh, frame(0.0, 0.0, 1.0)));
    let mut faces = vec![vec![b[0], b[3], b[2], b[1]]];
    for k in 0..4 {
        let k1 = (k + 1) % 4;
        faces.push(vec![b[k], b[k1], t[k1], t[k]]);
        faces.push(vec![t[k], t[k1], a]);
    }
    let mut k = HashMap::new();
    k.insert(a, 4);
    for v in &t {
        k.insert(*v, 2);
    }
    for v in &b {
        k.insert(*v, 3);
    }
    (faces, k)
}

/// What the checks count, from the face list alone.
#[derive(Debug, Default)]
struct Counts {
    quads: usize,
    triangles: usize,
    other: usize,
    chi: i64,
    non_manifold_edges: usize,
    misoriented: usize,
    /// Valence of every non-cone vertex by its (quads, triangles) around it.
    regular: HashMap<(usize, usize, usize), usize>,
}

/// Counts the output and checks the angle sum q·π/2 + t·π/3 = 2π − K̂ at every vertex (in
/// twelfths of 2π: 3q + 2t = 12 − k), with K̂ of the cones from `cones` (by position) and 0
/// elsewhere.
fn count(r: &MixedRemesh, mesh: &SurfaceMesh, cones: &HashMap<u64, i32>) -> Counts {
    let out = &r.tessellation.mesh;
    let mut c = Counts::default();
    let mut uses: HashMap<(u32, u32), usize> = HashMap::new();
    let mut directed = HashSet::new();
    let mut around: Vec<(usize, usize)> = vec![(0, 0); out.positions.len()];
    let mut nbrs: Vec<HashSet<u32>> = vec![HashSet::new(); out.positions.len()];
    for f in &out.faces {
        match f.len() {
            4 => c.quads += 1,
            3 => c.triangles += 1,
            _ => c.other += 1,
        }
        for k in 0..f.len() {
            let (a, b) = (f[k], f[(k + 1) % f.len()]);
            *uses.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            if !directed.insert((a, b)) {
                c.misoriented += 1;
            }
            nbrs[a as usize].insert(b);
            nbrs[b as usize].insert(a);
            if f.len() == 4 {
                around[a as usize].0 += 1;
            } else {
                around[a as usize].1 += 1;
            }
        }
    }
    c.non_manifold_edges = uses.values().filter(|&&u| u != 2).count();
    let used = nbrs.iter().filter(|n| !n.is_empty()).count();
    c.chi = used as i64 - uses.len() as i64 + out.faces.len() as i64;
    let cone_at: HashMap<[u64; 3], i32> =
        cones.iter().map(|(&v, &k)| (key(mesh.position(metrosy_mesh::VertexId(v as u32))), k)).collect();
    let mut cones_found = 0;
    for (i, &(q, t)) in around.iter().enumerate() {
        let k = cone_at.get(&key(&out.positions[i])).copied();
        cones_found += k.is_some() as usize;
        let k = k.unwrap_or(0);
        assert_eq!(3 * q as i32 + 2 * t as i32, 12 - k, "vertex {i}: {q} quads, {t} triangles, K̂ = {k}·2π/12");
        if k == 0 {
            *c.regular.entry((q, t, nbrs[i].len())).or_insert(0) += 1;
        }
    }
    assert_eq!(cones_found, cones.len(), "every cone is an output vertex");
    c
}

fn key(p: &Point3<f64>) -> [u64; 3] {
    [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]
}

fn check_obelisk(mesh: &SurfaceMesh, axis: usize, h: f64) -> MixedRemesh {
    let (faces, cones) = obelisk(mesh, axis);
    let p = Polyhedron::new(&faces, mesh).unwrap();
    // The cone table: apex of four triangles 2π/3, two triangles and two squares π/3, three squares π/2.
    for row in &p.cones {
        assert_eq!(row.twelfths, cones[&(row.vertex as u64)], "cone {}", row.vertex);
    }
    let r = mixed_remesh(mesh, &p, &MixedOptions::default().with_size(Size::Length(h))).unwrap();
    // n: the triangles' (and top and bottom edges') class; m: the vertical edges'.
    let n = r.classes.steps_of(p.face_edges[2][0].0);
    let m = r.classes.steps_of(p.face_edges[1][1].0);
    let c = count(&r, mesh, &cones);
    eprintln!("obelisk n = {n}, m = {m}: {c:?}, refinements {}, chords {}", r.refinements, r.chords_split);
    assert_eq!(c.quads, 4 * n * m + n * n);
    assert_eq!(c.triangles, 4 * n * n);
    assert_eq!(c.other, 0);
    assert_eq!((c.non_manifold_edges, c.misoriented, c.chi), (0, 0, 2));
    // Off the cones: inside squares (4 quads, valence 4), inside triangles (6 triangles,
    // valence 6), on square–triangle interfaces (2 quads + 3 triangles, valence 5); nothing else.
    for &(q, t, valence) in c.regular.keys() {
        assert!(
            matches!((q, t, valence), (4, 0, 4) | (0, 6, 6) | (2, 3, 5)),
            "a vertex with {q} quads, {t} triangles, valence {valence}"
        );
    }
    // Every kind occurs (n, m ≥ 2): 4(n−1)(m−1) + (n−1)² inside squares, 4 × (n−1)(n−2)/2 inside triangles, 4(n−1) on the interface.
    assert_eq!(
        c.regular.get(&(4, 0, 4)).copied().unwrap_or(0),
        4 * (n - 1) * (m - 1) + (n - 1) * (n - 1) + 4 * (m - 1) + 4 * (n - 1)
    );
    assert_eq!(c.regular.get(&(0, 6, 6)).copied().unwrap_or(0), 4 * (n - 1) * (n - 2) / 2 + 4 * (n - 1));
    assert_eq!(c.regular.get(&(2, 3, 5)).copied().unwrap_or(0), 4 * (n - 1));
    r
}

#[test]
fn obelisk_on_an_icosphere() {
    let sphere = shapes::icosphere(3);
    let r = check_obelisk(&sphere, 2, 0.2);
    assert!(r.metric_residual < 1e-8);
}

#[test]
fn obelisk_on_the_bunny_resumes_blocked_paths() {
    // The bunny with the obelisk along z: a path is blocked by two earlier ones running side by
    // side, the edges between them are split and the search resumes.
    let Some(path) = metrosy_testkit::mesh_file("bunny.obj") else {
        eprintln!("bunny.obj absent: skipped");
        return;
    };
    let mesh = metrosy_mesh::io::load(path).unwrap();
    let r = check_obelisk(&mesh, 2, 0.7);
    assert!(r.blocked_rounds >= 1, "no path was blocked: the test no longer covers resumption");
}

#[test]
fn obelisk_on_a_shared_genus_0_mesh() {
    // bimba_1k: a bust, longest along y; the pyramid on the head, the prism on the bust.
    let Some(path) = metrosy_testkit::mesh_file("bimba_1k.obj") else {
        eprintln!("bimba_1k.obj absent: skipped");
        return;
    };
    let mesh = metrosy_mesh::io::load(path).unwrap();
    let r = check_obelisk(&mesh, 1, 0.045);
    assert!(r.metric_residual < 1e-8);
}

/// The cube's corners (±1, ±1, ±1) as nearest mesh vertices, and its six faces.
fn cube(mesh: &SurfaceMesh) -> (Vec<Vec<u64>>, Vec<u64>) {
    let c: Vec<u64> = [
        (-1., -1., -1.),
        (1., -1., -1.),
        (1., 1., -1.),
        (-1., 1., -1.),
        (-1., -1., 1.),
        (1., -1., 1.),
        (1., 1., 1.),
        (-1., 1., 1.),
    ]
    .iter()
    .map(|&(x, y, z)| nearest(mesh, Vector3::new(x, y, z)))
    .collect();
    let faces = vec![
        vec![c[0], c[3], c[2], c[1]],
        vec![c[4], c[5], c[6], c[7]],
        vec![c[0], c[1], c[5], c[4]],
        vec![c[1], c[2], c[6], c[5]],
        vec![c[2], c[3], c[7], c[6]],
        vec![c[3], c[0], c[4], c[7]],
    ];
    (faces, c)
}

/// Valences (distinct neighbours) by count, from the face list.
fn valences(r: &MixedRemesh) -> BTreeMap<usize, usize> {
    let out = &r.tessellation.mesh;
    let mut nbrs: Vec<HashSet<u32>> = vec![HashSet::new(); out.positions.len()];
    for f in &out.faces {
        for k in 0..f.len() {
            let (a, b) = (f[k], f[(k + 1) % f.len()]);
            nbrs[a as usize].insert(b);
            nbrs[b as usize].insert(a);
        }
    }
    let mut v = BTreeMap::new();
    for n in &nbrs {
        *v.entry(n.len()).or_insert(0) += 1;
    }
    v
}

#[test]
fn a_cube_gives_the_subdivided_cube() {
    let sphere = shapes::icosphere(3);
    let (faces, corners) = cube(&sphere);
    let p = Polyhedron::new(&faces, &sphere).unwrap();
    assert!(p.cones.iter().all(|c| c.twelfths == 3 && c.quads == 3));
    let r = mixed_remesh(&sphere, &p, &MixedOptions::default().with_size(Size::Length(0.2))).unwrap();
    let cones: HashMap<u64, i32> = corners.iter().map(|&v| (v, 3)).collect();
    let c = count(&r, &sphere, &cones);
    assert_eq!((c.triangles, c.other, c.non_manifold_edges, c.misoriented, c.chi), (0, 0, 0, 0, 2));
    // Three classes (the cube's three edge directions), n₁n₂ + n₂n₃ + n₃n₁ quads on each pair of faces.
    let steps = &r.classes.steps;
    assert_eq!(steps.len(), 3);
    assert_eq!(c.quads, 2 * (steps[0] * steps[1] + steps[1] * steps[2] + steps[2] * steps[0]));
    let v = valences(&r);
    assert_eq!(v.get(&3), Some(&8), "{v:?}");
    assert_eq!(v.keys().copied().collect::<Vec<_>>(), vec![3, 4], "{v:?}");
}

#[test]
fn an_octahedron_gives_the_subdivided_octahedron() {
    let sphere = shapes::icosphere(3);
    let ([px, mx, py, my, pz, mz], faces) = octahedron(&sphere);
    let p = Polyhedron::new(&faces, &sphere).unwrap();
    assert!(p.cones.iter().all(|c| c.twelfths == 4));
    let r = mixed_remesh(&sphere, &p, &MixedOptions::default().with_size(Size::Length(0.2))).unwrap();
    let cones: HashMap<u64, i32> = [px, mx, py, my, pz, mz].iter().map(|&v| (v, 4)).collect();
    let c = count(&r, &sphere, &cones);
    let n = r.classes.steps[0];
    assert_eq!(r.classes.steps.len(), 1);
    assert_eq!((c.quads, c.triangles, c.chi, c.non_manifold_edges, c.misoriented), (0, 8 * n * n, 2, 0, 0));
    let v = valences(&r);
    assert_eq!(v.get(&4), Some(&6), "{v:?}");
    assert_eq!(v.keys().copied().collect::<Vec<_>>(), vec![4, 6], "{v:?}");
}

/// A 4 × 3 grid of quads on the built-in torus (its vertex (i, j) is i·24 + j), every cone flat.
fn torus_grid() -> (SurfaceMesh, Vec<Vec<u64>>) {
    let torus = shapes::torus(3.0, 1.0, 48, 24);
    let id = |k: usize, l: usize| ((k % 4) * 12 * 24 + (l % 3) * 8) as u64;
    let mut faces = Vec::new();
    for k in 0..4 {
        for l in 0..3 {
            faces.push(vec![id(k, l), id(k + 1, l), id(k + 1, l + 1), id(k, l + 1)]);
        }
    }
    (torus, faces)
}

#[test]
fn a_genus_1_polyhedron_on_a_torus() {
    let (torus, faces) = torus_grid();
    let p = Polyhedron::new(&faces, &torus).unwrap();
    assert_eq!(p.euler_characteristic, 0);
    assert!(p.cones.iter().all(|c| c.twelfths == 0));
    let r = mixed_remesh(&torus, &p, &MixedOptions::default().with_size(Size::Length(0.5))).unwrap();
    let c = count(&r, &torus, &p.cones.iter().map(|c| (c.vertex as u64, 0)).collect());
    // The u-edges of one column of quads are one class, the v-edges of one ring another: 4 + 3.
    assert_eq!(r.classes.steps.len(), 7, "{:?}", r.classes);
    let expected: usize = p.face_edges.iter().map(|s| r.classes.steps_of(s[0].0) * r.classes.steps_of(s[1].0)).sum();
    assert_eq!((c.quads, c.triangles, c.chi, c.non_manifold_edges), (expected, 0, 0, 0));
    assert_eq!(valences(&r).keys().copied().collect::<Vec<_>>(), vec![4]);
}

#[test]
fn refusals_name_the_face_vertex_or_value() {
    let sphere = shapes::icosphere(2);
    let nv = sphere.num_vertices() as u64;
    let err = |faces: Vec<Vec<u64>>| Polyhedron::new(&faces, &sphere).unwrap_err();
    assert_eq!(err(vec![vec![0, 1, 2, 3, 4]]), PolyhedronError::Sides { face: 0, sides: 5 });
    assert_eq!(
        err(vec![vec![0, 1, nv]]),
        PolyhedronError::VertexOutOfRange { face: 0, vertex: nv, vertices: nv as usize }
    );
    assert_eq!(err(vec![vec![0, 1, 1]]), PolyhedronError::RepeatedVertex { face: 0, vertex: 1 });
    assert_eq!(err(vec![vec![0, 1, 2]]), PolyhedronError::OpenEdge { from: 0, to: 1, face: 0 });
    assert_eq!(
        err(vec![vec![0, 1, 2], vec![0, 1, 3]]),
        PolyhedronError::DirectedEdgeTwice { from: 0, to: 1, first: 0, second: 1 }
    );
    assert_eq!(err(vec![]), PolyhedronError::Empty);
    assert!(matches!(Polyhedron::from_json("{\"face\": []}", &sphere), Err(PolyhedronError::Json(_))));
    // A tetrahedron is fine; two tetrahedra sharing a vertex are pinched there.
    let tet = |a: u64, b: u64, c: u64, d: u64| vec![vec![a, c, b], vec![a, b, d], vec![b, c, d], vec![c, a, d]];
    assert!(Polyhedron::new(&tet(0, 1, 2, 3), &sphere).is_ok());
    let mut two = tet(0, 1, 2, 3);
    two.extend(tet(0, 4, 5, 6));
    assert!(matches!(Polyhedron::new(&two, &sphere), Err(PolyhedronError::Pinched { vertex: 0, cycles: 2 })));
}

#[test]
fn a_polyhedron_of_another_genus_is_refused() {
    let (torus, _) = torus_grid();
    let (faces, _) = cube(&torus);
    assert_eq!(
        Polyhedron::new(&faces, &torus).unwrap_err(),
        PolyhedronError::Genus { polyhedron: 2, genus_p: 0, mesh: 0 }
    );
    let sphere = shapes::icosphere(3);
    let (_, faces) = torus_grid();
    let faces: Vec<Vec<u64>> =
        faces.iter().map(|f| f.iter().map(|v| v % sphere.num_vertices() as u64).collect()).collect();
    assert!(matches!(Polyhedron::new(&faces, &sphere), Err(PolyhedronError::Genus { polyhedron: 0, mesh: 2, .. })));
}

#[test]
fn a_clockwise_polyhedron_is_refused() {
    let sphere = shapes::icosphere(3);
    let (faces, _) = cube(&sphere);
    let reversed: Vec<Vec<u64>> = faces.iter().map(|f| f.iter().rev().copied().collect()).collect();
    let e = Polyhedron::new(&reversed, &sphere).unwrap_err();
    assert_eq!(e, PolyhedronError::Clockwise { reversed: 6, faces: 6, first: 0 });
}

#[test]
fn a_bad_size_is_refused() {
    let sphere = shapes::icosphere(3);
    let (faces, _) = cube(&sphere);
    let p = Polyhedron::new(&faces, &sphere).unwrap();
    let e = mixed_remesh(&sphere, &p, &MixedOptions::default().with_size(Size::Length(-1.0))).unwrap_err();
    assert_eq!(e, PolyhedronError::Size { what: "edge length", value: -1.0 });
    // By face count: near the target.
    let r = mixed_remesh(&sphere, &p, &MixedOptions::default().with_size(Size::Faces(600))).unwrap();
    let f = r.tessellation.mesh.faces.len();
    assert!((400..=800).contains(&f), "{f} faces for 600");
}

#[test]
fn a_polyhedron_of_another_mesh_is_refused() {
    let big = shapes::icosphere(3);
    let small = shapes::icosphere(1);
    let (faces, _) = cube(&big);
    let p = Polyhedron::new(&faces, &big).unwrap();
    let e = mixed_remesh(&small, &p, &MixedOptions::default()).unwrap_err();
    assert!(matches!(e, PolyhedronError::VertexOutOfRange { vertices: 42, .. }), "{e}");
}

/// Valences by count of a polygon mesh's face list.
fn poly_valences(faces: &[Vec<u32>], vertices: usize) -> BTreeMap<usize, usize> {
    let mut nbrs: Vec<HashSet<u32>> = vec![HashSet::new(); vertices];
    for f in faces {
        for k in 0..f.len() {
            let (a, b) = (f[k], f[(k + 1) % f.len()]);
            nbrs[a as usize].insert(b);
            nbrs[b as usize].insert(a);
        }
    }
    let mut v = BTreeMap::new();
    for n in nbrs.iter().filter(|n| !n.is_empty()) {
        *v.entry(n.len()).or_insert(0) += 1;
    }
    v
}

#[test]
fn cube_and_octahedron_match_the_lattice_remeshers_structure() {
    use metrosy_remesh::{Lattice, RemeshOptions, remesh};
    let sphere = shapes::icosphere(3);
    // The cube: the quad remesher with the same 8 cones of π/2 (index 1/4).
    let (faces, corners) = cube(&sphere);
    let ours = mixed_remesh(
        &sphere,
        &Polyhedron::new(&faces, &sphere).unwrap(),
        &MixedOptions::default().with_size(Size::Length(0.2)),
    )
    .unwrap();
    let sings: Vec<_> = corners.iter().map(|&v| (metrosy_mesh::VertexId(v as u32), 1)).collect();
    let (spec, _) = Lattice::Square.spec_from_sings(&sphere, 4, &sings).unwrap();
    let quad =
        remesh(&sphere, &spec, &RemeshOptions::default().with_lattice(Lattice::Square).with_size(Size::Length(0.2)))
            .unwrap();
    let (a, b) = (valences(&ours), poly_valences(&quad.mesh.faces, quad.mesh.positions.len()));
    assert_eq!((a.get(&3), b.get(&3)), (Some(&8), Some(&8)), "{a:?} {b:?}");
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    assert!(quad.mesh.faces.iter().all(|f| f.len() == 4) && ours.tessellation.mesh.faces.iter().all(|f| f.len() == 4));
    // The octahedron: the triangle remesher with 6 cones of 2π/3 (index 2/6).
    let ([px, mx, py, my, pz, mz], faces) = octahedron(&sphere);
    let ours = mixed_remesh(
        &sphere,
        &Polyhedron::new(&faces, &sphere).unwrap(),
        &MixedOptions::default().with_size(Size::Length(0.2)),
    )
    .unwrap();
    let sings: Vec<_> = [px, mx, py, my, pz, mz].iter().map(|&v| (metrosy_mesh::VertexId(v as u32), 2)).collect();
    let (spec, _) = Lattice::Triangular.spec_from_sings(&sphere, 6, &sings).unwrap();
    let tri = remesh(
        &sphere,
        &spec,
        &RemeshOptions::default().with_lattice(Lattice::Triangular).with_size(Size::Length(0.2)),
    )
    .unwrap();
    let (a, b) = (valences(&ours), poly_valences(&tri.mesh.faces, tri.mesh.positions.len()));
    assert_eq!((a.get(&4), b.get(&4)), (Some(&6), Some(&6)), "{a:?} {b:?}");
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    assert!(tri.mesh.faces.iter().all(|f| f.len() == 3) && ours.tessellation.mesh.faces.iter().all(|f| f.len() == 3));
}

/// The angle opposite side `a` of a triangle with sides `a, b, c` (half-angle formula, stable
/// for needles), made here independently of the crate.
fn opposite_angle(a: f64, b: f64, c: f64) -> f64 {
    let s = (a + b + c) / 2.0;
    2.0 * ((s - b) * (s - c)).max(0.0).sqrt().atan2((s * (s - a)).max(0.0).sqrt())
}

/// The smallest angle on either side of any interior vertex of P's edges, measured from the
/// refined mesh's flat lengths: at each vertex the corners of its triangles are summed
/// counter-clockwise from the next path vertex to the previous one (left) and back (right).
/// Also checks that the paths meet only at cones and leave every cone in P's order.
fn straightness(r: &MixedRemesh) -> f64 {
    use metrosy_mesh::VertexId;
    let mesh = r.refinement.mesh.connectivity();
    let len = |a: VertexId, b: VertexId| {
        let h = mesh.outgoing(a).find(|&h| mesh.head(h) == b).expect("consecutive path vertices are joined");
        r.flat[mesh.edge(h)]
    };
    // Neighbours of v counter-clockwise from `from` up to `to`, summing the corners at v.
    let sweep = |v: VertexId, from: VertexId, to: VertexId| {
        let ring: Vec<VertexId> = mesh.outgoing(v).map(|h| mesh.head(h)).collect();
        let k = ring.iter().position(|&w| w == from).unwrap();
        let mut sum = 0.0;
        let mut i = k;
        loop {
            let (a, b) = (ring[i % ring.len()], ring[(i + 1) % ring.len()]);
            sum += opposite_angle(len(a, b), len(v, a), len(v, b));
            i += 1;
            if b == to {
                return sum;
            }
        }
    };
    let mut worst = std::f64::consts::PI;
    let mut owner: HashMap<VertexId, usize> = HashMap::new();
    let cones: HashSet<u32> = r.polyhedron.cones.iter().map(|c| c.vertex).collect();
    for (e, p) in r.paths.iter().enumerate() {
        for w in p.windows(3) {
            let (a, v, b) = (w[0], w[1], w[2]);
            assert!(!cones.contains(&v.0), "path {e} runs through cone {}", v.0);
            assert!(owner.insert(v, e).is_none(), "vertex {} is on two paths", v.0);
            worst = worst.min(sweep(v, b, a)).min(sweep(v, a, b));
        }
    }
    // P's order at every cone: the paths' first steps in the mesh's counter-clockwise ring.
    for (i, c) in r.polyhedron.cones.iter().enumerate() {
        let v = VertexId(c.vertex);
        let mut first: HashMap<VertexId, u32> = HashMap::new();
        for (e, p) in r.paths.iter().enumerate() {
            let pe = r.polyhedron.edges[e];
            if p[0] == v {
                first.insert(p[1], pe.b);
            }
            if p[p.len() - 1] == v {
                first.insert(p[p.len() - 2], pe.a);
            }
        }
        let order: Vec<u32> = mesh.outgoing(v).filter_map(|h| first.get(&mesh.head(h)).copied()).collect();
        let rot = &r.polyhedron.rotation[i];
        let s = order.iter().position(|&x| x == rot[0]).unwrap();
        let turned: Vec<u32> = (0..order.len()).map(|k| order[(s + k) % order.len()]).collect();
        assert_eq!(&turned, rot, "the paths' order at cone {}", c.vertex);
    }
    worst
}

#[test]
fn the_obelisks_edges_are_geodesics_of_the_flat_metric() {
    let Some(path) = metrosy_testkit::mesh_file("bimba_1k.obj") else {
        eprintln!("bimba_1k.obj absent: skipped");
        return;
    };
    let mesh = metrosy_mesh::io::load(path).unwrap();
    let r = check_obelisk(&mesh, 1, 0.045);
    let worst = straightness(&r);
    eprintln!("straightened: smallest side angle π − {:e}", std::f64::consts::PI - worst);
    assert!(worst >= std::f64::consts::PI - 1e-9, "a path bends: π − {:e}", std::f64::consts::PI - worst);
    let s = r.straightening.expect("straightening is on by default");
    assert!(s.length_after < s.length_before);
    // Without it the edge paths bend (so the measurement above can fail).
    let (faces, _) = obelisk(&mesh, 1);
    let p = Polyhedron::new(&faces, &mesh).unwrap();
    let options = MixedOptions::default().with_size(Size::Length(0.045)).with_straighten(false);
    let edge_paths = mixed_remesh(&mesh, &p, &options).unwrap();
    assert!(edge_paths.straightening.is_none());
    assert!(straightness(&edge_paths) < std::f64::consts::PI - 0.1);
}

#[test]
fn straightened_edges_on_the_icosphere() {
    // The icosphere: geodesics through vertices of a symmetric mesh (crossings snap onto them).
    let sphere = shapes::icosphere(3);
    let r = check_obelisk(&sphere, 2, 0.2);
    assert!(straightness(&r) >= std::f64::consts::PI - 1e-9);
    let ([_, _, _, _, _, _], faces) = octahedron(&sphere);
    let p = Polyhedron::new(&faces, &sphere).unwrap();
    let r = mixed_remesh(&sphere, &p, &MixedOptions::default().with_size(Size::Length(0.2))).unwrap();
    assert!(straightness(&r) >= std::f64::consts::PI - 1e-9);
}
