//! Vertex scaling with intrinsic Delaunay flips (Gillespie, Springborn, Crane 2021): Newton on
//! the same convex energy, evaluated on the Delaunay triangulation of the decorated surface at
//! each `u`. Bobenko, Pinkall and Springborn show the energy is then convex and C² on all of
//! `ℝⁿ`, so Newton with a line search converges for every Gauss–Bonnet-valid target.

use super::triangulation::{FlipKind, IntrinsicTriangulation, edge};
use crate::assembly::LaplacianPattern;
use crate::cetm::face_terms;
use crate::error::MetricError;
use crate::metric::{ConeMetric, IterationRecord, Method, Triangulation};
use crate::newton::{Setup, Trial, check_options, norm, sufficient_decrease};
use crate::options::NewtonOptions;
use crate::solver::SpdSolver;
use metrosy_mesh::intrinsic::{self, triangle_angles};
use metrosy_mesh::{EdgeData, HalfedgeMesh, VertexData};
use std::f64::consts::PI;

/// Delaunay test slack (relative): cocircular quads are left alone instead of flipped back and forth.
const DELAUNAY_TOLERANCE: f64 = 1e-12;

/// How far the angle sum of a vertex may move when the metric is carried to the input
/// triangulation (rounding in the developments) before its faces count as folded.
const FOLD_TOLERANCE: f64 = 1e-8;

/// One pass over the intrinsic faces at `u`.
struct Evaluation {
    u: Vec<f64>,
    angle_sum: Vec<f64>,
    /// Per intrinsic edge.
    weights: Vec<f64>,
    energy: f64,
    energy_scale: f64,
    /// Intrinsic faces that are not triangles (never after a successful Delaunay pass).
    invalid: usize,
}

impl Evaluation {
    fn rhs(&self, setup: &Setup) -> Vec<f64> {
        setup.rhs(&self.angle_sum)
    }
    fn max_free_residual(&self, setup: &Setup) -> f64 {
        setup.max_free_residual(&self.angle_sum)
    }
    fn trial(&self, setup: &Setup) -> Trial {
        Trial { energy: self.energy, energy_scale: self.energy_scale, residual_norm: norm(&self.rhs(setup)) }
    }
}

fn evaluate_intrinsic(tri: &IntrinsicTriangulation, setup: &Setup, u: Vec<f64>) -> Evaluation {
    let mut angle_sum = vec![0.0; tri.num_vertices()];
    let mut weights = vec![0.0; tri.num_edges()];
    let (mut energy, mut energy_scale, mut invalid) = (0.0, 0.0, 0);
    for f in 0..tri.num_faces() {
        let hs = tri.face_halfedges(f);
        let log_l = hs.map(|h| tri.scaled_log_length(edge(h), &u));
        let l = log_l.map(|x| (0.5 * x).exp());
        let Some(opposite) = triangle_angles(l[0], l[1], l[2]) else {
            invalid += 1;
            continue;
        };
        let v = tri.face_vertices(f);
        for i in 0..3 {
            angle_sum[v[i]] += opposite[(i + 1) % 3];
        }
        let (w, en) = face_terms(l, log_l, opposite, true);
        for i in 0..3 {
            weights[edge(hs[i])] += w[i];
        }
        energy += en;
        energy_scale += en.abs();
    }
    let (e, scale) = setup.target_energy(&u);
    energy += e;
    energy_scale += scale;
    Evaluation { u, angle_sum, weights, energy, energy_scale, invalid }
}

/// Energy and gradient `∂E/∂u = Θ̂ − Θ` at `u` on `tri` as it is.
#[cfg(test)]
pub(crate) fn evaluate_for_tests(tri: &IntrinsicTriangulation, setup: &Setup, u: Vec<f64>) -> (f64, Vec<f64>) {
    let e = evaluate_intrinsic(tri, setup, u);
    let grad = e.angle_sum.iter().zip(&setup.target_angle).map(|(s, t)| if t.is_nan() { 0.0 } else { t - s }).collect();
    (e.energy, grad)
}

/// The Hessian on the current connectivity, re-analysed only after flips. (A pattern holding every
/// vertex pair seen, which would spare re-analyses, was tried: on a 1M-face torus its extra fill
/// cost more time and memory than the analyses it saved.)
struct Hessian {
    flips: usize,
    pattern: LaplacianPattern,
    solver: SpdSolver,
}

