//! Outlines: smooth silhouettes — the zero set of g = n·v, with n the vertex normals and g
//! interpolated linearly on every face (Hertzmann and Zorin 2000), so the curve crosses faces
//! instead of following the mesh's zig-zag edges —, boundary edges and optionally creases,
//! chained into polylines and cut where the depth buffer hides them.

use crate::stroke::{Stroke, StrokeKind};
use crate::visibility::outline_point_visible;
use metrosy_mesh::SurfaceMesh;
use metrosy_render::{Camera, DepthBuffer};
use nalgebra::{Point3, Vector3};
use std::collections::HashMap;

/// A piece of an outline between two keyed points (keys join the pieces into chains).
struct Piece {
    keys: [u64; 2],
    points: [Point3<f64>; 2],
}

/// The silhouette pieces of `mesh` seen along `forward`: in every face where g = n·forward
/// changes sign, the segment between its zeros on two edges (keyed by edge).
fn silhouette_pieces(mesh: &SurfaceMesh, normals: &[Vector3<f64>], forward: &Vector3<f64>) -> Vec<Piece> {
    let g: Vec<f64> = normals.iter().map(|n| n.dot(forward)).collect();
    let mut out = Vec::new();
    for f in mesh.faces() {
        let hs = mesh.face_halfedges(f);
        let mut ends = Vec::with_capacity(2);
        for h in hs {
            let (a, b) = (mesh.tail(h), mesh.head(h));
            let (ga, gb) = (g[a.index()], g[b.index()]);
            // Zero vertices count on the side of their positive neighbour: each crossing once.
            if (ga >= 0.0) != (gb >= 0.0) {
                let t = ga / (ga - gb);
                let p = mesh.position(a) + (mesh.position(b) - mesh.position(a)) * t;
                ends.push((mesh.edge(h).index() as u64, p));
            }
        }
        if let [(ka, pa), (kb, pb)] = ends[..] {
            out.push(Piece { keys: [ka, kb], points: [pa, pb] });
        }
    }
    out
}

/// Boundary edges keyed by their vertices.
fn boundary_pieces(mesh: &SurfaceMesh) -> Vec<Piece> {
    mesh.boundary_halfedges()
        .map(|h| {
            let (a, b) = (mesh.tail(h), mesh.head(h));
            Piece { keys: [a.index() as u64, b.index() as u64], points: [*mesh.position(a), *mesh.position(b)] }
        })
        .collect()
}

/// Interior edges whose face normals differ by more than `angle`, keyed by their vertices.
fn crease_pieces(mesh: &SurfaceMesh, angle: f64) -> Vec<Piece> {
    let normals = mesh.face_normals();
    let mut out = Vec::new();
    for e in mesh.edges() {
        let h = mesh.edge_halfedge(e);
        let (Some(f), Some(g)) = (mesh.face(h), mesh.opposite_face(h)) else { continue };
        let (Some(nf), Some(ng)) = (normals[f], normals[g]) else { continue };
        if nf.dot(&ng).clamp(-1.0, 1.0).acos() > angle {
            let [a, b] = mesh.edge_vertices(e);
            out.push(Piece {
                keys: [a.index() as u64, b.index() as u64],
                points: [*mesh.position(a), *mesh.position(b)],
            });
        }
    }
    out
}

/// Joins pieces sharing keys into polylines (each piece used once).
fn chain(pieces: &[Piece]) -> Vec<Vec<Point3<f64>>> {
    let mut by_key: HashMap<u64, Vec<usize>> = HashMap::new();
    for (i, p) in pieces.iter().enumerate() {
        for k in p.keys {
            by_key.entry(k).or_default().push(i);
        }
    }
    let mut used = vec![false; pieces.len()];
    let mut out = Vec::new();
    for start in 0..pieces.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let mut line = vec![pieces[start].points[0], pieces[start].points[1]];
        let mut front = Vec::new();
        // Extend forward from key 1, then backward from key 0.
        for (end_key, at_front) in [(pieces[start].keys[1], false), (pieces[start].keys[0], true)] {
            let mut key = end_key;
            while let Some(&next) = by_key.get(&key).and_then(|v| v.iter().find(|&&i| !used[i])) {
                used[next] = true;
                let p = &pieces[next];
                let (point, other) = if p.keys[0] == key { (p.points[1], p.keys[1]) } else { (p.points[0], p.keys[0]) };
                if at_front {
                    front.push(point);
                } else {
                    line.push(point);
                }
                key = other;
            }
        }
        front.reverse();
        front.extend(line);
        out.push(front);
    }
    out
}

/// The visible runs of a polyline in space, sampled at most a pixel apart on the picture.
fn visible_runs(line: &[Point3<f64>], camera: &Camera, depth: &DepthBuffer, tolerance: f64) -> Vec<Vec<[f64; 3]>> {
    let mut runs = Vec::new();
    let mut run: Vec<[f64; 3]> = Vec::new();
    let projected: Vec<[f64; 3]> = line.iter().map(|p| camera.project(p)).collect();
    for (i, &b) in projected.iter().enumerate() {
        let a = if i == 0 { b } else { projected[i - 1] };
        let pieces = (((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt().ceil() as usize).max(1);
        let first = if i == 0 { 0 } else { 1 };
        for k in first..=pieces {
            let t = k as f64 / pieces as f64;
            let p = [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t];
            if outline_point_visible(depth, p, tolerance) {
                run.push(p);
            } else if !run.is_empty() {
                runs.push(std::mem::take(&mut run));
            }
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs.retain(|r| r.len() >= 2);
    runs
}

/// The visible outlines of the view of `camera`: silhouettes, boundaries, and creases above
/// `crease_angle`, each `width` pixels wide.
pub(crate) fn outlines(
    mesh: &SurfaceMesh,
    normals: &[Vector3<f64>],
    camera: &Camera,
    depth: &DepthBuffer,
    tolerance: f64,
    width: f64,
    crease_angle: Option<f64>,
) -> Vec<Stroke> {
    let mut out = Vec::new();
    let mut kinds = vec![
        (StrokeKind::Silhouette, silhouette_pieces(mesh, normals, &camera.forward())),
        (StrokeKind::Boundary, boundary_pieces(mesh)),
    ];
    if let Some(angle) = crease_angle {
        kinds.push((StrokeKind::Crease, crease_pieces(mesh, angle)));
    }
    for (kind, pieces) in kinds {
        for line in chain(&pieces) {
            for run in visible_runs(&line, camera, depth, tolerance) {
                out.push(Stroke {
                    kind,
                    widths: vec![width; run.len()],
                    depths: run.iter().map(|p| p[2]).collect(),
                    points: run.iter().map(|p| [p[0], p[1]]).collect(),
                    spacing: Vec::new(),
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy_mesh::shapes;

    #[test]
    fn the_silhouette_of_a_sphere_is_one_loop_on_its_equator() {
        let sphere = shapes::icosphere(3);
        let normals = sphere.vertex_normals().into_vec();
        let pieces = silhouette_pieces(&sphere, &normals, &Vector3::z());
        let lines = chain(&pieces);
        assert_eq!(lines.len(), 1, "one chain");
        let line = &lines[0];
        assert_eq!(line.len(), pieces.len() + 1, "every piece used once");
        assert!((line[0] - line[line.len() - 1]).norm() < 1e-12, "closed");
        // Zeros of the interpolated n·z: near the equator, off the mesh's edges.
        assert!(line.iter().all(|p| p.z.abs() < 0.05 && (p.coords.norm() - 1.0).abs() < 0.05));
    }
}
