//! The one damped-Newton driver of the exact solvers (vertex scaling with and without flips,
//! Ricci flow with and without flips): setup, history and progress, the Hessian with its
//! symbolic analysis redone only after flips, the line search, and when to stop — the tolerance
//! met, or the residual stalled at round-off ([`crate::scheme`] derives the bound).
//!
//! The schemes differ only in their [`Model`]: how `u` gives lengths, what each face adds to the
//! Hessian and the energy, and which edges to flip before an evaluation.

use crate::delaunay::IntrinsicTriangulation;
use crate::error::MetricError;
use crate::metric::{ConeMetric, Convergence, IterationRecord, STALL_ACCEPTANCE};
use crate::options::{LineSearch, Merit, NewtonOptions};
use crate::scheme::{Model, RoundOff, State, evaluate, evaluate_with};
use crate::setup::Setup;
use metrosy_mesh::FaceId;
use metrosy_sparse::LaplacianPattern;
use metrosy_sparse::{FillOrdering, Par, SpdSolver};

/// A scheme on its triangulation: the model, and whether it flips before each evaluation.
pub(crate) struct Solve<M> {
    pub tri: IntrinsicTriangulation,
    pub model: M,
    pub flips: bool,
}

impl<M: Model> Solve<M> {
    /// Flips the triangulation to the scheme's Delaunay one at `u` (nothing without flips).
    pub(crate) fn prepare(&mut self, u: &[f64]) -> Result<(), MetricError> {
        if !self.flips {
            return Ok(());
        }
        // Each flip strictly lowers a bounded quantity in exact arithmetic; the cap only guards
        // against rounding cycles.
        let cap = 100 * self.tri.num_edges() + 1000;
        self.model.make_delaunay(&mut self.tri, u, cap).map(|_| ()).ok_or(MetricError::FlipLimit { flips: cap })
    }
    pub(crate) fn evaluate(&self, setup: &Setup, u: Vec<f64>) -> State {
        evaluate(&self.model, &self.tri, setup, u)
    }
    /// [`Solve::evaluate`], with the energy only if `with_energy`, with parallelism `par`.
    pub(crate) fn evaluate_with(&self, setup: &Setup, u: Vec<f64>, with_energy: bool, par: Par) -> State {
        evaluate_with(&self.model, &self.tri, setup, u, with_energy, par)
    }
}

/// Why the iteration stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Stop {
    /// `max |K̂ − K| ≤ tolerance` at the free vertices.
    Tolerance,
    /// Within the round-off bound and no longer decreasing.
    RoundOff,
    /// The line search found no acceptable step, above the round-off bound.
    NoDecrease,
    /// `max_iterations` steps, above the round-off bound.
    IterationLimit,
}

/// A finished iteration: the last accepted state on its triangulation, and how it got there.
pub(crate) struct Run<M> {
    pub solve: Solve<M>,
    pub state: State,
    pub record: Record,
}

/// The driver's bookkeeping of a run.
pub(crate) struct Record {
    pub iterations: usize,
    /// Numeric factorizations of the Hessian (fewer than `iterations` when chord steps reused one);
    /// read by the driver's tests only.
    #[cfg_attr(not(test), allow(dead_code))]
    pub factorizations: usize,
    pub history: Vec<IterationRecord>,
    pub stop: Stop,
    pub round_off: RoundOff,
    /// The fill-reducing ordering of the first Hessian analysis (see [`ConeMetric::ordering`]).
    pub ordering: Option<FillOrdering>,
}

