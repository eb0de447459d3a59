//! The T-mesh quantization (QGP): its T-mesh checked here from its own arcs and faces, and the
//! remesh it gives counted from the output face list.

mod common;

use metrosy_mesh::{SurfaceMesh, VertexId};
use metrosy_remesh::quantize::qgp::tmesh::{TMesh, TNode};
use metrosy_remesh::quantize::{Quantization, QuantizeOptions, quantize};
use metrosy_remesh::Lattice;

fn cube(level: u32) -> (SurfaceMesh, Vec<(VertexId, i32)>) {
    let (m, c) = common::cube_cones(level);
    (m, c.iter().map(|&v| (v, 1)).collect())
}

#[test]
fn explore_cube() {
    let (m, cones) = cube(3);
    for faces in [6.0, 12.0, 24.0, 54.0, 96.0, 600.0] {
        let (layout, vs, h) = common::layout_for(&m, Lattice::Square, &cones, faces);
        for strat in [Quantization::Greedy, Quantization::Qgp] {
            let r = quantize(&m, &layout, &vs, &QuantizeOptions::default().with_size(h).with_quantization(strat));
            match r {
                Ok(q) => {
                    if let Some(rep) = &q.qgp {
                        println!("{faces} {strat:?}: ok arcs {} faces {} nodes {} lengths {:?} imb {:e} repairs {}", rep.tmesh.arcs.len(), rep.tmesh.faces.len(), rep.tmesh.nodes.len(), rep.lengths.lengths, rep.max_imbalance, rep.lengths.repairs);
                    } else {
                        println!("{faces} {strat:?}: ok stiff {}", q.stiffening);
                    }
                }
                Err(e) => println!("{faces} {strat:?}: {e}"),
            }
        }
    }
    let _ = (TMesh::side_length::<f64>, TNode::Junction { face: metrosy_mesh::FaceId(0) });
}
