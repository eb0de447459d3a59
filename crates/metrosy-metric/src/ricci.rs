//! Discrete Ricci flow with inversive-distance circle packings (Chow–Luo 2003; Jin, Kim, Luo,
//! Gu 2008; Yang, Guo, Luo, Hu, Gu 2009), solved by Newton's method, by default on the weighted
//! Delaunay triangulation of the decorated surface at every trial (Bobenko, Lutz 2023; the
//! flows with surgery of Xu, Zheng 2023).
//!
//! Every vertex carries a circle of radius `r_i = e^{u_i} γ_i`; an edge's length is that of two
//! circles at fixed inversive distance, `ℓ_ij² = r_i² + r_j² + 2 r_i r_j I_ij`, with
//! `I_ij = (ℓ_ij² − γ_i² − γ_j²) / (2 γ_i γ_j)` from the input lengths so that `u = 0` reproduces
//! them. The initial radii are `γ_i = ⅓ min_j ℓ_ij` (a third of the shortest incident edge):
//! neighbouring circles are then disjoint, `I_ij > 1`, the regime where inversive-distance
//! packings are rigid (Guo 2011; Luo 2011) and the decorated surface is a hyperbolic surface
//! glued from right-angled hexagons ([`crate::inversive`]).
//!
//! The Jacobian of the curvature is a Laplacian: `∂K_i/∂u_j = −w_ij`, `∂K_i/∂u_i = Σ_j w_ij`,
//! with the power-centre weights `w_ij = (d_ij^k + d_ij^l) / ℓ_ij`, `d_ij^k` the signed distance
//! from the power centre of triangle `ijk` (the point of equal power with respect to its three
//! circles) to edge `ij`. It is symmetric, so `K − K̂` is the gradient of the Ricci energy
//! `∫ Σ (K_i − K̂_i) du_i`, which has no closed form here: the line search is a backtracking on
//! the residual norm, keeping every triangle valid.
//!
//! On the input triangulation ([`crate::Flips::None`]) a target whose metric would need a
//! degenerate triangle stops the flow ([`MetricError::DegenerateTriangles`]). With flips
//! ([`crate::Flips::Delaunay`], the default) the triangulation is first made Delaunay by
//! Euclidean flips (the input metric kept; then every edge is at least the distance to either
//! end's nearest vertex, three radii, so every `I > 1`) and weighted Delaunay (the power-centre
//! weights `w ≥ 0`) by Euclidean flips at `u = 0`, which fixes the decorated surface; before
//! every evaluation it is made weighted Delaunay at the trial factors by flips that keep that
//! surface ([`crate::inversive::flipped_inversive_distance`]); the weighted Delaunay test is
//! written in a closed form that stays defined where a triangle breaks the triangle inequality
//! (`InversiveDistance::delaunay_value`: a test that needed valid triangles, flipping the long
//! side of the others, cycled on venus_100k). The weights are then non-negative and the
//! Hessian positive definite; the metric is carried back to the input triangulation as for
//! vertex scaling.

use crate::cetm::DELAUNAY_TOLERANCE;
use crate::delaunay::{IntrinsicTriangulation, carry_back, edge};
use crate::error::MetricError;
use crate::finish::on_input;
use crate::inversive::{flipped_inversive_distance, inversive_distance, length, power_distances};
use crate::metric::{ConeMetric, IterationRecord, Method};
use crate::newton::{Run, Solve, newton};
use crate::options::{Flips, NewtonOptions};
use crate::scheme::{FaceState, Model};
use crate::setup::Setup;
use crate::spec::ConeSpec;
use metrosy_mesh::intrinsic::{check_triangles, triangle_angles};
use metrosy_mesh::{EdgeData, HalfedgeMesh};

/// The inversive-distance scheme: initial radii `γ`; the triangulation's coordinates are the
/// inversive distances.
#[derive(Clone, Debug)]
pub(crate) struct InversiveDistance {
    pub gamma: Vec<f64>,
}

impl InversiveDistance {
    /// The radius of vertex `i` at `u`.
    fn radius(&self, i: usize, u: &[f64]) -> f64 {
        u[i].exp() * self.gamma[i]
    }

