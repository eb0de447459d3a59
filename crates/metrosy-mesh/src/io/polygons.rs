//! Polygon soups: the faces of a file as written, not fan-triangulated — for the applications
//! that work on quads and mixed polygon meshes (Celtic knots on a remesh) rather than triangles.
//!
//! OBJ and OFF keep their polygons. The file is first read by the triangle reader of its format,
//! so that every error is reported exactly as [`super::read_source`] reports it; the polygons are
//! then collected from the records that reader accepted. PLY polygons cannot be recovered from
//! its reader: a PLY soup holds the triangles and says how many polygons were split.

use super::error::{IoError, ParseError};
use super::text::{integer, lines, tokens};
use super::{Format, parse};
use nalgebra::Point3;
use std::path::Path;

/// The faces of a mesh file as polygons, in file order and numbering, before any validation.
#[derive(Clone, Debug, PartialEq)]
pub struct PolygonSoup {
    /// Vertex positions, in file order.
    pub positions: Vec<Point3<f64>>,
    /// Faces, each its corners in file order (at least three).
    pub faces: Vec<Vec<u32>>,
    /// Polygons that could not be kept and appear fan-triangulated in `faces` (PLY only; 0 for
    /// OBJ and OFF).
    pub polygons_triangulated: usize,
    /// The format read.
    pub format: Format,
}

/// Parses bytes in a given format into a polygon soup.
pub fn parse_polygons(bytes: &[u8], format: Format) -> Result<PolygonSoup, ParseError> {
    let source = parse(bytes, format)?;
    let faces = match format {
        Format::Obj => obj_faces(bytes),
        Format::Off => off_faces(bytes, source.positions.len()),
        Format::PlyAscii | Format::PlyBinaryLittleEndian | Format::PlyBinaryBigEndian => {
            let polygons_triangulated = source.polygons_triangulated;
            let faces = source.triangles.iter().map(|t| t.to_vec()).collect();
            return Ok(PolygonSoup {
                positions: source.positions,
                faces,
                polygons_triangulated,
                format: source.format,
            });
        }
    };
    Ok(PolygonSoup { positions: source.positions, faces, polygons_triangulated: 0, format: source.format })
}

/// Reads a mesh file (format by extension) into a polygon soup.
pub fn read_polygons(path: impl AsRef<Path>) -> Result<PolygonSoup, IoError> {
    let path = path.as_ref();
    let format = Format::from_path(path)?;
    let bytes = std::fs::read(path).map_err(|source| IoError::Io { path: path.to_path_buf(), source })?;
    parse_polygons(&bytes, format).map_err(|error| IoError::Parse { path: path.to_path_buf(), error })
}

/// The `f` records of an OBJ file the triangle reader accepted, indices resolved as it does.
fn obj_faces(bytes: &[u8]) -> Vec<Vec<u32>> {
    let mut seen = 0i64;
    let mut faces = Vec::new();
    for (_, text) in lines(bytes) {
        let mut t = tokens(text);
        match t.next() {
            Some(b"v") => seen += 1,
            Some(b"f") => {
                let face = t
                    .filter_map(|token| {
                        let v = token.split(|&b| b == b'/').next().unwrap_or(token);
                        let i = integer(v)?;
                        let resolved = if i < 0 { seen + i } else { i - 1 };
                        u32::try_from(resolved).ok()
                    })
                    .collect();
                faces.push(face);
            }
            _ => {}
        }
    }
    faces
}

/// The face records of an OFF file the triangle reader accepted: the last `nf` non-empty
/// records after the header, counts and vertices.
fn off_faces(bytes: &[u8], vertices: usize) -> Vec<Vec<u32>> {
    let records: Vec<&[u8]> = lines(bytes).map(|(_, l)| l).filter(|l| tokens(l).next().is_some()).collect();
    // Header and counts take one record when the counts share the header line, else two.
    let counts_inline = records.first().is_some_and(|h| tokens(h).count() > 1);
    let first_face = if counts_inline { 1 } else { 2 } + vertices;
    records
        .iter()
        .skip(first_face)
        .map(|l| {
            let mut t = tokens(l);
            let k = t.next().and_then(integer).unwrap_or(0).max(0) as usize;
            t.take(k).filter_map(|x| integer(x).and_then(|i| u32::try_from(i).ok())).collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obj_and_off_keep_their_polygons() {
        let obj = b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1/1 2 3 4\nf 2 5 -3\n";
        let s = parse_polygons(obj, Format::Obj).unwrap();
        assert_eq!(s.faces, vec![vec![0, 1, 2, 3], vec![1, 4, 2]]);
        let off = b"OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n4 0 1 2 3 9 9 9\n3 1 4 2\n";
        let s = parse_polygons(off, Format::Off).unwrap();
        assert_eq!((s.faces, s.polygons_triangulated), (vec![vec![0, 1, 2, 3], vec![1, 4, 2]], 0));
        let s = parse_polygons(b"OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", Format::Off).unwrap();
        assert_eq!(s.faces, vec![vec![0, 1, 2]]);
    }

    #[test]
    fn errors_are_the_triangle_readers() {
        let e = parse_polygons(b"v 0 0 0\nv 1 0 0\nf 1 2 7\n", Format::Obj).unwrap_err();
        assert_eq!(e.line, Some(3));
        for n in 0..40 {
            let _ = parse_polygons(&b"OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"[..n.min(38)], Format::Off);
        }
    }
}
