//! Bad input gives typed errors that name the element, never a panic.

mod common;

use metrosy_holonomy::{
    BasisError, BasisOptions, Connection, CutGraph, DevelopError, DualLoop, HomologyBasis, LoopError, Tessellation,
    TessellationError, develop, develop_disk, holonomy,
};
use metrosy_mesh::{EdgeId, FaceId, HalfedgeId, VertexId, shapes};
use nalgebra::Vector2;

#[test]
fn dual_loop_errors() {
    let disk = common::bumpy_disk(3, 3);
    let torus = shapes::torus(3.0, 1.0, 6, 5);
    assert_eq!(DualLoop::new(&torus, vec![]), Err(LoopError::Empty));
    let n = torus.num_halfedges();
    assert!(matches!(
        DualLoop::new(&torus, vec![HalfedgeId::new(n)]),
        Err(LoopError::HalfedgeOutOfRange { position: 0, .. })
    ));
    let b = disk.boundary_halfedges().next().unwrap();
    assert_eq!(DualLoop::new(&disk, vec![b]), Err(LoopError::BoundaryHalfedge { position: 0, halfedge: b }));
    let t = disk.twin(b);
    assert_eq!(DualLoop::new(&disk, vec![t]), Err(LoopError::BoundaryHalfedge { position: 0, halfedge: t }));
    // Two crossings out of the same face: the first does not lead to the second.
    let [h0, h1, _] = torus.face_halfedges(FaceId(0));
    assert!(matches!(
        DualLoop::new(&torus, vec![h0, h1]),
        Err(LoopError::NotConsecutive { position: 0, halfedge, .. }) if halfedge == h0
    ));
    // A crossing and straight back is a (trivial) loop.
    assert!(DualLoop::new(&torus, vec![h0, torus.twin(h0)]).is_ok());

    let corner = disk.boundary_halfedges().map(|h| disk.tail(h)).next().unwrap();
    assert_eq!(DualLoop::around_vertex(&disk, corner), Err(LoopError::NotInterior { vertex: corner }));
    assert!(matches!(
        DualLoop::around_vertex(&disk, VertexId(1000)),
        Err(LoopError::VertexOutOfRange { vertex: VertexId(1000), .. })
    ));
    let far = (0..torus.num_faces()).map(FaceId::new).find(|&g| {
        torus.face_halfedges(FaceId(0)).iter().all(|&h| torus.opposite_face(h) != Some(g)) && g != FaceId(0)
    });
    let far = far.unwrap();
    assert_eq!(
        DualLoop::from_faces(&torus, &[FaceId(0), far]),
        Err(LoopError::FacesNotAdjacent { position: 0, face: FaceId(0), next: far })
    );
    assert!(matches!(DualLoop::from_faces(&torus, &[FaceId(9999)]), Err(LoopError::FaceOutOfRange { .. })));
    assert_eq!(DualLoop::from_faces(&torus, &[]), Err(LoopError::Empty));
    assert_eq!(DualLoop::from_vertex_cycle(&torus, &[VertexId(0)]), Err(LoopError::ShortCycle { got: 1 }));
    let far_vertex =
        torus.vertices().find(|&v| v != VertexId(0) && !torus.vertex_neighbors(VertexId(0)).any(|w| w == v));
    let far_vertex = far_vertex.unwrap();
    assert_eq!(
        DualLoop::from_vertex_cycle(&torus, &[VertexId(0), far_vertex]),
        Err(LoopError::VerticesNotAdjacent { position: 0, from: VertexId(0), to: far_vertex })
    );
    // Along the boundary with the hole on the left: nothing to push the loop into.
    let hs: Vec<_> = disk.boundary_loops()[0].halfedges.clone();
    let along: Vec<_> = hs.iter().map(|&h| disk.tail(h)).collect();
    assert!(matches!(DualLoop::from_vertex_cycle(&disk, &along), Err(LoopError::NoFaceOnLeft { .. })));
    // The boundary of a single face, counter-clockwise, encloses only that face: nothing crossed.
    let tri: Vec<_> = torus.face_vertices(FaceId(0)).to_vec();
    assert_eq!(DualLoop::from_vertex_cycle(&torus, &tri), Err(LoopError::Empty));
    let l = DualLoop::around_vertex(&torus, VertexId(0)).unwrap();
    assert!(matches!(l.length(&torus, &disk.edge_lengths()), Err(LoopError::EdgeDataSize { .. })));
}

