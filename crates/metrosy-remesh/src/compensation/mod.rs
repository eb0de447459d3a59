//! Metric compensation (the paper's §4.1.3, for Theorem 3.5's rotational part): new edge lengths
//! of a closed triangle mesh, a flat metric with the given cones, in which every given loop's
//! rotational holonomy is a multiple of `2π/N` (N = 4 for the square lattice, 6 for the
//! triangular one).
//!
//! The unknowns are the log edge lengths `λ_e = log ℓ_e`; the constraints
//! `F(λ) = (Θ_v − Θ̂_v for every vertex but one per component, hol(γ_i) − target_i) = 0` are
//! solved by Newton's method for underdetermined systems: each step is the least-norm solution
//! `δ = −Jᵀ (J Jᵀ)⁻¹ F` of the linearized constraints, so the lengths move as little as the
//! constraints let them (in the log-length norm; each step from the current lengths, so the
//! total change is small but not the exact minimum of `‖λ − λ₀‖`), with a backtracking line
//! search on `‖F‖` that keeps every triangle valid. One vertex per component is left out because the angle sums of a
//! component always add up to `π · #faces` (Gauss–Bonnet), which makes its row dependent; the
//! targets are checked to add up to `2πχ` so that its equation holds too.
//!
//! [`compensate`] keeps the input triangulation: a target that needs another triangulation
//! fails with [`CompensationError::DegenerateTriangle`], naming the face.
//! [`compensate_with_flips`] solves the same constraints on an intrinsic triangulation kept
//! Delaunay by Ptolemy flips (Capouellez & Zorin 2023, Penner coordinates), the loops carried
//! through the flips; its result is an intrinsic triangulation, carried back to the input edges
//! as chords ([`IntrinsicCompensation`]).
//!
//! # Where it fails
//!
//! A loop's rotation only moves, with the cones fixed, when the conformal structure or the
//! cones' places relative to the loop change; on a fixed triangulation that means large,
//! concentrated changes of the lengths around cones (the least-norm step moves most edges by
//! more than 0.1 in `λ` when a loop is π/4 off). So without flips the iteration often blocks on
//! a degenerating triangle: on random specs of 4–32 cones of ±π/2, 5 of 8 specs compensate on a
//! 72 × 32 torus, 2 of 5 on the genus-2 slab `shapes::genus_surface(2, 4)`, about a third on the
//! shared genus-1 and genus-2 meshes with ~1.3k–1.5k faces (`rocker_arm_1250`, `eight_1536`)
//! and none on `amphora` or `fertility_9k`. Where it converges, it takes 4–8 steps and moves
//! `max |Δλ|` by 0.05–0.5. With flips, 11 of 12 random specs on the torus and the slab converge
//! (4–11 steps, 500–3400 flips, `max |Δλ|` 0.2–1.9 on the input edges' chords), and so do 20 of
//! 22 specs on the shared `rocker_arm_1250`, `eight_1536`, `genus3_3572`, `fertility_9k` and
//! `amphora` (0.5–0.6 s on amphora's 20k faces); what still fails is a spec with very few cones
//! (two on a torus or on `rocker_arm_1250`, five on `amphora`: the cones must move far and the
//! iteration creeps, [`CompensationError::NotConverged`] with its residual). With flips the
//! start may also be the input's own lengths (the cone angles are solved for too), where vertex
//! scaling without flips has no solution.
//!
//! With the cone angles multiples of `2π/N`, the rotation of any loop modulo `2π/N` only depends
//! on its homology class (two homologous loops differ by cones' curvatures), so compensating a
//! homology basis (e.g. `metrosy_holonomy::HomologyBasis::handles`) compensates every loop.

mod angles;
mod carry;
mod error;
mod flips;
pub mod pull;
mod system;
mod tri;

pub use error::CompensationError;
pub use flips::{IntrinsicCompensation, PullReport, compensate_with_flips, compensate_with_flips_toward};
pub use pull::{Pull, PullLevel, corner_distortion};

use angles::{LoopForm, corner_angles};
use metrosy_holonomy::DualLoop;
use metrosy_mesh::{EdgeData, FaceId, HalfedgeMesh, VertexData, VertexId};
use std::f64::consts::TAU;
use system::System;
use tri::Tri;

/// Loop targets of [`compensate`].
#[derive(Clone, Debug, Default, PartialEq)]
#[non_exhaustive]
pub enum LoopTargets {
    /// Each loop's current rotation rounded to the nearest multiple of `2π/N`: the smallest
    /// change.
    #[default]
    Nearest,
    /// One rotation per loop (e.g. from a designed field's turning numbers), a multiple of `2π/N`
    /// modulo 2π; each loop goes to the representative nearest its current rotation.
    Given(Vec<f64>),
}

