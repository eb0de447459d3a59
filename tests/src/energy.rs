//! The Dirichlet energy of a face field written here, independently of `metrosy-rosy`'s
//! matching and energy code: from the mesh's positions and the field's 3D vectors only.
//!
//! `E = Σ_e w_e δ_e²` over interior edges, `w_e = |e|² / (A_f + A_g)`, and `δ_e` the angle
//! from f's vector to g's after unfolding f onto g's plane about their common edge (the discrete
//! Levi-Civita transport), reduced modulo 2π/N to `(−π/N, π/N]`.

use metrosy_mesh::nalgebra::{Rotation3, Unit, Vector3};
use metrosy_mesh::{SurfaceMesh, VertexId};
use std::collections::HashMap;
use std::f64::consts::TAU;

/// `E` of the N-RoSy field `vectors` (one per face, or N per face with the first used).
pub fn dirichlet_energy(mesh: &SurfaceMesh, vectors: &[Vector3<f64>], n: u32) -> f64 {
    let tris = mesh.triangles();
    let stride = vectors.len() / tris.len().max(1);
    assert!(stride >= 1 && vectors.len() == stride * tris.len(), "{} vectors for {} faces", vectors.len(), tris.len());
    let p = |v: u32| mesh.position(VertexId(v)).coords;
    let cross = |t: &[u32; 3]| (p(t[1]) - p(t[0])).cross(&(p(t[2]) - p(t[0])));
    // The face on each directed edge (a → b).
    let mut face_of: HashMap<(u32, u32), usize> = HashMap::new();
    for (f, t) in tris.iter().enumerate() {
        for i in 0..3 {
            face_of.insert((t[i], t[(i + 1) % 3]), f);
        }
    }
    let sector = TAU / f64::from(n);
    let mut energy = 0.0;
    for (&(a, b), &f) in &face_of {
        // Each interior edge once: from the face on a → b to the one on b → a.
        let Some(&g) = face_of.get(&(b, a)) else { continue };
        if a > b {
            continue;
        }
        let (cf, cg) = (cross(&tris[f]), cross(&tris[g]));
        let (nf, ng) = (cf.normalize(), cg.normalize());
        let edge = p(b) - p(a);
        let axis = Unit::new_normalize(edge);
        let fold = Rotation3::from_axis_angle(&axis, nf.cross(&ng).dot(&axis).atan2(nf.dot(&ng)));
        let moved = fold * vectors[stride * f];
        let to = vectors[stride * g];
        let phi = moved.cross(&to).dot(&ng).atan2(moved.dot(&to));
        let delta = phi - sector * (phi / sector).round();
        let weight = edge.norm_squared() / (0.5 * cf.norm() + 0.5 * cg.norm());
        energy += weight * delta * delta;
    }
    energy
}
