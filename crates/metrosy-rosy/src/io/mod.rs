//! Directional's text formats: `.sings` (singularities) and `.rawfield` (N vectors per face).
//!
//! `.sings`: a line `N count`, then `count` lines `vertex k` (index k/N, vertices 0-based).
//! `.rawfield`: a line `N numFaces`, then per face the N tangent vectors as 3N numbers, in any
//! order (Directional does not promise a counter-clockwise one). Readers take text already in
//! memory or a path; counts in headers are checked against the mesh and the lines present
//! before anything is kept, so a lying header costs nothing.
//!
//! In modules as the mesh crate's `io`: `sings`, `rawfield`, and `spec` (the JSON design spec,
//! [`SpecFile`]); the errors and the line reader here.

mod rawfield;
mod sings;
pub mod spec;

pub use rawfield::{RawfieldOptions, format_rawfield, parse_rawfield, read_rawfield, write_rawfield};
pub use sings::{Sings, format_sings, parse_sings, read_sings, write_sings};
pub use spec::{BaseEntry, LoopEntry, SingularityEntry, SpecFile, SpecFileError};

use crate::field::FieldError;
use metrosy_mesh::{FaceId, VertexId};
use std::path::PathBuf;

/// What is wrong with a file's contents.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FormatErrorKind {
    /// The file has no header line.
    #[error("missing header line `N count`")]
    MissingHeader,
    /// A token is not a number of the expected kind.
    #[error("`{token}` is not {expected}")]
    BadNumber {
        /// The token.
        token: String,
        /// What was expected ("an integer", "a number").
        expected: &'static str,
    },
    /// A line has the wrong number of values.
    #[error("expected {expected} values, found {found}")]
    ValueCount {
        /// Values expected.
        expected: usize,
        /// Values found.
        found: usize,
    },
    /// N = 0.
    #[error("symmetry order N = 0")]
    ZeroOrder,
    /// The header's count disagrees with the entries present.
    #[error("header declares {declared} entries, the file has {found}")]
    WrongCount {
        /// Declared in the header.
        declared: usize,
        /// Entries present.
        found: usize,
    },
    /// The header's face count disagrees with the mesh.
    #[error("header declares {declared} faces, the mesh has {faces}")]
    FaceCount {
        /// Declared in the header.
        declared: usize,
        /// Faces of the mesh.
        faces: usize,
    },
    /// A vertex is outside the mesh.
    #[error("vertex {vertex} is out of range (mesh has {vertices} vertices)")]
    VertexOutOfRange {
        /// The vertex.
        vertex: u64,
        /// Vertices of the mesh.
        vertices: usize,
    },
    /// A vertex id is negative (ids are 0-based).
    #[error("vertex {vertex} is negative: vertex ids are 0-based, from 0 to the mesh's vertex count − 1")]
    NegativeVertex {
        /// The id as written.
        vertex: i64,
    },
    /// The same vertex is listed twice.
    #[error("{vertex} is listed twice")]
    DuplicateVertex {
        /// The vertex.
        vertex: VertexId,
    },
    /// A value is not finite.
    #[error("non-finite value {value}")]
    NonFinite {
        /// The value.
        value: f64,
    },
    /// A face's vector is zero.
    #[error("{face}: vector {vector} is zero")]
    ZeroVector {
        /// The face.
        face: FaceId,
        /// Which of its N vectors.
        vector: usize,
    },
    /// A vector leaves the face plane by more than the tolerance.
    #[error("{face}: vector {vector} leaves the face plane (sine of its angle to it: {sine:.3e})")]
    OffPlane {
        /// The face.
        face: FaceId,
        /// Which of its N vectors.
        vector: usize,
        /// `|v · n| / |v|`.
        sine: f64,
    },
    /// The N vectors of a face are not a rotationally symmetric set.
    #[error("{face}: vectors are not an N-RoSy ({reason})")]
    NotRosy {
        /// The face.
        face: FaceId,
        /// What fails.
        reason: String,
    },
    /// A face has zero area in the mesh, so it has no tangent plane.
    #[error("{face} of the mesh has zero area")]
    DegenerateFace {
        /// The face.
        face: FaceId,
    },
    /// The values read do not make a field.
    #[error(transparent)]
    Field(#[from] FieldError),
}

/// A format error at a line (1-based).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("line {line}: {kind}")]
pub struct FormatError {
    /// Line number, 1-based.
    pub line: usize,
    /// What is wrong.
    pub kind: FormatErrorKind,
}

/// What went wrong with a file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FileErrorKind {
    /// Reading or writing failed.
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// The contents are malformed.
    #[error(transparent)]
    Format(#[from] FormatError),
    /// The field to write does not fit the mesh.
    #[error(transparent)]
    Field(#[from] FieldError),
}

/// An error reading or writing a file, with its path.
#[derive(Debug, thiserror::Error)]
#[error("{}: {kind}", .path.display())]
pub struct FileError {
    /// The file.
    pub path: PathBuf,
    /// What went wrong.
    pub kind: FileErrorKind,
}

fn at(line: usize, kind: FormatErrorKind) -> FormatError {
    FormatError { line, kind }
}

/// Non-empty lines with their 1-based numbers, comments (`#`) dropped.
fn lines(text: &str) -> impl Iterator<Item = (usize, Vec<&str>)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.split('#').next().unwrap_or("").split_whitespace().collect::<Vec<_>>()))
        .filter(|(_, t)| !t.is_empty())
}

fn integer<T: std::str::FromStr>(line: usize, token: &str) -> Result<T, FormatError> {
    token.parse().map_err(|_| at(line, FormatErrorKind::BadNumber { token: token.into(), expected: "an integer" }))
}

/// A vertex id: a non-negative integer; a negative one is named as such, not as a non-integer.
fn vertex_id(line: usize, token: &str) -> Result<u64, FormatError> {
    match (token.parse::<u64>(), token.parse::<i64>()) {
        (Ok(v), _) => Ok(v),
        (Err(_), Ok(v)) if v < 0 => Err(at(line, FormatErrorKind::NegativeVertex { vertex: v })),
        _ => Err(at(line, FormatErrorKind::BadNumber { token: token.into(), expected: "an integer" })),
    }
}

fn number(line: usize, token: &str) -> Result<f64, FormatError> {
    let x: f64 = token
        .parse()
        .map_err(|_| at(line, FormatErrorKind::BadNumber { token: token.into(), expected: "a number" }))?;
    if !x.is_finite() {
        return Err(at(line, FormatErrorKind::NonFinite { value: x }));
    }
    Ok(x)
}

fn header(line: usize, tokens: &[&str]) -> Result<(u32, usize), FormatError> {
    if tokens.len() != 2 {
        return Err(at(line, FormatErrorKind::ValueCount { expected: 2, found: tokens.len() }));
    }
    let n: u32 = integer(line, tokens[0])?;
    if n == 0 {
        return Err(at(line, FormatErrorKind::ZeroOrder));
    }
    Ok((n, integer(line, tokens[1])?))
}
