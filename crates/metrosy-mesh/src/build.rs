//! Validation of a triangle soup and construction of its halfedge connectivity.

use crate::halfedge::{HalfedgeMesh, INVALID};
use crate::ids::{FaceId, VertexId};
use crate::problem::{Problem, ValidationReport};
use nalgebra::Point3;
use petgraph::unionfind::UnionFind;

/// The face halfedges `3f + i` grouped by undirected edge.
pub(crate) struct EdgeGroups {
    /// Halfedges sorted so that each undirected edge's halfedges are contiguous.
    pub(crate) halfedges: Vec<u32>,
    /// Group boundaries into `halfedges`.
    pub(crate) starts: Vec<u32>,
}

impl EdgeGroups {
    pub(crate) fn groups(&self) -> impl Iterator<Item = &[u32]> + '_ {
        self.starts.windows(2).map(|w| &self.halfedges[w[0] as usize..w[1] as usize])
    }
}

#[inline]
fn corner(tris: &[[u32; 3]], h: u32) -> (u32, u32) {
    let (f, i) = ((h / 3) as usize, (h % 3) as usize);
    (tris[f][i], tris[f][(i + 1) % 3])
}

/// Groups the halfedges of the `good` faces by undirected edge in O(F): a counting sort on the
/// smaller end point, then a sort inside each (valence-sized) bucket.
pub(crate) fn group_edges(n_vertices: usize, tris: &[[u32; 3]], good: &[bool]) -> EdgeGroups {
    let mut count = vec![0u32; n_vertices + 1];
    for (f, t) in tris.iter().enumerate() {
        if good[f] {
            for i in 0..3 {
                count[t[i].min(t[(i + 1) % 3]) as usize + 1] += 1;
            }
        }
    }
    for v in 0..n_vertices {
        count[v + 1] += count[v];
    }
    let mut fill = count.clone();
    let mut halfedges = vec![0u32; count[n_vertices] as usize];
    for (f, t) in tris.iter().enumerate() {
        if good[f] {
            for i in 0..3 {
                let key = t[i].min(t[(i + 1) % 3]) as usize;
                halfedges[fill[key] as usize] = (3 * f + i) as u32;
                fill[key] += 1;
            }
        }
    }
    let mut starts = Vec::with_capacity(halfedges.len() / 2 + 1);
    for v in 0..n_vertices {
        let bucket = &mut halfedges[count[v] as usize..count[v + 1] as usize];
        bucket.sort_unstable_by_key(|&h| {
            let (a, b) = corner(tris, h);
            (a.max(b), h)
        });
        let mut prev = u32::MAX;
        for (k, &h) in bucket.iter().enumerate() {
            let (a, b) = corner(tris, h);
            if a.max(b) != prev {
                starts.push(count[v] + k as u32);
                prev = a.max(b);
            }
        }
    }
    starts.push(halfedges.len() as u32);
    EdgeGroups { halfedges, starts }
}

/// Across a manifold edge (group of two halfedges), the corners `3f + i` at each end point belong
/// to the same fan. Fans do not continue across non-manifold edges, so that their end points are
/// reported too.
pub(crate) fn join_fans(tris: &[[u32; 3]], group: &[u32], fans: &mut UnionFind<u32>) {
    let [x, y] = *group else { return };
    let (a, b) = corner(tris, x);
    let corner_at = |h: u32, v: u32| {
        let base = h - h % 3;
        (base..base + 3).find(|&c| tris[(c / 3) as usize][(c % 3) as usize] == v).unwrap_or(h)
    };
    fans.union(corner_at(x, a), corner_at(y, a));
    fans.union(corner_at(x, b), corner_at(y, b));
}

/// Result of propagating an orientation over the faces across their manifold edges.
pub(crate) enum Orientation {
    /// `flip[f]` makes every component consistent; `flips` is the number of flipped faces.
    Orientable { flip: Vec<bool>, flips: usize },
    /// Propagation contradicts itself at this pair of halfedges.
    NonOrientable { at: (u32, u32) },
}

/// Propagates orientation across edges shared by exactly two faces, choosing per component
/// the side that flips fewer faces.
pub(crate) fn propagate_orientation(tris: &[[u32; 3]], groups: &EdgeGroups) -> Orientation {
    let nf = tris.len();
    let mut partner = vec![INVALID; 3 * nf];
    for g in groups.groups() {
        if let [a, b] = *g {
            partner[a as usize] = b;
            partner[b as usize] = a;
        }
    }
    let mut side = vec![u8::MAX; nf];
    let mut flip = vec![false; nf];
    let mut flips = 0;
    let mut stack = Vec::new();
    let mut members = Vec::new();
    for seed in 0..nf {
        if side[seed] != u8::MAX {
            continue;
        }
        side[seed] = 0;
        stack.push(seed);
        members.clear();
        while let Some(f) = stack.pop() {
            members.push(f);
            for (h, &p) in (3 * f..).zip(&partner[3 * f..3 * f + 3]) {
                if p == INVALID {
                    continue;
                }
                let g = (p / 3) as usize;
                let same_direction = corner(tris, h as u32).0 == corner(tris, p).0;
                let want = side[f] ^ u8::from(same_direction);
                if side[g] == u8::MAX {
                    side[g] = want;
                    stack.push(g);
                } else if side[g] != want {
                    return Orientation::NonOrientable { at: (h as u32, p) };
                }
            }
        }
        let ones = members.iter().filter(|&&f| side[f] == 1).count();
        let flip_ones = ones <= members.len() - ones;
        for &f in &members {
            flip[f] = (side[f] == 1) == flip_ones;
        }
        flips += ones.min(members.len() - ones);
    }
    Orientation::Orientable { flip, flips }
}

