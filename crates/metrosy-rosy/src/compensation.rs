//! Rotation compensation (DESIGN §3.4): the least-norm 1-form ω with prescribed sums around
//! vertices and along dual loops, so that the parallel field of `ρ + ω` has the prescribed
//! indices and turning numbers.
//!
//! ω lives on edges (antisymmetric on halfedges). Minimising `Σ_e ω_e²` subject to
//! `A ω = b` gives `ω = Aᵀ λ`. The vertex rows of A are `d₀ᵀ` (the halfedges into v), so
//! their part is a vertex potential u, `ω₀ = d₀ u` with `L u = b` (graph Laplacian of the
//! constrained vertices: one sparse factorization). The loop rows are then met in the
//! complement that keeps the vertex sums: `z_j = ℓ_j − d₀ L⁻¹ d₀ᵀ ℓ_j` (one solve per loop with
//! the same factorization) and a small dense `G μ = c − ℓ·ω₀`, `G_ij = ℓ_i · z_j`.

use crate::metric_view::MetricView;
use crate::solver::SpdSolver;
use crate::topology::{TopologyError, check_loop, loop_turning};
use metrosy_mesh::{EdgeId, HalfedgeData, HalfedgeId, HalfedgeMesh, VertexData, VertexId};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::{PI, TAU};

/// A compensation problem that cannot be solved as posed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CompensationError {
    /// N = 0.
    #[error("symmetry order N = 0")]
    ZeroOrder,
    /// A singular vertex is not a vertex of the mesh.
    #[error("singularity at vertex {vertex} out of range (mesh has {vertices} vertices)")]
    VertexOutOfRange {
        /// The vertex.
        vertex: u32,
        /// Vertices of the mesh.
        vertices: usize,
    },
    /// A singularity (or a vertex target) sits on the boundary or at an unreferenced vertex.
    #[error("{vertex} is not an interior vertex; it cannot carry a singularity")]
    NotInterior {
        /// The vertex.
        vertex: VertexId,
    },
    /// A vertex is listed twice.
    #[error("{vertex} is listed twice")]
    Duplicate {
        /// The vertex.
        vertex: VertexId,
    },
    /// The vertex targets do not fit the mesh.
    #[error("{got} vertex targets for a mesh with {expected} vertices")]
    TargetCount {
        /// Targets given.
        got: usize,
        /// Vertices of the mesh.
        expected: usize,
    },
    /// A target is not finite.
    #[error("{vertex}: target {value} is not finite")]
    NonFinite {
        /// The vertex.
        vertex: VertexId,
        /// The value.
        value: f64,
    },
    /// A closed component's vertex targets do not sum to 0 (the spec breaks Poincaré–Hopf).
    #[error("component {component}: vertex targets sum to {sum}, not 0 (Poincaré–Hopf fails)")]
    Unbalanced {
        /// Component index.
        component: usize,
        /// The sum.
        sum: f64,
    },
    /// A loop is not a closed dual loop, or the metric does not fit.
    #[error("loop {index}: {source}")]
    Loop {
        /// Which loop.
        index: usize,
        /// What is wrong.
        source: TopologyError,
    },
    /// A loop target is not finite.
    #[error("loop {index}: target {value} is not finite")]
    NonFiniteLoop {
        /// Which loop.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The loops are not independent of each other and of the vertex constraints (e.g. a loop
    /// around a constrained vertex, or two homologous loops).
    #[error("the loop constraints are dependent")]
    DependentLoops,
    /// The vertex system could not be factored.
    #[error("the vertex Laplacian is not positive definite")]
    Factorization,
}

/// A dual loop and the sum `Σ_γ ω` it must get.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopConstraint<'a> {
    /// The closed dual loop.
    pub halfedges: &'a [HalfedgeId],
    /// The required `Σ_γ ω`.
    pub target: f64,
}

/// The least-norm compensation 1-form and how well it meets its constraints.
#[derive(Clone, Debug, PartialEq)]
pub struct Compensation {
    /// ω per halfedge, antisymmetric, 0 on boundary edges.
    pub omega: HalfedgeData<f64>,
    /// `max_e |ω_e|`.
    pub max_abs: f64,
    /// The edge where it is reached (`None` without edges).
    pub max_edge: Option<EdgeId>,
    /// Largest violation of a vertex or loop constraint.
    pub residual: f64,
}

impl Compensation {
    /// Whether every `|ω_e| < π/N`, so that principal matching reads the compensated parallel
    /// field's jumps as ω itself (DESIGN §3.4).
    pub fn fits(&self, n: u32) -> bool {
        self.max_abs < PI / n.max(1) as f64
    }
}

