//! The compensated metric pulled toward the input's own edge lengths (the metric optimization of
//! Capouellez & Zorin 2023, "Metric optimization in Penner coordinates", with the squared
//! log-length distance as its energy): among the flat metrics with the same cones and loop
//! rotations, the one nearest in `Σ_e (λ_e − a_e)²` to the aim `a = (1 − w) λ_c + w λ_in`, the
//! blend of the compensated start `λ_c` and the input's lengths `λ_in`, for the largest weight
//! `w` whose metric keeps the corners within a budget ([`corner_distortion`]).
//!
//! Why: a conformal cone metric keeps the lattice's angles but not its sizes — around a cone of
//! negative curvature its scale falls like `|z|^{−k/N}`, so the quads there are larger on the
//! surface than elsewhere (botijo at 5000 quads: edges up to 2.5 × the median next to its
//! saddles' cones). Moving toward the input's lengths trades some of the angles for uniform
//! sizes; the budget says how much.
//!
//! The weight rises in levels (`w = w_max · i / levels`); at each level a few rounds of
//! sequential quadratic programming: the aim's displacement projected on the constraints'
//! tangent space, `δ = d − Jᵀ (J Jᵀ)⁻¹ J d` with `d = a − λ` (the least-norm solver's
//! factorization), then the constraints solved again from `λ + δ` by the least-norm Newton steps
//! (with flips), the step halved while that fails or the distance does not fall. After each
//! level the metric's corner distortion is measured on the input faces; a level beyond the
//! budget that made it worse is undone and ends the pull (one that lowers a distortion already
//! beyond the budget — a compensation of handle loops far off the lattice can cost more than
//! the budget by itself — is kept). The aim's two ends live on the same triangulation and are
//! flipped with it by Ptolemy's relation, so they stay Penner coordinates of the same decorated
//! surfaces. A level that cannot move ends the pull and keeps the last solved metric: the pull
//! never makes the compensation fail.

use super::error::CompensationError;
use super::flips::{Problem, State, make_delaunay};
use super::system::System;
use metrosy_mesh::{EdgeData, HalfedgeMesh};
use metrosy_metric::IntrinsicTriangulation;

/// How far [`super::compensate_with_flips_toward`] pulls the metric toward the input's lengths.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct Pull {
    /// The largest weight `w` of the aim `(1 − w) λ_c + w λ_in`: 0 the compensated metric, 1 the
    /// input's lengths.
    pub max_weight: f64,
    /// Levels of the weight: `max_weight · i / levels` for `i = 1, …, levels`.
    pub levels: usize,
    /// Rounds (projected steps) per level at most.
    pub rounds_per_level: usize,
    /// A level whose metric's mean corner distortion ([`corner_distortion`], degrees) exceeds
    /// this, and the distortion before it, is undone and ends the pull.
    pub max_corner_distortion: f64,
    /// A level ends when a round moves no log length by more than this.
    pub tolerance: f64,
    /// Halvings of a round's step before the level ends.
    pub max_halvings: usize,
}

impl Pull {
    /// Up to weight 1 in 4 levels of one round, corner distortion at most 7°, tolerance
    /// 1e-3, 3 halvings. The budget was chosen by measurement on amphora, fertility_9k and
    /// botijo at 5000 quads (their corners then stay below QuadriFlow's; docs/REMESH.md), one
    /// round per level because a second moved the distance to the aim by under 3 %.
    pub const DEFAULT: Self = Self {
        max_weight: 1.0,
        levels: 4,
        rounds_per_level: 1,
        max_corner_distortion: 7.0,
        tolerance: 1e-3,
        max_halvings: 3,
    };
    /// Sets [`Pull::max_weight`].
    pub fn with_max_weight(mut self, weight: f64) -> Self {
        self.max_weight = weight;
        self
    }
    /// Sets [`Pull::max_corner_distortion`].
    pub fn with_max_corner_distortion(mut self, degrees: f64) -> Self {
        self.max_corner_distortion = degrees;
        self
    }
    /// Sets [`Pull::levels`] and [`Pull::rounds_per_level`].
    pub fn with_levels(mut self, levels: usize, rounds_per_level: usize) -> Self {
        self.levels = levels;
        self.rounds_per_level = rounds_per_level;
        self
    }
}

impl Pull {
    /// Each option within its range, or [`CompensationError::PullOption`] naming it.
    pub fn check(&self) -> Result<(), CompensationError> {
        let bad = |name, value| Err(CompensationError::PullOption { name, value });
        if !(0.0..=1.0).contains(&self.max_weight) {
            return bad("max_weight", self.max_weight);
        }
        if self.levels == 0 {
            return bad("levels", 0.0);
        }
        if self.max_corner_distortion.is_nan() || self.max_corner_distortion < 0.0 {
            return bad("max_corner_distortion", self.max_corner_distortion);
        }
        if self.tolerance.is_nan() || self.tolerance < 0.0 {
            return bad("tolerance", self.tolerance);
        }
        Ok(())
    }
}

