#![no_main]
//! JSON design spec reader on arbitrary text; an accepted spec serializes and reads back the
//! same, resolves on a small sphere and on a small square (a disk, for boundary alignment) or
//! fails with a typed error, and a resolved spec designs or fails with a typed error (the whole
//! pipeline on arbitrary specs: impossible ones included).

use metrosy_mesh::shapes;
use metrosy_rosy::{SpecFile, design};
use std::sync::OnceLock;

fn meshes() -> &'static [metrosy_mesh::SurfaceMesh; 2] {
    static MESHES: OnceLock<[metrosy_mesh::SurfaceMesh; 2]> = OnceLock::new();
    MESHES.get_or_init(|| [shapes::icosphere(1), shapes::grid(6)])
}

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let Ok(file) = SpecFile::parse(&text) else { return };
    let written = serde_json::to_string(&file).expect("a parsed spec serializes");
    let again = SpecFile::parse(&written).unwrap_or_else(|e| panic!("written spec reads back: {e}\n{written}"));
    assert_eq!(again.n, file.n);
    assert_eq!(again.singularities, file.singularities);
    assert_eq!(again.loops, file.loops);
    assert_eq!(again.metric, file.metric);
    match (&again.base, &file.base) {
        (Some(a), Some(b)) => {
            assert_eq!(a.face, b.face);
            for (x, y) in a.direction.iter().zip(&b.direction) {
                assert!(x == y || (x - y).abs() <= 1e-15 * x.abs().max(y.abs()), "{x} vs {y}");
            }
        }
        (a, b) => assert_eq!(a.is_some(), b.is_some()),
    }
    assert_eq!(again.align_boundary, file.align_boundary);
    for mesh in meshes() {
        let Ok(spec) = file.to_spec(mesh) else { continue };
        // Keep executions fast: large orders and long lists say nothing new about the pipeline.
        if spec.n > 12 || spec.singularities.len() > 24 || spec.singularities.iter().any(|s| s.1.unsigned_abs() > 48) {
            continue;
        }
        if let Ok(d) = design(mesh, &spec) {
            assert_eq!(d.field.n(), spec.n);
            assert_eq!(d.alignment.is_some(), spec.align_boundary);
        }
    }
});
