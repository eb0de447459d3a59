//! Integer classes of P's edges: the sides that must carry the same number of lattice steps
//! (opposite sides of a quad, all three sides of a triangle) joined by union-find, each class
//! with `n_c = max(1, round(mean length / H))` over its edges' lengths in the flat cone metric
//! (scaled to the mesh's units: see [`super::MixedRemesh::metric_lengths`]).

use super::Polyhedron;
use petgraph::unionfind::UnionFind;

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
    /// Joins the classes of `poly`; `lengths` has one entry per edge of P.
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
        for e in 0..ne {
            let root = uf.find(e);
            if label[root] == usize::MAX {
                label[root] = sum.len();
                sum.push(0.0);
                count.push(0);
            }
            class_of[e] = label[root];
            sum[label[root]] += lengths[e];
            count[label[root]] += 1;
        }
        let mean_length: Vec<f64> = sum.iter().zip(&count).map(|(s, &c)| s / c as f64).collect();
        let steps = mean_length.iter().map(|&l| ((l / h).round() as usize).max(1)).collect();
        Self { class_of, steps, mean_length }
    }

    /// Lattice steps along edge `e` of P.
    pub fn steps_of(&self, e: usize) -> usize {
        self.steps[self.class_of[e]]
    }

    /// Faces of the tessellation: `n·m` per quad (its two classes), `n²` per triangle.
    pub fn face_count(&self, poly: &Polyhedron) -> usize {
        poly.face_edges
            .iter()
            .map(|s| {
                let n = self.steps_of(s[0].0);
                if s.len() == 4 { n * self.steps_of(s[1].0) } else { n * n }
            })
            .sum()
    }
}
