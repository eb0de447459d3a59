//! The seamless layout: the flat triangles developed along a dual spanning tree of the surface cut
//! open ([`Cut`]) into per-corner coordinates, the cut mesh's vertices (one per wedge of corners
//! between cut edges), and one transition per seam arc, `u_left = R^r u_right + t`.
//!
//! Unfolding places each face's third corner on the left of the shared edge with the metric's
//! lengths, so a developed triangle is never flipped; this is checked with exact predicates, as
//! are the transitions' rotations (lattice rotations to [`LayoutOptions::rotation_tolerance`]).

use crate::RemeshError;
use crate::cut::Cut;
use crate::flat::FlatTriangulation;
use crate::lattice::Lattice;
use metrosy_holonomy::{FaceLayout, canonical_layout, unfold};
use metrosy_mesh::nalgebra::{Point2, Vector2};
use metrosy_mesh::{FaceData, FaceId, HalfedgeId, HalfedgeMesh, VertexId};
use std::collections::VecDeque;
use std::f64::consts::{PI, TAU};

/// Options of [`SeamlessLayout::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct LayoutOptions {
    /// Largest distance (radians) of an arc's rotation from a lattice rotation.
    pub rotation_tolerance: f64,
    /// Largest distance between developed corners of one cut-mesh vertex, relative to the
    /// layout's diameter.
    pub flatness_tolerance: f64,
}

impl LayoutOptions {
    /// The defaults: 1e-9 rad, 1e-8.
    pub const DEFAULT: Self = Self { rotation_tolerance: 1e-9, flatness_tolerance: 1e-8 };
    /// Sets [`LayoutOptions::rotation_tolerance`].
    pub fn with_rotation_tolerance(mut self, t: f64) -> Self {
        self.rotation_tolerance = t;
        self
    }
    /// Sets [`LayoutOptions::flatness_tolerance`].
    pub fn with_flatness_tolerance(mut self, t: f64) -> Self {
        self.flatness_tolerance = t;
        self
    }
}

impl Default for LayoutOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The transition of one seam arc: chart coordinates on its right side map to its left side by
/// `u ↦ R^rotation u + translation` (Cartesian).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition {
    /// The rotation, in steps of `2π/order` (mod order).
    pub rotation: i64,
    /// The translation.
    pub translation: Vector2<f64>,
    /// Distance (radians) of the developed rotation from the lattice rotation.
    pub rotation_error: f64,
    /// Largest mismatch of the arc's vertices under the transition.
    pub residual: f64,
}

/// A flat cone triangulation cut open and developed into one chart.
#[derive(Clone, Debug)]
pub struct SeamlessLayout {
    /// The lattice whose rotations the transitions are in.
    pub lattice: Lattice,
    /// The cut.
    pub cut: Cut,
    /// Developed corner positions of every face (corner `i` = tail of halfedge `3f + i`).
    pub corners: FaceData<FaceLayout>,
    /// The cut-mesh vertex ("copy") of every face corner, indexed by halfedge.
    pub copy_of_corner: Vec<u32>,
    /// The input vertex of every copy.
    pub copy_vertex: Vec<VertexId>,
    /// The developed position of every copy.
    pub copy_uv: Vec<Vector2<f64>>,
    /// One transition per seam arc.
    pub transitions: Vec<Transition>,
    /// Diameter of the layout's bounding box.
    pub diameter: f64,
}

