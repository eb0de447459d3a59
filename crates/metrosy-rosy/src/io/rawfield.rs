//! Directional's `.rawfield`: a line `N numFaces`, then per face the N tangent vectors.

use super::{FileError, FileErrorKind, FormatError, FormatErrorKind, at, header, lines, number};
use crate::field::{FieldError, RosyField};
use crate::matching::red_n;
use metrosy_mesh::{FaceData, FaceId, SurfaceMesh};
use std::f64::consts::TAU;
use std::path::Path;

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
    // Shortest round-trip digits, as `{}` would give but a few times faster (a 20k-face 4-RoSy
    // field is 240k numbers): zmij writes exponents (`1e-7`) where `{}` writes zeros, which
    // every rawfield reader parses alike.
    s.reserve(vectors.len() * 3 * 21);
    let mut digits = zmij::Buffer::new();
    for face in vectors.chunks_exact(n.max(1)) {
        let mut sep = "";
        for v in face {
            for (k, x) in [v.x, v.y, v.z].into_iter().enumerate() {
                s.push_str(if k == 0 { sep } else { " " });
                s.push_str(digits.format(x));
            }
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
