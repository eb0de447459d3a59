//! A genus-1 polycube-like P on a shared torus: the surface of eight unit cubes around a square
//! hole (a square frame), 32 squares — outer corners of three squares (K̂ = π/2), inner corners
//! of five (K̂ = −π/2), the rest of four (K̂ = 0) — with its cones picked on bob from the mesh's
//! geometry, remeshed end to end, P's straightened edges measured straight and the output
//! counted here from its face list.

use metrosy_mesh::nalgebra::{Matrix3, SymmetricEigen, Vector3};
use metrosy_mesh::{SurfaceMesh, VertexId};
use metrosy_remesh::Size;
use metrosy_remesh::polyhedron::{MixedOptions, Polyhedron, mixed_remesh};
use std::collections::{HashMap, HashSet};
use std::f64::consts::PI;

/// A frame vertex `(i, j, layer)`.
type GridPoint = (i32, i32, i32);

/// The square frame's vertices `(i, j, layer)`: the 4 × 4 grid points of the 3 × 3 ring of cells
/// around the hole cell (1, 1), at the bottom (0) and top (1). Its faces counter-clockwise about
/// the outward normal, as indices into that list.
fn frame() -> (Vec<GridPoint>, Vec<[usize; 4]>) {
    let mut verts = Vec::new();
    for layer in 0..2 {
        for j in 0..4 {
            for i in 0..4 {
                verts.push((i, j, layer));
            }
        }
    }
    let id = |i: i32, j: i32, l: i32| (l * 16 + j * 4 + i) as usize;
    let mut faces = Vec::new();
    for j in 0..3 {
        for i in 0..3 {
            if (i, j) == (1, 1) {
                continue;
            }
            faces.push([id(i, j, 1), id(i + 1, j, 1), id(i + 1, j + 1, 1), id(i, j + 1, 1)]);
            faces.push([id(i, j, 0), id(i, j + 1, 0), id(i + 1, j + 1, 0), id(i + 1, j, 0)]);
        }
    }
    // A wall from grid point p to q (the solid on the left seen from above, i.e. the outer
    // boundary counter-clockwise and the hole's clockwise): its outward normal is (q − p) × z.
    let wall = |p: (i32, i32), q: (i32, i32)| [id(p.0, p.1, 0), id(q.0, q.1, 0), id(q.0, q.1, 1), id(p.0, p.1, 1)];
    let outer = [(0, 0), (1, 0), (2, 0), (3, 0), (3, 1), (3, 2), (3, 3), (2, 3), (1, 3), (0, 3), (0, 2), (0, 1)];
    for k in 0..outer.len() {
        faces.push(wall(outer[k], outer[(k + 1) % outer.len()]));
    }
    let hole = [(1, 1), (1, 2), (2, 2), (2, 1)];
    for k in 0..4 {
        faces.push(wall(hole[k], hole[(k + 1) % 4]));
    }
    (verts, faces)
}

