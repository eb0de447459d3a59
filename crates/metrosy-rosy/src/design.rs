//! The design pipeline (DESIGN §1, §3): spec → source metric → compensation in the source →
//! read in the 3D frames → constrained re-solve in 3D → parallel field → topology report.

use crate::align::{AlignmentError, AlignmentReport, BoundaryAlignment};
use crate::clusters::{ForcedSet, ResolveLimits, resolve};
use crate::compensation::{BoundOptions, CompensationError, Compensator, LoopConstraint, vertex_targets};
use crate::field::RosyField;
use crate::forced::{ForcedVertex, forced_vertices};
use crate::metric_view::MetricView;
use crate::propagate::{BaseDirection, PropagationError, PropagationOptions, parallel_field};
use crate::report::{Comparison, TopologyReport};
use crate::spread::{SpreadBall, SpreadLimits, spread, spread_exact};
use crate::topology::{TopologyError, loop_turning, turning_number};
use crate::transfer::source_form;
use metrosy_holonomy::{BasisError, BasisOptions, DualLoop, GeneratorKind, HomologyBasis};
use metrosy_mesh::{FaceId, GeometryError, HalfedgeData, SurfaceMesh, VertexId};
use metrosy_metric::{
    ConeMetric, ConeSpec, NewtonOptions, linear_scaling, ricci_flow_with_progress, vertex_scaling_with_progress,
};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};
use std::time::Instant;

/// Where the connection that the design starts from comes from (DESIGN §3.6).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MetricSource {
    /// The exact flat cone metric by vertex scaling with intrinsic Delaunay flips: the paper's
    /// method, on any manifold mesh.
    #[default]
    FlatCone,
    /// The exact flat cone metric by inversive-distance Ricci flow (the paper's other
    /// solver); where it fails (it cannot flip edges), vertex scaling, with the reason in
    /// [`Design::fallback`].
    RicciFlow,
    /// Linear scaling, its residual compensated.
    LinearScaling,
    /// The input metric, fully compensated (Crane–Desbrun–Schröder 2010 trivial connections).
    Input,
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
pub struct DesignOptions {
    /// Newton settings of the flat cone metric.
    pub newton: NewtonOptions,
    /// Every |ω| is kept under `jump_margin · π/N`, so that principal matching reads it.
    pub jump_margin: f64,
    /// Reweighting rounds of the bounded re-solve (DESIGN §3.4a).
    pub max_rounds: usize,
    /// Most vertex rings a singularity may be spread over.
    pub max_spread_rings: usize,
    /// Share of its ring's turning a vertex of a spread ball may be given.
    pub spread_load: f64,
    /// Most group-forced vertex sets the exact re-solve may give index (DESIGN §3.4a).
    pub max_forced_sets: usize,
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
        }
    }
}

impl DesignOptions {
    /// With at most this many group-forced vertex sets given index by the 3D re-solve.
    pub fn with_max_forced_sets(mut self, sets: usize) -> Self {
        self.max_forced_sets = sets;
        self
    }
    /// With these Newton settings for the flat cone metric.
    pub fn with_newton(mut self, newton: NewtonOptions) -> Self {
        self.newton = newton;
        self
    }
}

/// One loop of the design.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignedLoop {
    /// `"user"`, `"handle"` or `"boundary"`.
    pub kind: &'static str,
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

/// A singularity spread over a ball, with what the output has inside it.
#[derive(Clone, Debug, PartialEq)]
pub struct Spread {
    /// The ball.
    pub ball: SpreadBall,
    /// Sum of the measured k inside the ball (must equal `ball.k`).
    pub measured: i32,
}

/// Wall-clock seconds per stage.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Timings {
    /// The source metric.
    pub metric: f64,
    /// The homology basis.
    pub basis: f64,
    /// Compensation in the source and the 3D re-solve.
    pub compensation: f64,
    /// Propagation and the topology report.
    pub field: f64,
}

