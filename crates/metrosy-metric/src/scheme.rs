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
use metrosy_sparse::Par;
use rayon::prelude::*;

/// One valid face at the current factors, by halfedge of the face: what a [`Model`] reads.
pub(crate) struct FaceState {
    /// The corners' vertices.
    pub(crate) v: [usize; 3],
    /// The corners' factors.
    pub(crate) u: [f64; 3],
    /// The lengths.
    pub(crate) l: [f64; 3],
    /// The log-lengths `2 log ℓ`.
    pub(crate) log_l: [f64; 3],
    /// The angles opposite each halfedge.
    pub(crate) opposite: [f64; 3],
    /// Their cotangents.
    pub(crate) cot: [f64; 3],
}

/// How a scheme's factors act on an intrinsic triangulation's edges.
pub(crate) trait Model: Sync {
    /// Whether [`Model::face`] returns the terms of a convex energy (then the line search tests
    /// Armijo's condition on it).
    fn has_energy(&self) -> bool;
    /// Length `ℓ_e` and log-length `2 log ℓ_e` of edge `e` at `u` (`NaN` when there is none).
    fn edge(&self, tri: &IntrinsicTriangulation, e: usize, u: &[f64]) -> (f64, f64);
    /// For a valid face (its state, [`FaceState`]): the Hessian weight contributed to the edge of
    /// each halfedge, and the face's energy term if `with_energy` (`NaN` otherwise).
    fn face(&self, face: &FaceState, with_energy: bool) -> ([f64; 3], f64);
    /// When interior edge `e` is not Delaunay for the scheme at `u`: the coordinate its flip
    /// gives the new diagonal.
    fn flip(&self, tri: &IntrinsicTriangulation, e: usize, u: &[f64]) -> Option<f64>;
    /// Flips `tri` until no edge is flipped by [`Model::flip`] at `u` (at most `max_flips`;
    /// `None` at the limit).
    fn make_delaunay(&self, tri: &mut IntrinsicTriangulation, u: &[f64], max_flips: usize) -> Option<usize> {
        tri.flip_while(max_flips, |tri, e| self.flip(tri, e, u))
    }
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
    evaluate_with(model, tri, setup, u, model.has_energy(), Par::Seq)
}

/// Faces computed per parallel block: their terms are held until summed, so the block bounds
/// the memory a parallel pass adds (about 1 MB).
const BLOCK: usize = 1 << 14;

/// What one face adds to the sums of a pass.
#[derive(Clone, Copy, Debug)]
struct FaceTerms {
    /// Angles opposite the face's halfedges.
    opposite: [f64; 3],
    /// Per corner (at `face_vertices[i]`), its term of the round-off sensitivity.
    sensitivity: [f64; 3],
    /// Hessian weight per halfedge.
    weights: [f64; 3],
    energy: f64,
}

