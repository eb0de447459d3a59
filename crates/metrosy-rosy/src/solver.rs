//! A tiny private wrapper around faer's sparse Cholesky, until the metric crate's shared
//! solver lands: analyse a sparsity pattern once, factor new values of it, solve many
//! right-hand sides.

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat, Triplet};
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

/// A fixed sparsity pattern in compressed-column form (both triangles), analysed once; values
/// of it are factored straight from a slice in the pattern's own order, without assembling and
/// sorting triplets.
pub(crate) struct FixedPattern {
    matrix: SymbolicSparseColMat<usize>,
    symbolic: SymbolicLlt<usize>,
}

impl FixedPattern {
    /// Analyses the `n × n` pattern with column pointers `col_ptr` (length n + 1) and row
    /// indices `row_idx`, strictly increasing within each column. `None` if the arrays do not
    /// describe such a pattern or the analysis fails.
    pub(crate) fn new(n: usize, col_ptr: Vec<usize>, row_idx: Vec<usize>) -> Option<Self> {
        let valid = col_ptr.len() == n + 1
            && col_ptr.first() == Some(&0)
            && col_ptr.last() == Some(&row_idx.len())
            && col_ptr.windows(2).all(|w| w[0] <= w[1])
            && col_ptr.windows(2).all(|w| {
                let rows = &row_idx[w[0]..w[1]];
                rows.iter().all(|&i| i < n) && rows.windows(2).all(|r| r[0] < r[1])
            });
        if !valid {
            return None;
        }
        let matrix = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        let symbolic = SymbolicLlt::try_new(matrix.as_ref(), Side::Lower).ok()?;
        Some(Self { matrix, symbolic })
    }
    /// Row indices, column by column.
    pub(crate) fn row_idx(&self) -> &[usize] {
        self.matrix.row_idx()
    }
    /// Factors the matrix with `values` (one per stored entry, in the order of
    /// [`row_idx`](Self::row_idx)), reusing the symbolic analysis. `None` if the count is wrong
    /// or the matrix is not positive definite.
    pub(crate) fn factor(&self, values: &[f64]) -> Option<SpdSolver> {
        if values.len() != self.matrix.row_idx().len() {
            return None;
        }
        let a = SparseColMatRef::new(self.matrix.as_ref(), values);
        let llt = Llt::try_new_with_symbolic(self.symbolic.clone(), a, Side::Lower).ok()?;
        Some(SpdSolver { llt, n: self.matrix.nrows() })
    }
}

impl SpdSolver {
    /// Solves `A x = b` in place (`b.len()` must be the order of the matrix).
    pub(crate) fn solve_in_place(&self, b: &mut [f64]) {
        let n = self.n;
        let mut x = faer::MatMut::from_column_major_slice_mut(b, n, 1);
        self.llt.solve_in_place(x.as_mut());
    }
    /// Solves `A x = b`.
    pub(crate) fn solve(&self, b: &[f64]) -> Vec<f64> {
        let mut x = Mat::from_fn(self.n, 1, |i, _| b[i]);
        self.llt.solve_in_place(&mut x);
        (0..self.n).map(|i| x[(i, 0)]).collect()
    }
}
