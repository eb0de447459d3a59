//! Meshes and checks shared by the property tests.
#![allow(dead_code)]

use metrosy_holonomy::DualLoop;
use metrosy_mesh::nalgebra::{self, Point3, Vector2};
use metrosy_mesh::{EdgeData, EdgeId, FaceId, HalfedgeMesh, SurfaceMesh, VertexData, VertexId, shapes};
pub(crate) use metrosy_testkit::Rng;
use std::collections::VecDeque;

/// A planar grid `n × m` over the unit square, lifted by a smooth bump: a disk (one boundary loop).
pub(crate) fn bumpy_disk(n: usize, m: usize) -> SurfaceMesh {
    let flat = shapes::rectangle(n, m);
    let lifted = flat.positions().map(|p| Point3::new(p.x, p.y, 0.3 * (3.0 * p.x).sin() * (2.0 * p.y).cos()));
    flat.with_positions(lifted).unwrap()
}

/// An open cylinder (two boundary loops), `n` around and `m` along: the flat annulus
/// `1 ≤ r ≤ 3` rolled up, radius `r` becoming height `z = r − 1` on a flaring tube.
pub(crate) fn cylinder(n: usize, m: usize) -> SurfaceMesh {
    let ring = shapes::annulus(1.0, 3.0, n, m);
    let rolled = ring.positions().map(|p| {
        let (z, a) = (p.coords.xy().norm() - 1.0, p.y.atan2(p.x));
        let r = 1.0 + 0.2 * z * z;
        Point3::new(r * a.cos(), r * a.sin(), z)
    });
    ring.with_positions(rolled).unwrap()
}

/// A genus-1 surface with one hole: a torus with a few faces removed around one vertex.
pub(crate) fn holed_torus() -> SurfaceMesh {
    let t = shapes::torus(3.0, 1.0, 12, 8);
    let drop: Vec<FaceId> = t.vertex_faces(VertexId(0)).collect();
    let tris: Vec<[u32; 3]> =
        t.faces().filter(|f| !drop.contains(f)).map(|f| t.face_vertices(f).map(|v| v.0)).collect();
    SurfaceMesh::new(t.positions().as_slice().to_vec(), tris).unwrap()
}

/// One of a few shapes: sphere, torus, genus 2, disk, cylinder, holed torus.
pub(crate) fn shape(which: usize) -> SurfaceMesh {
    match which % 6 {
        0 => shapes::icosphere(1),
        1 => shapes::torus(3.0, 1.0, 10, 7),
        2 => shapes::genus_surface(2, 1),
        3 => bumpy_disk(6, 5),
        4 => cylinder(9, 4),
        _ => holed_torus(),
    }
}

/// `mesh` with its vertices jittered (relative to the shortest edge), vertex ids permuted and
/// every face's corners rotated (which moves face frames), all driven by `seed`.
pub(crate) fn scramble(mesh: &SurfaceMesh, seed: u64, jitter: f64) -> SurfaceMesh {
    let mut rng = Rng::new(seed);
    let h = mesh.edge_lengths().as_slice().iter().cloned().fold(f64::INFINITY, f64::min);
    let perm = rng.permutation(mesh.num_vertices());
    let mut p = vec![Point3::origin(); mesh.num_vertices()];
    for v in mesh.vertices() {
        let q = mesh.position(v);
        let d = nalgebra::Vector3::new(rng.signed(), rng.signed(), rng.signed()) * jitter * h;
        p[perm[v.index()]] = q + d;
    }
    let face_perm = rng.permutation(mesh.num_faces());
    let mut tris = vec![[0u32; 3]; mesh.num_faces()];
    for f in mesh.faces() {
        let c = mesh.face_vertices(f).map(|v| perm[v.index()] as u32);
        let r = rng.below(3);
        tris[face_perm[f.index()]] = [c[r], c[(r + 1) % 3], c[(r + 2) % 3]];
    }
    SurfaceMesh::new(p, tris).unwrap()
}

/// A flat torus: the connectivity of `shapes::torus(…, nu, nv)` with lengths from the planar
/// periodic layout `P(i, j) = i·u + j·w + jitter(i, j)`, whose periods are `nu·u` and `nv·w`.
/// Returns the mesh, the lengths and the planar position of every vertex (in the fundamental
/// domain).
pub(crate) fn flat_torus(
    nu: usize,
    nv: usize,
    u: Vector2<f64>,
    w: Vector2<f64>,
    jitter: f64,
    seed: u64,
) -> (SurfaceMesh, EdgeData<f64>, VertexData<Vector2<f64>>) {
    let mesh = shapes::torus(3.0, 1.0, nu, nv);
    let mut rng = Rng::new(seed);
    let planar: VertexData<Vector2<f64>> = (0..nu * nv)
        .map(|k| {
            let (i, j) = (k / nv, k % nv);
            u * i as f64 + w * j as f64 + Vector2::new(rng.signed(), rng.signed()) * jitter
        })
        .collect();
    let lengths = mesh
        .edges()
        .map(|e| {
            let [a, b] = mesh.edge_vertices(e);
            (unwrapped(&planar, a, b, nu, nv, u, w) - planar[a]).norm()
        })
        .collect();
    (mesh, lengths, planar)
}

