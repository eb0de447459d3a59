//! The polyhedron P: faces as cycles of the mesh's vertex ids (its cones), validated as a closed
//! oriented polygon complex, its edges, the counter-clockwise order of edges at every cone, and
//! the cone curvatures K̂(s) = 2π − Σ (π/2 per quad, π/3 per triangle at s) of the flat metric
//! that makes the surface P (the paper's §4.1.3).

use super::PolyhedronError;
use metrosy_mesh::SurfaceMesh;
use std::collections::{BTreeMap, HashMap};
use std::f64::consts::PI;

/// One edge of P: its two cones, in the direction of the first face that uses it, and the faces
/// on its left (using `a → b`) and right (using `b → a`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PolyEdge {
    /// Tail, in the direction of `left`.
    pub a: u32,
    /// Head.
    pub b: u32,
    /// The face using `a → b`.
    pub left: usize,
    /// The face using `b → a`.
    pub right: usize,
}

/// One row of the cone table: a cone, the faces of P at it and its curvature.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConeRow {
    /// The mesh vertex.
    pub vertex: u32,
    /// Quads of P at it.
    pub quads: usize,
    /// Triangles of P at it.
    pub triangles: usize,
    /// K̂ = 2π − quads·π/2 − triangles·π/3.
    pub curvature: f64,
    /// The same as an integer multiple of 2π/12 (exact: every K̂ of a triangle–quad polyhedron is).
    pub twelfths: i32,
}

/// A validated polyhedron on a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyhedron {
    /// Faces, counter-clockwise about the mesh's outward orientation.
    pub faces: Vec<Vec<u32>>,
    /// Edges, in order of first use.
    pub edges: Vec<PolyEdge>,
    /// For every face, the edge of each side `k` (corner `k` to corner `k + 1`) and whether the
    /// side runs along it (`true`: from `a` to `b`).
    pub face_edges: Vec<Vec<(usize, bool)>>,
    /// The cones with their faces and curvatures, by vertex id.
    pub cones: Vec<ConeRow>,
    /// For every cone (same order as `cones`), its neighbour cones counter-clockwise.
    pub rotation: Vec<Vec<u32>>,
    /// V − E + F of P.
    pub euler_characteristic: i64,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    faces: Vec<Vec<u64>>,
}

impl Polyhedron {
    /// Parses `{"faces": [[a, b, c, d], [a, d, e], …]}` and validates it against `mesh`.
    pub fn from_json(text: &str, mesh: &SurfaceMesh) -> Result<Self, PolyhedronError> {
        let raw: Raw = serde_json::from_str(text).map_err(|e| PolyhedronError::Json(e.to_string()))?;
        Self::new(&raw.faces, mesh)
    }

