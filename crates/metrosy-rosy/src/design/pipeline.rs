//! One pass of the design on one mesh (DESIGN §1, §3), in named stages: validate → source
//! metric → loops → the source's field read in 3D → spread what no vertex can carry → the
//! bounded 3D re-solve → propagate and measure.

use super::merge::{group_forced, merge_clusters};
use super::outcome::{Design, DesignError, DesignedLoop, LoopKind, Spread, Timings};
use super::progress::DesignEvent;
use super::source::source_metric;
use super::spec::{DesignOptions, FieldObjective, MetricSource, RosySpec};
use crate::align::{AlignmentError, BoundaryAlignment, UserLoop};
use crate::clusters::{ResolveLimits, resolve, value};
use crate::compensation::{BoundOptions, Compensator, LoopConstraint, OpenConstraints, vertex_targets};
use crate::energy::dirichlet_weights;
use crate::forced::{ForcedVertex, forced_vertices};
use crate::index::{TopologyError, loop_turning, turning_number};
use crate::metric_view::MetricView;
use crate::propagate::{BaseDirection, PropagationOptions, parallel_field};
use crate::repair::{RepairFailure, repair};
use crate::report::TopologyReport;
use crate::spread::{SpreadBall, SpreadLimits, spread, spread_exact};
use crate::transfer::source_form;
use metrosy_holonomy::{BasisOptions, DualLoop, GeneratorKind, HomologyBasis};
use metrosy_mesh::{EdgeData, HalfedgeData, HalfedgeId, SurfaceMesh, VertexData, VertexId};
use std::f64::consts::{PI, TAU};
use std::time::Instant;

/// Share of π/N the 3D re-solve may go to when the jump margin cannot be kept: close enough to
/// π/N that only a curve whose flux reaches its full capacity is reported forced, far enough
/// (8·10⁻⁷ rad for N = 4) above the rounding of a propagated field for matching to read it.
pub(crate) const TIGHT: f64 = 1.0 - 1e-6;

/// What one pass ends with.
pub(crate) enum Pass {
    /// The design.
    Done(Box<Design>),
    /// With `stop_at_infeasible`: the closed dual curve (its crossed halfedges, each in the face
    /// the curve leaves) that no ω can cross under the bound, and what it must carry.
    Infeasible { cut: Vec<HalfedgeId>, flux: f64, capacity: f64 },
}

/// Poincaré–Hopf per closed component: `Σ k = N χ`.
fn check_poincare_hopf(mesh: &SurfaceMesh, spec: &RosySpec) -> Result<(), DesignError> {
    let comps = mesh.components();
    let mut sums = vec![0i64; comps.components.len()];
    for &(v, k) in &spec.singularities {
        if let Some(f) = mesh.vertex_faces(v).next() {
            sums[comps.face_component[f] as usize] += i64::from(k);
        }
    }
    for (c, comp) in comps.components.iter().enumerate() {
        if comp.boundary_loops == 0 && sums[c] != comp.euler_characteristic * i64::from(spec.n) {
            return Err(DesignError::PoincareHopf {
                component: c,
                sum: sums[c],
                n: spec.n,
                chi: comp.euler_characteristic,
            });
        }
    }
    Ok(())
}

/// Stage 1: the spec checked against the mesh, in the embedding.
pub(crate) struct Validated {
    pub(crate) view3: MetricView,
    /// Per interior vertex, `2πk/N − K(v)` in the embedding.
    pub(crate) targets3: VertexData<Option<f64>>,
    pub(crate) forced: Vec<ForcedVertex>,
}

pub(crate) fn validate(mesh: &SurfaceMesh, spec: &RosySpec) -> Result<Validated, DesignError> {
    if spec.n == 0 {
        return Err(DesignError::ZeroOrder);
    }
    let view3 = MetricView::of_embedding(mesh)?;
    // Validates vertices (range, interior, duplicates) before anything else.
    let targets3 = vertex_targets(mesh, &view3, spec.n, &spec.singularities)?;
    check_poincare_hopf(mesh, spec)?;
    if spec.align_boundary && spec.base.is_some() {
        return Err(AlignmentError::BaseGiven.into());
    }
    let forced = forced_vertices(mesh, &view3, spec.n, &spec.singularities)?;
    Ok(Validated { view3, targets3, forced })
}

