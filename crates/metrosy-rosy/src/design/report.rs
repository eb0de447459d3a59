//! The design's report as data (`report.json` of `metrosy design`): a serializable view of a
//! [`Design`] that borrows from it, and the sentences that say why a design is not exact.

use super::outcome::{Design, DesignStatus, LoopKind, Timings};
use super::refine::RefineRound;
use super::spec::{MetricSource, RosySpec};
use crate::align::AlignmentReport;
use crate::cones::ConeSummary;
use crate::forced::ForcedVertex;
use crate::report::{Comparison, TopologyReport};
use metrosy_mesh::{FaceId, SurfaceMesh, VertexId};
use metrosy_metric::{ConeMetric, IterationRecord, Triangulation};
use serde::Serialize;

/// Everything measured about a design, ready to serialize (with `serde_json`, the `report.json`
/// that `metrosy design` writes).
///
/// ```
/// use metrosy_mesh::{VertexId, shapes};
/// use metrosy_rosy::design::DesignReport;
/// use metrosy_rosy::{RosySpec, design};
///
/// let sphere = shapes::icosphere(2);
/// let spec = RosySpec::new(4, (0..8).map(|i| (VertexId::new(i), 1)).collect());
/// let d = design(&sphere, &spec).unwrap();
/// let report = DesignReport::new("sphere", &sphere, &spec, &d);
/// let json = serde_json::to_value(&report).unwrap();
/// assert_eq!(json["status"], "exact");
/// assert_eq!(json["prescribed"][0], serde_json::json!([0, 1]));
/// ```
#[derive(Clone, Debug, Serialize)]
#[non_exhaustive]
pub struct DesignReport<'a> {
    /// The mesh's name, as the caller gives it.
    pub mesh: &'a str,
    /// Vertices of the mesh the field lives on (the refined one, if refined).
    pub vertices: usize,
    /// Its faces.
    pub faces: usize,
    /// The order N.
    pub n: u32,
    /// Whether the status is [`DesignStatus::Exact`].
    pub exact: bool,
    /// `exact`, `spread` or `forced` (prescribed sums honoured, with reported clusters), or
    /// `not_exact`.
    pub status: DesignStatus,
    /// Singularities beyond the prescribed ones, inside the reported clusters.
    pub extra_singularities: usize,
    /// Why not exact, if not ([`Design::problems`]).
    pub problems: Vec<String>,
    /// The spec's singularities.
    pub prescribed: &'a [(VertexId, i32)],
    /// The measured topology.
    pub topology: &'a TopologyReport,
    /// Measured against prescribed, vertex by vertex.
    pub comparison: &'a Comparison,
    /// Spread singularities and clusters.
    pub spread: Vec<SpreadSummary>,
    /// The designed loops.
    pub loops: Vec<LoopSummary>,
    /// The source metric used.
    pub source: MetricSource,
    /// Why the requested source was replaced, if it was.
    pub fallback: Option<String>,
    /// Largest |ω| in the embedding.
    pub max_omega: f64,
    /// How far the 3D re-solve moved the source's field.
    pub moved: Moved,
    /// Reweighting rounds of the 3D re-solve.
    pub rounds: usize,
    /// Forced vertices and what helps.
    pub forced: &'a [ForcedVertex],
    /// Boundary alignment, when asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alignment: Option<&'a AlignmentReport>,
    /// The source metric's solve, when one was computed.
    pub metric: Option<MetricSummary>,
    /// Seconds per stage.
    pub timings: &'a Timings,
    /// Streamlines drawn, when the caller drew any (the command line does).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub streamlines: Option<usize>,
    /// The refinement, if the design refined.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub refinement: Option<RefinementSummary<'a>>,
    /// How the cones were chosen, when they were chosen automatically ([`crate::cones`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub auto_cones: Option<ConeSummary>,
}

