//! `metrosy edit`: orientation and length constraints at chosen faces, applied to a designed
//! field by harmonic interpolation (the paper's §4.2) without changing its topology.

use crate::picture::{self, FieldLayer, PictureArgs};
use crate::{CliError, check, input, outputs::Outputs};
use metrosy::mesh::FaceId;
use metrosy::mesh::nalgebra::Vector3;
use metrosy::rosy::editor::EditorOptions;
use metrosy::rosy::io::format_rawfield;
use metrosy::rosy::{Editor, MetricView, TopologyReport};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `metrosy edit`.
#[derive(clap::Args)]
pub(crate) struct EditArgs {
    /// A folder written by `metrosy design` (its `field.rawfield` and `report.json`).
    dir: PathBuf,
    /// The constraints, JSON:
    /// `{"orientation": [{"face": 12, "direction": [1, 0, 0]}], "length": [{"face": 40, "length": 2.0}]}`.
    #[arg(long)]
    constraints: PathBuf,
    /// The mesh (OBJ, OFF, PLY or builtin:NAME); default: DIR/mesh.obj when the design refined,
    /// else the one named in DIR/report.json.
    #[arg(long)]
    mesh: Option<String>,
    /// Where to write the edited field; default DIR/edited.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the edit report as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    picture: PictureArgs,
}

/// An orientation constraint of the constraints file.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct OrientationEntry {
    face: u32,
    direction: [f64; 3],
}

/// A length constraint of the constraints file.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LengthEntry {
    face: u32,
    length: f64,
}

/// The constraints file.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Constraints {
    #[serde(default)]
    orientation: Vec<OrientationEntry>,
    #[serde(default)]
    length: Vec<LengthEntry>,
}

#[derive(Serialize)]
struct EditReport<'a> {
    mesh: &'a str,
    constraints: &'a Constraints,
    /// Whether principal matching reads every jump of the edited field as before.
    preserved: bool,
    /// Edges where it does not.
    violations: usize,
    max_jump: f64,
    jump_limit: f64,
    /// Singularities before and after, measured independently.
    singularities_unchanged: bool,
    topology: &'a TopologyReport,
    /// Seconds for the edit (solves) after the editor was built.
    edit_seconds: f64,
}

fn mesh_of(args: &EditArgs) -> Result<String, CliError> {
    if let Some(m) = &args.mesh {
        return Ok(m.clone());
    }
    // A refined design's field lives on the refined mesh it wrote beside it.
    let refined = args.dir.join("mesh.obj");
    if refined.is_file() {
        return Ok(refined.to_string_lossy().into_owned());
    }
    let path = args.dir.join("report.json");
    let text = std::fs::read_to_string(&path).map_err(|e| {
        CliError::input(format!(
            "cannot read {}: {e}; pass the mesh with --mesh, or design into that folder first",
            path.display()
        ))
    })?;
    let value: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| CliError::input(format!("{} is not a design report: {e}", path.display())))?;
    value["mesh"]
        .as_str()
        .map(str::to_string)
        .ok_or_else(|| CliError::input(format!("{} names no mesh; pass it with --mesh", path.display())))
}

pub(crate) fn run(args: &EditArgs, quiet: bool) -> Result<ExitCode, CliError> {
    let (name, mesh) = input::load_mesh(&mesh_of(args)?)?;
    let field = check::read_field(&args.dir.join("field.rawfield"), &mesh)?;
    let text = std::fs::read_to_string(&args.constraints)
        .map_err(|e| CliError::input(format!("cannot read {}: {e}", args.constraints.display())))?;
    let constraints: Constraints = serde_json::from_str(&text).map_err(|e| {
        CliError::input(format!(
            "{} line {}, column {}: {e}. Expected {{\"orientation\": [{{\"face\": F, \"direction\": [x, y, z]}}], \"length\": [{{\"face\": F, \"length\": L}}]}}",
            args.constraints.display(),
            e.line(),
            e.column()
        ))
    })?;
    let view = MetricView::of_embedding(&mesh)?;
    let before = TopologyReport::new(&mesh, &field, &view)?;
    let mut editor = Editor::new(&mesh, field, view.connection(), &EditorOptions::default())?;
    let clock = Instant::now();
    for c in &constraints.orientation {
        editor.set_orientation(FaceId(c.face), Vector3::from(c.direction))?;
    }
    for c in &constraints.length {
        editor.set_length(FaceId(c.face), c.length)?;
    }
    let result = editor.field()?;
    let edit_seconds = clock.elapsed().as_secs_f64();
    let after = TopologyReport::new(&mesh, &result.field, &view)?;
    let unchanged = before.singularities == after.singularities;
    let out_dir = args.out.clone().unwrap_or_else(|| args.dir.join("edited"));
    let layer = FieldLayer {
        field: &result.field,
        singularities: after.singularities.iter().map(|s| (s.vertex, s.k)).collect(),
        loops: Vec::new(),
    };
    let (scene, _) = picture::scene(&mesh, Some(&layer), &args.picture)?;
    let report = EditReport {
        mesh: &name,
        constraints: &constraints,
        preserved: result.preserved,
        violations: result.violations,
        max_jump: result.max_jump,
        jump_limit: result.jump_limit,
        singularities_unchanged: unchanged,
        topology: &after,
        edit_seconds,
    };
    let json = serde_json::to_string_pretty(&report)?;
    let mut files = Outputs::default();
    files.add("field.rawfield", format_rawfield(&result.field, &mesh)?);
    files.add("field.png", picture::png(&scene, &args.picture)?.1);
    files.add("report.json", json.clone());
    files.commit(&out_dir)?;
    if args.json {
        outln!("{json}");
    } else if !quiet {
        outln!(
            "edited {} orientation and {} length constraints in {:.1} ms; topology {}; written to {}",
            constraints.orientation.len(),
            constraints.length.len(),
            edit_seconds * 1e3,
            if result.preserved && unchanged { "unchanged" } else { "CHANGED" },
            out_dir.display()
        );
    }
    if !(result.preserved && unchanged) {
        eprintln!(
            "the edit would change the field's topology on {} edges (largest jump {:.3} against π/N = {:.3}): move the constraints apart or soften them",
            result.violations, result.max_jump, result.jump_limit
        );
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}
