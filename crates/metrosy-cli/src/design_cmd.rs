//! `metrosy design`: a field with the spec's topology, its report and pictures.

use crate::outputs::{self, Outputs};
use crate::picture::{self, FieldLayer, PictureArgs, Surfaces};
use crate::progress::Progress;
use crate::{CliError, demo, input, spec};
use metrosy::mesh::{SurfaceMesh, VertexId};
use metrosy::metric::Par;
use metrosy::rosy::cones::{AutoCones, ConeOptions, ConeStrategy, CurvatureAlignment, auto_cones};
use metrosy::rosy::design::{DesignReport, FieldObjective};
use metrosy::rosy::{Design, DesignOptions, DesignStatus, RosySpec, design_with, io};
use metrosy_render::Image;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// `--cones`.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub(crate) enum ConeArg {
    /// The singularities of the globally smoothest N-RoSy field.
    Smoothest,
    /// Few cones where the flat metric would otherwise distort most.
    LowDistortion,
    /// The fewest cones Poincaré–Hopf allows (N|χ| of index ±1/N), each where the flat metric
    /// would otherwise distort most: the fewest irregular vertices of a remesh.
    Minimal,
}

/// Arguments of `metrosy design`.
#[derive(clap::Args)]
pub(crate) struct DesignArgs {
    /// The mesh (OBJ, OFF, PLY or builtin:NAME); without it, the built-in demo mesh and spec.
    mesh: Option<String>,
    /// The spec: Directional `.sings` (`N count`, then `vertex k` lines: index k/N) or a JSON
    /// spec {"n", "singularities": [{"vertex", "k"}], "loops": [{"faces" | "vertices",
    /// "turning"}], "base": {"face", "direction"}, "metric": "flat_cone" | "ricci_flow" | "linear_scaling" |
    /// "input", "align_boundary": true | false}.
    #[arg(long)]
    spec: Option<PathBuf>,
    /// Align the field with the boundary (as `"align_boundary": true` in a JSON spec).
    #[arg(long)]
    align_boundary: bool,
    /// Refine the mesh where a vertex or a region cannot carry the spec, so that the field is
    /// exact vertex by vertex (as `"refine": true` in a JSON spec). The field then lives on the
    /// refined mesh, written as mesh.obj (the input's vertices first, with their ids), with
    /// refinement.json giving the input face of every face.
    #[arg(long)]
    refine: bool,
    /// Keep the field closest to the source metric's parallel field read on the surface (the
    /// paper's field) instead of the smoothest field with the prescribed topology (the default:
    /// least Dirichlet energy).
    #[arg(long)]
    near_source: bool,
    /// Choose the singularities automatically (the globally smoothest N-RoSy field's, opposite
    /// pairs merged while the energy allows) instead of reading a spec; the chosen spec is
    /// written as spec.sings.
    #[arg(long, conflicts_with = "spec")]
    auto_cones: bool,
    /// The symmetry order N of --auto-cones.
    #[arg(long, default_value_t = 4, requires = "auto_cones")]
    n: u32,
    /// How --auto-cones places the cones: the smoothest field's singularities, or few cones that
    /// keep the flat metric's distortion low (for remeshing).
    #[arg(long, value_enum, default_value = "smoothest", requires = "auto_cones")]
    cones: ConeArg,
    /// `--cones low-distortion`: add cones until the flat metric's |log scale| is at most this.
    #[arg(long, default_value_t = ConeOptions::DEFAULT.max_log_scale, requires = "auto_cones")]
    max_log_scale: f64,
    /// `--cones smoothest`: align the smoothest field to the principal curvature directions on
    /// the 10 % most anisotropic faces before reading its singularities (even N; report.json
    /// `auto_cones.alignment`).
    #[arg(long, requires = "auto_cones")]
    align_curvature: bool,
    /// Output folder (created): field.rawfield, singularities.sings, report.json, field.png,
    /// field.svg, streamlines.obj. A folder of an earlier design is replaced whole (its
    /// `edited/` too), once the new design has succeeded; a folder holding anything else is
    /// refused before the design starts.
    #[arg(long)]
    out: PathBuf,
    /// Write no pictures (field.png, field.svg, streamlines.obj): the field, its singularities and
    /// the report only, for batch use.
    #[arg(long, conflicts_with = "hatch")]
    no_pictures: bool,
    /// Threads for the flat cone metric (its passes over the faces and its factorizations; the
    /// metric can differ in its last digits, the field's topology cannot). 1, the default, keeps
    /// the second core for the pictures.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..=1024))]
    threads: u16,
    /// Print the report JSON to stdout.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    picture: PictureArgs,
    /// Also write a pen-and-ink hatching of the field (hatch.svg, hatch.png, hatch.json) as
    /// `metrosy hatch` makes it, with the same views.
    #[arg(long)]
    hatch: bool,
    #[command(flatten)]
    hatch_style: crate::hatch_cmd::HatchStyle,
}

