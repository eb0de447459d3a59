//! Mixed triangle–quad remeshing from a user polyhedron (the paper's §4.1.3 and Fig. 1 c–d, the
//! "obelisk"): the user gives the faces of a polyhedron P whose vertices are cones of the mesh
//! and whose faces are quadrilaterals and triangles. The flat cone metric with the curvatures
//! K̂(s) = 2π − Σ (π/2 per quad, π/3 per triangle at s) makes the surface the polyhedron P
//! (squares and equilateral triangles); it carries a mixed field — 4-RoSy on the square faces,
//! 6-RoSy on the triangle faces, one direction shared along every edge of P — and a mixed
//! tessellation. No planar lattice has P's holonomy (it contains rotations by π/6), so the
//! tessellation is made face by face, the charts glued by isometries that map an edge of P onto
//! itself and keep its 1-D lattice.
//!
//! The stages, one module each:
//!
//! | module | what |
//! |---|---|
//! | [`spec`] | [`Polyhedron`]: parse and validate P, its edges, the rotation at every cone, the cone table |
//! | `paths` | P's edges as disjoint shortest edge paths in the flat cone metric, their order at every cone |
//! | [`straighten`] | the paths straightened into geodesics of the metric, their crossings made vertices (with `funnel`, `polyline`, `splitmesh`) |
//! | [`patches`] | the mesh cut along the paths into one disk per face of P |
//! | [`classes`] | integer classes of P's edges (union-find) and their lattice steps `n_c` |
//! | [`chart`] | every patch mapped onto its convex target (Tutte, bijective by construction) |
//! | [`tessellate`] | lattice points lifted to the surface, shared along P's edges, joined into faces |
//! | [`field`] | the mixed field per output face and per input face |
//! | [`net`] | the patch maps unfolded into P's net (for pictures) |
//!
//! What is *not* done (see `docs/REMESH.md`): the flat cone metric with P's curvatures is
//! conformal to the surface, so its patches are flat polygons with straight sides but not
//! squares and equilateral triangles (their corner angles differ from π/2 and π/3), and the
//! patch maps are Tutte maps into the targets — so the output's faces are squares and
//! equilateral triangles up to that distortion, while the counts, valences and angle sums below
//! are exact. An edge of P whose geodesic would run through a cone keeps its edge path.
//!
//! ```
//! use metrosy_mesh::shapes;
//! use metrosy_remesh::polyhedron::{MixedOptions, Polyhedron, mixed_remesh};
//! use metrosy_remesh::Size;
//!
//! // A cube P on an icosphere: the 8 vertices nearest the cube's corners.
//! let sphere = shapes::icosphere(3);
//! let corner = |x: f64, y: f64, z: f64| {
//!     let d = metrosy_mesh::nalgebra::Vector3::new(x, y, z).normalize();
//!     sphere.vertices().max_by(|&a, &b| {
//!         let da = sphere.position(a).coords.normalize().dot(&d);
//!         let db = sphere.position(b).coords.normalize().dot(&d);
//!         da.total_cmp(&db)
//!     }).unwrap().0 as u64
//! };
//! let c: Vec<u64> = [(-1., -1., -1.), (1., -1., -1.), (1., 1., -1.), (-1., 1., -1.),
//!                    (-1., -1., 1.), (1., -1., 1.), (1., 1., 1.), (-1., 1., 1.)]
//!     .iter().map(|&(x, y, z)| corner(x, y, z)).collect();
//! let faces = vec![
//!     vec![c[0], c[3], c[2], c[1]], vec![c[4], c[5], c[6], c[7]], vec![c[0], c[1], c[5], c[4]],
//!     vec![c[1], c[2], c[6], c[5]], vec![c[2], c[3], c[7], c[6]], vec![c[3], c[0], c[4], c[7]],
//! ];
//! let p = Polyhedron::new(&faces, &sphere).unwrap();
//! let r = mixed_remesh(&sphere, &p, &MixedOptions::default().with_size(Size::Length(0.25))).unwrap();
//! // Six n × n squares: every output face a quad.
//! assert!(r.tessellation.mesh.faces.iter().all(|f| f.len() == 4));
//! ```