    /// Validates faces given as cycles of vertex ids of `mesh`: every face a triangle or quad of
    /// distinct referenced vertices, every edge in exactly two faces in opposite directions, the
    /// faces at every vertex one cycle, and χ(P) = χ(mesh).
    pub fn new(faces: &[Vec<u64>], mesh: &SurfaceMesh) -> Result<Self, PolyhedronError> {
        if faces.is_empty() {
            return Err(PolyhedronError::Empty);
        }
        let nv = mesh.num_vertices();
        let mut out: Vec<Vec<u32>> = Vec::with_capacity(faces.len());
        for (fi, f) in faces.iter().enumerate() {
            if f.len() != 3 && f.len() != 4 {
                return Err(PolyhedronError::Sides { face: fi, sides: f.len() });
            }
            let mut face = Vec::with_capacity(f.len());
            for &v in f {
                if v >= nv as u64 {
                    return Err(PolyhedronError::VertexOutOfRange { face: fi, vertex: v, vertices: nv });
                }
                let v = v as u32;
                if !mesh.is_referenced(metrosy_mesh::VertexId(v)) {
                    return Err(PolyhedronError::UnreferencedVertex { face: fi, vertex: v });
                }
                if face.contains(&v) {
                    return Err(PolyhedronError::RepeatedVertex { face: fi, vertex: v });
                }
                face.push(v);
            }
            out.push(face);
        }
        // Directed edges: each once, and its reverse once.
        let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
        for (fi, f) in out.iter().enumerate() {
            for k in 0..f.len() {
                let key = (f[k], f[(k + 1) % f.len()]);
                if let Some(&first) = directed.get(&key) {
                    return Err(PolyhedronError::DirectedEdgeTwice { from: key.0, to: key.1, first, second: fi });
                }
                directed.insert(key, fi);
            }
        }
        let mut edges: Vec<PolyEdge> = Vec::new();
        let mut edge_of: HashMap<(u32, u32), usize> = HashMap::new();
        let mut face_edges = Vec::with_capacity(out.len());
        for (fi, f) in out.iter().enumerate() {
            let mut sides = Vec::with_capacity(f.len());
            for k in 0..f.len() {
                let (a, b) = (f[k], f[(k + 1) % f.len()]);
                let Some(&right) = directed.get(&(b, a)) else {
                    return Err(PolyhedronError::OpenEdge { from: a, to: b, face: fi });
                };
                let key = (a.min(b), a.max(b));
                let e = *edge_of.entry(key).or_insert_with(|| {
                    edges.push(PolyEdge { a, b, left: fi, right });
                    edges.len() - 1
                });
                sides.push((e, edges[e].a == a));
            }
            face_edges.push(sides);
        }
        // Per vertex: quads, triangles, and the counter-clockwise successor of each neighbour.
        // In a counter-clockwise face (…, p, s, n, …) the corner at s sweeps from s → n to s → p.
        let mut per: BTreeMap<u32, (usize, usize, HashMap<u32, u32>)> = BTreeMap::new();
        for f in &out {
            let m = f.len();
            for k in 0..m {
                let (p, s, n) = (f[(k + m - 1) % m], f[k], f[(k + 1) % m]);
                let entry = per.entry(s).or_default();
                if m == 4 {
                    entry.0 += 1;
                } else {
                    entry.1 += 1;
                }
                entry.2.insert(n, p);
            }
        }
        let mut cones = Vec::with_capacity(per.len());
        let mut rotation = Vec::with_capacity(per.len());
        for (&s, (quads, triangles, succ)) in &per {
            // Walk the successor map from the smallest neighbour: one cycle through all of them.
            let start = *succ.keys().min().unwrap_or(&s);
            let mut order = vec![start];
            let mut x = succ[&start];
            while x != start && order.len() <= succ.len() {
                order.push(x);
                x = succ[&x];
            }
            if order.len() != succ.len() {
                let mut seen = std::collections::HashSet::new();
                let mut cycles = 0;
                for &v in succ.keys() {
                    if seen.insert(v) {
                        cycles += 1;
                        let mut y = succ[&v];
                        while seen.insert(y) {
                            y = succ[&y];
                        }
                    }
                }
                return Err(PolyhedronError::Pinched { vertex: s, cycles });
            }
            let twelfths = 12 - 3 * *quads as i32 - 2 * *triangles as i32;
            let curvature = 2.0 * PI - *quads as f64 * PI / 2.0 - *triangles as f64 * PI / 3.0;
            cones.push(ConeRow { vertex: s, quads: *quads, triangles: *triangles, curvature, twelfths });
            rotation.push(order);
        }
        let chi = cones.len() as i64 - edges.len() as i64 + out.len() as i64;
        let (loops, components) = (mesh.boundary_loops().len(), mesh.components().components.len());
        if loops != 0 || components != 1 {
            return Err(PolyhedronError::Mesh { loops, components });
        }
        let mesh_chi = mesh.euler_characteristic();
        if chi != mesh_chi {
            return Err(PolyhedronError::Genus { polyhedron: chi, genus_p: (2 - chi) / 2, mesh: mesh_chi });
        }
        check_orientation(&out, mesh)?;
        let sum: f64 = cones.iter().map(|c| c.curvature).sum();
        let expected = 2.0 * PI * chi as f64;
        if (sum - expected).abs() > 1e-9 * (1.0 + expected.abs()) {
            return Err(PolyhedronError::GaussBonnet { sum, expected });
        }
        Ok(Self { faces: out, edges, face_edges, cones, rotation, euler_characteristic: chi })
    }

    /// The row of cone `v`, if `v` is a cone.
    pub fn cone(&self, v: u32) -> Option<usize> {
        self.cones.binary_search_by_key(&v, |c| c.vertex).ok()
    }

    /// Quads and triangles of P.
    pub fn counts(&self) -> (usize, usize) {
        let quads = self.faces.iter().filter(|f| f.len() == 4).count();
        (quads, self.faces.len() - quads)
    }
}

/// Refuses a P whose faces mostly turn clockwise about the surface's outward normal: each face's
/// polygon normal (Newell's, of its cones' positions) against the mean of its cones' vertex
/// normals. A clockwise P is the mirror of the one meant; its paths could still be made, wound
/// round each other, so it is refused here by the majority rather than by a path failing later.
/// One face alone may legitimately look reversed on a strongly curved surface, hence the majority.
fn check_orientation(faces: &[Vec<u32>], mesh: &SurfaceMesh) -> Result<(), PolyhedronError> {
    let normal_at = |v: u32| -> metrosy_mesh::nalgebra::Vector3<f64> {
        mesh.vertex_faces(metrosy_mesh::VertexId(v)).map(|f| mesh.face_area_vector(f)).sum()
    };
    let mut reversed = Vec::new();
    for (fi, f) in faces.iter().enumerate() {
        let p: Vec<_> = f.iter().map(|&v| mesh.position(metrosy_mesh::VertexId(v)).coords).collect();
        let newell: metrosy_mesh::nalgebra::Vector3<f64> =
            (0..p.len()).map(|k| p[k].cross(&p[(k + 1) % p.len()])).sum();
        let outward: metrosy_mesh::nalgebra::Vector3<f64> = f.iter().map(|&v| normal_at(v)).sum();
        if newell.dot(&outward) < 0.0 {
            reversed.push(fi);
        }
    }
    if 2 * reversed.len() > faces.len() {
        return Err(PolyhedronError::Clockwise { reversed: reversed.len(), faces: faces.len(), first: reversed[0] });
    }
    Ok(())
}
