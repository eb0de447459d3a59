//! Where a point of an intrinsic triangulation lies on the input surface (and back).
//!
//! A flat cone metric found with intrinsic flips ([`metrosy_metric::vertex_scaling`] by default)
//! lives on an intrinsic triangulation of the input's vertices. The metric crate carries it back
//! by giving each input edge its *chord*: the straight segment its normal path develops to in
//! the strip of intrinsic triangles it crosses. The input triangles with the chords as sides then
//! carry the same flat cone metric, and the map to the surface in 3D is, on each of them, the
//! affine map onto the input face. So a point of an intrinsic triangle lies on the input surface
//! where it lies among the chord triangles: [`IntrinsicLocator::locate`] writes the point as a
//! straight segment from a corner of its intrinsic triangle (no cone on it: a triangle is flat
//! inside), leaves that corner in the same direction among the input faces (directions at a
//! vertex compared through the chords' angles, [`metrosy_metric::IntrinsicTriangulation::input_chords`]) and
//! traces the segment across input faces laid out with chord lengths. The reverse,
//! [`IntrinsicLocator::locate_intrinsic`], traces from an input face's corner across intrinsic
//! triangles. (This is the common subdivision of Gillespie, Sharp and Crane 2021, evaluated
//! point by point instead of stored.)
//!
//! Input faces whose chords fold ([`metrosy_metric::ConeMetric::folded_faces`]) carry no affine
//! map: a point whose segment meets one is refused ([`LocateError::FoldedInputFace`], naming
//! it); every other point is located ([`IntrinsicLocator::folded_faces`] lists them).

mod sheet;

use metrosy_mesh::{FaceId, HalfedgeMesh, SurfaceMesh};
use metrosy_metric::{ConeMetric, IntrinsicTriangulation};
use nalgebra::Point3;
use sheet::{NONE, Sheet, SheetError};

/// A point on the input surface: an input face and barycentric coordinates over
/// `face_vertices(face)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The input face.
    pub face: FaceId,
    /// Barycentric coordinates over the face's vertices, in order (non-negative, sum 1).
    pub bary: [f64; 3],
}

/// A point of the intrinsic triangulation: a face index of
/// [`IntrinsicTriangulation`] and barycentric coordinates over its `face_vertices`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntrinsicPoint {
    /// The intrinsic face (`0..num_faces()`).
    pub face: usize,
    /// Barycentric coordinates over the face's vertices, in order (non-negative, sum 1).
    pub bary: [f64; 3],
}

/// Why a point could not be located.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LocateError {
    /// The metric and the mesh do not match.
    #[error("the metric has {got} factors or lengths for a mesh with {expected}")]
    SizeMismatch {
        /// Count in the metric.
        got: usize,
        /// Count in the mesh.
        expected: usize,
    },
    /// An intrinsic face with invalid lengths.
    #[error("intrinsic face {face} is not a valid triangle at the metric's factors")]
    InvalidIntrinsicTriangle {
        /// The intrinsic face.
        face: usize,
    },
    /// The point lies in or behind an input face whose chords do not make a positive triangle
    /// that fits between its sides' directions: the metric does not carry that face affinely.
    #[error(
        "input {face} folds in the metric (its chords make no positive triangle): the point cannot be located through it"
    )]
    FoldedInputFace {
        /// The input face.
        face: FaceId,
    },
    /// A face index beyond the triangulation.
    #[error("face {face} is out of range ({faces} faces)")]
    FaceOutOfRange {
        /// The index given.
        face: usize,
        /// Faces of the triangulation.
        faces: usize,
    },
    /// Barycentric coordinates that are not finite, negative beyond round-off, or do not sum to 1.
    #[error("barycentric coordinates {bary:?} are not a point of the triangle")]
    InvalidBarycentric {
        /// The coordinates given.
        bary: [f64; 3],
    },
    /// The traced segment left the surface through a boundary or did not end (starting in the
    /// given face of the triangulation it started from).
    #[error("the segment to the point of face {face} could not be traced")]
    TraceFailed {
        /// The face the point was given in.
        face: usize,
    },
}

/// Locates points of an intrinsic triangulation on the input surface and back.
#[derive(Clone, Debug)]
pub struct IntrinsicLocator {
    /// `None` when the metric lives on the input triangulation itself (then locating is the
    /// identity).
    sheets: Option<(Sheet, Sheet)>,
    positions: Vec<Point3<f64>>,
    triangles: Vec<[usize; 3]>,
    folded: Vec<FaceId>,
}

impl IntrinsicLocator {
    /// The locator of a metric's intrinsic triangulation ([`ConeMetric::intrinsic`]); a metric
    /// without one (solved on the input triangulation) locates every point where it is.
    pub fn new(mesh: &SurfaceMesh, metric: &ConeMetric) -> Result<Self, LocateError> {
        match &metric.intrinsic {
            Some(tri) => Self::from_triangulation(mesh, tri, metric.u.as_slice()),
            None => {
                Ok(Self { sheets: None, positions: positions(mesh), triangles: triangles(mesh), folded: Vec::new() })
            }
        }
    }