pub mod chart;
pub mod classes;
mod error;
pub mod field;
mod funnel;
pub mod net;
pub mod patches;
mod paths;
mod polyline;
pub mod spec;
mod splitmesh;
pub mod straighten;
pub mod tessellate;

pub use classes::Classes;
pub use error::{PolyhedronError, StraightenFailure};
pub use spec::{ConeRow, PolyEdge, Polyhedron};
pub use straighten::Straightening;

use crate::Size;
use chart::Chart;
use metrosy_mesh::refine::Refinement;
use metrosy_mesh::{SurfaceMesh, VertexId};
use metrosy_metric::{ConeSpec, Method, NewtonOptions, cone_metric};
use patches::Patch;
use tessellate::Tessellation;

/// Options of [`mixed_remesh`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct MixedOptions {
    /// Target edge length (the paths' 3D length per lattice step) or face count.
    pub size: Size,
    /// How often the whole mesh may be refined (every edge split) when the paths cannot be made
    /// disjoint or do not cut the mesh into P's faces.
    pub max_refinements: usize,
    /// Newton options of the flat cone metric.
    pub newton: NewtonOptions,
    /// Whether P's edge paths are straightened into geodesics of the flat cone metric
    /// ([`straighten`]) before the patches are cut; without it they stay shortest edge paths.
    pub straighten: bool,
}

impl Default for MixedOptions {
    fn default() -> Self {
        Self { size: Size::Faces(2000), max_refinements: 2, newton: NewtonOptions::default(), straighten: true }
    }
}

impl MixedOptions {
    /// Sets [`MixedOptions::size`].
    pub fn with_size(mut self, size: Size) -> Self {
        self.size = size;
        self
    }
    /// Sets [`MixedOptions::max_refinements`].
    pub fn with_max_refinements(mut self, max_refinements: usize) -> Self {
        self.max_refinements = max_refinements;
        self
    }
    /// Sets [`MixedOptions::newton`].
    pub fn with_newton(mut self, newton: NewtonOptions) -> Self {
        self.newton = newton;
        self
    }
    /// Sets [`MixedOptions::straighten`].
    pub fn with_straighten(mut self, straighten: bool) -> Self {
        self.straighten = straighten;
        self
    }
}

/// The mixed remesh and everything on the way.
#[derive(Clone, Debug)]
pub struct MixedRemesh {
    /// The polyhedron.
    pub polyhedron: Polyhedron,
    /// The mesh the paths and patches live on: the input, refined where needed (its first
    /// vertices are the input's; every face knows its input face).
    pub refinement: Refinement,
    /// Whole-mesh refinements that were needed.
    pub refinements: usize,
    /// Chords (edges joining two path vertices) split before the patch maps.
    pub chords_split: usize,
    /// Rounds in which a path was blocked by paths running side by side and the edges between
    /// path vertices were split (on the last whole-mesh refinement level).
    pub blocked_rounds: usize,
    /// `max |K̂ − K|` of the flat cone metric the paths were found in.
    pub metric_residual: f64,
    /// One path per edge of P (vertices of the refined mesh), from its `a` to its `b`.
    pub paths: Vec<Vec<VertexId>>,
    /// The flat cone metric on the refined mesh: one length per edge of `refinement.mesh`
    /// (with straightening exact through the splits, without it the conformal factors of split
    /// edges' midpoints interpolated).
    pub flat: metrosy_mesh::EdgeData<f64>,
    /// What the straightening did (`None` when it was off).
    pub straightening: Option<Straightening>,
    /// Every path's length in the flat cone metric, scaled so that their sum is the paths' total
    /// 3D length (the classes' `n_c` are made from these).
    pub metric_lengths: Vec<f64>,
    /// Every path's vertices' arc-length fractions in the flat metric, from its `a` (0) to its
    /// `b` (1): where both patch maps place them.
    pub arc: Vec<Vec<f64>>,
    /// Every path's 3D length.
    pub lengths: Vec<f64>,
    /// The target edge length used.
    pub h: f64,
    /// The integer classes of P's edges.
    pub classes: Classes,
    /// The patches, one per face of P (same order).
    pub patches: Vec<Patch>,
    /// Their maps.
    pub charts: Vec<Chart>,
    /// The output.
    pub tessellation: Tessellation,
}

