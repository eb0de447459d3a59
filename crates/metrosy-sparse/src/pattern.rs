//! A Laplacian-type matrix on a fixed pattern: values refilled from edge weights in O(E).

use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use metrosy_mesh::{EdgeData, HalfedgeMesh};

/// The pattern of a mesh's vertex Laplacian (diagonal plus one entry per edge on each side),
/// with the position of every edge's four entries precomputed, so that refilling values for
/// new weights is a scatter without sorting.
///
/// `L_ii = Σ_j w_ij`, `L_ij = −w_ij`: the cotan Laplacian for cotan weights, the Hessian of
/// the Ricci energy for power-centre weights.
#[derive(Clone, Debug)]
pub struct LaplacianPattern {
    matrix: SparseColMat<usize, f64>,
    /// Positions in the value array of `(i,j)`, `(j,i)`, `(i,i)`, `(j,j)` per edge.
    edge_positions: Vec<[usize; 4]>,
    /// Position of every diagonal entry.
    diagonal_positions: Vec<usize>,
}

impl LaplacianPattern {
    /// The pattern of `mesh` (every vertex has a diagonal entry, unreferenced ones included).
    pub fn new(mesh: &HalfedgeMesh) -> Self {
        let edges: Vec<[usize; 2]> = mesh.edges().map(|e| mesh.edge_vertices(e).map(|v| v.index())).collect();
        Self::from_edges(mesh.num_vertices(), &edges)
    }

    /// The pattern of a Laplacian on `n` vertices with one weight per entry of `edges`. Edges
    /// may repeat a pair (they share the entries) or join a vertex to itself (they add nothing):
    /// both happen in intrinsic triangulations.
    pub fn from_edges(n: usize, edges: &[[usize; 2]]) -> Self {
        // Counting sort into columns: one allocation for the whole pattern, not one per vertex.
        let mut col_ptr = vec![1usize; n + 1];
        col_ptr[0] = 0;
        for &[i, j] in edges.iter().filter(|[i, j]| i != j) {
            col_ptr[i + 1] += 1;
            col_ptr[j + 1] += 1;
        }
        for i in 0..n {
            col_ptr[i + 1] += col_ptr[i];
        }
        let mut row_idx = vec![0usize; col_ptr[n]];
        let mut next: Vec<usize> = col_ptr[..n].to_vec();
        for (i, slot) in next.iter_mut().enumerate() {
            row_idx[*slot] = i;
            *slot += 1;
        }
        for &[i, j] in edges.iter().filter(|[i, j]| i != j) {
            row_idx[next[j]] = i;
            next[j] += 1;
            row_idx[next[i]] = j;
            next[i] += 1;
        }
        // Sort each column and squeeze out repeated pairs in place.
        let mut write = 0;
        let mut start = 0;
        for c in 0..n {
            let end = col_ptr[c + 1];
            row_idx[start..end].sort_unstable();
            let first = write;
            for k in start..end {
                if k == start || row_idx[k] != row_idx[k - 1] {
                    row_idx[write] = row_idx[k];
                    write += 1;
                }
            }
            col_ptr[c] = first;
            start = end;
        }
        col_ptr[n] = write;
        row_idx.truncate(write);
        let position = |row: usize, col: usize| {
            let range = col_ptr[col]..col_ptr[col + 1];
            range.start + row_idx[range].binary_search(&row).expect("entry is in the pattern by construction")
        };
        let diagonal_positions: Vec<usize> = (0..n).map(|i| position(i, i)).collect();
        // A loop's four entries all sit on the diagonal and cancel.
        let edge_positions = edges
            .iter()
            .map(|&[i, j]| [position(i, j), position(j, i), diagonal_positions[i], diagonal_positions[j]])
            .collect();
        let nnz = row_idx.len();
        let symbolic = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        Self { matrix: SparseColMat::new(symbolic, vec![0.0; nnz]), edge_positions, diagonal_positions }
    }

    /// Refills the values from per-edge weights.
    pub fn fill(&mut self, weights: &EdgeData<f64>) {
        self.fill_slice(weights.as_slice());
    }

    /// Refills the values from weights in the order of the edges the pattern was built from.
    pub fn fill_slice(&mut self, weights: &[f64]) {
        let values = self.matrix.val_mut();
        values.fill(0.0);
        for (pos, &w) in self.edge_positions.iter().zip(weights) {
            values[pos[0]] -= w;
            values[pos[1]] -= w;
            values[pos[2]] += w;
            values[pos[3]] += w;
        }
    }

    /// The matrix with the values of the last [`fill`](Self::fill) (zeros before).
    pub fn matrix(&self) -> &SparseColMat<usize, f64> {
        &self.matrix
    }

    /// The stored values, in the order of the pattern.
    pub fn values(&self) -> &[f64] {
        self.matrix.val()
    }

    /// Position of the diagonal entry of every vertex among the stored values.
    pub fn diagonal_positions(&self) -> &[usize] {
        &self.diagonal_positions
    }

    /// `y = L x`.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let m = self.matrix.as_ref();
        let mut y = vec![0.0; x.len()];
        for (j, &xj) in x.iter().enumerate().take(m.ncols()) {
            for (i, &a) in m.row_idx_of_col_raw(j).iter().zip(m.val_of_col(j)) {
                y[*i] += a * xj;
            }
        }
        y
    }
}
