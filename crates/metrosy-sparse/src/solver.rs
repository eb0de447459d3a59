//! A sparse symmetric positive definite solver with pinned (Dirichlet) unknowns, over faer's
//! supernodal Cholesky.
//!
//! Newton methods on meshes solve one system per iteration whose sparsity pattern never changes
//! (the cotan Laplacian of the current metric). [`SpdSolver`] therefore splits the work:
//! [`SpdSolver::new`] fixes the pattern, the pinned unknowns and the map from the full matrix to
//! the reduced one, and runs the symbolic analysis (ordering, elimination tree) once;
//! [`SpdSolver::factorize`] only copies new values into the reduced matrix and factorizes them
//! numerically; [`SpdSolver::solve`] and friends then solve for any number of right-hand sides.
//!
//! The factor's storage is kept between factorizations, so a Newton iteration allocates nothing
//! of the factor's size. How many threads faer may use is the
//! caller's choice ([`SpdSolver::with_parallelism`], which needs faer's `rayon` feature for
//! more than one); the default is one thread: on the 2-core machine of `docs/PROFILING.md` two
//! threads made a 1.3M-face factorization slower, not faster.

use crate::ordering::{self, FillOrdering};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltError;
use faer::sparse::linalg::cholesky::{LltRef, SymbolicCholesky};
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};
use std::sync::Arc;

/// A failure of [`SpdSolver`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SolverError {
    /// A pattern given by columns is not valid compressed-column storage.
    #[error("column {column} of the {size} × {size} pattern is invalid: {why}")]
    BadPattern {
        /// The first invalid column.
        column: usize,
        /// The matrix size.
        size: usize,
        /// What is wrong.
        why: &'static str,
    },
    /// The matrix is not square.
    #[error("the matrix is {rows} × {cols}, not square")]
    NotSquare {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// A pinned index is not a row of the matrix.
    #[error("pinned unknown {index} is out of range for a {size} × {size} matrix")]
    PinnedOutOfRange {
        /// The index.
        index: usize,
        /// The matrix size.
        size: usize,
    },
    /// The values given to [`SpdSolver::factorize`] do not fit the pattern of [`SpdSolver::new`].
    #[error(
        "the matrix has {got} stored entries in a {size} × {size} pattern, expected the {expected} of the analysed pattern"
    )]
    PatternMismatch {
        /// Stored entries expected.
        expected: usize,
        /// Stored entries given.
        got: usize,
        /// Matrix size given.
        size: usize,
    },
    /// A stored value is not finite.
    #[error("entry ({row}, {col}) of the matrix is {value}")]
    NonFiniteEntry {
        /// Row.
        row: usize,
        /// Column.
        col: usize,
        /// The value.
        value: f64,
    },
    /// The reduced matrix is not positive definite.
    #[error(
        "the matrix is not positive definite: the Cholesky pivot at elimination step {pivot} is not positive{}",
        match .column { Some(c) => format!(" (unknown {c} has diagonal {:e})", .diagonal), None => String::new() }
    )]
    NotPositiveDefinite {
        /// Position of the failing pivot in faer's fill-reducing elimination order.
        pivot: usize,
        /// The first free unknown (index in the full matrix) whose diagonal entry is not
        /// positive, if there is one (an unreferenced vertex left free, a negated matrix). `None`
        /// when every diagonal is positive but the matrix is still singular or indefinite, as the
        /// Laplacian of a closed component with no pinned vertex.
        column: Option<usize>,
        /// Its diagonal value (`0` when `column` is `None`).
        diagonal: f64,
    },
    /// A right-hand side or a vector of pinned values has the wrong length.
    #[error("a vector of length {got} was given for {expected} unknowns")]
    VectorLength {
        /// Length given.
        got: usize,
        /// Length expected.
        expected: usize,
    },
    /// [`SpdSolver::solve`] was called before a successful [`SpdSolver::factorize`].
    #[error("the solver has no numeric factorization yet")]
    NotFactorized,
    /// faer failed for a reason other than the matrix (index overflow, out of memory).
    #[error("sparse Cholesky failed: {0}")]
    Faer(String),
}

/// A coupling entry `A[free row, pinned col]`, moved to the right-hand side for Dirichlet values.
#[derive(Clone, Copy, Debug)]
struct Coupling {
    reduced_row: usize,
    full_position: usize,
    pinned_col: usize,
}

