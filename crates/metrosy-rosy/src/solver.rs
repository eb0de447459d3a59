//! A tiny private wrapper around faer's sparse Cholesky, until the metric crate's shared
//! solver lands: factor once, solve many right-hand sides.

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};

/// A sparse symmetric positive definite matrix, factored.
pub(crate) struct SpdSolver {
    llt: Llt<usize, f64>,
    n: usize,
}

impl SpdSolver {
    /// Factors the `n × n` matrix given by `(row, col, value)` triplets (duplicates add up, both
    /// triangles present). `None` if it is not positive definite (or the indices are invalid).
    pub(crate) fn factor(n: usize, triplets: &[(usize, usize, f64)]) -> Option<Self> {
        let t: Vec<Triplet<usize, usize, f64>> = triplets.iter().map(|&(i, j, v)| Triplet::new(i, j, v)).collect();
        let a = SparseColMat::try_new_from_triplets(n, n, &t).ok()?;
        let symbolic = SymbolicLlt::try_new(a.symbolic(), Side::Lower).ok()?;
        let llt = Llt::try_new_with_symbolic(symbolic, a.as_ref(), Side::Lower).ok()?;
        Some(Self { llt, n })
    }
    /// Solves `A x = b`.
    pub(crate) fn solve(&self, b: &[f64]) -> Vec<f64> {
        let mut x = Mat::from_fn(self.n, 1, |i, _| b[i]);
        self.llt.solve_in_place(&mut x);
        (0..self.n).map(|i| x[(i, 0)]).collect()
    }
}
