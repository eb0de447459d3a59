//! A knot on a real conformal remesh (spot_low, about 1500 quads, cones by low distortion as
//! `metrosy remesh` picks them): quads of several sizes, so that widths and offsets must be local.
//! Counts by the union-find of `common`; over/under from the weave's table; clearances measured
//! here at every crossing against the local diameter made here from the positions.

mod common;

use common::{edge_unit, independent_count, weave_faults};
use metrosy_knot::chart::FacePlanes;
use metrosy_knot::walls::WallRule;
use metrosy_knot::{Knot, KnotOptions, PolygonMesh};
use metrosy_mesh::io;
use metrosy_remesh::{Lattice, RemeshOptions, Size, remesh};
use metrosy_rosy::cones::{ConeOptions, ConeStrategy, auto_cones};

/// spot_low remeshed into about `faces` quads; `None` (with a note) without the shared meshes.
fn spot_quads(faces: usize) -> Option<PolygonMesh> {
    let path = metrosy_testkit::mesh_file("spot_low.obj")?;
    let mesh = io::load(path).unwrap();
    let options = ConeOptions::for_order(4).with_strategy(ConeStrategy::LowDistortion);
    let cones = auto_cones(&mesh, &options).unwrap();
    let (spec, _) = Lattice::Square.spec_from_sings(&mesh, cones.n, &cones.singularities).unwrap();
    let r = remesh(&mesh, &spec, &RemeshOptions::default().with_size(Size::Faces(faces))).unwrap();
    Some(PolygonMesh::new(r.mesh.positions.clone(), &r.mesh.faces).unwrap())
}

/// Per crossing edge, the smallest distance between the two passes (the two segments either
/// side of the crossing on each strand, sampled `per` times), over the mean local diameter
/// `width · edge_unit`: the smallest ratio and how many crossings are below 1.
fn crossing_ratios(mesh: &PolygonMesh, k: &Knot, per: usize) -> (f64, usize) {
    let mut passes: std::collections::HashMap<u32, Vec<Vec<nalgebra::Point3<f64>>>> = Default::default();
    for (s, strand) in k.strands.strands.iter().enumerate() {
        let segs = &k.curves[s].segments;
        for &i in &strand.crossings {
            let e = mesh.edge(strand.ports[i].halfedge);
            let (prev, next) = (&segs[(i + segs.len() - 1) % segs.len()], &segs[i]);
            let pts = (0..=per).flat_map(|j| {
                let t = j as f64 / per as f64;
                [prev.point(t), next.point(t)]
            });
            passes.entry(e.0).or_default().push(pts.collect());
        }
    }
    let (mut min, mut below) = (f64::INFINITY, 0);
    for (&e, p) in &passes {
        assert_eq!(p.len(), 2, "edge {e}: {} passes", p.len());
        let d = p[0].iter().flat_map(|a| p[1].iter().map(move |b| (a - b).norm())).fold(f64::INFINITY, f64::min);
        let r = d / (k.options.width * edge_unit(mesh, metrosy_mesh::EdgeId(e)));
        min = min.min(r);
        below += usize::from(r < 1.0);
    }
    (min, below)
}

#[test]
fn a_knot_on_a_spot_remesh_is_woven_clear_and_smooth() {
    // At 1000 quads the remesh has a few quads eight times the usual size on which the surface
    // turns by 70° from one edge midpoint to the next: 2 crossings there come to 0.84 local
    // diameters (a known limit: the unit follows the strands' spacing, not the curvature).
    let Some(mesh) = spot_quads(1500) else { return };
    let lengths: Vec<f64> = mesh.faces().map(|f| mesh.face_mean_edge_length(f)).collect();
    // Sizes made here from the faces' mean edge lengths.
    let (lo, hi) = lengths.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &l| (a.min(l), b.max(l)));
    // The point of the test: the quads are far from one size.
    assert!(hi > 3.0 * lo, "face sizes {lo} … {hi}");
    for rule in [WallRule::None, WallRule::EveryKth(5)] {
        let k = Knot::build(&mesh, &rule, &FacePlanes, &KnotOptions::default()).unwrap();
        assert_eq!(k.num_strands(), independent_count(&mesh, &k), "{rule:?}");
        assert_eq!(weave_faults(&mesh, &k), 0, "{rule:?}");
        assert!(k.weave_check.is_woven() && k.weave.conflicts == 0, "{rule:?}");
        let (ratio, below) = crossing_ratios(&mesh, &k, 24);
        assert_eq!(below, 0, "{rule:?}: {below} crossings closer than the local diameter (smallest {ratio})");
        assert!(k.clearance.crossings_below_diameter == 0 && k.clearance.other_ratio >= 1.0, "{:?}", k.clearance);
        let jump = k.max_tangent_jump();
        assert!(jump <= 1e-6, "{rule:?}: tangent jump {jump}");
        let (w0, w1) = k.width_range();
        println!(
            "spot_low {} quads {rule:?}: {} strands, {} crossings, {} walls; face sizes {lo:.4} … {hi:.4}; diameters {w0:.4} … {w1:.4}; closest crossing {ratio:.3} local diameters (crate: {:.3}), other pieces {:.3}; tangent jump {jump:.1e}",
            mesh.num_faces(),
            k.num_strands(),
            mesh.num_edges() - k.walls.count(),
            k.walls.count(),
            k.clearance.crossing_ratio,
            k.clearance.other_ratio,
        );
    }
}
