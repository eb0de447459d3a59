//! The discrete Levi-Civita connection of a metric: transport angles across interior edges.

use metrosy_mesh::{EdgeData, GeometryError, HalfedgeData, HalfedgeId, HalfedgeMesh, SurfaceMesh, intrinsic};
use std::f64::consts::PI;

/// Transport angles `ρ(h)` of a metric (DESIGN §2): a direction at angle θ in `face(h)` arrives
/// at angle `θ + ρ(h)` in `face(twin h)`, with `ρ(h) = φ_g(twin h) + π − φ_f(h)` and
/// `ρ(twin h) = −ρ(h)`. Real-valued (not reduced), 0 on boundary edges.
///
/// ```
/// use metrosy_holonomy::Connection;
/// use metrosy_mesh::shapes;
/// let sphere = shapes::icosphere(1);
/// let rho = Connection::of_embedding(&sphere).unwrap();
/// let h = sphere.face_halfedge(metrosy_mesh::FaceId(0));
/// assert!((rho.angle(h) + rho.angle(sphere.twin(h))).abs() < 1e-15);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Connection {
    rho: HalfedgeData<f64>,
}

impl Connection {
    /// The connection of the metric given by `lengths` (one per edge).
    pub fn from_lengths(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Result<Self, GeometryError> {
        let angles = intrinsic::corner_angles(mesh, lengths)?;
        Ok(Self::from_edge_angles(mesh, &intrinsic::edge_angles(mesh, &angles)))
    }
    /// The connection of the input embedding (its Euclidean edge lengths).
    pub fn of_embedding(mesh: &SurfaceMesh) -> Result<Self, GeometryError> {
        Self::from_lengths(mesh, &mesh.edge_lengths())
    }
    /// The connection from edge angles `φ_f(h)` (see [`intrinsic::edge_angles`]).
    pub fn from_edge_angles(mesh: &HalfedgeMesh, phi: &HalfedgeData<f64>) -> Self {
        let mut rho = mesh.halfedge_data(0.0);
        for e in mesh.edges() {
            let h = mesh.edge_halfedge(e);
            let t = mesh.twin(h);
            if !mesh.is_boundary_halfedge(t) {
                rho[h] = phi[t] + PI - phi[h];
                rho[t] = -rho[h];
            }
        }
        Self { rho }
    }
    /// Wraps given transport angles; they must be antisymmetric (`ρ(twin h) = −ρ(h)`).
    pub fn from_angles(rho: HalfedgeData<f64>) -> Self {
        Self { rho }
    }
    /// `ρ(h)`.
    #[inline]
    pub fn angle(&self, h: HalfedgeId) -> f64 {
        self.rho[h]
    }
    /// All transport angles.
    pub fn angles(&self) -> &HalfedgeData<f64> {
        &self.rho
    }
    /// The angle in `face(twin h)` of a direction at angle `theta` in `face(h)`.
    #[inline]
    pub fn transport(&self, h: HalfedgeId, theta: f64) -> f64 {
        theta + self.rho[h]
    }
    /// The connection `ρ + ω` for a 1-form ω given per halfedge (antisymmetric).
    pub fn compensated(&self, omega: &HalfedgeData<f64>) -> Self {
        Self { rho: self.rho.iter().map(|(h, r)| r + omega[h]).collect() }
    }
}
