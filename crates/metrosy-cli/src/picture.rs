//! The pictures of a field: shaded mesh, streamlines, singularities as discs (red positive, blue
//! negative, sized by |k|), short per-face crosses on small meshes, basis loops through edge
//! midpoints.

use crate::CliError;
use metrosy::holonomy::DualLoop;
use metrosy::mesh::nalgebra::{Point3, Vector3};
use metrosy::mesh::{SurfaceMesh, VertexId};
use metrosy::rosy::RosyField;
use metrosy::rosy::streamlines::{Streamline, StreamlineOptions, trace_streamlines};
use metrosy_render::{
    Image, Marker, Polyline, RenderOptions, Rgba, Scene, SurfaceImage, SvgSurface, View, Views, render, render_svg,
};

/// Meshes with fewer faces than this also get a small cross per face.
const CROSS_FACE_LIMIT: usize = 3000;

/// Picture settings shared by the commands that draw.
#[derive(clap::Args, Clone, Debug)]
pub(crate) struct PictureArgs {
    /// Picture size in pixels, WIDTHxHEIGHT, each side from 16 to 4096 (closed meshes are drawn
    /// from the front and back).
    #[arg(long, value_name = "WxH", default_value = "1600x800", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Streamline spacing as a fraction of the bounding box diagonal.
    #[arg(long, default_value_t = 0.02)]
    pub spacing: f64,
    /// Also draw the basis loops (the loops whose turning numbers were designed).
    #[arg(long)]
    pub loops: bool,
    /// Look straight at this vertex (front view along its normal, back view opposite, y up)
    /// instead of the automatic principal-axis views.
    #[arg(long, value_name = "VERTEX")]
    pub look_at: Option<u32>,
    /// Look along this direction X,Y,Z (front view; the back view looks the other way), y up.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_direction, allow_hyphen_values = true, conflicts_with = "look_at")]
    pub view: Option<[f64; 3]>,
}

impl Default for PictureArgs {
    fn default() -> Self {
        Self { size: (1600, 800), spacing: 0.02, loops: false, look_at: None, view: None }
    }
}

pub(crate) fn parse_direction(s: &str) -> Result<[f64; 3], String> {
    let bad = || format!("'{s}' is not a direction like 0,0,-1");
    let v: Vec<f64> = s.split(',').map(|x| x.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad())?;
    match v[..] {
        [x, y, z] if [x, y, z].iter().all(|c| c.is_finite()) && (x != 0.0 || y != 0.0 || z != 0.0) => Ok([x, y, z]),
        _ => Err(bad()),
    }
}

/// Smallest picture side: below it the views leave no room to draw.
const MIN_SIDE: u32 = 16;
/// Largest picture side: the supersampled frame of a larger one takes gigabytes.
const MAX_SIDE: u32 = 4096;

pub(crate) fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("'{s}' is not a size WIDTHxHEIGHT like 1600x800 (each side {MIN_SIDE} to {MAX_SIDE} pixels)");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (u32, u32) = (w.trim().parse().map_err(|_| bad())?, h.trim().parse().map_err(|_| bad())?);
    if !(MIN_SIDE..=MAX_SIDE).contains(&w) || !(MIN_SIDE..=MAX_SIDE).contains(&h) {
        return Err(format!("{w}x{h}: each side must be {MIN_SIDE} to {MAX_SIDE} pixels"));
    }
    Ok((w, h))
}

/// Colour of a singularity of index `k/N`: red positive, blue negative.
pub(crate) fn singularity_color(k: i32) -> Rgba {
    if k > 0 { Rgba::rgb(215, 38, 38) } else { Rgba::rgb(35, 85, 215) }
}

/// Disc radius in pixels: grows with |k| (relative to one quarter turn), bounded.
fn singularity_radius(k: i32, n: u32) -> f32 {
    let index = (k.unsigned_abs() as f32) / n.max(1) as f32;
    (5.0 + 4.0 * (4.0 * index).sqrt()).min(18.0)
}

/// Streamline colours per direction family (dark, so they read on the light surface).
const FAMILY_COLORS: [Rgba; 3] = [Rgba::rgb(25, 25, 30), Rgba::rgb(150, 70, 10), Rgba::rgb(20, 110, 60)];
const LOOP_COLORS: [Rgba; 6] = [
    Rgba::rgb(230, 120, 0),
    Rgba::rgb(0, 150, 110),
    Rgba::rgb(160, 40, 170),
    Rgba::rgb(200, 170, 0),
    Rgba::rgb(0, 140, 200),
    Rgba::rgb(200, 60, 100),
];

/// A field and what to draw with it.
pub(crate) struct FieldLayer<'a> {
    pub field: &'a RosyField,
    /// Singularities as measured: `(vertex, k)`.
    pub singularities: Vec<(VertexId, i32)>,
    /// Loops to draw if asked for.
    pub loops: Vec<&'a DualLoop>,
}

