//! What the knot tests share: the strand count by a union-find over medial half-segments, which
//! knows nothing of the crate's halfedges and ports, and the weave's faults counted from the
//! weave's table and the crossings' edges.

use metrosy_knot::{Knot, PolygonMesh};
use std::collections::HashMap;

pub(crate) struct UnionFind(pub(crate) Vec<usize>);
impl UnionFind {
    pub(crate) fn find(&mut self, x: usize) -> usize {
        let mut r = x;
        while self.0[r] != r {
            r = self.0[r];
        }
        let mut y = x;
        while self.0[y] != r {
            let next = self.0[y];
            self.0[y] = r;
            y = next;
        }
        r
    }
    pub(crate) fn union(&mut self, a: usize, b: usize) {
        let (a, b) = (self.find(a), self.find(b));
        self.0[a] = b;
    }
}

/// Strands by union-find over half-segments: the corner at vertex `v` of face `f` has one half
/// touching each of its two edges; a half is named (face, corner vertex, the edge's other end).
/// At a crossing edge {a, b}, the half of f at a joins the half of g at b (straight on through
/// the crossing); at a wall it joins the half of f at b (turning back in f).
pub(crate) fn union_find_strands(polygons: &[Vec<u32>], is_wall: impl Fn(u32, u32) -> bool) -> usize {
    let mut half: HashMap<(usize, u32, u32), usize> = HashMap::new();
    let mut edge_faces: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    let mut pairs = Vec::new();
    for (f, poly) in polygons.iter().enumerate() {
        let n = poly.len();
        for i in 0..n {
            let (prev, v, next) = (poly[(i + n - 1) % n], poly[i], poly[(i + 1) % n]);
            let ids = half.len();
            let a = *half.entry((f, v, prev)).or_insert(ids);
            let ids = half.len();
            let b = *half.entry((f, v, next)).or_insert(ids);
            pairs.push((a, b));
            edge_faces.entry((v.min(next), v.max(next))).or_default().push(f);
        }
    }
    let mut uf = UnionFind((0..half.len()).collect());
    for (a, b) in pairs {
        uf.union(a, b);
    }
    for (&(a, b), faces) in &edge_faces {
        let h = |f: usize, at: u32, other: u32| half[&(f, at, other)];
        match faces[..] {
            [f, g] if !is_wall(a, b) => {
                uf.union(h(f, a, b), h(g, b, a));
                uf.union(h(f, b, a), h(g, a, b));
            }
            _ => {
                for &f in faces {
                    uf.union(h(f, a, b), h(f, b, a));
                }
            }
        }
    }
    (0..half.len()).filter(|&x| uf.find(x) == x).count()
}

/// The union-find count with the knot's own walls (read as vertex pairs).
pub(crate) fn independent_count(mesh: &PolygonMesh, knot: &Knot) -> usize {
    let walls: std::collections::HashSet<(u32, u32)> = mesh
        .edges()
        .filter(|&e| knot.walls.is_wall(e))
        .map(|e| {
            let [a, b] = mesh.edge_vertices(e);
            (a.0.min(b.0), a.0.max(b.0))
        })
        .collect();
    union_find_strands(&mesh.polygons(), |a, b| walls.contains(&(a.min(b), a.max(b))))
}

/// Alternation and one-over-one-under, counted here from the weave's table and the crossings'
/// edges.
pub(crate) fn weave_faults(mesh: &PolygonMesh, knot: &Knot) -> usize {
    let mut faults = 0;
    let mut at_edge: HashMap<u32, Vec<bool>> = HashMap::new();
    for (s, over) in knot.weave.over.iter().enumerate() {
        faults += (0..over.len()).filter(|&c| over[c] == over[(c + 1) % over.len()]).count();
        for (c, &o) in over.iter().enumerate() {
            at_edge.entry(knot.strands.crossing_edge(mesh, s, c).0).or_default().push(o);
        }
    }
    let crossings = mesh.edges().filter(|&e| !knot.walls.is_wall(e)).count();
    faults += crossings.abs_diff(at_edge.len());
    faults + at_edge.values().filter(|v| v.len() != 2 || v[0] == v[1]).count()
}

/// The local unit of a crossing edge, made here from the positions: per side, the mean distance
/// from its midpoint to the midpoints of the face's two neighbouring edges over sin(π(n − 2)/2n)
/// (the side of a regular n-gon with those distances); the mean of its two sides.
pub(crate) fn edge_unit(mesh: &PolygonMesh, e: metrosy_mesh::EdgeId) -> f64 {
    let side = |h: metrosy_mesh::HalfedgeId| {
        let c = mesh.face_vertices(mesh.face(h));
        let n = c.len();
        let i = c.iter().position(|&v| v == mesh.origin(h)).unwrap();
        let mid = |j: usize| nalgebra::center(mesh.position(c[j % n]), mesh.position(c[(j + 1) % n]));
        let m = mid(i);
        let chords = (mid(i + n - 1) - m).norm() + (mid(i + 1) - m).norm();
        0.5 * chords / (std::f64::consts::PI * (n as f64 - 2.0) / (2.0 * n as f64)).sin()
    };
    let h = mesh.edge_halfedge(e);
    let sides: Vec<f64> = [Some(h), mesh.twin(h)].into_iter().flatten().map(side).collect();
    sides.iter().sum::<f64>() / sides.len() as f64
}
