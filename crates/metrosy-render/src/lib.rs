//! A small software renderer for metrosy: a shaded mesh from automatic views, with streamlines,
//! loops and singularity markers, to PNG and SVG. No GPU and no system libraries.
//!
//! ```
//! use metrosy_mesh::shapes;
//! use metrosy_render::{render, Marker, RenderOptions, Rgba, Scene};
//!
//! let mesh = shapes::torus(3.0, 1.0, 32, 16);
//! let scene = Scene::new(&mesh).with_marker(Marker {
//!     position: *mesh.position(metrosy_mesh::VertexId(0)),
//!     color: Rgba::rgb(220, 40, 40),
//!     radius: 6.0,
//! });
//! let image = render(&scene, &RenderOptions::default().with_size(320, 160)).unwrap();
//! assert_eq!((image.width, image.height), (320, 160));
//! let png = image.to_png().unwrap();
//! assert_eq!(&png[1..4], b"PNG");
//! ```

// Unit-test builds see the dev-dependencies too, which the library does not use: lint the library alone.
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

mod camera;
mod depth;
mod image;
mod raster;
mod scene;
mod simplify;
mod surface;
mod svg;

pub use camera::{View, Views};
pub use depth::{Camera, DepthBuffer, cameras, depth_buffer};
pub use image::Image;
pub use scene::{Marker, Polyline, Rgba, Scene};
pub use surface::{BAND_ROWS, SurfaceImage};
pub use svg::{SvgSurface, render_svg};

use metrosy_mesh::SurfaceMesh;

/// What went wrong while rendering.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// The image would have no pixels or too many.
    #[error("image size {width}×{height} is not supported (each side must be 16 … 8192 pixels)")]
    Size {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// Supersampling factor outside 1 … 4.
    #[error("supersampling factor {0} is not supported (1 … 4)")]
    Supersample(u32),
    /// A scene drawn over a [`SurfaceImage`] of another mesh.
    #[error("the scene's mesh is not the mesh the surface image was rasterized from")]
    OtherMesh,
    /// The mesh has no faces to frame.
    #[error("nothing to draw: the mesh has no faces")]
    Empty,
    /// Encoding failed.
    #[error("PNG encoding failed: {0}")]
    Encode(String),
    /// Writing failed.
    #[error("cannot write {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The system's message.
        message: String,
    },
}

/// How to render: size, views, colours.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct RenderOptions {
    /// Output width in pixels (all views together).
    pub width: u32,
    /// Output height in pixels.
    pub height: u32,
    /// Which views, side by side.
    pub views: Views,
    /// Background colour.
    pub background: Rgba,
    /// Surface colour before shading.
    pub surface: Rgba,
    /// Supersampling factor per axis (anti-aliasing of the surface).
    pub supersample: u32,
    /// Empty border around the model, as a fraction of each viewport.
    pub margin: f64,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl RenderOptions {
    /// The defaults: 1600×800, automatic views, white background, supersampling 2.
    pub const DEFAULT: Self = Self {
        width: 1600,
        height: 800,
        views: Views::Auto,
        background: Rgba::rgb(255, 255, 255),
        surface: Rgba::rgb(196, 206, 222),
        supersample: 2,
        margin: 0.04,
    };
    /// With this background colour.
    pub fn with_background(mut self, color: Rgba) -> Self {
        self.background = color;
        self
    }
    /// With this empty border around the model (a fraction of each viewport).
    pub fn with_margin(mut self, margin: f64) -> Self {
        self.margin = margin;
        self
    }
    /// With this output size.
    pub fn with_size(mut self, width: u32, height: u32) -> Self {
        self.width = width;
        self.height = height;
        self
    }
    /// With these views.
    pub fn with_views(mut self, views: Views) -> Self {
        self.views = views;
        self
    }
    /// With this supersampling factor.
    pub fn with_supersample(mut self, factor: u32) -> Self {
        self.supersample = factor;
        self
    }
    /// With this surface colour.
    pub fn with_surface(mut self, color: Rgba) -> Self {
        self.surface = color;
        self
    }

    pub(crate) fn check(&self, mesh: &SurfaceMesh) -> Result<(), RenderError> {
        let ok = |x: u32| (16..=8192).contains(&x);
        if !ok(self.width) || !ok(self.height) {
            return Err(RenderError::Size { width: self.width, height: self.height });
        }
        if !(1..=4).contains(&self.supersample) {
            return Err(RenderError::Supersample(self.supersample));
        }
        if mesh.num_faces() == 0 {
            return Err(RenderError::Empty);
        }
        Ok(())
    }
    pub(crate) fn resolve_views(&self, mesh: &SurfaceMesh) -> Vec<View> {
        match &self.views {
            Views::Auto => camera::auto_views(mesh),
            Views::Custom(v) if v.is_empty() => camera::auto_views(mesh),
            Views::Custom(v) => v.clone(),
        }
    }
    /// Viewport `k` of `n` side by side, at `factor` times the output resolution.
    pub(crate) fn viewport(&self, k: usize, n: usize, factor: u32) -> (f64, f64, f64, f64) {
        let w = f64::from(self.width * factor) / n as f64;
        (w * k as f64, 0.0, w, f64::from(self.height * factor))
    }
    pub(crate) fn depth_bias(&self, mesh: &SurfaceMesh) -> f64 {
        0.004 * mesh.bounding_diagonal()
    }
}

/// Renders the scene into an image: the shaded surface from each view, then its polylines
/// (hidden parts culled by the z-buffer) and markers. [`SurfaceImage`] splits the two steps, for
/// callers that draw several scenes over one surface or rasterize it early.
pub fn render(scene: &Scene<'_>, options: &RenderOptions) -> Result<Image, RenderError> {
    SurfaceImage::new(scene.mesh, options)?.render(scene)
}