/// Remeshes `mesh` by the polyhedron `poly`: see the module docs.
pub fn mixed_remesh(
    mesh: &SurfaceMesh,
    poly: &Polyhedron,
    options: &MixedOptions,
) -> Result<MixedRemesh, PolyhedronError> {
    match options.size {
        Size::Length(h) if !(h.is_finite() && h > 0.0) => {
            return Err(PolyhedronError::Size { what: "edge length", value: h });
        }
        Size::Faces(0) => return Err(PolyhedronError::Size { what: "face count", value: 0.0 }),
        _ => {}
    }
    // A polyhedron is validated against one mesh; refuse it on another rather than index past it.
    let nv = mesh.num_vertices();
    for (face, f) in poly.faces.iter().enumerate() {
        for &v in f {
            if v as usize >= nv {
                return Err(PolyhedronError::VertexOutOfRange { face, vertex: v as u64, vertices: nv });
            }
            if !mesh.is_referenced(VertexId(v)) {
                return Err(PolyhedronError::UnreferencedVertex { face, vertex: v });
            }
        }
    }
    let cones: Vec<(VertexId, i32)> = poly.cones.iter().map(|c| (VertexId(c.vertex), c.twelfths)).collect();
    let mut refinement = Refinement::identity(mesh);
    let refine_err = |e: metrosy_mesh::refine::RefineError| PolyhedronError::Refine(e.to_string());
    let euclid: Vec<f64> =
        poly.edges.iter().map(|e| (mesh.position(VertexId(e.a)) - mesh.position(VertexId(e.b))).norm()).collect();
    let mut level = 0;
    loop {
        let result = attempt(&refinement, poly, &cones, &euclid, options, level);
        match result {
            Ok((found, split, chords_split, patches)) => {
                return finish(poly, options, split, level, chords_split, found, patches);
            }
            Err(
                PolyhedronError::PathBlocked { .. } | PolyhedronError::ConeOrder { .. } | PolyhedronError::Patch { .. },
            ) if level < options.max_refinements => {
                let all: Vec<_> = refinement.mesh.edges().collect();
                refinement = refinement.then_split(&all).map_err(refine_err)?;
                level += 1;
            }
            Err(e) => return Err(e),
        }
    }
}

/// How often the chords between blocked paths are split before the whole mesh is refined.
const CHORD_ROUNDS: usize = 6;

/// P's edges found on a mesh.
struct Found {
    /// One path per edge of P.
    paths: Vec<Vec<VertexId>>,
    /// The flat metric's residual.
    residual: f64,
    /// Every path's segment lengths in the metric.
    segments: Vec<Vec<f64>>,
    /// Rounds of chord splits a blocked path needed.
    rounds: usize,
    /// The flat metric's lengths on the final (split) mesh.
    flat: metrosy_mesh::EdgeData<f64>,
    /// The straightening's report.
    straightening: Option<Straightening>,
}

