//! An index count of a face field written here, independently of `metrosy-rosy`'s topology code:
//! from the mesh's positions and the field's 3D vectors only, with the discrete Levi-Civita
//! connection made by unfolding each pair of faces about their common edge.

use metrosy_mesh::nalgebra::{Rotation3, Unit, Vector3};
use metrosy_mesh::{SurfaceMesh, VertexId};
use std::collections::HashMap;
use std::f64::consts::TAU;

/// The representative of `x` modulo `2π/n` in `(−π/n, π/n]`.
fn reduce(x: f64, n: u32) -> f64 {
    let s = TAU / f64::from(n);
    let mut r = x - s * (x / s).round();
    if r <= -s / 2.0 {
        r += s;
    }
    if r > s / 2.0 {
        r -= s;
    }
    r
}

/// Signed angle from `a` to `b` about the unit `axis`.
fn signed_angle(a: &Vector3<f64>, b: &Vector3<f64>, axis: &Vector3<f64>) -> f64 {
    a.cross(b).dot(axis).atan2(a.dot(b))
}

/// The singular vertices `(v, k)` (index k/N) of the N-RoSy face field `vectors` (one 3D
/// tangent vector per face, or N per face with the first of each N used, as
/// `RosyField::vectors` and `.rawfield` files give them), in vertex order. Panics if an index is not within 1e-6 of a
/// multiple of 1/N, which would mean the count itself is wrong.
pub fn singularities(mesh: &SurfaceMesh, vectors: &[Vector3<f64>], n: u32) -> Vec<(VertexId, i32)> {
    let tris = mesh.triangles();
    let stride = vectors.len() / tris.len().max(1);
    assert!(stride >= 1 && vectors.len() == stride * tris.len(), "{} vectors for {} faces", vectors.len(), tris.len());
    let vectors: Vec<Vector3<f64>> = vectors.iter().step_by(stride).copied().collect();
    let p = |v: u32| mesh.position(VertexId(v)).coords;
    let normal = |t: &[u32; 3]| (p(t[1]) - p(t[0])).cross(&(p(t[2]) - p(t[0]))).normalize();
    // Corner (v → next vertex a) of every face at v: (face, a, b) with the face (v, a, b) CCW.
    let mut corners: HashMap<(u32, u32), (usize, u32)> = HashMap::new();
    for (f, t) in tris.iter().enumerate() {
        for i in 0..3 {
            corners.insert((t[i], t[(i + 1) % 3]), (f, t[(i + 2) % 3]));
        }
    }
    let mut out = Vec::new();
    for v in mesh.vertices() {
        if !mesh.is_interior_vertex(v) {
            continue;
        }
        let start = mesh.vertex_neighbors(v).next().expect("interior vertex has neighbours").0;
        let (mut a, mut angle_sum, mut jumps) = (start, 0.0, 0.0);
        // The composed transport around v, applied to a probe vector of the first face.
        let first = corners.get(&(v.0, start)).expect("closed ring").0;
        let probe = (p(start) - p(v.0)).normalize();
        let mut carried = probe;
        loop {
            let &(f, b) = corners.get(&(v.0, a)).expect("closed ring");
            let (ea, eb) = (p(a) - p(v.0), p(b) - p(v.0));
            angle_sum += signed_angle(&ea, &eb, &normal(&tris[f])).abs();
            // The next face around v (counter-clockwise) shares the edge v–b.
            let &(g, _) = corners.get(&(v.0, b)).expect("closed ring");
            let (nf, ng) = (normal(&tris[f]), normal(&tris[g]));
            let axis = Unit::new_normalize(eb);
            let fold = Rotation3::from_axis_angle(&axis, signed_angle(&nf, &ng, &axis));
            let moved = fold * vectors[f];
            carried = fold * carried;
            jumps += reduce(signed_angle(&moved, &vectors[g], &ng), n);
            a = b;
            if a == start {
                break;
            }
        }
        let defect = TAU - angle_sum;
        // The transport around v turns by the angle defect (mod 2π): checked on the probe.
        let turned = signed_angle(&probe, &carried, &normal(&tris[first]));
        let off = ((turned - defect) / TAU - ((turned - defect) / TAU).round()).abs();
        assert!(off < 1e-6, "transport around {v} turns {turned}, not its defect {defect}");
        // Σδ ≡ −K (mod 2π/N) for any field; the index counts the whole turns left.
        let holonomy = defect;
        let k = f64::from(n) * (holonomy + jumps) / TAU;
        let rounded = k.round();
        assert!((k - rounded).abs() < 1e-6, "index at {v} is {k}/{n}, not a multiple of 1/{n}");
        if rounded != 0.0 {
            out.push((v, rounded as i32));
        }
    }
    out
}