/// The planar position of `b` nearest to `a` among its periodic copies.
pub(crate) fn unwrapped(
    planar: &VertexData<Vector2<f64>>,
    a: VertexId,
    b: VertexId,
    nu: usize,
    nv: usize,
    u: Vector2<f64>,
    w: Vector2<f64>,
) -> Vector2<f64> {
    let (pu, pw) = (u * nu as f64, w * nv as f64);
    let mut best = planar[b];
    for di in -1..=1 {
        for dj in -1..=1 {
            let c = planar[b] + pu * di as f64 + pw * dj as f64;
            if (c - planar[a]).norm() < (best - planar[a]).norm() {
                best = c;
            }
        }
    }
    best
}

/// A polycube surface: the boundary of the unit voxels for which `filled` holds in an
/// `nx × ny × nz` box, each voxel face split into `r × r` squares. Its metric is flat with cones
/// at the corners (curvature in (π/2)Z).
pub(crate) fn polycube(nx: i64, ny: i64, nz: i64, r: i64, filled: impl Fn(i64, i64, i64) -> bool) -> SurfaceMesh {
    let inside = |x: i64, y: i64, z: i64| x >= 0 && y >= 0 && z >= 0 && x < nx && y < ny && z < nz && filled(x, y, z);
    let mut index = std::collections::HashMap::new();
    let mut p = Vec::new();
    let mut vertex = |q: [i64; 3]| {
        *index.entry(q).or_insert_with(|| {
            p.push(Point3::new(q[0] as f64, q[1] as f64, q[2] as f64) / r as f64);
            (p.len() - 1) as u32
        })
    };
    let mut t = Vec::new();
    for x in 0..nx {
        for y in 0..ny {
            for z in 0..nz {
                if !inside(x, y, z) {
                    continue;
                }
                for axis in 0..3 {
                    for dir in [1i64, -1] {
                        let mut n = [x, y, z];
                        n[axis] += dir;
                        if inside(n[0], n[1], n[2]) {
                            continue;
                        }
                        let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
                        let mut base = [x * r, y * r, z * r];
                        if dir > 0 {
                            base[axis] += r;
                        }
                        for i in 0..r {
                            for j in 0..r {
                                let mut c = [base; 4];
                                c[0][a] += i;
                                c[0][b] += j;
                                c[1] = c[0];
                                c[1][a] += 1;
                                c[2] = c[1];
                                c[2][b] += 1;
                                c[3] = c[0];
                                c[3][b] += 1;
                                if dir < 0 {
                                    c.swap(1, 3);
                                }
                                let q = c.map(&mut vertex);
                                t.push([q[0], q[1], q[2]]);
                                t.push([q[0], q[2], q[3]]);
                            }
                        }
                    }
                }
            }
        }
    }
    SurfaceMesh::new(p, t).unwrap()
}

/// The square ring of 8 voxels around a hole: a genus-1 polycube.
pub(crate) fn polycube_ring(r: i64) -> SurfaceMesh {
    polycube(3, 3, 1, r, |x, y, _| !(x == 1 && y == 1))
}

/// Rank over Z/2 of the homology classes of dual loops, computed independently of the library.
///
/// A dual loop, read as the set of primal edges it crosses an odd number of times, is a primal
/// 1-cocycle vanishing on the boundary: a class of H¹(S, ∂S) (the coboundaries are the stars of
/// interior vertices), which is H₁(S) by Lefschetz duality. Evaluation pairs H¹(S, ∂S) perfectly
/// with H₁(S, ∂S), so the rank of the loops is the rank of their values on relative cycles
/// spanning H₁(S, ∂S): cycles of the primal graph with all boundary vertices merged into one
/// point. Tree-cotree on that graph (BFS trees, unlike the library's) gives a spanning set of
/// 2g + b − 1 of them (2g when closed).
pub(crate) fn z2_rank(mesh: &HalfedgeMesh, loops: &[&DualLoop]) -> usize {
    let cycles = relative_cycles(mesh);
    let rows: Vec<Vec<bool>> = loops
        .iter()
        .map(|l| {
            let mut parity = vec![false; mesh.num_edges()];
            for &h in l.halfedges() {
                parity[mesh.edge(h).index()] ^= true;
            }
            cycles.iter().map(|z| z.iter().filter(|e| parity[e.index()]).count() % 2 == 1).collect()
        })
        .collect();
    rank_z2(rows)
}

