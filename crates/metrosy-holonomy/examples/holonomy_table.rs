//! Prints the homology generators of a mesh with their length and holonomy in the input metric
//! (the paper's Fig. 9 table): `cargo run --example holonomy_table -- [mesh.obj]`, default a
//! built-in genus-2 surface.

use metrosy_holonomy::{BasisOptions, Connection, GeneratorKind, HomologyBasis, develop, holonomy, reduce_angle};
use metrosy_mesh::nalgebra::Point3;
use metrosy_mesh::{SurfaceMesh, shapes};
use std::f64::consts::PI;

fn load(path: &str) -> Result<SurfaceMesh, Box<dyn std::error::Error>> {
    let options = tobj::LoadOptions { triangulate: true, ..Default::default() };
    let (models, _) = tobj::load_obj(path, &options)?;
    let (mut positions, mut triangles) = (Vec::new(), Vec::new());
    for m in models {
        let offset = positions.len() as u32;
        positions.extend(m.mesh.positions.chunks_exact(3).map(|p| Point3::new(p[0], p[1], p[2])));
        triangles.extend(m.mesh.indices.chunks_exact(3).map(|t| [t[0] + offset, t[1] + offset, t[2] + offset]));
    }
    Ok(SurfaceMesh::new(positions, triangles)?)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (name, mesh) = match std::env::args().nth(1) {
        Some(path) => (path.clone(), load(&path)?),
        None => ("built-in genus-2 surface".to_string(), shapes::genus_surface(2, 3)),
    };
    let lengths = mesh.edge_lengths();
    let rho = Connection::from_lengths(&mesh, &lengths)?;
    let basis = HomologyBasis::new(&mesh, &lengths, &BasisOptions::default())?;
    println!("{name}: {} vertices, {} faces", mesh.num_vertices(), mesh.num_faces());
    for (i, c) in basis.components.iter().enumerate() {
        println!(
            "component {i}: genus {}, {} boundary loops, χ = {}",
            c.genus, c.boundary_loops, c.euler_characteristic
        );
    }
    println!(
        "{:>4} {:<18} {:>7} {:>10} {:>12} {:>9} {:>11}",
        "#", "loop", "faces", "length", "holonomy", "/ (π/2)", "|transl.|"
    );
    for (i, g) in basis.generators.iter().enumerate() {
        let kind = match g.kind {
            GeneratorKind::Handle { .. } => "handle".to_string(),
            GeneratorKind::Boundary { boundary_loop, independent } => {
                format!("boundary {boundary_loop}{}", if independent { "" } else { " (dep.)" })
            }
            GeneratorKind::Cone { vertex } => format!("cone {vertex}"),
        };
        let hol = reduce_angle(holonomy(&rho, &g.dual_loop)?);
        let motion = develop(&mesh, &lengths, &g.dual_loop)?.holonomy;
        println!(
            "{:>4} {:<18} {:>7} {:>10.4} {:>12.6} {:>9.4} {:>11.4}",
            i,
            kind,
            g.dual_loop.len(),
            g.length,
            hol,
            hol / (PI / 2.0),
            motion.translation.norm()
        );
    }
    Ok(())
}
