//! From integer T-arc lengths to the pipeline's integer unknowns: every T-arc says that its end
//! node is its start node moved by `length · direction`, carried over the seams it crosses by
//! their transitions. With one integer position per junction (both its coordinates are the
//! iso-values of cones' separatrices, so lattice values), these are integer rows in the cone
//! copies' coordinates, the seam translations and the junctions' positions; eliminated with the
//! seamless constraints, they fix the cone positions and translations by integration along the
//! T-mesh from the pinned cone.

use super::tmesh::{TMesh, TNode};
use super::trace::direction;
use crate::lattice::Lattice;
use crate::layout::SeamlessLayout;

/// Extra integer unknowns and rows for the quantization's elimination.
#[derive(Clone, Debug, PartialEq)]
pub struct IntegerRows {
    /// Extra unknowns, numbered after the layout's (two per junction).
    pub extra: usize,
    /// Rows `Σ c_i x_i = b`, in absolute unknown indices.
    pub rows: Vec<(Vec<(usize, f64)>, f64)>,
}

/// An affine expression of the unknowns: terms and constant.
type Expr = (Vec<(usize, f64)>, f64);

fn merged(mut terms: Vec<(usize, f64)>) -> Vec<(usize, f64)> {
    terms.sort_unstable_by_key(|t| t.0);
    let mut out: Vec<(usize, f64)> = Vec::with_capacity(terms.len());
    for (j, c) in terms {
        match out.last_mut() {
            Some(last) if last.0 == j => last.1 += c,
            _ => out.push((j, c)),
        }
    }
    out.retain(|t| t.1 != 0.0);
    out
}

/// `Σ_m m[k][m] · e_m` for an integer matrix.
fn apply(m: [[i64; 2]; 2], e: &[Expr; 2]) -> [Expr; 2] {
    [0, 1].map(|k| {
        let mut terms = Vec::new();
        let mut c = 0.0;
        for (mm, ex) in e.iter().enumerate() {
            let f = m[k][mm] as f64;
            if f != 0.0 {
                terms.extend(ex.0.iter().map(|&(j, a)| (j, a * f)));
                c += f * ex.1;
            }
        }
        (merged(terms), c)
    })
}

/// The rows of `tmesh` with `lengths`, in the unknowns of the quantization of `layout`:
/// `y(copy, k) = 2·copy + k`, `τ(arc, k) = 2·copies + 2·arc + k`, then two per junction node.
pub fn integer_rows(layout: &SeamlessLayout, tmesh: &TMesh, lengths: &[i64]) -> IntegerRows {
    let nc = layout.num_copies();
    let na = layout.cut.arcs.len();
    let base = 2 * nc + 2 * na;
    let cones = tmesh.nodes.iter().filter(|n| matches!(n, TNode::Cone { .. })).count();
    // Junctions only: a cone node's position is its copy at a corner (`from_corner`), and every
    // T-arc ends at a junction by construction.
    let node_var = |n: usize, k: usize| base + 2 * n.saturating_sub(cones) + k;
    let tau = |a: usize, k: usize| 2 * nc + 2 * a + k;
    let mut rows = Vec::with_capacity(2 * tmesh.arcs.len());
    for (a, arc) in tmesh.arcs.iter().enumerate() {
        // The start's position: a cone's copy at the corner left through, or a junction's.
        let start: [Expr; 2] = match (tmesh.nodes[arc.from], arc.from_corner) {
            (TNode::Cone { .. }, Some(corner)) => {
                let c = layout.copy_of_corner[corner.index()] as usize;
                [0, 1].map(|k| (vec![(2 * c + k, 1.0)], 0.0))
            }
            _ => [0, 1].map(|k| (vec![(node_var(arc.from, k), 1.0)], 0.0)),
        };
        let d = direction(arc.dir) * lengths[a] as f64;
        let mut pos = [(start[0].0.clone(), d.x), (start[1].0.clone(), d.y)];
        for seam in &arc.seams {
            let s = seam.arc as usize;
            let r = layout.transitions[s].rotation;
            if seam.to_right {
                // y_R = M⁻¹ (y_L − τ).
                let shifted = [0, 1].map(|k| {
                    let mut t = pos[k].0.clone();
                    t.push((tau(s, k), -1.0));
                    (merged(t), pos[k].1)
                });
                pos = apply(Lattice::Square.rotation(-r), &shifted);
            } else {
                // y_L = M y_R + τ.
                pos = apply(Lattice::Square.rotation(r), &pos);
                for (k, p) in pos.iter_mut().enumerate() {
                    p.0.push((tau(s, k), 1.0));
                    p.0 = merged(std::mem::take(&mut p.0));
                }
            }
        }
        // The end is a junction (separatrices stop at junctions only).
        for (k, p) in pos.into_iter().enumerate() {
            let mut row: Vec<(usize, f64)> = p.0.into_iter().map(|(j, c)| (j, -c)).collect();
            row.push((node_var(arc.to, k), 1.0));
            rows.push((merged(row), p.1));
        }
    }
    IntegerRows { extra: 2 * (tmesh.nodes.len() - cones), rows }
}
