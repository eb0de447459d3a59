//! The two families of hatches of a cross field: in every face, which of its two line directions
//! (θ and θ + π/2, each up to sign) is the first family (single hatching) and which the second
//! (cross-hatching).
//!
//! The choice is carried from face to face by the connection across a breadth-first tree, so it
//! is consistent wherever it can be. Around a singularity of odd index k (k/4 a quarter turn) the
//! two line directions swap, so no consistent choice exists: the labels then switch across a
//! seam, where single hatching changes direction (as in any hand-drawn illustration of such a
//! field); strokes of the first family stop there instead of turning into the second.

use metrosy_mesh::{FaceData, SurfaceMesh};
use metrosy_rosy::{MetricView, RosyField};
use std::collections::VecDeque;
use std::f64::consts::FRAC_PI_2;

/// The angle of the first family in every face (defined modulo π), for a field of order N = 4
/// (for other N the representative direction is the first family everywhere).
pub fn first_family(mesh: &SurfaceMesh, field: &RosyField, metric: &MetricView) -> FaceData<f64> {
    let mut out: FaceData<f64> = field.angles().clone();
    if field.n() != 4 {
        return out;
    }
    let connection = metric.connection();
    let mut seen = vec![false; mesh.num_faces()];
    let mut queue = VecDeque::new();
    for root in mesh.faces() {
        if seen[root.index()] {
            continue;
        }
        seen[root.index()] = true;
        queue.push_back(root);
        while let Some(f) = queue.pop_front() {
            for h in mesh.face_halfedges(f) {
                let Some(g) = mesh.opposite_face(h) else { continue };
                if seen[g.index()] {
                    continue;
                }
                seen[g.index()] = true;
                // The first family's direction carried into g, then the nearest of g's two lines.
                let carried = out[f] + connection.angle(h);
                let k = ((carried - field.angle(g)) / FRAC_PI_2).round();
                out[g] = field.angle(g) + FRAC_PI_2 * k.rem_euclid(2.0);
                queue.push_back(g);
            }
        }
    }
    out
}

/// Which family (0 first, 1 second) the heading `theta` (an angle in face `f`'s frame, along
/// one of the field's directions) belongs to, given the first family's angle `first` there.
#[inline]
pub(crate) fn family_of(theta: f64, first: f64) -> u8 {
    let k = ((theta - first) / FRAC_PI_2).round();
    k.rem_euclid(2.0) as u8
}

/// The angle of family `family` in a face whose first family has angle `first`.
#[inline]
pub(crate) fn family_angle(first: f64, family: u8) -> f64 {
    first + FRAC_PI_2 * f64::from(family)
}