    /// Radii `γ_i = ⅓ min` of the lengths of the edges at `i` (1 at a vertex without edges).
    fn from_lengths(tri: &IntrinsicTriangulation, lengths: &[f64]) -> Self {
        let mut gamma = vec![f64::INFINITY; tri.num_vertices()];
        for (e, &l) in lengths.iter().enumerate() {
            for v in tri.edge_vertices(e) {
                gamma[v] = gamma[v].min(l / 3.0);
            }
        }
        for g in &mut gamma {
            if !g.is_finite() {
                *g = 1.0; // unreferenced: no edge uses it
            }
        }
        Self { gamma }
    }

    /// Replaces the coordinates of `tri` (lengths `lengths`) by inversive distances.
    fn decorate(&self, tri: &mut IntrinsicTriangulation, lengths: &[f64]) {
        for (e, &l) in lengths.iter().enumerate() {
            let [i, j] = tri.edge_vertices(e);
            tri.coordinate[e] = inversive_distance(l, self.gamma[i], self.gamma[j]);
        }
    }

    /// Whether `e` fails the weighted Delaunay test beyond rounding (a `NaN` test, from overflowing
    /// radii, asks for nothing: such a trial is rejected by its invalid triangles).
    fn must_flip(&self, tri: &IntrinsicTriangulation, e: usize, u: &[f64]) -> bool {
        self.delaunay_value(tri, e, u) < -DELAUNAY_TOLERANCE
    }

    /// The weighted Delaunay test of interior edge `e` at `u` (scale-free; negative when `e`
    /// must flip): `cos φ_r + cos φ_s`, where `φ_r` is the angle between the line of `e` and
    /// the circle orthogonal to the three vertex circles of triangle `pqr` (at the two points
    /// that every circle orthogonal to `p`'s and `q`'s circles passes through), so that
    /// `d_r + d_s ≥ 0` for the power centres' distances `d = h cot φ` is `φ_r + φ_s ≤ π`.
    /// Written as `cos φ = N ℓ_pq / sqrt(16 A² h² + N² ℓ_pq²)` (`A` the area, `h` half the
    /// distance between those two points, `N` a polynomial in squared lengths and radii), whose
    /// root is `2 r_p r_q r_r sqrt(−G)` with `G = 1 − ΣI² − 2 Π I` the Gram determinant of the
    /// triangle's inversive distances (negative for any three `I > 1`; checked numerically), it
    /// is defined for every `u`, also where a triangle breaks the triangle inequality: the
    /// analogue of Gillespie–Springborn–Crane's test for Penner coordinates, and a tie exactly
    /// where the flip is Euclidean.
    fn delaunay_value(&self, tri: &IntrinsicTriangulation, e: usize, u: &[f64]) -> f64 {
        let [a, a1, a2, _, b1, b2] = tri.quad(e);
        let vertex = |h: u32| tri.tail[h as usize] as usize;
        let (p, q, r, s) = (vertex(a), vertex(a1), vertex(a2), vertex(b2));
        let i = [a, a1, a2, b1, b2].map(|h| tri.coordinate[edge(h)]);
        let radius = [p, q, r, s].map(|v| self.radius(v, u));
        // Triangle p q t with inversive distances pq, pt, qt.
        let side = |rt: f64, pt: f64, qt: f64| {
            let (rp, rq) = (radius[0], radius[1]);
            let sq = |i: f64, x: f64, y: f64| x * x + y * y + 2.0 * x * y * i;
            let (l, lpt, lqt) = (sq(i[0], rp, rq), sq(pt, rp, rt), sq(qt, rq, rt));
            let n = lpt + rp * rp - rt * rt - (l + rp * rp - rq * rq) * (l + lpt - lqt) / (2.0 * l);
            let gram = 1.0 - i[0] * i[0] - pt * pt - qt * qt - 2.0 * i[0] * pt * qt;
            n * l.sqrt() / (2.0 * rp * rq * rt * (-gram).sqrt())
        };
        // In p q r: pt = rp, qt = qr; in p q s: pt = ps, qt = sq.
        side(radius[2], i[2], i[1]) + side(radius[3], i[3], i[4])
    }
}

impl Model for InversiveDistance {
    fn has_energy(&self) -> bool {
        false
    }

