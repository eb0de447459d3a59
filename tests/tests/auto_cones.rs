//! Automatic cones (`metrosy_rosy::cones`): on every closed shared mesh, N = 4 and 6, the cones
//! satisfy Poincaré–Hopf, the design from them is strictly exact (the tests' own index count),
//! and its field is as smooth as the smoothest field they came from (the tests' own energy).

use metrosy_mesh::SurfaceMesh;
use metrosy_rosy::cones::{AutoCones, ConeOptions, ConeStrategy, auto_cones};
use metrosy_rosy::{Design, DesignOptions, design_with};
use metrosy_tests::{CLOSED_MESHES, count, energy, load_shared_mesh};

/// Designs `cones` on `mesh` (refined where a vertex is forced) and asserts the design strictly
/// exact by the tests' own index count.
fn exact_design(mesh: &SurfaceMesh, cones: &AutoCones, label: &str) -> Design {
    let d = design_with(mesh, &cones.spec(), &DesignOptions::default().with_refine(true), |_| {}).expect("design");
    let on = d.refinement.as_ref().map_or(mesh, |r| r.mesh());
    let mut got = count::singularities(on, &d.field.vectors(on).unwrap(), cones.n);
    let mut want = cones.singularities.clone();
    got.sort();
    want.sort();
    assert_eq!(got, want, "{label}: the design is not strictly exact");
    d
}

#[test]
fn automatic_cones_give_exact_fields_as_smooth_as_the_smoothest() {
    for name in CLOSED_MESHES {
        let Some(mesh) = load_shared_mesh(name) else { return };
        let chi = mesh.euler_characteristic();
        for n in [4u32, 6] {
            let cones = auto_cones(&mesh, &ConeOptions::for_order(n)).expect("cones");
            let sum: i64 = cones.singularities.iter().map(|s| i64::from(s.1)).sum();
            assert_eq!(sum, i64::from(n) * chi, "{name} N = {n}: Poincaré–Hopf");
            let d = exact_design(&mesh, &cones, &format!("{name} N = {n}"));
            let on = d.refinement.as_ref().map_or(&mesh, |r| r.mesh());
            let vectors = d.field.vectors(on).unwrap();
            let smoothest = cones.field.as_ref().expect("the smoothest field").vectors(&mesh).unwrap();
            let e_smooth = energy::dirichlet_energy(&mesh, &smoothest, n);
            let e_design = energy::dirichlet_energy(on, &vectors, n);
            println!(
                "{name} N = {n}: {} cones ({} pairs merged), E smoothest field {e_smooth:.2}, design {e_design:.2} \
                 (ratio {:.3}){}",
                cones.singularities.len(),
                cones.merged_pairs,
                e_design / e_smooth,
                if d.refinement.is_some() { ", refined" } else { "" }
            );
            assert!(e_design <= 1.01 * e_smooth, "{name} N = {n}: design {e_design} > 1.01 × smoothest {e_smooth}");
        }
    }
}

/// The low-distortion strategy: Poincaré–Hopf exactly (after rounding to 2π/N), a strictly exact
/// design, the distortion bound reached, and fewer cones than the smoothest field's on every mesh
/// (printed side by side: the measurement behind the strategies' uses).
#[test]
fn low_distortion_cones_are_few_and_give_exact_fields() {
    for name in CLOSED_MESHES {
        let Some(mesh) = load_shared_mesh(name) else { return };
        let chi = mesh.euler_characteristic();
        // N = 4 only: the lattice of quad remeshing, and the same greedy cones at N = 6 (measured: the same
        // counts but on spot, bimba and bunny, ±1) at twice the suite's time.
        {
            let n = 4u32;
            let options = ConeOptions::for_order(n).with_strategy(ConeStrategy::LowDistortion);
            let cones = auto_cones(&mesh, &options).expect("cones");
            let sum: i64 = cones.singularities.iter().map(|s| i64::from(s.1)).sum();
            assert_eq!(sum, i64::from(n) * chi, "{name} N = {n}: Poincaré–Hopf");
            let d = exact_design(&mesh, &cones, &format!("{name} N = {n}"));
            let smoothest = auto_cones(&mesh, &ConeOptions::for_order(n)).expect("cones").singularities.len();
            println!(
                "{name} N = {n}: low distortion {} cones (|log scale| ≤ {:.2}), smoothest field {smoothest}{}",
                cones.singularities.len(),
                cones.max_log_scale,
                if d.refinement.is_some() { ", refined" } else { "" }
            );
            assert!(cones.max_log_scale <= options.max_log_scale, "{name} N = {n}: distortion bound not reached");
            assert!(cones.singularities.len() < smoothest, "{name} N = {n}: not fewer cones than the smoothest field");
        }
    }
}

