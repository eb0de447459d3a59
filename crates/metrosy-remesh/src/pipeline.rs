//! The whole remeshing pipeline: flat cone metric with lattice rotations (on the input
//! triangulation, intrinsic, or compensated: [`crate::route`]), cut, seamless layout,
//! quantization, extraction, measures.

use crate::compensation::Pull;
use crate::cut::Cut;
use crate::extract::{ExtractOptions, PolyMesh, extract};
use crate::flat::{FlatTriangulation, SurfaceMap};
use crate::lattice::Lattice;
use crate::layout::{LayoutOptions, SeamlessLayout};
use crate::locate::LocateError;
use crate::loop_turning::LoopTurning;
use crate::quantize::{QuantizeOptions, Quantized, quantize};
use crate::route::{RouteReport, RouteSurface, flat_metric_toward};
use crate::unfold::{self, UnfoldRound};
use crate::{RemeshError, measure};
use metrosy_mesh::refine::Refinement;
use metrosy_mesh::{FaceId, SurfaceMesh, VertexId, intrinsic};
use metrosy_metric::ConeSpec;
use std::time::Instant;

/// The largest number of output faces a size may ask for.
const MAX_FACES: f64 = 1e8;

/// The target edge length of the output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Size {
    /// Edge length `H`, in the input's units (the flat metric is scaled to the input's area).
    Length(f64),
    /// About this many output faces.
    Faces(usize),
}

/// Options of [`remesh`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct RemeshOptions {
    /// The lattice.
    pub lattice: Lattice,
    /// The output's size.
    pub size: Size,
    /// Largest `max |K̂ − K|` of the flat metric accepted.
    pub metric_limit: f64,
    /// Layout options.
    pub layout: LayoutOptions,
    /// Quantization options (its size is set from [`RemeshOptions::size`]).
    pub quantize: QuantizeOptions,
    /// Extraction options.
    pub extract: ExtractOptions,
    /// Samples per side of the Hausdorff distance (0: not measured).
    pub hausdorff_samples: usize,
    /// The flat metric pulled from conformal toward the input's lengths
    /// ([`crate::compensation::pull`]); `None` keeps the conformal cone metric.
    pub pull: Option<Pull>,
}

impl RemeshOptions {
    /// Quads, about 1000 faces, metric within 1e-9, 20000 Hausdorff samples.
    pub const DEFAULT: Self = Self {
        lattice: Lattice::Square,
        size: Size::Faces(1000),
        metric_limit: 1e-9,
        layout: LayoutOptions::DEFAULT,
        quantize: QuantizeOptions::DEFAULT,
        extract: ExtractOptions::DEFAULT,
        hausdorff_samples: 20000,
        pull: None,
    };
    /// Sets [`RemeshOptions::lattice`].
    pub fn with_lattice(mut self, lattice: Lattice) -> Self {
        self.lattice = lattice;
        self
    }
    /// Sets [`RemeshOptions::size`].
    pub fn with_size(mut self, size: Size) -> Self {
        self.size = size;
        self
    }
    /// Sets [`RemeshOptions::metric_limit`].
    pub fn with_metric_limit(mut self, limit: f64) -> Self {
        self.metric_limit = limit;
        self
    }
    /// Sets [`RemeshOptions::layout`].
    pub fn with_layout(mut self, layout: LayoutOptions) -> Self {
        self.layout = layout;
        self
    }
    /// Sets [`RemeshOptions::quantize`].
    pub fn with_quantize(mut self, quantize: QuantizeOptions) -> Self {
        self.quantize = quantize;
        self
    }
    /// Sets how the quantization chooses its integers ([`QuantizeOptions::quantization`]).
    pub fn with_quantization(mut self, quantization: crate::quantize::Quantization) -> Self {
        self.quantize = self.quantize.with_quantization(quantization);
        self
    }
    /// Sets [`RemeshOptions::extract`].
    pub fn with_extract(mut self, extract: ExtractOptions) -> Self {
        self.extract = extract;
        self
    }
    /// Sets [`RemeshOptions::pull`].
    pub fn with_pull(mut self, pull: Option<Pull>) -> Self {
        self.pull = pull;
        self
    }
    /// Sets [`RemeshOptions::hausdorff_samples`].
    pub fn with_hausdorff_samples(mut self, n: usize) -> Self {
        self.hausdorff_samples = n;
        self
    }
}

impl Default for RemeshOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Seconds spent in each stage.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// Flat cone metric (and its scaling to the input's area).
    pub metric: f64,
    /// Cut and layout.
    pub layout: f64,
    /// Quantization.
    pub quantize: f64,
    /// Extraction.
    pub extract: f64,
    /// Measures.
    pub measure: f64,
    /// The rounds refused before an unfold ([`crate::unfold`]): their metric and stages up to the
    /// refusal (0 without one).
    pub unfold: f64,
}