    fn edge(&self, tri: &IntrinsicTriangulation, e: usize, u: &[f64]) -> (f64, f64) {
        let [i, j] = tri.edge_vertices(e);
        let l = length(tri.coordinate[e], self.radius(i, u), self.radius(j, u));
        (l, 2.0 * l.ln())
    }

    fn face(&self, face: &FaceState, _: bool) -> ([f64; 3], f64) {
        let FaceState { v, u, l, .. } = *face;
        let r = [0, 1, 2].map(|k| u[k].exp() * self.gamma[v[k]]);
        let d = power_distances(r, l).unwrap_or([f64::NAN; 3]);
        ([d[0] / l[0], d[1] / l[1], d[2] / l[2]], f64::NAN)
    }

    fn flip(&self, tri: &IntrinsicTriangulation, e: usize, u: &[f64]) -> Option<f64> {
        if !self.must_flip(tri, e, u) {
            return None;
        }
        let [a, a1, a2, _, b1, b2] = tri.quad(e);
        let i = [a, a1, a2, b1, b2].map(|h| tri.coordinate[edge(h)]);
        flipped_inversive_distance(i[0], i[1], i[2], i[3], i[4])
    }
}

/// The Euclidean flip of the decorated input at `u = 0`: the new diagonal's inversive distance
/// from its straight length, when `e` is not weighted Delaunay and its quad is convex (so the
/// two new triangles are the quad's).
fn euclidean_flip(model: &InversiveDistance, tri: &IntrinsicTriangulation, e: usize, u: &[f64]) -> Option<f64> {
    if !model.must_flip(tri, e, u) {
        return None;
    }
    let [a, a1, a2, _, b1, b2] = tri.quad(e);
    let [pq, qr, rp, ps, sq] = [a, a1, a2, b1, b2].map(|h| model.edge(tri, edge(h), u).0);
    let radii = [a, a1, a2, b2].map(|h| model.radius(tri.tail[h as usize] as usize, u));
    let near = triangle_angles(pq, qr, rp)?;
    let far = triangle_angles(pq, ps, sq)?;
    // Corners at p: opposite qr in pqr (index 1) and opposite sq in qps (index 2); at q: opposite
    // rp (index 2) and opposite ps (index 1).
    if near[1] + far[2] >= std::f64::consts::PI || near[2] + far[1] >= std::f64::consts::PI {
        return None;
    }
    let angle_at_p = near[1] + far[2];
    let diagonal = (rp * rp + ps * ps - 2.0 * rp * ps * angle_at_p.cos()).max(0.0).sqrt();
    let i = inversive_distance(diagonal, radii[2], radii[3]);
    (i > 1.0).then_some(i)
}

/// Discrete Ricci flow: the inversive-distance circle packing metric (same inversive distances
/// as the input, or the same decorated surface with flips) whose curvature is the spec's, to
/// `options.tolerance` (or stalled at round-off, as for [`crate::vertex_scaling`]).
/// [`cone_metric`](crate::cone_metric) with [`Method::RicciFlow`] does the same and reports every
/// Newton step.
///
/// `ConeMetric::u` holds `log(r_i / γ_i)`. Without flips the errors are those of
/// [`crate::vertex_scaling`]; with flips a flow that cannot reach the target fails with
/// [`MetricError::RicciFlow`], which names the cause and points to vertex scaling.
pub fn ricci_flow(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    spec: &ConeSpec,
    options: &NewtonOptions,
) -> Result<ConeMetric, MetricError> {
    solve(mesh, lengths, spec, options, &mut |_| {})
}

/// [`ricci_flow`], calling `progress` with the initial state and after every Newton step.
pub(crate) fn solve(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    spec: &ConeSpec,
    options: &NewtonOptions,
    progress: &mut dyn FnMut(&IterationRecord),
) -> Result<ConeMetric, MetricError> {
    spec.validate(mesh)?;
    check_triangles(mesh, lengths)?;
    let setup = Setup::new(mesh, spec);
    let flips = options.flips == Flips::Delaunay;
    // With flips, every failure but bad input says why and points to vertex scaling.
    let wrap = |cause: MetricError| match cause {
        MetricError::Option { .. } | MetricError::Spec(_) | MetricError::Input(_) => cause,
        cause if flips => MetricError::RicciFlow { cause: Box::new(cause) },
        cause => cause,
    };
    let solve = if flips { decorated_delaunay(mesh, lengths).map_err(wrap)? } else { decorated_input(mesh, lengths) };
    let Run { solve, state, record } = newton(solve, &setup, options, progress).map_err(wrap)?;
    let metric = if flips {
        let lengths = state.lengths.clone();
        let mut metric = carry_back(mesh, &setup, solve.tri, state, Method::RicciFlow).map_err(wrap)?;
        if let Some(tri) = metric.intrinsic.as_mut() {
            // The public length methods read vertex-scaling coordinates: give them the metric's.
            tri.coordinate = lengths.iter().map(|l| 2.0 * l.ln()).collect();
        }
        metric
    } else {
        on_input(mesh, &setup, state, Method::RicciFlow)
    };
    record.conclude(metric).map_err(wrap)
}

