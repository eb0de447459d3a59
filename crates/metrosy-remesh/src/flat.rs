//! The flat cone triangulation the layout develops, and the hook that puts its points on the
//! input surface.
//!
//! A [`FlatTriangulation`] is a connectivity with flat-cone edge lengths: the input triangulation
//! when the metric needed no flips ([`FlatTriangulation::on_input`], [`Flips::None`]), or an
//! intrinsic triangulation of the input's vertices otherwise. A [`SurfaceMap`] maps a point
//! `(face, barycentric)` of that triangulation to 3D: [`InputSurface`] is barycentric
//! interpolation when the triangulation is the input's; an intrinsic triangulation brings its own
//! (point location on the input, `locate`).

use crate::RemeshError;
use metrosy_mesh::intrinsic::{face_lengths, triangle_angles};
use metrosy_mesh::nalgebra::Point3;
use metrosy_mesh::{EdgeData, FaceId, HalfedgeMesh, SurfaceMesh, VertexId};
use metrosy_metric::{ConeSpec, Flips, MetricError, NewtonOptions, vertex_scaling};

/// A triangulation with flat cone edge lengths (its vertices are the input's).
#[derive(Clone, Debug)]
pub struct FlatTriangulation {
    /// The connectivity.
    pub connectivity: HalfedgeMesh,
    /// Edge lengths in the flat cone metric, one per edge of `connectivity`.
    pub lengths: EdgeData<f64>,
    /// `max |K̂ − K|` of the metric.
    pub max_residual: f64,
}

/// Where a point of the flat triangulation lies on the input surface.
pub trait SurfaceMap {
    /// The 3D position of the point with barycentric coordinates `bary` (summing to 1) in `face`
    /// of the flat triangulation; an error names why the point has no place (e.g. it lies only
    /// behind input faces that fold in the metric).
    fn position(&self, face: FaceId, bary: [f64; 3]) -> Result<Point3<f64>, RemeshError>;
    /// Where vertex `v` of the flat triangulation lies, when the map knows it apart from
    /// [`SurfaceMap::position`] — the input's own vertex positions, for the maps onto the input
    /// surface — so that [`crate::validate`] can check each cone's output vertex against it;
    /// `None` (the default) for a map that does not say.
    fn vertex(&self, v: VertexId) -> Option<Point3<f64>> {
        let _ = v;
        None
    }
}

/// The identity correspondence: the flat triangulation is the input's, its points are
/// interpolated barycentrically on the input faces.
#[derive(Clone, Copy, Debug)]
pub struct InputSurface<'a> {
    mesh: &'a SurfaceMesh,
}

impl<'a> InputSurface<'a> {
    /// The correspondence of a flat metric on `mesh`'s own triangulation.
    pub fn new(mesh: &'a SurfaceMesh) -> Self {
        Self { mesh }
    }
}

impl SurfaceMap for InputSurface<'_> {
    fn position(&self, face: FaceId, bary: [f64; 3]) -> Result<Point3<f64>, RemeshError> {
        if face.index() >= self.mesh.num_faces() {
            return Err(RemeshError::Extraction { face, reason: "face beyond the input mesh" });
        }
        let [a, b, c] = self.mesh.face_vertices(face).map(|v| self.mesh.position(v).coords);
        Ok(Point3::from(a * bary[0] + b * bary[1] + c * bary[2]))
    }
    fn vertex(&self, v: VertexId) -> Option<Point3<f64>> {
        (v.index() < self.mesh.num_vertices()).then(|| *self.mesh.position(v))
    }
}

impl FlatTriangulation {
    /// A flat triangulation given by its connectivity and lengths, checked: one length per edge,
    /// every face a non-degenerate triangle.
    pub fn new(connectivity: HalfedgeMesh, lengths: EdgeData<f64>, max_residual: f64) -> Result<Self, RemeshError> {
        if lengths.len() != connectivity.num_edges() {
            return Err(RemeshError::LengthCount { got: lengths.len(), expected: connectivity.num_edges() });
        }
        for f in connectivity.faces() {
            let l = face_lengths(&connectivity, &lengths, f);
            match triangle_angles(l[0], l[1], l[2]) {
                Some(a) if a.iter().all(|&x| x > 0.0) => {}
                _ => return Err(RemeshError::InvalidTriangle { face: f, lengths: l }),
            }
        }
        Ok(Self { connectivity, lengths, max_residual })
    }

    /// The flat cone metric of `spec` on the input triangulation: vertex scaling without flips.
    /// Fails with [`RemeshError::IntrinsicRouteNeeded`] when that needs flips (a triangle would
    /// degenerate) or leaves an invalid face, and with [`RemeshError::MetricResidual`] when the
    /// metric misses the spec by more than `limit`.
    pub fn on_input(mesh: &SurfaceMesh, spec: &ConeSpec, limit: f64) -> Result<Self, RemeshError> {
        let options = NewtonOptions::default().with_flips(Flips::None).with_tolerance(1e-12);
        let metric = match vertex_scaling(mesh, &mesh.edge_lengths(), spec, &options) {
            Ok(m) => m,
            Err(e @ (MetricError::DegenerateTriangles { .. } | MetricError::NotConverged { .. })) => {
                return Err(RemeshError::IntrinsicRouteNeeded(e));
            }
            Err(MetricError::Spec(e)) => return Err(RemeshError::Spec(e)),
            Err(e) => return Err(RemeshError::Metric(e)),
        };
        if !metric.invalid_faces.is_empty() || !metric.folded_faces.is_empty() {
            let faces = if metric.invalid_faces.is_empty() { &metric.folded_faces } else { &metric.invalid_faces };
            return Err(RemeshError::IntrinsicRouteNeeded(MetricError::DegenerateTriangles {
                faces: faces.clone(),
                residual: metric.max_residual,
                iterations: metric.iterations,
            }));
        }
        if metric.max_residual.is_nan() || metric.max_residual > limit {
            return Err(RemeshError::MetricResidual { residual: metric.max_residual, limit });
        }
        match Self::new(mesh.connectivity().clone(), metric.lengths, metric.max_residual) {
            Err(RemeshError::InvalidTriangle { face, .. }) => {
                Err(RemeshError::IntrinsicRouteNeeded(MetricError::DegenerateTriangles {
                    faces: vec![face],
                    residual: metric.max_residual,
                    iterations: metric.iterations,
                }))
            }
            other => other,
        }
    }
}