impl SeamlessLayout {
    /// Develops `flat` cut along `cut` and reads the transitions.
    pub fn new(
        flat: &FlatTriangulation,
        cut: Cut,
        lattice: Lattice,
        root: FaceId,
        options: &LayoutOptions,
    ) -> Result<Self, RemeshError> {
        let mesh = &flat.connectivity;
        let (corners, directions) = develop(flat, &cut, root)?;
        check_orientation(mesh, &corners, "development")?;
        let (copy_of_corner, copy_vertex) = copies(mesh, &cut);
        let (mut lo, mut hi) = (Vector2::repeat(f64::INFINITY), Vector2::repeat(f64::NEG_INFINITY));
        for (_, c) in corners.iter() {
            for p in c {
                lo = lo.inf(&p.coords);
                hi = hi.sup(&p.coords);
            }
        }
        let diameter = (hi - lo).norm();
        let mut copy_uv = vec![Vector2::zeros(); copy_vertex.len()];
        let mut seen = vec![false; copy_vertex.len()];
        for h in 0..3 * mesh.num_faces() {
            let c = copy_of_corner[h] as usize;
            let p = corners[FaceId::new(h / 3)][h % 3].coords;
            if !seen[c] {
                seen[c] = true;
                copy_uv[c] = p;
            } else {
                let spread = (copy_uv[c] - p).norm();
                if spread.is_nan() || spread > options.flatness_tolerance * diameter {
                    return Err(RemeshError::NotFlat { vertex: copy_vertex[c], spread });
                }
            }
        }
        let uv_of = |h: HalfedgeId| copy_uv[copy_of_corner[h.index()] as usize];
        let mut transitions = Vec::with_capacity(cut.arcs.len());
        for (i, arc) in cut.arcs.iter().enumerate() {
            let h0 = arc.halfedges[0];
            let pa = uv_of(h0);
            let qa = uv_of(mesh.next(mesh.twin(h0)));
            // The rotation from the developed directions of the arc's first edge on its two sides
            // (`directions`: angle sums, not coordinates), to the round-off of the angles alone.
            let raw = directions[h0.index()] - directions[mesh.twin(h0).index()] - PI;
            let angle = (raw + PI).rem_euclid(TAU) - PI;
            let (rotation, rotation_error) = lattice.nearest_rotation(angle);
            if rotation_error.is_nan() || rotation_error > options.rotation_tolerance {
                return Err(RemeshError::RotationNotInLattice {
                    arc: i,
                    from: mesh.tail(h0),
                    angle,
                    distance: rotation_error,
                    tolerance: options.rotation_tolerance,
                });
            }
            let r = lattice.cartesian_rotation(rotation);
            let translation = pa - r * qa;
            let mut residual = 0.0f64;
            for &h in &arc.halfedges {
                let t = mesh.twin(h);
                for (p, q) in [(uv_of(h), uv_of(mesh.next(t))), (uv_of(mesh.next(h)), uv_of(t))] {
                    residual = residual.max((p - (r * q + translation)).norm());
                }
            }
            transitions.push(Transition { rotation, translation, rotation_error, residual });
        }
        Ok(Self { lattice, cut, corners, copy_of_corner, copy_vertex, copy_uv, transitions, diameter })
    }

    /// Largest distance of a transition's rotation from its lattice rotation.
    pub fn max_rotation_error(&self) -> f64 {
        self.transitions.iter().map(|t| t.rotation_error).fold(0.0, f64::max)
    }

    /// Largest mismatch of a seam vertex under its arc's transition.
    pub fn max_transition_residual(&self) -> f64 {
        self.transitions.iter().map(|t| t.residual).fold(0.0, f64::max)
    }

    /// The number of cut-mesh vertices.
    pub fn num_copies(&self) -> usize {
        self.copy_vertex.len()
    }
}

/// Breadth-first unfolding across uncut edges from `root` in its canonical layout.
/// Develops the faces breadth-first from `root` across uncut edges: every face's corners, and per
/// halfedge the angle of its direction in the development. The directions are carried by angle
/// sums (each halfedge turns from the previous one by π minus the corner angle between them;
/// across an edge the twin runs the other way), so their error is the round-off of the angles:
/// a direction read from developed coordinates carries the position error over the edge's
/// length, which on long developments of strongly scaled metrics reached 1e-9 rad.
fn develop(flat: &FlatTriangulation, cut: &Cut, root: FaceId) -> Result<(FaceData<FaceLayout>, Vec<f64>), RemeshError> {
    let mesh = &flat.connectivity;
    let bad = |f: FaceId| RemeshError::InvalidTriangle {
        face: f,
        lengths: metrosy_mesh::intrinsic::face_lengths(mesh, &flat.lengths, f),
    };
    let angles = metrosy_mesh::intrinsic::corner_angles(mesh, &flat.lengths).map_err(|e| match e {
        // The face that breaks the triangle inequality, not the root.
        metrosy_mesh::intrinsic::GeometryError::Triangle(t) => bad(t.face),
        _ => bad(root),
    })?;
    let mut directions = vec![0.0f64; 3 * mesh.num_faces()];
    // Face halfedge k runs from corner k to corner k + 1; the corner angle at its tail is the
    // turn's complement from halfedge k − 1.
    let orient_face = |directions: &mut [f64], f: FaceId, k: usize, direction: f64| {
        let base = 3 * f.index();
        directions[base + k] = direction.rem_euclid(TAU);
        for m in 1..3 {
            let (i, j) = (base + (k + m - 1) % 3, base + (k + m) % 3);
            directions[j] = (directions[i] + PI - angles[HalfedgeId::new(j)]).rem_euclid(TAU);
        }
    };
    orient_face(&mut directions, root, 0, 0.0);
    let mut corners = mesh.face_data([Point2::origin(); 3]);
    let mut done = mesh.face_data(false);
    corners[root] = canonical_layout(mesh, &flat.lengths, root).map_err(|_| bad(root))?;
    done[root] = true;
    let mut queue = VecDeque::from([root]);
    while let Some(f) = queue.pop_front() {
        for h in mesh.face_halfedges(f) {
            if cut.is_cut(mesh.edge(h)) {
                continue;
            }
            let Some(g) = mesh.opposite_face(h) else { continue };
            if done[g] {
                continue;
            }
            corners[g] = unfold(mesh, &flat.lengths, h, &corners[f]).map_err(|_| bad(g))?;
            let t = mesh.twin(h);
            let twin_direction = directions[h.index()] + PI;
            orient_face(&mut directions, g, t.index() % 3, twin_direction);
            done[g] = true;
            queue.push_back(g);
        }
    }
    if let Some((f, _)) = done.iter().find(|(_, d)| !**d) {
        // Only a cut that disconnects the faces leaves some undeveloped.
        return Err(bad(f));
    }
    Ok((corners, directions))
}

