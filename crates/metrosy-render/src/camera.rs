//! Orthographic views that frame the model automatically.

use metrosy_mesh::SurfaceMesh;
use nalgebra::{Matrix3, Point3, Vector3};

/// An orthographic view: looking along `forward`, `up` pointing up in the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Viewing direction (from the eye into the scene), unit.
    pub forward: Vector3<f64>,
    /// Image up, unit and orthogonal to `forward`.
    pub up: Vector3<f64>,
}

impl View {
    /// A view along `forward` with `up` made orthogonal to it (a fallback is chosen when they
    /// are parallel).
    pub fn new(forward: Vector3<f64>, up: Vector3<f64>) -> Self {
        let f = forward.try_normalize(0.0).unwrap_or_else(Vector3::z);
        let mut u = up - f * f.dot(&up);
        if u.norm() < 1e-9 {
            u = if f.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
            u -= f * f.dot(&u);
        }
        Self { forward: f, up: u.normalize() }
    }
    /// Image right.
    pub fn right(&self) -> Vector3<f64> {
        self.forward.cross(&self.up)
    }
}

/// Which views to draw.
#[derive(Clone, Debug, PartialEq)]
pub enum Views {
    /// One view for surfaces with boundary, front and back for closed ones, chosen from the
    /// principal axes so that the model shows its largest silhouette.
    Auto,
    /// These views, side by side.
    Custom(Vec<View>),
}

impl Views {
    /// The views [`Views::Auto`] chooses for `mesh`, fixed: to draw another mesh of the same
    /// shape (a remesh of it) from the same sides.
    pub fn auto_for(mesh: &SurfaceMesh) -> Self {
        Views::Custom(auto_views(mesh))
    }
}

/// Principal axes of the referenced vertices, largest spread first.
pub(crate) fn principal_axes(mesh: &SurfaceMesh) -> (Point3<f64>, [Vector3<f64>; 3]) {
    let pts: Vec<Vector3<f64>> =
        mesh.vertices().filter(|&v| mesh.is_referenced(v)).map(|v| mesh.position(v).coords).collect();
    let n = pts.len().max(1) as f64;
    let c = pts.iter().sum::<Vector3<f64>>() / n;
    let mut cov = Matrix3::zeros();
    for p in &pts {
        let d = p - c;
        cov += d * d.transpose();
    }
    let eig = cov.symmetric_eigen();
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let axis = |i: usize| Vector3::from(eig.eigenvectors.column(order[i]));
    (Point3::from(c), [axis(0), axis(1), axis(2)])
}

/// The views `Views::Auto` stands for.
pub(crate) fn auto_views(mesh: &SurfaceMesh) -> Vec<View> {
    let (_, [major, _, minor]) = principal_axes(mesh);
    // Prefer the world z axis as "up" when the model is roughly upright; otherwise the major axis.
    let up = if Vector3::z().cross(&minor).norm() > 0.5 { Vector3::z() } else { major };
    let front = View::new(minor, up);
    if mesh.num_boundary_halfedges() > 0 { vec![front] } else { vec![front, View::new(-minor, up)] }
}
