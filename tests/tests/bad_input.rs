//! The bad-input table of `docs/ROBUSTNESS.md`: every class of bad input gets its specific,
//! typed error (or, for the non-fatal classes, its warning and the repair that removes it).
//! One test per row; each asserts the variant and the values it names.

use metrosy_mesh::io::{self, Format, ParseError, ParseErrorKind, PlyEncoding};
use metrosy_mesh::nalgebra::{Point3, Vector3};
use metrosy_mesh::repair::{self, RepairError, Soup};
use metrosy_mesh::{FaceData, FaceId, MeshError, Problem, SurfaceMesh, VertexId, intrinsic, shapes};
use metrosy_rosy::RosyField;
use metrosy_rosy::io::{FormatError, FormatErrorKind, RawfieldOptions, format_rawfield, parse_rawfield, parse_sings};
use metrosy_tests::{mesh_file, meshes_dir};
use std::f64::consts::PI;

fn parse_err(bytes: &[u8], format: Format) -> ParseError {
    match io::parse(bytes, format) {
        Ok(s) => {
            panic!("{format:?} accepted bad input ({} vertices, {} triangles)", s.positions.len(), s.triangles.len())
        }
        Err(e) => e,
    }
}

fn build_err(bytes: &[u8], format: Format) -> MeshError {
    let source = io::parse(bytes, format).unwrap_or_else(|e| panic!("{format:?} parses: {e}"));
    source.build().expect_err("a bad mesh must not build")
}

fn sings_err(text: &str, vertices: Option<usize>) -> FormatError {
    parse_sings(text, vertices).expect_err("bad .sings must be rejected")
}

fn rawfield_err(text: &str, mesh: &SurfaceMesh) -> FormatError {
    parse_rawfield(text, mesh, &RawfieldOptions::default()).expect_err("bad .rawfield must be rejected")
}

fn ply(encoding: PlyEncoding, positions: &[Point3<f64>], triangles: &[[u32; 3]]) -> Vec<u8> {
    let mut b = Vec::new();
    io::write_ply(&mut b, positions, triangles, encoding).unwrap();
    b
}

fn tetra() -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    let m = shapes::icosphere(0);
    (m.positions().as_slice().to_vec(), m.triangles())
}

// ---- the shared bad meshes -------------------------------------------------------------

fn shared_error(name: &str) -> Option<MeshError> {
    let path = mesh_file(&format!("bad/{name}"))?;
    let e = io::load(&path).expect_err("a bad shared mesh must not load");
    assert!(e.to_string().contains(name), "the error names the file: {e}");
    Some(e.mesh_error().unwrap_or_else(|| panic!("{name}: expected a mesh error, got {e}")).clone())
}

fn count(e: &MeshError, kind: &str) -> usize {
    e.report.problems.iter().filter(|p| p.kind() == kind).count()
}

#[test]
fn moebius_is_non_orientable_and_cannot_be_oriented() {
    let Some(e) = shared_error("moebius.obj") else { return };
    assert!(matches!(e.first(), Some(Problem::NonOrientable { .. })), "{e}");
    let dir = meshes_dir().unwrap();
    let soup: Soup = io::read_source(dir.join("bad/moebius.obj")).unwrap().into();
    assert!(matches!(repair::orient_consistently(&soup), Err(RepairError::NonOrientable { .. })));
}

#[test]
fn teapot_has_pinch_vertices_that_welding_reduces() {
    let Some(e) = shared_error("teapot.obj") else { return };
    assert!(matches!(e.first(), Some(Problem::NonManifoldVertex { .. })), "{e}");
    assert_eq!(count(&e, "non_manifold_edge"), 0);
    let pinched = count(&e, "non_manifold_vertex");
    let soup: Soup = io::read_source(meshes_dir().unwrap().join("bad/teapot.obj")).unwrap().into();
    let (welded, report) = repair::weld(&soup, 0.0);
    assert!(report.merged > 0);
    let after = metrosy_mesh::validate(&welded.positions, &welded.triangles);
    assert!(after.problems.iter().filter(|p| p.kind() == "non_manifold_vertex").count() < pinched);
}

