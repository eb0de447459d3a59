//! The shaded surface of a picture, rasterized once and drawn over many times.
//!
//! A picture is the surface (which depends on the mesh, the views and the size only) and the
//! overlays of a scene (streamlines, loops, markers). [`SurfaceImage`] keeps the surface's shading
//! and depth at the working resolution, so a caller can rasterize it while the field is still
//! being designed, and then draw scene after scene over it. The working image is cut into
//! horizontal bands of [`BAND_ROWS`] output rows; every triangle, segment and disc is binned to
//! the bands it touches and each band is drawn on its own, in parallel on rayon's current pool
//! (the caller picks the pool, e.g. with `ThreadPool::install`). Within a band the primitives are
//! drawn in the order of the sequential renderer, so the picture does not depend on the number of
//! threads.

use crate::raster::{Canvas, Projection, Rows, front_sides, linear, shade, triangle, triangle_bounds};
use crate::scene::Scene;
use crate::simplify::simplified;
use crate::{Image, RenderError, RenderOptions};
use metrosy_mesh::{FaceId, SurfaceMesh};
use rayon::prelude::*;

/// Output rows per band: small enough for many bands per thread, large enough that binning
/// costs little against drawing.
pub const BAND_ROWS: usize = 16;

/// Shading of a working pixel the surface does not cover.
const BACKGROUND: f32 = -1.0;

/// The shaded surface of a mesh from every view of a [`RenderOptions`], at the working
/// (supersampled) resolution: what [`render`](crate::render) draws before the overlays.
///
/// ```
/// use metrosy_mesh::shapes;
/// use metrosy_render::{Marker, RenderOptions, Rgba, Scene, SurfaceImage};
///
/// let mesh = shapes::icosphere(2);
/// let options = RenderOptions::default().with_size(160, 80);
/// let surface = SurfaceImage::new(&mesh, &options).unwrap();
/// let marker = Marker { position: *mesh.position(metrosy_mesh::VertexId(0)), color: Rgba::rgb(220, 40, 40), radius: 4.0 };
/// let one = surface.render(&Scene::new(&mesh).with_marker(marker)).unwrap();
/// assert_eq!((one.width, one.height), (160, 80));
/// // The same surface under another scene, without rasterizing the mesh again.
/// let bare = surface.render(&Scene::new(&mesh)).unwrap();
/// assert_ne!(one, bare);
/// ```
#[derive(Clone, Debug)]
pub struct SurfaceImage<'a> {
    mesh: &'a SurfaceMesh,
    options: RenderOptions,
    pub(crate) projections: Vec<Projection>,
    /// Working resolution.
    pub(crate) width: usize,
    pub(crate) height: usize,
    /// Per working pixel: the surface's shading intensity, or [`BACKGROUND`].
    shading: Vec<f32>,
    /// Per working pixel: the nearest surface depth (infinite where there is none).
    pub(crate) depth: Vec<f32>,
    /// Per view, per face: whether some sample of the face is in front.
    pub(crate) visible: Vec<Vec<bool>>,
    /// Per [`TILE`] × [`TILE`] block of working pixels, the farthest surface depth in it
    /// (infinite where some pixel shows the background): an overlay whose nearest point lies
    /// behind that in every block it touches is hidden at every pixel, and is not drawn.
    far: Vec<f32>,
    tiles_x: usize,
}

/// Side of the blocks of [`SurfaceImage::far`], working pixels.
const TILE: usize = 16;

/// Everything one band draws, in drawing order.
#[derive(Clone, Copy, Debug)]
enum Overlay {
    /// Segment `k` of polyline `line` in view `view`.
    Segment { view: u32, line: u32, k: u32 },
    /// Marker `marker` in view `view`.
    Disc { view: u32, marker: u32 },
}

