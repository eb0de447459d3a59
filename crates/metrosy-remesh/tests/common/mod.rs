//! Shapes and specs shared by the remesh tests.
#![allow(dead_code)]

use metrosy_mesh::nalgebra::{Point3, Vector3};
use metrosy_mesh::{FaceId, SurfaceMesh, VertexId, intrinsic, shapes};
use metrosy_remesh::cut::Cut;
use metrosy_remesh::layout::{LayoutOptions, SeamlessLayout};
use metrosy_remesh::{FlatTriangulation, Lattice};
use metrosy_testkit::Rng;
use std::f64::consts::TAU;

/// The vertex of `mesh` nearest to each direction (on a unit sphere centred at the origin).
pub(crate) fn nearest_vertices(mesh: &SurfaceMesh, dirs: &[Vector3<f64>]) -> Vec<VertexId> {
    dirs.iter()
        .map(|d| {
            let d = d.normalize();
            mesh.vertices()
                .max_by(|&a, &b| mesh.position(a).coords.dot(&d).total_cmp(&mesh.position(b).coords.dot(&d)))
                .expect("vertices")
        })
        .collect()
}

/// The icosphere and its vertices nearest to a cube's corners.
pub(crate) fn cube_cones(level: u32) -> (SurfaceMesh, Vec<VertexId>) {
    let m = shapes::icosphere(level);
    let mut dirs = Vec::new();
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                dirs.push(Vector3::new(sx, sy, sz));
            }
        }
    }
    let v = nearest_vertices(&m, &dirs);
    (m, v)
}

/// The icosphere and its vertices nearest to an octahedron's corners.
pub(crate) fn octahedron_cones(level: u32) -> (SurfaceMesh, Vec<VertexId>) {
    let m = shapes::icosphere(level);
    let dirs: Vec<_> = (0..3)
        .flat_map(|i| {
            [-1.0, 1.0].map(|s| {
                let mut d = Vector3::zeros();
                d[i] = s;
                d
            })
        })
        .collect();
    let v = nearest_vertices(&m, &dirs);
    (m, v)
}

/// The icosphere and its 12 vertices of valence 5 (the icosahedron's).
pub(crate) fn icosahedron_cones(level: u32) -> (SurfaceMesh, Vec<VertexId>) {
    let m = shapes::icosphere(level);
    let v: Vec<_> = m.vertices().filter(|&v| m.valence(v) == 5).collect();
    (m, v)
}

/// Distance of `x` from `(2π/n)Z`.
pub(crate) fn lattice_distance(x: f64, n: u32) -> f64 {
    let step = TAU / f64::from(n);
    (x - step * (x / step).round()).abs()
}

/// `count` distinct random vertices with curvatures `k_i · π/2` adding up to `2πχ`: random
/// `k_i ∈ {−1, 1}`, then lowered (to −2 at most) or raised (to 1 at most) in turn until the sum
/// is right; zeros dropped. `count` must be at least `−2χ` for the sum to be reachable.
pub(crate) fn random_cones(mesh: &SurfaceMesh, rng: &mut Rng, count: usize) -> Vec<(VertexId, i32)> {
    let total = 4 * mesh.euler_characteristic() as i32; // Σ k in units of π/2
    assert!(2 * count as i32 >= -total, "{count} cones cannot reach {total}");
    let order = rng.permutation(mesh.num_vertices());
    let mut ks: Vec<i32> = (0..count).map(|_| if rng.below(2) == 0 { 1 } else { -1 }).collect();
    let mut sum: i32 = ks.iter().sum();
    let mut i = 0;
    while sum != total {
        let k = &mut ks[i % count];
        if sum < total && *k < 1 {
            *k += 1;
            sum += 1;
        } else if sum > total && *k > -2 {
            *k -= 1;
            sum -= 1;
        }
        i += 1;
    }
    order.into_iter().take(count).map(VertexId::new).zip(ks).filter(|c| c.1 != 0).collect()
}

/// The seamless layout of the flat cone metric with `cones` (index k/order) on the input
/// triangulation, rooted at face 0, the cone vertices, and the lattice spacing H that gives about
/// `faces` output faces (unit cell area 1 for squares, √3/4 per triangle).
pub(crate) fn layout_for(
    mesh: &SurfaceMesh,
    lattice: Lattice,
    cones: &[(VertexId, i32)],
    faces: f64,
) -> (SeamlessLayout, Vec<VertexId>, f64) {
    let (spec, _) = lattice.spec_from_sings(mesh, lattice.order(), cones).unwrap();
    let flat = FlatTriangulation::on_input(mesh, &spec, 1e-9).unwrap();
    let vs: Vec<_> = cones.iter().map(|c| c.0).collect();
    let cut = Cut::new(&flat.connectivity, &flat.lengths, &vs).unwrap();
    let layout = SeamlessLayout::new(&flat, cut, lattice, FaceId(0), &LayoutOptions::default()).unwrap();
    let area: f64 = intrinsic::face_areas(mesh, &flat.lengths).unwrap().as_slice().iter().sum();
    let cell = match lattice {
        Lattice::Square => 1.0,
        Lattice::Triangular => 3f64.sqrt() / 4.0,
    };
    (layout, vs, (area / (faces * cell)).sqrt())
}

