//! The paper's Fig. 9 table: every homology generator of a mesh with its length and its holonomy,
//! in the input metric and in a flat cone metric whose cones have angles in (π/2)Z. There the
//! holonomy of a loop around a cone is a multiple of π/2, but that of a handle generally is not:
//! it is what the harmonic part of the compensation cancels, down to a multiple of 2π/N.
//!
//! `cargo run --release -p metrosy-holonomy --example holonomy_table -- [MESH [COUNT K]]`: COUNT
//! cones of curvature 2πK/4 placed by farthest-point sampling (default: 4|χ| cones with K = ±1,
//! the sign of χ); without MESH, a built-in genus-2 surface.

use metrosy_holonomy::{BasisOptions, Connection, GeneratorKind, HomologyBasis, develop, holonomy, reduce_angle};
use metrosy_mesh::sampling::{self, SamplingError};
use metrosy_mesh::{SurfaceMesh, VertexId, io, shapes};
use metrosy_metric::{ConeSpec, NewtonOptions, vertex_scaling};
use std::f64::consts::PI;

/// `count` interior vertices by farthest-point sampling (deterministic), among those whose
/// triangles are all acute at them, so that the flat cone metric needs no edge flips.
fn spread_out(mesh: &SurfaceMesh, count: usize) -> Result<Vec<VertexId>, SamplingError> {
    let angles = metrosy_mesh::intrinsic::corner_angles(mesh, &mesh.edge_lengths()).expect("valid triangles");
    let interior: Vec<VertexId> = mesh
        .vertices()
        .filter(|&v| mesh.is_interior_vertex(v))
        .filter(|&v| mesh.vertex_faces(v).flat_map(|f| mesh.face_halfedges(f)).all(|h| angles[h] < 1.5))
        .collect();
    let Some(&start) = interior.get(7 % interior.len().max(1)) else {
        return Err(SamplingError::TooFew { requested: count, available: 0 });
    };
    sampling::farthest_points(mesh, &interior, start, count)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (name, mesh) = match args.first() {
        Some(path) => (path.clone(), io::load(path)?),
        None => ("built-in genus-2 surface".to_string(), shapes::genus_surface(2, 3)),
    };
    let chi = mesh.euler_characteristic();
    let count: usize = args.get(1).map_or(Ok(4 * chi.unsigned_abs() as usize), |s| s.parse())?;
    let k: i32 = args.get(2).map_or(Ok(if chi > 0 { 1 } else { -1 }), |s| s.parse())?;
    let lengths = mesh.edge_lengths();
    let rho = Connection::from_lengths(&mesh, &lengths)?;
    let basis = HomologyBasis::new(&mesh, &lengths, &BasisOptions::default())?;
    let cones: Vec<_> = spread_out(&mesh, count)?.into_iter().map(|v| (v, k)).collect();
    let flat = vertex_scaling(&mesh, &lengths, &ConeSpec::from_cones(&mesh, &cones, 4)?, &NewtonOptions::default());
    println!("{name}: {} vertices, {} faces, χ = {chi}", mesh.num_vertices(), mesh.num_faces());
    let flat_rho = match &flat {
        Ok(m) => {
            println!(
                "flat cone metric: {count} cones of curvature 2π·{k}/4, {} Newton iterations, max residual {:.1e}",
                m.iterations, m.max_residual
            );
            Some(Connection::from_lengths(&mesh, &m.lengths)?)
        }
        Err(e) => {
            println!("flat cone metric: not available ({e})");
            None
        }
    };
    println!();
    println!(
        "| # | loop | faces | length | holonomy, input | holonomy, flat | flat / (π/2) | flat \\|translation\\| |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for (i, g) in basis.generators.iter().enumerate() {
        let kind = match g.kind {
            GeneratorKind::Handle { .. } => "handle".to_string(),
            GeneratorKind::Boundary { boundary_loop, independent } => {
                format!("boundary {boundary_loop}{}", if independent { "" } else { " (dep.)" })
            }
            GeneratorKind::Cone { vertex } => format!("cone {vertex}"),
        };
        let input = reduce_angle(holonomy(&rho, &g.dual_loop)?);
        let (flat_hol, quarter, translation) = match (&flat_rho, &flat) {
            (Some(r), Ok(m)) => {
                let h = reduce_angle(holonomy(r, &g.dual_loop)?);
                let t = develop(&mesh, &m.lengths, &g.dual_loop)?.holonomy.translation.norm();
                (format!("{h:.6}"), format!("{:.6}", h / (PI / 2.0)), format!("{t:.4}"))
            }
            _ => ("—".into(), "—".into(), "—".into()),
        };
        println!(
            "| {i} | {kind} | {} | {:.4} | {input:.6} | {flat_hol} | {quarter} | {translation} |",
            g.dual_loop.len(),
            g.length
        );
    }
    Ok(())
}
