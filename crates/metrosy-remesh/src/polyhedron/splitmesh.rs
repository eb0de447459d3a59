//! A triangulation that carries the flat cone metric exactly through edge splits at any point:
//! the straightener inserts the points where a geodesic crosses mesh edges as new vertices.
//!
//! Why its own structure: [`metrosy_mesh::refine`] splits at midpoints and rebuilds the whole
//! mesh per call, while the straightener splits one edge at a time at arbitrary fractions (a
//! rebuild per split would be quadratic). And why lengths are carried, not recomputed: a
//! triangle of the flat metric and the same triangle in 3D differ by an affine map, which keeps
//! ratios along lines, so a point at fraction `t` of an edge in the metric is at fraction `t` in
//! 3D, and the new edge to the opposite corner has the metric length Stewart's theorem gives,
//! `|xc|² = (1−t)|ac|² + t|bc|² − t(1−t)|ab|²`. So the split mesh is the same surface in 3D and
//! carries the same flat metric, exactly up to round-off: no conformal factor is interpolated.

use metrosy_mesh::nalgebra::Point3;
use metrosy_mesh::refine::Refinement;
use metrosy_mesh::{EdgeData, FaceData, FaceId, SurfaceMesh};
use std::collections::HashMap;

/// A closed oriented triangulation with 3D positions and flat-metric edge lengths, split in place.
#[derive(Clone, Debug)]
pub(crate) struct SplitMesh {
    /// Positions (3D), the input's first.
    positions: Vec<Point3<f64>>,
    /// Counter-clockwise triangles.
    faces: Vec<[u32; 3]>,
    /// The input face every triangle lies in.
    parent: Vec<FaceId>,
    /// Directed edge → the triangle that has it.
    dir: HashMap<(u32, u32), u32>,
    /// Undirected edge (smaller id first) → flat-metric length.
    len: HashMap<(u32, u32), f64>,
    /// Split edges (smaller id first) → the new vertex and its fraction from the smaller id, so
    /// that a point given on an edge that has since been split can still be found.
    splits: HashMap<(u32, u32), (u32, f64)>,
    /// Vertices of the first input.
    input_vertices: usize,
}

/// Where a point given on a (possibly since split) edge lies now.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Located {
    /// At a vertex.
    Vertex(u32),
    /// Strictly inside the current edge `(a, b)` at fraction `t` from `a`.
    Edge(u32, u32, f64),
}

fn key(a: u32, b: u32) -> (u32, u32) {
    (a.min(b), a.max(b))
}

impl SplitMesh {
    /// The mesh of `refinement` with the flat lengths `flat` (one per edge of its mesh).
    pub(crate) fn new(refinement: &Refinement, flat: &EdgeData<f64>) -> Self {
        let mesh = &refinement.mesh;
        let conn = mesh.connectivity();
        let mut faces = Vec::with_capacity(mesh.num_faces());
        let mut dir = HashMap::with_capacity(3 * mesh.num_faces());
        let mut parent = Vec::with_capacity(mesh.num_faces());
        for f in conn.faces() {
            let v = conn.face_vertices(f).map(|v| v.0);
            for k in 0..3 {
                dir.insert((v[k], v[(k + 1) % 3]), faces.len() as u32);
            }
            faces.push(v);
            parent.push(refinement.parent[f]);
        }
        let len =
            conn.edges().map(|e| (conn.edge_vertices(e), flat[e])).map(|([a, b], l)| (key(a.0, b.0), l)).collect();
        Self {
            positions: mesh.positions().as_slice().to_vec(),
            faces,
            parent,
            dir,
            len,
            splits: HashMap::new(),
            input_vertices: refinement.input_vertices,
        }
    }

    /// Number of vertices.
    pub(crate) fn num_vertices(&self) -> usize {
        self.positions.len()
    }

    /// The flat length of edge `(a, b)`, if it is one.
    pub(crate) fn length(&self, a: u32, b: u32) -> Option<f64> {
        self.len.get(&key(a, b)).copied()
    }

    /// Whether `(a, b)` is an edge.
    pub(crate) fn has_edge(&self, a: u32, b: u32) -> bool {
        self.dir.contains_key(&(a, b)) || self.dir.contains_key(&(b, a))
    }

