//! Errors of the mesh readers and writers: what was wrong and where.

use crate::problem::MeshError;
use std::fmt;
use std::path::PathBuf;

/// What was wrong in a mesh file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ParseErrorKind {
    /// A token that should be a number is not one.
    #[error("bad number {token:?} for {what}")]
    BadNumber {
        /// The field that was being read.
        what: &'static str,
        /// The token found (lossily decoded).
        token: String,
    },
    /// A record ends before one of its fields.
    #[error("missing {what}")]
    MissingField {
        /// The missing field.
        what: &'static str,
    },
    /// A face refers to a vertex that does not exist (negative, zero in OBJ, or too large).
    #[error("vertex index {index} is out of range (the file has {count} vertices)")]
    IndexOutOfRange {
        /// The index as written in the file.
        index: i64,
        /// Number of vertices of the file (so far, for relative OBJ indices).
        count: usize,
    },
    /// A face with fewer than three corners.
    #[error("a face with {corners} corners (at least 3 are needed)")]
    TooFewCorners {
        /// Number of corners given.
        corners: u64,
    },
    /// The data ends inside a record.
    #[error("data ends inside {element} record {record} of {declared}")]
    Truncated {
        /// Element being read.
        element: String,
        /// 0-based number of the record that is cut.
        record: u64,
        /// Number of records the header declares.
        declared: u64,
    },
    /// A header count that the file is too small to hold (never allocated).
    #[error("header declares {count} {element}, but the file's {bytes} bytes cannot hold more than {max}")]
    CountTooLarge {
        /// Element counted.
        element: String,
        /// Count declared.
        count: u64,
        /// Size of the file.
        bytes: usize,
        /// Largest count that could fit.
        max: u64,
    },
    /// The file holds fewer records than its header declares, or more (then `found` is
    /// `declared + 1`, at the first record past the declared ones).
    #[error("header declares {declared} {element}, but the file holds {found}")]
    CountMismatch {
        /// Element counted.
        element: &'static str,
        /// Count declared.
        declared: u64,
        /// Records found.
        found: u64,
    },
    /// A header line that cannot be understood.
    #[error("bad header: {0}")]
    Header(String),
}

/// A parse failure, with the 1-based line for text (and header) positions.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct ParseError {
    /// 1-based line number, for text data and headers; `None` inside binary data.
    pub line: Option<usize>,
    /// What was wrong.
    pub kind: ParseErrorKind,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "line {line}: {}", self.kind),
            None => write!(f, "{}", self.kind),
        }
    }
}

impl ParseError {
    pub(crate) fn at(line: usize, kind: ParseErrorKind) -> Self {
        Self { line: Some(line), kind }
    }
}

/// Why a mesh file could not be read, written or built; always names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IoError {
    /// The operating system could not read or write the file.
    #[error("{}: {source}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file's content is malformed.
    #[error("{}: {error}", .path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// What and where.
        #[source]
        error: ParseError,
    },
    /// The extension names no supported format.
    #[error(
        "{}: {} (expected .obj, .off or .ply)",
        .path.display(),
        match .extension { Some(e) => format!("unknown mesh format .{e}"), None => "no file extension to tell the mesh format".to_string() }
    )]
    UnknownFormat {
        /// The file.
        path: PathBuf,
        /// Its extension, if any.
        extension: Option<String>,
    },
    /// The file was read but is not a valid mesh.
    #[error("{}: {source}", .path.display())]
    Mesh {
        /// The file.
        path: PathBuf,
        /// Every problem found.
        source: MeshError,
    },
}

impl IoError {
    /// The mesh problems, when the file was read but does not make a mesh.
    pub fn mesh_error(&self) -> Option<&MeshError> {
        match self {
            IoError::Mesh { source, .. } => Some(source),
            _ => None,
        }
    }
    /// The parse error, when the file is malformed.
    pub fn parse_error(&self) -> Option<&ParseError> {
        match self {
            IoError::Parse { error, .. } => Some(error),
            _ => None,
        }
    }
}