/// The designed field and everything measured about it.
#[derive(Clone, Debug)]
pub struct Design {
    /// The field on the input mesh, in the 3D face frames.
    pub field: RosyField,
    /// Its topology, measured in the embedding.
    pub report: TopologyReport,
    /// Measured singularities against the spec (spread singularities excluded; see `spread`).
    pub comparison: Comparison,
    /// Singularities that one vertex could not carry, spread over a ball.
    pub spread: Vec<Spread>,
    /// The loops whose turning numbers were prescribed.
    pub loops: Vec<DesignedLoop>,
    /// The source actually used.
    pub source: MetricSource,
    /// Why the requested source was replaced, if it was.
    pub fallback: Option<String>,
    /// The flat cone or linear metric, when one was computed.
    pub metric: Option<ConeMetric>,
    /// The compensating 1-form in the embedding: the field is the parallel field of `ρ₃ + ω`.
    pub omega: HalfedgeData<f64>,
    /// Largest |ω| in the embedding (principal matching needs it under π/N).
    pub max_omega: f64,
    /// How far the 3D re-solve moved the source's field: max and mean |Δω| over edges.
    pub moved: (f64, f64),
    /// Reweighting rounds the 3D re-solve needed.
    pub rounds: usize,
    /// How the field follows the boundary, when alignment was asked for.
    pub alignment: Option<AlignmentReport>,
    /// Vertices where no regular face field exists for this spec, then the group-forced vertex
    /// sets the 3D re-solve had to give index (`group` non-empty; see [`ForcedVertex`]).
    pub forced: Vec<ForcedVertex>,
    /// Time per stage.
    pub timings: Timings,
}

