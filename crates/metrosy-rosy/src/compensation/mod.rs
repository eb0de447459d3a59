//! Rotation compensation (DESIGN §3.4): the least-norm 1-form ω with prescribed sums around
//! vertices and along dual loops, so that the parallel field of `ρ + ω` has the prescribed
//! indices and turning numbers.
//!
//! ω lives on edges (antisymmetric on halfedges). Minimising `Σ_e ω_e²` subject to
//! `A ω = b` gives `ω = Aᵀ λ`. The vertex rows of A are `d₀ᵀ` (the halfedges into v), so
//! their part is a vertex potential u, `ω₀ = d₀ u` with `L u = b` (graph Laplacian of the
//! constrained vertices: one sparse factorization). The loop rows are then met in the
//! complement that keeps the vertex sums: `z_j = ℓ_j − d₀ L⁻¹ d₀ᵀ ℓ_j` (one solve per loop with
//! the same factorization) and a small dense `G μ = c − ℓ·ω₀`, `G_ij = ℓ_i · z_j`.
//!
//! The norm is the plain sum over edges (unit weights), the least-norm ω that DESIGN §3.4a
//! measures (on bimba_1k it turns 4 edges beyond π/4, as documented there).
//! [`bounded_compensation`] reweights it edge by edge to push every |ω| under a bound, and
//! where that heuristic stalls adds the exact dual potential of `crate::repair` (a system of
//! difference constraints on the faces), which reaches the bound whenever any ω can.
//!
//! The sparse solve is `metrosy-sparse`'s [`SpdSolver`](metrosy_sparse::SpdSolver). A [`Compensator`] keeps its analysis,
//! its factorization and the loops' solves for the next compensation on the same mesh (the design
//! pipeline runs the source's compensation, the 3D re-solve and the loop probes on one).
//!
//! In modules: `error` ([`CompensationError`]), `compensator` (the reusable [`Compensator`], its
//! least-norm solve and the reweighted bounded one), `system` (validated constraints, the vertex
//! system and the loops' Gram matrix).

mod compensator;
mod error;
mod system;

pub use compensator::{Compensator, CompensatorStats};
pub use error::CompensationError;

use crate::metric_view::MetricView;
use metrosy_mesh::{EdgeId, FaceId, HalfedgeData, HalfedgeId, HalfedgeMesh, VertexData, VertexId};
use std::f64::consts::{PI, TAU};

/// A dual loop and the sum `Σ_γ ω` it must get.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopConstraint<'a> {
    /// The closed dual loop.
    pub halfedges: &'a [HalfedgeId],
    /// The required `Σ_γ ω`.
    pub target: f64,
}

/// Constraints beyond vertex and loop sums, as boundary alignment needs them: sums of ω along
/// open dual paths (the relative rotation of two faces: `θ_B = θ_A + Σ (ρ + ω)` along the path),
/// and faces whose relative rotation the exact repair must keep (its face potential takes one
/// value on all of them).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OpenConstraints<'a> {
    /// Open paths: each halfedge's opposite face is the next halfedge's face.
    pub paths: Vec<LoopConstraint<'a>>,
    /// Faces that keep their relative rotation.
    pub tied_faces: Vec<FaceId>,
}

/// The least-norm compensation 1-form and how well it meets its constraints.
#[derive(Clone, Debug, PartialEq)]
pub struct Compensation {
    /// ω per halfedge, antisymmetric, 0 on boundary edges.
    pub omega: HalfedgeData<f64>,
    /// `max_e |ω_e|`.
    pub max_abs: f64,
    /// The edge where it is reached (`None` without edges).
    pub max_edge: Option<EdgeId>,
    /// Largest violation of a vertex or loop constraint.
    pub residual: f64,
}

impl Compensation {
    /// Whether every `|ω_e| < π/N`, so that principal matching reads the compensated parallel
    /// field's jumps as ω itself (DESIGN §3.4).
    pub fn fits(&self, n: u32) -> bool {
        self.max_abs < PI / n.max(1) as f64
    }
}

/// Vertex targets `Σ ω = 2π k(v)/N − K(v)` at every interior vertex (k = 0 but at the listed
/// singularities), for the defects of `metric`; `None` at boundary and unreferenced vertices.
pub fn vertex_targets(
    mesh: &HalfedgeMesh,
    metric: &MetricView,
    n: u32,
    singularities: &[(VertexId, i32)],
) -> Result<VertexData<Option<f64>>, CompensationError> {
    if n == 0 {
        return Err(CompensationError::ZeroOrder);
    }
    if metric.defects().len() != mesh.num_vertices() {
        return Err(CompensationError::TargetCount { got: metric.defects().len(), expected: mesh.num_vertices() });
    }
    let mut k = mesh.vertex_data(None::<i32>);
    for &(v, kv) in singularities {
        if v.index() >= mesh.num_vertices() {
            return Err(CompensationError::VertexOutOfRange { vertex: v, vertices: mesh.num_vertices() });
        }
        if !mesh.is_interior_vertex(v) {
            return Err(CompensationError::NotInterior { vertex: v });
        }
        if k[v].replace(kv).is_some() {
            return Err(CompensationError::Duplicate { vertex: v });
        }
    }
    Ok(mesh
        .vertices()
        .map(|v| mesh.is_interior_vertex(v).then(|| TAU * k[v].unwrap_or(0) as f64 / n as f64 - metric.defects()[v]))
        .collect())
}

