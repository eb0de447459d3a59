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

/// The field as text: a header, then one line `N dx dy dz` per face (`0 0 0 0` where undefined).
pub fn field_text(what: &str, field: &[Option<FaceField>]) -> String {
    let mut s = String::with_capacity(48 * field.len() + 128);
    let _ = writeln!(s, "# metrosy mixed RoSy field on the {what}: one line per face, N then one direction (x y z)");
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
