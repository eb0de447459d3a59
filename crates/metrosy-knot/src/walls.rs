//! Break markers: which edges are walls, where strands turn back instead of crossing.

use crate::polygon::PolygonMesh;
use metrosy_mesh::EdgeId;

/// A rule that picks the walls among the interior edges. Boundary edges are always walls: a
/// strand cannot cross into a face that does not exist.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum WallRule {
    /// No interior walls: the plain medial graph.
    None,
    /// Every `k`-th edge in edge order (k ≥ 1) is a wall.
    EveryKth(usize),
    /// These edges, each given by its two endpoint vertices.
    Edges(Vec<[u32; 2]>),
    /// Rings around the mesh's irregular vertices (k ≥ 1): with d the graph distance of a
    /// vertex to the nearest irregular one, the edges from distance jk − 1 to jk are walls, for
    /// every j ≥ 1. On a quad remesh the irregular vertices are its cones, so the walls are
    /// nested rings centred on them and the knot takes the remesh's own symmetry: bands of
    /// plaitwork k − 1 edges wide around every cone. A vertex is irregular when it is interior
    /// and the interior angles of regular polygons at its corners do not sum to 2π (valence
    /// other than 4 among quads, other than 6 among triangles); without one, distances are
    /// taken from the first face's first corner.
    Rings(usize),
}

/// Why a wall rule cannot be applied.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum WallError {
    /// `EveryKth(0)` or `Rings(0)`.
    #[error("every-k and ring walls need k ≥ 1 (got 0)")]
    ZeroStep,
    /// A listed edge is not an edge of the mesh.
    #[error("wall {index} ({a}–{b}) is not an edge of the mesh")]
    NotAnEdge {
        /// Position in the list.
        index: usize,
        /// One endpoint.
        a: u32,
        /// The other.
        b: u32,
    },
}

/// Per edge, whether it is a wall.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Walls {
    is_wall: Vec<bool>,
}

impl Walls {
    /// Applies a rule to a mesh.
    pub fn new(mesh: &PolygonMesh, rule: &WallRule) -> Result<Self, WallError> {
        let mut is_wall: Vec<bool> = mesh.edges().map(|e| mesh.is_boundary_edge(e)).collect();
        match rule {
            WallRule::None => {}
            WallRule::EveryKth(0) | WallRule::Rings(0) => return Err(WallError::ZeroStep),
            WallRule::Rings(k) => {
                let d = distances_to_irregular(mesh);
                for e in mesh.edges() {
                    let [a, b] = mesh.edge_vertices(e).map(|v| d[v.index()]);
                    if a != b && a.max(b) % k == 0 {
                        is_wall[e.index()] = true;
                    }
                }
            }
            WallRule::EveryKth(k) => is_wall.iter_mut().step_by(*k).for_each(|w| *w = true),
            WallRule::Edges(list) => {
                let map = mesh.edge_map();
                for (index, &[a, b]) in list.iter().enumerate() {
                    let e = map.get(&(a.min(b), a.max(b))).ok_or(WallError::NotAnEdge { index, a, b })?;
                    is_wall[e.index()] = true;
                }
            }
        }
        Ok(Self { is_wall })
    }
    /// Whether an edge is a wall.
    pub fn is_wall(&self, e: EdgeId) -> bool {
        self.is_wall[e.index()]
    }
    /// Number of walls.
    pub fn count(&self) -> usize {
        self.is_wall.iter().filter(|&&w| w).count()
    }
}

/// Per vertex, the number of edges to the nearest irregular vertex (see [`WallRule::Rings`]),
/// by a breadth-first search from all of them at once; `usize::MAX` where none is reachable.
fn distances_to_irregular(mesh: &PolygonMesh) -> Vec<usize> {
    let nv = mesh.num_vertices();
    let mut angle = vec![0.0f64; nv];
    let mut boundary = vec![false; nv];
    let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); nv];
    for f in mesh.faces() {
        let n = mesh.face_vertices(f).len() as f64;
        for &v in mesh.face_vertices(f) {
            angle[v.index()] += std::f64::consts::PI * (n - 2.0) / n;
        }
    }
    for e in mesh.edges() {
        let [a, b] = mesh.edge_vertices(e);
        neighbours[a.index()].push(b.0);
        neighbours[b.index()].push(a.0);
        if mesh.is_boundary_edge(e) {
            boundary[a.index()] = true;
            boundary[b.index()] = true;
        }
    }
    let used = |v: usize| !neighbours[v].is_empty();
    let mut queue: std::collections::VecDeque<usize> =
        (0..nv).filter(|&v| used(v) && !boundary[v] && (angle[v] - std::f64::consts::TAU).abs() > 1e-9).collect();
    if queue.is_empty() {
        queue.extend(mesh.faces().next().map(|f| mesh.face_vertices(f)[0].index()));
    }
    let mut d = vec![usize::MAX; nv];
    for &v in &queue {
        d[v] = 0;
    }
    while let Some(v) = queue.pop_front() {
        for &w in &neighbours[v] {
            if d[w as usize] == usize::MAX {
                d[w as usize] = d[v] + 1;
                queue.push_back(w as usize);
            }
        }
    }
    d
}

