//! `metrosy remesh MESH --polyhedron P.json`: the mixed triangle–quad remesh of a user polyhedron
//! (the paper's obelisk, Fig. 1 c–d), with the mixed field, a report and two pictures.

use crate::{CliError, input, outputs::Outputs};
use metrosy::mesh::SurfaceMesh;
use metrosy::mesh::nalgebra::{Point2, Point3, Rotation3, Unit, Vector3};
use metrosy::remesh::polyhedron::field::{FaceField, field_text, input_field, output_field};
use metrosy::remesh::polyhedron::net::net;
use metrosy::remesh::polyhedron::straighten::patch_corner_angles;
use metrosy::remesh::polyhedron::{MixedOptions, MixedRemesh, Polyhedron, PolyhedronError, mixed_remesh};
use metrosy::remesh::{Lattice, Size, measure, output};
use metrosy_render::{Marker, Polyline, RenderOptions, Rgba, Scene, render};
use serde_json::json;
use std::collections::HashSet;
use std::path::Path;
use std::process::ExitCode;

fn failure(e: PolyhedronError) -> CliError {
    let code = match e {
        PolyhedronError::Json(_)
        | PolyhedronError::Empty
        | PolyhedronError::Sides { .. }
        | PolyhedronError::VertexOutOfRange { .. }
        | PolyhedronError::UnreferencedVertex { .. }
        | PolyhedronError::RepeatedVertex { .. }
        | PolyhedronError::DirectedEdgeTwice { .. }
        | PolyhedronError::OpenEdge { .. }
        | PolyhedronError::Pinched { .. }
        | PolyhedronError::Clockwise { .. }
        | PolyhedronError::Genus { .. }
        | PolyhedronError::Mesh { .. }
        | PolyhedronError::Size { .. } => 2,
        _ => 1,
    };
    CliError { message: format!("remesh --polyhedron: {e}"), code }
}

