//! Scratch sweep: random specs over shared meshes.
use metrosy_mesh::{SurfaceMesh, VertexId, io};
use metrosy_rosy::{RosySpec, design};

fn farthest(mesh: &SurfaceMesh, count: usize, seed: usize) -> Vec<VertexId> {
    let interior: Vec<VertexId> = mesh.vertices().filter(|&v| mesh.is_interior_vertex(v)).collect();
    let mut chosen = vec![interior[seed % interior.len()]];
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

fn main() {
    let dir = std::path::PathBuf::from("../shared/meshes");
    let names: Vec<String> = std::env::args().skip(1).collect();
    for name in names {
        let mesh = io::load(dir.join(&name)).unwrap();
        let chi = mesh.euler_characteristic();
        for n in [1u32, 2, 3, 4, 6] {
            let minimal_count = (chi.unsigned_abs() as usize) * n as usize;
            let sign = if chi > 0 { 1 } else { -1 };
            let mut specs: Vec<(&str, Vec<(VertexId, i32)>)> = Vec::new();
            let pts = farthest(&mesh, minimal_count + 6, 7);
            specs.push(("minimal", pts[..minimal_count].iter().map(|&v| (v, sign)).collect()));
            if chi != 0 {
                specs.push(("single", vec![(pts[0], (chi * n as i64) as i32)]));
            }
            let mut pairs: Vec<(VertexId, i32)> = pts[..minimal_count].iter().map(|&v| (v, sign)).collect();
            for (i, &v) in pts[minimal_count..].iter().enumerate() {
                pairs.push((v, if i % 2 == 0 { 1 } else { -1 }));
            }
            specs.push(("pairs", pairs));
            for (kind, sings) in specs {
                let sings_copy = sings.clone();
                let t = std::time::Instant::now();
                match design(&mesh, &RosySpec::new(n, sings)) {
                    Ok(d) => println!(
                        "{name} N={n} {kind}: exact={} src={:?} fb={} max|w|={:.3} rounds={} forced={} spread={:?} excess={} missing={} wrong={} loops_ok={} {:.2}s",
                        d.is_exact(),
                        d.source,
                        d.fallback.is_some(),
                        d.max_omega * n as f64 / std::f64::consts::PI,
                        d.rounds,
                        d.forced.len(),
                        d.spread.iter().map(|s| (s.ball.rings, s.ball.k, s.measured)).collect::<Vec<_>>(),
                        d.comparison.excess.len(),
                        d.comparison.missing.len(),
                        d.comparison.wrong.len(),
                        d.loops.iter().all(|l| l.measured == Some(l.target)),
                        t.elapsed().as_secs_f64()
                    ),
                    Err(e) => println!("{name} N={n} {kind}: ERROR {e}"),
                }
                if std::env::var("SWEEP_DETAIL").is_ok() {
                    if let Ok(d) = design(&mesh, &RosySpec::new(n, sings_copy.clone())) {
                        if !d.is_exact() {
                            println!("   excess {:?}", d.comparison.excess);
                            println!("   spread {:?}", d.spread.iter().map(|s| &s.ball.distribution).collect::<Vec<_>>());
                            println!("   forced {:?}", d.forced.iter().map(|f| (f.vertex, f.valence, f.defect)).collect::<Vec<_>>());
                        }
                    }
                }
            }
        }
    }
}
