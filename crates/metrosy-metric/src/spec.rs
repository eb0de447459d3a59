//! [`ConeSpec`]: the target curvature of a flat cone metric, validated before any solve.

use metrosy_mesh::{HalfedgeMesh, VertexData, VertexId};
use std::f64::consts::{PI, TAU};

/// What happens at the boundary.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Boundary {
    /// The boundary keeps its lengths: the conformal factor is `u = 0` at every boundary vertex.
    #[default]
    FixedLengths,
    /// Target geodesic curvature `k̂(v) = π − Σθ` at every boundary vertex (entries at other
    /// vertices must be 0); `u` is free at the boundary.
    GeodesicCurvature(VertexData<f64>),
}

/// A spec that cannot be met, found before solving.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SpecError {
    /// A cone or a non-zero target names a vertex that is out of range or used by no face.
    #[error("{vertex} {}: it cannot carry curvature {value}", if *.out_of_range { "is out of range" } else { "is used by no face" })]
    UnknownVertex {
        /// The vertex.
        vertex: VertexId,
        /// Whether it is out of range (otherwise unreferenced).
        out_of_range: bool,
        /// The curvature asked for there.
        value: f64,
    },
    /// A cone (or non-zero interior target) at a boundary vertex whose lengths are fixed.
    #[error(
        "{vertex} lies on the boundary (fixed lengths, or a geodesic-curvature target) but is given cone curvature {value}"
    )]
    ConeOnFixedBoundary {
        /// The vertex.
        vertex: VertexId,
        /// The curvature asked for.
        value: f64,
    },
    /// Target curvature that leaves no positive cone angle (`K̂ ≥ 2π`, or `k̂ ≥ π` at the boundary).
    #[error("{vertex} has target curvature {value}, leaving cone angle {angle} ≤ 0")]
    NonPositiveConeAngle {
        /// The vertex.
        vertex: VertexId,
        /// The target.
        value: f64,
        /// The cone angle it leaves (`2π − K̂`, or `π − k̂` at the boundary).
        angle: f64,
    },
    /// A target is NaN or infinite.
    #[error("{vertex} has non-finite target curvature {value}")]
    NonFinite {
        /// The vertex.
        vertex: VertexId,
        /// The value.
        value: f64,
    },
    /// The same vertex is given twice as a cone.
    #[error("{vertex} is given as a cone twice")]
    DuplicateCone {
        /// The vertex.
        vertex: VertexId,
    },
    /// N must be positive.
    #[error("the symmetry order N must be positive, got {n}")]
    ZeroSymmetry {
        /// The N given.
        n: u32,
    },
    /// Per-vertex data of the wrong length.
    #[error("{got} per-vertex values given for a mesh with {expected} vertices")]
    VertexCount {
        /// Values given.
        got: usize,
        /// Vertices of the mesh.
        expected: usize,
    },
    /// A component breaks Gauss–Bonnet: `Σ K̂ (+ Σ k̂) ≠ 2πχ`.
    #[error(
        "component {component} (χ = {euler_characteristic}) breaks Gauss–Bonnet: the targets sum to {sum}, but 2πχ = {expected}"
    )]
    GaussBonnet {
        /// Index of the component (as in `HalfedgeMesh::components`).
        component: usize,
        /// Its Euler characteristic.
        euler_characteristic: i64,
        /// Σ of its targets.
        sum: f64,
        /// 2πχ.
        expected: f64,
    },
}

/// Target curvature `K̂(v)` at interior vertices (0 off the cones) and a boundary mode.
///
/// Constructed and validated against one mesh; solvers validate it again against the mesh
/// they are given (an O(V) check), so a spec never meets a mesh it does not fit.
#[derive(Clone, Debug, PartialEq)]
pub struct ConeSpec {
    target: VertexData<f64>,
    boundary: Boundary,
}

impl ConeSpec {
    /// Cones `(v, k)` of curvature `K̂(v) = 2πk/N` (index `k/N`), fixed boundary lengths.
    ///
    /// ```
    /// use metrosy_mesh::{shapes, VertexId};
    /// use metrosy_metric::ConeSpec;
    /// let sphere = shapes::icosphere(1);
    /// // Eight cones of index 1/4 on a sphere: Σ K̂ = 8 · π/2 = 4π = 2πχ.
    /// let cones: Vec<_> = (0..8).map(|i| (VertexId::new(i), 1)).collect();
    /// assert!(ConeSpec::from_cones(&sphere, &cones, 4).is_ok());
    /// assert!(ConeSpec::from_cones(&sphere, &cones[..7], 4).is_err());
    /// ```
    pub fn from_cones(mesh: &HalfedgeMesh, cones: &[(VertexId, i32)], n: u32) -> Result<Self, SpecError> {
        Self::from_cones_with_boundary(mesh, cones, n, Boundary::FixedLengths)
    }

