//! Development: laying faces out in the plane with a metric, one after another across shared
//! edges. Along a dual loop it gives the general holonomy (the paper's §3.2, Fig. 7); over a
//! mesh cut open into disks it gives a chart per disk (per-corner coordinates).

use crate::{DualLoop, RigidMotion};
use metrosy_mesh::intrinsic::{self, face_lengths};
use metrosy_mesh::{
    EdgeData, EdgeId, FaceData, FaceId, GeometryError, HalfedgeId, HalfedgeMesh, TriangleInequalityError,
};
use nalgebra::{Point2, Vector2};
use std::collections::VecDeque;

/// Positions of the three corners of a face in the plane; corner `i` is the tail of the face's
/// halfedge `i` (halfedge `3f + i`).
pub type FaceLayout = [Point2<f64>; 3];

/// Why a development failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DevelopError {
    /// The lengths do not fit the mesh or a face is not a triangle.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// An unfolding across a halfedge without a face on both sides.
    #[error("cannot unfold across {halfedge}: it is not an interior halfedge of this mesh")]
    NotInterior {
        /// The halfedge.
        halfedge: HalfedgeId,
    },
    /// The loop was built on a mesh with another number of halfedges.
    #[error("the loop was built on a mesh with {dual_loop} halfedges, this one has {mesh}")]
    LoopOfOtherMesh {
        /// Halfedges of the loop's mesh.
        dual_loop: usize,
        /// Halfedges of this mesh.
        mesh: usize,
    },
    /// The cut leaves an interior edge through which the faces, glued back, close a loop: the
    /// faces of a piece must hang on a tree of uncut edges (a piece with an interior vertex would
    /// not close up in a curved metric).
    #[error("the cut does not open the mesh into disks: uncut {edge} closes a loop of faces")]
    NotADiskCut {
        /// An uncut interior edge that closes a cycle of faces.
        edge: EdgeId,
    },
    /// A cut given for a mesh with another number of edges.
    #[error("the cut has {got} edge flags, the mesh {expected} edges")]
    CutSize {
        /// Flags given.
        got: usize,
        /// Edges of the mesh.
        expected: usize,
    },
    /// An edge index beyond the mesh.
    #[error("{edge} is not in the mesh ({edges} edges)")]
    EdgeOutOfRange {
        /// The edge.
        edge: EdgeId,
        /// Edges of the mesh.
        edges: usize,
    },
}

/// The result of developing a dual loop.
#[derive(Clone, Debug, PartialEq)]
pub struct Development {
    /// The general holonomy: the rigid motion that carries the first face's layout after going
    /// around the loop back onto its layout at the start. It is the action of going around the
    /// loop on the developed plane of the first face, so its rotation equals the holonomy
    /// `hol(γ) = Σ ρ(h_i)` modulo 2π.
    pub holonomy: RigidMotion,
    /// The deck transformation, the inverse of `holonomy`: it maps the first face's starting
    /// layout onto its layout after the loop.
    pub deck: RigidMotion,
    /// The layout of every face visited, in order (`layouts[i]` for `face(h_i)`), then the first
    /// face again after the loop; `layouts[0]` is canonical (see [`canonical_layout`]).
    pub layouts: Vec<FaceLayout>,
}

/// The canonical layout of `f`: corner 0 at the origin, corner 1 on the positive x axis (so the
/// first halfedge, the frame origin, runs along x), corner 2 above.
pub fn canonical_layout(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>, f: FaceId) -> Result<FaceLayout, GeometryError> {
    let l = valid_face_lengths(mesh, lengths, f)?;
    let p0 = Point2::origin();
    let p1 = Point2::new(l[0], 0.0);
    Ok([p0, p1, apex(&p0, &p1, l[0], l[1], l[2])])
}

/// The layout of `face(twin h)` unfolded across the edge of `h` from `layout` (of `face(h)`).
pub fn unfold(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    h: HalfedgeId,
    layout: &FaceLayout,
) -> Result<FaceLayout, DevelopError> {
    check_sizes(mesh, lengths)?;
    if h.index() >= mesh.num_halfedges() || mesh.is_boundary_halfedge(h) {
        return Err(DevelopError::NotInterior { halfedge: h });
    }
    let t = mesh.twin(h);
    let g = mesh.face(t).ok_or(DevelopError::NotInterior { halfedge: h })?;
    let l = valid_face_lengths(mesh, lengths, g)?;
    let corner = |x: HalfedgeId| x.index() % 3;
    // twin(h) runs from head(h) to tail(h), with g on its left.
    let p = layout[corner(mesh.next(h))];
    let q = layout[corner(h)];
    let c = corner(t);
    let mut out = [Point2::origin(); 3];
    out[c] = p;
    out[(c + 1) % 3] = q;
    out[(c + 2) % 3] = apex(&p, &q, l[c], l[(c + 1) % 3], l[(c + 2) % 3]);
    Ok(out)
}

/// Develops the faces of `dual_loop` one after another and returns the general holonomy.
pub fn develop(
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    dual_loop: &DualLoop,
) -> Result<Development, DevelopError> {
    check_sizes(mesh, lengths)?;
    if dual_loop.mesh_halfedges() != mesh.num_halfedges() {
        return Err(DevelopError::LoopOfOtherMesh {
            dual_loop: dual_loop.mesh_halfedges(),
            mesh: mesh.num_halfedges(),
        });
    }
    let hs = dual_loop.halfedges();
    let first = mesh.face(hs[0]).ok_or(DevelopError::NotInterior { halfedge: hs[0] })?;
    let mut layouts = Vec::with_capacity(hs.len() + 1);
    layouts.push(canonical_layout(mesh, lengths, first)?);
    for &h in hs {
        let next = unfold(mesh, lengths, h, layouts.last().expect("non-empty"))?;
        layouts.push(next);
    }
    let start = &layouts[0];
    let end = layouts.last().expect("non-empty");
    let deck = RigidMotion::between_frames(start[0], start[1] - start[0], end[0], end[1] - end[0]);
    Ok(Development { holonomy: deck.inverse(), deck, layouts })
}

