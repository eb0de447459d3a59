//! Flat cone metrics on the shared real meshes: CETM and Ricci flow to 1e-10.

use metrosy_mesh::{SurfaceMesh, VertexId, sampling};
use metrosy_metric::{ConeMetric, ConeSpec, Flips, MetricError, NewtonOptions, ricci_flow, vertex_scaling};
use metrosy_rosy::io::read_sings;
use metrosy_tests::{load_shared_mesh, shared_file};
use std::f64::consts::TAU;

/// `count` well-spread vertices among `candidates` by farthest-point sampling (Euclidean),
/// starting from the first candidate.
fn farthest_points(mesh: &SurfaceMesh, candidates: &[VertexId], count: usize) -> Vec<VertexId> {
    sampling::farthest_points(mesh, candidates, candidates[0], count).unwrap()
}

/// The largest corner angle of the faces around every vertex.
fn largest_one_ring_angle(mesh: &SurfaceMesh) -> Vec<f64> {
    let angles = metrosy_mesh::intrinsic::corner_angles(mesh, &mesh.edge_lengths()).unwrap();
    mesh.vertices()
        .map(|v| mesh.vertex_faces(v).flat_map(|f| mesh.face_halfedges(f)).map(|h| angles[h]).fold(0.0, f64::max))
        .collect()
}

/// Vertices whose one-ring triangles are all acute: a cone there does not start next to a
/// triangle that is already close to its triangle inequality.
fn acute_vertices(mesh: &SurfaceMesh) -> Vec<VertexId> {
    let largest = largest_one_ring_angle(mesh);
    mesh.vertices().filter(|v| largest[v.index()] < 1.5).collect()
}

/// Checks a converged metric: residual, every triangle, Gauss–Bonnet, cones.
fn check(mesh: &SurfaceMesh, spec: &ConeSpec, metric: &ConeMetric) {
    assert!(metric.max_residual <= 1e-10, "residual {:e}", metric.max_residual);
    metric.check_triangles(mesh).unwrap();
    let total: f64 = metric.curvature.as_slice().iter().sum();
    assert!((total - TAU * mesh.euler_characteristic() as f64).abs() < 1e-8);
    for (v, &k) in metric.curvature.iter() {
        assert!((k - spec.target()[v]).abs() <= 1e-10, "{v}: {k} vs {}", spec.target()[v]);
    }
}

/// What a solver did: converged (and checked), or stopped with the typed error that names the
/// faces blocking it (the target needs another triangulation: Ricci flow, or vertex scaling
/// with [`Flips::None`]).
#[derive(Debug, PartialEq)]
enum Outcome {
    Converged,
    NeedsFlips,
}

fn run(
    name: &str,
    solver: &str,
    mesh: &SurfaceMesh,
    spec: &ConeSpec,
    result: Result<ConeMetric, MetricError>,
) -> Outcome {
    match result {
        Ok(metric) => {
            println!("{name}: {solver} converged in {} iterations to {:e}", metric.iterations, metric.max_residual);
            check(mesh, spec, &metric);
            Outcome::Converged
        }
        Err(MetricError::DegenerateTriangles { faces, residual, iterations }) => {
            println!("{name}: {solver} blocked after {iterations} iterations at {residual:e} by faces {faces:?}");
            assert!(!faces.is_empty() && residual > 1e-10);
            assert!(faces.iter().all(|f| f.index() < mesh.num_faces()));
            Outcome::NeedsFlips
        }
        Err(e) => panic!("{name}: {solver}: {e}"),
    }
}

/// Vertex scaling (with the default intrinsic Delaunay flips) and Ricci flow (which never flips).
fn solve_both(name: &str, mesh: &SurfaceMesh, spec: &ConeSpec) -> [Outcome; 2] {
    let lengths = mesh.edge_lengths();
    let options = NewtonOptions::default();
    [
        run(name, "CETM", mesh, spec, vertex_scaling(mesh, &lengths, spec, &options)),
        run(name, "Ricci flow", mesh, spec, ricci_flow(mesh, &lengths, spec, &options)),
    ]
}

const CONVERGED: [Outcome; 2] = [Outcome::Converged, Outcome::Converged];

#[test]
fn spot_eight_cones_of_index_one_quarter() {
    let Some(mesh) = load_shared_mesh("spot_low.obj") else { return };
    let all: Vec<_> = mesh.vertices().collect();
    let cones: Vec<_> = farthest_points(&mesh, &all, 8).into_iter().map(|v| (v, 1)).collect();
    let spec = ConeSpec::from_cones(&mesh, &cones, 4).unwrap();
    assert_eq!(solve_both("spot_low", &mesh, &spec), CONVERGED);
}

