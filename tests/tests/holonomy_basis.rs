//! Tree-cotree on the shared real meshes: 2g + b (+ cones) loops, of which 2g + max(b − 1, 0)
//! are independent in homology over Z/2 (checked against relative cycles found independently of
//! the library), and the counts of `INDEX.md`.

// The rank check is shared with the holonomy crate's property tests.
#[path = "../../crates/metrosy-holonomy/tests/common/mod.rs"]
mod common;

use metrosy_holonomy::{BasisOptions, Connection, HomologyBasis, develop, develop_disk, holonomy, reduce_angle};
use metrosy_mesh::VertexId;
use metrosy_tests::{load_mesh, read_index};

#[test]
fn basis_of_every_shared_mesh() {
    let Some(dir) = metrosy_tests::meshes_dir() else { return };
    let meshes: Vec<_> =
        read_index(&dir).into_iter().filter(|r| r.file.ends_with(".obj") && !r.file.starts_with("bad/")).collect();
    assert!(meshes.len() >= 10, "INDEX.md lists {} good meshes", meshes.len());
    for row in meshes {
        let (file, b, genus) = (&row.file, row.boundary_loops, row.genus.expect("a good mesh has a genus"));
        let mesh = load_mesh(&dir.join(file));
        let lengths = mesh.edge_lengths();
        // A few cones: interior vertices spread over the mesh.
        let cones: Vec<VertexId> =
            mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)).step_by(mesh.num_vertices() / 3 + 1).collect();
        let basis = HomologyBasis::new(&mesh, &lengths, &BasisOptions::default().with_cones(cones.clone())).unwrap();
        assert_eq!(basis.components.len(), 1, "{file}");
        let t = basis.components[0];
        assert_eq!((t.genus as i64, t.boundary_loops), (genus, b), "{file}");
        assert_eq!(2 * t.genus as i64, 2 - t.euler_characteristic - b as i64, "{file}");
        let g = t.genus;
        assert_eq!(basis.handles().count(), 2 * g, "{file}");
        assert_eq!(basis.boundaries().count(), b, "{file}");
        assert_eq!(basis.cones().count(), cones.len(), "{file}");
        assert_eq!(basis.generators.len(), 2 * g + b + cones.len(), "{file}");
        let independent = 2 * g + b.saturating_sub(1);
        let ind: Vec<_> = basis.independent().map(|x| &x.dual_loop).collect();
        assert_eq!(ind.len(), independent, "{file}");
        assert_eq!(common::z2_rank(&mesh, &ind), independent, "{file}: independent loops");
        let all: Vec<_> = basis.handles().chain(basis.boundaries()).map(|x| &x.dual_loop).collect();
        assert_eq!(common::z2_rank(&mesh, &all), independent, "{file}: all loops");

        // Development and holonomy agree; the cut opens the mesh into one disk.
        let rho = Connection::from_lengths(&mesh, &lengths).unwrap();
        for x in &basis.generators {
            let d = develop(&mesh, &lengths, &x.dual_loop).unwrap();
            let hol = holonomy(&rho, &x.dual_loop).unwrap();
            assert!(reduce_angle(d.holonomy.rotation - hol).abs() < 1e-8, "{file}: {:?}", x.kind);
        }
        let disk = develop_disk(&mesh, &lengths, basis.cut_graph()).unwrap();
        assert_eq!(disk.roots.len(), 1, "{file}");
        eprintln!(
            "{file}: g = {g}, b = {b}, handle lengths {:?}",
            basis.handles().map(|x| (x.length * 1e3).round() / 1e3).collect::<Vec<_>>()
        );
    }
}
