//! Boundary alignment: one of the field's N directions runs along the boundary on every face at
//! the boundary.
//!
//! Along a boundary loop the tangent turns by the geodesic curvature `k_g(v) = π − Σθ` at each
//! boundary vertex, and the field, transported across the fan of faces around `v`, turns by
//! `Σ_fan (ρ + ω)`. It stays aligned from the fan's first face to its last exactly when
//! `Σ_fan ω = 2π m_v/N − k_g(v)` for an integer `m_v`, the number of quarter (for N = 4) turns
//! the field makes relative to the tangent there: a *corner* of the aligned field. These are
//! vertex targets of the same form as the interior ones (`Σ ω = 2π k/N − K`), so the compensation
//! handles them alike, and Poincaré–Hopf for aligned fields, `Σ k + Σ m = N χ` per component, is
//! the solvability of that system. A vertex whose only face is one triangle
//! (an *ear*: no interior edge) has no fan; its face is aligned with the boundary edge before it
//! and its turn is handed to the next boundary vertex. Several boundary loops of one component
//! are tied together by open dual paths between reference faces (`θ_B = θ_A + Σ (ρ + ω)`), and
//! the exact repair keeps every boundary face at one face potential.
//!
//! The corner counts and the ties' turn counts are not rounded one by one (each rounding error
//! would add up along an arc and across the ties, into more flux than a curve between two
//! boundary loops can carry): they come from one free reference field (`reference`) snapped to an
//! aligned direction at every boundary face, so that every curve between boundary faces carries
//! the free field's flux plus what the snaps at its two ends add (DESIGN §3.4c).

mod reference;

use crate::compensation::{LoopConstraint, OpenConstraints, has_interior_edge};
use crate::design::DesignError;
use crate::field::RosyField;
use crate::index::{TopologyError, loop_turning};
use crate::matching::jump;
use crate::metric_view::MetricView;
use metrosy_mesh::{FaceId, HalfedgeData, HalfedgeId, SurfaceMesh, VertexData, VertexId, intrinsic};
use nalgebra::Vector3;
pub(crate) use reference::UserLoop;
use reference::{LoopSnap, ReferenceField, best_rotation, units};
use serde::Serialize;
use std::collections::VecDeque;
use std::f64::consts::{PI, TAU};

/// Why a boundary cannot be aligned.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AlignmentError {
    /// A face with three boundary edges (a component of one triangle) has no fan to turn.
    #[error("{face} has three boundary edges: a lone triangle cannot be aligned with all of them")]
    LoneTriangle {
        /// The face.
        face: FaceId,
    },
    /// A base direction was given too: alignment fixes the direction at the boundary.
    #[error("a base direction cannot be given with boundary alignment (it fixes the direction)")]
    BaseGiven,
}

/// One corner target: a boundary vertex with an interior edge, the ears whose turn it takes
/// over, and its corner count `m` (units of 2π/N).
#[derive(Clone, Debug, PartialEq)]
struct Corner {
    vertex: VertexId,
    ears: Vec<VertexId>,
    m: i32,
}

/// The boundary face and halfedge (face side) a loop is aligned at.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Reference {
    component: usize,
    face: FaceId,
    halfedge: HalfedgeId,
    /// Its index in [`BoundaryAlignment::aligned`].
    index: usize,
}

/// An open dual path from one loop's reference face to another's, with its turn count `q`.
#[derive(Clone, Debug, PartialEq)]
struct Tie {
    halfedges: Vec<HalfedgeId>,
    from: Reference,
    to: Reference,
    q: i64,
}

/// How an aligned field came out.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AlignmentReport {
    /// Boundary faces checked.
    pub faces: usize,
    /// Largest angle between the field (its nearest direction) and the boundary edge, radians.
    pub max_error: f64,
    /// The corners: boundary vertices where the field turns `m · 2π/N` relative to the tangent
    /// (m ≠ 0 only), as designed.
    pub corners: Vec<(VertexId, i32)>,
    /// Corners where the field, its jumps read by principal matching, turns otherwise than
    /// designed: vertex, designed m, measured m. A jump of π/N or more across an edge between two
    /// boundary vertices changes no interior index, so only this shows it.
    pub mismatched_corners: Vec<(VertexId, i32, i32)>,
}

