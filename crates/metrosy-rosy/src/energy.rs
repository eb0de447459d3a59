//! The smoothness of a field: its Dirichlet energy `E = Σ_e w_e δ_e²`, the jumps `δ` in a
//! connection weighted by `w_e = |e|² / (A_f + A_g)` (the face-based Dirichlet weight of the
//! edge between faces f and g), and the weights themselves, which the smoothest re-solve of a
//! design minimizes against (DESIGN §3.4d).

use crate::field::RosyField;
use crate::matching::{MatchingError, jumps};
use metrosy_holonomy::Connection;
use metrosy_mesh::{EdgeData, GeometryError, HalfedgeMesh, intrinsic};

/// `w_e = ℓ_e² / (A_f + A_g)` for every interior edge between faces f and g of the metric
/// `lengths`; 0 on boundary edges (no jump crosses them).
///
/// ```
/// use metrosy_mesh::shapes;
/// use metrosy_rosy::energy::dirichlet_weights;
///
/// let sphere = shapes::icosphere(2);
/// let w = dirichlet_weights(&sphere, &sphere.edge_lengths()).unwrap();
/// assert!(w.iter().all(|(_, &x)| x > 0.0));
/// ```
pub fn dirichlet_weights(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Result<EdgeData<f64>, GeometryError> {
    let areas = intrinsic::face_areas(mesh, lengths)?;
    Ok(mesh
        .edges()
        .map(|e| {
            let h = mesh.edge_halfedge(e);
            match (mesh.face(h), mesh.opposite_face(h)) {
                (Some(f), Some(g)) => lengths[e] * lengths[e] / (areas[f] + areas[g]),
                _ => 0.0,
            }
        })
        .collect())
}

/// Why an energy cannot be measured.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EnergyError {
    /// The field or the connection does not fit the mesh.
    #[error(transparent)]
    Matching(#[from] MatchingError),
    /// The weights are not one per edge.
    #[error("{got} weights for a mesh with {expected} edges")]
    WeightCount {
        /// Weights given.
        got: usize,
        /// Edges of the mesh.
        expected: usize,
    },
}

/// `E = Σ_e w_e δ_e²` over the edges, `δ` the principal-matching jumps of `field` in
/// `connection` and `w` the `weights` (e.g. [`dirichlet_weights`]).
///
/// ```
/// use metrosy_mesh::{VertexId, shapes};
/// use metrosy_rosy::energy::{dirichlet_energy, dirichlet_weights};
/// use metrosy_rosy::{MetricView, RosySpec, design};
///
/// let sphere = shapes::icosphere(2);
/// let d = design(&sphere, &RosySpec::new(4, (0..8).map(|i| (VertexId::new(i), 1)).collect())).unwrap();
/// let view = MetricView::of_embedding(&sphere).unwrap();
/// let w = dirichlet_weights(&sphere, view.lengths()).unwrap();
/// let e = dirichlet_energy(&sphere, &d.field, view.connection(), &w).unwrap();
/// assert!(e > 0.0 && e.is_finite());
/// ```
pub fn dirichlet_energy(
    mesh: &HalfedgeMesh,
    field: &RosyField,
    connection: &Connection,
    weights: &EdgeData<f64>,
) -> Result<f64, EnergyError> {
    if weights.len() != mesh.num_edges() {
        return Err(EnergyError::WeightCount { got: weights.len(), expected: mesh.num_edges() });
    }
    let delta = jumps(mesh, field, connection)?;
    Ok(mesh
        .edges()
        .map(|e| {
            let d = delta[mesh.edge_halfedge(e)];
            weights[e] * d * d
        })
        .sum())
}
