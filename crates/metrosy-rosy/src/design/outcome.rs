//! What a design returns ([`Design`], its [`DesignStatus`]) and why it may fail ([`DesignError`]).

use super::fallback::Fallback;
use super::refine::DesignRefinement;
use super::spec::MetricSource;
use crate::align::{AlignmentError, AlignmentReport};
use crate::compensation::CompensationError;
use crate::field::RosyField;
use crate::forced::ForcedVertex;
use crate::index::TopologyError;
use crate::propagate::PropagationError;
use crate::report::{Comparison, TopologyReport};
use crate::spread::SpreadBall;
use metrosy_holonomy::{BasisError, DualLoop};
use metrosy_mesh::refine::RefineError;
use metrosy_mesh::{GeometryError, HalfedgeData, VertexId};
use metrosy_metric::ConeMetric;
use serde::Serialize;

/// Where a loop of the design comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LoopKind {
    /// A loop the user gave a turning number.
    User,
    /// A handle generator of the homology basis (turning number chosen by the design).
    Handle,
    /// A loop around a boundary component.
    Boundary,
}

impl std::fmt::Display for LoopKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LoopKind::User => "user",
            LoopKind::Handle => "handle",
            LoopKind::Boundary => "boundary",
        })
    }
}

/// One loop of the design.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignedLoop {
    /// Where the loop comes from.
    pub kind: LoopKind,
    /// The loop.
    pub dual_loop: DualLoop,
    /// Prescribed turning number, in units of 2π/N.
    pub target: i64,
    /// Turning number measured on the output field in the embedding.
    pub measured: Option<i64>,
    /// Holonomy `Σ ρ` of the loop in the source metric.
    pub holonomy_source: f64,
    /// Holonomy in the embedding.
    pub holonomy_input: f64,
}

/// A singularity spread over a ball (or a cluster around a forced place), with what the output
/// has inside it.
#[derive(Clone, Debug, PartialEq)]
pub struct Spread {
    /// The ball.
    pub ball: SpreadBall,
    /// Sum of the measured k inside the ball (must equal `ball.k`).
    pub measured: i32,
    /// Singular vertices of the output inside the ball.
    pub singular: usize,
    /// Prescribed singularities (k ≠ 0) inside the ball.
    pub prescribed: usize,
}

impl Spread {
    /// Singularities the ball has beyond the prescribed ones.
    pub fn extra(&self) -> usize {
        self.singular.saturating_sub(self.prescribed)
    }
}

/// Wall-clock seconds per stage.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Timings {
    /// Refinement (0 without it).
    pub refine: f64,
    /// The source metric.
    pub metric: f64,
    /// The homology basis.
    pub basis: f64,
    /// Compensation in the source and the 3D re-solve.
    pub compensation: f64,
    /// Propagation and the topology report.
    pub field: f64,
}

/// How the output's topology stands to the spec.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DesignStatus {
    /// Measured singularities are the prescribed ones, vertex by vertex; every loop has its
    /// turning number; an aligned field is aligned and turns at its corners as designed.
    Exact,
    /// Every prescribed sum is honoured, but a singularity too large for its vertex is spread
    /// over a ball of vertices around it ([`Design::spread`]).
    Spread,
    /// Every prescribed sum is honoured, but vertices or regions that cannot be regular on this
    /// mesh (forced, DESIGN §3.4a) carry zero-sum clusters ([`Design::forced`]).
    Forced,
    /// The topology differs from the prescribed one beyond reported clusters.
    NotExact,
}

/// The designed field and everything measured about it.
#[derive(Clone, Debug)]
pub struct Design {
    /// The field, in the 3D face frames of the mesh it was designed on: the input mesh, or the
    /// refined one ([`Design::refinement`]).
    pub field: RosyField,
    /// Its topology, measured in the embedding.
    pub report: TopologyReport,
    /// Measured singularities against the spec, vertex by vertex.
    pub comparison: Comparison,
    /// Singularities that one vertex could not carry, spread over a ball, and clusters around
    /// forced places.
    pub spread: Vec<Spread>,
    /// The loops whose turning numbers were prescribed.
    pub loops: Vec<DesignedLoop>,
    /// The source actually used.
    pub source: MetricSource,
    /// Why the requested source was replaced, if it was.
    pub fallback: Option<Fallback>,
    /// The flat cone or linear metric, when one was computed.
    pub metric: Option<ConeMetric>,
    /// The compensating 1-form in the embedding: the field is the parallel field of `ρ₃ + ω`.
    pub omega: HalfedgeData<f64>,
    /// Largest |ω| in the embedding (principal matching needs it under π/N).
    pub max_omega: f64,
    /// Whether |ω| had to go beyond the jump margin (up to `(1 − 10⁻⁶) π/N`) to avoid spreading.
    pub beyond_margin: bool,
    /// How far the 3D re-solve moved the source's field: max and mean |Δω| over edges.
    pub moved: (f64, f64),
    /// Reweighting rounds the 3D re-solve needed.
    pub rounds: usize,
    /// How the field follows the boundary, when alignment was asked for.
    pub alignment: Option<AlignmentReport>,
    /// Vertices where no regular face field exists for this spec, then the group-forced vertex
    /// sets the 3D re-solve had to give index (`group` non-empty; see [`ForcedVertex`]).
    pub forced: Vec<ForcedVertex>,
    /// The refined mesh the field lives on, when the design refined.
    pub refinement: Option<DesignRefinement>,
    /// Time per stage.
    pub timings: Timings,
}

