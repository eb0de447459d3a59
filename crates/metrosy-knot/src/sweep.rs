//! Tubes and ribbons: a cross-section swept along each strand's closed centre line, in the
//! frame of the curve's tangent and the surface normal, giving one closed manifold mesh per
//! strand (a torus: every edge shared by two triangles in opposite directions). The section is
//! scaled by the curve's local width at each ring.

use crate::curve::StrandCurve;
use crate::options::Style;
use nalgebra::{Point3, Vector3};

/// The swept meshes of all strands in one vertex and triangle list.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SweptMesh {
    /// Vertex positions.
    pub positions: Vec<Point3<f64>>,
    /// Triangles, outward oriented.
    pub triangles: Vec<[u32; 3]>,
    /// Per strand, its triangles' range in `triangles`.
    pub groups: Vec<std::ops::Range<usize>>,
}

/// The cross-section of unit width: points in the (normal, binormal) plane, in
/// counter-clockwise order.
fn section(style: Style, sides: usize, thickness: f64) -> Vec<(f64, f64)> {
    let width = 1.0;
    match style {
        Style::Tube => (0..sides)
            .map(|j| {
                let a = std::f64::consts::TAU * j as f64 / sides as f64;
                (0.5 * width * a.cos(), 0.5 * width * a.sin())
            })
            .collect(),
        Style::Ribbon => {
            let (n, b) = (0.5 * width * thickness, 0.5 * width);
            vec![(n, b), (-n, b), (-n, -b), (n, -b)]
        }
    }
}

/// Sweeps every strand: `samples` rings per segment, each as wide as the curve there.
pub(crate) fn sweep(curves: &[StrandCurve], samples: usize, style: Style, sides: usize, thickness: f64) -> SweptMesh {
    let ring = section(style, sides, thickness);
    let k = ring.len();
    let mut out = SweptMesh::default();
    for curve in curves {
        let base = out.positions.len();
        let first = out.triangles.len();
        for s in &curve.segments {
            for i in 0..samples {
                let t = i as f64 / samples as f64;
                let p = s.point(t);
                let tangent = s.derivative(t).try_normalize(1e-300).unwrap_or_else(Vector3::x);
                let (n, _) = s.normal(t);
                // Where the surface normal runs along the curve (never on a sane mesh), any
                // perpendicular keeps the ring closed.
                let n = (n - tangent * tangent.dot(&n)).try_normalize(1e-12).unwrap_or_else(|| {
                    let axis = if tangent.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
                    (axis - tangent * tangent.dot(&axis)).normalize()
                });
                let b = tangent.cross(&n);
                let w = s.width(t);
                out.positions.extend(ring.iter().map(|&(x, y)| p + (n * x + b * y) * w));
            }
        }
        let rings = (out.positions.len() - base) / k;
        let id = |r: usize, j: usize| (base + (r % rings) * k + j % k) as u32;
        for r in 0..rings {
            for j in 0..k {
                // (normal, binormal, tangent) is right-handed: this order faces outwards.
                let (a, b, c, d) = (id(r, j), id(r + 1, j), id(r + 1, j + 1), id(r, j + 1));
                out.triangles.push([a, d, c]);
                out.triangles.push([a, c, b]);
            }
        }
        out.groups.push(first..out.triangles.len());
    }
    out
}