/// Solves `A x = b` for a sparse symmetric positive definite `A` (faer `SparseColMat<usize, f64>`,
/// both triangles stored), with some unknowns pinned to given values.
///
/// Pinned unknowns are eliminated: the free block `A_ff` (its lower triangle) is what is
/// factorized, and `A_fp x_p` moves to the right-hand side. The map from the full matrix to the
/// reduced one is built once, so refactorizing new values with the same pattern costs one copy
/// and one numeric Cholesky factorization; the symbolic analysis is never repeated.
///
/// ```
/// use faer::sparse::{SparseColMat, Triplet};
/// use metrosy_sparse::SpdSolver;
///
/// // The path Laplacian on 3 vertices, pinned at vertex 0 (u_0 = 1).
/// let t = |i, j, v| Triplet::new(i, j, v);
/// let a = SparseColMat::<usize, f64>::try_new_from_triplets(
///     3, 3, &[t(0, 0, 1.0), t(1, 1, 2.0), t(2, 2, 1.0), t(0, 1, -1.0), t(1, 0, -1.0), t(1, 2, -1.0), t(2, 1, -1.0)],
/// ).unwrap();
/// let mut solver = SpdSolver::new(a.symbolic(), &[0]).unwrap();
/// solver.factorize(a.as_ref()).unwrap();
/// let x = solver.solve_with_pinned(&[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0]).unwrap();
/// assert!(x.iter().all(|&xi| (xi - 1.0).abs() < 1e-12));
/// ```
#[derive(Clone, Debug)]
pub struct SpdSolver {
    size: usize,
    full_col_ptr: Vec<usize>,
    full_row_idx: Vec<usize>,
    /// Reduced index of every full unknown, `usize::MAX` when pinned.
    reduced_of: Vec<usize>,
    /// Full index of every reduced unknown.
    free: Vec<usize>,
    pinned: Vec<usize>,
    /// Lower triangle of the free block; its values are refilled by `factorize`.
    pub(crate) reduced: SparseColMat<usize, f64>,
    /// For every stored entry of `reduced`, its position in the full matrix's values.
    source: Vec<usize>,
    couplings: Vec<Coupling>,
    /// `A[free row, pinned col]` of the last factorized values, one per coupling.
    coupling_values: Vec<f64>,
    /// Shared by clones: the analysis does not change with the values.
    pub(crate) symbolic: Arc<SymbolicCholesky<usize>>,
    /// Values of the Cholesky factor L, valid when `factorized`.
    factor: Vec<f64>,
    factorized: bool,
    parallelism: Par,
    /// The elimination order of the analysis, to seed the next one.
    ordering: FillOrdering,
    /// Whether the ordering came from a seed.
    seeded: bool,
}

/// The sparse Laplacian-type solver of the metric and holonomy crates; another name for [`SpdSolver`].
pub type LaplacianSolver = SpdSolver;

impl SpdSolver {
    /// [`SpdSolver::new`] for a pattern given as compressed columns of an `n × n` symmetric
    /// matrix (both triangles stored): column `j` holds rows `row_idx[col_ptr[j]..col_ptr[j+1]]`,
    /// strictly increasing and below `n`. For callers that build their own pattern (a face
    /// Laplacian) without depending on faer.
    pub fn from_columns(
        n: usize,
        col_ptr: Vec<usize>,
        row_idx: Vec<usize>,
        pinned: &[usize],
    ) -> Result<Self, SolverError> {
        Self::from_columns_seeded(n, col_ptr, row_idx, pinned, None)
    }

    /// [`SpdSolver::from_columns`] seeded as [`SpdSolver::new_seeded`] by an earlier analysis's
    /// ordering, if given.
    pub fn from_columns_seeded(
        n: usize,
        col_ptr: Vec<usize>,
        row_idx: Vec<usize>,
        pinned: &[usize],
        seed: Option<&FillOrdering>,
    ) -> Result<Self, SolverError> {
        let bad = |column: usize, why: &'static str| SolverError::BadPattern { column, size: n, why };
        if col_ptr.len() != n + 1 || col_ptr.first() != Some(&0) || col_ptr.last() != Some(&row_idx.len()) {
            return Err(bad(0, "col_ptr must have n + 1 entries from 0 to the number of rows stored"));
        }
        for j in 0..n {
            let (a, b) = (col_ptr[j], col_ptr[j + 1]);
            if a > b {
                return Err(bad(j, "col_ptr decreases"));
            }
            let rows = &row_idx[a..b];
            if rows.iter().any(|&r| r >= n) {
                return Err(bad(j, "a row index is out of range"));
            }
            if rows.windows(2).any(|w| w[0] >= w[1]) {
                return Err(bad(j, "row indices are not strictly increasing"));
            }
        }
        let symbolic = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        Self::analysed(symbolic.as_ref(), pinned, seed)
    }