impl AlignmentReport {
    /// Whether every boundary face is aligned (to 1e-6 rad).
    pub fn is_aligned(&self) -> bool {
        self.max_error <= 1e-6
    }
    /// Whether the field turns at every boundary fan as designed (no mismatched corners).
    pub fn corners_hold(&self) -> bool {
        self.mismatched_corners.is_empty()
    }
}

/// The constraints of boundary alignment on one mesh, for one spec.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct BoundaryAlignment {
    n: u32,
    corners: Vec<Corner>,
    references: Vec<Reference>,
    ties: Vec<Tie>,
    /// Face-side halfedges of the boundary edges the field is aligned with, one per boundary face
    /// (an ear's face: the edge before the ear), loop by loop; `aligned[i]` starts at
    /// `corners[i].vertex`.
    aligned: Vec<HalfedgeId>,
    /// The free field the integers were taken from (`None` without a boundary).
    reference: Option<ReferenceField>,
    /// Largest distance of a corner count or turn count from a whole number before rounding:
    /// 0 up to rounding when the reference field is a field (a check, not a tolerance).
    pub(crate) snap_error: f64,
}

/// Angle of each halfedge in its face's frame, in `view`.
fn edge_angles(mesh: &SurfaceMesh, view: &MetricView) -> HalfedgeData<f64> {
    intrinsic::edge_angles(mesh, view.corner_angles())
}

