//! PLY reader: ascii, binary_little_endian and binary_big_endian.
//!
//! Reads `x`, `y`, `z` of the `vertex` element (any numeric type) and the `vertex_indices`
//! (or `vertex_index`) list of the `face` element (any count and index types); every other
//! property and element is skipped. Polygons are fan-triangulated. Header counts are checked
//! against the size of the data before anything is allocated from them.

use super::error::{ParseError, ParseErrorKind};
use super::fan::Fan;
use super::text::{lossy, tokens};
use super::{Format, MeshSource};
use nalgebra::Point3;

/// Encoding of the data section of a PLY file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PlyEncoding {
    /// Whitespace-separated text.
    Ascii,
    /// Binary, little-endian.
    BinaryLittleEndian,
    /// Binary, big-endian.
    BinaryBigEndian,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &[u8]) -> Option<Self> {
        Some(match name {
            b"char" | b"int8" => Self::I8,
            b"uchar" | b"uint8" => Self::U8,
            b"short" | b"int16" => Self::I16,
            b"ushort" | b"uint16" => Self::U16,
            b"int" | b"int32" => Self::I32,
            b"uint" | b"uint32" => Self::U32,
            b"float" | b"float32" => Self::F32,
            b"double" | b"float64" => Self::F64,
            _ => return None,
        })
    }
    fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::F64 => 8,
        }
    }
}

#[derive(Clone, Debug)]
enum Property {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: u64,
    line: usize,
    properties: Vec<(Vec<u8>, Property)>,
}

impl Element {
    /// Fewest bytes one record takes: fixed sizes and list counts in binary, one character and
    /// a separator per value in text.
    fn min_record_bytes(&self, encoding: PlyEncoding) -> u64 {
        self.properties
            .iter()
            .map(|(_, p)| match (encoding, p) {
                (PlyEncoding::Ascii, _) => 2,
                (_, Property::Scalar(s)) => s.size() as u64,
                (_, Property::List { count, .. }) => count.size() as u64,
            })
            .sum()
    }
}

struct Header {
    encoding: PlyEncoding,
    elements: Vec<Element>,
    /// Offset of the data section and the line it starts on.
    data_start: usize,
    data_line: usize,
}

fn header_error(line: usize, what: impl Into<String>) -> ParseError {
    ParseError::at(line, ParseErrorKind::Header(what.into()))
}

fn parse_header(bytes: &[u8]) -> Result<Header, ParseError> {
    let mut offset = 0;
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    for (i, raw) in bytes.split(|&b| b == b'\n').enumerate() {
        let line = i + 1;
        offset += raw.len() + 1;
        let mut t = tokens(raw);
        let key = t.next();
        if i == 0 {
            if key != Some(b"ply") {
                return Err(header_error(line, "expected \"ply\" on the first line"));
            }
            continue;
        }
        match key {
            Some(b"format") => {
                encoding = Some(match t.next() {
                    Some(b"ascii") => PlyEncoding::Ascii,
                    Some(b"binary_little_endian") => PlyEncoding::BinaryLittleEndian,
                    Some(b"binary_big_endian") => PlyEncoding::BinaryBigEndian,
                    other => {
                        return Err(header_error(
                            line,
                            format!("unknown format {:?}", lossy(other.unwrap_or_default())),
                        ));
                    }
                });
            }
            Some(b"element") => {
                let name = t.next().ok_or_else(|| header_error(line, "element without a name"))?;
                let count = t.next().and_then(|c| std::str::from_utf8(c).ok()?.parse::<u64>().ok());
                let count = count
                    .ok_or_else(|| header_error(line, format!("element {} without a valid count", lossy(name))))?;
                elements.push(Element { name: lossy(name), count, line, properties: Vec::new() });
            }
            Some(b"property") => {
                let element = elements.last_mut().ok_or_else(|| header_error(line, "property before any element"))?;
                let ty = t.next().unwrap_or_default();
                let property = if ty == b"list" {
                    let count = t.next().and_then(Scalar::parse);
                    let item = t.next().and_then(Scalar::parse);
                    match (count, item) {
                        (Some(count), Some(item)) => Property::List { count, item },
                        _ => return Err(header_error(line, "list property with unknown types")),
                    }
                } else {
                    Property::Scalar(
                        Scalar::parse(ty)
                            .ok_or_else(|| header_error(line, format!("unknown property type {:?}", lossy(ty))))?,
                    )
                };
                let name = t.next().ok_or_else(|| header_error(line, "property without a name"))?;
                element.properties.push((name.to_vec(), property));
            }
            Some(b"end_header") => {
                let encoding = encoding.ok_or_else(|| header_error(line, "no format line"))?;
                return Ok(Header { encoding, elements, data_start: offset.min(bytes.len()), data_line: line + 1 });
            }
            Some(b"comment" | b"obj_info") | None => {}
            Some(other) => return Err(header_error(line, format!("unknown header keyword {:?}", lossy(other)))),
        }
    }
    Err(header_error(bytes.split(|&b| b == b'\n').count(), "no end_header"))
}

