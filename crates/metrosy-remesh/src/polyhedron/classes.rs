//! Integer classes of P's edges: the sides that must carry the same number of lattice steps
//! (opposite sides of a quad, all three sides of a triangle) joined by union-find, each class
//! with `n_c = max(1, round(mean length / H))` over its edges' lengths in the flat cone metric
//! (scaled to the mesh's units: see [`super::MixedRemesh::metric_lengths`]).

use super::Polyhedron;
use petgraph::unionfind::UnionFind;

/// The most lattice steps an edge class gets (a guard against a tiny or zero `H`).
pub const MAX_STEPS: usize = 100_000;

/// The classes and their integer lengths.
#[derive(Clone, Debug, PartialEq)]
pub struct Classes {
    /// Class of every edge of P.
    pub class_of: Vec<usize>,
    /// Lattice steps of every class.
    pub steps: Vec<usize>,
    /// Mean length of every class's edges (the lengths given to [`Classes::new`]).
    pub mean_length: Vec<f64>,
}

impl Classes {
    /// Joins the classes of `poly`; `lengths` has one entry per edge of P (missing ones count 0).
    pub fn new(poly: &Polyhedron, lengths: &[f64], h: f64) -> Self {
        let ne = poly.edges.len();
        let mut uf = UnionFind::<usize>::new(ne);
        for sides in &poly.face_edges {
            if sides.len() == 4 {
                uf.union(sides[0].0, sides[2].0);
                uf.union(sides[1].0, sides[3].0);
            } else {
                uf.union(sides[0].0, sides[1].0);
                uf.union(sides[1].0, sides[2].0);
            }
        }
        let mut label = vec![usize::MAX; ne];
        let mut class_of = vec![0; ne];
        let mut sum: Vec<f64> = Vec::new();
        let mut count: Vec<usize> = Vec::new();
        for (e, class) in class_of.iter_mut().enumerate() {
            let root = uf.find(e);
            if label[root] == usize::MAX {
                label[root] = sum.len();
                sum.push(0.0);
                count.push(0);
            }
            *class = label[root];
            sum[label[root]] += lengths.get(e).copied().unwrap_or(0.0);
            count[label[root]] += 1;
        }
        let mean_length: Vec<f64> = sum.iter().zip(&count).map(|(s, &c)| s / c as f64).collect();
        // NaN (h = 0 with l = 0) and ∞ are clamped: at least one step, at most MAX_STEPS.
        let steps = mean_length
            .iter()
            .map(|&l| {
                let n = (l / h).round();
                if n.is_nan() { 1 } else { n.clamp(1.0, MAX_STEPS as f64) as usize }
            })
            .collect();
        Self { class_of, steps, mean_length }
    }

    /// Lattice steps along edge `e` of P (0 for an edge the classes were not made for).
    pub fn steps_of(&self, e: usize) -> usize {
        self.class_of.get(e).and_then(|&c| self.steps.get(c)).copied().unwrap_or(0)
    }

    /// Faces of the tessellation: `n·m` per quad (its two classes), `n²` per triangle
    /// (saturating).
    pub fn face_count(&self, poly: &Polyhedron) -> usize {
        poly.face_edges
            .iter()
            .map(|s| {
                let n = self.steps_of(s[0].0);
                if s.len() == 4 { n.saturating_mul(self.steps_of(s[1].0)) } else { n.saturating_mul(n) }
            })
            .fold(0usize, usize::saturating_add)
    }
}
