//! The mixed triangle–quad remesh from a user polyhedron (the paper's obelisk, Fig. 1 c–d):
//! counts, angle sums, valences, manifoldness and χ, all made here from the output's face list.

use metrosy_mesh::nalgebra::{Point3, Vector3};
use metrosy_mesh::{SurfaceMesh, shapes};
use metrosy_remesh::Size;
use metrosy_remesh::polyhedron::{MixedOptions, MixedRemesh, Polyhedron, PolyhedronError, mixed_remesh};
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
    let cone_at: HashMap<[u64; 3], i32> = cones
        .iter()
        .map(|(&v, &k)| (key(mesh.position(metrosy_mesh::VertexId(v as u32))), k))
        .collect();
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
    for (&(q, t, valence), _) in &c.regular {
        assert!(matches!((q, t, valence), (4, 0, 4) | (0, 6, 6) | (2, 3, 5)), "a vertex with {q} quads, {t} triangles, valence {valence}");
    }
    // Every kind occurs (n, m ≥ 2): 4(n−1)(m−1) + (n−1)² inside squares, 4 × (n−1)(n−2)/2 inside triangles, 4(n−1) on the interface.
    assert_eq!(c.regular.get(&(4, 0, 4)).copied().unwrap_or(0), 4 * (n - 1) * (m - 1) + (n - 1) * (n - 1) + 4 * (m - 1) + 4 * (n - 1));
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
