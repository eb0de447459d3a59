//! Theorem 3.5: a planar tessellation T can be defined on a surface with a flat cone metric when
//! the general holonomy group lies in the symmetry group of T. Here T is a lattice tessellation
//! with rotational symmetry of order N (square lattice with N = 4, hexagonal with N = 3 or 6),
//! with a vertex at the origin of a common chart, and each generator is checked.

use crate::develop::{DevelopError, DiskLayout, develop};
use crate::holonomy::reduce_angle;
use crate::{DualLoop, RigidMotion};
use metrosy_mesh::{EdgeData, HalfedgeMesh};
use nalgebra::{Matrix2, Rotation2, Vector2};
use std::f64::consts::TAU;

/// A planar lattice tessellation: rotations by multiples of `2π/order` about a lattice point
/// and translations by the lattice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tessellation {
    order: u32,
    lattice: [Vector2<f64>; 2],
    tolerance: f64,
}

/// A tessellation that cannot be.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TessellationError {
    /// Rotational order 0.
    #[error("the rotational order of a tessellation must be at least 1, got {order}")]
    Order {
        /// The order given.
        order: u32,
    },
    /// Lattice vectors that are not finite or are parallel.
    #[error("lattice vectors ({}, {}) and ({}, {}) do not span the plane", .lattice[0].x, .lattice[0].y, .lattice[1].x, .lattice[1].y)]
    DegenerateLattice {
        /// The vectors.
        lattice: [Vector2<f64>; 2],
    },
    /// The lattice is not invariant under the rotation by 2π/N.
    #[error("the lattice is not invariant under rotation by 2π/{order}: a basis vector turns {distance} away from it")]
    NotSymmetric {
        /// The order.
        order: u32,
        /// Distance of a rotated basis vector from the lattice.
        distance: f64,
    },
}

impl Tessellation {
    /// Rotational order `order` (N) and lattice basis `lattice`, in the chart in which generators
    /// are checked; the lattice must be invariant under the rotation by 2π/N.
    pub fn new(order: u32, lattice: [Vector2<f64>; 2]) -> Result<Self, TessellationError> {
        if order == 0 {
            return Err(TessellationError::Order { order });
        }
        let det = lattice[0].perp(&lattice[1]);
        let scale = lattice[0].norm() * lattice[1].norm();
        if !(det.is_finite() && det.abs() > 1e-12 * scale) {
            return Err(TessellationError::DegenerateLattice { lattice });
        }
        let t = Self { order, lattice, tolerance: 1e-9 };
        let r = Rotation2::new(TAU / order as f64);
        for v in lattice {
            let distance = t.lattice_distance(&(r * v));
            if distance > 1e-9 * v.norm() {
                return Err(TessellationError::NotSymmetric { order, distance });
            }
        }
        Ok(t)
    }
    /// The tolerance of the checks (default 1e-9): radians for rotations, relative to the
    /// shortest lattice vector for translations.
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }
    /// The rotational order N.
    pub fn order(&self) -> u32 {
        self.order
    }
    /// The lattice basis.
    pub fn lattice(&self) -> [Vector2<f64>; 2] {
        self.lattice
    }
    /// Distance of `rotation` from (2π/N)Z.
    pub fn rotation_distance(&self, rotation: f64) -> f64 {
        let step = TAU / self.order as f64;
        let r = reduce_angle(rotation);
        (r - step * (r / step).round()).abs()
    }
    /// Distance of `v` from the nearest lattice point.
    pub fn lattice_distance(&self, v: &Vector2<f64>) -> f64 {
        let m = Matrix2::from_columns(&self.lattice);
        let c = m.try_inverse().map(|inv| inv * v).unwrap_or_else(Vector2::zeros);
        let mut best = f64::INFINITY;
        // The rounded coefficients and their neighbours cover the nearest point of a reduced
        // basis; for a skewed basis this is an upper bound.
        for da in -1..=1 {
            for db in -1..=1 {
                let a = c.x.round() + da as f64;
                let b = c.y.round() + db as f64;
                best = best.min((v - m * Vector2::new(a, b)).norm());
            }
        }
        best
    }
    /// Checks one motion: rotation in (2π/N)Z and translation in the lattice.
    pub fn check_motion(&self, motion: &RigidMotion) -> TessellationCheck {
        let rotation_distance = self.rotation_distance(motion.rotation);
        let translation_distance = self.lattice_distance(&motion.translation);
        let unit = self.lattice[0].norm().min(self.lattice[1].norm());
        TessellationCheck {
            motion: *motion,
            rotation_distance,
            translation_distance,
            rotation_ok: rotation_distance <= self.tolerance,
            translation_ok: translation_distance <= self.tolerance * unit,
        }
    }
}

/// The verdict on one generator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TessellationCheck {
    /// Its general holonomy in the common chart.
    pub motion: RigidMotion,
    /// Distance of the rotation from (2π/N)Z, in radians.
    pub rotation_distance: f64,
    /// Distance of the translation from the lattice.
    pub translation_distance: f64,
    /// Whether the rotation is in (2π/N)Z (within the tolerance).
    pub rotation_ok: bool,
    /// Whether the translation is in the lattice (within the tolerance).
    pub translation_ok: bool,
}

impl TessellationCheck {
    /// Whether the motion is a symmetry of the tessellation.
    pub fn is_symmetry(&self) -> bool {
        self.rotation_ok && self.translation_ok
    }
}

/// Checks the general holonomy of every loop against `tessellation`, in the common chart of
/// `chart` (a layout of the mesh cut open, e.g. [`crate::develop_disk`] along the basis's cut):
/// each loop's development, made in the canonical frame of its first face, is carried into the
/// chart by the position of that face there. The tessellation has a vertex at the chart's
/// origin.
pub fn check_tessellation(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    chart: &DiskLayout,
    loops: &[DualLoop],
    tessellation: &Tessellation,
) -> Result<Vec<TessellationCheck>, DevelopError> {
    if chart.corners.len() != mesh.num_faces() {
        return Err(DevelopError::LoopOfOtherMesh { dual_loop: 3 * chart.corners.len(), mesh: 3 * mesh.num_faces() });
    }
    loops
        .iter()
        .map(|l| {
            let d = develop(mesh, lengths, l)?;
            let first = l.first_face();
            Ok(tessellation.check_motion(&d.holonomy.conjugated(&chart.chart_of(first))))
        })
        .collect()
}
