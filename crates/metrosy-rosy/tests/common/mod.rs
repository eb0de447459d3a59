//! Meshes and fields for the property tests.
#![allow(dead_code)]

use metrosy_mesh::nalgebra::{Point3, Vector3};
use metrosy_mesh::{FaceData, SurfaceMesh, shapes};
use metrosy_rosy::RosyField;
pub(crate) use metrosy_testkit::Rng;

/// One of the built-in closed shapes: 0 icosphere, 1 torus, 2 genus-2 surface.
pub(crate) fn shape(kind: u8) -> SurfaceMesh {
    match kind % 3 {
        0 => shapes::icosphere(2),
        1 => shapes::torus(3.0, 1.2, 18, 9),
        _ => shapes::genus_surface(2, 2),
    }
}

/// Moves every vertex by up to `amount` times the shortest edge, in a random direction.
pub(crate) fn jitter(mesh: &SurfaceMesh, amount: f64, rng: &mut Rng) -> SurfaceMesh {
    let shortest = mesh.edge_lengths().as_slice().iter().copied().fold(f64::INFINITY, f64::min);
    let moved = mesh.positions().map(|p| {
        let d = Vector3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
        Point3::from(p.coords + amount * shortest * d)
    });
    mesh.with_positions(moved).unwrap()
}

/// Independent uniform angles per face.
pub(crate) fn random_field(mesh: &SurfaceMesh, n: u32, rng: &mut Rng) -> RosyField {
    let angles = mesh.faces().map(|_| rng.uniform(-10.0, 10.0)).collect::<FaceData<f64>>();
    RosyField::new(n, angles).unwrap()
}

/// The unit cube, its 6 faces split into 2 triangles and subdivided `level` times: flat
/// everywhere but at its 8 corners, which have curvature π/2.
pub(crate) fn cube(level: u32) -> SurfaceMesh {
    let p: Vec<Point3<f64>> =
        (0..8).map(|i| Point3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64)).collect();
    // Each face counter-clockwise seen from outside.
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let tris = quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
    let mut mesh = SurfaceMesh::new(p, tris).unwrap();
    for _ in 0..level {
        mesh = shapes::subdivide(&mesh);
    }
    mesh
}

/// The regular octahedron: 6 vertices of curvature 2π/3.
pub(crate) fn octahedron() -> SurfaceMesh {
    let p = vec![
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(-1.0, 0.0, 0.0),
        Point3::new(0.0, 1.0, 0.0),
        Point3::new(0.0, -1.0, 0.0),
        Point3::new(0.0, 0.0, 1.0),
        Point3::new(0.0, 0.0, -1.0),
    ];
    let t = vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
    SurfaceMesh::new(p, t).unwrap()
}
