//! Loop targets of the compensation from a designed field's turning numbers.
//!
//! A user's loop `γ` with turning number `T = 2π t / N` (the spec's N, DESIGN §2) asks the
//! lattice frame of the remesh to turn by `T` along `γ`, relative to the loop. The frame is
//! parallel in the compensated metric, so there `T = Σ δ − τ(γ) = −τ(γ)` (no jumps), with
//! `τ(γ) = Σ red_1(α_{i+1} − α_i − ρ(h_i))` the loop's own turning; and `τ ≡ −hol(γ)` modulo 2π,
//! so the compensation's target rotation is `hol(γ) ≡ T` (mod 2π): the sign is `+`, and the
//! input metric's holonomy enters only through which multiple of 2π is reached.
//!
//! That multiple: the compensation moves each loop's rotation to the representative of its target
//! nearest the start metric's rotation, and `τ` moves with it (the loop's turnings stay small), so
//! the turning number reached is the `T + 2πj` nearest the start metric's own `−τ_s(γ)`. A
//! turning number half a turn (π) or more away from `−τ_s` is therefore refused
//! ([`LoopTurningError::OutOfReach`], with the metric's own value) rather than silently replaced.
//!
//! The user's loops need not be the remesher's basis loops: they are compensated themselves
//! (any closed dual loops work), and the basis is completed by the remesher's handle loops that
//! are independent of them in homology (nearest multiple), found by their intersection numbers
//! with the primal cycles of the tree-cotree basis (Poincaré duality: the 2g numbers determine a
//! loop's class). A loop dependent on the ones before it is refused
//! ([`LoopTurningError::Dependent`]): its turning is fixed by theirs and the cones'.

use crate::compensation::LoopTargets;
use metrosy_holonomy::{Connection, DualLoop, GeneratorKind, HomologyBasis, holonomy};
use metrosy_mesh::intrinsic::triangle_angles;
use metrosy_mesh::{EdgeData, EdgeId, FaceId, HalfedgeId, HalfedgeMesh};
use std::collections::HashMap;
use std::f64::consts::{PI, TAU};
use thiserror::Error;

/// A loop of the input mesh and the turning number the remesh's lattice frame must have along it.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopTurning {
    /// The loop (a dual loop of the input mesh).
    pub dual_loop: DualLoop,
    /// The turning number in units of `2π / n`.
    pub turning: i64,
    /// The unit's N (the spec's symmetry order; a multiple of the lattice's order is not needed,
    /// only that `2π turning / n` be a lattice rotation).
    pub n: u32,
}

