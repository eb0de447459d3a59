//! Reading a design spec: Directional's `.sings` or the JSON spec.

use crate::CliError;
use metrosy_mesh::SurfaceMesh;
use metrosy_rosy::{RosySpec, SpecFile, io};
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
    if is_json(path, &text) {
        let file = SpecFile::parse(&text).map_err(|e| bad(&e))?;
        Ok((file.to_spec(mesh).map_err(|e| bad(&e))?, file.refine))
    } else {
        let sings = io::parse_sings(&text, Some(mesh.num_vertices())).map_err(|e| bad(&e))?;
        Ok((RosySpec::new(sings.n, sings.singularities), false))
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
