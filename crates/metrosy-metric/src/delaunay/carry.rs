//! A metric solved on an intrinsic triangulation, carried back to the input triangulation.

use super::triangulation::IntrinsicTriangulation;
use crate::error::MetricError;
use crate::metric::{ConeMetric, Convergence, Method, Triangulation};
use crate::scheme::State;
use crate::setup::Setup;
use metrosy_mesh::intrinsic::{self, triangle_angles};
use metrosy_mesh::{EdgeData, HalfedgeMesh, VertexData};
use std::f64::consts::PI;

/// How far the angle sum of a vertex may move when the metric is carried to the input
/// triangulation (rounding in the developments) before its faces count as folded.
const FOLD_TOLERANCE: f64 = 1e-8;

/// The metric found on the intrinsic triangulation, carried back to the input: each input edge
/// gets its chord's length and each input corner the signed angle between its two chords. Where
/// every chord triangle is a positive triangle these are its angles and the lengths alone carry
/// the metric; where one folds (a long, bent input face), the signed angles still add up to the
/// cone angles and give the connection ([`ConeMetric::corner_angles`]).
///
/// `state` must have been evaluated on `tri` as it is. The driver's bookkeeping (iterations,
/// history, convergence) is filled in by the caller.
pub(crate) fn carry_back(
    mesh: &HalfedgeMesh,
    setup: &Setup,
    tri: IntrinsicTriangulation,
    state: State,
    method: Method,
) -> Result<ConeMetric, MetricError> {
    let ends = tri.correspondence.chord_ends(&tri, &state.lengths);
    let Some((theta, total)) = tri.angle_coordinates(&state.lengths) else {
        // Not after an accepted step (every intrinsic triangle was valid there).
        let residual = state.max_free_residual(setup);
        return Err(MetricError::DegenerateTriangles { faces: Vec::new(), residual, iterations: 0 });
    };
    let lengths = EdgeData::from_vec(ends.iter().map(|c| c.0).collect());
    let mut corner_angles = mesh.halfedge_data(0.0);
    let mut folded = Vec::new();
    for f in mesh.faces() {
        let hs = mesh.face_halfedges(f);
        let mut fold = false;
        for h in hs {
            let a = mesh.tail(h).index();
            let prev = mesh.prev(h);
            // Chords leaving a: along h (a is its tail), and along prev (a is its head).
            let out = ends[mesh.edge(h).index()].1[usize::from(mesh.edge_halfedge(mesh.edge(h)) != h)];
            let back = ends[mesh.edge(prev).index()].1[usize::from(mesh.edge_halfedge(mesh.edge(prev)) == prev)];
            let mut between = theta[back.wedge as usize] - theta[out.wedge as usize];
            if mesh.is_interior_vertex(mesh.tail(h)) {
                between = between.rem_euclid(total[a]);
            }
            let angle = between + back.angle - out.angle;
            fold |= !(angle > 0.0 && angle < PI);
            corner_angles[h] = angle;
        }
        let l = hs.map(|h| lengths[mesh.edge(h)]);
        if fold || triangle_angles(l[0], l[1], l[2]).is_none() {
            folded.push(f);
        }
    }
    let sums = intrinsic::angle_sums(mesh, &corner_angles);
    let off: VertexData<bool> = mesh
        .vertices()
        .map(|v| {
            mesh.is_referenced(v)
                && (sums[v] - state.angle_sum[v.index()]).abs().partial_cmp(&FOLD_TOLERANCE)
                    != Some(std::cmp::Ordering::Less)
        })
        .collect();
    if off.as_slice().contains(&true) {
        let faces = mesh.faces().filter(|&f| mesh.face_vertices(f).iter().any(|&v| off[v])).collect();
        return Err(MetricError::InvertedInputFaces {
            faces,
            flips: tri.flips(),
            residual: state.max_free_residual(setup),
        });
    }
    let curvature = intrinsic::curvatures(mesh, &corner_angles);
    let max_residual = setup.max_residual(sums.as_slice());
    let round_off = state.round_off(setup).all;
    Ok(ConeMetric {
        lengths,
        u: VertexData::from_vec(state.u),
        curvature,
        max_residual,
        iterations: 0,
        convergence: Convergence::Tolerance,
        round_off,
        history: Vec::new(),
        method,
        triangulation: Triangulation::IntrinsicDelaunay { flips: tri.flips() },
        intrinsic: Some(Box::new(tri)),
        invalid_faces: Vec::new(),
        corner_angles: (!folded.is_empty()).then_some(corner_angles),
        folded_faces: folded,
        ordering: None,
    })
}
