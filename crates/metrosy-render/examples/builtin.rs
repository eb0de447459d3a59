//! Renders a built-in genus-2 surface with a few markers and a loop: `cargo run --example builtin -- out.png`.

use metrosy_mesh::{VertexId, shapes};
use metrosy_render::{Marker, Polyline, RenderOptions, Rgba, Scene, render, render_svg};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).unwrap_or_else(|| "builtin.png".into());
    let mesh = shapes::genus_surface(2, 3);
    let ring: Vec<_> = mesh.vertex_neighbors(VertexId(0)).map(|v| *mesh.position(v)).collect();
    let mut scene = Scene::new(&mesh).with_polyline(Polyline {
        points: ring,
        color: Rgba::rgb(30, 120, 30),
        width: 2.0,
        closed: true,
    });
    for (i, v) in [0u32, 100, 200, 300].into_iter().enumerate() {
        let color = if i % 2 == 0 { Rgba::rgb(220, 40, 40) } else { Rgba::rgb(40, 80, 220) };
        scene = scene.with_marker(Marker { position: *mesh.position(VertexId(v)), color, radius: 6.0 });
    }
    let opts = RenderOptions::default().with_size(1200, 600);
    render(&scene, &opts)?.save_png(&out)?;
    std::fs::write(format!("{out}.svg"), render_svg(&scene, &opts)?)?;
    println!("{} faces -> {out}", mesh.num_faces());
    Ok(())
}
