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
        let corners = develop(flat, &cut, root)?;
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
            let (pa, pb) = (uv_of(h0), uv_of(mesh.next(h0)));
            let t0 = mesh.twin(h0);
            let (qb, qa) = (uv_of(t0), uv_of(mesh.next(t0)));
            let (dp, dq) = (pb - pa, qb - qa);
            let angle = (dq.x * dp.y - dq.y * dp.x).atan2(dq.dot(&dp));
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
fn develop(flat: &FlatTriangulation, cut: &Cut, root: FaceId) -> Result<FaceData<FaceLayout>, RemeshError> {
    let mesh = &flat.connectivity;
    let bad = |f: FaceId| RemeshError::InvalidTriangle {
        face: f,
        lengths: metrosy_mesh::intrinsic::face_lengths(mesh, &flat.lengths, f),
    };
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
            done[g] = true;
            queue.push_back(g);
        }
    }
    if let Some((f, _)) = done.iter().find(|(_, d)| !**d) {
        // Only a cut that disconnects the faces leaves some undeveloped.
        return Err(bad(f));
    }
    Ok(corners)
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