    /// The vertex Laplacian of `weights` on `mesh` (`L_ii = Σ_j w_ij`, `L_ij = −w_ij`) with
    /// `pinned` eliminated, analysed and factorized: for one-off solves (each new pattern is a
    /// fresh analysis; reuse a [`LaplacianPattern`](crate::LaplacianPattern) and
    /// [`factorize_values`](Self::factorize_values) for many sets of weights).
    ///
    /// ```
    /// use metrosy_mesh::shapes;
    /// use metrosy_sparse::SpdSolver;
    /// let sphere = shapes::icosphere(2);
    /// let solver = SpdSolver::laplacian(&sphere, &sphere.edge_data(1.0), &[0]).unwrap();
    /// let mut rhs = vec![1.0; sphere.num_vertices()];
    /// rhs[0] = 0.0;
    /// assert_eq!(solver.solve(&rhs).unwrap()[0], 0.0);
    /// ```
    pub fn laplacian(
        mesh: &metrosy_mesh::HalfedgeMesh,
        weights: &metrosy_mesh::EdgeData<f64>,
        pinned: &[usize],
    ) -> Result<Self, SolverError> {
        let mut pattern = crate::LaplacianPattern::new(mesh);
        pattern.fill(weights);
        let mut solver = Self::new(pattern.matrix().symbolic(), pinned)?;
        solver.factorize_values(pattern.values())?;
        Ok(solver)
    }

    /// Analyses the pattern of a symmetric matrix (both triangles stored) with the unknowns in
    /// `pinned` eliminated. Duplicates in `pinned` are allowed.
    pub fn new(pattern: SymbolicSparseColMatRef<'_, usize>, pinned: &[usize]) -> Result<Self, SolverError> {
        Self::analysed(pattern, pinned, None)
    }

    fn analysed(
        pattern: SymbolicSparseColMatRef<'_, usize>,
        pinned: &[usize],
        seed: Option<&FillOrdering>,
    ) -> Result<Self, SolverError> {
        let (rows, cols) = (pattern.nrows(), pattern.ncols());
        if rows != cols {
            return Err(SolverError::NotSquare { rows, cols });
        }
        let size = rows;
        let mut is_pinned = vec![false; size];
        for &p in pinned {
            if p >= size {
                return Err(SolverError::PinnedOutOfRange { index: p, size });
            }
            is_pinned[p] = true;
        }
        let mut reduced_of = vec![usize::MAX; size];
        let mut free = Vec::with_capacity(size);
        for (i, &p) in is_pinned.iter().enumerate() {
            if !p {
                reduced_of[i] = free.len();
                free.push(i);
            }
        }
        let pinned: Vec<usize> = (0..size).filter(|&i| is_pinned[i]).collect();

        let (full_col_ptr, full_row_idx) = compressed(pattern);
        let mut col_ptr = Vec::with_capacity(free.len() + 1);
        col_ptr.push(0);
        let mut row_idx = Vec::new();
        let mut source = Vec::new();
        let mut couplings = Vec::new();
        for (rj, &j) in free.iter().enumerate() {
            // Rows in a column are sorted and `reduced_of` is increasing, so the reduced column stays sorted.
            for (pos, &i) in full_row_idx.iter().enumerate().take(full_col_ptr[j + 1]).skip(full_col_ptr[j]) {
                let ri = reduced_of[i];
                if ri != usize::MAX && ri >= rj {
                    row_idx.push(ri);
                    source.push(pos);
                }
            }
            col_ptr.push(row_idx.len());
        }
        for &p in &pinned {
            for pos in full_col_ptr[p]..full_col_ptr[p + 1] {
                let ri = reduced_of[full_row_idx[pos]];
                if ri != usize::MAX {
                    couplings.push(Coupling { reduced_row: ri, full_position: pos, pinned_col: p });
                }
            }
        }
        let n = free.len();
        let values = vec![0.0; row_idx.len()];
        let reduced_pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        let reduced = SparseColMat::new(reduced_pattern, values);
        let (symbolic, ordering, seeded) = ordering::analyse(reduced.symbolic(), size, &free, &pinned, seed)
            .map_err(|e| SolverError::Faer(format!("{e:?}")))?;
        let symbolic = Arc::new(symbolic);
        Ok(Self {
            size,
            full_col_ptr,
            full_row_idx,
            reduced_of,
            free,
            pinned,
            reduced,
            source,
            coupling_values: vec![0.0; couplings.len()],
            couplings,
            symbolic,
            factor: Vec::new(),
            factorized: false,
            parallelism: Par::Seq,
            ordering,
            seeded,
        })
    }

