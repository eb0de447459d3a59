//! The Newton driver shared by vertex scaling and Ricci flow: unknowns and gauge, one pass over
//! the faces per evaluation, a fixed-pattern Hessian with one symbolic factorization, and a
//! line search that keeps every triangle valid.

use crate::assembly::LaplacianPattern;
use crate::error::MetricError;
use crate::metric::{ConeMetric, IterationRecord, Method, Triangulation};
use crate::options::NewtonOptions;
use crate::solver::SpdSolver;
use crate::spec::ConeSpec;
use metrosy_mesh::intrinsic::triangle_angles;
use metrosy_mesh::{EdgeData, FaceId, HalfedgeMesh, VertexData, VertexId};
use std::f64::consts::{PI, TAU};

/// Which vertices carry unknowns and what they aim at.
#[derive(Clone, Debug)]
pub(crate) struct Setup {
    /// Target angle sum `Θ̂`, `NaN` at vertices without a target (fixed boundary, unreferenced).
    pub target_angle: Vec<f64>,
    /// Vertices with `u` held at 0: fixed boundary, unreferenced, and one gauge vertex per
    /// component whose scale is otherwise free.
    pub pinned: Vec<usize>,
    /// Whether `u_v` is an unknown.
    pub free: Vec<bool>,
}

impl Setup {
    pub fn new(mesh: &HalfedgeMesh, spec: &ConeSpec) -> Self {
        let n = mesh.num_vertices();
        let target_angle: Vec<f64> = mesh.vertices().map(|v| spec.target_angle(mesh, v).unwrap_or(f64::NAN)).collect();
        let comps = mesh.components();
        let nc = comps.components.len();
        let component = |v: VertexId| mesh.vertex_faces(v).next().map(|f| comps.face_component[f] as usize);
        // A component needs a gauge vertex unless some of its vertices is held by the boundary.
        let mut held = vec![false; nc];
        let mut gauge = vec![usize::MAX; nc];
        for v in mesh.vertices() {
            if let Some(c) = component(v) {
                if target_angle[v.index()].is_nan() {
                    held[c] = true;
                } else if gauge[c] == usize::MAX {
                    gauge[c] = v.index();
                }
            }
        }
        let mut free: Vec<bool> = target_angle.iter().map(|t| !t.is_nan()).collect();
        for c in 0..nc {
            if !held[c] && gauge[c] != usize::MAX {
                free[gauge[c]] = false;
            }
        }
        let pinned = (0..n).filter(|&i| !free[i]).collect();
        Self { target_angle, pinned, free }
    }
}

/// A conformal scheme: how `u` changes lengths, and what each face contributes.
pub(crate) trait Scheme {
    const METHOD: Method;
    /// Whether [`Scheme::face`] returns a convex energy's face terms.
    const HAS_ENERGY: bool;
    /// Lengths at `u`.
    fn lengths(&self, mesh: &HalfedgeMesh, u: &[f64], out: &mut EdgeData<f64>);
    /// For a valid face with corners `v`, factors `u`, lengths `l` (by halfedge) and angles
    /// `opposite` (opposite each halfedge): the Hessian weight contributed to the edge of each
    /// halfedge, and the face's energy term.
    fn face(&self, v: [usize; 3], u: [f64; 3], l: [f64; 3], opposite: [f64; 3]) -> ([f64; 3], f64);
}

/// Everything one pass over the faces gives at one `u`.
#[derive(Clone, Debug)]
pub(crate) struct State {
    pub u: Vec<f64>,
    pub lengths: EdgeData<f64>,
    pub angle_sum: Vec<f64>,
    pub weights: EdgeData<f64>,
    pub energy: f64,
    /// Σ of the magnitudes of the energy terms: the scale of its rounding error.
    pub energy_scale: f64,
    pub invalid: Vec<FaceId>,
}

