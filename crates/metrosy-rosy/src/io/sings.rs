//! Directional's `.sings`: a line `N count`, then `count` lines `vertex k` (index k/N).

use super::{FileError, FileErrorKind, FormatError, FormatErrorKind, at, header, integer, lines, vertex_id};
use metrosy_mesh::{SurfaceMesh, VertexId};
use std::fmt::Write as _;
use std::path::Path;

/// The contents of a `.sings` file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Sings {
    /// Symmetry order N.
    pub n: u32,
    /// `(vertex, k)` with index k/N, in file order.
    pub singularities: Vec<(VertexId, i32)>,
}

impl From<Sings> for crate::RosySpec {
    /// The spec of a `.sings` file: its N and singularities, default turning numbers, the flat
    /// cone metric.
    fn from(s: Sings) -> Self {
        crate::RosySpec::new(s.n, s.singularities)
    }
}

/// Parses `.sings` text; with `num_vertices`, vertices must be below it.
pub fn parse_sings(text: &str, num_vertices: Option<usize>) -> Result<Sings, FormatError> {
    let mut it = lines(text);
    let (l0, head) = it.next().ok_or(at(1, FormatErrorKind::MissingHeader))?;
    let (n, count) = header(l0, &head)?;
    let mut singularities = Vec::new();
    let mut seen = std::collections::HashSet::new();
    let mut last = l0;
    for (line, t) in it {
        last = line;
        if singularities.len() == count {
            return Err(at(line, FormatErrorKind::WrongCount { declared: count, found: count + 1 }));
        }
        if t.len() != 2 {
            return Err(at(line, FormatErrorKind::ValueCount { expected: 2, found: t.len() }));
        }
        let v = vertex_id(line, t[0])?;
        let k: i32 = integer(line, t[1])?;
        let limit = num_vertices.unwrap_or(u32::MAX as usize - 1);
        if v >= limit as u64 {
            return Err(at(line, FormatErrorKind::VertexOutOfRange { vertex: v, vertices: limit }));
        }
        if !seen.insert(v) {
            return Err(at(line, FormatErrorKind::DuplicateVertex { vertex: VertexId(v as u32) }));
        }
        singularities.push((VertexId(v as u32), k));
    }
    if singularities.len() != count {
        return Err(at(last, FormatErrorKind::WrongCount { declared: count, found: singularities.len() }));
    }
    Ok(Sings { n, singularities })
}

/// `.sings` text for `singularities` (index k/N each).
pub fn format_sings(n: u32, singularities: &[(VertexId, i32)]) -> String {
    let mut s = format!("{n} {}\n", singularities.len());
    for (v, k) in singularities {
        let _ = writeln!(s, "{} {k}", v.0);
    }
    s
}

/// Reads a `.sings` file; with a mesh, vertices must be in range.
pub fn read_sings(path: impl AsRef<Path>, mesh: Option<&SurfaceMesh>) -> Result<Sings, FileError> {
    let path = path.as_ref();
    let err = |kind: FileErrorKind| FileError { path: path.to_path_buf(), kind };
    let text = std::fs::read_to_string(path).map_err(|e| err(e.into()))?;
    parse_sings(&text, mesh.map(|m| m.num_vertices())).map_err(|e| err(e.into()))
}

/// Writes a `.sings` file.
pub fn write_sings(path: impl AsRef<Path>, n: u32, singularities: &[(VertexId, i32)]) -> Result<(), FileError> {
    let path = path.as_ref();
    std::fs::write(path, format_sings(n, singularities))
        .map_err(|e| FileError { path: path.to_path_buf(), kind: e.into() })
}
