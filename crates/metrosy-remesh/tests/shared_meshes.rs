//! Remeshing shared genus-0 meshes with designed specs (farthest-point cones: 8 of index 1/4 for
//! quads, 12 of index 1/6 for triangles) at two sizes. Counts are made here from the face list.

use metrosy_mesh::{SurfaceMesh, VertexId, io, sampling};
use metrosy_remesh::{Lattice, RemeshError, RemeshOptions, Size, remesh};
use std::collections::{HashMap, HashSet};

fn spec(mesh: &SurfaceMesh, lattice: Lattice) -> metrosy_metric::ConeSpec {
    let count = match lattice {
        Lattice::Square => 8,
        Lattice::Triangular => 12,
    };
    let all: Vec<VertexId> = mesh.vertices().collect();
    let cones = sampling::farthest_points(mesh, &all, VertexId(0), count).unwrap();
    let sings: Vec<_> = cones.iter().map(|&v| (v, 1)).collect();
    lattice.spec_from_sings(mesh, lattice.order(), &sings).unwrap().0
}

/// Independent counts: V − E + F, edges used twice, the valence of every vertex.
fn check(mesh: &SurfaceMesh, r: &metrosy_remesh::Remesh, lattice: Lattice) {
    let mut uses: HashMap<(u32, u32), usize> = HashMap::new();
    for f in &r.mesh.faces {
        assert_eq!(f.len(), lattice.face_sides());
        for i in 0..f.len() {
            let (a, b) = (f[i], f[(i + 1) % f.len()]);
            *uses.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    assert!(uses.values().all(|&u| u == 2), "not a closed manifold");
    let mut nbrs: HashMap<u32, HashSet<u32>> = HashMap::new();
    for &(a, b) in uses.keys() {
        nbrs.entry(a).or_default().insert(b);
        nbrs.entry(b).or_default().insert(a);
    }
    let chi = nbrs.len() as i64 - uses.len() as i64 + r.mesh.faces.len() as i64;
    assert_eq!(chi, mesh.euler_characteristic());
    let regular = lattice.regular_valence() as usize;
    let irregular: Vec<u32> = nbrs.iter().filter(|(_, n)| n.len() != regular).map(|(&v, _)| v).collect();
    assert_eq!(irregular.len(), r.cones.len(), "irregular vertices are exactly the cones");
    for &(v, k) in &r.cones {
        let o = r.mesh.on_vertex.iter().position(|&w| w == Some(v)).expect("a cone is an output vertex") as u32;
        assert_eq!(nbrs[&o].len() as i64, lattice.cone_valence(k), "cone {v}");
    }
}

#[test]
fn spot_low_quads_and_triangles_at_two_sizes() {
    let Some(path) = metrosy_testkit::mesh_file("spot_low.obj") else { return };
    let mesh = io::load(path).unwrap();
    for lattice in [Lattice::Square, Lattice::Triangular] {
        let s = spec(&mesh, lattice);
        for faces in [1000, 4000] {
            let options = RemeshOptions::default().with_lattice(lattice).with_size(Size::Faces(faces));
            let r = remesh(&mesh, &s, &options).unwrap_or_else(|e| panic!("{lattice:?} {faces}: {e}"));
            check(&mesh, &r, lattice);
            let m = &r.measures;
            println!(
                "spot_low {lattice:?} {faces}: F = {}, V = {}, angle {:.2}/{:.2}°, spread {:.3}, Hausdorff {:.4}, {} stiffening, {:.2} s",
                m.faces,
                m.vertices,
                m.angle_error_mean,
                m.angle_error_p95,
                m.edge_length_spread,
                m.hausdorff(),
                r.quantized.stiffening,
                r.timings.metric + r.timings.layout + r.timings.quantize + r.timings.extract
            );
            assert!(m.hausdorff() < 0.2, "{}", m.hausdorff());
            assert!(r.quantized.max_integer_error < 1e-9 && r.quantized.max_transition_residual < 1e-9);
        }
    }
}

#[test]
fn bunny_quads_are_refused_by_rounding_alone_and_made_by_stiffening() {
    let Some(path) = metrosy_testkit::mesh_file("bunny.obj") else { return };
    let mesh = io::load(path).unwrap();
    let s = spec(&mesh, Lattice::Square);
    let options = RemeshOptions::default()
        .with_size(Size::Faces(2000))
        .with_quantization(metrosy_remesh::quantize::Quantization::Greedy);
    // Greedy rounding alone folds parameter triangles here; they are reported, not hidden.
    let plain = options.with_quantize(options.quantize.with_stiffening(0));
    match remesh(&mesh, &s, &plain) {
        Err(RemeshError::FlippedTriangles { stage, faces }) => {
            assert_eq!(stage, "quantization");
            assert!(!faces.is_empty());
        }
        other => panic!("{:?}", other.map(|r| r.measures)),
    }
    let r = remesh(&mesh, &s, &options).unwrap();
    assert!(r.quantized.stiffening > 0);
    check(&mesh, &r, Lattice::Square);
    println!(
        "bunny: {} faces, {} stiffening rounds, Hausdorff {:.4}",
        r.measures.faces,
        r.quantized.stiffening,
        r.measures.hausdorff()
    );
}

#[test]
fn rocker_arm_without_cones_is_a_regular_grid() {
    // Genus 1 and no cones: the flat metric's handle loops do not rotate, so no compensation is
    // needed and every vertex is regular.
    let Some(path) = metrosy_testkit::mesh_file("rocker_arm_1250.obj") else { return };
    let mesh = io::load(path).unwrap();
    let s = metrosy_metric::ConeSpec::from_cones(&mesh, &[], 4).unwrap();
    let r = remesh(&mesh, &s, &RemeshOptions::default().with_size(Size::Faces(2000))).unwrap();
    check(&mesh, &r, Lattice::Square);
    assert_eq!(r.measures.valences.keys().copied().collect::<Vec<_>>(), vec![4]);
}

#[test]
fn bimba_needs_the_intrinsic_route_and_says_so() {
    let Some(path) = metrosy_testkit::mesh_file("bimba_1k.obj") else { return };
    let mesh = io::load(path).unwrap();
    let s = spec(&mesh, Lattice::Square);
    // Its flat cone metric needs flips: `remesh` takes the intrinsic route and says so.
    let r = remesh(&mesh, &s, &RemeshOptions::default()).unwrap();
    let route = r.route.as_ref().unwrap();
    assert_eq!(route.kind, metrosy_remesh::route::RouteKind::Intrinsic);
    assert!(route.input_refusal.is_some() && route.flips > 0);
    check(&mesh, &r, Lattice::Square);
}
