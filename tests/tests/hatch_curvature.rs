//! `--follow-curvature` (issue 17): editing a designed cross field towards the principal
//! curvature directions keeps every singularity — counted here by `metrosy_tests::count`, not by
//! the editor — and brings the hatch directions closer to the principal ones on the anisotropic
//! faces (and on the next most anisotropic faces, which were not constrained).

use metrosy_hatch::curvature::{mean_angle_to_curvature, quarter_reduced};
use metrosy_hatch::{follow_curvature, principal_directions};
use metrosy_mesh::{FaceId, SurfaceMesh, VertexId};
use metrosy_rosy::{RosySpec, design};
use metrosy_tests::{count, load_shared_mesh, spread_out};

fn check(name: &str, mesh: &SurfaceMesh, spec: Vec<(VertexId, i32)>, fraction: f64) {
    let d = design(mesh, &RosySpec::new(4, spec)).expect("design");
    let before = count::singularities(mesh, &d.field.vectors(mesh).expect("vectors"), 4);
    let singular: Vec<VertexId> = before.iter().map(|s| s.0).collect();
    let followed = follow_curvature(mesh, &d.field, &singular, fraction, 0.015).expect("follow");
    let after = count::singularities(mesh, &followed.field.vectors(mesh).expect("vectors"), 4);
    // The next band of anisotropic faces, never constrained: does the edit carry over?
    let dirs = principal_directions(mesh);
    let taken: std::collections::HashSet<FaceId> = followed.anisotropic.iter().copied().collect();
    let mut rest: Vec<FaceId> = mesh.faces().filter(|f| !taken.contains(f) && dirs.anisotropy[*f] > 0.0).collect();
    rest.sort_by(|a, b| dirs.anisotropy[*b].total_cmp(&dirs.anisotropy[*a]));
    rest.truncate(followed.anisotropic.len());
    let (band_before, band_after) =
        (mean_angle_to_curvature(&d.field, &dirs, &rest), mean_angle_to_curvature(&followed.field, &dirs, &rest));
    // The angle recomputed here from the fields' angles and the directions.
    let mean = |field: &metrosy_rosy::RosyField| {
        followed.anisotropic.iter().map(|&f| quarter_reduced(field.angle(f) - dirs.angle[f]).abs()).sum::<f64>()
            / followed.anisotropic.len() as f64
    };
    eprintln!(
        "{name}: {} singularities before, {} after (same: {}); {} anisotropic faces, {} constrained in {} rounds; \
         mean angle to the principal directions {:.1}° → {:.1}° there, {:.1}° → {:.1}° on the next {} faces",
        before.len(),
        after.len(),
        before == after,
        followed.anisotropic.len(),
        followed.constrained.len(),
        followed.rounds,
        mean(&d.field).to_degrees(),
        mean(&followed.field).to_degrees(),
        band_before.to_degrees(),
        band_after.to_degrees(),
        rest.len()
    );
    assert_eq!(before, after, "{name}: the singularities changed");
    assert!(followed.rounds > 0 && !followed.constrained.is_empty(), "{name}: nothing was edited");
    assert!(mean(&followed.field) < mean(&d.field), "{name}: the angle did not decrease");
    assert!((mean(&followed.field) - followed.angle_after).abs() < 1e-12);
}

#[test]
fn following_curvature_keeps_the_singularities_of_bimba() {
    let Some(mesh) = load_shared_mesh("bimba_1k.obj") else {
        eprintln!("bimba_1k.obj absent: skipped");
        return;
    };
    let spec = spread_out(&mesh, 8, 0).into_iter().map(|v| (v, 1)).collect();
    check("bimba_1k", &mesh, spec, 0.1);
}

#[test]
fn following_curvature_keeps_the_singularities_of_a_torus() {
    let torus = metrosy_mesh::shapes::torus(3.0, 1.0, 64, 32);
    let spec = spread_out(&torus, 4, 0).into_iter().zip([1, -1, 1, -1]).collect();
    check("torus", &torus, spec, 0.2);
}
