//! Shared helpers of the integration tests: the shared meshes' folder (from
//! [`metrosy_testkit`], re-exported), loading a shared mesh, the table of `INDEX.md`, and
//! spreading singularities.

pub mod count;
pub mod energy;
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

/// The closed manifold meshes of the shared folder, small to large.
pub const CLOSED_MESHES: [&str; 11] = [
    "bob_small.obj",
    "spot_low.obj",
    "bimba_1k.obj",
    "rocker_arm_1250.obj",
    "eight_1536.obj",
    "genus3_3572.obj",
    "fertility_9k.obj",
    "bunny.obj",
    "amphora.obj",
    "botijo.obj",
    "venus_100k.obj",
];

/// The shared meshes with boundary.
pub const BOUNDARY_MESHES: [&str; 3] = ["cat_head.obj", "half_torus.obj", "chipped_torus.obj"];

/// A random valid cone spec: on a closed mesh Σk = χN, made of |χ|N singularities of the sign of
/// χ at random interior vertices plus random ± pairs (and, for χ < 0, sometimes all of it at one
/// vertex); on a mesh with boundary (lengths fixed there) random ± singularities inside.
pub fn random_spec(mesh: &SurfaceMesh, n: u32, rng: &mut Rng) -> Vec<(VertexId, i32)> {
    let interior: Vec<VertexId> = mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)).collect();
    let mut taken = std::collections::HashSet::new();
    let mut pick = |rng: &mut Rng| loop {
        let v = interior[rng.below(interior.len())];
        if taken.insert(v) {
            return v;
        }
    };
    let closed = mesh.num_boundary_halfedges() == 0;
    let chi = mesh.euler_characteristic();
    let mut spec = Vec::new();
    if closed && chi < 0 && rng.below(3) == 0 {
        spec.push((pick(rng), (chi * i64::from(n)) as i32));
    } else if closed {
        let sign = if chi > 0 { 1 } else { -1 };
        for _ in 0..chi.unsigned_abs() as usize * n as usize {
            spec.push((pick(rng), sign));
        }
    }
    for i in 0..2 * (1 + rng.below(3)) {
        spec.push((pick(rng), if i % 2 == 0 { 1 } else { -1 }));
    }
    spec
}
