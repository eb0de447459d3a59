//! [`Compensator`]: one analysed vertex system serving many compensations, with the least-norm
//! solve and the reweighted, repaired bounded solve.

use super::system::{Incidence, Problem, VertexSystem, dot, gram, unknowns};
use super::{
    BoundOptions, BoundedCompensation, Compensation, CompensationError, LoopConstraint, OpenConstraints, unit_weights,
};
use metrosy_mesh::{EdgeData, HalfedgeData, HalfedgeMesh, VertexData};
use metrosy_sparse::{FillOrdering, LaplacianPattern, SpdSolver};
use nalgebra::DVector;
use std::f64::consts::PI;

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
    /// Analyses (among `analyses`) that kept a seed's ordering ([`Compensator::seed_ordering`]).
    pub seeded_analyses: usize,
}

/// One vertex system of a mesh serving many compensations (DESIGN §3.4): the free functions
/// [`compensation`](super::compensation), [`bounded_compensation`](super::bounded_compensation) and [`bounded_compensation_near`](super::bounded_compensation_near) each analyse and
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
/// use metrosy_rosy::MetricView;
/// use metrosy_rosy::compensation::{BoundOptions, Compensator, compensation, vertex_targets};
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
    /// An ordering of the mesh's vertices to seed the system's analyses with.
    seed: Option<FillOrdering>,
}

