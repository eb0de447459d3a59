//! Explicit repairs of a triangle soup, each returning what it changed.
//!
//! Building a [`SurfaceMesh`] never repairs anything; these functions fix a soup (for example
//! a [`MeshSource`] read from a file) first, one named step at a time:
//!
//! ```
//! use metrosy_mesh::repair::{self, Soup};
//! use nalgebra::Point3;
//!
//! // Two triangles of a square, the diagonal's end points written twice.
//! let p = [[0., 0.], [1., 0.], [1., 1.], [0., 0.], [1., 1.], [0., 1.]];
//! let soup = Soup {
//!     positions: p.iter().map(|q| Point3::new(q[0], q[1], 0.0)).collect(),
//!     triangles: vec![[0, 1, 2], [3, 4, 5]],
//! };
//! let (welded, report) = repair::weld(&soup, 0.0);
//! assert_eq!((report.merged, welded.positions.len()), (2, 4));
//! let mesh = welded.build().unwrap();
//! assert_eq!(mesh.num_boundary_loops(), 1);
//! ```

use crate::build::{EdgeGroups, Orientation, embedded_area, group_edges, join_fans, propagate_orientation};
use crate::ids::{FaceId, VertexId};
use crate::io::MeshSource;
use crate::mesh::SurfaceMesh;
use crate::problem::MeshError;
use nalgebra::Point3;
use petgraph::unionfind::UnionFind;
use std::collections::HashMap;

/// A triangle soup: positions and triangles, not yet validated.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Soup {
    /// Vertex positions.
    pub positions: Vec<Point3<f64>>,
    /// Triangles as vertex triples.
    pub triangles: Vec<[u32; 3]>,
}

impl From<MeshSource> for Soup {
    fn from(s: MeshSource) -> Self {
        Self { positions: s.positions, triangles: s.triangles }
    }
}

impl From<&SurfaceMesh> for Soup {
    fn from(m: &SurfaceMesh) -> Self {
        Self { positions: m.positions().as_slice().to_vec(), triangles: m.triangles() }
    }
}

impl Soup {
    /// Builds the mesh; fails with every problem found.
    pub fn build(self) -> Result<SurfaceMesh, MeshError> {
        SurfaceMesh::new(self.positions, self.triangles)
    }
    fn in_range(&self, t: &[u32; 3]) -> bool {
        t.iter().all(|&i| (i as usize) < self.positions.len())
    }
}

/// What [`weld`] merged.
#[derive(Clone, Debug, PartialEq)]
pub struct WeldReport {
    /// Number of vertices merged into an earlier one (old count − new count).
    pub merged: usize,
    /// New vertex of every old vertex.
    pub map: Vec<VertexId>,
}

/// Merges every vertex into the first earlier vertex within `tolerance` (Euclidean; 0 merges
/// exactly equal positions, as does a tolerance below 10⁻¹⁵ of the largest coordinate).
/// Vertices keep their relative order; faces are renumbered, and may
/// become degenerate (see [`drop_degenerate_faces`]). Non-finite positions are never merged.
/// Expected O(V) with a hash grid of cell size `tolerance`.
pub fn weld(soup: &Soup, tolerance: f64) -> (Soup, WeldReport) {
    let finite = |p: &Point3<f64>| p.x.is_finite() && p.y.is_finite() && p.z.is_finite();
    let extent = soup.positions.iter().filter(|p| finite(p)).map(|p| p.coords.amax()).fold(0.0, f64::max);
    // A tolerance below the coordinates' resolution would overflow the grid cells: weld exact
    // duplicates only.
    let tol = if tolerance.is_finite() && tolerance > extent * 1e-15 { tolerance } else { 0.0 };
    let mut map = Vec::with_capacity(soup.positions.len());
    let mut positions: Vec<Point3<f64>> = Vec::new();
    if tol == 0.0 {
        // -0.0 and 0.0 are the same point.
        let key = |p: &Point3<f64>| [p.x, p.y, p.z].map(|c| (c + 0.0).to_bits());
        let mut seen: HashMap<[u64; 3], u32> = HashMap::with_capacity(soup.positions.len());
        for p in &soup.positions {
            let next = positions.len() as u32;
            let id = if finite(p) { *seen.entry(key(p)).or_insert(next) } else { next };
            if id == next {
                positions.push(*p);
            }
            map.push(VertexId(id));
        }
    } else {
        let cell = |p: &Point3<f64>| [p.x, p.y, p.z].map(|c| (c / tol).floor() as i64);
        let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
        for p in &soup.positions {
            let next = positions.len() as u32;
            let mut id = next;
            if finite(p) {
                let c = cell(p);
                for dx in -1..=1 {
                    for dy in -1..=1 {
                        for dz in -1..=1 {
                            let k = [c[0].saturating_add(dx), c[1].saturating_add(dy), c[2].saturating_add(dz)];
                            for &r in grid.get(&k).map_or(&[][..], Vec::as_slice) {
                                if r < id && (positions[r as usize] - p).norm() <= tol {
                                    id = r;
                                }
                            }
                        }
                    }
                }
                if id == next {
                    grid.entry(c).or_default().push(next);
                }
            }
            if id == next {
                positions.push(*p);
            }
            map.push(VertexId(id));
        }
    }
    let triangles = soup.triangles.iter().map(|t| t.map(|i| map.get(i as usize).map_or(i, |v| v.0))).collect();
    let merged = soup.positions.len() - positions.len();
    (Soup { positions, triangles }, WeldReport { merged, map })
}