impl BoundaryAlignment {
    /// Corners and ties from the embedding's geometry (`view3`), for the interior singularities
    /// and the user's loops.
    pub(crate) fn new(
        mesh: &SurfaceMesh,
        view3: &MetricView,
        n: u32,
        singularities: &[(VertexId, i32)],
        user: &[UserLoop<'_>],
    ) -> Result<Self, DesignError> {
        let comps = mesh.components();
        let component = |v: VertexId| mesh.vertex_faces(v).next().map(|f| comps.face_component[f] as usize);
        let loops = mesh.boundary_loops();
        // Face-side halfedge of every boundary edge, per loop, in loop order.
        let sides: Vec<Vec<HalfedgeId>> =
            loops.iter().map(|l| l.halfedges.iter().map(|&b| mesh.twin(b)).collect()).collect();
        let ear = |v: VertexId| !has_interior_edge(mesh, v);
        let mut corners: Vec<Corner> = Vec::new();
        let mut corner_of = vec![usize::MAX; mesh.num_vertices()];
        let mut aligned = Vec::new();
        // Where each loop's aligned halfedges start in `aligned` (and, last, where they end).
        let mut starts = Vec::with_capacity(sides.len() + 1);
        for side in &sides {
            starts.push(aligned.len());
            for &t in side {
                let v = mesh.tail(t);
                if ear(v) {
                    continue;
                }
                aligned.push(t);
                corner_of[v.index()] = corners.len();
                corners.push(Corner { vertex: v, ears: Vec::new(), m: 0 });
            }
        }
        starts.push(aligned.len());
        for side in &sides {
            for &t in side {
                let v = mesh.tail(t);
                if !ear(v) {
                    continue;
                }
                // The ear's face is aligned with the edge before it; its turn goes to the vertex
                // after it.
                let w = mesh.head(t);
                let face = mesh.face(t).expect("face side of a boundary edge");
                if ear(w) {
                    return Err(AlignmentError::LoneTriangle { face }.into());
                }
                corners[corner_of[w.index()]].ears.push(v);
            }
        }
        // One reference per loop; paths from each component's first loop to its others.
        let mut references = Vec::new();
        for (l, w) in loops.iter().zip(starts.windows(2)) {
            if w[0] < w[1] {
                let t = aligned[w[0]];
                references.push(Reference {
                    component: l.component,
                    face: mesh.face(t).expect("face side"),
                    halfedge: t,
                    index: w[0],
                });
            }
        }
        let mut ties = Vec::new();
        for (i, r) in references.iter().enumerate() {
            if let Some(first) = references[..i].iter().find(|q| q.component == r.component) {
                let halfedges = dual_path(mesh, first.face, r.face);
                ties.push(Tie { halfedges, from: *first, to: *r, q: 0 });
            }
        }
        let mut this = Self { n, corners, references, ties, aligned, reference: None, snap_error: 0.0 };
        if this.aligned.is_empty() {
            return Ok(this);
        }
        let reference = ReferenceField::new(mesh, view3, n, singularities, user)?;
        this.snap(mesh, view3, &starts, &reference);
        this.reference = Some(reference);
        // Poincaré–Hopf holds for the snapped corners by construction (the reference field's
        // fan turns sum to it); should rounding ever break it, whole units go where they load
        // the fans' interior edges least.
        let mut need = vec![0i64; comps.components.len()];
        for (ci, comp) in comps.components.iter().enumerate() {
            need[ci] = i64::from(n) * comp.euler_characteristic;
        }
        for &(v, k) in singularities {
            if let Some(c) = component(v) {
                need[c] -= i64::from(k);
            }
        }
        let mut by_component: Vec<Vec<usize>> = vec![Vec::new(); comps.components.len()];
        for (i, c) in this.corners.iter().enumerate() {
            if let Some(ci) = component(c.vertex) {
                need[ci] -= i64::from(c.m);
                by_component[ci].push(i);
            }
        }
        let fan_edges: Vec<f64> = this.corners.iter().map(|c| interior_edges(mesh, c.vertex) as f64).collect();
        let k_g = view3.defects();
        let turn: Vec<f64> =
            this.corners.iter().map(|c| k_g[c.vertex] + c.ears.iter().map(|&e| k_g[e]).sum::<f64>()).collect();
        let unit = TAU / f64::from(n);
        for (ci, members) in by_component.iter().enumerate() {
            let d = need[ci];
            if d == 0 || members.is_empty() {
                continue;
            }
            this.snap_error = this.snap_error.max(0.5);
            let step = d.signum() as i32;
            for _ in 0..d.unsigned_abs() {
                let load = |i: usize| (unit * f64::from(this.corners[i].m + step) - turn[i]).abs() / fan_edges[i];
                let best = members.iter().copied().min_by(|&a, &b| load(a).total_cmp(&load(b))).expect("members");
                this.corners[best].m += step;
            }
        }
        Ok(this)
    }

    /// Sets every corner count and tie turn count from `reference` snapped to an aligned
    /// direction at every aligned face (DESIGN §3.4c). With `δ_i` the reference's angle to aligned
    /// halfedge i in units of 2π/N and `r_i = s_i − δ_i − c` its snap (`s_i` whole, c one rotation
    /// per component), the aligned field turns across corner v (from its aligned face i to the
    /// next one around the loop, j) `x_v + r_j − r_i` units relative to the boundary, x_v the
    /// reference's own turn `(Σ_fan ω_ref + k_g)/(2π/N)`; along a tie from A to B it needs
    /// `(Σ ω_ref − τ)/(2π/N) + r_B − r_A` units. Both are whole numbers for a field. The snaps
    /// and c are chosen where the corner targets load their fans' interior edges least
    /// ([`LoopSnap::snap`]).
    fn snap(&mut self, mesh: &SurfaceMesh, view3: &MetricView, starts: &[usize], reference: &ReferenceField) {
        let n = self.n;
        let unit = TAU / f64::from(n);
        let phi = edge_angles(mesh, view3);
        let k_g = view3.defects();
        let comps = mesh.components();
        let delta: Vec<f64> = self
            .aligned
            .iter()
            .map(|&t| units(reference.angles[mesh.face(t).expect("face side")], phi[t], n))
            .collect();
        let fan: Vec<f64> = self.corners.iter().map(|c| reference.fan_sum(mesh, c.vertex)).collect();
        let turn: Vec<f64> =
            self.corners.iter().map(|c| k_g[c.vertex] + c.ears.iter().map(|&e| k_g[e]).sum::<f64>()).collect();
        let capacity: Vec<f64> =
            self.corners.iter().map(|c| interior_edges(mesh, c.vertex).max(1) as f64 * PI / f64::from(n)).collect();
        // The aligned halfedge after each one in loop order. Boundary loops run with the hole on
        // the left, so face-side halfedges follow each other backwards: the next one ends where
        // this one starts, and corner i (the tail of aligned[i]) lies between the two.
        let mut next = vec![0usize; self.aligned.len()];
        for w in starts.windows(2) {
            for (i, slot) in next.iter_mut().enumerate().take(w[1]).skip(w[0]) {
                *slot = if i + 1 == w[1] { w[0] } else { i + 1 };
            }
        }
        let loops: Vec<(usize, LoopSnap<'_>)> = starts
            .windows(2)
            .filter(|w| w[0] < w[1])
            .map(|w| {
                let face = mesh.face(self.aligned[w[0]]).expect("face side");
                let (a, b) = (w[0], w[1]);
                let snap = LoopSnap { delta: &delta[a..b], fan: &fan[a..b], capacity: &capacity[a..b], unit };
                (comps.face_component[face] as usize, snap)
            })
            .collect();
        let mut rotation = vec![0.0f64; comps.components.len()];
        for (ci, rot) in rotation.iter_mut().enumerate() {
            let members: Vec<&LoopSnap<'_>> = loops.iter().filter(|l| l.0 == ci).map(|l| &l.1).collect();
            if !members.is_empty() {
                *rot = best_rotation(|c| members.iter().map(|l| l.snap(c).0).sum());
            }
        }
        let r: Vec<f64> = loops.iter().flat_map(|(ci, l)| l.snap(rotation[*ci]).1).collect();
        let mut worst = 0.0f64;
        let mut whole = |x: f64| {
            worst = worst.max((x - x.round()).abs());
            x.round()
        };
        for i in 0..self.corners.len() {
            let x = (fan[i] + turn[i]) / unit;
            self.corners[i].m = whole(x + r[next[i]] - r[i]) as i32;
        }
        for i in 0..self.ties.len() {
            let t = &self.ties[i];
            let (a, b) = (t.from.index, t.to.index);
            let free = self.tie_turn(view3, &phi, i);
            self.ties[i].q = whole((reference.path_sum(&t.halfedges) - free) / unit + r[b] - r[a]) as i64;
        }
        self.snap_error = worst;
    }

    /// The turning number (units of 2π/N) of the reference field along a closed dual loop: the
    /// default for a loop the user did not prescribe, consistent with the corners and ties.
    /// `None` without a boundary to align.
    pub(crate) fn turning(
        &self,
        mesh: &SurfaceMesh,
        view3: &MetricView,
        halfedges: &[HalfedgeId],
    ) -> Result<Option<i64>, TopologyError> {
        let Some(reference) = &self.reference else { return Ok(None) };
        let a = loop_turning(mesh, view3, halfedges)?;
        Ok(Some(((reference.path_sum(halfedges) - a) / (TAU / f64::from(self.n))).round() as i64))
    }

    /// The loops the reference field prescribes beyond the corners (the user's and the handles,
    /// at the reference's turning numbers), with their sums in the embedding: with them, the
    /// vertex targets and the open constraints, a compensation has the 3D re-solve's constraints.
    pub(crate) fn loop_constraints(&self) -> Vec<LoopConstraint<'_>> {
        let loops = self.reference.as_ref().map_or(&[][..], |r| &r.loops[..]);
        loops.iter().map(|(halfedges, target)| LoopConstraint { halfedges, target: *target }).collect()
    }

    /// Of the flux `flux` that a closed dual curve of the exact repair must carry (`Σ ω` over
    /// `cut`, each halfedge in the face the curve leaves), what the integer choices put there
    /// beyond anything the snap can: the flux less the reference field's along the same halfedges
    /// (a field with the same vertex and loop sums: for a curve that meets no boundary face the
    /// difference is rounding) and less the 3 units of 2π/N that the snaps at the two ends of its
    /// one passage through the tied faces can add. Positive only where the corner and tie counts
    /// are inconsistent with each other: then no refinement can help.
    pub(crate) fn integer_excess(&self, cut: &[HalfedgeId], flux: f64) -> f64 {
        let Some(reference) = &self.reference else { return 0.0 };
        let unit = TAU / f64::from(self.n);
        (flux - reference.path_sum(cut)).abs() - 3.0 * unit
    }

    /// `α_B − α_A − Σ ρ` along tie `i` in `view`: what ω must add, up to whole units.
    fn tie_turn(&self, view: &MetricView, phi: &HalfedgeData<f64>, i: usize) -> f64 {
        let t = &self.ties[i];
        let rho: f64 = t.halfedges.iter().map(|&h| view.connection().angle(h)).sum();
        phi[t.to.halfedge] - phi[t.from.halfedge] - rho
    }

    /// Adds the corner targets in `view` to `targets` (which holds the interior ones).
    pub(crate) fn add_targets(&self, view: &MetricView, targets: &mut VertexData<Option<f64>>) {
        let unit = TAU / f64::from(self.n);
        let k_g = view.defects();
        for c in &self.corners {
            let turn = k_g[c.vertex] + c.ears.iter().map(|&e| k_g[e]).sum::<f64>();
            targets[c.vertex] = Some(unit * f64::from(c.m) - turn);
        }
    }

    /// The ties' paths with their sums in `view`, and the boundary faces to keep together.
    pub(crate) fn open_constraints(&self, mesh: &SurfaceMesh, view: &MetricView) -> OpenConstraints<'_> {
        let unit = TAU / f64::from(self.n);
        let phi = edge_angles(mesh, view);
        let paths = (0..self.ties.len())
            .map(|i| LoopConstraint {
                halfedges: &self.ties[i].halfedges,
                target: self.tie_turn(view, &phi, i) + unit * self.ties[i].q as f64,
            })
            .collect();
        let mut tied: Vec<FaceId> = self.aligned.iter().filter_map(|&t| mesh.face(t)).collect();
        tied.sort_unstable();
        tied.dedup();
        OpenConstraints { paths, tied_faces: tied }
    }