/// Counts of a polygon face list, made from the faces alone: whether every edge is used by
/// exactly two faces once each way, V − E + F over the vertices used, and each vertex's number
/// of distinct neighbours.
pub(crate) struct FaceCounts {
    pub(crate) manifold: bool,
    pub(crate) euler: i64,
    pub(crate) valence: std::collections::HashMap<u32, usize>,
}

pub(crate) fn face_counts(faces: &[Vec<u32>]) -> FaceCounts {
    use std::collections::{BTreeSet, HashMap};
    let mut uses: HashMap<(u32, u32), usize> = HashMap::new();
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    let mut manifold = true;
    for f in faces {
        for i in 0..f.len() {
            let (a, b) = (f[i], f[(i + 1) % f.len()]);
            manifold &= a != b;
            *uses.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            *directed.entry((a, b)).or_insert(0) += 1;
        }
    }
    manifold &= uses.values().all(|&u| u == 2) && directed.values().all(|&u| u == 1);
    let mut nbrs: HashMap<u32, BTreeSet<u32>> = HashMap::new();
    for &(a, b) in uses.keys() {
        nbrs.entry(a).or_default().insert(b);
        nbrs.entry(b).or_default().insert(a);
    }
    let euler = nbrs.len() as i64 - uses.len() as i64 + faces.len() as i64;
    FaceCounts { manifold, euler, valence: nbrs.into_iter().map(|(v, n)| (v, n.len())).collect() }
}

/// A spec file's singularities `(vertex, index numerator)` over `n`.
pub(crate) fn read_sings(path: &std::path::Path) -> (u32, Vec<(VertexId, i32)>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
    let head: Vec<u32> = lines.next().unwrap().split_whitespace().map(|x| x.parse().unwrap()).collect();
    let sings = lines
        .map(|l| {
            let w: Vec<i64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            (VertexId(w[0] as u32), w[1] as i32)
        })
        .collect();
    (head[0], sings)
}

/// A mesh, a cone spec on it and the spec's singularities `(vertex, k)`.
pub(crate) type SpecFixture = (SurfaceMesh, metrosy_metric::ConeSpec, Vec<(VertexId, i32)>);

/// amphora with the peers' minimal spec (8 cones of −π/2) as a quad spec, or `None` (saying so)
/// when the shared files are absent.
pub(crate) fn amphora_peers() -> Option<SpecFixture> {
    let (Some(path), Some(spec_path)) =
        (metrosy_testkit::mesh_file("amphora.obj"), metrosy_testkit::shared_file("peers/amphora.sings"))
    else {
        println!("amphora: mesh or peers spec absent, skipped");
        return None;
    };
    let mesh = metrosy_mesh::io::load(path).unwrap();
    let (n, sings) = read_sings(&spec_path);
    assert_eq!((n, sings.len()), (4, 8));
    let (spec, _) = Lattice::Square.spec_from_sings(&mesh, n, &sings).unwrap();
    Some((mesh, spec, sings))
}

/// Distance from `p` to triangle `t`: to its plane when the projection falls inside (barycentric
/// coordinates by the normal equations), else to the nearest of its three sides.
pub(crate) fn point_triangle_distance(p: &Point3<f64>, t: &[Point3<f64>; 3]) -> f64 {
    let (e1, e2, d) = (t[1] - t[0], t[2] - t[0], p - t[0]);
    let (a, b, c) = (e1.dot(&e1), e1.dot(&e2), e2.dot(&e2));
    let det = a * c - b * b;
    if det > 0.0 {
        let (r, s) = (e1.dot(&d), e2.dot(&d));
        let (x, y) = ((c * r - b * s) / det, (a * s - b * r) / det);
        if x >= 0.0 && y >= 0.0 && x + y <= 1.0 {
            return (d - e1 * x - e2 * y).norm();
        }
    }
    let segment = |u: &Point3<f64>, v: &Point3<f64>| {
        let e = v - u;
        let s = if e.norm_squared() > 0.0 { ((p - u).dot(&e) / e.norm_squared()).clamp(0.0, 1.0) } else { 0.0 };
        (p - (u + e * s)).norm()
    };
    segment(&t[0], &t[1]).min(segment(&t[1], &t[2])).min(segment(&t[2], &t[0]))
}
