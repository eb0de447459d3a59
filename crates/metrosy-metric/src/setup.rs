//! [`Setup`]: which vertices carry unknowns, what they aim at, and the gauge of each component.

use crate::spec::{Boundary, ConeSpec};
use metrosy_mesh::{HalfedgeMesh, VertexId};

/// Which vertices carry unknowns and what they aim at.
#[derive(Clone, Debug)]
pub(crate) struct Setup {
    /// Target angle sum `Θ̂`, `NaN` at vertices without a target (fixed boundary, unreferenced).
    pub target_angle: Vec<f64>,
    /// Vertices with `u` held at 0: fixed boundary, unreferenced, and one gauge vertex per
    /// component whose scale is otherwise free.
    pub pinned: Vec<usize>,
    /// Whether `u_v` is an unknown.
    pub free: Vec<bool>,
    /// Component of every referenced vertex (`u32::MAX` for unreferenced ones).
    pub component: Vec<u32>,
    /// The gauge vertices: pinned although they have a target, one per component that no fixed
    /// boundary holds.
    pub gauges: Vec<Gauge>,
}

/// A gauge vertex: its residual is not driven by Newton but follows from the others'.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Gauge {
    pub vertex: usize,
    pub component: u32,
    /// `|Σ K̂ (+ Σ k̂) − 2πχ|` of the spec on this component (compensated sum): no metric's
    /// residual at the gauge vertex can be below it.
    pub defect: f64,
}

impl Setup {
    pub(crate) fn new(mesh: &HalfedgeMesh, spec: &ConeSpec) -> Self {
        let n = mesh.num_vertices();
        let target_angle: Vec<f64> = mesh.vertices().map(|v| spec.target_angle(mesh, v).unwrap_or(f64::NAN)).collect();
        let comps = mesh.components();
        let nc = comps.components.len();
        let of = |v: VertexId| mesh.vertex_faces(v).next().map(|f| comps.face_component[f]);
        let component: Vec<u32> = mesh.vertices().map(|v| of(v).unwrap_or(u32::MAX)).collect();
        // A component needs a gauge vertex unless some of its vertices is held by the boundary.
        let mut held = vec![false; nc];
        let mut gauge = vec![usize::MAX; nc];
        // Σ K̂ (+ Σ k̂) per component, compensated (Neumaier): the targets are small numbers whose
        // plain sum could lose more than the defect it is meant to show.
        let mut sums = vec![(0.0, 0.0); nc];
        for v in mesh.vertices() {
            let Some(c) = of(v) else { continue };
            let c = c as usize;
            if target_angle[v.index()].is_nan() {
                held[c] = true;
            } else if gauge[c] == usize::MAX {
                gauge[c] = v.index();
            }
            let mut k = spec.target()[v];
            if let Boundary::GeodesicCurvature(g) = spec.boundary() {
                k += g[v];
            }
            sums[c] = neumaier(sums[c], k);
        }
        let mut free: Vec<bool> = target_angle.iter().map(|t| !t.is_nan()).collect();
        let mut gauges = Vec::new();
        for c in 0..nc {
            if !held[c] && gauge[c] != usize::MAX {
                free[gauge[c]] = false;
                let expected = std::f64::consts::TAU * comps.components[c].euler_characteristic as f64;
                let (s, carry) = neumaier(sums[c], -expected);
                gauges.push(Gauge { vertex: gauge[c], component: c as u32, defect: (s + carry).abs() });
            }
        }
        let pinned = (0..n).filter(|&i| !free[i]).collect();
        Self { target_angle, pinned, free, component, gauges }
    }

    /// `r_i = K̂_i − K_i = Θ_i − Θ̂_i` at the free vertices (0 elsewhere): the Newton right-hand side.
    pub(crate) fn rhs(&self, angle_sum: &[f64]) -> Vec<f64> {
        (0..angle_sum.len()).map(|i| if self.free[i] { angle_sum[i] - self.target_angle[i] } else { 0.0 }).collect()
    }

    /// `max |K̂ − K|` over the free vertices.
    pub(crate) fn max_free_residual(&self, angle_sum: &[f64]) -> f64 {
        self.rhs(angle_sum).iter().fold(0.0, |m, r| m.max(r.abs()))
    }

    /// `max |K̂ − K|` over every vertex with a target (the gauge vertices too).
    pub(crate) fn max_residual(&self, angle_sum: &[f64]) -> f64 {
        self.target_angle
            .iter()
            .zip(angle_sum)
            .filter(|(t, _)| !t.is_nan())
            .fold(0.0, |m: f64, (t, s)| m.max((t - s).abs()))
    }

    /// The energy's linear term `Σ Θ̂_i u_i` over targeted vertices, and the sum of its magnitudes.
    pub(crate) fn target_energy(&self, u: &[f64]) -> (f64, f64) {
        let (mut energy, mut scale) = (0.0, 0.0);
        for (t, x) in self.target_angle.iter().zip(u) {
            if !t.is_nan() {
                energy += t * x;
                scale += (t * x).abs();
            }
        }
        (energy, scale)
    }
}

/// One step of Neumaier's compensated sum: `(sum, carry)` plus `x`.
fn neumaier((sum, carry): (f64, f64), x: f64) -> (f64, f64) {
    let t = sum + x;
    let lost = if sum.abs() >= x.abs() { (sum - t) + x } else { (x - t) + sum };
    (t, carry + lost)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::newton::tests::closed_setup;
    use metrosy_mesh::shapes;

    #[test]
    fn gauge_is_one_vertex_per_closed_component() {
        let mesh = shapes::torus(3.0, 1.0, 12, 8);
        let (_, setup) = closed_setup(&mesh);
        assert_eq!(setup.pinned, vec![0]);
        assert_eq!(setup.gauges.len(), 1);
        // The torus' own curvatures sum to 0 = 2πχ up to the rounding of the angles.
        assert!(setup.gauges[0].defect < 1e-12, "{}", setup.gauges[0].defect);
    }

    #[test]
    fn compensated_sum_keeps_what_a_plain_sum_loses() {
        let (s, c) = [1.0, 1e-16, -1.0].iter().fold((0.0, 0.0), |acc, &x| neumaier(acc, x));
        assert_eq!(s + c, 1e-16);
    }
}
