//! Every mesh of `INDEX.md` that the table calls an oriented manifold loads, with the table's
//! counts and topology.

use metrosy_mesh::{io, repair};
use metrosy_tests::{meshes_dir, number_before, read_index};

#[test]
fn oriented_manifolds_match_the_index() {
    let Some(dir) = meshes_dir() else { return };
    let rows: Vec<_> = read_index(&dir).into_iter().filter(|r| r.is_oriented_manifold()).collect();
    assert!(rows.len() >= 10, "the index lists at least ten good meshes");
    for row in &rows {
        let path = dir.join(&row.file);
        let source = io::read_source(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(source.polygons_triangulated, row.polygons.unwrap_or(0), "{}", row.file);
        let mesh = source.build().unwrap_or_else(|e| panic!("{}: {e}", row.file));
        let comps = mesh.components();
        let got = (
            mesh.num_vertices(),
            mesh.num_faces(),
            mesh.num_boundary_loops(),
            comps.components.len(),
            mesh.euler_characteristic(),
            row.genus.map(|_| mesh.genus()),
        );
        let want =
            (row.vertices, row.triangles, row.boundary_loops, row.components, row.euler_characteristic, row.genus);
        assert_eq!(got, want, "{}: (V, F, boundary loops, components, χ, genus)", row.file);
        let genus_by_formula: i64 = comps.components.iter().map(|c| c.genus).sum();
        assert_eq!(
            2 * genus_by_formula,
            2 * row.components as i64 - row.euler_characteristic - row.boundary_loops as i64,
            "{}",
            row.file
        );
        let unreferenced = number_before(&row.notes, "unreferenced").unwrap_or(0);
        assert_eq!(mesh.unreferenced_vertices().len(), unreferenced, "{}", row.file);
    }
}

/// The Stanford bunny of `bad/` is a valid mesh with holes and unused vertices: it loads,
/// reports the unused vertices as a warning, and dropping them keeps the topology.
#[test]
fn stanford_bunny_reports_holes_and_unreferenced_vertices() {
    let Some(dir) = meshes_dir() else { return };
    let row = read_index(&dir).into_iter().find(|r| r.file.ends_with("stanford_bunny.obj")).expect("listed");
    let unreferenced = number_before(&row.notes, "unreferenced").expect("the notes count unreferenced vertices");
    let holes = number_before(&row.notes, "holes").expect("the notes count holes");
    let source = io::read_source(dir.join(&row.file)).unwrap();
    let mesh = source.clone().build().unwrap();
    assert_eq!(mesh.num_boundary_loops(), holes);
    assert_eq!(mesh.num_boundary_loops(), row.boundary_loops);
    assert_eq!(mesh.unreferenced_vertices().len(), unreferenced);
    let (clean, report) = repair::drop_unreferenced(&source.into());
    assert_eq!(report.removed.as_slice(), mesh.unreferenced_vertices());
    let clean = clean.build().unwrap();
    assert_eq!(clean.num_vertices(), row.vertices - unreferenced);
    assert!(clean.unreferenced_vertices().is_empty());
    assert_eq!((clean.euler_characteristic(), clean.genus()), (mesh.euler_characteristic(), mesh.genus()));
}

/// Every listed mesh, good or bad, has the table's duplicate and degenerate faces.
#[test]
fn duplicate_and_degenerate_faces_match_the_index() {
    let Some(dir) = meshes_dir() else { return };
    for row in read_index(&dir) {
        let source = io::read_source(dir.join(&row.file)).unwrap();
        let report = source.validate();
        let count = |kind: &str| report.problems.iter().filter(|p| p.kind() == kind).count();
        assert_eq!(count("duplicate_face"), row.duplicate_faces, "{}", row.file);
        assert_eq!((count("repeated_vertex"), count("zero_area_face")), row.degenerate, "{}", row.file);
    }
}

/// Our OBJ reader and tobj agree on every triangle's corner positions (tobj renumbers
/// vertices by first use, so positions are compared, not indices).
#[test]
fn obj_reader_agrees_with_tobj() {
    let Some(dir) = meshes_dir() else { return };
    for row in read_index(&dir) {
        let path = dir.join(&row.file);
        let ours = io::read_source(&path).unwrap();
        let opts = tobj::LoadOptions { single_index: false, triangulate: true, ..Default::default() };
        let (models, _) = tobj::load_obj(&path, &opts).unwrap();
        let mut corners = Vec::new();
        for m in &models {
            corners.extend(m.mesh.indices.iter().map(|&i| {
                let p = &m.mesh.positions[3 * i as usize..3 * i as usize + 3];
                [p[0], p[1], p[2]]
            }));
        }
        let mine: Vec<[f64; 3]> =
            ours.triangles.iter().flatten().map(|&i| ours.positions[i as usize].coords.into()).collect();
        assert_eq!(mine.len(), corners.len(), "{}", row.file);
        assert!(mine == corners, "{}: corner positions differ from tobj's", row.file);
    }
}
