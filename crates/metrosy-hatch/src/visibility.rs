//! Visibility against the rendered depth buffer: a stroke point is drawn only where no surface
//! lies in front of it by more than a tolerance; a point on the picture is found back on the
//! surface through the face the buffer holds there.

use metrosy_mesh::{FaceId, SurfaceMesh};
use metrosy_render::{Camera, DepthBuffer};

/// Whether the projected point `p = (x, y, z)` of a stroke on face `face` of the surface is
/// visible: the face the depth buffer holds at its pixel is `face`, or its plane, evaluated at
/// `(x, y)` itself rather than at the pixel centre (which matters on steep faces), is not in
/// front of `p` by more than `tolerance`. A pixel without surface hides nothing.
pub(crate) fn surface_point_visible(
    mesh: &SurfaceMesh,
    camera: &Camera,
    depth: &DepthBuffer,
    face: FaceId,
    p: [f64; 3],
    tolerance: f64,
) -> bool {
    let Some(i) = depth.index(p[0], p[1]) else { return false };
    let Some(g) = depth.face[i] else { return true };
    if g == face {
        return true;
    }
    let [a, b, c] = mesh.face_vertices(g).map(|v| camera.project(mesh.position(v)));
    let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if area.abs() < 1e-12 {
        return p[2] <= f64::from(depth.depth[i]) + tolerance;
    }
    let w0 = ((b[0] - p[0]) * (c[1] - p[1]) - (b[1] - p[1]) * (c[0] - p[0])) / area;
    let w1 = ((c[0] - p[0]) * (a[1] - p[1]) - (c[1] - p[1]) * (a[0] - p[0])) / area;
    let z = w0 * a[2] + w1 * b[2] + (1.0 - w0 - w1) * c[2];
    p[2] <= z + tolerance
}

/// Whether a point of an outline (on a silhouette or boundary, where the depth buffer jumps) is
/// visible: some pixel of its 3×3 neighbourhood holds no surface clearly in front of it.
pub(crate) fn outline_point_visible(depth: &DepthBuffer, p: [f64; 3], tolerance: f64) -> bool {
    if depth.index(p[0], p[1]).is_none() {
        return false;
    }
    let mut visible = false;
    for dy in [-1.0, 0.0, 1.0] {
        for dx in [-1.0, 0.0, 1.0] {
            let (x, y) = (p[0] + dx, p[1] + dy);
            if depth.index(x, y).is_some() && p[2] <= f64::from(depth.depth_at(x, y)) + tolerance {
                visible = true;
            }
        }
    }
    visible
}

/// The visible surface point under pixel position `(x, y)`: its face and barycentric
/// coordinates there (from the projected triangle: the projection is affine).
pub(crate) fn surface_under(
    mesh: &SurfaceMesh,
    camera: &Camera,
    depth: &DepthBuffer,
    x: f64,
    y: f64,
) -> Option<(FaceId, [f64; 3])> {
    let f = depth.face[depth.index(x, y)?]?;
    let [a, b, c] = mesh.face_vertices(f).map(|v| camera.project(mesh.position(v)));
    let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if area.abs() < 1e-12 {
        return None;
    }
    let w0 = ((b[0] - x) * (c[1] - y) - (b[1] - y) * (c[0] - x)) / area;
    let w1 = ((c[0] - x) * (a[1] - y) - (c[1] - y) * (a[0] - x)) / area;
    let w2 = 1.0 - w0 - w1;
    // The pixel centre is inside; a point off-centre may be just outside: clamp into the face.
    let clamp = |w: f64| w.clamp(0.0, 1.0);
    let (w0, w1, w2) = (clamp(w0), clamp(w1), clamp(w2));
    let sum = w0 + w1 + w2;
    (sum > 0.0).then(|| (f, [w0 / sum, w1 / sum, w2 / sum]))
}
