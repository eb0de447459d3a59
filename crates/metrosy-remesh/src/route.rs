//! Which flat cone metric the layout develops, and where its points lie on the input surface.
//!
//! - **Input triangulation**: the flat cone metric by vertex scaling without flips
//!   ([`FlatTriangulation::on_input`]); points are interpolated on the input faces.
//! - **Intrinsic**: when that needs flips (a triangle would degenerate), the same metric with
//!   Delaunay flips ([`Flips::Delaunay`]): it lives on [`metrosy_metric::ConeMetric::intrinsic`],
//!   and points go to the input surface through [`IntrinsicLocator`].
//! - **Compensated**: on genus ≥ 1 with cones the handle loops' rotations of a conformal metric
//!   are not lattice rotations (Theorem 3.5); the metric is compensated with flips
//!   ([`compensate_with_flips`], each loop to the nearest multiple of `2π/N`, or to the turning
//!   numbers given to [`flat_metric_with_loops`], [`crate::loop_turning`]), starting from the
//!   flat cone metric on the input triangulation when it exists and from the input's lengths
//!   otherwise (or when the first start does not converge), and laid out on the compensated
//!   intrinsic triangulation.
//!
//! A surface of genus ≥ 1 without cones needs no compensation: a flat metric without cones has
//! no rotational holonomy (with loop turning numbers given it takes the compensated route all the
//! same, so that they are checked and reported).

use crate::RemeshError;
use crate::compensation::{
    CompensationError, CompensationOptions, Pull, PullReport, compensate_with_flips, compensate_with_flips_toward,
};
use crate::flat::{FlatTriangulation, InputSurface, SurfaceMap};
use crate::intrinsic::LocatedSurface;
use crate::lattice::Lattice;
use crate::locate::IntrinsicLocator;
use crate::loop_turning::{LoopTurning, plan};
use metrosy_holonomy::{BasisOptions, DualLoop, HomologyBasis};
use metrosy_mesh::nalgebra::Point3;
use metrosy_mesh::{FaceId, HalfedgeId, SurfaceMesh};
use metrosy_metric::{ConeSpec, Flips, MetricError, NewtonOptions, vertex_scaling};

/// How the flat metric was made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum RouteKind {
    /// Vertex scaling on the input triangulation, no flips.
    InputTriangulation,
    /// Vertex scaling with Delaunay flips, on an intrinsic triangulation.
    Intrinsic,
    /// Metric compensation of the handle loops with flips, on an intrinsic triangulation.
    Compensated,
}

/// Where the compensation started.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum CompensationStart {
    /// The flat cone metric on the input triangulation.
    ConeMetric,
    /// The input's own edge lengths (the cone angles are solved for together with the loops).
    InputLengths,
}

/// What the route did, for the report.
#[derive(Clone, Debug, PartialEq)]
pub struct RouteReport {
    /// The route taken.
    pub kind: RouteKind,
    /// Why the input triangulation was not used (the error it gave), if it was tried and failed.
    pub input_refusal: Option<String>,
    /// `max |K̂ − K|` over every vertex, radians.
    pub max_angle_residual: f64,
    /// Handle loops compensated (0 unless [`RouteKind::Compensated`]).
    pub loops: usize,
    /// `max |hol(γ) − target|` over the handle loops (modulo 2π), radians; `None` without loops.
    pub max_loop_residual: Option<f64>,
    /// Each loop's rotation before compensation (as [`metrosy_holonomy::holonomy`] gives it) and
    /// after (reduced into (−π, π]), radians.
    pub loop_rotations: Vec<(f64, f64)>,
    /// Where the compensation started.
    pub compensation_start: Option<CompensationStart>,
    /// Newton steps of the metric solve or of the compensation.
    pub iterations: usize,
    /// Intrinsic flips (0 on the input triangulation).
    pub flips: usize,
    /// `max |Δ log ℓ|` of the compensation over the input edges (their chords), 0 otherwise.
    pub max_log_change: f64,
    /// Input faces that fold in the metric (no output vertex is located through them).
    pub folded_input_faces: usize,
    /// Per loop given a turning number ([`flat_metric_with_loops`]), in units of `2π/order`: the
    /// prescribed turning and the start metric's own `−τ(γ)` (the compensation's loops start
    /// with these, in this order).
    pub loop_turning: Vec<(i64, f64)>,
    /// The compensation's loops carried onto the laid-out triangulation: halfedges of
    /// [`Routed::flat`]'s connectivity crossed (the given loops first); empty on the other routes.
    pub layout_loops: Vec<Vec<HalfedgeId>>,
    /// The pull toward the input's lengths ([`flat_metric_toward`]) and what it did; `None`
    /// without one.
    pub pull: Option<(Pull, PullReport)>,
    /// Why a pull that was asked for was not made: it starts from the flat cone metric on the
    /// input triangulation (the conformal end of its aim), and there was none.
    pub pull_skipped: Option<String>,
}

