//! The constraints' Jacobian `J` (one row per constraint, one column per edge's log length) and
//! the least-norm Newton step `δ = −Jᵀ (J Jᵀ)⁻¹ F`.
//!
//! Each constraint is a linear form in the corner angles (an angle sum, or a loop's rotation),
//! so its row is that combination of the corners' gradients. The pattern of `J` and of the
//! normal matrix `J Jᵀ` only depends on the triangulation, so both are built once, the normal
//! matrix is analysed once ([`SpdSolver`]) and each iteration only refills values and refactors.
//! `(J Jᵀ)_{rs}` is non-zero when some edge moves a corner of both constraints: the vertex rows
//! couple within two rings, a loop row with the vertices along it.

use super::angles::corner_gradient;
use super::tri::Tri;
use metrosy_sparse::{FillOrdering, SolverError, SpdSolver};

/// `J`, `J Jᵀ` and the solver of the normal equations, on one triangulation.
#[derive(Debug)]
pub(crate) struct System {
    /// Each constraint as `(corner, coefficient)`.
    rows: Vec<Vec<(u32, f64)>>,
    /// Per row term (flattened in row order), the positions in `values` of its corner's three
    /// edges `[edge(h), edge(next h), edge(prev h)]`.
    term_positions: Vec<[usize; 3]>,
    /// Values of `J`, stored row by row (each row's distinct edges).
    values: Vec<f64>,
    /// Per edge, `(row, position in values)` of the entries in its column.
    column_ptr: Vec<usize>,
    column: Vec<(usize, usize)>,
    /// Per column entry pair `(a, b)` of each edge, in the order they are visited, the position
    /// of `(J Jᵀ)_{row a, row b}` in `normal`.
    pair_positions: Vec<usize>,
    normal: Vec<f64>,
    solver: SpdSolver,
}

impl System {
    /// Builds the patterns and analyses the normal matrix.
    pub(super) fn new(tri: &Tri, rows: Vec<Vec<(u32, f64)>>) -> Result<Self, SolverError> {
        Self::seeded(tri, rows, None)
    }

