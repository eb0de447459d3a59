//! The T-mesh quantization (QGP). Its T-mesh is checked here from its own arcs and faces —
//! Euler characteristic, one arc per separatrix leaving each cone, opposite sides of every T-face
//! equal before and after quantization, lengths ≥ 0, no zero-length chain joining two cones (a
//! union-find made here) — and the remesh it gives is counted from the output face list alone.

mod common;

use metrosy_mesh::{SurfaceMesh, VertexId};
use metrosy_remesh::cut::Cut;
use metrosy_remesh::layout::{LayoutOptions, SeamlessLayout};
use metrosy_remesh::quantize::qgp::QgpReport;
use metrosy_remesh::quantize::qgp::tmesh::{TMesh, TNode};
use metrosy_remesh::quantize::{Quantization, QuantizeOptions, Quantized, quantize};
use metrosy_remesh::{Lattice, RemeshError, RemeshOptions, Size, remesh};
use std::collections::HashMap;

/// Union-find root.
fn root(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

/// Independent checks of a T-mesh and its integer lengths; `ports[i]` = 4 − k of cone `i`,
/// `chi` the surface's Euler characteristic.
fn check_tmesh(t: &TMesh, lengths: &[i64], ports: &[usize], chi: i64, label: &str) {
    assert_eq!(lengths.len(), t.arcs.len(), "{label}: one length per arc");
    // A T-mesh of the surface: V − E + F = χ.
    let euler = t.nodes.len() as i64 - t.arcs.len() as i64 + t.faces.len() as i64;
    assert_eq!(euler, chi, "{label}: T-mesh Euler characteristic");
    // Every separatrix starts one arc at its cone: 4 − k of them per cone.
    let mut leaving = vec![0usize; ports.len()];
    for a in &t.arcs {
        if let TNode::Cone { index, .. } = t.nodes[a.from] {
            if a.from_corner.is_some() {
                leaving[index] += 1;
            }
        }
    }
    assert_eq!(leaving, ports, "{label}: separatrices per cone");
    // Every arc borders faces twice (once per side), every side has arcs.
    let mut uses = vec![0usize; t.arcs.len()];
    for (k, f) in t.faces.iter().enumerate() {
        for side in &f.sides {
            assert!(!side.is_empty(), "{label}: T-face {k} has an empty side");
            for &(a, _) in side {
                uses[a] += 1;
            }
        }
        let sum = |s: usize| -> i64 { f.sides[s].iter().map(|&(a, _)| lengths[a]).sum() };
        let real = |s: usize| -> f64 { f.sides[s].iter().map(|&(a, _)| t.arcs[a].length).sum() };
        for s in 0..2 {
            assert_eq!(sum(s), sum(s + 2), "{label}: T-face {k}, quantized sides {s} and {}", s + 2);
            assert!((real(s) - real(s + 2)).abs() < 1e-8, "{label}: T-face {k}, unquantized sides {s}, {}", s + 2);
        }
    }
    assert!(uses.iter().all(|&u| u == 2), "{label}: every arc borders two T-face sides");
    assert!(lengths.iter().all(|&l| l >= 0), "{label}: a negative length");
    // No chain of zero-length arcs joins two cones.
    let mut parent: Vec<usize> = (0..t.nodes.len()).collect();
    for (a, arc) in t.arcs.iter().enumerate() {
        if lengths[a] == 0 {
            let (x, y) = (root(&mut parent, arc.from), root(&mut parent, arc.to));
            parent[x] = y;
        }
    }
    let mut cone_of_root: HashMap<usize, usize> = HashMap::new();
    for (n, node) in t.nodes.iter().enumerate() {
        if let TNode::Cone { index, .. } = node {
            let r = root(&mut parent, n);
            if let Some(other) = cone_of_root.insert(r, *index) {
                panic!("{label}: cones {other} and {index} joined by zero-length arcs");
            }
        }
    }
}

/// No parameter triangle of `q` flipped (exact orientation).
fn check_no_flip(mesh: &metrosy_mesh::HalfedgeMesh, layout: &SeamlessLayout, q: &Quantized, label: &str) {
    let corners = q.corners(mesh, layout);
    let p = |v: metrosy_mesh::nalgebra::Point2<f64>| robust::Coord { x: v.x, y: v.y };
    for f in mesh.faces() {
        let [a, b, c] = corners[f];
        assert!(robust::orient2d(p(a), p(b), p(c)) > 0.0, "{label}: parameter triangle {f} flipped");
    }
}

/// `4 − k` per cone.
fn ports(cones: &[(VertexId, i32)]) -> Vec<usize> {
    cones.iter().map(|c| (4 - c.1) as usize).collect()
}

/// The remesh counted from its face list: manifold, χ, valence `4 − k` at every cone, 4 at every
/// other vertex.
fn check_remesh(mesh: &SurfaceMesh, r: &metrosy_remesh::Remesh, label: &str) {
    let c = common::face_counts(&r.mesh.faces);
    assert!(c.manifold, "{label}: not a closed oriented manifold");
    assert!(r.mesh.faces.iter().all(|f| f.len() == 4), "{label}: a face is not a quad");
    assert_eq!(c.euler, mesh.euler_characteristic(), "{label}: Euler characteristic");
    let mut cone_vertex = HashMap::new();
    for &(v, k) in &r.cones {
        let o = r.mesh.on_vertex.iter().position(|&w| w == Some(v)).expect("a cone is an output vertex") as u32;
        assert_eq!(c.valence[&o], (4 - k) as usize, "{label}: valence at cone {v}");
        cone_vertex.insert(o, v);
    }
    let irregular: Vec<_> = c.valence.iter().filter(|&(v, &n)| n != 4 && !cone_vertex.contains_key(v)).collect();
    assert!(irregular.is_empty(), "{label}: irregular vertices besides the cones: {irregular:?}");
    println!(
        "{label}: F = {}, V = {}, angle error {:.2}° mean, Hausdorff {:.4}",
        r.mesh.faces.len(),
        r.mesh.positions.len(),
        r.measures.angle_error_mean,
        r.measures.hausdorff()
    );
}

fn report(q: &Quantized) -> &QgpReport {
    q.qgp.as_ref().expect("QGP reports its T-mesh")
}

/// The cube's eight cones on an icosphere at coarse sizes (down to about 6 faces, where greedy
/// rounding needs 4 stiffening rounds): the T-mesh is valid and its lengths keep every
/// parameter triangle unflipped.
#[test]
fn cube_tmesh_lengths_are_valid_at_coarse_sizes() {
    let (m, c) = common::cube_cones(3);
    let cones: Vec<_> = c.iter().map(|&v| (v, 1)).collect();
    for faces in [6.0, 12.0, 24.0, 96.0] {
        let (layout, vs, h) = common::layout_for(&m, Lattice::Square, &cones, faces);
        let options = QuantizeOptions::default().with_size(h).with_quantization(Quantization::Qgp);
        let q = quantize(&m, &layout, &vs, &options).unwrap_or_else(|e| panic!("cube {faces}: {e}"));
        let r = report(&q);
        let label = format!("cube at {faces} faces");
        check_tmesh(&r.tmesh, &r.lengths.lengths, &ports(&cones), 2, &label);
        check_no_flip(&m, &layout, &q, &label);
        println!(
            "{label}: {} arcs, {} T-faces, lengths {:?}, {} repairs",
            r.tmesh.arcs.len(),
            r.tmesh.faces.len(),
            r.lengths.lengths,
            r.lengths.repairs
        );
    }
}

/// The whole pipeline with QGP on the cube's cones at coarse sizes: 8 valence-3 vertices at the
/// cones, every other vertex of valence 4, χ = 2, counted from the face list.
#[test]
fn cube_remesh_with_qgp_has_only_the_cones_irregular() {
    let (m, c) = common::cube_cones(3);
    let cones: Vec<_> = c.iter().map(|&v| (v, 1)).collect();
    let (spec, _) = Lattice::Square.spec_from_sings(&m, 4, &cones).unwrap();
    for faces in [6, 24, 150] {
        let options = RemeshOptions::default()
            .with_size(Size::Faces(faces))
            .with_quantization(Quantization::Qgp)
            .with_hausdorff_samples(2000);
        let r = remesh(&m, &spec, &options).unwrap_or_else(|e| panic!("cube {faces}: {e}"));
        check_remesh(&m, &r, &format!("cube QGP at {faces} faces"));
        assert!(r.quantized.qgp.is_some());
    }
}

/// The triangle lattice and cone-free layouts are refused by QGP (greedy rounding serves them).
#[test]
fn qgp_refuses_the_triangle_lattice_and_no_cones() {
    let (m, c) = common::octahedron_cones(2);
    let cones: Vec<_> = c.iter().map(|&v| (v, 2)).collect();
    let (layout, vs, h) = common::layout_for(&m, Lattice::Triangular, &cones, 100.0);
    let options = QuantizeOptions::default().with_size(h).with_quantization(Quantization::Qgp);
    assert!(matches!(quantize(&m, &layout, &vs, &options), Err(RemeshError::Qgp(_))));
    let t = metrosy_mesh::shapes::torus(3.0, 1.0, 24, 8);
    let (layout, vs, h) = common::layout_for(&t, Lattice::Square, &[], 100.0);
    let options = QuantizeOptions::default().with_size(h).with_quantization(Quantization::Qgp);
    assert!(matches!(quantize(&t, &layout, &vs, &options), Err(RemeshError::Qgp(_))));
}

/// The peers' minimal amphora spec (8 cones of −π/2, genus 2), compensated: greedy rounding folds
/// parameter triangles at 2000 and 5000 faces (docs/REMESH.md, and `routes.rs`); QGP's lengths are
/// valid and no parameter triangle folds, at 2000 and 5000 faces. On the input the remesh is
/// refused by the locator (a lattice point behind input faces that fold in the compensated
/// metric); the pipeline then splits those faces (`metrosy_remesh::unfold`) and remeshes: counted
/// from its face list, every output vertex on the input surface.
#[test]
fn amphora_peers_spec_quantizes_without_folds() {
    let Some((mesh, spec, sings)) = common::amphora_peers() else { return };
    let routed = metrosy_remesh::route::flat_metric(&mesh, &spec, Lattice::Square, true, 1e-9).unwrap();
    // The layout as the pipeline makes it: the flat metric scaled to the input's area.
    let mut flat = routed.flat.clone();
    let area = |m: &metrosy_mesh::HalfedgeMesh, l: &metrosy_mesh::EdgeData<f64>| -> f64 {
        metrosy_mesh::intrinsic::face_areas(m, l).unwrap().as_slice().iter().sum()
    };
    let input_area = area(mesh.connectivity(), &mesh.edge_lengths());
    let sigma = (input_area / area(&flat.connectivity, &flat.lengths)).sqrt();
    flat.lengths.as_mut_slice().iter_mut().for_each(|l| *l *= sigma);
    let vs: Vec<_> = sings.iter().map(|c| c.0).collect();
    let cut = Cut::new(&flat.connectivity, &flat.lengths, &vs).unwrap();
    let root = flat.connectivity.vertex_faces(vs[0]).next().unwrap();
    let layout = SeamlessLayout::new(&flat, cut, Lattice::Square, root, &LayoutOptions::default()).unwrap();
    for faces in [2000.0, 5000.0] {
        let h = (input_area / faces).sqrt();
        let label = format!("amphora peers spec at {faces} faces");
        let options = QuantizeOptions::default().with_size(h).with_quantization(Quantization::Qgp);
        let q = quantize(&flat.connectivity, &layout, &vs, &options).unwrap_or_else(|e| panic!("{label}: {e}"));
        let r = report(&q);
        check_tmesh(&r.tmesh, &r.lengths.lengths, &ports(&sings), mesh.euler_characteristic(), &label);
        check_no_flip(&flat.connectivity, &layout, &q, &label);
        println!(
            "{label}, QGP: {} arcs, {} T-faces, {} repairs, {} stiffening rounds",
            r.tmesh.arcs.len(),
            r.tmesh.faces.len(),
            r.lengths.repairs,
            q.stiffening
        );
    }
    let options = RemeshOptions::default()
        .with_size(Size::Faces(5000))
        .with_quantization(Quantization::Qgp)
        .with_hausdorff_samples(0);
    // On the input itself a lattice point lies behind faces that fold in the compensated metric.
    let refused_on_input = match metrosy_remesh::remesh_flat(&mesh, routed.flat, &routed.surface, &sings, &options) {
        Err(RemeshError::Locate(e)) => {
            println!("amphora peers spec on the input: refused by the locator: {e}");
            true
        }
        Ok(_) => false,
        Err(e) => panic!("amphora peers spec, QGP remesh: {e}"),
    };
    // The whole pipeline splits the folded faces and remeshes the finer mesh of the same surface.
    let r = metrosy_remesh::remesh(&mesh, &spec, &options).unwrap_or_else(|e| panic!("amphora peers spec: {e}"));
    for u in &r.unfold {
        println!("amphora peers spec, unfolded: {u:?}");
    }
    if !refused_on_input {
        println!("amphora peers spec: remeshed on the input, the unfold is not exercised here");
    }
    // The pipeline's first try is the one above: refined exactly when that was refused.
    assert_eq!(r.unfold.is_empty(), !refused_on_input, "{:?}", r.unfold);
    assert_eq!(r.refinement.is_some(), refused_on_input);
    check_remesh(&mesh, &r, "amphora peers spec, QGP remesh");
    assert_eq!(r.cones.len(), 8);
    if let Some(refined) = &r.refinement {
        assert_eq!(refined.input_vertices, mesh.num_vertices());
        assert!(
            refined.mesh.vertices().take(mesh.num_vertices()).all(|v| refined.mesh.position(v) == mesh.position(v))
        );
    }
    // Every output vertex on the input surface, by the distance to the nearest input face found
    // here (not by the remesh's measures, which are taken on the mesh it ran on).
    let (lo, hi) = mesh.vertices().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        let p = mesh.position(v);
        (lo.min(p.x.min(p.y).min(p.z)), hi.max(p.x.max(p.y).max(p.z)))
    });
    let scale = hi - lo;
    let tris: Vec<[metrosy_mesh::nalgebra::Point3<f64>; 3]> =
        mesh.faces().map(|f| mesh.face_vertices(f).map(|v| *mesh.position(v))).collect();
    let worst = r
        .mesh
        .positions
        .iter()
        .map(|p| tris.iter().map(|t| common::point_triangle_distance(p, t)).fold(f64::INFINITY, f64::min))
        .fold(0.0, f64::max);
    assert!(worst <= 1e-9 * scale, "an output vertex is {worst:e} off the input surface");
}
