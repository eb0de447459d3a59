//! The strokes rasterized: black ink on white, every stroke an anti-aliased capsule chain whose
//! width follows its taper. Ink is the coverage of a pixel (its area under some stroke, to the
//! nearest 1/255), so the PNG's darkness is the ink coverage the tone tests measure.

use crate::stroke::Stroke;
use metrosy_render::Image;

/// Ink coverage per pixel, rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct InkBuffer {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Coverage in `[0, 1]`.
    pub ink: Vec<f32>,
}

impl InkBuffer {
    /// An empty (white) buffer.
    pub fn new(width: usize, height: usize) -> Self {
        Self { width, height, ink: vec![0.0; width * height] }
    }

    /// Draws one stroke. Within a stroke and across strokes the coverage of a pixel is the
    /// largest of the pieces over it (joints of a polyline do not double their ink).
    pub fn draw(&mut self, stroke: &Stroke) {
        let n = stroke.points.len();
        if n == 1 {
            self.capsule(stroke.points[0], stroke.points[0], stroke.widths[0], stroke.widths[0]);
        }
        for i in 1..n {
            self.capsule(stroke.points[i - 1], stroke.points[i], stroke.widths[i - 1], stroke.widths[i]);
        }
    }

    /// A segment whose half-width goes linearly from `wa/2` to `wb/2`, with round ends.
    fn capsule(&mut self, a: [f64; 2], b: [f64; 2], wa: f64, wb: f64) {
        let pad = 0.5 * wa.max(wb) + 1.0;
        let x0 = (a[0].min(b[0]) - pad).floor().max(0.0) as isize;
        let y0 = (a[1].min(b[1]) - pad).floor().max(0.0) as isize;
        let x1 = ((a[0].max(b[0]) + pad).ceil() as isize).min(self.width as isize - 1);
        let y1 = ((a[1].max(b[1]) + pad).ceil() as isize).min(self.height as isize - 1);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        for y in y0..=y1 {
            for x in x0..=x1 {
                let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                let t = if len2 > 0.0 { (((px - a[0]) * dx + (py - a[1]) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
                let d = ((px - a[0] - t * dx).powi(2) + (py - a[1] - t * dy).powi(2)).sqrt();
                let half = 0.5 * (wa + (wb - wa) * t);
                // A line thinner than a pixel covers its width's fraction of it.
                let coverage = if half < 0.5 {
                    (2.0 * half) * (1.0 - d).clamp(0.0, 1.0)
                } else {
                    (half + 0.5 - d).clamp(0.0, 1.0)
                } as f32;
                let i = y as usize * self.width + x as usize;
                if coverage > self.ink[i] {
                    self.ink[i] = coverage;
                }
            }
        }
    }

    /// The image: grey level `255 · (1 − ink)`, opaque.
    pub fn to_image(&self) -> Image {
        let mut rgba = Vec::with_capacity(self.ink.len() * 4);
        for &c in &self.ink {
            let g = (255.0 * (1.0 - c.clamp(0.0, 1.0))).round() as u8;
            rgba.extend([g, g, g, 255]);
        }
        Image { width: self.width as u32, height: self.height as u32, rgba }
    }
}
