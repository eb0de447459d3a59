//! Extraction of the polygon mesh from the quantized map (after Ebke, Bommes, Chen, Kobbelt 2013,
//! "QEx: robust quad mesh extraction"): snap to a dyadic grid so the transitions are exact
//! ([`snap`]), find the lattice points, each assigned to one vertex, edge or face ([`points`]),
//! trace every port's unit segment to the point it reaches ([`mod@trace`]), and walk the faces: from
//! a segment arriving at a point through its port `r`, the face continues through the port just
//! clockwise of `r`. Vertices are shared across seams by construction (a point has one location),
//! and since every segment joins two lattice points there is no T-junction.

pub mod points;
pub mod snap;
pub mod trace;

use crate::RemeshError;
use crate::flat::SurfaceMap;
use crate::layout::SeamlessLayout;
use crate::quantize::Quantized;
use metrosy_mesh::nalgebra::{Point3, Vector2};
use metrosy_mesh::{FaceId, HalfedgeMesh, VertexId};
use points::{Location, Points, orient};
use snap::ExactParam;
use std::collections::HashMap;
use trace::{Port, ports, trace};

/// Options of [`extract`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct ExtractOptions {
    /// Coordinates are snapped to multiples of `2^-bits`.
    pub bits: i32,
}

impl ExtractOptions {
    /// 2⁻²⁰.
    pub const DEFAULT: Self = Self { bits: 20 };
    /// Sets [`ExtractOptions::bits`].
    pub fn with_bits(mut self, bits: i32) -> Self {
        self.bits = bits;
        self
    }
}

impl Default for ExtractOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The extracted polygon mesh.
#[derive(Clone, Debug)]
pub struct PolyMesh {
    /// Vertex positions on the surface.
    pub positions: Vec<Point3<f64>>,
    /// Faces, counter-clockwise, as vertex indices.
    pub faces: Vec<Vec<u32>>,
    /// Where each vertex lies in the flat triangulation: face and barycentric coordinates.
    pub locations: Vec<(FaceId, [f64; 3])>,
    /// The input vertex each output vertex sits on, if any (cones always do).
    pub on_vertex: Vec<Option<VertexId>>,
    /// Number of ports (= valence) of every vertex.
    pub valence: Vec<u32>,
}

/// The edges of a polygon mesh counted from its face list alone, for the checks of
/// [`crate::validate`] and the numbers of [`crate::measure`].
#[derive(Clone, Debug, Default)]
pub struct EdgeCounts {
    /// Faces using each undirected edge `(min, max)`.
    pub uses: HashMap<(u32, u32), usize>,
    /// Directed edges walked by more than one face, in the order found (each once).
    pub walked_twice: Vec<(u32, u32)>,
    /// Edges at each vertex that some edge reaches: its valence.
    pub valence: HashMap<u32, usize>,
}

impl PolyMesh {
    /// Its [`EdgeCounts`].
    pub fn edge_counts(&self) -> EdgeCounts {
        let mut counts = EdgeCounts::default();
        let mut walked: HashMap<(u32, u32), usize> = HashMap::new();
        for f in &self.faces {
            for i in 0..f.len() {
                let (a, b) = (f[i], f[(i + 1) % f.len()]);
                *counts.uses.entry((a.min(b), a.max(b))).or_insert(0) += 1;
                let w = walked.entry((a, b)).or_insert(0);
                *w += 1;
                if *w == 2 {
                    counts.walked_twice.push((a, b));
                }
            }
        }
        for &(a, b) in counts.uses.keys() {
            *counts.valence.entry(a).or_insert(0) += 1;
            *counts.valence.entry(b).or_insert(0) += 1;
        }
        counts
    }
}

