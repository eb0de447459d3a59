//! The hatches of one view: evenly spaced streamlines of each family (Jobard–Lefer seeding from
//! the strokes already drawn, plus a scan of the picture for regions they cannot reach), traced
//! on the surface and kept only while visible, facing the viewer, in the family's tone range,
//! away from the singularities and from the other strokes of the family.

use crate::HatchOptions;
use crate::families::{family_angle, family_of};
use crate::spacing::ScreenGrid;
use crate::stroke::{Stroke, StrokeKind};
use crate::tone::ToneMap;
use crate::trace::{Sample, Surface};
use crate::visibility::{surface_point_visible, surface_under};
use metrosy_mesh::FaceData;
use metrosy_render::{Camera, DepthBuffer};
use nalgebra::Vector3;
use std::collections::VecDeque;

/// A seed is taken only this fraction of the separation away from other strokes or more
/// (Jobard–Lefer take 1; a little less fills the gaps between diverging strokes that are not
/// quite two separations wide).
const SEED_RATIO: f64 = 0.85;
/// Pixels between samples along a stroke (at most).
const STEP_PX: f64 = 1.0;

/// What every view's hatching reads.
pub(crate) struct Context<'a> {
    pub(crate) surface: &'a Surface<'a>,
    pub(crate) first: &'a FaceData<f64>,
    pub(crate) tone: ToneMap,
    pub(crate) options: &'a HatchOptions,
    /// Depth tolerance in space.
    pub(crate) tolerance: f64,
}

/// The light of a camera in space: `options.light` read in its axes.
pub(crate) fn light_of(camera: &Camera, light: [f64; 3]) -> Vector3<f64> {
    (camera.right() * light[0] + camera.up() * light[1] - camera.forward() * light[2])
        .try_normalize(0.0)
        .unwrap_or_else(|| -camera.forward())
}

/// Darkness of a surface sample seen along `forward` under `light`, two-sided: the normal is
/// turned towards the viewer first.
pub(crate) fn darkness(normal: &Vector3<f64>, forward: &Vector3<f64>, light: &Vector3<f64>) -> f64 {
    let towards = if normal.dot(forward) > 0.0 { -normal } else { *normal };
    ToneMap::darkness(&towards, light)
}

/// One family's strokes in one view.
struct Family<'a, 'c> {
    ctx: &'a Context<'c>,
    camera: &'a Camera,
    depth: &'a DepthBuffer,
    light: Vector3<f64>,
    family: u8,
    grid: ScreenGrid,
    strokes: Vec<Stroke>,
}

impl Family<'_, '_> {
    /// Spacing at a sample if it may carry a stroke of this family, with its projection.
    fn admits(&self, s: &Sample) -> Option<(f64, [f64; 3], f64)> {
        let forward = self.camera.forward();
        if s.normal.dot(&forward).abs() < self.ctx.options.min_facing {
            return None;
        }
        if family_of(s.heading, self.ctx.first[s.face]) != self.family {
            return None;
        }
        let t = darkness(&s.normal, &forward, &self.light);
        let spacing = self.ctx.tone.spacing(t, self.family)?;
        let p = self.camera.project(&s.position);
        surface_point_visible(self.ctx.surface.mesh, self.camera, self.depth, s.face, p, self.ctx.tolerance)
            .then_some((spacing, p, t))
    }

    /// Traces a stroke from the picture point `(x, y)` if a seed may go there; returns its index.
    fn seed(&mut self, x: f64, y: f64) -> Option<usize> {
        let surface = self.ctx.surface;
        let (f, b) = surface_under(surface.mesh, self.camera, self.depth, x, y)?;
        if surface.blocked[f.index()] {
            return None;
        }
        let q = surface.layout_point(f, b)?;
        let heading = family_angle(self.ctx.first[f], self.family);
        let start = surface.sample_at(f, q, heading)?;
        let (spacing, p, _) = self.admits(&start)?;
        if self.grid.near(p[0], p[1], SEED_RATIO * spacing, u32::MAX) {
            return None;
        }
        let half = 0.5 * self.ctx.options.max_length;
        let stop = self.ctx.options.stop_ratio;
        let mut walked = [0.0f64; 2];
        let mut last: [Option<[f64; 3]>; 2] = [None, None];
        let mut kept: Vec<(f64, [f64; 3], f64)> = Vec::new();
        let mut back: Vec<(f64, [f64; 3], f64)> = Vec::new();
        let step = STEP_PX / self.camera.scale();
        let grid = &self.grid;
        // Samples are at most a pixel apart and at least one per face: bounded by the length cap
        // on the picture, up to the faces a pixel holds.
        let max_samples = 2 * (64.0 * (half / STEP_PX + 8.0)) as usize;
        let samples = surface.line(f, q, heading, step, max_samples, |s, forward| {
            let side = usize::from(!forward);
            let Some((spacing, p, t)) = self.admits(s) else { return false };
            if let Some(l) = last[side] {
                walked[side] += ((p[0] - l[0]).powi(2) + (p[1] - l[1]).powi(2)).sqrt();
                // The chord to the last point must be visible too: at an occluding contour both
                // ends can be while the middle passes under it.
                let mid = [0.5 * (p[0] + l[0]), 0.5 * (p[1] + l[1]), 0.5 * (p[2] + l[2])];
                let mesh = self.ctx.surface.mesh;
                if !surface_point_visible(mesh, self.camera, self.depth, s.face, mid, self.ctx.tolerance) {
                    return false;
                }
            }
            if walked[side] > half || grid.near(p[0], p[1], stop * spacing, u32::MAX) {
                return false;
            }
            last[side] = Some(p);
            if forward {
                kept.push((spacing, p, t))
            } else {
                back.push((spacing, p, t))
            }
            true
        });
        // The same order as `line` joins the halves: the backward half reversed, without its
        // repeated seed.
        let mut all: Vec<(f64, [f64; 3], f64)> = back.into_iter().skip(1).rev().collect();
        all.extend(kept);
        debug_assert!(samples.is_empty() || samples.len() == all.len());
        let stroke = self.make_stroke(&all)?;
        let id = self.strokes.len() as u32;
        for p in &stroke.points {
            self.grid.insert(p[0], p[1], id);
        }
        self.strokes.push(stroke);
        Some(id as usize)
    }

