//! A z-buffer rasterizer: Gouraud-shaded triangles, anti-aliased lines and discs with depth test,
//! each drawn into one horizontal band of the working image (bands are independent of one another,
//! so `surface.rs` draws them in parallel).

use crate::camera::View;
use crate::scene::Rgba;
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

pub(crate) fn linear(c: Rgba) -> [f32; 3] {
    [c.0[0], c.0[1], c.0[2]].map(|x| (f32::from(x) / 255.0).powf(2.2))
}

/// Shading intensity of a unit normal under a headlight and a key light (two-sided).
pub(crate) fn shade(n: &Vector3<f64>, forward: &Vector3<f64>, up: &Vector3<f64>) -> f32 {
    let head = n.dot(forward).abs();
    let key = (-*forward * 0.6 + up * 0.6 - forward.cross(up) * 0.5).normalize();
    let k = n.dot(&key).abs();
    (0.22 + 0.55 * head + 0.28 * k).min(1.0) as f32
}

/// The pixel rows `[y0, y0 + rows)` of an image `width` pixels wide.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rows {
    pub(crate) y0: usize,
    pub(crate) rows: usize,
    pub(crate) width: usize,
}

impl Rows {
    /// The band's rows that meet the pixel rows `[lo, hi]`, or `None`.
    fn clip(&self, lo: f64, hi: f64) -> Option<(usize, usize)> {
        let lo = lo.max(self.y0 as f64);
        let hi = hi.min((self.y0 + self.rows) as f64 - 1.0);
        (hi >= lo).then_some((lo as usize, hi as usize))
    }
}

/// The pixel bounds `(xmin, ymin, xmax, ymax)` of a screen triangle's bounding box in an image
/// of `width × height`, `None` when the box lies left of or above the image.
pub(crate) fn triangle_bounds(t: &[[f64; 3]; 3], width: usize, height: usize) -> Option<[usize; 4]> {
    let [a, b, c] = t;
    let xmin = a[0].min(b[0]).min(c[0]).floor().max(0.0) as usize;
    let ymin = a[1].min(b[1]).min(c[1]).floor().max(0.0) as usize;
    let xmax = (a[0].max(b[0]).max(c[0]).ceil() as isize).min(width as isize - 1);
    let ymax = (a[1].max(b[1]).max(c[1]).ceil() as isize).min(height as isize - 1);
    (xmax >= 0 && ymax >= 0).then_some([xmin, ymin, xmax as usize, ymax as usize])
}

/// Rasterizes one screen triangle `t` (`inv` = 1 / its doubled signed area, `bounds` from
/// [`triangle_bounds`]) into the band's shading and depth rows, Gouraud-interpolating the corner
/// shadings; returns whether some sample of it came in front.
pub(crate) fn triangle(
    band: Rows,
    t: &[[f64; 3]; 3],
    inv: f64,
    light: [f32; 3],
    bounds: [usize; 4],
    shading: &mut [f32],
    depth: &mut [f32],
) -> bool {
    let [a, b, c] = t;
    let [xmin, ymin, xmax, ymax] = bounds;
    let Some((y_lo, y_hi)) = band.clip(ymin as f64, ymax as f64) else {
        return false;
    };
    let mut seen = false;
    for y in y_lo..=y_hi {
        let py = y as f64 + 0.5;
        let row = (y - band.y0) * band.width;
        for x in xmin..=xmax {
            let px = x as f64 + 0.5;
            let w0 = ((b[0] - px) * (c[1] - py) - (b[1] - py) * (c[0] - px)) * inv;
            let w1 = ((c[0] - px) * (a[1] - py) - (c[1] - py) * (a[0] - px)) * inv;
            let w2 = 1.0 - w0 - w1;
            if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                continue;
            }
            let z = (w0 * a[2] + w1 * b[2] + w2 * c[2]) as f32;
            let i = row + x;
            if z < depth[i] {
                depth[i] = z;
                shading[i] = w0 as f32 * light[0] + w1 as f32 * light[1] + w2 as f32 * light[2];
                seen = true;
            }
        }
    }
    seen
}

/// The 8-bit encoding of a linear intensity `v ≥ 0`: `(v^(1/2.2) · 255 + 0.5)`, capped at 255.
fn srgb_byte(v: f32) -> u8 {
    (v.powf(1.0 / 2.2) * 255.0 + 0.5).min(255.0) as u8
}