impl std::fmt::Debug for Compensator<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Compensator")
            .field("vertices", &self.mesh.num_vertices())
            .field("unknowns", &self.system.as_ref().map(|s| s.unknowns.len()))
            .field("factored", &self.factored.is_some())
            .field("loops_solved", &self.projections.len())
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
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
            seed: None,
        }
    }

    /// Seeds the vertex system's analyses with the fill-reducing ordering of another analysis of
    /// this mesh's vertices (the flat cone metric's, [`metrosy_metric::ConeMetric::ordering`]):
    /// kept where the fill and work it predicts allow ([`SpdSolver::new_seeded`]), which spares an
    /// ordering of the vertex Laplacian.
    pub fn seed_ordering(&mut self, ordering: FillOrdering) {
        self.seed = Some(ordering);
    }

    /// Work done so far.
    pub fn stats(&self) -> CompensatorStats {
        self.stats
    }

    /// [`compensation`](super::compensation) with this compensator's analysis and factorization.
    pub fn compensation(
        &mut self,
        targets: &VertexData<Option<f64>>,
        loops: &[LoopConstraint<'_>],
    ) -> Result<Compensation, CompensationError> {
        let problem = Problem::new(self.mesh, targets, loops)?;
        let omega = self.solve(&problem, &unit_weights(self.mesh))?;
        Ok(problem.finish(&omega))
    }

    /// [`bounded_compensation`](super::bounded_compensation) with this compensator's analysis and factorization.
    pub fn bounded(
        &mut self,
        targets: &VertexData<Option<f64>>,
        loops: &[LoopConstraint<'_>],
        options: &BoundOptions,
    ) -> Result<BoundedCompensation, CompensationError> {
        let problem = Problem::new(self.mesh, targets, loops)?;
        self.reweighted(problem, options, None)
    }

    /// [`bounded_compensation_near`](super::bounded_compensation_near) with this compensator's analysis and factorization.
    pub fn bounded_near(
        &mut self,
        targets: &VertexData<Option<f64>>,
        loops: &[LoopConstraint<'_>],
        base: &HalfedgeData<f64>,
        options: &BoundOptions,
    ) -> Result<BoundedCompensation, CompensationError> {
        let problem = Problem::new(self.mesh, targets, loops)?.with_base(base)?;
        self.reweighted(problem, options, None)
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
        self.reweighted(problem, options, None)
    }

    /// The smoothest ω under the constraints and the bound: [`Compensator::bounded_near_with`]
    /// minimizing the energy `Σ w_e ω_e²` with `weights` (e.g. the Dirichlet weights of
    /// [`crate::energy::dirichlet_weights`], so that the field of `ρ + ω` has the least
    /// Dirichlet energy of all fields with this topology, its jumps being ω) instead of the
    /// distance to a base form. The reweighting for the bound starts from these weights.
    pub fn smoothest_with(
        &mut self,
        targets: &VertexData<Option<f64>>,
        loops: &[LoopConstraint<'_>],
        open: &OpenConstraints<'_>,
        weights: &EdgeData<f64>,
        options: &BoundOptions,
    ) -> Result<BoundedCompensation, CompensationError> {
        let problem = Problem::new(self.mesh, targets, loops)?.with_open(open)?.with_weights(weights)?;
        self.reweighted(problem, options, None)
    }

    /// [`Compensator::smoothest_with`] whose reweighting starts from `start` (the
    /// [`BoundedCompensation::weights`] of a problem that differs little, e.g. the same targets
    /// with the loops free) instead of the objective's weights: the edges that the other
    /// problem needed lowered are lowered from the first solve, which spares its rounds and
    /// their factorizations. The energy minimized is still `Σ w_e ω_e²` of `weights`; a `start`
    /// of another length than the edges, or with a negative or non-finite weight, is refused.
    pub fn smoothest_from(
        &mut self,
        targets: &VertexData<Option<f64>>,
        loops: &[LoopConstraint<'_>],
        open: &OpenConstraints<'_>,
        weights: &EdgeData<f64>,
        start: &[f64],
        options: &BoundOptions,
    ) -> Result<BoundedCompensation, CompensationError> {
        // Zero is a weight the problems have themselves (boundary edges carry no ω).
        let bad = |c: &f64| !(c.is_finite() && *c >= 0.0);
        if start.len() != self.mesh.num_edges() || start.iter().any(bad) {
            let at = start.iter().position(bad);
            return Err(CompensationError::StartWeights {
                got: start.len(),
                expected: self.mesh.num_edges(),
                edge: at,
                value: at.map_or(f64::NAN, |e| start[e]),
            });
        }
        let problem = Problem::new(self.mesh, targets, loops)?.with_open(open)?.with_weights(weights)?;
        self.reweighted(problem, options, Some(start))
    }

    /// Whether `loops` can be prescribed together with the vertex constraints of `targets`: the
    /// error [`compensation`](super::compensation) would give for these loops, without solving for ω (the loops'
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
                let solver = match &self.seed {
                    Some(seed) => SpdSolver::new_seeded(pattern.matrix().symbolic(), &fixed, seed),
                    None => SpdSolver::new(pattern.matrix().symbolic(), &fixed),
                }
                .map_err(|_| CompensationError::Factorization)?;
                self.stats.seeded_analyses += usize::from(solver.seeded());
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
        start: Option<&[f64]>,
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
        let initial = problem.initial_weights();
        let mut touched: Vec<bool> = match start {
            Some(c) => c.iter().zip(&initial).map(|(a, b)| a != b).collect(),
            None => vec![false; mesh.num_edges()],
        };
        let mut weights = start.map_or(initial, <[f64]>::to_vec);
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
            weights,
            within_bound: compensation.max_abs < options.bound,
            repaired,
            compensation,
            rounds,
            reweighted: mesh.edges().filter(|e| touched[e.index()]).collect(),
            forced_edges: mesh.edges().filter(|e| exempt[e.index()]).collect(),
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::compensation::{BoundOptions, bounded_compensation, bounded_compensation_near, vertex_targets};
    use crate::metric_view::MetricView;
    use metrosy_mesh::{HalfedgeId, VertexData, VertexId, shapes};

    /// Without reweighting rounds the exact repair alone brings ω under the bound, keeping every
    /// constraint; an impossible bound is reported, not hidden.
    #[test]
    pub(super) fn the_repair_reaches_the_bound_without_reweighting() {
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

    /// A reweighting started from another one's final weights: from its own, the same ω with no
    /// round and no new factorization; from a neighbouring problem's, the constraints met, the
    /// bound reached in fewer rounds; start weights of the wrong length or sign are refused.
    #[test]
    fn a_reweighting_started_from_final_weights_needs_fewer_rounds() {
        use super::{CompensationError, Compensator, OpenConstraints};
        use crate::energy::dirichlet_weights;
        let mesh = shapes::icosphere(3);
        let view = MetricView::of_embedding(&mesh).unwrap();
        // Six +1/4 in one vertex's star (the least-norm ω is too steep there), two more apart.
        let v0 = VertexId(0);
        let star: Vec<(VertexId, i32)> = std::iter::once(v0).chain(mesh.vertex_neighbors(v0)).map(|v| (v, 1)).collect();
        assert_eq!(star.len(), 6);
        let with = |far: u32| [star.clone(), vec![(VertexId(200), 1), (VertexId(far), 1)]].concat();
        let bound = BoundOptions::for_order(4).with_bound(0.7).with_max_rounds(40);
        let w = dirichlet_weights(&mesh, view.lengths()).unwrap();
        let open = OpenConstraints::default();
        let mut comp = Compensator::new(&mesh);
        let t1 = vertex_targets(&mesh, &view, 4, &with(400)).unwrap();
        let first = comp.smoothest_with(&t1, &[], &open, &w, &bound).unwrap();
        assert!(first.rounds > 0, "the test needs a reweighting");
        let before = comp.stats().factorizations;
        let again = comp.smoothest_from(&t1, &[], &open, &w, &first.weights, &bound).unwrap();
        assert_eq!(comp.stats().factorizations, before, "the start's factor is the last one made");
        assert!(again.rounds == 0 && again.within_bound, "{} rounds, {}", again.rounds, again.compensation.max_abs);
        assert_eq!(again.compensation.omega, first.compensation.omega);
        // A neighbouring problem: one cone moved by a vertex.
        let t2 = vertex_targets(&mesh, &view, 4, &with(401)).unwrap();
        let cold = comp.smoothest_with(&t2, &[], &open, &w, &bound).unwrap();
        let warm = comp.smoothest_from(&t2, &[], &open, &w, &first.weights, &bound).unwrap();
        assert!(warm.compensation.residual < 1e-9 && warm.within_bound);
        assert!(warm.rounds <= cold.rounds, "warm {} rounds, cold {}", warm.rounds, cold.rounds);
        let short = comp.smoothest_from(&t2, &[], &open, &w, &first.weights[1..], &bound).unwrap_err();
        assert!(matches!(short, CompensationError::StartWeights { edge: None, .. }), "{short:?}");
        let mut negative = first.weights.clone();
        negative[7] = -1.0;
        let e = comp.smoothest_from(&t2, &[], &open, &w, &negative, &bound).unwrap_err();
        assert!(matches!(e, CompensationError::StartWeights { edge: Some(7), .. }), "{e:?}");
        assert!(e.to_string().contains("edge 7 has -1"), "{e}");
    }
}
