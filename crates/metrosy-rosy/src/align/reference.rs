//! The free field that boundary alignment takes its integers from.
//!
//! Aligning a field asks for integers the user does not give: a corner count `m_v` per boundary
//! fan and a turn count `q` per tie between boundary loops. Chosen one by one (each rounded on
//! its own), their errors add up along a boundary arc and across the ties, and on a rough surface
//! a curve between two boundary loops can be left with many units of flux that no refinement
//! can carry. They are taken instead from one smooth field: the least-norm field in the embedding
//! with the interior singularities and the smoothest turning numbers of every loop, free at the
//! boundary. Its direction at each boundary face is `φ_t + (2π/N)·δ_t` (φ_t the boundary edge);
//! the aligned field is that field snapped at each boundary face to the nearest aligned direction
//! (δ rounded, after one rotation of the whole component that snaps it best), so every curve
//! between boundary faces carries the free field's flux plus less than one unit of 2π/N.

use crate::compensation::{Compensator, LoopConstraint, vertex_targets};
use crate::design::DesignError;
use crate::index::{least_turning, loop_target};
use crate::metric_view::MetricView;
use crate::propagate::{PropagationOptions, parallel_field};
use metrosy_holonomy::{BasisOptions, GeneratorKind, HomologyBasis};
use metrosy_mesh::{FaceData, HalfedgeData, HalfedgeId, SurfaceMesh, VertexId};
use std::f64::consts::TAU;

/// The reference field: its compensating form and its angle per face, in the embedding.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ReferenceField {
    /// ω per halfedge: the field is the parallel field of `ρ₃ + ω`.
    pub(crate) omega: HalfedgeData<f64>,
    /// Representative angle per face (3D frames).
    pub(crate) angles: FaceData<f64>,
    /// The loops it was solved with that an aligned design prescribes too (the user's and the
    /// handles; not the boundary loops, which the corners imply), with their sums `Σ_γ ω`.
    pub(crate) loops: Vec<(Vec<HalfedgeId>, f64)>,
}

/// A loop the user gave a turning number (units of 2π/N).
pub(crate) type UserLoop<'a> = (&'a [HalfedgeId], i64);

impl ReferenceField {
    /// The least-norm field of `singularities` in `view3`, with the user's loops at their turning
    /// numbers and every other generator (handles and boundary loops) at the turning number
    /// needing the least ω.
    pub(crate) fn new(
        mesh: &SurfaceMesh,
        view3: &MetricView,
        n: u32,
        singularities: &[(VertexId, i32)],
        user: &[UserLoop<'_>],
    ) -> Result<Self, DesignError> {
        let targets = vertex_targets(mesh, view3, n, singularities)?;
        let basis = HomologyBasis::new(mesh, view3.lengths(), &BasisOptions::default())?;
        let mut halfedges: Vec<&[HalfedgeId]> = Vec::new();
        let mut sums = Vec::new();
        for &(h, t) in user {
            halfedges.push(h);
            sums.push(loop_target(mesh, view3, h, n, t)?);
        }
        let mut compensator = Compensator::new(mesh);
        let mut boundary = vec![false; halfedges.len()];
        for g in basis.independent() {
            let h = g.dual_loop.halfedges();
            halfedges.push(h);
            sums.push(loop_target(mesh, view3, h, n, least_turning(mesh, view3, h, n)?)?);
            boundary.push(matches!(g.kind, GeneratorKind::Boundary { .. }));
            // A generator homologous to the user's loops is theirs already.
            if !user.is_empty() && compensator.check_loops(&targets, &constraints(&halfedges, &sums)).is_err() {
                halfedges.pop();
                sums.pop();
                boundary.pop();
            }
        }
        let omega = compensator.compensation(&targets, &constraints(&halfedges, &sums))?.omega;
        let rho = view3.connection().compensated(&omega);
        let angles = parallel_field(mesh, &rho, n, &PropagationOptions::default())?.field.angles().clone();
        let loops = (0..halfedges.len()).filter(|&i| !boundary[i]).map(|i| (halfedges[i].to_vec(), sums[i])).collect();
        Ok(Self { omega, angles, loops })
    }

    /// `Σ ω` over the halfedges into `v`: what the field turns across `v`'s fan beyond ρ.
    pub(crate) fn fan_sum(&self, mesh: &SurfaceMesh, v: VertexId) -> f64 {
        mesh.incoming(v).map(|h| self.omega[h]).sum()
    }

    /// `Σ ω` along a dual path or loop.
    pub(crate) fn path_sum(&self, halfedges: &[HalfedgeId]) -> f64 {
        halfedges.iter().map(|&h| self.omega[h]).sum()
    }
}

fn constraints<'a>(halfedges: &[&'a [HalfedgeId]], sums: &[f64]) -> Vec<LoopConstraint<'a>> {
    halfedges.iter().zip(sums).map(|(&halfedges, &target)| LoopConstraint { halfedges, target }).collect()
}