/// Vertex targets `Σ ω = 2π k(v)/N − K(v)` at every interior vertex (k = 0 but at the listed
/// singularities), for the defects of `metric`; `None` at boundary and unreferenced vertices.
pub fn vertex_targets(
    mesh: &HalfedgeMesh,
    metric: &MetricView,
    n: u32,
    singularities: &[(VertexId, i32)],
) -> Result<VertexData<Option<f64>>, CompensationError> {
    if n == 0 {
        return Err(CompensationError::ZeroOrder);
    }
    if metric.defects().len() != mesh.num_vertices() {
        return Err(CompensationError::TargetCount { got: metric.defects().len(), expected: mesh.num_vertices() });
    }
    let mut k = mesh.vertex_data(None::<i32>);
    for &(v, kv) in singularities {
        if v.index() >= mesh.num_vertices() {
            return Err(CompensationError::VertexOutOfRange { vertex: v.0, vertices: mesh.num_vertices() });
        }
        if !mesh.is_interior_vertex(v) {
            return Err(CompensationError::NotInterior { vertex: v });
        }
        if k[v].replace(kv).is_some() {
            return Err(CompensationError::Duplicate { vertex: v });
        }
    }
    Ok(mesh
        .vertices()
        .map(|v| mesh.is_interior_vertex(v).then(|| TAU * k[v].unwrap_or(0) as f64 / n as f64 - metric.defects()[v]))
        .collect())
}

/// The target `Σ_γ ω = T + τ(γ)` for turning number `T = 2π t/N` along `halfedges`
/// (DESIGN §3.4), with τ the loop's own turning in `metric`.
pub fn loop_target(
    mesh: &HalfedgeMesh,
    metric: &MetricView,
    halfedges: &[HalfedgeId],
    n: u32,
    t: i64,
) -> Result<f64, TopologyError> {
    Ok(TAU * t as f64 / n.max(1) as f64 + loop_turning(mesh, metric, halfedges)?)
}

/// The turning number `t` (T = 2πt/N) along `halfedges` that needs the least `|Σ_γ ω|`.
pub fn least_turning(
    mesh: &HalfedgeMesh,
    metric: &MetricView,
    halfedges: &[HalfedgeId],
    n: u32,
) -> Result<i64, TopologyError> {
    let tau = loop_turning(mesh, metric, halfedges)?;
    Ok((-tau * n.max(1) as f64 / TAU).round() as i64)
}

