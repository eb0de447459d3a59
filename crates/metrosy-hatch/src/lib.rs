//! Pen-and-ink hatching of surfaces along a designed cross field (the paper's §5 and Figs.
//! 14–15, after Hertzmann and Zorin 2000, "Illustrating smooth surfaces").
//!
//! The tone of every surface point is its Lambertian darkness under a light ([`tone`]);
//! highlights get no strokes, mid tones one family of hatches along one of the cross field's
//! directions, dark tones a second family across it ([`families`]), with density and width set
//! so that ink coverage follows tone. Strokes are evenly spaced streamlines of the field
//! (Jobard–Lefer 1997, separation from tone, measured on the picture), traced on the surface face
//! by face, stopped away from singularities, where hidden (depth buffer), at silhouettes and at a
//! bounded length, and tapered. Smooth silhouettes and boundaries outline the shape
//! ([`silhouette`]). [`curvature`] edits a field so that the hatches follow the principal
//! directions without moving a singularity.
//!
//! ```
//! use metrosy_hatch::{HatchOptions, hatch};
//! use metrosy_mesh::shapes;
//! use metrosy_render::RenderOptions;
//! use metrosy_rosy::{MetricView, TopologyReport};
//! use metrosy_rosy::propagate::{PropagationOptions, parallel_field};
//!
//! let sphere = shapes::icosphere(3);
//! let metric = MetricView::of_embedding(&sphere).unwrap();
//! let field = parallel_field(&sphere, metric.connection(), 4, &PropagationOptions::default()).unwrap().field;
//! let singular: Vec<_> =
//!     TopologyReport::new(&sphere, &field, &metric).unwrap().singularities.iter().map(|s| s.vertex).collect();
//! let options = HatchOptions::default().with_render(RenderOptions::default().with_size(320, 160));
//! let hatching = hatch(&sphere, &field, &singular, &options).unwrap();
//! assert!(hatching.hatches().count() > 10);
//! assert!(hatching.svg().starts_with("<svg"));
//! assert_eq!(hatching.image().width, 320);
//! ```

// Unit-test builds see the dev-dependencies too, which the library does not use: lint the library alone.
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

pub mod curvature;
pub mod families;
mod hatching;
mod options;
mod raster;
pub mod silhouette;
mod spacing;
mod stroke;
mod svg;
pub mod tone;
mod trace;
mod visibility;

pub use curvature::{FollowedCurvature, PrincipalDirections, follow_curvature, principal_directions};
pub use options::HatchOptions;
pub use raster::InkBuffer;
pub use stroke::{Stroke, StrokeKind};
pub use svg::strokes_svg;

use metrosy_mesh::{SurfaceMesh, VertexId};
use metrosy_render::{Camera, DepthBuffer, Image, RenderError, cameras, depth_buffer};
use metrosy_rosy::editor::EditorError;
use metrosy_rosy::field::FieldError;
use metrosy_rosy::{MetricView, RosyField};

