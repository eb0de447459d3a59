//! Forced vertices (DESIGN §2 "what one vertex can carry", §3.4a): where no face field with
//! principal matching can have the prescribed index.

use crate::compensation::CompensationError;
use crate::metric_view::MetricView;
use metrosy_mesh::{HalfedgeMesh, VertexId};
use serde::Serialize;
use std::f64::consts::PI;

/// A vertex whose prescribed index cannot be read from its ring: `|2πk/N − K(v)| ≥ d π/N`
/// with d its valence, since each of its d jumps is at most π/N.
///
/// The design also reports group-forced sets here: vertex sets S inside a closed dual curve of
/// d crossing edges whose flux `|Σ_S (2πk/N − K)|` is at least `d τ` (τ the bound of the
/// re-solve, 0.98 · jump margin · π/N), so that whole units of k had to be moved across the
/// curve (a zero-sum cluster, reported in `Design::spread`). Then `group` lists S (for a curve
/// around a handle, which encloses nothing, the vertices units were moved from), `vertex` is its
/// first vertex, `k` and `defect` are sums over it, `valence` is d, `demand` the flux and
/// `capacity` is `d τ`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ForcedVertex {
    /// The vertex.
    pub vertex: VertexId,
    /// Its prescribed k (index k/N; 0 for a regular vertex).
    pub k: i32,
    /// Its angle defect K(v) in the metric.
    pub defect: f64,
    /// Its valence d.
    pub valence: usize,
    /// `|2πk/N − K(v)|`, what the ring's jumps would have to turn.
    pub demand: f64,
    /// `d π/N`, the most they can turn.
    pub capacity: f64,
    /// The vertices of a group-forced set; empty for a single forced vertex.
    pub group: Vec<VertexId>,
    /// What the user can do about it.
    pub fix: String,
}

/// The whole-number range of k that `count` jumps of at most π/N can show around a vertex (or a
/// region) of total angle defect `defect`: `|2πk/N − K| < count · π/N`.
pub(crate) fn carried_range(defect: f64, count: usize, n: u32) -> (i64, i64) {
    let centre = f64::from(n) * defect / std::f64::consts::TAU;
    let half = count as f64 / 2.0;
    ((centre - half).floor() as i64 + 1, (centre + half).ceil() as i64 - 1)
}

/// The fix to suggest for a forced vertex (`group` empty) or region: what would help, with the
/// option that refines and the k its ring (or boundary) could carry.
pub(crate) fn fix_text(vertex: VertexId, group: &[VertexId], defect: f64, k: i32, crossing: usize, n: u32) -> String {
    let (lo, hi) = carried_range(defect, crossing, n);
    let range = if lo == hi { format!("k = {lo}") } else { format!("k from {lo} to {hi}") };
    let refine = "run with --refine (DesignOptions::with_refine) to refine the mesh there";
    match (group.len(), k) {
        (0 | 1, 0) => format!(
            "{vertex} cannot be regular here (its {crossing} edges turn less than its angle defect): {refine}, \
             or put a singularity of {range} at it (index k/{n})"
        ),
        (0 | 1, _) => format!(
            "{vertex} cannot carry k = {k} (index {k}/{n}): its {crossing} edges can show {range}; {refine}, \
             prescribe {range} there, or move the singularity to a vertex of higher valence"
        ),
        (m, _) => format!(
            "the region of {m} vertices around {vertex} encloses more turning than the {crossing} edges \
             around it can carry: {refine}, or make the singularities inside sum to {range}"
        ),
    }
}

/// Every interior vertex that `metric` forces, given the singularities `(v, k)` (k = 0 elsewhere).
pub fn forced_vertices(
    mesh: &HalfedgeMesh,
    metric: &MetricView,
    n: u32,
    singularities: &[(VertexId, i32)],
) -> Result<Vec<ForcedVertex>, CompensationError> {
    // Validates the spec exactly as the compensation does.
    let targets = crate::compensation::vertex_targets(mesh, metric, n, singularities)?;
    let mut k = mesh.vertex_data(0);
    for &(v, kv) in singularities {
        k[v] = kv;
    }
    let mut out = Vec::new();
    for (v, t) in targets.iter() {
        let Some(t) = *t else { continue };
        let valence = mesh.valence(v);
        let capacity = valence as f64 * PI / n as f64;
        if t.abs() >= capacity {
            out.push(ForcedVertex {
                vertex: v,
                k: k[v],
                defect: metric.defects()[v],
                valence,
                demand: t.abs(),
                capacity,
                group: Vec::new(),
                fix: fix_text(v, &[], metric.defects()[v], k[v], valence, n),
            });
        }
    }
    Ok(out)
}