    /// The corner opposite the directed edge `a → b` in the triangle that has it (the triangle
    /// on its left).
    pub(crate) fn apex(&self, a: u32, b: u32) -> Option<u32> {
        let f = self.faces[*self.dir.get(&(a, b))? as usize];
        let k = f.iter().position(|&x| x == a)?;
        Some(f[(k + 2) % 3])
    }

    /// The vertices of every triangle at `v`, counter-clockwise from `a` (a neighbour):
    /// `[a, b, c, …]` where `(v, a, b)`, `(v, b, c)`, … are triangles. Stops after `limit`.
    pub(crate) fn ring_from(&self, v: u32, a: u32, limit: usize) -> Vec<u32> {
        let mut ring = vec![a];
        let mut x = a;
        // The triangle with the directed edge v → x is (v, x, y): y is the next neighbour
        // counter-clockwise.
        while let Some(y) = self.apex(v, x) {
            if y == a || ring.len() > limit {
                break;
            }
            ring.push(y);
            x = y;
        }
        ring
    }

    /// The angle at `v` of the triangle `(v, a, b)` in the flat metric (`None` when a side is
    /// missing or the triangle is degenerate).
    pub(crate) fn corner(&self, v: u32, a: u32, b: u32) -> Option<f64> {
        let (va, vb, ab) = (self.length(v, a)?, self.length(v, b)?, self.length(a, b)?);
        metrosy_mesh::intrinsic::triangle_angles(ab, vb, va).map(|t| t[0])
    }

    /// The angle swept counter-clockwise at `v` from neighbour `from` to neighbour `to` (the sum
    /// of the corners of the triangles between them); `None` when `to` is not met within the
    /// ring or a triangle is degenerate.
    pub(crate) fn sweep(&self, v: u32, from: u32, to: u32) -> Option<f64> {
        let ring = self.ring_from(v, from, 4096);
        let end = ring.iter().position(|&x| x == to)?;
        let mut sum = 0.0;
        for w in ring[..=end].windows(2) {
            sum += self.corner(v, w[0], w[1])?;
        }
        Some(sum)
    }

    /// Where the point at fraction `t` from `a` of the edge `(a, b)` as it was (before splits
    /// that may have happened since) lies now. Points within `snap` (a fraction) of a vertex are
    /// that vertex.
    pub(crate) fn locate(&self, a: u32, b: u32, t: f64, snap: f64) -> Located {
        let (mut a, mut b, mut t) = (a, b, t);
        loop {
            if t <= snap {
                return Located::Vertex(a);
            }
            if t >= 1.0 - snap {
                return Located::Vertex(b);
            }
            let Some(&(x, s)) = self.splits.get(&key(a, b)) else { return Located::Edge(a, b, t) };
            // `s` is from the smaller id; turn it into a fraction from `a`.
            let s = if a < b { s } else { 1.0 - s };
            if t < s {
                (b, t) = (x, t / s);
            } else {
                (a, t) = (x, (t - s) / (1.0 - s));
            }
        }
    }

    /// Splits the edge `(a, b)` at fraction `t` from `a` (strictly inside); returns the new
    /// vertex, or `None` when `(a, b)` is not an edge or a length would not be a real number.
    pub(crate) fn split(&mut self, a: u32, b: u32, t: f64) -> Option<u32> {
        let lab = self.length(a, b)?;
        // The triangles on both sides: (a, b, c) with a → b, (b, a, d) with b → a.
        let f1 = *self.dir.get(&(a, b))? as usize;
        let f2 = *self.dir.get(&(b, a))? as usize;
        let c = self.apex(a, b)?;
        let d = self.apex(b, a)?;
        let stewart = |la: f64, lb: f64| {
            let sq = (1.0 - t) * la * la + t * lb * lb - t * (1.0 - t) * lab * lab;
            (sq > 0.0 && sq.is_finite()).then(|| sq.sqrt())
        };
        let lxc = stewart(self.length(a, c)?, self.length(b, c)?)?;
        let lxd = stewart(self.length(a, d)?, self.length(b, d)?)?;
        let x = self.positions.len() as u32;
        let (pa, pb) = (self.positions[a as usize], self.positions[b as usize]);
        self.positions.push(pa + (pb - pa) * t);
        self.len.remove(&key(a, b));
        self.len.insert(key(a, x), t * lab);
        self.len.insert(key(x, b), (1.0 - t) * lab);
        self.len.insert(key(x, c), lxc);
        self.len.insert(key(x, d), lxd);
        self.splits.insert(key(a, b), (x, if a < b { t } else { 1.0 - t }));
        // (a, b, c) → (a, x, c) in place and (x, b, c) new; (b, a, d) → (b, x, d), (x, a, d).
        self.dir.remove(&(a, b));
        self.dir.remove(&(b, a));
        let (g1, g2) = (self.faces.len() as u32, self.faces.len() as u32 + 1);
        self.set(f1 as u32, [a, x, c]);
        self.push([x, b, c], self.parent[f1]);
        self.set(f2 as u32, [b, x, d]);
        self.push([x, a, d], self.parent[f2]);
        debug_assert_eq!((g1, g2), (self.faces.len() as u32 - 2, self.faces.len() as u32 - 1));
        Some(x)
    }

