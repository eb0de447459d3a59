//! Hatches that follow the shape: principal curvature directions ([`metrosy_mesh::curvature`]: a
//! per-face estimate of the second fundamental form, Rusinkiewicz 2004, averaged with the edge
//! neighbours'), and the paper's editing step — the most anisotropic faces become orientation constraints of
//! the harmonic [`Editor`], which rotates the field by a harmonic function and so keeps every
//! singularity and its index.
//!
//! The editor reads a constraint as the rotation `red₄(φ − θ)` in (−π/4, π/4]; where the field
//! is nearly diagonal to the curvature, neighbouring constraints would read rotations a quarter
//! turn apart and the edit would tear. So the constraints are added in rounds: each round takes
//! the anisotropic faces whose rotation is under π/8, edits, and the next round starts from the
//! edited field, where more faces are within reach.

use crate::HatchError;
pub use metrosy_mesh::curvature::{PrincipalDirections, principal_directions};
use metrosy_mesh::{FaceId, SurfaceMesh, VertexId};
use metrosy_rosy::editor::EditorOptions;
use metrosy_rosy::{Editor, MetricView, RosyField};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, FRAC_PI_8};

/// `x` reduced modulo a quarter turn into `[−π/4, π/4]`.
pub fn quarter_reduced(x: f64) -> f64 {
    x - FRAC_PI_2 * (x / FRAC_PI_2).round()
}

/// Mean over `faces` of the angle between the cross field and the principal cross, radians in
/// `[0, π/4]`.
pub fn mean_angle_to_curvature(field: &RosyField, directions: &PrincipalDirections, faces: &[FaceId]) -> f64 {
    if faces.is_empty() {
        return 0.0;
    }
    let sum: f64 = faces.iter().map(|&f| quarter_reduced(field.angle(f) - directions.angle[f]).abs()).sum();
    sum / faces.len() as f64
}

/// A field edited to follow curvature, and how much closer it follows.
#[derive(Clone, Debug, PartialEq)]
pub struct FollowedCurvature {
    /// The edited field (same singularities and indices).
    pub field: RosyField,
    /// The anisotropic faces (the requested fraction, most anisotropic first).
    pub anisotropic: Vec<FaceId>,
    /// The faces constrained in the last round.
    pub constrained: Vec<FaceId>,
    /// Rounds of editing done.
    pub rounds: usize,
    /// Mean angle to the principal directions on the anisotropic faces, before and after (rad).
    pub angle_before: f64,
    /// See `angle_before`.
    pub angle_after: f64,
}

/// Edits `field` so that it follows the principal directions on the `fraction` (0 … 1] most
/// anisotropic faces farther than `keep_away` (fraction of the diagonal) from the singular
/// vertices `singular`; the topology is kept exactly (each round's edit is checked by the
/// editor; a round that would change it is retried with the more anisotropic half).
pub fn follow_curvature(
    mesh: &SurfaceMesh,
    field: &RosyField,
    singular: &[VertexId],
    fraction: f64,
    keep_away: f64,
) -> Result<FollowedCurvature, HatchError> {
    if !(fraction.is_finite() && fraction > 0.0 && fraction <= 1.0) {
        return Err(HatchError::Option { name: "fraction", value: fraction });
    }
    field.check_mesh(mesh)?;
    let metric = MetricView::of_embedding(mesh).map_err(|e| HatchError::Geometry(e.to_string()))?;
    let directions = principal_directions(mesh);
    let blocked = crate::near_singularities(mesh, singular, keep_away * mesh.bounding_diagonal())?;
    let mut order: Vec<FaceId> =
        mesh.faces().filter(|f| !blocked[f.index()] && directions.anisotropy[*f] > 0.0).collect();
    order.sort_by(|a, b| directions.anisotropy[*b].total_cmp(&directions.anisotropy[*a]));
    let count = ((fraction * mesh.num_faces() as f64).round() as usize).min(order.len());
    order.truncate(count);
    let angle_before = mean_angle_to_curvature(field, &directions, &order);
    let mut current = field.clone();
    let mut constrained = Vec::new();
    let mut rounds = 0;
    // Round 0: one constraint, so a constant rotation per component — by the anisotropy-weighted
    // circular mean of the quarter-turn misalignment — which brings a field that is diagonal to
    // the curvature almost everywhere within reach of the rounds below.
    if let Some(&f0) = order.first() {
        let (mut c, mut s) = (0.0, 0.0);
        for &f in &order {
            let d = 4.0 * (directions.angle[f] - current.angle(f));
            c += directions.anisotropy[f] * d.cos();
            s += directions.anisotropy[f] * d.sin();
        }
        let turn = 0.25 * s.atan2(c);
        let mut editor = Editor::new(mesh, current.clone(), metric.connection(), &EditorOptions::default())?;
        editor.set_orientation_angle(f0, current.angle(f0) + turn)?;
        let result = editor.field()?;
        let better = mean_angle_to_curvature(&result.field, &directions, &order)
            < mean_angle_to_curvature(&current, &directions, &order);
        if result.preserved && better {
            current = result.field;
            constrained = vec![f0];
            rounds = 1;
        }
    }
    for _ in 0..4 {
        let mut picked: Vec<FaceId> = order
            .iter()
            .copied()
            .filter(|&f| quarter_reduced(directions.angle[f] - current.angle(f)).abs() < FRAC_PI_8)
            .collect();
        let mut edited = None;
        while !picked.is_empty() {
            let mut editor = Editor::new(mesh, current.clone(), metric.connection(), &EditorOptions::default())?;
            for &f in &picked {
                editor.set_orientation_angle(f, directions.angle[f])?;
            }
            let result = editor.field()?;
            if result.preserved {
                edited = Some(result.field);
                break;
            }
            picked.truncate(picked.len() / 2);
        }
        let Some(next) = edited else { break };
        let gain = mean_angle_to_curvature(&current, &directions, &order)
            - mean_angle_to_curvature(&next, &directions, &order);
        current = next;
        constrained = picked;
        rounds += 1;
        if gain < 1e-3 * FRAC_PI_4 {
            break;
        }
    }
    let angle_after = mean_angle_to_curvature(&current, &directions, &order);
    Ok(FollowedCurvature { field: current, anisotropic: order, constrained, rounds, angle_before, angle_after })
}
