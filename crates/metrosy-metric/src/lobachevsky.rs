//! Milnor's Lobachevsky function `Л(x) = −∫₀ˣ log|2 sin t| dt`, through the Clausen function.

use std::f64::consts::{PI, TAU};
use std::sync::OnceLock;

const TERMS: usize = 28;

/// `ζ(2k) / (k (2k+1))` for `k = 1..=TERMS`: the coefficients of the Clausen series.
fn coefficients() -> &'static [f64; TERMS] {
    static C: OnceLock<[f64; TERMS]> = OnceLock::new();
    C.get_or_init(|| {
        let mut c = [0.0; TERMS];
        for (i, ci) in c.iter_mut().enumerate() {
            let k = i + 1;
            let zeta = match k {
                1 => PI.powi(2) / 6.0,
                2 => PI.powi(4) / 90.0,
                3 => PI.powi(6) / 945.0,
                4 => PI.powi(8) / 9450.0,
                5 => PI.powi(10) / 93555.0,
                // Beyond ζ(10) the tail after 30 terms is below 1e-17.
                _ => (1..=30).map(|n| (n as f64).powi(-2 * k as i32)).sum(),
            };
            *ci = zeta / (k as f64 * (2 * k + 1) as f64);
        }
        c
    })
}

/// The Clausen function `Cl₂(θ) = −∫₀^θ log|2 sin(t/2)| dt` (odd, 2π-periodic), from its power
/// series `θ − θ log|θ| + Σ_k ζ(2k)/(k(2k+1)) θ (θ/2π)^{2k}` on `[−π, π]`; accurate to ~1e-15.
pub(crate) fn clausen(theta: f64) -> f64 {
    let t = theta - TAU * (theta / TAU).round();
    if t == 0.0 {
        return 0.0;
    }
    let q = (t / TAU).powi(2);
    let mut p = q;
    let mut sum = 0.0;
    for &c in coefficients() {
        let term = c * p;
        sum += term;
        // Terms fall by at least q ≤ 1/4 each: stop once they no longer change the sum.
        if term < 1e-17 * sum {
            break;
        }
        p *= q;
    }
    t - t * t.abs().ln() + t * sum
}

/// Milnor's Lobachevsky function `Л(x) = ½ Cl₂(2x)`.
pub(crate) fn lobachevsky(x: f64) -> f64 {
    0.5 * clausen(2.0 * x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        // Л(π/6) = (3/2) Л(π/3)... use Cl₂(π/2) = Catalan's constant and Л(0) = Л(π/2) = 0.
        assert!((clausen(PI / 2.0) - 0.915_965_594_177_219).abs() < 1e-14);
        assert!(lobachevsky(PI / 2.0).abs() < 1e-15);
        assert!(lobachevsky(PI).abs() < 1e-15);
        // Maximum of Cl₂ at π/3: 1.0149416064096536.
        assert!((clausen(PI / 3.0) - 1.014_941_606_409_653_6).abs() < 1e-14);
        // Derivative: Л'(x) = −log|2 sin x|.
        for x in [0.1, 0.7, 1.3, 2.0, 2.9] {
            let h = 1e-5;
            let d = (lobachevsky(x + h) - lobachevsky(x - h)) / (2.0 * h);
            assert!((d + (2.0 * f64::sin(x)).abs().ln()).abs() < 1e-8, "x = {x}");
        }
    }
}
