//! Metric compensation with intrinsic Ptolemy flips (Capouellez & Zorin 2023): the log lengths
//! are Penner coordinates of an intrinsic triangulation that starts as the input and is kept
//! Delaunay by Ptolemy flips after every step, so no triangle degenerates; the loops are carried
//! through the flips ([`super::carry`]) and the input edges by the metric crate.
//!
//! Each Newton step is the least-norm step on the current triangulation's log lengths; a loop's
//! residual is taken modulo 2π, as its representative's constant may change by 2π in a flip.

use super::angles::{LoopForm, corner_angles};
use super::carry::through_flip;
use super::error::CompensationError;
use super::pull::{Carried, Pull, PullLevel};
use super::system::System;
use super::tri::Tri;
use super::{CompensationOptions, LoopTargets, check_lengths, loop_targets, validate};
use metrosy_holonomy::DualLoop;
use metrosy_mesh::{EdgeData, FaceId, HalfedgeMesh, VertexData};
use metrosy_metric::IntrinsicTriangulation;
use std::f64::consts::{PI, TAU};

/// A metric compensated with flips: on an intrinsic triangulation of the input's vertices,
/// carried back to the input edges as chords.
#[derive(Clone, Debug)]
pub struct IntrinsicCompensation {
    /// The triangulation, its log lengths the new metric's (at `u = 0`).
    pub triangulation: IntrinsicTriangulation,
    /// The input edges' lengths in the new metric (their chords).
    pub lengths: EdgeData<f64>,
    /// Input faces whose chords make no positive triangle fitting between their sides'
    /// directions (then the lengths alone do not carry the metric on the input triangulation;
    /// [`crate::locate::IntrinsicLocator`] locates points around them, not through them).
    pub folded_faces: Vec<FaceId>,
    /// Each loop on the final triangulation (intrinsic halfedges crossed).
    pub loops: Vec<Vec<u32>>,
    /// Each loop's rotation in the new metric, reduced modulo 2π into (−π, π].
    pub loop_rotations: Vec<f64>,
    /// `max |Θ_v − Θ̂_v|` over every vertex.
    pub max_angle_residual: f64,
    /// `max |hol(γ_i) − target_i|` modulo 2π.
    pub max_loop_residual: f64,
    /// `max_e |Δ log ℓ_e|` over the input edges (their chords against the input lengths).
    pub max_log_change: f64,
    /// Newton steps taken.
    pub iterations: usize,
    /// Ptolemy flips made.
    pub flips: usize,
    /// What the pull toward the input's lengths did ([`compensate_with_flips_toward`]); `None`
    /// without one.
    pub pull: Option<PullReport>,
}

/// What a pull toward the input's lengths did.
#[derive(Clone, Debug, PartialEq)]
pub struct PullReport {
    /// The compensated start's mean corner distortion, degrees ([`super::pull::corner_distortion`]).
    pub start_distortion: f64,
    /// Its levels, the last one undone if it broke the budget.
    pub levels: Vec<PullLevel>,
}

impl PullReport {
    /// The weight kept (0 when no level was).
    pub fn weight(&self) -> f64 {
        self.levels.iter().filter(|l| l.kept).map(|l| l.weight).fold(0.0, f64::max)
    }
    /// The kept metric's corner distortion, degrees.
    pub fn corner_distortion(&self) -> f64 {
        self.levels.iter().rev().find(|l| l.kept).map_or(self.start_distortion, |l| l.corner_distortion)
    }
}

/// The representative of `x` modulo 2π in (−π, π].
fn reduce(x: f64) -> f64 {
    let r = x - TAU * (x / TAU).round();
    if r <= -PI { r + TAU } else { r }
}

/// [`super::compensate`] with intrinsic Ptolemy flips: the same constraints and targets, on an
/// intrinsic triangulation kept Delaunay.
pub fn compensate_with_flips(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    curvature: &VertexData<f64>,
    loops: &[DualLoop],
    targets: &LoopTargets,
    options: &CompensationOptions,
) -> Result<IntrinsicCompensation, CompensationError> {
    compensate_inner(mesh, lengths, curvature, loops, targets, options, None)
}

/// [`compensate_with_flips`] from `lengths` (e.g. the flat cone metric), then pulled toward
/// `input` (the input's own lengths) by [`Pull`]'s levels ([`super::pull`]; what they did in
/// [`IntrinsicCompensation::pull`]): the same constraints, sizes more uniform on the surface,
/// angles less conformal.
#[allow(clippy::too_many_arguments)]
pub fn compensate_with_flips_toward(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    input: &EdgeData<f64>,
    curvature: &VertexData<f64>,
    loops: &[DualLoop],
    targets: &LoopTargets,
    options: &CompensationOptions,
    pull: &Pull,
) -> Result<IntrinsicCompensation, CompensationError> {
    compensate_inner(mesh, lengths, curvature, loops, targets, options, Some((input, pull)))
}

