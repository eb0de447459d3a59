//! A z-buffer rasterizer: Gouraud-shaded triangles, anti-aliased lines and discs with depth test.

use crate::camera::View;
use crate::scene::{Rgba, Scene};
use metrosy_mesh::SurfaceMesh;
use nalgebra::{Point3, Vector3};

/// A projection of the scene into one viewport (in pixels of the working resolution).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Projection {
    view: View,
    right: Vector3<f64>,
    center: Point3<f64>,
    scale: f64,
    origin: (f64, f64),
}

impl Projection {
    /// Frames the mesh's referenced vertices in the viewport `(x0, y0, w, h)` with a margin.
    pub(crate) fn frame(mesh: &SurfaceMesh, view: View, viewport: (f64, f64, f64, f64), margin: f64) -> Self {
        let right = view.right();
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for v in mesh.vertices().filter(|&v| mesh.is_referenced(v)) {
            let p = mesh.position(v).coords;
            for (k, axis) in [right, view.up, view.forward].iter().enumerate() {
                let x = p.dot(axis);
                lo[k] = lo[k].min(x);
                hi[k] = hi[k].max(x);
            }
        }
        let c = right * 0.5 * (lo[0] + hi[0]) + view.up * 0.5 * (lo[1] + hi[1]) + view.forward * 0.5 * (lo[2] + hi[2]);
        let (x0, y0, w, h) = viewport;
        let extent = ((hi[0] - lo[0]) / w).max((hi[1] - lo[1]) / h).max(1e-300);
        Self {
            view,
            right,
            center: Point3::from(c),
            scale: (1.0 - 2.0 * margin) / extent,
            origin: (x0 + w / 2.0, y0 + h / 2.0),
        }
    }
    /// Screen position and depth (larger is farther).
    #[inline]
    pub(crate) fn project(&self, p: &Point3<f64>) -> [f64; 3] {
        let d = p - self.center;
        [
            self.origin.0 + d.dot(&self.right) * self.scale,
            self.origin.1 - d.dot(&self.view.up) * self.scale,
            d.dot(&self.view.forward),
        ]
    }
    pub(crate) fn forward(&self) -> Vector3<f64> {
        self.view.forward
    }
    pub(crate) fn up(&self) -> Vector3<f64> {
        self.view.up
    }
    pub(crate) fn scale(&self) -> f64 {
        self.scale
    }
}

/// Colour and depth buffers at the working resolution.
pub(crate) struct Frame {
    pub(crate) width: usize,
    pub(crate) height: usize,
    pub(crate) color: Vec<[f32; 3]>,
    pub(crate) depth: Vec<f32>,
}

fn linear(c: Rgba) -> [f32; 3] {
    [c.0[0], c.0[1], c.0[2]].map(|x| (f32::from(x) / 255.0).powf(2.2))
}

/// Shading intensity of a unit normal under a headlight and a key light (two-sided).
pub(crate) fn shade(n: &Vector3<f64>, forward: &Vector3<f64>, up: &Vector3<f64>) -> f32 {
    let head = n.dot(forward).abs();
    let key = (-*forward * 0.6 + up * 0.6 - forward.cross(up) * 0.5).normalize();
    let k = n.dot(&key).abs();
    (0.22 + 0.55 * head + 0.28 * k).min(1.0) as f32
}

/// Area-weighted vertex normals.
pub(crate) fn vertex_normals(mesh: &SurfaceMesh) -> Vec<Vector3<f64>> {
    let mut n = vec![Vector3::zeros(); mesh.num_vertices()];
    for f in mesh.faces() {
        let a = mesh.face_area_vector(f);
        for v in mesh.face_vertices(f) {
            n[v.index()] += a;
        }
    }
    n.iter().map(|x| x.try_normalize(0.0).unwrap_or_else(Vector3::z)).collect()
}

impl Frame {
    pub(crate) fn new(width: usize, height: usize, background: Rgba) -> Self {
        Self {
            width,
            height,
            color: vec![linear(background); width * height],
            depth: vec![f32::INFINITY; width * height],
        }
    }