    /// [`SpdSolver::new`] seeded with the fill-reducing ordering of an earlier analysis of the same
    /// unknowns ([`SpdSolver::ordering`]): the seed's elimination order is kept when the fill and
    /// the work it predicts for this pattern stay within [`crate::SEED_WORK_GROWTH`] of those of
    /// the analysis that computed it, and a new ordering is computed otherwise (or when the seed
    /// orders another number of unknowns). For a sequence of patterns that differ by a few edges,
    /// as the Hessians of a Newton method with intrinsic flips.
    pub fn new_seeded(
        pattern: SymbolicSparseColMatRef<'_, usize>,
        pinned: &[usize],
        seed: &FillOrdering,
    ) -> Result<Self, SolverError> {
        Self::analysed(pattern, pinned, Some(seed))
    }

    /// The fill-reducing ordering of this analysis, to seed another ([`SpdSolver::new_seeded`]).
    pub fn ordering(&self) -> &FillOrdering {
        &self.ordering
    }

    /// Whether this analysis kept a seed's ordering rather than computing its own.
    pub fn seeded(&self) -> bool {
        self.seeded
    }

    /// With this parallelism for faer's numeric factorization and solves: `Par::Seq` (the
    /// default) for one thread; with faer's `rayon` feature, `Par::rayon(n)` for n threads of
    /// rayon's pool (0 for every core).
    pub fn with_parallelism(mut self, parallelism: Par) -> Self {
        self.set_parallelism(parallelism);
        self
    }

    /// Sets the parallelism of the next factorizations and solves.
    pub fn set_parallelism(&mut self, parallelism: Par) {
        self.parallelism = parallelism;
    }

    /// The parallelism of factorizations and solves.
    pub fn parallelism(&self) -> Par {
        self.parallelism
    }

    /// Size of the full system.
    pub fn size(&self) -> usize {
        self.size
    }
    /// The pinned unknowns, sorted and without duplicates.
    pub fn pinned(&self) -> &[usize] {
        &self.pinned
    }
    /// The free unknowns, in the order of the reduced system.
    pub fn free(&self) -> &[usize] {
        &self.free
    }

    /// Numerically factorizes `a`, which must have the pattern given to [`SpdSolver::new`].
    pub fn factorize(&mut self, a: SparseColMatRef<'_, usize, f64>) -> Result<(), SolverError> {
        let (col_ptr, row_idx) = compressed(a.symbolic());
        if a.nrows() != self.size
            || a.ncols() != self.size
            || col_ptr != self.full_col_ptr
            || row_idx != self.full_row_idx
        {
            return Err(SolverError::PatternMismatch {
                expected: self.full_row_idx.len(),
                got: row_idx.len(),
                size: a.nrows(),
            });
        }
        let values = gather_values(a);
        self.factorize_values(&values)
    }