    /// Cones `(v, k)` of curvature `2πk/N` with the given boundary mode.
    pub fn from_cones_with_boundary(
        mesh: &HalfedgeMesh,
        cones: &[(VertexId, i32)],
        n: u32,
        boundary: Boundary,
    ) -> Result<Self, SpecError> {
        if n == 0 {
            return Err(SpecError::ZeroSymmetry { n });
        }
        let mut target = mesh.vertex_data(0.0);
        let mut seen = mesh.vertex_data(false);
        for &(v, k) in cones {
            let value = TAU * f64::from(k) / f64::from(n);
            if v.index() >= mesh.num_vertices() {
                return Err(SpecError::UnknownVertex { vertex: v, out_of_range: true, value });
            }
            if seen[v] {
                return Err(SpecError::DuplicateCone { vertex: v });
            }
            seen[v] = true;
            if !mesh.is_referenced(v) {
                return Err(SpecError::UnknownVertex { vertex: v, out_of_range: false, value });
            }
            target[v] = value;
        }
        Self::new(mesh, target, boundary)
    }

    /// Raw per-vertex target curvatures `K̂` (entries at boundary and unreferenced vertices must
    /// be 0; boundary targets go in [`Boundary::GeodesicCurvature`]).
    pub fn new(mesh: &HalfedgeMesh, target: VertexData<f64>, boundary: Boundary) -> Result<Self, SpecError> {
        let spec = Self { target, boundary };
        spec.validate(mesh)?;
        Ok(spec)
    }

