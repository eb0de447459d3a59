//! Corner angles as functions of log edge lengths, and a loop's rotation as a linear form in
//! the corner angles.
//!
//! With `λ_e = log ℓ_e`, a corner `α` opposite side `a` between sides `b`, `c` (opposite angles
//! `β`, `γ`) moves by `∂α/∂λ_a = cot β + cot γ`, `∂α/∂λ_b = −cot γ`, `∂α/∂λ_c = −cot β` (the
//! law of cosines differentiated; the three add up to 0, as scaling keeps angles).
//!
//! The holonomy of a dual loop (DESIGN §2) is `Σ ρ(h_i)`, with `ρ(h) = φ(twin h) + π − φ(h)` on
//! each edge's own halfedge and `−ρ` on its twin (as metrosy-holonomy's connection), and the
//! edge angles `φ` of a face with halfedges `h0, h1, h2`: `φ(h0) = 0`, `φ(h1) = π − α(h1)`,
//! `φ(h2) = α(h0) − π`. So the unreduced rotation is a constant plus an integer combination of
//! corner angles, and its derivative is that combination of the corners' derivatives.

use super::tri::Tri;
use metrosy_mesh::intrinsic::triangle_angles;
use std::f64::consts::PI;

/// Corner angles (`[h]` at `tail(h)` in `face(h)`, indexed by halfedge) from log lengths, or
/// the first face that is not a valid triangle.
pub(crate) fn corner_angles(tri: &Tri, log_lengths: &[f64]) -> Result<Vec<f64>, usize> {
    let mut out = vec![0.0; tri.next.len()];
    for (f, &hs) in tri.faces.iter().enumerate() {
        let l = hs.map(|h| log_lengths[tri.edge_of(h)].exp());
        // triangle_angles gives the angle opposite each side; the corner at tail(h_i) is
        // opposite side h_{i+1}.
        let opposite = triangle_angles(l[0], l[1], l[2]).ok_or(f)?;
        for i in 0..3 {
            out[hs[i] as usize] = opposite[(i + 1) % 3];
        }
    }
    Ok(out)
}

/// The derivative of the corner at `tail(h)` with respect to the log lengths of
/// `[edge(h), edge(next h), edge(prev h)]`.
#[inline]
pub(crate) fn corner_gradient(tri: &Tri, angles: &[f64], h: u32) -> [f64; 3] {
    let cot = |g: u32| 1.0 / angles[g as usize].tan();
    let (n, p) = (tri.next[h as usize], tri.prev(h));
    // edge(h) joins tail(h) and tail(n): the other adjacent side is edge(p), opposite tail(n).
    [-cot(n), cot(n) + cot(p), -cot(p)]
}

/// A loop's unreduced rotation `constant + Σ coefficient · α(corner)`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct LoopForm {
    /// `(corner halfedge, coefficient)`, one entry per corner, non-zero coefficients only.
    pub terms: Vec<(u32, f64)>,
    pub constant: f64,
}

impl LoopForm {
    /// The form of the loop crossing `halfedges` (a validated dual loop of a closed mesh).
    pub(super) fn new(tri: &Tri, halfedges: &[u32]) -> Self {
        let mut terms: Vec<(u32, f64)> = Vec::new();
        let mut constant = 0.0;
        for &h in halfedges {
            // As metrosy-holonomy's connection: `ρ = φ(twin h) + π − φ(h)` on each edge's own
            // halfedge and its negative on the twin (the same modulo 2π).
            constant += if tri.canonical[h as usize] { PI } else { -PI };
            add_edge_angle(tri, tri.twin[h as usize], 1.0, &mut terms, &mut constant);
            add_edge_angle(tri, h, -1.0, &mut terms, &mut constant);
        }
        terms.sort_unstable_by_key(|t| t.0);
        let mut merged: Vec<(u32, f64)> = Vec::with_capacity(terms.len());
        for (h, c) in terms {
            match merged.last_mut() {
                Some(last) if last.0 == h => last.1 += c,
                _ => merged.push((h, c)),
            }
        }
        merged.retain(|t| t.1 != 0.0);
        Self { terms: merged, constant }
    }

    /// The rotation at the given corner angles.
    pub(super) fn value(&self, angles: &[f64]) -> f64 {
        self.constant + self.terms.iter().map(|&(h, c)| c * angles[h as usize]).sum::<f64>()
    }
}

/// Adds `sign · φ(h)` to the form.
fn add_edge_angle(tri: &Tri, h: u32, sign: f64, terms: &mut Vec<(u32, f64)>, c: &mut f64) {
    let f = tri.face[h as usize];
    if f == u32::MAX {
        return;
    }
    let [h0, h1, _] = tri.faces[f as usize];
    if h == h0 {
        // φ(h0) = 0.
    } else if h == h1 {
        *c += sign * PI;
        terms.push((h1, -sign));
    } else {
        *c -= sign * PI;
        terms.push((h0, sign));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy_mesh::shapes;

    #[test]
    fn gradient_matches_finite_differences() {
        let mesh = shapes::torus(3.0, 1.0, 7, 5);
        let lam: Vec<f64> = mesh.edge_lengths().iter().map(|(_, l)| l.ln()).collect();
        let tri = Tri::of_mesh(&mesh);
        let a = corner_angles(&tri, &lam).unwrap();
        let eps = 1e-6;
        for h in 0..40u32 {
            let g = corner_gradient(&tri, &a, h);
            let edges = [tri.edge_of(h), tri.edge_of(tri.next[h as usize]), tri.edge_of(tri.prev(h))];
            for (k, e) in edges.into_iter().enumerate() {
                let mut plus = lam.clone();
                let mut minus = lam.clone();
                plus[e] += eps;
                minus[e] -= eps;
                let d = (corner_angles(&tri, &plus).unwrap()[h as usize]
                    - corner_angles(&tri, &minus).unwrap()[h as usize])
                    / (2.0 * eps);
                assert!((d - g[k]).abs() < 1e-7, "halfedge {h:?} side {k}: {d} vs {}", g[k]);
            }
        }
    }
}