/// The rotation c (in units of 2π/N, in [0, 1)) of a component's reference field at which
/// `cost(c)` is least. A grid of 64 rotations: the cost changes where a snap flips, and 1/64 of a
/// unit is far below what the rounding can tell apart.
pub(crate) fn best_rotation(cost: impl Fn(f64) -> f64) -> f64 {
    let steps = 64;
    (0..steps).map(|s| s as f64 / steps as f64).min_by(|&a, &b| cost(a).total_cmp(&cost(b))).unwrap_or(0.0)
}

/// The reference field's angle to halfedge `t` (edge angle `phi`) in units of `2π/N`.
pub(crate) fn units(angle: f64, phi: f64, n: u32) -> f64 {
    (angle - phi) / (TAU / f64::from(n))
}

/// A fan's load (its target over its capacity) beyond which the snap avoids it at almost any
/// price: below the bound the refinement aims at (0.97 · 0.98 · 0.95 of π/N), so that a fan the
/// snap can spare is not refined.
const SPARE: f64 = 0.9;

/// A fan cost at or beyond this is a fan loaded beyond its full capacity.
const INFEASIBLE: f64 = 1e9;

/// One boundary loop in loop order: per aligned face j the reference field's angle `δ_j` to its
/// boundary edge (units of 2π/N), and per corner j (between face j and face j + 1, cyclically)
/// the reference's own fan turn `F_j` and what the fan's interior edges carry at π/N each.
pub(crate) struct LoopSnap<'a> {
    pub(crate) delta: &'a [f64],
    pub(crate) fan: &'a [f64],
    pub(crate) capacity: &'a [f64],
    pub(crate) unit: f64,
}

impl LoopSnap<'_> {
    /// The snap of every face at rotation c and its cost: `r_j = s_j − δ_j − c` with `s_j` the
    /// nearest whole number or one (where that cannot, two) off it (the first face, where the loop's tie
    /// ends, the nearest), chosen by dynamic programming around the loop to minimise the fans' loads
    /// `|F_j + unit·(r_{j+1} − r_j)| / capacity_j` (squared, and steeply beyond [`SPARE`]).
    /// The nearest snap alone must put every whole turn where δ happens to cross a half, which
    /// for small N (a half unit is π for N = 1) can be a fan that cannot carry it while a
    /// corner nearby could.
    ///
    /// Each face may leave its nearest snap by one unit; where that leaves some fan beyond its
    /// full capacity, by two. One is not always enough where the reference field turns fast along
    /// the boundary: the nearest snaps of neighbouring faces are then already a unit apart, and
    /// moving a corner's unit past them needs two. Two is not the default, since every unit a
    /// face leaves the reference by is turned back inside, where no fan cost sees it.
    pub(crate) fn snap(&self, c: f64) -> (f64, Vec<f64>) {
        let near = self.snap_within(c, 1);
        if near.0 < INFEASIBLE {
            return near;
        }
        let wide = self.snap_within(c, 2);
        if wide.0 < near.0 { wide } else { near }
    }

    /// [`LoopSnap::snap`] with each face at most `window` units off its nearest snap.
    fn snap_within(&self, c: f64, window: usize) -> (f64, Vec<f64>) {
        let choices = 2 * window + 1;
        let len = self.delta.len();
        let r = |j: usize, d: usize| (self.delta[j] + c).round() + d as f64 - window as f64 - self.delta[j] - c;
        let fan_cost = |j: usize, from: f64, to: f64| {
            let load = (self.fan[j] + self.unit * (to - from)).abs() / self.capacity[j];
            // Beyond its full capacity a fan cannot show its corner at all (principal matching
            // reads the jump the other way): any snap that avoids that is better.
            let beyond = if load >= 1.0 { INFEASIBLE } else { 0.0 };
            load * load + 1e3 * (load - SPARE).max(0.0).powi(2) + beyond
        };
        // Leaving the nearest snap costs a little, so that it is kept where nothing is gained.
        let off = |d: usize| d.abs_diff(window) as f64 * 1e-3;
        let mut best = vec![vec![f64::INFINITY; choices]; len];
        let mut came = vec![vec![window; choices]; len];
        best[0][window] = 0.0;
        for j in 1..len {
            for d in 0..choices {
                for e in 0..choices {
                    let v = best[j - 1][e] + fan_cost(j - 1, r(j - 1, e), r(j, d)) + off(d);
                    if v < best[j][d] {
                        best[j][d] = v;
                        came[j][d] = e;
                    }
                }
            }
        }
        let (mut total, mut d) = (f64::INFINITY, window);
        for (e, b) in best[len - 1].iter().enumerate() {
            let v = b + fan_cost(len - 1, r(len - 1, e), r(0, window));
            if v < total {
                (total, d) = (v, e);
            }
        }
        let mut out = vec![0.0; len];
        for j in (0..len).rev() {
            out[j] = r(j, d);
            d = came[j][d];
        }
        (total, out)
    }
}