/// Extracts the lattice's mesh from the quantized `q` of `layout`; `surface` places the points.
pub fn extract(
    mesh: &HalfedgeMesh,
    layout: &SeamlessLayout,
    q: &Quantized,
    cones: &[VertexId],
    surface: &dyn SurfaceMap,
    options: &ExtractOptions,
) -> Result<PolyMesh, RemeshError> {
    let param = ExactParam::new(mesh, layout, q, cones, options.bits)?;
    let flipped: Vec<FaceId> = mesh
        .faces()
        .filter(|&f| {
            let c = param.face(mesh, f);
            orient(c[0], c[1], c[2]) <= 0.0
        })
        .collect();
    if !flipped.is_empty() {
        return Err(RemeshError::FlippedTriangles { stage: "snapping", faces: flipped });
    }
    let points = Points::new(mesh, &param);
    // Ports, counter-clockwise per point, and their global numbering.
    let mut first = Vec::with_capacity(points.len() + 1);
    let mut all: Vec<(u32, Port)> = Vec::new();
    let mut id: HashMap<(u32, Port), u32> = HashMap::new();
    first.push(0);
    for (i, p) in points.points.iter().enumerate() {
        for port in ports(mesh, &param, p.location) {
            id.insert((i as u32, port), all.len() as u32);
            all.push((i as u32, port));
        }
        first.push(all.len());
    }
    // The start of each port's segment, in its face's chart.
    let start_in = |i: u32, port: &Port| -> [i64; 2] {
        let p = points.points[i as usize];
        let home = match p.location {
            Location::Face(f) => f,
            Location::Edge(h) => mesh.face(h).unwrap_or(port.face),
            Location::Vertex { corner, .. } => mesh.face(corner).unwrap_or(port.face),
        };
        if home == port.face {
            return p.point;
        }
        // The point's coordinates in the port's face: through the vertex or the edge.
        match p.location {
            Location::Vertex { vertex, .. } => {
                let c = mesh.face_halfedges(port.face).into_iter().find(|&h| mesh.tail(h) == vertex);
                c.map_or(p.point, |c| {
                    let y = param.corner[c.index()];
                    [y.x as i64, y.y as i64]
                })
            }
            Location::Edge(h) => {
                let y = param.across[mesh.twin(h).index()].point(Vector2::new(p.point[0] as f64, p.point[1] as f64));
                [y.x as i64, y.y as i64]
            }
            Location::Face(_) => p.point,
        }
    };
    let mut opposite = vec![u32::MAX; all.len()];
    for (k, (i, port)) in all.iter().enumerate() {
        let arrival = trace(mesh, &param, &points, *port, start_in(*i, port))?;
        let o = id
            .get(&(arrival.point, arrival.port))
            .copied()
            .ok_or(RemeshError::Extraction { face: port.face, reason: "a traced segment arrives through no port" })?;
        opposite[k] = o;
    }
    for (k, &o) in opposite.iter().enumerate() {
        if opposite[o as usize] != k as u32 {
            return Err(RemeshError::Extraction {
                face: all[k].1.face,
                reason: "two segments arrive through one port",
            });
        }
    }
    // Faces: after arriving at a point through port r, continue with the port clockwise of r.
    let mut used = vec![false; all.len()];
    let mut faces = Vec::new();
    for s in 0..all.len() {
        if used[s] {
            continue;
        }
        let mut face = Vec::new();
        let mut k = s;
        loop {
            used[k] = true;
            face.push(all[k].0);
            let r = opposite[k] as usize;
            let pt = all[r].0 as usize;
            let (a, b) = (first[pt], first[pt + 1]);
            k = if r == a { b - 1 } else { r - 1 };
            if k == s {
                break;
            }
            if used[k] || face.len() > all.len() {
                return Err(RemeshError::Extraction { face: all[k].1.face, reason: "a face walk does not close" });
            }
        }
        faces.push(face);
    }
    let mut positions = Vec::with_capacity(points.len());
    let mut locations = Vec::with_capacity(points.len());
    let mut on_vertex = Vec::with_capacity(points.len());
    for p in &points.points {
        let (f, bary, vtx) = match p.location {
            Location::Face(f) => (f, barycentric(&param.face(mesh, f), p.point), None),
            Location::Edge(h) => {
                let f = mesh.face(h).ok_or(RemeshError::Extraction { face: FaceId(0), reason: "boundary edge" })?;
                (f, barycentric(&param.face(mesh, f), p.point), None)
            }
            Location::Vertex { vertex, corner } => {
                let f =
                    mesh.face(corner).ok_or(RemeshError::Extraction { face: FaceId(0), reason: "boundary corner" })?;
                let mut b = [0.0; 3];
                b[corner.index() % 3] = 1.0;
                (f, b, Some(vertex))
            }
        };
        positions.push(surface.position(f, bary)?);
        locations.push((f, bary));
        on_vertex.push(vtx);
    }
    let valence = (0..points.len()).map(|i| (first[i + 1] - first[i]) as u32).collect();
    Ok(PolyMesh { positions, faces, locations, on_vertex, valence })
}

/// Barycentric coordinates of `p` in the triangle `c`.
fn barycentric(c: &[Vector2<f64>; 3], p: [i64; 2]) -> [f64; 3] {
    let q = Vector2::new(p[0] as f64, p[1] as f64);
    let area = orient(c[0], c[1], c[2]);
    let b0 = orient(q, c[1], c[2]) / area;
    let b1 = orient(c[0], q, c[2]) / area;
    [b0, b1, 1.0 - b0 - b1]
}
