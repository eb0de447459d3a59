//! The cotan Laplacian and the lumped mass matrix as faer sparse matrices.

use crate::halfedge::HalfedgeMesh;
use crate::ids::{EdgeData, FaceData, VertexData};
use faer::sparse::{SparseColMat, SymbolicSparseColMat, Triplet};

/// The positive semi-definite cotan Laplacian `L_ii = Σ_j w_ij`, `L_ij = −w_ij` from per-edge
/// weights (see [`crate::intrinsic::cotan_weights_from_lengths`]), `V × V` with both triangles
/// stored. Assembled column by column from the vertex rings in O(E) (a sort of each ring, no
/// global triplet sort); rows of unreferenced vertices are empty.
pub fn cotan_laplacian(mesh: &HalfedgeMesh, weights: &EdgeData<f64>) -> SparseColMat<usize, f64> {
    let n = mesh.num_vertices();
    let mut col_ptr = Vec::with_capacity(n + 1);
    let mut row_idx = Vec::with_capacity(n + 2 * mesh.num_edges());
    let mut values = Vec::with_capacity(n + 2 * mesh.num_edges());
    let mut column: Vec<(usize, f64)> = Vec::with_capacity(16);
    col_ptr.push(0);
    for v in mesh.vertices() {
        column.clear();
        let mut diagonal = 0.0;
        for h in mesh.outgoing(v) {
            let w = weights[mesh.edge(h)];
            column.push((mesh.head(h).index(), -w));
            diagonal += w;
        }
        if mesh.is_referenced(v) {
            column.push((v.index(), diagonal));
        }
        column.sort_unstable_by_key(|e| e.0);
        for &(r, x) in &column {
            row_idx.push(r);
            values.push(x);
        }
        col_ptr.push(row_idx.len());
    }
    let symbolic = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
    SparseColMat::new(symbolic, values)
}

/// Lumped (barycentric) mass: a third of the area of every incident face, per vertex.
pub fn lumped_mass(mesh: &HalfedgeMesh, areas: &FaceData<f64>) -> VertexData<f64> {
    let mut m = mesh.vertex_data(0.0);
    for f in mesh.faces() {
        for v in mesh.face_vertices(f) {
            m[v] += areas[f] / 3.0;
        }
    }
    m
}

/// The lumped mass as a diagonal sparse matrix.
pub fn mass_matrix(mesh: &HalfedgeMesh, areas: &FaceData<f64>) -> SparseColMat<usize, f64> {
    let m = lumped_mass(mesh, areas);
    let triplets: Vec<_> = m.as_slice().iter().enumerate().map(|(i, &x)| Triplet::new(i, i, x)).collect();
    let n = mesh.num_vertices();
    SparseColMat::try_new_from_triplets(n, n, &triplets).expect("indices are in range by construction")
}