    /// Rasterizes the mesh; returns for every face whether some sample of it is visible.
    pub(crate) fn triangles(
        &mut self,
        mesh: &SurfaceMesh,
        proj: &Projection,
        surface: Rgba,
        normals: &[Vector3<f64>],
    ) -> Vec<bool> {
        let base = linear(surface);
        let (fwd, up) = (proj.forward(), proj.view.up);
        let light: Vec<f32> = normals.iter().map(|n| shade(n, &fwd, &up)).collect();
        let screen: Vec<[f64; 3]> = mesh.positions().as_slice().iter().map(|p| proj.project(p)).collect();
        let mut visible = vec![false; mesh.num_faces()];
        // On a closed surface a face turned away from the view lies behind the front ones, so it
        // is skipped (half the work). Which side is the front follows each component's
        // orientation (the sign of its enclosed volume); with boundary the back is visible.
        let facing = front_sides(mesh);
        for f in mesh.faces() {
            if let Some(side) = facing.as_ref()
                && side[f.index()] * mesh.face_area_vector(f).dot(&fwd) > 0.0
            {
                continue;
            }
            let vs = mesh.face_vertices(f).map(|v| v.index());
            let [a, b, c] = vs.map(|i| screen[i]);
            let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            if area.abs() < 1e-12 {
                continue;
            }
            let xmin = a[0].min(b[0]).min(c[0]).floor().max(0.0) as usize;
            let ymin = a[1].min(b[1]).min(c[1]).floor().max(0.0) as usize;
            let xmax = (a[0].max(b[0]).max(c[0]).ceil() as isize).min(self.width as isize - 1);
            let ymax = (a[1].max(b[1]).max(c[1]).ceil() as isize).min(self.height as isize - 1);
            if xmax < 0 || ymax < 0 {
                continue;
            }
            let inv = 1.0 / area;
            for y in ymin..=ymax as usize {
                let py = y as f64 + 0.5;
                for x in xmin..=xmax as usize {
                    let px = x as f64 + 0.5;
                    let w0 = ((b[0] - px) * (c[1] - py) - (b[1] - py) * (c[0] - px)) * inv;
                    let w1 = ((c[0] - px) * (a[1] - py) - (c[1] - py) * (a[0] - px)) * inv;
                    let w2 = 1.0 - w0 - w1;
                    if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                        continue;
                    }
                    let z = (w0 * a[2] + w1 * b[2] + w2 * c[2]) as f32;
                    let i = y * self.width + x;
                    if z < self.depth[i] {
                        self.depth[i] = z;
                        let l = w0 as f32 * light[vs[0]] + w1 as f32 * light[vs[1]] + w2 as f32 * light[vs[2]];
                        self.color[i] = base.map(|c| c * l);
                        visible[f.index()] = true;
                    }
                }
            }
        }
        visible
    }

    /// Whether a point at screen `(x, y)` and depth `z` is in front of the surface there.
    pub(crate) fn is_visible(&self, x: f64, y: f64, z: f64, bias: f64) -> bool {
        if x < 0.0 || y < 0.0 || x >= self.width as f64 || y >= self.height as f64 {
            return false;
        }
        let i = y as usize * self.width + x as usize;
        z <= f64::from(self.depth[i]) + bias
    }

    fn blend(&mut self, i: usize, c: [f32; 3], alpha: f32) {
        let dst = &mut self.color[i];
        for k in 0..3 {
            dst[k] += (c[k] - dst[k]) * alpha;
        }
    }

    /// An anti-aliased segment of `width` pixels, depth-tested per pixel with `bias`.
    pub(crate) fn segment(&mut self, a: [f64; 3], b: [f64; 3], color: Rgba, width: f64, bias: f64) {
        let c = linear(color);
        let opacity = f32::from(color.0[3]) / 255.0;
        let hw = 0.5 * width;
        let pad = hw + 1.0;
        let x0 = (a[0].min(b[0]) - pad).floor().max(0.0) as usize;
        let y0 = (a[1].min(b[1]) - pad).floor().max(0.0) as usize;
        let x1 = ((a[0].max(b[0]) + pad).ceil() as isize).min(self.width as isize - 1);
        let y1 = ((a[1].max(b[1]) + pad).ceil() as isize).min(self.height as isize - 1);
        if x1 < 0 || y1 < 0 {
            return;
        }
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        for y in y0..=y1 as usize {
            for x in x0..=x1 as usize {
                let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                let t = if len2 > 0.0 { (((px - a[0]) * dx + (py - a[1]) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
                let (qx, qy) = (a[0] + t * dx, a[1] + t * dy);
                let d = ((px - qx).powi(2) + (py - qy).powi(2)).sqrt();
                let coverage = (hw + 0.5 - d).clamp(0.0, 1.0) as f32;
                if coverage <= 0.0 {
                    continue;
                }
                let z = a[2] + t * (b[2] - a[2]);
                let i = y * self.width + x;
                if z <= f64::from(self.depth[i]) + bias {
                    self.blend(i, c, coverage * opacity);
                }
            }
        }
    }

    /// An anti-aliased disc with a dark rim.
    pub(crate) fn disc(&mut self, center: (f64, f64), radius: f64, color: Rgba) {
        let fill = linear(color);
        let rim = fill.map(|x| x * 0.25);
        let rim_w = (radius * 0.2).max(1.0);
        let x0 = (center.0 - radius - 1.0).floor().max(0.0) as usize;
        let y0 = (center.1 - radius - 1.0).floor().max(0.0) as usize;
        let x1 = ((center.0 + radius + 1.0).ceil() as isize).min(self.width as isize - 1);
        let y1 = ((center.1 + radius + 1.0).ceil() as isize).min(self.height as isize - 1);
        if x1 < 0 || y1 < 0 {
            return;
        }
        for y in y0..=y1 as usize {
            for x in x0..=x1 as usize {
                let d = ((x as f64 + 0.5 - center.0).powi(2) + (y as f64 + 0.5 - center.1).powi(2)).sqrt();
                let outer = (radius + 0.5 - d).clamp(0.0, 1.0) as f32;
                if outer <= 0.0 {
                    continue;
                }
                let inner = (radius - rim_w + 0.5 - d).clamp(0.0, 1.0) as f32;
                let i = y * self.width + x;
                self.blend(i, rim, outer);
                self.blend(i, fill, inner);
            }
        }
    }

    /// Draws the scene's polylines and markers over the rasterized surface.
    pub(crate) fn overlays(&mut self, scene: &Scene<'_>, proj: &Projection, px_scale: f64, bias: f64) {
        for line in &scene.polylines {
            let pts: Vec<[f64; 3]> = line.points.iter().map(|p| proj.project(p)).collect();
            let n = pts.len();
            let segments = if line.closed { n } else { n.saturating_sub(1) };
            for k in 0..segments {
                self.segment(pts[k], pts[(k + 1) % n], line.color, f64::from(line.width) * px_scale, bias);
            }
        }
        for m in &scene.markers {
            let [x, y, z] = proj.project(&m.position);
            if self.is_visible(x, y, z, 3.0 * bias) {
                self.disc((x, y), f64::from(m.radius) * px_scale, m.color);
            }
        }
    }

    /// Box-filters `factor × factor` blocks into 8-bit sRGB.
    pub(crate) fn downsample(&self, factor: usize) -> (usize, usize, Vec<u8>) {
        let (w, h) = (self.width / factor, self.height / factor);
        let mut out = Vec::with_capacity(w * h * 4);
        let norm = 1.0 / (factor * factor) as f32;
        for y in 0..h {
            for x in 0..w {
                let mut acc = [0.0f32; 3];
                for sy in 0..factor {
                    for sx in 0..factor {
                        let c = self.color[(y * factor + sy) * self.width + x * factor + sx];
                        for k in 0..3 {
                            acc[k] += c[k];
                        }
                    }
                }
                out.extend(acc.map(|a| ((a * norm).max(0.0).powf(1.0 / 2.2) * 255.0 + 0.5).min(255.0) as u8));
                out.push(255);
            }
        }
        (w, h, out)
    }
}

/// Per face `+1` or `−1`: the sign that makes `side · (n · forward)` negative on the faces seen
/// from the front, from the orientation of the face's component (its signed volume); `None` on a
/// surface with boundary or a component enclosing no volume, where back faces can show.
fn front_sides(mesh: &SurfaceMesh) -> Option<Vec<f64>> {
    if mesh.num_boundary_halfedges() > 0 {
        return None;
    }
    let comps = mesh.components();
    let mut volume = vec![0.0f64; comps.components.len()];
    for f in mesh.faces() {
        let [a, b, c] = mesh.face_vertices(f).map(|v| mesh.position(v).coords);
        volume[comps.face_component[f] as usize] += a.dot(&b.cross(&c));
    }
    if volume.iter().any(|v| !v.is_normal()) {
        return None;
    }
    // `forward` is the viewing direction, into the scene: an outward face is seen when n · forward
    // < 0 (amphora.obj, whose faces turn inwards, is the check the other way round).
    Some(mesh.faces().map(|f| volume[comps.face_component[f] as usize].signum()).collect())
}
