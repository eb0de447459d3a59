//! Low-distortion cones (Ben-Chen, Gotsman, Bunin 2008, greedy): the flat metric with cones at
//! the vertices chosen so far is the linear scaling `L u = −K` with `u = 0` at the cones (the
//! cotan Laplacian `L`, angle defects `K`); the next cone goes where `|u|` — the log of the
//! length scaling, the distortion — is largest, until it is at most the bound. With a
//! separation, no cone goes within that distance of another (the bound is then met outside
//! those discs). The cones'
//! curvatures `K̂_c = K_c + (L u)_c` (they sum to 2πχ) are then rounded to multiples of 2π/N with
//! Gauss–Bonnet kept exactly.

use super::rounding::{self, Greens, RoundedScale};
use super::{ConeError, ConeOptions};
use crate::metric_view::MetricView;
use metrosy_mesh::{EdgeData, SurfaceMesh, VertexData, VertexId, dijkstra, intrinsic};
use metrosy_sparse::SpdSolver;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::TAU;

/// The low-distortion cones and what their placement measured.
pub(crate) struct Placed {
    /// `(v, k)` (curvature `2πk/N`), in vertex order.
    pub cones: Vec<(VertexId, i32)>,
    /// The largest |u| left before rounding.
    pub worst: f64,
    /// On one closed component: the log scale of the rounded cones' metric.
    pub rounding: Option<RoundedScale>,
}

/// The low-distortion cones (module docs).
pub(crate) fn low_distortion(
    mesh: &SurfaceMesh,
    view: &MetricView,
    options: &ConeOptions,
    max_log_scale: f64,
    min_separation: f64,
) -> Result<Placed, ConeError> {
    let (n, max_k) = (options.n, options.max_k);
    let Some(Greedy { cones, u, weights, worst, u0, greens }) =
        greedy(mesh, view, max_log_scale, options.max_cones, min_separation)?
    else {
        return Ok(Placed { cones: Vec::new(), worst: 0.0, rounding: None });
    };
    let defects = view.defects();
    // K̂_c = K_c + (L u)_c at the cones.
    let mut lu = mesh.vertex_data(0.0);
    for e in mesh.edges() {
        let h = mesh.edge_halfedge(e);
        let (i, j) = (mesh.tail(h), mesh.head(h));
        let d = weights[e] * (u[i.index()] - u[j.index()]);
        lu[i] += d;
        lu[j] -= d;
    }
    let unit = TAU / f64::from(n);
    let mut rounded: Vec<(VertexId, i32, f64)> = cones
        .iter()
        .map(|&c| {
            let x = (defects[c] + lu[c]) / unit;
            let k = (x.round() as i32).min(max_k);
            (c, k, x - f64::from(k))
        })
        .collect();
    // Gauss–Bonnet exactly on a closed surface: Σ k = N χ, moving the cones whose rounding left
    // the most behind.
    let closed = mesh.boundary_loops().is_empty();
    if closed {
        let want = i64::from(n) * mesh.euler_characteristic();
        let mut have: i64 = rounded.iter().map(|r| i64::from(r.1)).sum();
        while have != want {
            let up = want > have;
            // Never above the cap: a closed surface's Σ k = Nχ ≤ 2N is reached below it by the
            // cones not at the cap (there is one, or Σ k would be at least 2·max_k).
            let Some(pick) = rounded
                .iter_mut()
                .filter(|r| !up || r.1 < max_k)
                .max_by(|a, b| if up { a.2.total_cmp(&b.2) } else { b.2.total_cmp(&a.2) })
            else {
                return Err(ConeError::Capped { max_k, cones: cones.len() });
            };
            pick.1 += if up { 1 } else { -1 };
            pick.2 -= if up { 1.0 } else { -1.0 };
            have += if up { 1 } else { -1 };
        }
    }
    // Then, on one closed component (where the pinned first cone takes what Gauss–Bonnet leaves),
    // the integers that keep the rounded metric smallest ([`rounding`]) if the nearest multiples
    // leave it beyond the bound.
    let mut rounded_scale = None;
    if closed && mesh.components().components.len() == 1 {
        let areas = metrosy_mesh::lumped_mass(mesh, &intrinsic::face_areas(mesh, view.lengths())?);
        let greens = Greens { u0: &u0, g: &greens, areas: areas.as_slice() };
        let start: Vec<i32> = rounded.iter().map(|r| r.1).collect();
        let sum = i64::from(n) * mesh.euler_characteristic();
        let r = rounding::round(&greens, &start, sum, unit, max_k, max_log_scale);
        for (c, k) in rounded.iter_mut().zip(r.k) {
            c.1 = k;
        }
        rounded_scale = Some(r.scale);
    }
    let mut out: Vec<(VertexId, i32)> = rounded.into_iter().filter(|r| r.1 != 0).map(|r| (r.0, r.1)).collect();
    out.sort();
    Ok(Placed { cones: out, worst, rounding: rounded_scale })
}