/// What [`drop_unreferenced`] removed.
#[derive(Clone, Debug, PartialEq)]
pub struct UnreferencedReport {
    /// The removed vertices (old numbering).
    pub removed: Vec<VertexId>,
    /// New vertex of every old vertex, `None` for removed ones.
    pub map: Vec<Option<VertexId>>,
}

/// Removes vertices that no face uses and renumbers the rest in order. Faces with an
/// out-of-range index keep it (shifted out of the new range) for validation to report.
pub fn drop_unreferenced(soup: &Soup) -> (Soup, UnreferencedReport) {
    let n = soup.positions.len();
    let mut used = vec![false; n];
    for t in &soup.triangles {
        for &i in t {
            if let Some(u) = used.get_mut(i as usize) {
                *u = true;
            }
        }
    }
    let mut map = Vec::with_capacity(n);
    let mut positions = Vec::new();
    let mut removed = Vec::new();
    for (v, p) in soup.positions.iter().enumerate() {
        if used[v] {
            map.push(Some(VertexId::new(positions.len())));
            positions.push(*p);
        } else {
            map.push(None);
            removed.push(VertexId::new(v));
        }
    }
    let kept = positions.len() as u32;
    let triangles = soup
        .triangles
        .iter()
        .map(|t| t.map(|i| map.get(i as usize).and_then(|m| m.map(|v| v.0)).unwrap_or(kept.saturating_add(i))))
        .collect();
    (Soup { positions, triangles }, UnreferencedReport { removed, map })
}

/// What [`drop_degenerate_faces`] removed (old face numbers).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DegenerateReport {
    /// Faces that use a vertex twice.
    pub repeated_index: Vec<FaceId>,
    /// Faces of (numerically) zero area, by the same test as validation.
    pub zero_area: Vec<FaceId>,
}

/// Removes faces with a repeated index or zero area; the other faces keep their order.
/// Faces with an out-of-range index are kept for validation to report.
pub fn drop_degenerate_faces(soup: &Soup) -> (Soup, DegenerateReport) {
    let mut report = DegenerateReport::default();
    let mut triangles = Vec::with_capacity(soup.triangles.len());
    for (f, t) in soup.triangles.iter().enumerate() {
        if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            report.repeated_index.push(FaceId::new(f));
        } else if soup.in_range(t) && embedded_area(t.map(|i| &soup.positions[i as usize])).1 {
            report.zero_area.push(FaceId::new(f));
        } else {
            triangles.push(*t);
        }
    }
    (Soup { positions: soup.positions.clone(), triangles }, report)
}

/// What [`drop_duplicate_faces`] removed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DuplicateReport {
    /// Each removed face (old numbering) with the first face of the same vertex set, kept.
    pub removed: Vec<(FaceId, FaceId)>,
}