/// The user's loops with their turning numbers.
pub(crate) fn user_loops(spec: &RosySpec) -> Vec<UserLoop<'_>> {
    spec.turning.iter().map(|t| (t.dual_loop.halfedges(), t.turning)).collect()
}

/// Stage 3: the user's loops completed to a basis by the generators, each with its turning
/// number: the user's, or the admissible value nearest the source's Levi-Civita (the one
/// needing the least ω along the loop); aligned, the boundary's reference field's, so that the
/// loops agree with the corners and ties (crate::align). Returns the loops and their targets in
/// the source.
fn designed_loops(
    mesh: &SurfaceMesh,
    spec: &RosySpec,
    view_src: &MetricView,
    view3: &MetricView,
    compensator: &mut Compensator<'_>,
    targets_src: &VertexData<Option<f64>>,
    align: Option<&BoundaryAlignment>,
) -> Result<(Vec<DesignedLoop>, Vec<f64>), DesignError> {
    let aligned = align.is_some();
    let sector = TAU / f64::from(spec.n);
    let basis = HomologyBasis::new(mesh, view_src.lengths(), &BasisOptions::default())?;
    let mut loops: Vec<(LoopKind, DualLoop, Option<i64>)> =
        spec.turning.iter().map(|t| (LoopKind::User, t.dual_loop.clone(), Some(t.turning))).collect();
    let mut probe = |loops: &[(LoopKind, DualLoop, Option<i64>)]| {
        let c: Vec<LoopConstraint<'_>> =
            loops.iter().map(|l| LoopConstraint { halfedges: l.1.halfedges(), target: 0.0 }).collect();
        compensator.check_loops(targets_src, &c)
    };
    if !loops.is_empty() {
        probe(&loops)?;
    }
    let generators: Vec<_> = basis.independent().collect();
    for g in &generators {
        if loops.len() >= generators.len() {
            break;
        }
        let kind = if matches!(g.kind, GeneratorKind::Boundary { .. }) { LoopKind::Boundary } else { LoopKind::Handle };
        // Aligned, a boundary loop's turning is its corners' (the fan targets imply it).
        if aligned && kind == LoopKind::Boundary {
            continue;
        }
        loops.push((kind, g.dual_loop.clone(), None));
        if !spec.turning.is_empty() && probe(&loops).is_err() {
            loops.pop();
        }
    }
    let mut designed = Vec::with_capacity(loops.len());
    let mut turning_src = Vec::with_capacity(loops.len());
    for (kind, dual_loop, user) in loops {
        let a = loop_turning(mesh, view_src, dual_loop.halfedges())?;
        let reference = match (user, align) {
            (None, Some(al)) => al.turning(mesh, view3, dual_loop.halfedges())?,
            _ => None,
        };
        let target = user.or(reference).unwrap_or_else(|| (-a / sector).round() as i64);
        turning_src.push(target as f64 * sector + a);
        let hol = |m: &MetricView| dual_loop.halfedges().iter().map(|&h| m.connection().angle(h)).sum::<f64>();
        designed.push(DesignedLoop {
            kind,
            holonomy_source: hol(view_src),
            holonomy_input: hol(view3),
            dual_loop,
            target,
            measured: None,
        });
    }
    Ok((designed, turning_src))
}

