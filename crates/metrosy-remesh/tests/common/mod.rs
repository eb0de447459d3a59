//! Shapes and specs shared by the remesh tests.
#![allow(dead_code)]

use metrosy_mesh::nalgebra::Vector3;
use metrosy_mesh::{SurfaceMesh, VertexId, shapes};

/// The vertex of `mesh` nearest to each direction (on a unit sphere centred at the origin).
pub(crate) fn nearest_vertices(mesh: &SurfaceMesh, dirs: &[Vector3<f64>]) -> Vec<VertexId> {
    dirs.iter()
        .map(|d| {
            let d = d.normalize();
            mesh.vertices()
                .max_by(|&a, &b| mesh.position(a).coords.dot(&d).total_cmp(&mesh.position(b).coords.dot(&d)))
                .expect("vertices")
        })
        .collect()
}

/// The icosphere and its vertices nearest to a cube's corners.
pub(crate) fn cube_cones(level: u32) -> (SurfaceMesh, Vec<VertexId>) {
    let m = shapes::icosphere(level);
    let mut dirs = Vec::new();
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                dirs.push(Vector3::new(sx, sy, sz));
            }
        }
    }
    let v = nearest_vertices(&m, &dirs);
    (m, v)
}

/// The icosphere and its vertices nearest to an octahedron's corners.
pub(crate) fn octahedron_cones(level: u32) -> (SurfaceMesh, Vec<VertexId>) {
    let m = shapes::icosphere(level);
    let dirs: Vec<_> = (0..3)
        .flat_map(|i| {
            [-1.0, 1.0].map(|s| {
                let mut d = Vector3::zeros();
                d[i] = s;
                d
            })
        })
        .collect();
    let v = nearest_vertices(&m, &dirs);
    (m, v)
}

/// The icosphere and its 12 vertices of valence 5 (the icosahedron's).
pub(crate) fn icosahedron_cones(level: u32) -> (SurfaceMesh, Vec<VertexId>) {
    let m = shapes::icosphere(level);
    let v: Vec<_> = m.vertices().filter(|&v| m.valence(v) == 5).collect();
    (m, v)
}