impl Record {
    /// The solver's result from the metric built at the run's last state: the bookkeeping, and
    /// [`MetricError::NotConverged`] unless it converged or stalled at `≤ STALL_ACCEPTANCE`.
    pub(crate) fn conclude(self, mut metric: ConeMetric) -> Result<ConeMetric, MetricError> {
        let Self { iterations, history, stop, round_off, ordering, .. } = self;
        metric.ordering = ordering;
        let residual = history.last().map_or(f64::INFINITY, |r| r.max_residual);
        metric.iterations = iterations;
        metric.history = history;
        metric.round_off = round_off.all;
        metric.convergence = match stop {
            Stop::Tolerance => Convergence::Tolerance,
            Stop::RoundOff => Convergence::RoundOff,
            _ if metric.max_residual <= STALL_ACCEPTANCE => Convergence::Stalled,
            _ => {
                metric.convergence = Convergence::NotConverged;
                return Err(MetricError::NotConverged { iterations, residual, metric: Box::new(metric) });
            }
        };
        Ok(metric)
    }
}

/// The Hessian on the current connectivity, re-analysed only after flips, each analysis seeded by
/// the last one's fill-reducing ordering ([`SpdSolver::new_seeded`]): kept when the fill and work
/// it predicts stay within 1.05× (the later steps' few local flips), a new one computed otherwise
/// (the first step's flips, which on a 1M-face torus are not local: keeping the old ordering there
/// unconditionally took 12 s and 4 GB more). A pattern holding every vertex pair seen, which would
/// spare the re-analyses, was tried too: its extra fill cost more than the analyses it saved.
struct Hessian {
    flips: usize,
    pattern: LaplacianPattern,
    solver: SpdSolver,
    /// Whether the solver holds a factor (of the last state [`Hessian::step`] was given).
    factorized: bool,
}

impl Hessian {
    /// The Hessian's analysis on `tri`'s connectivity, seeded by the ordering of the last one.
    fn new(tri: &IntrinsicTriangulation, setup: &Setup, seed: Option<&FillOrdering>) -> Result<Self, MetricError> {
        let edges: Vec<[usize; 2]> = (0..tri.num_edges()).map(|e| tri.edge_vertices(e)).collect();
        let pattern = LaplacianPattern::from_edges(tri.num_vertices(), &edges);
        let solver = match seed {
            Some(seed) => SpdSolver::new_seeded(pattern.matrix().symbolic(), &setup.pinned, seed)?,
            None => SpdSolver::new(pattern.matrix().symbolic(), &setup.pinned)?,
        };
        Ok(Self { flips: tri.flips(), pattern, solver, factorized: false })
    }

    /// The Newton step `δ` with `H(u) δ = K̂ − K(u)`, `δ = 0` at pinned vertices.
    fn step(
        this: &mut Option<Self>,
        tri: &IntrinsicTriangulation,
        state: &State,
        setup: &Setup,
        par: Par,
    ) -> Result<Vec<f64>, MetricError> {
        if this.as_ref().is_none_or(|h| h.flips != tri.flips()) {
            // The old factor goes first: two factors of a large mesh need not coexist.
            let seed = this.take().map(|h| h.solver.ordering().clone());
            *this = Some(Self::new(tri, setup, seed.as_ref())?);
        }
        let h = this.as_mut().expect("just built");
        h.solver.set_parallelism(par);
        h.pattern.fill_slice(&state.weights);
        h.factorized = false;
        h.solver.factorize_values(h.pattern.values())?;
        h.factorized = true;
        Ok(h.solver.solve(&state.rhs(setup))?)
    }

    /// The chord step `H(u_old) δ = K̂ − K(u)` with the last factor, if there is one on `tri`'s
    /// connectivity.
    fn chord(this: &Option<Self>, tri: &IntrinsicTriangulation, state: &State, setup: &Setup) -> Option<Vec<f64>> {
        let h = this.as_ref().filter(|h| h.flips == tri.flips() && h.factorized)?;
        h.solver.solve(&state.rhs(setup)).ok()
    }
}