/// Removes every face whose three vertices (in any order or orientation) are those of an
/// earlier face.
pub fn drop_duplicate_faces(soup: &Soup) -> (Soup, DuplicateReport) {
    let mut first: HashMap<[u32; 3], u32> = HashMap::with_capacity(soup.triangles.len());
    let mut report = DuplicateReport::default();
    let mut triangles = Vec::with_capacity(soup.triangles.len());
    for (f, t) in soup.triangles.iter().enumerate() {
        let mut k = *t;
        k.sort_unstable();
        match first.get(&k) {
            Some(&g) => report.removed.push((FaceId::new(f), FaceId(g))),
            None => {
                first.insert(k, f as u32);
                triangles.push(*t);
            }
        }
    }
    (Soup { positions: soup.positions.clone(), triangles }, report)
}

/// What [`keep_largest_component`] removed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ComponentReport {
    /// Number of components (faces connected through shared vertices).
    pub components: usize,
    /// Faces kept.
    pub kept: usize,
    /// Faces removed (old numbering). Their vertices stay, unreferenced: see [`drop_unreferenced`].
    pub removed: Vec<FaceId>,
}

/// Keeps the component with the most faces (the first such on ties), faces connected when
/// they share a vertex.
pub fn keep_largest_component(soup: &Soup) -> (Soup, ComponentReport) {
    let n = soup.positions.len();
    let nf = soup.triangles.len();
    // Faces and vertices in one union-find: face f is node n + f.
    let mut uf = UnionFind::<u32>::new(n + nf);
    for (f, t) in soup.triangles.iter().enumerate() {
        for &i in t {
            if (i as usize) < n {
                uf.union((n + f) as u32, i);
            }
        }
    }
    let mut size: HashMap<u32, usize> = HashMap::new();
    let mut first_of: HashMap<u32, usize> = HashMap::new();
    let roots: Vec<u32> = (0..nf).map(|f| uf.find_mut((n + f) as u32)).collect();
    for (f, &r) in roots.iter().enumerate() {
        *size.entry(r).or_default() += 1;
        first_of.entry(r).or_insert(f);
    }
    let best = size.iter().max_by_key(|&(r, &s)| (s, std::cmp::Reverse(first_of[r]))).map(|(&r, _)| r);
    let mut report = ComponentReport { components: size.len(), ..Default::default() };
    let mut triangles = Vec::new();
    for (f, t) in soup.triangles.iter().enumerate() {
        if Some(roots[f]) == best {
            triangles.push(*t);
        } else {
            report.removed.push(FaceId::new(f));
        }
    }
    report.kept = triangles.len();
    (Soup { positions: soup.positions.clone(), triangles }, report)
}

/// Why a soup could not be oriented.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RepairError {
    /// A face refers to a vertex that does not exist.
    #[error("{face} refers to vertex {index}, but there are {vertex_count} vertices")]
    IndexOutOfRange {
        /// The face.
        face: FaceId,
        /// The index given.
        index: u32,
        /// Number of vertices.
        vertex_count: usize,
    },
    /// No consistent orientation exists (a Möbius band or Klein bottle).
    #[error("non-orientable: orientation propagation contradicts itself at edge {}–{} (faces {} and {})", .edge[0].0, .edge[1].0, .faces[0].0, .faces[1].0)]
    NonOrientable {
        /// End points of the edge where propagation contradicts itself.
        edge: [VertexId; 2],
        /// The two faces of that edge.
        faces: [FaceId; 2],
    },
}

/// What [`orient_consistently`] flipped.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OrientReport {
    /// The faces whose orientation was reversed (corners 1 and 2 swapped).
    pub flipped: Vec<FaceId>,
}

