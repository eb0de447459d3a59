//! Strand counts, weave and geometry of knots on quad grids, tori and subdivided cubes, each
//! count checked against a rule computed here: gcd formulas, and a union-find over medial
//! half-segments that knows nothing of the crate's halfedges and ports (in `common`).

mod common;

use common::{edge_unit, independent_count, weave_faults};
use metrosy_knot::chart::FacePlanes;
use metrosy_knot::walls::WallRule;
use metrosy_knot::{Knot, KnotOptions, PolygonMesh, Style, shapes};
use std::collections::HashMap;

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 { a } else { gcd(b, a % b) }
}

fn knot(mesh: &PolygonMesh, rule: &WallRule, options: &KnotOptions) -> Knot {
    Knot::build(mesh, rule, &FacePlanes, options).unwrap()
}

/// A triangle mesh as a polygon mesh.
fn triangles(m: &metrosy_mesh::SurfaceMesh) -> PolygonMesh {
    let faces: Vec<Vec<u32>> = m.triangles().iter().map(|t| t.to_vec()).collect();
    PolygonMesh::new(m.positions().as_slice().to_vec(), &faces).unwrap()
}

/// A 4 × 3 grid with one square split into two triangles and two squares merged into a hexagon.
fn mixed() -> PolygonMesh {
    let id = |i: u32, j: u32| j * 5 + i;
    let positions =
        (0..4).flat_map(|j| (0..5).map(move |i| nalgebra::Point3::new(f64::from(i), f64::from(j), 0.0))).collect();
    let mut faces = Vec::new();
    for j in 0..3 {
        for i in 0..4 {
            let quad = vec![id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)];
            match (i, j) {
                (1, 1) => {
                    faces.push(vec![quad[0], quad[1], quad[2]]);
                    faces.push(vec![quad[0], quad[2], quad[3]]);
                }
                (2, 0) => faces.push(vec![id(2, 0), id(3, 0), id(4, 0), id(4, 1), id(3, 1), id(2, 1)]),
                (3, 0) => {}
                _ => faces.push(quad),
            }
        }
    }
    PolygonMesh::new(positions, &faces).unwrap()
}

#[test]
fn planar_plaits_bordered_by_walls_have_gcd_strands() {
    for p in 1..=7 {
        for q in 1..=7 {
            let mesh = shapes::plane_grid(p, q).unwrap();
            let k = knot(&mesh, &WallRule::None, &KnotOptions::default());
            assert_eq!(k.num_strands(), gcd(p, q), "{p}×{q} plait");
            assert_eq!(k.num_strands(), independent_count(&mesh, &k), "{p}×{q}");
            assert_eq!(weave_faults(&mesh, &k), 0, "{p}×{q}");
            assert_eq!(k.weave.conflicts, 0);
        }
    }
}

#[test]
fn torus_grids_with_every_edge_a_crossing_have_twice_gcd_strands() {
    for p in 3..=9 {
        for q in 3..=9 {
            let mesh = shapes::torus_grid(p, q, 3.0, 1.0).unwrap();
            let k = knot(&mesh, &WallRule::None, &KnotOptions::default());
            assert_eq!(k.walls.count(), 0);
            assert_eq!(k.num_strands(), 2 * gcd(p, q), "{p}×{q} torus");
            assert_eq!(k.num_strands(), independent_count(&mesh, &k), "{p}×{q}");
            assert_eq!(weave_faults(&mesh, &k), 0, "{p}×{q}");
        }
    }
}

#[test]
fn cubes_and_walls_match_the_independent_count_and_weave() {
    let mut lines = Vec::new();
    let meshes: Vec<(String, PolygonMesh)> = (1..=6)
        .map(|n| (format!("cube {n}"), shapes::subdivided_cube(n).unwrap()))
        .chain(
            [(5, 7), (6, 6), (8, 12)]
                .map(|(p, q)| (format!("torus {p}×{q}"), shapes::torus_grid(p, q, 3.0, 1.0).unwrap())),
        )
        .chain([(5, 8)].map(|(p, q)| (format!("plait {p}×{q}"), shapes::plane_grid(p, q).unwrap())))
        .chain(
            [
                ("triangle torus", metrosy_mesh::shapes::torus(3.0, 1.0, 12, 7)),
                ("icosphere", metrosy_mesh::shapes::icosphere(2)),
            ]
            .map(|(name, m)| (name.to_string(), triangles(&m))),
        )
        .chain([("mixed".to_string(), mixed())])
        .collect();
    for (name, mesh) in &meshes {
        for rule in [WallRule::None, WallRule::EveryKth(2), WallRule::EveryKth(3), WallRule::EveryKth(7)] {
            let k = knot(mesh, &rule, &KnotOptions::default());
            let independent = independent_count(mesh, &k);
            assert_eq!(k.num_strands(), independent, "{name} {rule:?}");
            // Walls are smoothings that keep the medial graph's checkerboard: still alternating.
            assert_eq!(weave_faults(mesh, &k), 0, "{name} {rule:?}");
            assert!(k.weave_check.is_woven() && k.weave.conflicts == 0);
            lines.push(format!(
                "{name:>12} {rule:?}: {} strands (independent {independent}), {} walls",
                k.num_strands(),
                k.walls.count()
            ));
        }
    }
    println!("{}", lines.join("\n"));
}

