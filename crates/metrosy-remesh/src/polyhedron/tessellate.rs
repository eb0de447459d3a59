//! The mixed tessellation: the lattice points of every patch — `(i, j)` in a quad's rectangle,
//! `i e₁ + j e₂` with `i + j ≤ n` in a triangle — lifted to the surface and joined into quads
//! and triangles. Cones and the points on P's edges are made once (an edge's points by its
//! path's arc length in the flat metric, as both patch maps place them) and shared by the patches on both sides, so
//! the output has no T-junctions. Interior points are found in the patch map's image through a
//! uniform grid of its triangles and lifted by barycentric coordinates.

use super::chart::{Chart, image};
use super::patches::Patch;
use super::{Classes, Polyhedron, PolyhedronError};
use crate::extract::PolyMesh;
use metrosy_mesh::nalgebra::{Point3, Vector3};
use metrosy_mesh::{FaceId, SurfaceMesh, VertexId};

/// The tessellation and its per-face data.
#[derive(Clone, Debug)]
pub struct Tessellation {
    /// The polygon mesh (quads and triangles); `locations` are in the (refined) input mesh.
    pub mesh: PolyMesh,
    /// The face of P every output face lies in.
    pub face_patch: Vec<usize>,
    /// The patch chart's `e₁` on every output face, on the surface (unit length).
    pub face_direction: Vec<Vector3<f64>>,
}

struct Builder<'a> {
    mesh: &'a SurfaceMesh,
    out: PolyMesh,
}

impl Builder<'_> {
    fn push(&mut self, p: Point3<f64>, at: (FaceId, [f64; 3]), on: Option<VertexId>) -> u32 {
        self.out.positions.push(p);
        self.out.locations.push(at);
        self.out.on_vertex.push(on);
        (self.out.positions.len() - 1) as u32
    }

    /// The point at fraction `t` of `path` (`s`: its vertices' fractions), with its place in a
    /// mesh face.
    fn on_path(&mut self, path: &[VertexId], s: &[f64], t: f64) -> u32 {
        let k = s.partition_point(|&x| x <= t).clamp(1, path.len() - 1) - 1;
        let span = s[k + 1] - s[k];
        let lambda = if span > 0.0 { ((t - s[k]) / span).clamp(0.0, 1.0) } else { 0.0 };
        let (a, b) = (path[k], path[k + 1]);
        let p = self.mesh.position(a) + (self.mesh.position(b) - self.mesh.position(a)) * lambda;
        let conn = self.mesh.connectivity();
        let mut at = (FaceId(0), [1.0, 0.0, 0.0]);
        if let Some(h) = super::patches::halfedge_between(conn, a, b) {
            if let Some(g) = conn.face(h) {
                let corners = conn.face_vertices(g);
                let mut bary = [0.0; 3];
                for (c, v) in corners.iter().enumerate() {
                    if *v == a {
                        bary[c] = 1.0 - lambda;
                    } else if *v == b {
                        bary[c] = lambda;
                    }
                }
                at = (g, bary);
            }
        }
        self.push(p, at, None)
    }
}

/// A uniform grid over a chart's image: which image triangles overlap each cell.
struct Grid {
    cells: Vec<Vec<FaceId>>,
    size: usize,
    extent: [f64; 2],
}

impl Grid {
    fn new(chart: &Chart, mesh: &SurfaceMesh, faces: &[FaceId]) -> Self {
        let size = ((faces.len() as f64).sqrt().ceil() as usize).max(1);
        let extent = [chart.n.max(1) as f64, if chart.triangle { chart.n } else { chart.m }.max(1) as f64];
        let mut cells = vec![Vec::new(); size * size];
        let conn = mesh.connectivity();
        for &g in faces {
            let q = image(chart, conn.face_vertices(g));
            let lo = |d: usize| q.iter().map(|p| p[d]).fold(f64::INFINITY, f64::min);
            let hi = |d: usize| q.iter().map(|p| p[d]).fold(f64::NEG_INFINITY, f64::max);
            let cell = |x: f64, d: usize| ((x / extent[d] * size as f64).floor().max(0.0) as usize).min(size - 1);
            for cx in cell(lo(0), 0)..=cell(hi(0), 0) {
                for cy in cell(lo(1), 1)..=cell(hi(1), 1) {
                    cells[cy * size + cx].push(g);
                }
            }
        }
        Self { cells, size, extent }
    }

    /// The face containing `x` (most inside among those whose barycentrics are ≥ −1e-9).
    fn locate(&self, chart: &Chart, mesh: &SurfaceMesh, x: [f64; 2]) -> Option<(FaceId, [f64; 3])> {
        let cell =
            |v: f64, d: usize| ((v / self.extent[d] * self.size as f64).floor().max(0.0) as usize).min(self.size - 1);
        let conn = mesh.connectivity();
        let mut best: Option<(f64, FaceId, [f64; 3])> = None;
        for &g in &self.cells[cell(x[1], 1) * self.size + cell(x[0], 0)] {
            let q = image(chart, conn.face_vertices(g));
            let det = (q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[1][1] - q[0][1]) * (q[2][0] - q[0][0]);
            if det <= 0.0 {
                continue;
            }
            let l1 = ((x[0] - q[0][0]) * (q[2][1] - q[0][1]) - (x[1] - q[0][1]) * (q[2][0] - q[0][0])) / det;
            let l2 = ((q[1][0] - q[0][0]) * (x[1] - q[0][1]) - (q[1][1] - q[0][1]) * (x[0] - q[0][0])) / det;
            let bary = [1.0 - l1 - l2, l1, l2];
            let worst = bary.iter().copied().fold(f64::INFINITY, f64::min);
            if worst >= -1e-9 && best.is_none_or(|b| worst > b.0) {
                best = Some((worst, g, bary));
            }
        }
        best.map(|(_, g, b)| (g, b))
    }
}