fn compensate_inner(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    curvature: &VertexData<f64>,
    loops: &[DualLoop],
    targets: &LoopTargets,
    options: &CompensationOptions,
    toward: Option<(&EdgeData<f64>, &Pull)>,
) -> Result<IntrinsicCompensation, CompensationError> {
    let gauge = validate(mesh, lengths, curvature, options)?;
    let step = TAU / f64::from(options.order);
    let mut tri = IntrinsicTriangulation::from_input(mesh, lengths).map_err(|e| match e {
        metrosy_mesh::GeometryError::Triangle(t) => CompensationError::InvalidInput { face: t.face },
        _ => CompensationError::LengthCount { got: lengths.len(), expected: mesh.num_edges() },
    })?;
    // Intrinsic edge e starts as input edge e, halfedge 2e as the input's edge_halfedge(e).
    let mut cycles: Vec<Vec<u32>> = Vec::with_capacity(loops.len());
    for (index, l) in loops.iter().enumerate() {
        if l.mesh_halfedges() != mesh.num_halfedges() {
            return Err(CompensationError::LoopOfOtherMesh {
                index,
                dual_loop: l.mesh_halfedges(),
                mesh: mesh.num_halfedges(),
            });
        }
        cycles.push(
            l.halfedges()
                .iter()
                .map(|&h| {
                    let e = mesh.edge(h);
                    2 * e.index() as u32 + u32::from(mesh.edge_halfedge(e) != h)
                })
                .collect(),
        );
    }
    let initial = {
        let t = Tri::of_intrinsic(&tri);
        let lam: Vec<f64> = (0..tri.num_edges()).map(|e| tri.log_length(e)).collect();
        let angles = corner_angles(&t, &lam).map_err(|f| CompensationError::InvalidInput { face: FaceId::new(f) })?;
        cycles.iter().map(|c| LoopForm::new(&t, c).value(&angles)).collect::<Vec<_>>()
    };
    let targets = loop_targets(&initial, targets, step, options.order)?;
    let angle_target: Vec<f64> = mesh.vertices().map(|v| TAU - curvature[v]).collect();
    let free: Vec<usize> = mesh.vertices().filter(|&v| mesh.is_referenced(v) && !gauge[v]).map(|v| v.index()).collect();

    // A pull's input metric lives on the same triangulation from the first flip on.
    let mut shadow = match toward {
        Some((input, pull)) => {
            pull.check()?;
            check_lengths(mesh, input)?;
            let mut a = tri.clone();
            for e in mesh.edges() {
                a.set_log_length(e.index(), input[e].ln());
            }
            Some(a)
        }
        None => None,
    };
    let zeros = vec![0.0; mesh.num_vertices()];
    let mut refs: Vec<&mut IntrinsicTriangulation> = shadow.iter_mut().collect();
    let mut flips = make_delaunay(&mut tri, &mut cycles, &mut refs, &zeros)?;
    let problem = Problem { free: &free, angle_target: &angle_target, targets: &targets, options };
    let solved = problem.solve(&mut tri, &mut cycles, &mut refs)?;
    flips += solved.flips;
    let mut iterations = solved.iterations;
    let mut state = solved.state;
    let mut pulled = None;
    if let (Some((input, pull)), Some(input_shadow)) = (toward, shadow) {
        let mut carried = Carried { start: tri.clone(), tri, cycles, input: input_shadow };
        let p = super::pull::levels(mesh, input, &problem, &mut carried, state, pull)?;
        (tri, cycles, state) = (carried.tri, carried.cycles, p.state);
        iterations += p.iterations;
        flips += p.flips;
        pulled = Some(PullReport { start_distortion: p.start_distortion, levels: p.levels });
    }
    let mut c = finish(mesh, lengths, tri, cycles, state, &angle_target, &targets, iterations, flips)?;
    c.pull = pulled;
    Ok(c)
}

/// The constraints of one compensation: the free vertices' angle sums and the loops' targets.
pub(super) struct Problem<'a> {
    pub(super) free: &'a [usize],
    pub(super) angle_target: &'a [f64],
    pub(super) targets: &'a [f64],
    pub(super) options: &'a CompensationOptions,
}