pub(crate) fn evaluate<S: Scheme>(scheme: &S, mesh: &HalfedgeMesh, setup: &Setup, u: Vec<f64>) -> State {
    let mut lengths = mesh.edge_data(0.0);
    scheme.lengths(mesh, &u, &mut lengths);
    let mut angle_sum = vec![0.0; mesh.num_vertices()];
    let mut weights = mesh.edge_data(0.0);
    let mut invalid = Vec::new();
    let (mut energy, mut energy_scale) = (0.0, 0.0);
    for f in mesh.faces() {
        let e = mesh.face_edges(f);
        let l = e.map(|e| lengths[e]);
        let Some(opposite) = triangle_angles(l[0], l[1], l[2]) else {
            invalid.push(f);
            continue;
        };
        let v = mesh.face_vertices(f).map(|v| v.index());
        // The corner at v[i] is opposite halfedge i + 1.
        for i in 0..3 {
            angle_sum[v[i]] += opposite[(i + 1) % 3];
        }
        let (w, en) = scheme.face(v, v.map(|i| u[i]), l, opposite);
        for i in 0..3 {
            weights[e[i]] += w[i];
        }
        energy += en;
        energy_scale += en.abs();
    }
    let (e, scale) = setup.target_energy(&u);
    energy += e;
    energy_scale += scale;
    State { u, lengths, angle_sum, weights, energy, energy_scale, invalid }
}

impl State {
    pub fn rhs(&self, setup: &Setup) -> Vec<f64> {
        setup.rhs(&self.angle_sum)
    }
    pub fn max_free_residual(&self, setup: &Setup) -> f64 {
        setup.max_free_residual(&self.angle_sum)
    }
}

impl Setup {
    /// `r_i = K̂_i − K_i = Θ_i − Θ̂_i` at the free vertices (0 elsewhere): the Newton right-hand side.
    pub fn rhs(&self, angle_sum: &[f64]) -> Vec<f64> {
        (0..angle_sum.len()).map(|i| if self.free[i] { angle_sum[i] - self.target_angle[i] } else { 0.0 }).collect()
    }
    pub fn max_free_residual(&self, angle_sum: &[f64]) -> f64 {
        self.rhs(angle_sum).iter().fold(0.0, |m, r| m.max(r.abs()))
    }
    /// The energy's linear term `Σ Θ̂_i u_i` over targeted vertices, and the sum of its magnitudes.
    pub fn target_energy(&self, u: &[f64]) -> (f64, f64) {
        let (mut energy, mut scale) = (0.0, 0.0);
        for (t, x) in self.target_angle.iter().zip(u) {
            if !t.is_nan() {
                energy += t * x;
                scale += (t * x).abs();
            }
        }
        (energy, scale)
    }
}

/// What the line search compares before and after a trial step.
pub(crate) struct Trial {
    pub energy: f64,
    /// Σ of the magnitudes of the energy terms: the scale of its rounding error.
    pub energy_scale: f64,
    pub residual_norm: f64,
}

/// Armijo's test for step `t` along a direction of slope `∇E·δ = slope`: on the energy while
/// its decrease is above its rounding error; below that (close to the solution), or without an
/// energy, on the residual norm.
pub(crate) fn sufficient_decrease(
    ls: &crate::options::LineSearch,
    t: f64,
    slope: f64,
    has_energy: bool,
    before: &Trial,
    after: &Trial,
) -> bool {
    let armijo = ls.sufficient_decrease * t * slope;
    if has_energy && -armijo > 1e3 * f64::EPSILON * (before.energy_scale + after.energy_scale) {
        after.energy <= before.energy + armijo
    } else {
        after.residual_norm <= (1.0 - ls.sufficient_decrease * t) * before.residual_norm
    }
}