/// Whether the next step first reuses the last factor (a chord step) at `residual`, the last
/// step having taken the residual from `previous` to it. A chord step contracts the residual by
/// about as much as the Hessian moved over the last step, which near the solution is what that
/// step's own contraction `residual / previous` measures; the chord is taken when two such
/// contractions reach the tolerance — one or two solves instead of a factorization (on the 1M
/// torus 1.8e-6 → 2.9e-9 → 4.6e-12, predicted 1.4e-9 and 1.2e-12) — and never above
/// [`CHORD_RESIDUAL`]. A chord step the line search rejects is taken again as a Newton step.
fn chord_pays(residual: f64, previous: f64, tolerance: f64) -> bool {
    let contraction = residual / previous;
    residual <= CHORD_RESIDUAL && contraction < 1.0 && residual * contraction * contraction <= tolerance
}

/// No chord step above this residual (`max |K̂ − K|`, radians): farther from the solution the
/// last step's contraction says little about the next.
const CHORD_RESIDUAL: f64 = 1e-4;

/// The Newton step of one state, without a line search (linear scaling).
pub(crate) fn newton_step<M: Model>(solve: &Solve<M>, state: &State, setup: &Setup) -> Result<Vec<f64>, MetricError> {
    Hessian::step(&mut None, &solve.tri, state, setup, Par::Seq)
}

pub(crate) fn norm(r: &[f64]) -> f64 {
    r.iter().map(|x| x * x).sum::<f64>().sqrt()
}

pub(crate) fn check_options(options: &NewtonOptions) -> Result<(), MetricError> {
    let ls = &options.line_search;
    let checks = [
        ("tolerance", options.tolerance, options.tolerance > 0.0 && options.tolerance.is_finite(), "> 0"),
        ("line_search.shrink", ls.shrink, ls.shrink > 0.0 && ls.shrink < 1.0, "(0, 1)"),
        (
            "line_search.sufficient_decrease",
            ls.sufficient_decrease,
            ls.sufficient_decrease >= 0.0 && ls.sufficient_decrease < 1.0,
            "[0, 1)",
        ),
    ];
    for (name, value, ok, range) in checks {
        if !ok {
            return Err(MetricError::Option { name, value, range });
        }
    }
    Ok(())
}

/// Armijo's test for step `t` along a direction of slope `∇E·δ = slope`: on the energy (if
/// `on_energy`) while its decrease is above its rounding error; below that (close to the
/// solution), or off the energy, on the residual norm `‖r(u + tδ)‖ ≤ (1 − c t) ‖r(u)‖` (the
/// Newton direction decreases `‖r‖²` at rate `−2‖r‖²`, so this holds for small `t` whenever the
/// Jacobian is non-singular).
fn sufficient_decrease(
    ls: &LineSearch,
    t: f64,
    slope: f64,
    on_energy: bool,
    before: &State,
    after: &State,
    setup: &Setup,
) -> bool {
    let armijo = ls.sufficient_decrease * t * slope;
    if on_energy && -armijo > 1e3 * f64::EPSILON * (before.energy_scale + after.energy_scale) {
        after.energy <= before.energy + armijo
    } else {
        norm(&after.rhs(setup)) <= (1.0 - ls.sufficient_decrease * t) * norm(&before.rhs(setup))
    }
}

