//! The validated constraints of a compensation, the vertex system it solves and the Gram matrix
//! of its loops.

use super::{Compensation, CompensationError, LoopConstraint, OpenConstraints, has_interior_edge, unit_weights};
use crate::index::check_loop;
use metrosy_mesh::{EdgeData, EdgeId, FaceId, HalfedgeData, HalfedgeId, HalfedgeMesh, VertexData, VertexId};
use metrosy_sparse::SpdSolver;
use nalgebra::DMatrix;

/// Validated constraints.
pub(super) struct Problem<'a> {
    pub(super) mesh: &'a HalfedgeMesh,
    pub(super) targets: &'a VertexData<Option<f64>>,
    /// Sparse incidence of every loop, then of every open path.
    pub(super) ells: Vec<Vec<(usize, f64)>>,
    /// Their required sums.
    pub(super) ell_targets: Vec<f64>,
    /// Faces the repair keeps at one potential.
    pub(super) tied: Vec<FaceId>,
    /// The form ω is sought closest to, per edge (on canonical halfedges); zero by default.
    pub(super) base: Vec<f64>,
    /// Per edge `1/w_e` of the energy `Σ w_e (ω_e − base_e)²` minimized (0 on boundary edges);
    /// unit weights when `None`.
    pub(super) inverse_weights: Option<Vec<f64>>,
}