/// The metric at `state`: curvature, residual over every targeted vertex.
pub(crate) fn finish(
    mesh: &HalfedgeMesh,
    setup: &Setup,
    state: State,
    iterations: usize,
    history: Vec<IterationRecord>,
    method: Method,
) -> ConeMetric {
    let mut curvature = mesh.vertex_data(0.0);
    for v in mesh.vertices() {
        if mesh.is_referenced(v) {
            let total = if mesh.is_boundary_vertex(v) { PI } else { TAU };
            curvature[v] = total - state.angle_sum[v.index()];
        }
    }
    for &f in &state.invalid {
        for v in mesh.face_vertices(f) {
            curvature[v] = f64::NAN;
        }
    }
    let max_residual = if state.invalid.is_empty() {
        setup
            .target_angle
            .iter()
            .zip(&state.angle_sum)
            .filter(|(t, _)| !t.is_nan())
            .fold(0.0, |m: f64, (t, s)| m.max((t - s).abs()))
    } else {
        f64::INFINITY
    };
    ConeMetric {
        lengths: state.lengths,
        u: VertexData::from_vec(state.u),
        curvature,
        max_residual,
        iterations,
        history,
        method,
        triangulation: Triangulation::Input,
        intrinsic: None,
        invalid_faces: state.invalid,
        corner_angles: None,
        folded_faces: Vec::new(),
    }
}

/// The fixed-pattern Hessian and its solver, built once per mesh and spec.
pub(crate) struct Hessian {
    pattern: LaplacianPattern,
    solver: SpdSolver,
}

