//! `metrosy render`: a mesh, alone or with a field, to PNG or SVG.

use crate::picture::{self, FieldLayer, PictureArgs};
use crate::{CliError, check, input, outputs};
use metrosy::mesh::SurfaceMesh;
use metrosy::remesh::polyhedron::field::{FIELD_TEXT_HEADER, FaceField, parse_field_text};
use metrosy_render::Scene;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `metrosy render`.
#[derive(clap::Args)]
pub(crate) struct RenderArgs {
    /// The mesh (OBJ, OFF, PLY or builtin:NAME).
    mesh: String,
    /// A field: a `.rawfield`, drawn with its streamlines and detected singularities; or a mixed
    /// RoSy field of `metrosy remesh --polyhedron` (`field_input.txt`), drawn as crosses (N = 4)
    /// and asterisks (N = 6).
    field: Option<PathBuf>,
    /// The picture: PNG, or SVG if the name ends in .svg.
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    picture: PictureArgs,
}

pub(crate) fn run(args: &RenderArgs, quiet: bool) -> Result<ExitCode, CliError> {
    let (_, mesh) = input::load_mesh(&args.mesh)?;
    if let Some(path) = &args.field
        && let Some(mixed) = mixed_field(path, &mesh)?
    {
        let scene = crate::polyhedron_cmd::mixed_glyphs(Scene::new(&mesh), &mesh, &mixed);
        return write(args, &scene, quiet);
    }
    let field = args.field.as_ref().map(|p| check::read_field(p, &mesh)).transpose()?;
    let layer = match &field {
        Some(f) => {
            let report = check::report(&mesh, f)?;
            Some(FieldLayer {
                field: f,
                singularities: report.singularities.iter().map(|s| (s.vertex, s.k)).collect(),
                loops: Vec::new(),
            })
        }
        None => None,
    };
    let (scene, _) = picture::scene(&mesh, layer.as_ref(), &args.picture)?;
    write(args, &scene, quiet)
}

/// A mixed RoSy field (`metrosy remesh --polyhedron`'s `field_input.txt`) if the file is one,
/// read for `mesh`; `None` for any other file (a `.rawfield`).
fn mixed_field(path: &std::path::Path, mesh: &SurfaceMesh) -> Result<Option<Vec<Option<FaceField>>>, CliError> {
    let Ok(text) = std::fs::read_to_string(path) else { return Ok(None) };
    if !text.starts_with(FIELD_TEXT_HEADER) {
        return Ok(None);
    }
    parse_field_text(&text, mesh.num_faces()).map(Some).map_err(|e| {
        CliError::input(format!(
            "{}: {e} (a mixed field is drawn on the mesh it was written for: field_input.txt on the input mesh)",
            path.display()
        ))
    })
}

/// Writes the scene as the picture `args.out` asks for.
fn write(args: &RenderArgs, scene: &Scene<'_>, quiet: bool) -> Result<ExitCode, CliError> {
    let is_svg = args.out.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    let (bytes, kind, (width, height)) = if is_svg {
        (picture::svg(scene, &args.picture)?.into_bytes(), "SVG", args.picture.size)
    } else {
        let (image, bytes) = picture::png(scene, &args.picture)?;
        (bytes, "PNG", (image.width, image.height))
    };
    outputs::write_atomic(&args.out, &bytes)?;
    if !quiet {
        outln!("wrote {} ({width}x{height} {kind}, {})", args.out.display(), outputs::file_size(bytes.len()));
    }
    Ok(ExitCode::SUCCESS)
}