/// One attempt on `refinement`'s mesh: the flat cone metric with P's curvatures, the paths —
/// where one is blocked by the earlier ones (two paths running side by side leave no vertex
/// between them), the edges joining path vertices are split and the search goes on with the
/// paths made — their order at the cones, the chords split, and the patches.
fn attempt(
    refinement: &Refinement,
    poly: &Polyhedron,
    cones: &[(VertexId, i32)],
    euclid: &[f64],
    options: &MixedOptions,
    level: usize,
) -> Result<(Found, Refinement, usize, Vec<Patch>), PolyhedronError> {
    let refine_err = |e: metrosy_mesh::refine::RefineError| PolyhedronError::Refine(e.to_string());
    let (base, metric) = if options.straighten {
        unfolded(refinement, cones, options)?
    } else {
        (refinement.clone(), solve(refinement, cones, options)?)
    };
    let mut u: Vec<f64> = metric.u.as_slice().to_vec();
    let mut current = base;
    let mut prefix: Vec<Vec<VertexId>> = Vec::new();
    let mut round = 0;
    let paths = loop {
        let lengths = metric_lengths(&current.mesh, &u);
        match paths::shortest_paths(current.mesh.connectivity(), &lengths, euclid, poly, &prefix, level) {
            Ok(p) => break p,
            Err(blocked) => {
                let chords = patches::chords(current.mesh.connectivity(), &blocked.made);
                if round == CHORD_ROUNDS || chords.is_empty() {
                    return Err(blocked.error);
                }
                extend_u(&mut u, &current.mesh, &chords);
                current = current.then_split(&chords).map_err(refine_err)?;
                prefix = blocked.made;
                round += 1;
            }
        }
    };
    paths::check_order(current.mesh.connectivity(), poly, &paths)?;
    let residual = metric.max_residual;
    let (split, flat, paths, chords_split, straightening) = if options.straighten {
        // The metric's own lengths on the mesh the paths live on: solved again when chords
        // were split for blocked paths (midpoint factors would only approximate it).
        if round == 0 {
            straightened(&current, &metric, poly, paths)?
        } else {
            let mut paths = paths;
            let exact = unfolded_with_paths(&mut current, &mut paths, cones, options)?;
            straightened(&current, &exact, poly, paths)?
        }
    } else {
        let conn = current.mesh.connectivity();
        let chords = patches::chords(conn, &paths);
        extend_u(&mut u, &current.mesh, &chords);
        let split =
            if chords.is_empty() { current.clone() } else { current.then_split(&chords).map_err(refine_err)? };
        let flat = metric_lengths(&split.mesh, &u);
        (split, flat, paths, chords.len(), None)
    };
    let conn = split.mesh.connectivity();
    // Segment lengths of every path in the metric (paths follow mesh edges by construction).
    let along = |p: &Vec<VertexId>| -> Vec<f64> {
        p.windows(2).map(|w| patches::halfedge_between(conn, w[0], w[1]).map_or(0.0, |h| flat[conn.edge(h)])).collect()
    };
    let segments = paths.iter().map(along).collect();
    let patches = patches::patches(conn, poly, &paths)?;
    let found = Found { paths, residual, segments, rounds: round, flat, straightening };
    Ok((found, split, chords_split, patches))
}

/// The paths straightened on `mesh` in the metric `exact`, the chords between path vertices
/// split (exactly in the metric too), the order at the cones checked again.
fn straightened(
    mesh: &Refinement,
    exact: &metrosy_metric::ConeMetric,
    poly: &Polyhedron,
    mut paths: Vec<Vec<VertexId>>,
) -> Result<Cut, PolyhedronError> {
    if !exact.folded_faces.is_empty() {
        let first = paths.iter().position(|p| p.len() > 2).unwrap_or(0);
        return Err(PolyhedronError::Straighten {
            edge: first,
            from: poly.edges.get(first).map_or(0, |e| e.a),
            to: poly.edges.get(first).map_or(0, |e| e.b),
            vertex: exact.folded_faces[0].0,
            why: StraightenFailure::FoldedMetric { faces: exact.folded_faces.len() },
        });
    }
    let mut split = splitmesh::SplitMesh::new(mesh, &exact.lengths);
    let report = straighten::straighten(&mut split, poly, &mut paths)?;
    let chords = split_chords(&mut split, &paths);
    let (refined, flat) = split.into_refinement().map_err(PolyhedronError::Refine)?;
    paths::check_order(refined.mesh.connectivity(), poly, &paths)?;
    Ok((refined, flat, paths, chords, Some(report)))
}

/// The mesh the patches are cut from: the refined mesh, its flat lengths, the paths on it, the
/// chords split and the straightening's report.
type Cut = (Refinement, metrosy_mesh::EdgeData<f64>, Vec<Vec<VertexId>>, usize, Option<Straightening>);