/// Picks every frame vertex on a torus-like mesh: the hole's axis is the direction of least
/// spread (the normal of the best-fit plane through the vertices), the angle about it places a
/// grid point around the ring (the frame turned to put an outer corner along the direction of
/// largest spread), and the position in the tube's cross-section (outside or inside
/// the ring's mean radius, above or below the mean height) its corner of the frame's square
/// section. The vertex whose angle and cross-section direction are nearest is taken (each once).
fn pick(mesh: &SurfaceMesh, verts: &[GridPoint], flip: bool) -> Vec<u64> {
    let n = mesh.num_vertices() as f64;
    let c = mesh.vertices().map(|v| mesh.position(v).coords).sum::<Vector3<f64>>() / n;
    let cov = mesh.vertices().fold(Matrix3::zeros(), |m, v| {
        let d = mesh.position(v).coords - c;
        m + d * d.transpose()
    });
    let eig = SymmetricEigen::new(cov);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let axis: Vector3<f64> = eig.eigenvectors.column(order[0]).into();
    let u: Vector3<f64> = eig.eigenvectors.column(order[2]).into();
    let axis = if flip { -axis } else { axis };
    let w = axis.cross(&u);
    let coords = |v: VertexId| {
        let d = mesh.position(v).coords - c;
        let (x, y, z) = (d.dot(&u), d.dot(&w), d.dot(&axis));
        (y.atan2(x), x.hypot(y), z)
    };
    let all: Vec<(VertexId, (f64, f64, f64))> = mesh.vertices().map(|v| (v, coords(v))).collect();
    let mean_r = all.iter().map(|x| x.1.1).sum::<f64>() / n;
    let mean_z = all.iter().map(|x| x.1.2).sum::<f64>() / n;
    let (r_half, z_half) =
        all.iter().fold((0.0f64, 0.0f64), |(a, b), x| (a.max((x.1.1 - mean_r).abs()), b.max((x.1.2 - mean_z).abs())));
    let mut used = HashSet::new();
    verts
        .iter()
        .map(|&(i, j, layer)| {
            // Turned by π/4: an outer corner (the square's farthest point from its centre) along
            // the direction of largest spread (on bob its beak).
            let theta = (j as f64 - 1.5).atan2(i as f64 - 1.5) - PI / 4.0;
            let outside = i == 0 || i == 3 || j == 0 || j == 3;
            let phi = (if layer == 1 { 1.0f64 } else { -1.0 }).atan2(if outside { 1.0 } else { -1.0 });
            let score = |x: &(f64, f64, f64)| {
                let dt = (x.0 - theta + PI).rem_euclid(2.0 * PI) - PI;
                let p = ((x.2 - mean_z) / z_half).atan2((x.1 - mean_r) / r_half);
                let dp = (p - phi + PI).rem_euclid(2.0 * PI) - PI;
                dt.abs() + dp.abs()
            };
            let best = all
                .iter()
                .filter(|x| !used.contains(&x.0))
                .min_by(|a, b| score(&a.1).total_cmp(&score(&b.1)))
                .map(|x| x.0)
                .unwrap();
            used.insert(best);
            best.0 as u64
        })
        .collect()
}

