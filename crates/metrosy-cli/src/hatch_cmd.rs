//! `metrosy hatch`: a pen-and-ink illustration of a mesh along a cross field (the paper's §5,
//! Figs. 14–15), and the same beside a design (`metrosy design … --hatch`).

use crate::outputs::Outputs;
use crate::picture::{self, PictureArgs};
use crate::{CliError, check, input};
use metrosy::hatch::{HatchOptions, follow_curvature, hatch};
use metrosy::mesh::nalgebra::Vector3;
use metrosy::mesh::{SurfaceMesh, VertexId};
use metrosy::rosy::RosyField;
use metrosy::rosy::io::format_rawfield;
use metrosy_render::{View, Views};
use serde::Serialize;
use std::path::PathBuf;
use std::process::ExitCode;

/// How the strokes look (shared by `hatch` and `design --hatch`).
#[derive(clap::Args, Clone, Debug)]
pub(crate) struct HatchStyle {
    /// Direction towards the light, X,Y,Z in each view's own axes (x right, y up, z towards
    /// the viewer), so every view is lit alike.
    #[arg(long, value_name = "X,Y,Z", default_value = "-0.6,0.7,0.6", value_parser = picture::parse_direction, allow_hyphen_values = true)]
    pub light: [f64; 3],
    /// Distance between neighbouring strokes in pixels where cross-hatching starts (wider in
    /// lighter tones).
    #[arg(long, value_name = "PIXELS", default_value_t = 6.0)]
    pub stroke_spacing: f64,
    /// Stroke width in pixels where cross-hatching starts (thinner in lighter tones).
    #[arg(long, value_name = "PIXELS", default_value_t = 1.2)]
    pub stroke_width: f64,
    /// First edit the field so that the hatches follow the principal curvature directions on
    /// this fraction of the most anisotropic faces (default 0.1); the singularities stay.
    #[arg(long, value_name = "FRACTION", num_args = 0..=1, default_missing_value = "0.1")]
    pub follow_curvature: Option<f64>,
    /// Also draw creases sharper than this dihedral angle (degrees).
    #[arg(long, value_name = "DEGREES")]
    pub creases: Option<f64>,
    /// No silhouettes or boundary outlines.
    #[arg(long)]
    pub no_outlines: bool,
}

/// Arguments of `metrosy hatch`.
#[derive(clap::Args)]
pub(crate) struct HatchArgs {
    /// The mesh (OBJ, OFF, PLY or builtin:NAME).
    mesh: String,
    /// The cross field (`.rawfield`, N = 4) on that mesh.
    field: PathBuf,
    /// Output folder (created): hatch.svg, hatch.png, hatch.json (and hatch_field.rawfield with
    /// --follow-curvature).
    #[arg(long)]
    out: PathBuf,
    /// Picture size in pixels, WIDTHxHEIGHT, each side from 16 to 4096.
    #[arg(long, value_name = "WxH", default_value = "1600x800", value_parser = picture::parse_size)]
    size: (u32, u32),
    /// Look straight at this vertex (front view along its normal, back view opposite, y up).
    #[arg(long, value_name = "VERTEX")]
    look_at: Option<u32>,
    /// Look along this direction X,Y,Z (front view; the back view looks the other way), y up.
    #[arg(long, value_name = "X,Y,Z", value_parser = picture::parse_direction, allow_hyphen_values = true, conflicts_with = "look_at")]
    view: Option<[f64; 3]>,
    /// Image up for --view, X,Y,Z (default y).
    #[arg(long, value_name = "X,Y,Z", value_parser = picture::parse_direction, allow_hyphen_values = true, requires = "view")]
    up: Option<[f64; 3]>,
    #[command(flatten)]
    style: HatchStyle,
}

/// `hatch.json`.
#[derive(Serialize)]
struct HatchReport {
    strokes: usize,
    hatches: [usize; 2],
    outlines: usize,
    singularities: Vec<(u32, i32)>,
    #[serde(skip_serializing_if = "Option::is_none")]
    follow_curvature: Option<FollowJson>,
}

#[derive(Serialize)]
struct FollowJson {
    fraction: f64,
    anisotropic_faces: usize,
    constrained_faces: usize,
    rounds: usize,
    /// Mean angle (degrees) between the hatch directions and the principal directions on the
    /// anisotropic faces.
    mean_angle_before_deg: f64,
    mean_angle_after_deg: f64,
    /// Singularities of the edited field, measured again.
    singularities_unchanged: bool,
}