/// The scene and the streamlines it draws.
pub(crate) fn scene<'a>(
    mesh: &'a SurfaceMesh,
    layer: Option<&FieldLayer<'_>>,
    args: &PictureArgs,
) -> Result<(Scene<'a>, Vec<Streamline>), CliError> {
    let mut scene = Scene::new(mesh);
    let Some(layer) = layer else {
        return Ok((scene, Vec::new()));
    };
    let n = layer.field.n();
    if mesh.num_faces() < CROSS_FACE_LIMIT {
        for line in crosses(mesh, layer.field)? {
            scene = scene.with_polyline(line);
        }
    }
    let singular: Vec<VertexId> = layer.singularities.iter().map(|s| s.0).collect();
    let streamlines =
        trace_streamlines(mesh, layer.field, &singular, &StreamlineOptions::default().with_spacing(args.spacing))
            .map_err(|e| CliError::input(format!("cannot trace streamlines: {e}")))?;
    for s in &streamlines {
        // Families f and f + N/2 run along the same lines when N is even.
        let distinct = if n % 2 == 0 { (n / 2).max(1) } else { n };
        let color = FAMILY_COLORS[(s.family % distinct) as usize % FAMILY_COLORS.len()];
        scene = scene.with_polyline(Polyline { points: s.points.clone(), color, width: 1.6, closed: false });
    }
    if args.loops {
        for (i, l) in layer.loops.iter().enumerate() {
            let points = l
                .halfedges()
                .iter()
                .map(|&h| {
                    let [a, b] = mesh.edge_vertices(mesh.edge(h));
                    Point3::from((mesh.position(a).coords + mesh.position(b).coords) * 0.5)
                })
                .collect();
            scene = scene.with_polyline(Polyline {
                points,
                color: LOOP_COLORS[i % LOOP_COLORS.len()],
                width: 4.0,
                closed: true,
            });
        }
    }
    for &(v, k) in &layer.singularities {
        scene = scene.with_marker(Marker {
            position: *mesh.position(v),
            color: singularity_color(k),
            radius: singularity_radius(k, n),
        });
    }
    Ok((scene, streamlines))
}

/// Short segments from each face's centroid along its N directions.
fn crosses(mesh: &SurfaceMesh, field: &RosyField) -> Result<Vec<Polyline>, CliError> {
    let vectors = field.vectors(mesh).map_err(|e| CliError::input(format!("cannot draw the field: {e}")))?;
    let n = field.n() as usize;
    let lengths = mesh.edge_lengths();
    let mean = lengths.as_slice().iter().sum::<f64>() / lengths.len().max(1) as f64;
    let reach = 0.3 * mean;
    let color = Rgba::rgb(110, 115, 130);
    let mut out = Vec::with_capacity(mesh.num_faces() * n);
    for f in mesh.faces() {
        let c = mesh.face_vertices(f).iter().map(|&v| mesh.position(v).coords).sum::<Vector3<f64>>() / 3.0;
        for d in &vectors[f.index() * n..(f.index() + 1) * n] {
            let norm = d.norm();
            if norm > 0.0 {
                let tip = c + d * (reach / norm);
                out.push(Polyline {
                    points: vec![Point3::from(c), Point3::from(tip)],
                    color,
                    width: 0.8,
                    closed: false,
                });
            }
        }
    }
    Ok(out)
}

/// Render options for a picture of this size and these views.
pub(crate) fn options(mesh: &SurfaceMesh, args: &PictureArgs) -> Result<RenderOptions, CliError> {
    let options = RenderOptions::default().with_size(args.size.0, args.size.1);
    let up = Vector3::y();
    if let Some(d) = args.view {
        let forward = Vector3::from(d);
        return Ok(options.with_views(Views::Custom(vec![View::new(forward, up), View::new(-forward, up)])));
    }
    let Some(v) = args.look_at else {
        return Ok(options);
    };
    if v as usize >= mesh.num_vertices() {
        return Err(CliError::input(format!("--look-at {v}: the mesh has {} vertices (0-based)", mesh.num_vertices())));
    }
    let normal: Vector3<f64> = mesh.vertex_faces(VertexId(v)).map(|f| mesh.face_area_vector(f)).sum();
    // Inward-oriented closed meshes (negative signed volume) have inward normals.
    let volume: f64 = mesh
        .faces()
        .map(|f| {
            let [a, b, c] = mesh.face_vertices(f).map(|v| mesh.position(v).coords);
            a.dot(&b.cross(&c))
        })
        .sum();
    let outward = if volume < 0.0 { -normal } else { normal };
    let forward = -outward.try_normalize(0.0).unwrap_or_else(Vector3::z);
    Ok(options.with_views(Views::Custom(vec![View::new(forward, up), View::new(-forward, up)])))
}

/// The PNG bytes of a scene.
pub(crate) fn png(scene: &Scene<'_>, args: &PictureArgs) -> Result<(Image, Vec<u8>), CliError> {
    let image =
        render(scene, &options(scene.mesh, args)?).map_err(|e| CliError::input(format!("cannot render: {e}")))?;
    let bytes = image.to_png().map_err(|e| CliError::input(format!("cannot encode the picture: {e}")))?;
    Ok((image, bytes))
}

/// The SVG text of a scene.
pub(crate) fn svg(scene: &Scene<'_>, args: &PictureArgs) -> Result<String, CliError> {
    render_svg(scene, &options(scene.mesh, args)?).map_err(|e| CliError::input(format!("cannot render: {e}")))
}

