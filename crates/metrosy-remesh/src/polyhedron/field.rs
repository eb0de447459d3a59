//! The mixed field of the polyhedron: one direction per face, the chart's `e₁` lifted to the
//! surface, with symmetry N = 4 on the square patches and N = 6 on the triangle patches. Across
//! an edge of P both charts map the edge onto a lattice line, so the two fields share the edge's
//! direction (a 4-RoSy and a 6-RoSy both contain it): the field is the paper's mixed RoSy.

use super::MixedRemesh;
use metrosy_mesh::nalgebra::Vector3;
use metrosy_mesh::{FaceId, SurfaceMesh};
use std::fmt::Write as _;

/// One face's field: symmetry and one of its N directions (unit, in the face's plane up to the
/// patch map's lift).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceField {
    /// 4 on square patches, 6 on triangle patches.
    pub n: u32,
    /// One direction of the N-RoSy.
    pub direction: Vector3<f64>,
}

/// The field on the output's faces: the direction of each face's `e₁` edge.
pub fn output_field(r: &MixedRemesh) -> Vec<FaceField> {
    let t = &r.tessellation;
    t.face_patch.iter().zip(&t.face_direction).map(|(&f, &d)| FaceField { n: symmetry(r, f), direction: d }).collect()
}

/// The field on the input's faces, read from the patch maps' Jacobians: `e₁` pulled back to the
/// first piece of every input face in the refined mesh (`None` on a face degenerate in the map).
pub fn input_field(input: &SurfaceMesh, r: &MixedRemesh) -> Vec<Option<FaceField>> {
    let mesh = &r.refinement.mesh;
    let mut patch_of = vec![usize::MAX; mesh.num_faces()];
    for (k, p) in r.patches.iter().enumerate() {
        for g in &p.faces {
            patch_of[g.index()] = k;
        }
    }
    input
        .faces()
        .map(|f| {
            // Face f of the input keeps id f for its first piece in every refinement.
            let k = *patch_of.get(f.index())?;
            let chart = r.charts.get(k)?;
            let d = super::chart::e1_on_face(mesh, chart, FaceId(f.0))?;
            Some(FaceField { n: symmetry(r, r.patches[k].face), direction: d })
        })
        .collect()
}

fn symmetry(r: &MixedRemesh, face: usize) -> u32 {
    if r.polyhedron.faces[face].len() == 4 { 4 } else { 6 }
}

/// The first line of a mixed field's text begins so ([`field_text`], [`parse_field_text`]).
pub const FIELD_TEXT_HEADER: &str = "# metrosy mixed RoSy field";

/// Why a mixed field's text cannot be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FieldTextError {
    /// The text does not begin with [`FIELD_TEXT_HEADER`].
    #[error("not a metrosy mixed RoSy field (its first line does not begin with `{FIELD_TEXT_HEADER}`)")]
    NotMixedField,
    /// The face count line is missing or not a number.
    #[error("the face count is missing or not a number: {text:?}")]
    Count {
        /// The line.
        text: String,
    },
    /// The field is for another number of faces.
    #[error("the field has {field} faces, the mesh {mesh}")]
    FaceCount {
        /// Faces in the text.
        field: usize,
        /// Faces of the mesh.
        mesh: usize,
    },
    /// A face's line is not `N x y z` with N 0, 4 or 6 and a finite direction (non-zero unless N
    /// is 0).
    #[error(
        "face {face} (line {line}): {text:?} is not `N x y z` with N = 4 or 6 and a non-zero direction, or `0 0 0 0`"
    )]
    Face {
        /// The face.
        face: usize,
        /// Its line (1-based).
        line: usize,
        /// The line's text.
        text: String,
    },
}

/// Reads the text [`field_text`] writes, for a mesh of `faces` faces: per face `None` (a line
/// `0 0 0 0`) or its symmetry and direction.
pub fn parse_field_text(text: &str, faces: usize) -> Result<Vec<Option<FaceField>>, FieldTextError> {
    if !text.starts_with(FIELD_TEXT_HEADER) {
        return Err(FieldTextError::NotMixedField);
    }
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.starts_with('#') && !l.trim().is_empty());
    let (_, count) = lines.next().ok_or(FieldTextError::Count { text: String::new() })?;
    let field: usize = count.trim().parse().map_err(|_| FieldTextError::Count { text: count.to_string() })?;
    if field != faces {
        return Err(FieldTextError::FaceCount { field, mesh: faces });
    }
    let mut out = Vec::with_capacity(faces);
    for face in 0..faces {
        let Some((i, l)) = lines.next() else {
            return Err(FieldTextError::Face { face, line: text.lines().count() + 1, text: String::new() });
        };
        let bad = || FieldTextError::Face { face, line: i + 1, text: l.to_string() };
        let w: Vec<&str> = l.split_whitespace().collect();
        let (Some(n), true) = (w.first().and_then(|n| n.parse::<u32>().ok()), w.len() == 4) else { return Err(bad()) };
        let d: Vec<f64> = w[1..].iter().map(|x| x.parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad())?;
        let direction = Vector3::new(d[0], d[1], d[2]);
        match n {
            0 if direction == Vector3::zeros() => out.push(None),
            4 | 6 if direction.iter().all(|x| x.is_finite()) && direction.norm() > 0.0 => {
                out.push(Some(FaceField { n, direction }))
            }
            _ => return Err(bad()),
        }
    }
    Ok(out)
}

/// The field as text: a header, then one line `N dx dy dz` per face (`0 0 0 0` where undefined).
pub fn field_text(what: &str, field: &[Option<FaceField>]) -> String {
    let mut s = String::with_capacity(48 * field.len() + 128);
    let _ = writeln!(s, "{FIELD_TEXT_HEADER} on the {what}: one line per face, N then one direction (x y z)");
    let _ = writeln!(s, "# N = 4 on the polyhedron's square faces, 6 on its triangles");
    let _ = writeln!(s, "{}", field.len());
    for f in field {
        match f {
            Some(f) => {
                let _ = writeln!(s, "{} {} {} {}", f.n, f.direction.x, f.direction.y, f.direction.z);
            }
            None => s.push_str("0 0 0 0\n"),
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_text_reads_back_and_bad_lines_are_named() {
        let field = vec![
            Some(FaceField { n: 4, direction: Vector3::new(1.0, 0.0, 0.0) }),
            None,
            Some(FaceField { n: 6, direction: Vector3::new(0.0, 0.6, -0.8) }),
        ];
        let text = field_text("test", &field);
        assert_eq!(parse_field_text(&text, 3).unwrap(), field);
        assert_eq!(parse_field_text(&text, 4), Err(FieldTextError::FaceCount { field: 3, mesh: 4 }));
        assert_eq!(parse_field_text("3 3\n", 3), Err(FieldTextError::NotMixedField));
        let bad = text.replace("6 0 0.6 -0.8", "5 0 0.6 -0.8");
        match parse_field_text(&bad, 3) {
            Err(FieldTextError::Face { face: 2, text, .. }) => assert!(text.starts_with("5 ")),
            other => panic!("{other:?}"),
        }
        let short = text.lines().take(4).collect::<Vec<_>>().join("\n");
        assert!(matches!(parse_field_text(&short, 3), Err(FieldTextError::Face { face: 1, .. })));
    }
}