impl Default for Pull {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// One level of a pull.
#[derive(Clone, Debug, PartialEq)]
pub struct PullLevel {
    /// Its weight `w`.
    pub weight: f64,
    /// RMS of `λ_e − a_e` over the triangulation's edges after each accepted round.
    pub rms_to_aim: Vec<f64>,
    /// Newton steps that solved the constraints again, over its rounds.
    pub iterations: usize,
    /// The metric's mean corner distortion after it, degrees ([`corner_distortion`]).
    pub corner_distortion: f64,
    /// Whether it was kept (within the budget).
    pub kept: bool,
}

/// What [`levels`] did.
pub(super) struct Pulled {
    pub(super) state: State,
    pub(super) iterations: usize,
    pub(super) flips: usize,
    pub(super) levels: Vec<PullLevel>,
    /// The corner distortion of the start metric.
    pub(super) start_distortion: f64,
}

/// The metric, its loops and the aim's two ends (compensated start, input), on one triangulation.
#[derive(Clone)]
pub(super) struct Carried {
    pub(super) tri: IntrinsicTriangulation,
    pub(super) cycles: Vec<Vec<u32>>,
    pub(super) start: IntrinsicTriangulation,
    pub(super) input: IntrinsicTriangulation,
}

impl Carried {
    fn aim(&self, w: f64, e: usize) -> f64 {
        (1.0 - w) * self.start.log_length(e) + w * self.input.log_length(e)
    }
    fn rms_to_aim(&self, w: f64) -> f64 {
        let n = self.tri.num_edges().max(1);
        let sum: f64 = (0..self.tri.num_edges()).map(|e| (self.tri.log_length(e) - self.aim(w, e)).powi(2)).sum();
        (sum / n as f64).sqrt()
    }
    /// Ptolemy flips of all three until the metric is Delaunay.
    fn make_delaunay(&mut self) -> Result<usize, CompensationError> {
        let zeros = vec![0.0; self.tri.num_vertices()];
        make_delaunay(&mut self.tri, &mut self.cycles, &mut [&mut self.start, &mut self.input], &zeros)
    }
    /// The input edges' lengths in the metric (their chords).
    fn chords(&self) -> EdgeData<f64> {
        let zeros = vec![0.0; self.tri.num_vertices()];
        EdgeData::from_vec(self.tri.input_chords(&zeros).iter().map(|c| c.0).collect())
    }
}

/// Pulls `carried.tri` (solved, its constraints' state `state`) toward the input's lengths by
/// levels of the weight (module docs).
pub(super) fn levels(
    mesh: &HalfedgeMesh,
    input: &EdgeData<f64>,
    problem: &Problem<'_>,
    carried: &mut Carried,
    mut state: State,
    pull: &Pull,
) -> Result<Pulled, CompensationError> {
    let (mut iterations, mut flips, mut done) = (0, 0, Vec::new());
    let start_distortion = distortion_of(mesh, input, &carried.chords());
    let mut distortion = start_distortion;
    let n = pull.levels;
    for i in 1..=n {
        let w = pull.max_weight * i as f64 / n as f64;
        let before = (carried.clone(), iterations, flips);
        let mut level =
            PullLevel { weight: w, rms_to_aim: Vec::new(), iterations: 0, corner_distortion: 0.0, kept: true };
        let mut distance = carried.rms_to_aim(w);
        let mut moved = false;
        'rounds: for round in 0..pull.rounds_per_level {
            let solver_error = |source| CompensationError::Solver { iteration: round, source };
            let mut system = System::new(&state.tri, state.rows.clone()).map_err(solver_error)?;
            system.factorize(&state.tri, &state.angles).map_err(solver_error)?;
            let d: Vec<f64> =
                (0..carried.tri.num_edges()).map(|e| carried.aim(w, e) - carried.tri.log_length(e)).collect();
            let back = system.step(&system.apply(&d)).map_err(solver_error)?;
            let delta: Vec<f64> = d.iter().zip(&back).map(|(a, b)| a + b).collect();
            let mut t = 1.0;
            for _ in 0..=pull.max_halvings {
                let mut trial = carried.clone();
                for (e, x) in delta.iter().enumerate() {
                    trial.tri.set_log_length(e, carried.tri.log_length(e) + t * x);
                }
                let solved = trial.make_delaunay().and_then(|n| {
                    let mut shadows = [&mut trial.start, &mut trial.input];
                    problem.solve(&mut trial.tri, &mut trial.cycles, &mut shadows).map(|s| (n, s))
                });
                if let Ok((n, s)) = solved {
                    let to = trial.rms_to_aim(w);
                    if to < distance {
                        let max_change = t * delta.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                        level.rms_to_aim.push(to);
                        level.iterations += s.iterations;
                        (*carried, state, distance, moved) = (trial, s.state, to, true);
                        iterations += s.iterations;
                        flips += n + s.flips;
                        if max_change <= pull.tolerance {
                            break 'rounds;
                        }
                        continue 'rounds;
                    }
                }
                t *= 0.5;
            }
            break;
        }
        if !moved {
            break;
        }
        level.corner_distortion = distortion_of(mesh, input, &carried.chords());
        // Beyond the budget only counts when the level made the corners worse: a compensation
        // that already distorts more than the budget may still be pulled toward less.
        if level.corner_distortion > pull.max_corner_distortion.max(distortion) {
            level.kept = false;
            (*carried, iterations, flips) = before;
            // The state of the kept metric again (the constraints hold there).
            state = problem.state(&carried.tri, &carried.cycles, iterations)?;
            done.push(level);
            break;
        }
        distortion = level.corner_distortion;
        done.push(level);
    }
    Ok(Pulled { state, iterations, flips, levels: done, start_distortion })
}

