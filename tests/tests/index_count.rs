//! The test suite's own index count (`metrosy_tests::count`) agrees with Poincaré–Hopf on fields
//! with many singularities, and with the library's report, so that the strict-exactness tests can
//! rely on it.

use metrosy_mesh::{FaceData, shapes};
use metrosy_rosy::{MetricView, RosyField, TopologyReport};
use metrosy_tests::count;

#[test]
fn the_count_of_rough_fields_meets_poincare_hopf_and_the_report() {
    for (mesh, label) in [(shapes::icosphere(2), "sphere"), (shapes::genus_surface(2, 3), "genus 2")] {
        for n in [1u32, 2, 4, 6] {
            // A rough field: angles from a hash of the face id, so that most vertices are singular.
            let angles: Vec<f64> = mesh.faces().map(|f| ((f.index() as f64) * 2.399_963).sin() * 3.0).collect();
            let field = RosyField::new(n, FaceData::from_vec(angles)).unwrap();
            let vectors = field.vectors(&mesh).unwrap();
            let counted = count::singularities(&mesh, &vectors, n);
            let total: i64 = counted.iter().map(|s| i64::from(s.1)).sum();
            assert_eq!(total, mesh.euler_characteristic() * i64::from(n), "{label} N = {n}");
            assert!(counted.len() > 10, "{label} N = {n}: only {} singularities", counted.len());
            let view = MetricView::of_embedding(&mesh).unwrap();
            let report = TopologyReport::new(&mesh, &field, &view).unwrap();
            let reported: Vec<_> = report.singularities.iter().map(|s| (s.vertex, s.k)).collect();
            assert_eq!(counted, reported, "{label} N = {n}");
        }
    }
}
