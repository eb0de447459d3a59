//! Every mesh of `bad/` fails with its specific problem; the teapot's repairs say what they did.

use metrosy_mesh::repair::{self, Soup};
use metrosy_mesh::{MeshError, Problem, io};
use metrosy_tests::{IndexRow, first_number, meshes_dir, number_before, read_index};
use std::path::Path;

fn row(dir: &Path, name: &str) -> IndexRow {
    read_index(dir).into_iter().find(|r| r.file == format!("bad/{name}")).unwrap_or_else(|| panic!("{name} listed"))
}

fn load_error(dir: &Path, row: &IndexRow) -> MeshError {
    let e = io::load(dir.join(&row.file)).expect_err("a bad mesh must not load");
    assert!(e.to_string().contains(&row.file), "the error names the file: {e}");
    e.mesh_error().unwrap_or_else(|| panic!("{}: expected a mesh error, got {e}", row.file)).clone()
}

fn count(e: &MeshError, kind: &str) -> usize {
    e.report.problems.iter().filter(|p| p.kind() == kind).count()
}

#[test]
fn moebius_is_non_orientable() {
    let Some(dir) = meshes_dir() else { return };
    let r = row(&dir, "moebius.obj");
    let source = io::read_source(dir.join(&r.file)).unwrap();
    assert_eq!((source.triangles.len(), Some(source.polygons_triangulated)), (r.triangles, r.polygons));
    let e = load_error(&dir, &r);
    assert!(matches!(e.first(), Some(Problem::NonOrientable { .. })), "{e}");
    assert!(matches!(repair::orient_consistently(&source.into()), Err(repair::RepairError::NonOrientable { .. })));
}

#[test]
fn broken_and_crank_have_non_manifold_edges() {
    let Some(dir) = meshes_dir() else { return };
    for name in ["broken.obj", "crank.obj"] {
        let r = row(&dir, name);
        let e = load_error(&dir, &r);
        // crank's duplicate faces are found first; its non-manifold edges are reported too.
        assert!(e.report.fatal().any(|p| matches!(p, Problem::NonManifoldEdge { .. })), "{name}: {e}");
        let edges = first_number(&r.edge_manifold).expect("the index counts the non-manifold edges");
        assert_eq!(count(&e, "non_manifold_edge"), edges, "{name}");
        assert_eq!(count(&e, "duplicate_face"), r.duplicate_faces, "{name}");
        let vertices = first_number(&r.vertex_manifold).expect("the index counts the non-manifold vertices");
        assert_eq!(count(&e, "non_manifold_vertex"), vertices, "{name}");
    }
}

#[test]
fn teapot_has_pinched_vertices() {
    let Some(dir) = meshes_dir() else { return };
    let r = row(&dir, "teapot.obj");
    let e = load_error(&dir, &r);
    assert!(matches!(e.first(), Some(Problem::NonManifoldVertex { .. })), "{e}");
    let pinched = first_number(&r.vertex_manifold).expect("the index counts the pinch vertices");
    assert_eq!(count(&e, "non_manifold_vertex"), pinched);
    assert_eq!(count(&e, "non_manifold_edge"), 0);
}

/// Welding the teapot removes its duplicated vertices; every later repair reports exactly
/// what it removed.
#[test]
fn teapot_repairs_report_their_changes() {
    let Some(dir) = meshes_dir() else { return };
    let r = row(&dir, "teapot.obj");
    let duplicated = number_before(&r.notes, "duplicated").expect("the notes count duplicated positions");
    let soup: Soup = io::read_source(dir.join(&r.file)).unwrap().into();
    assert_eq!((soup.positions.len(), soup.triangles.len()), (r.vertices, r.triangles));
    let (welded, weld) = repair::weld(&soup, 0.0);
    assert_eq!(weld.merged, duplicated);
    assert_eq!(welded.positions.len(), r.vertices - duplicated);
    assert_eq!(weld.map.len(), r.vertices);
    for (old, new) in weld.map.iter().enumerate() {
        assert_eq!(soup.positions[old], welded.positions[new.index()]);
    }
    let pinched = |s: &Soup| {
        metrosy_mesh::validate(&s.positions, &s.triangles)
            .problems
            .iter()
            .filter(|p| p.kind() == "non_manifold_vertex")
            .count()
    };
    assert!(pinched(&welded) < pinched(&soup), "welding closes most pinches where boundary loops touched");
    let (_, again) = repair::weld(&welded, 0.0);
    assert_eq!(again.merged, 0, "no duplicated position is left");

    let (d, degenerate) = repair::drop_degenerate_faces(&welded);
    let dropped = degenerate.repeated_index.len() + degenerate.zero_area.len();
    assert_eq!(d.triangles.len(), welded.triangles.len() - dropped);
    for f in &degenerate.repeated_index {
        let t = welded.triangles[f.index()];
        assert!(t[0] == t[1] || t[1] == t[2] || t[0] == t[2]);
    }
    let (d, duplicates) = repair::drop_duplicate_faces(&d);
    assert_eq!(
        metrosy_mesh::validate(&d.positions, &d.triangles)
            .problems
            .iter()
            .filter(|p| p.kind() == "duplicate_face")
            .count(),
        0
    );
    let (d, unreferenced) = repair::drop_unreferenced(&d);
    assert_eq!(d.positions.len() + unreferenced.removed.len(), welded.positions.len());
    let report = metrosy_mesh::validate(&d.positions, &d.triangles);
    assert!(report.warnings().all(|p| p.kind() != "unreferenced_vertices" && p.kind() != "zero_area_face"));
    eprintln!(
        "teapot: welded {} vertices; dropped {} repeated-index and {} zero-area faces, {} duplicates, {} unused \
         vertices; remaining fatal problems: {}",
        weld.merged,
        degenerate.repeated_index.len(),
        degenerate.zero_area.len(),
        duplicates.removed.len(),
        unreferenced.removed.len(),
        report.fatal().count()
    );
}
