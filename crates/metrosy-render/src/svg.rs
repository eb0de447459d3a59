//! SVG output with the content of the PNG: visible faces back to front, visible overlays.

use crate::raster::{Frame, Projection, shade, vertex_normals};
use crate::scene::Scene;
use crate::{RenderError, RenderOptions};
use std::fmt::Write;

/// The scene as an SVG document of `options.width × options.height`, with the same views as
/// [`crate::render`]. Faces hidden in the z-buffer are left out, so the file stays small.
pub fn render_svg(scene: &Scene<'_>, options: &RenderOptions) -> Result<String, RenderError> {
    options.check(scene.mesh)?;
    let (w, h) = (options.width as usize, options.height as usize);
    let views = options.resolve_views(scene.mesh);
    let normals = vertex_normals(scene.mesh);
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}"><rect width="100%" height="100%" fill="{}"/>"#,
        options.background.hex()
    );
    let bias = options.depth_bias(scene.mesh);
    for (k, view) in views.iter().enumerate() {
        let viewport = options.viewport(k, views.len(), 1);
        let proj = Projection::frame(scene.mesh, *view, viewport, options.margin);
        let mut frame = Frame::new(w, h, options.background);
        let visible = frame.triangles(scene.mesh, &proj, options.surface, &normals);
        let mut faces: Vec<(f64, usize)> = scene
            .mesh
            .faces()
            .filter(|f| visible[f.index()])
            .map(|f| {
                let z: f64 = scene.mesh.face_vertices(f).iter().map(|&v| proj.project(scene.mesh.position(v))[2]).sum();
                (z, f.index())
            })
            .collect();
        faces.sort_by(|a, b| b.0.total_cmp(&a.0));
        let base = options.surface.0;
        for (_, f) in faces {
            let f = metrosy_mesh::FaceId::new(f);
            let vs = scene.mesh.face_vertices(f);
            let n = (normals[vs[0].index()] + normals[vs[1].index()] + normals[vs[2].index()]).normalize();
            let l = shade(&n, &proj.forward(), &view.up).powf(1.0 / 2.2);
            let c = base.map(|x| (f32::from(x) * l).min(255.0) as u8);
            let pts: Vec<String> = vs
                .iter()
                .map(|&v| {
                    let p = proj.project(scene.mesh.position(v));
                    format!("{:.1},{:.1}", p[0], p[1])
                })
                .collect();
            let fill = format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]);
            let _ = writeln!(
                svg,
                r#"<polygon points="{}" fill="{fill}" stroke="{fill}" stroke-width="0.3"/>"#,
                pts.join(" ")
            );
        }
        for line in &scene.polylines {
            let pts: Vec<[f64; 3]> = line.points.iter().map(|p| proj.project(p)).collect();
            let n = pts.len();
            let segments = if line.closed { n } else { n.saturating_sub(1) };
            let mut path = String::new();
            let mut pen_down = false;
            for s in 0..segments {
                let (a, b) = (pts[s], pts[(s + 1) % n]);
                let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0, (a[2] + b[2]) / 2.0];
                if frame.is_visible(mid[0], mid[1], mid[2], bias) {
                    if !pen_down {
                        let _ = write!(path, "M{:.1},{:.1}", a[0], a[1]);
                        pen_down = true;
                    }
                    let _ = write!(path, "L{:.1},{:.1}", b[0], b[1]);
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
            if frame.is_visible(x, y, z, 3.0 * bias) {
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
