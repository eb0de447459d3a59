//! Extraction on the regression shapes; counts made here from the output face list only.

mod common;

use metrosy_mesh::{FaceId, SurfaceMesh, VertexId, shapes};
use metrosy_remesh::extract::{ExtractOptions, PolyMesh, extract};
use metrosy_remesh::quantize::{QuantizeOptions, quantize};
use metrosy_remesh::{FlatTriangulation, InputSurface, Lattice};
use std::collections::{BTreeMap, HashMap};

fn remesh(mesh: &SurfaceMesh, lattice: Lattice, cones: &[(VertexId, i32)], faces: f64) -> PolyMesh {
    let (layout, vs, h) = common::layout_for(mesh, lattice, cones, faces);
    let q = quantize(mesh, &layout, &vs, &QuantizeOptions::default().with_size(h)).unwrap();
    extract(mesh, &layout, &q, &vs, &InputSurface::new(mesh), &ExtractOptions::default()).unwrap()
}

/// Counts from the face list alone: V − E + F, edge uses (2 each: closed and manifold), the
/// valence histogram (distinct neighbours), face sizes.
struct Counts {
    euler: i64,
    valences: BTreeMap<usize, usize>,
    sides: BTreeMap<usize, usize>,
}

fn count(p: &PolyMesh) -> Counts {
    let mut uses: HashMap<(u32, u32), usize> = HashMap::new();
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    let mut sides = BTreeMap::new();
    for f in &p.faces {
        *sides.entry(f.len()).or_insert(0) += 1;
        for i in 0..f.len() {
            let (a, b) = (f[i], f[(i + 1) % f.len()]);
            assert_ne!(a, b, "degenerate edge in a face");
            *uses.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            *directed.entry((a, b)).or_insert(0) += 1;
        }
    }
    assert!(uses.values().all(|&u| u == 2), "an edge is not used by exactly two faces");
    assert!(directed.values().all(|&u| u == 1), "inconsistent orientation");
    let mut nbrs: HashMap<u32, std::collections::BTreeSet<u32>> = HashMap::new();
    for &(a, b) in uses.keys() {
        nbrs.entry(a).or_default().insert(b);
        nbrs.entry(b).or_default().insert(a);
    }
    let used_vertices = nbrs.len();
    let mut valences = BTreeMap::new();
    for n in nbrs.values() {
        *valences.entry(n.len()).or_insert(0) += 1;
    }
    Counts { euler: used_vertices as i64 - uses.len() as i64 + p.faces.len() as i64, valences, sides }
}

#[test]
fn flat_torus_gives_a_regular_grid() {
    let t = shapes::torus(3.0, 1.0, 48, 16);
    let p = remesh(&t, Lattice::Square, &[], 200.0);
    let c = count(&p);
    println!("torus: {:?} {:?}", c.valences, c.sides);
    assert_eq!(c.euler, 0);
    assert_eq!(c.valences.keys().copied().collect::<Vec<_>>(), vec![4]);
    assert_eq!(c.sides.keys().copied().collect::<Vec<_>>(), vec![4]);
}

#[test]
fn eight_quarter_cones_give_a_subdivided_cube() {
    let (m, cones) = common::cube_cones(3);
    let spec: Vec<_> = cones.iter().map(|&v| (v, 1)).collect();
    for faces in [96.0, 600.0] {
        let p = remesh(&m, Lattice::Square, &spec, faces);
        let c = count(&p);
        println!("cube {faces}: {} faces, {:?} {:?}", p.faces.len(), c.valences, c.sides);
        assert_eq!(c.euler, 2);
        assert_eq!(c.sides.keys().copied().collect::<Vec<_>>(), vec![4]);
        assert_eq!(c.valences.get(&3), Some(&8));
        assert_eq!(c.valences.keys().copied().collect::<Vec<_>>(), vec![3, 4]);
    }
}

#[test]
fn octahedron_and_icosahedron_cones_give_subdivided_polyhedra() {
    let (m, cones) = common::octahedron_cones(3);
    let spec: Vec<_> = cones.iter().map(|&v| (v, 2)).collect();
    let p = remesh(&m, Lattice::Triangular, &spec, 200.0);
    let c = count(&p);
    println!("octahedron: {} faces, {:?} {:?}", p.faces.len(), c.valences, c.sides);
    assert_eq!(c.euler, 2);
    assert_eq!(c.sides.keys().copied().collect::<Vec<_>>(), vec![3]);
    assert_eq!(c.valences.get(&4), Some(&6));
    assert_eq!(c.valences.keys().copied().collect::<Vec<_>>(), vec![4, 6]);

    let (m, cones) = common::icosahedron_cones(3);
    let spec: Vec<_> = cones.iter().map(|&v| (v, 1)).collect();
    let p = remesh(&m, Lattice::Triangular, &spec, 320.0);
    let c = count(&p);
    println!("icosahedron: {} faces, {:?} {:?}", p.faces.len(), c.valences, c.sides);
    assert_eq!(c.euler, 2);
    assert_eq!(c.sides.keys().copied().collect::<Vec<_>>(), vec![3]);
    assert_eq!(c.valences.get(&5), Some(&12));
    assert_eq!(c.valences.keys().copied().collect::<Vec<_>>(), vec![5, 6]);
}