/// The surface map of a route.
#[derive(Clone, Debug)]
pub enum RouteSurface<'a> {
    /// Barycentric interpolation on the input faces.
    Input(InputSurface<'a>),
    /// Point location through an intrinsic triangulation.
    Located(Box<LocatedSurface>),
}

impl SurfaceMap for RouteSurface<'_> {
    fn position(&self, face: FaceId, bary: [f64; 3]) -> Result<Point3<f64>, RemeshError> {
        match self {
            Self::Input(s) => s.position(face, bary),
            Self::Located(s) => s.position(face, bary),
        }
    }
    fn vertex(&self, v: metrosy_mesh::VertexId) -> Option<Point3<f64>> {
        match self {
            Self::Input(s) => s.vertex(v),
            Self::Located(s) => s.vertex(v),
        }
    }
}

/// The flat metric of a route, its surface map and its report.
#[derive(Debug)]
pub struct Routed<'a> {
    /// The flat triangulation to lay out.
    pub flat: FlatTriangulation,
    /// Where its points lie on the input.
    pub surface: RouteSurface<'a>,
    /// What was done.
    pub report: RouteReport,
}

/// The flat cone metric of `spec` with lattice rotations (module docs), within `limit` on the
/// cone angles and (for loops) the compensation's tolerance.
pub fn flat_metric<'a>(
    mesh: &'a SurfaceMesh,
    spec: &ConeSpec,
    lattice: Lattice,
    has_cones: bool,
    limit: f64,
) -> Result<Routed<'a>, RemeshError> {
    flat_metric_with_loops(mesh, spec, lattice, has_cones, limit, &[])
}

/// [`flat_metric`] whose compensation gives each of `loops` its turning number
/// ([`crate::loop_turning`]); the other handle loops go to the nearest multiple.
pub fn flat_metric_with_loops<'a>(
    mesh: &'a SurfaceMesh,
    spec: &ConeSpec,
    lattice: Lattice,
    has_cones: bool,
    limit: f64,
    loops: &[LoopTurning],
) -> Result<Routed<'a>, RemeshError> {
    flat_metric_toward(mesh, spec, lattice, has_cones, limit, loops, None)
}