/// Damped Newton from `u = 0` until `max |K̂ − K| ≤ tolerance` at the free vertices, or until
/// the residual stalls within its round-off bound.
///
/// Within the bound a step is tried at full length only, and a step that does not halve the
/// residual ends the solve: below its own evaluation error the residual only moves by noise, and
/// backtracking there would spend up to `max_backtracks` evaluations finding nothing.
///
/// The line search tests the merit of [`LineSearch::merit`]; on [`Merit::Residual`] an
/// iteration whose search finds no step is searched again on the energy (when the scheme has
/// one), from the same state evaluated with it: the energy's convexity is what guarantees a step.
pub(crate) fn newton<M: Model>(
    mut solve: Solve<M>,
    setup: &Setup,
    options: &NewtonOptions,
    progress: &mut dyn FnMut(&IterationRecord),
) -> Result<Run<M>, MetricError> {
    check_options(options)?;
    let ls = options.line_search;
    let par = options.parallelism;
    let has_energy = solve.model.has_energy();
    // Whether each iteration starts its line search on the energy.
    let energy_first = has_energy && ls.merit == Merit::Energy;
    let u0 = vec![0.0; solve.tri.num_vertices()];
    solve.prepare(&u0)?;
    let mut state = solve.evaluate_with(setup, u0, energy_first, par);
    let mut hessian = None;
    // The first analysis's ordering, on the connectivity closest to the input's.
    let mut first_ordering = None;
    let mut factorizations = 0;
    let mut residual = state.max_free_residual(setup);
    // The residual before the last step (none yet: no chord before a first step).
    let mut last_residual = f64::INFINITY;
    let mut bound = state.round_off(setup);
    let first =
        IterationRecord { iteration: 0, max_residual: residual, energy: state.energy, step: 0.0, round_off: bound.all };
    progress(&first);
    let mut history = vec![first];
    let mut iteration = 0;
    let mut blocked = 0;
    // Flips made when `state` was evaluated.
    let mut state_flips = solve.tri.flips();
    let stop = loop {
        if residual <= options.tolerance {
            break Stop::Tolerance;
        }
        let within = residual <= bound.free;
        if iteration == options.max_iterations {
            break if within { Stop::RoundOff } else { Stop::IterationLimit };
        }
        let mut on_energy = energy_first;
        let mut chord = chord_pays(residual, last_residual, options.tolerance);
        let search = loop {
            let delta = match chord.then(|| Hessian::chord(&hessian, &solve.tri, &state, setup)).flatten() {
                Some(delta) => delta,
                None => {
                    chord = false;
                    factorizations += 1;
                    let delta = Hessian::step(&mut hessian, &solve.tri, &state, setup, par)?;
                    if first_ordering.is_none() {
                        first_ordering = hessian.as_ref().map(|h| h.solver.ordering().clone());
                    }
                    delta
                }
            };
            let found = line_search(&mut solve, setup, &ls, &state, &delta, (on_energy, par), within || chord);
            if found.accepted.is_some() {
                break found;
            }
            if chord {
                // Taken again as a Newton step, from the state on its own triangulation.
                chord = false;
                if solve.tri.flips() != state_flips {
                    solve.prepare(&state.u)?;
                    state_flips = solve.tri.flips();
                    state = solve.evaluate_with(setup, state.u, on_energy, par);
                }
                continue;
            }
            let retry = !on_energy && has_energy && !within;
            if !retry {
                break found;
            }
            // Searched again on the energy, from the state on its own Delaunay triangulation.
            on_energy = true;
            if solve.tri.flips() != state_flips {
                solve.prepare(&state.u)?;
                state_flips = solve.tri.flips();
            }
            state = solve.evaluate_with(setup, state.u, true, par);
        };
        let Search { accepted, t, blocking, last_invalid } = search;
        let faces = || blocking.iter().map(|&f| FaceId::new(f)).collect::<Vec<_>>();
        let Some(next) = accepted else {
            if !within && last_invalid && !solve.flips {
                return Err(MetricError::DegenerateTriangles { faces: faces(), residual, iterations: iteration });
            }
            if solve.tri.flips() != state_flips {
                // Rejected trials flipped the triangulation: back to a Delaunay one at the state's
                // factors (the same metric, up to ties), and the state evaluated on it.
                solve.prepare(&state.u)?;
                state = solve.evaluate_with(setup, state.u, on_energy, par);
            }
            break if within { Stop::RoundOff } else { Stop::NoDecrease };
        };
        iteration += 1;
        blocked = if !blocking.is_empty() && t < ls.blocked_step { blocked + 1 } else { 0 };
        if blocked >= ls.blocked_iterations.max(1) && !solve.flips {
            let residual = next.max_free_residual(setup);
            return Err(MetricError::DegenerateTriangles { faces: faces(), residual, iterations: iteration });
        }
        let previous = residual;
        last_residual = residual;
        state = next;
        if on_energy && !energy_first {
            // Back to the residual from the next iteration on: the energy is not carried.
            state.energy = f64::NAN;
        }
        state_flips = solve.tri.flips();
        residual = state.max_free_residual(setup);
        bound = state.round_off(setup);
        let record =
            IterationRecord { iteration, max_residual: residual, energy: state.energy, step: t, round_off: bound.all };
        progress(&record);
        history.push(record);
        if within && residual > options.tolerance && residual > 0.5 * previous {
            break Stop::RoundOff;
        }
    };
    Ok(Run {
        solve,
        state,
        record: Record {
            iterations: iteration,
            history,
            stop,
            round_off: bound,
            factorizations,
            ordering: first_ordering,
        },
    })
}