/// Faces whose developed corners are not strictly counter-clockwise (exact predicate).
pub fn flipped_faces(mesh: &HalfedgeMesh, corners: &FaceData<FaceLayout>) -> Vec<FaceId> {
    mesh.faces().filter(|&f| orient(&corners[f]) <= 0.0).collect()
}

/// `orient2d` of a face's three corners: positive when counter-clockwise.
pub fn orient(c: &FaceLayout) -> f64 {
    let p = |q: &Point2<f64>| robust::Coord { x: q.x, y: q.y };
    robust::orient2d(p(&c[0]), p(&c[1]), p(&c[2]))
}

fn check_orientation(
    mesh: &HalfedgeMesh,
    corners: &FaceData<FaceLayout>,
    stage: &'static str,
) -> Result<(), RemeshError> {
    let faces = flipped_faces(mesh, corners);
    if faces.is_empty() { Ok(()) } else { Err(RemeshError::FlippedTriangles { stage, faces }) }
}

/// The cut-mesh vertices: corners around a vertex joined across uncut edges.
fn copies(mesh: &HalfedgeMesh, cut: &Cut) -> (Vec<u32>, Vec<VertexId>) {
    let n = 3 * mesh.num_faces();
    let mut parent: Vec<u32> = (0..n as u32).collect();
    fn find(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            parent[x as usize] = parent[parent[x as usize] as usize];
            x = parent[x as usize];
        }
        x
    }
    for h in 0..n {
        let h = HalfedgeId::new(h);
        // The corner at tail(h) in face(h) and the next one around tail(h), across prev(h).
        let p = mesh.prev(h);
        if cut.is_cut(mesh.edge(p)) {
            continue;
        }
        let g = mesh.twin(p);
        if mesh.is_boundary_halfedge(g) {
            continue;
        }
        let (a, b) = (find(&mut parent, h.index() as u32), find(&mut parent, g.index() as u32));
        if a != b {
            parent[a as usize] = b;
        }
    }
    let mut id = vec![u32::MAX; n];
    let mut copy_vertex = Vec::new();
    let mut copy_of_corner = vec![0u32; n];
    for (h, copy) in copy_of_corner.iter_mut().enumerate() {
        let r = find(&mut parent, h as u32) as usize;
        if id[r] == u32::MAX {
            id[r] = copy_vertex.len() as u32;
            copy_vertex.push(mesh.tail(HalfedgeId::new(h)));
        }
        *copy = id[r];
    }
    (copy_of_corner, copy_vertex)
}

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy_mesh::shapes;

    /// The directions carried by angle sums are those of the developed coordinates, on every
    /// face of a development with cones and seams.
    #[test]
    fn directions_by_angle_sums_match_the_developed_coordinates() {
        let sphere = shapes::icosphere(3);
        let cones: Vec<_> = [0, 3, 5, 7, 12, 20, 30, 40].iter().map(|&i| (VertexId(i), 1)).collect();
        let (spec, _) = Lattice::Square.spec_from_sings(&sphere, 4, &cones).unwrap();
        let flat = FlatTriangulation::on_input(&sphere, &spec, 1e-9).unwrap();
        let vs: Vec<_> = cones.iter().map(|c| c.0).collect();
        let cut = Cut::new(&flat.connectivity, &flat.lengths, &vs).unwrap();
        let root = sphere.vertex_faces(vs[0]).next().unwrap();
        let (corners, directions) = develop(&flat, &cut, root).unwrap();
        let mut worst = 0.0f64;
        for f in sphere.faces() {
            for k in 0..3 {
                let d = corners[f][(k + 1) % 3] - corners[f][k];
                let from_coordinates = d.y.atan2(d.x);
                let off = (directions[3 * f.index() + k] - from_coordinates + PI).rem_euclid(TAU) - PI;
                worst = worst.max(off.abs());
            }
        }
        assert!(worst < 1e-10, "directions off by {worst:.2e} rad");
        let layout = SeamlessLayout::new(&flat, cut, Lattice::Square, root, &LayoutOptions::default()).unwrap();
        assert!(layout.max_rotation_error() < 1e-12, "{:.2e}", layout.max_rotation_error());
    }
}
