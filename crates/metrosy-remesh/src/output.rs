//! OBJ text of the outputs: the polygon remesh (`remesh.obj`) and the seamless parametrization
//! of the input triangulation as per-corner texture coordinates (`param.obj`).

use crate::extract::PolyMesh;
use crate::layout::SeamlessLayout;
use crate::quantize::Quantized;
use metrosy_mesh::{HalfedgeMesh, SurfaceMesh};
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
/// must be of `mesh`'s own triangulation ([`param_obj_on`] takes the one it was laid out on).
pub fn param_obj(mesh: &SurfaceMesh, layout: &SeamlessLayout, q: &Quantized) -> String {
    param_obj_on(mesh, mesh.connectivity(), layout, q)
}

/// The parametrization on the triangulation `triangulation` it was laid out on (the input's, or
/// an intrinsic one on the input's vertices), with the input's vertex positions: on an intrinsic
/// triangulation the faces are written as straight triangles between their vertices, which lie
/// on the surface while the faces' insides do not (the intrinsic faces are geodesic triangles).
pub fn param_obj_on(
    mesh: &SurfaceMesh,
    triangulation: &HalfedgeMesh,
    layout: &SeamlessLayout,
    q: &Quantized,
) -> String {
    let mut s = String::with_capacity(40 * (mesh.num_vertices() + 2 * triangulation.num_faces()));
    s.push_str("# metrosy seamless parametrization: vt per cut-mesh vertex, in units of the target edge length\n");
    if triangulation.triangles() != mesh.triangles() {
        s.push_str("# faces: the intrinsic triangulation the layout lives on (its vertices are the input's)\n");
    }
    for v in mesh.vertices() {
        let p = mesh.position(v);
        let _ = writeln!(s, "v {} {} {}", p.x, p.y, p.z);
    }
    for uv in &q.copy_uv {
        let _ = writeln!(s, "vt {} {}", uv.x, uv.y);
    }
    for f in triangulation.faces() {
        s.push('f');
        for h in triangulation.face_halfedges(f) {
            let _ = write!(s, " {}/{}", triangulation.tail(h).index() + 1, layout.copy_of_corner[h.index()] + 1);
        }
        s.push('\n');
    }
    s
}