#[test]
fn broken_has_non_manifold_edges() {
    let Some(e) = shared_error("broken.obj") else { return };
    assert!(e.report.fatal().any(|p| matches!(p, Problem::NonManifoldEdge { faces, .. } if faces.len() > 2)), "{e}");
    assert_eq!(count(&e, "duplicate_face"), 0);
}

#[test]
fn crank_has_duplicate_faces_and_non_manifold_edges() {
    let Some(e) = shared_error("crank.obj") else { return };
    assert!(matches!(e.first(), Some(Problem::DuplicateFace { .. })), "{e}");
    assert!(count(&e, "non_manifold_edge") > 0);
    let soup: Soup = io::read_source(meshes_dir().unwrap().join("bad/crank.obj")).unwrap().into();
    let (deduped, report) = repair::drop_duplicate_faces(&soup);
    assert_eq!(report.removed.len(), count(&e, "duplicate_face"));
    let after = metrosy_mesh::validate(&deduped.positions, &deduped.triangles);
    assert!(after.problems.iter().all(|p| p.kind() != "duplicate_face"));
}

/// The Stanford bunny builds: its holes are boundary loops and its unused vertices a warning,
/// which `drop_unreferenced` removes.
#[test]
fn stanford_bunny_loads_with_unreferenced_vertices() {
    let Some(path) = mesh_file("bad/stanford_bunny.obj") else { return };
    let mesh = io::load(&path).expect("the bunny is a valid mesh with boundary");
    let unused = match mesh.warnings() {
        [Problem::UnreferencedVertices { vertices }] => vertices.len(),
        w => panic!("expected only an unreferenced-vertices warning, got {w:?}"),
    };
    assert!(unused > 0);
    assert!(mesh.num_boundary_loops() > 0);
    let soup: Soup = io::read_source(&path).unwrap().into();
    let (clean, report) = repair::drop_unreferenced(&soup);
    assert_eq!(report.removed.len(), unused);
    assert!(clean.build().unwrap().warnings().is_empty());
}

// ---- hand-made meshes -------------------------------------------------------------------

