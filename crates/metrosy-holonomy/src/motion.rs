//! Rigid motions of the plane, `x ↦ R(θ) x + t`: the values of the general holonomy.

use crate::holonomy::reduce_angle;
use nalgebra::{Point2, Rotation2, Vector2};

/// An orientation-preserving rigid motion of the plane `x ↦ R(rotation) x + translation`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidMotion {
    /// Rotation angle (counter-clockwise), in (−π, π].
    pub rotation: f64,
    /// Translation, applied after the rotation.
    pub translation: Vector2<f64>,
}

impl RigidMotion {
    /// The identity.
    pub fn identity() -> Self {
        Self { rotation: 0.0, translation: Vector2::zeros() }
    }
    /// The motion with this rotation (reduced into (−π, π]) and translation.
    pub fn new(rotation: f64, translation: Vector2<f64>) -> Self {
        Self { rotation: reduce_angle(rotation), translation }
    }
    /// The motion taking the frame at `origin` with x axis `x_direction` (any length > 0) to the
    /// frame at `image` with x axis `image_direction`.
    pub fn between_frames(
        origin: Point2<f64>,
        x_direction: Vector2<f64>,
        image: Point2<f64>,
        image_direction: Vector2<f64>,
    ) -> Self {
        let angle = image_direction.y.atan2(image_direction.x) - x_direction.y.atan2(x_direction.x);
        let r = Rotation2::new(angle);
        Self::new(angle, image.coords - r * origin.coords)
    }
    /// `R x + t`.
    pub fn apply(&self, x: &Point2<f64>) -> Point2<f64> {
        Rotation2::new(self.rotation) * x + self.translation
    }
    /// `R v` (directions are not translated).
    pub fn apply_vector(&self, v: &Vector2<f64>) -> Vector2<f64> {
        Rotation2::new(self.rotation) * v
    }
    /// `self ∘ other`: first `other`, then `self`.
    pub fn compose(&self, other: &Self) -> Self {
        Self::new(self.rotation + other.rotation, self.apply_vector(&other.translation) + self.translation)
    }
    /// The inverse motion.
    pub fn inverse(&self) -> Self {
        Self::new(-self.rotation, -(Rotation2::new(-self.rotation) * self.translation))
    }
    /// The same motion written in another chart: `chart ∘ self ∘ chart⁻¹`.
    pub fn conjugated(&self, chart: &Self) -> Self {
        chart.compose(self).compose(&chart.inverse())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_and_compose() {
        let m = RigidMotion::new(0.7, Vector2::new(1.0, -2.0));
        let p = Point2::new(0.3, 0.9);
        let q = m.inverse().apply(&m.apply(&p));
        assert!((q - p).norm() < 1e-14);
        let c = m.compose(&m.inverse());
        assert!(c.rotation.abs() < 1e-14 && c.translation.norm() < 1e-14);
        let f = RigidMotion::between_frames(p, Vector2::x(), Point2::new(2.0, 1.0), Vector2::new(0.0, 3.0));
        assert!((f.apply(&p) - Point2::new(2.0, 1.0)).norm() < 1e-14);
        assert!((f.rotation - std::f64::consts::FRAC_PI_2).abs() < 1e-14);
    }
}
