use metrosy_mesh::{VertexId, io};
use metrosy_remesh::Lattice;
use metrosy_remesh::cut::Cut;
use metrosy_remesh::layout::{LayoutOptions, SeamlessLayout};
use metrosy_remesh::quantize::{Quantization, QuantizeOptions, qgp, quantize};
#[test]
fn scratch() {
    let mesh = io::load(metrosy_testkit::mesh_file("botijo.obj").unwrap()).unwrap();
    let text = std::fs::read_to_string(metrosy_testkit::shared_file("peers/botijo.sings").unwrap()).unwrap();
    let sings: Vec<(VertexId, i32)> = text
        .lines()
        .skip(1)
        .filter_map(|l| {
            let mut it = l.split_whitespace();
            Some((VertexId::new(it.next()?.parse().ok()?), it.next()?.parse().ok()?))
        })
        .collect();
    let (spec, _) = Lattice::Square.spec_from_sings(&mesh, 4, &sings).unwrap();
    let routed = metrosy_remesh::route::flat_metric(&mesh, &spec, Lattice::Square, true, 1e-9).unwrap();
    let mut flat = routed.flat.clone();
    let area = |m: &metrosy_mesh::HalfedgeMesh, l: &metrosy_mesh::EdgeData<f64>| -> f64 {
        metrosy_mesh::intrinsic::face_areas(m, l).unwrap().as_slice().iter().sum()
    };
    let ia = area(mesh.connectivity(), &mesh.edge_lengths());
    let sigma = (ia / area(&flat.connectivity, &flat.lengths)).sqrt();
    flat.lengths.as_mut_slice().iter_mut().for_each(|l| *l *= sigma);
    let vs: Vec<_> = sings.iter().map(|c| c.0).collect();
    let cut = Cut::new(&flat.connectivity, &flat.lengths, &vs).unwrap();
    let root = flat.connectivity.vertex_faces(vs[0]).next().unwrap();
    let layout = SeamlessLayout::new(&flat, cut, Lattice::Square, root, &LayoutOptions::default()).unwrap();
    let h = (ia / 5000.0f64).sqrt();
    let (rep, _rows) = qgp::prepare(&flat.connectivity, &layout, &vs, 1.0 / h).unwrap();
    let l = &rep.lengths.lengths;
    println!(
        "arcs {} faces {} repairs {} zero {} free {}",
        rep.tmesh.arcs.len(),
        rep.tmesh.faces.len(),
        rep.lengths.repairs,
        l.iter().filter(|&&x| x == 0).count(),
        rep.lengths.free
    );
    let mut dev: Vec<(f64, usize)> =
        rep.tmesh.arcs.iter().enumerate().map(|(a, arc)| ((l[a] as f64 - arc.length).abs(), a)).collect();
    dev.sort_by(|a, b| b.0.total_cmp(&a.0));
    for &(d, a) in dev.iter().take(10) {
        println!("arc {a}: real {:.3} int {} dev {d:.3}", rep.tmesh.arcs[a].length, l[a]);
    }
    let short = rep.tmesh.arcs.iter().filter(|a| a.length < 0.5).count();
    println!("arcs shorter than 0.5: {short}");
    for st in [0usize, 30] {
        let o = QuantizeOptions::default().with_size(h).with_quantization(Quantization::Qgp).with_stiffening(st);
        match quantize(&flat.connectivity, &layout, &vs, &o) {
            Ok(q) => println!("st {st}: ok {}", q.stiffening),
            Err(e) => println!("st {st}: {e}"),
        }
    }
}