impl Hessian {
    fn new(tri: &IntrinsicTriangulation, setup: &Setup) -> Result<Self, MetricError> {
        let edges: Vec<[usize; 2]> = (0..tri.num_edges()).map(|e| tri.edge_vertices(e)).collect();
        let pattern = LaplacianPattern::from_edges(tri.num_vertices(), &edges);
        let solver = SpdSolver::new(pattern.matrix().symbolic(), &setup.pinned)?;
        Ok(Self { flips: tri.flips(), pattern, solver })
    }
    fn step(
        this: &mut Option<Self>,
        tri: &IntrinsicTriangulation,
        state: &Evaluation,
        setup: &Setup,
    ) -> Result<Vec<f64>, MetricError> {
        if this.as_ref().is_none_or(|h| h.flips != tri.flips()) {
            // The old factor goes first: two factors of a large mesh need not coexist.
            *this = None;
            *this = Some(Self::new(tri, setup)?);
        }
        let h = this.as_mut().expect("just built");
        h.pattern.fill_slice(&state.weights);
        h.solver.factorize_values(h.pattern.values())?;
        Ok(h.solver.solve(&state.rhs(setup))?)
    }
}

/// Flips to the Delaunay triangulation at `u` (of the decorated surface: Ptolemy flips).
fn delaunay(tri: &mut IntrinsicTriangulation, u: &[f64]) -> Result<(), MetricError> {
    delaunay_with(tri, u, FlipKind::Ptolemy)
}

fn delaunay_with(tri: &mut IntrinsicTriangulation, u: &[f64], kind: FlipKind) -> Result<(), MetricError> {
    // Each flip strictly lowers a bounded quantity in exact arithmetic; the cap only guards
    // against rounding cycles.
    let cap = 100 * tri.num_edges() + 1000;
    tri.make_delaunay(u, kind, DELAUNAY_TOLERANCE, cap).map(|_| ()).ok_or(MetricError::FlipLimit { flips: cap })
}

/// The metric found on the intrinsic triangulation, carried back to the input: each input edge
/// gets its chord's length and each input corner the signed angle between its two chords. Where
/// every chord triangle is a positive triangle these are its angles and the lengths alone carry
/// the metric; where one folds (a long, bent input face), the signed angles still add up to the
/// cone angles and give the connection ([`ConeMetric::corner_angles`]).
fn carry_back(
    mesh: &HalfedgeMesh,
    setup: &Setup,
    tri: IntrinsicTriangulation,
    state: Evaluation,
    iterations: usize,
    history: Vec<IterationRecord>,
) -> Result<ConeMetric, MetricError> {
    let ends = tri.correspondence.chord_ends(&tri, &state.u);
    let Some((theta, total)) = tri.angle_coordinates(&state.u) else {
        // Not after an accepted step (every intrinsic triangle was valid there).
        let residual = state.max_free_residual(setup);
        return Err(MetricError::DegenerateTriangles { faces: Vec::new(), residual, iterations });
    };
    let lengths = EdgeData::from_vec(ends.iter().map(|c| c.0).collect());
    let mut corner_angles = mesh.halfedge_data(0.0);
    let mut folded = Vec::new();
    for f in mesh.faces() {
        let hs = mesh.face_halfedges(f);
        let mut fold = false;
        for h in hs {
            let a = mesh.tail(h).index();
            let prev = mesh.prev(h);
            // Chords leaving a: along h (a is its tail), and along prev (a is its head).
            let out = ends[mesh.edge(h).index()].1[usize::from(mesh.edge_halfedge(mesh.edge(h)) != h)];
            let back = ends[mesh.edge(prev).index()].1[usize::from(mesh.edge_halfedge(mesh.edge(prev)) == prev)];
            let mut between = theta[back.wedge as usize] - theta[out.wedge as usize];
            if mesh.is_interior_vertex(mesh.tail(h)) {
                between = between.rem_euclid(total[a]);
            }
            let angle = between + back.angle - out.angle;
            fold |= !(angle > 0.0 && angle < PI);
            corner_angles[h] = angle;
        }
        let l = hs.map(|h| lengths[mesh.edge(h)]);
        if fold || triangle_angles(l[0], l[1], l[2]).is_none() {
            folded.push(f);
        }
    }
    let sums = intrinsic::angle_sums(mesh, &corner_angles);
    let off: VertexData<bool> = mesh
        .vertices()
        .map(|v| {
            mesh.is_referenced(v)
                && (sums[v] - state.angle_sum[v.index()]).abs().partial_cmp(&FOLD_TOLERANCE)
                    != Some(std::cmp::Ordering::Less)
        })
        .collect();
    if off.as_slice().contains(&true) {
        let faces = mesh.faces().filter(|&f| mesh.face_vertices(f).iter().any(|&v| off[v])).collect();
        return Err(MetricError::InvertedInputFaces {
            faces,
            flips: tri.flips(),
            residual: state.max_free_residual(setup),
        });
    }
    let curvature = intrinsic::curvatures(mesh, &corner_angles);
    let max_residual = setup
        .target_angle
        .iter()
        .zip(sums.as_slice())
        .filter(|(t, _)| !t.is_nan())
        .fold(0.0, |m: f64, (t, s)| m.max((t - s).abs()));
    Ok(ConeMetric {
        lengths,
        u: VertexData::from_vec(state.u),
        curvature,
        max_residual,
        iterations,
        history,
        method: Method::VertexScaling,
        triangulation: Triangulation::IntrinsicDelaunay { flips: tri.flips() },
        intrinsic: Some(Box::new(tri)),
        invalid_faces: Vec::new(),
        corner_angles: (!folded.is_empty()).then_some(corner_angles),
        folded_faces: folded,
    })
}

