//! scratch
use metrosy_mesh::{SurfaceMesh, VertexId, io};
use metrosy_rosy::{RosySpec, design};
fn spread_out(mesh: &SurfaceMesh, count: usize) -> Vec<VertexId> {
    let interior: Vec<VertexId> = mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)).collect();
    let mut chosen = vec![interior[7 % interior.len()]];
    let mut dist: Vec<f64> = interior.iter().map(|&v| (mesh.position(v) - mesh.position(chosen[0])).norm()).collect();
    while chosen.len() < count {
        let (i, _) = dist.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap();
        let v = interior[i];
        chosen.push(v);
        for (j, &w) in interior.iter().enumerate() {
            dist[j] = dist[j].min((mesh.position(w) - mesh.position(v)).norm());
        }
    }
    chosen
}
fn specs(mesh: &SurfaceMesh, n: u32) -> Vec<(&'static str, Vec<(VertexId, i32)>)> {
    let chi = mesh.euler_characteristic();
    let count = chi.unsigned_abs() as usize * n as usize;
    let sign = if chi > 0 { 1 } else { -1 };
    let pts = spread_out(mesh, count + 6);
    let minimal: Vec<_> = pts[..count].iter().map(|&v| (v, sign)).collect();
    let mut pairs = minimal.clone();
    pairs.extend(pts[count..].iter().enumerate().map(|(i, &v)| (v, if i % 2 == 0 { 1 } else { -1 })));
    let mut out = vec![("minimal", minimal), ("pairs", pairs)];
    if chi != 0 {
        out.push(("single", vec![(pts[0], (chi * i64::from(n)) as i32)]));
    }
    out
}
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dir = std::path::Path::new("/work/shared/meshes");
    let mesh = io::load(dir.join(&args[1])).unwrap();
    let ns: Vec<u32> = args[2].split(',').map(|x| x.parse().unwrap()).collect();
    let kinds: Vec<&str> = if args.len() > 3 { args[3].split(',').collect() } else { vec!["minimal","pairs","single"] };
    for n in ns {
        for (kind, sings) in specs(&mesh, n) {
            if !kinds.contains(&kind) { continue; }
            let t = std::time::Instant::now();
            let d = design(&mesh, &RosySpec::new(n, sings)).unwrap();
            println!("{} N={n} {kind}: exact {} max|w| {:.4} lim {:.4} rounds {} spread {:?} forced {} cmp extra {} missing {} t {:.2}s",
                args[1], d.is_exact(), d.max_omega, 0.95*std::f64::consts::PI/n as f64, d.rounds,
                d.spread.iter().map(|s| (s.ball.k, s.measured, s.ball.rings)).collect::<Vec<_>>(), d.forced.len(),
                d.comparison.excess.len(), d.comparison.missing.len(), t.elapsed().as_secs_f64());
        }
    }
}