#[test]
fn nan_and_infinite_coordinates_are_named() {
    let e = build_err(b"v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", Format::Obj);
    assert!(
        matches!(e.first(), Some(Problem::NonFiniteCoordinate { vertex: VertexId(1), position }) if position[1].is_nan()),
        "{e}"
    );
    let e = build_err(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 -inf 0\n3 0 1 2\n", Format::Off);
    assert!(
        matches!(e.first(), Some(Problem::NonFiniteCoordinate { vertex: VertexId(2), position }) if position[1] == f64::NEG_INFINITY),
        "{e}"
    );
}

#[test]
fn huge_indices_are_out_of_range() {
    let e = parse_err(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999\n", Format::Obj);
    assert_eq!((e.line, e.kind), (Some(4), ParseErrorKind::IndexOutOfRange { index: 99_999_999_999, count: 3 }));
    let e = parse_err(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 4294967295\n", Format::Off);
    assert_eq!((e.line, e.kind), (Some(6), ParseErrorKind::IndexOutOfRange { index: 4_294_967_295, count: 3 }));
    let (p, _) = tetra();
    let b = ply(PlyEncoding::BinaryLittleEndian, &p, &[[0, 1, u32::MAX]]);
    let e = parse_err(&b, Format::PlyAscii);
    assert_eq!((e.line, e.kind), (None, ParseErrorKind::IndexOutOfRange { index: u32::MAX as i64, count: p.len() }));
    // Past the readers, the mesh builder names the face and corner.
    let e = SurfaceMesh::new(p.clone(), vec![[0, 1, 2], [2, u32::MAX, 0]]).unwrap_err();
    assert_eq!(
        e.first(),
        Some(&Problem::IndexOutOfRange { face: FaceId(1), corner: 1, index: u32::MAX as u64, vertex_count: p.len() })
    );
}

#[test]
fn negative_obj_indices_out_of_range() {
    let e = parse_err(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", Format::Obj);
    assert_eq!((e.line, e.kind), (Some(4), ParseErrorKind::IndexOutOfRange { index: -4, count: 3 }));
    // Relative indices count the vertices read so far, not the file's total.
    let e = parse_err(b"v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n", Format::Obj);
    assert_eq!((e.line, e.kind), (Some(3), ParseErrorKind::IndexOutOfRange { index: -3, count: 2 }));
    let e = parse_err(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", Format::Obj);
    assert_eq!(e.kind, ParseErrorKind::IndexOutOfRange { index: 0, count: 3 });
}

#[test]
fn truncated_binary_ply() {
    let (p, t) = tetra();
    for enc in [PlyEncoding::BinaryLittleEndian, PlyEncoding::BinaryBigEndian] {
        let b = ply(enc, &p, &t);
        // Cut inside the last face's indices: the record is named.
        let e = parse_err(&b[..b.len() - 2], Format::PlyAscii);
        let last = t.len() as u64 - 1;
        assert_eq!(
            (e.line, e.kind),
            (None, ParseErrorKind::Truncated { element: "face".into(), record: last, declared: t.len() as u64 })
        );
        // Cut inside the vertices: too few bytes for the declared records, found before reading.
        let e = parse_err(&b[..b.len() - 13 * t.len() - 5], Format::PlyAscii);
        assert!(matches!(&e.kind, ParseErrorKind::CountTooLarge { element, .. } if element == "vertex"), "{e}");
    }
    let ascii = ply(PlyEncoding::Ascii, &p, &t);
    let e = parse_err(&ascii[..ascii.len() - 3], Format::PlyAscii);
    assert!(matches!(&e.kind, ParseErrorKind::Truncated { element, .. } if element == "face"), "{e}");
}

#[test]
fn ply_header_count_far_larger_than_file() {
    for format in ["ascii", "binary_little_endian"] {
        let text = format!(
            "ply\nformat {format} 1.0\nelement vertex 1000000000000\nproperty double x\nproperty double y\n\
property double z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n0 0 0\n"
        );
        let e = parse_err(text.as_bytes(), Format::PlyAscii);
        assert_eq!(e.line, Some(3));
        assert!(
            matches!(&e.kind, ParseErrorKind::CountTooLarge { element, count: 1_000_000_000_000, .. } if element == "vertex"),
            "{e}"
        );
    }
}

/// A tiny file whose header claims 10¹² elements errors at once: no reader reserves memory
/// from a count it has not checked against the input (a 10¹²-element reservation would abort
/// the test process).
#[test]
fn header_counts_are_checked_before_allocating() {
    let tera = 1_000_000_000_000u64;
    let e = parse_err(b"OFF\n1000000000000 1 0\n0 0 0\n", Format::Off);
    assert!(matches!(e.kind, ParseErrorKind::CountTooLarge { count, .. } if count == tera), "{e}");
    let e = parse_err(b"OFF\n3 1000000000000 0\n0 0 0\n1 0 0\n0 1 0\n", Format::Off);
    assert!(
        matches!(&e.kind, ParseErrorKind::CountTooLarge { element, count, .. } if element == "faces" && *count == tera)
    );
    let e = parse_err(
        b"ply\nformat binary_big_endian 1.0\nelement face 1000000000000\nproperty list uchar int vertex_indices\nend_header\n\x03",
        Format::PlyAscii,
    );
    assert!(
        matches!(&e.kind, ParseErrorKind::CountTooLarge { element, count, .. } if element == "face" && *count == tera)
    );
    // A face with 10¹² corners is read corner by corner and ends with the line.
    let e = parse_err(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000000 0 1 2\n", Format::Off);
    assert_eq!(e.kind, ParseErrorKind::MissingField { what: "face vertex index" });
    let e = sings_err("4 1000000000000\n0 1\n", None);
    assert_eq!(e.kind, FormatErrorKind::WrongCount { declared: tera as usize, found: 1 });
    let mesh = shapes::icosphere(1);
    let e = rawfield_err("4 1000000000000\n1 0 0\n", &mesh);
    assert_eq!(e.kind, FormatErrorKind::FaceCount { declared: tera as usize, faces: 80 });
    // N = 10⁹: one face would need 3·10⁹ numbers; the text ends first.
    let e = rawfield_err("1000000000 80\n1 0 0\n", &mesh);
    assert_eq!((e.line, e.kind), (2, FormatErrorKind::WrongCount { declared: 80, found: 0 }));
}

#[test]
fn zero_area_faces_warn_and_are_dropped_by_repair() {
    // A collinear triangle glued to a proper one.
    let text = b"v 0 0 0\nv 1 0 0\nv 2 0 0\nv 1 1 0\nf 1 2 4\nf 2 3 4\nf 1 3 2\n";
    let source = io::parse(text, Format::Obj).unwrap();
    let mesh = source.clone().build().expect("zero area is a warning, not fatal");
    assert!(
        matches!(mesh.warnings(), [Problem::ZeroAreaFace { face: FaceId(2), area }] if *area == 0.0),
        "{:?}",
        mesh.warnings()
    );
    // Geometry of the embedding refuses it, naming the face.
    let e = intrinsic::corner_angles(&mesh, &mesh.edge_lengths()).unwrap_err();
    assert!(matches!(e, metrosy_mesh::GeometryError::Triangle(ref t) if t.face == FaceId(2)), "{e}");
    let (fixed, report) = repair::drop_degenerate_faces(&source.into());
    assert_eq!((report.zero_area, report.repeated_index), (vec![FaceId(2)], vec![]));
    assert!(fixed.build().unwrap().warnings().is_empty());
}

/// Slivers: accepted with valid angles while the embedding's edge lengths keep a strict
/// triangle inequality (height 10⁻⁶ of the base); thinner, the mesh still builds without a
/// warning (its area exceeds 4ε·(longest edge)²) but the lengths are degenerate in floating
/// point, and intrinsic geometry refuses the face by name; below the area threshold it is a
/// zero-area face.
#[test]
fn sliver_triangles() {
    let sliver = |h: f64| {
        SurfaceMesh::new(
            vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.5, h, 0.0)],
            vec![[0, 1, 2]],
        )
        .unwrap()
    };
    let thin = sliver(1e-6);
    assert!(thin.warnings().is_empty());
    let angles = intrinsic::corner_angles(&thin, &thin.edge_lengths()).unwrap();
    let largest = angles.as_slice().iter().copied().fold(0.0, f64::max);
    assert!(largest < PI && largest > PI - 1e-5, "{largest}");
    // Thin enough that its lengths fail the triangle inequality in floating point: reported as
    // numerically zero-area at validation, and named by every length-based geometry function.
    let thinner = sliver(1e-9);
    assert!(matches!(thinner.warnings(), [Problem::ZeroAreaFace { face: FaceId(0), .. }]), "{:?}", thinner.warnings());
    let e = intrinsic::corner_angles(&thinner, &thinner.edge_lengths()).unwrap_err();
    assert!(matches!(e, metrosy_mesh::GeometryError::Triangle(ref t) if t.face == FaceId(0)), "{e}");
    let flat = sliver(1e-17);
    assert!(matches!(flat.warnings(), [Problem::ZeroAreaFace { face: FaceId(0), .. }]), "{:?}", flat.warnings());
}

#[test]
fn duplicate_faces_are_named_and_dropped_by_repair() {
    let text = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 3 1 2\n";
    let e = build_err(text, Format::Obj);
    assert_eq!(
        e.first(),
        Some(&Problem::DuplicateFace {
            face: FaceId(2),
            first: FaceId(0),
            vertices: [VertexId(0), VertexId(1), VertexId(2)]
        })
    );
    let (fixed, report) = repair::drop_duplicate_faces(&io::parse(text, Format::Obj).unwrap().into());
    assert_eq!(report.removed, vec![(FaceId(2), FaceId(0))]);
    assert!(fixed.build().is_ok());
}

#[test]
fn empty_files() {
    // OBJ has no header: an empty file is an empty soup, which does not build.
    let e = build_err(b"", Format::Obj);
    assert_eq!(e.first(), Some(&Problem::Empty { vertices: 0, faces: 0 }));
    let e = build_err(b"# only a comment\n", Format::Obj);
    assert_eq!(e.first(), Some(&Problem::Empty { vertices: 0, faces: 0 }));
    let e = parse_err(b"", Format::Off);
    assert_eq!((e.line, e.kind), (Some(1), ParseErrorKind::Header("empty file, expected OFF".into())));
    let e = parse_err(b"", Format::PlyAscii);
    assert_eq!((e.line, e.kind), (Some(1), ParseErrorKind::Header("expected \"ply\" on the first line".into())));
    assert_eq!(sings_err("", None), FormatError { line: 1, kind: FormatErrorKind::MissingHeader });
    assert_eq!(rawfield_err("", &shapes::icosphere(0)), FormatError { line: 1, kind: FormatErrorKind::MissingHeader });
}

#[test]
fn other_fatal_soups() {
    let p = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.0, 1.0, 0.0),
        Point3::new(0.0, 0.0, 1.0),
        Point3::new(0.0, -1.0, 0.0),
    ];
    let e = SurfaceMesh::new(p.clone(), vec![[0, 1, 1]]).unwrap_err();
    assert_eq!(e.first(), Some(&Problem::RepeatedVertex { face: FaceId(0), vertex: VertexId(1) }));
    let e = SurfaceMesh::new(p.clone(), vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]]).unwrap_err();
    assert!(
        matches!(e.first(), Some(Problem::NonManifoldEdge { vertices: [VertexId(0), VertexId(1)], faces }) if faces.len() == 3),
        "{e}"
    );
    let e = SurfaceMesh::new(p.clone(), vec![[0, 1, 2], [0, 1, 3]]).unwrap_err();
    assert!(matches!(e.first(), Some(Problem::InconsistentOrientation { edges: 1, faces_to_flip: 1, .. })), "{e}");
    let e = parse_err(b"v 0 0 0\nv 1 0 0\nf 1 2\n", Format::Obj);
    assert_eq!((e.line, e.kind), (Some(3), ParseErrorKind::TooFewCorners { corners: 2 }));
    let e = parse_err(b"v 0 0 0\nv 1 0 0\nv 0 1 x\n", Format::Obj);
    assert_eq!((e.line, e.kind), (Some(3), ParseErrorKind::BadNumber { what: "vertex z", token: "x".into() }));
}