    /// [`System::new`], the normal matrix's analysis seeded by an earlier system's ordering
    /// ([`System::ordering`]) of the same constraints: after a few flips the pattern differs by
    /// a few entries and the seed's elimination order usually stays good
    /// ([`SpdSolver::new_seeded`]).
    pub(super) fn seeded(
        tri: &Tri,
        rows: Vec<Vec<(u32, f64)>>,
        seed: Option<&FillOrdering>,
    ) -> Result<Self, SolverError> {
        let ne = tri.num_edges;
        // J's pattern, row by row.
        let mut values_len = 0;
        let mut term_positions = Vec::new();
        let mut entries: Vec<(usize, usize, usize)> = Vec::new(); // (edge, row, position)
        let mut seen = vec![usize::MAX; ne];
        for (r, row) in rows.iter().enumerate() {
            let start = values_len;
            for &(h, _) in row {
                let edges = [tri.edge_of(h), tri.edge_of(tri.next[h as usize]), tri.edge_of(tri.prev(h))];
                let mut pos = [0; 3];
                for (k, e) in edges.into_iter().enumerate() {
                    if seen[e] == usize::MAX || seen[e] < start {
                        seen[e] = values_len;
                        entries.push((e, r, values_len));
                        values_len += 1;
                    }
                    pos[k] = seen[e];
                }
                term_positions.push(pos);
            }
        }
        entries.sort_unstable();
        let mut column_ptr = vec![0; ne + 1];
        for &(e, _, _) in &entries {
            column_ptr[e + 1] += 1;
        }
        for e in 0..ne {
            column_ptr[e + 1] += column_ptr[e];
        }
        let column: Vec<(usize, usize)> = entries.iter().map(|&(_, r, p)| (r, p)).collect();

        // The normal matrix's pattern (both triangles), column by column.
        let n = rows.len();
        let mut pattern: Vec<Vec<usize>> = vec![Vec::new(); n];
        for e in 0..ne {
            let col = &column[column_ptr[e]..column_ptr[e + 1]];
            for &(a, _) in col {
                for &(b, _) in col {
                    pattern[b].push(a);
                }
            }
        }
        for p in &mut pattern {
            p.sort_unstable();
            p.dedup();
        }
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0);
        for p in &pattern {
            col_ptr.push(col_ptr.last().copied().unwrap_or(0) + p.len());
        }
        let row_idx: Vec<usize> = pattern.iter().flatten().copied().collect();
        let mut pair_positions = Vec::new();
        for e in 0..ne {
            let col = &column[column_ptr[e]..column_ptr[e + 1]];
            for &(a, _) in col {
                for &(b, _) in col {
                    let within = &row_idx[col_ptr[b]..col_ptr[b + 1]];
                    // Present by construction.
                    let k = within.binary_search(&a).unwrap_or(0);
                    pair_positions.push(col_ptr[b] + k);
                }
            }
        }
        let nnz = row_idx.len();
        let solver = SpdSolver::from_columns_seeded(n, col_ptr, row_idx, &[], seed)?;
        Ok(Self {
            rows,
            term_positions,
            values: vec![0.0; values_len],
            column_ptr,
            column,
            pair_positions,
            normal: vec![0.0; nnz],
            solver,
        })
    }

    /// The normal matrix's fill-reducing ordering, to seed the next analysis.
    pub(super) fn ordering(&self) -> &FillOrdering {
        self.solver.ordering()
    }

    /// Each constraint's value `Σ coefficient · α(corner)` (without constants).
    pub(super) fn forms(&self, angles: &[f64]) -> Vec<f64> {
        self.rows.iter().map(|row| row.iter().map(|&(h, c)| c * angles[h as usize]).sum()).collect()
    }

    /// Refills `J` and `J Jᵀ` at the given corner angles and factorizes the normal matrix.
    pub(super) fn factorize(&mut self, tri: &Tri, angles: &[f64]) -> Result<(), SolverError> {
        self.values.iter_mut().for_each(|v| *v = 0.0);
        let mut t = 0;
        for row in &self.rows {
            for &(h, c) in row {
                let g = corner_gradient(tri, angles, h);
                for (k, &p) in self.term_positions[t].iter().enumerate() {
                    self.values[p] += c * g[k];
                }
                t += 1;
            }
        }
        self.normal.iter_mut().for_each(|v| *v = 0.0);
        let mut i = 0;
        for e in 0..self.column_ptr.len() - 1 {
            let col = &self.column[self.column_ptr[e]..self.column_ptr[e + 1]];
            for &(_, pa) in col {
                for &(_, pb) in col {
                    self.normal[self.pair_positions[i]] += self.values[pa] * self.values[pb];
                    i += 1;
                }
            }
        }
        self.solver.factorize_values(&self.normal)
    }

    /// `J d` for a change `d` of the log lengths (one per edge).
    pub(super) fn apply(&self, d: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.rows.len()];
        for (e, de) in d.iter().enumerate().take(self.column_ptr.len() - 1) {
            for &(r, p) in &self.column[self.column_ptr[e]..self.column_ptr[e + 1]] {
                out[r] += self.values[p] * de;
            }
        }
        out
    }

    /// The least-norm step `δ = −Jᵀ (J Jᵀ)⁻¹ F` for the residuals `F` (one per row), on the
    /// last factorization.
    pub(super) fn step(&self, residual: &[f64]) -> Result<Vec<f64>, SolverError> {
        let y = self.solver.solve(residual)?;
        let ne = self.column_ptr.len() - 1;
        Ok((0..ne)
            .map(|e| {
                -self.column[self.column_ptr[e]..self.column_ptr[e + 1]]
                    .iter()
                    .map(|&(r, p)| self.values[p] * y[r])
                    .sum::<f64>()
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compensation::angles::{LoopForm, corner_angles};
    use metrosy_holonomy::{BasisOptions, Connection, HomologyBasis, holonomy};
    use metrosy_mesh::shapes;

    #[test]
    fn jacobian_matches_finite_differences_and_loops_match_holonomy() {
        let mesh = shapes::torus(3.0, 1.0, 9, 6);
        let lengths = mesh.edge_lengths();
        let lam: Vec<f64> = lengths.iter().map(|(_, l)| l.ln()).collect();
        let basis = HomologyBasis::new(&mesh, &lengths, &BasisOptions::default()).unwrap();
        let rho = Connection::from_lengths(&mesh, &lengths).unwrap();
        let tri = Tri::of_mesh(&mesh);
        let mut rows: Vec<Vec<(u32, f64)>> =
            tri.corners.iter().take(5).map(|c| c.iter().map(|&h| (h, 1.0)).collect()).collect();
        let a = corner_angles(&tri, &lam).unwrap();
        for g in basis.handles() {
            let hs: Vec<u32> = g.dual_loop.halfedges().iter().map(|h| h.index() as u32).collect();
            let form = LoopForm::new(&tri, &hs);
            let hol = holonomy(&rho, &g.dual_loop).unwrap();
            assert!((form.value(&a) - hol).abs() < 1e-12, "{} vs {hol}", form.value(&a));
            rows.push(form.terms);
        }
        let mut system = System::new(&tri, rows).unwrap();
        system.factorize(&tri, &a).unwrap();
        // J d against central differences, for a pseudo-random direction d.
        let d: Vec<f64> = (0..lam.len()).map(|i| ((i * 7919) % 13) as f64 / 13.0 - 0.5).collect();
        let jd = system.apply(&d);
        let eps = 1e-6;
        let at = |s: f64| {
            let l: Vec<f64> = lam.iter().zip(&d).map(|(x, y)| x + s * y).collect();
            system.forms(&corner_angles(&tri, &l).unwrap())
        };
        let (p, m) = (at(eps), at(-eps));
        for r in 0..jd.len() {
            let fd = (p[r] - m[r]) / (2.0 * eps);
            assert!((fd - jd[r]).abs() < 1e-6, "row {r}: {fd} vs {}", jd[r]);
        }
    }
}