    /// The locator of an intrinsic triangulation at vertex-scaling factors `u` (lengths
    /// `e^{(λ_e + u_i + u_j)/2}`, as [`IntrinsicTriangulation::length`]).
    pub fn from_triangulation(
        mesh: &SurfaceMesh,
        tri: &IntrinsicTriangulation,
        u: &[f64],
    ) -> Result<Self, LocateError> {
        if u.len() != mesh.num_vertices() || tri.num_vertices() != mesh.num_vertices() {
            return Err(LocateError::SizeMismatch { got: u.len(), expected: mesh.num_vertices() });
        }
        if tri.num_edges() != mesh.num_edges() {
            return Err(LocateError::SizeMismatch { got: tri.num_edges(), expected: mesh.num_edges() });
        }
        let intrinsic = intrinsic_sheet(tri, u)?;
        let chords = tri.input_chords(u);
        let input = input_sheet(mesh, &intrinsic, &chords);
        let folded = (0..input.blocked.len()).filter(|&f| input.blocked[f]).map(FaceId::new).collect();
        Ok(Self { sheets: Some((intrinsic, input)), positions: positions(mesh), triangles: triangles(mesh), folded })
    }

    /// The input faces that fold in the metric (no point is located in them).
    pub fn folded_faces(&self) -> &[FaceId] {
        &self.folded
    }

    /// Where the intrinsic point lies on the input surface.
    pub fn locate(&self, point: IntrinsicPoint) -> Result<SurfacePoint, LocateError> {
        let bary = check_bary(point.bary)?;
        let Some((intrinsic, input)) = &self.sheets else {
            check_face(point.face, self.triangles.len())?;
            return Ok(SurfacePoint { face: FaceId::new(point.face), bary });
        };
        check_face(point.face, intrinsic.face_halfedge.len())?;
        let (v, theta, r) = intrinsic.polar(point.face, bary);
        let (f, b) = input.trace(v, theta, r).map_err(|e| trace_error(e, point.face))?;
        Ok(SurfacePoint { face: FaceId::new(f), bary: b })
    }

    /// [`IntrinsicLocator::locate`], but a segment that meets a folded input face is tried
    /// again from the intrinsic triangle's other corners (by decreasing weight): a point in a
    /// fold-free part of the surface is then found even when a folded face lies between it and
    /// its nearest corner. A point that every corner's segment reaches only through folded faces
    /// (in particular a point inside a folded face) is refused with the folded face met from the
    /// nearest corner.
    pub fn locate_around_folds(&self, point: IntrinsicPoint) -> Result<SurfacePoint, LocateError> {
        let first = match self.locate(point) {
            Err(e @ LocateError::FoldedInputFace { .. }) => e,
            other => return other,
        };
        let Some((intrinsic, input)) = &self.sheets else { return Err(first) };
        let bary = check_bary(point.bary)?;
        let mut order = [0, 1, 2];
        order.sort_by(|&a, &b| bary[b].total_cmp(&bary[a]));
        for &k in &order[1..] {
            let (v, theta, r) = intrinsic.polar_from(point.face, bary, k);
            if let Ok((f, b)) = input.trace(v, theta, r) {
                return Ok(SurfacePoint { face: FaceId::new(f), bary: b });
            }
        }
        Err(first)
    }

    /// Where the point of the input surface lies in the intrinsic triangulation.
    pub fn locate_intrinsic(&self, point: SurfacePoint) -> Result<IntrinsicPoint, LocateError> {
        let bary = check_bary(point.bary)?;
        let face = point.face.index();
        let Some((intrinsic, input)) = &self.sheets else {
            check_face(face, self.triangles.len())?;
            return Ok(IntrinsicPoint { face, bary });
        };
        check_face(face, input.face_halfedge.len())?;
        if input.blocked[face] {
            return Err(LocateError::FoldedInputFace { face: point.face });
        }
        let (v, theta, r) = input.polar(face, bary);
        let (f, b) = intrinsic.trace(v, theta, r).map_err(|_| LocateError::TraceFailed { face })?;
        Ok(IntrinsicPoint { face: f, bary: b })
    }

    /// The input vertex `v`'s position (`None` beyond the mesh): where every intrinsic point at
    /// vertex `v` lies.
    pub fn vertex_position(&self, v: metrosy_mesh::VertexId) -> Option<Point3<f64>> {
        self.positions.get(v.index()).copied()
    }

    /// The 3D position of a point of the input surface.
    pub fn position(&self, point: &SurfacePoint) -> Result<Point3<f64>, LocateError> {
        check_face(point.face.index(), self.triangles.len())?;
        let t = self.triangles[point.face.index()];
        let b = point.bary;
        Ok(Point3::from(
            self.positions[t[0]].coords * b[0]
                + self.positions[t[1]].coords * b[1]
                + self.positions[t[2]].coords * b[2],
        ))
    }

