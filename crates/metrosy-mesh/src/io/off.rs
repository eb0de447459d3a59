//! ASCII OFF reader: a header line (`OFF`, `COFF`, `NOFF`, …), the counts, one vertex per
//! line, then one polygon per line (`k i_1 … i_k`, extra tokens such as colours ignored);
//! polygons are fan-triangulated.

use super::error::{ParseError, ParseErrorKind};
use super::fan::Fan;
use super::text::{float, int_field, lines, lossy, tokens};
use super::{Format, MeshSource};
use nalgebra::Point3;

/// Fewest bytes a vertex line (`0 0 0\n`) and a face line (`3 0 1 2\n`) can take.
const MIN_VERTEX_BYTES: u64 = 6;
const MIN_FACE_BYTES: u64 = 8;

/// Parses an OFF file's bytes.
pub fn parse(bytes: &[u8]) -> Result<MeshSource, ParseError> {
    let mut records = lines(bytes).filter(|(_, l)| tokens(l).next().is_some());
    let Some((line, header)) = records.next() else {
        return Err(ParseError::at(1, ParseErrorKind::Header("empty file, expected OFF".into())));
    };
    let mut t = tokens(header);
    let keyword = t.next().unwrap_or_default();
    if !keyword.ends_with(b"OFF") || keyword.iter().any(|b| b.is_ascii_digit() || *b == b'n') {
        return Err(ParseError::at(line, ParseErrorKind::Header(format!("expected OFF, found {:?}", lossy(keyword)))));
    }
    let rest: Vec<&[u8]> = t.collect();
    if rest.first() == Some(&&b"BINARY"[..]) {
        return Err(ParseError::at(line, ParseErrorKind::Header("binary OFF is not supported".into())));
    }
    let (count_line, counts) = if rest.is_empty() {
        let (l, text) = records
            .next()
            .ok_or(ParseError::at(line + 1, ParseErrorKind::MissingField { what: "vertex and face counts" }))?;
        (l, tokens(text).collect())
    } else {
        (line, rest)
    };
    let mut c = counts.into_iter();
    let nv = int_field(c.next(), "vertex count", count_line)?;
    let nf = int_field(c.next(), "face count", count_line)?;
    for (what, n) in [("vertex count", nv), ("face count", nf)] {
        if n < 0 {
            return Err(ParseError::at(count_line, ParseErrorKind::BadNumber { what, token: n.to_string() }));
        }
    }
    let (nv, nf) = (nv as u64, nf as u64);
    let bytes_len = bytes.len() as u64;
    if nv.saturating_mul(MIN_VERTEX_BYTES).saturating_add(nf.saturating_mul(MIN_FACE_BYTES)) > bytes_len {
        let (element, count, per) = if nv.saturating_mul(MIN_VERTEX_BYTES) > bytes_len {
            ("vertices", nv, MIN_VERTEX_BYTES)
        } else {
            ("faces", nf, MIN_FACE_BYTES)
        };
        return Err(ParseError::at(
            count_line,
            ParseErrorKind::CountTooLarge { element: element.into(), count, bytes: bytes.len(), max: bytes_len / per },
        ));
    }
    let mut last_line = count_line;
    let mut positions = Vec::with_capacity(nv as usize);
    for found in 0..nv {
        let (line, text) = records.next().ok_or(ParseError::at(
            last_line,
            ParseErrorKind::CountMismatch { element: "vertices", declared: nv, found },
        ))?;
        let mut t = tokens(text);
        let x = float(t.next(), "vertex x", line)?;
        let y = float(t.next(), "vertex y", line)?;
        let z = float(t.next(), "vertex z", line)?;
        positions.push(Point3::new(x, y, z));
        last_line = line;
    }
    let mut triangles = Vec::with_capacity(nf as usize);
    let mut polygons = 0;
    for found in 0..nf {
        let (line, text) = records.next().ok_or(ParseError::at(
            last_line,
            ParseErrorKind::CountMismatch { element: "faces", declared: nf, found },
        ))?;
        last_line = line;
        let mut t = tokens(text);
        let k = int_field(t.next(), "face corner count", line)?;
        if k < 3 {
            return Err(ParseError::at(line, ParseErrorKind::TooFewCorners { corners: k.max(0) as u64 }));
        }
        let mut fan = Fan::new();
        for _ in 0..k {
            let index = int_field(t.next(), "face vertex index", line)?;
            if index < 0 || index as u64 >= nv {
                return Err(ParseError::at(line, ParseErrorKind::IndexOutOfRange { index, count: nv as usize }));
            }
            fan.push(index as u32, &mut triangles);
        }
        polygons += usize::from(k > 3);
    }
    // Records past the declared faces would otherwise be dropped without a word.
    if let Some((line, _)) = records.next() {
        return Err(ParseError::at(
            line,
            ParseErrorKind::CountMismatch { element: "faces", declared: nf, found: nf.saturating_add(1) },
        ));
    }
    Ok(MeshSource { positions, triangles, polygons_triangulated: polygons, format: Format::Off })
}

