//! One large design, timed stage by stage, for profiling (`perf record -g`) and for the
//! before/after tables of `docs/PROFILING.md`. A report tool, not a test.
//!
//! `cargo run --release -p metrosy-benches --bin profile_design -- [torus|amphora|peers:NAME|big:NAME:LEVELS] [design|cholesky] [REPS] [THREADS]`
//! or `… -- [torus|amphora] export DIR` (the mesh as `DIR/NAME.obj` and its spec as `DIR/NAME.sings`,
//! for timing `metrosy design` on them).
//!
//! - `torus`: the 1M-face torus of `bench_report`'s memory table (`torus(3, 1, 250, 500)`
//!   subdivided once) with its two ±1/4 pairs;
//! - `peers:NAME`: the shared mesh `NAME.obj` with its peers spec `peers/NAME.sings` (the meshes of
//!   `--bin directional`), as they are;
//! - `amphora`: amphora.obj subdivided three times (1.3M faces, as the last level of
//!   `scaling`), with the minimal spec of `scaling` (4|χ| singularities spread out);
//! - `big:NAME:LEVELS`: the shared mesh `NAME.obj` subdivided `LEVELS` times, with the same kind
//!   of spec (`big:botijo:2`: 1.3M faces; `big:venus_100k:2`: 1.6M).
//!
//! `design` runs with `THREADS` threads (a rayon pool of that size; the metric's passes over
//! the faces and its factorizations on it) and prints the design's own stage timings, every progress message with the seconds since
//! the design started, and the wall time of each repetition; `cholesky` times the three parts of
//! the baseline unit (symbolic analysis, numeric factorization, one solve) of the mesh's cotan
//! Laplacian, with `THREADS` threads for the numeric factorization and the solve (1, the
//! default: sequential, as everywhere in the pipeline; 0: every core).

use metrosy_benches::{load_shared_mesh, spread_out};
use metrosy_mesh::{SurfaceMesh, VertexId, intrinsic, io, shapes};
use metrosy_metric::{LaplacianPattern, SpdSolver};
use metrosy_rosy::io::read_sings;
use metrosy_rosy::{DesignOptions, RosySpec, design_with};
use metrosy_tests::shared_file;
use std::time::Instant;

fn torus() -> (SurfaceMesh, RosySpec) {
    let mesh = shapes::subdivide(&shapes::torus(3.0, 1.0, 250, 500));
    let sings = [(10, 1), (250_000, -1), (125_000, 1), (375_000, -1)].map(|(v, k)| (VertexId(v), k)).to_vec();
    (mesh, RosySpec::new(4, sings))
}

/// The shared mesh `name` subdivided `levels` times (4^levels × its faces), with 4|χ| cones of
/// index sign(χ)/4 spread out (`spread_out`; 8 on genus 0 and on genus 2, none on a torus).
fn subdivided(name: &str, levels: usize) -> Option<(SurfaceMesh, RosySpec)> {
    let mut mesh = load_shared_mesh(&format!("{name}.obj"))?;
    for _ in 0..levels {
        mesh = shapes::subdivide(&mesh);
    }
    let chi = mesh.euler_characteristic();
    let sign = if chi > 0 { 1 } else { -1 };
    let sings = spread_out(&mesh, 4 * chi.unsigned_abs() as usize).into_iter().map(|v| (v, sign)).collect();
    Some((mesh, RosySpec::new(4, sings)))
}