    fn set(&mut self, f: u32, v: [u32; 3]) {
        self.faces[f as usize] = v;
        for k in 0..3 {
            self.dir.insert((v[k], v[(k + 1) % 3]), f);
        }
    }

    fn push(&mut self, v: [u32; 3], parent: FaceId) {
        let f = self.faces.len() as u32;
        self.faces.push(v);
        self.parent.push(parent);
        for k in 0..3 {
            self.dir.insert((v[k], v[(k + 1) % 3]), f);
        }
    }

    /// The refinement (a mesh of the input's surface, every face knowing its input face) and
    /// the flat lengths of its edges.
    pub(crate) fn into_refinement(self) -> Result<(Refinement, EdgeData<f64>), String> {
        let mesh = SurfaceMesh::new(self.positions, self.faces).map_err(|e| e.to_string())?;
        let conn = mesh.connectivity();
        let mut flat = Vec::with_capacity(mesh.num_edges());
        for e in conn.edges() {
            let [a, b] = conn.edge_vertices(e);
            flat.push(self.len.get(&key(a.0, b.0)).copied().ok_or_else(|| format!("edge {a} – {b} has no length"))?);
        }
        let refinement =
            Refinement { mesh, parent: FaceData::from_vec(self.parent), input_vertices: self.input_vertices };
        Ok((refinement, EdgeData::from_vec(flat)))
    }

    /// The triangle that has the directed edge `a → b`.
    pub(crate) fn face_of(&self, a: u32, b: u32) -> Option<u32> {
        self.dir.get(&(a, b)).copied()
    }

    /// The corners of triangle `f`, counter-clockwise.
    pub(crate) fn face(&self, f: u32) -> [u32; 3] {
        self.faces[f as usize]
    }

    /// Every edge, as its two ends.
    pub(crate) fn edges(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        self.len.keys().copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy_mesh::shapes;

    #[test]
    fn a_split_keeps_the_flat_metric_and_the_surface() {
        let sphere = shapes::icosphere(1);
        let r = Refinement::identity(&sphere);
        let mut m = SplitMesh::new(&r, &sphere.edge_lengths());
        let [a, b] = sphere.connectivity().edge_vertices(metrosy_mesh::EdgeId(0)).map(|v| v.0);
        let c = m.apex(a, b).unwrap();
        let x = m.split(a, b, 0.3).unwrap();
        // In 3D the new edge x–c has the length Stewart's theorem gives (the metric here is 3D).
        let d3 = (m.positions[x as usize] - m.positions[c as usize]).norm();
        assert!((m.length(x, c).unwrap() - d3).abs() < 1e-14);
        // The angle at x is π on each side of the old edge.
        let side = m.sweep(x, b, a).unwrap();
        assert!((side - std::f64::consts::PI).abs() < 1e-12, "{side}");
        // A point given on the old edge is found on its piece.
        assert_eq!(m.locate(a, b, 0.3, 1e-12), Located::Vertex(x));
        let Located::Edge(p, q, t) = m.locate(a, b, 0.65, 1e-12) else { panic!("not on an edge") };
        assert_eq!((p, q), (x, b));
        assert!((t - 0.5).abs() < 1e-12);
        let (refined, flat) = m.into_refinement().unwrap();
        assert_eq!(refined.mesh.euler_characteristic(), 2);
        assert_eq!(flat.len(), refined.mesh.num_edges());
    }
}
