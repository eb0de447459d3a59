//! [`ConeMetric`]: the result of every solver.

use crate::delaunay::IntrinsicTriangulation;
use metrosy_mesh::intrinsic::{face_lengths, triangle_angles};
use metrosy_mesh::{EdgeData, FaceId, HalfedgeData, HalfedgeMesh, VertexData};
use metrosy_sparse::FillOrdering;

/// Which solver made a metric.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Method {
    /// One linear solve (Ben-Chen, Gotsman, Bunin 2008): approximate.
    LinearScaling,
    /// Newton on the vertex-scaling energy (Springborn, Schröder, Pinkall 2008).
    VertexScaling,
    /// Newton on the inversive-distance Ricci energy (Chow–Luo 2003; Yang et al. 2009), by
    /// default on weighted Delaunay triangulations (Bobenko–Lutz 2023).
    RicciFlow,
}

/// The triangulation a metric's lengths live on.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Triangulation {
    /// Solved on the input connectivity: `ℓ̃_ij = e^{(u_i+u_j)/2} ℓ_ij` on every input edge.
    #[default]
    Input,
    /// Solved on an intrinsic Delaunay triangulation ([`ConeMetric::intrinsic`]; weighted
    /// Delaunay for Ricci flow) reached by this many flips; [`ConeMetric::lengths`] are the input edges' lengths in that
    /// metric (their chords), so the input triangulation carries the same flat cone metric.
    IntrinsicDelaunay {
        /// Flips made, counting those undone by later ones.
        flips: usize,
    },
}

/// How a solve ended (in [`ConeMetric::convergence`]).
///
/// A caller that needs the metric to meet the tolerance it asked for checks
/// [`ConeMetric::max_residual`] itself; every variant but [`Convergence::NotConverged`] is a
/// metric a solver returns as `Ok`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Convergence {
    /// `max |K̂ − K| ≤ tolerance` at the free vertices.
    #[default]
    Tolerance,
    /// The residual stopped decreasing within its round-off bound ([`ConeMetric::round_off`]):
    /// the metric is as exact as `f64` evaluation allows, though above the tolerance.
    RoundOff,
    /// The residual stopped decreasing above its round-off bound but at most
    /// [`STALL_ACCEPTANCE`] (`max_residual`, on every targeted vertex): returned, and flagged
    /// here, because no exact solver returns [`crate::MetricError::NotConverged`] for a metric
    /// that good.
    Stalled,
    /// One linear solve ([`crate::linear_scaling`]): approximate by construction.
    SingleStep,
    /// The metric carried by [`crate::MetricError::NotConverged`].
    NotConverged,
}

/// A solve that stops above its tolerance still returns its metric (as
/// [`Convergence::Stalled`]) when `max |K̂ − K|` is at most this.
pub const STALL_ACCEPTANCE: f64 = 1e-8;

/// One Newton iteration, as reported to progress callbacks and kept in [`ConeMetric::history`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IterationRecord {
    /// 1 for the first step (0 for the state before any step).
    pub iteration: usize,
    /// `max |K̂ − K|` over the free vertices after the step.
    pub max_residual: f64,
    /// The convex energy after the step (vertex scaling with [`crate::Merit::Energy`], or an
    /// iteration that the default line search took on the energy); `NaN` otherwise — the default
    /// line search does not evaluate it —, for Ricci flow, whose energy has no closed form, and for
    /// linear scaling.
    pub energy: f64,
    /// The step length accepted by the line search (1 = full Newton step).
    pub step: f64,
    /// The round-off bound of `max |K̂ − K|` at this iterate (see [`ConeMetric::round_off`]).
    pub round_off: f64,
}

