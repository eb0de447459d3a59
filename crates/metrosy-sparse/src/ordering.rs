//! Fill-reducing orderings kept from one analysis to seed the next.
//!
//! A Newton method on an intrinsic triangulation re-analyses its Hessian after every step that
//! flipped edges, and the field's vertex system after it analyses a Laplacian of the same vertices
//! again. The patterns differ by a few edges, yet each analysis would compute a new approximate
//! minimum degree ordering, which on a mesh costs more than the numeric factorization (amphora,
//! 10k vertices: 5 of the 8 ms of an analysis). An ordering computed once stays a good one for a
//! pattern that differs by a few local flips; it does not for one whose flips run across the mesh
//! (the first steps on a 1M-face torus), where its fill grew many times over. So a seed is reused
//! only when the fill and the work it predicts for the new pattern — the nonzeros `Σ c_j` and
//! the multiply–adds `Σ c_j²` over the column counts `c_j` of the Cholesky factor, counted along
//! the elimination tree's row subtrees — stay within [`SEED_WORK_GROWTH`] of those of the analysis
//! that computed it; otherwise a new ordering is computed and becomes the seed. The count stops as
//! soon as the fill passes the bound: it takes time proportional to the fill it counts, and an
//! uncapped count (faer's) of a bad ordering's 10⁹ nonzeros on the 1M-face torus took seconds —
//! more than the orderings it saved.

use faer::Side;
use faer::perm::PermRef;
use faer::sparse::FaerError;
use faer::sparse::SymbolicSparseColMatRef;
use faer::sparse::linalg::cholesky::{SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky};
use std::sync::Arc;

/// A seed is reused while the factorization work it predicts is at most this multiple of the
/// work of the fresh ordering it came from (an ordering costs about one factorization on a mesh,
/// and a Newton step factorizes once or twice per analysis: 5 % more work keeps the reuse a gain).
pub const SEED_WORK_GROWTH: f64 = 1.05;

/// The elimination order of a system's unknowns from an analysis, to seed another analysis of a
/// pattern on the same unknowns ([`crate::SpdSolver::new_seeded`]).
///
/// It is kept as a rank per unknown of the full system, so a seed from a solver with one set of
/// pinned unknowns serves another: the free unknowns are eliminated in the order of their ranks.
#[derive(Clone, Debug, PartialEq)]
pub struct FillOrdering {
    /// Position of every full unknown in the elimination order (pinned unknowns after the free).
    rank: Arc<[usize]>,
    /// The predicted cost of the analysis whose fresh ordering this is; kept through reuses, so
    /// reuses cannot drift from it.
    cost: Cost,
}

/// What an elimination order costs, from its column counts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Cost {
    /// Nonzeros of the Cholesky factor, diagonal included.
    pub fill: usize,
    /// `Σ c_j²`: the multiply–adds of the factorization, up to lower-order terms.
    pub work: f64,
}

impl FillOrdering {
    /// The ordering of full unknowns whose reduced (free) unknowns `free` were eliminated in the
    /// order `perm_fwd` (`perm_fwd[k]` = the reduced unknown eliminated k-th).
    pub(crate) fn new(size: usize, free: &[usize], pinned: &[usize], perm_fwd: &[usize], cost: Cost) -> Self {
        let mut rank = vec![0; size];
        for (k, &r) in perm_fwd.iter().enumerate() {
            rank[free[r]] = k;
        }
        for (k, &p) in pinned.iter().enumerate() {
            rank[p] = free.len() + k;
        }
        Self { rank: rank.into(), cost }
    }

    /// Number of unknowns of the full system it orders.
    pub fn size(&self) -> usize {
        self.rank.len()
    }

    /// Nonzeros of the Cholesky factor of the analysis that computed this ordering freshly.
    pub fn fill(&self) -> usize {
        self.cost.fill
    }

    /// `Σ c_j²` over that factor's column counts: the work of its factorization.
    pub fn work(&self) -> f64 {
        self.cost.work
    }

    /// The elimination order of the reduced unknowns `free` (indices into the full system, sorted)
    /// by their ranks: `perm_fwd[k]` is the reduced unknown eliminated k-th. `None` when the seed
    /// orders a system of another size.
    pub(crate) fn restricted(&self, size: usize, free: &[usize]) -> Option<Vec<usize>> {
        if self.rank.len() != size {
            return None;
        }
        let mut perm: Vec<usize> = (0..free.len()).collect();
        perm.sort_unstable_by_key(|&r| self.rank[free[r]]);
        Some(perm)
    }

    /// This ordering with the cost of the fresh analysis it came from, for a reuse.
    pub(crate) fn reused(&self, size: usize, free: &[usize], pinned: &[usize], perm_fwd: &[usize]) -> Self {
        Self::new(size, free, pinned, perm_fwd, self.cost)
    }
}