impl<'a> Problem<'a> {
    pub(super) fn new(
        mesh: &'a HalfedgeMesh,
        targets: &'a VertexData<Option<f64>>,
        loops: &'a [LoopConstraint<'a>],
    ) -> Result<Self, CompensationError> {
        if targets.len() != mesh.num_vertices() {
            return Err(CompensationError::TargetCount { got: targets.len(), expected: mesh.num_vertices() });
        }
        for (v, t) in targets.iter() {
            if let Some(t) = *t {
                // A boundary vertex's target is the sum over its fan (boundary alignment).
                if !mesh.is_referenced(v) || !has_interior_edge(mesh, v) {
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
        let ells = loops.iter().map(|l| incidence(mesh, l.halfedges)).collect();
        let ell_targets = loops.iter().map(|l| l.target).collect();
        Ok(Self {
            mesh,
            targets,
            ells,
            ell_targets,
            tied: Vec::new(),
            base: vec![0.0; mesh.num_edges()],
            inverse_weights: None,
        })
    }

    /// Adds open paths (after the loops) and tied faces.
    pub(super) fn with_open(mut self, open: &OpenConstraints<'_>) -> Result<Self, CompensationError> {
        let mesh = self.mesh;
        for (index, p) in open.paths.iter().enumerate() {
            for (position, &h) in p.halfedges.iter().enumerate() {
                let interior =
                    h.index() < mesh.num_halfedges() && mesh.face(h).is_some() && mesh.opposite_face(h).is_some();
                let continues = position == 0 || mesh.opposite_face(p.halfedges[position - 1]) == mesh.face(h);
                if !interior || !continues {
                    return Err(CompensationError::Path { index, position, halfedge: h });
                }
            }
            if !p.target.is_finite() {
                return Err(CompensationError::NonFiniteLoop { index: self.ells.len(), value: p.target });
            }
            self.ells.push(incidence(mesh, p.halfedges));
            self.ell_targets.push(p.target);
        }
        if let Some(&f) = open.tied_faces.iter().find(|f| f.index() >= mesh.num_faces()) {
            return Err(CompensationError::TiedFace { face: f, faces: mesh.num_faces() });
        }
        self.tied = open.tied_faces.clone();
        Ok(self)
    }

    /// Seeks ω closest to `base` (antisymmetric per halfedge) instead of closest to 0.
    pub(super) fn with_base(mut self, base: &HalfedgeData<f64>) -> Result<Self, CompensationError> {
        if base.len() != self.mesh.num_halfedges() {
            return Err(CompensationError::TargetCount { got: base.len(), expected: self.mesh.num_halfedges() });
        }
        self.base = self
            .mesh
            .edges()
            .map(|e| if self.mesh.is_boundary_edge(e) { 0.0 } else { base[self.mesh.edge_halfedge(e)] })
            .collect();
        if let Some(e) = self.base.iter().position(|x| !x.is_finite()) {
            return Err(CompensationError::NonFiniteBase { edge: EdgeId::new(e), value: self.base[e] });
        }
        Ok(self)
    }

    /// Minimizes `Σ w_e (ω_e − base_e)²` instead of the unweighted sum (`weights`: one positive
    /// finite value per interior edge; boundary edges' are ignored).
    pub(super) fn with_weights(mut self, weights: &EdgeData<f64>) -> Result<Self, CompensationError> {
        let mesh = self.mesh;
        if weights.len() != mesh.num_edges() {
            return Err(CompensationError::TargetCount { got: weights.len(), expected: mesh.num_edges() });
        }
        let mut inverse = vec![0.0; mesh.num_edges()];
        for e in mesh.edges().filter(|&e| !mesh.is_boundary_edge(e)) {
            let w = weights[e];
            if !(w.is_finite() && w > 0.0) {
                return Err(CompensationError::BadWeight { edge: e, value: w });
            }
            inverse[e.index()] = 1.0 / w;
        }
        self.inverse_weights = Some(inverse);
        Ok(self)
    }

    /// The solver's weights `c_e` (the inverse of the energy's) the first solve takes.
    pub(super) fn initial_weights(&self) -> Vec<f64> {
        self.inverse_weights.clone().unwrap_or_else(|| unit_weights(self.mesh))
    }

    /// Per halfedge, with its largest value and the residuals of every constraint.
    pub(super) fn finish(&self, omega: &[f64]) -> Compensation {
        let mesh = self.mesh;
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
        for (v, t) in self.targets.iter() {
            if let Some(t) = t {
                let s: f64 = mesh.incoming(v).map(|h| per_halfedge[h]).sum();
                residual = residual.max((s - t).abs());
            }
        }
        for (ell, t) in self.ells.iter().zip(&self.ell_targets) {
            let s: f64 = ell.iter().map(|&(e, sign)| sign * per_halfedge[mesh.edge_halfedge(EdgeId::new(e))]).sum();
            residual = residual.max((s - t).abs());
        }
        Compensation { omega: per_halfedge, max_abs, max_edge, residual }
    }
}

/// A loop's `(edge, ±1)` entries: `Σ_γ ω = ℓ · ω`.
pub(super) type Incidence = Vec<(usize, f64)>;

/// `Σ_γ ω = ℓ · ω` per edge (signed by the edge's canonical halfedge), as sparse entries.
pub(super) fn incidence(mesh: &HalfedgeMesh, halfedges: &[HalfedgeId]) -> Vec<(usize, f64)> {
    halfedges
        .iter()
        .map(|&h| {
            let e = mesh.edge(h);
            (e.index(), if mesh.edge_halfedge(e) == h { 1.0 } else { -1.0 })
        })
        .collect()
}

pub(super) fn dot(sparse: &[(usize, f64)], dense: &[f64]) -> f64 {
    sparse.iter().map(|&(i, s)| s * dense[i]).sum()
}

/// The Gram matrix `G_ij = ℓ_i · z_j` of the loops' parts that change no vertex sum,
/// `z_j = C (ℓ_j − d₀ w_j)`, Cholesky-factored; an error when the loops are dependent.
pub(super) fn gram(
    mesh: &HalfedgeMesh,
    ells: &[Vec<(usize, f64)>],
    ws: &[&Vec<f64>],
    c: &[f64],
    system: &VertexSystem,
) -> Result<nalgebra::Cholesky<f64, nalgebra::Dyn>, CompensationError> {
    let m = ells.len();
    // ℓ_i · C ℓ_j through a scatter of ℓ_j (loops are short; no vector of edge size per loop).
    let mut scatter: std::collections::HashMap<usize, f64> = std::collections::HashMap::new();
    let mut g = DMatrix::<f64>::zeros(m, m);
    for j in 0..m {
        scatter.clear();
        for &(e, s) in &ells[j] {
            *scatter.entry(e).or_insert(0.0) += s;
        }
        for i in 0..m {
            g[(i, j)] = ells[i]
                .iter()
                .map(|&(e, s)| {
                    let ell_j = scatter.get(&e).copied().unwrap_or(0.0);
                    s * c[e] * (ell_j - system.edge_gradient(mesh, e, ws[j]))
                })
                .sum();
        }
    }
    let g = 0.5 * (&g + g.transpose());
    let scale = g.diagonal().amax().max(f64::MIN_POSITIVE);
    let chol = nalgebra::Cholesky::new(g).ok_or(CompensationError::DependentLoops)?;
    if chol.l().diagonal().iter().any(|d| d * d < 1e-10 * scale) {
        return Err(CompensationError::DependentLoops);
    }
    Ok(chol)
}

/// The unknown vertices of `targets` (those with a target, minus one pin per component whose
/// every vertex has one) and the slot of every vertex; checks that such a component's targets
/// sum to 0.
pub(super) fn unknowns(
    mesh: &HalfedgeMesh,
    vertex_component: &[u32],
    components: usize,
    targets: &VertexData<Option<f64>>,
) -> Result<(Vec<VertexId>, Vec<Option<usize>>), CompensationError> {
    let nc = components;
    let (mut free, mut sum, mut pin) = (vec![false; nc], vec![0.0; nc], vec![None; nc]);
    let mut scale = vec![0.0f64; nc];
    for v in mesh.vertices() {
        let c = vertex_component[v.index()];
        if c == u32::MAX {
            continue;
        }
        let c = c as usize;
        match targets[v] {
            // A vertex without interior edges is cut off by the zero boundary weights.
            None => free[c] |= has_interior_edge(mesh, v),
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
    Ok((unknowns, slot))
}

/// The weighted graph Laplacian `d₀ᵀ C d₀` of the unknown vertices: the metric crate's
/// fixed-pattern Laplacian with every other vertex pinned. New weights are a scatter and a
/// numeric refactorization ([`Compensator`]).
pub(super) struct VertexSystem {
    /// Vertex of every unknown.
    pub(super) unknowns: Vec<VertexId>,
    /// Unknown of every vertex.
    pub(super) slot: Vec<Option<usize>>,
    /// The analysed solver; `None` when nothing is unknown.
    pub(super) solver: Option<SpdSolver>,
}

impl VertexSystem {
    /// Solves the factored system for right-hand sides given per unknown, all in one pass. The
    /// unknowns are the solver's free unknowns in the same order, so nothing of the full size is
    /// made.
    pub(super) fn solve_many(&self, rhs: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, CompensationError> {
        let Some(solver) = &self.solver else { return Ok(rhs.iter().map(|_| Vec::new()).collect()) };
        let n = self.unknowns.len();
        let mut buf = Vec::with_capacity(n * rhs.len());
        for b in rhs {
            buf.extend_from_slice(b);
        }
        solver.solve_free_in_place(&mut buf).map_err(|_| CompensationError::Factorization)?;
        Ok(buf.chunks_exact(n.max(1)).map(<[f64]>::to_vec).collect())
    }

    /// `u(head) − u(tail)` on canonical halfedges, u = 0 off the unknowns.
    pub(super) fn gradient(&self, mesh: &HalfedgeMesh, u: &[f64]) -> Vec<f64> {
        let at = |v: VertexId| self.slot[v.index()].map_or(0.0, |i| u[i]);
        mesh.edges()
            .map(|e| {
                let h = mesh.edge_halfedge(e);
                at(mesh.head(h)) - at(mesh.tail(h))
            })
            .collect()
    }

    /// [`Self::gradient`] on one edge.
    pub(super) fn edge_gradient(&self, mesh: &HalfedgeMesh, e: usize, u: &[f64]) -> f64 {
        let h = mesh.edge_halfedge(EdgeId::new(e));
        let at = |v: VertexId| self.slot[v.index()].map_or(0.0, |i| u[i]);
        at(mesh.head(h)) - at(mesh.tail(h))
    }

    /// `d₀ᵀ C ℓ` per unknown: the right-hand side of a loop's solve `w = M⁻¹ d₀ᵀ C ℓ`, whose
    /// `z = C ℓ − C d₀ w` is the part of the loop's weighted incidence that changes no vertex sum.
    pub(super) fn loop_rhs(&self, mesh: &HalfedgeMesh, ell: &[(usize, f64)], c: &[f64]) -> Vec<f64> {
        let mut rhs = vec![0.0; self.unknowns.len()];
        for &(e, s) in ell {
            let h = mesh.edge_halfedge(EdgeId::new(e));
            // The canonical halfedge points into its head and out of its tail.
            if let Some(i) = self.slot[mesh.head(h).index()] {
                rhs[i] += s * c[e];
            }
            if let Some(i) = self.slot[mesh.tail(h).index()] {
                rhs[i] -= s * c[e];
            }
        }
        rhs
    }
}