/// The hatching files of `field` on `mesh` for the picture `picture`, and a one-line summary.
pub(crate) fn hatch_files(
    mesh: &SurfaceMesh,
    field: &RosyField,
    style: &HatchStyle,
    picture: &PictureArgs,
    up: Option<[f64; 3]>,
    files: &mut Outputs,
) -> Result<String, CliError> {
    let report = check::report(mesh, field)?;
    let singular: Vec<(VertexId, i32)> = report.singularities.iter().map(|s| (s.vertex, s.k)).collect();
    let vertices: Vec<VertexId> = singular.iter().map(|s| s.0).collect();
    let mut render = picture::options(mesh, picture)?;
    if let (Some(d), Some(up)) = (picture.view, up) {
        let (forward, up) = (Vector3::from(d), Vector3::from(up));
        render = render.with_views(Views::Custom(vec![View::new(forward, up), View::new(-forward, up)]));
    }
    let options = HatchOptions::default()
        .with_render(render)
        .with_light(style.light)
        .with_stroke_spacing(style.stroke_spacing)
        .with_stroke_width(style.stroke_width)
        .with_outlines(!style.no_outlines)
        .with_crease_angle(style.creases.map(f64::to_radians));
    let mut follow = None;
    let mut edited = None;
    if let Some(fraction) = style.follow_curvature {
        let f = follow_curvature(mesh, field, &vertices, fraction, options.singularity_distance)
            .map_err(|e| CliError::input(format!("--follow-curvature: {e}")))?;
        let after = check::report(mesh, &f.field)?;
        let unchanged = after.singularities.iter().map(|s| (s.vertex, s.k)).eq(singular.iter().copied());
        follow = Some(FollowJson {
            fraction,
            anisotropic_faces: f.anisotropic.len(),
            constrained_faces: f.constrained.len(),
            rounds: f.rounds,
            mean_angle_before_deg: f.angle_before.to_degrees(),
            mean_angle_after_deg: f.angle_after.to_degrees(),
            singularities_unchanged: unchanged,
        });
        edited = Some(f.field);
    }
    let used = edited.as_ref().unwrap_or(field);
    let hatching = hatch(mesh, used, &vertices, &options).map_err(|e| CliError::input(format!("cannot hatch: {e}")))?;
    let png = hatching.image().to_png().map_err(|e| CliError::input(format!("cannot encode the picture: {e}")))?;
    let mut hatches = [0usize; 2];
    for s in hatching.hatches() {
        if let metrosy::hatch::StrokeKind::Hatch { family } = s.kind {
            hatches[usize::from(family.min(1))] += 1;
        }
    }
    let outlines = hatching.strokes.len() - hatches[0] - hatches[1];
    let summary = format!(
        "{} strokes ({} single, {} cross hatches, {} outlines){}",
        hatching.strokes.len(),
        hatches[0],
        hatches[1],
        outlines,
        follow.as_ref().map_or(String::new(), |f| format!(
            "; following curvature: mean angle {:.1}° → {:.1}° on {} faces, singularities {}",
            f.mean_angle_before_deg,
            f.mean_angle_after_deg,
            f.anisotropic_faces,
            if f.singularities_unchanged { "unchanged" } else { "CHANGED" }
        ))
    );
    let json = HatchReport {
        strokes: hatching.strokes.len(),
        hatches,
        outlines,
        singularities: singular.iter().map(|(v, k)| (v.0, *k)).collect(),
        follow_curvature: follow,
    };
    files.add("hatch.svg", hatching.svg());
    files.add("hatch.png", png);
    files.add("hatch.json", serde_json::to_string_pretty(&json)? + "\n");
    if let Some(f) = &edited {
        files.add("hatch_field.rawfield", format_rawfield(f, mesh)?);
    }
    Ok(summary)
}

pub(crate) fn run(args: &HatchArgs, quiet: bool) -> Result<ExitCode, CliError> {
    let (_, mesh) = input::load_mesh(&args.mesh)?;
    let field = check::read_field(&args.field, &mesh)?;
    let picture = PictureArgs { size: args.size, look_at: args.look_at, view: args.view, ..PictureArgs::default() };
    let mut files = Outputs::default();
    let summary = hatch_files(&mesh, &field, &args.style, &picture, args.up, &mut files)?;
    files.commit(&args.out)?;
    if !quiet {
        outln!("hatched: {summary}; written to {}", args.out.display());
    }
    Ok(ExitCode::SUCCESS)
}
