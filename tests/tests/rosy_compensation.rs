//! Least-norm rotation compensation on the 3D connection of real meshes with the shared specs
//! (DESIGN §3.4, §3.4a): every constraint is met; at every vertex whose edges all turn by less
//! than π/N the compensated parallel field has exactly the prescribed index, so every excess
//! singularity sits at an edge that breaks the π/N bound.

use metrosy_mesh::nalgebra::Point3;
use metrosy_mesh::{SurfaceMesh, VertexId};
use metrosy_rosy::compensation::{BoundOptions, bounded_compensation, compensation, vertex_targets};
use metrosy_rosy::forced::forced_vertices;
use metrosy_rosy::index::vertex_indices;
use metrosy_rosy::io::read_sings;
use metrosy_rosy::propagate::{PropagationOptions, parallel_field};
use metrosy_rosy::{MetricView, TopologyReport};
use metrosy_tests::{load_shared_mesh, shared_file, shared_file_if_present};
use std::f64::consts::PI;

/// The vertices nearest the 8 corners of the bounding box, each with index +1/4.
fn corner_spec(mesh: &SurfaceMesh) -> Vec<(VertexId, i32)> {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in mesh.positions().as_slice() {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
    let mut spec: Vec<(VertexId, i32)> = (0..8)
        .map(|c| {
            let q = Point3::new([lo[0], hi[0]][c & 1], [lo[1], hi[1]][(c >> 1) & 1], [lo[2], hi[2]][c >> 2]);
            let d = |v: VertexId| (mesh.position(v) - q).norm();
            (mesh.vertices().min_by(|&a, &b| d(a).total_cmp(&d(b))).unwrap(), 1)
        })
        .collect();
    spec.sort();
    spec.dedup();
    spec
}

struct Outcome {
    edges_over: usize,
    excess: usize,
    forced: usize,
}

/// The shared mesh `{name}.obj` and its corner spec: the shared `specs/{name}_corners.sings`
/// where there is one (bimba_1k, venus_100k), else [`corner_spec`] (said on stderr).
fn mesh_and_spec(name: &str) -> Option<(SurfaceMesh, Vec<(VertexId, i32)>)> {
    let mesh = load_shared_mesh(&format!("{name}.obj"))?;
    let spec = match shared_file_if_present(&format!("specs/{name}_corners.sings")) {
        Some(p) => read_sings(&p, Some(&mesh)).unwrap().singularities,
        None => {
            eprintln!("{name}: no shared corner spec, the vertices nearest the bounding-box corners instead");
            corner_spec(&mesh)
        }
    };
    Some((mesh, spec))
}

fn run(name: &str) -> Option<Outcome> {
    let (mesh, spec) = mesh_and_spec(name)?;
    assert_eq!(spec.len(), 8);
    let n = 4;
    let limit = PI / n as f64;
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let targets = vertex_targets(&mesh, &metric, n, &spec).unwrap();
    let comp = compensation(&mesh, &targets, &[]).unwrap();
    assert!(comp.residual < 1e-9, "{name}: residual {}", comp.residual);
    let rho = metric.connection().compensated(&comp.omega);
    let p = parallel_field(&mesh, &rho, n, &PropagationOptions::default()).unwrap();
    let report = TopologyReport::new(&mesh, &p.field, &metric).unwrap();
    assert!(report.poincare_hopf_holds());
    let k = vertex_indices(&mesh, &p.field, &metric).unwrap();
    let mut want = mesh.vertex_data(0);
    for &(v, kv) in &spec {
        want[v] = kv;
    }
    for v in mesh.vertices() {
        let bounded = mesh.incoming(v).all(|h| comp.omega[h].abs() < limit);
        if bounded {
            assert_eq!(k.k[v], Some(want[v]), "{name}: {v} has all |ω| < π/N but the wrong index");
        }
    }
    let cmp = report.compare(&spec);
    if comp.fits(n) {
        assert!(cmp.is_exact(), "{name}: {cmp:?}");
    }
    let edges_over = mesh.edges().filter(|&e| comp.omega[mesh.edge_halfedge(e)].abs() >= limit).count();
    let forced = forced_vertices(&mesh, &metric, n, &spec).unwrap();
    for f in &forced {
        // A forced vertex cannot have its index read from its ring: an edge there breaks π/N.
        assert!(mesh.incoming(f.vertex).any(|h| comp.omega[h].abs() >= limit));
    }
    Some(Outcome { edges_over, excess: cmp.excess.len() + cmp.wrong.len(), forced: forced.len() })
}

#[test]
fn bunny_is_exact() {
    let Some(o) = run("bunny") else { return };
    assert_eq!((o.edges_over, o.excess, o.forced), (0, 0, 0));
}

/// DESIGN §3.4a measured on bimba_1k: the least-norm ω turns 4 edges beyond π/4 and leaves 7
/// excess singularities; no vertex is forced (an exact field exists).
#[test]
fn bimba_least_norm_breaks_the_bound_as_documented() {
    let Some(o) = run("bimba_1k") else { return };
    assert_eq!((o.edges_over, o.excess, o.forced), (4, 7, 0));
}

/// DESIGN §3.4a: venus_100k has three forced vertices.
#[test]
fn venus_has_three_forced_vertices() {
    let Some(o) = run("venus_100k") else { return };
    assert_eq!(o.forced, 3);
    assert!(o.excess > 0);
}

/// DESIGN §3.4a: on bimba_1k an exact field exists; reweighting pushes every |ω| under π/N
/// with the same constraints, and then the field has exactly the 8 singularities.
#[test]
fn bimba_bounded_compensation_is_exact() {
    let Some(mesh) = load_shared_mesh("bimba_1k.obj") else { return };
    let Some(spec_path) = shared_file("specs/bimba_1k_corners.sings") else { return };
    let spec = read_sings(&spec_path, Some(&mesh)).unwrap().singularities;
    let n = 4;
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let targets = vertex_targets(&mesh, &metric, n, &spec).unwrap();
    let b = bounded_compensation(&mesh, &targets, &[], &BoundOptions::for_order(n)).unwrap();
    assert!(b.compensation.residual < 1e-9);
    assert!(b.within_bound, "max |ω| = {} after {} rounds", b.compensation.max_abs, b.rounds);
    assert!(b.rounds > 0 && !b.reweighted.is_empty());
    let rho = metric.connection().compensated(&b.compensation.omega);
    let p = parallel_field(&mesh, &rho, n, &PropagationOptions::default()).unwrap();
    let report = TopologyReport::new(&mesh, &p.field, &metric).unwrap();
    let cmp = report.compare(&spec);
    assert!(cmp.is_exact(), "{cmp:?}");
}

struct Bounded {
    mesh: SurfaceMesh,
    spec: Vec<(VertexId, i32)>,
    forced: Vec<VertexId>,
    cmp: metrosy_rosy::report::Comparison,
    fits: bool,
}

fn bounded(name: &str) -> Option<Bounded> {
    let (mesh, spec) = mesh_and_spec(name)?;
    let n = 4;
    let metric = MetricView::of_embedding(&mesh).unwrap();
    let targets = vertex_targets(&mesh, &metric, n, &spec).unwrap();
    let b = bounded_compensation(&mesh, &targets, &[], &BoundOptions::for_order(n)).unwrap();
    assert!(b.compensation.residual < 1e-9, "{name}: residual {}", b.compensation.residual);
    let rho = metric.connection().compensated(&b.compensation.omega);
    let p = parallel_field(&mesh, &rho, n, &PropagationOptions::default()).unwrap();
    let report = TopologyReport::new(&mesh, &p.field, &metric).unwrap();
    let cmp = report.compare(&spec);
    let forced: Vec<VertexId> = forced_vertices(&mesh, &metric, n, &spec).unwrap().iter().map(|f| f.vertex).collect();
    let fits = b.compensation.fits(n);
    Some(Bounded { mesh, spec, forced, cmp, fits })
}

/// spot_low: the least-norm ω breaks π/4 and leaves excess singularities; the bounded one fits.
#[test]
fn spot_bounded_compensation_is_exact() {
    let Some(Bounded { forced, cmp, fits, .. }) = bounded("spot_low") else { return };
    assert!(forced.is_empty());
    assert!(fits);
    assert!(cmp.is_exact(), "{cmp:?}");
}

/// venus_100k: what its three forced vertices cannot carry stays in zero-sum clusters within
/// two rings of them; everything else is exact (DESIGN §3.4a).
#[test]
fn venus_bounded_compensation_confines_forced_vertices() {
    let Some(Bounded { mesh, spec, forced, cmp, .. }) = bounded("venus_100k") else { return };
    assert_eq!(forced.len(), 3);
    assert!(cmp.missing.is_empty() && cmp.duplicates.is_empty());
    let mut near: std::collections::BTreeSet<VertexId> = std::collections::BTreeSet::new();
    for &f in &forced {
        near.insert(f);
        for w in mesh.vertex_neighbors(f) {
            near.insert(w);
            near.extend(mesh.vertex_neighbors(w));
        }
    }
    let mut change = 0i64;
    for &(v, k) in &cmp.excess {
        assert!(near.contains(&v), "excess singularity at {v} away from every forced vertex");
        change += k as i64;
    }
    for &(v, want, got) in &cmp.wrong {
        assert!(near.contains(&v), "wrong index at {v} away from every forced vertex");
        change += (got - want) as i64;
    }
    assert_eq!(change, 0, "the clusters do not balance");
    assert!(!cmp.excess.is_empty());
    assert!(spec.iter().all(|(v, _)| !near.contains(v)));
}
