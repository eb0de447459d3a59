//! SVG output with the content of the PNG: visible faces back to front, visible overlays.

use crate::raster::shade;
use crate::scene::Scene;
use crate::simplify::simplified;
use crate::surface::SurfaceImage;
use crate::{RenderError, RenderOptions};
use metrosy_mesh::{FaceId, SurfaceMesh};
use std::fmt::Write;

/// The scene as an SVG document of `options.width × options.height`, with the same views as
/// [`crate::render`]. Faces hidden in the z-buffer are left out, so the file stays small.
pub fn render_svg(scene: &Scene<'_>, options: &RenderOptions) -> Result<String, RenderError> {
    SvgSurface::new(scene.mesh, options)?.render(scene)
}

/// The surface part of an SVG picture, made once: the visible faces of every view as polygons
/// (back to front) and a depth buffer at the output resolution that decides which parts of a
/// scene's overlays show. [`SvgSurface::render`] adds a scene's overlays.
#[derive(Clone, Debug)]
pub struct SvgSurface<'a> {
    surface: SurfaceImage<'a>,
    /// Per view, its `<polygon>` elements.
    faces: Vec<String>,
}

impl<'a> SvgSurface<'a> {
    /// The visible faces of `mesh` for these options (supersampling does not apply: the
    /// visibility is decided at the output resolution).
    pub fn new(mesh: &'a SurfaceMesh, options: &RenderOptions) -> Result<Self, RenderError> {
        let surface = SurfaceImage::new(mesh, &options.clone().with_supersample(1))?;
        let normals = mesh.vertex_normals();
        let base = options.surface.0;
        let faces = surface
            .projections
            .iter()
            .zip(&surface.visible)
            .map(|(proj, visible)| {
                let mut order: Vec<(f64, usize)> = mesh
                    .faces()
                    .filter(|f| visible[f.index()])
                    .map(|f| {
                        let z: f64 = mesh.face_vertices(f).iter().map(|&v| proj.project(mesh.position(v))[2]).sum();
                        (z, f.index())
                    })
                    .collect();
                order.sort_by(|a, b| b.0.total_cmp(&a.0));
                let mut svg = String::new();
                for (_, f) in order {
                    let vs = mesh.face_vertices(FaceId::new(f));
                    let n = (normals[vs[0]] + normals[vs[1]] + normals[vs[2]]).normalize();
                    let l = shade(&n, &proj.forward(), &proj.up()).powf(1.0 / 2.2);
                    let c = base.map(|x| (f32::from(x) * l).min(255.0) as u8);
                    let fill = format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]);
                    let _ = write!(svg, r#"<polygon points=""#);
                    for (i, &v) in vs.iter().enumerate() {
                        let p = proj.project(mesh.position(v));
                        let _ = write!(svg, "{}{:.1},{:.1}", if i == 0 { "" } else { " " }, p[0], p[1]);
                    }
                    let _ = writeln!(svg, r#"" fill="{fill}" stroke="{fill}" stroke-width="0.3"/>"#);
                }
                svg
            })
            .collect();
        Ok(Self { surface, faces })
    }

    /// The SVG document of the scene's overlays over the surface. The scene must be of the same
    /// mesh ([`RenderError::OtherMesh`] otherwise).
    pub fn render(&self, scene: &Scene<'_>) -> Result<String, RenderError> {
        if !std::ptr::eq(scene.mesh, self.surface.mesh()) {
            return Err(RenderError::OtherMesh);
        }
        let options = self.surface.options();
        let (w, h) = (options.width, options.height);
        let bias = options.depth_bias(scene.mesh);
        let mut svg = String::new();
        let _ = writeln!(
            svg,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}"><rect width="100%" height="100%" fill="{}"/>"#,
            options.background.hex()
        );
        for (proj, faces) in self.surface.projections.iter().zip(&self.faces) {
            svg.push_str(faces);
            for line in &scene.polylines {
                // As in the PNG: points within a quarter pixel and a quarter of the depth bias of
                // the chord over them are not written (`simplify`).
                let pts: Vec<[f64; 3]> = line.points.iter().map(|p| proj.project(p)).collect();
                let pts = simplified(&pts, line.closed, 0.25, 0.25 * bias);
                let n = pts.len();
                let segments = if line.closed { n } else { n.saturating_sub(1) };
                let mut path = String::new();
                let mut pen_down = false;
                for s in 0..segments {
                    let (a, b) = (pts[s], pts[(s + 1) % n]);
                    let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0, (a[2] + b[2]) / 2.0];
                    if self.surface.is_visible(mid[0], mid[1], mid[2], bias) {
                        if !pen_down {
                            push_point(&mut path, 'M', a);
                            pen_down = true;
                        }
                        push_point(&mut path, 'L', b);
                    } else {
                        pen_down = false;
                    }
                }
                if !path.is_empty() {
                    let _ = writeln!(
                        svg,
                        r#"<path d="{path}" fill="none" stroke="{}" stroke-opacity="{:.3}" stroke-width="{}" stroke-linecap="round"/>"#,
                        line.color.hex(),
                        f32::from(line.color.0[3]) / 255.0,
                        line.width
                    );
                }
            }
            for m in &scene.markers {
                let [x, y, z] = proj.project(&m.position);
                if self.surface.is_visible(x, y, z, 3.0 * bias) {
                    let _ = writeln!(
                        svg,
                        r##"<circle cx="{x:.1}" cy="{y:.1}" r="{}" fill="{}" stroke="#202020" stroke-width="{:.1}"/>"##,
                        m.radius,
                        m.color.hex(),
                        (m.radius * 0.2).max(1.0)
                    );
                }
            }
        }
        svg.push_str("</svg>\n");
        Ok(svg)
    }
}

/// Appends `{cmd}{x:.1},{y:.1}` of a screen point: one decimal, as `{:.1}` writes it but without
/// the float formatter (a streamline picture writes tens of thousands; ties of the last digit
/// round away from zero here, half to even there — a twentieth of a pixel).
fn push_point(path: &mut String, cmd: char, p: [f64; 3]) {
    path.push(cmd);
    push_tenths(path, p[0]);
    path.push(',');
    push_tenths(path, p[1]);
}

/// Appends `x` with one decimal.
fn push_tenths(out: &mut String, x: f64) {
    let t = (x * 10.0).round();
    if t.is_nan() || t.abs() >= 1e15 {
        let _ = write!(out, "{x:.1}");
        return;
    }
    let t = t as i64;
    if t < 0 {
        out.push('-');
    }
    let _ = write!(out, "{}.{}", t.unsigned_abs() / 10, t.unsigned_abs() % 10);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tenths_are_written_as_the_formatter_writes_them_off_ties() {
        for &x in &[0.0, 1.0, -1.0, 12.34, -12.36, 0.04, 799.96, 1e6 + 0.3, -0.97] {
            let mut s = String::new();
            push_tenths(&mut s, x);
            let want = format!("{x:.1}");
            // `{:.1}` writes -0.0 for small negatives; the path's "0.0" is the same point.
            assert_eq!(s, if want == "-0.0" { "0.0".to_string() } else { want }, "x = {x}");
        }
        let mut s = String::new();
        push_tenths(&mut s, f64::INFINITY);
        assert_eq!(s, "inf");
    }
}