/// The cost of the Cholesky factor of the symmetric matrix whose lower triangle has pattern
/// `lower`, eliminated in the order `perm_fwd`, or `None` as soon as its fill passes `max_fill`.
///
/// The elimination tree (Liu's algorithm, with path compression), then the row subtrees: row `i`
/// of L has a nonzero in column `j` for every node `j` on the tree paths from the entries of row
/// `i` of A up to `i`, so walking them counts every column's nonzeros — in time proportional to
/// the fill counted, which the cap bounds (a bad ordering of a 1M-face mesh predicts 10⁹ nonzeros:
/// counting them all took seconds, more than the ordering it would have saved).
pub(crate) fn predicted_cost(
    lower: SymbolicSparseColMatRef<'_, usize>,
    perm_fwd: &[usize],
    max_fill: usize,
) -> Option<Cost> {
    const NONE: usize = usize::MAX;
    let n = lower.ncols();
    let mut perm_inv = vec![0; n];
    for (k, &r) in perm_fwd.iter().enumerate() {
        perm_inv[r] = k;
    }
    // The permuted matrix's upper triangle by columns: entry (i, j) of the lower triangle becomes
    // (min, max) of the permuted indices, counted then placed (rows within a column unsorted).
    let mut col_ptr = vec![0usize; n + 1];
    for j in 0..n {
        for &i in lower.row_idx_of_col_raw(j) {
            let (a, b) = (perm_inv[i], perm_inv[j]);
            if a != b {
                col_ptr[a.max(b) + 1] += 1;
            }
        }
    }
    for j in 0..n {
        col_ptr[j + 1] += col_ptr[j];
    }
    let mut next = col_ptr.clone();
    let mut rows = vec![0usize; col_ptr[n]];
    for j in 0..n {
        for &i in lower.row_idx_of_col_raw(j) {
            let (a, b) = (perm_inv[i], perm_inv[j]);
            if a != b {
                rows[next[a.max(b)]] = a.min(b);
                next[a.max(b)] += 1;
            }
        }
    }
    let above = |j: usize| &rows[col_ptr[j]..col_ptr[j + 1]];
    let mut parent = vec![NONE; n];
    let mut ancestor = vec![NONE; n];
    for j in 0..n {
        for &k in above(j) {
            let mut r = k;
            while ancestor[r] != NONE && ancestor[r] != j {
                let up = ancestor[r];
                ancestor[r] = j;
                r = up;
            }
            if ancestor[r] == NONE {
                ancestor[r] = j;
                parent[r] = j;
            }
        }
    }
    let mut counts = vec![1usize; n];
    let mut fill = n;
    let mut mark = ancestor;
    mark.fill(NONE);
    for i in 0..n {
        mark[i] = i;
        for &k in above(i) {
            let mut j = k;
            while mark[j] != i {
                mark[j] = i;
                counts[j] += 1;
                fill += 1;
                if fill > max_fill {
                    return None;
                }
                j = parent[j];
            }
        }
    }
    Some(Cost { fill, work: counts.iter().map(|&c| (c as f64) * (c as f64)).sum() })
}

