//! P's edge paths straightened into geodesics of the flat cone metric, made edges of the mesh by
//! edge splits.
//!
//! Why this works without flips: away from the cones the metric is flat, so a strip of triangles
//! along a path develops into the plane and the shortest path through it is a polyline (the
//! funnel algorithm). Each round takes the path as a polyline over the fixed mesh (the vertices
//! it passes and the points where it crosses edges), puts into the strip the triangles it runs
//! through and, at every vertex it passes, the fan on the side it turns to (the side whose angle
//! is below π), and replaces it by the strip's shortest path. That path bends only at strip
//! vertices, turning away from the strip; the next round opens the fans on those sides. It stops
//! when at every vertex passed the angles on both sides are at least π − [`TOL`]: a straight
//! line of the flat metric (a geodesic, locally shortest). Only then are its crossings inserted
//! as vertices, by edge splits that carry the metric exactly (Stewart's theorem on the split
//! triangles' lengths), and the angles are measured again on the split mesh. The length falls
//! with every round, and the result is the shortest path in the path's homotopy class among the
//! cones (the metric's universal cover over the cone-punctured surface is CAT(0), so that
//! geodesic is unique and two of them meet minimally: disjoint paths stay disjoint, Sharp and
//! Crane 2020, §3).
//!
//! Cones and the other paths are obstacles: a strip's portals are edges the path crosses or
//! edges at vertices it passes, never another path's edge, so the new path cannot cross one;
//! a new path through a cone or another path's vertex is refused. Then that edge of P keeps its
//! edge path ([`Straightening::kept`]): in its homotopy class the geodesic would run through the
//! cone (the class is the edge path's among the cones, and a taut path can catch on a cone the
//! edge path went round) or lean on the other edge.

use super::polyline::{self, Ev, Fail};
use super::splitmesh::{Located, SplitMesh};
use super::{Polyhedron, PolyhedronError, StraightenFailure};
use metrosy_mesh::VertexId;
use std::f64::consts::PI;

/// How far below π an angle on either side of a straightened path may be (radians).
pub const TOL: f64 = 1e-9;

/// Crossings within this fraction of an edge's end are that end. Why: a flat triangle is held by
/// its lengths, and a needle with a side `t` times the others holds its angles only to about
/// `ε / t` (ε the round-off of a length): a split at `t = 10⁻¹¹`, which is where a geodesic
/// through a vertex of a symmetric mesh crosses its edges, would leave angles off by 10⁻⁵.
/// Moving the path onto the vertex instead bends it by about `t` times the edge over the
/// distance to its next corner, below [`TOL`] here. (Between the two, `t` about 10⁻⁸, neither
/// meets [`TOL`]: the final check refuses such a path; on generic meshes about one crossing in
/// 10⁸ falls there.)
const SNAP: f64 = 1e-9;

/// A vertex whose smaller side angle is this close to π counts as straight when the fans'
/// sides are chosen ([`fan_sides`]).
const STRAIGHT: f64 = 1e-7;

/// Passes over the edges that could not be straightened yet.
const PASSES: usize = 4;

/// Rounds per path before giving up.
const MAX_ROUNDS: usize = 200;

/// What the straightening did.
#[derive(Clone, Debug, PartialEq)]
pub struct Straightening {
    /// Rounds of the funnel over all paths.
    pub rounds: usize,
    /// Edges split at crossings.
    pub splits: usize,
    /// The smallest angle on either side of any interior vertex of any path, after all splits
    /// (π for a path that crosses edges only; `None` when no path has an interior vertex).
    pub min_side_angle: Option<f64>,
    /// Sum of the paths' flat lengths before and after (the metric of the split mesh).
    pub length_before: f64,
    /// See `length_before`.
    pub length_after: f64,
    /// The edges of P kept as edge paths: those whose shortest path in their class would run
    /// through a cone or touch another edge of P (in the edge path's class among the cones a taut
    /// path can catch on a cone the edge path went round), with the vertex and the reason. Every
    /// other edge is straight.
    pub kept: Vec<(usize, u32, StraightenFailure)>,
}

/// Who a vertex belongs to.
const FREE: u32 = u32::MAX;
const CONE: u32 = u32::MAX - 1;

