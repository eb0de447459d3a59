//! [`TopologyReport`]: the singularities of a field, Poincaré–Hopf, and a comparison with a spec.

use crate::field::RosyField;
use crate::index::{TopologyError, VertexIndices, turning_number, vertex_indices};
use crate::matching::jumps;
use crate::metric_view::MetricView;
use metrosy_mesh::{HalfedgeId, HalfedgeMesh, VertexId};
use serde::Serialize;
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// One singular vertex: index `k/N`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Singularity {
    /// The vertex.
    pub vertex: VertexId,
    /// `k`, with index `k/N`.
    pub k: i32,
}

/// Poincaré–Hopf on one connected component.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComponentBalance {
    /// Component index (as [`HalfedgeMesh::components`] numbers them).
    pub component: usize,
    /// Euler characteristic χ.
    pub euler_characteristic: i64,
    /// Whether it has no boundary.
    pub closed: bool,
    /// `Σ k` over its interior vertices (the index sum is this over N).
    pub index_sum_k: i64,
    /// On a closed component, whether `Σ k = N χ`; `None` with boundary (the boundary turning
    /// enters there, and boundary vertices carry no index).
    pub poincare_hopf: Option<bool>,
}

/// A vertex whose index differs between two metrics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct IndexDifference {
    /// The vertex.
    pub vertex: VertexId,
    /// `k` in the report's metric.
    pub k: i32,
    /// `k` in the other metric.
    pub k_other: i32,
}

/// The topology of a field measured in one metric (DESIGN §2).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TopologyReport {
    /// Symmetry order N.
    pub n: u32,
    /// Singular vertices, in vertex order.
    pub singularities: Vec<Singularity>,
    /// Poincaré–Hopf per connected component.
    pub components: Vec<ComponentBalance>,
    /// Largest rounding error of an index, in units of 1/N (see [`VertexIndices`]).
    pub max_rounding_error: f64,
    /// Largest `|δ|` over the interior edges.
    pub max_jump: f64,
    /// π/N, the most principal matching can read.
    pub jump_limit: f64,
    /// Interior edges whose `|δ|` is within `1e-9` of π/N, where the matching is ambiguous.
    pub edges_at_jump_limit: usize,
    /// Vertices whose index differs when measured in another metric (e.g. the source metric of
    /// a design vs the 3D embedding), if a comparison was asked for.
    pub differences: Option<Vec<IndexDifference>>,
    /// Turning numbers along given dual loops, in the order given, if asked for.
    pub turning_numbers: Option<Vec<LoopTurning>>,
}

/// The turning number of the field along one dual loop, `T = 2π t / N`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LoopTurning {
    /// `t`.
    pub t: i64,
    /// `|N T / 2π − t|` before rounding.
    pub rounding_error: f64,
}

/// The singularities of a report set against expected ones.
#[derive(Clone, Debug, PartialEq, Eq, Default, Serialize)]
pub struct Comparison {
    /// Found, not expected: `(vertex, k)`.
    pub excess: Vec<(VertexId, i32)>,
    /// Expected, not found: `(vertex, k)`.
    pub missing: Vec<(VertexId, i32)>,
    /// Found with another index: `(vertex, expected k, found k)`.
    pub wrong: Vec<(VertexId, i32, i32)>,
    /// Vertices listed more than once among the expected ones.
    pub duplicates: Vec<VertexId>,
}

impl Comparison {
    /// Whether the field has exactly the expected singularities.
    pub fn is_exact(&self) -> bool {
        self.excess.is_empty() && self.missing.is_empty() && self.wrong.is_empty() && self.duplicates.is_empty()
    }
}

impl TopologyReport {
    /// Measures `field` in `metric`.
    pub fn new(mesh: &HalfedgeMesh, field: &RosyField, metric: &MetricView) -> Result<Self, TopologyError> {
        Self::of_indices(mesh, field, metric, &vertex_indices(mesh, field, metric)?)
    }

    /// [`TopologyReport::new`] with [`TopologyReport::with_comparison`], reading the indices in
    /// `metric` once for both.
    pub fn compared(
        mesh: &HalfedgeMesh,
        field: &RosyField,
        metric: &MetricView,
        other: &MetricView,
    ) -> Result<Self, TopologyError> {
        let a = vertex_indices(mesh, field, metric)?;
        Self::of_indices(mesh, field, metric, &a)?.compared_with(mesh, field, &a, other)
    }

