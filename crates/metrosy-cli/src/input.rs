//! Reading the user's mesh: a file or a built-in, as a soup first so that a bad file can still
//! be described.

use crate::CliError;
use crate::builtin;
use metrosy_mesh::io::{self, MeshSource};
use metrosy_mesh::nalgebra::Point3;

/// A mesh as read, before validation.
pub(crate) struct Soup {
    /// What the user named.
    pub name: String,
    /// Positions.
    pub positions: Vec<Point3<f64>>,
    /// Triangles.
    pub triangles: Vec<[u32; 3]>,
    /// Polygons of more than three sides that were fan-triangulated.
    pub polygons_triangulated: usize,
}

/// Reads `spec`: a path, or `builtin:NAME`.
pub(crate) fn read(spec: &str) -> Result<Soup, CliError> {
    if let Some(name) = spec.strip_prefix("builtin:") {
        let mesh = builtin::mesh(name).ok_or_else(|| {
            CliError(format!("there is no built-in mesh '{name}'; the built-ins are: {}", builtin::NAMES.join(", ")))
        })?;
        return Ok(Soup {
            name: spec.to_string(),
            positions: mesh.positions().as_slice().to_vec(),
            triangles: mesh.triangles(),
            polygons_triangulated: 0,
        });
    }
    let MeshSource { positions, triangles, polygons_triangulated, .. } = io::read_source(spec)?;
    Ok(Soup { name: spec.to_string(), positions, triangles, polygons_triangulated })
}