/// Area of a triangle in space, and whether it is numerically zero: tiny relative to its size,
/// or so thin that its edge lengths, in floating point, fail the strict triangle inequality (then
/// no geometry computed from lengths can use it).
pub(crate) fn embedded_area(p: [&Point3<f64>; 3]) -> (f64, bool) {
    let (u, v, w) = (p[1] - p[0], p[2] - p[0], p[2] - p[1]);
    let area = 0.5 * u.cross(&v).norm();
    let scale = u.norm_squared().max(v.norm_squared()).max(w.norm_squared());
    let lengths_fail = crate::intrinsic::triangle_angles(u.norm(), w.norm(), v.norm()).is_none();
    // NaN counts as zero.
    (area, area.is_nan() || area <= 4.0 * f64::EPSILON * scale || lengths_fail)
}

/// Checks a triangle soup; collects every problem, each naming the element.
pub fn validate(positions: &[Point3<f64>], triangles: &[[u32; 3]]) -> ValidationReport {
    match analyse(positions, triangles) {
        Ok((_, warnings)) => ValidationReport { problems: warnings },
        Err(report) => report,
    }
}

/// Validates and, when no problem is fatal, builds the connectivity.
pub(crate) fn analyse(
    positions: &[Point3<f64>],
    tris: &[[u32; 3]],
) -> Result<(HalfedgeMesh, Vec<Problem>), ValidationReport> {
    let nv = positions.len();
    let nf = tris.len();
    let mut problems = Vec::new();
    if nv == 0 || nf == 0 {
        problems.push(Problem::Empty { vertices: nv, faces: nf });
        return Err(ValidationReport { problems });
    }
    if nv >= INVALID as usize || 3 * nf + 3 * nf >= INVALID as usize {
        // Ids are u32: report the size as an out-of-range index rather than overflow.
        problems.push(Problem::IndexOutOfRange {
            face: FaceId(0),
            corner: 0,
            index: nv.max(nf) as u64,
            vertex_count: INVALID as usize - 1,
        });
        return Err(ValidationReport { problems });
    }
    for (v, p) in positions.iter().enumerate() {
        if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
            problems.push(Problem::NonFiniteCoordinate { vertex: VertexId::new(v), position: [p.x, p.y, p.z] });
        }
    }
    let mut good = vec![true; nf];
    for (f, t) in tris.iter().enumerate() {
        for (c, &i) in t.iter().enumerate() {
            if i as usize >= nv {
                problems.push(Problem::IndexOutOfRange {
                    face: FaceId::new(f),
                    corner: c,
                    index: u64::from(i),
                    vertex_count: nv,
                });
                good[f] = false;
            }
        }
        if good[f] && (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
            let vertex = if t[0] == t[1] || t[0] == t[2] { t[0] } else { t[1] };
            problems.push(Problem::RepeatedVertex { face: FaceId::new(f), vertex: VertexId(vertex) });
            good[f] = false;
        }
    }
    // Duplicate faces: same vertex set, whatever the orientation.
    let mut keyed: Vec<([u32; 3], u32)> = (0..nf)
        .filter(|&f| good[f])
        .map(|f| {
            let mut k = tris[f];
            k.sort_unstable();
            (k, f as u32)
        })
        .collect();
    keyed.sort_unstable();
    for w in keyed.windows(2) {
        if w[0].0 == w[1].0 {
            let first = keyed[keyed.partition_point(|x| x.0 < w[1].0)].1;
            problems.push(Problem::DuplicateFace {
                face: FaceId(w[1].1),
                first: FaceId(first),
                vertices: w[1].0.map(VertexId),
            });
            good[w[1].1 as usize] = false;
        }
    }
    drop(keyed);

    let groups = group_edges(nv, tris, &good);
    let mut non_manifold_edges = false;
    let mut conflicts = 0usize;
    let mut first_conflict = None;
    let mut fans = UnionFind::new(3 * nf);
    for g in groups.groups() {
        let (a, b) = corner(tris, g[0]);
        if g.len() > 2 {
            non_manifold_edges = true;
            let mut faces: Vec<FaceId> = g.iter().map(|&h| FaceId(h / 3)).collect();
            faces.sort_unstable();
            faces.dedup();
            problems.push(Problem::NonManifoldEdge { vertices: [VertexId(a.min(b)), VertexId(a.max(b))], faces });
        } else if g.len() == 2 && corner(tris, g[0]).0 == corner(tris, g[1]).0 {
            conflicts += 1;
            first_conflict.get_or_insert([VertexId(a.min(b)), VertexId(a.max(b))]);
        }
        join_fans(tris, g, &mut fans);
    }
    // Non-manifold vertices: corners of one vertex in more than one fan.
    let mut first_root = vec![INVALID; nv];
    let mut pinched = Vec::new();
    for c in 0..3 * nf as u32 {
        if !good[(c / 3) as usize] {
            continue;
        }
        let v = tris[(c / 3) as usize][(c % 3) as usize] as usize;
        let r = fans.find_mut(c);
        if first_root[v] == INVALID {
            first_root[v] = r;
        } else if first_root[v] != r {
            pinched.push((v as u32, r));
        }
    }
    if !pinched.is_empty() {
        let mut roots: Vec<(u32, u32)> = pinched.iter().map(|&(v, _)| (v, first_root[v as usize])).collect();
        roots.extend_from_slice(&pinched);
        roots.sort_unstable();
        roots.dedup();
        for run in roots.chunk_by(|x, y| x.0 == y.0) {
            problems.push(Problem::NonManifoldVertex { vertex: VertexId(run[0].0), fans: run.len() });
        }
    }
    if conflicts > 0 && !non_manifold_edges && good.iter().all(|&g| g) {
        match propagate_orientation(tris, &groups) {
            Orientation::NonOrientable { at: (h, p) } => {
                let (a, b) = corner(tris, h);
                problems.push(Problem::NonOrientable {
                    edge: [VertexId(a.min(b)), VertexId(a.max(b))],
                    faces: [FaceId(h / 3), FaceId(p / 3)],
                });
            }
            Orientation::Orientable { flips, .. } => problems.push(Problem::InconsistentOrientation {
                edges: conflicts,
                first_edge: first_conflict.unwrap_or([VertexId(0), VertexId(0)]),
                faces_to_flip: flips,
            }),
        }
    } else if conflicts > 0 {
        problems.push(Problem::InconsistentOrientation {
            edges: conflicts,
            first_edge: first_conflict.unwrap_or([VertexId(0), VertexId(0)]),
            faces_to_flip: 0,
        });
    }

    // Non-fatal findings.
    let unreferenced: Vec<VertexId> = (0..nv).filter(|&v| first_root[v] == INVALID).map(VertexId::new).collect();
    if !unreferenced.is_empty() {
        problems.push(Problem::UnreferencedVertices { vertices: unreferenced });
    }
    for (f, t) in tris.iter().enumerate() {
        if good[f] {
            let (area, zero) = embedded_area(t.map(|i| &positions[i as usize]));
            if zero {
                problems.push(Problem::ZeroAreaFace { face: FaceId::new(f), area });
            }
        }
    }

    if problems.iter().any(Problem::is_fatal) {
        problems.sort_by_key(|p| !p.is_fatal());
        return Err(ValidationReport { problems });
    }
    Ok((connect(nv, tris, &groups), problems))
}

