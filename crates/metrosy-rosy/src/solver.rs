//! A tiny private wrapper around faer's sparse Cholesky, until the metric crate's shared
//! solver lands: analyse a sparsity pattern once, factor new values of it, solve many
//! right-hand sides.

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};

/// The symbolic analysis of one sparsity pattern, given by `(row, col)` pairs in a fixed order.
pub(crate) struct SpdPattern {
    n: usize,
    entries: Vec<(usize, usize)>,
    symbolic: SymbolicLlt<usize>,
}

/// A sparse symmetric positive definite matrix, factored.
pub(crate) struct SpdSolver {
    llt: Llt<usize, f64>,
    n: usize,
}

impl SpdPattern {
    /// Analyses the `n × n` pattern of `entries` (duplicates allowed, both triangles present).
    pub(crate) fn new(n: usize, entries: Vec<(usize, usize)>) -> Option<Self> {
        let a = Self::assemble(n, &entries, &vec![1.0; entries.len()])?;
        let symbolic = SymbolicLlt::try_new(a.symbolic(), Side::Lower).ok()?;
        Some(Self { n, entries, symbolic })
    }
    fn assemble(n: usize, entries: &[(usize, usize)], values: &[f64]) -> Option<SparseColMat<usize, f64>> {
        let t: Vec<Triplet<usize, usize, f64>> =
            entries.iter().zip(values).map(|(&(i, j), &v)| Triplet::new(i, j, v)).collect();
        SparseColMat::try_new_from_triplets(n, n, &t).ok()
    }
    /// Factors the matrix with `values` (one per entry, in the order of the pattern; duplicates
    /// add up). `None` if it is not positive definite.
    pub(crate) fn factor(&self, values: &[f64]) -> Option<SpdSolver> {
        let a = Self::assemble(self.n, &self.entries, values)?;
        let llt = Llt::try_new_with_symbolic(self.symbolic.clone(), a.as_ref(), Side::Lower).ok()?;
        Some(SpdSolver { llt, n: self.n })
    }
}

impl SpdSolver {
    /// Solves `A x = b`.
    pub(crate) fn solve(&self, b: &[f64]) -> Vec<f64> {
        let mut x = Mat::from_fn(self.n, 1, |i, _| b[i]);
        self.llt.solve_in_place(&mut x);
        (0..self.n).map(|i| x[(i, 0)]).collect()
    }
}
