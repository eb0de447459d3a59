//! The intrinsic route: a flat cone metric that lives on an intrinsic (flipped) triangulation of
//! the input's vertices — the flat cone metric solved with Delaunay flips, or a metric
//! compensated with flips — as a [`FlatTriangulation`] for the layout, and the map of its points
//! onto the input surface through [`IntrinsicLocator`].
//!
//! The intrinsic triangulation keeps the input's vertex ids; its faces become the flat
//! triangulation's faces in the same order with the same corners, so a point `(face, bary)` of
//! the layout is the intrinsic point `(face, bary)` of the locator. Its edges may be self-loops
//! or join the same two vertices twice, so the connectivity is glued from the triangles' sides
//! ([`HalfedgeMesh::from_gluing`]) rather than read from a vertex-indexed triangle list.
//!
//! Input faces that fold in the metric carry no affine map to 3D; an output vertex is located
//! from the corner of its intrinsic triangle nearest to it, and when that segment meets a folded
//! face, from the triangle's other corners ([`IntrinsicLocator::locate_around_folds`]). A vertex
//! that every corner reaches only through folded faces is refused
//! ([`RemeshError::Locate`], naming the folded face): placing it anyway would need a map the
//! metric does not give, and a guessed one would hide a wrong vertex.

use crate::RemeshError;
use crate::flat::{FlatTriangulation, SurfaceMap};
use crate::locate::{IntrinsicLocator, IntrinsicPoint};
use metrosy_mesh::nalgebra::Point3;
use metrosy_mesh::{EdgeData, FaceId, HalfedgeMesh};
use metrosy_metric::IntrinsicTriangulation;

impl FlatTriangulation {
    /// The flat triangulation of an intrinsic triangulation at vertex-scaling factors `u`
    /// (lengths [`IntrinsicTriangulation::length`]): face `f` is intrinsic face `f` with the
    /// same corners; `max_residual` is the metric's `max |K̂ − K|`.
    pub fn from_intrinsic(tri: &IntrinsicTriangulation, u: &[f64], max_residual: f64) -> Result<Self, RemeshError> {
        if u.len() != tri.num_vertices() {
            return Err(RemeshError::LengthCount { got: u.len(), expected: tri.num_vertices() });
        }
        let nf = tri.num_faces();
        // Intrinsic halfedge → side 3f + i of the glued mesh.
        let mut side = vec![u32::MAX; 2 * tri.num_edges()];
        let mut corners = Vec::with_capacity(nf);
        for f in 0..nf {
            let hs = tri.face_halfedges(f);
            for (i, &h) in hs.iter().enumerate() {
                side[h as usize] = (3 * f + i) as u32;
            }
            corners.push(tri.face_vertices(f).map(|v| v as u32));
        }
        let mut twin = vec![u32::MAX; 3 * nf];
        let mut edge_of_side = vec![0usize; 3 * nf];
        for f in 0..nf {
            for (i, &h) in tri.face_halfedges(f).iter().enumerate() {
                twin[3 * f + i] = side[(h ^ 1) as usize];
                edge_of_side[3 * f + i] = (h >> 1) as usize;
            }
        }
        // A boundary edge leaves a side without a twin: the glued surface refuses it.
        let connectivity = HalfedgeMesh::from_gluing(tri.num_vertices(), &corners, twin)?;
        let lengths = EdgeData::from_vec(
            connectivity.edges().map(|e| tri.length(edge_of_side[connectivity.edge_halfedge(e).index()], u)).collect(),
        );
        Self::new(connectivity, lengths, max_residual)
    }
}

/// The input surface as seen from an intrinsic triangulation: [`SurfaceMap`] by
/// [`IntrinsicLocator::locate_around_folds`], for a [`FlatTriangulation::from_intrinsic`] of the
/// same triangulation.
#[derive(Clone, Debug)]
pub struct LocatedSurface {
    locator: IntrinsicLocator,
}

impl LocatedSurface {
    /// The surface map of the triangulation `locator` was made from.
    pub fn new(locator: IntrinsicLocator) -> Self {
        Self { locator }
    }

    /// The locator.
    pub fn locator(&self) -> &IntrinsicLocator {
        &self.locator
    }
}

impl SurfaceMap for LocatedSurface {
    fn position(&self, face: FaceId, bary: [f64; 3]) -> Result<Point3<f64>, RemeshError> {
        let p = self.locator.locate_around_folds(IntrinsicPoint { face: face.index(), bary })?;
        Ok(self.locator.position(&p)?)
    }
    fn vertex(&self, v: metrosy_mesh::VertexId) -> Option<Point3<f64>> {
        self.locator.vertex_position(v)
    }
}