/// The mean corner error, degrees, that the metric `new` (lengths of the input's edges, e.g.
/// [`super::IntrinsicCompensation::lengths`], their chords) gives a right angle drawn on the
/// input surface: per input face the linear map from its `input` triangle to its triangle in
/// `new`, with singular values `σ₁ ≥ σ₂`, turns a right angle at the angle θ to its major axis by
/// `atan(β |sin 2θ|)`, `β = (K² − 1)/(2K)`, `K = σ₁/σ₂`; that is averaged over θ and over the
/// faces by input area. Faces whose lengths make no triangle in `new` are left out (where the
/// metric folds an input face — [`super::IntrinsicCompensation::folded_faces`] — its chords
/// may make none: the measure then says nothing about that face).
///
/// ```
/// use metrosy_mesh::shapes;
/// use metrosy_remesh::compensation::corner_distortion;
///
/// let mesh = shapes::icosphere(2);
/// let input = mesh.edge_lengths();
/// // A uniform scaling keeps every angle.
/// let scaled = metrosy_mesh::EdgeData::from_vec(input.iter().map(|(_, l)| 3.0 * l).collect());
/// assert!(corner_distortion(&mesh, &input, &scaled).unwrap() < 1e-9);
/// ```
pub fn corner_distortion(
    mesh: &HalfedgeMesh,
    input: &EdgeData<f64>,
    new: &EdgeData<f64>,
) -> Result<f64, CompensationError> {
    for l in [input, new] {
        if l.len() != mesh.num_edges() {
            return Err(CompensationError::LengthCount { got: l.len(), expected: mesh.num_edges() });
        }
    }
    Ok(distortion_of(mesh, input, new))
}

/// [`corner_distortion`] for lengths known to fit the mesh.
fn distortion_of(mesh: &HalfedgeMesh, input: &EdgeData<f64>, new: &EdgeData<f64>) -> f64 {
    let (mut sum, mut area) = (0.0, 0.0);
    for f in mesh.faces() {
        let a = metrosy_mesh::intrinsic::face_lengths(mesh, input, f);
        let b = metrosy_mesh::intrinsic::face_lengths(mesh, new, f);
        let (Some(p), Some(q)) = (place(a), place(b)) else { continue };
        let det = p[0] * p[3] - p[1] * p[2];
        if det <= 0.0 {
            continue;
        }
        // M = Q P⁻¹ for the columns (side 1, side 2) of each placed triangle.
        let inv = [p[3] / det, -p[1] / det, -p[2] / det, p[0] / det];
        let m = [
            q[0] * inv[0] + q[1] * inv[2],
            q[0] * inv[1] + q[1] * inv[3],
            q[2] * inv[0] + q[3] * inv[2],
            q[2] * inv[1] + q[3] * inv[3],
        ];
        let k = singular_ratio(m);
        let a_f = 0.5 * det;
        sum += a_f * right_angle_error(k);
        area += a_f;
    }
    if area > 0.0 { sum / area } else { 0.0 }
}

/// A triangle with side lengths `[l01, l12, l20]` placed with vertex 0 at the origin and vertex
/// 1 on the x axis: `[x1, x2, y1, y2]` (the columns of vertices 1 and 2), or `None`.
fn place(l: [f64; 3]) -> Option<[f64; 4]> {
    let [l01, l12, l20] = l;
    let x = (l01 * l01 + l20 * l20 - l12 * l12) / (2.0 * l01);
    let y2 = l20 * l20 - x * x;
    (l01 > 0.0 && y2 > 0.0).then(|| [l01, x, 0.0, y2.sqrt()])
}