#[test]
fn basis_errors() {
    let torus = shapes::torus(3.0, 1.0, 6, 5);
    let mut lengths = torus.edge_lengths();
    let opts = BasisOptions::default();
    assert!(matches!(
        HomologyBasis::new(&torus, &metrosy_mesh::EdgeData::from_vec(vec![1.0]), &opts),
        Err(BasisError::LengthCount { got: 1, .. })
    ));
    lengths[EdgeId(4)] = f64::NAN;
    assert!(matches!(
        HomologyBasis::new(&torus, &lengths, &opts),
        Err(BasisError::InvalidLength { edge: EdgeId(4), .. })
    ));
    lengths[EdgeId(4)] = -1.0;
    assert!(matches!(
        HomologyBasis::new(&torus, &lengths, &opts),
        Err(BasisError::InvalidLength { edge: EdgeId(4), value: -1.0 })
    ));
    let lengths = torus.edge_lengths();
    assert!(matches!(
        HomologyBasis::new(&torus, &lengths, &BasisOptions::default().with_base(VertexId(999))),
        Err(BasisError::InvalidBase { vertex: VertexId(999), .. })
    ));
    let disk = common::bumpy_disk(3, 3);
    let corner = disk.boundary_halfedges().map(|h| disk.tail(h)).next().unwrap();
    assert!(matches!(
        HomologyBasis::new(&disk, &disk.edge_lengths(), &BasisOptions::default().with_cones([corner])),
        Err(BasisError::Cone { vertex, source: LoopError::NotInterior { .. } }) if vertex == corner
    ));
    // A base vertex is honoured.
    let b = HomologyBasis::new(&torus, &lengths, &BasisOptions::default().with_base(VertexId(7))).unwrap();
    assert_eq!(b.components[0].base, VertexId(7));
}

#[test]
fn develop_errors() {
    let torus = shapes::torus(3.0, 1.0, 6, 5);
    let other = shapes::torus(3.0, 1.0, 7, 5);
    let l = DualLoop::around_vertex(&other, VertexId(0)).unwrap();
    assert!(matches!(develop(&torus, &torus.edge_lengths(), &l), Err(DevelopError::LoopOfOtherMesh { .. })));
    let rho = Connection::of_embedding(&torus).unwrap();
    assert!(holonomy(&rho, &l).is_err());
    let l = DualLoop::around_vertex(&torus, VertexId(0)).unwrap();
    let mut lengths = torus.edge_lengths();
    let e = torus.edge(l.halfedges()[0]);
    lengths[e] = 100.0;
    assert!(matches!(develop(&torus, &lengths, &l), Err(DevelopError::Geometry(_))));
    // An empty cut leaves loops of faces: the torus is no disk.
    let none = CutGraph::from_edges(&torus, []).unwrap();
    assert!(matches!(develop_disk(&torus, &torus.edge_lengths(), &none), Err(DevelopError::NotADiskCut { .. })));
    assert!(matches!(CutGraph::from_edges(&torus, [EdgeId(99999)]), Err(DevelopError::EdgeOutOfRange { .. })));
    // Even a disk with interior vertices must be cut until its faces hang on a tree: around an
    // interior vertex of a curved metric the layout would not close.
    let disk = common::bumpy_disk(3, 3);
    let none = CutGraph::from_edges(&disk, []).unwrap();
    assert!(matches!(develop_disk(&disk, &disk.edge_lengths(), &none), Err(DevelopError::NotADiskCut { .. })));
    // A strip of faces needs no cut.
    let strip = common::bumpy_disk(3, 1);
    let none = CutGraph::from_edges(&strip, []).unwrap();
    assert_eq!(develop_disk(&strip, &strip.edge_lengths(), &none).unwrap().roots.len(), 1);
}

