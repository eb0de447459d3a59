//! The cones' curvatures rounded to multiples of `2π/N` so that the flat metric they make stays
//! small: integer least squares on the log scale of the linear scaling (Ben-Chen et al. 2008)
//! with the rounded curvatures, kept where the nearest multiples leave that scale beyond the
//! placement's bound.
//!
//! Why: the greedy places each cone with whatever curvature keeps `u` at 0 there, often a
//! fraction of `2π/N`; rounding each to the nearest multiple leaves every cone's rest as a point
//! source of the metric's log scale, and many cones of a region rounded the same way add up — on
//! botijo with 62 cones placed for `|u| ≤ 0.7` the flat metric of the nearest rounding spans
//! `u ∈ [−1.8, 1.1]`, its quads up to e^1.8 ≈ 6 times the body's. The integers minimize
//! `E(k) = Σ_v A_v (u_v − ū)²` of the rounded metric `L u = K̂(k) − K` (A_v the lumped areas, ū the
//! area-weighted mean of `u`): with the greedy's Green's functions `g_c = L₀⁻¹ e_c` already
//! solved, `u(k) = u₀ + (2π/N) Σ_c k_c g_c` is affine in `k`, and `E` is a small dense quadratic
//! in the cones' integers (its Gram matrix accumulated over blocks of vertices, so no copy of the
//! `V × cones` Green's functions is made), minimized by integer coordinate descent (single steps
//! of ±1 and pair steps +1/−1) from the nearest rounding. Gauss–Bonnet holds exactly: the first
//! cone, where the solve is pinned, takes `Nχ − Σ k` of the others.

use nalgebra::{DMatrix, DVector};

/// What the descent works on: the centred, area-weighted Green's functions of the cones after the
/// first and the centred scaling without them.
pub(super) struct Greens<'a> {
    /// The pinned scaling with no cone but the first: `L₀⁻¹(−K)`.
    pub u0: &'a [f64],
    /// One per cone after the first: `L₀⁻¹ e_c`.
    pub g: &'a [Vec<f64>],
    /// Lumped vertex areas.
    pub areas: &'a [f64],
}

/// The rounded integers: `k` for every cone (the first, the pin, first), and the log scale of
/// the metric they make.
pub(super) struct Rounded {
    pub k: Vec<i32>,
    pub scale: RoundedScale,
}

/// The log scale `u − ū` (ū its area-weighted mean) of the linear scaling with the rounded cones
/// of [`super::ConeStrategy::LowDistortion`], with both roundings, and which was kept.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[non_exhaustive]
pub struct RoundedScale {
    /// Area-weighted RMS with each cone's curvature rounded to the nearest multiple (Gauss–Bonnet
    /// kept).
    pub nearest_rms: f64,
    /// Area-weighted RMS with the integers of the least squares.
    pub least_squares_rms: f64,
    /// Whether the least squares' integers were kept: only when the nearest multiples' RMS is
    /// above the bound ([`super::ConeOptions::max_log_scale`]). Below it, measured on the shared
    /// meshes, the nearest multiples remesh as well or better (fertility_9k: Hausdorff distance
    /// 0.0070 against 0.0088, corner error 6.9° against 8.7°), though their RMS is larger.
    pub least_squares: bool,
    /// Largest `|u − ū|` with the integers kept (near a cone `u` has a logarithmic spike, so this
    /// is far above the RMS).
    pub max: f64,
}

/// Vertices per block of the Gram matrix's accumulation.
const BLOCK: usize = 2048;

/// `M = Ĝᵀ A Ĝ` and `r = Ĝᵀ A û₀` of the centred Green's functions `ĝ_c = g_c − mean_A(g_c)` and
/// `û₀`: `E(k) = ‖√A (û₀ + unit Ĝ k)‖²`. By blocks of [`BLOCK`] vertices (a `BLOCK × cones` dense
/// block at a time), with the means taken out afterwards: `Σ A (g_i − ḡ_i)(g_j − ḡ_j) =
/// Σ A g_i g_j − total · ḡ_i ḡ_j`.
fn normal_equations(greens: &Greens<'_>, total: f64) -> (DMatrix<f64>, DVector<f64>) {
    let m = greens.g.len();
    let nv = greens.u0.len();
    let mut gram = DMatrix::<f64>::zeros(m, m);
    let mut r = DVector::<f64>::zeros(m);
    let mut block = DMatrix::<f64>::zeros(BLOCK.min(nv), m);
    let mut start = 0;
    while start < nv {
        let rows = BLOCK.min(nv - start);
        let mut b = block.rows_mut(0, rows);
        for (c, g) in greens.g.iter().enumerate() {
            for i in 0..rows {
                b[(i, c)] = greens.areas[start + i].max(0.0).sqrt() * g[start + i];
            }
        }
        let b = block.rows(0, rows);
        gram += b.tr_mul(&b);
        let u0 = DVector::from_iterator(
            rows,
            (0..rows).map(|i| greens.areas[start + i].max(0.0).sqrt() * greens.u0[start + i]),
        );
        r += b.tr_mul(&u0);
        start += rows;
    }
    let mean = |x: &[f64]| x.iter().zip(greens.areas).map(|(a, w)| a * w).sum::<f64>() / total;
    let means: Vec<f64> = greens.g.iter().map(|g| mean(g)).collect();
    let u0_mean = mean(greens.u0);
    for i in 0..m {
        r[i] -= total * means[i] * u0_mean;
        for j in 0..m {
            gram[(i, j)] -= total * means[i] * means[j];
        }
    }
    (gram, r)
}