/// Straightens every path of `paths` (one per edge of P, vertex paths of `mesh`) in place.
pub(crate) fn straighten(
    mesh: &mut SplitMesh,
    poly: &Polyhedron,
    paths: &mut [Vec<VertexId>],
) -> Result<Straightening, PolyhedronError> {
    let mut owner = vec![FREE; mesh.num_vertices()];
    for c in &poly.cones {
        owner[c.vertex as usize] = CONE;
    }
    for (e, p) in paths.iter().enumerate() {
        for v in p.get(1..p.len().saturating_sub(1)).unwrap_or(&[]) {
            owner[v.index()] = e as u32;
        }
    }
    let mut report = Straightening {
        rounds: 0,
        splits: 0,
        min_side_angle: None,
        length_before: total_length(mesh, paths),
        length_after: 0.0,
        kept: Vec::new(),
    };
    // Passes over the edges not yet straight: an edge refused because it would touch another
    // one's edge path may pass once that one is straight (it has moved); the passes stop when
    // one straightens nothing.
    let mut todo: Vec<usize> = (0..paths.len()).collect();
    for _ in 0..PASSES {
        report.kept.clear();
        let before = todo.len();
        for &e in &todo {
            let path: Vec<u32> = paths[e].iter().map(|v| v.0).collect();
            let (path, rounds) = match straighten_path(mesh, path, &mut owner, e as u32, &mut report.splits) {
                Ok(done) => done,
                // The rounds leave the mesh as it was; the edge path stays (and stays an obstacle).
                Err((vertex, why @ (StraightenFailure::ThroughCone | StraightenFailure::TouchesEdge { .. }))) => {
                    report.kept.push((e, vertex, why));
                    continue;
                }
                Err((vertex, why)) => {
                    let (from, to) = (poly.edges[e].a, poly.edges[e].b);
                    return Err(PolyhedronError::Straighten { edge: e, from, to, vertex, why });
                }
            };
            report.rounds += rounds;
            paths[e] = path.into_iter().map(VertexId).collect();
        }
        todo = report.kept.iter().map(|k| k.0).collect();
        if todo.is_empty() || todo.len() == before {
            break;
        }
    }
    // Checked again for all paths at the end: later paths' splits cut the triangles at earlier
    // paths' vertices (which keeps their angles, up to round-off).
    let mut min = None::<f64>;
    for (e, p) in paths.iter().enumerate() {
        if report.kept.iter().any(|k| k.0 == e) {
            continue;
        }
        let p: Vec<u32> = p.iter().map(|v| v.0).collect();
        let fail = |vertex: u32, why| PolyhedronError::Straighten {
            edge: e,
            from: poly.edges[e].a,
            to: poly.edges[e].b,
            vertex,
            why,
        };
        let sides = side_angles(mesh, &p).map_err(|v| fail(v, StraightenFailure::Degenerate))?;
        for (i, s) in sides.iter().enumerate() {
            let a = s[0].min(s[1]);
            if a < PI - TOL {
                return Err(fail(p[i + 1], StraightenFailure::NotConverged { rounds: report.rounds, angle: a }));
            }
            min = Some(min.map_or(a, |m| m.min(a)));
        }
    }
    report.min_side_angle = min;
    report.length_after = total_length(mesh, paths);
    Ok(report)
}

/// Straightens one path (`me` in `owner`, which follows the splits); returns it and the rounds.
/// The rounds run on a polyline over the fixed mesh; only the straight result is inserted.
fn straighten_path(
    mesh: &mut SplitMesh,
    path: Vec<u32>,
    owner: &mut Vec<u32>,
    me: u32,
    splits: &mut usize,
) -> Result<(Vec<u32>, usize), Fail> {
    let mut line: Vec<Ev> = path.iter().map(|&v| Ev::V(v)).collect();
    let mut rounds = 0;
    loop {
        let turns = polyline::turns(mesh, &line)?;
        let worst = turns.iter().map(|t| (t.at, t.sides[0].min(t.sides[1]))).min_by(|a, b| a.1.total_cmp(&b.1));
        let Some((at, angle)) = worst else { break };
        if angle >= PI - TOL {
            break;
        }
        let Ev::V(vertex) = line[at] else { break };
        if rounds == MAX_ROUNDS {
            return Err((vertex, StraightenFailure::NotConverged { rounds, angle }));
        }
        rounds += 1;
        let sides: Vec<[f64; 2]> = turns.iter().map(|t| t.sides).collect();
        line = polyline::round(mesh, &line, &turns, &fan_sides(&sides), SNAP)?;
        for ev in line.get(1..line.len().saturating_sub(1)).unwrap_or(&[]) {
            if let Ev::V(v) = *ev {
                obstacle(owner, v, me)?;
            }
        }
    }
    let path = insert(mesh, &line, &path, owner, me, splits)?;
    Ok((path, rounds))
}

/// Refuses a vertex of the new path that is a cone or another path's.
fn obstacle(owner: &[u32], v: u32, me: u32) -> Result<(), Fail> {
    match owner.get(v as usize).copied().unwrap_or(FREE) {
        CONE => Err((v, StraightenFailure::ThroughCone)),
        who if who != FREE && who != me => Err((v, StraightenFailure::TouchesEdge { other: who as usize })),
        _ => Ok(()),
    }
}

