//! The geometry of inversive-distance circle packings on an intrinsic triangulation: power
//! centres (the Hessian's weights and the weighted Delaunay test) and the flip that keeps the
//! decorated surface.
//!
//! A decorated triangle (a Euclidean triangle with a circle about each corner, pairwise
//! disjoint: inversive distances `I > 1`) is a hyperbolic right-angled hexagon: seen from the
//! upper half-space, the hemisphere over the circle orthogonal to the three vertex circles is a
//! hyperbolic plane, the hemispheres over the vertex circles cut it in three lines, and the
//! common perpendiculars between those lines have lengths `arccosh I_ij` (inversive distance is
//! `cosh` of the distance between the planes). Changing the radii with the inversive distances
//! of a triangulation kept changes none of the hexagons: the hyperbolic surface glued from them
//! is the conformal class (Bobenko, Lutz 2023, "Decorated discrete conformal maps and convex
//! polyhedral cusps"), and a flip re-cuts the same surface. The new diagonal of a quad
//! `p q r s` (diagonal `pq`, `r` and `s` opposite) follows from the hexagon law of cosines
//! `cosh c = sinh a sinh b cosh γ − cosh a cosh b` (`γ` the side between `a` and `b`): along the
//! line of `p` the two hexagons' sides `x₁` (in `pqr`) and `x₂` (in `pqs`) add, and
//!
//! `cosh x₁ = (I_pq I_pr + I_qr) / (sinh_pq sinh_pr)`, `cosh x₂ = (I_pq I_ps + I_qs) / (sinh_pq sinh_ps)`,
//! `I_rs = sinh_pr sinh_ps cosh(x₁ + x₂) − I_pr I_ps`, with `sinh_ij = sqrt(I_ij² − 1)`.
//!
//! It does not depend on the radii, so flips made at any factors commute with changing them,
//! like Ptolemy flips for vertex scaling; where the two triangles' orthogonal circles coincide
//! (a weighted Delaunay tie) it is the Euclidean diagonal (tested).

use metrosy_mesh::intrinsic::triangle_area;

/// Signed distances from the power centre of a triangle to its three edges (positive inside),
/// for corners with radii `r` and lengths `l` (halfedge `k` runs from corner `k` to `k + 1`).
pub(crate) fn power_distances(r: [f64; 3], l: [f64; 3]) -> Option<[f64; 3]> {
    let area = triangle_area(l[0], l[1], l[2])?;
    // Lay out corner 0 at the origin, corner 1 on the x axis, corner 2 above it.
    let x2 = (l[0] * l[0] + l[2] * l[2] - l[1] * l[1]) / (2.0 * l[0]);
    let y2 = 2.0 * area / l[0];
    let p = [[0.0, 0.0], [l[0], 0.0], [x2, y2]];
    // Equal power: |c − p_i|² − r_i² is the same for all corners.
    let cx = (l[0] * l[0] - r[1] * r[1] + r[0] * r[0]) / (2.0 * l[0]);
    let cy = (0.5 * (x2 * x2 + y2 * y2 - r[2] * r[2] + r[0] * r[0]) - x2 * cx) / y2;
    let mut d = [0.0; 3];
    for k in 0..3 {
        let (a, b) = (p[k], p[(k + 1) % 3]);
        let cross = (b[0] - a[0]) * (cy - a[1]) - (b[1] - a[1]) * (cx - a[0]);
        d[k] = cross / l[k];
    }
    Some(d)
}

/// The inversive distance of circles of radii `ri`, `rj` whose centres are `l` apart.
pub(crate) fn inversive_distance(l: f64, ri: f64, rj: f64) -> f64 {
    (l * l - ri * ri - rj * rj) / (2.0 * ri * rj)
}

/// The length between circles of radii `ri`, `rj` at inversive distance `i` (`NaN` when there is
/// none).
pub(crate) fn length(i: f64, ri: f64, rj: f64) -> f64 {
    let sq = ri * ri + rj * rj + 2.0 * ri * rj * i;
    if sq > 0.0 { sq.sqrt() } else { f64::NAN }
}

