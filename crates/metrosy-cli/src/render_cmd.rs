//! `metrosy render`: a mesh, alone or with a field, to PNG or SVG.

use crate::picture::{self, FieldLayer, PictureArgs};
use crate::{CliError, check, input, outputs};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `metrosy render`.
#[derive(clap::Args)]
pub(crate) struct RenderArgs {
    /// The mesh (OBJ, OFF, PLY or builtin:NAME).
    mesh: String,
    /// A field (`.rawfield`): drawn with its streamlines and detected singularities.
    field: Option<PathBuf>,
    /// The picture: PNG, or SVG if the name ends in .svg.
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    picture: PictureArgs,
}

pub(crate) fn run(args: &RenderArgs, quiet: bool) -> Result<ExitCode, CliError> {
    let (_, mesh) = input::load_mesh(&args.mesh)?;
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
    let is_svg = args.out.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    let (bytes, kind, (width, height)) = if is_svg {
        (picture::svg(&scene, &args.picture)?.into_bytes(), "SVG", args.picture.size)
    } else {
        let (image, bytes) = picture::png(&scene, &args.picture)?;
        (bytes, "PNG", (image.width, image.height))
    };
    outputs::write_atomic(&args.out, &bytes)?;
    if !quiet {
        outln!("wrote {} ({width}x{height} {kind}, {})", args.out.display(), outputs::file_size(bytes.len()));
    }
    Ok(ExitCode::SUCCESS)
}
