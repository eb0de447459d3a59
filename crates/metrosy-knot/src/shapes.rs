//! Polygon meshes to lay knots on without a remesh: quad grids on a rectangle and a torus, and
//! the cube with each side divided into n × n quads.

use crate::polygon::PolygonMesh;
use nalgebra::Point3;

/// The grid of `p × q` unit quads on `[0, p] × [0, q]` (z = 0), counter-clockwise seen from +z.
/// `None` when a side is 0 or the grid would be too large.
pub fn plane_grid(p: usize, q: usize) -> Option<PolygonMesh> {
    if p == 0 || q == 0 || p.checked_mul(q)? > 1 << 24 {
        return None;
    }
    let id = |i: usize, j: usize| (j * (p + 1) + i) as u32;
    let positions = (0..=q).flat_map(|j| (0..=p).map(move |i| Point3::new(i as f64, j as f64, 0.0))).collect();
    let faces: Vec<Vec<u32>> = (0..q)
        .flat_map(|j| (0..p).map(move |i| vec![id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]))
        .collect();
    PolygonMesh::new(positions, &faces).ok()
}

/// The `p × q` quad grid on a torus of radii `big > small > 0`: `p` quads around the big circle,
/// `q` around the small one. `None` when `p` or `q` is below 3 or the radii are not as required.
pub fn torus_grid(p: usize, q: usize, big: f64, small: f64) -> Option<PolygonMesh> {
    if p < 3 || q < 3 || p.checked_mul(q)? > 1 << 24 || !(big > small && small > 0.0) {
        return None;
    }
    let id = |i: usize, j: usize| ((j % q) * p + (i % p)) as u32;
    let tau = std::f64::consts::TAU;
    let positions = (0..q)
        .flat_map(|j| {
            (0..p).map(move |i| {
                let (u, v) = (tau * i as f64 / p as f64, tau * j as f64 / q as f64);
                let r = big + small * v.cos();
                Point3::new(r * u.cos(), r * u.sin(), small * v.sin())
            })
        })
        .collect();
    let faces: Vec<Vec<u32>> = (0..q)
        .flat_map(|j| (0..p).map(move |i| vec![id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]))
        .collect();
    PolygonMesh::new(positions, &faces).ok()
}

/// The cube `[-1, 1]³` with each side divided into `n × n` quads, outward oriented. `None` when
/// `n` is 0 or too large.
pub fn subdivided_cube(n: usize) -> Option<PolygonMesh> {
    if n == 0 || n > 1 << 10 {
        return None;
    }
    let mut positions: Vec<Point3<f64>> = Vec::new();
    let mut index = std::collections::HashMap::new();
    let mut vertex = |p: Point3<f64>| -> u32 {
        // Grid coordinates are exact multiples of 1/n: key them by integers.
        let key = p.coords.map(|x| ((x + 1.0) * n as f64 / 2.0).round() as i64);
        *index.entry((key.x, key.y, key.z)).or_insert_with(|| {
            positions.push(p);
            (positions.len() - 1) as u32
        })
    };
    let mut faces = Vec::new();
    // Each side: a normal axis, a sign, and two in-plane axes ordered so that (u, v, normal) is
    // right-handed for the outward normal.
    for axis in 0..3 {
        for sign in [1.0, -1.0] {
            let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
            let (u, v) = if sign > 0.0 { (a, b) } else { (b, a) };
            let at = |i: usize, j: usize| {
                let mut p = Point3::origin();
                p[axis] = sign;
                p[u] = -1.0 + 2.0 * i as f64 / n as f64;
                p[v] = -1.0 + 2.0 * j as f64 / n as f64;
                p
            };
            for j in 0..n {
                for i in 0..n {
                    faces.push(vec![
                        vertex(at(i, j)),
                        vertex(at(i + 1, j)),
                        vertex(at(i + 1, j + 1)),
                        vertex(at(i, j + 1)),
                    ]);
                }
            }
        }
    }
    PolygonMesh::new(positions, &faces).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_have_their_topology() {
        let g = plane_grid(3, 5).unwrap();
        assert_eq!((g.num_faces(), g.num_edges(), g.euler_characteristic()), (15, 38, 1));
        let t = torus_grid(4, 6, 3.0, 1.0).unwrap();
        assert_eq!((t.num_faces(), t.num_edges(), t.euler_characteristic()), (24, 48, 0));
        assert!(t.edges().all(|e| !t.is_boundary_edge(e)));
        let c = subdivided_cube(3).unwrap();
        assert_eq!((c.num_faces(), c.euler_characteristic()), (54, 2));
        assert!(c.edges().all(|e| !c.is_boundary_edge(e)));
        assert!(plane_grid(0, 3).is_none() && torus_grid(2, 5, 3.0, 1.0).is_none() && subdivided_cube(0).is_none());
    }
}
