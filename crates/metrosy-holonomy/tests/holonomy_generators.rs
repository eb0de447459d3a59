//! Tree-cotree: counts, independence (checked independently over Z/2), ordering, lengths, and
//! the cut opening the mesh into a disk.

mod common;

use common::{scramble, shape, z2_rank};
use metrosy_holonomy::{BasisOptions, GeneratorKind, HomologyBasis, develop_disk};
use metrosy_mesh::{SurfaceMesh, VertexId};
use proptest::prelude::*;

fn check(mesh: &SurfaceMesh, cones: Vec<VertexId>) -> Result<(), TestCaseError> {
    let lengths = mesh.edge_lengths();
    let options = BasisOptions::default().with_cones(cones.clone());
    let basis = HomologyBasis::new(mesh, &lengths, &options).unwrap();
    let comps = mesh.components().components;
    prop_assert_eq!(basis.components.len(), comps.len());
    let (mut handles, mut boundaries, mut independent) = (0, 0, 0);
    for (t, c) in basis.components.iter().zip(&comps) {
        prop_assert_eq!(2 * t.genus as i64, 2 - c.euler_characteristic - c.boundary_loops as i64);
        prop_assert_eq!(t.genus as i64, c.genus);
        handles += 2 * t.genus;
        boundaries += t.boundary_loops;
        independent += 2 * t.genus + t.boundary_loops.saturating_sub(1);
    }
    prop_assert_eq!(basis.handles().count(), handles);
    prop_assert_eq!(basis.boundaries().count(), boundaries);
    prop_assert_eq!(basis.cones().count(), cones.len());
    prop_assert_eq!(basis.generators.len(), handles + boundaries + cones.len());
    prop_assert_eq!(basis.independent().count(), independent);

    let independent_loops: Vec<_> = basis.independent().map(|g| &g.dual_loop).collect();
    let homology_loops: Vec<_> = basis.handles().chain(basis.boundaries()).map(|g| &g.dual_loop).collect();
    prop_assert_eq!(z2_rank(mesh, &independent_loops), independent);
    prop_assert_eq!(z2_rank(mesh, &homology_loops), independent);
    // Loops around vertices are null-homologous on the surface.
    let cone_loops: Vec<_> = basis.cones().map(|g| &g.dual_loop).collect();
    prop_assert_eq!(z2_rank(mesh, &cone_loops), 0);

    // Lengths are the loops' lengths, shortest first within each kind.
    for g in &basis.generators {
        prop_assert!((g.length - g.dual_loop.length(mesh, &lengths).unwrap()).abs() < 1e-12);
    }
    for w in basis.handles().collect::<Vec<_>>().windows(2) {
        prop_assert!(w[0].component < w[1].component || w[0].length <= w[1].length);
    }
    for g in basis.boundaries() {
        // A boundary loop stays in the faces at its boundary.
        let GeneratorKind::Boundary { boundary_loop, .. } = g.kind else { unreachable!() };
        let b = &mesh.boundary_loops()[boundary_loop];
        let at_boundary: std::collections::HashSet<_> =
            b.halfedges.iter().flat_map(|&h| mesh.vertex_faces(mesh.tail(h))).collect();
        prop_assert!(g.dual_loop.faces().all(|f| at_boundary.contains(&f)));
    }
    // On a disk the boundary loop encloses every interior vertex: its holonomy is their total
    // curvature (mod 2π).
    if comps.len() == 1 && comps[0].genus == 0 && comps[0].boundary_loops == 1 {
        let rho = metrosy_holonomy::Connection::from_lengths(mesh, &lengths).unwrap();
        let k =
            metrosy_mesh::intrinsic::curvatures(mesh, &metrosy_mesh::intrinsic::corner_angles(mesh, &lengths).unwrap());
        let enclosed: f64 = mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)).map(|v| k[v]).sum();
        let b = basis.boundaries().next().unwrap();
        let hol = metrosy_holonomy::holonomy(&rho, &b.dual_loop).unwrap();
        prop_assert!(metrosy_holonomy::reduce_angle(hol - enclosed).abs() < 1e-9, "{hol} vs {enclosed}");
    }
    // The tree-cotree cut opens every component into one disk.
    let disk = develop_disk(mesh, &lengths, basis.cut_graph()).unwrap();
    prop_assert_eq!(disk.roots.len(), comps.len());
    // Uncut edges are shared exactly by the two faces' layouts.
    for e in mesh.edges() {
        let h = mesh.edge_halfedge(e);
        let Some(g) = mesh.opposite_face(h) else { continue };
        let f = mesh.face(h).unwrap();
        let (t, n) = (mesh.twin(h), mesh.next(h));
        let same = (disk.corners[f][h.index() % 3] - disk.corners[g][mesh.next(t).index() % 3]).norm() < 1e-9
            && (disk.corners[f][n.index() % 3] - disk.corners[g][t.index() % 3]).norm() < 1e-9;
        if !basis.cut_graph().is_cut(e) {
            prop_assert!(same, "uncut {e} does not match");
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn basis_counts_and_independence(which in 0usize..6, seed in any::<u64>(), jitter in 0.0..0.2f64, cone in any::<u64>()) {
        let mesh = scramble(&shape(which), seed, jitter);
        let cones: Vec<VertexId> = mesh
            .vertices()
            .filter(|&v| mesh.is_interior_vertex(v))
            .filter(|v| (v.0 as u64).wrapping_mul(cone | 1) % 17 == 0)
            .take(3)
            .collect();
        check(&mesh, cones)?;
    }
}

#[test]
fn several_components() {
    // A torus and a cylinder side by side, in one mesh.
    let a = shapes_torus();
    let b = common::cylinder(8, 3);
    let n = a.num_vertices() as u32;
    let mut p = a.positions().as_slice().to_vec();
    p.extend(b.positions().as_slice().iter().map(|q| q + nalgebra::Vector3::new(10.0, 0.0, 0.0)));
    let mut t = a.triangles();
    t.extend(b.triangles().into_iter().map(|f| f.map(|v| v + n)));
    let mesh = SurfaceMesh::new(p, t).unwrap();
    check(&mesh, vec![]).unwrap();
    let basis = HomologyBasis::new(&mesh, &mesh.edge_lengths(), &BasisOptions::default()).unwrap();
    assert_eq!(basis.components.iter().map(|c| (c.genus, c.boundary_loops)).collect::<Vec<_>>(), [(1, 0), (0, 2)]);
}

fn shapes_torus() -> SurfaceMesh {
    metrosy_mesh::shapes::torus(3.0, 1.0, 9, 6)
}