/// Runs the polyhedron remesh of `mesh_arg` by the spec at `spec`.
pub(crate) fn run(
    mesh_arg: &str,
    spec: &Path,
    size: Size,
    straighten: bool,
    out_dir: &Path,
    quiet: bool,
) -> Result<ExitCode, CliError> {
    let (_, mesh) = input::load_mesh(mesh_arg)?;
    let text = std::fs::read_to_string(spec)
        .map_err(|e| CliError::input(format!("cannot read the polyhedron {}: {e}", spec.display())))?;
    let poly = Polyhedron::from_json(&text, &mesh).map_err(failure)?;
    let r = mixed_remesh(&mesh, &poly, &MixedOptions::default().with_size(size).with_straighten(straighten))
        .map_err(failure)?;
    let on_output: Vec<Option<FaceField>> = output_field(&r).into_iter().map(Some).collect();
    let on_input = input_field(&mesh, &r);
    let mut out = Outputs::default();
    out.add("remesh.obj", output::remesh_obj(&r.tessellation.mesh));
    out.add("field_remesh.txt", field_text("remesh's faces (remesh.obj)", &on_output));
    out.add("field_input.txt", field_text("input mesh's faces", &on_input));
    let report = report(&mesh, &r);
    out.add("report.json", serde_json::to_string_pretty(&report)?);
    out.add("remesh.png", remesh_picture(&mesh, &r, &on_output)?);
    out.add("field.png", field_picture(&mesh, &r, &on_input)?);
    out.add("net.png", net_picture(&r)?);
    out.commit(out_dir)?;
    if !quiet {
        let (q, t) = face_kinds(&r);
        outln!(
            "polyhedron: {} cones, {} edges in {} classes (steps {:?}), {} faces",
            poly.cones.len(),
            poly.edges.len(),
            r.classes.steps.len(),
            r.classes.steps,
            poly.faces.len()
        );
        outln!("remesh: {q} quads, {t} triangles, {} vertices (H = {:.4})", r.tessellation.mesh.positions.len(), r.h);
        outln!("wrote {}", out_dir.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn face_kinds(r: &MixedRemesh) -> (usize, usize) {
    let q = r.tessellation.mesh.faces.iter().filter(|f| f.len() == 4).count();
    (q, r.tessellation.mesh.faces.len() - q)
}

/// Mean and largest |θ − 90°| over the quads' corners and |θ − 60°| over the triangles'.
fn angle_errors(r: &MixedRemesh) -> serde_json::Value {
    let m = &r.tessellation.mesh;
    let mut e = [(0.0f64, 0.0f64, 0usize); 2];
    let mut all: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    for f in &m.faces {
        let (slot, target) = if f.len() == 4 { (0, 90.0) } else { (1, 60.0) };
        for k in 0..f.len() {
            let p = m.positions[f[k] as usize];
            let a = m.positions[f[(k + f.len() - 1) % f.len()] as usize] - p;
            let b = m.positions[f[(k + 1) % f.len()] as usize] - p;
            let d = (a.angle(&b).to_degrees() - target).abs();
            if d.is_finite() {
                all[slot].push(d);
                e[slot].0 += d;
                e[slot].1 = e[slot].1.max(d);
                e[slot].2 += 1;
            }
        }
    }
    let p95 = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.get(((v.len() as f64 * 0.95).ceil() as usize).saturating_sub(1)).copied().unwrap_or(0.0)
    };
    let (p0, p1) = (p95(&mut all[0]), p95(&mut all[1]));
    let one = |x: (f64, f64, usize), p: f64| json!({"mean_deg": x.0 / x.2.max(1) as f64, "p95_deg": p, "max_deg": x.1, "corners": x.2});
    json!({"quads_vs_90": one(e[0], p0), "triangles_vs_60": one(e[1], p1)})
}

/// P's corner angles in the flat metric (of the patches the maps start from) against P's own
/// (π/2, π/3), and what the straightening did.
fn patch_corners(r: &MixedRemesh) -> serde_json::Value {
    let angles = patch_corner_angles(&r.refinement.mesh, &r.flat, &r.polyhedron, &r.paths);
    let mut errors = Vec::new();
    let rows: Vec<_> = angles
        .iter()
        .enumerate()
        .map(|(f, a)| {
            let target = if a.len() == 4 { 90.0 } else { 60.0 };
            let deg: Vec<Option<f64>> = a.iter().map(|x| x.map(f64::to_degrees)).collect();
            errors.extend(deg.iter().flatten().map(|d| (d - target).abs()));
            json!({"face": f, "corners_deg": deg})
        })
        .collect();
    let mean = errors.iter().sum::<f64>() / errors.len().max(1) as f64;
    let straight = r.straightening.as_ref().map(|s| {
        let kept: Vec<_> =
            s.kept.iter().map(|(e, v, why)| json!({"edge": e, "vertex": v, "why": why.to_string()})).collect();
        json!({"rounds": s.rounds, "splits": s.splits, "min_side_angle": s.min_side_angle,
               "length_before": s.length_before, "length_after": s.length_after, "kept_edge_paths": kept})
    });
    json!({"mean_error_deg": mean, "faces": rows, "straightening": straight})
}

fn report(mesh: &SurfaceMesh, r: &MixedRemesh) -> serde_json::Value {
    let p = &r.polyhedron;
    let cones: Vec<_> = p
        .cones
        .iter()
        .map(|c| {
            json!({"vertex": c.vertex, "quads": c.quads, "triangles": c.triangles,
                   "curvature": c.curvature, "curvature_over_pi": c.curvature / std::f64::consts::PI,
                   "twelfths_of_2pi": c.twelfths})
        })
        .collect();
    let edges: Vec<_> = p
        .edges
        .iter()
        .enumerate()
        .map(|(e, pe)| {
            json!({"a": pe.a, "b": pe.b, "class": r.classes.class_of[e], "steps": r.classes.steps_of(e),
                   "length": r.lengths[e], "metric_length": r.metric_lengths[e],
                   "path_vertices": r.paths[e].len()})
        })
        .collect();
    let classes: Vec<_> = r
        .classes
        .steps
        .iter()
        .zip(&r.classes.mean_length)
        .enumerate()
        .map(|(c, (&n, &l))| {
            let members: Vec<usize> = (0..p.edges.len()).filter(|&e| r.classes.class_of[e] == c).collect();
            json!({"class": c, "steps": n, "mean_length": l, "edges": members})
        })
        .collect();
    let m = measure::measure(mesh, &r.tessellation.mesh, Lattice::Square, r.h, 2000);
    let (q, t) = face_kinds(r);
    json!({
        "polyhedron": {"faces": p.faces.len(), "edges": p.edges.len(), "cones": p.cones.len(),
                       "euler_characteristic": p.euler_characteristic},
        "cones": cones,
        "gauss_bonnet": {"sum_curvature": p.cones.iter().map(|c| c.curvature).sum::<f64>(),
                         "two_pi_chi": 2.0 * std::f64::consts::PI * p.euler_characteristic as f64},
        "edges": edges,
        "classes": classes,
        "target_edge_length": r.h,
        "metric_residual": r.metric_residual,
        "mesh_refinements": r.refinements,
        "chords_split": r.chords_split,
        "blocked_path_rounds": r.blocked_rounds,
        "flat_corners": patch_corners(r),
        "output": {"quads": q, "triangles": t, "vertices": m.vertices, "edges": m.edges,
                   "euler_characteristic": m.euler_characteristic, "valences": m.valences,
                   "non_manifold_edges": m.non_manifold_edges, "misoriented_edges": m.misoriented_edges,
                   "angle_error": angle_errors(r),
                   "hausdorff_fraction_of_diagonal": m.hausdorff()},
    })
}

/// The output's fan triangulation as a mesh to shade (the input when it is not a valid mesh).
fn own_surface(r: &MixedRemesh) -> Option<SurfaceMesh> {
    let m = &r.tessellation.mesh;
    let tris: Vec<[u32; 3]> =
        m.faces.iter().flat_map(|f| (1..f.len().saturating_sub(1)).map(move |i| [f[0], f[i], f[i + 1]])).collect();
    SurfaceMesh::new(m.positions.clone(), tris).ok()
}

/// The N directions of a face's field as line segments through `c` of half-length `s`.
fn glyph<'a>(scene: Scene<'a>, c: Point3<f64>, normal: Vector3<f64>, f: &FaceField, s: f64) -> Scene<'a> {
    let Some(axis) = Unit::try_new(normal, 1e-12) else { return scene };
    let d = f.direction - normal * (f.direction.dot(&normal) / normal.norm_squared());
    let color = if f.n == 4 { Rgba::rgb(30, 90, 200) } else { Rgba::rgb(220, 110, 20) };
    let mut scene = scene;
    // N/2 lines through the centre: a cross for N = 4, an asterisk for N = 6.
    for k in 0..f.n / 2 {
        let rot = Rotation3::from_axis_angle(&axis, std::f64::consts::TAU * k as f64 / f.n as f64);
        let dk = rot * d.normalize() * s;
        let lifted = normal.normalize() * s * 0.05;
        scene = scene.with_polyline(Polyline {
            points: vec![c - dk + lifted, c + dk + lifted],
            color,
            width: 1.6,
            closed: false,
        });
    }
    scene
}