/// Reads a wall list: one edge per line as two 0-based vertex indices, `#` comments.
pub fn parse_wall_list(text: &str) -> Result<Vec<[u32; 2]>, WallListError> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or_default().trim();
        if line.is_empty() {
            continue;
        }
        let mut t = line.split_whitespace().map(str::parse::<u32>);
        match (t.next(), t.next(), t.next()) {
            (Some(Ok(a)), Some(Ok(b)), None) if a != b => out.push([a, b]),
            _ => return Err(WallListError { line: i + 1, text: line.chars().take(64).collect() }),
        }
    }
    Ok(out)
}

/// A line of a wall list that is not two distinct vertex indices.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("line {line}: expected two distinct vertex indices, found {text:?}")]
pub struct WallListError {
    /// 1-based line.
    pub line: usize,
    /// The line's text.
    pub text: String,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::plane_grid;

    #[test]
    fn rules_and_lists() {
        let g = plane_grid(2, 2).unwrap();
        assert_eq!(Walls::new(&g, &WallRule::None).unwrap().count(), 8);
        assert_eq!(Walls::new(&g, &WallRule::EveryKth(1)).unwrap().count(), 12);
        assert_eq!(Walls::new(&g, &WallRule::EveryKth(0)), Err(WallError::ZeroStep));
        assert_eq!(Walls::new(&g, &WallRule::Rings(0)), Err(WallError::ZeroStep));
        let w = Walls::new(&g, &WallRule::Edges(vec![[4, 1], [4, 3]])).unwrap();
        assert_eq!(w.count(), 10);
        let e = Walls::new(&g, &WallRule::Edges(vec![[0, 4]])).unwrap_err();
        assert_eq!(e, WallError::NotAnEdge { index: 0, a: 0, b: 4 });
        assert_eq!(parse_wall_list("# w\n1 4\n\n3 4 # x\n").unwrap(), vec![[1, 4], [3, 4]]);
        assert_eq!(parse_wall_list("1 2\n3\n").unwrap_err().line, 2);
        assert!(parse_wall_list("1 1\n").is_err() && parse_wall_list("1 2 3\n").is_err());
    }
}

#[cfg(test)]
mod ring_tests {
    use super::*;
    use crate::shapes::subdivided_cube;

    /// On a cube of 6·n² quads the irregular vertices are the 8 corners (valence 3); the ring
    /// walls are the edges from distance jk − 1 to jk, counted here by coordinates: the graph
    /// distance to the nearest corner of a vertex on the cube's surface grid is the smallest
    /// L1 distance (in grid steps) to a corner.
    #[test]
    fn cube_rings_are_the_corners_l1_spheres() {
        let n = 4;
        let cube = subdivided_cube(n).unwrap();
        let dist = |v: metrosy_mesh::VertexId| {
            let p = cube.position(v);
            // Grid steps to the nearest corner: per axis, to the nearer face of the cube.
            let steps = |x: f64| {
                let t = ((x - cube_min(&cube)) / (cube_max(&cube) - cube_min(&cube)) * n as f64).round() as usize;
                t.min(n - t)
            };
            steps(p.x) + steps(p.y) + steps(p.z)
        };
        for k in 1..=3 {
            let w = Walls::new(&cube, &WallRule::Rings(k)).unwrap();
            let expected = cube
                .edges()
                .filter(|&e| {
                    let [a, b] = cube.edge_vertices(e).map(dist);
                    a != b && a.max(b) % k == 0
                })
                .count();
            assert_eq!(w.count(), expected, "k = {k}");
            assert!(expected > 0);
        }
        assert_eq!(Walls::new(&cube, &WallRule::Rings(1)).unwrap().count(), cube.num_edges());
    }

    fn cube_min(c: &PolygonMesh) -> f64 {
        c.positions().iter().map(|p| p.x).fold(f64::INFINITY, f64::min)
    }
    fn cube_max(c: &PolygonMesh) -> f64 {
        c.positions().iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max)
    }
}
