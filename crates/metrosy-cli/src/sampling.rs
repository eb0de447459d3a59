//! Farthest-point sampling of interior vertices along edge paths
//! ([`metrosy::mesh::sampling::farthest_points_along_edges`]): well spread, deterministic seeds
//! for `metrosy sample` and the built-in demo spec.

use metrosy::mesh::sampling::{SamplingError, farthest_points_along_edges};
use metrosy::mesh::{SurfaceMesh, VertexId};

/// `count` interior vertices, each the farthest (along edges, with the embedding's lengths) from
/// those before; the first is the one farthest from the lowest-numbered interior vertex.
/// [`SamplingError::TooFew`] says how many could be sampled when that is fewer.
pub(crate) fn farthest_points(mesh: &SurfaceMesh, count: usize) -> Result<Vec<VertexId>, SamplingError> {
    let interior: Vec<VertexId> = mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)).collect();
    farthest_points_along_edges(mesh, &mesh.edge_lengths(), &interior, count)
}