/// Why loop turning numbers cannot be given to the remesh.
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum LoopTurningError {
    /// Loops given on a surface of genus 0 (no handle loops: every loop's turning follows from the
    /// cones).
    #[error(
        "{count} loop turning numbers given for a surface of genus 0: it has no handle loops, every loop's turning follows from the cones"
    )]
    GenusZero {
        /// Loops given.
        count: usize,
    },
    /// More loops than independent handle loops.
    #[error("{given} loop turning numbers given, but genus {genus} has only {max} independent loops")]
    TooMany {
        /// Loops given.
        given: usize,
        /// The genus.
        genus: usize,
        /// `2g`.
        max: usize,
    },
    /// A loop of another mesh.
    #[error("loop {index}: made for a mesh with {got} halfedges, the input has {expected}")]
    OtherMesh {
        /// The loop's index.
        index: usize,
        /// Its mesh's halfedges.
        got: usize,
        /// The input's.
        expected: usize,
    },
    /// A turning number the lattice's rotations cannot hold.
    #[error(
        "loop {index}: turning {turning} (units of 2π/{n}) is not a multiple of 2π/{order}, the lattice's rotations"
    )]
    NotInLattice {
        /// The loop's index.
        index: usize,
        /// The turning number given.
        turning: i64,
        /// Its unit's N.
        n: u32,
        /// The lattice's order.
        order: u32,
    },
    /// Without cones a flat metric has no rotation: every loop turns by a multiple of 2π.
    #[error(
        "loop {index}: turning {turning} (units of 2π/{n}) is not a multiple of 2π; without cones the lattice frame comes back unturned"
    )]
    NoCones {
        /// The loop's index.
        index: usize,
        /// The turning number given.
        turning: i64,
        /// Its unit's N.
        n: u32,
    },
    /// A loop homologous to a combination of the loops before it (or to zero).
    #[error(
        "loop {index}: homologous to a combination of the loops before it (or bounding a region); its turning is fixed by theirs and the cones'"
    )]
    Dependent {
        /// The loop's index.
        index: usize,
    },
    /// A turning number half a turn or more from the start metric's own.
    #[error(
        "loop {index}: turning {turning} (units of 2π/{n}) is half a turn or more from the metric's own {natural:.3}; the compensation reaches the turning numbers within less than half a turn of it"
    )]
    OutOfReach {
        /// The loop's index.
        index: usize,
        /// The turning number given.
        turning: i64,
        /// Its unit's N.
        n: u32,
        /// `−τ_s(γ)` of the start metric, in the same units.
        natural: f64,
    },
    /// The start metric has a face that is not a triangle (lengths break the triangle inequality).
    #[error("{face}: the start metric's lengths are not a triangle")]
    Triangle {
        /// The face.
        face: FaceId,
    },
}

/// The compensation's loops and targets, and for each given loop the start metric's own turning.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct LoopPlan {
    /// The given loops first (in their order), then the completing handle loops.
    pub loops: Vec<DualLoop>,
    /// Their targets.
    pub targets: LoopTargets,
    /// `(prescribed, natural)` per given loop, in units of `2π / order`.
    pub turning: Vec<(i64, f64)>,
}

/// The loops and targets of the compensation for `given` (empty: the basis's handles, nearest
/// multiples), in the start metric `lengths` whose tree-cotree basis is `basis`.
pub(crate) fn plan(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    basis: &HomologyBasis,
    given: &[LoopTurning],
    order: u32,
    has_cones: bool,
) -> Result<LoopPlan, LoopTurningError> {
    let handles: Vec<_> = basis.handles().collect();
    if given.is_empty() {
        let loops = handles.iter().map(|g| g.dual_loop.clone()).collect();
        return Ok(LoopPlan { loops, targets: LoopTargets::Nearest, turning: Vec::new() });
    }
    let max = handles.len();
    if max == 0 {
        return Err(LoopTurningError::GenusZero { count: given.len() });
    }
    if given.len() > max {
        return Err(LoopTurningError::TooMany { given: given.len(), genus: max / 2, max });
    }
    let order = order.max(1);
    let mut units = Vec::with_capacity(given.len());
    for (index, g) in given.iter().enumerate() {
        if g.dual_loop.mesh_halfedges() != mesh.num_halfedges() {
            return Err(LoopTurningError::OtherMesh {
                index,
                got: g.dual_loop.mesh_halfedges(),
                expected: mesh.num_halfedges(),
            });
        }
        // 2π t / n = 2π u / order  ⇔  u = t · order / n, which must be whole.
        let scaled = i128::from(g.turning) * i128::from(order);
        let n = i128::from(g.n);
        if n == 0 || scaled % n != 0 {
            return Err(LoopTurningError::NotInLattice { index, turning: g.turning, n: g.n, order });
        }
        let u = scaled / n;
        if !has_cones && u % i128::from(order) != 0 {
            return Err(LoopTurningError::NoCones { index, turning: g.turning, n: g.n });
        }
        units.push(u as f64);
    }

    // Homology classes by intersection numbers with the basis's primal cycles.
    let cycles = primal_cycles(mesh, basis);
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (index, g) in given.iter().enumerate() {
        if !add_independent(&mut rows, intersections(mesh, &cycles, &g.dual_loop)) {
            return Err(LoopTurningError::Dependent { index });
        }
    }
    let mut completing = Vec::new();
    for h in &handles {
        if rows.len() == max {
            break;
        }
        if add_independent(&mut rows, intersections(mesh, &cycles, &h.dual_loop)) {
            completing.push(h.dual_loop.clone());
        }
    }

    let rho = Connection::from_lengths(mesh, lengths).map_err(|e| match e {
        metrosy_mesh::GeometryError::Triangle(t) => LoopTurningError::Triangle { face: t.face },
        _ => LoopTurningError::Triangle { face: FaceId(0) },
    })?;
    let step = TAU / f64::from(order);
    let mut targets = Vec::with_capacity(max);
    let mut turning = Vec::with_capacity(given.len());
    for (index, (g, &u)) in given.iter().zip(&units).enumerate() {
        let tau = own_turning(mesh, lengths, &rho, g.dual_loop.halfedges())?;
        let natural = -tau / step;
        // Reached: the T + 2πj nearest −τ_s (module docs); j = 0 only within half a turn.
        if (u - natural).abs() * step >= PI - 1e-9 {
            return Err(LoopTurningError::OutOfReach {
                index,
                turning: g.turning,
                n: g.n,
                natural: natural * f64::from(g.n) / f64::from(order),
            });
        }
        targets.push(u * step);
        turning.push((u as i64, natural));
    }
    for l in &completing {
        let hol = holonomy(&rho, l).unwrap_or(0.0);
        targets.push(step * (hol / step).round());
    }
    let loops = given.iter().map(|g| g.dual_loop.clone()).chain(completing).collect();
    Ok(LoopPlan { loops, targets: LoopTargets::Given(targets), turning })
}

