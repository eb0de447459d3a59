//! The Delaunay triangulation of a vertex-scaled metric, reached by Ptolemy flips with every
//! edge's length computed once per pass.
//!
//! [`IntrinsicTriangulation::delaunay_value`] takes four exponentials per edge test, and a Newton
//! solve tests every edge before each evaluation (most passes flip nothing): here the scaled
//! lengths are computed once, relative to the longest so that none overflows, and only a flipped
//! edge's is computed again. The test is the same expression on the same lengths.

use super::triangulation::{FlipKind, IntrinsicTriangulation, edge, twin};

impl IntrinsicTriangulation {
    /// [`IntrinsicTriangulation::make_delaunay`] with Ptolemy flips at `u`, each edge's scaled
    /// length computed once (and again after its flip). Falls back to the edge-by-edge test when
    /// a relative length underflows (log-lengths more than ~1400 apart).
    pub(crate) fn make_delaunay_scaled(&mut self, u: &[f64], tolerance: f64, max_flips: usize) -> Option<usize> {
        let ne = self.num_edges();
        let top = (0..ne).map(|e| self.scaled_log_length(e, u)).fold(f64::NEG_INFINITY, f64::max);
        let length = |tri: &Self, e: usize| (0.5 * (tri.scaled_log_length(e, u) - top)).exp();
        let mut rel: Vec<f64> = (0..ne).map(|e| length(self, e)).collect();
        if !rel.iter().all(|x| x.is_normal()) {
            return self.make_delaunay(u, FlipKind::Ptolemy, tolerance, max_flips);
        }
        // Edges flipped since their length was computed.
        let mut stale = vec![false; ne];
        self.flip_while(max_flips, |tri, e| {
            let mut get = |g: usize| {
                if stale[g] {
                    stale[g] = false;
                    rel[g] = length(tri, g);
                }
                rel[g]
            };
            let a = 2 * e as u32;
            let c = get(e);
            let mut side = |h: u32| {
                let p = get(edge(tri.next[h as usize]));
                let q = get(edge(tri.next[tri.next[h as usize] as usize]));
                (p * p + q * q - c * c) / (p * q)
            };
            let value = side(a) + side(twin(a));
            if value < -tolerance {
                stale[e] = true;
                Some(tri.flipped_coordinate(e, FlipKind::Ptolemy))
            } else {
                None
            }
        })
    }
}