/// Options of [`compensate`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct CompensationOptions {
    /// The lattice's rotational order N: 4 (square) or 6 (triangular); rotations go to `(2π/N)Z`.
    pub order: u32,
    /// Stop when every residual (angle sums and loop rotations, radians) is at most this.
    pub tolerance: f64,
    /// Newton steps before [`CompensationError::NotConverged`].
    pub max_iterations: usize,
    /// Halvings of a step before the line search gives up.
    pub max_backtracks: usize,
    /// A step that the triangle inequality cuts below this fraction is *blocked*…
    pub blocked_step: f64,
    /// …and after this many consecutive blocked iterations the target is taken to need another
    /// triangulation: [`CompensationError::DegenerateTriangle`] (Newton would only creep towards
    /// the boundary of the valid metrics).
    pub blocked_iterations: usize,
}

impl CompensationOptions {
    /// Square lattice, tolerance 1e-10, 50 iterations, 30 halvings, blocked below 1/16 for 6
    /// iterations.
    pub const DEFAULT: Self = Self {
        order: 4,
        tolerance: 1e-10,
        max_iterations: 50,
        max_backtracks: 30,
        blocked_step: 1.0 / 16.0,
        blocked_iterations: 6,
    };
    /// Sets [`CompensationOptions::order`].
    pub fn with_order(mut self, order: u32) -> Self {
        self.order = order;
        self
    }
    /// Sets [`CompensationOptions::tolerance`].
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }
    /// Sets [`CompensationOptions::max_iterations`].
    pub fn with_max_iterations(mut self, n: usize) -> Self {
        self.max_iterations = n;
        self
    }
    /// Sets [`CompensationOptions::blocked_step`] and [`CompensationOptions::blocked_iterations`].
    pub fn with_blocking(mut self, step: f64, iterations: usize) -> Self {
        self.blocked_step = step;
        self.blocked_iterations = iterations;
        self
    }
    /// Sets [`CompensationOptions::max_backtracks`].
    pub fn with_max_backtracks(mut self, n: usize) -> Self {
        self.max_backtracks = n;
        self
    }
}

impl Default for CompensationOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// A compensated metric.
#[derive(Clone, Debug, PartialEq)]
pub struct Compensation {
    /// The new edge lengths.
    pub lengths: EdgeData<f64>,
    /// Each loop's unreduced rotation in the new metric.
    pub loop_rotations: Vec<f64>,
    /// Each loop's target (unreduced, a multiple of `2π/N`).
    pub loop_targets: Vec<f64>,
    /// Each loop's unreduced rotation in the input metric.
    pub initial_rotations: Vec<f64>,
    /// `max |Θ_v − Θ̂_v|` over every vertex (the left-out ones included).
    pub max_angle_residual: f64,
    /// `max |hol(γ_i) − target_i|`.
    pub max_loop_residual: f64,
    /// `max_e |Δλ_e|`, the largest change of a log length (relative change of a length).
    pub max_log_change: f64,
    /// Root mean square of `Δλ_e`.
    pub rms_log_change: f64,
    /// Newton steps taken.
    pub iterations: usize,
    /// `max |F|` before each step and after the last.
    pub history: Vec<f64>,
}

