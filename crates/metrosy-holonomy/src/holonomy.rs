//! Holonomy of a dual loop: the total rotation of parallel transport around it.

use crate::{Connection, DualLoop};
use std::f64::consts::{PI, TAU};

/// The connection and the loop belong to different meshes.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the connection has {connection} halfedges but the loop was built on a mesh with {dual_loop}")]
pub struct SizeMismatch {
    /// Halfedges of the connection.
    pub connection: usize,
    /// Halfedges of the loop's mesh.
    pub dual_loop: usize,
}

/// `hol(γ) = Σ ρ(h_i)`, not reduced: a direction transported once around γ comes back turned by
/// this angle (DESIGN §2). Around interior vertex `v` it is `K(v)` modulo 2π.
pub fn holonomy(connection: &Connection, dual_loop: &DualLoop) -> Result<f64, SizeMismatch> {
    let rho = connection.angles();
    if rho.len() != dual_loop.mesh_halfedges() {
        return Err(SizeMismatch { connection: rho.len(), dual_loop: dual_loop.mesh_halfedges() });
    }
    Ok(dual_loop.halfedges().iter().map(|&h| rho[h]).sum())
}

/// [`holonomy`] reduced modulo 2π into (−π, π].
pub fn holonomy_reduced(connection: &Connection, dual_loop: &DualLoop) -> Result<f64, SizeMismatch> {
    holonomy(connection, dual_loop).map(reduce_angle)
}

/// The representative of `x` modulo 2π in (−π, π].
pub fn reduce_angle(x: f64) -> f64 {
    let r = x - TAU * (x / TAU).round();
    if r <= -PI {
        r + TAU
    } else if r > PI {
        r - TAU
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduction_is_half_open() {
        assert_eq!(reduce_angle(PI), PI);
        assert_eq!(reduce_angle(-PI), PI);
        assert!((reduce_angle(3.0 * TAU + 0.25) - 0.25).abs() < 1e-12);
        assert!((reduce_angle(-7.0) - (-7.0 + TAU)).abs() < 1e-12);
    }
}
