//! Geometry from edge lengths alone: angles, areas, cotan weights, curvature, edge angles.
//!
//! Every function here takes the connectivity and one length per edge, so it serves the input
//! embedding and any intrinsic metric (a conformal deformation, a flat cone metric) alike.

use crate::halfedge::HalfedgeMesh;
use crate::ids::{EdgeData, FaceData, FaceId, HalfedgeData, VertexData};
use std::f64::consts::{PI, TAU};

/// A face whose edge lengths violate the triangle inequality (or are not positive and finite).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{face} violates the triangle inequality: edge lengths {}, {}, {}", .lengths[0], .lengths[1], .lengths[2])]
pub struct TriangleInequalityError {
    /// The face.
    pub face: FaceId,
    /// The lengths of its edges, in the order of its halfedges.
    pub lengths: [f64; 3],
}

/// Lengths do not fit the mesh.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GeometryError {
    /// A triangle is invalid.
    #[error(transparent)]
    Triangle(#[from] TriangleInequalityError),
    /// The number of conformal factors does not match the number of vertices.
    #[error("{got} conformal factors given for a mesh with {expected} vertices")]
    FactorCount {
        /// Factors given.
        got: usize,
        /// Vertices of the mesh.
        expected: usize,
    },
    /// The number of lengths does not match the number of edges.
    #[error("{got} edge lengths given for a mesh with {expected} edges")]
    LengthCount {
        /// Lengths given.
        got: usize,
        /// Edges of the mesh.
        expected: usize,
    },
}

/// Interior angles of a triangle with side lengths `a`, `b`, `c`, opposite each side, by the
/// half-angle formula (accurate for needles and caps); `None` unless it is a valid triangle
/// (strict triangle inequality, finite positive lengths).
#[inline]
pub fn triangle_angles(a: f64, b: f64, c: f64) -> Option<[f64; 3]> {
    let s = [a + b - c, b + c - a, c + a - b];
    if !(s[0] > 0.0 && s[1] > 0.0 && s[2] > 0.0 && (a + b + c).is_finite()) {
        return None;
    }
    let p = a + b + c;
    let half = |opp_plus: f64, x: f64, y: f64| 2.0 * (x * y).sqrt().atan2((p * opp_plus).sqrt());
    // Angle opposite a: tan(α/2) = sqrt((p−2b)(p−2c) / (p (p−2a))).
    Some([half(s[1], s[2], s[0]), half(s[2], s[0], s[1]), half(s[0], s[1], s[2])])
}

/// Area of a triangle with side lengths `a`, `b`, `c` by Kahan's stable Heron formula;
/// `None` unless it is a valid triangle.
#[inline]
pub fn triangle_area(a: f64, b: f64, c: f64) -> Option<f64> {
    let mut s = [a, b, c];
    s.sort_unstable_by(|x, y| y.total_cmp(x));
    let [a, b, c] = s;
    let q = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
    (q > 0.0 && q.is_finite() && c > 0.0).then(|| 0.25 * q.sqrt())
}