/// The greedy's result: the cones in the order chosen, the log scale `u` of the linear scaling
/// with them (0 at the cones), the Laplacian's (floored) weights, the largest `|u|`, and for the
/// rounding the scaling pinned at the first cone alone and the Green's function `L₀⁻¹ e_c` of
/// every later cone.
struct Greedy {
    cones: Vec<VertexId>,
    u: Vec<f64>,
    weights: EdgeData<f64>,
    worst: f64,
    u0: Vec<f64>,
    greens: Vec<Vec<f64>>,
}

/// The greedy placement (module docs); `None` without interior vertices.
fn greedy(
    mesh: &SurfaceMesh,
    view: &MetricView,
    max_log_scale: f64,
    max_cones: usize,
    min_separation: f64,
) -> Result<Option<Greedy>, ConeError> {
    let defects = view.defects();
    let interior: Vec<VertexId> = mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)).collect();
    let Some(&first) = interior.iter().max_by(|a, b| defects[**a].abs().total_cmp(&defects[**b].abs())) else {
        return Ok(None);
    };
    // Boundary vertices are free (natural boundary): only interior vertices become cones.
    let mut cones = vec![first];
    let mut is_cone = mesh.vertex_data(false);
    is_cone[first] = true;
    let rhs: Vec<f64> = mesh.vertices().map(|v| if mesh.is_interior_vertex(v) { -defects[v] } else { 0.0 }).collect();
    // One factorization, pinned at the first cone; every further cone c is a Lagrange multiplier
    // λ_c on the right-hand side (u = L₀⁻¹(b + Σ λ_c e_c) with u_c = 0), found from the small
    // dense system of the Green's function's values between the cones: two solves per cone
    // instead of a factorization.
    let (solver, weights) = cotan_system(mesh, view, first)?;
    let solve = |b: &[f64]| solver.solve(b).map_err(|_| ConeError::Factorization);
    let u0 = solve(&rhs)?;
    let mut near = mesh.vertex_data(false);
    mark_near(mesh, view, first, min_separation, &mut near);
    // Green's function values G[i][j] = g_j(c_i) between the cones after the first.
    let mut green: Vec<Vec<f64>> = Vec::new();
    let mut greens: Vec<Vec<f64>> = Vec::new();
    let mut u = u0.clone();
    let worst = loop {
        let next = interior
            .iter()
            .copied()
            .filter(|&v| !is_cone[v] && !near[v])
            .max_by(|a, b| u[a.index()].abs().total_cmp(&u[b.index()].abs()));
        let worst = next.map_or(0.0, |v| u[v.index()].abs());
        let Some(v) = next.filter(|_| worst > max_log_scale && cones.len() < max_cones) else { break worst };
        is_cone[v] = true;
        cones.push(v);
        mark_near(mesh, view, v, min_separation, &mut near);
        let mut e = vec![0.0; rhs.len()];
        e[v.index()] = 1.0;
        let g = solve(&e)?;
        let later = &cones[1..];
        for (row, &c) in green.iter_mut().zip(later) {
            row.push(g[c.index()]);
        }
        green.push(later.iter().map(|c| g[c.index()]).collect());
        let m = later.len();
        let matrix = DMatrix::from_fn(m, m, |i, j| green[i][j]);
        let target = DVector::from_iterator(m, later.iter().map(|c| -u0[c.index()]));
        let lambda = matrix.cholesky().ok_or(ConeError::Factorization)?.solve(&target);
        let mut b = rhs.clone();
        for (c, l) in later.iter().zip(lambda.iter()) {
            b[c.index()] += l;
        }
        u = solve(&b)?;
        greens.push(g);
    };
    // The bound is met outside the separation discs; what the report says is the largest |u|
    // anywhere.
    let worst = interior.iter().map(|v| u[v.index()].abs()).fold(worst, f64::max);
    Ok(Some(Greedy { cones, u, weights, worst, u0, greens }))
}

