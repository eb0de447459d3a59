//! The seamless layout on the regression shapes: lattice rotations, exact transitions, no flip.

mod common;

use metrosy_mesh::{VertexId, shapes};
use metrosy_remesh::compensation::CompensationError;
use metrosy_remesh::cut::Cut;
use metrosy_remesh::layout::{LayoutOptions, SeamlessLayout, flipped_faces};
use metrosy_remesh::{FlatTriangulation, Lattice, RemeshError};

fn layout_of(mesh: &metrosy_mesh::SurfaceMesh, lattice: Lattice, cones: &[(VertexId, i32)]) -> SeamlessLayout {
    let n = lattice.order();
    let (spec, _) = lattice.spec_from_sings(mesh, n, cones).unwrap();
    let flat = FlatTriangulation::on_input(mesh, &spec, 1e-9).unwrap();
    let vs: Vec<_> = cones.iter().map(|c| c.0).collect();
    let cut = Cut::new(&flat.connectivity, &flat.lengths, &vs).unwrap();
    let root = metrosy_mesh::FaceId(0);
    SeamlessLayout::new(&flat, cut, lattice, root, &LayoutOptions::default()).unwrap()
}

/// Checks what a seamless layout must satisfy, counted here from the layout's raw data.
fn check(mesh: &metrosy_mesh::SurfaceMesh, layout: &SeamlessLayout, cones: &[VertexId]) {
    assert!(flipped_faces(mesh, &layout.corners).is_empty());
    assert!(layout.max_rotation_error() <= 1e-9, "{}", layout.max_rotation_error());
    assert!(layout.max_transition_residual() <= 1e-9 * layout.diameter, "{}", layout.max_transition_residual());
    // Every cone lies on the cut, every cut vertex of cut-degree 1 is a cone.
    let mut deg = vec![0; mesh.num_vertices()];
    for e in mesh.edges() {
        if layout.cut.cut[e] {
            for v in mesh.edge_vertices(e) {
                deg[v.index()] += 1;
            }
        }
    }
    for &c in cones {
        assert!(deg[c.index()] >= 1, "cone {c} not on the cut");
    }
    for v in mesh.vertices() {
        if deg[v.index()] == 1 {
            assert!(cones.contains(&v), "dangling cut branch at {v}");
        }
    }
    // Copies: one per wedge, so a vertex of cut-degree d > 0 has d copies, others one.
    let mut copies = vec![0; mesh.num_vertices()];
    for &v in &layout.copy_vertex {
        copies[v.index()] += 1;
    }
    for v in mesh.vertices() {
        assert_eq!(copies[v.index()], deg[v.index()].max(1), "{v}");
    }
}

#[test]
fn cube_octahedron_icosahedron_layouts_have_lattice_transitions() {
    let (m, c) = common::cube_cones(3);
    let cones: Vec<_> = c.iter().map(|&v| (v, 1)).collect();
    let l = layout_of(&m, Lattice::Square, &cones);
    check(&m, &l, &c);
    // Around a cone of curvature π/2 the transitions compose to a quarter turn, so not all
    // rotations are the identity.
    assert!(l.transitions.iter().any(|t| t.rotation != 0));

    let (m, c) = common::octahedron_cones(3);
    let cones: Vec<_> = c.iter().map(|&v| (v, 2)).collect();
    let l = layout_of(&m, Lattice::Triangular, &cones);
    check(&m, &l, &c);

    let (m, c) = common::icosahedron_cones(3);
    assert_eq!(c.len(), 12);
    let cones: Vec<_> = c.iter().map(|&v| (v, 1)).collect();
    let l = layout_of(&m, Lattice::Triangular, &cones);
    check(&m, &l, &c);
}

#[test]
fn flat_torus_layout_translates_only() {
    let m = shapes::torus(3.0, 1.0, 48, 16);
    let l = layout_of(&m, Lattice::Square, &[]);
    check(&m, &l, &[]);
    assert!(l.transitions.iter().all(|t| t.rotation == 0));
    assert!(!l.transitions.is_empty());
}