    /// The stroke of the kept samples, tapered; `None` if shorter than the shortest kept.
    fn make_stroke(&self, samples: &[(f64, [f64; 3], f64)]) -> Option<Stroke> {
        let mut arc = Vec::with_capacity(samples.len());
        let mut length = 0.0;
        for (i, (_, p, _)) in samples.iter().enumerate() {
            if i > 0 {
                let q = samples[i - 1].1;
                length += ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
            }
            arc.push(length);
        }
        if samples.len() < 2 || length < self.ctx.options.min_length.max(1.0) {
            return None;
        }
        let taper = self.ctx.options.taper;
        let widths = samples
            .iter()
            .zip(&arc)
            .map(|((_, _, t), &a)| {
                let end = a.min(length - a) / taper;
                self.ctx.tone.width(*t) * (0.3 + 0.7 * end.min(1.0))
            })
            .collect();
        Some(Stroke {
            kind: StrokeKind::Hatch { family: self.family },
            points: samples.iter().map(|(_, p, _)| [p[0], p[1]]).collect(),
            depths: samples.iter().map(|(_, p, _)| p[2]).collect(),
            widths,
            spacing: samples.iter().map(|(s, _, _)| *s).collect(),
        })
    }

    /// Candidate seeds beside stroke `k`: one separation to each side, every half separation,
    /// and one beyond each end.
    fn neighbours(&self, k: usize, out: &mut VecDeque<(f64, f64)>) {
        let s = &self.strokes[k];
        let n = s.points.len();
        let mut since = f64::INFINITY;
        for i in 0..n {
            let (a, b) = (s.points[i.saturating_sub(1)], s.points[(i + 1).min(n - 1)]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len = (dx * dx + dy * dy).sqrt();
            if i > 0 {
                let p = s.points[i - 1];
                since += ((s.points[i][0] - p[0]).powi(2) + (s.points[i][1] - p[1]).powi(2)).sqrt();
            }
            let d = s.spacing[i];
            if len <= 0.0 || since < 0.5 * d {
                continue;
            }
            since = 0.0;
            let (nx, ny) = (-dy / len, dx / len);
            let p = s.points[i];
            out.push_back((p[0] + nx * d, p[1] + ny * d));
            out.push_back((p[0] - nx * d, p[1] - ny * d));
        }
        for (end, before) in [(0, 1.min(n - 1)), (n - 1, n.saturating_sub(2))] {
            let (p, q) = (s.points[end], s.points[before]);
            let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
            let len = (dx * dx + dy * dy).sqrt();
            if len > 0.0 {
                let d = s.spacing[end];
                out.push_back((p[0] + dx / len * d, p[1] + dy / len * d));
            }
        }
    }
}

/// The hatches of both families in the view of `camera`.
pub(crate) fn hatch_view(ctx: &Context<'_>, camera: &Camera, depth: &DepthBuffer) -> Vec<Stroke> {
    let light = light_of(camera, ctx.options.light);
    let mut out = Vec::new();
    for family in [0u8, 1] {
        let mut fam = Family {
            ctx,
            camera,
            depth,
            light,
            family,
            grid: ScreenGrid::new(depth.width, depth.height, ctx.options.stroke_spacing),
            strokes: Vec::new(),
        };
        let (x0, y0, w, h) = camera.viewport();
        let scan = ctx.options.stroke_spacing;
        let mut queue = VecDeque::new();
        let mut y = y0 + 0.5 * scan;
        while y < y0 + h {
            let mut x = x0 + 0.5 * scan;
            while x < x0 + w {
                if let Some(k) = fam.seed(x, y) {
                    fam.neighbours(k, &mut queue);
                    while let Some((sx, sy)) = queue.pop_front() {
                        if let Some(k) = fam.seed(sx, sy) {
                            fam.neighbours(k, &mut queue);
                        }
                    }
                }
                x += scan;
            }
            y += scan;
        }
        out.extend(fam.strokes);
    }
    out
}