/// `refinement.json`: the input face of every face of the refined mesh.
#[derive(Serialize)]
struct FaceMapJson {
    input_vertices: usize,
    input_faces: usize,
    parent_face: Vec<u32>,
}

/// Everything a design writes, in memory; and the picture.
pub(crate) struct Rendered {
    pub outputs: Outputs,
    /// The picture, unless pictures were turned off.
    pub image: Option<Image>,
    pub report_json: String,
    pub status: DesignStatus,
    pub problems: Vec<String>,
}

/// Whether and how a design is drawn.
pub(crate) enum Pictures<'a> {
    /// No pictures (`--no-pictures`).
    None,
    /// Pictures, over these surfaces if they were rasterized already (of the input mesh: a design
    /// that refined draws on its refined mesh and rasterizes that).
    Draw(Option<Box<Surfaces<'a>>>),
}

/// The PNG picture (and its bytes), the SVG, the streamlines' OBJ text and their number, over
/// the surfaces rasterized early if they are of `mesh`.
fn draw(
    mesh: &SurfaceMesh,
    layer: &FieldLayer<'_>,
    args: &PictureArgs,
    early: Option<Box<Surfaces<'_>>>,
) -> Result<(Image, Vec<u8>, String, String, usize), CliError> {
    let surfaces = match early {
        Some(s) if std::ptr::eq(s.mesh(), mesh) => *s,
        _ => Surfaces::new(mesh, args)?,
    };
    let (scene, streamlines) = picture::scene(mesh, Some(layer), args)?;
    // The SVG and the streamlines' text on another thread while the PNG is drawn and encoded.
    let (png, text) = std::thread::scope(|s| {
        let text = s
            .spawn(|| surfaces.svg(&scene).map(|svg| (svg, metrosy::rosy::streamlines::streamlines_obj(&streamlines))));
        let png = surfaces.png(&scene);
        (png, text.join().unwrap_or_else(|_| Err(CliError::input("the SVG writer thread failed"))))
    });
    let ((image, png), (svg, lines)) = (png?, text?);
    Ok((image, png, svg, lines, streamlines.len()))
}

/// The output files of a finished design on `input` (the field lives on the refined mesh when
/// the design refined).
pub(crate) fn render_design(
    name: &str,
    input: &SurfaceMesh,
    spec: &RosySpec,
    d: &Design,
    args: &PictureArgs,
    cones: Option<&AutoCones>,
    pictures: Pictures<'_>,
) -> Result<Rendered, CliError> {
    let mesh = d.refinement.as_ref().map_or(input, |r| r.mesh());
    let singularities: Vec<(VertexId, i32)> = d.report.singularities.iter().map(|s| (s.vertex, s.k)).collect();
    let layer = FieldLayer {
        field: &d.field,
        singularities: singularities.clone(),
        loops: d.loops.iter().map(|l| &l.dual_loop).collect(),
    };
    // The field's text is written on another thread while the streamlines are traced (one
    // thread) and drawn.
    let (rawfield, drawn) = std::thread::scope(|s| {
        let rawfield = s.spawn(|| io::format_rawfield(&d.field, mesh));
        let drawn = match pictures {
            Pictures::None => Ok(None),
            Pictures::Draw(early) => draw(mesh, &layer, args, early).map(Some),
        };
        let rawfield = rawfield.join().map_err(|_| CliError::input("the field's writer thread failed"));
        (rawfield, drawn)
    });
    let drawn = drawn?;
    let rawfield = rawfield?.map_err(|e| CliError::input(format!("cannot write the field: {e}")))?;
    let status = d.status();
    let mut report = DesignReport::new(name, input, spec, d);
    if let Some((_, _, _, _, streamlines)) = &drawn {
        report = report.with_streamlines(*streamlines);
    }
    if let Some(c) = cones {
        report = report.with_auto_cones(c.summary());
    }
    let problems = report.problems.clone();
    let report_json = serde_json::to_string_pretty(&report)? + "\n";
    let mut outputs = Outputs::default();
    outputs.add("field.rawfield", rawfield);
    outputs.add("singularities.sings", io::format_sings(d.field.n(), &singularities));
    outputs.add("report.json", report_json.clone());
    let image = drawn.map(|(image, png, svg, lines, _)| {
        outputs.add("field.png", png);
        outputs.add("field.svg", svg);
        outputs.add("streamlines.obj", lines);
        image
    });
    if let Some(c) = cones {
        outputs.add("spec.sings", io::format_sings(c.n, &c.singularities));
    }
    if let Some(r) = &d.refinement {
        let mut obj = Vec::new();
        metrosy::mesh::io::write_obj(&mut obj, mesh.positions().as_slice(), &mesh.triangles())
            .map_err(|e| CliError::input(format!("cannot write the refined mesh: {e}")))?;
        outputs.add("mesh.obj", obj);
        let map = FaceMapJson {
            input_vertices: input.num_vertices(),
            input_faces: input.num_faces(),
            parent_face: r.refinement.parent.iter().map(|(_, p)| p.0).collect(),
        };
        outputs.add("refinement.json", serde_json::to_string(&map)? + "\n");
    }
    Ok(Rendered { outputs, image, report_json, status, problems })
}