#[test]
fn fertility_twenty_four_cones_of_index_minus_one_quarter() {
    let Some(mesh) = load_shared_mesh("fertility_9k.obj") else { return };
    let cones: Vec<_> = farthest_points(&mesh, &acute_vertices(&mesh), 24).into_iter().map(|v| (v, -1)).collect();
    let spec = ConeSpec::from_cones(&mesh, &cones, 4).unwrap();
    assert_eq!(solve_both("fertility_9k (acute one-rings)", &mesh, &spec), CONVERGED);
}

#[test]
fn fertility_cones_at_extremities_need_flips() {
    let Some(mesh) = load_shared_mesh("fertility_9k.obj") else { return };
    // Farthest-point sampling over all vertices puts cones at the tips, where the one-rings
    // have obtuse triangles (up to 138°): a cone angle of 5π/2 there pushes one of them past
    // its triangle inequality. On the input triangulation (no flips) CETM must stop with the
    // typed error naming that face; with intrinsic Delaunay flips (the default) it converges
    // (Ricci flow, which never flips, may or may not get through).
    let all: Vec<_> = mesh.vertices().collect();
    let cones: Vec<_> = farthest_points(&mesh, &all, 24).into_iter().map(|v| (v, -1)).collect();
    let spec = ConeSpec::from_cones(&mesh, &cones, 4).unwrap();
    let [cetm, _] = solve_both("fertility_9k (extremities)", &mesh, &spec);
    assert_eq!(cetm, Outcome::Converged);
    let no_flips = NewtonOptions::default().with_flips(Flips::None);
    let fixed = vertex_scaling(&mesh, &mesh.edge_lengths(), &spec, &no_flips);
    assert_eq!(run("fertility_9k (extremities, no flips)", "CETM", &mesh, &spec, fixed), Outcome::NeedsFlips);
}

#[test]
fn amphora_single_cone_of_curvature_minus_four_pi() {
    let Some(mesh) = load_shared_mesh("amphora.obj") else { return };
    assert_eq!(mesh.euler_characteristic(), -2);
    // K̂ = 2πχ = −4π at one vertex (index −2, the paper's single singularity): a cone angle of
    // 6π, which needs at least 7 corners below π. Try the six valence-10 vertices (best shaped
    // one-ring first): vertex scaling flips edges and converges for every placement; Ricci flow
    // keeps the input triangulation, so some placements block it at a triangle (typed error
    // naming it), and it must converge for at least one of them.
    let largest = largest_one_ring_angle(&mesh);
    let mut candidates: Vec<_> = mesh.vertices().filter(|&v| mesh.valence(v) == 10).collect();
    candidates.sort_by(|a, b| largest[a.index()].total_cmp(&largest[b.index()]));
    assert!(!candidates.is_empty());
    let placements = candidates.len();
    let mut converged = [0, 0];
    for v in candidates {
        let spec = ConeSpec::from_cones(&mesh, &[(v, -8)], 4).unwrap();
        let outcome = solve_both(&format!("amphora (cone at {v})"), &mesh, &spec);
        for (c, o) in converged.iter_mut().zip(&outcome) {
            *c += usize::from(*o == Outcome::Converged);
        }
    }
    println!("amphora: CETM converged for {} placements, Ricci flow for {}", converged[0], converged[1]);
    assert!(converged[0] >= 1 && converged[1] >= 1);
    assert_eq!(converged[0], placements, "vertex scaling with flips converges for every placement");
}

#[test]
fn rocker_arm_flat_torus() {
    let Some(mesh) = load_shared_mesh("rocker_arm_1250.obj") else { return };
    let spec = ConeSpec::from_cones(&mesh, &[], 4).unwrap();
    assert_eq!(solve_both("rocker_arm_1250", &mesh, &spec), CONVERGED);
}

#[test]
fn shared_corner_specs() {
    for (mesh_name, spec_name) in
        [("bimba_1k.obj", "specs/bimba_1k_corners.sings"), ("venus_100k.obj", "specs/venus_100k_corners.sings")]
    {
        let (Some(mesh), Some(spec_path)) = (load_shared_mesh(mesh_name), shared_file(spec_name)) else { return };
        let sings = read_sings(&spec_path, Some(&mesh)).unwrap();
        let spec = ConeSpec::from_cones(&mesh, &sings.singularities, sings.n).unwrap();
        // Eight index-1/4 cones at the vertices nearest the bounding-box corners: extremities
        // where, as on fertility, a triangle next to the cones is pushed past its triangle
        // inequality (bimba_1k: face 1090; venus_100k also has input caps with corner angles
        // near 170°). Vertex scaling flips edges and converges; Ricci flow, on the input
        // triangulation, may stop with the typed error naming the face (it does on both
        // today): `solve_both` checks that it is that error or a converged, checked metric.
        let outcome = solve_both(mesh_name, &mesh, &spec);
        println!("{mesh_name} corners: {outcome:?}");
        assert_eq!(outcome[0], Outcome::Converged, "{mesh_name}: vertex scaling with flips");
    }
}