impl Design {
    /// How the topology stands to the spec; see [`DesignStatus`].
    pub fn status(&self) -> DesignStatus {
        let loops = self.loops.iter().all(|l| l.measured == Some(l.target));
        let aligned = self.alignment.as_ref().is_none_or(|a| a.is_aligned() && a.corners_hold());
        if !(loops && aligned) {
            return DesignStatus::NotExact;
        }
        if self.comparison.is_exact() {
            return DesignStatus::Exact;
        }
        // Every vertex that differs must lie in a ball that sums right.
        let mut in_ball = std::collections::HashSet::new();
        for s in &self.spread {
            if s.measured != s.ball.k {
                return DesignStatus::NotExact;
            }
            in_ball.extend(s.ball.distribution.iter().map(|d| d.0));
        }
        if !self.comparison.duplicates.is_empty() || self.differing_vertices().iter().any(|v| !in_ball.contains(v)) {
            return DesignStatus::NotExact;
        }
        // Forced: a regular vertex, or a region, that cannot be regular; a prescribed singularity
        // too large for its vertex alone is spread.
        if self.forced.iter().any(|f| f.k == 0 || !f.group.is_empty()) {
            DesignStatus::Forced
        } else {
            DesignStatus::Spread
        }
    }

    /// Exactly the prescribed singularities, vertex by vertex, and turning numbers (and, when
    /// asked for, alignment): [`DesignStatus::Exact`].
    pub fn is_exact(&self) -> bool {
        self.status() == DesignStatus::Exact
    }

    /// Singularities of the output beyond the prescribed ones, inside the reported balls and
    /// clusters.
    pub fn extra_singularities(&self) -> usize {
        self.spread.iter().map(Spread::extra).sum()
    }

    /// The vertices whose measured k differs from the prescribed one.
    pub fn differing_vertices(&self) -> Vec<VertexId> {
        let c = &self.comparison;
        let mut v: Vec<VertexId> = c
            .excess
            .iter()
            .map(|e| e.0)
            .chain(c.missing.iter().map(|m| m.0))
            .chain(c.wrong.iter().map(|w| w.0))
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    }
}

/// Why a design could not be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DesignError {
    /// N = 0.
    #[error("symmetry order N must be at least 1")]
    ZeroOrder,
    /// Poincaré–Hopf fails on a closed component.
    #[error("Poincaré–Hopf fails on closed component {component}: the indices sum to {sum}/{n}, but its χ = {chi} needs {}/{n}", .chi * i64::from(*.n))]
    PoincareHopf {
        /// The component.
        component: usize,
        /// Σ k.
        sum: i64,
        /// N.
        n: u32,
        /// Its Euler characteristic.
        chi: i64,
    },
    /// The spec does not fit the mesh (unknown vertex, boundary vertex, duplicate, dependent
    /// loops…).
    #[error(transparent)]
    Compensation(#[from] CompensationError),
    /// The embedding has an invalid triangle.
    #[error("the input mesh has a degenerate triangle: {0}")]
    Geometry(#[from] GeometryError),
    /// The homology basis failed.
    #[error(transparent)]
    Basis(#[from] BasisError),
    /// A loop could not be measured.
    #[error(transparent)]
    Topology(#[from] TopologyError),
    /// Propagation failed.
    #[error(transparent)]
    Propagation(#[from] PropagationError),
    /// The boundary cannot be aligned as asked.
    #[error(transparent)]
    Alignment(#[from] AlignmentError),
    /// The refined mesh could not be built.
    #[error(transparent)]
    Refine(#[from] RefineError),
    /// User loops are given on the input mesh's faces, which refinement renumbers.
    #[error("refinement cannot keep loops given by the user: prescribe their turning numbers without --refine")]
    RefineWithUserLoops,
}
