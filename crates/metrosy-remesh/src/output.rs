//! OBJ text of the outputs: the polygon remesh (`remesh.obj`) and the seamless parametrization
//! of the input triangulation as per-corner texture coordinates (`param.obj`).

use crate::extract::PolyMesh;
use crate::layout::SeamlessLayout;
use crate::quantize::Quantized;
use metrosy_mesh::SurfaceMesh;
use std::fmt::Write as _;

/// The remesh as an OBJ: `v` lines, then one `f` line per polygon (1-based, counter-clockwise).
pub fn remesh_obj(mesh: &PolyMesh) -> String {
    let mut s = String::with_capacity(40 * (mesh.positions.len() + mesh.faces.len()));
    s.push_str("# metrosy remesh\n");
    for p in &mesh.positions {
        let _ = writeln!(s, "v {} {} {}", p.x, p.y, p.z);
    }
    for f in &mesh.faces {
        s.push('f');
        for &i in f {
            let _ = write!(s, " {}", i + 1);
        }
        s.push('\n');
    }
    s
}

/// The input mesh with the quantized parametrization as per-corner `vt` (units of `H`, the
/// lattice's Cartesian coordinates: integer lattice points are the output's vertices). The layout
/// must be of `mesh`'s own triangulation.
pub fn param_obj(mesh: &SurfaceMesh, layout: &SeamlessLayout, q: &Quantized) -> String {
    let mut s = String::with_capacity(40 * (mesh.num_vertices() + 2 * mesh.num_faces()));
    s.push_str("# metrosy seamless parametrization: vt per cut-mesh vertex, in units of the target edge length\n");
    for v in mesh.vertices() {
        let p = mesh.position(v);
        let _ = writeln!(s, "v {} {} {}", p.x, p.y, p.z);
    }
    for uv in &q.copy_uv {
        let _ = writeln!(s, "vt {} {}", uv.x, uv.y);
    }
    for f in mesh.faces() {
        s.push('f');
        for h in mesh.face_halfedges(f) {
            let _ = write!(s, " {}/{}", mesh.tail(h).index() + 1, layout.copy_of_corner[h.index()] + 1);
        }
        s.push('\n');
    }
    s
}