/// A remesh and everything that made it.
#[derive(Clone, Debug)]
pub struct Remesh {
    /// The cones `(v, k)`, curvature `k · 2π/order`.
    pub cones: Vec<(VertexId, i32)>,
    /// The flat triangulation (the input's or an intrinsic one, scaled to the input's area).
    pub flat: FlatTriangulation,
    /// How the flat metric was made ([`remesh`]; `None` from [`remesh_flat`], which is given it).
    pub route: Option<RouteReport>,
    /// The seamless layout.
    pub layout: SeamlessLayout,
    /// The integer-grid map.
    pub quantized: Quantized,
    /// The output mesh.
    pub mesh: PolyMesh,
    /// The edge length `H` used (flat metric units = input units).
    pub size: f64,
    /// Measures of the output.
    pub measures: measure::Measures,
    /// Timings.
    pub timings: Timings,
    /// The input split where its faces folded in the metric ([`crate::unfold`]), if it was: the
    /// same surface, on whose faces the flat triangulation's vertices and the output lie; `None`
    /// when the remesh ran on the input itself.
    pub refinement: Option<Refinement>,
    /// The rounds of that refinement (empty without one).
    pub unfold: Vec<UnfoldRound>,
}

impl Remesh {
    /// The mesh the remesh ran on: `input`, or its [`Remesh::refinement`].
    pub fn surface<'a>(&'a self, input: &'a SurfaceMesh) -> &'a SurfaceMesh {
        self.refinement.as_ref().map_or(input, |r| &r.mesh)
    }
}

/// Remeshes `mesh` with the cones of `spec` on `options.lattice`: the flat cone metric on the
/// input triangulation when that works, else on an intrinsic triangulation with Delaunay flips,
/// and on genus ≥ 1 with cones compensated so that the handle loops turn by lattice rotations
/// ([`crate::route`]); output vertices are placed on the input surface by barycentric
/// interpolation or by point location through the intrinsic triangulation.
pub fn remesh(mesh: &SurfaceMesh, spec: &ConeSpec, options: &RemeshOptions) -> Result<Remesh, RemeshError> {
    remesh_with_loops(mesh, spec, &[], options)
}

/// [`remesh`] with the lattice frame's turning number prescribed along each of `loops` (dual
/// loops of `mesh`, e.g. a designed field's spec loops; [`crate::loop_turning`]): on genus ≥ 1
/// the compensation gives each its rotation, the remaining handle loops the nearest multiple.
/// Loops on genus 0, more than `2g`, dependent in homology, or with a turning number the lattice
/// or the compensation cannot reach are refused ([`crate::LoopTurningError`], naming the loop).
pub fn remesh_with_loops(
    mesh: &SurfaceMesh,
    spec: &ConeSpec,
    loops: &[LoopTurning],
    options: &RemeshOptions,
) -> Result<Remesh, RemeshError> {
    check_surface(mesh.connectivity())?;
    let cones = options.lattice.check_spec(spec)?;
    if let Some(&(vertex, k)) = cones.iter().find(|c| options.lattice.cone_valence(c.1) < 2) {
        return Err(RemeshError::ConeValence { vertex, k, valence: options.lattice.cone_valence(k) });
    }
    let mut refinement: Option<Refinement> = None;
    let mut rounds = Vec::new();
    let started = Instant::now();
    loop {
        let t0 = Instant::now();
        let (current, current_spec) = match &refinement {
            None => (mesh, None),
            Some(r) => (&r.mesh, Some(unfold::spec_on(spec, &r.mesh)?)),
        };
        let spec = current_spec.as_ref().unwrap_or(spec);
        let routed = flat_metric_toward(
            current,
            spec,
            options.lattice,
            !cones.is_empty(),
            options.metric_limit,
            loops,
            options.pull.as_ref(),
        )?;
        let metric = t0.elapsed().as_secs_f64();
        let folded: Vec<FaceId> = match &routed.surface {
            RouteSurface::Located(s) => s.locator().folded_faces().to_vec(),
            RouteSurface::Input(_) => Vec::new(),
        };
        match remesh_flat(current, routed.flat, &routed.surface, &cones, options) {
            Ok(mut r) => {
                r.timings.metric += metric;
                r.timings.unfold = (t0 - started).as_secs_f64();
                r.route = Some(routed.report);
                r.unfold = rounds;
                r.refinement = refinement;
                return Ok(r);
            }
            // A vertex behind folded faces: the same surface, finer where it folds (crate::unfold).
            Err(e @ RemeshError::Locate(LocateError::FoldedInputFace { .. }))
                if loops.is_empty() && !folded.is_empty() && rounds.len() < unfold::MAX_UNFOLD_ROUNDS =>
            {
                let (next, split_edges) = unfold::split_further(mesh, refinement.as_ref(), &folded)?;
                rounds.push(UnfoldRound {
                    refusal: e.to_string(),
                    folded_faces: folded.len(),
                    split_edges,
                    faces_after: next.mesh.num_faces(),
                });
                refinement = Some(next);
            }
            Err(e) => return Err(e),
        }
    }
}

