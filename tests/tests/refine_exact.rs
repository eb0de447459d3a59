//! Strict exactness with refinement (issue "Exact means exact"): on every closed shared mesh, one
//! singularity carrying the whole Euler characteristic for N = 2, 3, 4, 6, the shared specs and
//! venus' forced vertices design exactly — the singularities counted in this test, independently
//! of the design's report, are the prescribed ones vertex by vertex — and refinement keeps every
//! input vertex's id and position and puts every face inside its input face.

use metrosy_mesh::{FaceId, SurfaceMesh, VertexId};
use metrosy_rosy::{Design, DesignOptions, DesignStatus, RosySpec, design_with, io as rosy_io};
use metrosy_tests::{CLOSED_MESHES, count, load_shared_mesh, shared_file, spread_out};

/// The mesh a design's field lives on.
fn field_mesh<'a>(input: &'a SurfaceMesh, d: &'a Design) -> &'a SurfaceMesh {
    d.refinement.as_ref().map_or(input, |r| r.mesh())
}

/// Asserts that `d` is strictly exact for `spec` on `input` by the independent count, and that
/// the refinement (if any) is faithful to the input.
fn assert_strictly_exact(label: &str, input: &SurfaceMesh, spec: &RosySpec, d: &Design) {
    let mesh = field_mesh(input, d);
    let vectors = d.field.vectors(mesh).expect("field fits its mesh");
    let mut counted = count::singularities(mesh, &vectors, spec.n);
    let mut want: Vec<(VertexId, i32)> = spec.singularities.iter().copied().filter(|s| s.1 != 0).collect();
    counted.sort_unstable();
    want.sort_unstable();
    assert_eq!(counted, want, "{label}: counted singularities differ from the spec");
    assert_eq!(d.status(), DesignStatus::Exact, "{label}: the design's own status");
    let Some(r) = &d.refinement else { return };
    let refined = r.mesh();
    assert!(refined.num_vertices() >= input.num_vertices());
    for v in input.vertices() {
        assert_eq!(refined.position(v), input.position(v), "{label}: {v} moved");
    }
    assert_eq!(refined.euler_characteristic(), input.euler_characteristic(), "{label}");
    // Every face lies in the plane of its input face, inside it (barycentric coordinates of its
    // centroid non-negative).
    for f in refined.faces() {
        let parent: FaceId = r.refinement.parent[f];
        let [a, b, c] = input.face_vertices(parent).map(|v| input.position(v).coords);
        let [p, q, s] = refined.face_vertices(f).map(|v| refined.position(v).coords);
        let centroid = (p + q + s) / 3.0;
        let (n, area2) = ((b - a).cross(&(c - a)), (b - a).cross(&(c - a)).norm_squared());
        type V = metrosy_mesh::nalgebra::Vector3<f64>;
        let bary = |x: &V, y: V, z: V| (y - x).cross(&(z - x)).dot(&n) / area2;
        let w = [bary(&centroid, b, c), bary(&centroid, c, a), bary(&centroid, a, b)];
        let scale = (b - a).norm() + (c - a).norm();
        assert!(w.iter().all(|&x| x > -1e-9), "{label}: face {f} outside its parent {parent}: {w:?}");
        assert!((centroid - a).dot(&n).abs() <= 1e-9 * scale * n.norm(), "{label}: face {f} off its parent's plane");
    }
}

