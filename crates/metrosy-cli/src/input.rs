//! Reading the user's mesh: a file or a built-in, as a soup first so that a bad file can still
//! be described.

use crate::CliError;
use crate::builtin;
use metrosy::mesh::io::{self, MeshSource};
use metrosy::mesh::nalgebra::Point3;
use metrosy::mesh::{SurfaceMesh, validate};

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
            CliError::input(format!(
                "there is no built-in mesh '{name}'; the built-ins are: {}",
                builtin::NAMES.join(", ")
            ))
        })?;
        return Ok(Soup {
            name: spec.to_string(),
            positions: mesh.positions().as_slice().to_vec(),
            triangles: mesh.triangles(),
            polygons_triangulated: 0,
        });
    }
    let MeshSource { positions, triangles, polygons_triangulated, .. } =
        // The error names the file already.
        io::read_source(spec).map_err(|e| CliError::input(format!("cannot read mesh {e}")))?;
    Ok(Soup { name: spec.to_string(), positions, triangles, polygons_triangulated })
}

/// Most validation problems listed in an error message.
const LISTED_PROBLEMS: usize = 8;

/// Reads and validates `spec`. A mesh with a fatal problem (not a manifold, consistently
/// oriented triangle mesh) is an error that lists them; non-fatal ones (unreferenced vertices,
/// zero-area faces) are reported on stderr and the mesh is used as it is — unreferenced vertices
/// keep their numbers and are ignored, a zero-area face fails where geometry needs it. Nothing
/// is repaired.
pub(crate) fn load_mesh(spec: &str) -> Result<(String, SurfaceMesh), CliError> {
    let soup = read(spec)?;
    // The detailed check and the halfedge build are independent reads of the soup: on two
    // threads (each about 9 ms of amphora's 22 ms load in a fresh process). The build's own
    // error is used only if the check finds nothing fatal.
    let (report, built) = std::thread::scope(|s| {
        let check = s.spawn(|| validate(&soup.positions, &soup.triangles));
        let built = SurfaceMesh::new(soup.positions.clone(), soup.triangles.clone());
        (check.join(), built)
    });
    let report = report.map_err(|_| CliError::input(format!("{spec}: the mesh check's thread failed")))?;
    if report.has_fatal() {
        let fatal: Vec<String> = report.fatal().map(|p| p.to_string()).collect();
        let mut message = format!(
            "{spec} is not a manifold, consistently oriented triangle mesh ({} problem{}): {}",
            fatal.len(),
            if fatal.len() == 1 { "" } else { "s" },
            fatal.iter().take(LISTED_PROBLEMS).cloned().collect::<Vec<_>>().join("; ")
        );
        if fatal.len() > LISTED_PROBLEMS {
            message.push_str(&format!("; and {} more", fatal.len() - LISTED_PROBLEMS));
        }
        message.push_str(
            ". `metrosy repair MESH --out FIXED.obj` welds duplicate vertices, removes degenerate and duplicate \
             faces, splits pinch vertices and orients consistently (`--largest` keeps the largest component; \
             vertex and face numbers change); `metrosy info MESH` lists every problem.",
        );
        return Err(CliError::input(message));
    }
    for warning in report.warnings() {
        eprintln!("warning: {spec}: {warning}");
    }
    let mesh = built.map_err(|e| CliError::input(format!("{spec} is not a valid mesh: {e}")))?;
    Ok((soup.name, mesh))
}
