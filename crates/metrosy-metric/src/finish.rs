//! A solved state on the input triangulation (no flips made) as a [`ConeMetric`].

use crate::metric::{ConeMetric, Convergence, Method, Triangulation};
use crate::scheme::State;
use crate::setup::Setup;
use metrosy_mesh::{EdgeData, FaceId, HalfedgeMesh, VertexData};
use std::f64::consts::{PI, TAU};

/// The metric at `state`, whose triangulation is still the input's (intrinsic edge `e` is input
/// edge `e`, face `f` input face `f`): curvature, and the residual over every targeted vertex.
/// The driver's bookkeeping (iterations, history, convergence) is filled in by the caller.
pub(crate) fn on_input(mesh: &HalfedgeMesh, setup: &Setup, state: State, method: Method) -> ConeMetric {
    let mut curvature = mesh.vertex_data(0.0);
    for v in mesh.vertices() {
        if mesh.is_referenced(v) {
            let total = if mesh.is_boundary_vertex(v) { PI } else { TAU };
            curvature[v] = total - state.angle_sum[v.index()];
        }
    }
    let invalid: Vec<FaceId> = state.invalid.iter().map(|&f| FaceId::new(f)).collect();
    for &f in &invalid {
        for v in mesh.face_vertices(f) {
            curvature[v] = f64::NAN;
        }
    }
    let max_residual = if invalid.is_empty() { setup.max_residual(&state.angle_sum) } else { f64::INFINITY };
    let round_off = state.round_off(setup).all;
    ConeMetric {
        lengths: EdgeData::from_vec(state.lengths),
        u: VertexData::from_vec(state.u),
        curvature,
        max_residual,
        iterations: 0,
        convergence: Convergence::Tolerance,
        round_off,
        history: Vec::new(),
        method,
        triangulation: Triangulation::Input,
        intrinsic: None,
        invalid_faces: invalid,
        corner_angles: None,
        folded_faces: Vec::new(),
        ordering: None,
    }
}