/// The minimal strategy: exactly N|χ| cones, every one of index sign(χ)/N (none on a torus), so
/// Poincaré–Hopf by count; no two cones at one vertex; and a strictly exact design from them.
#[test]
fn minimal_cones_are_the_fewest_and_give_exact_fields() {
    for name in CLOSED_MESHES {
        let Some(mesh) = load_shared_mesh(name) else { return };
        let chi = mesh.euler_characteristic();
        let n = 4u32;
        let options = ConeOptions::for_order(n).with_strategy(ConeStrategy::Minimal);
        let cones = auto_cones(&mesh, &options).expect("cones");
        assert_eq!(cones.singularities.len() as i64, i64::from(n) * chi.abs(), "{name}: not N|χ| cones");
        assert!(
            cones.singularities.iter().all(|s| i64::from(s.1) == chi.signum()),
            "{name}: {:?}",
            cones.singularities
        );
        assert!(cones.singularities.windows(2).all(|w| w[0].0 < w[1].0), "{name}: two cones at a vertex");
        exact_design(&mesh, &cones, name);
        println!("{name}: {} minimal cones, |log scale| {:.2}", cones.singularities.len(), cones.max_log_scale);
    }
}

/// Mean over `faces` of the angle between an N-RoSy field (N even) and the principal directions,
/// degrees in [0, 90/N·2]: the test's own reduction modulo 2π/N.
fn angle_to_curvature(mesh: &SurfaceMesh, field: &metrosy_rosy::RosyField, faces: &[metrosy_mesh::FaceId]) -> f64 {
    let d = metrosy_mesh::curvature::principal_directions(mesh);
    let period = std::f64::consts::TAU / f64::from(field.n());
    let sum: f64 = faces
        .iter()
        .map(|&f| {
            let x = (field.angle(f) - d.angle[f]).rem_euclid(period);
            x.min(period - x)
        })
        .sum();
    (sum / faces.len() as f64).to_degrees()
}

/// The smoothest field aligned to curvature: on the 10 % most anisotropic faces it follows the
/// principal directions more closely than the unaligned smoothest field; its cones satisfy
/// Poincaré–Hopf and give a strictly exact design no rougher than the aligned field.
#[test]
fn curvature_aligned_cones_follow_curvature_and_give_exact_fields() {
    use metrosy_rosy::cones::CurvatureAlignment;
    for name in ["spot_low.obj", "fertility_9k.obj", "amphora.obj"] {
        let Some(mesh) = load_shared_mesh(name) else { return };
        let d = metrosy_mesh::curvature::principal_directions(&mesh);
        let mut faces: Vec<_> = mesh.faces().collect();
        faces.sort_by(|a, b| d.anisotropy[*b].total_cmp(&d.anisotropy[*a]));
        faces.truncate(mesh.num_faces() / 10);
        let plain = auto_cones(&mesh, &ConeOptions::for_order(4)).expect("cones");
        let aligned =
            auto_cones(&mesh, &ConeOptions::for_order(4).with_alignment(Some(CurvatureAlignment::DEFAULT))).unwrap();
        let (fa, fb) = (plain.field.as_ref().unwrap(), aligned.field.as_ref().unwrap());
        let (before, after) = (angle_to_curvature(&mesh, fa, &faces), angle_to_curvature(&mesh, fb, &faces));
        let sum: i64 = aligned.singularities.iter().map(|s| i64::from(s.1)).sum();
        assert_eq!(sum, 4 * mesh.euler_characteristic(), "{name}: Poincaré–Hopf");
        let design = exact_design(&mesh, &aligned, &format!("{name} aligned"));
        let on = design.refinement.as_ref().map_or(&mesh, |r| r.mesh());
        let e_field = energy::dirichlet_energy(&mesh, &fb.vectors(&mesh).unwrap(), 4);
        let e_design = energy::dirichlet_energy(on, &design.field.vectors(on).unwrap(), 4);
        println!(
            "{name}: angle to curvature on the 10 % most anisotropic faces {before:.2}° -> {after:.2}°; cones {} -> {}; \
             E aligned field {e_field:.2}, design {e_design:.2}",
            plain.singularities.len(),
            aligned.singularities.len()
        );
        assert!(after < before, "{name}: aligned {after:.2}° not closer than {before:.2}°");
        assert!(e_design <= 1.01 * e_field, "{name}: design {e_design} > 1.01 × aligned field {e_field}");
    }
}