    fn of_indices(
        mesh: &HalfedgeMesh,
        field: &RosyField,
        metric: &MetricView,
        indices: &VertexIndices,
    ) -> Result<Self, TopologyError> {
        let delta = jumps(mesh, field, metric.connection())?;
        let jump_limit = PI / field.n() as f64;
        let (mut max_jump, mut edges_at_jump_limit) = (0.0f64, 0);
        for e in mesh.edges() {
            let d = delta[mesh.edge_halfedge(e)].abs();
            max_jump = max_jump.max(d);
            if !mesh.is_boundary_edge(e) && d >= jump_limit - 1e-9 {
                edges_at_jump_limit += 1;
            }
        }
        Ok(Self {
            n: field.n(),
            singularities: indices.singularities().into_iter().map(|(v, k)| Singularity { vertex: v, k }).collect(),
            components: balances(mesh, indices),
            max_rounding_error: indices.max_rounding_error,
            max_jump,
            jump_limit,
            edges_at_jump_limit,
            differences: None,
            turning_numbers: None,
        })
    }

    /// Also measures `field` in `other` and lists the vertices where the indices differ.
    pub fn with_comparison(
        self,
        mesh: &HalfedgeMesh,
        field: &RosyField,
        metric: &MetricView,
        other: &MetricView,
    ) -> Result<Self, TopologyError> {
        let a = vertex_indices(mesh, field, metric)?;
        self.compared_with(mesh, field, &a, other)
    }

    /// The differences between `indices` (of this report's metric) and those in `other`.
    fn compared_with(
        mut self,
        mesh: &HalfedgeMesh,
        field: &RosyField,
        indices: &VertexIndices,
        other: &MetricView,
    ) -> Result<Self, TopologyError> {
        self.differences = Some(differences(indices, &vertex_indices(mesh, field, other)?));
        Ok(self)
    }

    /// Also measures the turning number of `field` along each of `loops` (closed dual loops).
    pub fn with_turning_numbers(
        mut self,
        mesh: &HalfedgeMesh,
        field: &RosyField,
        metric: &MetricView,
        loops: &[&[HalfedgeId]],
    ) -> Result<Self, TopologyError> {
        let t = loops
            .iter()
            .map(|l| {
                turning_number(mesh, field, metric, l).map(|t| LoopTurning { t: t.t, rounding_error: t.rounding_error })
            })
            .collect::<Result<Vec<_>, _>>()?;
        self.turning_numbers = Some(t);
        Ok(self)
    }

    /// Whether Poincaré–Hopf holds on every closed component.
    pub fn poincare_hopf_holds(&self) -> bool {
        self.components.iter().all(|c| c.poincare_hopf != Some(false))
    }

    /// Sets the found singularities against `expected` `(vertex, k)` pairs (entries with k = 0
    /// demand a regular vertex).
    pub fn compare(&self, expected: &[(VertexId, i32)]) -> Comparison {
        let mut out = Comparison::default();
        let mut want: BTreeMap<VertexId, i32> = BTreeMap::new();
        for &(v, k) in expected {
            if want.insert(v, k).is_some() && !out.duplicates.contains(&v) {
                out.duplicates.push(v);
            }
        }
        let mut found: BTreeMap<VertexId, i32> = BTreeMap::new();
        for s in &self.singularities {
            found.insert(s.vertex, s.k);
            match want.get(&s.vertex) {
                None | Some(0) => out.excess.push((s.vertex, s.k)),
                Some(&k) if k != s.k => out.wrong.push((s.vertex, k, s.k)),
                _ => {}
            }
        }
        for (&v, &k) in &want {
            if k != 0 && !found.contains_key(&v) {
                out.missing.push((v, k));
            }
        }
        out
    }
}

fn balances(mesh: &HalfedgeMesh, indices: &VertexIndices) -> Vec<ComponentBalance> {
    let comps = mesh.components();
    let mut sums = vec![0i64; comps.components.len()];
    for (v, k) in indices.k.iter() {
        if let (Some(k), Some(f)) = (k, mesh.vertex_faces(v).next()) {
            sums[comps.face_component[f] as usize] += *k as i64;
        }
    }
    comps
        .components
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let closed = c.boundary_loops == 0;
            ComponentBalance {
                component: i,
                euler_characteristic: c.euler_characteristic,
                closed,
                index_sum_k: sums[i],
                poincare_hopf: closed.then(|| sums[i] == indices.n as i64 * c.euler_characteristic),
            }
        })
        .collect()
}

/// The vertices whose index differs between two readings of the same field.
fn differences(a: &VertexIndices, b: &VertexIndices) -> Vec<IndexDifference> {
    a.k.iter()
        .filter_map(|(v, ka)| match (ka, b.k[v]) {
            (Some(ka), Some(kb)) if *ka != kb => Some(IndexDifference { vertex: v, k: *ka, k_other: kb }),
            _ => None,
        })
        .collect()
}