/// A spread singularity or a cluster, in the report.
#[derive(Clone, Debug, Serialize)]
pub struct SpreadSummary {
    /// The prescribed vertex the ball is centred at.
    pub vertex: VertexId,
    /// Its index numerator.
    pub k: i32,
    /// Rings of the ball.
    pub rings: usize,
    /// The ball's vertices and the k given to each.
    pub distribution: Vec<(VertexId, i32)>,
    /// The sum of the measured k over the ball.
    pub measured: i32,
}

/// A designed loop, in the report.
#[derive(Clone, Debug, Serialize)]
pub struct LoopSummary {
    /// Whose loop it is.
    pub kind: LoopKind,
    /// Its faces, in order.
    pub faces: Vec<FaceId>,
    /// The prescribed turning number (in units of 2π/N).
    pub target: i64,
    /// The measured one, if the measurement was clean.
    pub measured: Option<i64>,
    /// Holonomy of the loop in the source metric.
    pub holonomy_source: f64,
    /// Holonomy of the loop in the input metric.
    pub holonomy_input: f64,
}

/// Max and mean |Δω| over the edges.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Moved {
    /// The largest.
    pub max: f64,
    /// The mean.
    pub mean: f64,
}

/// A metric's solve, in a report.
#[derive(Clone, Debug, Serialize)]
pub struct MetricSummary {
    /// The method (`VertexScaling`, `RicciFlow`, `LinearScaling`).
    pub method: String,
    /// `max |K̂ − K|`.
    pub max_residual: f64,
    /// How the solve ended: `Tolerance`, `RoundOff` (stalled within the round-off bound) or
    /// `Stalled` (stalled above it but at most 1e-8).
    pub convergence: String,
    /// The round-off bound of the residual.
    pub round_off: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// How the triangulation changed.
    #[serde(flatten)]
    pub triangulation: TriangulationSummary,
    /// Every iteration.
    pub history: Vec<IterationSummary>,
}

impl From<&ConeMetric> for MetricSummary {
    fn from(m: &ConeMetric) -> Self {
        Self {
            method: format!("{:?}", m.method),
            convergence: format!("{:?}", m.convergence),
            round_off: m.round_off,
            max_residual: m.max_residual,
            iterations: m.iterations,
            triangulation: TriangulationSummary::from(m),
            history: m.history.iter().map(IterationSummary::from).collect(),
        }
    }
}

/// How a metric's triangulation changed.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct TriangulationSummary {
    /// Intrinsic Delaunay flips made, `null` when solved on the input triangulation.
    pub flips: Option<usize>,
    /// Input faces whose chords fold in the metric (carried by signed corner angles).
    pub folded_faces: usize,
}

impl From<&ConeMetric> for TriangulationSummary {
    fn from(m: &ConeMetric) -> Self {
        let flips = match m.triangulation {
            Triangulation::IntrinsicDelaunay { flips } => Some(flips),
            _ => None,
        };
        Self { flips, folded_faces: m.folded_faces.len() }
    }
}

/// One Newton iteration, in a report.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct IterationSummary {
    /// Its number (0: the initial state).
    pub iteration: usize,
    /// `max |K̂ − K|` after it.
    pub max_residual: f64,
    /// The energy.
    pub energy: f64,
    /// The step length taken.
    pub step: f64,
}

impl From<&IterationRecord> for IterationSummary {
    fn from(r: &IterationRecord) -> Self {
        Self { iteration: r.iteration, max_residual: r.max_residual, energy: r.energy, step: r.step }
    }
}

/// The refinement, in a report: what was refined and why.
#[derive(Clone, Debug, Serialize)]
pub struct RefinementSummary<'a> {
    /// Vertices of the input.
    pub input_vertices: usize,
    /// Faces of the input.
    pub input_faces: usize,
    /// Vertices of the refined mesh.
    pub vertices: usize,
    /// Faces of the refined mesh.
    pub faces: usize,
    /// Every round.
    pub rounds: &'a [RefineRound],
}