/// Compensates the metric `lengths` of a closed mesh so that its angle sums are `2π − K̂`
/// (`curvature`, one per vertex, multiples of `2π/N`) and the rotation of every loop is its
/// target in `(2π/N)Z` (see the module docs).
pub fn compensate(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    curvature: &VertexData<f64>,
    loops: &[DualLoop],
    targets: &LoopTargets,
    options: &CompensationOptions,
) -> Result<Compensation, CompensationError> {
    let gauge = validate(mesh, lengths, curvature, options)?;
    let step = TAU / f64::from(options.order);
    let tri = Tri::of_mesh(mesh);
    let lam0: Vec<f64> = lengths.iter().map(|(_, l)| l.ln()).collect();
    let angles0 = corner_angles(&tri, &lam0).map_err(|f| CompensationError::InvalidInput { face: FaceId::new(f) })?;
    let forms: Vec<LoopForm> = loops
        .iter()
        .enumerate()
        .map(|(index, l)| {
            if l.mesh_halfedges() != mesh.num_halfedges() {
                return Err(CompensationError::LoopOfOtherMesh {
                    index,
                    dual_loop: l.mesh_halfedges(),
                    mesh: mesh.num_halfedges(),
                });
            }
            let hs: Vec<u32> = l.halfedges().iter().map(|h| h.index() as u32).collect();
            Ok(LoopForm::new(&tri, &hs))
        })
        .collect::<Result<_, _>>()?;
    let initial: Vec<f64> = forms.iter().map(|f| f.value(&angles0)).collect();
    let loop_targets = loop_targets(&initial, targets, step, options.order)?;

    // Constraint rows: free vertices' angle sums, then loops; and their right-hand sides.
    let mut rows = Vec::new();
    let mut rhs = Vec::new();
    for v in mesh.vertices() {
        if mesh.is_referenced(v) && !gauge[v] {
            rows.push(tri.corners[v.index()].iter().map(|&h| (h, 1.0)).collect());
            rhs.push(TAU - curvature[v]);
        }
    }
    for (form, &t) in forms.iter().zip(&loop_targets) {
        rows.push(form.terms.clone());
        rhs.push(t - form.constant);
    }
    let mut system = System::new(&tri, rows).map_err(|source| CompensationError::Solver { iteration: 0, source })?;
    let residual = |system: &System, angles: &[f64]| -> Vec<f64> {
        system.forms(angles).iter().zip(&rhs).map(|(v, t)| v - t).collect()
    };
    let max_abs = |r: &[f64]| r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let norm = |r: &[f64]| r.iter().map(|x| x * x).sum::<f64>().sqrt();

    let mut lam = lam0.clone();
    let mut angles = angles0;
    let mut r = residual(&system, &angles);
    let mut history = vec![max_abs(&r)];
    let mut iterations = 0;
    let mut blocked = 0;
    while max_abs(&r) > options.tolerance {
        if iterations == options.max_iterations {
            return Err(CompensationError::NotConverged {
                iterations,
                residual: max_abs(&r),
                tolerance: options.tolerance,
            });
        }
        system
            .factorize(&tri, &angles)
            .map_err(|source| CompensationError::Solver { iteration: iterations, source })?;
        let delta = system.step(&r).map_err(|source| CompensationError::Solver { iteration: iterations, source })?;
        let (mut t, mut accepted, mut degenerate) = (1.0, None, None::<FaceId>);
        let current = norm(&r);
        for _ in 0..=options.max_backtracks {
            let trial: Vec<f64> = lam.iter().zip(&delta).map(|(l, d)| l + t * d).collect();
            match corner_angles(&tri, &trial) {
                Err(f) => degenerate = Some(FaceId::new(f)),
                Ok(a) => {
                    let rt = residual(&system, &a);
                    // A full step near the solution may only tie at round-off: accept it when
                    // it already meets the tolerance.
                    if norm(&rt) <= (1.0 - 1e-4 * t) * current || max_abs(&rt) <= options.tolerance {
                        accepted = Some((trial, a, rt));
                        break;
                    }
                }
            }
            t *= 0.5;
        }
        let Some((trial, a, rt)) = accepted else {
            let residual = max_abs(&r);
            return Err(match degenerate {
                Some(face) => CompensationError::DegenerateTriangle { face, residual, iterations },
                None => CompensationError::NotConverged { iterations, residual, tolerance: options.tolerance },
            });
        };
        if let Some(face) = degenerate.filter(|_| t < options.blocked_step) {
            blocked += 1;
            if blocked >= options.blocked_iterations {
                return Err(CompensationError::DegenerateTriangle { face, residual: max_abs(&r), iterations });
            }
        } else {
            blocked = 0;
        }
        lam = trial;
        angles = a;
        r = rt;
        iterations += 1;
        history.push(max_abs(&r));
    }

    // Report every vertex's residual (the left-out ones too) and the loops' rotations.
    let mut sums = vec![0.0; mesh.num_vertices()];
    for h in mesh.halfedges() {
        if mesh.face(h).is_some() {
            sums[mesh.tail(h).index()] += angles[h.index()];
        }
    }
    let max_angle_residual = mesh
        .vertices()
        .filter(|&v| mesh.is_referenced(v))
        .map(|v| (sums[v.index()] - (TAU - curvature[v])).abs())
        .fold(0.0, f64::max);
    let loop_rotations: Vec<f64> = forms.iter().map(|f| f.value(&angles)).collect();
    let max_loop_residual = loop_rotations.iter().zip(&loop_targets).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let changes: Vec<f64> = lam.iter().zip(&lam0).map(|(a, b)| a - b).collect();
    Ok(Compensation {
        lengths: EdgeData::from_vec(lam.iter().map(|l| l.exp()).collect()),
        loop_rotations,
        loop_targets,
        initial_rotations: initial,
        max_angle_residual,
        max_loop_residual,
        max_log_change: max_abs(&changes),
        rms_log_change: norm(&changes) / (changes.len().max(1) as f64).sqrt(),
        iterations,
        history,
    })
}