/// Splits every edge between two path vertices that is not a path edge at its midpoint (see
/// [`patches::chords`]); returns how many.
fn split_chords(mesh: &mut splitmesh::SplitMesh, paths: &[Vec<VertexId>]) -> usize {
    let mut on = vec![false; mesh.num_vertices()];
    let mut path_edges = std::collections::HashSet::new();
    for p in paths {
        for v in p {
            on[v.index()] = true;
        }
        for w in p.windows(2) {
            path_edges.insert((w[0].0.min(w[1].0), w[0].0.max(w[1].0)));
        }
    }
    let mut chords: Vec<(u32, u32)> =
        mesh.edges().filter(|&(a, b)| on[a as usize] && on[b as usize] && !path_edges.contains(&(a, b))).collect();
    // Sorted: the split order numbers the new vertices, which should not depend on hashing.
    chords.sort_unstable();
    chords.into_iter().filter(|&(a, b)| mesh.split(a, b, 0.5).is_some()).count()
}

/// The flat cone metric with P's curvatures on `mesh`.
fn solve(
    mesh: &Refinement,
    cones: &[(VertexId, i32)],
    options: &MixedOptions,
) -> Result<metrosy_metric::ConeMetric, PolyhedronError> {
    let conn = mesh.mesh.connectivity();
    let spec = ConeSpec::from_cones(conn, cones, 12)?;
    Ok(cone_metric(Method::VertexScaling, conn, &mesh.mesh.edge_lengths(), &spec, &options.newton, |_| {})?)
}

/// How often the edges of folded faces are split before the straightener gives up on a mesh.
const FOLD_ROUNDS: usize = 4;

/// The metric on `mesh`, refined where it folds: when the solve needed intrinsic flips that fold
/// some input faces (their chords in the metric are not a positive triangle), the lengths of the
/// mesh do not carry the metric there and the straightener, which develops triangles from their
/// lengths, cannot use them. Splitting the folded faces' edges and solving again gives a mesh
/// whose triangles carry its metric (on bimba one round).
fn unfolded(
    mesh: &Refinement,
    cones: &[(VertexId, i32)],
    options: &MixedOptions,
) -> Result<(Refinement, metrosy_metric::ConeMetric), PolyhedronError> {
    let mut mesh = mesh.clone();
    let mut metric = solve(&mesh, cones, options)?;
    for _ in 0..FOLD_ROUNDS {
        if metric.folded_faces.is_empty() {
            break;
        }
        let conn = mesh.mesh.connectivity();
        let edges: Vec<_> = metric.folded_faces.iter().flat_map(|&f| conn.face_edges(f)).collect();
        mesh = mesh.then_split(&edges).map_err(|e| PolyhedronError::Refine(e.to_string()))?;
        metric = solve(&mesh, cones, options)?;
    }
    Ok((mesh, metric))
}

/// The metric solved again on `mesh` (after chord splits for blocked paths), refined where it
/// folds as [`unfolded`] does; a split path edge takes its midpoint into the path.
fn unfolded_with_paths(
    mesh: &mut Refinement,
    paths: &mut [Vec<VertexId>],
    cones: &[(VertexId, i32)],
    options: &MixedOptions,
) -> Result<metrosy_metric::ConeMetric, PolyhedronError> {
    let mut metric = solve(mesh, cones, options)?;
    for _ in 0..FOLD_ROUNDS {
        if metric.folded_faces.is_empty() {
            break;
        }
        let conn = mesh.mesh.connectivity();
        // The split numbers the midpoints after the old vertices, in the order of first use.
        let mut midpoint = std::collections::HashMap::new();
        let mut edges = Vec::new();
        for &f in &metric.folded_faces {
            for e in conn.face_edges(f) {
                let [a, b] = conn.edge_vertices(e);
                let next = (mesh.mesh.num_vertices() + midpoint.len()) as u32;
                midpoint.entry((a.0.min(b.0), a.0.max(b.0))).or_insert_with(|| {
                    edges.push(e);
                    VertexId(next)
                });
            }
        }
        *mesh = mesh.then_split(&edges).map_err(|e| PolyhedronError::Refine(e.to_string()))?;
        for p in paths.iter_mut() {
            let mut out = Vec::with_capacity(p.len() + 2);
            for (i, &v) in p.iter().enumerate() {
                if let Some(&w) = p.get(i + 1) {
                    out.push(v);
                    if let Some(&m) = midpoint.get(&(v.0.min(w.0), v.0.max(w.0))) {
                        out.push(m);
                    }
                } else {
                    out.push(v);
                }
            }
            *p = out;
        }
        metric = solve(mesh, cones, options)?;
    }
    Ok(metric)
}