#[test]
fn a_square_frame_torus_on_bob() {
    let Some(path) = metrosy_testkit::mesh_file("bob_small.obj") else {
        eprintln!("bob_small.obj absent: skipped");
        return;
    };
    let bob = metrosy_mesh::io::load(path).unwrap();
    assert_eq!(bob.euler_characteristic(), 0);
    // Bob has about 25 vertices around its ring, too few to put 12 cones around it in order
    // (neighbouring ones are 0.47 rad apart): every edge split twice, the same surface.
    let mut mesh = bob;
    for _ in 0..2 {
        let all: Vec<_> = mesh.edges().collect();
        mesh = metrosy_mesh::refine::split_edges(&mesh, &all).unwrap().mesh;
    }
    let (verts, frame_faces) = frame();
    // The frame's orientation against the mesh's: the axis sign that makes P counter-clockwise.
    let (_, p) = [false, true]
        .iter()
        .find_map(|&flip| {
            let cones = pick(&mesh, &verts, flip);
            let faces: Vec<Vec<u64>> = frame_faces.iter().map(|f| f.iter().map(|&k| cones[k]).collect()).collect();
            Polyhedron::new(&faces, &mesh).ok().map(|p| (cones, p))
        })
        .expect("the frame is accepted with one of the axis signs");
    // P.json and the mesh its ids refer to, as `metrosy remesh --polyhedron` reads them
    // (scripts/guide_images.sh draws the GUIDE's pictures from these).
    let faces: Vec<Vec<u64>> = p.faces.iter().map(|f| f.iter().map(|&v| v as u64).collect()).collect();
    let json = format!("{{\"faces\": {faces:?}}}\n");
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    std::fs::write(dir.join("frame_bob.json"), &json).unwrap();
    let tris: Vec<[u32; 3]> = mesh.faces().map(|f| mesh.face_vertices(f).map(|v| v.0)).collect();
    metrosy_mesh::io::save(dir.join("frame_bob.obj"), mesh.positions().as_slice(), &tris).unwrap();
    // The cone table: 8 outer corners of 3 squares, 8 inner corners of 5, 16 of 4.
    let mut table: HashMap<i32, usize> = HashMap::new();
    for c in &p.cones {
        *table.entry(c.twelfths).or_insert(0) += 1;
    }
    assert_eq!(table, HashMap::from([(3, 8), (-3, 8), (0, 16)]));
    let options = MixedOptions::default().with_size(Size::Length(0.25));
    let r = mixed_remesh(&mesh, &p, &options).unwrap();
    eprintln!(
        "refinements {}, blocked rounds {}, straightening {:?}, steps {:?}",
        r.refinements, r.blocked_rounds, r.straightening, r.classes.steps
    );
    // The straightened edges are straight, measured here from the refined mesh's flat lengths;
    // the kept ones are those whose geodesic would run through a cone or touch another edge.
    let s = r.straightening.as_ref().expect("straightening is on by default");
    let kept: HashSet<usize> = s.kept.iter().map(|k| k.0).collect();
    let straight = (0..p.edges.len()).filter(|e| !kept.contains(e)).count();
    eprintln!("{straight} of {} edges of P straight; kept {:?}", p.edges.len(), s.kept);
    assert_eq!(straight, p.edges.len(), "kept edge paths: {:?}", s.kept);
    let conn = r.refinement.mesh.connectivity();
    let len = |a: VertexId, b: VertexId| r.flat[conn.edge(conn.outgoing(a).find(|&h| conn.head(h) == b).unwrap())];
    // The angle opposite side a (half-angle formula: stable for needles).
    let corner = |a: f64, b: f64, c: f64| {
        let s = (a + b + c) / 2.0;
        2.0 * ((s - b) * (s - c)).max(0.0).sqrt().atan2((s * (s - a)).max(0.0).sqrt())
    };
    for e in (0..p.edges.len()).filter(|e| !kept.contains(e)) {
        for w in r.paths[e].windows(3) {
            let (prev, v, next) = (w[0], w[1], w[2]);
            let ring: Vec<VertexId> = conn.outgoing(v).map(|h| conn.head(h)).collect();
            // Counter-clockwise from `from` to `to`, summing the corners at v.
            let sweep = |from: VertexId, to: VertexId| {
                let k = ring.iter().position(|&x| x == from).unwrap();
                let mut sum = 0.0;
                for i in k..k + ring.len() {
                    let (a, b) = (ring[i % ring.len()], ring[(i + 1) % ring.len()]);
                    sum += corner(len(a, b), len(v, a), len(v, b));
                    if b == to {
                        break;
                    }
                }
                sum
            };
            let side = sweep(next, prev).min(sweep(prev, next));
            assert!(side >= PI - 1e-9, "edge {e} bends at {}: π − {:e}", v.0, PI - side);
        }
    }
    let out = &r.tessellation.mesh;
    // Counted from the face list: all quads, Σ over P's faces of n × m of them.
    let expected: usize = p.face_edges.iter().map(|s| r.classes.steps_of(s[0].0) * r.classes.steps_of(s[1].0)).sum();
    assert!(out.faces.iter().all(|f| f.len() == 4));
    assert_eq!(out.faces.len(), expected);
    let mut uses: HashMap<(u32, u32), usize> = HashMap::new();
    let mut directed = HashSet::new();
    let mut valence: HashMap<u32, HashSet<u32>> = HashMap::new();
    for f in &out.faces {
        for k in 0..4 {
            let (a, b) = (f[k], f[(k + 1) % 4]);
            *uses.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            assert!(directed.insert((a, b)), "edge {a} → {b} twice: misoriented");
            valence.entry(a).or_default().insert(b);
            valence.entry(b).or_default().insert(a);
        }
    }
    assert!(uses.values().all(|&u| u == 2), "every edge in two faces");
    let chi = valence.len() as i64 - uses.len() as i64 + out.faces.len() as i64;
    assert_eq!(chi, 0);
    // Valence: the number of P's faces at a cone (3, 5 or 4), 4 everywhere else.
    let cone_valence: HashMap<[u64; 3], usize> = p
        .cones
        .iter()
        .map(|c| {
            let q = mesh.position(VertexId(c.vertex));
            ([q.x.to_bits(), q.y.to_bits(), q.z.to_bits()], c.quads)
        })
        .collect();
    let mut seen = 0;
    for (&v, nbrs) in &valence {
        let q = out.positions[v as usize];
        let want = match cone_valence.get(&[q.x.to_bits(), q.y.to_bits(), q.z.to_bits()]) {
            Some(&k) => {
                seen += 1;
                k
            }
            None => 4,
        };
        assert_eq!(nbrs.len(), want, "output vertex {v}");
    }
    assert_eq!(seen, 32, "every cone is an output vertex");
}