/// Fundamental cycles, in the primal graph of interior edges with the boundary merged into one
/// vertex, of the edges in neither a BFS vertex tree nor a BFS face tree on the rest.
pub(crate) fn relative_cycles(mesh: &HalfedgeMesh) -> Vec<Vec<EdgeId>> {
    let nv = mesh.num_vertices();
    let comps = mesh.components();
    let nc = comps.components.len();
    // One merged boundary point per component.
    let node = |v: VertexId| {
        if mesh.is_boundary_vertex(v) {
            nv + comps.face_component[mesh.vertex_faces(v).next().unwrap()] as usize
        } else {
            v.index()
        }
    };
    let mut adjacency = vec![Vec::new(); nv + nc];
    for e in mesh.edges().filter(|&e| !mesh.is_boundary_edge(e)) {
        let [a, b] = mesh.edge_vertices(e);
        adjacency[node(a)].push((e, node(b)));
        adjacency[node(b)].push((e, node(a)));
    }
    let mut parent = vec![None::<(EdgeId, usize)>; nv + nc];
    let mut depth = vec![usize::MAX; nv + nc];
    let mut in_tree = vec![false; mesh.num_edges()];
    let mut queue = VecDeque::new();
    for root in (0..nv + nc).rev() {
        if depth[root] != usize::MAX || adjacency[root].is_empty() {
            continue;
        }
        depth[root] = 0;
        queue.push_back(root);
        while let Some(x) = queue.pop_front() {
            for &(e, y) in &adjacency[x] {
                if depth[y] == usize::MAX {
                    depth[y] = depth[x] + 1;
                    parent[y] = Some((e, x));
                    in_tree[e.index()] = true;
                    queue.push_back(y);
                }
            }
        }
    }
    let mut seen = vec![false; mesh.num_faces()];
    let mut cotree = vec![false; mesh.num_edges()];
    let mut fq = VecDeque::new();
    for root in mesh.faces() {
        if seen[root.index()] {
            continue;
        }
        seen[root.index()] = true;
        fq.push_back(root);
        while let Some(f) = fq.pop_front() {
            for h in mesh.face_halfedges(f) {
                let e = mesh.edge(h);
                if in_tree[e.index()] {
                    continue;
                }
                if let Some(g) = mesh.opposite_face(h)
                    && !seen[g.index()]
                {
                    seen[g.index()] = true;
                    cotree[e.index()] = true;
                    fq.push_back(g);
                }
            }
        }
    }
    mesh.edges()
        .filter(|&e| !mesh.is_boundary_edge(e) && !in_tree[e.index()] && !cotree[e.index()])
        .map(|e| {
            let [a, b] = mesh.edge_vertices(e);
            let (mut a, mut b) = (node(a), node(b));
            let mut cycle = vec![e];
            while a != b {
                let x = if depth[a] >= depth[b] { &mut a } else { &mut b };
                let (p, up) = parent[*x].unwrap();
                cycle.push(p);
                *x = up;
            }
            cycle
        })
        .collect()
}

/// Rank over Z/2 by Gaussian elimination.
pub(crate) fn rank_z2(mut rows: Vec<Vec<bool>>) -> usize {
    let cols = rows.first().map_or(0, |r| r.len());
    let mut rank = 0;
    for c in 0..cols {
        let Some(p) = (rank..rows.len()).find(|&i| rows[i][c]) else { continue };
        rows.swap(rank, p);
        let pivot = rows[rank].clone();
        for (i, row) in rows.iter_mut().enumerate() {
            if i != rank && row[c] {
                for (x, y) in row.iter_mut().zip(&pivot) {
                    *x ^= *y;
                }
            }
        }
        rank += 1;
    }
    rank
}

/// The loop obtained from `l` by replacing crossing `i`, whose head `v` must be an interior
/// vertex, by the way round `v` on the other side (a homotopy across `v`).
pub(crate) fn reroute_across_vertex(mesh: &HalfedgeMesh, l: &DualLoop, i: usize) -> Option<DualLoop> {
    let hs = l.halfedges();
    let h = hs[i];
    let v = mesh.head(h);
    if !mesh.is_interior_vertex(v) {
        return None;
    }
    let ring: Vec<_> = mesh.incoming(v).collect();
    let k = ring.iter().position(|&g| g == h)?;
    let d = ring.len();
    // Clockwise the other way: twin(g_{k−1}), twin(g_{k−2}), …, twin(g_{k+1}).
    let detour: Vec<_> = (1..d).map(|s| mesh.twin(ring[(k + d - s) % d])).collect();
    let mut out = hs[..i].to_vec();
    out.extend(detour);
    out.extend_from_slice(&hs[i + 1..]);
    DualLoop::new(mesh, out).ok()
}

/// The loop obtained from `l` by a detour into the face across edge `j` of `face(h_{i+1})` and
/// straight back (a homotopy across an edge into a face).
pub(crate) fn with_spike(mesh: &HalfedgeMesh, l: &DualLoop, i: usize, j: usize) -> Option<DualLoop> {
    let hs = l.halfedges();
    let f = mesh.face(hs[(i + 1) % hs.len()])?;
    let s = mesh.face_halfedges(f)[j % 3];
    mesh.opposite_face(s)?;
    let mut out = hs[..=i].to_vec();
    out.extend([s, mesh.twin(s)]);
    out.extend_from_slice(&hs[i + 1..]);
    DualLoop::new(mesh, out).ok()
}
