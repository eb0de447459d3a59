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
    pub vertex: u32,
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
    pub group: Vec<u32>,
    /// What the user can do about it.
    pub fix: String,
}

/// The fix to suggest for a forced vertex (or a forced group) of total defect `defect`.
pub(crate) fn fix_text(vertex: u32, group: &[u32], defect: f64, n: u32) -> String {
    let natural = (f64::from(n) * defect / std::f64::consts::TAU).round();
    if group.len() > 1 {
        format!(
            "the region of {} vertices around vertex {vertex} encloses more turning than its boundary edges can carry: \
             put singularities summing to k = {natural} (index {natural}/{n}) there, or remesh it finer",
            group.len()
        )
    } else {
        format!(
            "put a singularity of k = {natural} (index {natural}/{n}) at vertex {vertex}, or remesh its neighbourhood"
        )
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
                vertex: v.0,
                k: k[v],
                defect: metric.defects()[v],
                valence,
                demand: t.abs(),
                capacity,
                group: Vec::new(),
                fix: fix_text(v.0, &[], metric.defects()[v], n),
            });
        }
    }
    Ok(out)
}
