//! Wavefront OBJ reader: `v` and `f` records, in file numbering.
//!
//! Only positions and faces matter here; texture coordinates, normals, groups and materials
//! are skipped. Vertex numbering is that of the file, unreferenced vertices included, and
//! polygons are fan-triangulated in place so that triangle order follows the file. (tobj,
//! the usual Rust OBJ crate, renumbers vertices by first use and drops unreferenced ones;
//! it serves as the cross-check in the tests and the baseline in the benchmarks.)

use super::Format;
use super::MeshSource;
use super::error::{ParseError, ParseErrorKind};
use super::fan::Fan;
use super::text::{float, integer, lines, lossy, tokens};
use nalgebra::Point3;

/// Parses an OBJ file's bytes.
pub fn parse(bytes: &[u8]) -> Result<MeshSource, ParseError> {
    let mut positions: Vec<Point3<f64>> = Vec::new();
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    let mut polygons = 0usize;
    // Largest absolute (forward-referencing) index and its line: checked once all `v` are read.
    let mut furthest: Option<(i64, usize)> = None;
    for (line, text) in lines(bytes) {
        let mut t = tokens(text);
        match t.next() {
            Some(b"v") => {
                let x = float(t.next(), "vertex x", line)?;
                let y = float(t.next(), "vertex y", line)?;
                let z = float(t.next(), "vertex z", line)?;
                positions.push(Point3::new(x, y, z));
            }
            Some(b"f") => {
                let mut corner = |token: &[u8]| -> Result<u32, ParseError> {
                    let v = token.split(|&b| b == b'/').next().unwrap_or(token);
                    let i = integer(v).ok_or_else(|| {
                        ParseError::at(
                            line,
                            ParseErrorKind::BadNumber { what: "face vertex index", token: lossy(token) },
                        )
                    })?;
                    let n = positions.len();
                    let resolved = if i < 0 { n as i64 + i } else { i - 1 };
                    if i == 0 || resolved < 0 || resolved >= i64::from(u32::MAX) {
                        return Err(ParseError::at(line, ParseErrorKind::IndexOutOfRange { index: i, count: n }));
                    }
                    if resolved >= n as i64 && furthest.is_none_or(|(f, _)| i > f) {
                        furthest = Some((i, line));
                    }
                    Ok(resolved as u32)
                };
                let mut fan = Fan::new();
                for token in t {
                    fan.push(corner(token)?, &mut triangles);
                }
                if fan.corners() < 3 {
                    return Err(ParseError::at(line, ParseErrorKind::TooFewCorners { corners: fan.corners() }));
                }
                polygons += usize::from(fan.corners() > 3);
            }
            _ => {}
        }
    }
    if let Some((index, line)) = furthest
        && index > positions.len() as i64
    {
        return Err(ParseError::at(line, ParseErrorKind::IndexOutOfRange { index, count: positions.len() }));
    }
    Ok(MeshSource { positions, triangles, polygons_triangulated: polygons, format: Format::Obj })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quads_negative_indices_and_slashes() {
        let src =
            b"# c\nv 0 0 0\nv 1 0 0\nv 1 1 0 # comment\nv 0 1 0\nvn 0 0 1\nvt 0 0\nf 1/1/1 2//1 3 4\nf -4 -2 -1\n";
        let m = parse(src).unwrap();
        assert_eq!(m.positions.len(), 4);
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 2, 3]]);
        assert_eq!(m.polygons_triangulated, 1);
    }

    #[test]
    fn forward_references_are_allowed() {
        let m = parse(b"f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n").unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 2]]);
    }

    #[test]
    fn errors_name_their_line() {
        let e = parse(b"v 0 0 0\nv 1 0 0\n\nv 0 x 0\n").unwrap_err();
        assert_eq!(e.line, Some(4));
        assert!(matches!(e.kind, ParseErrorKind::BadNumber { what: "vertex y", .. }), "{e}");
        let e = parse(b"v 0 0 0\nv 1 0\n").unwrap_err();
        assert_eq!((e.line, e.kind), (Some(2), ParseErrorKind::MissingField { what: "vertex z" }));
        let e = parse(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n").unwrap_err();
        assert_eq!((e.line, e.kind), (Some(4), ParseErrorKind::IndexOutOfRange { index: 0, count: 3 }));
        let e = parse(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n").unwrap_err();
        assert_eq!(e.line, Some(4));
        let e = parse(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999\n").unwrap_err();
        assert!(matches!(e.kind, ParseErrorKind::IndexOutOfRange { index: 99999999999, .. }));
        let e = parse(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\nf 1 2 3\n").unwrap_err();
        assert_eq!((e.line, e.kind), (Some(4), ParseErrorKind::IndexOutOfRange { index: 4, count: 3 }));
        let e = parse(b"v 0 0 0\nv 1 0 0\nf 1 2\n").unwrap_err();
        assert_eq!((e.line, e.kind), (Some(3), ParseErrorKind::TooFewCorners { corners: 2 }));
        let e = parse(b"v 0 0 0\nf 1 a 2\n").unwrap_err();
        assert_eq!(e.line, Some(2));
    }

    #[test]
    fn crlf_and_garbage_never_panic() {
        let m = parse(b"v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n").unwrap();
        assert_eq!(m.triangles.len(), 1);
        for bytes in [&b"\xff\xfe v \x00"[..], b"f", b"f -", b"v", b"\n\n\n", b"f 1/2/3"] {
            let _ = parse(bytes);
        }
    }
}