/// For k = 1 … 255 the least linear intensity whose 8-bit encoding ([`srgb_byte`]) is at least
/// k: the encoding is monotone, so the number of thresholds ≤ v is the byte of v.
fn srgb_thresholds() -> &'static [f32; 255] {
    static TABLE: std::sync::OnceLock<[f32; 255]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        std::array::from_fn(|i| {
            let k = i as u8 + 1;
            // Non-negative floats order as their bit patterns.
            let (mut lo, mut hi) = (0u32, f32::INFINITY.to_bits());
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if srgb_byte(f32::from_bits(mid)) >= k { hi = mid } else { lo = mid + 1 }
            }
            f32::from_bits(lo)
        })
    })
}

/// Cells of [`SrgbEncoder`]'s table over [0, 1].
const ENCODER_CELLS: usize = 4096;

/// The 8-bit encoding of [`srgb_byte`] by table: the byte of the cell's lower end, then moved up
/// over the thresholds the value passes within its cell (most cells hold none; near 0, where
/// the thresholds crowd, a few). The same bytes as `powf` per channel, in about two comparisons
/// instead of a binary search of eight.
pub(crate) struct SrgbEncoder {
    thresholds: &'static [f32; 255],
    start: Box<[u8; ENCODER_CELLS]>,
}

impl SrgbEncoder {
    /// The one encoder of the process (its table is built on first use).
    pub(crate) fn get() -> &'static Self {
        static ENCODER: std::sync::OnceLock<SrgbEncoder> = std::sync::OnceLock::new();
        ENCODER.get_or_init(Self::new)
    }

    fn new() -> Self {
        let thresholds = srgb_thresholds();
        let mut start = Box::new([0u8; ENCODER_CELLS]);
        for (i, s) in start.iter_mut().enumerate() {
            let lo = i as f32 / ENCODER_CELLS as f32;
            *s = thresholds.partition_point(|&t| t <= lo) as u8;
        }
        Self { thresholds, start }
    }

    /// The byte of linear intensity `v` (negative and NaN as 0, above 1 as 255).
    #[inline]
    pub(crate) fn encode(&self, v: f32) -> u8 {
        // Zero, negative and NaN: the byte of 0.
        if v.is_nan() || v <= 0.0 {
            return self.thresholds.partition_point(|&t| t <= 0.0) as u8;
        }
        if v >= 1.0 {
            // The last threshold, (254.5/255)^2.2, is below 1 (tested).
            return 255;
        }
        let cell = ((v * ENCODER_CELLS as f32) as usize).min(ENCODER_CELLS - 1);
        // The cell's lower end is `cell / CELLS` ≤ v up to rounding of the product: step back
        // over thresholds above v first, then forward over those at or below it.
        let mut k = self.start[cell] as usize;
        while k > 0 && self.thresholds[k - 1] > v {
            k -= 1;
        }
        while k < 255 && self.thresholds[k] <= v {
            k += 1;
        }
        k as u8
    }
}

/// One band's colour rows over the finished surface, where the overlays are drawn.
pub(crate) struct Canvas<'a> {
    pub(crate) band: Rows,
    pub(crate) color: &'a mut [[f32; 3]],
    /// The surface's depth over the band's rows (overlays do not occlude one another).
    pub(crate) depth: &'a [f32],
}

