//! The index of a field at every interior vertex and its turning number along a dual loop (DESIGN §2),
//! with the loop targets a compensation needs: everything about counting turns, in one place.
//!
//! Both come out as whole multiples of `2π/N` up to rounding; they are returned as the integer
//! with the rounding error beside it, so that a caller can tell a clean count from a doubtful one.

use crate::field::{FieldError, RosyField};
use crate::matching::{ConnectionCountError, MatchingError, check_connection, jump, red_n};
use crate::metric_view::MetricView;
use metrosy_mesh::{HalfedgeId, HalfedgeMesh, VertexData, VertexId};
use std::f64::consts::TAU;

/// A field, metric or loop does not fit the mesh, or the metric is inconsistent.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TopologyError {
    /// The field does not fit the mesh.
    #[error(transparent)]
    Field(#[from] FieldError),
    /// The metric's connection does not fit the mesh.
    #[error(transparent)]
    Connection(#[from] ConnectionCountError),
    /// The metric's defects do not fit the mesh.
    #[error("metric has {got} vertex defects for a mesh with {expected} vertices")]
    DefectCount {
        /// Defects given.
        got: usize,
        /// Vertices of the mesh.
        expected: usize,
    },
    /// The holonomy around a vertex is not its angle defect modulo 2π: the connection and the
    /// defects come from different metrics.
    #[error("{vertex}: holonomy {holonomy} differs from angle defect {defect} by {} turns, not a whole number", (.holonomy - .defect) / std::f64::consts::TAU)]
    DefectMismatch {
        /// The vertex.
        vertex: VertexId,
        /// `Σ ρ` around it.
        holonomy: f64,
        /// Its angle defect `K(v)`.
        defect: f64,
    },
    /// A dual loop is empty.
    #[error("dual loop is empty")]
    EmptyLoop,
    /// A dual loop crosses a halfedge without a face on both sides, or one outside the mesh.
    #[error("dual loop position {position}: {halfedge} is not an interior halfedge of the mesh")]
    NotInterior {
        /// Position in the loop.
        position: usize,
        /// The halfedge.
        halfedge: HalfedgeId,
    },
    /// Two consecutive halfedges of a dual loop do not share a face.
    #[error("dual loop position {position}: {halfedge} does not continue from the face its predecessor enters")]
    NotClosed {
        /// Position in the loop.
        position: usize,
        /// The halfedge.
        halfedge: HalfedgeId,
    },
    /// A dual loop leaves a face through the edge it entered by.
    #[error("dual loop position {position}: {halfedge} goes back across the edge it entered by")]
    Backtrack {
        /// Position in the loop.
        position: usize,
        /// The halfedge.
        halfedge: HalfedgeId,
    },
}

impl From<MatchingError> for TopologyError {
    fn from(e: MatchingError) -> Self {
        match e {
            MatchingError::Field(f) => Self::Field(f),
            MatchingError::Connection(c) => Self::Connection(c),
        }
    }
}

/// The indices of a field at the interior vertices of a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexIndices {
    /// The symmetry order N.
    pub n: u32,
    /// `k(v)` with index `k/N`; `None` at boundary and unreferenced vertices.
    pub k: VertexData<Option<i32>>,
    /// Largest distance of `N Σ(ρ + δ) / 2π` from its integer, over all vertices (0 in exact arithmetic).
    pub max_rounding_error: f64,
}

impl VertexIndices {
    /// The singular vertices `(v, k)` with `k ≠ 0`, in vertex order.
    pub fn singularities(&self) -> Vec<(VertexId, i32)> {
        self.k.iter().filter_map(|(v, k)| k.filter(|&k| k != 0).map(|k| (v, k))).collect()
    }
}

fn check(mesh: &HalfedgeMesh, field: &RosyField, metric: &MetricView) -> Result<(), TopologyError> {
    field.check_mesh(mesh)?;
    check_connection(mesh, metric.connection())?;
    if metric.defects().len() != mesh.num_vertices() {
        return Err(TopologyError::DefectCount { got: metric.defects().len(), expected: mesh.num_vertices() });
    }
    Ok(())
}

