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
//! The sparse solve is the metric crate's [`SpdSolver`]. A [`Compensator`] keeps its analysis,
//! its factorization and the loops' solves for the next compensation on the same mesh (the design
//! pipeline runs the source's compensation, the 3D re-solve and the loop probes on one).

use crate::metric_view::MetricView;
use crate::topology::{TopologyError, check_loop, loop_turning};
use metrosy_mesh::{EdgeData, EdgeId, FaceId, HalfedgeData, HalfedgeId, HalfedgeMesh, VertexData, VertexId};
use metrosy_metric::{LaplacianPattern, SpdSolver};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::{PI, TAU};

/// A compensation problem that cannot be solved as posed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CompensationError {
    /// N = 0.
    #[error("symmetry order N = 0")]
    ZeroOrder,
    /// A singular vertex is not a vertex of the mesh.
    #[error("singularity at vertex {vertex} out of range (mesh has {vertices} vertices)")]
    VertexOutOfRange {
        /// The vertex.
        vertex: u32,
        /// Vertices of the mesh.
        vertices: usize,
    },
    /// A singularity sits on the boundary or at an unreferenced vertex (or a vertex target at a
    /// vertex without an interior edge, whose fan has nothing to turn).
    #[error("{vertex} is not an interior vertex; it cannot carry a singularity")]
    NotInterior {
        /// The vertex.
        vertex: VertexId,
    },
    /// A vertex is listed twice.
    #[error("{vertex} is listed twice")]
    Duplicate {
        /// The vertex.
        vertex: VertexId,
    },
    /// The vertex targets do not fit the mesh.
    #[error("{got} vertex targets for a mesh with {expected} vertices")]
    TargetCount {
        /// Targets given.
        got: usize,
        /// Vertices of the mesh.
        expected: usize,
    },
    /// A target is not finite.
    #[error("{vertex}: target {value} is not finite")]
    NonFinite {
        /// The vertex.
        vertex: VertexId,
        /// The value.
        value: f64,
    },
    /// A closed component's vertex targets do not sum to 0 (the spec breaks Poincaré–Hopf).
    #[error("component {component}: vertex targets sum to {sum}, not 0 (Poincaré–Hopf fails)")]
    Unbalanced {
        /// Component index.
        component: usize,
        /// The sum.
        sum: f64,
    },
    /// A loop is not a closed dual loop, or the metric does not fit.
    #[error("loop {index}: {source}")]
    Loop {
        /// Which loop.
        index: usize,
        /// What is wrong.
        source: TopologyError,
    },
    /// An open path of [`OpenConstraints`] is not a walk across interior edges from face to face.
    #[error("path {index}: halfedge {halfedge} at position {position} does not continue the path")]
    Path {
        /// Which path.
        index: usize,
        /// Where.
        position: usize,
        /// The halfedge.
        halfedge: HalfedgeId,
    },
    /// A tied face is not a face of the mesh.
    #[error("tied face {face} out of range (mesh has {faces} faces)")]
    TiedFace {
        /// The face.
        face: FaceId,
        /// Faces of the mesh.
        faces: usize,
    },
    /// A loop target is not finite.
    #[error("loop {index}: target {value} is not finite")]
    NonFiniteLoop {
        /// Which loop.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The loops are not independent of each other and of the vertex constraints (e.g. a loop
    /// around a constrained vertex, or two homologous loops).
    #[error("the loop constraints are dependent")]
    DependentLoops,
    /// The base form is not finite.
    #[error("base form on {edge} is {value}, not finite")]
    NonFiniteBase {
        /// The edge.
        edge: EdgeId,
        /// Its value.
        value: f64,
    },
    /// The bound of a bounded compensation is not a positive number.
    #[error("bound {bound} is not a positive number")]
    BadBound {
        /// The bound.
        bound: f64,
    },
    /// The vertex system could not be factored.
    #[error("the vertex Laplacian is not positive definite")]
    Factorization,
}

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
            return Err(CompensationError::VertexOutOfRange { vertex: v.0, vertices: mesh.num_vertices() });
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

/// How much work a [`Compensator`] has done: what its reuse saved is what these counts do not
/// grow by.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CompensatorStats {
    /// Symbolic analyses of the vertex system (one per distinct set of unknown vertices).
    pub analyses: usize,
    /// Numeric factorizations (one per distinct weights on an analysed system).
    pub factorizations: usize,
    /// Right-hand sides solved with a factorization.
    pub solves: usize,
}