/// [`evaluate`], with the energy only if `with_energy` (and the model has one; `NaN`
/// otherwise): its Lobachevsky terms are half of a pass, and a line search on the residual
/// does not need them. With `par` the edges and faces are computed on the current rayon pool;
/// the faces' terms are summed in face order either way, so the state does not depend on it.
pub(crate) fn evaluate_with<M: Model>(
    model: &M,
    tri: &IntrinsicTriangulation,
    setup: &Setup,
    u: Vec<f64>,
    with_energy: bool,
    par: Par,
) -> State {
    let with_energy = with_energy && model.has_energy();
    let parallel = !matches!(par, Par::Seq);
    let (ne, nv) = (tri.num_edges(), tri.num_vertices());
    let mut lengths = vec![0.0; ne];
    let mut log_lengths = vec![0.0; ne];
    // Relative rounding of each length, in units of ε (δ_e of the crate docs).
    let mut delta = vec![0.0; ne];
    let edge_terms = |e: usize, (l, log_l, d): (&mut f64, &mut f64, &mut f64)| {
        let (length, log_length) = model.edge(tri, e, &u);
        let [i, j] = tri.edge_vertices(e);
        *l = length;
        *log_l = log_length;
        *d = 4.0 + log_length.abs() + 2.0 * (u[i].abs() + u[j].abs());
    };
    if parallel {
        lengths
            .par_iter_mut()
            .zip(log_lengths.par_iter_mut())
            .zip(delta.par_iter_mut())
            .enumerate()
            .with_min_len(1024)
            .for_each(|(e, ((l, log_l), d))| edge_terms(e, (l, log_l, d)));
    } else {
        for (e, ((l, log_l), d)) in lengths.iter_mut().zip(&mut log_lengths).zip(&mut delta).enumerate() {
            edge_terms(e, (l, log_l, d));
        }
    }
    let terms = |f: usize| -> Option<FaceTerms> {
        let e = tri.face_halfedges(f).map(edge);
        let l = e.map(|e| lengths[e]);
        let opposite = triangle_angles(l[0], l[1], l[2])?;
        let v = tri.face_vertices(f);
        let cot = cotangents(l, opposite);
        let sensitivity = [0, 1, 2].map(|i| {
            // The corner at v[i] is opposite halfedge m = i + 1, between halfedges i and i + 2.
            let (m, k) = ((i + 1) % 3, (i + 2) % 3);
            (cot[i] + cot[k]).abs() * delta[e[m]] + cot[k].abs() * delta[e[i]] + cot[i].abs() * delta[e[k]]
        });
        let state = FaceState { v, u: v.map(|i| u[i]), l, log_l: e.map(|e| log_lengths[e]), opposite, cot };
        let (weights, energy) = model.face(&state, with_energy);
        Some(FaceTerms { opposite, sensitivity, weights, energy })
    };
    let mut angle_sum = vec![0.0; nv];
    let mut weights = vec![0.0; ne];
    let mut sensitivity = vec![0.0; nv];
    let mut corners = vec![0u32; nv];
    let mut invalid = Vec::new();
    let (mut energy, mut energy_scale) = (0.0, 0.0);
    let mut add = |f: usize, t: Option<FaceTerms>| {
        let Some(t) = t else {
            invalid.push(f);
            return;
        };
        let e = tri.face_halfedges(f).map(edge);
        let v = tri.face_vertices(f);
        for i in 0..3 {
            angle_sum[v[i]] += t.opposite[(i + 1) % 3];
            corners[v[i]] += 1;
            sensitivity[v[i]] += t.sensitivity[i];
        }
        for i in 0..3 {
            weights[e[i]] += t.weights[i];
        }
        if with_energy {
            energy += t.energy;
            energy_scale += t.energy.abs();
        }
    };
    let nf = tri.num_faces();
    if parallel {
        let mut block = Vec::with_capacity(BLOCK.min(nf));
        for start in (0..nf).step_by(BLOCK) {
            let end = (start + BLOCK).min(nf);
            (start..end).into_par_iter().with_min_len(512).map(terms).collect_into_vec(&mut block);
            for (f, t) in (start..end).zip(block.drain(..)) {
                add(f, t);
            }
        }
    } else {
        for f in 0..nf {
            add(f, terms(f));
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cetm::VertexScaling;
    use crate::newton::tests::{closed_setup, pseudo_random};
    use metrosy_mesh::shapes;

    /// A pass on the rayon pool is the sequential pass, bit for bit, across several blocks.
    #[test]
    fn a_parallel_pass_is_the_sequential_one() {
        let mesh = shapes::icosphere(5);
        assert!(mesh.num_faces() > BLOCK);
        let tri = IntrinsicTriangulation::new(&mesh, &mesh.edge_lengths());
        let (_, setup) = closed_setup(&mesh);
        let u = pseudo_random(mesh.num_vertices(), 5, 0.3);
        let model = VertexScaling { energy: true };
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let parallel = pool.install(|| evaluate_with(&model, &tri, &setup, u.clone(), true, Par::rayon(0)));
        let sequential = evaluate_with(&model, &tri, &setup, u, true, Par::Seq);
        assert_eq!(parallel.angle_sum, sequential.angle_sum);
        assert_eq!(parallel.weights, sequential.weights);
        assert_eq!(parallel.noise, sequential.noise);
        assert_eq!(parallel.energy.to_bits(), sequential.energy.to_bits());
        assert!(parallel.invalid.is_empty() && sequential.energy.is_finite());
    }
}
