//! Designs a field for a mesh and a `.sings` spec and prints what came out:
//! `cargo run --release -p metrosy-rosy --example design_sings -- MESH SINGS [flat_cone|linear_scaling|input]`.

use metrosy_mesh::io;
use metrosy_rosy::{DesignOptions, MetricSource, RosySpec, design_with, io as rosy_io};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let mesh = io::load(&args[1])?;
    let sings = rosy_io::read_sings(&args[2], Some(&mesh))?;
    let source = match args.get(3).map(String::as_str) {
        Some("input") => MetricSource::Input,
        Some("linear_scaling") => MetricSource::LinearScaling,
        _ => MetricSource::FlatCone,
    };
    let spec = RosySpec::new(sings.n, sings.singularities.clone()).with_source(source);
    let d = design_with(&mesh, &spec, &DesignOptions::default(), |m| eprintln!("  {m}"))?;
    println!(
        "source {:?} (fallback: {:?}), status {:?}, max|ω| {:.4} (π/N {:.4}), moved max {:.4} mean {:.2e}, rounds {}, forced {}",
        d.source,
        d.fallback,
        d.status(),
        d.max_omega,
        std::f64::consts::PI / f64::from(sings.n),
        d.moved.0,
        d.moved.1,
        d.rounds,
        d.forced.len()
    );
    println!("comparison: {:?}", d.comparison);
    for s in &d.spread {
        println!(
            "spread: vertex {} k {} over {:?} ({} rings), measured {}",
            s.ball.vertex.0, s.ball.k, s.ball.distribution, s.ball.rings, s.measured
        );
    }
    for l in &d.loops {
        println!("loop {} len {}: target {} measured {:?}", l.kind, l.dual_loop.len(), l.target, l.measured);
    }
    println!("timings {:?}", d.timings);
    Ok(())
}
