//! [`MetricView`]: a metric as a field is read in it — connection, angle defects, face layouts.

use metrosy_holonomy::Connection;
use metrosy_mesh::{
    EdgeData, GeometryError, HalfedgeData, HalfedgeId, HalfedgeMesh, SurfaceMesh, VertexData, intrinsic,
};
use nalgebra::Vector2;

/// One metric on a mesh (the 3D embedding, or intrinsic edge lengths such as a flat cone
/// metric), with what measuring a field in it needs: the Levi-Civita [`Connection`] ρ, the angle
/// defect `K(v)` of every vertex, and each face laid out in its own frame (DESIGN §2: origin at
/// the tail of its first halfedge, x axis along it).
#[derive(Clone, Debug)]
pub struct MetricView {
    lengths: EdgeData<f64>,
    corner_angles: HalfedgeData<f64>,
    connection: Connection,
    defects: VertexData<f64>,
}

impl MetricView {
    /// The metric of `lengths` (one per edge); fails where a triangle is invalid.
    pub fn from_lengths(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Result<Self, GeometryError> {
        let corner_angles = intrinsic::corner_angles(mesh, lengths)?;
        let connection = Connection::from_edge_angles(mesh, &intrinsic::edge_angles(mesh, &corner_angles));
        let defects = intrinsic::curvatures(mesh, &corner_angles);
        Ok(Self { lengths: lengths.clone(), corner_angles, connection, defects })
    }
    /// A metric given by its corner angles (`[h]` = angle of `face(h)` at `tail(h)`), which may be
    /// signed: the flat cone metric of an intrinsic triangulation carried to input faces that
    /// fold in it ([`metrosy_metric::ConeMetric::corner_angles`]). `lengths` serve the layouts
    /// and shortest loops only.
    pub fn from_corner_angles(
        mesh: &HalfedgeMesh,
        lengths: &EdgeData<f64>,
        corner_angles: &HalfedgeData<f64>,
    ) -> Result<Self, GeometryError> {
        if lengths.len() != mesh.num_edges() {
            return Err(GeometryError::LengthCount { got: lengths.len(), expected: mesh.num_edges() });
        }
        let connection = Connection::from_edge_angles(mesh, &intrinsic::edge_angles(mesh, corner_angles));
        let defects = intrinsic::curvatures(mesh, corner_angles);
        Ok(Self { lengths: lengths.clone(), corner_angles: corner_angles.clone(), connection, defects })
    }
    /// The view of a solver's metric: from its corner angles where it has them, else its lengths.
    pub fn of_metric(mesh: &HalfedgeMesh, metric: &metrosy_metric::ConeMetric) -> Result<Self, GeometryError> {
        match &metric.corner_angles {
            Some(angles) => Self::from_corner_angles(mesh, &metric.lengths, angles),
            None => Self::from_lengths(mesh, &metric.lengths),
        }
    }
    /// The metric of the 3D embedding.
    pub fn of_embedding(mesh: &SurfaceMesh) -> Result<Self, GeometryError> {
        Self::from_lengths(mesh, &mesh.edge_lengths())
    }
    /// The connection ρ.
    pub fn connection(&self) -> &Connection {
        &self.connection
    }
    /// Angle defects: `K(v)` at interior vertices, geodesic curvature at boundary vertices.
    pub fn defects(&self) -> &VertexData<f64> {
        &self.defects
    }
    /// Edge lengths.
    pub fn lengths(&self) -> &EdgeData<f64> {
        &self.lengths
    }
    /// Corner angles (`[h]` = angle of `face(h)` at `tail(h)`).
    pub fn corner_angles(&self) -> &HalfedgeData<f64> {
        &self.corner_angles
    }
    /// The tail of face halfedge `h` in the layout of `face(h)`; `None` for a boundary halfedge.
    pub fn corner_position(&self, mesh: &HalfedgeMesh, h: HalfedgeId) -> Option<Vector2<f64>> {
        mesh.face(h)?;
        let h0 = HalfedgeId(h.0 - h.0 % 3);
        Some(match h.0 % 3 {
            0 => Vector2::zeros(),
            1 => Vector2::new(self.lengths[mesh.edge(h0)], 0.0),
            _ => {
                // Corner 2 lies at the corner angle of corner 0, at the length of halfedge 2.
                let (l, a) = (self.lengths[mesh.edge(mesh.prev(h0))], self.corner_angles[h0]);
                Vector2::new(l * a.cos(), l * a.sin())
            }
        })
    }
    /// The midpoint of face halfedge `h` in the layout of `face(h)`; `None` for a boundary halfedge.
    pub fn midpoint(&self, mesh: &HalfedgeMesh, h: HalfedgeId) -> Option<Vector2<f64>> {
        Some(0.5 * (self.corner_position(mesh, h)? + self.corner_position(mesh, mesh.next(h))?))
    }
}