/// One vertex system of a mesh serving many compensations (DESIGN §3.4): the free functions
/// [`compensation`], [`bounded_compensation`] and [`bounded_compensation_near`] each analyse and
/// factorize it anew, a `Compensator` keeps what the next call can use.
///
/// - The symbolic analysis depends only on which vertices are unknowns (those with a target,
///   minus one pin per component whose every vertex has one); it is redone only when that set
///   changes, so targets of another metric on the same mesh reuse it.
/// - The numeric factorization depends on the edge weights too; calls at the same weights (every
///   least-norm compensation, the first round of every bounded one) reuse it.
/// - Each loop's solve (its part that changes no vertex sum) depends on the loop and the
///   factorization; it is kept while the factorization is, so the same loops under other targets
///   or another base cost nothing more.
///
/// Right-hand sides needed together are solved together, in one pass over the factor.
///
/// ```
/// use metrosy_mesh::{VertexId, shapes};
/// use metrosy_rosy::{BoundOptions, Compensator, MetricView, compensation, vertex_targets};
///
/// let sphere = shapes::icosphere(3);
/// let metric = MetricView::of_embedding(&sphere).unwrap();
/// let mut comp = Compensator::new(&sphere);
/// let a = vertex_targets(&sphere, &metric, 4, &[(VertexId(0), 4), (VertexId(5), 4)]).unwrap();
/// let b = vertex_targets(&sphere, &metric, 4, &[(VertexId(1), 4), (VertexId(9), 4)]).unwrap();
/// let wa = comp.compensation(&a, &[]).unwrap();
/// let wb = comp.bounded(&b, &[], &BoundOptions::for_order(4)).unwrap();
/// // The same as on their own, from one analysis and (with no reweighting) one factorization.
/// assert_eq!(wa, compensation(&sphere, &a, &[]).unwrap());
/// assert_eq!(wb.rounds, 0);
/// assert_eq!((comp.stats().analyses, comp.stats().factorizations), (1, 1));
/// ```
pub struct Compensator<'m> {
    mesh: &'m HalfedgeMesh,
    /// Component of every vertex with a face (`u32::MAX` for unreferenced ones), and their count.
    vertex_component: Vec<u32>,
    components: usize,
    /// The vertex Laplacian's pattern, built on first use.
    pattern: Option<LaplacianPattern>,
    system: Option<VertexSystem>,
    /// Weights of the system's current numeric factorization.
    factored: Option<Vec<f64>>,
    /// Per loop incidence, its solve `M⁻¹ d₀ᵀ C ℓ` (per unknown) under the current factorization.
    projections: Vec<(Incidence, Vec<f64>)>,
    stats: CompensatorStats,
}

impl<'m> Compensator<'m> {
    /// A compensator for `mesh`; nothing is analysed before the first call.
    pub fn new(mesh: &'m HalfedgeMesh) -> Self {
        let comps = mesh.components();
        let vertex_component = mesh
            .vertices()
            .map(|v| mesh.vertex_faces(v).next().map_or(u32::MAX, |f| comps.face_component[f]))
            .collect();
        Self {
            mesh,
            vertex_component,
            components: comps.components.len(),
            pattern: None,
            system: None,
            factored: None,
            projections: Vec::new(),
            stats: CompensatorStats::default(),
        }
    }

    /// Work done so far.
    pub fn stats(&self) -> CompensatorStats {
        self.stats
    }