/// The index `k(v)/N` of `field` at every interior vertex, measured in `metric`.
///
/// DESIGN §2 defines `2π ind(v) = K(v) + Σ δ(h)` over the halfedges into v. This evaluates the
/// same number without carrying K's rounding into the count: `Σ (ρ(h) + δ(h))` telescopes the
/// face angles away, so it is a whole multiple of `2π/N` up to the rounding of the additions, and
/// `Σ ρ = K(v) + 2πj` for a whole j that the defect only has to fix to the nearest turn. So
/// `k = round(N Σ(ρ + δ)/2π) − N j`, exact whatever the accuracy of K, and Poincaré–Hopf holds
/// exactly because ρ and δ are antisymmetric. [`index_by_defect`] is the literal formula.
pub fn vertex_indices(
    mesh: &HalfedgeMesh,
    field: &RosyField,
    metric: &MetricView,
) -> Result<VertexIndices, TopologyError> {
    check(mesh, field, metric)?;
    let n = field.n();
    let rho = metric.connection();
    let mut k = mesh.vertex_data(None);
    let mut max_rounding_error = 0.0f64;
    for v in mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)) {
        let (mut holonomy, mut total) = (0.0, 0.0);
        for h in mesh.incoming(v) {
            holonomy += rho.angle(h);
            total += rho.angle(h) + jump(mesh, field, rho, h);
        }
        let defect = metric.defects()[v];
        let turns = (holonomy - defect) / TAU;
        if (turns - turns.round()).abs() > 0.25 || !turns.is_finite() {
            return Err(TopologyError::DefectMismatch { vertex: v, holonomy, defect });
        }
        let q = total * n as f64 / TAU;
        max_rounding_error = max_rounding_error.max((q - q.round()).abs());
        k[v] = Some((q.round() - n as f64 * turns.round()) as i32);
    }
    Ok(VertexIndices { n, k, max_rounding_error })
}

/// `N (K(v) + Σ δ(h)) / 2π`, the index at interior vertex `v` in units of `1/N` as DESIGN §2
/// writes it, before rounding; `None` at boundary or unreferenced vertices.
pub fn index_by_defect(
    mesh: &HalfedgeMesh,
    field: &RosyField,
    metric: &MetricView,
    v: VertexId,
) -> Result<Option<f64>, TopologyError> {
    check(mesh, field, metric)?;
    if v.index() >= mesh.num_vertices() || !mesh.is_interior_vertex(v) {
        return Ok(None);
    }
    let sum: f64 = mesh.incoming(v).map(|h| jump(mesh, field, metric.connection(), h)).sum();
    Ok(Some(field.n() as f64 * (metric.defects()[v] + sum) / TAU))
}

/// A turning number `T(γ) = 2π t / N`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurningNumber {
    /// The whole number `t`.
    pub t: i64,
    /// `T(γ)` in radians, before rounding.
    pub radians: f64,
    /// `|N T / 2π − t|`.
    pub rounding_error: f64,
}

/// The turning number of `field` along the closed dual loop `halfedges`, measured in `metric`
/// (DESIGN §2): with `α_i` the angle, in `face(h_i)`'s layout, of the segment from the midpoint
/// of the edge it enters by to the midpoint of `h_i`,
/// `T(γ) = Σ δ(h_i) − Σ red_1(α_{i+1} − α_i − ρ(h_i))`. Around an interior vertex
/// (`mesh.incoming(v)`) it is `2π (ind(v) − 1)`.
pub fn turning_number(
    mesh: &HalfedgeMesh,
    field: &RosyField,
    metric: &MetricView,
    halfedges: &[HalfedgeId],
) -> Result<TurningNumber, TopologyError> {
    field.check_mesh(mesh)?;
    check_connection(mesh, metric.connection())?;
    check_loop(mesh, halfedges)?;
    let rho = metric.connection();
    let jumps: f64 = halfedges.iter().map(|&h| jump(mesh, field, rho, h)).sum();
    let turning = turning_sum(mesh, metric, halfedges);
    let radians = jumps - turning;
    let q = radians * field.n() as f64 / TAU;
    Ok(TurningNumber { t: q.round() as i64, radians, rounding_error: (q - q.round()).abs() })
}

