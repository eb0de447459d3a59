//! Integer T-arc lengths (QGP's quantization): per T-face the opposite sides' sums equal, every
//! length ≥ 0, no chain of zero-length arcs joining two cones (that would put two cones on one
//! lattice point), as close as found to the unquantized lengths in least squares.
//!
//! The face constraints are eliminated exactly (unit pivots, [`Elimination`]), leaving free
//! lengths of which every length is an integer combination. Those are rounded greedily with
//! re-solves on the dense normal matrix of the free lengths (a few hundred at most: the T-mesh
//! is cone-sized, not mesh-sized). The inequalities are enforced by repair rounds, a
//! simplification of the paper's solver: every negative length, or (when none is) the longest
//! arc of every zero chain between two cones, gets 8× the weight and a target of at least 1/2
//! (resp. 1), and the rounding is redone, at most [`REPAIR_ROUNDS`] times.

use super::error::QgpError;
use super::tmesh::{TMesh, TNode};
use crate::RemeshError;
use crate::constraints::{Elimination, Form};
use metrosy_mesh::nalgebra::{DMatrix, DVector};
use std::collections::VecDeque;

/// Repair rounds of the inequalities before giving up.
pub const REPAIR_ROUNDS: usize = 40;

/// Integer lengths of a T-mesh's arcs.
#[derive(Clone, Debug, PartialEq)]
pub struct Lengths {
    /// One per T-arc.
    pub lengths: Vec<i64>,
    /// Free lengths left by the face constraints.
    pub free: usize,
    /// Repair rounds made (0: the first rounding was valid).
    pub repairs: usize,
}

/// The violated inequalities: every negative length, and (when there is none) one arc of every
/// zero chain found from a cone to another — the chain's longest unquantized arc — with the value
/// and what is violated, and the least target the repair gives the arc.
fn violations(tmesh: &TMesh, lengths: &[i64]) -> Vec<(usize, i64, &'static str, f64)> {
    let negative: Vec<_> =
        (0..lengths.len()).filter(|&a| lengths[a] < 0).map(|a| (a, lengths[a], "a negative length", 0.5)).collect();
    if !negative.is_empty() {
        return negative;
    }
    // Zero chains: breadth-first through zero arcs from every cone.
    let n = tmesh.nodes.len();
    let mut adj: Vec<Vec<(usize, usize)>> = vec![Vec::new(); n];
    for (a, arc) in tmesh.arcs.iter().enumerate() {
        if lengths[a] == 0 {
            adj[arc.from].push((arc.to, a));
            adj[arc.to].push((arc.from, a));
        }
    }
    let mut out = Vec::new();
    // (arc reached by) per node, for the current root's search.
    let mut seen: Vec<Option<usize>> = vec![None; n];
    let mut done = vec![false; n];
    for (root, node) in tmesh.nodes.iter().enumerate() {
        if !matches!(node, TNode::Cone { .. }) || done[root] {
            continue;
        }
        let mut visited = vec![root];
        seen[root] = Some(usize::MAX);
        let mut queue = VecDeque::from([root]);
        while let Some(x) = queue.pop_front() {
            for &(y, a) in &adj[x] {
                if seen[y].is_some() {
                    continue;
                }
                seen[y] = Some(a);
                visited.push(y);
                if matches!(tmesh.nodes[y], TNode::Cone { .. }) {
                    // The chain back to the root: repair its longest unquantized arc.
                    let mut best = a;
                    let mut z = y;
                    while let Some(b) = seen[z].filter(|&b| b != usize::MAX) {
                        if tmesh.arcs[b].length > tmesh.arcs[best].length {
                            best = b;
                        }
                        let arc = &tmesh.arcs[b];
                        z = if arc.from == z { arc.to } else { arc.from };
                    }
                    out.push((best, 0, "a zero chain joins two cones", 1.0));
                }
                queue.push_back(y);
            }
        }
        for v in visited {
            done[v] = true;
            seen[v] = None;
        }
    }
    out
}