#[cfg(test)]
mod tests {
    use super::*;

    const QUAD: &[u8] = b"OFF\n# a square\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 255 0 0\n3 0 2 3\n";

    #[test]
    fn reads_polygons_and_comments() {
        let m = parse(QUAD).unwrap();
        assert_eq!(m.positions.len(), 4);
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 2, 3]]);
        assert_eq!(m.polygons_triangulated, 1);
        let m = parse(b"COFF 3 1 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n").unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 2]]);
    }

    #[test]
    fn errors_name_their_line() {
        let e = parse(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1\n3 0 1 2\n").unwrap_err();
        assert_eq!((e.line, e.kind), (Some(5), ParseErrorKind::MissingField { what: "vertex z" }));
        let e = parse(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n").unwrap_err();
        assert_eq!((e.line, e.kind), (Some(6), ParseErrorKind::IndexOutOfRange { index: 3, count: 3 }));
        let e = parse(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n").unwrap_err();
        assert_eq!(e.line, Some(6));
        let e = parse(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n").unwrap_err();
        assert_eq!((e.line, e.kind), (Some(6), ParseErrorKind::TooFewCorners { corners: 2 }));
        let e = parse(b"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n     \n\n").unwrap_err();
        assert_eq!(e.kind, ParseErrorKind::CountMismatch { element: "faces", declared: 2, found: 1 });
        assert_eq!(e.line, Some(6));
        let e = parse(b"OFF\n3 1 0\n0 0 0\n1 0 z\n0 1 0\n3 0 1 2\n").unwrap_err();
        assert_eq!(e.line, Some(4));
        let e = parse(b"PLY\n").unwrap_err();
        assert!(matches!(e.kind, ParseErrorKind::Header(_)));
    }

    /// Found by review: records after the declared faces used to be ignored.
    #[test]
    fn records_past_the_declared_faces_are_an_error() {
        let e = parse(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\n3 0 2 1\n").unwrap_err();
        assert_eq!(
            (e.line, e.kind),
            (Some(8), ParseErrorKind::CountMismatch { element: "faces", declared: 1, found: 2 })
        );
        // Comments and blank lines after the last face are fine.
        assert!(parse(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n# end\n\n").is_ok());
    }

    #[test]
    fn huge_counts_error_without_allocating() {
        let e = parse(b"OFF\n1000000000000 1 0\n0 0 0\n").unwrap_err();
        assert!(matches!(e.kind, ParseErrorKind::CountTooLarge { count: 1_000_000_000_000, .. }), "{e}");
        let e = parse(b"OFF\n3 1000000000000000 0\n0 0 0\n1 0 0\n0 1 0\n").unwrap_err();
        assert!(matches!(e.kind, ParseErrorKind::CountTooLarge { .. }), "{e}");
        let e = parse(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000000 0 1 2\n").unwrap_err();
        assert!(matches!(e.kind, ParseErrorKind::MissingField { .. }), "{e}");
    }

    #[test]
    fn truncations_never_panic() {
        for n in 0..QUAD.len() {
            let _ = parse(&QUAD[..n]);
        }
    }
}