/// Runs the design with progress on stderr.
pub(crate) fn run_design(
    mesh: &SurfaceMesh,
    spec: &RosySpec,
    options: &DesignOptions,
    quiet: bool,
) -> Result<Design, CliError> {
    let mut progress = Progress::new(quiet);
    design_with(mesh, spec, options, |e| progress.note(&e.to_string()))
        .map_err(|e| CliError::input(format!("the design failed: {e}{}", spec::design_hint(mesh, &e))))
}

/// Prints the summary of a finished design on stderr.
pub(crate) fn summary(label: &str, d: &Design, r: &Rendered, dir: &Path, quiet: bool) {
    if let (Some(refined), false) = (&d.refinement, quiet) {
        eprintln!(
            "{label}: refined in {} rounds to {} faces (mesh.obj; refinement.json maps faces to input faces)",
            refined.rounds.len(),
            refined.mesh().num_faces()
        );
    }
    if matches!(r.status, DesignStatus::Spread | DesignStatus::Forced) {
        let again = if d.refinement.is_some() { "" } else { "; run with --refine to make it exact" };
        eprintln!(
            "{label}: not exact: {} clusters ({} extra singularities){again}. The prescribed sums hold in each \
             cluster (report.json lists them); outputs in {}.",
            d.spread.len(),
            d.extra_singularities(),
            dir.display()
        );
    } else if r.status == DesignStatus::Exact {
        if !quiet {
            eprintln!(
                "{label}: exact: {}, {}, source {:?}; written to {}",
                plural(d.report.singularities.len(), "singularity", "singularities"),
                plural(d.loops.len(), "loop", "loops"),
                d.source,
                dir.display()
            );
        }
    } else {
        eprintln!(
            "{label}: the field's topology is not the prescribed one: {}. The outputs in {} show the field as it is.",
            r.problems.join("; "),
            dir.display()
        );
    }
    if let (Some(reason), false) = (&d.fallback, quiet) {
        eprintln!("{label}: note: {reason}");
    }
    if !quiet {
        const SHOWN: usize = 4;
        for f in d.forced.iter().take(SHOWN) {
            let what = if f.k == 0 && f.group.is_empty() { "a zero-sum cluster there" } else { "spread there" };
            eprintln!(
                "{label}: note: forced at {} (turning {:.3} ≥ {:.3} its edges can carry; {what}): {}",
                f.vertex, f.demand, f.capacity, f.fix
            );
        }
        if d.forced.len() > SHOWN {
            eprintln!(
                "{label}: note: … and {} more forced places (report.json lists them all)",
                d.forced.len() - SHOWN
            );
        }
    }
}