fn cone_markers<'a>(mut scene: Scene<'a>, mesh: &SurfaceMesh, r: &MixedRemesh) -> Scene<'a> {
    for c in &r.polyhedron.cones {
        let color = if c.twelfths > 0 { Rgba::rgb(220, 40, 40) } else { Rgba::rgb(40, 80, 220) };
        scene = scene.with_marker(Marker {
            position: *mesh.position(metrosy::mesh::VertexId(c.vertex)),
            color,
            radius: 5.0,
        });
    }
    scene
}

/// The remesh shaded, its edges drawn, the cones marked.
fn remesh_picture(mesh: &SurfaceMesh, r: &MixedRemesh, field: &[Option<FaceField>]) -> Result<Vec<u8>, CliError> {
    let own = own_surface(r);
    let m = &r.tessellation.mesh;
    let mut scene = Scene::new(own.as_ref().unwrap_or(mesh));
    let mut seen = HashSet::new();
    for f in &m.faces {
        for i in 0..f.len() {
            let (a, b) = (f[i], f[(i + 1) % f.len()]);
            if seen.insert((a.min(b), a.max(b))) {
                let points = vec![m.positions[a as usize], m.positions[b as usize]];
                scene =
                    scene.with_polyline(Polyline { points, color: Rgba::rgb(30, 30, 40), width: 1.2, closed: false });
            }
        }
    }
    // Only with few faces: the glyphs would hide the edges otherwise.
    if m.faces.len() <= 1000 {
        for (f, ff) in m.faces.iter().zip(field) {
            let Some(ff) = ff else { continue };
            let ps: Vec<Point3<f64>> = f.iter().map(|&i| m.positions[i as usize]).collect();
            let c = Point3::from(ps.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / ps.len() as f64);
            let normal = (ps[1] - ps[0]).cross(&(ps[ps.len() - 1] - ps[0]));
            let s = 0.3 * (ps[1] - ps[0]).norm();
            scene = glyph(scene, c, normal, ff, s);
        }
    }
    scene = cone_markers(scene, mesh, r);
    png(&scene)
}