/// The polyline's crossings made vertices by splits, in order: each lies on an edge of the
/// triangle the previous point ends in, so consecutive points become neighbours. Returns the
/// edge path and marks it in `owner` instead of the `old` one.
fn insert(
    mesh: &mut SplitMesh,
    line: &[Ev],
    old: &[u32],
    owner: &mut Vec<u32>,
    me: u32,
    splits: &mut usize,
) -> Result<Vec<u32>, Fail> {
    let mut next: Vec<u32> = Vec::with_capacity(line.len());
    for &ev in line {
        let v = match ev {
            Ev::V(v) => v,
            Ev::X(a, b, t) => match mesh.locate(a, b, t, SNAP) {
                Located::Vertex(v) => v,
                Located::Edge(a, b, t) => {
                    *splits += 1;
                    mesh.split(a, b, t).ok_or((a, StraightenFailure::Degenerate))?
                }
            },
        };
        if next.last() == Some(&v) {
            continue;
        }
        if let Some(&u) = next.last() {
            if !mesh.has_edge(u, v) {
                return Err((u, StraightenFailure::NotAnEdgePath { next: v }));
            }
        }
        next.push(v);
    }
    let mut seen = std::collections::HashSet::new();
    if let Some(&v) = next.iter().find(|&&v| !seen.insert(v)) {
        return Err((v, StraightenFailure::NotSimple));
    }
    owner.resize(mesh.num_vertices(), FREE);
    for (i, &v) in next.iter().enumerate() {
        let inner = i > 0 && i + 1 < next.len();
        if inner {
            obstacle(owner, v, me)?;
        }
    }
    for &v in old {
        if owner[v as usize] == me {
            owner[v as usize] = FREE;
        }
    }
    for &v in next.get(1..next.len().saturating_sub(1)).unwrap_or(&[]) {
        owner[v as usize] = me;
    }
    Ok(next)
}

/// Which side's fan each interior vertex puts into the strip (`true`: left). A vertex where the
/// path bends opens the side it bends towards (the angle below π), so the path can move there.
/// A vertex where it goes straight (both sides π, as at every inserted crossing) takes the side
/// of the nearest bending vertex along the path: the path moves towards that side around it, and
/// a straight vertex whose fan were on the other side would hold it back (it would become a bend
/// of its own, and the path would creep one fan per round).
fn fan_sides(sides: &[[f64; 2]]) -> Vec<bool> {
    let bending = |s: &[f64; 2]| s[0].min(s[1]) < PI - STRAIGHT;
    let n = sides.len();
    // The nearest bending vertex's side from the left and from the right, with its distance.
    let mut from_before: Vec<Option<(usize, bool)>> = vec![None; n];
    let mut last = None;
    for i in 0..n {
        if bending(&sides[i]) {
            last = Some((i, sides[i][0] <= sides[i][1]));
        }
        from_before[i] = last.map(|(j, side)| (i - j, side));
    }
    let mut out = vec![true; n];
    let mut next = None;
    for i in (0..n).rev() {
        if bending(&sides[i]) {
            next = Some((i, sides[i][0] <= sides[i][1]));
        }
        let after = next.map(|(j, side)| (j - i, side));
        out[i] = match (from_before[i], after) {
            (Some((d0, s0)), Some((d1, s1))) => {
                if d0 <= d1 {
                    s0
                } else {
                    s1
                }
            }
            (Some((_, s)), None) | (None, Some((_, s))) => s,
            (None, None) => sides[i][0] <= sides[i][1],
        };
    }
    out
}

/// Every face of P's corner angles in the flat metric, at its corners in order: the angle at
/// the cone swept counter-clockwise from the face's side to the next corner to its side from the
/// previous corner (the face lies on the left of its sides). P's own angles are π/2 (squares)
/// and π/3 (triangles); with straight sides the patch maps' distortion is what these differ by.
/// `None` where a side's first step is not an edge at the cone or a triangle is degenerate.
pub fn patch_corner_angles(
    mesh: &metrosy_mesh::SurfaceMesh,
    flat: &metrosy_mesh::EdgeData<f64>,
    poly: &Polyhedron,
    paths: &[Vec<VertexId>],
) -> Vec<Vec<Option<f64>>> {
    let conn = mesh.connectivity();
    let len = |h: metrosy_mesh::HalfedgeId| flat.get(conn.edge(h)).copied();
    let corner = |h: metrosy_mesh::HalfedgeId| {
        // The angle at tail(h) in face(h), from the lengths.
        let n = conn.next(h);
        let (a, b, c) = (len(h)?, len(n)?, len(conn.next(n))?);
        metrosy_mesh::intrinsic::triangle_angles(b, c, a).map(|t| t[0])
    };
    // Side k of face f from its corner k, as vertices (None where P and the paths disagree).
    let side = |f: usize, k: usize| -> Option<Vec<VertexId>> {
        let &(e, forward) = poly.face_edges.get(f)?.get(k)?;
        let mut p = paths.get(e)?.clone();
        if !forward {
            p.reverse();
        }
        (p.len() >= 2 && p.iter().all(|v| v.index() < mesh.num_vertices())).then_some(p)
    };
    (0..poly.faces.len())
        .map(|f| {
            let n = poly.faces[f].len();
            (0..n)
                .map(|k| {
                    let (out, back) = (side(f, k)?, side(f, (k + n - 1) % n)?);
                    let (c, to, from) = (out[0], out[1], back[back.len() - 2]);
                    // Counter-clockwise about c from `to` until `from`.
                    let mut h = super::patches::halfedge_between(conn, c, to)?;
                    let mut sum = 0.0;
                    for _ in 0..conn.valence(c) {
                        if conn.head(h) == from {
                            return Some(sum);
                        }
                        conn.face(h)?;
                        sum += corner(h)?;
                        // The next outgoing halfedge counter-clockwise: c → x of face (c, to, x).
                        h = conn.twin(conn.prev(h));
                    }
                    None
                })
                .collect()
        })
        .collect()
}

