//! Checks shared by the fuzz targets: what every accepted input must satisfy.
//!
//! A target fails (and libFuzzer keeps the input) on a panic, an overflow, an out-of-memory
//! allocation or a broken invariant asserted here.

use metrosy_mesh::io::{self, Format, MeshSource, PlyEncoding};
use metrosy_mesh::nalgebra::Point3;
use metrosy_mesh::repair::{self, Soup};
use metrosy_mesh::{SurfaceMesh, intrinsic};

/// Parses `bytes` as `format`; an accepted soup refers only to vertices it has, writes and
/// reads back bit for bit, and builds or fails with a report (then its geometry is computed).
pub fn mesh_reader(bytes: &[u8], format: Format) {
    let source = match io::parse(bytes, format) {
        Ok(source) => source,
        Err(e) => {
            // Error messages are part of the contract: formatting them must not panic either.
            let _ = e.to_string();
            return;
        }
    };
    let n = source.positions.len();
    assert!(source.triangles.iter().flatten().all(|&i| (i as usize) < n), "a reader accepted an out-of-range index");
    round_trip(&source);
    match source.build() {
        Ok(mesh) => geometry(&mesh),
        Err(e) => {
            assert!(e.report.has_fatal(), "a failed build reports a fatal problem");
            let _ = e.to_string();
        }
    }
}

fn bits(p: &[Point3<f64>]) -> Vec<[u64; 3]> {
    p.iter().map(|q| [q.x.to_bits(), q.y.to_bits(), q.z.to_bits()]).collect()
}

/// Writes the soup in the format it was read from and reads it back: same bits, same triangles.
fn round_trip(source: &MeshSource) {
    let (p, t) = (&source.positions, &source.triangles);
    let mut out = Vec::new();
    let written = match source.format {
        Format::Obj => io::write_obj(&mut out, p, t),
        Format::Off => io::write_off(&mut out, p, t),
        Format::PlyAscii => io::write_ply(&mut out, p, t, PlyEncoding::Ascii),
        Format::PlyBinaryLittleEndian => io::write_ply(&mut out, p, t, PlyEncoding::BinaryLittleEndian),
        Format::PlyBinaryBigEndian => io::write_ply(&mut out, p, t, PlyEncoding::BinaryBigEndian),
        _ => return,
    };
    written.expect("writing to memory succeeds");
    let back = io::parse(&out, source.format).unwrap_or_else(|e| panic!("a written file reads back: {e}"));
    assert_eq!(bits(&back.positions), bits(p), "positions survive a round trip bit for bit");
    assert_eq!(&back.triangles, t, "triangles survive a round trip");
}

/// Geometry and topology of a built mesh; checks the counts agree with each other.
pub fn geometry(mesh: &SurfaceMesh) {
    let lengths = mesh.edge_lengths();
    if let Ok(angles) = intrinsic::corner_angles(mesh, &lengths) {
        let k = intrinsic::curvatures(mesh, &angles);
        let _ = intrinsic::gauss_bonnet_defect(mesh, &k);
        let _ = intrinsic::cotan_weights(mesh, &angles);
        let _ = intrinsic::edge_angles(mesh, &angles);
    }
    let _ = intrinsic::face_areas(mesh, &lengths);
    let _ = mesh.face_normals();
    let _ = mesh.bounding_diagonal();
    let components = mesh.components();
    assert_eq!(components.face_component.len(), mesh.num_faces());
    assert_eq!(components.components.iter().map(|c| c.faces).sum::<usize>(), mesh.num_faces());
    assert_eq!(components.components.iter().map(|c| c.edges).sum::<usize>(), mesh.num_edges());
    assert_eq!(components.components.iter().map(|c| c.vertices).sum::<usize>(), mesh.num_referenced_vertices());
    let loops = mesh.boundary_loops();
    assert_eq!(loops.iter().map(|l| l.halfedges.len()).sum::<usize>(), mesh.num_boundary_halfedges());
    assert_eq!(components.components.iter().map(|c| c.boundary_loops).sum::<usize>(), loops.len());
    for c in &components.components {
        // χ = 2 − 2g − b holds exactly for an orientable manifold component.
        assert_eq!(c.euler_characteristic, 2 - 2 * c.genus - c.boundary_loops as i64, "{c:?}");
    }
    for v in mesh.vertices() {
        assert!(mesh.outgoing(v).count() <= 3 * mesh.num_faces());
    }
}

/// The explicit repairs on an arbitrary soup (out-of-range indices included): none panics,
/// each keeps in-range indices in range, and the result either builds or fails with a report.
pub fn repairs(soup: &Soup, tolerance: f64) {
    let in_range = |s: &Soup| s.triangles.iter().flatten().all(|&i| (i as usize) < s.positions.len());
    let was_in_range = in_range(soup);
    let (s, weld) = repair::weld(soup, tolerance);
    assert_eq!(weld.map.len(), soup.positions.len());
    assert_eq!(s.positions.len() + weld.merged, soup.positions.len());
    let (s, _) = repair::drop_degenerate_faces(&s);
    let (s, _) = repair::drop_duplicate_faces(&s);
    let (s, _) = repair::drop_unreferenced(&s);
    let (s, _) = repair::keep_largest_component(&s);
    if was_in_range {
        assert!(in_range(&s), "repairs keep indices in range");
    }
    match repair::orient_consistently(&s) {
        Ok((s, _)) => {
            if let Ok(mesh) = s.build() {
                geometry(&mesh);
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
}
