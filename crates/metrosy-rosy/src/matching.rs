//! Principal matching: the jump of an N-RoSy field across every interior edge (DESIGN §2).

use crate::field::{FieldError, RosyField};
use metrosy_holonomy::Connection;
use metrosy_mesh::{HalfedgeData, HalfedgeId, HalfedgeMesh};
use std::f64::consts::{PI, TAU};

/// `red_N(x)`: the representative of `x` modulo `2π/N` in `(−π/N, π/N]`. `n = 0` is read as 1;
/// a non-finite `x` gives NaN.
///
/// ```
/// use metrosy_rosy::matching::red_n;
/// use std::f64::consts::PI;
/// assert!((red_n(PI / 2.0 + 0.1, 4) - 0.1).abs() < 1e-15);
/// assert_eq!(red_n(PI / 4.0, 4), PI / 4.0);
/// assert_eq!(red_n(-PI / 4.0, 4), PI / 4.0);
/// ```
#[inline]
pub fn red_n(x: f64, n: u32) -> f64 {
    if !x.is_finite() {
        return f64::NAN;
    }
    let n = n.max(1) as f64;
    let period = TAU / n;
    let half = PI / n;
    // ceil(y − ½) picks the period whose half-open window (−½, ½] holds y.
    let mut r = x - period * (x / period - 0.5).ceil();
    // Rounding in the product can leave r a hair outside the window.
    if r > half {
        r -= period;
    } else if r <= -half {
        r += period;
    }
    r
}

/// The connection does not fit the mesh.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("connection has {got} halfedge angles for a mesh with {expected} halfedges")]
pub struct ConnectionCountError {
    /// Angles given.
    pub got: usize,
    /// Halfedges of the mesh.
    pub expected: usize,
}

/// A field or connection does not fit the mesh.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MatchingError {
    /// The field does not fit.
    #[error(transparent)]
    Field(#[from] FieldError),
    /// The connection does not fit.
    #[error(transparent)]
    Connection(#[from] ConnectionCountError),
}

/// Fails unless `connection` has one angle per halfedge of `mesh`.
pub fn check_connection(mesh: &HalfedgeMesh, connection: &Connection) -> Result<(), ConnectionCountError> {
    let got = connection.angles().len();
    if got != mesh.num_halfedges() {
        return Err(ConnectionCountError { got, expected: mesh.num_halfedges() });
    }
    Ok(())
}

/// The jump `δ(h) = red_N(θ_g − θ_f − ρ(h))` of `field` across every interior halfedge `h`
/// (`f = face h`, `g = face twin h`); 0 on boundary edges.
///
/// Computed once per edge, on its canonical halfedge, and negated on the twin, so that
/// `δ(twin h) = −δ(h)` holds exactly also where the jump is exactly ±π/N (there `red_N` alone
/// would give +π/N on both sides and break Poincaré–Hopf).
pub fn jumps(
    mesh: &HalfedgeMesh,
    field: &RosyField,
    connection: &Connection,
) -> Result<HalfedgeData<f64>, MatchingError> {
    field.check_mesh(mesh)?;
    check_connection(mesh, connection)?;
    let mut delta = mesh.halfedge_data(0.0);
    for e in mesh.edges() {
        let h = mesh.edge_halfedge(e);
        let d = edge_jump(mesh, field, connection, h);
        delta[h] = d;
        delta[mesh.twin(h)] = -d;
    }
    Ok(delta)
}

/// The jump across one halfedge, as [`jumps`] computes it (from the edge's canonical halfedge);
/// 0 on boundary edges. The field and connection must fit the mesh (see [`jumps`]).
#[inline]
pub(crate) fn jump(mesh: &HalfedgeMesh, field: &RosyField, connection: &Connection, h: HalfedgeId) -> f64 {
    let c = mesh.edge_halfedge(mesh.edge(h));
    if c == h { edge_jump(mesh, field, connection, h) } else { -edge_jump(mesh, field, connection, c) }
}

#[inline]
fn edge_jump(mesh: &HalfedgeMesh, field: &RosyField, connection: &Connection, h: HalfedgeId) -> f64 {
    match (mesh.face(h), mesh.opposite_face(h)) {
        (Some(f), Some(g)) => red_n(field.angle(g) - field.angle(f) - connection.angle(h), field.n()),
        _ => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        #[test]
        fn red_n_is_in_window_and_congruent(x in -1e4f64..1e4, n in 1u32..9) {
            let r = red_n(x, n);
            let half = PI / n as f64;
            prop_assert!(r > -half && r <= half, "red_n({x}, {n}) = {r}");
            let m = (x - r) / (TAU / n as f64);
            prop_assert!((m - m.round()).abs() < 1e-9 * (1.0 + x.abs()));
        }
        #[test]
        fn red_n_is_odd_inside_the_window(x in -10f64..10.0, n in 1u32..9) {
            let r = red_n(x, n);
            let s = red_n(-x, n);
            if r.abs() < PI / n as f64 - 1e-12 {
                prop_assert!((r + s).abs() < 1e-12);
            }
        }
        #[test]
        fn red_n_fixes_the_window(y in -0.999f64..0.999, n in 1u32..9) {
            let x = y * PI / n as f64;
            prop_assert_eq!(red_n(x, n), x);
        }
        #[test]
        fn red_n_is_periodic(x in -10f64..10.0, k in -20i32..20, n in 1u32..9) {
            let r = red_n(x, n);
            let s = red_n(x + k as f64 * TAU / n as f64, n);
            let d = (r - s).abs();
            // Equal, or at the two ends of the window after rounding.
            prop_assert!(d < 1e-9 || (d - TAU / n as f64).abs() < 1e-9);
        }
    }

    #[test]
    fn red_n_window_ends_and_bad_input() {
        assert_eq!(red_n(PI, 1), PI);
        assert_eq!(red_n(-PI, 1), PI);
        assert_eq!(red_n(0.0, 4), 0.0);
        assert!(red_n(f64::NAN, 4).is_nan());
        assert!(red_n(f64::INFINITY, 4).is_nan());
        assert_eq!(red_n(0.3, 0), red_n(0.3, 1));
    }
}