/// The edges along which a mesh is cut open.
#[derive(Clone, Debug, PartialEq)]
pub struct CutGraph {
    cut: EdgeData<bool>,
}

impl CutGraph {
    /// The cut made of `edges`.
    pub fn from_edges(mesh: &HalfedgeMesh, edges: impl IntoIterator<Item = EdgeId>) -> Result<Self, DevelopError> {
        let mut cut = mesh.edge_data(false);
        for e in edges {
            if e.index() >= mesh.num_edges() {
                return Err(DevelopError::EdgeOutOfRange { edge: e, edges: mesh.num_edges() });
            }
            cut[e] = true;
        }
        Ok(Self { cut })
    }
    /// The cut given by a flag per edge.
    pub fn from_flags(mesh: &HalfedgeMesh, cut: EdgeData<bool>) -> Result<Self, DevelopError> {
        if cut.len() != mesh.num_edges() {
            return Err(DevelopError::CutSize { got: cut.len(), expected: mesh.num_edges() });
        }
        Ok(Self { cut })
    }
    /// Whether `e` is cut.
    pub fn is_cut(&self, e: EdgeId) -> bool {
        self.cut[e]
    }
    /// The flag per edge.
    pub fn flags(&self) -> &EdgeData<bool> {
        &self.cut
    }
}

/// A planar layout of a mesh cut open into disks: per-corner coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct DiskLayout {
    /// The corner positions of every face, in the chart of its piece.
    pub corners: FaceData<FaceLayout>,
    /// The piece (disk) of every face.
    pub piece: FaceData<u32>,
    /// The first face of every piece; it sits in its canonical layout.
    pub roots: Vec<FaceId>,
}

impl DiskLayout {
    /// The motion from the canonical layout of `f` to its position in this chart.
    pub fn chart_of(&self, f: FaceId) -> RigidMotion {
        let c = &self.corners[f];
        RigidMotion::between_frames(Point2::origin(), Vector2::x(), c[0], c[1] - c[0])
    }
}

/// Lays out every face of the mesh cut open along `cut`: each piece (a set of faces connected
/// through uncut interior edges) starts from its lowest face in canonical position and grows
/// by unfolding across uncut edges. The uncut edges must not close a loop of faces (the faces of
/// each piece hang on a tree, so each piece is a disk without interior vertices), as with the tree-cotree cut of [`crate::HomologyBasis::cut_graph`].
pub fn develop_disk(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>, cut: &CutGraph) -> Result<DiskLayout, DevelopError> {
    check_sizes(mesh, lengths)?;
    if cut.cut.len() != mesh.num_edges() {
        return Err(DevelopError::CutSize { got: cut.cut.len(), expected: mesh.num_edges() });
    }
    let nf = mesh.num_faces();
    let mut corners = FaceData::from_vec(vec![[Point2::origin(); 3]; nf]);
    let mut piece = mesh.face_data(u32::MAX);
    let mut parent_edge = mesh.face_data(None::<EdgeId>);
    let mut roots = Vec::new();
    let mut queue = VecDeque::new();
    for root in mesh.faces() {
        if piece[root] != u32::MAX {
            continue;
        }
        let id = roots.len() as u32;
        roots.push(root);
        piece[root] = id;
        corners[root] = canonical_layout(mesh, lengths, root)?;
        queue.push_back(root);
        while let Some(f) = queue.pop_front() {
            for h in mesh.face_halfedges(f) {
                let e = mesh.edge(h);
                let Some(g) = mesh.opposite_face(h) else { continue };
                if cut.cut[e] || parent_edge[f] == Some(e) {
                    continue;
                }
                if piece[g] != u32::MAX {
                    // Reached again through another uncut edge: the pieces are not disks.
                    // (Each tree edge is seen from the child as its parent edge and skipped.)
                    return Err(DevelopError::NotADiskCut { edge: e });
                }
                piece[g] = id;
                parent_edge[g] = Some(e);
                corners[g] = unfold(mesh, lengths, h, &corners[f])?;
                queue.push_back(g);
            }
        }
    }
    Ok(DiskLayout { corners, piece, roots })
}

fn check_sizes(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>) -> Result<(), GeometryError> {
    if lengths.len() != mesh.num_edges() {
        return Err(GeometryError::LengthCount { got: lengths.len(), expected: mesh.num_edges() });
    }
    Ok(())
}

fn valid_face_lengths(mesh: &HalfedgeMesh, lengths: &EdgeData<f64>, f: FaceId) -> Result<[f64; 3], GeometryError> {
    let l = face_lengths(mesh, lengths, f);
    if intrinsic::triangle_angles(l[0], l[1], l[2]).is_none() {
        return Err(TriangleInequalityError { face: f, lengths: l }.into());
    }
    Ok(l)
}

/// The third corner `r` of a triangle on the left of `p → q`, with `|pq| = d`, `|qr| = a`,
/// `|rp| = b` (the lengths are those of the metric, not recomputed from `p`, `q`).
fn apex(p: &Point2<f64>, q: &Point2<f64>, d: f64, a: f64, b: f64) -> Point2<f64> {
    let u = (q - p) / (q - p).norm();
    let x = (d * d + b * b - a * a) / (2.0 * d);
    let y = (b * b - x * x).max(0.0).sqrt();
    p + u * x + Vector2::new(-u.y, u.x) * y
}