/// Source of property values: a token stream (ascii) or a byte cursor (binary).
enum Values<'a> {
    Text { tokens: Box<dyn Iterator<Item = (usize, &'a [u8])> + 'a>, line: usize },
    Binary { data: &'a [u8], pos: usize, big_endian: bool },
}

/// Why a value could not be read: the data ended, or a text token is not a number.
enum ValueError {
    End,
    Bad(String, usize),
}

impl Values<'_> {
    fn read(&mut self, ty: Scalar) -> Result<f64, ValueError> {
        match self {
            Values::Text { tokens, line } => {
                let (l, tok) = tokens.next().ok_or(ValueError::End)?;
                *line = l;
                std::str::from_utf8(tok).ok().and_then(|s| s.parse::<f64>().ok()).ok_or(ValueError::Bad(lossy(tok), l))
            }
            Values::Binary { data, pos, big_endian } => {
                let n = ty.size();
                let b = data.get(*pos..*pos + n).ok_or(ValueError::End)?;
                *pos += n;
                let mut a = [0u8; 8];
                a[..n].copy_from_slice(b);
                if *big_endian {
                    a[..n].reverse();
                }
                Ok(match ty {
                    Scalar::I8 => f64::from(a[0] as i8),
                    Scalar::U8 => f64::from(a[0]),
                    Scalar::I16 => f64::from(i16::from_le_bytes([a[0], a[1]])),
                    Scalar::U16 => f64::from(u16::from_le_bytes([a[0], a[1]])),
                    Scalar::I32 => f64::from(i32::from_le_bytes([a[0], a[1], a[2], a[3]])),
                    Scalar::U32 => f64::from(u32::from_le_bytes([a[0], a[1], a[2], a[3]])),
                    Scalar::F32 => f64::from(f32::from_le_bytes([a[0], a[1], a[2], a[3]])),
                    Scalar::F64 => f64::from_le_bytes(a),
                })
            }
        }
    }
    fn line(&self) -> Option<usize> {
        match self {
            Values::Text { line, .. } => Some(*line),
            Values::Binary { .. } => None,
        }
    }
}