impl<'a> DesignReport<'a> {
    /// The report of `d`, designed from `spec` on `input` (named `name`).
    pub fn new(name: &'a str, input: &SurfaceMesh, spec: &'a RosySpec, d: &'a Design) -> Self {
        let mesh = d.refinement.as_ref().map_or(input, |r| r.mesh());
        let status = d.status();
        Self {
            mesh: name,
            vertices: mesh.num_vertices(),
            faces: mesh.num_faces(),
            n: spec.n,
            exact: status == DesignStatus::Exact,
            status,
            extra_singularities: d.extra_singularities(),
            problems: d.problems(),
            prescribed: &spec.singularities,
            topology: &d.report,
            comparison: &d.comparison,
            spread: d
                .spread
                .iter()
                .map(|s| SpreadSummary {
                    vertex: s.ball.vertex,
                    k: s.ball.k,
                    rings: s.ball.rings,
                    distribution: s.ball.distribution.clone(),
                    measured: s.measured,
                })
                .collect(),
            loops: d
                .loops
                .iter()
                .map(|l| LoopSummary {
                    kind: l.kind,
                    faces: l.dual_loop.faces().collect(),
                    target: l.target,
                    measured: l.measured,
                    holonomy_source: l.holonomy_source,
                    holonomy_input: l.holonomy_input,
                })
                .collect(),
            source: d.source,
            fallback: d.fallback.as_ref().map(ToString::to_string),
            max_omega: d.max_omega,
            moved: Moved { max: d.moved.0, mean: d.moved.1 },
            rounds: d.rounds,
            forced: &d.forced,
            alignment: d.alignment.as_ref(),
            metric: d.metric.as_ref().map(MetricSummary::from),
            timings: &d.timings,
            streamlines: None,
            refinement: d.refinement.as_ref().map(|r| RefinementSummary {
                input_vertices: input.num_vertices(),
                input_faces: input.num_faces(),
                vertices: mesh.num_vertices(),
                faces: mesh.num_faces(),
                rounds: &r.rounds,
            }),
            auto_cones: None,
        }
    }

    /// The same report, saying how the cones were chosen.
    pub fn with_auto_cones(mut self, cones: ConeSummary) -> Self {
        self.auto_cones = Some(cones);
        self
    }

    /// The same report, saying how many streamlines the caller drew.
    pub fn with_streamlines(mut self, count: usize) -> Self {
        self.streamlines = Some(count);
        self
    }
}

impl Design {
    /// Why the design is not exact, one sentence per problem (empty when it is exact).
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        let c = &self.comparison;
        let list = |v: &[(VertexId, i32)]| {
            v.iter().take(6).map(|(v, k)| format!("v{} (k={k})", v.0)).collect::<Vec<_>>().join(", ")
        };
        if !c.excess.is_empty() {
            out.push(format!("{} unwanted singularities: {}", c.excess.len(), list(&c.excess)));
        }
        if !c.missing.is_empty() {
            out.push(format!("{} prescribed singularities missing: {}", c.missing.len(), list(&c.missing)));
        }
        for &(v, want, got) in c.wrong.iter().take(6) {
            out.push(format!("v{v} has k = {got} instead of {want}"));
        }
        if !c.duplicates.is_empty() {
            out.push(format!("vertices listed twice in the spec: {:?}", c.duplicates));
        }
        for s in self.spread.iter().filter(|s| s.measured != s.ball.k) {
            out.push(format!(
                "the singularity k = {} at {} spread over {} rings sums to {} there",
                s.ball.k, s.ball.vertex, s.ball.rings, s.measured
            ));
        }
        for l in self.loops.iter().filter(|l| l.measured != Some(l.target)) {
            out.push(format!("a {} loop turns {:?} instead of {}", l.kind, l.measured, l.target));
        }
        if let Some(a) = self.alignment.as_ref().filter(|a| !a.is_aligned()) {
            out.push(format!("the field is {:.2e} rad off the boundary on some of its {} faces", a.max_error, a.faces));
        }
        if self.status() != DesignStatus::Exact && !self.forced.is_empty() {
            out.push(format!(
                "{} vertices cannot carry their angle defect without a singularity (forced): {}",
                self.forced.len(),
                self.forced.iter().take(6).map(|f| format!("v{}", f.vertex)).collect::<Vec<_>>().join(", ")
            ));
        }
        out
    }
}