/// The inversive distance of the new diagonal `rs` of the quad with diagonal `pq` and sides
/// `qr`, `rp`, `ps`, `sq` (module docs); `None` unless every given distance exceeds 1
/// (disjoint circles).
pub(crate) fn flipped_inversive_distance(pq: f64, qr: f64, rp: f64, ps: f64, sq: f64) -> Option<f64> {
    if ![pq, qr, rp, ps, sq].iter().all(|&i| i > 1.0 && i.is_finite()) {
        return None;
    }
    let sinh = |i: f64| ((i - 1.0) * (i + 1.0)).sqrt();
    let cosh_x1 = (pq * rp + qr) / (sinh(pq) * sinh(rp));
    let cosh_x2 = (pq * ps + sq) / (sinh(pq) * sinh(ps));
    let sinh_x = |c: f64| ((c - 1.0) * (c + 1.0)).max(0.0).sqrt();
    let cosh_x = cosh_x1 * cosh_x2 + sinh_x(cosh_x1) * sinh_x(cosh_x2);
    let rs = sinh(rp) * sinh(ps) * cosh_x - rp * ps;
    (rs.is_finite() && rs > 1.0).then_some(rs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_distances_of_zero_radii_are_circumcentre_distances() {
        let l = [3.0, 4.0, 5.0];
        let d = power_distances([0.0; 3], l).unwrap();
        let a = metrosy_mesh::intrinsic::triangle_angles(l[0], l[1], l[2]).unwrap();
        for k in 0..3 {
            assert!((d[k] - 0.5 * l[k] / a[k].tan()).abs() < 1e-12, "{d:?}");
        }
    }

    /// Four disjoint circles orthogonal to the unit circle, centres at the given angles and
    /// distances from its centre.
    fn orthogonal_quad(at: [(f64, f64); 4]) -> ([[f64; 2]; 4], [f64; 4]) {
        let c = at.map(|(t, d)| [d * t.cos(), d * t.sin()]);
        let r = at.map(|(_, d)| (d * d - 1.0f64).sqrt());
        (c, r)
    }

    #[test]
    fn at_a_weighted_delaunay_tie_the_flip_is_the_euclidean_diagonal() {
        // p, r, q, s counter-clockwise around the unit circle: diagonal pq, new diagonal rs. All
        // four circles are orthogonal to it, so both triangles have the same power centre.
        let (c, r) = orthogonal_quad([(0.0, 1.3), (2.9, 1.2), (1.4, 1.25), (4.5, 1.35)]);
        let [p, q, rr, s] = [0, 1, 2, 3];
        let dist = |a: usize, b: usize| ((c[a][0] - c[b][0]).powi(2) + (c[a][1] - c[b][1]).powi(2)).sqrt();
        let inv = |a: usize, b: usize| inversive_distance(dist(a, b), r[a], r[b]);
        for (a, b) in [(p, q), (q, rr), (rr, p), (p, s), (s, q), (rr, s)] {
            assert!(inv(a, b) > 1.0, "circles {a} and {b} overlap");
        }
        let flipped = flipped_inversive_distance(inv(p, q), inv(q, rr), inv(rr, p), inv(p, s), inv(s, q)).unwrap();
        assert!((flipped - inv(rr, s)).abs() < 1e-12 * inv(rr, s), "{flipped} vs {}", inv(rr, s));
        // And the power distances to pq from both sides cancel there.
        let l1 = [dist(p, q), dist(q, rr), dist(rr, p)];
        let l2 = [dist(q, p), dist(p, s), dist(s, q)];
        let d1 = power_distances([r[p], r[q], r[rr]], l1).unwrap()[0];
        let d2 = power_distances([r[q], r[p], r[s]], l2).unwrap()[0];
        assert!((d1 + d2).abs() < 1e-12, "{d1} + {d2}");
    }

    #[test]
    fn flipping_back_restores_the_inversive_distance() {
        // The quad p q r s flipped to r s, then s r flipped back: the new quad of rs has
        // diagonal rs, sides s→p? The four sides are the same; its diagonal comes back to pq.
        let (pq, qr, rp, ps, sq) = (3.0, 2.2, 5.5, 1.7, 4.1);
        let rs = flipped_inversive_distance(pq, qr, rp, ps, sq).unwrap();
        // Quad of rs: diagonal rs, opposite corners p and q; with a = r→s the sides are
        // s→p (ps), p→r (rp) on one side and r→q (qr), q→s (sq) on the other.
        let back = flipped_inversive_distance(rs, ps, rp, qr, sq).unwrap();
        assert!((back - pq).abs() < 1e-12 * pq, "{back} vs {pq}");
        assert_eq!(flipped_inversive_distance(0.5, qr, rp, ps, sq), None);
    }
}