/// Remeshes from a given flat triangulation (the input's, or an intrinsic one with a compensated
/// metric), its points put on the surface by `surface`; `cones` are `(v, k)` of curvature
/// `k · 2π/order`, vertices of `flat` (which shares the input's vertices). The flat metric is
/// scaled to the input's area first, so that the size is in the input's units.
pub fn remesh_flat(
    mesh: &SurfaceMesh,
    mut flat: FlatTriangulation,
    surface: &dyn SurfaceMap,
    cones: &[(VertexId, i32)],
    options: &RemeshOptions,
) -> Result<Remesh, RemeshError> {
    check_surface(mesh.connectivity())?;
    check_surface(&flat.connectivity)?;
    let lattice = options.lattice;
    let cones = cones.to_vec();
    let t0 = Instant::now();
    let input_area: f64 = area(mesh.connectivity(), &mesh.edge_lengths())?;
    let flat_area = area(&flat.connectivity, &flat.lengths)?;
    let sigma = (input_area / flat_area).sqrt();
    flat.lengths.as_mut_slice().iter_mut().for_each(|l| *l *= sigma);
    let t1 = Instant::now();
    let vs: Vec<VertexId> = cones.iter().map(|c| c.0).collect();
    let cut = Cut::new(&flat.connectivity, &flat.lengths, &vs)?;
    let root = vs.first().and_then(|&v| flat.connectivity.vertex_faces(v).next()).unwrap_or(FaceId(0));
    let layout = SeamlessLayout::new(&flat, cut, lattice, root, &options.layout)?;
    let t2 = Instant::now();
    let cell = match lattice {
        Lattice::Square => 1.0,
        Lattice::Triangular => 3f64.sqrt() / 4.0,
    };
    let size = match options.size {
        Size::Length(h) => h,
        Size::Faces(n) => (input_area / (n.max(1) as f64 * cell)).sqrt(),
    };
    if !(size.is_finite() && size > 0.0) {
        return Err(RemeshError::Option { name: "size", value: size, range: "positive and finite" });
    }
    // The output has about area / (H² · cell) faces; refuse sizes that would not fit in memory.
    if input_area / (size * size * cell) > MAX_FACES {
        return Err(RemeshError::Option {
            name: "size",
            value: size,
            range: "large enough for at most 1e8 output faces",
        });
    }
    let quantized = quantize(&flat.connectivity, &layout, &vs, &options.quantize.with_size(size))?;
    let t3 = Instant::now();
    let poly = extract(&flat.connectivity, &layout, &quantized, &vs, surface, &options.extract)?;
    let t4 = Instant::now();
    crate::validate::validate(&poly, mesh, &cones, lattice, surface)?;
    let measures = measure::measure(mesh, &poly, lattice, size, options.hausdorff_samples);
    let t5 = Instant::now();
    let secs = |a: Instant, b: Instant| (b - a).as_secs_f64();
    let timings = Timings {
        metric: secs(t0, t1),
        layout: secs(t1, t2),
        quantize: secs(t2, t3),
        extract: secs(t3, t4),
        measure: secs(t4, t5),
        unfold: 0.0,
    };
    Ok(Remesh {
        cones,
        flat,
        route: None,
        layout,
        quantized,
        mesh: poly,
        size,
        measures,
        timings,
        refinement: None,
        unfold: Vec::new(),
    })
}

/// One closed component: boundaries and several components are refused, not trimmed.
fn check_surface(mesh: &metrosy_mesh::HalfedgeMesh) -> Result<(), RemeshError> {
    let loops = mesh.num_boundary_loops();
    if loops > 0 {
        return Err(RemeshError::Boundary { loops });
    }
    let count = mesh.components().components.len();
    if count != 1 {
        return Err(RemeshError::Components { count });
    }
    Ok(())
}

fn area(mesh: &metrosy_mesh::HalfedgeMesh, lengths: &metrosy_mesh::EdgeData<f64>) -> Result<f64, RemeshError> {
    let a = intrinsic::face_areas(mesh, lengths).map_err(|e| match e {
        metrosy_mesh::GeometryError::Triangle(t) => RemeshError::InvalidTriangle { face: t.face, lengths: t.lengths },
        _ => RemeshError::LengthCount { got: lengths.len(), expected: mesh.num_edges() },
    })?;
    Ok(a.as_slice().iter().sum())
}