/// Flips faces so that every edge shared by exactly two faces is traversed in opposite
/// directions; per component the smaller set of faces is flipped. Orientation is propagated
/// across manifold edges only. Fails when no consistent orientation exists.
pub fn orient_consistently(soup: &Soup) -> Result<(Soup, OrientReport), RepairError> {
    let n = soup.positions.len();
    for (f, t) in soup.triangles.iter().enumerate() {
        if let Some(&index) = t.iter().find(|&&i| i as usize >= n) {
            return Err(RepairError::IndexOutOfRange { face: FaceId::new(f), index, vertex_count: n });
        }
    }
    let good = vec![true; soup.triangles.len()];
    let groups: EdgeGroups = group_edges(n, &soup.triangles, &good);
    match propagate_orientation(&soup.triangles, &groups) {
        Orientation::NonOrientable { at: (h, p) } => {
            let t = soup.triangles[(h / 3) as usize];
            let (a, b) = (t[(h % 3) as usize], t[((h + 1) % 3) as usize]);
            Err(RepairError::NonOrientable {
                edge: [VertexId(a.min(b)), VertexId(a.max(b))],
                faces: [FaceId(h / 3), FaceId(p / 3)],
            })
        }
        Orientation::Orientable { flip, .. } => {
            let mut report = OrientReport::default();
            let triangles = soup
                .triangles
                .iter()
                .zip(&flip)
                .enumerate()
                .map(|(f, (t, &fl))| {
                    if fl {
                        report.flipped.push(FaceId::new(f));
                        [t[0], t[2], t[1]]
                    } else {
                        *t
                    }
                })
                .collect();
            Ok((Soup { positions: soup.positions.clone(), triangles }, report))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    fn square() -> Soup {
        let p = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        Soup {
            positions: p.iter().map(|q| Point3::new(q[0], q[1], 0.0)).collect(),
            triangles: vec![[0, 1, 2], [0, 2, 3]],
        }
    }

    #[test]
    fn weld_with_tolerance_merges_near_points_only() {
        let mut s = square();
        s.positions.push(Point3::new(1.0 + 1e-7, 1.0, 0.0));
        s.positions.push(Point3::new(0.0, -0.0, 0.0));
        s.positions.push(Point3::new(f64::NAN, 0.0, 0.0));
        s.triangles[1] = [5, 4, 3];
        let (w, r) = weld(&s, 1e-6);
        assert_eq!(r.merged, 2);
        assert_eq!(r.map[4], VertexId(2));
        assert_eq!(r.map[5], VertexId(0));
        assert_eq!(r.map[6], VertexId(4));
        assert_eq!(w.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        let (_, exact) = weld(&s, 0.0);
        assert_eq!(exact.merged, 1, "-0.0 equals 0.0; the near point is not equal");
    }

    #[test]
    fn drops_report_what_they_removed() {
        let mut s = square();
        s.positions.push(Point3::new(5.0, 5.0, 5.0));
        s.positions.push(Point3::new(2.0, 0.0, 0.0));
        s.triangles.extend([[0, 0, 1], [0, 1, 5], [2, 0, 1], [9, 1, 2]]);
        let (d, r) = drop_degenerate_faces(&s);
        assert_eq!(r.repeated_index, vec![FaceId(2)]);
        assert_eq!(r.zero_area, vec![FaceId(3)]);
        assert_eq!(d.triangles.len(), 4);
        let (d, r) = drop_duplicate_faces(&d);
        assert_eq!(r.removed, vec![(FaceId(2), FaceId(0))]);
        let (u, r) = drop_unreferenced(&d);
        assert_eq!(r.removed, vec![VertexId(4), VertexId(5)]);
        assert_eq!(u.positions.len(), 4);
        assert_eq!(u.triangles.last(), Some(&[13, 1, 2]), "out-of-range index stays out of range");
    }

    #[test]
    fn keeps_largest_component() {
        let a = shapes::icosphere(1);
        let b = shapes::torus(3.0, 1.0, 5, 4);
        let mut s = Soup::from(&b);
        let off = s.positions.len() as u32;
        s.positions.extend(a.positions().as_slice());
        s.triangles.extend(a.triangles().iter().map(|t| t.map(|i| i + off)));
        let (k, r) = keep_largest_component(&s);
        assert_eq!((r.components, r.kept, r.removed.len()), (2, a.num_faces(), b.num_faces()));
        let (k, _) = drop_unreferenced(&k);
        assert_eq!(k.build().unwrap().euler_characteristic(), 2);
    }

    #[test]
    fn orients_and_detects_non_orientable() {
        let sphere = shapes::icosphere(1);
        let mut s = Soup::from(&sphere);
        for f in [3usize, 7, 8] {
            s.triangles[f].swap(1, 2);
        }
        let (o, r) = orient_consistently(&s).unwrap();
        assert_eq!(r.flipped, vec![FaceId(3), FaceId(7), FaceId(8)]);
        assert_eq!(o.triangles, sphere.triangles());
        // A Möbius band: a strip of 5 quads whose ends are glued with a half twist.
        let n = 5u32;
        let mut m = Soup::default();
        for i in 0..n {
            let a = std::f64::consts::TAU * f64::from(i) / f64::from(n);
            m.positions.push(Point3::new(a.cos(), a.sin(), -0.3));
            m.positions.push(Point3::new(a.cos(), a.sin(), 0.3));
        }
        for i in 0..n {
            let (b0, t0) = (2 * i, 2 * i + 1);
            let (b1, t1) = if i + 1 < n { (2 * i + 2, 2 * i + 3) } else { (1, 0) };
            m.triangles.extend([[b0, b1, t1], [b0, t1, t0]]);
        }
        assert!(matches!(orient_consistently(&m), Err(RepairError::NonOrientable { .. })));
        m.triangles.push([0, 1, 99]);
        assert!(matches!(orient_consistently(&m), Err(RepairError::IndexOutOfRange { index: 99, .. })));
    }
}

/// What [`split_pinched_vertices`] changed.
#[derive(Clone, Debug, PartialEq)]
pub struct PinchReport {
    /// Every vertex whose faces formed more than one fan, with the new vertices made for its
    /// second, third, … fans (copies of its position).
    pub split: Vec<(VertexId, Vec<VertexId>)>,
}

/// Splits every pinch vertex (faces around it forming several fans, like two cones touching at
/// their tips, or boundary loops meeting at a point) into one vertex per fan: the first fan keeps
/// the vertex, each other fan gets a new vertex at the same position, appended after the others.
/// Faces with an index out of range are left alone.
pub fn split_pinched_vertices(soup: &Soup) -> (Soup, PinchReport) {
    let nv = soup.positions.len();
    let tris = &soup.triangles;
    let good: Vec<bool> = tris.iter().map(|t| soup.in_range(t)).collect();
    let groups = group_edges(nv, tris, &good);
    let mut fans = UnionFind::<u32>::new(3 * tris.len());
    for g in groups.groups() {
        join_fans(tris, g, &mut fans);
    }
    let mut out = soup.clone();
    let mut first_root = vec![u32::MAX; nv];
    let mut new_vertex: HashMap<u32, u32> = HashMap::new();
    let mut split: Vec<(VertexId, Vec<VertexId>)> = Vec::new();
    for c in 0..3 * tris.len() as u32 {
        let (f, i) = ((c / 3) as usize, (c % 3) as usize);
        if !good[f] {
            continue;
        }
        let v = tris[f][i];
        let root = fans.find_mut(c);
        if first_root[v as usize] == u32::MAX {
            first_root[v as usize] = root;
        } else if first_root[v as usize] != root {
            let w = *new_vertex.entry(root).or_insert_with(|| {
                out.positions.push(soup.positions[v as usize]);
                let w = (out.positions.len() - 1) as u32;
                match split.iter_mut().find(|(s, _)| s.0 == v) {
                    Some((_, copies)) => copies.push(VertexId(w)),
                    None => split.push((VertexId(v), vec![VertexId(w)])),
                }
                w
            });
            out.triangles[f][i] = w;
        }
    }
    (out, PinchReport { split })
}

#[cfg(test)]
mod pinch_tests {
    use super::*;

    #[test]
    fn two_tetrahedra_touching_at_a_tip_are_split() {
        // Two closed tetrahedra sharing vertex 0 only.
        let p = |x: f64, y: f64, z: f64| Point3::new(x, y, z);
        let positions = vec![
            p(0.0, 0.0, 0.0),
            p(1.0, 0.0, 0.0),
            p(0.0, 1.0, 0.0),
            p(0.0, 0.0, 1.0),
            p(-1.0, 0.0, 0.0),
            p(0.0, -1.0, 0.0),
            p(0.0, 0.0, -1.0),
        ];
        let tet = |a: u32, b: u32, c: u32, d: u32| [[a, c, b], [a, b, d], [a, d, c], [b, c, d]];
        let mut triangles = tet(0, 1, 2, 3).to_vec();
        triangles.extend(tet(0, 4, 5, 6));
        let soup = Soup { positions, triangles };
        assert!(soup.clone().build().is_err(), "a pinch vertex does not build");
        let (fixed, report) = split_pinched_vertices(&soup);
        assert_eq!(report.split, vec![(VertexId(0), vec![VertexId(7)])]);
        assert_eq!(fixed.positions[7], fixed.positions[0]);
        let mesh = fixed.build().expect("split mesh builds");
        assert_eq!(mesh.components().components.len(), 2);
        let (again, none) = split_pinched_vertices(&Soup::from(&mesh));
        assert!(none.split.is_empty());
        assert_eq!(again.triangles, mesh.triangles());
    }
}