/// Unit weights on interior edges, 0 on boundary edges (which no dual path crosses, so ω there is
/// 0 and a boundary vertex's target is met by its interior edges alone).
fn unit_weights(mesh: &HalfedgeMesh) -> Vec<f64> {
    mesh.edges().map(|e| if mesh.is_boundary_edge(e) { 0.0 } else { 1.0 }).collect()
}

/// Whether `v` has an interior edge (its fan turns something).
pub(crate) fn has_interior_edge(mesh: &HalfedgeMesh, v: VertexId) -> bool {
    mesh.outgoing(v).any(|h| !mesh.is_boundary_edge(mesh.edge(h)))
}

/// The least-norm ω with `Σ_{h into v} ω(h) = targets[v]` at every vertex with a target and
/// `Σ_γ ω = target` along every loop.
pub fn compensation(
    mesh: &HalfedgeMesh,
    targets: &VertexData<Option<f64>>,
    loops: &[LoopConstraint<'_>],
) -> Result<Compensation, CompensationError> {
    Compensator::new(mesh).compensation(targets, loops)
}

/// How [`bounded_compensation`] pushes every `|ω_e|` under a bound.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct BoundOptions {
    /// The symmetry order N: principal matching reads ω itself only where `|ω| < π/N`.
    pub n: u32,
    /// The bound τ aimed at (a little under π/N, for a margin).
    pub bound: f64,
    /// Reweighting rounds at most.
    pub max_rounds: usize,
}

impl BoundOptions {
    /// τ = 0.95 π/N, 100 rounds.
    pub fn for_order(n: u32) -> Self {
        Self { n, bound: 0.95 * PI / n.max(1) as f64, max_rounds: 100 }
    }
    /// Sets the bound τ.
    pub fn with_bound(mut self, bound: f64) -> Self {
        self.bound = bound;
        self
    }
    /// Sets the symmetry order N (the bound is left as it is).
    pub fn with_order(mut self, n: u32) -> Self {
        self.n = n;
        self
    }
    /// Sets the most reweighting rounds.
    pub fn with_max_rounds(mut self, rounds: usize) -> Self {
        self.max_rounds = rounds;
        self
    }
}

/// The result of [`bounded_compensation`].
#[derive(Clone, Debug, PartialEq)]
pub struct BoundedCompensation {
    /// The final ω (it meets every constraint whether or not the bound was reached).
    pub compensation: Compensation,
    /// Whether every `|ω_e| < τ`.
    pub within_bound: bool,
    /// Reweighting rounds used (0 when the least-norm ω already fits).
    pub rounds: usize,
    /// Whether the exact repair (a dual potential, DESIGN §3.4a) ran after the reweighting and
    /// brought every non-forced edge under the bound: `None` when it was not needed, `Some(false)`
    /// when no ω meets the bound for these targets (a closed dual curve encloses more demand
    /// than its edges can carry).
    pub repaired: Option<bool>,
    /// Edges whose weight was lowered, in edge order.
    pub reweighted: Vec<EdgeId>,
    /// Edges at forced vertices (target beyond valence · π/N), left at their least-norm weight:
    /// no ω can keep them all under π/N.
    pub forced_edges: Vec<EdgeId>,
    /// The weights `c_e` of the last solve, per edge: a start for the reweighting of a problem
    /// that differs little ([`Compensator::smoothest_from`]), which then needs fewer rounds.
    pub weights: Vec<f64>,
}

/// DESIGN §3.4a: ω meeting the same constraints with every `|ω_e| < τ`, where the least-norm
/// one breaks the bound. Iteratively reweighted least norm: minimise `Σ ω_e² / c_e`, and
/// after every solve scale `c_e` by `(τ'/|ω_e|)²` (τ' = 0.98 τ) on the edges over τ', so that the
/// next solve routes that rotation through their neighbours; edges at forced vertices are left
/// alone, so that what cannot be avoided stays in their rings. Stops when every other edge is
/// under τ, after `max_rounds`, or when five rounds remove less than 1% of the excess. One
/// symbolic analysis serves every round (the weighted Laplacian keeps its pattern). What is left
/// over the bound then goes to an exact repair: a face potential (it changes no vertex or loop
/// sum) found by shortest paths on the dual graph, which succeeds exactly when some ω meets
/// every constraint with every non-forced edge under 0.98 τ. [`BoundedCompensation::within_bound`]
/// says whether the bound was reached, [`BoundedCompensation::repaired`] whether the repair ran.
pub fn bounded_compensation(
    mesh: &HalfedgeMesh,
    targets: &VertexData<Option<f64>>,
    loops: &[LoopConstraint<'_>],
    options: &BoundOptions,
) -> Result<BoundedCompensation, CompensationError> {
    Compensator::new(mesh).bounded(targets, loops, options)
}

/// [`bounded_compensation`] closest to a given form `base` instead of closest to 0: minimises
/// `Σ (ω_e − base_e)² / c_e` under the same constraints and bound. With `base` the form a
/// source metric's field has in the embedding (DESIGN §3.6), the result is that field wherever
/// it already meets every constraint and the bound, and moves it as little as it can elsewhere.
pub fn bounded_compensation_near(
    mesh: &HalfedgeMesh,
    targets: &VertexData<Option<f64>>,
    loops: &[LoopConstraint<'_>],
    base: &HalfedgeData<f64>,
    options: &BoundOptions,
) -> Result<BoundedCompensation, CompensationError> {
    Compensator::new(mesh).bounded_near(targets, loops, base, options)
}
