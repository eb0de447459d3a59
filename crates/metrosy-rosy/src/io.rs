//! Directional's text formats: `.sings` (singularities) and `.rawfield` (N vectors per face).
//!
//! `.sings`: a line `N count`, then `count` lines `vertex k` (index k/N, vertices 0-based).
//! `.rawfield`: a line `N numFaces`, then per face the N tangent vectors as 3N numbers, in any
//! order (Directional does not promise a counter-clockwise one). Readers take text already in
//! memory or a path; counts in headers are checked against the mesh and the lines present
//! before anything is kept, so a lying header costs nothing.

use crate::field::{FieldError, RosyField};
use crate::matching::red_n;
use metrosy_mesh::{FaceData, FaceId, SurfaceMesh, VertexId};
use std::f64::consts::TAU;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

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
    #[error("vertex {vertex} is listed twice")]
    DuplicateVertex {
        /// The vertex.
        vertex: u32,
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
            return Err(at(line, FormatErrorKind::DuplicateVertex { vertex: v as u32 }));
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

/// Tolerances for reading a `.rawfield`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct RawfieldOptions {
    /// Largest sine of the angle between a vector and its face plane.
    pub plane_tolerance: f64,
    /// Largest deviation (radians) of a vector from its slot in the symmetric set.
    pub angle_tolerance: f64,
    /// Largest relative spread of the N lengths of a face; also how close to 1 every length must
    /// be for the field to be read as unit (no magnitudes).
    pub length_tolerance: f64,
}

impl Default for RawfieldOptions {
    fn default() -> Self {
        Self { plane_tolerance: 1e-3, angle_tolerance: 1e-3, length_tolerance: 1e-3 }
    }
}

impl RawfieldOptions {
    /// Sets [`plane_tolerance`](Self::plane_tolerance).
    pub fn with_plane_tolerance(mut self, t: f64) -> Self {
        self.plane_tolerance = t;
        self
    }
    /// Sets [`angle_tolerance`](Self::angle_tolerance).
    pub fn with_angle_tolerance(mut self, t: f64) -> Self {
        self.angle_tolerance = t;
        self
    }
    /// Sets [`length_tolerance`](Self::length_tolerance).
    pub fn with_length_tolerance(mut self, t: f64) -> Self {
        self.length_tolerance = t;
        self
    }
}

/// Parses `.rawfield` text on `mesh` into a field, reading the vectors in the embedding's face
/// frames. The representative of a face is the vector nearest the mean of the N vectors'
/// N-th powers (`arg Σ e^{iNθ_k} / N`), snapped to the slot of the face's first vector; each
/// vector must lie in the face plane and in its own slot of the symmetric set, within `options`.
pub fn parse_rawfield(text: &str, mesh: &SurfaceMesh, options: &RawfieldOptions) -> Result<RosyField, FormatError> {
    let mut it = lines(text);
    let (l0, head) = it.next().ok_or(at(1, FormatErrorKind::MissingHeader))?;
    let (n, declared) = header(l0, &head)?;
    if declared != mesh.num_faces() {
        return Err(at(l0, FormatErrorKind::FaceCount { declared, faces: mesh.num_faces() }));
    }
    let nn = n as usize;
    // Tokens arrive as a stream: a face's 3N numbers may span lines.
    let mut values: Vec<f64> = Vec::with_capacity(3 * nn.min(64));
    let mut angles = Vec::with_capacity(mesh.num_faces());
    let mut mags = Vec::with_capacity(mesh.num_faces());
    let mut last = l0;
    for (line, tokens) in it {
        last = line;
        for t in tokens {
            if angles.len() == declared {
                return Err(at(line, FormatErrorKind::WrongCount { declared, found: declared + 1 }));
            }
            values.push(number(line, t)?);
            if values.len() == 3 * nn {
                let f = FaceId::new(angles.len());
                let (a, m) = face_rosy(mesh, f, n, &values, options).map_err(|k| at(line, k))?;
                angles.push(a);
                mags.push(m);
                values.clear();
            }
        }
    }
    if angles.len() != declared || !values.is_empty() {
        return Err(at(last, FormatErrorKind::WrongCount { declared, found: angles.len() }));
    }
    let field = RosyField::new(n, FaceData::from_vec(angles)).map_err(|e| at(l0, e.into()))?;
    if mags.iter().all(|m| (m - 1.0).abs() <= options.length_tolerance) {
        return Ok(field);
    }
    field.with_magnitudes(FaceData::from_vec(mags)).map_err(|e| at(last, e.into()))
}

