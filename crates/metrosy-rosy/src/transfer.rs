//! From a source metric's connection to the 3D one (DESIGN §3.6).

use crate::matching::{ConnectionCountError, check_connection, red_n};
use metrosy_holonomy::Connection;
use metrosy_mesh::{HalfedgeData, HalfedgeMesh};

/// `ω_src = red_1(ρ_src − ρ₃)` per interior edge (antisymmetric, 0 on boundary edges): read in
/// the 3D face frames (same angle to each face's first halfedge in both metrics), a field
/// designed with `ρ_src` is the parallel field of `ρ₃ + ω_src`, and its 3D topology follows
/// from `ρ₃`. Principal matching in 3D reads it faithfully only where every `|ω_src| < π/N`.
pub fn source_form(
    mesh: &HalfedgeMesh,
    source: &Connection,
    target: &Connection,
) -> Result<HalfedgeData<f64>, ConnectionCountError> {
    check_connection(mesh, source)?;
    check_connection(mesh, target)?;
    let mut omega = mesh.halfedge_data(0.0);
    for e in mesh.edges() {
        if mesh.is_boundary_edge(e) {
            continue;
        }
        let h = mesh.edge_halfedge(e);
        let w = red_n(source.angle(h) - target.angle(h), 1);
        omega[h] = w;
        omega[mesh.twin(h)] = -w;
    }
    Ok(omega)
}