    /// Per component with a boundary: a face and the 3D direction of its boundary edge, where
    /// propagation starts.
    pub(crate) fn bases(&self, mesh: &SurfaceMesh) -> Vec<(FaceId, Vector3<f64>)> {
        let mut seen = Vec::new();
        let mut out = Vec::new();
        for r in &self.references {
            if seen.contains(&r.component) {
                continue;
            }
            seen.push(r.component);
            let d = mesh.position(mesh.head(r.halfedge)) - mesh.position(mesh.tail(r.halfedge));
            out.push((r.face, d));
        }
        out
    }

    /// How well `field` follows the boundary, measured in the embedding.
    pub(crate) fn measure(&self, mesh: &SurfaceMesh, view3: &MetricView, field: &RosyField) -> AlignmentReport {
        let phi = edge_angles(mesh, view3);
        let sector = TAU / f64::from(self.n);
        let mut max_error = 0.0f64;
        for &t in &self.aligned {
            let Some(f) = mesh.face(t) else { continue };
            let d = (field.angle(f) - phi[t]).rem_euclid(sector);
            max_error = max_error.max(d.min(sector - d));
        }
        let corners = self.corners.iter().filter(|c| c.m != 0).map(|c| (c.vertex, c.m)).collect();
        // The turn across each fan as matching reads it: `Σ_{h into v} δ(h) + k_g`, in units.
        let k_g = view3.defects();
        let rho = view3.connection();
        let mismatched_corners = self
            .corners
            .iter()
            .filter_map(|c| {
                let jumps: f64 = mesh.incoming(c.vertex).map(|h| jump(mesh, field, rho, h)).sum();
                let turn = k_g[c.vertex] + c.ears.iter().map(|&e| k_g[e]).sum::<f64>();
                let measured = ((jumps + turn) / sector).round() as i32;
                (measured != c.m).then_some((c.vertex, c.m, measured))
            })
            .collect();
        AlignmentReport { faces: self.aligned.len(), max_error, corners, mismatched_corners }
    }
}