/// [`flat_metric_with_loops`], with cones pulled toward the input's lengths by `pull` (the
/// compensated route on every genus, then [`crate::compensation::pull`]); `None` or a weight of
/// 0 is [`flat_metric_with_loops`]. The pull starts from the flat cone metric on the input
/// triangulation: where that needs flips (or its compensation does not converge), the metric
/// is the unpulled route's and [`RouteReport::pull_skipped`] says why.
pub fn flat_metric_toward<'a>(
    mesh: &'a SurfaceMesh,
    spec: &ConeSpec,
    lattice: Lattice,
    has_cones: bool,
    limit: f64,
    loops: &[LoopTurning],
    pull: Option<&Pull>,
) -> Result<Routed<'a>, RemeshError> {
    if !loops.is_empty() && mesh.genus() == 0 {
        return Err(crate::loop_turning::LoopTurningError::GenusZero { count: loops.len() }.into());
    }
    if let Some(p) = pull {
        p.check().map_err(RemeshError::Compensation)?;
    }
    let pull = pull.filter(|p| p.max_weight > 0.0 && has_cones);
    let on_input = FlatTriangulation::on_input(mesh, spec, limit);
    let skipped = match (&on_input, pull) {
        (Err(e), Some(_)) => Some(format!("no flat cone metric on the input triangulation to pull from ({e})")),
        _ => None,
    };
    if (mesh.genus() > 0 && (has_cones || !loops.is_empty())) || (pull.is_some() && on_input.is_ok()) {
        let mut routed = compensated(mesh, spec, lattice, on_input, limit, loops, has_cones, pull)?;
        if routed.report.pull_skipped.is_none() {
            routed.report.pull_skipped = skipped;
        }
        return Ok(routed);
    }
    let refusal = match on_input {
        Ok(flat) => {
            let report = RouteReport {
                kind: RouteKind::InputTriangulation,
                input_refusal: None,
                max_angle_residual: flat.max_residual,
                loops: 0,
                max_loop_residual: None,
                loop_rotations: Vec::new(),
                compensation_start: None,
                iterations: 0,
                flips: 0,
                max_log_change: 0.0,
                folded_input_faces: 0,
                loop_turning: Vec::new(),
                layout_loops: Vec::new(),
                pull: None,
                pull_skipped: None,
            };
            return Ok(Routed { flat, surface: RouteSurface::Input(InputSurface::new(mesh)), report });
        }
        Err(e @ RemeshError::IntrinsicRouteNeeded(_)) => e.to_string(),
        Err(e) => return Err(e),
    };
    let options = NewtonOptions::default().with_flips(Flips::Delaunay).with_tolerance(1e-12);
    let metric = vertex_scaling(mesh, &mesh.edge_lengths(), spec, &options).map_err(|e| match e {
        MetricError::Spec(s) => RemeshError::Spec(s),
        e => RemeshError::Metric(e),
    })?;
    if metric.max_residual.is_nan() || metric.max_residual > limit {
        return Err(RemeshError::MetricResidual { residual: metric.max_residual, limit });
    }
    let Some(tri) = metric.intrinsic.as_deref() else {
        return Err(RemeshError::Metric(MetricError::DegenerateTriangles {
            faces: metric.invalid_faces.clone(),
            residual: metric.max_residual,
            iterations: metric.iterations,
        }));
    };
    let flat = FlatTriangulation::from_intrinsic(tri, metric.u.as_slice(), metric.max_residual)?;
    let locator = IntrinsicLocator::new(mesh, &metric)?;
    let report = RouteReport {
        kind: RouteKind::Intrinsic,
        input_refusal: Some(refusal),
        max_angle_residual: metric.max_residual,
        loops: 0,
        max_loop_residual: None,
        loop_rotations: Vec::new(),
        compensation_start: None,
        iterations: metric.iterations,
        flips: tri.flips(),
        max_log_change: 0.0,
        folded_input_faces: locator.folded_faces().len(),
        loop_turning: Vec::new(),
        layout_loops: Vec::new(),
        pull: None,
        pull_skipped: skipped,
    };
    Ok(Routed { flat, surface: RouteSurface::Located(Box::new(LocatedSurface::new(locator))), report })
}