    /// [`compensation`] with this compensator's analysis and factorization.
    pub fn compensation(
        &mut self,
        targets: &VertexData<Option<f64>>,
        loops: &[LoopConstraint<'_>],
    ) -> Result<Compensation, CompensationError> {
        let problem = Problem::new(self.mesh, targets, loops)?;
        let omega = self.solve(&problem, &unit_weights(self.mesh))?;
        Ok(problem.finish(&omega))
    }

    /// [`bounded_compensation`] with this compensator's analysis and factorization.
    pub fn bounded(
        &mut self,
        targets: &VertexData<Option<f64>>,
        loops: &[LoopConstraint<'_>],
        options: &BoundOptions,
    ) -> Result<BoundedCompensation, CompensationError> {
        let problem = Problem::new(self.mesh, targets, loops)?;
        self.reweighted(problem, options)
    }

    /// [`bounded_compensation_near`] with this compensator's analysis and factorization.
    pub fn bounded_near(
        &mut self,
        targets: &VertexData<Option<f64>>,
        loops: &[LoopConstraint<'_>],
        base: &HalfedgeData<f64>,
        options: &BoundOptions,
    ) -> Result<BoundedCompensation, CompensationError> {
        let problem = Problem::new(self.mesh, targets, loops)?.with_base(base)?;
        self.reweighted(problem, options)
    }

    /// [`Compensator::compensation`] with the open constraints of `open` too.
    pub fn compensation_with(
        &mut self,
        targets: &VertexData<Option<f64>>,
        loops: &[LoopConstraint<'_>],
        open: &OpenConstraints<'_>,
    ) -> Result<Compensation, CompensationError> {
        let problem = Problem::new(self.mesh, targets, loops)?.with_open(open)?;
        let omega = self.solve(&problem, &unit_weights(self.mesh))?;
        Ok(problem.finish(&omega))
    }

    /// [`Compensator::bounded_near`] with the open constraints of `open` too.
    pub fn bounded_near_with(
        &mut self,
        targets: &VertexData<Option<f64>>,
        loops: &[LoopConstraint<'_>],
        open: &OpenConstraints<'_>,
        base: &HalfedgeData<f64>,
        options: &BoundOptions,
    ) -> Result<BoundedCompensation, CompensationError> {
        let problem = Problem::new(self.mesh, targets, loops)?.with_open(open)?.with_base(base)?;
        self.reweighted(problem, options)
    }

    /// Whether `loops` can be prescribed together with the vertex constraints of `targets`: the
    /// error [`compensation`] would give for these loops, without solving for ω (the loops'
    /// targets do not matter). With the factorization at unit weights already made, this costs
    /// one solve per loop not seen before.
    pub fn check_loops(
        &mut self,
        targets: &VertexData<Option<f64>>,
        loops: &[LoopConstraint<'_>],
    ) -> Result<(), CompensationError> {
        let problem = Problem::new(self.mesh, targets, loops)?;
        let c = unit_weights(self.mesh);
        self.prepare(targets, &c)?;
        let found = self.loop_solves(&problem.ells, &[], &c)?.0;
        gram(
            self.mesh,
            &problem.ells,
            &found.iter().map(|&i| &self.projections[i].1).collect::<Vec<_>>(),
            &c,
            self.system(),
        )
        .map(|_| ())
    }

    fn system(&self) -> &VertexSystem {
        self.system.as_ref().expect("prepare ran")
    }

    /// Analyses the system for the unknowns of `targets` (unless they are the analysed ones) and
    /// factors it for weights `c` (unless it is factored for them).
    fn prepare(&mut self, targets: &VertexData<Option<f64>>, c: &[f64]) -> Result<(), CompensationError> {
        let (unknowns, slot) = unknowns(self.mesh, &self.vertex_component, self.components, targets)?;
        if self.system.as_ref().is_none_or(|s| s.unknowns != unknowns) {
            self.factored = None;
            self.projections.clear();
            self.system = None;
            let solver = if unknowns.is_empty() {
                None
            } else {
                let pattern = self.pattern.get_or_insert_with(|| LaplacianPattern::new(self.mesh));
                let fixed: Vec<usize> = (0..self.mesh.num_vertices()).filter(|&v| slot[v].is_none()).collect();
                self.stats.analyses += 1;
                let solver = SpdSolver::new(pattern.matrix().symbolic(), &fixed)
                    .map_err(|_| CompensationError::Factorization)?;
                // The solver's free unknowns are ours, in the same (vertex) order.
                debug_assert!(solver.free().iter().eq(unknowns.iter().map(|v| v.index()).collect::<Vec<_>>().iter()));
                Some(solver)
            };
            self.system = Some(VertexSystem { unknowns, slot, solver });
        }
        if self.factored.as_deref() != Some(c) {
            self.factored = None;
            self.projections.clear();
            let system = self.system.as_mut().expect("analysed above");
            if let (Some(solver), Some(pattern)) = (&mut system.solver, &mut self.pattern) {
                pattern.fill(&EdgeData::from_vec(c.to_vec()));
                solver.factorize_values(pattern.values()).map_err(|_| CompensationError::Factorization)?;
                self.stats.factorizations += 1;
            }
            self.factored = Some(c.to_vec());
        }
        Ok(())
    }

    /// The solves of every loop (indices into `projections`), computing those not kept yet in one
    /// pass together with the extra right-hand sides `rhs` (per unknown), whose solutions are
    /// returned too.
    fn loop_solves(
        &mut self,
        ells: &[Vec<(usize, f64)>],
        rhs: &[Vec<f64>],
        c: &[f64],
    ) -> Result<(Vec<usize>, Vec<Vec<f64>>), CompensationError> {
        let mesh = self.mesh;
        let system = self.system.as_ref().expect("prepare ran");
        let mut found: Vec<Option<usize>> =
            ells.iter().map(|ell| self.projections.iter().position(|(l, _)| l == ell)).collect();
        let mut all: Vec<Vec<f64>> = rhs.to_vec();
        let mut missing = Vec::new();
        for (j, ell) in ells.iter().enumerate() {
            if found[j].is_none() && !missing.iter().any(|&m: &usize| ells[m] == *ell) {
                missing.push(j);
                all.push(system.loop_rhs(mesh, ell, c));
            }
        }
        let mut solved = system.solve_many(&all)?;
        self.stats.solves += all.len();
        let loop_part = solved.split_off(rhs.len());
        for (&j, w) in missing.iter().zip(loop_part) {
            self.projections.push((ells[j].clone(), w));
            found[j] = Some(self.projections.len() - 1);
        }
        let found = ells
            .iter()
            .zip(found)
            .map(|(ell, f)| f.unwrap_or_else(|| self.projections.iter().position(|(l, _)| l == ell).expect("solved")))
            .collect();
        Ok((found, solved))
    }

    /// ω per edge minimising `Σ (ω_e − ω⁰_e)² / c_e` under the constraints, for weights `c`
    /// (ω⁰ the base form): the least-norm correction of ω⁰ for the constraints it misses.
    fn solve(&mut self, problem: &Problem<'_>, c: &[f64]) -> Result<Vec<f64>, CompensationError> {
        let mesh = self.mesh;
        self.prepare(problem.targets, c)?;
        let mut base_sums = vec![0.0; mesh.num_vertices()];
        for e in mesh.edges() {
            let h = mesh.edge_halfedge(e);
            base_sums[mesh.head(h).index()] += problem.base[e.index()];
            base_sums[mesh.tail(h).index()] -= problem.base[e.index()];
        }
        let b: Vec<f64> =
            self.system().unknowns.iter().map(|&v| problem.targets[v].unwrap_or(0.0) - base_sums[v.index()]).collect();
        let (found, mut u) = self.loop_solves(&problem.ells, &[b], c)?;
        let system = self.system();
        let mut omega = system.gradient(mesh, &u.pop().expect("one right-hand side"));
        for (o, ce) in omega.iter_mut().zip(c) {
            *o *= ce;
        }
        if !problem.ells.is_empty() {
            let ws: Vec<&Vec<f64>> = found.iter().map(|&i| &self.projections[i].1).collect();
            let g = gram(mesh, &problem.ells, &ws, c, system)?;
            let rhs = DVector::from_fn(problem.ells.len(), |i, _| {
                problem.ell_targets[i] - dot(&problem.ells[i], &problem.base) - dot(&problem.ells[i], &omega)
            });
            let mu = g.solve(&rhs);
            // Σ μ_j z_j = C (Σ μ_j ℓ_j − d₀ Σ μ_j w_j): one gradient for all loops.
            let mut w = vec![0.0; system.unknowns.len()];
            for (j, wj) in ws.iter().enumerate() {
                for (a, b) in w.iter_mut().zip(wj.iter()) {
                    *a += mu[j] * b;
                }
            }
            let mut z: Vec<f64> = system.gradient(mesh, &w).iter().map(|g| -g).collect();
            for (j, ell) in problem.ells.iter().enumerate() {
                for &(e, s) in ell {
                    z[e] += mu[j] * s;
                }
            }
            for ((o, zi), ce) in omega.iter_mut().zip(&z).zip(c) {
                *o += zi * ce;
            }
        }
        for (o, b) in omega.iter_mut().zip(&problem.base) {
            *o += b;
        }
        Ok(omega)
    }

    fn reweighted(
        &mut self,
        problem: Problem<'_>,
        options: &BoundOptions,
    ) -> Result<BoundedCompensation, CompensationError> {
        let (mesh, targets) = (problem.mesh, problem.targets);
        if options.n == 0 {
            return Err(CompensationError::ZeroOrder);
        }
        if !(options.bound.is_finite() && options.bound > 0.0) {
            return Err(CompensationError::BadBound { bound: options.bound });
        }
        // A vertex whose target exceeds what its ring can turn under π/N is forced (DESIGN §3.4a):
        // its edges cannot all stay under the limit, so they are left alone rather than pushing
        // the excess outwards.
        let limit = PI / options.n as f64;
        let mut exempt = vec![false; mesh.num_edges()];
        for (v, t) in targets.iter() {
            if t.is_some_and(|t| t.abs() >= mesh.valence(v) as f64 * limit) {
                for h in mesh.outgoing(v) {
                    exempt[mesh.edge(h).index()] = true;
                }
            }
        }
        let excess = |omega: &[f64]| -> f64 {
            omega.iter().zip(&exempt).filter(|(_, x)| !**x).map(|(w, _)| (w.abs() - options.bound).max(0.0)).sum()
        };
        let mut weights = unit_weights(mesh);
        let mut touched = vec![false; mesh.num_edges()];
        let aim = 0.98 * options.bound;
        let mut omega = self.solve(&problem, &weights)?;
        let mut history = vec![excess(&omega)];
        let mut rounds = 0;
        while rounds < options.max_rounds && history[rounds] > 0.0 {
            // Stop when five rounds have not removed a hundredth of the excess.
            if rounds >= 5 && history[rounds] > 0.99 * history[rounds - 5] {
                break;
            }
            for (e, w) in omega.iter().enumerate() {
                if !exempt[e] && w.abs() > aim {
                    weights[e] *= (aim / w.abs()).powi(2);
                    touched[e] = true;
                }
            }
            omega = self.solve(&problem, &weights)?;
            history.push(excess(&omega));
            rounds += 1;
        }
        // What the reweighting left over the bound, the exact dual-potential repair removes
        // (crate::repair), aiming a little under τ for a margin; it cannot fail on a feasible spec.
        let mut repaired = None;
        if history[rounds] > 0.0 {
            let caps: Vec<f64> =
                omega.iter().zip(&exempt).map(|(w, &x)| if x { w.abs().max(aim) } else { aim }).collect();
            let mut fixed = omega.clone();
            repaired = Some(match crate::repair::repair(mesh, &mut fixed, &caps, &problem.tied) {
                Ok(_) => {
                    omega = fixed;
                    true
                }
                Err(_) => false,
            });
        }
        let compensation = problem.finish(&omega);
        Ok(BoundedCompensation {
            within_bound: compensation.max_abs < options.bound,
            repaired,
            compensation,
            rounds,
            reweighted: mesh.edges().filter(|e| touched[e.index()]).collect(),
            forced_edges: mesh.edges().filter(|e| exempt[e.index()]).collect(),
        })
    }
}

/// Validated constraints.
struct Problem<'a> {
    mesh: &'a HalfedgeMesh,
    targets: &'a VertexData<Option<f64>>,
    /// Sparse incidence of every loop, then of every open path.
    ells: Vec<Vec<(usize, f64)>>,
    /// Their required sums.
    ell_targets: Vec<f64>,
    /// Faces the repair keeps at one potential.
    tied: Vec<FaceId>,
    /// The form ω is sought closest to, per edge (on canonical halfedges); zero by default.
    base: Vec<f64>,
}

impl<'a> Problem<'a> {
    fn new(
        mesh: &'a HalfedgeMesh,
        targets: &'a VertexData<Option<f64>>,
        loops: &'a [LoopConstraint<'a>],
    ) -> Result<Self, CompensationError> {
        if targets.len() != mesh.num_vertices() {
            return Err(CompensationError::TargetCount { got: targets.len(), expected: mesh.num_vertices() });
        }
        for (v, t) in targets.iter() {
            if let Some(t) = *t {
                // A boundary vertex's target is the sum over its fan (boundary alignment).
                if !mesh.is_referenced(v) || !has_interior_edge(mesh, v) {
                    return Err(CompensationError::NotInterior { vertex: v });
                }
                if !t.is_finite() {
                    return Err(CompensationError::NonFinite { vertex: v, value: t });
                }
            }
        }
        for (index, l) in loops.iter().enumerate() {
            check_loop(mesh, l.halfedges).map_err(|source| CompensationError::Loop { index, source })?;
            if !l.target.is_finite() {
                return Err(CompensationError::NonFiniteLoop { index, value: l.target });
            }
        }
        let ells = loops.iter().map(|l| incidence(mesh, l.halfedges)).collect();
        let ell_targets = loops.iter().map(|l| l.target).collect();
        Ok(Self { mesh, targets, ells, ell_targets, tied: Vec::new(), base: vec![0.0; mesh.num_edges()] })
    }

    /// Adds open paths (after the loops) and tied faces.
    fn with_open(mut self, open: &OpenConstraints<'_>) -> Result<Self, CompensationError> {
        let mesh = self.mesh;
        for (index, p) in open.paths.iter().enumerate() {
            for (position, &h) in p.halfedges.iter().enumerate() {
                let interior =
                    h.index() < mesh.num_halfedges() && mesh.face(h).is_some() && mesh.opposite_face(h).is_some();
                let continues = position == 0 || mesh.opposite_face(p.halfedges[position - 1]) == mesh.face(h);
                if !interior || !continues {
                    return Err(CompensationError::Path { index, position, halfedge: h });
                }
            }
            if !p.target.is_finite() {
                return Err(CompensationError::NonFiniteLoop { index: self.ells.len(), value: p.target });
            }
            self.ells.push(incidence(mesh, p.halfedges));
            self.ell_targets.push(p.target);
        }
        if let Some(&f) = open.tied_faces.iter().find(|f| f.index() >= mesh.num_faces()) {
            return Err(CompensationError::TiedFace { face: f, faces: mesh.num_faces() });
        }
        self.tied = open.tied_faces.clone();
        Ok(self)
    }

    /// Seeks ω closest to `base` (antisymmetric per halfedge) instead of closest to 0.
    fn with_base(mut self, base: &HalfedgeData<f64>) -> Result<Self, CompensationError> {
        if base.len() != self.mesh.num_halfedges() {
            return Err(CompensationError::TargetCount { got: base.len(), expected: self.mesh.num_halfedges() });
        }
        self.base = self
            .mesh
            .edges()
            .map(|e| if self.mesh.is_boundary_edge(e) { 0.0 } else { base[self.mesh.edge_halfedge(e)] })
            .collect();
        if let Some(e) = self.base.iter().position(|x| !x.is_finite()) {
            return Err(CompensationError::NonFiniteBase { edge: EdgeId::new(e), value: self.base[e] });
        }
        Ok(self)
    }

    /// Per halfedge, with its largest value and the residuals of every constraint.
    fn finish(&self, omega: &[f64]) -> Compensation {
        let mesh = self.mesh;
        let mut per_halfedge = mesh.halfedge_data(0.0);
        let (mut max_abs, mut max_edge) = (0.0f64, None);
        for e in mesh.edges() {
            let h = mesh.edge_halfedge(e);
            let w = if mesh.is_boundary_edge(e) { 0.0 } else { omega[e.index()] };
            per_halfedge[h] = w;
            per_halfedge[mesh.twin(h)] = -w;
            if w.abs() > max_abs || max_edge.is_none() {
                max_abs = w.abs();
                max_edge = Some(e);
            }
        }
        let mut residual = 0.0f64;
        for (v, t) in self.targets.iter() {
            if let Some(t) = t {
                let s: f64 = mesh.incoming(v).map(|h| per_halfedge[h]).sum();
                residual = residual.max((s - t).abs());
            }
        }
        for (ell, t) in self.ells.iter().zip(&self.ell_targets) {
            let s: f64 = ell.iter().map(|&(e, sign)| sign * per_halfedge[mesh.edge_halfedge(EdgeId::new(e))]).sum();
            residual = residual.max((s - t).abs());
        }
        Compensation { omega: per_halfedge, max_abs, max_edge, residual }
    }
}

/// A loop's `(edge, ±1)` entries: `Σ_γ ω = ℓ · ω`.
type Incidence = Vec<(usize, f64)>;

/// `Σ_γ ω = ℓ · ω` per edge (signed by the edge's canonical halfedge), as sparse entries.
fn incidence(mesh: &HalfedgeMesh, halfedges: &[HalfedgeId]) -> Vec<(usize, f64)> {
    halfedges
        .iter()
        .map(|&h| {
            let e = mesh.edge(h);
            (e.index(), if mesh.edge_halfedge(e) == h { 1.0 } else { -1.0 })
        })
        .collect()
}

fn dot(sparse: &[(usize, f64)], dense: &[f64]) -> f64 {
    sparse.iter().map(|&(i, s)| s * dense[i]).sum()
}

/// The Gram matrix `G_ij = ℓ_i · z_j` of the loops' parts that change no vertex sum,
/// `z_j = C (ℓ_j − d₀ w_j)`, Cholesky-factored; an error when the loops are dependent.
fn gram(
    mesh: &HalfedgeMesh,
    ells: &[Vec<(usize, f64)>],
    ws: &[&Vec<f64>],
    c: &[f64],
    system: &VertexSystem,
) -> Result<nalgebra::Cholesky<f64, nalgebra::Dyn>, CompensationError> {
    let m = ells.len();
    // ℓ_i · C ℓ_j through a scatter of ℓ_j (loops are short; no vector of edge size per loop).
    let mut scatter: std::collections::HashMap<usize, f64> = std::collections::HashMap::new();
    let mut g = DMatrix::<f64>::zeros(m, m);
    for j in 0..m {
        scatter.clear();
        for &(e, s) in &ells[j] {
            *scatter.entry(e).or_insert(0.0) += s;
        }
        for i in 0..m {
            g[(i, j)] = ells[i]
                .iter()
                .map(|&(e, s)| {
                    let ell_j = scatter.get(&e).copied().unwrap_or(0.0);
                    s * c[e] * (ell_j - system.edge_gradient(mesh, e, ws[j]))
                })
                .sum();
        }
    }
    let g = 0.5 * (&g + g.transpose());
    let scale = g.diagonal().amax().max(f64::MIN_POSITIVE);
    let chol = nalgebra::Cholesky::new(g).ok_or(CompensationError::DependentLoops)?;
    if chol.l().diagonal().iter().any(|d| d * d < 1e-10 * scale) {
        return Err(CompensationError::DependentLoops);
    }
    Ok(chol)
}

/// The unknown vertices of `targets` (those with a target, minus one pin per component whose
/// every vertex has one) and the slot of every vertex; checks that such a component's targets
/// sum to 0.
fn unknowns(
    mesh: &HalfedgeMesh,
    vertex_component: &[u32],
    components: usize,
    targets: &VertexData<Option<f64>>,
) -> Result<(Vec<VertexId>, Vec<Option<usize>>), CompensationError> {
    let nc = components;
    let (mut free, mut sum, mut pin) = (vec![false; nc], vec![0.0; nc], vec![None; nc]);
    let mut scale = vec![0.0f64; nc];
    for v in mesh.vertices() {
        let c = vertex_component[v.index()];
        if c == u32::MAX {
            continue;
        }
        let c = c as usize;
        match targets[v] {
            // A vertex without interior edges is cut off by the zero boundary weights.
            None => free[c] |= has_interior_edge(mesh, v),
            Some(t) => {
                sum[c] += t;
                scale[c] += t.abs();
                pin[c].get_or_insert(v);
            }
        }
    }
    let mut pinned = vec![false; mesh.num_vertices()];
    for c in 0..nc {
        if !free[c] {
            if sum[c].abs() > 1e-8 * (1.0 + scale[c]) {
                return Err(CompensationError::Unbalanced { component: c, sum: sum[c] });
            }
            if let Some(p) = pin[c] {
                pinned[p.index()] = true;
            }
        }
    }
    let mut slot = vec![None; mesh.num_vertices()];
    let mut unknowns = Vec::new();
    for (v, t) in targets.iter() {
        if t.is_some() && !pinned[v.index()] {
            slot[v.index()] = Some(unknowns.len());
            unknowns.push(v);
        }
    }
    Ok((unknowns, slot))
}

/// The weighted graph Laplacian `d₀ᵀ C d₀` of the unknown vertices: the metric crate's
/// fixed-pattern Laplacian with every other vertex pinned. New weights are a scatter and a
/// numeric refactorization ([`Compensator`]).
struct VertexSystem {
    /// Vertex of every unknown.
    unknowns: Vec<VertexId>,
    /// Unknown of every vertex.
    slot: Vec<Option<usize>>,
    /// The analysed solver; `None` when nothing is unknown.
    solver: Option<SpdSolver>,
}

impl VertexSystem {
    /// Solves the factored system for right-hand sides given per unknown, all in one pass. The
    /// unknowns are the solver's free unknowns in the same order, so nothing of the full size is
    /// made.
    fn solve_many(&self, rhs: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, CompensationError> {
        let Some(solver) = &self.solver else { return Ok(rhs.iter().map(|_| Vec::new()).collect()) };
        let n = self.unknowns.len();
        let mut buf = Vec::with_capacity(n * rhs.len());
        for b in rhs {
            buf.extend_from_slice(b);
        }
        solver.solve_free_in_place(&mut buf).map_err(|_| CompensationError::Factorization)?;
        Ok(buf.chunks_exact(n.max(1)).map(<[f64]>::to_vec).collect())
    }

    /// `u(head) − u(tail)` on canonical halfedges, u = 0 off the unknowns.
    fn gradient(&self, mesh: &HalfedgeMesh, u: &[f64]) -> Vec<f64> {
        let at = |v: VertexId| self.slot[v.index()].map_or(0.0, |i| u[i]);
        mesh.edges()
            .map(|e| {
                let h = mesh.edge_halfedge(e);
                at(mesh.head(h)) - at(mesh.tail(h))
            })
            .collect()
    }

    /// [`Self::gradient`] on one edge.
    fn edge_gradient(&self, mesh: &HalfedgeMesh, e: usize, u: &[f64]) -> f64 {
        let h = mesh.edge_halfedge(EdgeId::new(e));
        let at = |v: VertexId| self.slot[v.index()].map_or(0.0, |i| u[i]);
        at(mesh.head(h)) - at(mesh.tail(h))
    }

    /// `d₀ᵀ C ℓ` per unknown: the right-hand side of a loop's solve `w = M⁻¹ d₀ᵀ C ℓ`, whose
    /// `z = C ℓ − C d₀ w` is the part of the loop's weighted incidence that changes no vertex sum.
    fn loop_rhs(&self, mesh: &HalfedgeMesh, ell: &[(usize, f64)], c: &[f64]) -> Vec<f64> {
        let mut rhs = vec![0.0; self.unknowns.len()];
        for &(e, s) in ell {
            let h = mesh.edge_halfedge(EdgeId::new(e));
            // The canonical halfedge points into its head and out of its tail.
            if let Some(i) = self.slot[mesh.head(h).index()] {
                rhs[i] += s * c[e];
            }
            if let Some(i) = self.slot[mesh.tail(h).index()] {
                rhs[i] -= s * c[e];
            }
        }
        rhs
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy_mesh::shapes;

    /// Without reweighting rounds the exact repair alone brings ω under the bound, keeping every
    /// constraint; an impossible bound is reported, not hidden.
    #[test]
    fn the_repair_reaches_the_bound_without_reweighting() {
        let mesh = shapes::icosphere(2);
        // A form that fits the bound, its vertex sums as targets, and a base far from it by a
        // large face potential (which keeps the sums).
        let fit: Vec<f64> = mesh.edges().map(|e| 0.3 * (0.7 * e.index() as f64).sin()).collect();
        let mut base = mesh.halfedge_data(0.0);
        for e in mesh.edges() {
            let h = mesh.edge_halfedge(e);
            let p = |h: HalfedgeId| 2.0 * (1.3 * mesh.face(h).unwrap().index() as f64).sin();
            base[h] = fit[e.index()] + p(h) - p(mesh.twin(h));
            base[mesh.twin(h)] = -base[h];
        }
        let targets: VertexData<Option<f64>> =
            mesh.vertices().map(|v| Some(mesh.incoming(v).map(|h| base[h]).sum::<f64>())).collect();
        let opts = BoundOptions::for_order(4).with_bound(0.31 / 0.98).with_max_rounds(0);
        let b = bounded_compensation_near(&mesh, &targets, &[], &base, &opts).unwrap();
        assert_eq!((b.rounds, b.repaired, b.within_bound), (0, Some(true), true), "{}", b.compensation.max_abs);
        assert!(b.compensation.residual < 1e-9, "{}", b.compensation.residual);
        // Six +1/4 crowded into one ring cannot all be read under 0.05.
        let view = MetricView::of_embedding(&mesh).unwrap();
        let v0 = VertexId(0);
        let mut sings: Vec<_> = std::iter::once(v0).chain(mesh.vertex_neighbors(v0)).map(|v| (v, 1)).collect();
        sings.push((VertexId(40), 2));
        let targets = vertex_targets(&mesh, &view, 4, &sings).unwrap();
        let tight = BoundOptions::for_order(4).with_bound(0.05).with_max_rounds(0);
        let b = bounded_compensation(&mesh, &targets, &[], &tight).unwrap();
        assert_eq!((b.repaired, b.within_bound), (Some(false), false));
        assert!(b.compensation.residual < 1e-9);
    }
}