/// What [`Problem::solve`] reached.
pub(super) struct Solved {
    pub(super) state: State,
    pub(super) iterations: usize,
    pub(super) flips: usize,
}

impl Problem<'_> {
    /// The constraints' state on `tri`, or the first face that is no triangle, as the error
    /// after `iterations` accepted steps.
    pub(super) fn state(
        &self,
        tri: &IntrinsicTriangulation,
        cycles: &[Vec<u32>],
        iterations: usize,
    ) -> Result<State, CompensationError> {
        State::of(tri, cycles, self.free, self.angle_target, self.targets).map_err(|f| {
            CompensationError::DegenerateTriangle { face: FaceId::new(f), residual: f64::INFINITY, iterations }
        })
    }

    /// Least-norm Newton steps with Delaunay flips from `tri` until every residual is within
    /// the tolerance; `shadows` (other metrics on the same triangulation) are flipped along.
    pub(super) fn solve(
        &self,
        tri: &mut IntrinsicTriangulation,
        cycles: &mut Vec<Vec<u32>>,
        shadows: &mut [&mut IntrinsicTriangulation],
    ) -> Result<Solved, CompensationError> {
        let options = self.options;
        let zeros = vec![0.0; tri.num_vertices()];
        let mut state = self.state(tri, cycles, 0)?;
        let mut iterations = 0;
        let mut flips = 0;
        // The system of the last step, kept while no flip changes the pattern (its rows and the
        // normal matrix's analysis depend on the triangulation only).
        let mut kept: Option<System> = None;
        let mut seed: Option<metrosy_sparse::FillOrdering> = None;
        while max_abs(&state.residual) > options.tolerance {
            if iterations == options.max_iterations {
                return Err(CompensationError::NotConverged {
                    iterations,
                    residual: max_abs(&state.residual),
                    tolerance: options.tolerance,
                });
            }
            let solver_error = |source| CompensationError::Solver { iteration: iterations, source };
            let mut system = match kept.take() {
                Some(s) => s,
                None => System::seeded(&state.tri, state.rows.clone(), seed.as_ref()).map_err(solver_error)?,
            };
            system.factorize(&state.tri, &state.angles).map_err(solver_error)?;
            let delta = system.step(&state.residual).map_err(solver_error)?;
            let current = norm(&state.residual);
            let mut t = 1.0;
            let mut accepted = None;
            for _ in 0..=options.max_backtracks {
                let mut trial = tri.clone();
                let mut trial_cycles = cycles.clone();
                let mut trial_shadows: Vec<IntrinsicTriangulation> = shadows.iter().map(|s| (**s).clone()).collect();
                for (e, d) in delta.iter().enumerate() {
                    trial.set_log_length(e, tri.log_length(e) + t * d);
                }
                let mut refs: Vec<&mut IntrinsicTriangulation> = trial_shadows.iter_mut().collect();
                let n = make_delaunay(&mut trial, &mut trial_cycles, &mut refs, &zeros)?;
                if let Ok(s) = self.state(&trial, &trial_cycles, iterations) {
                    let r = norm(&s.residual);
                    if r <= (1.0 - 1e-4 * t) * current || max_abs(&s.residual) <= options.tolerance {
                        accepted = Some((trial, trial_cycles, trial_shadows, s, n));
                        break;
                    }
                }
                t *= 0.5;
            }
            let Some((trial, trial_cycles, trial_shadows, s, n)) = accepted else {
                return Err(CompensationError::NotConverged {
                    iterations,
                    residual: max_abs(&state.residual),
                    tolerance: options.tolerance,
                });
            };
            *tri = trial;
            *cycles = trial_cycles;
            for (a, t) in shadows.iter_mut().zip(trial_shadows) {
                **a = t;
            }
            state = s;
            flips += n;
            iterations += 1;
            if n == 0 {
                kept = Some(system);
            } else {
                seed = Some(system.ordering().clone());
            }
        }
        Ok(Solved { state, iterations, flips })
    }
}