    /// Numerically factorizes the matrix whose stored values, in the (compressed) order of the
    /// pattern given to [`SpdSolver::new`], are `values`. This is the allocation-free path for
    /// callers that fill values of a fixed pattern themselves.
    pub fn factorize_values(&mut self, values: &[f64]) -> Result<(), SolverError> {
        if values.len() != self.full_row_idx.len() {
            return Err(SolverError::PatternMismatch {
                expected: self.full_row_idx.len(),
                got: values.len(),
                size: self.size,
            });
        }
        self.factorized = false;
        if let Some(pos) = values.iter().position(|v| !v.is_finite()) {
            let col = self.full_col_ptr.partition_point(|&start| start <= pos) - 1;
            return Err(SolverError::NonFiniteEntry { row: self.full_row_idx[pos], col, value: values[pos] });
        }
        for (a, c) in self.coupling_values.iter_mut().zip(&self.couplings) {
            *a = values[c.full_position];
        }
        let dst = self.reduced.val_mut();
        for (d, &s) in dst.iter_mut().zip(&self.source) {
            *d = values[s];
        }
        let par = self.parallelism;
        let len = self.symbolic.len_val();
        if self.factor.len() != len {
            self.factor = Vec::new();
            self.factor.try_reserve_exact(len).map_err(|_| SolverError::Faer("out of memory".into()))?;
            self.factor.resize(len, 0.0);
        }
        // The workspace (52 MB on a 1.3M-face mesh) is not kept: it would outlive the factorization
        // in every solver that is factorized once.
        let mut scratch =
            MemBuffer::try_new(self.symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()))
                .map_err(|_| SolverError::Faer("out of memory".into()))?;
        let stack = MemStack::new(&mut scratch);
        let result = self.symbolic.factorize_numeric_llt(
            &mut self.factor,
            self.reduced.as_ref(),
            Side::Lower,
            Default::default(),
            par,
            stack,
            Default::default(),
        );
        match result {
            Ok(_) => {
                self.factorized = true;
                Ok(())
            }
            Err(LltError::NonPositivePivot { index }) => {
                let culprit = self.free.iter().find_map(|&j| {
                    let d = (self.full_col_ptr[j]..self.full_col_ptr[j + 1])
                        .find(|&pos| self.full_row_idx[pos] == j)
                        .map_or(0.0, |pos| values[pos]);
                    (d <= 0.0).then_some((j, d))
                });
                Err(SolverError::NotPositiveDefinite {
                    pivot: index,
                    column: culprit.map(|c| c.0),
                    diagonal: culprit.map_or(0.0, |c| c.1),
                })
            }
        }
    }

    /// Solves `A x = b` with the pinned unknowns at 0; `b` has one entry per unknown (its pinned
    /// entries are ignored) and the solution has 0 at pinned unknowns.
    pub fn solve(&self, rhs: &[f64]) -> Result<Vec<f64>, SolverError> {
        let zeros = vec![0.0; self.size];
        self.solve_with_pinned(rhs, &zeros)
    }

    /// Solves `A x = b` with `x[p] = values[p]` at every pinned `p` (other entries of `values`
    /// are ignored).
    pub fn solve_with_pinned(&self, rhs: &[f64], values: &[f64]) -> Result<Vec<f64>, SolverError> {
        let mut out = self.solve_many_with_pinned(&[rhs], &[values])?;
        Ok(out.pop().unwrap_or_default())
    }

    /// Solves for several right-hand sides at once (pinned unknowns at 0).
    pub fn solve_many(&self, rhs: &[&[f64]]) -> Result<Vec<Vec<f64>>, SolverError> {
        let zeros = vec![0.0; self.size];
        let values: Vec<&[f64]> = rhs.iter().map(|_| zeros.as_slice()).collect();
        self.solve_many_with_pinned(rhs, &values)
    }

    /// Solves for several right-hand sides, each with its own pinned values.
    pub fn solve_many_with_pinned(&self, rhs: &[&[f64]], values: &[&[f64]]) -> Result<Vec<Vec<f64>>, SolverError> {
        if !self.factorized {
            return Err(SolverError::NotFactorized);
        }
        if values.len() != rhs.len() {
            return Err(SolverError::VectorLength { got: values.len(), expected: rhs.len() });
        }
        for v in rhs.iter().chain(values) {
            if v.len() != self.size {
                return Err(SolverError::VectorLength { got: v.len(), expected: self.size });
            }
        }
        let n = self.free.len();
        let k = rhs.len();
        let mut buf = vec![0.0; n * k];
        for (c, (b, x_p)) in rhs.iter().zip(values).enumerate() {
            let col = &mut buf[c * n..(c + 1) * n];
            for (r, &i) in self.free.iter().enumerate() {
                col[r] = b[i];
            }
            for (c, &a) in self.couplings.iter().zip(&self.coupling_values) {
                col[c.reduced_row] -= a * x_p[c.pinned_col];
            }
        }
        self.solve_free_in_place(&mut buf)?;
        Ok((0..k)
            .map(|c| {
                let mut x = vec![0.0; self.size];
                for &p in &self.pinned {
                    x[p] = values[c][p];
                }
                for (r, &i) in self.free.iter().enumerate() {
                    x[i] = buf[c * n + r];
                }
                x
            })
            .collect())
    }

    /// Solves `A_ff X = B` in place for right-hand sides given on the free unknowns only, in the
    /// order of [`SpdSolver::free`], one after the other in `rhs` (column-major, `free().len()`
    /// rows): the pinned unknowns at 0, with no vector of the full size made. This is the
    /// allocation-light path for callers that keep their vectors on the free unknowns.
    pub fn solve_free_in_place(&self, rhs: &mut [f64]) -> Result<(), SolverError> {
        if !self.factorized {
            return Err(SolverError::NotFactorized);
        }
        let n = self.free.len();
        if n == 0 {
            return if rhs.is_empty() {
                Ok(())
            } else {
                Err(SolverError::VectorLength { got: rhs.len(), expected: 0 })
            };
        }
        if rhs.len() % n != 0 {
            return Err(SolverError::VectorLength { got: rhs.len(), expected: n * rhs.len().div_ceil(n) });
        }
        let k = rhs.len() / n;
        if k > 0 {
            let par = self.parallelism;
            let need = self.symbolic.solve_in_place_scratch::<f64>(k, par);
            let mut scratch = MemBuffer::try_new(need).map_err(|_| SolverError::Faer("out of memory".into()))?;
            LltRef::new(&self.symbolic, &self.factor).solve_in_place_with_conj(
                Conj::No,
                MatMut::from_column_major_slice_mut(rhs, n, k),
                par,
                MemStack::new(&mut scratch),
            );
        }
        Ok(())
    }

    /// Reduced index of full unknown `i`, `None` when pinned or out of range.
    pub fn reduced_index(&self, i: usize) -> Option<usize> {
        self.reduced_of.get(i).copied().filter(|&r| r != usize::MAX)
    }
}