/// The least-norm ω with `Σ_{h into v} ω(h) = targets[v]` at every vertex with a target and
/// `Σ_γ ω = target` along every loop.
pub fn compensation(
    mesh: &HalfedgeMesh,
    targets: &VertexData<Option<f64>>,
    loops: &[LoopConstraint<'_>],
) -> Result<Compensation, CompensationError> {
    if targets.len() != mesh.num_vertices() {
        return Err(CompensationError::TargetCount { got: targets.len(), expected: mesh.num_vertices() });
    }
    for (v, t) in targets.iter() {
        if let Some(t) = *t {
            if !mesh.is_interior_vertex(v) {
                return Err(CompensationError::NotInterior { vertex: v });
            }
            if !t.is_finite() {
                return Err(CompensationError::NonFinite { vertex: v, value: t });
            }
        }
    }
    for (index, l) in loops.iter().enumerate() {
        check_loop(mesh, l.halfedges).map_err(|source| CompensationError::Loop { index, source })?;
        if !l.target.is_finite() {
            return Err(CompensationError::NonFiniteLoop { index, value: l.target });
        }
    }
    let system = VertexSystem::new(mesh, targets)?;
    let b: Vec<f64> = system.unknowns.iter().map(|&v| targets[v].unwrap_or(0.0)).collect();
    let mut omega = system.gradient(mesh, &system.solve(&b));
    if !loops.is_empty() {
        let ells: Vec<Vec<(usize, f64)>> = loops.iter().map(|l| incidence(mesh, l.halfedges)).collect();
        let zs: Vec<Vec<f64>> = ells.iter().map(|ell| system.project(mesh, ell)).collect();
        let m = loops.len();
        let g = DMatrix::from_fn(m, m, |i, j| dot(&ells[i], &zs[j]));
        let g = 0.5 * (&g + g.transpose());
        let c = DVector::from_fn(m, |i, _| loops[i].target - dot(&ells[i], &omega));
        let scale = g.diagonal().amax().max(1.0);
        let chol = nalgebra::Cholesky::new(g.clone()).ok_or(CompensationError::DependentLoops)?;
        if chol.l().diagonal().iter().any(|d| d * d < 1e-10 * scale) {
            return Err(CompensationError::DependentLoops);
        }
        let mu = chol.solve(&c);
        for (j, z) in zs.iter().enumerate() {
            for (o, zi) in omega.iter_mut().zip(z) {
                *o += mu[j] * zi;
            }
        }
    }
    // Per halfedge, and the residuals of every constraint.
    let mut per_halfedge = mesh.halfedge_data(0.0);
    let (mut max_abs, mut max_edge) = (0.0f64, None);
    for e in mesh.edges() {
        let h = mesh.edge_halfedge(e);
        let w = if mesh.is_boundary_edge(e) { 0.0 } else { omega[e.index()] };
        per_halfedge[h] = w;
        per_halfedge[mesh.twin(h)] = -w;
        if w.abs() > max_abs || max_edge.is_none() {
            max_abs = w.abs();
            max_edge = Some(e);
        }
    }
    let mut residual = 0.0f64;
    for (v, t) in targets.iter() {
        if let Some(t) = t {
            let s: f64 = mesh.incoming(v).map(|h| per_halfedge[h]).sum();
            residual = residual.max((s - t).abs());
        }
    }
    for l in loops {
        let s: f64 = l.halfedges.iter().map(|&h| per_halfedge[h]).sum();
        residual = residual.max((s - l.target).abs());
    }
    Ok(Compensation { omega: per_halfedge, max_abs, max_edge, residual })
}

/// `Σ_γ ω = ℓ · ω` per edge (signed by the edge's canonical halfedge), as sparse entries.
fn incidence(mesh: &HalfedgeMesh, halfedges: &[HalfedgeId]) -> Vec<(usize, f64)> {
    halfedges
        .iter()
        .map(|&h| {
            let e = mesh.edge(h);
            (e.index(), if mesh.edge_halfedge(e) == h { 1.0 } else { -1.0 })
        })
        .collect()
}

fn dot(sparse: &[(usize, f64)], dense: &[f64]) -> f64 {
    sparse.iter().map(|&(i, s)| s * dense[i]).sum()
}

/// The graph Laplacian of the constrained vertices (minus one pin per fully constrained
/// component), factored.
struct VertexSystem {
    /// Vertex of every unknown.
    unknowns: Vec<VertexId>,
    /// Unknown of every vertex.
    slot: Vec<Option<usize>>,
    /// `None` when nothing is unknown.
    solver: Option<SpdSolver>,
}

impl VertexSystem {
    fn new(mesh: &HalfedgeMesh, targets: &VertexData<Option<f64>>) -> Result<Self, CompensationError> {
        let comps = mesh.components();
        let nc = comps.components.len();
        let (mut free, mut sum, mut pin) = (vec![false; nc], vec![0.0; nc], vec![None; nc]);
        let mut scale = vec![0.0f64; nc];
        for v in mesh.vertices() {
            let Some(f) = mesh.vertex_faces(v).next() else { continue };
            let c = comps.face_component[f] as usize;
            match targets[v] {
                None => free[c] = true,
                Some(t) => {
                    sum[c] += t;
                    scale[c] += t.abs();
                    pin[c].get_or_insert(v);
                }
            }
        }
        let mut pinned = vec![false; mesh.num_vertices()];
        for c in 0..nc {
            if !free[c] {
                if sum[c].abs() > 1e-8 * (1.0 + scale[c]) {
                    return Err(CompensationError::Unbalanced { component: c, sum: sum[c] });
                }
                if let Some(p) = pin[c] {
                    pinned[p.index()] = true;
                }
            }
        }
        let mut slot = vec![None; mesh.num_vertices()];
        let mut unknowns = Vec::new();
        for (v, t) in targets.iter() {
            if t.is_some() && !pinned[v.index()] {
                slot[v.index()] = Some(unknowns.len());
                unknowns.push(v);
            }
        }
        let mut triplets = Vec::with_capacity(4 * mesh.num_edges());
        for e in mesh.edges() {
            let [a, b] = mesh.edge_vertices(e).map(|v| slot[v.index()]);
            for (x, y) in [(a, b), (b, a)] {
                if let Some(x) = x {
                    triplets.push((x, x, 1.0));
                    if let Some(y) = y {
                        triplets.push((x, y, -1.0));
                    }
                }
            }
        }
        let solver = if unknowns.is_empty() {
            None
        } else {
            Some(SpdSolver::factor(unknowns.len(), &triplets).ok_or(CompensationError::Factorization)?)
        };
        Ok(Self { unknowns, slot, solver })
    }

    fn solve(&self, b: &[f64]) -> Vec<f64> {
        self.solver.as_ref().map_or_else(Vec::new, |s| s.solve(b))
    }

    /// `ω_e = u(head) − u(tail)` on canonical halfedges, u = 0 off the unknowns.
    fn gradient(&self, mesh: &HalfedgeMesh, u: &[f64]) -> Vec<f64> {
        let at = |v: VertexId| self.slot[v.index()].map_or(0.0, |i| u[i]);
        mesh.edges()
            .map(|e| {
                let h = mesh.edge_halfedge(e);
                at(mesh.head(h)) - at(mesh.tail(h))
            })
            .collect()
    }

    /// `ℓ − d₀ L⁻¹ d₀ᵀ ℓ`: the part of the loop's incidence that changes no vertex sum.
    fn project(&self, mesh: &HalfedgeMesh, ell: &[(usize, f64)]) -> Vec<f64> {
        let mut rhs = vec![0.0; self.unknowns.len()];
        for &(e, s) in ell {
            let h = mesh.edge_halfedge(EdgeId::new(e));
            // The canonical halfedge points into its head and out of its tail.
            if let Some(i) = self.slot[mesh.head(h).index()] {
                rhs[i] += s;
            }
            if let Some(i) = self.slot[mesh.tail(h).index()] {
                rhs[i] -= s;
            }
        }
        let w = self.solve(&rhs);
        let mut z: Vec<f64> = self.gradient(mesh, &w).iter().map(|g| -g).collect();
        for &(e, s) in ell {
            z[e] += s;
        }
        z
    }
}