#[test]
fn tessellation_errors() {
    assert!(matches!(Tessellation::new(0, [Vector2::x(), Vector2::y()]), Err(TessellationError::Order { order: 0 })));
    assert!(matches!(
        Tessellation::new(4, [Vector2::x(), Vector2::x() * 2.0]),
        Err(TessellationError::DegenerateLattice { .. })
    ));
    assert!(matches!(
        Tessellation::new(4, [Vector2::x(), Vector2::new(0.0, 2.0)]),
        Err(TessellationError::NotSymmetric { order: 4, .. })
    ));
    assert!(Tessellation::new(4, [Vector2::x(), Vector2::y()]).is_ok());
    let c = 0.5f64;
    assert!(Tessellation::new(6, [Vector2::x(), Vector2::new(c, 3f64.sqrt() / 2.0)]).is_ok());
}

mod fuzz {
    use super::common;
    use metrosy_holonomy::{
        BasisOptions, Connection, CutGraph, DualLoop, HomologyBasis, develop, develop_disk, holonomy,
    };
    use metrosy_mesh::{EdgeData, FaceId, HalfedgeId, VertexId};
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Arbitrary sequences are accepted or rejected with an error, never a panic.
        #[test]
        fn arbitrary_input_never_panics(
            which in 0usize..6,
            ids in proptest::collection::vec(0u32..2000, 0..12),
            lengths in proptest::collection::vec(prop_oneof![Just(f64::NAN), Just(-1.0), Just(0.0), 0.01..3.0f64], 1..4),
            flags in any::<u64>(),
        ) {
            let mesh = common::shape(which);
            let _ = DualLoop::new(&mesh, ids.iter().map(|&i| HalfedgeId(i)).collect());
            let _ = DualLoop::from_faces(&mesh, &ids.iter().map(|&i| FaceId(i)).collect::<Vec<_>>());
            let _ = DualLoop::from_vertex_cycle(&mesh, &ids.iter().map(|&i| VertexId(i)).collect::<Vec<_>>());
            if let Some(&v) = ids.first() {
                let _ = DualLoop::around_vertex(&mesh, VertexId(v));
            }
            // Lengths: the embedding's with a few edges replaced by arbitrary values.
            let mut l = mesh.edge_lengths();
            for (k, &x) in lengths.iter().enumerate() {
                let e = (flags as usize).wrapping_mul(k + 1) % mesh.num_edges();
                l[metrosy_mesh::EdgeId::new(e)] = x;
            }
            let _ = HomologyBasis::new(&mesh, &l, &BasisOptions::default().with_cones(ids.iter().map(|&i| VertexId(i))));
            let good = HomologyBasis::new(&mesh, &mesh.edge_lengths(), &BasisOptions::default()).unwrap();
            for g in &good.generators {
                let _ = develop(&mesh, &l, &g.dual_loop);
                let _ = g.dual_loop.length(&mesh, &l);
            }
            if let Ok(rho) = Connection::from_lengths(&mesh, &l) {
                for g in &good.generators {
                    prop_assert!(holonomy(&rho, &g.dual_loop).unwrap().is_finite());
                }
            }
            let cut: EdgeData<bool> = mesh.edges().map(|e| (flags >> (e.index() % 64)) & 1 == 1).collect();
            let _ = develop_disk(&mesh, &l, &CutGraph::from_flags(&mesh, cut).unwrap());
            let _ = develop_disk(&mesh, &l, good.cut_graph());
            prop_assert!(CutGraph::from_flags(&mesh, EdgeData::from_vec(vec![true])).is_err());
        }
    }
}