/// The flat length of all paths.
fn total_length(mesh: &SplitMesh, paths: &[Vec<VertexId>]) -> f64 {
    paths.iter().flat_map(|p| p.windows(2)).map(|w| mesh.length(w[0].0, w[1].0).unwrap_or(f64::NAN)).sum()
}

/// The angles `[left, right]` at every interior vertex of `path` (left: counter-clockwise from
/// the next vertex to the previous one); `Err(vertex)` where one cannot be measured.
pub(crate) fn side_angles(mesh: &SplitMesh, path: &[u32]) -> Result<Vec<[f64; 2]>, u32> {
    path.windows(3)
        .map(|w| {
            let (p, v, q) = (w[0], w[1], w[2]);
            match (mesh.sweep(v, q, p), mesh.sweep(v, p, q)) {
                (Some(l), Some(r)) => Ok([l, r]),
                _ => Err(v),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy_mesh::SurfaceMesh;
    use metrosy_mesh::nalgebra::Point3;
    use metrosy_mesh::refine::Refinement;

    /// A planar n × n grid of unit squares, each cut by the diagonal of alternating direction.
    fn grid(n: u32) -> SurfaceMesh {
        let mut p = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                p.push(Point3::new(i as f64, j as f64, 0.0));
            }
        }
        let id = |i: u32, j: u32| j * (n + 1) + i;
        let mut t = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                if (i + j) % 2 == 0 {
                    t.push([a, b, c]);
                    t.push([a, c, d]);
                } else {
                    t.push([a, b, d]);
                    t.push([b, c, d]);
                }
            }
        }
        SurfaceMesh::new(p, t).unwrap()
    }

    #[test]
    fn a_staircase_on_a_flat_grid_becomes_the_straight_segment() {
        let n = 10;
        let mesh = grid(n);
        let id = |i: u32, j: u32| j * (n + 1) + i;
        // From (1, 1) to (8, 5) by a staircase of edges: right, up, right, ….
        let mut path = vec![id(1, 1)];
        let (mut i, mut j) = (1, 1);
        while (i, j) != (8, 5) {
            if i < 8 && (j == 5 || (i - 1) * 4 <= (j - 1) * 7) {
                i += 1;
            } else {
                j += 1;
            }
            path.push(id(i, j));
        }
        let mut m = SplitMesh::new(&Refinement::identity(&mesh), &mesh.edge_lengths());
        let mut owner = vec![FREE; m.num_vertices()];
        let mut splits = 0;
        let (p, rounds) = straighten_path(&mut m, path, &mut owner, 0, &mut splits).unwrap();
        let length: f64 = p.windows(2).map(|w| m.length(w[0], w[1]).unwrap()).sum();
        let straight = (7.0f64 * 7.0 + 4.0 * 4.0).sqrt();
        assert!((length - straight).abs() < 1e-12, "{length} vs {straight} after {rounds} rounds");
        for s in side_angles(&m, &p).unwrap() {
            assert!((s[0] - PI).abs() < 1e-12 && (s[1] - PI).abs() < 1e-12, "{s:?}");
        }
        assert!(splits > 0);
    }

    #[test]
    fn straight_vertices_open_the_side_of_the_nearest_bend() {
        // Bends left at 0 and right at 4; the straight vertices between follow the nearer one.
        let sides = [[2.0, 2.0 * PI - 2.0], [PI, PI], [PI, PI], [PI, PI], [2.0 * PI - 2.5, 2.5]];
        assert_eq!(fan_sides(&sides), vec![true, true, true, false, false]);
    }
}
