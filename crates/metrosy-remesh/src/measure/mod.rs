//! Measures of a remesh, computed from its face list and positions alone: counts, valences
//! (distinct neighbours), manifoldness (edge uses), Euler characteristic, corner-angle error,
//! edge-length spread and the two-sided Hausdorff distance to the input (sampled; nearest points
//! through a uniform grid of triangles).

use crate::extract::{EdgeCounts, PolyMesh};
use crate::lattice::Lattice;
use metrosy_mesh::SurfaceMesh;
use metrosy_mesh::nalgebra::{Point3, Vector3};
use std::collections::BTreeMap;

mod nearest;
use nearest::Nearest;

/// What [`measure`] finds.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Measures {
    /// Vertices used by faces.
    pub vertices: usize,
    /// Distinct edges.
    pub edges: usize,
    /// Faces.
    pub faces: usize,
    /// `V − E + F`.
    pub euler_characteristic: i64,
    /// Faces by number of sides.
    pub face_sides: BTreeMap<usize, usize>,
    /// Vertices by valence.
    pub valences: BTreeMap<usize, usize>,
    /// Vertices whose valence is not the lattice's regular one.
    pub irregular_vertices: usize,
    /// Edges not used exactly twice (0: closed manifold).
    pub non_manifold_edges: usize,
    /// Directed edges used more than once (0: consistently oriented).
    pub misoriented_edges: usize,
    /// Mean `|θ − 90°|` (quads) or `|θ − 60°|` (triangles), degrees.
    pub angle_error_mean: f64,
    /// Its 95th percentile, degrees.
    pub angle_error_p95: f64,
    /// `RMS(ℓ/H − 1)` over the edges.
    pub edge_length_spread: f64,
    /// Sampled distance from the output to the input, fraction of the input's bounding-box
    /// diagonal (max over the samples).
    pub hausdorff_to_input: f64,
    /// Sampled distance from the input to the output, same units.
    pub hausdorff_from_input: f64,
}

impl Measures {
    /// The two-sided Hausdorff distance (fraction of the bounding-box diagonal).
    pub fn hausdorff(&self) -> f64 {
        self.hausdorff_to_input.max(self.hausdorff_from_input)
    }
}

/// Measures `out` against `input`, with target edge length `h` and `samples` points per side for
/// the Hausdorff distance (0: not measured, left at 0).
pub fn measure(input: &SurfaceMesh, out: &PolyMesh, lattice: Lattice, h: f64, samples: usize) -> Measures {
    let mut m = Measures { faces: out.faces.len(), ..Measures::default() };
    let EdgeCounts { uses, walked_twice, valence: neighbours } = out.edge_counts();
    m.misoriented_edges = walked_twice.len();
    let target = match lattice {
        Lattice::Square => 90.0,
        Lattice::Triangular => 60.0,
    };
    let mut errors = Vec::new();
    for f in &out.faces {
        *m.face_sides.entry(f.len()).or_insert(0) += 1;
        let n = f.len();
        for i in 0..n {
            let p = out.positions[f[i] as usize];
            let u = out.positions[f[(i + n - 1) % n] as usize] - p;
            let v = out.positions[f[(i + 1) % n] as usize] - p;
            let angle = u.angle(&v).to_degrees();
            if angle.is_finite() {
                errors.push((angle - target).abs());
            }
        }
    }
    m.edges = uses.len();
    m.non_manifold_edges = uses.values().filter(|&&u| u != 2).count();
    let mut spread = 0.0;
    for &(a, b) in uses.keys() {
        let l = (out.positions[a as usize] - out.positions[b as usize]).norm();
        spread += (l / h - 1.0).powi(2);
    }
    m.vertices = neighbours.len();
    for &d in neighbours.values() {
        *m.valences.entry(d).or_insert(0) += 1;
    }
    m.irregular_vertices = neighbours.values().filter(|&&d| d != lattice.regular_valence() as usize).count();
    m.euler_characteristic = m.vertices as i64 - m.edges as i64 + m.faces as i64;
    m.edge_length_spread = if m.edges > 0 { (spread / m.edges as f64).sqrt() } else { 0.0 };
    errors.sort_by(f64::total_cmp);
    if !errors.is_empty() {
        m.angle_error_mean = errors.iter().sum::<f64>() / errors.len() as f64;
        m.angle_error_p95 = errors[((errors.len() as f64 * 0.95) as usize).min(errors.len() - 1)];
    }
    // Hausdorff, sampled both ways.
    let input_tris: Vec<[Point3<f64>; 3]> =
        input.faces().map(|f| input.face_vertices(f).map(|v| *input.position(v))).collect();
    let output_tris: Vec<[Point3<f64>; 3]> = out
        .faces
        .iter()
        .flat_map(|f| (1..f.len().saturating_sub(1)).map(move |i| [f[0], f[i], f[i + 1]]))
        .map(|t| t.map(|i| out.positions[i as usize]))
        .collect();
    let (lo, hi) = bbox(input_tris.iter().flatten());
    let diagonal = (hi - lo).norm();
    if samples > 0 && diagonal > 0.0 && !output_tris.is_empty() {
        let to_input = Nearest::new(&input_tris);
        let to_output = Nearest::new(&output_tris);
        m.hausdorff_to_input =
            sample(&output_tris, samples).iter().map(|p| to_input.distance(p)).fold(0.0, f64::max) / diagonal;
        m.hausdorff_from_input =
            sample(&input_tris, samples).iter().map(|p| to_output.distance(p)).fold(0.0, f64::max) / diagonal;
    }
    m
}

