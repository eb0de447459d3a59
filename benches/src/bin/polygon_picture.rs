//! A picture of any polygon OBJ (a remesh of any tool): shaded, every edge drawn, vertices of
//! valence below 4 marked red and above 4 blue — the same drawing for metrosy's remesh and the
//! peers' (benches/peers/remesh.sh), so that they can be looked at side by side. A report tool.
//!
//! `cargo run --release -p metrosy-benches --bin polygon_picture -- IN.obj OUT.png [POINTS.txt]`
//!
//! `POINTS.txt` (optional): points to mark green, `x y z` a line — e.g. where a Hausdorff
//! distance is reached, to see which part of the surface it comes from.

use metrosy_mesh::SurfaceMesh;
use metrosy_mesh::nalgebra::Point3;
use metrosy_render::{Marker, Polyline, RenderOptions, Rgba, Scene, render};
use std::collections::{HashMap, HashSet};

/// Vertex positions and polygons (0-based vertex indices).
type Polygons = (Vec<Point3<f64>>, Vec<Vec<u32>>);

/// Vertices and polygons of an OBJ's `v` and `f` lines.
fn read_polygons(text: &str) -> Result<Polygons, String> {
    let (mut v, mut f) = (Vec::new(), Vec::new());
    for (n, line) in text.lines().enumerate() {
        let mut t = line.split_whitespace();
        match t.next() {
            Some("v") => {
                let c: Vec<f64> =
                    t.take(3).map(str::parse).collect::<Result<_, _>>().map_err(|e| format!("line {}: {e}", n + 1))?;
                if c.len() != 3 {
                    return Err(format!("line {}: a vertex needs three coordinates", n + 1));
                }
                v.push(Point3::new(c[0], c[1], c[2]));
            }
            Some("f") => {
                let ids: Vec<u32> = t
                    .map(|c| c.split('/').next().unwrap_or("").parse::<u32>().map(|i| i.wrapping_sub(1)))
                    .collect::<Result<_, _>>()
                    .map_err(|e| format!("line {}: {e}", n + 1))?;
                if ids.len() < 3 || ids.iter().any(|&i| i as usize >= v.len()) {
                    return Err(format!("line {}: a face needs three or more existing vertices", n + 1));
                }
                f.push(ids);
            }
            _ => {}
        }
    }
    Ok((v, f))
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (input, output, points) = match args.as_slice() {
        [i, o] => (i, o, None),
        [i, o, p] => (i, o, Some(p)),
        _ => return Err("usage: polygon_picture IN.obj OUT.png [POINTS.txt]".into()),
    };
    let text = std::fs::read_to_string(input).map_err(|e| format!("{input}: {e}"))?;
    let (positions, faces) = read_polygons(&text)?;
    let tris: Vec<[u32; 3]> =
        faces.iter().flat_map(|f| (1..f.len() - 1).map(move |i| [f[0], f[i], f[i + 1]])).collect();
    let mesh = SurfaceMesh::new(positions.clone(), tris).map_err(|e| format!("{input}: not a mesh to shade: {e}"))?;
    let mut scene = Scene::new(&mesh);
    let mut seen = HashSet::new();
    let mut neighbours: HashMap<u32, HashSet<u32>> = HashMap::new();
    for f in &faces {
        for i in 0..f.len() {
            let (a, b) = (f[i], f[(i + 1) % f.len()]);
            neighbours.entry(a).or_default().insert(b);
            neighbours.entry(b).or_default().insert(a);
            if seen.insert((a.min(b), a.max(b))) {
                let points = vec![positions[a as usize], positions[b as usize]];
                scene =
                    scene.with_polyline(Polyline { points, color: Rgba::rgb(30, 30, 40), width: 1.2, closed: false });
            }
        }
    }
    for (&v, n) in &neighbours {
        let color = match n.len() {
            4 => continue,
            d if d < 4 => Rgba::rgb(220, 40, 40),
            _ => Rgba::rgb(40, 80, 220),
        };
        scene = scene.with_marker(Marker { position: positions[v as usize], color, radius: 5.0 });
    }
    if let Some(path) = points {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
        for (n, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
            let c: Vec<f64> = line
                .split_whitespace()
                .map(str::parse)
                .collect::<Result<_, _>>()
                .map_err(|e| format!("{path} line {}: {e}", n + 1))?;
            let [x, y, z] = c[..] else { return Err(format!("{path} line {}: want x y z", n + 1)) };
            scene = scene.with_marker(Marker {
                position: Point3::new(x, y, z),
                color: Rgba::rgb(20, 200, 60),
                radius: 4.0,
            });
        }
    }
    let image = render(&scene, &RenderOptions::default().with_size(1600, 800)).map_err(|e| e.to_string())?;
    let png = image.to_png().map_err(|e| e.to_string())?;
    std::fs::write(output, png).map_err(|e| format!("{output}: {e}"))
}