/// The symbolic analysis of the reduced lower-triangle pattern `lower` (the free unknowns `free`
/// of a `size`-unknown system with `pinned` eliminated), seeded by `seed` when its predicted work
/// allows: the analysis, the ordering to seed the next one, and whether the seed was used.
pub(crate) fn analyse(
    lower: SymbolicSparseColMatRef<'_, usize>,
    size: usize,
    free: &[usize],
    pinned: &[usize],
    seed: Option<&FillOrdering>,
) -> Result<(SymbolicCholesky<usize>, FillOrdering, bool), FaerError> {
    let n = free.len();
    let symbolic_with = |ordering: SymmetricOrdering<'_, usize>| {
        factorize_symbolic_cholesky(lower, Side::Lower, ordering, Default::default())
    };
    if let Some((seed, perm_fwd)) = seed.and_then(|s| Some((s, s.restricted(size, free)?))) {
        // Kept only when both the fill (the factor's memory) and the work stay within the
        // growth: the count stops as soon as the fill passes it, which bounds its own time.
        let cap = (SEED_WORK_GROWTH * seed.cost.fill as f64) as usize;
        let cost = predicted_cost(lower, &perm_fwd, cap);
        if cost.is_some_and(|c| c.work <= SEED_WORK_GROWTH * seed.cost.work) {
            let mut perm_inv = vec![0; n];
            for (k, &r) in perm_fwd.iter().enumerate() {
                perm_inv[r] = k;
            }
            let perm = PermRef::new_checked(&perm_fwd, &perm_inv, n);
            let symbolic = symbolic_with(SymmetricOrdering::Custom(perm))?;
            return Ok((symbolic, seed.reused(size, free, pinned, &perm_fwd), true));
        }
    }
    let symbolic = symbolic_with(SymmetricOrdering::Amd)?;
    let perm_fwd: Vec<usize> = match symbolic.perm() {
        Some(p) => p.arrays().0.to_vec(),
        None => (0..n).collect(),
    };
    let cost = predicted_cost(lower, &perm_fwd, usize::MAX).expect("an uncapped count ends");
    Ok((symbolic, FillOrdering::new(size, free, pinned, &perm_fwd, cost), false))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{LaplacianPattern, SpdSolver};
    use metrosy_mesh::shapes;
    use std::collections::BTreeSet;

    fn pattern(level: u32) -> LaplacianPattern {
        let mesh = shapes::icosphere(level);
        let mut p = LaplacianPattern::new(&mesh);
        p.fill(&mesh.edge_data(1.0));
        p
    }

    /// The nonzeros of L and Σ c² by the elimination game: eliminating a vertex joins its later
    /// neighbours.
    fn eliminated_cost(lower: SymbolicSparseColMatRef<'_, usize>, perm_fwd: &[usize]) -> Cost {
        let n = lower.ncols();
        let mut pos = vec![0; n];
        for (k, &r) in perm_fwd.iter().enumerate() {
            pos[r] = k;
        }
        let mut adj: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); n];
        for j in 0..n {
            for &i in lower.row_idx_of_col_raw(j) {
                if i != j {
                    adj[pos[i]].insert(pos[j]);
                    adj[pos[j]].insert(pos[i]);
                }
            }
        }
        let (mut fill, mut work) = (0, 0.0);
        for k in 0..n {
            let later: Vec<usize> = adj[k].iter().copied().filter(|&m| m > k).collect();
            fill += later.len() + 1;
            work += ((later.len() + 1) as f64).powi(2);
            for &a in &later {
                for &b in &later {
                    if a != b {
                        adj[a].insert(b);
                    }
                }
            }
        }
        Cost { fill, work }
    }

    #[test]
    fn predicted_cost_is_the_elimination_games() {
        let p = pattern(1);
        let solver = SpdSolver::new(p.matrix().symbolic(), &[0]).unwrap();
        let lower = solver.reduced.symbolic();
        let n = lower.ncols();
        let amd = solver.symbolic.perm().unwrap().arrays().0.to_vec();
        let reversed: Vec<usize> = (0..n).rev().collect();
        for perm in [amd, (0..n).collect::<Vec<_>>(), reversed] {
            assert_eq!(predicted_cost(lower, &perm, usize::MAX), Some(eliminated_cost(lower, &perm)));
            let cost = eliminated_cost(lower, &perm);
            assert_eq!(predicted_cost(lower, &perm, cost.fill - 1), None);
            assert_eq!(predicted_cost(lower, &perm, cost.fill), Some(cost));
        }
    }

    /// A seed of the same pattern is kept and solves as a fresh analysis does; a seed that would
    /// cost far more (an order by vertex id on a large sphere) or orders another size is not.
    #[test]
    fn seeds_are_kept_only_within_their_work() {
        let p = pattern(3);
        let n = p.matrix().nrows();
        let mut fresh = SpdSolver::new(p.matrix().symbolic(), &[5]).unwrap();
        assert!(!fresh.seeded());
        // Another pin: the seed's ranks still order the free unknowns.
        let mut seeded = SpdSolver::new_seeded(p.matrix().symbolic(), &[7], fresh.ordering()).unwrap();
        assert!(seeded.seeded());
        assert_eq!(seeded.ordering().fill(), fresh.ordering().fill());
        fresh.factorize_values(p.values()).unwrap();
        seeded.factorize_values(p.values()).unwrap();
        // A consistent right-hand side (sum 0) of the singular Laplacian: each pin's solution
        // meets every row, and the two differ by a constant.
        let mut b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let mean = b.iter().sum::<f64>() / n as f64;
        b.iter_mut().for_each(|x| *x -= mean);
        let (x, y) = (fresh.solve(&b).unwrap(), seeded.solve(&b).unwrap());
        // Both solve L x = b up to the gauge: the same up to a constant.
        let shift = x[0] - y[0];
        assert!(x.iter().zip(&y).all(|(a, b)| (a - b - shift).abs() < 1e-9));

        let free: Vec<usize> = (0..n).filter(|&i| i != 5).collect();
        let by_id: Vec<usize> = (0..free.len()).collect();
        let bad = FillOrdering::new(n, &free, &[5], &by_id, fresh.ordering().cost);
        let refused = SpdSolver::new_seeded(p.matrix().symbolic(), &[5], &bad).unwrap();
        assert!(!refused.seeded());
        assert_eq!(refused.ordering().fill(), fresh.ordering().fill());

        let small = SpdSolver::new(pattern(1).matrix().symbolic(), &[0]).unwrap();
        assert!(!SpdSolver::new_seeded(p.matrix().symbolic(), &[5], small.ordering()).unwrap().seeded());
    }
}