impl<'a> SurfaceImage<'a> {
    /// Rasterizes the shaded surface of `mesh` for these options.
    pub fn new(mesh: &'a SurfaceMesh, options: &RenderOptions) -> Result<Self, RenderError> {
        options.check(mesh)?;
        let s = options.supersample;
        let (width, height) = ((options.width * s) as usize, (options.height * s) as usize);
        let views = options.resolve_views(mesh);
        let projections: Vec<Projection> = views
            .iter()
            .enumerate()
            .map(|(k, view)| Projection::frame(mesh, *view, options.viewport(k, views.len(), s), options.margin))
            .collect();
        let normals = mesh.vertex_normals();
        let facing = front_sides(mesh);
        let band_rows = BAND_ROWS * s as usize;
        let bands = height.div_ceil(band_rows);
        // Per view: screen positions and shadings of the vertices; then every face that can be
        // seen, binned to the bands its bounding box meets, views in order and faces in order.
        let mut screens = Vec::with_capacity(projections.len());
        let mut lights = Vec::with_capacity(projections.len());
        let mut bins: Vec<Vec<(u32, u32)>> = vec![Vec::new(); bands];
        for (view, proj) in projections.iter().enumerate() {
            let (fwd, up) = (proj.forward(), proj.up());
            lights.push(normals.as_slice().iter().map(|n| shade(n, &fwd, &up)).collect::<Vec<f32>>());
            let screen: Vec<[f64; 3]> = mesh.positions().as_slice().iter().map(|p| proj.project(p)).collect();
            for f in mesh.faces() {
                // On a closed surface a face turned away from the view lies behind the front
                // ones (half the work); which side is the front follows each component's
                // orientation. With boundary the back is visible.
                if let Some(side) = facing.as_ref()
                    && side[f.index()] * mesh.face_area_vector(f).dot(&fwd) > 0.0
                {
                    continue;
                }
                let t = mesh.face_vertices(f).map(|v| screen[v.index()]);
                if doubled_area(&t).abs() < 1e-12 {
                    continue;
                }
                if let Some([_, ymin, _, ymax]) = triangle_bounds(&t, width, height) {
                    for bin in &mut bins[(ymin / band_rows).min(bands - 1)..=(ymax / band_rows).min(bands - 1)] {
                        bin.push((view as u32, f.index() as u32));
                    }
                }
            }
            screens.push(screen);
        }
        let mut shading = vec![BACKGROUND; width * height];
        let mut depth = vec![f32::INFINITY; width * height];
        let seen: Vec<Vec<(u32, u32)>> = shading
            .par_chunks_mut(width * band_rows)
            .zip(depth.par_chunks_mut(width * band_rows))
            .zip(bins.par_iter())
            .enumerate()
            .map(|(b, ((shading, depth), bin))| {
                let band = Rows { y0: b * band_rows, rows: shading.len() / width, width };
                let mut seen = Vec::new();
                for &(view, f) in bin {
                    let (screen, light) = (&screens[view as usize], &lights[view as usize]);
                    let vs = mesh.face_vertices(FaceId::new(f as usize)).map(|v| v.index());
                    let t = vs.map(|i| screen[i]);
                    let Some(bounds) = triangle_bounds(&t, width, height) else { continue };
                    let light = vs.map(|i| light[i]);
                    if triangle(band, &t, 1.0 / doubled_area(&t), light, bounds, shading, depth) {
                        seen.push((view, f));
                    }
                }
                seen
            })
            .collect();
        let mut visible = vec![vec![false; mesh.num_faces()]; projections.len()];
        for (view, f) in seen.into_iter().flatten() {
            visible[view as usize][f as usize] = true;
        }
        let (tiles_x, tiles_y) = (width.div_ceil(TILE), height.div_ceil(TILE));
        let far: Vec<f32> = (0..tiles_x * tiles_y)
            .into_par_iter()
            .map(|t| {
                let (tx, ty) = (t % tiles_x, t / tiles_x);
                let mut m = f32::NEG_INFINITY;
                for y in ty * TILE..((ty + 1) * TILE).min(height) {
                    for &d in &depth[y * width + tx * TILE..y * width + ((tx + 1) * TILE).min(width)] {
                        m = m.max(d);
                    }
                }
                m
            })
            .collect();
        Ok(Self { mesh, options: options.clone(), projections, width, height, shading, depth, visible, far, tiles_x })
    }

    /// Whether every working pixel of the box `[x0, x1] × [y0, y1]` has the surface in front of
    /// depth `z` by more than `bias`: what is drawn there at depth ≥ z is hidden everywhere.
    fn hidden_in_box(&self, x0: f64, y0: f64, x1: f64, y1: f64, z: f64, bias: f64) -> bool {
        // A NaN or infinite depth is not decided here (the pixel test decides it).
        if !z.is_finite() || x1 < 0.0 || y1 < 0.0 {
            return false;
        }
        let clamp = |v: f64, n: usize| (v.max(0.0) as usize).min(n.saturating_sub(1));
        let (tx0, tx1) = (clamp(x0, self.width) / TILE, clamp(x1, self.width) / TILE);
        let (ty0, ty1) = (clamp(y0, self.height) / TILE, clamp(y1, self.height) / TILE);
        (ty0..=ty1).all(|ty| (tx0..=tx1).all(|tx| z > f64::from(self.far[ty * self.tiles_x + tx]) + bias))
    }