/// The input surface with P's edges (the paths) and the mixed field read from the patch maps.
fn field_picture(mesh: &SurfaceMesh, r: &MixedRemesh, field: &[Option<FaceField>]) -> Result<Vec<u8>, CliError> {
    let refined = &r.refinement.mesh;
    let mut scene = Scene::new(mesh);
    for p in &r.paths {
        let points = p.iter().map(|&v| *refined.position(v)).collect();
        scene = scene.with_polyline(Polyline { points, color: Rgba::rgb(200, 30, 30), width: 2.5, closed: false });
    }
    scene = mixed_glyphs(scene, mesh, field);
    scene = cone_markers(scene, mesh, r);
    png(&scene)
}

/// A mixed field's glyphs on `mesh` (one face's field per face, `None` where there is none):
/// crosses where N = 4, asterisks where N = 6, on about 700 faces at most (every k-th).
pub(crate) fn mixed_glyphs<'a>(mut scene: Scene<'a>, mesh: &SurfaceMesh, field: &[Option<FaceField>]) -> Scene<'a> {
    let step = mesh.num_faces().div_ceil(700).max(1);
    let area = mesh.faces().map(|f| face_area(mesh, f)).sum::<f64>() / mesh.num_faces().max(1) as f64;
    for (f, ff) in mesh.faces().zip(field).step_by(step) {
        let Some(ff) = ff else { continue };
        let vs = mesh.connectivity().face_vertices(f);
        let ps = vs.map(|v| *mesh.position(v));
        let c = Point3::from((ps[0].coords + ps[1].coords + ps[2].coords) / 3.0);
        let normal = (ps[1] - ps[0]).cross(&(ps[2] - ps[0]));
        scene = glyph(scene, c, normal, ff, 0.4 * (area * step as f64).sqrt());
    }
    scene
}

/// The patch maps unfolded into P's net: the input's triangles through the maps (grey), the
/// tessellation's lattice lines (blue on squares, orange on triangles), P's faces outlined.
fn net_picture(r: &MixedRemesh) -> Result<Vec<u8>, CliError> {
    let n = net(r);
    let lift = |p: &Point2<f64>| Point3::new(p.x, p.y, 0.0);
    let positions: Vec<Point3<f64>> = n.triangles.iter().flat_map(|t| t.iter().map(lift)).collect();
    let tris: Vec<[u32; 3]> = (0..n.triangles.len() as u32).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect();
    let flat = SurfaceMesh::new(positions, tris).map_err(|e| CliError::input(format!("cannot draw the net: {e}")))?;
    let mut scene = Scene::new(&flat);
    let lifted = |p: &Point2<f64>| Point3::new(p.x, p.y, 1e-3);
    for t in &n.triangles {
        let points = t.iter().map(lifted).collect();
        scene = scene.with_polyline(Polyline { points, color: Rgba::rgb(150, 150, 160), width: 0.6, closed: true });
    }
    for (seg, f) in &n.lattice {
        let color = if r.polyhedron.faces[*f].len() == 4 { Rgba::rgb(30, 90, 200) } else { Rgba::rgb(220, 110, 20) };
        scene = scene.with_polyline(Polyline {
            points: seg.iter().map(lifted).collect(),
            color,
            width: 1.3,
            closed: false,
        });
    }
    for o in &n.outlines {
        let points = o.iter().map(lifted).collect();
        scene = scene.with_polyline(Polyline { points, color: Rgba::rgb(200, 30, 30), width: 2.5, closed: true });
    }
    let image = render(&scene, &RenderOptions::default().with_size(1000, 1000))
        .map_err(|e| CliError::input(format!("cannot render: {e}")))?;
    image.to_png().map_err(|e| CliError::input(format!("cannot encode the picture: {e}")))
}

fn face_area(mesh: &SurfaceMesh, f: metrosy::mesh::FaceId) -> f64 {
    let ps = mesh.connectivity().face_vertices(f).map(|v| *mesh.position(v));
    0.5 * (ps[1] - ps[0]).cross(&(ps[2] - ps[0])).norm()
}

fn png(scene: &Scene<'_>) -> Result<Vec<u8>, CliError> {
    let image = render(scene, &RenderOptions::default().with_size(1600, 800))
        .map_err(|e| CliError::input(format!("cannot render: {e}")))?;
    image.to_png().map_err(|e| CliError::input(format!("cannot encode the picture: {e}")))
}