#[test]
fn header_and_records_disagree() {
    // OFF: a face past the declared ones.
    let e = parse_err(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n", Format::Off);
    assert_eq!((e.line, e.kind), (Some(7), ParseErrorKind::CountMismatch { element: "faces", declared: 1, found: 2 }));
    // OFF: a vertex short: the face line is read as the last vertex, and the faces are missing.
    let e = parse_err(b"OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", Format::Off);
    assert_eq!((e.line, e.kind), (Some(6), ParseErrorKind::CountMismatch { element: "faces", declared: 1, found: 0 }));
    // PLY: indices declared as a scalar would read no triangles at all.
    let e = parse_err(
        b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
element face 1\nproperty int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n2\n",
        Format::PlyAscii,
    );
    assert_eq!(
        (e.line, e.kind),
        (Some(7), ParseErrorKind::Header("property vertex_indices of element face must be a list".into()))
    );
}

// ---- .sings -----------------------------------------------------------------------------

#[test]
fn sings_with_wrong_counts() {
    let e = sings_err("4 3\n0 1\n5 1\n", None);
    assert_eq!(e, FormatError { line: 3, kind: FormatErrorKind::WrongCount { declared: 3, found: 2 } });
    let e = sings_err("4 1\n0 1\n5 1\n", None);
    assert_eq!(e, FormatError { line: 3, kind: FormatErrorKind::WrongCount { declared: 1, found: 2 } });
    let e = sings_err("4 1\n0 1 2\n", None);
    assert_eq!(e, FormatError { line: 2, kind: FormatErrorKind::ValueCount { expected: 2, found: 3 } });
}

#[test]
fn sings_with_bad_numbers() {
    let e = sings_err("4 1\n0 x\n", None);
    assert_eq!(e.kind, FormatErrorKind::BadNumber { token: "x".into(), expected: "an integer" });
    let e = sings_err("4.5 1\n0 1\n", None);
    assert_eq!((e.line, e.kind), (1, FormatErrorKind::BadNumber { token: "4.5".into(), expected: "an integer" }));
    let e = sings_err("4 1\n-1 1\n", None);
    assert_eq!(e.kind, FormatErrorKind::NegativeVertex { vertex: -1 });
    let e = sings_err("0 0\n", None);
    assert_eq!(e.kind, FormatErrorKind::ZeroOrder);
}

#[test]
fn sings_with_vertex_out_of_range() {
    let e = sings_err("4 2\n3 1\n10 -1\n", Some(10));
    assert_eq!(e, FormatError { line: 3, kind: FormatErrorKind::VertexOutOfRange { vertex: 10, vertices: 10 } });
    let e = sings_err("4 2\n3 1\n3 -1\n", Some(10));
    assert_eq!(e, FormatError { line: 3, kind: FormatErrorKind::DuplicateVertex { vertex: VertexId(3) } });
}

// ---- .rawfield --------------------------------------------------------------------------

fn rawfield_text(mesh: &SurfaceMesh) -> String {
    let field = RosyField::new(4, FaceData::from_vec(vec![0.25; mesh.num_faces()])).unwrap();
    format_rawfield(&field, mesh).unwrap()
}

#[test]
fn rawfield_with_wrong_face_count() {
    let mesh = shapes::icosphere(1);
    let text = rawfield_text(&mesh);
    let e = rawfield_err(&text.replacen("4 80", "4 79", 1), &mesh);
    assert_eq!(e, FormatError { line: 1, kind: FormatErrorKind::FaceCount { declared: 79, faces: 80 } });
    // The header agrees with the mesh but a face's line is missing.
    let short: String = text.lines().take(80).map(|l| format!("{l}\n")).collect();
    let e = rawfield_err(&short, &mesh);
    assert_eq!(e, FormatError { line: 80, kind: FormatErrorKind::WrongCount { declared: 80, found: 79 } });
    // One number too many.
    let e = rawfield_err(&format!("{text}0\n"), &mesh);
    assert_eq!(e, FormatError { line: 82, kind: FormatErrorKind::WrongCount { declared: 80, found: 81 } });
}

#[test]
fn rawfield_vectors_off_the_face_plane() {
    let mesh = shapes::icosphere(1);
    let text = rawfield_text(&mesh);
    let normal = mesh.face_frame(FaceId(5)).unwrap().normal;
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    // Tilt face 5's vectors by about 0.1 rad out of its plane.
    let values: Vec<f64> = lines[6].split_whitespace().map(|t| t.parse().unwrap()).collect();
    let tilted: Vec<String> = values
        .chunks(3)
        .flat_map(|c| {
            let v = Vector3::new(c[0], c[1], c[2]) + 0.1 * normal;
            [v.x, v.y, v.z]
        })
        .map(|x| x.to_string())
        .collect();
    lines[6] = tilted.join(" ");
    let e = rawfield_err(&(lines.join("\n") + "\n"), &mesh);
    assert_eq!(e.line, 7);
    match e.kind {
        FormatErrorKind::OffPlane { face: FaceId(5), vector: 0, sine } => assert!((sine - 0.1f64.sin()).abs() < 0.01),
        k => panic!("expected OffPlane at face 5, got {k}"),
    }
    // Non-numbers are named too.
    let e = rawfield_err(&text.replacen("4 80\n", "4 80\nnan ", 1), &mesh);
    assert_eq!(e.line, 2);
    assert!(matches!(e.kind, FormatErrorKind::NonFinite { value } if value.is_nan()), "{e}");
}