/// The input triangulation with inversive distances and radii from its lengths.
fn decorated_input(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Solve<InversiveDistance> {
    let mut tri = IntrinsicTriangulation::new(mesh, lengths);
    let model = InversiveDistance::from_lengths(&tri, lengths.as_slice());
    model.decorate(&mut tri, lengths.as_slice());
    Solve { tri, model, flips: false }
}

/// The weighted Delaunay triangulation of the decorated input (module docs).
fn decorated_delaunay(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Result<Solve<InversiveDistance>, MetricError> {
    let mut tri = IntrinsicTriangulation::new(mesh, lengths);
    let cap = 100 * tri.num_edges() + 1000;
    let zeros = vec![0.0; mesh.num_vertices()];
    tri.make_delaunay(&zeros, crate::delaunay::FlipKind::Euclidean, DELAUNAY_TOLERANCE, cap)
        .ok_or(MetricError::FlipLimit { flips: cap })?;
    let current: Vec<f64> = (0..tri.num_edges()).map(|e| tri.length(e, &zeros)).collect();
    let model = InversiveDistance::from_lengths(&tri, &current);
    model.decorate(&mut tri, &current);
    tri.flip_while(cap, |tri, e| euclidean_flip(&model, tri, e, &zeros))
        .ok_or(MetricError::FlipLimit { flips: cap })?;
    Ok(Solve { tri, model, flips: true })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::newton::tests::{closed_setup, hessian_error_on, pseudo_random};
    use metrosy_mesh::shapes;

    #[test]
    fn zero_factor_reproduces_the_input() {
        let mesh = crate::delaunay::tests::jittered_sphere(3, 0.12, 7);
        let lengths = mesh.edge_lengths();
        let (_, setup) = closed_setup(&mesh);
        let plain = decorated_input(&mesh, &lengths);
        let state = plain.evaluate(&setup, vec![0.0; mesh.num_vertices()]);
        for (e, &l) in lengths.iter() {
            assert!((state.lengths[e.index()] - l).abs() <= 1e-12 * l);
        }
        assert!(plain.tri.coordinate.iter().all(|&i| i > 1.0));
        // After the Delaunay and weighted Delaunay flips the metric is still the input's: every
        // input edge's chord has its length, every angle sum its value.
        let flipped = decorated_delaunay(&mesh, &lengths).unwrap();
        assert!(flipped.tri.flips() > 0);
        assert!(flipped.tri.coordinate.iter().all(|&i| i > 1.0));
        let at_zero = flipped.evaluate(&setup, vec![0.0; mesh.num_vertices()]);
        let chords = flipped.tri.correspondence.chord_ends(&flipped.tri, &at_zero.lengths);
        for (e, &l) in lengths.iter() {
            assert!((chords[e.index()].0 - l).abs() <= 1e-11 * l, "{e}");
        }
        for (a, b) in at_zero.angle_sum.iter().zip(&state.angle_sum) {
            assert!((a - b).abs() < 1e-11);
        }
    }

    #[test]
    fn hessian_is_the_power_centre_laplacian() {
        // dK_i/du_j = −w_ij and dK_i/du_i = Σ_j w_ij, checked by central differences.
        for (mesh, seed) in [(shapes::icosphere(2), 5), (shapes::torus(3.0, 1.2, 14, 9), 6)] {
            let lengths = mesh.edge_lengths();
            let (_, setup) = closed_setup(&mesh);
            let solve = decorated_input(&mesh, &lengths);
            let n = mesh.num_vertices();
            let u = pseudo_random(n, seed, 0.2);
            let dir = pseudo_random(n, seed + 10, 1.0);
            let err = hessian_error_on(&solve.model, &solve.tri, &setup, &u, &dir);
            assert!(err < 1e-6, "relative error {err}");
        }
    }

    #[test]
    fn flips_at_other_factors_keep_the_decorated_surface() {
        // Flip to the weighted Delaunay triangulation far away, then back at u: the same metric
        // as before (the hyperideal flip does not depend on the radii; a Euclidean flip at the
        // far factors would have changed the surface).
        let mesh = crate::delaunay::tests::jittered_sphere(2, 0.08, 13);
        let (_, setup) = closed_setup(&mesh);
        let mut solve = decorated_delaunay(&mesh, &mesh.edge_lengths()).unwrap();
        let n = mesh.num_vertices();
        let u = pseudo_random(n, 3, 0.1);
        solve.prepare(&u).unwrap();
        let before = solve.evaluate(&setup, u.clone());
        assert!(before.invalid.is_empty());
        assert!(before.weights.iter().all(|&w| w >= -1e-9), "weighted Delaunay: no negative weight");
        let flips = solve.tri.flips();
        let far = pseudo_random(n, 4, 1.5);
        solve.prepare(&far).unwrap();
        assert!(solve.tri.flips() > flips, "the far factors need other edges");
        solve.prepare(&u).unwrap();
        let after = solve.evaluate(&setup, u.clone());
        for (a, b) in after.angle_sum.iter().zip(&before.angle_sum) {
            assert!((a - b).abs() < 1e-10, "{a} vs {b}");
        }
        // And the Hessian is still the power-centre Laplacian on the flipped triangulation.
        let dir = pseudo_random(n, 8, 1.0);
        let err = hessian_error_on(&solve.model, &solve.tri, &setup, &u, &dir);
        assert!(err < 1e-6, "relative error {err}");
    }

    #[test]
    fn weighted_delaunay_test_is_the_power_centre_test_on_valid_triangles() {
        // Where both triangles of an edge are valid, the closed form is cos φ_r + cos φ_s of the
        // power centres, and has the sign of the sum of their distances to the edge.
        let mesh = crate::delaunay::tests::jittered_sphere(2, 0.1, 17);
        let solve = decorated_input(&mesh, &mesh.edge_lengths());
        let u = pseudo_random(mesh.num_vertices(), 9, 1.0);
        let (mut agree, mut valid) = (0, 0);
        for e in 0..solve.tri.num_edges() {
            let [a, a1, a2, _, b1, b2] = solve.tri.quad(e);
            let l = [a, a1, a2, b1, b2].map(|h| solve.model.edge(&solve.tri, edge(h), &u).0);
            let r = [a, a1, a2, b2].map(|h| solve.model.radius(solve.tri.tail[h as usize] as usize, &u));
            let near = power_distances([r[0], r[1], r[2]], [l[0], l[1], l[2]]);
            let far = power_distances([r[1], r[0], r[3]], [l[0], l[3], l[4]]);
            let (Some(d1), Some(d2)) = (near, far) else { continue };
            valid += 1;
            let sum = d1[0] + d2[0];
            let value = solve.model.delaunay_value(&solve.tri, e, &u);
            // The same value from the power centres: cos φ = d / sqrt(h² + d²), with h half the
            // distance between the two points all circles orthogonal to p's and q's pass through.
            let cx = (l[0] * l[0] + r[0] * r[0] - r[1] * r[1]) / (2.0 * l[0]);
            let h2 = cx * cx - r[0] * r[0];
            let cos = |d: f64| d / (h2 + d * d).sqrt();
            let direct = cos(d1[0]) + cos(d2[0]);
            assert!((value - direct).abs() < 1e-8 * (1.0 + direct.abs()), "edge {e}: {value} vs {direct}");
            if sum.abs() > 1e-9 * l[0] {
                assert_eq!(value > 0.0, sum > 0.0, "edge {e}: {value} vs {sum}");
                agree += 1;
            }
        }
        assert!(agree > valid / 2, "{agree} of {valid}");
        // Some edges are not weighted Delaunay at these factors.
        assert!((0..solve.tri.num_edges()).any(|e| solve.model.must_flip(&solve.tri, e, &u)));
    }
}