/// Interior edges at `v`: the jumps its fan has.
fn interior_edges(mesh: &SurfaceMesh, v: VertexId) -> usize {
    mesh.outgoing(v).filter(|&h| !mesh.is_boundary_edge(mesh.edge(h))).count()
}

/// A shortest dual path (fewest faces) from face `a` to face `b` across interior edges: the
/// halfedges crossed, each in the face it leaves.
fn dual_path(mesh: &SurfaceMesh, a: FaceId, b: FaceId) -> Vec<HalfedgeId> {
    let mut came = vec![None::<HalfedgeId>; mesh.num_faces()];
    let mut seen = vec![false; mesh.num_faces()];
    let mut queue = VecDeque::from([a]);
    seen[a.index()] = true;
    while let Some(f) = queue.pop_front() {
        if f == b {
            break;
        }
        for h in mesh.face_halfedges(f) {
            if let Some(g) = mesh.opposite_face(h)
                && !seen[g.index()]
            {
                seen[g.index()] = true;
                came[g.index()] = Some(h);
                queue.push_back(g);
            }
        }
    }
    let mut path = Vec::new();
    let mut f = b;
    while let Some(h) = came[f.index()] {
        path.push(h);
        f = mesh.face(h).expect("interior halfedge");
    }
    path.reverse();
    path
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compensation::{Compensator, vertex_targets};
    use crate::repair::{RepairFailure, repair};
    use metrosy_mesh::shapes;

    /// A plate with four holes, its heights noisy at the grid's spacing.
    fn rough_plate() -> SurfaceMesh {
        let plate = shapes::perforated_plane(2, 4);
        let hash = |x: f64| ((x * 12.9898).sin() * 43758.5453).fract().abs();
        let moved = plate.vertices().map(|v| {
            let p = plate.position(v);
            nalgebra::Point3::new(p.x, p.y, p.z + 0.05 * (hash(f64::from(v.0) + 0.5) - 0.5))
        });
        plate.with_positions(moved.collect()).unwrap()
    }

    /// The reference field's corner and tie counts are whole numbers before rounding (it is a
    /// field, and the snap is read in its frames), and Poincaré–Hopf needs no correction.
    #[test]
    fn snapped_counts_are_whole_and_complete_poincare_hopf() {
        let mesh = rough_plate();
        let view = MetricView::of_embedding(&mesh).unwrap();
        let interior: Vec<VertexId> = mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)).collect();
        let sings = [(interior[5], 1), (interior[interior.len() - 5], -1)];
        for n in [1, 2, 4, 6] {
            let a = BoundaryAlignment::new(&mesh, &view, n, &sings, &[]).unwrap();
            assert!(a.snap_error < 1e-9, "N = {n}: {:e}", a.snap_error);
            let m: i64 = a.corners.iter().map(|c| i64::from(c.m)).sum();
            assert_eq!(m, i64::from(n) * mesh.euler_characteristic(), "N = {n}");
        }
    }

    /// A tie whose turn count is far off the others' makes a curve through the boundary faces
    /// infeasible, and the excess names it as the integers' doing; the snapped count does not.
    #[test]
    fn an_inconsistent_tie_is_told_from_geometry() {
        let mesh = shapes::annulus(1.0, 2.0, 24, 4);
        let view = MetricView::of_embedding(&mesh).unwrap();
        let n = 4;
        let mut a = BoundaryAlignment::new(&mesh, &view, n, &[], &[]).unwrap();
        assert_eq!(a.ties.len(), 1);
        let solve = |a: &BoundaryAlignment| {
            let mut targets = vertex_targets(&mesh, &view, n, &[]).unwrap();
            a.add_targets(&view, &mut targets);
            let open = a.open_constraints(&mesh, &view);
            let omega = Compensator::new(&mesh).compensation_with(&targets, &a.loop_constraints(), &open).unwrap();
            let mut per_edge: Vec<f64> = mesh.edges().map(|e| omega.omega[mesh.edge_halfedge(e)]).collect();
            let caps = vec![0.99 * PI / f64::from(n); mesh.num_edges()];
            let result = repair(&mesh, &mut per_edge, &caps, &open.tied_faces);
            (result, per_edge)
        };
        assert!(solve(&a).0.is_ok());
        a.ties[0].q += 6;
        let (result, per_edge) = solve(&a);
        let Err(RepairFailure::Infeasible(cut)) = result else { panic!("six units across four rings fit") };
        let flux: f64 = cut
            .iter()
            .map(|&h| {
                let e = mesh.edge(h);
                if mesh.edge_halfedge(e) == h { per_edge[e.index()] } else { -per_edge[e.index()] }
            })
            .sum();
        assert!(a.integer_excess(&cut, flux) > 1.0, "excess {}", a.integer_excess(&cut, flux));
    }
}
