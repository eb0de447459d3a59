//! Refining the input where its faces fold in the metric.
//!
//! A compensated metric (or a flat cone metric with flips) can scale neighbouring vertices by
//! very different factors — on amphora with the peers' eight cones some edges grow by e^8.5 — and
//! an input face across such a jump folds: its chords make no positive triangle, so no affine map
//! carries its points to 3D ([`crate::locate`]). An output vertex that can be reached only through
//! folded faces is then refused. The remedy that keeps every claim exact is a finer input of the
//! *same surface*: split the edges of the folded faces at their midpoints ([`metrosy_mesh::refine`],
//! red–green), which adds vertices of curvature 0 on flat faces, keeps every input vertex with its
//! id, position and angle sum, and lets the metric vary over smaller faces. The metric is then
//! solved again on the finer mesh (the cones are where they were, the new vertices flat), and the
//! remesh runs on it. Output vertices land on faces of the finer mesh, which lie in input faces,
//! so the output is on the input surface as before; the measures are taken against it.
//!
//! Only a refusal of this kind triggers a refinement, at most [`MAX_UNFOLD_ROUNDS`] times; a
//! remesh that succeeds with folded faces (no output vertex behind them) is left as it is.
//! Loops given with turning numbers live on the input's dual edges and are not carried onto a
//! finer mesh: with loops the refusal stands.

use crate::RemeshError;
use metrosy_mesh::refine::{Refinement, split_edges};
use metrosy_mesh::{EdgeId, FaceId, SurfaceMesh};
use metrosy_metric::ConeSpec;

/// Rounds of refinement tried before the refusal is returned.
pub const MAX_UNFOLD_ROUNDS: usize = 3;

/// One round of [`crate::remesh`]'s refinement where the metric folded the input.
#[derive(Clone, Debug, PartialEq)]
pub struct UnfoldRound {
    /// The refusal that asked for it (its message).
    pub refusal: String,
    /// Faces (of the mesh of that round) that folded in its metric.
    pub folded_faces: usize,
    /// Edges split at their midpoints.
    pub split_edges: usize,
    /// Faces of the mesh after the split.
    pub faces_after: usize,
}

/// The edges to split for `folded` faces of `mesh`: every edge of each, once.
pub(crate) fn fold_edges(mesh: &SurfaceMesh, folded: &[FaceId]) -> Vec<EdgeId> {
    let mut edges: Vec<EdgeId> = folded.iter().flat_map(|&f| mesh.face_edges(f)).collect();
    edges.sort_unstable();
    edges.dedup();
    edges
}

/// `refinement` of `input` split further at `edges` (of the refined mesh, or of `input` when
/// nothing was split yet).
pub(crate) fn split_further(
    input: &SurfaceMesh,
    refinement: Option<&Refinement>,
    folded: &[FaceId],
) -> Result<(Refinement, usize), RemeshError> {
    let current = refinement.map_or(input, |r| &r.mesh);
    let edges = fold_edges(current, folded);
    let next = match refinement {
        None => split_edges(input, &edges),
        Some(r) => r.then_split(&edges),
    };
    let next = next.map_err(|e| RemeshError::Unfold { faces: folded.len(), reason: e.to_string() })?;
    Ok((next, edges.len()))
}

/// `spec` (on the input's vertices) on a refinement of the input: the same targets at the input's
/// vertices, curvature 0 at the new ones (edge midpoints on flat faces).
pub(crate) fn spec_on(spec: &ConeSpec, refined: &SurfaceMesh) -> Result<ConeSpec, RemeshError> {
    let mut target = spec.target().as_slice().to_vec();
    target.resize(refined.num_vertices(), 0.0);
    ConeSpec::new(refined, metrosy_mesh::VertexData::from_vec(target), spec.boundary().clone())
        .map_err(RemeshError::Spec)
}