fn peers(name: &str) -> Option<(SurfaceMesh, RosySpec)> {
    let mesh = load_shared_mesh(&format!("{name}.obj"))?;
    let path = shared_file(&format!("peers/{name}.sings"))?;
    let sings = read_sings(&path, Some(&mesh)).expect("peers spec reads");
    Some((mesh, RosySpec::new(sings.n, sings.singularities)))
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let which = args.first().map_or("torus", String::as_str);
    let mode = args.get(1).map_or("design", String::as_str);
    let reps: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let threads: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let par = if threads == 1 { faer::Par::Seq } else { faer::Par::rayon(threads) };
    let (mesh, spec) = match which {
        "torus" => torus(),
        "amphora" => match subdivided("amphora", 3) {
            Some(x) => x,
            None => std::process::exit(2),
        },
        other if other.starts_with("big:") => {
            let mut parts = other["big:".len()..].split(':');
            let (name, levels) = (parts.next().unwrap_or(""), parts.next().and_then(|l| l.parse().ok()).unwrap_or(2));
            match subdivided(name, levels) {
                Some(x) => x,
                None => std::process::exit(2),
            }
        }
        other if other.starts_with("peers:") => match peers(&other["peers:".len()..]) {
            Some(x) => x,
            None => std::process::exit(2),
        },
        other => {
            eprintln!("unknown mesh {other:?}: torus, amphora, peers:NAME or big:NAME:LEVELS");
            std::process::exit(2);
        }
    };
    println!("{which}: {} faces, {} vertices", mesh.num_faces(), mesh.num_vertices());
    if mode == "export" {
        let dir = std::path::PathBuf::from(args.get(2).map_or(".", String::as_str));
        std::fs::create_dir_all(&dir).expect("export folder");
        // `big:botijo:2` is written as `big_botijo_2.obj`.
        let file = which.replace(':', "_");
        io::save(dir.join(format!("{file}.obj")), mesh.positions().as_slice(), &mesh.triangles()).expect("OBJ written");
        let mut sings = format!("{} {}\n", spec.n, spec.singularities.len());
        for (v, k) in &spec.singularities {
            sings.push_str(&format!("{} {k}\n", v.0));
        }
        std::fs::write(dir.join(format!("{file}.sings")), sings).expect("spec written");
        return;
    }
    if mode == "cholesky" {
        cholesky(&mesh, reps, par);
        return;
    }
    let mut options = DesignOptions::default();
    options.newton = options.newton.with_parallelism(par);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads.max(1)).build().expect("a thread pool");
    pool.install(|| designs(&mesh, &spec, &options, reps));
}

/// The process's resident and peak resident memory now (`/proc/self/status`; empty where there is
/// none), for the progress lines: where the peak of a large design is.
fn resident() -> String {
    let Ok(status) = std::fs::read_to_string("/proc/self/status") else { return String::new() };
    let field = |name: &str| {
        status.lines().find_map(|l| l.strip_prefix(name)).and_then(|v| v.split_whitespace().next()?.parse::<u64>().ok())
    };
    match (field("VmRSS:"), field("VmHWM:")) {
        (Some(now), Some(peak)) => format!("{}/{} MiB", now / 1024, peak / 1024),
        _ => String::new(),
    }
}

/// `reps` designs, each timed stage by stage.
fn designs(mesh: &SurfaceMesh, spec: &RosySpec, options: &DesignOptions, reps: usize) {
    for rep in 0..reps.max(1) {
        let start = Instant::now();
        let d = design_with(mesh, spec, options, |m| {
            println!("  {:7.2} s  {:>9}  {m}", start.elapsed().as_secs_f64(), resident());
        })
        .expect("design");
        let wall = start.elapsed().as_secs_f64();
        let t = &d.timings;
        println!(
            "rep {rep}: wall {wall:.4} s | metric {:.4} s, basis {:.4} s, compensation {:.4} s, field {:.4} s | \
             source {:?}, exact {}, rounds {}",
            t.metric,
            t.basis,
            t.compensation,
            t.field,
            d.source,
            d.is_exact(),
            d.rounds
        );
    }
}

/// Symbolic analysis, numeric factorization and one solve of the cotan Laplacian (pinned at
/// vertex 0), each timed on its own, with parallelism `par`.
fn cholesky(mesh: &SurfaceMesh, reps: usize, par: faer::Par) {
    println!("parallelism {par:?}");
    let angles = intrinsic::corner_angles(mesh, &mesh.edge_lengths()).expect("valid triangles");
    let mut pattern = LaplacianPattern::new(mesh);
    pattern.fill(&intrinsic::cotan_weights(mesh, &angles));
    let rhs: Vec<f64> = (0..mesh.num_vertices()).map(|i| (i as f64).sin()).collect();
    for rep in 0..reps.max(1) {
        let t = Instant::now();
        let mut solver =
            SpdSolver::new(pattern.matrix().symbolic(), &[0]).expect("square pattern").with_parallelism(par);
        let symbolic = t.elapsed().as_secs_f64();
        let t = Instant::now();
        solver.factorize_values(pattern.values()).expect("positive definite");
        let numeric = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let x = solver.solve(&rhs).expect("factorized");
        let solve = t.elapsed().as_secs_f64();
        std::hint::black_box(x);
        // A Newton iteration's refactorization: same solver, new values.
        let t = Instant::now();
        solver.factorize_values(pattern.values()).expect("positive definite");
        let again = t.elapsed().as_secs_f64();
        println!(
            "rep {rep}: symbolic {symbolic:.3} s, numeric {numeric:.3} s, solve {solve:.3} s, numeric again {again:.3} s"
        );
    }
}
