//! `metrosy knot`: a woven Celtic knot on a polygon mesh (the paper's §5, Figs. 1, 12, 13, 16):
//! tubes or ribbons to OBJ, a picture to PNG and SVG, the strands to JSON.

use crate::CliError;
use crate::outputs::Outputs;
use crate::picture;
use metrosy::knot::chart::{ChartSource, FacePlanes, LatticeCells};
use metrosy::knot::report::KnotReport;
use metrosy::knot::walls::{WallRule, Walls, parse_wall_list};
use metrosy::knot::{Knot, KnotOptions, PolygonMesh, Sizing, Style, output, shapes};
use metrosy::mesh::io::read_polygons;
use metrosy::mesh::nalgebra::Vector3;
use metrosy_render::{RenderOptions, View, Views, render_svg};
use std::path::PathBuf;
use std::process::ExitCode;

/// The cross-section of the strands.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum StyleArg {
    /// Round tubes.
    Tube,
    /// Flat bands in the surface's tangent plane.
    Ribbon,
}

/// The unit of width and offset.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum SizingArg {
    /// The local edge length (per face the mean of its edges), for meshes whose elements vary
    /// in size, such as conformal remeshes.
    Local,
    /// The mesh's mean edge length everywhere.
    Uniform,
}

/// Where the curves are laid out in each face.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum ChartsArg {
    /// Each face's best-fit plane.
    Planes,
    /// The lattice cell the face is the image of in a lattice remesh's parametrization (a unit
    /// square or equilateral triangle), fitted into the face's plane: for `metrosy remesh` output.
    Lattice,
}

/// Arguments of `metrosy knot`.
#[derive(clap::Args)]
pub(crate) struct KnotArgs {
    /// The polygon mesh (OBJ or OFF, quads, triangles or mixed; polygons are kept), or
    /// builtin:cube-N (a cube of 6·N² quads), builtin:torus-PxQ, builtin:plait-PxQ.
    mesh: String,
    /// Output folder (created): knot.obj, knot.png, knot.svg, knot.json.
    #[arg(long)]
    out: PathBuf,
    /// Ribbon width or tube diameter, in local edge lengths (see --sizing).
    #[arg(long, default_value_t = KnotOptions::DEFAULT.width)]
    width: f64,
    /// Height above (over) or below (under) the surface at crossings, in local edge lengths (at
    /// least half the width).
    #[arg(long, default_value_t = KnotOptions::DEFAULT.offset)]
    offset: f64,
    /// The unit of --width and --offset: the local edge length (per face the mean of its edges,
    /// at a crossing the mean of its two faces') or the mesh's mean edge length.
    #[arg(long, value_enum, default_value = "local")]
    sizing: SizingArg,
    /// Each face's chart: its best-fit plane, or the lattice cell of a remesh's parametrization.
    #[arg(long, value_enum, default_value = "planes")]
    charts: ChartsArg,
    /// Walls (break markers, where strands turn back): `boundary` (only the boundary edges,
    /// which always are walls), `none` (no walls at all: refused when the mesh has a boundary),
    /// `every-K` (also every K-th edge in edge order) or `rings-K` (rings every K edges around
    /// the irregular vertices: a remesh's cones).
    #[arg(long, default_value = "boundary", value_parser = parse_walls)]
    walls: WallsArg,
    /// Also make walls of the edges in this file: one edge per line, two 0-based vertex indices.
    #[arg(long, value_name = "FILE")]
    wall_file: Option<PathBuf>,
    /// Tubes or ribbons.
    #[arg(long, value_enum, default_value = "tube")]
    style: StyleArg,
    /// Centre-line samples per corner segment.
    #[arg(long, default_value_t = KnotOptions::DEFAULT.samples)]
    samples: usize,
    /// Points around each tube.
    #[arg(long, default_value_t = KnotOptions::DEFAULT.sides)]
    sides: usize,
    /// Picture size in pixels, WIDTHxHEIGHT.
    #[arg(long, value_name = "WxH", default_value = "1600x800", value_parser = picture::parse_size)]
    size: (u32, u32),
    /// Look along this direction X,Y,Z (front view; the back view looks the other way), y up.
    #[arg(long, value_name = "X,Y,Z", value_parser = picture::parse_direction, allow_hyphen_values = true)]
    view: Option<[f64; 3]>,
    /// Only the front view of --view, not the back (one larger view of a closed mesh).
    #[arg(long, requires = "view")]
    front_only: bool,
    /// Magnify the picture this many times about the middle of the model (1 … 8): a detail.
    #[arg(long, default_value_t = 1.0, value_parser = parse_zoom)]
    zoom: f64,
}