/// The representative angle and the magnitude of one face's N vectors.
fn face_rosy(
    mesh: &SurfaceMesh,
    face: FaceId,
    n: u32,
    xyz: &[f64],
    options: &RawfieldOptions,
) -> Result<(f64, f64), FormatErrorKind> {
    let frame = mesh.face_frame(face).ok_or(FormatErrorKind::DegenerateFace { face })?;
    let nf = n as f64;
    let mut thetas = Vec::with_capacity(n as usize);
    let (mut lo, mut hi, mut total) = (f64::INFINITY, 0.0f64, 0.0);
    let (mut re, mut im) = (0.0, 0.0);
    for (vector, c) in xyz.chunks_exact(3).enumerate() {
        let v = nalgebra::Vector3::new(c[0], c[1], c[2]);
        let len = v.norm();
        if !len.is_finite() {
            // Finite components whose norm overflows: not a zero vector.
            return Err(FormatErrorKind::NonFinite { value: len });
        }
        if len == 0.0 {
            return Err(FormatErrorKind::ZeroVector { face, vector });
        }
        let sine = frame.normal.dot(&v).abs() / len;
        if sine > options.plane_tolerance {
            return Err(FormatErrorKind::OffPlane { face, vector, sine });
        }
        let theta = frame.angle_of(&v);
        re += (nf * theta).cos();
        im += (nf * theta).sin();
        thetas.push(theta);
        lo = lo.min(len);
        hi = hi.max(len);
        total += len;
    }
    if hi - lo > options.length_tolerance * hi {
        return Err(FormatErrorKind::NotRosy { face, reason: format!("lengths range from {lo} to {hi}") });
    }
    if re.hypot(im) < 0.5 * nf {
        return Err(FormatErrorKind::NotRosy { face, reason: "directions do not share an N-fold symmetry".into() });
    }
    let mean = im.atan2(re) / nf;
    let mut slots = vec![false; n as usize];
    for (vector, &theta) in thetas.iter().enumerate() {
        let r = red_n(theta - mean, n);
        if r.abs() > options.angle_tolerance {
            return Err(FormatErrorKind::NotRosy {
                face,
                reason: format!("vector {vector} is {r:.3e} rad off its symmetric direction"),
            });
        }
        let slot = (((theta - mean - r) * nf / TAU).round() as i64).rem_euclid(n as i64) as usize;
        if std::mem::replace(&mut slots[slot], true) {
            return Err(FormatErrorKind::NotRosy { face, reason: format!("vector {vector} repeats a direction") });
        }
    }
    // Keep the file's first vector as the representative (exact round trips of our own files).
    let first = mean + (thetas[0] - mean - red_n(thetas[0] - mean, n));
    Ok((first, total / nf))
}

/// `.rawfield` text of `field` on `mesh`: per face, the representative and its rotations by
/// `2πk/N`, counter-clockwise about the face normal, scaled by the magnitudes.
pub fn format_rawfield(field: &RosyField, mesh: &SurfaceMesh) -> Result<String, FieldError> {
    let vectors = field.vectors(mesh)?;
    let n = field.n() as usize;
    let mut s = format!("{} {}\n", field.n(), mesh.num_faces());
    for face in vectors.chunks_exact(n.max(1)) {
        let mut sep = "";
        for v in face {
            let _ = write!(s, "{sep}{} {} {}", v.x, v.y, v.z);
            sep = " ";
        }
        s.push('\n');
    }
    Ok(s)
}

/// Reads a `.rawfield` file on `mesh`.
pub fn read_rawfield(
    path: impl AsRef<Path>,
    mesh: &SurfaceMesh,
    options: &RawfieldOptions,
) -> Result<RosyField, FileError> {
    let path = path.as_ref();
    let err = |kind: FileErrorKind| FileError { path: path.to_path_buf(), kind };
    let text = std::fs::read_to_string(path).map_err(|e| err(e.into()))?;
    parse_rawfield(&text, mesh, options).map_err(|e| err(e.into()))
}

/// Writes a `.rawfield` file.
pub fn write_rawfield(path: impl AsRef<Path>, field: &RosyField, mesh: &SurfaceMesh) -> Result<(), FileError> {
    let path = path.as_ref();
    let err = |kind: FileErrorKind| FileError { path: path.to_path_buf(), kind };
    let text = format_rawfield(field, mesh).map_err(|e| err(e.into()))?;
    std::fs::write(path, text).map_err(|e| err(e.into()))
}
