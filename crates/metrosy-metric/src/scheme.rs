//! A discrete conformal scheme on an intrinsic triangulation, as the Newton driver sees it: how
//! the factors `u` give edge lengths ([`Model`]), what one pass over the faces gives at one `u`
//! ([`State`]), and how far rounding alone can move the residual there ([`RoundOff`]).
//!
//! [`State::noise`] and [`State::round_off`] are the round-off bound of the crate docs
//! ("Convergence and round-off"), which derive it.

use crate::delaunay::IntrinsicTriangulation;
use crate::delaunay::edge;
use crate::setup::Setup;
use metrosy_mesh::intrinsic::{triangle_angles, triangle_area};

/// How a scheme's factors act on an intrinsic triangulation's edges.
pub(crate) trait Model {
    /// Whether [`Model::face`] returns the terms of a convex energy (then the line search tests
    /// Armijo's condition on it).
    fn has_energy(&self) -> bool;
    /// Length `ℓ_e` and log-length `2 log ℓ_e` of edge `e` at `u` (`NaN` when there is none).
    fn edge(&self, tri: &IntrinsicTriangulation, e: usize, u: &[f64]) -> (f64, f64);
    /// For a valid face with corners `v`, factors `u`, lengths `l` and log-lengths `log_l` (by
    /// halfedge), angles `opposite` (opposite each halfedge) and their cotangents `cot`: the
    /// Hessian weight contributed to the edge of each halfedge, and the face's energy term if
    /// `with_energy` (`NaN` otherwise).
    #[allow(clippy::too_many_arguments)]
    fn face(
        &self,
        v: [usize; 3],
        u: [f64; 3],
        l: [f64; 3],
        log_l: [f64; 3],
        opposite: [f64; 3],
        cot: [f64; 3],
        with_energy: bool,
    ) -> ([f64; 3], f64);
    /// When interior edge `e` is not Delaunay for the scheme at `u`: the coordinate its flip
    /// gives the new diagonal.
    fn flip(&self, tri: &IntrinsicTriangulation, e: usize, u: &[f64]) -> Option<f64>;
}

/// Everything one pass over the faces gives at one `u`.
#[derive(Clone, Debug)]
pub(crate) struct State {
    pub u: Vec<f64>,
    /// Per intrinsic edge.
    pub lengths: Vec<f64>,
    pub angle_sum: Vec<f64>,
    /// Hessian weight per intrinsic edge.
    pub weights: Vec<f64>,
    pub energy: f64,
    /// Σ of the magnitudes of the energy terms: the scale of its rounding error.
    pub energy_scale: f64,
    /// Intrinsic faces that are not triangles.
    pub invalid: Vec<usize>,
    /// Per vertex, the first-order bound `b_i` on the rounding error of its residual (crate
    /// docs); 0 at vertices without a target.
    pub noise: Vec<f64>,
}

/// The round-off bound at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RoundOff {
    /// `max b_i` over the free vertices: what the driver's stall test compares with.
    pub free: f64,
    /// Over every vertex with a target, gauge vertices included (crate docs).
    pub all: f64,
}

/// One pass over the faces of `tri` at `u`, with the energy when the model has one.
pub(crate) fn evaluate<M: Model>(model: &M, tri: &IntrinsicTriangulation, setup: &Setup, u: Vec<f64>) -> State {
    evaluate_with(model, tri, setup, u, model.has_energy())
}