    /// Target curvature per vertex (0 at boundary vertices: see [`ConeSpec::boundary`]).
    pub fn target(&self) -> &VertexData<f64> {
        &self.target
    }
    /// The boundary mode.
    pub fn boundary(&self) -> &Boundary {
        &self.boundary
    }
    /// The vertices of non-zero target curvature, with their targets.
    pub fn cones(&self) -> impl Iterator<Item = (VertexId, f64)> + '_ {
        self.target.iter().filter(|(_, k)| **k != 0.0).map(|(v, &k)| (v, k))
    }

    /// Target angle sum `Θ̂(v)` of every vertex whose conformal factor is free: `2π − K̂` inside,
    /// `π − k̂` on a boundary with target geodesic curvature; `None` where `u = 0` is imposed
    /// (fixed boundary, unreferenced).
    pub(crate) fn target_angle(&self, mesh: &HalfedgeMesh, v: VertexId) -> Option<f64> {
        if !mesh.is_referenced(v) {
            None
        } else if mesh.is_boundary_vertex(v) {
            match &self.boundary {
                Boundary::FixedLengths => None,
                Boundary::GeodesicCurvature(k) => Some(PI - k[v]),
            }
        } else {
            Some(TAU - self.target[v])
        }
    }

    /// Checks the spec against `mesh`: lengths, vertices, angles and Gauss–Bonnet per component
    /// (for closed components, and for every component when the boundary has target geodesic
    /// curvature), with tolerance `1e-9 · (1 + |2πχ|)`.
    pub fn validate(&self, mesh: &HalfedgeMesh) -> Result<(), SpecError> {
        let nv = mesh.num_vertices();
        let geodesic = match &self.boundary {
            Boundary::FixedLengths => None,
            Boundary::GeodesicCurvature(k) => Some(k),
        };
        for data in std::iter::once(&self.target).chain(geodesic) {
            if data.len() != nv {
                return Err(SpecError::VertexCount { got: data.len(), expected: nv });
            }
        }
        for (v, &value) in self.target.iter() {
            if !value.is_finite() {
                return Err(SpecError::NonFinite { vertex: v, value });
            }
            if value != 0.0 && !mesh.is_referenced(v) {
                return Err(SpecError::UnknownVertex { vertex: v, out_of_range: false, value });
            }
            if value != 0.0 && mesh.is_boundary_vertex(v) {
                return Err(SpecError::ConeOnFixedBoundary { vertex: v, value });
            }
            if value >= TAU {
                return Err(SpecError::NonPositiveConeAngle { vertex: v, value, angle: TAU - value });
            }
        }
        if let Some(k) = geodesic {
            for (v, &value) in k.iter() {
                if !value.is_finite() {
                    return Err(SpecError::NonFinite { vertex: v, value });
                }
                if value != 0.0 && !mesh.is_boundary_vertex(v) {
                    return Err(SpecError::UnknownVertex { vertex: v, out_of_range: false, value });
                }
                if value >= PI {
                    return Err(SpecError::NonPositiveConeAngle { vertex: v, value, angle: PI - value });
                }
            }
        }
        self.check_gauss_bonnet(mesh)
    }

    fn check_gauss_bonnet(&self, mesh: &HalfedgeMesh) -> Result<(), SpecError> {
        let comps = mesh.components();
        let mut sums = vec![0.0; comps.components.len()];
        for v in mesh.vertices() {
            if let Some(f) = mesh.vertex_faces(v).next() {
                let c = comps.face_component[f] as usize;
                sums[c] += self.target[v];
                if let Boundary::GeodesicCurvature(k) = &self.boundary {
                    sums[c] += k[v];
                }
            }
        }
        let geodesic = matches!(self.boundary, Boundary::GeodesicCurvature(_));
        for (c, (comp, &sum)) in comps.components.iter().zip(&sums).enumerate() {
            if comp.boundary_loops > 0 && !geodesic {
                continue;
            }
            let expected = TAU * comp.euler_characteristic as f64;
            if (sum - expected).abs() > 1e-9 * (1.0 + expected.abs()) {
                return Err(SpecError::GaussBonnet {
                    component: c,
                    euler_characteristic: comp.euler_characteristic,
                    sum,
                    expected,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy_mesh::nalgebra::Point3;
    use metrosy_mesh::{SurfaceMesh, shapes};

    fn two_spheres() -> SurfaceMesh {
        let a = shapes::icosphere(0);
        let n = a.num_vertices() as u32;
        let mut p = a.positions().as_slice().to_vec();
        p.extend(a.positions().as_slice().iter().map(|q| q + Point3::new(5.0, 0.0, 0.0).coords));
        let mut t = a.triangles();
        t.extend(a.triangles().iter().map(|f| f.map(|v| v + n)));
        SurfaceMesh::new(p, t).unwrap()
    }

    #[test]
    fn gauss_bonnet_is_checked_per_component() {
        let mesh = two_spheres();
        // 8 cones of π/2 on each sphere is fine; 16 on the first and none on the second is not,
        // although the total is right.
        let per: Vec<_> = (0..8).chain(12..20).map(|i| (VertexId::new(i), 1)).collect();
        assert!(ConeSpec::from_cones(&mesh, &per, 4).is_ok());
        let mut lopsided: Vec<_> = (0..12).map(|i| (VertexId::new(i), 1)).collect();
        lopsided.extend((12..16).map(|i| (VertexId::new(i), 1)));
        match ConeSpec::from_cones(&mesh, &lopsided, 4) {
            Err(SpecError::GaussBonnet { component: 0, sum, expected, euler_characteristic: 2 }) => {
                assert!((sum - 6.0 * PI).abs() < 1e-12 && (expected - 2.0 * TAU).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn bad_cones_are_named() {
        let mesh = shapes::icosphere(1);
        let n = mesh.num_vertices();
        let err = ConeSpec::from_cones(&mesh, &[(VertexId::new(n), 1)], 4).unwrap_err();
        assert_eq!(err, SpecError::UnknownVertex { vertex: VertexId::new(n), out_of_range: true, value: PI / 2.0 });
        let err = ConeSpec::from_cones(&mesh, &[(VertexId::new(1), 4)], 4).unwrap_err();
        assert!(matches!(err, SpecError::NonPositiveConeAngle { angle, .. } if angle == 0.0));
        let err = ConeSpec::from_cones(&mesh, &[(VertexId::new(1), 1), (VertexId::new(1), 1)], 4).unwrap_err();
        assert_eq!(err, SpecError::DuplicateCone { vertex: VertexId::new(1) });
        assert_eq!(ConeSpec::from_cones(&mesh, &[], 0).unwrap_err(), SpecError::ZeroSymmetry { n: 0 });
        let mut k = mesh.vertex_data(0.0);
        k[VertexId::new(3)] = f64::NAN;
        let err = ConeSpec::new(&mesh, k, Boundary::FixedLengths).unwrap_err();
        assert!(matches!(err, SpecError::NonFinite { vertex, .. } if vertex == VertexId::new(3)));
        let err = ConeSpec::new(&mesh, VertexData::filled(3, 0.0), Boundary::FixedLengths).unwrap_err();
        assert_eq!(err, SpecError::VertexCount { got: 3, expected: n });
        assert!(err.to_string().contains('3'));
    }

    #[test]
    fn unreferenced_and_boundary_vertices_carry_no_cone() {
        // One triangle and a stray vertex.
        let p =
            vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0), Point3::origin()];
        let mesh = SurfaceMesh::new(p, vec![[0, 1, 2]]).unwrap();
        let err = ConeSpec::from_cones(&mesh, &[(VertexId::new(3), 1)], 4).unwrap_err();
        assert!(matches!(err, SpecError::UnknownVertex { out_of_range: false, .. }));
        let err = ConeSpec::from_cones(&mesh, &[(VertexId::new(0), 1)], 4).unwrap_err();
        assert_eq!(err, SpecError::ConeOnFixedBoundary { vertex: VertexId::new(0), value: PI / 2.0 });
        // With geodesic curvature, the disk's targets must sum to 2π.
        let k = VertexData::from_vec(vec![2.0 * PI / 3.0, 2.0 * PI / 3.0, 2.0 * PI / 3.0, 0.0]);
        assert!(ConeSpec::new(&mesh, mesh.vertex_data(0.0), Boundary::GeodesicCurvature(k)).is_ok());
        let k = VertexData::from_vec(vec![2.0, 2.0, 2.0, 0.0]);
        let err = ConeSpec::new(&mesh, mesh.vertex_data(0.0), Boundary::GeodesicCurvature(k)).unwrap_err();
        assert!(matches!(err, SpecError::GaussBonnet { .. }));
    }
}