/// Stage 5: what no vertex can carry in 3D (a large index, a forced vertex: demand at least
/// the ring's full capacity `d·π/N`) is spread over the smallest ball of rings around it.
/// Updates `targets3` for the ball's vertices.
fn spread_balls(
    mesh: &SurfaceMesh,
    spec: &RosySpec,
    options: &DesignOptions,
    view3: &MetricView,
    targets3: &mut VertexData<Option<f64>>,
    progress: &mut impl FnMut(&DesignEvent<'_>),
) -> Vec<SpreadBall> {
    let n = spec.n;
    let sector = TAU / f64::from(n);
    let full = PI / f64::from(n);
    let mut k3 = mesh.vertex_data(0i32);
    for &(v, k) in &spec.singularities {
        k3[v] = k;
    }
    let mut taken = vec![false; mesh.num_vertices()];
    let mut balls = Vec::new();
    let overloaded: Vec<VertexId> = mesh
        .vertices()
        .filter(|&v| targets3[v].is_some_and(|t| t.abs() >= mesh.valence(v) as f64 * full * TIGHT))
        .collect();
    let limits =
        SpreadLimits { defects: view3.defects(), n, load: options.spread_load, max_rings: options.max_spread_rings };
    for v in overloaded {
        if taken[v.index()] {
            continue;
        }
        if let Some(ball) = spread(mesh, v, k3[v], &limits, &taken) {
            progress(&DesignEvent::Spreading {
                vertex: v,
                k: ball.k,
                vertices: ball.distribution.len(),
                rings: ball.rings,
            });
            for &(u, _) in &ball.distribution {
                taken[u.index()] = true;
            }
            balls.push(ball);
        }
    }
    // A ball may swallow other prescribed singularities: re-check each ball's total.
    for ball in &mut balls {
        let total: i32 = ball.distribution.iter().map(|&(u, _)| k3[u]).sum();
        if total != ball.k {
            let members: Vec<VertexId> = ball.distribution.iter().map(|d| d.0).collect();
            match spread_exact(mesh, &members, total, view3.defects(), n, options.spread_load) {
                Some(d) => {
                    ball.k = total;
                    ball.distribution = d;
                }
                None => continue,
            }
        }
        for &(u, ku) in &ball.distribution {
            targets3[u] = Some(sector * f64::from(ku) - view3.defects()[u]);
        }
    }
    balls
}

/// ω per edge (on canonical halfedges) → per halfedge.
fn per_halfedge(mesh: &SurfaceMesh, per_edge: &[f64], omega: &mut HalfedgeData<f64>) {
    for e in mesh.edges() {
        let h = mesh.edge_halfedge(e);
        omega[h] = per_edge[e.index()];
        omega[mesh.twin(h)] = -per_edge[e.index()];
    }
}

/// The metrics stage 4 reads.
struct SourceViews<'a> {
    source: MetricSource,
    view_src: &'a MetricView,
    view3: &'a MetricView,
    targets_src: &'a VertexData<Option<f64>>,
}