/// Tessellates every patch and glues the pieces.
pub(crate) fn tessellate(
    mesh: &SurfaceMesh,
    poly: &Polyhedron,
    classes: &Classes,
    paths: &[Vec<VertexId>],
    arc: &[Vec<f64>],
    patches: &[Patch],
    charts: &[Chart],
) -> Result<Tessellation, PolyhedronError> {
    let empty = PolyMesh { positions: vec![], faces: vec![], locations: vec![], on_vertex: vec![], valence: vec![] };
    let mut b = Builder { mesh, out: empty };
    let conn = mesh.connectivity();
    // Cones, in the order of P's cone table.
    let mut cone_id = std::collections::HashMap::new();
    for c in &poly.cones {
        let v = VertexId(c.vertex);
        let at = conn
            .outgoing(v)
            .find_map(|h| conn.face(h))
            .map(|g| {
                let corners = conn.face_vertices(g);
                (g, corners.map(|w| if w == v { 1.0 } else { 0.0 }))
            })
            .unwrap_or((FaceId(0), [1.0, 0.0, 0.0]));
        let id = b.push(*mesh.position(v), at, Some(v));
        cone_id.insert(c.vertex, id);
    }
    // The inner points of every edge of P, from its `a` to its `b`.
    let mut edge_start = Vec::with_capacity(poly.edges.len());
    for (e, path) in paths.iter().enumerate() {
        let n = classes.steps_of(e);
        let s = &arc[e];
        edge_start.push(b.out.positions.len() as u32);
        for k in 1..n {
            b.on_path(path, s, k as f64 / n as f64);
        }
    }
    let mut face_patch = Vec::new();
    let mut face_direction = Vec::new();
    for (patch, chart) in patches.iter().zip(charts) {
        let f = patch.face;
        let corners = &poly.faces[f];
        let sides = &poly.face_edges[f];
        let (n, m) = (chart.n, chart.m);
        // Step `s` from corner `k` along side `k`.
        let on_side = |k: usize, s: usize| -> u32 {
            let (e, forward) = sides[k];
            let steps = classes.steps_of(e);
            if s == 0 {
                cone_id[&corners[k]]
            } else if s == steps {
                cone_id[&corners[(k + 1) % corners.len()]]
            } else {
                edge_start[e] + if forward { s } else { steps - s } as u32 - 1
            }
        };
        let grid = Grid::new(chart, mesh, &patch.faces);
        let cols = n + 1;
        let mut ids = vec![u32::MAX; (n + 1) * (m + 1)];
        for j in 0..=m {
            for i in 0..=n {
                if chart.triangle && i + j > n {
                    continue;
                }
                let id = if chart.triangle {
                    if j == 0 {
                        on_side(0, i)
                    } else if i + j == n {
                        on_side(1, j)
                    } else if i == 0 {
                        on_side(2, n - j)
                    } else {
                        u32::MAX
                    }
                } else if j == 0 {
                    on_side(0, i)
                } else if i == n {
                    on_side(1, j)
                } else if j == m {
                    on_side(2, n - i)
                } else if i == 0 {
                    on_side(3, m - j)
                } else {
                    u32::MAX
                };
                ids[j * cols + i] = if id != u32::MAX {
                    id
                } else {
                    let (g, bary) = grid.locate(chart, mesh, [i as f64, j as f64]).ok_or(PolyhedronError::Locate {
                        face: f,
                        i,
                        j,
                    })?;
                    let vs = conn.face_vertices(g);
                    let p =
                        vs.iter().zip(bary).fold(Vector3::zeros(), |acc, (&v, w)| acc + mesh.position(v).coords * w);
                    b.push(Point3::from(p), (g, bary), None)
                };
            }
        }
        let at = |i: usize, j: usize| ids[j * cols + i];
        let pos = |id: u32, out: &PolyMesh| out.positions[id as usize];
        for j in 0..m {
            for i in 0..n {
                if chart.triangle {
                    if i + j < n {
                        let face = vec![at(i, j), at(i + 1, j), at(i, j + 1)];
                        face_direction.push(unit(pos(face[1], &b.out) - pos(face[0], &b.out)));
                        b.out.faces.push(face);
                        face_patch.push(f);
                    }
                    if i + j + 2 <= n {
                        let face = vec![at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
                        face_direction.push(unit(pos(face[1], &b.out) - pos(face[2], &b.out)));
                        b.out.faces.push(face);
                        face_patch.push(f);
                    }
                } else {
                    let face = vec![at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
                    face_direction.push(unit(pos(face[1], &b.out) - pos(face[0], &b.out)));
                    b.out.faces.push(face);
                    face_patch.push(f);
                }
            }
        }
    }
    // Valence: distinct neighbours along the faces.
    let mut nbrs: Vec<Vec<u32>> = vec![Vec::new(); b.out.positions.len()];
    for face in &b.out.faces {
        for k in 0..face.len() {
            let (x, y) = (face[k], face[(k + 1) % face.len()]);
            nbrs[x as usize].push(y);
            nbrs[y as usize].push(x);
        }
    }
    b.out.valence = nbrs
        .iter_mut()
        .map(|v| {
            v.sort_unstable();
            v.dedup();
            v.len() as u32
        })
        .collect();
    Ok(Tessellation { mesh: b.out, face_patch, face_direction })
}

fn unit(v: Vector3<f64>) -> Vector3<f64> {
    let n = v.norm();
    if n > 0.0 { v / n } else { v }
}
