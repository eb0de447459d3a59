//! What makes an extracted mesh not the remesh Theorem 3.5 promises: [`validate`] counts from the
//! face list alone (not from the extraction's bookkeeping) and names the first element that
//! breaks the promise — a closed, consistently oriented manifold of the input's Euler
//! characteristic, every face with the lattice's number of sides, each cone's output vertex at
//! its input vertex's position with valence `order − k` (curvature `k · 2π/order`), and the
//! regular valence everywhere else. The pipeline refuses such an output rather than return it.

use crate::extract::{EdgeCounts, PolyMesh};
use crate::flat::SurfaceMap;
use crate::lattice::Lattice;
use metrosy_mesh::{SurfaceMesh, VertexId};
use std::collections::{HashMap, HashSet};

/// The first way an output breaks the promise (module docs).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OutputProblem {
    /// An edge in another number of faces than two.
    #[error("output edge {a}–{b} is in {uses} faces, not 2")]
    EdgeUses {
        /// One end (output vertex index).
        a: u32,
        /// The other end.
        b: u32,
        /// Faces it is in.
        uses: usize,
    },
    /// Two faces walk the same edge the same way.
    #[error("output edge {a}→{b} is walked the same way by two faces")]
    Misoriented {
        /// Tail (output vertex index).
        a: u32,
        /// Head.
        b: u32,
    },
    /// A face with another number of sides than the lattice's.
    #[error("output face {face} has {sides} sides, not {expected}")]
    FaceSides {
        /// The face's index.
        face: usize,
        /// Its sides.
        sides: usize,
        /// The lattice's.
        expected: usize,
    },
    /// Another Euler characteristic than the input's.
    #[error("the output's Euler characteristic is {got}, the input's {expected}")]
    EulerCharacteristic {
        /// The output's.
        got: i64,
        /// The input's.
        expected: i64,
    },
    /// A cone with no output vertex on it.
    #[error("no output vertex lies on the cone at {vertex}")]
    ConeMissing {
        /// The cone's input vertex.
        vertex: VertexId,
    },
    /// A cone whose output vertex is not where its input vertex is (more than 1e-9 of the input's
    /// bounding-box diagonal away).
    #[error("the output vertex on the cone at {vertex} lies {distance:e} from it")]
    ConeOffVertex {
        /// The cone's input vertex.
        vertex: VertexId,
        /// The distance, in the mesh's units.
        distance: f64,
    },
    /// A cone whose output vertex has another valence than `order − k`.
    #[error("the cone at {vertex} (k = {k}) has valence {valence} in the output, not {expected}")]
    ConeValence {
        /// The cone's input vertex.
        vertex: VertexId,
        /// Its curvature in lattice steps.
        k: i32,
        /// Its output vertex's valence.
        valence: usize,
        /// `order − k`.
        expected: i64,
    },
    /// An output vertex that is no cone and has another valence than the regular one.
    #[error("output vertex {vertex} is not on a cone and has valence {valence}, not {expected}")]
    Irregular {
        /// The output vertex's index.
        vertex: u32,
        /// Its valence.
        valence: usize,
        /// The lattice's regular valence.
        expected: u32,
    },
}

