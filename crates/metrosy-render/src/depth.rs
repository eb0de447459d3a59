//! The cameras of a picture and its depth buffer with the visible face of every pixel, for
//! drawing that must agree with the rendered surface (hatching, visibility tests).

use crate::raster::Projection;
use crate::{RenderError, RenderOptions};
use metrosy_mesh::{FaceId, SurfaceMesh};
use nalgebra::{Point3, Vector3};

/// One view of a picture as a map from space to pixels of the output image (orthographic).
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    projection: Projection,
    viewport: (f64, f64, f64, f64),
}

impl Camera {
    /// Pixel position `x`, `y` (y down) and depth (larger is farther) of a point.
    #[inline]
    pub fn project(&self, p: &Point3<f64>) -> [f64; 3] {
        self.projection.project(p)
    }
    /// The viewing direction (from the eye into the scene).
    pub fn forward(&self) -> Vector3<f64> {
        self.projection.forward()
    }
    /// Image up in space.
    pub fn up(&self) -> Vector3<f64> {
        self.projection.up()
    }
    /// Image right in space.
    pub fn right(&self) -> Vector3<f64> {
        self.forward().cross(&self.up())
    }
    /// Pixels per unit of length in space.
    pub fn scale(&self) -> f64 {
        self.projection.scale()
    }
    /// The viewport `(x0, y0, width, height)` in pixels.
    pub fn viewport(&self) -> (f64, f64, f64, f64) {
        self.viewport
    }
}

/// Depth and visible face per pixel of a picture (all its views), rows top to bottom, sampled
/// at pixel centres.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthBuffer {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Depth of the nearest surface (`f32::INFINITY` where there is none).
    pub depth: Vec<f32>,
    /// The nearest face, `None` where there is none.
    pub face: Vec<Option<FaceId>>,
}

impl DepthBuffer {
    /// The pixel index of `(x, y)` in pixels, `None` outside the image.
    #[inline]
    pub fn index(&self, x: f64, y: f64) -> Option<usize> {
        if x >= 0.0 && y >= 0.0 && x < self.width as f64 && y < self.height as f64 {
            Some(y as usize * self.width + x as usize)
        } else {
            None
        }
    }
    /// The depth at `(x, y)` (infinite outside the surface or the image).
    #[inline]
    pub fn depth_at(&self, x: f64, y: f64) -> f32 {
        self.index(x, y).map_or(f32::INFINITY, |i| self.depth[i])
    }
    /// Whether a point at `(x, y)` with depth `z` is no farther than `tolerance` behind the
    /// surface there (outside the image: not visible).
    #[inline]
    pub fn is_visible(&self, x: f64, y: f64, z: f64, tolerance: f64) -> bool {
        self.index(x, y).is_some_and(|i| z <= f64::from(self.depth[i]) + tolerance)
    }
}

/// The cameras of `options`' views at the output resolution, as [`crate::render`] frames them.
pub fn cameras(mesh: &SurfaceMesh, options: &RenderOptions) -> Result<Vec<Camera>, RenderError> {
    options.check(mesh)?;
    let views = options.resolve_views(mesh);
    Ok(views
        .iter()
        .enumerate()
        .map(|(k, view)| {
            let viewport = options.viewport(k, views.len(), 1);
            Camera { projection: Projection::frame(mesh, *view, viewport, options.margin), viewport }
        })
        .collect())
}

/// The depth buffer of `mesh` seen by `cameras` in an image of `width × height` pixels (each
/// camera draws only in its viewport).
pub fn depth_buffer(mesh: &SurfaceMesh, cameras: &[Camera], width: usize, height: usize) -> DepthBuffer {
    let mut out =
        DepthBuffer { width, height, depth: vec![f32::INFINITY; width * height], face: vec![None; width * height] };
    for camera in cameras {
        let (vx, vy, vw, vh) = camera.viewport;
        let clip = (vx.max(0.0), vy.max(0.0), (vx + vw).min(width as f64), (vy + vh).min(height as f64));
        let screen: Vec<[f64; 3]> = mesh.positions().as_slice().iter().map(|p| camera.project(p)).collect();
        for f in mesh.faces() {
            let [a, b, c] = mesh.face_vertices(f).map(|v| screen[v.index()]);
            let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            if area.abs() < 1e-12 || !area.is_finite() {
                continue;
            }
            let x0 = (a[0].min(b[0]).min(c[0]) - 0.5).ceil().max(clip.0);
            let y0 = (a[1].min(b[1]).min(c[1]) - 0.5).ceil().max(clip.1);
            let x1 = (a[0].max(b[0]).max(c[0]) - 0.5).floor().min(clip.2 - 1.0);
            let y1 = (a[1].max(b[1]).max(c[1]) - 0.5).floor().min(clip.3 - 1.0);
            if x1 < x0 || y1 < y0 {
                continue;
            }
            let inv = 1.0 / area;
            for y in y0 as usize..=y1 as usize {
                let py = y as f64 + 0.5;
                for x in x0 as usize..=x1 as usize {
                    let px = x as f64 + 0.5;
                    let w0 = ((b[0] - px) * (c[1] - py) - (b[1] - py) * (c[0] - px)) * inv;
                    let w1 = ((c[0] - px) * (a[1] - py) - (c[1] - py) * (a[0] - px)) * inv;
                    let w2 = 1.0 - w0 - w1;
                    if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                        continue;
                    }
                    let z = (w0 * a[2] + w1 * b[2] + w2 * c[2]) as f32;
                    let i = y * width + x;
                    if z < out.depth[i] {
                        out.depth[i] = z;
                        out.face[i] = Some(f);
                    }
                }
            }
        }
    }
    out
}