fn parse_zoom(s: &str) -> Result<f64, String> {
    s.parse::<f64>()
        .ok()
        .filter(|z| (1.0..=8.0).contains(z))
        .ok_or_else(|| format!("'{s}' is not a zoom factor from 1 to 8"))
}

#[derive(Clone, Debug)]
enum WallsArg {
    Boundary,
    None,
    EveryKth(usize),
    Rings(usize),
}

fn parse_walls(s: &str) -> Result<WallsArg, String> {
    match s {
        "boundary" => Ok(WallsArg::Boundary),
        "none" => Ok(WallsArg::None),
        _ => {
            let k = |prefix: &str| s.strip_prefix(prefix).and_then(|k| k.parse::<usize>().ok()).filter(|&k| k >= 1);
            k("every-")
                .map(WallsArg::EveryKth)
                .or_else(|| k("rings-").map(WallsArg::Rings))
                .ok_or_else(|| format!("'{s}' is not a wall rule: boundary, none, every-K or rings-K (K ≥ 1)"))
        }
    }
}

fn builtin(name: &str) -> Option<PolygonMesh> {
    let pair = |s: &str| -> Option<(usize, usize)> {
        let (p, q) = s.split_once('x')?;
        Some((p.parse().ok()?, q.parse().ok()?))
    };
    if let Some(n) = name.strip_prefix("cube-") {
        return shapes::subdivided_cube(n.parse().ok()?);
    }
    if let Some((p, q)) = name.strip_prefix("torus-").and_then(pair) {
        return shapes::torus_grid(p, q, 3.0, 1.0);
    }
    let (p, q) = name.strip_prefix("plait-").and_then(pair)?;
    shapes::plane_grid(p, q)
}

fn load(spec: &str) -> Result<PolygonMesh, CliError> {
    if let Some(name) = spec.strip_prefix("builtin:") {
        return builtin(name).ok_or_else(|| {
            CliError::input(format!(
                "unknown built-in polygon mesh '{name}' (cube-N, torus-PxQ with P, Q ≥ 3, plait-PxQ)"
            ))
        });
    }
    let soup = read_polygons(spec)?;
    if soup.polygons_triangulated > 0 {
        return Err(CliError::input(format!(
            "{spec}: {} polygons were fan-triangulated by the PLY reader; give the mesh as OBJ or OFF to keep them",
            soup.polygons_triangulated
        )));
    }
    PolygonMesh::from_soup(&soup).map_err(|e| CliError::input(format!("{spec}: {e}")))
}