fn bbox<'a>(points: impl Iterator<Item = &'a Point3<f64>>) -> (Point3<f64>, Point3<f64>) {
    let mut lo = Point3::from(Vector3::repeat(f64::INFINITY));
    let mut hi = Point3::from(Vector3::repeat(f64::NEG_INFINITY));
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (lo, hi)
}

/// The triangles' corners, plus about `n` points spread over them in proportion to area
/// (stratified with a golden-ratio sequence, deterministic).
fn sample(tris: &[[Point3<f64>; 3]], n: usize) -> Vec<Point3<f64>> {
    let areas: Vec<f64> = tris.iter().map(|t| (t[1] - t[0]).cross(&(t[2] - t[0])).norm() / 2.0).collect();
    let total: f64 = areas.iter().sum();
    let mut out: Vec<Point3<f64>> = tris.iter().flat_map(|t| t.iter().copied()).collect();
    if total <= 0.0 {
        return out;
    }
    let mut carry = 0.0;
    let mut k = 0u64;
    for (t, a) in tris.iter().zip(&areas) {
        carry += n as f64 * a / total;
        while carry >= 1.0 {
            carry -= 1.0;
            k += 1;
            let r1 = (k as f64 * 0.618_033_988_749_895).fract();
            let r2 = (k as f64 * 0.754_877_666_246_692_7).fract();
            let s = r1.sqrt();
            let (b0, b1) = (1.0 - s, s * (1.0 - r2));
            out.push(Point3::from(t[0].coords * b0 + t[1].coords * b1 + t[2].coords * (1.0 - b0 - b1)));
        }
    }
    out
}

/// Distance from `p` to the triangle `t` (closest point by regions, Ericson 2005 §5.1.5).
pub(crate) fn point_triangle(p: &Point3<f64>, t: &[Point3<f64>; 3]) -> f64 {
    let (a, b, c) = (t[0], t[1], t[2]);
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return ap.norm();
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return bp.norm();
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (p - (a + ab * v)).norm();
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return cp.norm();
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (p - (a + ac * w)).norm();
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (p - (b + (c - b) * w)).norm();
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    (p - (a + ab * v + ac * w)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_triangle_distance_by_region() {
        let t = [Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)];
        assert!((point_triangle(&Point3::new(0.2, 0.2, 3.0), &t) - 3.0).abs() < 1e-12);
        assert!((point_triangle(&Point3::new(-1.0, -1.0, 0.0), &t) - 2f64.sqrt()).abs() < 1e-12);
        assert!((point_triangle(&Point3::new(1.0, 1.0, 0.0), &t) - 0.5f64.sqrt()).abs() < 1e-12);
        assert!((point_triangle(&Point3::new(0.5, -2.0, 0.0), &t) - 2.0).abs() < 1e-12);
        let tris = vec![t];
        let g = Nearest::new(&tris);
        // Outside the grid: nearest is the corner (1, 0, 0).
        assert!((g.distance(&Point3::new(5.0, 0.0, 0.0)) - 4.0).abs() < 1e-12);
        assert!((g.distance(&Point3::new(0.25, 0.25, -2.0)) - 2.0).abs() < 1e-12);
    }
}