    /// The 3D position of an intrinsic point ([`IntrinsicLocator::locate`], then
    /// [`IntrinsicLocator::position`]).
    pub fn intrinsic_position(&self, point: IntrinsicPoint) -> Result<Point3<f64>, LocateError> {
        self.position(&self.locate(point)?)
    }
}

/// The input faces that fold in the metric of `tri` at factors `u` (their chords make no positive
/// triangle fitting between their sides' directions); empty if the intrinsic triangulation is
/// itself invalid.
pub(crate) fn folded_input_faces(mesh: &HalfedgeMesh, tri: &IntrinsicTriangulation, u: &[f64]) -> Vec<FaceId> {
    let Ok(intrinsic) = intrinsic_sheet(tri, u) else { return Vec::new() };
    let input = input_sheet(mesh, &intrinsic, &tri.input_chords(u));
    (0..input.blocked.len()).filter(|&f| input.blocked[f]).map(FaceId::new).collect()
}

/// A trace among input faces that failed, for a point given in intrinsic face `face`.
fn trace_error(e: SheetError, face: usize) -> LocateError {
    match e {
        SheetError::Blocked(f) if f != usize::MAX => LocateError::FoldedInputFace { face: FaceId::new(f) },
        _ => LocateError::TraceFailed { face },
    }
}

fn positions(mesh: &SurfaceMesh) -> Vec<Point3<f64>> {
    mesh.vertices().map(|v| *mesh.position(v)).collect()
}

fn triangles(mesh: &HalfedgeMesh) -> Vec<[usize; 3]> {
    mesh.faces().map(|f| mesh.face_vertices(f).map(|v| v.index())).collect()
}

fn check_face(face: usize, faces: usize) -> Result<(), LocateError> {
    if face < faces { Ok(()) } else { Err(LocateError::FaceOutOfRange { face, faces }) }
}

/// Coordinates within round-off of the triangle, clamped into it and renormalized.
fn check_bary(bary: [f64; 3]) -> Result<[f64; 3], LocateError> {
    let sum: f64 = bary.iter().sum();
    if !(bary.iter().all(|b| b.is_finite() && *b >= -1e-12) && (sum - 1.0).abs() <= 1e-9) {
        return Err(LocateError::InvalidBarycentric { bary });
    }
    let clamped = bary.map(|b| b.max(0.0));
    let s: f64 = clamped.iter().sum();
    Ok(clamped.map(|b| b / s))
}

/// The intrinsic triangulation as a sheet with its own angular coordinates.
fn intrinsic_sheet(tri: &IntrinsicTriangulation, u: &[f64]) -> Result<Sheet, LocateError> {
    let nh = 2 * tri.num_edges();
    let hs = 0..nh as u32;
    let mut sheet = Sheet::new(
        tri.num_vertices(),
        hs.clone().map(|h| tri.next_halfedge(h)).collect(),
        hs.clone().map(|h| h ^ 1).collect(),
        hs.clone().map(|h| tri.halfedge_tail(h) as u32).collect(),
        hs.clone().map(|h| tri.halfedge_face(h).map_or(NONE, |f| f as u32)).collect(),
        (0..tri.num_faces()).map(|f| tri.face_halfedges(f)[0]).collect(),
        hs.map(|h| tri.length((h >> 1) as usize, u)).collect(),
    );
    if let Some(face) = sheet.blocked.iter().position(|&b| b) {
        return Err(LocateError::InvalidIntrinsicTriangle { face });
    }
    sheet.walk_coordinates();
    Ok(sheet)
}

/// How far an input face's corner may miss the gap between its sides' chord directions (the
/// rounding of the developments) before it counts as folded.
const CORNER_TOLERANCE: f64 = 1e-8;

/// The input triangulation with chord lengths, its directions taken from the chords' starts;
/// folded faces blocked.
fn input_sheet(mesh: &HalfedgeMesh, intrinsic: &Sheet, chords: &[(f64, [metrosy_metric::ChordStart; 2])]) -> Sheet {
    let hs: Vec<metrosy_mesh::HalfedgeId> = mesh.halfedges().collect();
    let mut sheet = Sheet::new(
        mesh.num_vertices(),
        hs.iter().map(|&h| mesh.next(h).index() as u32).collect(),
        hs.iter().map(|&h| mesh.twin(h).index() as u32).collect(),
        hs.iter().map(|&h| mesh.tail(h).index() as u32).collect(),
        hs.iter().map(|&h| mesh.face(h).map_or(NONE, |f| f.index() as u32)).collect(),
        mesh.faces().map(|f| mesh.face_halfedges(f)[0].index() as u32).collect(),
        hs.iter().map(|&h| chords[mesh.edge(h).index()].0).collect(),
    );
    let start = |h: u32| {
        let h = metrosy_mesh::HalfedgeId::new(h as usize);
        let e = mesh.edge(h);
        chords[e.index()].1[usize::from(mesh.edge_halfedge(e) != h)]
    };
    sheet.set_coordinates(intrinsic, start, CORNER_TOLERANCE);
    sheet
}
