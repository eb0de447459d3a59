//! Tone: the darkness a surface point should have (Lambertian shading under the light), and how
//! hatching reaches it: which families of strokes, how wide and how far apart.
//!
//! A family of parallel strokes of width w and spacing s inks a fraction w/s of the paper; two
//! crossing families of fractions c₀ and c₁ ink 1 − (1 − c₀)(1 − c₁). The target ink fraction is
//! proportional to the darkness t: `c(t) = c_max · t`, with `c_max` set by the width and spacing
//! the user gives at the tone `dark` where cross-hatching starts. Below `highlight` nothing is
//! drawn; up to `dark` the first family alone carries the tone; above it the first family keeps
//! its density at `dark` and the second adds what is missing.

use crate::HatchOptions;
use nalgebra::Vector3;

/// Which strokes a tone gets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToneMap {
    highlight: f64,
    dark: f64,
    width: f64,
    c_max: f64,
    max_spacing: f64,
}

impl ToneMap {
    /// The tone map of `options` (assumed valid).
    pub fn new(options: &HatchOptions) -> Self {
        let mut map = Self {
            highlight: options.highlight,
            dark: options.dark,
            width: options.stroke_width,
            c_max: 0.0,
            max_spacing: 4.0 * options.stroke_spacing,
        };
        map.c_max = map.width(options.dark) / (options.stroke_spacing * options.dark);
        map
    }
    /// Darkness of a unit normal `n` under the unit light direction `light`: 1 − max(0, n·l).
    pub fn darkness(n: &Vector3<f64>, light: &Vector3<f64>) -> f64 {
        (1.0 - n.dot(light).max(0.0)).clamp(0.0, 1.0)
    }
    /// Whether a tone is a highlight (no strokes).
    pub fn is_highlight(&self, t: f64) -> bool {
        t < self.highlight
    }
    /// The ink fraction hatching aims at for darkness `t` (0 in highlights).
    pub fn target_coverage(&self, t: f64) -> f64 {
        if self.is_highlight(t) { 0.0 } else { self.c_max * t.clamp(0.0, 1.0) }
    }
    /// Stroke width in pixels at darkness `t`: thinner in light tones.
    pub fn width(&self, t: f64) -> f64 {
        self.width * (0.7 + 0.6 * t.clamp(0.0, 1.0))
    }
    /// The ink fraction family `family` (0 or 1) carries at darkness `t`.
    pub fn family_coverage(&self, t: f64, family: u8) -> f64 {
        let total = self.target_coverage(t);
        if family == 0 {
            return total.min(self.c_max * self.dark);
        }
        if t <= self.dark {
            return 0.0;
        }
        let first = self.c_max * self.dark;
        (1.0 - (1.0 - total) / (1.0 - first)).max(0.0)
    }
    /// Distance in pixels between neighbouring strokes of `family` at darkness `t`; `None` where
    /// the family draws nothing (or would be sparser than four times the given spacing).
    pub fn spacing(&self, t: f64, family: u8) -> Option<f64> {
        let c = self.family_coverage(t, family);
        if c <= 0.0 {
            return None;
        }
        let s = self.width(t) / c;
        (s <= self.max_spacing).then_some(s)
    }
    /// The largest spacing any family uses.
    pub fn max_spacing(&self) -> f64 {
        self.max_spacing
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coverage_of_the_families_adds_up_to_the_target() {
        let map = ToneMap::new(&HatchOptions::default());
        for i in 0..=20 {
            let t = f64::from(i) / 20.0;
            let (c0, c1) = (map.family_coverage(t, 0), map.family_coverage(t, 1));
            let total = 1.0 - (1.0 - c0) * (1.0 - c1);
            assert!((total - map.target_coverage(t)).abs() < 1e-12, "t = {t}: {total}");
            assert_eq!(c1 > 0.0, t > map.dark);
        }
        assert_eq!(map.spacing(0.1, 0), None);
        let s = map.spacing(map.dark, 0).unwrap();
        assert!((s - HatchOptions::default().stroke_spacing).abs() < 1e-9, "{s}");
    }
}
