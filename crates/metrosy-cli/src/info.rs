//! `metrosy info`: topology and validation of a mesh.

use crate::CliError;
use crate::input;
use metrosy::mesh::{SurfaceMesh, validate};
use serde::Serialize;
use std::process::ExitCode;

/// Arguments of `metrosy info`.
#[derive(clap::Args)]
pub(crate) struct InfoArgs {
    /// The mesh (OBJ, OFF, PLY or builtin:NAME); default builtin:genus2.
    mesh: Option<String>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct ComponentInfo {
    faces: usize,
    vertices: usize,
    edges: usize,
    boundary_loops: usize,
    euler_characteristic: i64,
    genus: i64,
}

#[derive(Serialize)]
struct ProblemInfo {
    kind: &'static str,
    fatal: bool,
    message: String,
}

#[derive(Serialize)]
struct MeshInfo {
    mesh: String,
    valid: bool,
    vertices: usize,
    edges: Option<usize>,
    faces: usize,
    polygons_triangulated: usize,
    components: Option<usize>,
    boundary_loops: Option<usize>,
    euler_characteristic: Option<i64>,
    genus: Option<i64>,
    per_component: Vec<ComponentInfo>,
    problems: Vec<ProblemInfo>,
}

pub(crate) fn run(args: &InfoArgs) -> Result<ExitCode, CliError> {
    let soup = input::read(args.mesh.as_deref().unwrap_or("builtin:genus2"))?;
    let report = validate(&soup.positions, &soup.triangles);
    let problems = report
        .problems
        .iter()
        .map(|p| ProblemInfo { kind: p.kind(), fatal: p.is_fatal(), message: p.to_string() })
        .collect();
    let mut info = MeshInfo {
        mesh: soup.name.clone(),
        valid: !report.has_fatal(),
        vertices: soup.positions.len(),
        edges: None,
        faces: soup.triangles.len(),
        polygons_triangulated: soup.polygons_triangulated,
        components: None,
        boundary_loops: None,
        euler_characteristic: None,
        genus: None,
        per_component: Vec::new(),
        problems,
    };
    if info.valid {
        let mesh = SurfaceMesh::new(soup.positions, soup.triangles)?;
        let comps = mesh.components().components;
        info.edges = Some(mesh.num_edges());
        info.components = Some(comps.len());
        info.boundary_loops = Some(comps.iter().map(|c| c.boundary_loops).sum());
        info.euler_characteristic = Some(mesh.euler_characteristic());
        info.genus = Some(comps.iter().map(|c| c.genus).sum());
        info.per_component = comps
            .iter()
            .map(|c| ComponentInfo {
                faces: c.faces,
                vertices: c.vertices,
                edges: c.edges,
                boundary_loops: c.boundary_loops,
                euler_characteristic: c.euler_characteristic,
                genus: c.genus,
            })
            .collect();
    }
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&info)?);
    } else {
        print_text(&info);
    }
    Ok(if info.valid { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}

fn opt<T: std::fmt::Display>(x: &Option<T>) -> String {
    x.as_ref().map_or_else(|| "—".to_string(), T::to_string)
}

fn print_text(info: &MeshInfo) {
    outln!("mesh              {}", info.mesh);
    outln!("vertices          {}", info.vertices);
    outln!("edges             {}", opt(&info.edges));
    print!("faces             {}", info.faces);
    if info.polygons_triangulated > 0 {
        print!("  ({} polygons fan-triangulated)", info.polygons_triangulated);
    }
    outln!();
    outln!("components        {}", opt(&info.components));
    outln!("boundary loops    {}", opt(&info.boundary_loops));
    outln!("Euler char. χ     {}", opt(&info.euler_characteristic));
    outln!("genus             {}", opt(&info.genus));
    if info.per_component.len() > 1 {
        for (i, c) in info.per_component.iter().enumerate() {
            outln!(
                "  component {i}: {} faces, {} boundary loops, χ = {}, genus {}",
                c.faces,
                c.boundary_loops,
                c.euler_characteristic,
                c.genus
            );
        }
    }
    if info.problems.is_empty() {
        outln!("problems          none");
    } else {
        outln!("problems          {}", info.problems.len());
        for p in &info.problems {
            outln!("  {} {}", if p.fatal { "error:  " } else { "warning:" }, p.message);
        }
    }
    if !info.valid {
        outln!(
            "not a manifold, consistently oriented triangle mesh; `metrosy repair {} --out FIXED.obj` applies the \
             explicit repairs and writes the result to a new file",
            info.mesh
        );
    }
}