pub(crate) fn run(args: &KnotArgs, quiet: bool) -> Result<ExitCode, CliError> {
    let mesh = load(&args.mesh)?;
    let boundary = mesh.edges().filter(|&e| mesh.is_boundary_edge(e)).count();
    let mut listed = match &args.wall_file {
        Some(path) => {
            let text =
                std::fs::read_to_string(path).map_err(|e| CliError::input(format!("{}: {e}", path.display())))?;
            parse_wall_list(&text).map_err(|e| CliError::input(format!("{}: {e}", path.display())))?
        }
        None => Vec::new(),
    };
    let mut rule = match args.walls {
        WallsArg::None if boundary > 0 => {
            return Err(CliError::input(format!(
                "--walls none: the mesh has {boundary} boundary edges, which are always walls (use --walls boundary)"
            )));
        }
        WallsArg::Boundary | WallsArg::None => WallRule::Edges(std::mem::take(&mut listed)),
        WallsArg::EveryKth(k) => WallRule::EveryKth(k),
        WallsArg::Rings(k) => WallRule::Rings(k),
    };
    if !listed.is_empty() {
        // every-K or rings-K and a wall file together: the listed edges on top of the rule's.
        let walls = Walls::new(&mesh, &rule)?;
        listed.extend(mesh.edges().filter(|&e| walls.is_wall(e)).map(|e| mesh.edge_vertices(e).map(|v| v.0)));
        rule = WallRule::Edges(listed);
    }
    let style = match args.style {
        StyleArg::Tube => Style::Tube,
        StyleArg::Ribbon => Style::Ribbon,
    };
    let sizing = match args.sizing {
        SizingArg::Local => Sizing::Local,
        SizingArg::Uniform => Sizing::Uniform,
    };
    let options = KnotOptions::default()
        .with_sizing(sizing)
        .with_width(args.width)
        .with_offset(args.offset)
        .with_style(style)
        .with_samples(args.samples)
        .with_sides(args.sides);
    let charts: &dyn ChartSource = match args.charts {
        ChartsArg::Planes => &FacePlanes,
        ChartsArg::Lattice => &LatticeCells,
    };
    let knot = Knot::build(&mesh, &rule, charts, &options)?;
    let report = KnotReport::new(&knot, &mesh);
    let surface = metrosy::knot::picture::surface(&mesh)
        .map_err(|e| CliError::input(format!("{}: cannot shade the surface: {e}", args.mesh)))?;
    // A mostly flat mesh is looked at from the side its faces face (where the strands lie), in
    // one view; anything else from the front and the back.
    let area: Vector3<f64> = surface.faces().map(|f| surface.face_area_vector(f)).sum();
    let total: f64 = surface.faces().map(|f| surface.face_area_vector(f).norm()).sum();
    let up = Vector3::y();
    let views = match args.view {
        Some(d) => Views::Custom(vec![View::new(Vector3::from(d), up), View::new(-Vector3::from(d), up)]),
        None if area.norm() > 0.5 * total => Views::Custom(vec![View::new(-area, up)]),
        None => Views::Auto,
    };
    let views = match views {
        Views::Custom(mut v) if args.front_only => {
            v.truncate(1);
            Views::Custom(v)
        }
        other => other,
    };
    let count = match &views {
        Views::Custom(v) => v.len(),
        _ => 2 - usize::from(surface.num_boundary_halfedges() > 0),
    };
    let render = RenderOptions::default().with_size(args.size.0, args.size.1).with_views(views);
    // A negative margin frames a part of the model: the default frame magnified `zoom` times.
    let margin = 0.5 - (0.5 - render.margin) * args.zoom;
    let render = render.with_margin(margin);
    // Pixels per model unit, about: the tubes are drawn as wide as they are.
    let pixels = 0.8 * args.zoom * f64::from(args.size.0) / count as f64 / mesh.bounding_diagonal();
    let scene = metrosy::knot::picture::scene(&knot, &surface, pixels as f32);
    let image = metrosy_render::render(&scene, &render).map_err(|e| CliError::input(format!("cannot render: {e}")))?;
    let png = image.to_png().map_err(|e| CliError::input(format!("cannot encode the picture: {e}")))?;
    let svg = render_svg(&scene, &render).map_err(|e| CliError::input(format!("cannot render: {e}")))?;
    let mut obj = Vec::new();
    output::write_obj(&mut obj, &knot.swept).map_err(|e| CliError::input(format!("cannot write knot.obj: {e}")))?;
    let mut files = Outputs::default();
    files.add("knot.obj", obj);
    files.add("knot.png", png);
    files.add("knot.svg", svg);
    files.add("knot.json", serde_json::to_string_pretty(&report)? + "\n");
    files.commit(&args.out)?;
    if !quiet {
        outln!(
            "knot: {} strands, {} crossings, {} walls, weave {} ({} conflicts); diameter {:.4} … {:.4}; closest crossing {:.3} local diameters ({} crossings closer than 1), other pieces {:.3}; written to {}",
            report.num_strands,
            mesh.num_edges() - report.walls,
            report.walls,
            if knot.weave_check.is_woven() { "alternating" } else { "NOT alternating" },
            report.weave_conflicts,
            report.width_range[0],
            report.width_range[1],
            report.clearance.crossing_ratio,
            report.clearance.crossings_below_diameter,
            report.clearance.other_ratio,
            args.out.display()
        );
    }
    Ok(ExitCode::SUCCESS)
}
