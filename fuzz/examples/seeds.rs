//! Writes the seed corpora of the fuzz targets: `seeds SHARED_DIR CORPUS_DIR`.
//!
//! `SHARED_DIR` is the shared data folder (with `meshes/`, `specs/`); small meshes from it are
//! converted with the crate's own writers, and a few hand-made inputs cover the syntax the
//! meshes do not use. Run through `fuzz/seed.sh`.

use metrosy_mesh::io::{self, PlyEncoding};
use metrosy_mesh::{FaceData, shapes};
use metrosy_rosy::RosyField;
use metrosy_rosy::io::{format_rawfield, format_sings};
use std::path::{Path, PathBuf};

fn put(corpus: &Path, target: &str, name: &str, bytes: &[u8]) {
    let dir = corpus.join(target);
    std::fs::create_dir_all(&dir).expect("corpus folder can be created");
    std::fs::write(dir.join(name), bytes).expect("seed can be written");
}

fn main() {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let [shared, corpus] = args.as_slice() else {
        eprintln!("usage: seeds SHARED_DIR CORPUS_DIR");
        std::process::exit(2);
    };
    let meshes = shared.join("meshes");
    let mut soups = Vec::new();
    for name in ["cat_head.obj", "bad/moebius.obj"] {
        match std::fs::read(meshes.join(name)) {
            Ok(bytes) => {
                put(corpus, "obj", &name.replace('/', "_"), &bytes);
                soups.push(io::obj::parse(&bytes).expect("shared seed meshes parse"));
            }
            Err(e) => eprintln!("skipping {name}: {e}"),
        }
    }
    let ico = shapes::icosphere(0);
    soups.push(io::MeshSource {
        positions: ico.positions().as_slice().to_vec(),
        triangles: ico.triangles(),
        polygons_triangulated: 0,
        format: io::Format::Obj,
    });
    for (k, s) in soups.iter().enumerate() {
        let (p, t) = (&s.positions, &s.triangles);
        let mut b = Vec::new();
        io::write_off(&mut b, p, t).expect("in-memory write");
        put(corpus, "off", &format!("mesh{k}.off"), &b);
        for (enc, tag) in [
            (PlyEncoding::Ascii, "ascii"),
            (PlyEncoding::BinaryLittleEndian, "le"),
            (PlyEncoding::BinaryBigEndian, "be"),
        ] {
            let mut b = Vec::new();
            io::write_ply(&mut b, p, t, enc).expect("in-memory write");
            put(corpus, "ply", &format!("mesh{k}_{tag}.ply"), &b);
        }
    }
    // Syntax the converted meshes lack.
    put(corpus, "obj", "syntax.obj", b"v 0 0 0\nv 1 0 0\nv 1 1 0 # c\nv 0 1 0\nvt 0 0\nf 1/1/1 2//1 3 4\nf -4 -2 -1\n");
    put(
        corpus,
        "off",
        "coff.off",
        b"COFF\n# square\n4 2 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n1 1 0 1 1 1 1\n0 1 0 1 1 1 1\n4 0 1 2 3\n3 0 2 3\n",
    );
    let mut b =
        b"ply\nformat binary_big_endian 1.0\ncomment c\nelement vertex 4\nproperty float x\nproperty uchar red\n\
property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nelement edge 1\n\
property int a\nend_header\n"
            .to_vec();
    for v in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.5]] {
        b.extend(v[0].to_be_bytes());
        b.push(7);
        b.extend(v[1].to_be_bytes());
        b.extend(v[2].to_be_bytes());
    }
    b.push(4);
    for i in [0i32, 1, 2, 3] {
        b.extend(i.to_be_bytes());
    }
    b.extend(5i32.to_be_bytes());
    put(corpus, "ply", "mixed_be.ply", &b);

    // .sings: the shared specs, and one written here.
    for name in ["bimba_1k_corners.sings"] {
        if let Ok(bytes) = std::fs::read(shared.join("specs").join(name)) {
            put(corpus, "sings", name, &bytes);
        }
    }
    let sings = [(metrosy_mesh::VertexId(0), 1), (metrosy_mesh::VertexId(5), -1), (metrosy_mesh::VertexId(7), 2)];
    put(corpus, "sings", "small.sings", format_sings(4, &sings).as_bytes());
    put(corpus, "sings", "comments.sings", b"# header\n1 2\n3 1 # a cone\n\n4 -1\n");

    // JSON specs for the icosphere(1) (42 vertices, 80 faces) and grid(6) (49 vertices) of the
    // spec_json target.
    let specs: [&[u8]; 6] = [
        br#"{"n": 4, "align_boundary": true}"#,
        br#"{"n": 2, "singularities": [{"vertex": 17, "k": 1}, {"vertex": 31, "k": -1}], "align_boundary": true, "metric": "ricci_flow"}"#,
        br#"{"n": 4, "singularities": [{"vertex": 0, "k": 1}, {"vertex": 5, "k": 1}, {"vertex": 7, "k": 1}, {"vertex": 11, "k": 1}, {"vertex": 20, "k": 1}, {"vertex": 25, "k": 1}, {"vertex": 30, "k": 1}, {"vertex": 41, "k": 1}]}"#,
        br#"{"n": 1, "singularities": [{"vertex": 3, "k": 2}], "base": {"face": 0, "direction": [1.0, 0.0, 0.0]}, "metric": "input"}"#,
        br#"{"n": 2, "singularities": [{"vertex": 1, "k": 2}, {"vertex": 9, "k": 2}], "metric": "ricci_flow"}"#,
        br#"{"n": 4, "singularities": [{"vertex": 2, "k": 4}, {"vertex": 8, "k": 4}], "loops": [{"vertices": [0, 1, 2], "turning": 0}], "metric": "linear_scaling"}"#,
    ];
    for (i, s) in specs.iter().enumerate() {
        put(corpus, "spec_json", &format!("spec{i}.json"), s);
    }

    // .rawfield on the icosphere the target uses.
    let mesh = shapes::icosphere(1);
    for n in [1u32, 2, 4] {
        let angles = FaceData::from_vec(vec![0.3 * f64::from(n); mesh.num_faces()]);
        let field = RosyField::new(n, angles).expect("finite angles");
        put(corpus, "rawfield", &format!("unit{n}.rawfield"), format_rawfield(&field, &mesh).expect("fits").as_bytes());
        let mags = FaceData::from_vec((0..mesh.num_faces()).map(|f| 1.0 + f as f64 * 0.01).collect());
        let field = field.with_magnitudes(mags).expect("finite magnitudes");
        put(corpus, "rawfield", &format!("mag{n}.rawfield"), format_rawfield(&field, &mesh).expect("fits").as_bytes());
    }
    println!("seeds written to {}", corpus.display());
}