/// Builds the halfedge structure of a validated manifold, consistently oriented soup.
fn connect(nv: usize, tris: &[[u32; 3]], groups: &EdgeGroups) -> HalfedgeMesh {
    let nf = tris.len();
    let mut tail: Vec<u32> = tris.iter().flat_map(|t| t.iter().copied()).collect();
    let mut twin = vec![INVALID; 3 * nf];
    for g in groups.groups() {
        match *g {
            [a, b] => {
                twin[a as usize] = b;
                twin[b as usize] = a;
            }
            [a] => {
                let b = tail.len() as u32;
                tail.push(corner(tris, a).1);
                twin[a as usize] = b;
                twin.push(a);
            }
            _ => unreachable!("validated manifold"),
        }
    }
    let nb = tail.len() - 3 * nf;
    let mut vertex_halfedge = vec![INVALID; nv];
    for h in 0..3 * nf {
        vertex_halfedge[tail[h] as usize] = h as u32;
    }
    for b in 3 * nf..tail.len() {
        vertex_halfedge[tail[b] as usize] = b as u32;
    }
    // A boundary halfedge's next starts where it ends: at a manifold vertex that is unique.
    let mut boundary_next = vec![INVALID; nb];
    let mut boundary_prev = vec![INVALID; nb];
    for (k, next) in boundary_next.iter_mut().enumerate() {
        let b = 3 * nf + k;
        let head = tail[twin[b] as usize];
        let n = vertex_halfedge[head as usize];
        *next = n;
        boundary_prev[n as usize - 3 * nf] = b as u32;
    }
    let mut edge = vec![INVALID; tail.len()];
    let mut edge_halfedge = Vec::with_capacity(3 * nf / 2 + nb);
    for h in 0..3 * nf {
        if edge[h] == INVALID {
            let e = edge_halfedge.len() as u32;
            edge[h] = e;
            edge[twin[h] as usize] = e;
            edge_halfedge.push(h as u32);
        }
    }
    tail.shrink_to_fit();
    HalfedgeMesh {
        n_vertices: nv,
        n_faces: nf,
        tail,
        twin,
        edge,
        boundary_next,
        boundary_prev,
        edge_halfedge,
        vertex_halfedge,
        components: Default::default(),
    }
}