/// Centred (area-weighted mean removed) copy of `x`.
fn centred(x: &[f64], areas: &[f64], total: f64) -> Vec<f64> {
    let mean = x.iter().zip(areas).map(|(a, w)| a * w).sum::<f64>() / total;
    x.iter().map(|a| a - mean).collect()
}

/// Rounds the cones' integers from `start` (the first cone's included, `start` summing to
/// `sum`) by least squares of the metric's log scale (module docs), and keeps them if the
/// nearest multiples `start` give a metric whose RMS log scale is above `bound` (else `start`).
/// Each integer stays within
/// `[min(start, −1), max(start, 1)]` and at most `max_k`: the descent may drop a cone or turn
/// its sign, but not pile curvature onto one (a cone of index −3/4 is a valence-7 vertex of a
/// remesh, and more than a valence-4 vertex of a field can carry).
pub(super) fn round(greens: &Greens<'_>, start: &[i32], sum: i64, unit: f64, max_k: i32, bound: f64) -> Rounded {
    let m = greens.g.len();
    let total: f64 = greens.areas.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    let (gram, r) = normal_equations(greens, total);
    let mut k: Vec<i32> = start[1..].to_vec();
    let mut first = start[0];
    let range = |s: i32| (s.min(-1), s.max(1).min(max_k));
    let ranges: Vec<(i32, i32)> = start[1..].iter().map(|&s| range(s)).collect();
    let first_range = range(start[0]);
    let within = |(lo, hi): (i32, i32), x: i32| lo <= x && x <= hi;
    // h = unit M k + r: the change of E for k_j += d is 2 unit d h_j + unit² d² M_jj.
    let kv = DVector::from_iterator(m, k.iter().map(|&x| f64::from(x)));
    let mut h = &gram * kv * unit + &r;
    let scale = (unit * unit * gram.diagonal().max()).max(f64::MIN_POSITIVE);
    let better = |delta: f64| delta < -1e-12 * scale;
    let step = |k: &mut [i32], h: &mut DVector<f64>, j: usize, d: i32| {
        k[j] += d;
        *h += gram.column(j) * (unit * f64::from(d));
    };
    // Strict decrease on a positive definite quadratic over integers: finitely many steps; the
    // bound on sweeps is a guard, not a stopping rule.
    for _ in 0..64 * (m + 1) {
        let mut moved = false;
        for j in 0..m {
            for d in [1, -1] {
                let capped = !within(ranges[j], k[j] + d) || !within(first_range, first - d);
                let delta = 2.0 * unit * f64::from(d) * h[j] + unit * unit * gram[(j, j)];
                if !capped && better(delta) {
                    step(&mut k, &mut h, j, d);
                    first -= d;
                    moved = true;
                    break;
                }
            }
        }
        for i in 0..m {
            for j in 0..m {
                if i == j || !within(ranges[i], k[i] + 1) || !within(ranges[j], k[j] - 1) {
                    continue;
                }
                let delta =
                    2.0 * unit * (h[i] - h[j]) + unit * unit * (gram[(i, i)] + gram[(j, j)] - 2.0 * gram[(i, j)]);
                if better(delta) {
                    step(&mut k, &mut h, i, 1);
                    step(&mut k, &mut h, j, -1);
                    moved = true;
                }
            }
        }
        if !moved {
            break;
        }
    }
    debug_assert_eq!(i64::from(first) + k.iter().map(|&x| i64::from(x)).sum::<i64>(), sum);
    // The metric's log scale with given integers of the later cones, centred: RMS and largest.
    let scale_of = |k: &[i32]| {
        let mut u = greens.u0.to_vec();
        for (g, &kc) in greens.g.iter().zip(k) {
            let w = unit * f64::from(kc);
            for (x, y) in u.iter_mut().zip(g) {
                *x += w * y;
            }
        }
        let u = centred(&u, greens.areas, total);
        let rms = (u.iter().zip(greens.areas).map(|(x, a)| a * x * x).sum::<f64>() / total).sqrt();
        let max = u.iter().zip(greens.areas).filter(|(_, a)| **a > 0.0).map(|(x, _)| x.abs()).fold(0.0, f64::max);
        (rms, max)
    };
    let (nearest_rms, nearest_max) = scale_of(&start[1..]);
    let (least_squares_rms, least_squares_max) = scale_of(&k);
    let least_squares = nearest_rms > bound;
    if !least_squares {
        return Rounded {
            k: start.to_vec(),
            scale: RoundedScale { nearest_rms, least_squares_rms, least_squares, max: nearest_max },
        };
    }
    let mut out = Vec::with_capacity(m + 1);
    out.push(first);
    out.extend(k);
    Rounded { k: out, scale: RoundedScale { nearest_rms, least_squares_rms, least_squares, max: least_squares_max } }
}