impl Hessian {
    pub fn new(mesh: &HalfedgeMesh, setup: &Setup) -> Result<Self, MetricError> {
        let pattern = LaplacianPattern::new(mesh);
        let solver = SpdSolver::new(pattern.matrix().symbolic(), &setup.pinned)?;
        Ok(Self { pattern, solver })
    }
    /// The Newton step `δ` with `H(u) δ = K̂ − K(u)`, `δ = 0` at pinned vertices.
    pub fn step(&mut self, state: &State, setup: &Setup) -> Result<Vec<f64>, MetricError> {
        self.pattern.fill(&state.weights);
        self.solver.factorize_values(self.pattern.values())?;
        Ok(self.solver.solve(&state.rhs(setup))?)
    }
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

/// Damped Newton from `u = 0` until `max |K̂ − K| ≤ tolerance` at the free vertices.
pub(crate) fn newton<S: Scheme>(
    scheme: &S,
    mesh: &HalfedgeMesh,
    setup: &Setup,
    options: &NewtonOptions,
    progress: &mut dyn FnMut(&IterationRecord),
) -> Result<ConeMetric, MetricError> {
    check_options(options)?;
    let ls = options.line_search;
    let mut hessian = Hessian::new(mesh, setup)?;
    let mut state = evaluate(scheme, mesh, setup, vec![0.0; mesh.num_vertices()]);
    let energy_of = |s: &State| if S::HAS_ENERGY { s.energy } else { f64::NAN };
    let mut residual = state.max_free_residual(setup);
    let first = IterationRecord { iteration: 0, max_residual: residual, energy: energy_of(&state), step: 0.0 };
    progress(&first);
    let mut history = vec![first];
    let mut iteration = 0;
    let mut blocked = 0;
    while residual > options.tolerance {
        if iteration == options.max_iterations {
            let metric = finish(mesh, setup, state, iteration, history, S::METHOD);
            return Err(MetricError::NotConverged { iterations: iteration, residual, metric: Box::new(metric) });
        }
        iteration += 1;
        let delta = hessian.step(&state, setup)?;
        let r = state.rhs(setup);
        // ∇E·δ = −(K̂ − K)·δ = −δᵀHδ.
        let slope = -r.iter().zip(&delta).map(|(a, b)| a * b).sum::<f64>();
        let r_norm = norm(&r);
        let mut t = 1.0;
        let mut accepted = None;
        // Faces invalid at the shortest step the triangle inequality rejected, and whether the
        // last rejection was theirs.
        let mut blocking = Vec::new();
        let mut last_invalid = false;
        for _ in 0..=ls.max_backtracks {
            let u: Vec<f64> = state.u.iter().zip(&delta).map(|(u, d)| u + t * d).collect();
            let trial = evaluate(scheme, mesh, setup, u);
            if !trial.invalid.is_empty() {
                last_invalid = true;
                blocking = trial.invalid;
                t *= ls.shrink;
                continue;
            }
            let before = Trial { energy: state.energy, energy_scale: state.energy_scale, residual_norm: r_norm };
            let after = Trial {
                energy: trial.energy,
                energy_scale: trial.energy_scale,
                residual_norm: norm(&trial.rhs(setup)),
            };
            if sufficient_decrease(&ls, t, slope, S::HAS_ENERGY, &before, &after) {
                accepted = Some(trial);
                break;
            }
            last_invalid = false;
            t *= ls.shrink;
        }
        let Some(next) = accepted else {
            if last_invalid {
                return Err(MetricError::DegenerateTriangles { faces: blocking, residual, iterations: iteration - 1 });
            }
            let metric = finish(mesh, setup, state, iteration - 1, history, S::METHOD);
            return Err(MetricError::NotConverged { iterations: iteration - 1, residual, metric: Box::new(metric) });
        };
        blocked = if !blocking.is_empty() && t < ls.blocked_step { blocked + 1 } else { 0 };
        if blocked >= ls.blocked_iterations.max(1) {
            let residual = next.max_free_residual(setup);
            return Err(MetricError::DegenerateTriangles { faces: blocking, residual, iterations: iteration });
        }
        state = next;
        residual = state.max_free_residual(setup);
        let record = IterationRecord { iteration, max_residual: residual, energy: energy_of(&state), step: t };
        progress(&record);
        history.push(record);
    }
    Ok(finish(mesh, setup, state, iteration, history, S::METHOD))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::assembly::LaplacianPattern;
    use crate::spec::Boundary;
    use metrosy_mesh::{SurfaceMesh, intrinsic, shapes};

    /// A closed mesh with its own curvature as the (valid) target.
    pub fn closed_setup(mesh: &SurfaceMesh) -> (ConeSpec, Setup) {
        let angles = intrinsic::corner_angles(mesh, &mesh.edge_lengths()).unwrap();
        let k = intrinsic::curvatures(mesh, &angles);
        let spec = ConeSpec::new(mesh, k, Boundary::FixedLengths).unwrap();
        let setup = Setup::new(mesh, &spec);
        (spec, setup)
    }

    /// Central differences of `K(u)` along `dir` against `H(u) dir`; returns the max error
    /// relative to the size of `H dir`.
    pub fn hessian_error<S: Scheme>(scheme: &S, mesh: &SurfaceMesh, setup: &Setup, u: &[f64], dir: &[f64]) -> f64 {
        let h = 1e-6;
        let at = |s: f64| {
            let v: Vec<f64> = u.iter().zip(dir).map(|(a, b)| a + s * b).collect();
            evaluate(scheme, mesh, setup, v)
        };
        let (plus, minus, mid) = (at(h), at(-h), at(0.0));
        assert!(mid.invalid.is_empty() && plus.invalid.is_empty() && minus.invalid.is_empty());
        let mut pattern = LaplacianPattern::new(mesh);
        pattern.fill(&mid.weights);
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

    pub fn pseudo_random(n: usize, seed: u64, amplitude: f64) -> Vec<f64> {
        let mut s = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (0..n)
            .map(|_| {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                amplitude * (((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0)
            })
            .collect()
    }

    #[test]
    fn gauge_is_one_vertex_per_closed_component() {
        let mesh = shapes::torus(3.0, 1.0, 12, 8);
        let (_, setup) = closed_setup(&mesh);
        assert_eq!(setup.pinned, vec![0]);
    }
}
