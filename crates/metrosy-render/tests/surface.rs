//! The banded, parallel surface renderer: the picture does not depend on the bands or on the
//! number of threads, and a surface image refuses a scene of another mesh.

use metrosy_mesh::{SurfaceMesh, VertexId, shapes};
use metrosy_render::{
    BAND_ROWS, Image, Marker, Polyline, RenderError, RenderOptions, Rgba, Scene, SurfaceImage, View, Views, render,
    render_svg,
};
use nalgebra::{Point3, Vector3};

/// A flat square in the plane z = 0, two triangles, centred at the origin.
fn square() -> SurfaceMesh {
    let p = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]];
    SurfaceMesh::new(p.iter().map(|&[x, y, z]| Point3::new(x, y, z)).collect(), vec![[0, 1, 2], [0, 2, 3]]).unwrap()
}

fn scene_on(mesh: &SurfaceMesh) -> Scene<'_> {
    let ring: Vec<Point3<f64>> = (0..64)
        .map(|k| {
            let t = f64::from(k) / 64.0 * std::f64::consts::TAU;
            Point3::new(3.0 * t.cos(), 3.0 * t.sin(), 1.05)
        })
        .collect();
    Scene::new(mesh)
        .with_polyline(Polyline { points: ring, color: Rgba::rgb(200, 30, 30), width: 2.0, closed: true })
        .with_marker(Marker { position: *mesh.position(VertexId(0)), color: Rgba::rgb(30, 30, 200), radius: 9.0 })
}

#[test]
fn a_disc_across_band_boundaries_is_mirror_symmetric() {
    // Square views: the square fills each viewport, its centre at output row 40.0 exactly, a
    // pixel boundary; a disc of radius 20 there spans rows 20 … 60, three bands of 16 rows.
    assert_eq!(BAND_ROWS, 16, "the rows below assume bands of 16 output rows");
    let mesh = square();
    let centre = Point3::new(0.0, 0.0, 0.0);
    let scene = Scene::new(&mesh).with_marker(Marker { position: centre, color: Rgba::rgb(220, 40, 40), radius: 20.0 });
    let front = View::new(Vector3::new(0.0, 0.0, -1.0), Vector3::y());
    let back = View::new(Vector3::new(0.0, 0.0, 1.0), Vector3::y());
    let options = RenderOptions::default().with_size(160, 80).with_views(Views::Custom(vec![front, back]));
    let image = render(&scene, &options).unwrap();
    let bare = render(&Scene::new(&mesh), &options).unwrap();
    let mut differs = 0;
    for x in 0..80 {
        for d in 0..30 {
            let (above, below) = (image.pixel(x, 39 - d), image.pixel(x, 40 + d));
            assert_eq!(above, below, "pixel column {x}, {d} rows from the centre");
            differs += usize::from(image.pixel(x, 40 + d) != bare.pixel(x, 40 + d));
        }
    }
    // The disc covers about π·20²/2 ≈ 628 pixels of the lower half of the first view.
    assert!(differs > 500, "the disc changed only {differs} pixels");
}

fn render_with_threads(threads: usize, scene: &Scene<'_>, options: &RenderOptions) -> (Image, String) {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| (render(scene, options).unwrap(), render_svg(scene, options).unwrap()))
}

#[test]
fn the_picture_does_not_depend_on_the_number_of_threads() {
    let mesh = shapes::torus(3.0, 1.0, 48, 24);
    let scene = scene_on(&mesh);
    let options = RenderOptions::default().with_size(400, 200);
    let one = render_with_threads(1, &scene, &options);
    for threads in [2, 3, 7] {
        assert!(one == render_with_threads(threads, &scene, &options), "{threads} threads");
    }
}

#[test]
fn one_surface_serves_many_scenes() {
    let mesh = shapes::torus(3.0, 1.0, 48, 24);
    let options = RenderOptions::default().with_size(400, 200);
    let surface = SurfaceImage::new(&mesh, &options).unwrap();
    let scene = scene_on(&mesh);
    assert_eq!(surface.render(&scene).unwrap(), render(&scene, &options).unwrap());
    assert_eq!(surface.render(&Scene::new(&mesh)).unwrap(), render(&Scene::new(&mesh), &options).unwrap());
    assert_ne!(surface.render(&scene).unwrap(), surface.render(&Scene::new(&mesh)).unwrap());
}

#[test]
fn a_scene_of_another_mesh_is_refused() {
    let (a, b) = (shapes::icosphere(1), shapes::icosphere(1));
    let surface = SurfaceImage::new(&a, &RenderOptions::default().with_size(64, 32)).unwrap();
    assert_eq!(surface.render(&Scene::new(&b)), Err(RenderError::OtherMesh));
}

/// Lines behind a closed surface leave the picture as it is — whether the renderer skips them
/// whole (every block they touch lies in front) or tests them pixel by pixel — and lines in
/// front of it change it: one ring on each side of a sphere, seen from one side.
#[test]
fn lines_behind_a_closed_surface_draw_nothing() {
    let mesh = shapes::icosphere(3);
    let ring = |z: f64| -> Vec<Point3<f64>> {
        (0..200)
            .map(|k| {
                let t = f64::from(k) / 200.0 * std::f64::consts::TAU;
                let r = (1.0 - z * z).max(0.0).sqrt() * 1.01;
                Point3::new(r * t.cos(), r * t.sin(), z * 1.01)
            })
            .collect()
    };
    let line = |z| Polyline { points: ring(z), color: Rgba::rgb(200, 30, 30), width: 2.0, closed: true };
    let front = View::new(Vector3::new(0.0, 0.0, -1.0), Vector3::y());
    let options = RenderOptions::default().with_size(200, 200).with_views(Views::Custom(vec![front]));
    let surface = SurfaceImage::new(&mesh, &options).unwrap();
    let bare = surface.render(&Scene::new(&mesh)).unwrap();
    // The view looks along −z: the ring at z = −0.5 is behind the sphere, the one at 0.5 in front.
    let behind = surface.render(&Scene::new(&mesh).with_polyline(line(-0.5))).unwrap();
    let in_front = surface.render(&Scene::new(&mesh).with_polyline(line(0.5))).unwrap();
    assert_eq!(behind, bare);
    assert_ne!(in_front, bare);
}