/// One length per edge of `mesh`, each positive and finite, or the error naming the edge.
fn check_lengths(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Result<(), CompensationError> {
    if lengths.len() != mesh.num_edges() {
        return Err(CompensationError::LengthCount { got: lengths.len(), expected: mesh.num_edges() });
    }
    if let Some((edge, &value)) = lengths.iter().find(|(_, l)| !(l.is_finite() && **l > 0.0)) {
        return Err(CompensationError::InvalidLength { edge, value });
    }
    Ok(())
}

/// Checks the input; returns the left-out (gauge) vertex of every component, flagged.
fn validate(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    curvature: &VertexData<f64>,
    options: &CompensationOptions,
) -> Result<VertexData<bool>, CompensationError> {
    check_lengths(mesh, lengths)?;
    if curvature.len() != mesh.num_vertices() {
        return Err(CompensationError::TargetCount { got: curvature.len(), expected: mesh.num_vertices() });
    }
    if options.order == 0 {
        return Err(CompensationError::Order { order: 0 });
    }
    if let Some(edge) = mesh.edges().find(|&e| mesh.is_boundary_edge(e)) {
        return Err(CompensationError::Boundary { edge });
    }
    let step = TAU / f64::from(options.order);
    for v in mesh.vertices().filter(|&v| mesh.is_referenced(v)) {
        let k = curvature[v];
        if !k.is_finite() || (k / step - (k / step).round()).abs() > 1e-9 {
            return Err(CompensationError::ConeNotInLattice { vertex: v, curvature: k, order: options.order });
        }
        if k >= TAU - 1e-12 {
            return Err(CompensationError::ConeAngle { vertex: v, curvature: k });
        }
    }
    let comps = mesh.components();
    let mut sums = vec![0.0; comps.components.len()];
    for v in mesh.vertices() {
        if let Some(f) = mesh.vertex_faces(v).next() {
            sums[comps.face_component[f] as usize] += curvature[v];
        }
    }
    for (component, (comp, &sum)) in comps.components.iter().zip(&sums).enumerate() {
        let expected = TAU * comp.euler_characteristic as f64;
        if (sum - expected).abs() > 1e-9 * (1.0 + expected.abs()) {
            return Err(CompensationError::GaussBonnet { component, sum, expected });
        }
    }
    let mut gauge = mesh.vertex_data(false);
    for v in gauge_vertices(mesh) {
        gauge[v] = true;
    }
    Ok(gauge)
}

/// The unreduced targets: a multiple of `step` per loop, nearest its current rotation.
fn loop_targets(initial: &[f64], targets: &LoopTargets, step: f64, order: u32) -> Result<Vec<f64>, CompensationError> {
    match targets {
        LoopTargets::Nearest => Ok(initial.iter().map(|&x| step * (x / step).round()).collect()),
        LoopTargets::Given(given) => {
            if given.len() != initial.len() {
                return Err(CompensationError::LoopTargetCount { got: given.len(), expected: initial.len() });
            }
            given
                .iter()
                .zip(initial)
                .enumerate()
                .map(|(index, (&t, &x))| {
                    if !t.is_finite() || (t / step - (t / step).round()).abs() > 1e-9 {
                        return Err(CompensationError::LoopTargetNotInLattice { index, target: t, order });
                    }
                    // t + 2πk nearest x.
                    Ok(t + TAU * ((x - t) / TAU).round())
                })
                .collect()
        }
    }
}

/// The vertices a [`compensate`] call leaves out of its equations (one per component, whose
/// angle sum follows from the others'): the lowest referenced vertex of each component.
pub fn gauge_vertices(mesh: &HalfedgeMesh) -> Vec<VertexId> {
    let comps = mesh.components();
    let mut has = vec![false; comps.components.len()];
    let mut out = Vec::new();
    for v in mesh.vertices() {
        if let Some(f) = mesh.vertex_faces(v).next() {
            let c = comps.face_component[f] as usize;
            if !has[c] {
                has[c] = true;
                out.push(v);
            }
        }
    }
    out
}
