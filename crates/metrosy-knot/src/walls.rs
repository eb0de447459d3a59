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
}

/// Why a wall rule cannot be applied.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum WallError {
    /// `EveryKth(0)`.
    #[error("every-kth walls need k ≥ 1 (got 0)")]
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
            WallRule::EveryKth(0) => return Err(WallError::ZeroStep),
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
        let w = Walls::new(&g, &WallRule::Edges(vec![[4, 1], [4, 3]])).unwrap();
        assert_eq!(w.count(), 10);
        let e = Walls::new(&g, &WallRule::Edges(vec![[0, 4]])).unwrap_err();
        assert_eq!(e, WallError::NotAnEdge { index: 0, a: 0, b: 4 });
        assert_eq!(parse_wall_list("# w\n1 4\n\n3 4 # x\n").unwrap(), vec![[1, 4], [3, 4]]);
        assert_eq!(parse_wall_list("1 2\n3\n").unwrap_err().line, 2);
        assert!(parse_wall_list("1 1\n").is_err() && parse_wall_list("1 2 3\n").is_err());
    }
}