/// `max |r_i|`.
pub(super) fn max_abs(r: &[f64]) -> f64 {
    r.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// `‖r‖₂`.
fn norm(r: &[f64]) -> f64 {
    r.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The constraints and their residuals on one triangulation.
pub(super) struct State {
    pub(super) tri: Tri,
    pub(super) angles: Vec<f64>,
    pub(super) rows: Vec<Vec<(u32, f64)>>,
    pub(super) residual: Vec<f64>,
    pub(super) rotations: Vec<f64>,
}

impl State {
    fn of(
        tri: &IntrinsicTriangulation,
        cycles: &[Vec<u32>],
        free: &[usize],
        angle_target: &[f64],
        targets: &[f64],
    ) -> Result<Self, usize> {
        let t = Tri::of_intrinsic(tri);
        let lam: Vec<f64> = (0..tri.num_edges()).map(|e| tri.log_length(e)).collect();
        let angles = corner_angles(&t, &lam)?;
        let mut rows = Vec::with_capacity(free.len() + cycles.len());
        let mut residual = Vec::with_capacity(rows.capacity());
        for &v in free {
            let row: Vec<(u32, f64)> = t.corners[v].iter().map(|&h| (h, 1.0)).collect();
            residual.push(row.iter().map(|&(h, _)| angles[h as usize]).sum::<f64>() - angle_target[v]);
            rows.push(row);
        }
        let mut rotations = Vec::with_capacity(cycles.len());
        for (c, &target) in cycles.iter().zip(targets) {
            let form = LoopForm::new(&t, c);
            let value = form.value(&angles);
            rotations.push(reduce(value));
            residual.push(reduce(value - target));
            rows.push(form.terms);
        }
        Ok(Self { tri: t, angles, rows, residual, rotations })
    }
}

/// Ptolemy flips until every edge is Delaunay, carrying the loops; returns the flips made.
pub(super) fn make_delaunay(
    tri: &mut IntrinsicTriangulation,
    cycles: &mut [Vec<u32>],
    shadows: &mut [&mut IntrinsicTriangulation],
    u: &[f64],
) -> Result<usize, CompensationError> {
    let cap = 100 * tri.num_edges() + 1000;
    let mut stack: Vec<usize> = (0..tri.num_edges()).rev().collect();
    let mut queued = vec![true; tri.num_edges()];
    let mut done = 0;
    while let Some(e) = stack.pop() {
        queued[e] = false;
        if !tri.is_flippable(e) || tri.delaunay_test(e, u) >= -1e-12 {
            continue;
        }
        if done == cap {
            return Err(CompensationError::FlipLimit { flips: cap });
        }
        for c in cycles.iter_mut() {
            *c = through_flip(tri, e, c).ok_or(CompensationError::LoopVanished { edge: e })?;
        }
        tri.flip_ptolemy(e);
        for a in shadows.iter_mut() {
            // The same combinatorics, so the same edge is flippable; its Ptolemy length is the
            // shadow metric's coordinate of the new diagonal.
            a.flip_ptolemy(e);
        }
        done += 1;
        let a = 2 * e as u32;
        let b = a ^ 1;
        let n = |h: u32| tri.next_halfedge(h);
        for h in [n(a), n(n(a)), n(b), n(n(b))] {
            let g = (h >> 1) as usize;
            if !queued[g] {
                queued[g] = true;
                stack.push(g);
            }
        }
    }
    Ok(done)
}

/// The result: residuals over every vertex, chords on the input edges, folded input faces.
#[allow(clippy::too_many_arguments)]
fn finish(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    tri: IntrinsicTriangulation,
    cycles: Vec<Vec<u32>>,
    state: State,
    angle_target: &[f64],
    targets: &[f64],
    iterations: usize,
    flips: usize,
) -> Result<IntrinsicCompensation, CompensationError> {
    let mut sums = vec![0.0; mesh.num_vertices()];
    for (v, corners) in state.tri.corners.iter().enumerate() {
        sums[v] = corners.iter().map(|&h| state.angles[h as usize]).sum();
    }
    let max_angle_residual = mesh
        .vertices()
        .filter(|&v| mesh.is_referenced(v))
        .map(|v| (sums[v.index()] - angle_target[v.index()]).abs())
        .fold(0.0, f64::max);
    let max_loop_residual = state.rotations.iter().zip(targets).map(|(r, t)| reduce(r - t).abs()).fold(0.0, f64::max);
    let zeros = vec![0.0; mesh.num_vertices()];
    let chords = tri.input_chords(&zeros);
    let new = EdgeData::from_vec(chords.iter().map(|c| c.0).collect());
    let folded = crate::locate::folded_input_faces(mesh, &tri, &zeros);
    let max_log_change = mesh.edges().map(|e| (new[e].ln() - lengths[e].ln()).abs()).fold(0.0, f64::max);
    Ok(IntrinsicCompensation {
        triangulation: tri,
        lengths: new,
        folded_faces: folded,
        loops: cycles,
        loop_rotations: state.rotations,
        max_angle_residual,
        max_loop_residual,
        max_log_change,
        iterations,
        flips,
        pull: None,
    })
}