/// The cotan Laplacian of `view`, pinned at `pin` and factorized, and its weights. Negative cotan
/// weights (non-Delaunay edges) would make it indefinite; for choosing where the distortion is, a
/// small positive floor is as good and keeps the solve definite.
pub(super) fn cotan_system(
    mesh: &SurfaceMesh,
    view: &MetricView,
    pin: VertexId,
) -> Result<(SpdSolver, EdgeData<f64>), ConeError> {
    let angles = intrinsic::corner_angles(mesh, view.lengths())?;
    let weights = intrinsic::floored_cotan_weights(mesh, &angles, 1e-3);
    let solver = SpdSolver::laplacian(mesh, &weights, &[pin.index()]).map_err(|_| ConeError::Factorization)?;
    Ok((solver, weights))
}

/// Marks the vertices within `radius` of `cone` (shortest edge paths) in `near`: no further cone
/// goes there, so that cones stay apart at the output's scale (two cones closer than about one
/// output edge are what the rounding of the quantization folds). A bounded Dijkstra: it visits
/// only the disc it marks.
pub(super) fn mark_near(
    mesh: &SurfaceMesh,
    view: &MetricView,
    cone: VertexId,
    radius: f64,
    near: &mut VertexData<bool>,
) {
    if radius <= 0.0 {
        return;
    }
    // Strictly within: a vertex exactly `radius` away may hold the next cone.
    for (v, d) in dijkstra::within(mesh, view.lengths(), cone, radius) {
        if d < radius || v == cone {
            near[v] = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy_mesh::shapes;

    /// A torus: its curvature changes sign, so that the greedy needs several cones for a tight bound.
    fn torus() -> (SurfaceMesh, MetricView) {
        let mesh = shapes::torus(2.0, 1.0, 48, 24);
        let view = MetricView::of_embedding(&mesh).unwrap();
        (mesh, view)
    }

    /// The greedy's `u` (one factorization and multipliers) is the linear scaling with `u = 0`
    /// at every cone: the residual of `L u = −K` at every other vertex, summed here edge by edge,
    /// vanishes, and `|u|` is within the bound there.
    #[test]
    fn multipliers_give_the_pinned_scaling_within_the_bound() {
        let (mesh, view) = torus();
        let g = greedy(&mesh, &view, 0.05, 400, 0.0).unwrap().unwrap();
        assert!(g.cones.len() >= 3, "{} cones", g.cones.len());
        let mut residual = mesh.vertex_data(0.0);
        for v in mesh.vertices() {
            residual[v] = view.defects()[v];
        }
        for e in mesh.edges() {
            let h = mesh.edge_halfedge(e);
            let (i, j) = (mesh.tail(h), mesh.head(h));
            let d = g.weights[e] * (g.u[i.index()] - g.u[j.index()]);
            residual[i] += d;
            residual[j] -= d;
        }
        for v in mesh.vertices() {
            if g.cones.contains(&v) {
                assert!(g.u[v.index()].abs() < 1e-12, "u = {} at cone {v}", g.u[v.index()]);
            } else {
                assert!(residual[v].abs() < 1e-9, "residual {} at {v}", residual[v]);
                assert!(g.u[v.index()].abs() <= 0.05 + 1e-12);
            }
        }
        assert!(g.worst <= 0.05);
    }

    /// The area-weighted RMS of `u − ū` of the linear scaling `L u = K̂ − K` with the cones
    /// `(v, k)` of curvature `2πk/N`, by the test's own dense solve: cotan weights from the 3D
    /// corner angles (floored at 1e-3 of their mean magnitude, as the placement's are), angle
    /// defects from the positions, lumped areas.
    fn dense_rms(mesh: &SurfaceMesh, cones: &[(VertexId, i32)], n: u32) -> f64 {
        let nv = mesh.num_vertices();
        let mut w = vec![0.0; mesh.num_edges()];
        let mut defect = vec![TAU; nv];
        let mut area = vec![0.0; nv];
        for f in mesh.faces() {
            let vs = mesh.face_vertices(f);
            let p = vs.map(|v| mesh.position(v).coords);
            let a = 0.5 * (p[1] - p[0]).cross(&(p[2] - p[0])).norm();
            for i in 0..3 {
                let (o, x, y) = (p[i], p[(i + 1) % 3], p[(i + 2) % 3]);
                let (ex, ey) = (x - o, y - o);
                defect[vs[i].index()] -= ex.angle(&ey);
                area[vs[i].index()] += a / 3.0;
                // The corner at o faces the edge x–y.
                let h = mesh.face_halfedges(f).into_iter().find(|&h| {
                    let (t, hd) = (mesh.tail(h), mesh.head(h));
                    (t, hd) == (vs[(i + 1) % 3], vs[(i + 2) % 3])
                });
                w[mesh.edge(h.unwrap()).index()] += 0.5 * ex.dot(&ey) / ex.cross(&ey).norm();
            }
        }
        let mean = w.iter().map(|x: &f64| x.abs()).sum::<f64>() / w.len() as f64;
        let mut l = DMatrix::<f64>::zeros(nv, nv);
        for e in mesh.edges() {
            let h = mesh.edge_halfedge(e);
            let (i, j) = (mesh.tail(h).index(), mesh.head(h).index());
            let x = w[e.index()].max(1e-3 * mean);
            l[(i, i)] += x;
            l[(j, j)] += x;
            l[(i, j)] -= x;
            l[(j, i)] -= x;
        }
        let mut b: Vec<f64> = defect.iter().map(|d| -d).collect();
        for &(v, k) in cones {
            b[v.index()] += TAU * f64::from(k) / f64::from(n);
        }
        // Pinned at vertex 0 (the right-hand side sums to zero by Gauss–Bonnet).
        for j in 0..nv {
            l[(0, j)] = 0.0;
        }
        l[(0, 0)] = 1.0;
        b[0] = 0.0;
        let u = l.lu().solve(&DVector::from_vec(b)).unwrap();
        let total: f64 = area.iter().sum();
        let mean_u = u.iter().zip(&area).map(|(x, a)| x * a).sum::<f64>() / total;
        (u.iter().zip(&area).map(|(x, a)| a * (x - mean_u).powi(2)).sum::<f64>() / total).sqrt()
    }

    /// The least-squares rounding keeps Gauss–Bonnet and the cap, and its metric's log scale is
    /// no larger in RMS than that of each cone's nearest multiple — measured by the test's own
    /// dense solve, which also agrees with the RMS reported.
    #[test]
    fn rounding_in_least_squares_keeps_the_metric_smaller_than_the_nearest_multiples() {
        let mesh = shapes::genus_surface(2, 4);
        let view = MetricView::of_embedding(&mesh).unwrap();
        let n = 4;
        let options = ConeOptions::for_order(n).with_max_k(2);
        let placed = low_distortion(&mesh, &view, &options, 0.1, 0.0).unwrap();
        let (cones, scale) = (placed.cones, placed.rounding.expect("one closed component"));
        assert_eq!(cones.iter().map(|c| i64::from(c.1)).sum::<i64>(), i64::from(n) * mesh.euler_characteristic());
        assert!(cones.iter().all(|c| c.1 <= 2), "{cones:?}");
        // The nearest multiples, Gauss–Bonnet kept, from the greedy's curvatures K_c + (L u)_c.
        let g = greedy(&mesh, &view, 0.1, options.max_cones, 0.0).unwrap().unwrap();
        let mut lu = vec![0.0; mesh.num_vertices()];
        for e in mesh.edges() {
            let h = mesh.edge_halfedge(e);
            let (i, j) = (mesh.tail(h).index(), mesh.head(h).index());
            let d = g.weights[e] * (g.u[i] - g.u[j]);
            lu[i] += d;
            lu[j] -= d;
        }
        let unit = TAU / f64::from(n);
        let x: Vec<f64> = g.cones.iter().map(|&c| (view.defects()[c] + lu[c.index()]) / unit).collect();
        let mut nearest: Vec<(VertexId, i32)> = g.cones.iter().zip(&x).map(|(&c, x)| (c, x.round() as i32)).collect();
        let want = i64::from(n) * mesh.euler_characteristic();
        while nearest.iter().map(|c| i64::from(c.1)).sum::<i64>() != want {
            let up = nearest.iter().map(|c| i64::from(c.1)).sum::<i64>() < want;
            let i = (0..x.len())
                .max_by(|&a, &b| {
                    let (ra, rb) = (x[a] - f64::from(nearest[a].1), x[b] - f64::from(nearest[b].1));
                    if up { ra.total_cmp(&rb) } else { rb.total_cmp(&ra) }
                })
                .unwrap();
            nearest[i].1 += if up { 1 } else { -1 };
        }
        // No cone moves beyond ±1 or its nearest multiple.
        for &(v, k) in &cones {
            let s = nearest.iter().find(|c| c.0 == v).map(|c| c.1).unwrap();
            assert!(s.min(-1) <= k && k <= s.max(1), "{v}: {k} from {s}");
        }
        let (ls, near) = (dense_rms(&mesh, &cones, n), dense_rms(&mesh, &nearest, n));
        assert!(ls <= near + 1e-9, "least squares {ls} vs nearest {near}");
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * a.max(1e-3);
        assert!(close(ls, scale.least_squares_rms), "dense {ls} vs reported {}", scale.least_squares_rms);
        assert!(close(near, scale.nearest_rms), "dense {near} vs reported {}", scale.nearest_rms);
        // Kept because the nearest multiples leave the metric beyond the bound 0.1.
        assert!(scale.least_squares && near > 0.1 && scale.max >= scale.least_squares_rms);
        eprintln!("rms {ls} (nearest {near}), {} cones", cones.len());
        // Within the bound the nearest multiples stay.
        let areas = metrosy_mesh::lumped_mass(&mesh, &intrinsic::face_areas(&mesh, view.lengths()).unwrap());
        let greens = Greens { u0: &g.u0, g: &g.greens, areas: areas.as_slice() };
        let start: Vec<i32> = nearest.iter().map(|c| c.1).collect();
        let kept = rounding::round(&greens, &start, want, unit, 2, f64::INFINITY);
        assert!(!kept.scale.least_squares && kept.k == start);
    }

    /// With a separation, no two cones are closer than it along edge paths (measured here by a
    /// plain Dijkstra over all vertices from each cone), and it takes fewer cones than without.
    #[test]
    fn separated_cones_stay_apart() {
        let (mesh, view) = torus();
        let apart = 1.5;
        let free = greedy(&mesh, &view, 0.05, 400, 0.0).unwrap().unwrap();
        let g = greedy(&mesh, &view, 0.05, 400, apart).unwrap().unwrap();
        assert!(g.cones.len() >= 2 && g.cones.len() < free.cones.len(), "{} vs {}", g.cones.len(), free.cones.len());
        let lengths = view.lengths();
        for &c in &g.cones {
            let mut dist = vec![f64::INFINITY; mesh.num_vertices()];
            dist[c.index()] = 0.0;
            let mut done = vec![false; mesh.num_vertices()];
            // O(V²) is fine for the test's 1152 vertices: no heap to share with the code tested.
            for _ in 0..mesh.num_vertices() {
                let Some(v) = (0..dist.len()).filter(|&i| !done[i]).min_by(|&a, &b| dist[a].total_cmp(&dist[b])) else {
                    break;
                };
                done[v] = true;
                for h in mesh.outgoing(VertexId(v as u32)) {
                    let w = mesh.head(h).index();
                    dist[w] = dist[w].min(dist[v] + lengths[mesh.edge(h)]);
                }
            }
            for &d in &g.cones {
                if d != c {
                    assert!(dist[d.index()] >= apart, "cones {c} and {d} are {} apart", dist[d.index()]);
                }
            }
        }
    }
}
