#![no_main]
//! `.rawfield` reader on arbitrary text, on a level-1 icosphere (80 faces), with the default
//! and with very loose tolerances; what it accepts formats and reads back.

use metrosy_mesh::{SurfaceMesh, shapes};
use metrosy_rosy::io::{RawfieldOptions, format_rawfield, parse_rawfield};
use std::sync::OnceLock;

fn mesh() -> &'static SurfaceMesh {
    static MESH: OnceLock<SurfaceMesh> = OnceLock::new();
    MESH.get_or_init(|| shapes::icosphere(1))
}

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let loose =
        RawfieldOptions::default().with_plane_tolerance(1.0).with_angle_tolerance(1.0).with_length_tolerance(1.0);
    for options in [RawfieldOptions::default(), loose] {
        match parse_rawfield(&text, mesh(), &options) {
            Ok(field) => {
                assert_eq!(field.angles().len(), mesh().num_faces());
                let written = format_rawfield(&field, mesh()).expect("a field read on a mesh writes on it");
                let again = parse_rawfield(&written, mesh(), &RawfieldOptions::default())
                    .unwrap_or_else(|e| panic!("a written .rawfield reads back: {e}"));
                assert_eq!(again.n(), field.n());
            }
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
});