impl Canvas<'_> {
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
        let x1 = ((a[0].max(b[0]) + pad).ceil() as isize).min(self.band.width as isize - 1);
        let y0 = (a[1].min(b[1]) - pad).floor().max(0.0);
        let y1 = (a[1].max(b[1]) + pad).ceil();
        let Some((y_lo, y_hi)) = self.band.clip(y0, y1) else {
            return;
        };
        if x1 < 0 {
            return;
        }
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        // A point segment projects every pixel onto its one point (t = 0).
        let inv_len2 = if len2 > 0.0 { 1.0 / len2 } else { 0.0 };
        let reach = hw + 0.5;
        let reach2 = reach * reach;
        // A covered pixel centre lies within hw + 0.5 of the segment's line: on row py, within
        // (hw + 0.5)·len/|dy| of where the line crosses it. Scanning only that span (one pixel
        // wider each side) skips the bounding box's empty corners; the coverage below is exact.
        let span = if dy.abs() > 1e-6 { (hw + 0.5) * len2.sqrt() / dy.abs() + 1.0 } else { f64::INFINITY };
        for y in y_lo..=y_hi {
            let py = y as f64 + 0.5;
            let (mut lo, mut hi) = (x0 as f64, x1 as f64);
            if span.is_finite() {
                let xc = a[0] + (py - a[1]) * dx / dy;
                lo = lo.max((xc - span).floor());
                hi = hi.min((xc + span).ceil());
            }
            if hi < lo {
                continue;
            }
            let row = (y - self.band.y0) * self.band.width;
            // Along the row the projection parameter grows by dx / len² per pixel.
            let start = lo as usize;
            let t0 = ((start as f64 + 0.5 - a[0]) * dx + (py - a[1]) * dy) * inv_len2;
            let dt = dx * inv_len2;
            for (step, x) in (start..=hi as usize).enumerate() {
                let px = x as f64 + 0.5;
                let t = (t0 + step as f64 * dt).clamp(0.0, 1.0);
                // Hidden first: half the lines of a closed surface lie behind it in each view.
                let z = a[2] + t * (b[2] - a[2]);
                let i = row + x;
                // Written so that a NaN depth counts as hidden, as in the coverage test after it.
                #[allow(clippy::neg_cmp_op_on_partial_ord)]
                if !(z <= f64::from(self.depth[i]) + bias) {
                    continue;
                }
                let (qx, qy) = (a[0] + t * dx, a[1] + t * dy);
                let d2 = (px - qx).powi(2) + (py - qy).powi(2);
                // Beyond the reach no coverage: no square root.
                if d2 >= reach2 {
                    continue;
                }
                let coverage = (reach - d2.sqrt()).clamp(0.0, 1.0) as f32;
                if coverage > 0.0 {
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
        let x1 = ((center.0 + radius + 1.0).ceil() as isize).min(self.band.width as isize - 1);
        let y0 = (center.1 - radius - 1.0).floor().max(0.0);
        let y1 = (center.1 + radius + 1.0).ceil();
        let Some((y_lo, y_hi)) = self.band.clip(y0, y1) else {
            return;
        };
        if x1 < 0 {
            return;
        }
        for y in y_lo..=y_hi {
            let row = (y - self.band.y0) * self.band.width;
            for x in x0..=x1 as usize {
                let d = ((x as f64 + 0.5 - center.0).powi(2) + (y as f64 + 0.5 - center.1).powi(2)).sqrt();
                let outer = (radius + 0.5 - d).clamp(0.0, 1.0) as f32;
                if outer <= 0.0 {
                    continue;
                }
                let inner = (radius - rim_w + 0.5 - d).clamp(0.0, 1.0) as f32;
                let i = row + x;
                self.blend(i, rim, outer);
                self.blend(i, fill, inner);
            }
        }
    }

    /// Box-filters the band's `factor × factor` blocks into the 8-bit sRGBA rows `out`.
    pub(crate) fn downsample(&self, factor: usize, out: &mut [u8]) {
        let w = self.band.width / factor;
        let norm = 1.0 / (factor * factor) as f32;
        let encode = SrgbEncoder::get();
        for y in 0..self.band.rows / factor {
            for x in 0..w {
                let mut acc = [0.0f32; 3];
                for sy in 0..factor {
                    for sx in 0..factor {
                        let c = self.color[(y * factor + sy) * self.band.width + x * factor + sx];
                        for k in 0..3 {
                            acc[k] += c[k];
                        }
                    }
                }
                let o = 4 * (y * w + x);
                for k in 0..3 {
                    out[o + k] = encode.encode((acc[k] * norm).max(0.0));
                }
                out[o + 3] = 255;
            }
        }
    }
}

/// Per face `+1` or `−1`: the sign that makes `side · (n · forward)` negative on the faces seen
/// from the front, from the orientation of the face's component (its signed volume); `None` on a
/// surface with boundary or a component enclosing no volume, where back faces can show.
pub(crate) fn front_sides(mesh: &SurfaceMesh) -> Option<Vec<f64>> {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The table encoder gives `powf`'s byte for every float of [0, 1] in steps of 2⁻²⁰, for the
    /// floats on both sides of every threshold, and above 1.
    #[test]
    fn the_table_encoder_is_the_powf_encoding() {
        let e = SrgbEncoder::new();
        for i in 0..=(1u32 << 20) {
            let v = i as f32 / (1u32 << 20) as f32;
            assert_eq!(e.encode(v), srgb_byte(v), "v = {v}");
        }
        for &t in srgb_thresholds() {
            for v in [f32::from_bits(t.to_bits() - 1), t, f32::from_bits(t.to_bits() + 1)] {
                assert_eq!(e.encode(v), srgb_byte(v), "v = {v}");
            }
        }
        assert!(srgb_thresholds()[254] < 1.0);
        assert_eq!((e.encode(1.0), e.encode(1.5), e.encode(-0.1), e.encode(f32::NAN)), (255, 255, 0, 0));
    }
}