/// The shaded surface of a mesh's PNG and SVG pictures, rasterized before there is a field to
/// draw over it (`metrosy design` makes them while the field is designed).
#[derive(Debug)]
pub(crate) struct Surfaces<'a> {
    png: SurfaceImage<'a>,
    svg: SvgSurface<'a>,
}

impl<'a> Surfaces<'a> {
    /// Both surfaces of `mesh` with these picture settings.
    pub(crate) fn new(mesh: &'a SurfaceMesh, args: &PictureArgs) -> Result<Self, CliError> {
        let options = options(mesh, args)?;
        let fail = |e: metrosy_render::RenderError| CliError::input(format!("cannot render: {e}"));
        Ok(Self {
            png: SurfaceImage::new(mesh, &options).map_err(fail)?,
            svg: SvgSurface::new(mesh, &options).map_err(fail)?,
        })
    }
    /// The mesh they show.
    pub(crate) fn mesh(&self) -> &'a SurfaceMesh {
        self.png.mesh()
    }
    /// The PNG picture of a scene over the surface, and its bytes.
    pub(crate) fn png(&self, scene: &Scene<'_>) -> Result<(Image, Vec<u8>), CliError> {
        let image = self.png.render(scene).map_err(|e| CliError::input(format!("cannot render: {e}")))?;
        let bytes = image.to_png().map_err(|e| CliError::input(format!("cannot encode the picture: {e}")))?;
        Ok((image, bytes))
    }
    /// The SVG text of a scene over the surface.
    pub(crate) fn svg(&self, scene: &Scene<'_>) -> Result<String, CliError> {
        self.svg.render(scene).map_err(|e| CliError::input(format!("cannot render: {e}")))
    }
}

/// Images stacked top to bottom on white.
pub(crate) fn stack(images: &[Image]) -> Image {
    let width = images.iter().map(|i| i.width).max().unwrap_or(16);
    let height: u32 = images.iter().map(|i| i.height).sum();
    let mut rgba = vec![255u8; (width * height * 4) as usize];
    let mut top = 0u32;
    for img in images {
        for y in 0..img.height {
            let src = &img.rgba[(y * img.width * 4) as usize..((y + 1) * img.width * 4) as usize];
            let start = (((top + y) * width) * 4) as usize;
            rgba[start..start + src.len()].copy_from_slice(src);
        }
        top += img.height;
    }
    Image { width, height, rgba }
}

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy::mesh::shapes;

    #[test]
    fn sizes_and_directions_parse_or_explain() {
        assert_eq!(parse_size("800x400"), Ok((800, 400)));
        assert!(parse_size("800").is_err() && parse_size("ax4").is_err());
        assert!(parse_size("8192x8192").is_err() && parse_size("8x100").is_err());
        assert_eq!(parse_direction("0,0,-1"), Ok([0.0, 0.0, -1.0]));
        assert!(parse_direction("0,0,0").is_err() && parse_direction("1,2").is_err());
    }

    #[test]
    fn the_help_gives_the_size_range_and_default() {
        use clap::{CommandFactory, Parser};
        #[derive(Parser)]
        struct Probe {
            #[command(flatten)]
            picture: PictureArgs,
        }
        let help = Probe::command().render_help().to_string();
        let range = format!("each side from {MIN_SIDE} to {MAX_SIDE}");
        assert!(help.contains(&range) && help.contains("[default: 1600x800]"), "{help}");
        assert_eq!(parse_size(&format!("{MIN_SIDE}x{MAX_SIDE}")), Ok((MIN_SIDE, MAX_SIDE)));
        let e = parse_size(&format!("{}x100", MIN_SIDE - 1)).unwrap_err();
        assert!(e.contains(&format!("{MIN_SIDE} to {MAX_SIDE}")), "{e}");
    }

    #[test]
    fn stacked_images_keep_their_pixels() {
        let a = Image { width: 2, height: 1, rgba: vec![1; 8] };
        let b = Image { width: 3, height: 2, rgba: vec![2; 24] };
        let s = stack(&[a, b]);
        assert_eq!((s.width, s.height), (3, 3));
        assert_eq!(s.pixel(0, 0), [1; 4]);
        assert_eq!(s.pixel(2, 0), [255; 4]);
        assert_eq!(s.pixel(2, 2), [2; 4]);
    }

    #[test]
    fn look_at_checks_the_vertex_and_faces_it() {
        let mesh = shapes::icosphere(2);
        let args = PictureArgs { look_at: Some(u32::MAX), ..PictureArgs::default() };
        assert!(options(&mesh, &args).is_err());
        let v = VertexId(5);
        let args = PictureArgs { look_at: Some(v.0), ..PictureArgs::default() };
        let Views::Custom(views) = options(&mesh, &args).ok().unwrap().views else { panic!("custom views") };
        // On the outward unit sphere the front view looks at the vertex: along −p.
        let p = mesh.position(v).coords.normalize();
        assert!((views[0].forward + p).norm() < 0.05, "{:?} vs {p:?}", views[0].forward);
    }
}