pub(crate) fn run(args: &DesignArgs, quiet: bool) -> Result<ExitCode, CliError> {
    let mut cones = None;
    let (name, mesh, spec) = match (&args.mesh, &args.spec) {
        (Some(m), None) if args.auto_cones => {
            let (name, mesh) = input::load_mesh(m)?;
            let strategy = match args.cones {
                ConeArg::Smoothest => ConeStrategy::SmoothestField,
                ConeArg::LowDistortion => ConeStrategy::LowDistortion,
                ConeArg::Minimal => ConeStrategy::Minimal,
            };
            if args.align_curvature && strategy != ConeStrategy::SmoothestField {
                let message = "design: --align-curvature aligns the smoothest field: it needs --cones smoothest".into();
                return Err(CliError { message, code: 2 });
            }
            let alignment = args.align_curvature.then_some(CurvatureAlignment::DEFAULT);
            let options = ConeOptions::for_order(args.n)
                .with_strategy(strategy)
                .with_max_log_scale(args.max_log_scale)
                .with_alignment(alignment);
            let auto = auto_cones(&mesh, &options).map_err(|e| CliError::input(format!("automatic cones: {e}")))?;
            let spec = auto.spec();
            cones = Some(auto);
            (name, mesh, (spec, false))
        }
        (None, None) if args.auto_cones => {
            return Err(CliError::input("--auto-cones needs a mesh: metrosy design MESH --auto-cones --out DIR"));
        }
        (Some(m), Some(s)) => {
            let (name, mesh) = input::load_mesh(m)?;
            let spec = spec::read_with_refine(s, &mesh)?;
            (name, mesh, spec)
        }
        (Some(_), None) => return Err(CliError::input("give the spec with --spec SPEC (.sings or .json)")),
        (None, None) => {
            let mesh = demo::mesh();
            let spec = demo::eight_spec(&mesh);
            (demo::MESH_NAME.to_string(), mesh, (spec, false))
        }
        (None, Some(_)) => {
            return Err(CliError::input("--spec needs a mesh: metrosy design MESH --spec SPEC --out DIR"));
        }
    };
    let (mut spec, refine) = spec;
    spec.align_boundary |= args.align_boundary;
    // Refused before the design rather than after it.
    outputs::DESIGN_FOLDER.check(&args.out)?;
    let objective = if args.near_source { FieldObjective::NearSource } else { FieldObjective::Smoothest };
    let mut options = DesignOptions::default().with_refine(refine || args.refine).with_objective(objective);
    let threads = usize::from(args.threads);
    // The metric's parallel passes run on a pool of their own size (rayon's global one would
    // take every core).
    let pool = if threads > 1 {
        options.newton = options.newton.with_parallelism(Par::rayon(threads));
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build();
        Some(pool.map_err(|e| CliError::input(format!("cannot start {threads} threads: {e}")))?)
    } else {
        None
    };
    // The shaded surface does not depend on the field: it is rasterized on another thread while
    // the field is designed, on one thread of its own so that the design (one thread) keeps its
    // core (with both, the design took 15 % longer on amphora and the whole process as long).
    let (d, early) = std::thread::scope(|s| {
        let early = (!args.no_pictures).then(|| {
            s.spawn(|| match rayon::ThreadPoolBuilder::new().num_threads(1).build() {
                Ok(pool) => pool.install(|| Surfaces::new(&mesh, &args.picture)),
                Err(_) => Surfaces::new(&mesh, &args.picture),
            })
        });
        let design = || run_design(&mesh, &spec, &options, quiet);
        let d = match &pool {
            Some(pool) => pool.install(design),
            None => design(),
        };
        let early = early.map(|h| h.join().unwrap_or_else(|_| Err(CliError::input("the picture thread failed"))));
        (d, early)
    });
    let d = d?;
    let pictures = match early {
        None => Pictures::None,
        Some(surfaces) => Pictures::Draw(Some(Box::new(surfaces?))),
    };
    let mut r = render_design(&name, &mesh, &spec, &d, &args.picture, cones.as_ref(), pictures)?;
    if args.hatch {
        let on = d.refinement.as_ref().map_or(&mesh, |r| r.mesh());
        let line = crate::hatch_cmd::hatch_files(on, &d.field, &args.hatch_style, &args.picture, None, &mut r.outputs)?;
        if !quiet {
            eprintln!("design: hatched: {line}");
        }
    }
    r.outputs.replace(&args.out, &outputs::DESIGN_FOLDER)?;
    if args.json {
        print!("{}", r.report_json);
    }
    summary("design", &d, &r, &args.out, quiet);
    Ok(exit_code(r.status))
}

/// `count` and the noun in the right number.
fn plural(count: usize, one: &str, many: &str) -> String {
    format!("{count} {}", if count == 1 { one } else { many })
}

/// The exit code of a design: 0 exact, 3 prescribed sums honoured with reported clusters
/// (spread or forced), 1 any other topology.
pub(crate) fn exit_code(status: DesignStatus) -> ExitCode {
    match status {
        DesignStatus::Exact => ExitCode::SUCCESS,
        DesignStatus::Spread | DesignStatus::Forced => ExitCode::from(3),
        DesignStatus::NotExact => ExitCode::from(1),
    }
}