fn design_refined(mesh: &SurfaceMesh, spec: &RosySpec) -> Design {
    let options = DesignOptions::default().with_refine(true);
    design_with(mesh, spec, &options, |_| {}).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn one_singularity_carrying_chi_is_exact_with_refinement() {
    let mut refined = 0;
    for name in CLOSED_MESHES {
        let Some(mesh) = load_shared_mesh(name) else { return };
        let v = spread_out(&mesh, 1, 7)[0];
        for n in [2u32, 3, 4, 6] {
            let k = (mesh.euler_characteristic() * i64::from(n)) as i32;
            let spec = RosySpec::new(n, if k == 0 { vec![] } else { vec![(v, k)] });
            let d = design_refined(&mesh, &spec);
            let label = format!("{name} N = {n} k = {k} at {v}");
            assert_strictly_exact(&label, &mesh, &spec, &d);
            if let Some(r) = &d.refinement {
                println!("{label}: {} rounds, {} → {} faces", r.rounds.len(), mesh.num_faces(), r.mesh().num_faces());
                refined += 1;
            }
        }
    }
    assert!(refined > 10, "only {refined} designs needed refinement");
}

#[test]
fn shared_specs_and_venus_forced_vertices_are_exact_with_refinement() {
    let cases = [
        ("bimba_1k.obj", "specs/bimba_1k_corners.sings"),
        ("venus_100k.obj", "specs/venus_100k_corners.sings"),
        ("venus_100k.obj", "peers/venus_100k.sings"),
        ("fertility_9k.obj", "peers/fertility_9k.sings"),
        ("amphora.obj", "peers/amphora.sings"),
    ];
    for (name, spec_file) in cases {
        let (Some(path), Some(mesh)) = (shared_file(spec_file), load_shared_mesh(name)) else { return };
        let sings = rosy_io::read_sings(&path, Some(&mesh)).expect("shared spec reads");
        let spec = RosySpec::new(sings.n, sings.singularities.clone());
        let d = design_refined(&mesh, &spec);
        assert_strictly_exact(&format!("{name} {spec_file}"), &mesh, &spec, &d);
    }
    // Venus' corner spec has three valence-3 vertices whose angle defect no ring of three jumps
    // can turn: the design refines there.
    let (Some(mesh), Some(path)) = (load_shared_mesh("venus_100k.obj"), shared_file("specs/venus_100k_corners.sings"))
    else {
        return;
    };
    let sings = rosy_io::read_sings(&path, Some(&mesh)).unwrap();
    let spec = RosySpec::new(sings.n, sings.singularities);
    let plain = design_with(&mesh, &spec, &DesignOptions::default(), |_| {}).unwrap();
    assert_eq!(plain.forced.iter().filter(|f| f.group.is_empty()).count(), 3, "{:?}", plain.forced);
    assert_eq!(plain.status(), DesignStatus::Forced);
    let d = design_refined(&mesh, &spec);
    let r = d.refinement.as_ref().expect("venus refines");
    for f in plain.forced.iter().filter(|f| f.group.is_empty()) {
        assert!(
            r.rounds.iter().flat_map(|x| &x.reasons).any(
                |reason| matches!(reason, metrosy_rosy::design::RefineReason::Vertex { vertex, .. } if *vertex == f.vertex)
            ),
            "forced vertex {} was not refined",
            f.vertex
        );
    }
}

/// Without refinement a spread design is not exact, says so, and still honours the prescribed
/// sum inside its ball.
#[test]
fn a_spread_design_is_not_exact() {
    let mesh = metrosy_mesh::shapes::genus_surface(3, 3);
    let v = mesh.vertices().find(|&v| mesh.valence(v) == 6).expect("a valence-6 vertex");
    let spec = RosySpec::new(4, vec![(v, -16)]);
    let d = design_with(&mesh, &spec, &DesignOptions::default(), |_| {}).unwrap();
    assert!(!d.is_exact());
    assert!(matches!(d.status(), DesignStatus::Spread | DesignStatus::Forced), "{:?}", d.status());
    let vectors = d.field.vectors(&mesh).unwrap();
    let counted = count::singularities(&mesh, &vectors, 4);
    assert!(counted.len() > 1, "one vertex of valence 6 cannot show k = −16: {counted:?}");
    assert_eq!(counted.iter().map(|s| s.1).sum::<i32>(), -16);
    // The centre carries what its ring can, never nothing.
    assert!(counted.iter().any(|s| s.0 == v), "the centre {v} is regular: {counted:?}");
    assert!(d.extra_singularities() > 0);
    let r = design_refined(&mesh, &spec);
    assert_strictly_exact("genus 3, k = −16 at one vertex", &mesh, &spec, &r);
}
