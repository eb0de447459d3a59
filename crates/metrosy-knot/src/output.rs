//! `knot.obj`: the swept strands, one group per strand.

use crate::sweep::SweptMesh;
use std::io::Write;

/// Writes the swept mesh as OBJ: all vertices, then per strand a group `strand_k` of its
/// triangles (each group a closed manifold).
pub fn write_obj(out: &mut impl Write, swept: &SweptMesh) -> std::io::Result<()> {
    writeln!(out, "# metrosy knot: {} strands", swept.groups.len())?;
    for p in &swept.positions {
        writeln!(out, "v {} {} {}", p.x, p.y, p.z)?;
    }
    for (k, range) in swept.groups.iter().enumerate() {
        writeln!(out, "g strand_{k}")?;
        for t in &swept.triangles[range.clone()] {
            writeln!(out, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1)?;
        }
    }
    Ok(())
}
