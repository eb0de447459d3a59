//! Meshes made in code: for tests, examples, benchmarks and the default demo.

use crate::mesh::SurfaceMesh;
use nalgebra::{Point3, Vector3};
use std::collections::HashMap;
use std::f64::consts::TAU;

fn assemble(positions: Vec<Point3<f64>>, triangles: Vec<[u32; 3]>) -> SurfaceMesh {
    SurfaceMesh::new(positions, triangles).expect("built-in shapes are manifold by construction")
}

/// The quads `(i, j)`–`(i+1, j+1)` of an `ni × nj` grid of vertex ids, each split along its
/// `(i, j)`–`(i+1, j+1)` diagonal, counter-clockwise when i and j run like x and y.
fn split_quads(ni: usize, nj: usize, id: impl Fn(usize, usize) -> u32) -> Vec<[u32; 3]> {
    let mut tris = Vec::with_capacity(2 * ni * nj);
    for i in 0..ni {
        for j in 0..nj {
            tris.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            tris.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    tris
}

/// 1-to-4 midpoint subdivision: every face is split into four, one new vertex per edge at its
/// midpoint (vertex `V + e` for edge `e`). Keeps the topology; used to make large benchmark
/// meshes from small ones.
pub fn subdivide(mesh: &SurfaceMesh) -> SurfaceMesh {
    let nv = mesh.num_vertices() as u32;
    let mut positions = mesh.positions().as_slice().to_vec();
    positions.extend(mesh.edges().map(|e| {
        let [a, b] = mesh.edge_vertices(e);
        nalgebra::center(mesh.position(a), mesh.position(b))
    }));
    let mut tris = Vec::with_capacity(4 * mesh.num_faces());
    for f in mesh.faces() {
        let [a, b, c] = mesh.face_vertices(f).map(|v| v.0);
        let [ab, bc, ca] = mesh.face_edges(f).map(|e| nv + e.0);
        tris.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
    }
    assemble(positions, tris)
}

/// A unit sphere: the icosahedron, subdivided `level` times with new vertices projected to
/// the sphere (`20 · 4^level` faces).
pub fn icosphere(level: u32) -> SurfaceMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let raw = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    let positions = raw.iter().map(|p| Point3::from(Vector3::from(*p).normalize())).collect();
    let tris = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    let mut mesh = assemble(positions, tris);
    for _ in 0..level {
        let fine = subdivide(&mesh);
        let projected = fine.positions().map(|p| Point3::from(p.coords.normalize()));
        mesh = fine.with_positions(projected).expect("unit vectors are finite");
    }
    mesh
}

/// A torus of revolution about the z axis with radii `major > minor > 0`, `n_major × n_minor`
/// quads split into triangles (at least 3 × 3).
pub fn torus(major: f64, minor: f64, n_major: usize, n_minor: usize) -> SurfaceMesh {
    let (nu, nv) = (n_major.max(3), n_minor.max(3));
    let mut positions = Vec::with_capacity(nu * nv);
    for i in 0..nu {
        let u = TAU * i as f64 / nu as f64;
        for j in 0..nv {
            let v = TAU * j as f64 / nv as f64;
            let r = major + minor * v.cos();
            positions.push(Point3::new(r * u.cos(), r * u.sin(), minor * v.sin()));
        }
    }
    let id = |i: usize, j: usize| ((i % nu) * nv + j % nv) as u32;
    assemble(positions, split_quads(nu, nv, id))
}

/// The unit square in the xy plane as a `k × k` grid of quads split along one diagonal (at
/// least 1 × 1): a disk whose boundary has four right-angle corners. Vertex `(i, j)` at
/// `(i/k, j/k, 0)` has index `i (k + 1) + j`. The same as [`rectangle`]`(k, k)`.
pub fn grid(k: usize) -> SurfaceMesh {
    rectangle(k, k)
}

/// [`grid`]`(k)` lifted by a bump `z = h · sin(πx) · sin(πy)`: a curved disk whose boundary still
/// has four right-angle corners and lies in the plane (the bump vanishes on it) — for boundary
/// alignment with curvature inside. Vertex indices as in [`grid`].
///
/// ```
/// let plate = metrosy_mesh::shapes::bumpy_square(4, 0.3);
/// let centre = plate.position(metrosy_mesh::VertexId(2 * 5 + 2)); // (i, j) = (2, 2)
/// assert!((centre.z - 0.3).abs() < 1e-12);
/// assert_eq!(plate.num_boundary_loops(), 1);
/// ```
pub fn bumpy_square(k: usize, h: f64) -> SurfaceMesh {
    let flat = grid(k);
    let pi = std::f64::consts::PI;
    let lifted = flat.positions().map(|p| Point3::new(p.x, p.y, h * (pi * p.x).sin() * (pi * p.y).sin()));
    flat.with_positions(lifted).expect("a finite lift of finite points is finite")
}

/// The unit square in the xy plane as an `nx × ny` grid of quads (at least 1 × 1) split along
/// one diagonal, like [`grid`]: vertex `(i, j)` at `(i/nx, j/ny, 0)` has index `i (ny + 1) + j`.
/// Lifted by [`SurfaceMesh::with_positions`], it gives any height field over the square.
///
/// ```
/// let strip = metrosy_mesh::shapes::rectangle(3, 1);
/// assert_eq!((strip.num_vertices(), strip.num_faces()), (8, 6));
/// assert_eq!((strip.euler_characteristic(), strip.num_boundary_loops()), (1, 1));
/// let p = strip.position(metrosy_mesh::VertexId(2 * 2 + 1)); // (i, j) = (2, 1)
/// assert_eq!([p.x, p.y, p.z], [2.0 / 3.0, 1.0, 0.0]);
/// ```
pub fn rectangle(nx: usize, ny: usize) -> SurfaceMesh {
    let (nx, ny) = (nx.max(1), ny.max(1));
    let id = |i: usize, j: usize| (i * (ny + 1) + j) as u32;
    let mut positions = Vec::with_capacity((nx + 1) * (ny + 1));
    for i in 0..=nx {
        for j in 0..=ny {
            positions.push(Point3::new(i as f64 / nx as f64, j as f64 / ny as f64, 0.0));
        }
    }
    assemble(positions, split_quads(nx, ny, id))
}

/// A square plate with `holes × holes` square holes, gently waved (`z = 0.04 sin 2πx sin 2πy`)
/// so that its vertices have curvature: the unit square as a grid of `resolution · (2·holes + 1)`
/// cells per side, split along one diagonal, each hole `resolution` cells wide with `resolution`
/// cells between holes and around them. Many boundary loops, as scans and CAD meshes have
/// (`holes ≥ 1`, `resolution ≥ 1`; χ = 1 − holes²).
pub fn perforated_plane(holes: usize, resolution: usize) -> SurfaceMesh {
    let (h, r) = (holes.max(1), resolution.max(1));
    let k = r * (2 * h + 1);
    let in_hole = |c: usize| c >= r && (c - r) % (2 * r) < r && (c - r) / (2 * r) < h;
    let mut used = vec![u32::MAX; (k + 1) * (k + 1)];
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    for i in 0..k {
        for j in 0..k {
            if in_hole(i) && in_hole(j) {
                continue;
            }
            let mut id = |a: usize, b: usize| {
                let slot = &mut used[a * (k + 1) + b];
                if *slot == u32::MAX {
                    *slot = positions.len() as u32;
                    let (x, y) = (a as f64 / k as f64, b as f64 / k as f64);
                    let z = 0.04 * (TAU * x).sin() * (TAU * y).sin();
                    positions.push(Point3::new(x, y, z));
                }
                *slot
            };
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    assemble(positions, triangles)
}

/// A flat ring between radii `inner < outer` about the origin of the xy plane, `n_around × n_across`
/// quads split into triangles (at least 3 × 1): an annulus, two boundary circles.
pub fn annulus(inner: f64, outer: f64, n_around: usize, n_across: usize) -> SurfaceMesh {
    let (nu, nv) = (n_around.max(3), n_across.max(1));
    let id = |i: usize, j: usize| (j * nu + i % nu) as u32;
    let mut positions = Vec::with_capacity(nu * (nv + 1));
    for j in 0..=nv {
        let r = inner + (outer - inner) * j as f64 / nv as f64;
        for i in 0..nu {
            let a = TAU * i as f64 / nu as f64;
            positions.push(Point3::new(r * a.cos(), r * a.sin(), 0.0));
        }
    }
    assemble(positions, split_quads(nu, nv, id))
}

/// A closed surface of genus `genus` (≥ 1): the boundary of a slab with `genus` square holes in
/// a row, `resolution` grid cells per unit, smoothed so that its corners are round. Its
/// triangles are close to right isosceles, so every metric on it is well conditioned.
pub fn genus_surface(genus: usize, resolution: usize) -> SurfaceMesh {
    let g = genus.max(1);
    let r = resolution.max(1);
    let (nx, ny, nz) = ((2 * g + 1) * r, 3 * r, r);
    let filled = |x: i64, y: i64, z: i64| {
        if x < 0 || y < 0 || z < 0 || x >= nx as i64 || y >= ny as i64 || z >= nz as i64 {
            return false;
        }
        let (cx, cy) = (x as usize / r, y as usize / r);
        !(cy == 1 && cx % 2 == 1)
    };
    let mut index: HashMap<[i64; 3], u32> = HashMap::new();
    let mut positions = Vec::new();
    let mut vertex = |p: [i64; 3]| {
        *index.entry(p).or_insert_with(|| {
            positions.push(Point3::new(p[0] as f64, p[1] as f64, p[2] as f64) / r as f64);
            (positions.len() - 1) as u32
        })
    };
    let mut tris = Vec::new();
    for x in 0..nx as i64 {
        for y in 0..ny as i64 {
            for z in 0..nz as i64 {
                if !filled(x, y, z) {
                    continue;
                }
                for axis in 0..3 {
                    for dir in [1i64, -1] {
                        let mut n = [x, y, z];
                        n[axis] += dir;
                        if filled(n[0], n[1], n[2]) {
                            continue;
                        }
                        let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
                        let mut base = [x, y, z];
                        if dir > 0 {
                            base[axis] += 1;
                        }
                        let mut c = [base; 4];
                        c[1][u] += 1;
                        c[2][u] += 1;
                        c[2][w] += 1;
                        c[3][w] += 1;
                        if dir < 0 {
                            c.swap(1, 3);
                        }
                        let q = c.map(&mut vertex);
                        // Alternate the diagonal so that the triangulation has no preferred direction.
                        if (x + y + z) % 2 == 0 {
                            tris.extend([[q[0], q[1], q[2]], [q[0], q[2], q[3]]]);
                        } else {
                            tris.extend([[q[0], q[1], q[3]], [q[1], q[2], q[3]]]);
                        }
                    }
                }
            }
        }
    }
    let mesh = assemble(positions, tris);
    smooth(&mesh, 12 * r)
}

/// Taubin λ|μ smoothing (shrink-free), `steps` pairs of passes.
fn smooth(mesh: &SurfaceMesh, steps: usize) -> SurfaceMesh {
    let mut p: Vec<Vector3<f64>> = mesh.positions().as_slice().iter().map(|p| p.coords).collect();
    for step in 0..2 * steps {
        let factor = if step % 2 == 0 { 0.5 } else { -0.53 };
        let next: Vec<Vector3<f64>> = mesh
            .vertices()
            .map(|v| {
                let (mut sum, mut n) = (Vector3::zeros(), 0.0);
                for w in mesh.vertex_neighbors(v) {
                    sum += p[w.index()];
                    n += 1.0;
                }
                if n == 0.0 { p[v.index()] } else { p[v.index()] + factor * (sum / n - p[v.index()]) }
            })
            .collect();
        p = next;
    }
    mesh.with_positions(p.into_iter().map(Point3::from).collect()).expect("averages of finite points are finite")
}
