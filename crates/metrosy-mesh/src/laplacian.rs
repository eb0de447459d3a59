//! The cotan Laplacian and the lumped mass matrix as faer sparse matrices.

use crate::halfedge::HalfedgeMesh;
use crate::ids::{EdgeData, FaceData, VertexData};
use faer::sparse::{SparseColMat, Triplet};

/// The positive semi-definite cotan Laplacian `L_ii = Σ_j w_ij`, `L_ij = −w_ij` from per-edge
/// weights (see [`crate::intrinsic::cotan_weights`]), `V × V` with both triangles stored.
/// Assembly is O(E); rows of unreferenced vertices are empty.
pub fn cotan_laplacian(mesh: &HalfedgeMesh, weights: &EdgeData<f64>) -> SparseColMat<usize, f64> {
    let mut triplets = Vec::with_capacity(4 * mesh.num_edges());
    let mut diagonal = vec![0.0; mesh.num_vertices()];
    for e in mesh.edges() {
        let [i, j] = mesh.edge_vertices(e).map(|v| v.index());
        let w = weights[e];
        triplets.push(Triplet::new(i, j, -w));
        triplets.push(Triplet::new(j, i, -w));
        diagonal[i] += w;
        diagonal[j] += w;
    }
    triplets.extend(diagonal.iter().enumerate().map(|(i, &d)| Triplet::new(i, i, d)));
    let n = mesh.num_vertices();
    SparseColMat::try_new_from_triplets(n, n, &triplets).expect("indices are in range by construction")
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