/// [`evaluate`], with the energy only if `with_energy` (and the model has one; `NaN`
/// otherwise): its Lobachevsky terms are half of a pass, and a line search on the residual
/// does not need them.
pub(crate) fn evaluate_with<M: Model>(
    model: &M,
    tri: &IntrinsicTriangulation,
    setup: &Setup,
    u: Vec<f64>,
    with_energy: bool,
) -> State {
    let with_energy = with_energy && model.has_energy();
    let (ne, nv) = (tri.num_edges(), tri.num_vertices());
    let mut lengths = vec![0.0; ne];
    let mut log_lengths = vec![0.0; ne];
    // Relative rounding of each length, in units of ε (δ_e of the crate docs).
    let mut delta = vec![0.0; ne];
    for e in 0..ne {
        let (l, log_l) = model.edge(tri, e, &u);
        let [i, j] = tri.edge_vertices(e);
        lengths[e] = l;
        log_lengths[e] = log_l;
        delta[e] = 4.0 + log_l.abs() + 2.0 * (u[i].abs() + u[j].abs());
    }
    let mut angle_sum = vec![0.0; nv];
    let mut weights = vec![0.0; ne];
    let mut sensitivity = vec![0.0; nv];
    let mut corners = vec![0u32; nv];
    let mut invalid = Vec::new();
    let (mut energy, mut energy_scale) = (0.0, 0.0);
    for f in 0..tri.num_faces() {
        let e = tri.face_halfedges(f).map(edge);
        let l = e.map(|e| lengths[e]);
        let Some(opposite) = triangle_angles(l[0], l[1], l[2]) else {
            invalid.push(f);
            continue;
        };
        let v = tri.face_vertices(f);
        let cot = cotangents(l, opposite);
        for i in 0..3 {
            // The corner at v[i] is opposite halfedge m = i + 1, between halfedges i and i + 2.
            let (m, k) = ((i + 1) % 3, (i + 2) % 3);
            angle_sum[v[i]] += opposite[m];
            corners[v[i]] += 1;
            sensitivity[v[i]] +=
                (cot[i] + cot[k]).abs() * delta[e[m]] + cot[k].abs() * delta[e[i]] + cot[i].abs() * delta[e[k]];
        }
        let (w, en) = model.face(v, v.map(|i| u[i]), l, e.map(|e| log_lengths[e]), opposite, cot, with_energy);
        for i in 0..3 {
            weights[e[i]] += w[i];
        }
        if with_energy {
            energy += en;
            energy_scale += en.abs();
        }
    }
    if with_energy {
        let (e, scale) = setup.target_energy(&u);
        energy += e;
        energy_scale += scale;
    } else {
        energy = f64::NAN;
        energy_scale = f64::NAN;
    }
    let noise = (0..nv)
        .map(|i| {
            let target = setup.target_angle[i];
            if target.is_nan() {
                return 0.0;
            }
            let theta = angle_sum[i];
            f64::EPSILON * (sensitivity[i] + (f64::from(corners[i]) + 3.0) * theta + target.abs())
        })
        .collect();
    State { u, lengths, angle_sum, weights, energy, energy_scale, invalid, noise }
}

/// The cotangents of a valid triangle's angles (opposite its sides `l`), without trigonometry:
/// `cot α_k = (ℓ_i² + ℓ_j² − ℓ_k²) / (4 A)`, with Kahan's area; from the angles' tangents in the
/// rare triangle whose rounded area vanishes although its angles exist.
fn cotangents(l: [f64; 3], opposite: [f64; 3]) -> [f64; 3] {
    let Some(area) = triangle_area(l[0], l[1], l[2]) else {
        return opposite.map(|a| 1.0 / a.tan());
    };
    let sq = l.map(|x| x * x);
    let inv_4a = 0.25 / area;
    [0, 1, 2].map(|k| (sq[(k + 1) % 3] + sq[(k + 2) % 3] - sq[k]) * inv_4a)
}

impl State {
    pub(crate) fn rhs(&self, setup: &Setup) -> Vec<f64> {
        setup.rhs(&self.angle_sum)
    }
    pub(crate) fn max_free_residual(&self, setup: &Setup) -> f64 {
        setup.max_free_residual(&self.angle_sum)
    }
    /// The round-off bound here (crate docs).
    pub(crate) fn round_off(&self, setup: &Setup) -> RoundOff {
        let free = (0..self.noise.len()).filter(|&i| setup.free[i]).fold(0.0, |m: f64, i| m.max(self.noise[i]));
        let mut all = free;
        if !setup.gauges.is_empty() {
            let mut squares = vec![0.0; setup.gauges.iter().map(|g| g.component as usize + 1).max().unwrap_or(0)];
            for (i, &b) in self.noise.iter().enumerate() {
                let c = setup.component[i] as usize;
                if setup.free[i] && c < squares.len() {
                    squares[c] += b * b;
                }
            }
            for g in &setup.gauges {
                all = all.max(self.noise[g.vertex] + squares[g.component as usize].sqrt() + g.defect);
            }
        }
        RoundOff { free, all }
    }
}