/// `τ(γ) = Σ red_1(α_{i+1} − α_i − ρ(h_i))` in the metric `lengths` (DESIGN §2), each face laid
/// out in its frame (first halfedge along +x, counter-clockwise).
fn own_turning(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    rho: &Connection,
    hs: &[HalfedgeId],
) -> Result<f64, LoopTurningError> {
    let m = hs.len();
    let midpoint = |h: HalfedgeId| -> Result<[f64; 2], LoopTurningError> {
        let f = mesh.face(h).ok_or(LoopTurningError::Triangle { face: FaceId(0) })?;
        let sides: Vec<HalfedgeId> = mesh.face_halfedges(f).into_iter().collect();
        let l: Vec<f64> = sides.iter().map(|&s| lengths[mesh.edge(s)]).collect();
        if l.len() != 3 {
            return Err(LoopTurningError::Triangle { face: f });
        }
        // Opposite angles; the corner at tail(h0) is opposite side h1.
        let a = triangle_angles(l[0], l[1], l[2]).ok_or(LoopTurningError::Triangle { face: f })?;
        let p = [[0.0, 0.0], [l[0], 0.0], [l[2] * a[1].cos(), l[2] * a[1].sin()]];
        let i = sides.iter().position(|&s| s == h).unwrap_or(0);
        let (t, s) = (p[i], p[(i + 1) % 3]);
        Ok([(t[0] + s[0]) / 2.0, (t[1] + s[1]) / 2.0])
    };
    let mut alpha = Vec::with_capacity(m);
    for i in 0..m {
        let enter = mesh.twin(hs[(i + m - 1) % m]);
        let (a, b) = (midpoint(enter)?, midpoint(hs[i])?);
        alpha.push((b[1] - a[1]).atan2(b[0] - a[0]));
    }
    Ok((0..m).map(|i| reduce(alpha[(i + 1) % m] - alpha[i] - rho.angle(hs[i]))).sum())
}

/// The representative of `x` modulo 2π in (−π, π].
fn reduce(x: f64) -> f64 {
    let r = x - TAU * (x / TAU).round();
    if r <= -PI { r + TAU } else { r }
}