/// Edge uses of a triangle set: every undirected edge twice, once each way; Euler characteristic
/// 0 (a torus); positive signed volume (outward).
fn closed_manifold_torus(positions: &[nalgebra::Point3<f64>], triangles: &[[u32; 3]]) -> Result<(), String> {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    let mut volume = 0.0;
    for t in triangles {
        for i in 0..3 {
            *directed.entry((t[i], t[(i + 1) % 3])).or_default() += 1;
        }
        let [a, b, c] = t.map(|v| positions[v as usize].coords);
        volume += a.dot(&b.cross(&c)) / 6.0;
    }
    for (&(a, b), &n) in &directed {
        if n != 1 || directed.get(&(b, a)) != Some(&1) {
            return Err(format!("edge {a}–{b} used {n} times this way, {:?} the other", directed.get(&(b, a))));
        }
    }
    let mut vertices: Vec<u32> = triangles.iter().flatten().copied().collect();
    vertices.sort_unstable();
    vertices.dedup();
    let chi = vertices.len() as i64 - (directed.len() / 2) as i64 + triangles.len() as i64;
    if chi != 0 {
        return Err(format!("Euler characteristic {chi}"));
    }
    if volume <= 0.0 {
        return Err(format!("signed volume {volume}"));
    }
    Ok(())
}

/// Per crossing, the smallest distance between samples near its midpoint (within 0.3 of its
/// local unit) that belong to different stretches of curve (different strands, or one strand's
/// samples far apart along it), divided by the local unit (made here by `edge_unit`): the
/// smallest such ratio over the crossings.
fn crossing_clearance(mesh: &PolygonMesh, k: &Knot, per: usize) -> f64 {
    let samples: Vec<Vec<nalgebra::Point3<f64>>> = k.curves.iter().map(|c| c.samples(per)).collect();
    let mut min = f64::INFINITY;
    for e in mesh.edges().filter(|&e| !k.walls.is_wall(e)) {
        let unit = edge_unit(mesh, e);
        let radius = 0.3 * unit;
        let m = mesh.midpoint(e);
        let near: Vec<(usize, usize, nalgebra::Point3<f64>)> = samples
            .iter()
            .enumerate()
            .flat_map(|(s, pts)| {
                pts.iter().enumerate().filter(|(_, p)| (*p - m).norm() < radius).map(move |(i, p)| (s, i, *p))
            })
            .collect();
        for (s, i, p) in &near {
            for (t, j, q) in &near {
                let n = samples[*s].len();
                let far = s != t || i.abs_diff(*j).min(n - i.abs_diff(*j)) > per;
                if far {
                    min = min.min((p - q).norm() / unit);
                }
            }
        }
    }
    min
}

#[test]
fn tubes_and_ribbons_are_closed_clear_and_smooth() {
    let cases = [
        ("cube 4", shapes::subdivided_cube(4).unwrap(), WallRule::None),
        ("cube 3 walls/5", shapes::subdivided_cube(3).unwrap(), WallRule::EveryKth(5)),
        ("torus 12×6", shapes::torus_grid(12, 6, 3.0, 1.0).unwrap(), WallRule::None),
        ("plait 4×6", shapes::plane_grid(4, 6).unwrap(), WallRule::EveryKth(4)),
        ("icosphere", triangles(&metrosy_mesh::shapes::icosphere(2)), WallRule::None),
        ("mixed", mixed(), WallRule::None),
    ];
    for (name, mesh, rule) in &cases {
        for style in [Style::Tube, Style::Ribbon] {
            let options = KnotOptions::default().with_style(style);
            let k = knot(mesh, rule, &options);
            for (s, range) in k.swept.groups.iter().enumerate() {
                closed_manifold_torus(&k.swept.positions, &k.swept.triangles[range.clone()])
                    .unwrap_or_else(|e| panic!("{name} {style:?} strand {s}: {e}"));
            }
            // Widths and offsets are in local units (the mean of the crossing's two faces' mean
            // edge lengths): the clearance is measured in those units too.
            let (width, offset) = (options.width, options.offset);
            let at_crossings = crossing_clearance(mesh, &k, 48);
            assert!(at_crossings >= width, "{name}: crossing clearance {at_crossings} < diameter {width}");
            // On square quads the strands cross at right angles and keep 2·offset apart (on the
            // torus's trapezoids nearly so); on triangles they cross obliquely and come somewhat
            // closer (still beyond the diameter).
            let quads = mesh.faces().all(|f| mesh.face_vertices(f).len() == 4);
            assert!(
                !quads || at_crossings >= 2.0 * offset - 0.01,
                "{name}: crossing clearance {at_crossings} < 2·offset"
            );
            assert!(
                k.clearance.crossing_ratio >= 1.0
                    && k.clearance.crossings_below_diameter == 0
                    && k.clearance.other_ratio >= 1.0 - 1e-9,
                "{name}: {:?}",
                k.clearance
            );
            // Smooth: the analytic derivatives agree at every station, and so do finite differences.
            let jump = k.max_tangent_jump();
            assert!(jump <= 1e-6, "{name}: tangent jump {jump}");
            let eps = 1e-6;
            let mut fd = 0.0f64;
            for c in &k.curves {
                let n = c.segments.len();
                for i in 0..n {
                    let (a, b) = (&c.segments[i], &c.segments[(i + 1) % n]);
                    let before = a.point(1.0) - a.point(1.0 - eps);
                    let after = b.point(eps) - b.point(0.0);
                    assert!((a.point(1.0) - b.point(0.0)).norm() < 1e-12, "{name}: curve not continuous");
                    fd = fd.max(before.angle(&after));
                }
            }
            assert!(fd < 1e-4, "{name}: finite-difference tangent jump {fd}");
            println!(
                "{name:>15} {style:?}: {} strands, crossing clearance {at_crossings:.4} local units (2·offset {:.4}, diameter {width:.4}), closest crossing {:.4} and other pieces {:.4} local diameters, tangent jump {jump:.1e} (fd {fd:.1e}), {} triangles",
                k.num_strands(),
                2.0 * offset,
                k.clearance.crossing_ratio,
                k.clearance.other_ratio,
                k.swept.triangles.len()
            );
        }
    }
}