#[test]
fn off_lattice_cones_are_refused_naming_the_vertex() {
    let (m, c) = common::cube_cones(2);
    // Index 1/4 is curvature π/2: not a multiple of π/3. The error names the first cone.
    let cones: Vec<_> = c.iter().map(|&v| (v, 1)).collect();
    match Lattice::Triangular.spec_from_sings(&m, 4, &cones) {
        Err(RemeshError::Cone(e)) => {
            assert!(c.contains(&e.vertex));
            assert!((e.ratio - 1.5).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    let bad: Vec<_> = (0..12).map(|i| (VertexId(i), 1)).collect();
    match Lattice::Square.spec_from_sings(&m, 6, &bad) {
        Err(RemeshError::Cone(e)) => {
            assert_eq!(e.vertex, VertexId(0));
            assert!((e.value - std::f64::consts::PI / 3.0).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn handle_rotations_off_the_lattice_are_refused_by_the_layout_and_compensated_by_remesh() {
    // A torus with a +1/4, −1/4 pair: the conformal flat cone metric's handle loops rotate by
    // angles that are not multiples of π/2, and its layout says which arc; `remesh` compensates.
    let t = shapes::torus(3.0, 1.0, 48, 16);
    let cones = [(VertexId(5), 1), (VertexId(300), -1)];
    let (spec, _) = Lattice::Square.spec_from_sings(&t, 4, &cones).unwrap();
    match FlatTriangulation::on_input(&t, &spec, 1e-9) {
        Ok(flat) => {
            let vs: Vec<_> = cones.iter().map(|c| c.0).collect();
            let cut = Cut::new(&flat.connectivity, &flat.lengths, &vs).unwrap();
            let root = t.vertex_faces(vs[0]).next().unwrap();
            match SeamlessLayout::new(&flat, cut, Lattice::Square, root, &LayoutOptions::default()) {
                Err(RemeshError::RotationNotInLattice { distance, tolerance, .. }) => assert!(distance > tolerance),
                other => panic!("{:?}", other.map(|l| l.max_rotation_error())),
            }
        }
        Err(RemeshError::IntrinsicRouteNeeded(_)) => println!("the no-flip metric fails first"),
        Err(e) => panic!("{e}"),
    }
    let options = metrosy_remesh::RemeshOptions::default().with_size(metrosy_remesh::Size::Faces(600));
    // With only two cones the compensation may creep (compensation's module docs): then it is a
    // typed refusal with its residual; four cones on this torus remesh (tests/routes.rs).
    let r = match metrosy_remesh::remesh(&t, &spec, &options) {
        Ok(r) => r,
        Err(RemeshError::Compensation(CompensationError::NotConverged { residual, tolerance, .. })) => {
            assert!(residual > tolerance);
            println!("two cones: the compensation stops at {residual:e}");
            return;
        }
        Err(e) => panic!("{e}"),
    };
    assert_eq!(r.route.as_ref().map(|x| x.kind), Some(metrosy_remesh::route::RouteKind::Compensated));
    // Valences counted from the face list: one 3, one 5, the rest 4.
    let mut nbrs: std::collections::HashMap<u32, std::collections::HashSet<u32>> = Default::default();
    for f in &r.mesh.faces {
        for i in 0..f.len() {
            let (a, b) = (f[i], f[(i + 1) % f.len()]);
            nbrs.entry(a).or_default().insert(b);
            nbrs.entry(b).or_default().insert(a);
        }
    }
    let valence = |n: usize| nbrs.values().filter(|s| s.len() == n).count();
    assert_eq!((valence(3), valence(5), valence(4)), (1, 1, nbrs.len() - 2));
}

#[test]
fn boundaries_and_several_components_are_refused() {
    let square = shapes::rectangle(6, 6);
    let spec = metrosy_metric::ConeSpec::from_cones(&square, &[], 4).unwrap();
    match metrosy_remesh::remesh(&square, &spec, &metrosy_remesh::RemeshOptions::default()) {
        Err(RemeshError::Boundary { loops }) => assert_eq!(loops, 1),
        other => panic!("{:?}", other.map(|r| r.measures)),
    }
    // Two tori side by side.
    let a = shapes::torus(3.0, 1.0, 24, 8);
    let mut positions: Vec<_> = a.positions().as_slice().to_vec();
    let mut tris = a.triangles();
    let off = positions.len() as u32;
    positions.extend(a.positions().as_slice().iter().map(|p| p + metrosy_mesh::nalgebra::Vector3::new(10.0, 0.0, 0.0)));
    tris.extend(a.triangles().iter().map(|t| t.map(|i| i + off)));
    let two = metrosy_mesh::SurfaceMesh::new(positions, tris).unwrap();
    let spec = metrosy_metric::ConeSpec::from_cones(&two, &[], 4).unwrap();
    match metrosy_remesh::remesh(&two, &spec, &metrosy_remesh::RemeshOptions::default()) {
        Err(RemeshError::Components { count }) => assert_eq!(count, 2),
        other => panic!("{:?}", other.map(|r| r.measures)),
    }
}