/// Each handle's primal cycle (its leftover edge closed through the primal tree), as signed
/// edges: +1 where it runs along the edge's own halfedge.
fn primal_cycles(mesh: &HalfedgeMesh, basis: &HomologyBasis) -> Vec<HashMap<EdgeId, i64>> {
    let cut = basis.cut_graph();
    let leftover: Vec<EdgeId> = basis
        .handles()
        .filter_map(|g| match g.kind {
            GeneratorKind::Handle { edge } => Some(edge),
            _ => None,
        })
        .collect();
    let mut in_tree = mesh.edge_data(false);
    for e in mesh.edges() {
        in_tree[e] = cut.is_cut(e);
    }
    for &e in &leftover {
        in_tree[e] = false;
    }
    // Breadth-first from the first referenced vertex: parent halfedge (parent → child), depth.
    let nv = mesh.num_vertices();
    let mut parent: Vec<Option<HalfedgeId>> = vec![None; nv];
    let mut depth = vec![usize::MAX; nv];
    if let Some(root) = mesh.vertices().find(|&v| mesh.is_referenced(v)) {
        depth[root.index()] = 0;
        let mut queue = std::collections::VecDeque::from([root]);
        while let Some(v) = queue.pop_front() {
            for h in mesh.outgoing(v) {
                let w = mesh.head(h);
                if in_tree[mesh.edge(h)] && depth[w.index()] == usize::MAX {
                    depth[w.index()] = depth[v.index()] + 1;
                    parent[w.index()] = Some(h);
                    queue.push_back(w);
                }
            }
        }
    }
    leftover
        .iter()
        .map(|&e| {
            let g = mesh.edge_halfedge(e);
            let mut cycle = HashMap::new();
            let mut add = |h: HalfedgeId| {
                let e = mesh.edge(h);
                *cycle.entry(e).or_insert(0) += if mesh.edge_halfedge(e) == h { 1 } else { -1 };
            };
            add(g);
            // From head(g) up to the common ancestor, then down to tail(g).
            let (mut a, mut b) = (mesh.head(g), mesh.tail(g));
            let mut down = Vec::new();
            while a != b {
                let (da, db) = (depth[a.index()], depth[b.index()]);
                if da == usize::MAX || db == usize::MAX {
                    break; // not spanning: a broken basis; the cycle stays open (no panic)
                }
                if da >= db {
                    let Some(p) = parent[a.index()] else { break };
                    add(mesh.twin(p));
                    a = mesh.tail(p);
                } else {
                    let Some(p) = parent[b.index()] else { break };
                    down.push(p);
                    b = mesh.tail(p);
                }
            }
            for p in down.into_iter().rev() {
                add(p);
            }
            cycle
        })
        .collect()
}

/// The algebraic intersection numbers of `l` with each primal cycle.
fn intersections(mesh: &HalfedgeMesh, cycles: &[HashMap<EdgeId, i64>], l: &DualLoop) -> Vec<f64> {
    cycles
        .iter()
        .map(|c| {
            l.halfedges()
                .iter()
                .map(|&h| {
                    let e = mesh.edge(h);
                    let s = if mesh.edge_halfedge(e) == h { 1 } else { -1 };
                    c.get(&e).map_or(0, |&x| x * s)
                })
                .sum::<i64>() as f64
        })
        .collect()
}

/// Adds `v` to the echelon rows if it is independent of them (small integers: a tolerance of
/// 1e-6 separates zero from the rationals elimination makes).
fn add_independent(rows: &mut Vec<Vec<f64>>, mut v: Vec<f64>) -> bool {
    for r in rows.iter() {
        let Some(p) = r.iter().position(|x| x.abs() > 1e-6) else { continue };
        let f = v[p] / r[p];
        if f != 0.0 {
            v.iter_mut().zip(r).for_each(|(a, b)| *a -= f * b);
        }
    }
    if v.iter().all(|x| x.abs() <= 1e-6) {
        return false;
    }
    rows.push(v);
    true
}
