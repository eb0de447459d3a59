//! Theorem 3.5 on real meshes: in a flat cone metric with cone angles in (π/2)Z the rotation of
//! every generator's general holonomy is a multiple of π/2; in a flat metric without cones it is a
//! pure translation.

use metrosy_holonomy::{BasisOptions, Connection, HomologyBasis, develop, holonomy};
use metrosy_mesh::{SurfaceMesh, VertexId};
use metrosy_metric::{ConeSpec, NewtonOptions, vertex_scaling};
use metrosy_tests::{load_shared_mesh, spread_out};
use std::f64::consts::{FRAC_PI_2, TAU};

/// Distance of `x` from the nearest multiple of `step`.
fn off_grid(x: f64, step: f64) -> f64 {
    (x - (x / step).round() * step).abs()
}

fn flat(mesh: &SurfaceMesh, cones: &[(VertexId, i32)]) -> metrosy_metric::ConeMetric {
    let spec = ConeSpec::from_cones(mesh, cones, 4).unwrap();
    let m = vertex_scaling(mesh, &mesh.edge_lengths(), &spec, &NewtonOptions::default()).expect("flat cone metric");
    assert!(m.max_residual <= 1e-10);
    m
}

#[test]
fn spot_low_with_eight_quarter_cones_has_rotations_in_quarter_turns() {
    let Some(mesh) = load_shared_mesh("spot_low.obj") else { return };
    let cones: Vec<_> = spread_out(&mesh, 8, 7).into_iter().map(|v| (v, 1)).collect();
    let metric = flat(&mesh, &cones);
    let basis =
        HomologyBasis::new(&mesh, &metric.lengths, &BasisOptions::default().with_cones(cones.iter().map(|c| c.0)))
            .unwrap();
    assert_eq!(basis.generators.len(), 8, "genus 0: the loops around the cones");
    let rho = Connection::from_lengths(&mesh, &metric.lengths).unwrap();
    for g in &basis.generators {
        let rotation = holonomy(&rho, &g.dual_loop).unwrap();
        assert!(off_grid(rotation, FRAC_PI_2) < 1e-9, "{:?}: rotation {rotation}", g.kind);
        let motion = develop(&mesh, &metric.lengths, &g.dual_loop).unwrap().holonomy;
        assert!(off_grid(motion.rotation, FRAC_PI_2) < 1e-9, "{:?}: developed rotation {}", g.kind, motion.rotation);
    }
}

#[test]
fn rocker_arm_flat_torus_has_pure_translations() {
    let Some(mesh) = load_shared_mesh("rocker_arm_1250.obj") else { return };
    let metric = flat(&mesh, &[]);
    let basis = HomologyBasis::new(&mesh, &metric.lengths, &BasisOptions::default()).unwrap();
    assert_eq!(basis.handles().count(), 2);
    for g in basis.handles() {
        let motion = develop(&mesh, &metric.lengths, &g.dual_loop).unwrap().holonomy;
        assert!(off_grid(motion.rotation, TAU) < 1e-9, "rotation {}", motion.rotation);
        assert!(motion.translation.norm() > 1e-6, "a handle of a flat torus translates");
    }
}