/// A surface map that is not the input's: the plug-in point of an intrinsic triangulation's
/// point location.
struct Shifted<'a>(InputSurface<'a>);

impl metrosy_remesh::SurfaceMap for Shifted<'_> {
    fn position(
        &self,
        face: FaceId,
        bary: [f64; 3],
    ) -> Result<metrosy_mesh::nalgebra::Point3<f64>, metrosy_remesh::RemeshError> {
        Ok(self.0.position(face, bary)? + metrosy_mesh::nalgebra::Vector3::new(0.0, 0.0, 5.0))
    }
}

#[test]
fn remesh_flat_places_points_through_the_given_surface_map() {
    use metrosy_remesh::SurfaceMap as _;
    let (m, cones) = common::cube_cones(3);
    let spec: Vec<_> = cones.iter().map(|&v| (v, 1)).collect();
    let (cone_spec, _) = Lattice::Square.spec_from_sings(&m, 4, &spec).unwrap();
    let flat = FlatTriangulation::on_input(&m, &cone_spec, 1e-9).unwrap();
    let options =
        metrosy_remesh::RemeshOptions::default().with_size(metrosy_remesh::Size::Faces(150)).with_hausdorff_samples(0);
    let map = Shifted(InputSurface::new(&m));
    let r = metrosy_remesh::remesh_flat(&m, flat, &map, &spec, &options).unwrap();
    let c = count(&r.mesh);
    assert_eq!(c.valences.get(&3), Some(&8));
    for (p, &(f, b)) in r.mesh.positions.iter().zip(&r.mesh.locations) {
        assert!((p - map.position(f, b).unwrap()).norm() < 1e-12);
        assert!((p.z - InputSurface::new(&m).position(f, b).unwrap().z - 5.0).abs() < 1e-12);
        assert!(b.iter().all(|&x| x >= -1e-12) && (b.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn negative_cones_get_valence_five_on_quads_and_seven_on_triangles() {
    // Ten cones of +π/2 and two of −π/2 (Σ = 4π): valence 3 at the ten, 5 at the two.
    let (m, ico) = common::icosahedron_cones(3);
    let spec: Vec<_> = ico.iter().enumerate().map(|(i, &v)| (v, if i < 2 { -1 } else { 1 })).collect();
    let p = remesh(&m, Lattice::Square, &spec, 800.0);
    let c = count(&p);
    println!("quads ±: {} faces, {:?}", p.faces.len(), c.valences);
    assert_eq!(c.euler, 2);
    assert_eq!(c.valences.get(&3), Some(&10));
    assert_eq!(c.valences.get(&5), Some(&2));
    assert_eq!(c.valences.keys().copied().collect::<Vec<_>>(), vec![3, 4, 5]);
    // Triangles: thirteen cones of +π/3 and one of −π/3 (Σ k = 12): valence 5 at the thirteen, 7 at
    // the one.
    let (m, ico) = common::icosahedron_cones(3);
    let extra = common::nearest_vertices(
        &m,
        &[metrosy_mesh::nalgebra::Vector3::new(0.3, 0.2, 1.0), metrosy_mesh::nalgebra::Vector3::new(-0.4, 0.9, -0.3)],
    );
    let mut spec: Vec<_> = ico.iter().map(|&v| (v, 1)).collect();
    assert!(extra.iter().all(|v| !ico.contains(v)) && extra[0] != extra[1]);
    spec.push((extra[0], 1));
    spec.push((extra[1], -1));
    let p = remesh(&m, Lattice::Triangular, &spec, 1000.0);
    let c = count(&p);
    println!("triangles ±: {} faces, {:?}", p.faces.len(), c.valences);
    assert_eq!(c.euler, 2);
    assert_eq!(c.valences.get(&5), Some(&13));
    assert_eq!(c.valences.get(&7), Some(&1));
    assert_eq!(c.valences.keys().copied().collect::<Vec<_>>(), vec![5, 6, 7]);
}

/// A cone of 3π/2 would be a vertex of valence 1 in a quad remesh (and of 5π/3 one of valence 1
/// in a triangle remesh): refused with the vertex named, before anything is solved.
#[test]
fn a_cone_of_valence_below_two_is_refused() {
    let mesh = shapes::icosphere(2);
    for (lattice, k) in [(Lattice::Square, 3), (Lattice::Triangular, 5)] {
        let n = lattice.order();
        // Σ k = nχ = 2n: the rest on cones of k = 1.
        let mut cones = vec![(VertexId(0), k)];
        cones.extend((1..=(2 * n as i32 - k)).map(|i| (VertexId(7 * i as u32), 1)));
        let (spec, _) = lattice.spec_from_sings(&mesh, n, &cones).unwrap();
        let options = metrosy_remesh::RemeshOptions::default().with_lattice(lattice);
        match metrosy_remesh::remesh(&mesh, &spec, &options) {
            Err(metrosy_remesh::RemeshError::ConeValence { vertex, k: got, valence }) => {
                assert_eq!((vertex, got, valence), (VertexId(0), k, 1));
            }
            other => panic!("{lattice:?}: {:?}", other.map(|r| r.measures)),
        }
    }
}
