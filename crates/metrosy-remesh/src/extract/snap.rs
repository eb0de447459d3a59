//! Snapping the quantized layout to a dyadic grid so that every transition holds exactly in
//! `f64`: each input vertex's first copy is rounded to multiples of `2^-bits` (a cone to its
//! lattice point), and its other copies are computed from it through the seam transitions,
//! whose rotations and translations are integers, so no rounding happens.

use crate::RemeshError;
use crate::lattice::{IntMatrix, Lattice, apply};
use crate::layout::SeamlessLayout;
use crate::quantize::Quantized;
use metrosy_mesh::nalgebra::Vector2;
use metrosy_mesh::{HalfedgeId, HalfedgeMesh, VertexId};
use std::collections::VecDeque;

/// An exact affine map of lattice coordinates, `y ↦ m y + t`, with integer `m` and `t`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Affine {
    /// The rotation.
    pub m: IntMatrix,
    /// The translation.
    pub t: [i64; 2],
}

impl Affine {
    /// The identity.
    pub const IDENTITY: Self = Self { m: [[1, 0], [0, 1]], t: [0, 0] };

    /// `self(y)`.
    pub fn point(&self, y: Vector2<f64>) -> Vector2<f64> {
        apply(self.m, y) + Vector2::new(self.t[0] as f64, self.t[1] as f64)
    }
    /// The linear part applied to a direction.
    pub fn dir(&self, d: [i64; 2]) -> [i64; 2] {
        [self.m[0][0] * d[0] + self.m[0][1] * d[1], self.m[1][0] * d[0] + self.m[1][1] * d[1]]
    }
    /// `self ∘ other`.
    pub fn after(&self, other: &Affine) -> Affine {
        let m = crate::lattice::mul(self.m, other.m);
        let t = self.dir(other.t);
        Affine { m, t: [t[0] + self.t[0], t[1] + self.t[1]] }
    }
}

/// The exact parameter triangulation: lattice coordinates per corner and, per halfedge `h`, the
/// map from the chart of `face(twin h)` to the chart of `face(h)` (identity off the seams).
#[derive(Clone, Debug)]
pub struct ExactParam {
    /// The lattice.
    pub lattice: Lattice,
    /// Lattice coordinates of every face corner, indexed by halfedge (dyadic).
    pub corner: Vec<Vector2<f64>>,
    /// `across[h]`: chart of `face(twin h)` → chart of `face(h)`.
    pub across: Vec<Affine>,
    /// The grid `2^-bits` the coordinates lie on.
    pub bits: i32,
}

impl ExactParam {
    /// Snaps `q` (of `layout`) to the grid `2^-bits`.
    pub fn new(
        mesh: &HalfedgeMesh,
        layout: &SeamlessLayout,
        q: &Quantized,
        cones: &[VertexId],
        bits: i32,
    ) -> Result<Self, RemeshError> {
        let lattice = layout.lattice;
        let nc = layout.num_copies();
        let mut across = vec![Affine::IDENTITY; mesh.num_halfedges()];
        // Seam pairs (left copy, right copy, map right → left).
        let mut links: Vec<Vec<(usize, Affine)>> = vec![Vec::new(); nc];
        for (a, arc) in layout.cut.arcs.iter().enumerate() {
            let (r, t) = q.transitions[a];
            let fwd = Affine { m: lattice.rotation(r), t };
            let minv = lattice.rotation(-r);
            let back = Affine { m: minv, t: negate(Affine { m: minv, t: [0, 0] }.dir(t)) };
            for &h in &arc.halfedges {
                let tw = mesh.twin(h);
                across[h.index()] = fwd;
                across[tw.index()] = back;
                let copy = |x: HalfedgeId| layout.copy_of_corner[x.index()] as usize;
                for (l, rr) in [(copy(h), copy(mesh.next(tw))), (copy(mesh.next(h)), copy(tw))] {
                    links[rr].push((l, fwd));
                    links[l].push((rr, back));
                }
            }
        }
        let scale = 2f64.powi(bits);
        let mut is_cone = vec![false; mesh.num_vertices()];
        for &c in cones {
            is_cone[c.index()] = true;
        }
        let mut y: Vec<Option<Vector2<f64>>> = vec![None; nc];
        let mut queue = VecDeque::new();
        for c in 0..nc {
            if y[c].is_some() {
                continue;
            }
            let v = q.copy_lattice[c];
            let snapped = if is_cone[layout.copy_vertex[c].index()] {
                v.map(f64::round)
            } else {
                v.map(|x| (x * scale).round() / scale)
            };
            y[c] = Some(snapped);
            queue.push_back(c);
            while let Some(a) = queue.pop_front() {
                let ya = y[a].expect("set before queued");
                for &(b, map) in &links[a] {
                    let yb = map.point(ya);
                    match y[b] {
                        None => {
                            y[b] = Some(yb);
                            queue.push_back(b);
                        }
                        Some(old) if old != yb => {
                            return Err(RemeshError::InconsistentConstraints {
                                constraint: b,
                                residual: (old - yb).abs().max(),
                            });
                        }
                        Some(_) => {}
                    }
                }
            }
        }
        let corner = (0..3 * mesh.num_faces())
            .map(|h| y[layout.copy_of_corner[h] as usize].expect("every copy is set"))
            .collect();
        Ok(Self { lattice, corner, across, bits })
    }

    /// The corners of face `f` (lattice coordinates).
    pub fn face(&self, mesh: &HalfedgeMesh, f: metrosy_mesh::FaceId) -> [Vector2<f64>; 3] {
        mesh.face_halfedges(f).map(|h| self.corner[h.index()])
    }
}

fn negate(t: [i64; 2]) -> [i64; 2] {
    [-t[0], -t[1]]
}
