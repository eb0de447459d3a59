//! What the user asks for ([`RosySpec`]) and how the pipeline works for it ([`DesignOptions`]).

use metrosy_holonomy::DualLoop;
use metrosy_mesh::{FaceId, VertexId};
use metrosy_metric::NewtonOptions;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Where the connection that the design starts from comes from (DESIGN §3.6).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MetricSource {
    /// The exact flat cone metric by vertex scaling with intrinsic Delaunay flips: the paper's
    /// method, on any manifold mesh.
    #[default]
    FlatCone,
    /// The exact flat cone metric by inversive-distance Ricci flow (the paper's other
    /// solver); where it fails, vertex scaling, with the reason in
    /// [`Design::fallback`](crate::Design::fallback).
    RicciFlow,
    /// Linear scaling, its residual compensated.
    LinearScaling,
    /// The input metric, fully compensated (Crane–Desbrun–Schröder 2010 trivial connections).
    Input,
}

/// What the design's final solve in the embedding minimizes, among the fields with the
/// prescribed topology (DESIGN §3.4d).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum FieldObjective {
    /// The least Dirichlet energy `Σ w_e δ_e²` (`w_e = |e|²/(A_f + A_g)`, δ the jumps in the
    /// embedding's connection): the smoothest field with exactly the prescribed singularities,
    /// jumps under the bound, and the loops' turning numbers (those not prescribed chosen by
    /// rounding the least-energy field's).
    #[default]
    Smoothest,
    /// Closest to the source metric's parallel field read in the embedding (the paper's field,
    /// changed only where the embedding needs it): for a field that follows the flat cone
    /// metric's geometry rather than the least energy, and the loops' turning numbers of the
    /// source's Levi-Civita connection.
    NearSource,
}

/// A loop with a prescribed turning number `T = 2π · turning / N`.
#[derive(Clone, Debug, PartialEq)]
pub struct TurningConstraint {
    /// The loop.
    pub dual_loop: DualLoop,
    /// Turning number in units of 2π/N.
    pub turning: i64,
}

/// What the user asks for: N, singularities, turning numbers, a base direction, a source.
#[derive(Clone, Debug, PartialEq)]
pub struct RosySpec {
    /// Symmetry order N ≥ 1.
    pub n: u32,
    /// Singularities: vertex and k, index k/N.
    pub singularities: Vec<(VertexId, i32)>,
    /// Loops with prescribed turning numbers; the library completes a homology basis with its
    /// generators at their smoothest admissible turning numbers.
    pub turning: Vec<TurningConstraint>,
    /// Optional base direction: a face and a 3D vector (projected into the face).
    pub base: Option<(FaceId, Vector3<f64>)>,
    /// The metric the design starts from.
    pub source: MetricSource,
    /// Align the field with the boundary on every face at the boundary (crate::align); the
    /// corners it turns at are chosen to satisfy Poincaré–Hopf, `Σ k + Σ m = N χ`.
    pub align_boundary: bool,
}

impl RosySpec {
    /// These singularities, default turning numbers, the flat cone metric.
    pub fn new(n: u32, singularities: Vec<(VertexId, i32)>) -> Self {
        Self {
            n,
            singularities,
            turning: Vec::new(),
            base: None,
            source: MetricSource::FlatCone,
            align_boundary: false,
        }
    }
    /// With the field aligned to the boundary.
    pub fn with_boundary_alignment(mut self) -> Self {
        self.align_boundary = true;
        self
    }
    /// With this metric source.
    pub fn with_source(mut self, source: MetricSource) -> Self {
        self.source = source;
        self
    }
    /// With a prescribed turning number on a loop.
    pub fn with_turning(mut self, dual_loop: DualLoop, turning: i64) -> Self {
        self.turning.push(TurningConstraint { dual_loop, turning });
        self
    }
    /// With a base direction.
    pub fn with_base(mut self, face: FaceId, direction: Vector3<f64>) -> Self {
        self.base = Some((face, direction));
        self
    }
}

/// Solver settings of the pipeline.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct DesignOptions {
    /// Newton settings of the flat cone metric.
    pub newton: NewtonOptions,
    /// Every |ω| is kept under `jump_margin · π/N`, so that principal matching reads it; where
    /// that cannot be done, under `(1 − 10⁻⁶) π/N` before anything is spread.
    pub jump_margin: f64,
    /// Reweighting rounds of the bounded re-solve (DESIGN §3.4a).
    pub max_rounds: usize,
    /// Most vertex rings a singularity may be spread over.
    pub max_spread_rings: usize,
    /// Share of its ring's turning a vertex of a spread ball may be given.
    pub spread_load: f64,
    /// Most group-forced vertex sets the exact re-solve may give index (DESIGN §3.4a).
    pub max_forced_sets: usize,
    /// Refine the mesh where a vertex or a region cannot carry what the spec asks of it, so that
    /// the design is exact vertex by vertex instead of spreading (see [`DesignRefinement`](crate::design::DesignRefinement)).
    pub refine: bool,
    /// Most refinement rounds.
    pub max_refine_rounds: usize,
    /// What the final solve in the embedding minimizes.
    pub objective: FieldObjective,
}

impl Default for DesignOptions {
    fn default() -> Self {
        Self {
            newton: NewtonOptions::default(),
            jump_margin: 0.95,
            max_rounds: 100,
            max_spread_rings: 4,
            spread_load: 0.8,
            max_forced_sets: 400,
            refine: false,
            max_refine_rounds: 24,
            objective: FieldObjective::Smoothest,
        }
    }
}

impl DesignOptions {
    /// With these Newton settings for the flat cone metric.
    pub fn with_newton(mut self, newton: NewtonOptions) -> Self {
        self.newton = newton;
        self
    }
    /// With this jump margin (a share of π/N, in (0, 1)).
    pub fn with_jump_margin(mut self, margin: f64) -> Self {
        self.jump_margin = margin;
        self
    }
    /// With at most this many reweighting rounds.
    pub fn with_max_rounds(mut self, rounds: usize) -> Self {
        self.max_rounds = rounds;
        self
    }
    /// With singularities spread over at most this many rings.
    pub fn with_max_spread_rings(mut self, rings: usize) -> Self {
        self.max_spread_rings = rings;
        self
    }
    /// With this share of its ring's turning given to a vertex of a spread ball.
    pub fn with_spread_load(mut self, load: f64) -> Self {
        self.spread_load = load;
        self
    }
    /// With at most this many group-forced vertex sets given index by the 3D re-solve.
    pub fn with_max_forced_sets(mut self, sets: usize) -> Self {
        self.max_forced_sets = sets;
        self
    }
    /// With local refinement where the mesh cannot carry the spec (strictly exact designs).
    pub fn with_refine(mut self, refine: bool) -> Self {
        self.refine = refine;
        self
    }
    /// With at most this many refinement rounds.
    pub fn with_max_refine_rounds(mut self, rounds: usize) -> Self {
        self.max_refine_rounds = rounds;
        self
    }
    /// With this objective for the final solve in the embedding.
    pub fn with_objective(mut self, objective: FieldObjective) -> Self {
        self.objective = objective;
        self
    }
}
