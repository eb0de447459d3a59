//! Fill-reducing orderings kept from one analysis to seed the next.
//!
//! A Newton method on an intrinsic triangulation re-analyses its Hessian after every step that
//! flipped edges, and the field's vertex system after it analyses a Laplacian of the same vertices
//! again. The patterns differ by a few edges, yet each analysis would compute a new approximate
//! minimum degree ordering, which on a mesh costs more than the numeric factorization (amphora,
//! 10k vertices: 5 of the 8 ms of an analysis). An ordering computed once stays a good one for a
//! pattern that differs by a few local flips; it does not for one whose flips run across the mesh
//! (the first steps on a 1M-face torus), where its fill grew many times over. So a seed is reused
//! only when the fill it predicts for the new pattern — the column counts of the Cholesky factor,
//! computed from the elimination tree in time linear in the pattern — stays within
//! [`SEED_FILL_GROWTH`] of the fill of the analysis that computed it; otherwise a new ordering is
//! computed and becomes the seed.

use faer::Side;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::perm::PermRef;
use faer::sparse::FaerError;
use faer::sparse::SymbolicSparseColMatRef;
use faer::sparse::linalg::cholesky::{SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky, simplicial};
use std::sync::Arc;

/// A seed is reused while the fill it predicts is at most this multiple of the fill of the fresh
/// ordering it came from. (A factorization's time grows faster than its fill, and an ordering
/// costs about one factorization: 10% more fill keeps the reuse a gain.)
pub const SEED_FILL_GROWTH: f64 = 1.1;

/// The elimination order of a system's unknowns from an analysis, to seed another analysis of a
/// pattern on the same unknowns ([`crate::SpdSolver::new_seeded`]).
///
/// It is kept as a rank per unknown of the full system, so a seed from a solver with one set of
/// pinned unknowns serves another: the free unknowns are eliminated in the order of their ranks.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FillOrdering {
    /// Position of every full unknown in the elimination order (pinned unknowns after the free).
    rank: Arc<[usize]>,
    /// Nonzeros of the Cholesky factor (diagonal included) of the analysis whose fresh ordering
    /// this is; kept through reuses, so reuses cannot drift from it.
    fill: usize,
}

impl FillOrdering {
    /// The ordering of full unknowns whose reduced (free) unknowns `free` were eliminated in the
    /// order `perm_fwd` (`perm_fwd[k]` = the reduced unknown eliminated k-th).
    pub(crate) fn new(size: usize, free: &[usize], pinned: &[usize], perm_fwd: &[usize], fill: usize) -> Self {
        let mut rank = vec![0; size];
        for (k, &r) in perm_fwd.iter().enumerate() {
            rank[free[r]] = k;
        }
        for (k, &p) in pinned.iter().enumerate() {
            rank[p] = free.len() + k;
        }
        Self { rank: rank.into(), fill }
    }

    /// Number of unknowns of the full system it orders.
    pub fn size(&self) -> usize {
        self.rank.len()
    }

