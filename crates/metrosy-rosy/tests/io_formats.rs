//! Directional's `.sings` and `.rawfield` formats: round trips and every malformed input.

mod common;

use common::{Rng, jitter, random_field, shape};
use metrosy_mesh::{FaceId, VertexId};
use metrosy_rosy::io::{
    FileErrorKind, FormatErrorKind as K, RawfieldOptions, Sings, format_rawfield, format_sings, parse_rawfield,
    parse_sings, read_rawfield, read_sings, write_rawfield, write_sings,
};
use metrosy_rosy::matching::red_n;
use metrosy_rosy::{MetricView, RosyField, TopologyReport};
use std::f64::consts::TAU;

#[test]
fn sings_round_trip_and_errors() {
    let s = vec![(VertexId(3), 1), (VertexId(0), -2)];
    let text = format_sings(4, &s);
    assert_eq!(parse_sings(&text, Some(4)).unwrap(), Sings { n: 4, singularities: s.clone() });
    let kind = |t: &str, nv| parse_sings(t, nv).unwrap_err();
    assert_eq!(kind("", None).kind, K::MissingHeader);
    assert_eq!(kind("4 2\n3 1\n", None).line, 2);
    assert!(matches!(kind("4 2\n3 1\n", None).kind, K::WrongCount { declared: 2, found: 1 }));
    assert!(matches!(kind("4 1\n3 1\n4 1\n", None).kind, K::WrongCount { declared: 1, .. }));
    let e = kind("4 1\n3 x\n", None);
    assert_eq!((e.line, e.kind), (2, K::BadNumber { token: "x".into(), expected: "an integer" }));
    assert!(
        matches!(kind("4 1\n\n\n7 1\n", Some(5)), e if e.line == 4 && e.kind == K::VertexOutOfRange { vertex: 7, vertices: 5 })
    );
    assert!(matches!(kind("4 2\n1 1\n1 1\n", None).kind, K::DuplicateVertex { vertex: VertexId(1) }));
    assert!(matches!(kind("0 0\n", None).kind, K::ZeroOrder));
    assert!(matches!(kind("4 1 2\n", None).kind, K::ValueCount { expected: 2, found: 3 }));
    let e = kind("4 1\n-3 1\n", None);
    assert!(e.to_string().contains("line 2: vertex -3 is negative"), "{e}");
    assert_eq!((e.line, e.kind), (2, K::NegativeVertex { vertex: -3 }));
    // A lying header allocates nothing: the count is checked against the entries present.
    assert!(matches!(kind("4 18446744073709551615\n1 1\n", None).kind, K::WrongCount { found: 1, .. }));

    let dir = std::env::temp_dir().join(format!("metrosy-rosy-io-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("a.sings");
    write_sings(&path, 4, &s).unwrap();
    assert_eq!(read_sings(&path, None).unwrap().singularities, s);
    let missing = read_sings(dir.join("none.sings"), None).unwrap_err();
    assert!(matches!(missing.kind, FileErrorKind::Io(_)));
    assert!(missing.to_string().contains("none.sings"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn rawfield_round_trip_in_any_vector_order() {
    let mesh = jitter(&shape(1), 0.2, &mut Rng::new(1));
    let metric = MetricView::of_embedding(&mesh).unwrap();
    for n in [1u32, 2, 3, 4, 6] {
        let field = random_field(&mesh, n, &mut Rng::new(n as u64));
        let text = format_rawfield(&field, &mesh).unwrap();
        let back = parse_rawfield(&text, &mesh, &RawfieldOptions::default()).unwrap();
        for f in mesh.faces() {
            assert!(red_n(back.angle(f) - field.angle(f), n).abs() < 1e-12);
            // The file's first vector stays the representative.
            assert!(red_n(back.angle(f) - field.angle(f), 1).abs() < 1e-9);
        }
        // Shuffle the N vectors of every face: the same set, the same field.
        let mut rng = Rng::new(99);
        let mut shuffled = String::new();
        for (i, line) in text.lines().enumerate() {
            if i == 0 {
                shuffled.push_str(line);
            } else {
                let nums: Vec<&str> = line.split_whitespace().collect();
                let mut vecs: Vec<&[&str]> = nums.chunks(3).collect();
                for j in (1..vecs.len()).rev() {
                    vecs.swap(j, (rng.next_u64() % (j as u64 + 1)) as usize);
                }
                shuffled.push_str(&vecs.concat().join(" "));
            }
            shuffled.push('\n');
        }
        let again = parse_rawfield(&shuffled, &mesh, &RawfieldOptions::default()).unwrap();
        for f in mesh.faces() {
            assert!(red_n(again.angle(f) - field.angle(f), n).abs() < 1e-12);
        }
        let r0 = TopologyReport::new(&mesh, &field, &metric).unwrap();
        let r1 = TopologyReport::new(&mesh, &again, &metric).unwrap();
        assert_eq!(r0.singularities, r1.singularities);
    }
    // Magnitudes survive.
    let field = random_field(&mesh, 4, &mut Rng::new(5));
    let mags = mesh.faces().map(|f| 0.5 + f.0 as f64 * 0.01).collect();
    let field = field.with_magnitudes(mags).unwrap();
    let back = parse_rawfield(&format_rawfield(&field, &mesh).unwrap(), &mesh, &RawfieldOptions::default()).unwrap();
    for f in mesh.faces() {
        assert!((back.magnitude(f) - field.magnitude(f)).abs() < 1e-12);
    }
    let dir = std::env::temp_dir().join(format!("metrosy-rosy-raw-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    write_rawfield(dir.join("f.rawfield"), &field, &mesh).unwrap();
    let read = read_rawfield(dir.join("f.rawfield"), &mesh, &RawfieldOptions::default()).unwrap();
    assert_eq!(read.n(), 4);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn rawfield_errors_name_line_and_face() {
    let mesh = shape(0);
    let field = RosyField::new(2, mesh.face_data(0.3)).unwrap();
    let good = format_rawfield(&field, &mesh).unwrap();
    let opts = RawfieldOptions::default();
    let lines: Vec<String> = good.lines().map(String::from).collect();
    let edit = |i: usize, s: &str| {
        let mut l = lines.clone();
        l[i] = s.to_string();
        l.join("\n")
    };
    let e = parse_rawfield("2 5\n", &mesh, &opts).unwrap_err();
    assert_eq!((e.line, e.kind), (1, K::FaceCount { declared: 5, faces: mesh.num_faces() }));
    let e = parse_rawfield(&lines[..10].join("\n"), &mesh, &opts).unwrap_err();
    assert!(matches!(e.kind, K::WrongCount { found: 9, .. }), "{e}");
    let e = parse_rawfield(&(good.clone() + "1 2 3\n"), &mesh, &opts).unwrap_err();
    assert!(matches!(e.kind, K::WrongCount { .. }));
    let e = parse_rawfield(&edit(3, "1 0 0 nan 0 0"), &mesh, &opts).unwrap_err();
    assert!(e.line == 4 && matches!(e.kind, K::BadNumber { .. } | K::NonFinite { .. }), "{e}");
    let e = parse_rawfield(&edit(3, "0 0 0 0 0 0"), &mesh, &opts).unwrap_err();
    assert_eq!((e.line, e.kind), (4, K::ZeroVector { face: FaceId(2), vector: 0 }));
    // A face's normal as a field vector.
    let frame = mesh.face_frame(FaceId(2)).unwrap();
    let (nx, x) = (frame.normal, frame.x);
    let e =
        parse_rawfield(&edit(3, &format!("{} {} {} {} {} {}", nx.x, nx.y, nx.z, -nx.x, -nx.y, -nx.z)), &mesh, &opts)
            .unwrap_err();
    assert!(matches!(e.kind, K::OffPlane { face: FaceId(2), vector: 0, .. }), "{e}");
    // Two vectors at a quarter turn are not a 2-RoSy.
    let y = frame.y;
    let e = parse_rawfield(&edit(3, &format!("{} {} {} {} {} {}", x.x, x.y, x.z, y.x, y.y, y.z)), &mesh, &opts)
        .unwrap_err();
    assert!(matches!(e.kind, K::NotRosy { face: FaceId(2), .. }), "{e}");
    // Unequal lengths.
    let e = parse_rawfield(
        &edit(3, &format!("{} {} {} {} {} {}", x.x, x.y, x.z, -2.0 * x.x, -2.0 * x.y, -2.0 * x.z)),
        &mesh,
        &opts,
    )
    .unwrap_err();
    assert!(matches!(e.kind, K::NotRosy { .. }), "{e}");
    // The same vector twice.
    let t = TAU / 2.0;
    let d = frame.direction(0.3 + t);
    let e = parse_rawfield(&edit(3, &format!("{} {} {} {} {} {}", d.x, d.y, d.z, d.x, d.y, d.z)), &mesh, &opts)
        .unwrap_err();
    assert!(matches!(e.kind, K::NotRosy { .. }), "{e}");
    assert!(matches!(parse_rawfield("", &mesh, &opts).unwrap_err().kind, K::MissingHeader));
    assert!(matches!(parse_rawfield("0 320\n", &mesh, &opts).unwrap_err().kind, K::ZeroOrder));
}

/// Found by review: a vector of finite components whose length overflows was reported as zero.
#[test]
fn rawfield_vector_with_overflowing_length_is_not_called_zero() {
    let mesh = metrosy_mesh::shapes::icosphere(0);
    let mut text = format!("1 {}\n", mesh.num_faces());
    text.push_str("1e200 1e200 1e200\n");
    for _ in 1..mesh.num_faces() {
        text.push_str("1 0 0\n");
    }
    let e = parse_rawfield(&text, &mesh, &RawfieldOptions::default()).unwrap_err();
    assert_eq!(e.line, 2);
    assert!(matches!(e.kind, K::NonFinite { value } if value == f64::INFINITY), "{e}");
}