/// Chooses integer lengths for `tmesh`.
pub fn integer_lengths(tmesh: &TMesh) -> Result<Lengths, RemeshError> {
    let na = tmesh.arcs.len();
    let mut elim = Elimination::new(vec![true; na]);
    for f in &tmesh.faces {
        for s in 0..2 {
            let mut row: Vec<(usize, f64)> = f.sides[s].iter().map(|&(a, _)| (a, 1.0)).collect();
            row.extend(f.sides[s + 2].iter().map(|&(a, _)| (a, -1.0)));
            elim.add(&row, 0.0)?;
        }
    }
    let free = elim.free();
    let mut index = vec![usize::MAX; na];
    for (i, &v) in free.iter().enumerate() {
        index[v] = i;
    }
    let forms: Vec<Form> = (0..na).map(|a| elim.form(a)).collect();
    let mut weight = vec![1.0; na];
    let mut target: Vec<f64> = tmesh.arcs.iter().map(|a| a.length).collect();
    let mut repairs = 0;
    loop {
        let values = round_greedily(&forms, &index, free.len(), &weight, &target)?;
        let mut x = vec![0.0; na];
        for (i, &v) in free.iter().enumerate() {
            x[v] = values[i];
        }
        let lengths: Vec<i64> = forms.iter().map(|f| f.eval(&x).round() as i64).collect();
        let bad = violations(tmesh, &lengths);
        let Some(&(arc, value, what, _)) = bad.first() else {
            return Ok(Lengths { lengths, free: free.len(), repairs });
        };
        if repairs == REPAIR_ROUNDS {
            return Err(QgpError::Lengths { rounds: repairs, what, arc, value }.into());
        }
        for (a, _, _, at_least) in bad {
            weight[a] *= 8.0;
            target[a] = target[a].max(at_least);
        }
        repairs += 1;
    }
}

/// Greedy rounding of the free lengths (one per `index` slot) of
/// `Σ_a weight_a (form_a − target_a)²`: solve, fix the value nearest to an integer, re-solve.
fn round_greedily(
    forms: &[Form],
    index: &[usize],
    n: usize,
    weight: &[f64],
    target: &[f64],
) -> Result<Vec<f64>, RemeshError> {
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut b = DVector::<f64>::zeros(n);
    for (k, f) in forms.iter().enumerate() {
        let terms: Vec<(usize, f64)> = f.terms.iter().map(|&(j, c)| (index[j as usize], c)).collect();
        for &(p, cp) in &terms {
            b[p] += weight[k] * cp * (target[k] - f.constant);
            for &(q, cq) in &terms {
                a[(p, q)] += weight[k] * cp * cq;
            }
        }
    }
    let mut fixed: Vec<Option<f64>> = vec![None; n];
    loop {
        let open: Vec<usize> = (0..n).filter(|&j| fixed[j].is_none()).collect();
        let mut cur: Vec<f64> = fixed.iter().map(|x| x.unwrap_or(0.0)).collect();
        if open.is_empty() {
            return Ok(cur);
        }
        let m = open.len();
        let mut sub = DMatrix::<f64>::zeros(m, m);
        let mut r = DVector::<f64>::zeros(m);
        for (p, &j) in open.iter().enumerate() {
            r[p] = b[j] - (0..n).filter_map(|l| fixed[l].map(|x| a[(j, l)] * x)).sum::<f64>();
            for (q, &l) in open.iter().enumerate() {
                sub[(p, q)] = a[(j, l)];
            }
        }
        let sol = sub.cholesky().ok_or(QgpError::Singular { free: n })?.solve(&r);
        for (p, &j) in open.iter().enumerate() {
            cur[j] = sol[p];
        }
        let best = open.iter().map(|&j| (cur[j] - cur[j].round()).abs()).fold(f64::INFINITY, f64::min);
        for &j in &open {
            if (cur[j] - cur[j].round()).abs() <= best.max(1e-6) {
                fixed[j] = Some(cur[j].round());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quantize::qgp::tmesh::{TArc, TFace};
    use metrosy_mesh::VertexId;

    fn arc(from: usize, to: usize, length: f64) -> TArc {
        TArc {
            from,
            to,
            from_angle: 0,
            to_angle: 0,
            length,
            dir: 0,
            from_corner: None,
            seams: Vec::new(),
            separatrix: 0,
        }
    }

    /// One rectangle whose corners are four cones, 0.3 × 2: rounding alone makes the short
    /// sides 0, a zero chain between two cones; the repair makes them 1.
    #[test]
    fn a_zero_chain_between_cones_is_repaired() {
        let nodes = (0..4).map(|i| TNode::Cone { vertex: VertexId::new(i), index: i }).collect();
        let arcs = vec![arc(0, 1, 0.3), arc(1, 2, 2.0), arc(3, 2, 0.3), arc(0, 3, 2.0)];
        let faces = vec![TFace { sides: [vec![(0, true)], vec![(1, true)], vec![(2, false)], vec![(3, false)]] }];
        let t = TMesh { nodes, arcs, faces };
        let l = integer_lengths(&t).unwrap();
        assert_eq!(l.lengths, vec![1, 2, 1, 2]);
        assert!(l.repairs >= 1);
        // Without cones at its ends the same short side may be 0.
        let mut junctions = t.clone();
        junctions.nodes[1] = TNode::Junction { face: metrosy_mesh::FaceId(0) };
        junctions.nodes[2] = TNode::Junction { face: metrosy_mesh::FaceId(0) };
        let l = integer_lengths(&junctions).unwrap();
        assert_eq!((l.lengths, l.repairs), (vec![0, 2, 0, 2], 0));
    }
}