/// A discrete metric conformal to the input: per-vertex factors `u`, the lengths they give,
/// and what was achieved.
#[derive(Clone, Debug, PartialEq)]
pub struct ConeMetric {
    /// Edge lengths of the new metric, one per input edge.
    pub lengths: EdgeData<f64>,
    /// Conformal factor per vertex: `ℓ̃_ij = e^{(u_i+u_j)/2} ℓ_ij` for vertex scaling, `r_i = e^{u_i} γ_i`
    /// for Ricci flow.
    pub u: VertexData<f64>,
    /// Achieved curvature: angle defect inside, geodesic curvature on the boundary (`NaN` at
    /// vertices of invalid triangles).
    pub curvature: VertexData<f64>,
    /// `max |K̂ − K|` over every vertex with a target (free vertices and the gauge vertex of each
    /// closed component); `∞` when some triangle is invalid.
    pub max_residual: f64,
    /// Newton iterations taken (1 for linear scaling).
    pub iterations: usize,
    /// How the solve ended: the tolerance met, or stalled at round-off (see [`Convergence`]).
    pub convergence: Convergence,
    /// First-order bound on the rounding error of the residual at the final factors, over every
    /// vertex with a target (`f64` evaluation of the angle sums; it grows with the cotangents of
    /// small angles, the size of `u`, the valence, and, at a gauge vertex, like `sqrt(V)`; the
    /// crate docs derive it). A residual below it is round-off, not an unfinished solve.
    pub round_off: f64,
    /// One record per iteration.
    pub history: Vec<IterationRecord>,
    /// The solver.
    pub method: Method,
    /// How the metric was solved for.
    pub triangulation: Triangulation,
    /// The intrinsic triangulation it was solved on, when flips were allowed (for Ricci flow its
    /// log-lengths are the metric's own: read them at `u = 0`).
    pub intrinsic: Option<Box<IntrinsicTriangulation>>,
    /// Faces whose new lengths break the triangle inequality (only linear scaling, which is
    /// approximate, returns such a metric; the exact solvers fail instead).
    pub invalid_faces: Vec<FaceId>,
    /// Signed corner angles (`[h]` at `tail(h)` in `face(h)`), given when the metric was solved on
    /// an intrinsic triangulation and some input faces fold in it ([`ConeMetric::folded_faces`]):
    /// then the lengths alone do not carry the metric, these angles do (their sums are the cone
    /// angles; the connection is read from them).
    pub corner_angles: Option<HalfedgeData<f64>>,
    /// Input faces that are not positive triangles in the metric (their chords fold).
    pub folded_faces: Vec<FaceId>,
    /// The fill-reducing ordering of the Newton method's first Hessian analysis (a vertex
    /// Laplacian on the input connectivity, or on its first Delaunay flips), to seed the analysis
    /// of another Laplacian of the same vertices ([`metrosy_sparse::SpdSolver::new_seeded`]);
    /// `None` for a solve that analysed nothing.
    pub ordering: Option<FillOrdering>,
}

/// Faces whose lengths break the triangle inequality.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{} faces break the triangle inequality, first {:?}", .faces.len(), .faces.first())]
pub struct InvalidTriangles {
    /// The faces, in increasing order.
    pub faces: Vec<FaceId>,
}

impl ConeMetric {
    /// Checks every triangle (not only the first bad one) against the triangle inequality.
    pub fn check_triangles(&self, mesh: &HalfedgeMesh) -> Result<(), InvalidTriangles> {
        let faces = invalid_faces(mesh, &self.lengths);
        if faces.is_empty() { Ok(()) } else { Err(InvalidTriangles { faces }) }
    }
    /// Whether the metric meets its targets to `tolerance`.
    pub fn converged(&self, tolerance: f64) -> bool {
        self.invalid_faces.is_empty() && self.max_residual <= tolerance
    }
}

/// Every face whose lengths are not a strict Euclidean triangle.
pub(crate) fn invalid_faces(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Vec<FaceId> {
    if lengths.len() != mesh.num_edges() {
        return mesh.faces().collect();
    }
    mesh.faces()
        .filter(|&f| {
            let l = face_lengths(mesh, lengths, f);
            triangle_angles(l[0], l[1], l[2]).is_none()
        })
        .collect()
}
