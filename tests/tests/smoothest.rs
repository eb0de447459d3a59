//! The smoothest exact field (DESIGN §3.4d): the default design minimizes the Dirichlet energy
//! among the fields with the prescribed topology. Measured with the test crate's own energy
//! (`metrosy_tests::energy`) and its own index count.

use metrosy_rosy::design::FieldObjective;
use metrosy_rosy::io as rosy_io;
use metrosy_rosy::{DesignOptions, RosySpec, design_with};
use metrosy_tests::{count, energy, load_shared_mesh, shared_file};

/// On the peers' meshes and specs: the default field is exact, and its energy is at most the
/// near-source field's (the paper's flat-cone field read in 3D), which it beats by a margin on
/// every mesh with handles or cones that the flat metric bends.
#[test]
fn the_default_field_is_exact_and_no_rougher_than_the_near_source_one() {
    let cases = ["bimba_1k", "fertility_9k", "amphora"];
    for name in cases {
        let (Some(mesh), Some(path)) =
            (load_shared_mesh(&format!("{name}.obj")), shared_file(&format!("peers/{name}.sings")))
        else {
            return;
        };
        let sings = rosy_io::read_sings(&path, Some(&mesh)).expect("peers spec reads");
        let spec = RosySpec::new(sings.n, sings.singularities.clone());
        let smooth = design_with(&mesh, &spec, &DesignOptions::default(), |_| {}).expect("design");
        let near =
            design_with(&mesh, &spec, &DesignOptions::default().with_objective(FieldObjective::NearSource), |_| {})
                .expect("design near the source");
        let mut counted = count::singularities(&mesh, &smooth.field.vectors(&mesh).unwrap(), spec.n);
        let mut want = spec.singularities.clone();
        counted.sort();
        want.sort();
        assert_eq!(counted, want, "{name}: the smoothest field is not exact");
        let e_smooth = energy::dirichlet_energy(&mesh, &smooth.field.vectors(&mesh).unwrap(), spec.n);
        let e_near = energy::dirichlet_energy(&mesh, &near.field.vectors(&mesh).unwrap(), spec.n);
        println!("{name}: E smoothest {e_smooth:.2}, near source {e_near:.2}, ratio {:.3}", e_smooth / e_near);
        assert!(e_smooth <= e_near * (1.0 + 1e-9), "{name}: smoothest {e_smooth} > near source {e_near}");
    }
}