/// Fails unless `halfedges` is a closed dual loop of interior halfedges without backtracking.
pub(crate) fn check_loop(mesh: &HalfedgeMesh, halfedges: &[HalfedgeId]) -> Result<(), TopologyError> {
    let m = halfedges.len();
    if m == 0 {
        return Err(TopologyError::EmptyLoop);
    }
    for (position, &h) in halfedges.iter().enumerate() {
        if h.index() >= mesh.num_halfedges() || mesh.face(h).is_none() || mesh.opposite_face(h).is_none() {
            return Err(TopologyError::NotInterior { position, halfedge: h });
        }
    }
    for i in 0..m {
        let (prev, h) = (halfedges[(i + m - 1) % m], halfedges[i]);
        if mesh.opposite_face(prev) != mesh.face(h) {
            return Err(TopologyError::NotClosed { position: i, halfedge: h });
        }
        if mesh.twin(prev) == h {
            return Err(TopologyError::Backtrack { position: i, halfedge: h });
        }
    }
    Ok(())
}

/// The loop's own turning relative to transport, `τ(γ) = Σ red_1(α_{i+1} − α_i − ρ(h_i))`
/// (see [`turning_number`]); `T(γ) = Σ δ − τ(γ)`.
pub fn loop_turning(mesh: &HalfedgeMesh, metric: &MetricView, halfedges: &[HalfedgeId]) -> Result<f64, TopologyError> {
    check_connection(mesh, metric.connection())?;
    check_loop(mesh, halfedges)?;
    Ok(turning_sum(mesh, metric, halfedges))
}

fn turning_sum(mesh: &HalfedgeMesh, metric: &MetricView, halfedges: &[HalfedgeId]) -> f64 {
    let m = halfedges.len();
    let rho = metric.connection();
    // α_i: from the midpoint of the entering edge (twin of h_{i−1}, in face(h_i)) to that of h_i.
    let alpha = |i: usize| -> f64 {
        let h = halfedges[i];
        let enter = mesh.twin(halfedges[(i + m - 1) % m]);
        let d = metric.midpoint(mesh, h).unwrap_or_default() - metric.midpoint(mesh, enter).unwrap_or_default();
        d.y.atan2(d.x)
    };
    let mut turning = 0.0;
    for (i, &h) in halfedges.iter().enumerate() {
        turning += red_n(alpha((i + 1) % m) - alpha(i) - rho.angle(h), 1);
    }
    turning
}

/// The target `Σ_γ ω = T + τ(γ)` for turning number `T = 2π t/N` along `halfedges`
/// (DESIGN §3.4), with τ the loop's own turning in `metric`.
pub fn loop_target(
    mesh: &HalfedgeMesh,
    metric: &MetricView,
    halfedges: &[HalfedgeId],
    n: u32,
    t: i64,
) -> Result<f64, TopologyError> {
    Ok(TAU * t as f64 / n.max(1) as f64 + loop_turning(mesh, metric, halfedges)?)
}

/// The turning number `t` (T = 2πt/N) along `halfedges` that needs the least `|Σ_γ ω|`.
pub fn least_turning(
    mesh: &HalfedgeMesh,
    metric: &MetricView,
    halfedges: &[HalfedgeId],
    n: u32,
) -> Result<i64, TopologyError> {
    let tau = loop_turning(mesh, metric, halfedges)?;
    Ok((-tau * n.max(1) as f64 / TAU).round() as i64)
}