/// A split edge's midpoint takes the mean conformal factor of its ends, in the order
/// `split_edges` numbers the new vertices (first use in the list).
fn extend_u(u: &mut Vec<f64>, mesh: &SurfaceMesh, split: &[metrosy_mesh::EdgeId]) {
    let mut seen = std::collections::HashSet::new();
    for &e in split {
        if seen.insert(e) {
            let [a, b] = mesh.edge_vertices(e);
            let mean = (u.get(a.index()).copied().unwrap_or(0.0) + u.get(b.index()).copied().unwrap_or(0.0)) / 2.0;
            u.push(mean);
        }
    }
}

/// Vertex scaling: the metric length of a mesh edge is `e^{(u_i + u_j)/2} ℓ_ij`.
fn metric_lengths(mesh: &SurfaceMesh, u: &[f64]) -> metrosy_mesh::EdgeData<f64> {
    let conn = mesh.connectivity();
    let mut lengths = mesh.edge_lengths();
    for e in conn.edges() {
        let [a, b] = conn.edge_vertices(e);
        let (ua, ub) = (u.get(a.index()).copied().unwrap_or(0.0), u.get(b.index()).copied().unwrap_or(0.0));
        lengths[e] *= ((ua + ub) / 2.0).exp();
    }
    lengths
}

fn finish(
    poly: &Polyhedron,
    options: &MixedOptions,
    refinement: Refinement,
    refinements: usize,
    chords_split: usize,
    found: Found,
    patches: Vec<Patch>,
) -> Result<MixedRemesh, PolyhedronError> {
    let Found { paths, residual: metric_residual, segments, rounds: blocked_rounds, flat, straightening } = found;
    let mesh = &refinement.mesh;
    let path_length =
        |p: &Vec<VertexId>| p.windows(2).map(|w| (mesh.position(w[1]) - mesh.position(w[0])).norm()).sum();
    let lengths: Vec<f64> = paths.iter().map(path_length).collect();
    let arc: Vec<Vec<f64>> = segments.iter().map(|s| chart::fractions(s.iter().copied())).collect();
    let raw: Vec<f64> = segments.iter().map(|s| s.iter().sum()).collect();
    // The flat metric's scale is a gauge: fix it so that P's edges have the same total length
    // as the paths in 3D, which makes `H` a length in the mesh's units.
    let scale = lengths.iter().sum::<f64>() / raw.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    let metric_lengths: Vec<f64> = raw.iter().map(|l| l * scale).collect();
    let h = match options.size {
        Size::Length(h) => h,
        Size::Faces(target) => size_for_faces(poly, &metric_lengths, target),
    };
    let classes = Classes::new(poly, &metric_lengths, h);
    let charts = patches
        .iter()
        .map(|p| chart::chart(mesh, &flat, poly, &classes, &paths, &arc, p))
        .collect::<Result<Vec<_>, _>>()?;
    let tessellation = tessellate::tessellate(mesh, poly, &classes, &paths, &arc, &patches, &charts)?;
    Ok(MixedRemesh {
        polyhedron: poly.clone(),
        refinements,
        chords_split,
        blocked_rounds,
        metric_residual,
        metric_lengths,
        arc,
        lengths,
        h,
        classes,
        patches,
        charts,
        tessellation,
        paths,
        flat,
        straightening,
        refinement,
    })
}

/// The edge length whose tessellation has about `target` faces (a few fixed-point steps of
/// `H ← H √(F(H) / target)`, keeping the best).
fn size_for_faces(poly: &Polyhedron, lengths: &[f64], target: usize) -> f64 {
    let total: f64 = lengths.iter().sum::<f64>() / lengths.len().max(1) as f64;
    let mut h = total / (target as f64 / poly.faces.len() as f64).sqrt().max(1.0);
    let mut best = (usize::MAX, h);
    for _ in 0..12 {
        let f = Classes::new(poly, lengths, h).face_count(poly);
        let miss = f.abs_diff(target);
        if miss < best.0 {
            best = (miss, h);
        }
        h *= (f as f64 / target as f64).sqrt();
    }
    best.1
}