/// Damped Newton from `u = 0` with the triangulation kept Delaunay at every trial `u`.
pub(crate) fn vertex_scaling_with_flips(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    setup: &Setup,
    options: &NewtonOptions,
    progress: &mut dyn FnMut(&IterationRecord),
) -> Result<ConeMetric, MetricError> {
    check_options(options)?;
    let ls = options.line_search;
    let mut tri = IntrinsicTriangulation::new(mesh, lengths);
    let u0 = vec![0.0; mesh.num_vertices()];
    // Start from the input metric's own intrinsic Delaunay triangulation (Euclidean flips keep
    // the metric); only there do its lengths define the decorated surface of the input
    // (Bobenko, Pinkall, Springborn 2015), which Ptolemy flips then keep.
    delaunay_with(&mut tri, &u0, FlipKind::Euclidean)?;
    let mut state = evaluate_intrinsic(&tri, setup, u0);
    let mut hessian = None;
    let mut residual = state.max_free_residual(setup);
    let first = IterationRecord { iteration: 0, max_residual: residual, energy: state.energy, step: 0.0 };
    progress(&first);
    let mut history = vec![first];
    let mut iteration = 0;
    while residual > options.tolerance {
        if iteration == options.max_iterations {
            delaunay(&mut tri, &state.u)?;
            let metric = carry_back(mesh, setup, tri, state, iteration, history)?;
            return Err(MetricError::NotConverged { iterations: iteration, residual, metric: Box::new(metric) });
        }
        iteration += 1;
        let delta = Hessian::step(&mut hessian, &tri, &state, setup)?;
        let r = state.rhs(setup);
        let slope = -r.iter().zip(&delta).map(|(a, b)| a * b).sum::<f64>();
        let before = state.trial(setup);
        let mut t = 1.0;
        let mut accepted = None;
        for _ in 0..=ls.max_backtracks {
            let u: Vec<f64> = state.u.iter().zip(&delta).map(|(u, d)| u + t * d).collect();
            // A step so long that lengths overflow, or whose flips hit the cap, is rejected like
            // one that decreases too little; the next trial flips from wherever this one left.
            if !u.iter().all(|x| x.is_finite()) || delaunay(&mut tri, &u).is_err() {
                t *= ls.shrink;
                continue;
            }
            let trial = evaluate_intrinsic(&tri, setup, u);
            if trial.invalid == 0 && sufficient_decrease(&ls, t, slope, true, &before, &trial.trial(setup)) {
                accepted = Some(trial);
                break;
            }
            t *= ls.shrink;
        }
        let Some(next) = accepted else {
            delaunay(&mut tri, &state.u)?;
            let metric = carry_back(mesh, setup, tri, state, iteration - 1, history)?;
            return Err(MetricError::NotConverged { iterations: iteration - 1, residual, metric: Box::new(metric) });
        };
        state = next;
        residual = state.max_free_residual(setup);
        let record = IterationRecord { iteration, max_residual: residual, energy: state.energy, step: t };
        progress(&record);
        history.push(record);
    }
    carry_back(mesh, setup, tri, state, iteration, history)
}