    /// Nonzeros of the Cholesky factor of the analysis that computed this ordering freshly.
    pub fn fill(&self) -> usize {
        self.fill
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

    /// This ordering with the fill of the fresh analysis it came from, for a reuse.
    pub(crate) fn reused(&self, size: usize, free: &[usize], pinned: &[usize], perm_fwd: &[usize]) -> Self {
        Self::new(size, free, pinned, perm_fwd, self.fill)
    }
}

/// The nonzeros of the Cholesky factor (diagonal included) of the symmetric matrix whose lower
/// triangle has pattern `lower`, eliminated in the order `perm_fwd`: the sum of the column counts
/// of faer's elimination-tree analysis, in time linear in the pattern.
pub(crate) fn predicted_fill(lower: SymbolicSparseColMatRef<'_, usize>, perm_fwd: &[usize]) -> usize {
    let n = lower.ncols();
    let mut perm_inv = vec![0; n];
    for (k, &r) in perm_fwd.iter().enumerate() {
        perm_inv[r] = k;
    }
    // The permuted matrix's upper triangle by columns: entry (i, j) of the lower triangle becomes
    // (min, max) of the permuted indices, counted then placed (rows within a column unsorted).
    let mut counts = vec![0usize; n + 1];
    for j in 0..n {
        for &i in lower.row_idx_of_col_raw(j) {
            counts[perm_inv[i].max(perm_inv[j]) + 1] += 1;
        }
    }
    for j in 0..n {
        counts[j + 1] += counts[j];
    }
    let col_ptr = counts.clone();
    let mut next = counts;
    let mut row_idx = vec![0usize; col_ptr[n]];
    for j in 0..n {
        for &i in lower.row_idx_of_col_raw(j) {
            let (a, b) = (perm_inv[i], perm_inv[j]);
            let (row, col) = (a.min(b), a.max(b));
            row_idx[next[col]] = row;
            next[col] += 1;
        }
    }
    let upper = SymbolicSparseColMatRef::new_unsorted_checked(n, n, &col_ptr, None, &row_idx);
    let mut etree = vec![0isize; n];
    let mut col_counts = vec![0usize; n];
    let Ok(mut scratch) =
        MemBuffer::try_new(simplicial::prefactorize_symbolic_cholesky_scratch::<usize>(n, row_idx.len()))
    else {
        // Out of memory for n indices: report no prediction, which refuses the seed.
        return usize::MAX;
    };
    simplicial::prefactorize_symbolic_cholesky(&mut etree, &mut col_counts, upper, MemStack::new(&mut scratch));
    col_counts.iter().sum()
}

/// The symbolic analysis of the reduced lower-triangle pattern `lower` (the free unknowns `free`
/// of a `size`-unknown system with `pinned` eliminated), seeded by `seed` when its predicted fill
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
        let fill = predicted_fill(lower, &perm_fwd);
        if (fill as f64) <= SEED_FILL_GROWTH * seed.fill as f64 {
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
    let fill = predicted_fill(lower, &perm_fwd);
    Ok((symbolic, FillOrdering::new(size, free, pinned, &perm_fwd, fill), false))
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

    /// The nonzeros of L by the elimination game: eliminating a vertex joins its later neighbours.
    fn eliminated_fill(lower: SymbolicSparseColMatRef<'_, usize>, perm_fwd: &[usize]) -> usize {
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
        let mut fill = 0;
        for k in 0..n {
            let later: Vec<usize> = adj[k].iter().copied().filter(|&m| m > k).collect();
            fill += later.len() + 1;
            for &a in &later {
                for &b in &later {
                    if a != b {
                        adj[a].insert(b);
                    }
                }
            }
        }
        fill
    }

    #[test]
    fn predicted_fill_is_the_elimination_games() {
        let p = pattern(1);
        let solver = SpdSolver::new(p.matrix().symbolic(), &[0]).unwrap();
        let lower = solver.reduced.symbolic();
        let n = lower.ncols();
        let amd = solver.symbolic.perm().unwrap().arrays().0.to_vec();
        let reversed: Vec<usize> = (0..n).rev().collect();
        for perm in [amd, (0..n).collect::<Vec<_>>(), reversed] {
            assert_eq!(predicted_fill(lower, &perm), eliminated_fill(lower, &perm));
        }
    }

    /// A seed of the same pattern is kept and solves as a fresh analysis does; a seed that would
    /// fill far more (an order by vertex id on a large sphere) or orders another size is not.
    #[test]
    fn seeds_are_kept_only_within_their_fill() {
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
        let bad = FillOrdering::new(n, &free, &[5], &by_id, fresh.ordering().fill());
        let refused = SpdSolver::new_seeded(p.matrix().symbolic(), &[5], &bad).unwrap();
        assert!(!refused.seeded());
        assert_eq!(refused.ordering().fill(), fresh.ordering().fill());

        let small = SpdSolver::new(pattern(1).matrix().symbolic(), &[0]).unwrap();
        assert!(!SpdSolver::new_seeded(p.matrix().symbolic(), &[5], small.ordering()).unwrap().seeded());
    }
}