/// Checks `out`, a remesh of `input` with `cones` whose points `surface` placed, against the
/// promise (module docs); a cone's position is checked where the map says where the cone's vertex
/// lies ([`SurfaceMap::vertex`]: the maps onto the input surface do).
pub fn validate(
    out: &PolyMesh,
    input: &SurfaceMesh,
    cones: &[(VertexId, i32)],
    lattice: Lattice,
    surface: &dyn SurfaceMap,
) -> Result<(), OutputProblem> {
    let euler_characteristic = input.euler_characteristic();
    let tolerance = 1e-9 * input.bounding_diagonal();
    if let Some((face, f)) = out.faces.iter().enumerate().find(|(_, f)| f.len() != lattice.face_sides()) {
        return Err(OutputProblem::FaceSides { face, sides: f.len(), expected: lattice.face_sides() });
    }
    let EdgeCounts { uses, walked_twice, valence } = out.edge_counts();
    if let Some(&(a, b)) = walked_twice.first() {
        return Err(OutputProblem::Misoriented { a, b });
    }
    let mut bad: Vec<(&(u32, u32), &usize)> = uses.iter().filter(|e| *e.1 != 2).collect();
    bad.sort();
    if let Some(&(&(a, b), &uses)) = bad.first() {
        return Err(OutputProblem::EdgeUses { a, b, uses });
    }
    let got = valence.len() as i64 - uses.len() as i64 + out.faces.len() as i64;
    if got != euler_characteristic {
        return Err(OutputProblem::EulerCharacteristic { got, expected: euler_characteristic });
    }
    // The output vertex on each input vertex (the first, as the output lists them), once for all
    // cones rather than a search of the output per cone.
    let mut output_of: HashMap<VertexId, usize> = HashMap::new();
    for (o, w) in out.on_vertex.iter().enumerate() {
        if let Some(w) = *w {
            output_of.entry(w).or_insert(o);
        }
    }
    let mut on_cone: HashSet<u32> = HashSet::new();
    for &(vertex, k) in cones.iter().filter(|c| c.1 != 0) {
        let Some(&o) = output_of.get(&vertex) else {
            return Err(OutputProblem::ConeMissing { vertex });
        };
        if let (Some(at), Some(p)) = (surface.vertex(vertex), out.positions.get(o)) {
            let distance = (p - at).norm();
            if distance.is_nan() || distance > tolerance {
                return Err(OutputProblem::ConeOffVertex { vertex, distance });
            }
        }
        let o = o as u32;
        on_cone.insert(o);
        let (got, expected) = (valence.get(&o).copied().unwrap_or(0), lattice.cone_valence(k));
        if got as i64 != expected {
            return Err(OutputProblem::ConeValence { vertex, k, valence: got, expected });
        }
    }
    let regular = lattice.regular_valence();
    let mut irregular: Vec<(u32, usize)> =
        valence.iter().filter(|e| *e.1 != regular as usize && !on_cone.contains(e.0)).map(|(&v, &d)| (v, d)).collect();
    irregular.sort();
    if let Some(&(vertex, valence)) = irregular.first() {
        return Err(OutputProblem::Irregular { vertex, valence, expected: regular });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy_mesh::FaceId;
    use nalgebra::Point3;

    /// The unit cube's corners, vertex i at the bits of i (x = bit 0, y = bit 1, z = bit 2)
    /// reordered as the quads below number them.
    fn corners() -> Vec<Point3<f64>> {
        [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]
            .iter()
            .map(|c| Point3::new(f64::from(c[0]), f64::from(c[1]), f64::from(c[2])))
            .collect()
    }

    /// The cube as a triangle mesh: the input the quads remesh.
    fn input() -> SurfaceMesh {
        let quads = cube().faces;
        let tris = quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
        SurfaceMesh::new(corners(), tris).unwrap()
    }

    /// A map that knows where the cube's corners are (and places nothing else).
    struct Corners;

    impl SurfaceMap for Corners {
        fn position(&self, face: FaceId, _: [f64; 3]) -> Result<Point3<f64>, crate::RemeshError> {
            Err(crate::RemeshError::Extraction { face, reason: "not used" })
        }
        fn vertex(&self, v: VertexId) -> Option<Point3<f64>> {
            corners().get(v.index()).copied()
        }
    }

    /// A map that does not say where vertices are.
    struct Silent;

    impl SurfaceMap for Silent {
        fn position(&self, face: FaceId, _: [f64; 3]) -> Result<Point3<f64>, crate::RemeshError> {
            Err(crate::RemeshError::Extraction { face, reason: "not used" })
        }
    }

    /// A cube's six quads: a valid remesh of a sphere with 8 cones of k = 1.
    fn cube() -> PolyMesh {
        let faces = vec![
            vec![0, 3, 2, 1],
            vec![4, 5, 6, 7],
            vec![0, 1, 5, 4],
            vec![1, 2, 6, 5],
            vec![2, 3, 7, 6],
            vec![3, 0, 4, 7],
        ];
        PolyMesh {
            positions: corners(),
            faces,
            locations: vec![(FaceId(0), [1.0, 0.0, 0.0]); 8],
            on_vertex: (0..8).map(|i| Some(VertexId(i))).collect(),
            valence: vec![3; 8],
        }
    }

    #[test]
    fn each_broken_promise_is_named() {
        let cones: Vec<(VertexId, i32)> = (0..8).map(|i| (VertexId(i), 1)).collect();
        let (ok, mesh) = (cube(), input());
        assert_eq!(mesh.euler_characteristic(), 2);
        assert_eq!(validate(&ok, &mesh, &cones, Lattice::Square, &Corners), Ok(()));
        let mut moved = cube();
        moved.positions[5].x += 0.25;
        assert_eq!(
            validate(&moved, &mesh, &cones, Lattice::Square, &Corners),
            Err(OutputProblem::ConeOffVertex { vertex: VertexId(5), distance: 0.25 })
        );
        // A map that does not say where its vertices are is not held to the input's positions.
        assert_eq!(validate(&moved, &mesh, &cones, Lattice::Square, &Silent), Ok(()));
        let mut k2 = cones.clone();
        k2[3].1 = 2;
        assert_eq!(
            validate(&ok, &mesh, &k2, Lattice::Square, &Corners),
            Err(OutputProblem::ConeValence { vertex: VertexId(3), k: 2, valence: 3, expected: 2 })
        );
        assert_eq!(
            validate(&ok, &mesh, &cones[..7], Lattice::Square, &Corners),
            Err(OutputProblem::Irregular { vertex: 7, valence: 3, expected: 4 })
        );
        let mut missing = cones.clone();
        missing.push((VertexId(9), 1));
        assert_eq!(
            validate(&ok, &mesh, &missing, Lattice::Square, &Corners),
            Err(OutputProblem::ConeMissing { vertex: VertexId(9) })
        );
        let mut flipped = cube();
        flipped.faces[1].reverse();
        assert!(matches!(
            validate(&flipped, &mesh, &cones, Lattice::Square, &Corners),
            Err(OutputProblem::Misoriented { .. })
        ));
        let mut open = cube();
        open.faces.pop();
        assert_eq!(
            validate(&open, &mesh, &cones, Lattice::Square, &Corners),
            Err(OutputProblem::EdgeUses { a: 0, b: 3, uses: 1 })
        );
        let mut octagon = cube();
        octagon.faces[0].extend([9, 10, 11, 12]);
        assert_eq!(
            validate(&octagon, &mesh, &cones, Lattice::Square, &Corners),
            Err(OutputProblem::FaceSides { face: 0, sides: 8, expected: 4 })
        );
    }
}