fn check_len(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Result<(), GeometryError> {
    if lengths.len() != mesh.num_edges() {
        return Err(GeometryError::LengthCount { got: lengths.len(), expected: mesh.num_edges() });
    }
    Ok(())
}

/// The lengths of the three edges of `f`, in the order of its halfedges.
#[inline]
pub fn face_lengths(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>, f: FaceId) -> [f64; 3] {
    mesh.face_edges(f).map(|e| lengths[e])
}

/// The first face whose lengths violate the triangle inequality, if any.
pub fn check_triangles(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Result<(), GeometryError> {
    check_len(mesh, lengths)?;
    for f in mesh.faces() {
        let l = face_lengths(mesh, lengths, f);
        if triangle_angles(l[0], l[1], l[2]).is_none() {
            return Err(TriangleInequalityError { face: f, lengths: l }.into());
        }
    }
    Ok(())
}

/// Corner angles: `angles[h]` is the interior angle of `face(h)` at `tail(h)`; so the angle
/// opposite face halfedge `h` is `angles[prev(h)]`. Boundary halfedges get 0.
pub fn corner_angles(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Result<HalfedgeData<f64>, GeometryError> {
    check_len(mesh, lengths)?;
    let mut out = mesh.halfedge_data(0.0);
    for f in mesh.faces() {
        let l = face_lengths(mesh, lengths, f);
        // Halfedge i runs from corner i to i+1; the angle at corner i is opposite halfedge i+1.
        let a = triangle_angles(l[0], l[1], l[2]).ok_or(TriangleInequalityError { face: f, lengths: l })?;
        let [h0, h1, h2] = mesh.face_halfedges(f);
        out[h0] = a[1];
        out[h1] = a[2];
        out[h2] = a[0];
    }
    Ok(out)
}

/// Face areas.
pub fn face_areas(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Result<FaceData<f64>, GeometryError> {
    check_len(mesh, lengths)?;
    mesh.faces()
        .map(|f| {
            let l = face_lengths(mesh, lengths, f);
            triangle_area(l[0], l[1], l[2]).ok_or_else(|| TriangleInequalityError { face: f, lengths: l }.into())
        })
        .collect::<Result<Vec<_>, GeometryError>>()
        .map(FaceData::from_vec)
}

/// Sum of corner angles at every vertex (0 at unreferenced vertices).
pub fn angle_sums(mesh: &HalfedgeMesh, angles: &HalfedgeData<f64>) -> VertexData<f64> {
    let mut sums = mesh.vertex_data(0.0);
    for f in mesh.faces() {
        for h in mesh.face_halfedges(f) {
            sums[mesh.tail(h)] += angles[h];
        }
    }
    sums
}

/// Discrete curvature per vertex: the angle defect `K(v) = 2π − Σθ` at interior vertices and the
/// geodesic curvature `k(v) = π − Σθ` at boundary vertices (0 at unreferenced vertices).
pub fn curvatures(mesh: &HalfedgeMesh, angles: &HalfedgeData<f64>) -> VertexData<f64> {
    let mut k = angle_sums(mesh, angles);
    for v in mesh.vertices() {
        k[v] = if !mesh.is_referenced(v) {
            0.0
        } else if mesh.is_boundary_vertex(v) {
            PI - k[v]
        } else {
            TAU - k[v]
        };
    }
    k
}

/// `Σ K + Σ k − 2πχ`: zero up to rounding for every valid metric (discrete Gauss–Bonnet).
pub fn gauss_bonnet_defect(mesh: &HalfedgeMesh, curvature: &VertexData<f64>) -> f64 {
    curvature.as_slice().iter().sum::<f64>() - TAU * mesh.euler_characteristic() as f64
}

/// Cotangent weight per edge: `½ (cot α + cot β)` with α, β the angles opposite the edge
/// (one term on the boundary). May be negative for non-Delaunay edges.
pub fn cotan_weights(mesh: &HalfedgeMesh, angles: &HalfedgeData<f64>) -> EdgeData<f64> {
    let mut w = mesh.edge_data(0.0);
    for h in 0..3 * mesh.num_faces() {
        let h = crate::HalfedgeId::new(h);
        w[mesh.edge(h)] += 0.5 / angles[mesh.prev(h)].tan();
    }
    w
}

/// [`cotan_weights`] with every weight below `floor` times their mean magnitude raised to it:
/// a Laplacian that stays positive definite (pinned) on non-Delaunay edges, for where a solve
/// only has to choose (where cones go, how loops turn with them), not to be exact.
///
/// ```
/// use metrosy_mesh::{intrinsic, shapes};
/// let mesh = shapes::torus(2.0, 1.0, 12, 6);
/// let angles = intrinsic::corner_angles(&mesh, &mesh.edge_lengths()).unwrap();
/// let w = intrinsic::floored_cotan_weights(&mesh, &angles, 1e-3);
/// assert!(w.as_slice().iter().all(|&x| x > 0.0));
/// ```
pub fn floored_cotan_weights(mesh: &HalfedgeMesh, angles: &HalfedgeData<f64>, floor: f64) -> EdgeData<f64> {
    let w = cotan_weights(mesh, angles);
    let mean = w.iter().map(|(_, x)| x.abs()).sum::<f64>() / w.len().max(1) as f64;
    w.iter().map(|(_, &x)| x.max(floor * mean)).collect()
}

/// Cotangent weights per edge straight from the lengths, without trigonometry:
/// `½ cot α_k = (ℓ_i² + ℓ_j² − ℓ_k²) / (8A)` per face (A by Kahan's Heron). Same values as
/// [`cotan_weights`] of [`corner_angles`]; fails on a face that breaks the triangle inequality.
pub fn cotan_weights_from_lengths(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
) -> Result<EdgeData<f64>, GeometryError> {
    check_len(mesh, lengths)?;
    let mut w = mesh.edge_data(0.0);
    for f in mesh.faces() {
        let l = face_lengths(mesh, lengths, f);
        let area = triangle_area(l[0], l[1], l[2])
            .filter(|_| triangle_angles(l[0], l[1], l[2]).is_some())
            .ok_or(TriangleInequalityError { face: f, lengths: l })?;
        let sq = l.map(|x| x * x);
        let inv_8a = 0.125 / area;
        for (k, e) in mesh.face_edges(f).into_iter().enumerate() {
            w[e] += (sq[(k + 1) % 3] + sq[(k + 2) % 3] - sq[k]) * inv_8a;
        }
    }
    Ok(w)
}

/// The vertex-scaled metric `ℓ̃_ij = e^{(u_i + u_j)/2} ℓ_ij`: a discrete conformal deformation of
/// `lengths` by the factor `u` (one value per vertex). Triangles may become invalid; check with
/// [`check_triangles`].
pub fn scale_conformally(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    u: &[f64],
) -> Result<EdgeData<f64>, GeometryError> {
    check_len(mesh, lengths)?;
    if u.len() != mesh.num_vertices() {
        return Err(GeometryError::FactorCount { got: u.len(), expected: mesh.num_vertices() });
    }
    Ok(mesh
        .edges()
        .map(|e| {
            let [i, j] = mesh.edge_vertices(e);
            (0.5 * (u[i.index()] + u[j.index()])).exp() * lengths[e]
        })
        .collect())
}

/// Edge angles `φ_f(h)`: the direction of face halfedge `h` (tail → head) in the frame of
/// `face(h)`, whose origin is the face's first halfedge, laid out by the lengths. In `(−π, π]`;
/// boundary halfedges get 0.
pub fn edge_angles(mesh: &HalfedgeMesh, angles: &HalfedgeData<f64>) -> HalfedgeData<f64> {
    let mut phi = mesh.halfedge_data(0.0);
    for f in mesh.faces() {
        let [h0, h1, h2] = mesh.face_halfedges(f);
        // Walking counter-clockwise, each halfedge turns by the exterior angle at its tail.
        phi[h0] = 0.0;
        phi[h1] = PI - angles[h1];
        phi[h2] = angles[h0] - PI;
    }
    phi
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn a_constant_factor_scales_every_length() {
        let mesh = shapes::torus(3.0, 1.0, 8, 5);
        let l = mesh.edge_lengths();
        let scaled = scale_conformally(&mesh, &l, &vec![0.5; mesh.num_vertices()]).unwrap();
        for e in mesh.edges() {
            assert!((scaled[e] - 0.5f64.exp() * l[e]).abs() <= 1e-14 * l[e]);
        }
        let short = scale_conformally(&mesh, &l, &[0.0]);
        assert_eq!(short, Err(GeometryError::FactorCount { got: 1, expected: mesh.num_vertices() }));
    }

    #[test]
    fn cotan_weights_from_lengths_equal_those_from_angles() {
        for mesh in [shapes::icosphere(2), shapes::torus(3.0, 1.0, 12, 7), shapes::genus_surface(2, 2)] {
            let l = mesh.edge_lengths();
            let a = cotan_weights(&mesh, &corner_angles(&mesh, &l).unwrap());
            let b = cotan_weights_from_lengths(&mesh, &l).unwrap();
            for e in mesh.edges() {
                assert!((a[e] - b[e]).abs() <= 1e-12 * (1.0 + a[e].abs()), "{e}: {} vs {}", a[e], b[e]);
            }
        }
        let mesh = shapes::icosphere(0);
        let mut bad = mesh.edge_lengths();
        bad.as_mut_slice()[0] = 10.0;
        assert!(matches!(cotan_weights_from_lengths(&mesh, &bad), Err(GeometryError::Triangle(_))));
    }
}
