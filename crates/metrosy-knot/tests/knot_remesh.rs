//! A knot on a real conformal remesh (spot_low, about 1000 quads, cones by low distortion as
//! `metrosy remesh` picks them): quads of several sizes, so that widths and offsets must be local.
//! Counts by the union-find of `common`; over/under from the weave's table; clearances measured
//! here at every crossing against the tubes' radii, and the tubes' diameters against the local
//! unit made here from the positions.

mod common;

use common::{edge_unit, independent_count, weave_faults};
use metrosy_knot::chart::{ChartSource, FacePlanes, LatticeCells};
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
/// side of the crossing on each strand, sampled `per` times) over the sum of the two samples'
/// tube radii, the tubes' own: the smallest ratio and how many crossings are below 1 (tubes
/// that overlap). Also, per crossing, the station's diameter over `width · edge_unit`.
fn crossing_ratios(mesh: &PolygonMesh, k: &Knot, per: usize) -> (f64, usize, Vec<f64>) {
    type Pass = Vec<(nalgebra::Point3<f64>, f64)>;
    let mut passes: std::collections::HashMap<u32, Vec<Pass>> = Default::default();
    let mut sizes = Vec::new();
    for (s, strand) in k.strands.strands.iter().enumerate() {
        let segs = &k.curves[s].segments;
        for &i in &strand.crossings {
            let e = mesh.edge(strand.ports[i].halfedge);
            let (prev, next) = (&segs[(i + segs.len() - 1) % segs.len()], &segs[i]);
            sizes.push(next.from.width / (k.options.width * edge_unit(mesh, e)));
            let pts = (0..=per).flat_map(|j| {
                let t = j as f64 / per as f64;
                [(prev.point(t), prev.width(t)), (next.point(t), next.width(t))]
            });
            passes.entry(e.0).or_default().push(pts.collect());
        }
    }
    let (mut min, mut below) = (f64::INFINITY, 0);
    for (&e, p) in &passes {
        assert_eq!(p.len(), 2, "edge {e}: {} passes", p.len());
        let r = p[0]
            .iter()
            .flat_map(|(a, wa)| p[1].iter().map(move |(b, wb)| (a - b).norm() / (0.5 * (wa + wb))))
            .fold(f64::INFINITY, f64::min);
        min = min.min(r);
        below += usize::from(r < 1.0);
    }
    (min, below, sizes)
}

#[test]
fn a_knot_on_a_spot_remesh_is_woven_clear_and_smooth() {
    // At 1000 quads the remesh has a few quads eight times the usual size on which the surface
    // turns by 70° from one edge midpoint to the next: without the bending cap of the units, 2
    // crossings there came to 0.84 diameters.
    let Some(mesh) = spot_quads(1000) else { return };
    let lengths: Vec<f64> = mesh.faces().map(|f| mesh.face_mean_edge_length(f)).collect();
    // Sizes made here from the faces' mean edge lengths.
    let (lo, hi) = lengths.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &l| (a.min(l), b.max(l)));
    // The point of the test: the quads are far from one size.
    assert!(hi > 3.0 * lo, "face sizes {lo} … {hi}");
    let charts: [&dyn ChartSource; 2] = [&FacePlanes, &LatticeCells];
    for (rule, charts) in
        [WallRule::None, WallRule::EveryKth(5)].into_iter().flat_map(|r| charts.map(|c| (r.clone(), c)))
    {
        let k = Knot::build(&mesh, &rule, charts, &KnotOptions::default()).unwrap();
        assert_eq!(k.num_strands(), independent_count(&mesh, &k), "{rule:?}");
        assert_eq!(weave_faults(&mesh, &k), 0, "{rule:?}");
        assert!(k.weave_check.is_woven() && k.weave.conflicts == 0, "{rule:?}");
        let (ratio, below, sizes) = crossing_ratios(&mesh, &k, 24);
        assert_eq!(below, 0, "{rule:?}: {below} crossings closer than the local diameter (smallest {ratio})");
        // The tubes are as wide as the local unit says, except where the surface bends too fast
        // for it (capped, thinner); never wider.
        assert!(sizes.iter().all(|&r| r <= 1.0 + 1e-9), "a tube wider than its unit");
        let exact = sizes.iter().filter(|&&r| (r - 1.0).abs() < 1e-9).count();
        assert!(exact as f64 >= 0.95 * sizes.len() as f64, "{exact} of {} at the unit", sizes.len());
        assert!(k.clearance.crossings_below_diameter == 0 && k.clearance.other_ratio >= 1.0, "{:?}", k.clearance);
        let jump = k.max_tangent_jump();
        assert!(jump <= 1e-6, "{rule:?}: tangent jump {jump}");
        let (w0, w1) = k.width_range();
        println!(
            "spot_low {} quads {rule:?} {charts:?}: {} strands, {} crossings, {} walls; face sizes {lo:.4} … {hi:.4}; diameters {w0:.4} … {w1:.4}; closest crossing {ratio:.3} local diameters (crate: {:.3}), other pieces {:.3}; {exact} of {} crossing stations at the unit; tangent jump {jump:.1e}",
            mesh.num_faces(),
            k.num_strands(),
            mesh.num_edges() - k.walls.count(),
            k.walls.count(),
            k.clearance.crossing_ratio,
            k.clearance.other_ratio,
            sizes.len(),
        );
    }
}