/// Column pointers and row indices of a pattern, compressed (faer may store per-column counts).
fn compressed(p: SymbolicSparseColMatRef<'_, usize>) -> (Vec<usize>, Vec<usize>) {
    let mut col_ptr = Vec::with_capacity(p.ncols() + 1);
    col_ptr.push(0);
    let mut row_idx = Vec::with_capacity(p.compute_nnz());
    for j in 0..p.ncols() {
        row_idx.extend(p.row_idx_of_col_raw(j).iter().copied());
        col_ptr.push(row_idx.len());
    }
    (col_ptr, row_idx)
}

fn gather_values(a: SparseColMatRef<'_, usize, f64>) -> Vec<f64> {
    let mut v = Vec::with_capacity(a.compute_nnz());
    for j in 0..a.ncols() {
        v.extend_from_slice(a.val_of_col(j));
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pattern::LaplacianPattern;
    use metrosy_mesh::{intrinsic, shapes};

    fn laplacian() -> (metrosy_mesh::SurfaceMesh, LaplacianPattern) {
        let mesh = shapes::icosphere(2);
        let angles = intrinsic::corner_angles(&mesh, &mesh.edge_lengths()).unwrap();
        let mut pattern = LaplacianPattern::new(&mesh);
        pattern.fill(&intrinsic::cotan_weights(&mesh, &angles));
        (mesh, pattern)
    }

    #[test]
    fn dirichlet_solve_satisfies_the_free_rows() {
        let (mesh, pattern) = laplacian();
        let n = mesh.num_vertices();
        let pinned = [0, 7, 30];
        let mut solver = SpdSolver::new(pattern.matrix().symbolic(), &pinned).unwrap();
        solver.factorize(pattern.matrix().as_ref()).unwrap();
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let values: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
        let x = solver.solve_with_pinned(&b, &values).unwrap();
        let ax = pattern.apply(&x);
        for i in 0..n {
            if pinned.contains(&i) {
                assert_eq!(x[i], values[i]);
            } else {
                assert!((ax[i] - b[i]).abs() < 1e-10, "row {i}: {} vs {}", ax[i], b[i]);
            }
        }
        // Several right-hand sides at once give the same answers.
        let b2: Vec<f64> = b.iter().map(|x| 2.0 * x + 1.0).collect();
        let many = solver.solve_many(&[&b, &b2]).unwrap();
        assert_eq!(many[0], solver.solve(&b).unwrap());
        assert_eq!(many[1], solver.solve(&b2).unwrap());
    }

    /// The factor's storage is reused: a refactorization with new values gives the new solution, a
    /// clone solves as the original, and the parallelism is the caller's.
    #[test]
    fn refactorizations_reuse_storage_and_clones_solve() {
        let (mesh, pattern) = laplacian();
        let n = mesh.num_vertices();
        let mut solver = SpdSolver::new(pattern.matrix().symbolic(), &[3]).unwrap();
        assert_eq!(solver.parallelism(), Par::Seq);
        solver.factorize_values(pattern.values()).unwrap();
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.61).cos()).collect();
        let x = solver.solve(&b).unwrap();
        let copy = solver.clone().with_parallelism(Par::Seq);
        assert_eq!(copy.solve(&b).unwrap(), x);
        let doubled: Vec<f64> = pattern.values().iter().map(|v| 2.0 * v).collect();
        solver.factorize_values(&doubled).unwrap();
        let y = solver.solve(&b).unwrap();
        for i in 0..n {
            assert!((2.0 * y[i] - x[i]).abs() < 1e-10 * (1.0 + x[i].abs()), "row {i}");
        }
        // The clone kept its own factor.
        assert_eq!(copy.solve(&b).unwrap(), x);
        // Other weights, not proportional: the reused storage gives what a fresh solver gives.
        let angles = intrinsic::corner_angles(&mesh, &mesh.edge_lengths()).unwrap();
        let w = intrinsic::cotan_weights(&mesh, &angles);
        let mut other = LaplacianPattern::new(&mesh);
        other.fill(&w.map(|c| c * (1.5 + (17.0 * c).sin())));
        solver.factorize_values(other.values()).unwrap();
        let mut fresh = SpdSolver::new(other.matrix().symbolic(), &[3]).unwrap();
        fresh.factorize_values(other.values()).unwrap();
        assert_eq!(solver.solve(&b).unwrap(), fresh.solve(&b).unwrap());
        // On the free unknowns alone, two right-hand sides in one buffer: the same solutions.
        let free = copy.free().to_vec();
        let mut both: Vec<f64> = free.iter().map(|&i| b[i]).chain(free.iter().map(|&i| 3.0 * b[i])).collect();
        copy.solve_free_in_place(&mut both).unwrap();
        for (r, &i) in free.iter().enumerate() {
            assert!((both[r] - x[i]).abs() < 1e-12 && (both[free.len() + r] - 3.0 * x[i]).abs() < 1e-11, "row {i}");
        }
        let mut odd = vec![0.0; free.len() + 1];
        assert!(matches!(copy.solve_free_in_place(&mut odd), Err(SolverError::VectorLength { .. })));
    }

    #[test]
    fn failures_are_typed() {
        let (mesh, pattern) = laplacian();
        let n = mesh.num_vertices();
        let mut solver = SpdSolver::new(pattern.matrix().symbolic(), &[0]).unwrap();
        assert_eq!(solver.solve(&vec![0.0; n]).unwrap_err(), SolverError::NotFactorized);
        assert_eq!(
            SpdSolver::new(pattern.matrix().symbolic(), &[n]).unwrap_err(),
            SolverError::PinnedOutOfRange { index: n, size: n }
        );
        let err = solver.factorize_values(&[1.0]).unwrap_err();
        assert!(matches!(err, SolverError::PatternMismatch { got: 1, .. }));
        // A negated Laplacian is negative definite: the failing unknown is named.
        let negated: Vec<f64> = pattern.values().iter().map(|v| -v).collect();
        match solver.factorize_values(&negated).unwrap_err() {
            SolverError::NotPositiveDefinite { column: Some(1), diagonal, .. } => assert!(diagonal < 0.0),
            other => panic!("{other:?}"),
        }
        let mut nan = pattern.values().to_vec();
        nan[5] = f64::NAN;
        assert!(matches!(solver.factorize_values(&nan).unwrap_err(), SolverError::NonFiniteEntry { .. }));
        assert_eq!(solver.solve(&[1.0]).unwrap_err(), SolverError::NotFactorized);
        solver.factorize_values(pattern.values()).unwrap();
        assert_eq!(solver.solve(&[1.0]).unwrap_err(), SolverError::VectorLength { got: 1, expected: n });
    }
}