/// Stage 4: the source's field read in the 3D frames (DESIGN §3.6) — the parallel field of the
/// source metric with its handles' holonomy compensated there, as a form on the embedding's
/// connection (zero for the input metric).
fn source_base(
    mesh: &SurfaceMesh,
    views: &SourceViews<'_>,
    designed: &[DesignedLoop],
    turning_src: &[f64],
    align: Option<&BoundaryAlignment>,
    compensator: &mut Compensator<'_>,
    progress: &mut impl FnMut(&DesignEvent<'_>),
) -> Result<HalfedgeData<f64>, DesignError> {
    if views.source == MetricSource::Input {
        return Ok(mesh.halfedge_data(0.0));
    }
    let c: Vec<LoopConstraint<'_>> = designed
        .iter()
        .zip(turning_src)
        .map(|(d, &target)| LoopConstraint { halfedges: d.dual_loop.halfedges(), target })
        .collect();
    let open = align.map(|a| a.open_constraints(mesh, views.view_src)).unwrap_or_default();
    let omega_src = compensator.compensation_with(views.targets_src, &c, &open)?;
    progress(&DesignEvent::SourceCompensation { max_omega: omega_src.max_abs });
    let rho_src = views.view_src.connection().compensated(&omega_src.omega);
    Ok(source_form(mesh, &rho_src, views.view3.connection()).map_err(TopologyError::from)?)
}

/// Each designed loop's halfedges with the sum `Σ_γ ω = T + τ(γ)` its turning number needs in 3D.
fn loop_sums(
    mesh: &SurfaceMesh,
    view3: &MetricView,
    designed: &[DesignedLoop],
    sector: f64,
) -> Result<Vec<(Vec<HalfedgeId>, f64)>, DesignError> {
    designed
        .iter()
        .map(|d| {
            let a3 = loop_turning(mesh, view3, d.dual_loop.halfedges())?;
            Ok((d.dual_loop.halfedges().to_vec(), d.target as f64 * sector + a3))
        })
        .collect()
}

/// Stage 6a, for the smoothest field: the turning numbers of the loops the user left free (the
/// basis' generators), rounded from the least-energy field with only the user's loops
/// prescribed, so that the final solve is the smoothest among the integer choices near the
/// continuous optimum.
fn choose_turning(
    mesh: &SurfaceMesh,
    view3: &MetricView,
    designed: &mut [DesignedLoop],
    compensator: &mut Compensator<'_>,
    targets3: &VertexData<Option<f64>>,
    weights: &EdgeData<f64>,
    bound: &BoundOptions,
) -> Result<Option<Vec<f64>>, DesignError> {
    if designed.iter().all(|d| d.kind == LoopKind::User) {
        return Ok(None);
    }
    let sector = TAU / f64::from(bound.n);
    let mut user = Vec::new();
    for d in designed.iter().filter(|d| d.kind == LoopKind::User) {
        let a3 = loop_turning(mesh, view3, d.dual_loop.halfedges())?;
        user.push(LoopConstraint { halfedges: d.dual_loop.halfedges(), target: d.target as f64 * sector + a3 });
    }
    let free = compensator.smoothest_with(targets3, &user, &OpenConstraints::default(), weights, bound)?;
    for d in designed.iter_mut().filter(|d| d.kind != LoopKind::User) {
        let sum: f64 = d.dual_loop.halfedges().iter().map(|&h| free.compensation.omega[h]).sum();
        let a3 = loop_turning(mesh, view3, d.dual_loop.halfedges())?;
        d.target = ((sum - a3) / sector).round() as i64;
    }
    Ok(Some(free.weights))
}

/// Designs on `mesh` in one pass. With `stop_at_infeasible`, a bounded re-solve that cannot
/// meet even the tight bound returns the curve that proves it instead of spreading.
pub(crate) fn run_pass(
    mesh: &SurfaceMesh,
    spec: &RosySpec,
    options: &DesignOptions,
    progress: &mut impl FnMut(&DesignEvent<'_>),
    stop_at_infeasible: bool,
) -> Result<Pass, DesignError> {
    let n = spec.n;
    let Validated { view3, targets3, forced } = validate(mesh, spec)?;
    let limit = options.jump_margin * PI / f64::from(n);
    let sector = TAU / f64::from(n);
    let mut timings = Timings::default();

    // 2. The source metric.
    let clock = Instant::now();
    let (metric, source, fallback) = source_metric(mesh, spec, options, progress);
    let view_src = match &metric {
        Some(m) => MetricView::of_metric(mesh, m)?,
        None => view3.clone(),
    };
    timings.metric = clock.elapsed().as_secs_f64();

    // 3. The loops. One vertex system serves every compensation below: the source's and the 3D
    // re-solve's targets have the same unknowns (every interior vertex, and with alignment every
    // boundary vertex with an interior edge), the probes and the first rounds the same unit
    // weights, and each loop is solved for once.
    let clock = Instant::now();
    let align = match spec.align_boundary {
        true => Some(BoundaryAlignment::new(mesh, &view3, n, &spec.singularities, &user_loops(spec))?),
        false => None,
    };
    let mut targets_src = vertex_targets(mesh, &view_src, n, &spec.singularities)?;
    if let Some(a) = &align {
        a.add_targets(&view_src, &mut targets_src);
    }
    let mut compensator = Compensator::new(mesh);
    if let Some(ordering) = metric.as_ref().and_then(|m| m.ordering.as_ref()) {
        // The metric analysed a Laplacian of the same vertices: its ordering seeds the system's.
        compensator.seed_ordering(ordering.clone());
    }
    let (mut designed, turning_src) =
        designed_loops(mesh, spec, &view_src, &view3, &mut compensator, &targets_src, align.as_ref())?;
    timings.basis = clock.elapsed().as_secs_f64();
    let clock = Instant::now();

    // 4. The source's field read in the 3D frames (DESIGN §3.6); the smoothest field needs none.
    let smoothest = options.objective == FieldObjective::Smoothest;
    let source_views = SourceViews { source, view_src: &view_src, view3: &view3, targets_src: &targets_src };
    let mut base3 = if smoothest {
        mesh.halfedge_data(0.0)
    } else {
        source_base(mesh, &source_views, &designed, &turning_src, align.as_ref(), &mut compensator, progress)?
    };

    // 5. What no vertex can carry.
    let mut targets3 = targets3;
    let mut balls = spread_balls(mesh, spec, options, &view3, &mut targets3, progress);

    // 6. The constrained re-solve in 3D, every |ω| under the limit: the smoothest field, or the
    // one closest to the source's.
    let bound = BoundOptions::for_order(n).with_bound(limit).with_max_rounds(options.max_rounds);
    if let Some(a) = &align {
        a.add_targets(&view3, &mut targets3);
    }
    let open3 = align.as_ref().map(|a| a.open_constraints(mesh, &view3)).unwrap_or_default();
    let weights = if smoothest { Some(dirichlet_weights(mesh, view3.lengths())?) } else { None };
    let source_turning: Vec<i64> = designed.iter().map(|d| d.target).collect();
    // The free loops' reweighted weights start the final solve's reweighting: the same targets
    // and energy with the loops rounded, so mostly the same edges need lowering (on the 1M-face
    // torus the final solve's 4 factorizations became none: the start's factor is the last one).
    let mut start = None;
    if let Some(w) = &weights
        && align.is_none()
    {
        start = choose_turning(mesh, &view3, &mut designed, &mut compensator, &targets3, w, &bound)?;
    }
    let mut constraints = loop_sums(mesh, &view3, &designed, sector)?;
    let mut bounded = {
        let c3: Vec<LoopConstraint<'_>> =
            constraints.iter().map(|(h, t)| LoopConstraint { halfedges: h, target: *t }).collect();
        match &weights {
            Some(w) => match &start {
                // A warm start that does not reach the bound is no answer: the reweighting from
                // the objective's own weights then decides (fertility_9k, N = 6, one cone of
                // index −36/6: from the warm start the design was not exact, from the cold one
                // it is).
                Some(c) => match compensator.smoothest_from(&targets3, &c3, &open3, w, c, &bound)? {
                    warm if warm.within_bound => warm,
                    _ => compensator.smoothest_with(&targets3, &c3, &open3, w, &bound)?,
                },
                None => compensator.smoothest_with(&targets3, &c3, &open3, w, &bound)?,
            },
            None => {
                let clamped = base3.map(|&x| x.clamp(-0.8 * limit, 0.8 * limit));
                compensator.bounded_near_with(&targets3, &c3, &open3, &clamped, &bound)?
            }
        }
    };
    if smoothest && bounded.compensation.max_abs >= limit {
        // The least-energy weights could not keep every jump under the margin: the near-source
        // solve (the source's loop targets, ω closest to its field) takes over if it keeps it.
        let chosen: Vec<i64> = designed.iter().map(|d| d.target).collect();
        for (d, &t) in designed.iter_mut().zip(&source_turning) {
            d.target = t;
        }
        base3 = source_base(mesh, &source_views, &designed, &turning_src, align.as_ref(), &mut compensator, progress)?;
        let near_constraints = loop_sums(mesh, &view3, &designed, sector)?;
        let c3: Vec<LoopConstraint<'_>> =
            near_constraints.iter().map(|(h, t)| LoopConstraint { halfedges: h, target: *t }).collect();
        let clamped = base3.map(|&x| x.clamp(-0.8 * limit, 0.8 * limit));
        let near = compensator.bounded_near_with(&targets3, &c3, &open3, &clamped, &bound)?;
        progress(&DesignEvent::NearSourceFallback {
            smoothest_max: bounded.compensation.max_abs,
            near_max: near.compensation.max_abs,
            margin: limit,
        });
        // Only a near-source field within the margin is worth its energy: over the margin both
        // go through the same exact repair below, and the smoothest field keeps its lower energy
        // (on venus_100k's forced vertices: E 53 against 112, the same topology).
        if near.compensation.max_abs < limit {
            bounded = near;
            constraints = near_constraints;
        } else {
            for (d, &t) in designed.iter_mut().zip(&chosen) {
                d.target = t;
            }
            base3 = mesh.halfedge_data(0.0);
        }
    }
    if bounded.rounds > 0 {
        progress(&DesignEvent::Reweighted { rounds: bounded.rounds, max_omega: bounded.compensation.max_abs, n });
    }
    let work = compensator.stats();
    // The factor is the largest thing alive here; nothing below solves again.
    drop(compensator);
    progress(&DesignEvent::SolverWork(work));
    let mut omega = bounded.compensation.omega;
    let mut max_omega = bounded.compensation.max_abs;
    let mut forced = forced;
    let mut beyond_margin = false;
    if max_omega >= limit {
        // The margin could not be kept: before anything is spread, the exact repair under the
        // tight bound, so that only what no ω can carry (a proof) is reported forced.
        let tight = TIGHT * PI / f64::from(n);
        let mut per_edge: Vec<f64> = mesh.edges().map(|e| omega[mesh.edge_halfedge(e)]).collect();
        let caps = vec![tight; mesh.num_edges()];
        let repaired = repair(mesh, &mut per_edge, &caps, &open3.tied_faces);
        // Σ ω over a curve, and how much of it inconsistent boundary integers would have set
        // (crate::align; never positive for consistent ones): such a curve is not for refining.
        let signed = |cut: &[HalfedgeId]| cut.iter().map(|&h| value(mesh, &per_edge, h)).sum::<f64>();
        let excess = |cut: &[HalfedgeId]| align.as_ref().map_or(0.0, |a| a.integer_excess(cut, signed(cut)));
        match repaired {
            Ok(_) => {
                per_halfedge(mesh, &per_edge, &mut omega);
                max_omega = per_edge.iter().fold(0.0f64, |a, w| a.max(w.abs()));
                beyond_margin = true;
                progress(&DesignEvent::BeyondMargin { max_omega });
            }
            Err(RepairFailure::Infeasible(cut)) if stop_at_infeasible && excess(&cut) <= 1e-6 => {
                let flux = signed(&cut).abs();
                return Ok(Pass::Infeasible { capacity: cut.len() as f64 * tight, cut, flux });
            }
            Err(failure) if align.is_some() => {
                if let RepairFailure::Infeasible(cut) = &failure
                    && excess(cut) > 1e-6
                {
                    progress(&DesignEvent::Unrefinable { crossing: cut.len(), flux: signed(cut), excess: excess(cut) });
                }
                // Moving units of index across a curve would turn the boundary faces apart; the
                // field keeps every constraint, and its measured topology and corners (crate::align)
                // make the status not exact.
                progress(&DesignEvent::AlignedOverLimit { max_omega });
            }
            Err(_) => {
                // Some closed dual curve cannot carry what it encloses: units of k are moved
                // across it (crate::clusters).
                let mut assigned = mesh.vertex_data(0i32);
                for &(v, k) in &spec.singularities {
                    assigned[v] = k;
                }
                let prescribed = assigned.clone();
                for ball in &balls {
                    for &(u, ku) in &ball.distribution {
                        assigned[u] = ku;
                    }
                }
                let mut per_edge: Vec<f64> = mesh.edges().map(|e| omega[mesh.edge_halfedge(e)]).collect();
                let mut trial_targets = targets3.clone();
                let mut trial_k = assigned.clone();
                let mut on_loop = vec![false; mesh.num_edges()];
                for (h, _) in &constraints {
                    for &g in h {
                        on_loop[mesh.edge(g).index()] = true;
                    }
                }
                let limits = ResolveLimits { n, bound: tight, max_sets: options.max_forced_sets };
                if let Some(sets) = resolve(mesh, &mut per_edge, &mut trial_targets, &mut trial_k, &on_loop, &limits) {
                    progress(&DesignEvent::GroupForced { sets: sets.len() });
                    per_halfedge(mesh, &per_edge, &mut omega);
                    max_omega = per_edge.iter().fold(0.0f64, |a, w| a.max(w.abs()));
                    merge_clusters(mesh, &mut balls, &prescribed, &trial_k, &sets);
                    for set in &sets {
                        forced.push(group_forced(&view3, &prescribed, set, n));
                    }
                }
            }
        }
    }
    let (mut max_moved, mut sum_moved) = (0.0f64, 0.0);
    for e in mesh.edges() {
        let h = mesh.edge_halfedge(e);
        let d = (omega[h] - base3[h]).abs();
        max_moved = max_moved.max(d);
        sum_moved += d;
    }
    timings.compensation = clock.elapsed().as_secs_f64();

    // 7. The field and its topology in the embedding.
    let clock = Instant::now();
    let rho = view3.connection().compensated(&omega);
    let mut prop = PropagationOptions::default();
    if let Some((face, dir)) = spec.base {
        prop = prop.with_base(face, BaseDirection::Vector(dir));
    }
    for (face, dir) in align.as_ref().map(|a| a.bases(mesh)).unwrap_or_default() {
        prop = prop.with_base(face, BaseDirection::Vector(dir));
    }
    let field = parallel_field(mesh, &rho, n, &prop)?.field;
    let report = if source != MetricSource::Input {
        // Where the output's indices read in the source metric differ from those in the embedding.
        TopologyReport::compared(mesh, &field, &view3, &view_src)?
    } else {
        TopologyReport::new(mesh, &field, &view3)?
    };
    let comparison = report.compare(&spec.singularities);
    let spread = measure_balls(mesh, spec, balls, &report);
    for d in &mut designed {
        d.measured = turning_number(mesh, &field, &view3, d.dual_loop.halfedges()).ok().map(|t| t.t);
    }
    let alignment = align.as_ref().map(|a| a.measure(mesh, &view3, &field));
    timings.field = clock.elapsed().as_secs_f64();
    Ok(Pass::Done(Box::new(Design {
        alignment,
        field,
        report,
        comparison,
        spread,
        loops: designed,
        source,
        fallback,
        metric,
        max_omega,
        beyond_margin,
        omega,
        moved: (max_moved, sum_moved / mesh.num_edges().max(1) as f64),
        rounds: bounded.rounds,
        forced,
        refinement: None,
        timings,
    })))
}

/// What the output has inside each ball.
fn measure_balls(mesh: &SurfaceMesh, spec: &RosySpec, balls: Vec<SpreadBall>, report: &TopologyReport) -> Vec<Spread> {
    let mut in_ball = vec![usize::MAX; mesh.num_vertices()];
    for (i, b) in balls.iter().enumerate() {
        for &(u, _) in &b.distribution {
            in_ball[u.index()] = i;
        }
    }
    let mut spread: Vec<Spread> =
        balls.into_iter().map(|ball| Spread { ball, measured: 0, singular: 0, prescribed: 0 }).collect();
    for s in &report.singularities {
        if let Some(sp) = spread.get_mut(in_ball[s.vertex.index()]) {
            sp.measured += s.k;
            sp.singular += 1;
        }
    }
    for &(v, k) in &spec.singularities {
        if let (Some(sp), true) = (spread.get_mut(in_ball[v.index()]), k != 0) {
            sp.prescribed += 1;
        }
    }
    spread
}
