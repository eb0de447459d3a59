//! Index computation and Directional formats against Directional's own tutorial fields.

use metrosy_holonomy::Connection;
use metrosy_mesh::nalgebra::Vector3;
use metrosy_rosy::io::{RawfieldOptions, format_rawfield, parse_rawfield, read_rawfield, read_sings};
use metrosy_rosy::matching::jumps;
use metrosy_rosy::{MetricView, TopologyReport};
use metrosy_tests::{load_mesh, shared_file};
use std::f64::consts::TAU;

fn check(name: &str, expected_count: usize, expected_chi: i64) {
    let Some(obj) = shared_file(&format!("reference/directional/{name}.obj")) else { return };
    let dir = obj.parent().unwrap().to_path_buf();
    let mesh = load_mesh(&obj);
    assert_eq!(mesh.euler_characteristic(), expected_chi);
    let field = read_rawfield(dir.join(format!("{name}.rawfield")), &mesh, &RawfieldOptions::default()).unwrap();
    let sings = read_sings(dir.join(format!("{name}.sings")), Some(&mesh)).unwrap();
    assert_eq!(sings.singularities.len(), expected_count);
    assert_eq!(sings.n, field.n());

    // Directional's order of a face's vectors need not be counter-clockwise; count how often it is not.
    let raw = std::fs::read_to_string(dir.join(format!("{name}.rawfield"))).unwrap();
    let n = field.n() as usize;
    let mut not_ccw = 0;
    for (f, line) in mesh.faces().zip(raw.lines().skip(1)) {
        let x: Vec<f64> = line.split_whitespace().map(|t| t.parse().unwrap()).collect();
        let frame = mesh.face_frame(f).unwrap();
        let a: Vec<f64> = (0..n).map(|k| frame.angle_of(&Vector3::new(x[3 * k], x[3 * k + 1], x[3 * k + 2]))).collect();
        let ccw = (0..n).all(|k| {
            let step = (a[(k + 1) % n] - a[k]).rem_euclid(TAU);
            (step - TAU / n as f64).abs() < 1e-3
        });
        not_ccw += usize::from(!ccw);
    }
    eprintln!("{name}: {not_ccw} faces with vectors not in counter-clockwise order");
    if name == "eight" {
        assert!(not_ccw > 0, "eight.rawfield is documented to have faces out of order");
    }

    let metric = MetricView::of_embedding(&mesh).unwrap();
    assert_eq!(metric.connection(), &Connection::of_embedding(&mesh).unwrap());
    let report = TopologyReport::new(&mesh, &field, &metric).unwrap();
    let cmp = report.compare(&sings.singularities);
    assert!(cmp.is_exact(), "{name}: {cmp:?}");
    assert!(report.poincare_hopf_holds());
    assert!(report.max_rounding_error < 1e-9, "{}", report.max_rounding_error);
    let json = serde_json::to_value(&report).unwrap();
    assert_eq!(json["singularities"].as_array().unwrap().len(), expected_count);

    // Our own file, read back: the same field up to rounding, the same topology.
    let text = format_rawfield(&field, &mesh).unwrap();
    let back = parse_rawfield(&text, &mesh, &RawfieldOptions::default()).unwrap();
    let again = TopologyReport::new(&mesh, &back, &metric).unwrap();
    assert_eq!(again.singularities, report.singularities);
    let d0 = jumps(&mesh, &field, metric.connection()).unwrap();
    let d1 = jumps(&mesh, &back, metric.connection()).unwrap();
    let worst = d0.as_slice().iter().zip(d1.as_slice()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-9, "{name}: round trip moved a jump by {worst}");
}

#[test]
fn eight_has_exactly_its_24_singularities() {
    check("eight", 24, -2);
}

#[test]
fn bumpy_has_exactly_its_8_singularities() {
    check("bumpy", 8, 2);
}
