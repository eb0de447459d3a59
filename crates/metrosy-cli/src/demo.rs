//! `metrosy demo`: the embedded default designs on the built-in genus-2 surface: eight
//! singularities of index −1/4, well spread, and a single singularity carrying all of χ.

use crate::design_cmd::{Pictures, render_design, run_design, summary};
use crate::picture::{self, PictureArgs};
use crate::{CliError, builtin, sampling};
use metrosy::mesh::{SurfaceMesh, VertexId};
use metrosy::rosy::{Design, DesignOptions, RosySpec};
use std::path::PathBuf;
use std::process::ExitCode;

/// The demo mesh, by its command-line name.
pub(crate) const MESH_NAME: &str = "builtin:genus2";

/// Arguments of `metrosy demo`.
#[derive(clap::Args)]
pub(crate) struct DemoArgs {
    /// Output folder (created): eight/, single/ (each as `metrosy design` writes, and replaced
    /// as it replaces an earlier design) and demo.png; anything else in it is left alone.
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    picture: PictureArgs,
}

/// The demo mesh.
pub(crate) fn mesh() -> SurfaceMesh {
    builtin::mesh("genus2").unwrap_or_else(|| metrosy::mesh::shapes::genus_surface(2, 3))
}

/// Σ k = N χ on the mesh (closed), for N = 4.
fn total_k(mesh: &SurfaceMesh, n: u32) -> i32 {
    (mesh.euler_characteristic() * i64::from(n)) as i32
}

/// Eight singularities of index −1/4 at farthest-point samples (Σ k = 4χ = −8 on genus 2).
pub(crate) fn eight_spec(mesh: &SurfaceMesh) -> RosySpec {
    let n = 4;
    let count = total_k(mesh, n).unsigned_abs() as usize;
    let k = total_k(mesh, n).signum();
    // The demo mesh is built in, with hundreds of interior vertices: eight always exist.
    let sings = sampling::farthest_points(mesh, count).expect("the built-in demo mesh has eight interior vertices");
    RosySpec::new(n, sings.into_iter().map(|v| (v, k)).collect())
}

/// The vertex of the single singularity: the one of largest valence (it can carry the most
/// turning without spreading), the lowest-numbered among equals.
fn single_vertex(mesh: &SurfaceMesh) -> Option<VertexId> {
    mesh.vertices()
        .filter(|&v| mesh.is_interior_vertex(v))
        .max_by(|a, b| mesh.valence(*a).cmp(&mesh.valence(*b)).then(b.0.cmp(&a.0)))
}

/// One singularity carrying the whole index sum χ — the paper's Fig. 2 — as a cross field
/// (N = 4, k = 4χ) first, then as a vector field (N = 1, k = χ).
pub(crate) fn single_specs(mesh: &SurfaceMesh) -> Vec<RosySpec> {
    let Some(v) = single_vertex(mesh) else {
        return Vec::new();
    };
    [4, 1].into_iter().map(|n| RosySpec::new(n, vec![(v, total_k(mesh, n))])).collect()
}

/// The first of `specs` that designs exactly; else the last that designed, with the reasons
/// the others failed.
fn first_exact(
    mesh: &SurfaceMesh,
    specs: Vec<RosySpec>,
    quiet: bool,
) -> Result<(RosySpec, Design, Vec<String>), CliError> {
    let mut notes = Vec::new();
    let mut best = None;
    let mut last_error = None;
    for spec in specs {
        // One vertex cannot show the whole χ in 3D: the design refines around it (--refine).
        match run_design(mesh, &spec, &DesignOptions::default().with_refine(true), quiet) {
            Ok(d) if d.is_exact() => return Ok((spec, d, notes)),
            Ok(d) => {
                notes.push(format!(
                    "N = {}, k = {}: not exact ({})",
                    spec.n,
                    spec.singularities[0].1,
                    d.problems().join("; ")
                ));
                best = Some((spec, d));
            }
            Err(e) => {
                notes.push(format!(
                    "N = {}, k = {}: {}",
                    spec.n,
                    spec.singularities.first().map_or(0, |s| s.1),
                    e.message()
                ));
                last_error = Some(e);
            }
        }
    }
    match (best, last_error) {
        (Some((spec, d)), _) => Ok((spec, d, notes)),
        (None, Some(e)) => Err(e),
        (None, None) => Err(CliError::input("the demo mesh has no interior vertex")),
    }
}

pub(crate) fn run(args: &DemoArgs, quiet: bool) -> Result<ExitCode, CliError> {
    let mesh = mesh();
    let mut images = Vec::new();
    let mut all_exact = true;
    let mut rendered = Vec::new();
    for label in ["eight", "single"] {
        crate::outputs::DESIGN_FOLDER.check(&args.out.join(label))?;
    }
    let eight = eight_spec(&mesh);
    let eight_design = run_design(&mesh, &eight, &DesignOptions::default(), quiet)?;
    let (single, single_design, notes) = first_exact(&mesh, single_specs(&mesh), quiet)?;
    if !quiet {
        for note in &notes {
            eprintln!("demo single: {note}; trying the next single-singularity spec");
        }
    }
    for (label, spec, d) in [("eight", eight, eight_design), ("single", single, single_design)] {
        let r = render_design(MESH_NAME, &mesh, &spec, &d, &args.picture, None, Pictures::Draw(None))?;
        all_exact &= r.status == metrosy::rosy::DesignStatus::Exact;
        images.extend(r.image.clone());
        rendered.push((label, d, r));
    }
    // Written only once both designs are done.
    for (label, d, r) in &rendered {
        let dir = args.out.join(label);
        r.outputs.replace(&dir, &crate::outputs::DESIGN_FOLDER)?;
        summary(&format!("demo {label}"), d, r, &dir, quiet);
    }
    let overview = picture::stack(&images);
    let png = overview.to_png().map_err(|e| CliError::input(format!("cannot encode the picture: {e}")))?;
    crate::outputs::write_atomic(&args.out.join("demo.png"), &png)?;
    if !quiet {
        eprintln!("demo: overview in {}", args.out.join("demo.png").display());
    }
    Ok(if all_exact { ExitCode::SUCCESS } else { ExitCode::from(1) })
}