/// What one line search found.
struct Search {
    /// The first trial that decreased the merit enough.
    accepted: Option<State>,
    /// Its step length.
    t: f64,
    /// Faces invalid at the shortest step the triangle inequality rejected.
    blocking: Vec<usize>,
    /// Whether the last rejection was the triangle inequality's.
    last_invalid: bool,
}

/// Backtracking from `state` along `delta`, on the energy if `on_energy`, else on the residual;
/// only the full step if `single_trial`.
fn line_search<M: Model>(
    solve: &mut Solve<M>,
    setup: &Setup,
    ls: &LineSearch,
    state: &State,
    delta: &[f64],
    (on_energy, par): (bool, Par),
    single_trial: bool,
) -> Search {
    // ∇E·δ = −(K̂ − K)·δ = −δᵀHδ.
    let slope = -state.rhs(setup).iter().zip(delta).map(|(a, b)| a * b).sum::<f64>();
    let mut t = 1.0;
    let mut blocking = Vec::new();
    let mut last_invalid = false;
    for _ in 0..=if single_trial { 0 } else { ls.max_backtracks } {
        let u: Vec<f64> = state.u.iter().zip(delta).map(|(u, d)| u + t * d).collect();
        // A step so long that lengths overflow, or whose flips hit the cap, is rejected like
        // one that decreases too little; the next trial flips from wherever this one left.
        if !u.iter().all(|x| x.is_finite()) || solve.prepare(&u).is_err() {
            t *= ls.shrink;
            continue;
        }
        let trial = solve.evaluate_with(setup, u, on_energy, par);
        if !trial.invalid.is_empty() {
            last_invalid = true;
            blocking = trial.invalid;
            t *= ls.shrink;
            continue;
        }
        if sufficient_decrease(ls, t, slope, on_energy, state, &trial, setup) {
            return Search { accepted: Some(trial), t, blocking, last_invalid };
        }
        last_invalid = false;
        t *= ls.shrink;
    }
    Search { accepted: None, t, blocking, last_invalid }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::metric::Convergence;
    use crate::options::Flips;
    use crate::spec::{Boundary, ConeSpec};
    use metrosy_mesh::{SurfaceMesh, intrinsic, shapes};

    /// A closed mesh with its own curvature as the (valid) target.
    pub(crate) fn closed_setup(mesh: &SurfaceMesh) -> (ConeSpec, Setup) {
        let angles = intrinsic::corner_angles(mesh, &mesh.edge_lengths()).unwrap();
        let k = intrinsic::curvatures(mesh, &angles);
        let spec = ConeSpec::new(mesh, k, Boundary::FixedLengths).unwrap();
        let setup = Setup::new(mesh, &spec);
        (spec, setup)
    }

    /// Central differences of `K(u)` along `dir` against `H(u) dir` on the input triangulation;
    /// returns the max error relative to the size of `H dir`.
    pub(crate) fn hessian_error<M: Model>(model: &M, mesh: &SurfaceMesh, setup: &Setup, u: &[f64], dir: &[f64]) -> f64 {
        let tri = IntrinsicTriangulation::new(mesh, &mesh.edge_lengths());
        hessian_error_on(model, &tri, setup, u, dir)
    }

    /// [`hessian_error`] on a given triangulation (whose coordinates are the model's).
    pub(crate) fn hessian_error_on<M: Model>(
        model: &M,
        tri: &IntrinsicTriangulation,
        setup: &Setup,
        u: &[f64],
        dir: &[f64],
    ) -> f64 {
        let h = 1e-6;
        let at = |s: f64| {
            let v: Vec<f64> = u.iter().zip(dir).map(|(a, b)| a + s * b).collect();
            evaluate(model, tri, setup, v)
        };
        let (plus, minus, mid) = (at(h), at(-h), at(0.0));
        assert!(mid.invalid.is_empty() && plus.invalid.is_empty() && minus.invalid.is_empty());
        let edges: Vec<[usize; 2]> = (0..tri.num_edges()).map(|e| tri.edge_vertices(e)).collect();
        let mut pattern = LaplacianPattern::from_edges(tri.num_vertices(), &edges);
        pattern.fill_slice(&mid.weights);
        let hd = pattern.apply(dir);
        let scale = hd.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let mut err = 0.0f64;
        for (i, hdi) in hd.iter().enumerate() {
            // K_i = 2π − Θ_i.
            let fd = -(plus.angle_sum[i] - minus.angle_sum[i]) / (2.0 * h);
            err = err.max((fd - hdi).abs());
        }
        err / scale
    }

    pub(crate) fn pseudo_random(n: usize, seed: u64, amplitude: f64) -> Vec<f64> {
        let mut s = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (0..n)
            .map(|_| {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                amplitude * (((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0)
            })
            .collect()
    }

    /// The strong spec of the delaunay tests (a 4π cone among twelve of π/2) on a jittered
    /// sphere: several Newton steps, flips, a gauge vertex.
    fn hard_case() -> (SurfaceMesh, ConeSpec) {
        let mesh = crate::delaunay::tests::jittered_sphere(2, 0.05, 21);
        let cones: Vec<_> = [(metrosy_mesh::VertexId::new(0), -4)]
            .into_iter()
            .chain((1..13).map(|i| (metrosy_mesh::VertexId::new(i), 1)))
            .collect();
        let spec = ConeSpec::from_cones(&mesh, &cones, 4).unwrap();
        (mesh, spec)
    }

    type Solver = fn(
        &metrosy_mesh::HalfedgeMesh,
        &metrosy_mesh::EdgeData<f64>,
        &ConeSpec,
        &NewtonOptions,
    ) -> Result<ConeMetric, MetricError>;

    fn solvers() -> [(&'static str, Solver, Flips); 3] {
        [
            ("vertex scaling", crate::vertex_scaling, Flips::Delaunay),
            ("vertex scaling without flips", crate::vertex_scaling, Flips::None),
            ("Ricci flow", crate::ricci_flow, Flips::Delaunay),
        ]
    }

    /// Once Newton's contraction predicts it, the next step reuses the last factor: the hard
    /// case meets the tolerance with one factorization fewer than steps.
    #[test]
    fn the_last_step_reuses_the_factor() {
        let (mesh, spec) = hard_case();
        let setup = Setup::new(&mesh, &spec);
        let mut tri = IntrinsicTriangulation::new(&mesh, &mesh.edge_lengths());
        let zeros = vec![0.0; mesh.num_vertices()];
        tri.make_delaunay(&zeros, crate::delaunay::FlipKind::Euclidean, crate::cetm::DELAUNAY_TOLERANCE, 1 << 20)
            .unwrap();
        let solve = Solve { tri, model: crate::cetm::VertexScaling { energy: true }, flips: true };
        let options = NewtonOptions::default();
        let run = newton(solve, &setup, &options, &mut |_| {}).unwrap();
        let history = &run.record.history;
        assert_eq!(run.record.stop, Stop::Tolerance);
        assert!(history.last().unwrap().max_residual <= options.tolerance);
        // The step before the last ended within the chord's reach, and the last was a chord step.
        let r = |k: usize| history[history.len() - k].max_residual;
        assert!(chord_pays(r(2), r(3), options.tolerance), "{history:?}");
        assert_eq!(run.record.factorizations + 1, run.record.iterations, "{history:?}");
    }

    #[test]
    fn a_tolerance_below_round_off_converges_at_round_off() {
        let (mesh, spec) = hard_case();
        let smooth = shapes::icosphere(3);
        let cones: Vec<_> = (0..12).map(|i| (metrosy_mesh::VertexId::new(i), 1)).collect();
        let icosahedral = ConeSpec::from_cones(&smooth, &cones, 6).unwrap();
        for (name, solve, flips) in solvers() {
            // Without flips the strong spec degenerates; the icosahedral one does not.
            let (mesh, spec) = if flips == Flips::None { (&smooth, &icosahedral) } else { (&mesh, &spec) };
            let options = NewtonOptions::default().with_tolerance(1e-16).with_flips(flips);
            let metric = solve(mesh, &mesh.edge_lengths(), spec, &options).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(metric.convergence, Convergence::RoundOff, "{name}");
            assert!(metric.round_off > 1e-16 && metric.round_off < 1e-11, "{name}: bound {:e}", metric.round_off);
            assert!(metric.max_residual <= 1e-8, "{name}: {:e}", metric.max_residual);
            // The driver stopped within the bound at the free vertices, at most two steps after
            // reaching it (one that does not halve the residual ends the solve).
            let last = metric.history.last().unwrap();
            assert!(last.max_residual <= last.round_off && last.max_residual > 1e-16, "{name}: {last:?}");
            let reached = metric.history.iter().position(|r| r.max_residual <= r.round_off).unwrap();
            assert!(metric.history.len() - reached <= 3, "{name}: {:?}", metric.history);
            // The default tolerance is met by the same solve, at fewer or as many steps.
            let normal = solve(mesh, &mesh.edge_lengths(), spec, &options.with_tolerance(1e-10)).unwrap();
            assert_eq!(normal.convergence, Convergence::Tolerance, "{name}");
            assert!(normal.iterations <= metric.iterations, "{name}");
        }
    }

    #[test]
    fn an_unfinished_solve_is_stalled_below_the_acceptance_and_an_error_above() {
        let (mesh, spec) = hard_case();
        let mut stalled_somewhere = false;
        for (name, solve, flips) in solvers().into_iter().filter(|s| s.2 == Flips::Delaunay) {
            let options = NewtonOptions::default().with_flips(flips);
            let full = solve(&mesh, &mesh.edge_lengths(), &spec, &options).unwrap();
            assert_eq!(full.convergence, Convergence::Tolerance, "{name}");
            // Cut the solve after every iteration: above the acceptance it is an error carrying
            // the last metric, below it the metric comes back flagged.
            let (mut stalled, mut failed) = (0, 0);
            for cut in 0..full.iterations {
                let limited = options.with_max_iterations(cut);
                match solve(&mesh, &mesh.edge_lengths(), &spec, &limited) {
                    Ok(m) => {
                        assert_eq!(m.convergence, Convergence::Stalled, "{name} cut at {cut}");
                        assert!(
                            m.max_residual <= STALL_ACCEPTANCE && m.max_residual > 1e-10,
                            "{name}: {:e}",
                            m.max_residual
                        );
                        stalled += 1;
                    }
                    Err(e) => {
                        let cause = match e {
                            MetricError::RicciFlow { cause } => *cause,
                            e => e,
                        };
                        let MetricError::NotConverged { iterations, metric, .. } = cause else {
                            panic!("{name} cut at {cut}: {cause}")
                        };
                        assert_eq!(iterations, cut);
                        assert!(metric.max_residual > STALL_ACCEPTANCE, "{name}: {:e}", metric.max_residual);
                        assert_eq!(metric.convergence, Convergence::NotConverged);
                        failed += 1;
                    }
                }
            }
            assert!(failed > 0, "{name}: {failed} failed, {stalled} stalled ({:?})", full.history);
            stalled_somewhere |= stalled > 0;
        }
        assert!(stalled_somewhere, "no cut stopped between 1e-10 and the acceptance");
    }
}