/// Parses a PLY file's bytes.
pub fn parse(bytes: &[u8]) -> Result<MeshSource, ParseError> {
    let header = parse_header(bytes)?;
    let data = &bytes[header.data_start..];
    let mut budget = data.len() as u64;
    for e in &header.elements {
        let per = e.min_record_bytes(header.encoding);
        if e.count > 0 && per == 0 {
            return Err(header_error(e.line, format!("element {} has records but no properties", e.name)));
        }
        let need = e.count.saturating_mul(per);
        if need > budget || e.count >= u64::from(u32::MAX) {
            return Err(ParseError::at(
                e.line,
                ParseErrorKind::CountTooLarge {
                    element: e.name.clone(),
                    count: e.count,
                    bytes: bytes.len(),
                    max: budget / per.max(1),
                },
            ));
        }
        budget -= need;
    }
    let vertex_count = header.elements.iter().find(|e| e.name == "vertex").map_or(0, |e| e.count);
    let mut values = match header.encoding {
        PlyEncoding::Ascii => {
            let line0 = header.data_line;
            let it =
                data.split(|&b| b == b'\n').enumerate().flat_map(move |(i, l)| tokens(l).map(move |t| (line0 + i, t)));
            Values::Text { tokens: Box::new(it), line: line0 }
        }
        e => Values::Binary { data, pos: 0, big_endian: e == PlyEncoding::BinaryBigEndian },
    };
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    let mut polygons = 0;
    for e in &header.elements {
        let role = |name: &[u8]| match (e.name.as_str(), name) {
            ("vertex", b"x") => 1,
            ("vertex", b"y") => 2,
            ("vertex", b"z") => 3,
            ("face", b"vertex_indices" | b"vertex_index") => 4,
            _ => 0,
        };
        let roles: Vec<u8> = e.properties.iter().map(|(n, _)| role(n)).collect();
        // A coordinate declared as a list, or indices declared as a scalar, would otherwise be
        // skipped and read as nothing.
        for ((name, prop), &r) in e.properties.iter().zip(&roles) {
            let expected = match (r, prop) {
                (1..=3, Property::List { .. }) => "a scalar",
                (4, Property::Scalar(_)) => "a list",
                _ => continue,
            };
            return Err(header_error(
                e.line,
                format!("property {} of element {} must be {expected}", lossy(name), e.name),
            ));
        }
        if e.name == "vertex" {
            for (axis, what) in [(1, "vertex property x"), (2, "vertex property y"), (3, "vertex property z")] {
                if !roles.contains(&axis) {
                    return Err(ParseError::at(e.line, ParseErrorKind::MissingField { what }));
                }
            }
            positions.reserve_exact(e.count as usize);
        }
        if e.name == "face" {
            if !roles.contains(&4) {
                return Err(ParseError::at(
                    e.line,
                    ParseErrorKind::MissingField { what: "face property vertex_indices" },
                ));
            }
            triangles.reserve(e.count as usize);
        }
        for record in 0..e.count {
            let fail = |values: &Values<'_>, err: ValueError| match err {
                ValueError::End => ParseError {
                    line: values.line(),
                    kind: ParseErrorKind::Truncated { element: e.name.clone(), record, declared: e.count },
                },
                ValueError::Bad(token, line) => {
                    ParseError::at(line, ParseErrorKind::BadNumber { what: "property value", token })
                }
            };
            let mut p = [0.0; 3];
            for ((_, prop), &r) in e.properties.iter().zip(&roles) {
                match prop {
                    Property::Scalar(ty) => {
                        let x = values.read(*ty).map_err(|err| fail(&values, err))?;
                        if (1..=3).contains(&r) {
                            p[r as usize - 1] = x;
                        }
                    }
                    Property::List { count, item } => {
                        let k = values.read(*count).map_err(|err| fail(&values, err))?;
                        if !(k >= 0.0 && k.fract() == 0.0) {
                            return Err(ParseError {
                                line: values.line(),
                                kind: ParseErrorKind::BadNumber { what: "list length", token: k.to_string() },
                            });
                        }
                        let k = k as u64;
                        if r == 4 && k < 3 {
                            return Err(ParseError {
                                line: values.line(),
                                kind: ParseErrorKind::TooFewCorners { corners: k },
                            });
                        }
                        let mut fan = Fan::new();
                        for _ in 0..k {
                            let x = values.read(*item).map_err(|err| fail(&values, err))?;
                            if r != 4 {
                                continue;
                            }
                            if !(x >= 0.0 && x.fract() == 0.0 && x < vertex_count as f64) {
                                return Err(ParseError {
                                    line: values.line(),
                                    kind: ParseErrorKind::IndexOutOfRange {
                                        index: x as i64,
                                        count: vertex_count as usize,
                                    },
                                });
                            }
                            fan.push(x as u32, &mut triangles);
                        }
                        polygons += usize::from(r == 4 && k > 3);
                    }
                }
            }
            if e.name == "vertex" {
                positions.push(Point3::new(p[0], p[1], p[2]));
            }
        }
    }
    let format = match header.encoding {
        PlyEncoding::Ascii => Format::PlyAscii,
        PlyEncoding::BinaryLittleEndian => Format::PlyBinaryLittleEndian,
        PlyEncoding::BinaryBigEndian => Format::PlyBinaryBigEndian,
    };
    Ok(MeshSource { positions, triangles, polygons_triangulated: polygons, format })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::write_ply;

    fn square() -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
        let p = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(1.0, 1.0, 0.1),
            Point3::new(0.0, 1.0, -0.25),
        ];
        (p, vec![[0, 1, 2], [0, 2, 3]])
    }

    #[test]
    fn round_trips_all_encodings() {
        let (p, t) = square();
        for enc in [PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian, PlyEncoding::BinaryBigEndian] {
            let mut buf = Vec::new();
            write_ply(&mut buf, &p, &t, enc).unwrap();
            let m = parse(&buf).unwrap();
            assert_eq!((m.positions, m.triangles), (p.clone(), t.clone()), "{enc:?}");
        }
    }

    /// A big-endian file with float coordinates, extra properties and elements, a quad with
    /// `uint8` count and `int32` indices, written byte by byte.
    #[test]
    fn skips_other_properties_and_elements() {
        let mut b = b"ply\nformat binary_big_endian 1.0\ncomment hi\nelement vertex 4\nproperty float x\n\
property uchar red\nproperty float y\nproperty float z\nproperty list uchar float extra\n\
element face 1\nproperty uchar flags\nproperty list uchar int vertex_indices\nproperty list ushort short more\n\
element edge 1\nproperty int a\nproperty int b\nend_header\n"
            .to_vec();
        let header_len = b.len();
        let verts = [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.5]];
        for v in verts {
            b.extend(v[0].to_be_bytes());
            b.push(7);
            b.extend(v[1].to_be_bytes());
            b.extend(v[2].to_be_bytes());
            b.push(2);
            b.extend(1.5f32.to_be_bytes());
            b.extend(2.5f32.to_be_bytes());
        }
        b.push(0xff);
        b.push(4);
        for i in [0i32, 1, 2, 3] {
            b.extend(i.to_be_bytes());
        }
        b.extend(1u16.to_be_bytes());
        b.extend((-3i16).to_be_bytes());
        b.extend(0i32.to_be_bytes());
        b.extend(1i32.to_be_bytes());
        let m = parse(&b).unwrap();
        assert_eq!(m.positions[3], Point3::new(0.0, 1.0, 0.5));
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!((m.polygons_triangulated, m.format), (1, Format::PlyBinaryBigEndian));
        // Every truncation errors (never panics); cutting inside the data says Truncated.
        for n in 0..b.len() {
            let e = parse(&b[..n]).unwrap_err();
            if n >= header_len {
                assert!(
                    matches!(e.kind, ParseErrorKind::Truncated { .. } | ParseErrorKind::CountTooLarge { .. }),
                    "{n}: {e}"
                );
            }
        }
    }

    #[test]
    fn ascii_errors_name_their_line() {
        let head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n\
element face 1\nproperty list uchar uint vertex_indices\nend_header\n";
        let ok = format!("{head}0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
        assert_eq!(parse(ok.as_bytes()).unwrap().triangles, vec![[0, 1, 2]]);
        let e = parse(format!("{head}0 0 0\n1 q 0\n0 1 0\n3 0 1 2\n").as_bytes()).unwrap_err();
        assert_eq!(e.line, Some(11));
        assert!(matches!(e.kind, ParseErrorKind::BadNumber { .. }));
        let e = parse(format!("{head}0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n").as_bytes()).unwrap_err();
        assert_eq!((e.line, e.kind), (Some(13), ParseErrorKind::IndexOutOfRange { index: 5, count: 3 }));
        let e = parse(format!("{head}0 0 0\n1 0 0\n0 1 0\n3 0 1").as_bytes()).unwrap_err();
        assert!(matches!(e.kind, ParseErrorKind::Truncated { record: 0, .. }), "{e}");
        let e = parse(b"ply\nformat ascii 1.0\nelement vertex 3\nproperty int8 x\nproperty foo y\n").unwrap_err();
        assert_eq!(e.line, Some(5));
        let e =
            parse(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n")
                .unwrap_err();
        assert_eq!((e.line, e.kind), (Some(3), ParseErrorKind::MissingField { what: "vertex property z" }));
    }

    /// Found by review: coordinates declared as lists, or indices as a scalar, used to be
    /// skipped silently (zero coordinates, no triangles).
    #[test]
    fn coordinates_must_be_scalars_and_indices_a_list() {
        let e = parse(
            b"ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\nproperty float y\n\
property float z\nend_header\n1 5 0 0\n",
        )
        .unwrap_err();
        assert_eq!(
            (e.line, e.kind),
            (Some(3), ParseErrorKind::Header("property x of element vertex must be a scalar".into()))
        );
        let e = parse(
            b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
property float z\nelement face 1\nproperty int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n2\n",
        )
        .unwrap_err();
        assert_eq!(
            (e.line, e.kind),
            (Some(7), ParseErrorKind::Header("property vertex_indices of element face must be a list".into()))
        );
    }

    #[test]
    fn huge_counts_error_without_allocating() {
        let mut b = b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\n\
property float y\nproperty float z\nend_header\n"
            .to_vec();
        b.resize(1024, 0);
        let e = parse(&b).unwrap_err();
        assert!(matches!(e.kind, ParseErrorKind::CountTooLarge { count: 1_000_000_000_000, .. }), "{e}");
        assert_eq!(e.line, Some(3));
        let e = parse(b"ply\nformat binary_little_endian 1.0\nelement junk 99999999999\nend_header\n").unwrap_err();
        assert!(matches!(e.kind, ParseErrorKind::Header(_)), "{e}");
    }
}
