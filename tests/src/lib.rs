//! Shared helpers of the integration tests: the shared meshes' folder (from
//! [`metrosy_testkit`], re-exported), loading a shared mesh, the table of `INDEX.md`, and
//! spreading singularities.

pub mod count;
mod index;

pub use index::{IndexRow, first_number, number_before, read_index};
pub use metrosy_testkit::{Rng, mesh_file, meshes_dir, on_ci, shared_file, shared_file_if_present};

use metrosy_mesh::repair::{self, Soup};
use metrosy_mesh::{SurfaceMesh, VertexId, sampling};
use std::path::Path;

/// The mesh file at `path` through the library's own reader; a file that does not load fails
/// the test with the reader's error (which names the file).
pub fn load_mesh(path: &Path) -> SurfaceMesh {
    metrosy_mesh::io::load(path).unwrap_or_else(|e| panic!("{e}"))
}

/// The shared mesh `name` (relative to [`meshes_dir`], e.g. `bimba_1k.obj`) through the
/// library's own reader. `None` with a note on stderr when the folder or the file is absent,
/// a failure under `CI=true` (see [`mesh_file`]); a file that is there but does not load is a
/// failure too.
pub fn load_shared_mesh(name: &str) -> Option<SurfaceMesh> {
    Some(load_mesh(&mesh_file(name)?))
}

/// The shared bad mesh `bad/{name}` after the repairs that make teapot and stanford_bunny
/// manifold: weld coincident vertices, split pinch vertices, drop unreferenced vertices. It must
/// have problems before and build without warnings after. `None` as for [`load_shared_mesh`].
pub fn repaired_shared_mesh(name: &str) -> Option<SurfaceMesh> {
    let soup: Soup = metrosy_mesh::io::read_source(mesh_file(&format!("bad/{name}"))?).expect("readable").into();
    let before = metrosy_mesh::validate(&soup.positions, &soup.triangles);
    assert!(!before.problems.is_empty(), "{name} has problems before the repair");
    let (soup, _) = repair::weld(&soup, 0.0);
    let (soup, pinch) = repair::split_pinched_vertices(&soup);
    let (soup, _) = repair::drop_unreferenced(&soup);
    eprintln!("{name}: {} pinch vertices split", pinch.split.len());
    let mesh = soup.build().expect("repaired mesh builds");
    assert!(mesh.warnings().is_empty(), "{name}: {:?}", mesh.warnings());
    Some(mesh)
}

/// `count` interior vertices of `mesh` spread out by farthest-point sampling in space
/// ([`metrosy_mesh::sampling::farthest_points`]), starting from the `start`-th interior vertex
/// (deterministic), for well-separated singularities; all of them when there are fewer.
pub fn spread_out(mesh: &SurfaceMesh, count: usize, start: usize) -> Vec<VertexId> {
    let interior: Vec<_> = mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)).collect();
    if interior.is_empty() {
        return Vec::new();
    }
    let first = interior[start % interior.len()];
    sampling::farthest_points(mesh, &interior, first, count.min(interior.len()))
        .expect("distinct interior vertices, as many as asked")
}