/// The compensated route: from the cone metric on the input if there is one, else (or if that
/// does not converge) from the input's lengths; pulled toward the input's lengths by `pull`.
#[allow(clippy::too_many_arguments)]
fn compensated<'a>(
    mesh: &'a SurfaceMesh,
    spec: &ConeSpec,
    lattice: Lattice,
    on_input: Result<FlatTriangulation, RemeshError>,
    limit: f64,
    given: &[LoopTurning],
    has_cones: bool,
    pull: Option<&Pull>,
) -> Result<Routed<'a>, RemeshError> {
    let input = mesh.edge_lengths();
    let asked = pull.is_some();
    let options = CompensationOptions::default().with_order(lattice.order());
    let input_refusal = on_input.as_ref().err().map(ToString::to_string);
    let mut starts = Vec::new();
    if let Ok(flat) = on_input {
        starts.push((CompensationStart::ConeMetric, flat.lengths));
    }
    starts.push((CompensationStart::InputLengths, input.clone()));
    let mut last: Option<CompensationError> = None;
    for (start, lengths) in starts {
        let basis = HomologyBasis::new(mesh, &lengths, &BasisOptions::default())?;
        let planned = plan(mesh, &lengths, &basis, given, lattice.order(), has_cones)?;
        let loops: Vec<DualLoop> = planned.loops;
        let (target, targets) = (spec.target(), &planned.targets);
        // Only the cone metric is a conformal end for the pull's aim.
        let pull = pull.filter(|_| start == CompensationStart::ConeMetric);
        let c = match pull {
            Some(p) => compensate_with_flips_toward(mesh, &lengths, &input, target, &loops, targets, &options, p),
            None => compensate_with_flips(mesh, &lengths, target, &loops, targets, &options),
        };
        let c = match c {
            Ok(c) => c,
            Err(e) => {
                last = Some(e);
                continue;
            }
        };
        if c.max_angle_residual > limit {
            return Err(RemeshError::MetricResidual { residual: c.max_angle_residual, limit });
        }
        let zeros = vec![0.0; mesh.num_vertices()];
        let flat = FlatTriangulation::from_intrinsic(&c.triangulation, &zeros, c.max_angle_residual)?;
        let locator = IntrinsicLocator::from_triangulation(mesh, &c.triangulation, &zeros)?;
        let initial = initial_rotations(mesh, &lengths, &loops);
        let report = RouteReport {
            kind: RouteKind::Compensated,
            input_refusal,
            max_angle_residual: c.max_angle_residual,
            loops: loops.len(),
            max_loop_residual: (!loops.is_empty()).then_some(c.max_loop_residual),
            loop_rotations: initial.into_iter().zip(c.loop_rotations.iter().copied()).collect(),
            compensation_start: Some(start),
            iterations: c.iterations,
            flips: c.flips,
            max_log_change: c.max_log_change,
            folded_input_faces: locator.folded_faces().len(),
            loop_turning: planned.turning,
            layout_loops: on_glued(&c.triangulation, &c.loops),
            pull: pull.zip(c.pull.clone()).map(|(p, r)| (*p, r)),
            pull_skipped: (asked && pull.is_none())
                .then(|| "the compensation did not converge from the flat cone metric: started from the input's lengths, not pulled".to_string()),
        };
        return Ok(Routed { flat, surface: RouteSurface::Located(Box::new(LocatedSurface::new(locator))), report });
    }
    Err(last.map_or(RemeshError::Quantization { reason: "no compensation start" }, RemeshError::Compensation))
}

/// Intrinsic loops (intrinsic halfedges) as halfedges of the glued mesh of
/// [`FlatTriangulation::from_intrinsic`] (side `3f + i` for the `i`-th halfedge of face `f`).
fn on_glued(tri: &metrosy_metric::IntrinsicTriangulation, loops: &[Vec<u32>]) -> Vec<Vec<HalfedgeId>> {
    let mut side = vec![0u32; 2 * tri.num_edges()];
    for f in 0..tri.num_faces() {
        for (i, &h) in tri.face_halfedges(f).iter().enumerate() {
            side[h as usize] = (3 * f + i) as u32;
        }
    }
    loops.iter().map(|l| l.iter().filter_map(|&h| side.get(h as usize)).map(|&s| HalfedgeId(s)).collect()).collect()
}

/// Each loop's rotation in the metric `lengths` (before compensation).
fn initial_rotations(mesh: &SurfaceMesh, lengths: &metrosy_mesh::EdgeData<f64>, loops: &[DualLoop]) -> Vec<f64> {
    let Ok(rho) = metrosy_holonomy::Connection::from_lengths(mesh, lengths) else { return Vec::new() };
    loops.iter().filter_map(|l| metrosy_holonomy::holonomy(&rho, l).ok()).collect()
}