/// `σ₁/σ₂` of the 2 × 2 matrix `[m00, m01, m10, m11]` (row major).
fn singular_ratio(m: [f64; 4]) -> f64 {
    let e = 0.5 * (m[0] + m[3]);
    let f = 0.5 * (m[0] - m[3]);
    let g = 0.5 * (m[2] + m[1]);
    let h = 0.5 * (m[2] - m[1]);
    let (q, r) = ((e * e + h * h).sqrt(), (f * f + g * g).sqrt());
    let s2 = (q - r).abs();
    if s2 > 0.0 { (q + r) / s2 } else { f64::INFINITY }
}

/// Mean `|angle − 90°|`, degrees, of a right angle under a map of singular-value ratio `k`, over
/// its orientations: in the map's principal frame a right angle at θ turns by
/// `atan(β |sin 2θ|)`, `β = (k² − 1)/(2k)`, so the mean is `(2/π) ∫₀^{π/2} atan(β sin ψ) dψ`,
/// a smooth integrand: 8-point Gauss–Legendre (within 1e-6° of the integral up to k = 3, 2e-3°
/// at k = 10).
fn right_angle_error(k: f64) -> f64 {
    const NODES: [(f64, f64); 4] = [
        (0.183_434_642_495_649_8, 0.362_683_783_378_362),
        (0.525_532_409_916_329, 0.313_706_645_877_887_3),
        (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
        (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
    ];
    if !k.is_finite() {
        return 90.0;
    }
    let beta = (k * k - 1.0) / (2.0 * k);
    let quarter = std::f64::consts::FRAC_PI_4;
    let sum: f64 = NODES
        .iter()
        .map(|&(x, w)| w * ((beta * (quarter * (1.0 + x)).sin()).atan() + (beta * (quarter * (1.0 - x)).sin()).atan()))
        .sum();
    (0.5 * sum).to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy_mesh::shapes;
    use nalgebra::Point3;

    /// The mean |angle − 90°| of right angles under diag(k, 1), by 100000 orientations and atan2.
    fn brute(k: f64) -> f64 {
        let n = 100_000;
        (0..n)
            .map(|i| {
                let t = std::f64::consts::PI * (i as f64 + 0.5) / n as f64;
                let (s, c) = t.sin_cos();
                let (u, v) = ((k * c, s), (-k * s, c));
                let a = (u.0 * v.1 - u.1 * v.0).atan2(u.0 * v.0 + u.1 * v.1);
                (a.to_degrees().abs() - 90.0).abs()
            })
            .sum::<f64>()
            / n as f64
    }

    #[test]
    fn a_stretch_distorts_corners_as_the_brute_force_mean_says() {
        let sphere = shapes::icosphere(2);
        let input = sphere.edge_lengths();
        // A flat grid under the linear map diag(5k, 5): every face's map is diag(k, 1) up to scale.
        let grid = shapes::grid(6);
        for k in [1.0, 1.3, 2.0] {
            let stretched = grid.positions().iter().map(|(_, p)| Point3::new(5.0 * k * p.x, 5.0 * p.y, p.z)).collect();
            let mapped = grid.with_positions(metrosy_mesh::VertexData::from_vec(stretched)).unwrap();
            let d = corner_distortion(&grid, &grid.edge_lengths(), &mapped.edge_lengths()).unwrap();
            let expected = brute(k);
            assert!((d - expected).abs() < 1e-4, "k = {k}: {d} vs {expected}");
        }
        // Sizes alone change no angle; the wrong number of lengths is an error naming both.
        let doubled = EdgeData::from_vec(input.iter().map(|(_, l)| 2.0 * l).collect());
        assert!(corner_distortion(&sphere, &input, &doubled).unwrap() < 1e-9);
        let short = EdgeData::from_vec(vec![1.0; 3]);
        let e = corner_distortion(&sphere, &input, &short).unwrap_err();
        assert_eq!(e, CompensationError::LengthCount { got: 3, expected: sphere.num_edges() });
    }

    #[test]
    fn pull_options_out_of_range_are_named() {
        assert!(Pull::DEFAULT.check().is_ok());
        for (p, name) in [
            (Pull::DEFAULT.with_max_weight(1.5), "max_weight"),
            (Pull::DEFAULT.with_max_weight(f64::NAN), "max_weight"),
            (Pull::DEFAULT.with_levels(0, 1), "levels"),
            (Pull::DEFAULT.with_max_corner_distortion(-1.0), "max_corner_distortion"),
        ] {
            match p.check() {
                Err(CompensationError::PullOption { name: got, .. }) => assert_eq!(got, name),
                other => panic!("{name}: {other:?}"),
            }
        }
    }
}