impl Design {
    /// Exactly the prescribed singularities (spread ones summing right in their balls) and
    /// turning numbers.
    pub fn is_exact(&self) -> bool {
        self.comparison.is_exact()
            && self.spread.iter().all(|s| s.measured == s.ball.k)
            && self.loops.iter().all(|l| l.measured == Some(l.target))
            && self.alignment.as_ref().is_none_or(AlignmentReport::is_aligned)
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
}

/// Poincaré–Hopf per closed component: `Σ k = N χ`.
fn check_poincare_hopf(mesh: &SurfaceMesh, spec: &RosySpec) -> Result<(), DesignError> {
    let comps = mesh.components();
    let mut sums = vec![0i64; comps.components.len()];
    for &(v, k) in &spec.singularities {
        if let Some(f) = mesh.vertex_faces(v).next() {
            sums[comps.face_component[f] as usize] += i64::from(k);
        }
    }
    for (c, comp) in comps.components.iter().enumerate() {
        if comp.boundary_loops == 0 && sums[c] != comp.euler_characteristic * i64::from(spec.n) {
            return Err(DesignError::PoincareHopf {
                component: c,
                sum: sums[c],
                n: spec.n,
                chi: comp.euler_characteristic,
            });
        }
    }
    Ok(())
}

/// Designs the field of `spec` on `mesh` with default options.
///
/// ```
/// use metrosy_mesh::{VertexId, shapes};
/// use metrosy_rosy::{RosySpec, design};
///
/// // A cross field on a sphere with eight singularities of index +1/4 (Σ = 2 = χ).
/// let sphere = shapes::icosphere(3);
/// let sings: Vec<_> = [0, 1, 2, 3, 4, 5, 6, 7].map(|v| (VertexId(v), 1)).to_vec();
/// let d = design(&sphere, &RosySpec::new(4, sings)).unwrap();
/// assert!(d.is_exact());
/// ```
pub fn design(mesh: &SurfaceMesh, spec: &RosySpec) -> Result<Design, DesignError> {
    design_with(mesh, spec, &DesignOptions::default(), |_| {})
}

/// Designs the field; `progress` hears about each stage.
pub fn design_with(
    mesh: &SurfaceMesh,
    spec: &RosySpec,
    options: &DesignOptions,
    mut progress: impl FnMut(&str),
) -> Result<Design, DesignError> {
    if spec.n == 0 {
        return Err(DesignError::ZeroOrder);
    }
    let n = spec.n;
    let view3 = MetricView::of_embedding(mesh)?;
    // Validates vertices (range, interior, duplicates) before anything else.
    let targets3 = vertex_targets(mesh, &view3, n, &spec.singularities)?;
    check_poincare_hopf(mesh, spec)?;
    let forced = forced_vertices(mesh, &view3, n, &spec.singularities)?;
    let limit = options.jump_margin * PI / f64::from(n);
    let sector = TAU / f64::from(n);
    let mut timings = Timings::default();

    // 1. The source metric.
    let clock = Instant::now();
    let (metric, source, fallback) = source_metric(mesh, spec, options, &mut progress);
    let view_src = match &metric {
        Some(m) => MetricView::of_metric(mesh, m)?,
        None => view3.clone(),
    };
    timings.metric = clock.elapsed().as_secs_f64();

    // 2. The loops: the user's, completed to a basis by the generators.
    let clock = Instant::now();
    let basis = HomologyBasis::new(mesh, view_src.lengths(), &BasisOptions::default())?;
    timings.basis = clock.elapsed().as_secs_f64();
    let clock = Instant::now();
    let align = match spec.align_boundary {
        true if spec.base.is_some() => return Err(AlignmentError::BaseGiven.into()),
        true => Some(BoundaryAlignment::new(mesh, &view3, n, &spec.singularities)?),
        false => None,
    };
    let mut targets_src = vertex_targets(mesh, &view_src, n, &spec.singularities)?;
    if let Some(a) = &align {
        a.add_targets(&view_src, &mut targets_src);
    }
    let mut loops: Vec<(&'static str, DualLoop, Option<i64>)> =
        spec.turning.iter().map(|t| ("user", t.dual_loop.clone(), Some(t.turning))).collect();
    // One vertex system serves every compensation below: the source's and the 3D re-solve's
    // targets have the same unknowns (every interior vertex, and with alignment every boundary
    // vertex with an interior edge), the probes and the first rounds the same unit weights, and
    // each loop is solved for once.
    let mut compensator = Compensator::new(mesh);
    let mut probe = |loops: &[(&'static str, DualLoop, Option<i64>)]| {
        let c: Vec<LoopConstraint<'_>> =
            loops.iter().map(|l| LoopConstraint { halfedges: l.1.halfedges(), target: 0.0 }).collect();
        compensator.check_loops(&targets_src, &c)
    };
    if !loops.is_empty() {
        probe(&loops)?;
    }
    let generators: Vec<_> = basis.independent().collect();
    for g in &generators {
        if loops.len() >= generators.len() {
            break;
        }
        let kind = if matches!(g.kind, GeneratorKind::Boundary { .. }) { "boundary" } else { "handle" };
        // Aligned, a boundary loop's turning is its corners' (the fan targets imply it).
        if align.is_some() && kind == "boundary" {
            continue;
        }
        loops.push((kind, g.dual_loop.clone(), None));
        if !spec.turning.is_empty() && probe(&loops).is_err() {
            loops.pop();
        }
    }
    // Turning numbers: the user's, or the admissible value nearest the source's Levi-Civita
    // (the one needing the least ω along the loop).
    let mut designed = Vec::with_capacity(loops.len());
    let mut turning_src = Vec::with_capacity(loops.len());
    for (kind, dual_loop, user) in loops {
        let a = loop_turning(mesh, &view_src, dual_loop.halfedges())?;
        let target = user.unwrap_or_else(|| (-a / sector).round() as i64);
        turning_src.push(target as f64 * sector + a);
        let hol = |m: &MetricView| dual_loop.halfedges().iter().map(|&h| m.connection().angle(h)).sum::<f64>();
        designed.push(DesignedLoop {
            kind,
            holonomy_source: hol(&view_src),
            holonomy_input: hol(&view3),
            dual_loop,
            target,
            measured: None,
        });
    }

    // 3. The source's field read in the 3D frames (DESIGN §3.6).
    let base3 = if source == MetricSource::Input {
        mesh.halfedge_data(0.0)
    } else {
        let c: Vec<LoopConstraint<'_>> = designed
            .iter()
            .zip(&turning_src)
            .map(|(d, &target)| LoopConstraint { halfedges: d.dual_loop.halfedges(), target })
            .collect();
        let open = align.as_ref().map(|a| a.open_constraints(mesh, &view_src)).unwrap_or_default();
        let omega_src = compensator.compensation_with(&targets_src, &c, &open)?;
        progress(&format!("compensation in the source metric: max |ω| {:.4}", omega_src.max_abs));
        let rho_src = view_src.connection().compensated(&omega_src.omega);
        source_form(mesh, &rho_src, view3.connection()).map_err(TopologyError::from)?
    };

    // 4. What no vertex can carry in 3D (a large index, a forced vertex) is spread over a ball.
    let mut k3 = mesh.vertex_data(0i32);
    for &(v, k) in &spec.singularities {
        k3[v] = k;
    }
    let mut taken = vec![false; mesh.num_vertices()];
    let mut balls = Vec::new();
    let overloaded: Vec<VertexId> =
        mesh.vertices().filter(|&v| targets3[v].is_some_and(|t| t.abs() >= mesh.valence(v) as f64 * limit)).collect();
    let limits =
        SpreadLimits { defects: view3.defects(), n, load: options.spread_load, max_rings: options.max_spread_rings };
    for v in overloaded {
        if taken[v.index()] {
            continue;
        }
        if let Some(ball) = spread(mesh, v, k3[v], &limits, &taken) {
            progress(&format!(
                "spreading k = {} at {v} over {} vertices ({} rings)",
                ball.k,
                ball.distribution.len(),
                ball.rings
            ));
            for &(u, _) in &ball.distribution {
                taken[u.index()] = true;
            }
            balls.push(ball);
        }
    }
    // A ball may swallow other prescribed singularities: re-check each ball's total.
    let mut targets3 = targets3;
    for ball in &mut balls {
        let total: i32 = ball.distribution.iter().map(|&(u, _)| k3[u]).sum();
        if total != ball.k {
            let members: Vec<VertexId> = ball.distribution.iter().map(|d| d.0).collect();
            match spread_exact(mesh, &members, total, view3.defects(), n, options.spread_load) {
                Some(d) => {
                    ball.k = total;
                    ball.distribution = d;
                }
                None => continue,
            }
        }
        for &(u, ku) in &ball.distribution {
            targets3[u] = Some(sector * f64::from(ku) - view3.defects()[u]);
        }
    }

    // 5. The constrained re-solve in 3D: closest to the source's field, every |ω| under the limit.
    let mut constraints: Vec<(Vec<_>, f64)> = Vec::new();
    for d in &designed {
        let a3 = loop_turning(mesh, &view3, d.dual_loop.halfedges())?;
        constraints.push((d.dual_loop.halfedges().to_vec(), d.target as f64 * sector + a3));
    }
    let c3: Vec<LoopConstraint<'_>> =
        constraints.iter().map(|(h, t)| LoopConstraint { halfedges: h, target: *t }).collect();
    let clamped = base3.map(|&x| x.clamp(-0.8 * limit, 0.8 * limit));
    let bound = BoundOptions::for_order(n).with_bound(limit).with_max_rounds(options.max_rounds);
    if let Some(a) = &align {
        a.add_targets(&view3, &mut targets3);
    }
    let open3 = align.as_ref().map(|a| a.open_constraints(mesh, &view3)).unwrap_or_default();
    let bounded = compensator.bounded_near_with(&targets3, &c3, &open3, &clamped, &bound)?;
    if bounded.rounds > 0 {
        progress(&format!(
            "3D re-solve: {} reweighting rounds, max |ω| {:.4} (limit π/N = {:.4})",
            bounded.rounds,
            bounded.compensation.max_abs,
            PI / f64::from(n)
        ));
    }
    let work = compensator.stats();
    // The factor is the largest thing alive here; nothing below solves again.
    drop(compensator);
    progress(&format!(
        "compensation: {} symbolic analyses, {} factorizations, {} solves",
        work.analyses, work.factorizations, work.solves
    ));
    let mut omega = bounded.compensation.omega;
    let mut max_omega = bounded.compensation.max_abs;
    let mut forced = forced;
    if max_omega >= limit && align.is_some() {
        // Moving units of index across a curve would turn the boundary faces apart; the field
        // keeps every constraint and the report says whether matching still reads it right.
        progress(&format!("3D re-solve: max |ω| {max_omega:.4} stays over the margin to keep the boundary aligned"));
    } else if max_omega >= limit {
        // The heuristic and the exact repair under the bound both failed: some closed dual curve
        // cannot carry what it encloses, so units of k are moved across it (crate::clusters).
        let mut assigned = k3.clone();
        for ball in &balls {
            for &(u, ku) in &ball.distribution {
                assigned[u] = ku;
            }
        }
        let mut per_edge: Vec<f64> = mesh.edges().map(|e| omega[mesh.edge_halfedge(e)]).collect();
        let mut trial_targets = targets3.clone();
        let mut trial_k = assigned.clone();
        let mut on_loop = vec![false; mesh.num_edges()];
        for (h, _) in &constraints {
            for &g in h {
                on_loop[mesh.edge(g).index()] = true;
            }
        }
        if let Some(sets) = resolve(
            mesh,
            &mut per_edge,
            &mut trial_targets,
            &mut trial_k,
            &on_loop,
            &ResolveLimits { n, bound: 0.98 * limit, max_sets: options.max_forced_sets },
        ) {
            progress(&format!("3D re-solve: {} group-forced vertex sets given index", sets.len()));
            for e in mesh.edges() {
                let h = mesh.edge_halfedge(e);
                omega[h] = per_edge[e.index()];
                omega[mesh.twin(h)] = -per_edge[e.index()];
            }
            max_omega = per_edge.iter().fold(0.0f64, |a, w| a.max(w.abs()));
            merge_clusters(mesh, &mut balls, &k3, &trial_k, &sets);
            for set in &sets {
                forced.push(group_forced(&view3, &k3, set, n));
            }
        }
    }
    let (mut max_moved, mut sum_moved) = (0.0f64, 0.0);
    for e in mesh.edges() {
        let h = mesh.edge_halfedge(e);
        let d = (omega[h] - base3[h]).abs();
        max_moved = max_moved.max(d);
        sum_moved += d;
    }
    timings.compensation = clock.elapsed().as_secs_f64();

    // 6. The field and its topology in the embedding.
    let clock = Instant::now();
    let rho = view3.connection().compensated(&omega);
    let mut prop = PropagationOptions::default();
    if let Some((face, dir)) = spec.base {
        prop = prop.with_base(face, BaseDirection::Vector(dir));
    }
    for (face, dir) in align.as_ref().map(|a| a.bases(mesh)).unwrap_or_default() {
        prop = prop.with_base(face, BaseDirection::Vector(dir));
    }
    let field = parallel_field(mesh, &rho, n, &prop)?.field;
    let mut report = TopologyReport::new(mesh, &field, &view3)?;
    if source != MetricSource::Input {
        // Where the output's indices read in the source metric differ from those in the embedding.
        report = report.with_comparison(mesh, &field, &view3, &view_src)?;
    }
    let mut in_ball = vec![usize::MAX; mesh.num_vertices()];
    for (i, b) in balls.iter().enumerate() {
        for &(u, _) in &b.distribution {
            in_ball[u.index()] = i;
        }
    }
    let mut spread: Vec<Spread> = balls.into_iter().map(|ball| Spread { ball, measured: 0 }).collect();
    let mut outside = report.clone();
    outside.singularities.retain(|s| match spread.get_mut(in_ball[s.vertex as usize]) {
        Some(sp) => {
            sp.measured += s.k;
            false
        }
        None => true,
    });
    let expected: Vec<_> =
        spec.singularities.iter().copied().filter(|(v, _)| in_ball[v.index()] == usize::MAX).collect();
    let comparison = outside.compare(&expected);
    for d in &mut designed {
        d.measured = turning_number(mesh, &field, &view3, d.dual_loop.halfedges()).ok().map(|t| t.t);
    }
    let alignment = align.as_ref().map(|a| a.measure(mesh, &view3, &field));
    timings.field = clock.elapsed().as_secs_f64();
    Ok(Design {
        alignment,
        field,
        report,
        comparison,
        spread,
        loops: designed,
        source,
        fallback,
        metric,
        max_omega,
        omega,
        moved: (max_moved, sum_moved / mesh.num_edges().max(1) as f64),
        rounds: bounded.rounds,
        forced,
        timings,
    })
}

/// The requested source metric, or the input metric with the reason it had to be used.
fn source_metric(
    mesh: &SurfaceMesh,
    spec: &RosySpec,
    options: &DesignOptions,
    progress: &mut impl FnMut(&str),
) -> (Option<ConeMetric>, MetricSource, Option<String>) {
    if spec.source == MetricSource::Input {
        return (None, MetricSource::Input, None);
    }
    let fallback =
        |reason: String| (None, MetricSource::Input, Some(format!("{reason}; compensating the input metric instead")));
    if let Some(&(v, k)) = spec.singularities.iter().find(|s| i64::from(s.1) >= i64::from(spec.n)) {
        return fallback(format!("index {k}/{} at {v} has cone angle ≤ 0 and cannot be a cone of a metric", spec.n));
    }
    let cones = match ConeSpec::from_cones(mesh, &spec.singularities, spec.n) {
        Ok(c) => c,
        Err(e) => return fallback(e.to_string()),
    };
    let lengths = mesh.edge_lengths();
    let mut notes = Vec::new();
    if spec.source == MetricSource::RicciFlow {
        let ricci = ricci_flow_with_progress(mesh, &lengths, &cones, &options.newton, |r| {
            progress(&format!("Ricci flow: iteration {}, max residual {:.3e}", r.iteration, r.max_residual))
        });
        match ricci {
            Ok(m) => return (Some(m), MetricSource::RicciFlow, None),
            Err(e) => notes.push(format!("Ricci flow: {e}; vertex scaling instead")),
        }
    }
    let result = if spec.source == MetricSource::LinearScaling {
        linear_scaling(mesh, &lengths, &cones)
    } else {
        vertex_scaling_with_progress(mesh, &lengths, &cones, &options.newton, |r| {
            progress(&format!("flat cone metric: iteration {}, max residual {:.3e}", r.iteration, r.max_residual))
        })
    };
    let source = if spec.source == MetricSource::LinearScaling { spec.source } else { MetricSource::FlatCone };
    match result {
        Ok(m) if m.invalid_faces.is_empty() => (Some(m), source, (!notes.is_empty()).then(|| notes.join("; "))),
        Ok(m) => {
            notes.push(format!("linear scaling leaves {} invalid triangles", m.invalid_faces.len()));
            fallback(notes.join("; "))
        }
        Err(e) => {
            notes.push(e.to_string());
            fallback(notes.join("; "))
        }
    }
}

/// Folds the vertices the forced sets moved k between into clusters: each move joins its two
/// ends, a move touching a spread ball joins that ball. Every cluster keeps the prescribed total.
fn merge_clusters(
    mesh: &SurfaceMesh,
    balls: &mut Vec<SpreadBall>,
    prescribed: &metrosy_mesh::VertexData<i32>,
    assigned: &metrosy_mesh::VertexData<i32>,
    sets: &[ForcedSet],
) {
    let nv = mesh.num_vertices();
    let mut parent: Vec<usize> = (0..nv).collect();
    fn find(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    let union = |parent: &mut Vec<usize>, a: usize, b: usize| {
        let (ra, rb) = (find(parent, a), find(parent, b));
        if ra != rb {
            parent[ra.max(rb)] = ra.min(rb);
        }
    };
    let mut member = vec![false; nv];
    for ball in balls.iter() {
        let first = ball.distribution[0].0.index();
        for &(u, _) in &ball.distribution {
            member[u.index()] = true;
            union(&mut parent, first, u.index());
        }
    }
    let mut centre = vec![None; nv];
    for set in sets {
        for &(a, b, _) in &set.moves {
            member[a.index()] = true;
            member[b.index()] = true;
            union(&mut parent, a.index(), b.index());
        }
    }
    for set in sets {
        for &(a, _, _) in &set.moves {
            let r = find(&mut parent, a.index());
            centre[r].get_or_insert(a);
        }
    }
    for ball in balls.iter() {
        let r = find(&mut parent, ball.distribution[0].0.index());
        centre[r] = Some(ball.vertex);
    }
    // Clusters in vertex order of their roots, each with its members in vertex order.
    let mut groups: std::collections::BTreeMap<usize, Vec<VertexId>> = std::collections::BTreeMap::new();
    for (v, &m) in member.iter().enumerate() {
        if m {
            let r = find(&mut parent, v);
            groups.entry(r).or_default().push(VertexId::new(v));
        }
    }
    let old: Vec<SpreadBall> = std::mem::take(balls);
    for (root, members) in groups {
        let vertex = centre[root].unwrap_or(members[0]);
        let rings = old.iter().filter(|b| members.contains(&b.distribution[0].0)).map(|b| b.rings).max().unwrap_or(0);
        balls.push(SpreadBall {
            vertex,
            k: members.iter().map(|&u| prescribed[u]).sum(),
            rings,
            distribution: members.iter().map(|&u| (u, assigned[u])).collect(),
        });
    }
}

/// A group-forced set, reported as a forced vertex whose `group` lists the set (for a curve that
/// does not separate, the vertices units were moved from).
fn group_forced(view: &MetricView, k: &metrosy_mesh::VertexData<i32>, set: &ForcedSet, n: u32) -> ForcedVertex {
    let mut group = set.vertices.clone();
    if group.is_empty() {
        group = set.moves.iter().map(|m| m.0).collect();
        group.sort_unstable();
        group.dedup();
    }
    ForcedVertex {
        vertex: group.first().map_or(0, |v| v.0),
        k: group.iter().map(|&v| k[v]).sum(),
        defect: group.iter().map(|&v| view.defects()[v]).sum(),
        valence: set.crossing,
        demand: set.demand.abs(),
        capacity: set.capacity,
        group: group.iter().map(|v| v.0).collect(),
        fix: crate::forced::fix_text(
            group.first().map_or(0, |v| v.0),
            &group.iter().map(|v| v.0).collect::<Vec<_>>(),
            group.iter().map(|&v| view.defects()[v]).sum(),
            n,
        ),
    }
}
