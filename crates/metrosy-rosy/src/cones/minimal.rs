//! Minimal cones: the fewest cones of index ±1/N that Poincaré–Hopf allows (`N|χ|`, every one of
//! the sign of χ; none on a torus), placed where the flat metric's scaling asks for them.
//!
//! Why: a remesh's irregular vertices are its cones, so the fewest cones give the fewest
//! irregular vertices (8 on a genus-2 quad remesh) — but only where they are placed well. The
//! peers' hand-made minimal spec for amphora puts all eight at one end, and its flat metric
//! shrinks that end by e^8.5: a valid remesh with a handful of quads there. Here the cones go
//! one at a time where the linear scaling (Ben-Chen et al. 2008) is most extreme: with the cones
//! chosen so far at their final curvature `κ = sign(χ) 2π/N` and the curvature still to place
//! spread over the surface by area, `L u = K̂ − K` (cotan Laplacian, one factorization); a cone of
//! negative curvature lowers `u` around it, so it goes where `u` is largest, a positive one where
//! it is smallest. No cone goes within [`super::ConeOptions::min_separation`] of another.

use super::ConeError;
use super::distortion::{cotan_system, mark_near};
use crate::metric_view::MetricView;
use metrosy_mesh::{SurfaceMesh, VertexId, intrinsic};
use std::f64::consts::TAU;

/// The minimal cones `(v, k)` in vertex order and the largest `|u|` of the linear scaling with
/// them (the log of the length scaling, after removing its mean); refused on a surface with
/// boundary (its total curvature is not fixed by χ alone) or of several components.
pub(crate) fn minimal(
    mesh: &SurfaceMesh,
    view: &MetricView,
    n: u32,
    min_separation: f64,
) -> Result<(Vec<(VertexId, i32)>, f64), ConeError> {
    if !mesh.boundary_loops().is_empty() {
        return Err(ConeError::Boundary { loops: mesh.num_boundary_loops() });
    }
    // Each closed component has its own χ (and the solve one gauge): one at a time.
    let components = mesh.components().components.len();
    if components > 1 {
        return Err(ConeError::Components { count: components });
    }
    let chi = mesh.euler_characteristic();
    let count = (i64::from(n) * chi).unsigned_abs() as usize;
    let k = if chi > 0 { 1 } else { -1 };
    let kappa = f64::from(k) * TAU / f64::from(n);
    let vertices: Vec<VertexId> = mesh.vertices().filter(|&v| mesh.vertex_faces(v).next().is_some()).collect();
    let Some(&pin) = vertices.first() else {
        return Ok((Vec::new(), 0.0));
    };
    let (solver, _) = cotan_system(mesh, view, pin)?;
    let defects = view.defects();
    let areas = metrosy_mesh::lumped_mass(mesh, &intrinsic::face_areas(mesh, view.lengths())?);
    let mut is_cone = mesh.vertex_data(false);
    let mut near = mesh.vertex_data(false);
    let mut cones = Vec::with_capacity(count);
    let scaling = |cones: &[VertexId], is_cone: &metrosy_mesh::VertexData<bool>| -> Result<Vec<f64>, ConeError> {
        // The curvature not yet at a cone, spread by area over the other vertices.
        let rest = TAU * chi as f64 - kappa * cones.len() as f64;
        let free_area: f64 = vertices.iter().filter(|&&v| !is_cone[v]).map(|&v| areas[v]).sum();
        let mut rhs = vec![0.0; mesh.num_vertices()];
        for &v in &vertices {
            let target = if is_cone[v] { kappa } else { rest * areas[v] / free_area.max(f64::MIN_POSITIVE) };
            rhs[v.index()] = target - defects[v];
        }
        let mut u = solver.solve(&rhs).map_err(|_| ConeError::Factorization)?;
        let mean = vertices.iter().map(|v| u[v.index()]).sum::<f64>() / vertices.len() as f64;
        u.iter_mut().for_each(|x| *x -= mean);
        Ok(u)
    };
    let mut u = scaling(&cones, &is_cone)?;
    while cones.len() < count {
        let pick = vertices
            .iter()
            .copied()
            .filter(|&v| !is_cone[v] && !near[v])
            .max_by(|a, b| (-f64::from(k) * u[a.index()]).total_cmp(&(-f64::from(k) * u[b.index()])));
        // Every vertex within the separation of a cone: the rest go to the farthest ones left.
        let Some(v) = pick.or_else(|| {
            vertices
                .iter()
                .copied()
                .filter(|&v| !is_cone[v])
                .max_by(|a, b| (-f64::from(k) * u[a.index()]).total_cmp(&(-f64::from(k) * u[b.index()])))
        }) else {
            return Err(ConeError::Capped { max_k: 1, cones: cones.len() });
        };
        is_cone[v] = true;
        cones.push(v);
        mark_near(mesh, view, v, min_separation, &mut near);
        u = scaling(&cones, &is_cone)?;
    }
    let worst = vertices.iter().map(|v| u[v.index()].abs()).fold(0.0, f64::max);
    let mut out: Vec<(VertexId, i32)> = cones.into_iter().map(|v| (v, k)).collect();
    out.sort();
    Ok((out, worst))
}