/// Why hatching (or editing for it) failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HatchError {
    /// An option is out of range.
    #[error("hatching option {name} = {value} is out of range")]
    Option {
        /// The option.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// Hatching needs a cross field (N = 4).
    #[error("hatching needs a cross field (N = 4); this field has N = {n}")]
    Order {
        /// The field's N.
        n: u32,
    },
    /// A singular vertex is not a vertex of the mesh.
    #[error("singular vertex {vertex} is not a vertex of the mesh ({vertices} vertices)")]
    Vertex {
        /// The vertex.
        vertex: VertexId,
        /// Vertices of the mesh.
        vertices: usize,
    },
    /// The field does not fit the mesh.
    #[error(transparent)]
    Field(#[from] FieldError),
    /// The picture cannot be made.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// The mesh's embedding has no connection (degenerate faces).
    #[error("the mesh's geometry: {0}")]
    Geometry(String),
    /// The editor refused.
    #[error(transparent)]
    Editor(#[from] EditorError),
}

/// A hatched picture: the strokes on the picture, with the cameras and the depth buffer they
/// were cut against, and the target tone of every pixel.
#[derive(Clone, Debug)]
pub struct Hatching {
    /// Picture width in pixels.
    pub width: usize,
    /// Picture height in pixels.
    pub height: usize,
    /// The views, side by side.
    pub cameras: Vec<Camera>,
    /// The depth buffer of the surface.
    pub depth: DepthBuffer,
    /// Every stroke: hatches, then outlines.
    pub strokes: Vec<Stroke>,
    /// Target darkness (0 white … 1 black) of the surface at every pixel, NaN off the surface.
    pub tone: Vec<f32>,
}

impl Hatching {
    /// The hatches (not the outlines).
    pub fn hatches(&self) -> impl Iterator<Item = &Stroke> {
        self.strokes.iter().filter(|s| matches!(s.kind, StrokeKind::Hatch { .. }))
    }
    /// The SVG document: one path per stroke.
    pub fn svg(&self) -> String {
        strokes_svg(&self.strokes, self.width, self.height)
    }
    /// Ink coverage of every pixel with all strokes drawn.
    pub fn ink(&self) -> InkBuffer {
        let mut ink = InkBuffer::new(self.width, self.height);
        for s in &self.strokes {
            ink.draw(s);
        }
        ink
    }
    /// The picture: black strokes on white, anti-aliased.
    pub fn image(&self) -> Image {
        self.ink().to_image()
    }
}

/// The faces with a vertex within `radius` of a vertex of `singular` (in space, searched
/// through the edge graph from each singular vertex).
pub(crate) fn near_singularities(
    mesh: &SurfaceMesh,
    singular: &[VertexId],
    radius: f64,
) -> Result<Vec<bool>, HatchError> {
    let mut blocked = vec![false; mesh.num_faces()];
    let mut mark = vec![u32::MAX; mesh.num_vertices()];
    for (i, &s) in singular.iter().enumerate() {
        if s.index() >= mesh.num_vertices() {
            return Err(HatchError::Vertex { vertex: s, vertices: mesh.num_vertices() });
        }
        let centre = *mesh.position(s);
        let mut stack = vec![s];
        mark[s.index()] = i as u32;
        while let Some(v) = stack.pop() {
            for f in mesh.vertex_faces(v) {
                blocked[f.index()] = true;
            }
            for w in mesh.vertex_neighbors(v) {
                if mark[w.index()] != i as u32 && (mesh.position(w) - centre).norm() < radius {
                    mark[w.index()] = i as u32;
                    stack.push(w);
                }
            }
        }
    }
    Ok(blocked)
}

/// Hatches `mesh` along the cross field `field`, whose singular vertices are `singular` (the
/// strokes keep away from them).
pub fn hatch(
    mesh: &SurfaceMesh,
    field: &RosyField,
    singular: &[VertexId],
    options: &HatchOptions,
) -> Result<Hatching, HatchError> {
    if let Some((name, value)) = options.invalid() {
        return Err(HatchError::Option { name, value });
    }
    if field.n() != 4 {
        return Err(HatchError::Order { n: field.n() });
    }
    field.check_mesh(mesh)?;
    let cams = cameras(mesh, &options.render)?;
    let (width, height) = (options.render.width as usize, options.render.height as usize);
    let depth = depth_buffer(mesh, &cams, width, height);
    let metric = MetricView::of_embedding(mesh).map_err(|e| HatchError::Geometry(e.to_string()))?;
    let diag = mesh.bounding_diagonal();
    let blocked = near_singularities(mesh, singular, options.singularity_distance * diag)?;
    let normals = mesh.vertex_normals().into_vec();
    let surface = trace::Surface::new(mesh, field, &metric, normals.clone(), blocked);
    let first = families::first_family(mesh, field, &metric);
    let ctx = hatching::Context {
        surface: &surface,
        first: &first,
        tone: tone::ToneMap::new(options),
        options,
        tolerance: options.depth_tolerance * diag,
    };
    // A smooth silhouette lies up to about a face away from the mesh's contour edges, where the
    // front faces next to it can be in front of it: outlines get a tolerance of that size.
    let lengths = mesh.edge_lengths();
    let mean_edge = lengths.as_slice().iter().sum::<f64>() / lengths.len().max(1) as f64;
    let outline_tolerance = ctx.tolerance.max(1.5 * mean_edge);
    let mut strokes = Vec::new();
    let mut outlines = Vec::new();
    for camera in &cams {
        strokes.extend(hatching::hatch_view(&ctx, camera, &depth));
        if options.outlines {
            outlines.extend(silhouette::outlines(
                mesh,
                &normals,
                camera,
                &depth,
                outline_tolerance,
                1.5 * options.stroke_width,
                options.crease_angle,
            ));
        }
    }
    strokes.extend(outlines);
    let tone = pixel_tones(mesh, &surface, &cams, &depth, options);
    Ok(Hatching { width, height, cameras: cams, depth, strokes, tone })
}

/// The target darkness at every pixel from the interpolated normal of the visible face.
fn pixel_tones(
    mesh: &SurfaceMesh,
    surface: &trace::Surface<'_>,
    cams: &[Camera],
    depth: &DepthBuffer,
    options: &HatchOptions,
) -> Vec<f32> {
    let mut tone = vec![f32::NAN; depth.width * depth.height];
    for camera in cams {
        let light = hatching::light_of(camera, options.light);
        let (x0, y0, w, h) = camera.viewport();
        for y in y0.max(0.0) as usize..((y0 + h) as usize).min(depth.height) {
            for x in x0.max(0.0) as usize..((x0 + w) as usize).min(depth.width) {
                let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                let Some((f, b)) = visibility::surface_under(mesh, camera, depth, px, py) else { continue };
                let Some(q) = surface.layout_point(f, b) else { continue };
                let Some(s) = surface.sample_at(f, q, 0.0) else { continue };
                tone[y * depth.width + x] = hatching::darkness(&s.normal, &camera.forward(), &light) as f32;
            }
        }
    }
    tone
}
