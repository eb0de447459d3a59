//! Reading a design spec: Directional's `.sings` or the JSON spec.

use crate::CliError;
use metrosy::mesh::{SurfaceMesh, VertexId};
use metrosy::rosy::compensation::CompensationError;
use metrosy::rosy::io::SpecFile;
use metrosy::rosy::{DesignError, RosySpec, io};
use std::path::Path;

/// Whether `path` holds a JSON spec (by extension, or a first non-blank character `{`).
fn is_json(path: &Path, text: &str) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json")) || text.trim_start().starts_with('{')
}

/// Reads the spec at `path` for `mesh`.
pub(crate) fn read(path: &Path, mesh: &SurfaceMesh) -> Result<RosySpec, CliError> {
    read_with_refine(path, mesh).map(|(spec, _)| spec)
}

/// Reads the spec at `path` for `mesh`, with whether it asks for refinement (`"refine": true`).
pub(crate) fn read_with_refine(path: &Path, mesh: &SurfaceMesh) -> Result<(RosySpec, bool), CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("cannot read spec {}: {e}", path.display())))?;
    let bad = |e: &dyn std::fmt::Display| {
        CliError::input(format!(
            "spec {}: {e}. A spec is a Directional .sings file (first line `N count`, then one `vertex k` \
             per line, vertices 0-based, index k/N) or a JSON spec (see `metrosy design --help`).",
            path.display()
        ))
    };
    let (spec, refine) = if is_json(path, &text) {
        let file = SpecFile::parse(&text).map_err(|e| bad(&e))?;
        (file.to_spec(mesh).map_err(|e| bad(&e))?, file.refine)
    } else {
        let sings = io::parse_sings(&text, Some(mesh.num_vertices())).map_err(|e| bad(&e))?;
        (RosySpec::new(sings.n, sings.singularities), false)
    };
    for &(v, k) in &spec.singularities {
        if let Some(why) = not_interior(mesh, v) {
            return Err(CliError::input(format!(
                "spec {}: the singularity at vertex {} (k = {k}) {why}; singularities must be interior vertices \
                 (the field turns around a vertex's full ring of faces)",
                path.display(),
                v.0
            )));
        }
    }
    Ok((spec, refine))
}

/// Why `v` cannot carry a singularity, if it cannot: on the boundary, or in no face.
fn not_interior(mesh: &SurfaceMesh, v: VertexId) -> Option<&'static str> {
    if v.index() >= mesh.num_vertices() || mesh.is_interior_vertex(v) {
        None
    } else if mesh.is_boundary_vertex(v) {
        Some("is on the boundary")
    } else {
        Some("is in no face (an unreferenced vertex)")
    }
}

/// What to do about a failed design, for the error message: the hint that fits the error.
pub(crate) fn design_hint(mesh: &SurfaceMesh, e: &DesignError) -> String {
    match e {
        DesignError::PoincareHopf { .. } => {
            " (on a closed surface the k of all singularities must sum to N·χ: see `metrosy info MESH` for χ)".into()
        }
        DesignError::Compensation(CompensationError::NotInterior { vertex }) => match not_interior(mesh, *vertex) {
            Some(why) => format!(" (vertex {} {why}: singularities must be interior vertices)", vertex.0),
            None => " (singularities must be interior vertices)".into(),
        },
        DesignError::Compensation(CompensationError::VertexOutOfRange { .. }) => {
            " (vertex numbers are 0-based, below the mesh's vertex count)".into()
        }
        _ => String::new(),
    }
}

/// The singularities of a `.sings` file (for `check`).
pub(crate) fn read_sings(path: &Path, mesh: &SurfaceMesh) -> Result<io::Sings, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("cannot read spec {}: {e}", path.display())))?;
    if is_json(path, &text) {
        let spec = read(path, mesh)?;
        return Ok(io::Sings { n: spec.n, singularities: spec.singularities });
    }
    io::parse_sings(&text, Some(mesh.num_vertices()))
        .map_err(|e| CliError::input(format!("spec {}: {e}", path.display())))
}