    /// The mesh this surface shows.
    pub fn mesh(&self) -> &'a SurfaceMesh {
        self.mesh
    }

    /// The options it was rasterized with.
    pub fn options(&self) -> &RenderOptions {
        &self.options
    }

    /// Whether a point at working-resolution screen `(x, y)` and depth `z` is in front of the
    /// surface there (within `bias`).
    pub(crate) fn is_visible(&self, x: f64, y: f64, z: f64, bias: f64) -> bool {
        if x < 0.0 || y < 0.0 || x >= self.width as f64 || y >= self.height as f64 {
            return false;
        }
        z <= f64::from(self.depth[y as usize * self.width + x as usize]) + bias
    }

    /// Draws the scene's polylines and markers over the surface and downsamples the result into
    /// an image. The scene must be of the same mesh ([`RenderError::OtherMesh`] otherwise).
    pub fn render(&self, scene: &Scene<'_>) -> Result<Image, RenderError> {
        if !std::ptr::eq(scene.mesh, self.mesh) {
            return Err(RenderError::OtherMesh);
        }
        let s = self.options.supersample as usize;
        let px_scale = s as f64;
        let bias = self.options.depth_bias(self.mesh);
        let band_rows = BAND_ROWS * s;
        let bands = self.height.div_ceil(band_rows);
        let bin_rows = |lo: f64, hi: f64| {
            let lo = (lo.floor().max(0.0) as usize / band_rows).min(bands - 1);
            let hi = (hi.ceil().max(0.0) as usize / band_rows).min(bands - 1);
            lo..=hi
        };
        // Per view the projected polylines, and every overlay binned to its bands in the
        // sequential renderer's order (per view: the segments of each line, then the markers).
        let mut projected: Vec<Vec<Vec<[f64; 3]>>> = Vec::with_capacity(self.projections.len());
        let mut bins: Vec<Vec<Overlay>> = vec![Vec::new(); bands];
        for (view, proj) in self.projections.iter().enumerate() {
            // Points within a quarter of an output pixel and a quarter of the depth bias of the
            // chord over them are not drawn (`simplify`): the same lines to a quarter pixel (only the
            // anti-aliased joints differ), fewer segments.
            let lines: Vec<Vec<[f64; 3]>> = scene
                .polylines
                .par_iter()
                .map(|l| {
                    let pts: Vec<[f64; 3]> = l.points.iter().map(|p| proj.project(p)).collect();
                    simplified(&pts, l.closed, 0.25 * px_scale, 0.25 * bias)
                })
                .collect();
            for (line, (pts, l)) in lines.iter().zip(&scene.polylines).enumerate() {
                let n = pts.len();
                let segments = if l.closed { n } else { n.saturating_sub(1) };
                let pad = 0.5 * f64::from(l.width) * px_scale + 1.0;
                for k in 0..segments {
                    let (a, b) = (pts[k], pts[(k + 1) % n]);
                    // Half the lines of a closed surface lie behind it in each view.
                    let (x0, x1) = (a[0].min(b[0]) - pad, a[0].max(b[0]) + pad);
                    let (y0, y1) = (a[1].min(b[1]) - pad, a[1].max(b[1]) + pad);
                    if self.hidden_in_box(x0, y0, x1, y1, a[2].min(b[2]), bias) {
                        continue;
                    }
                    for bin in &mut bins[bin_rows(a[1].min(b[1]) - pad, a[1].max(b[1]) + pad)] {
                        bin.push(Overlay::Segment { view: view as u32, line: line as u32, k: k as u32 });
                    }
                }
            }
            for (marker, m) in scene.markers.iter().enumerate() {
                let [x, y, z] = proj.project(&m.position);
                // A marker shows where its centre does, decided on the whole surface (a disc can
                // reach into bands its centre is not in).
                if self.is_visible(x, y, z, 3.0 * bias) {
                    let r = f64::from(m.radius) * px_scale;
                    for bin in &mut bins[bin_rows(y - r - 1.0, y + r + 1.0)] {
                        bin.push(Overlay::Disc { view: view as u32, marker: marker as u32 });
                    }
                }
            }
            projected.push(lines);
        }
        let background = linear(self.options.background);
        let base = linear(self.options.surface);
        let out_w = self.width / s;
        let mut rgba = vec![0u8; out_w * (self.height / s) * 4];
        rgba.par_chunks_mut(out_w * 4 * BAND_ROWS).zip(bins.par_iter()).enumerate().for_each(|(b, (out, bin))| {
            let y0 = b * band_rows;
            let rows = (self.height - y0).min(band_rows);
            let range = y0 * self.width..(y0 + rows) * self.width;
            let mut color: Vec<[f32; 3]> = self.shading[range.clone()]
                .iter()
                .map(|&l| if l == BACKGROUND { background } else { base.map(|c| c * l) })
                .collect();
            let mut canvas =
                Canvas { band: Rows { y0, rows, width: self.width }, color: &mut color, depth: &self.depth[range] };
            for overlay in bin {
                match *overlay {
                    Overlay::Segment { view, line, k } => {
                        let pts = &projected[view as usize][line as usize];
                        let l = &scene.polylines[line as usize];
                        let k = k as usize;
                        let (a, b) = (pts[k], pts[(k + 1) % pts.len()]);
                        canvas.segment(a, b, l.color, f64::from(l.width) * px_scale, bias);
                    }
                    Overlay::Disc { view, marker } => {
                        let m = &scene.markers[marker as usize];
                        let [x, y, _] = self.projections[view as usize].project(&m.position);
                        canvas.disc((x, y), f64::from(m.radius) * px_scale, m.color);
                    }
                }
            }
            canvas.downsample(s, out);
        });
        Ok(Image { width: out_w as u32, height: (self.height / s) as u32, rgba })
    }
}

/// Twice the signed area of a screen triangle.
fn doubled_area(t: &[[f64; 3]; 3]) -> f64 {
    let [a, b, c] = t;
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}
