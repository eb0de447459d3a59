//! Cones moved so that the handle loops turn by lattice rotations: Theorem 3.5's rotational
//! condition met by where the cones are, so that the metric compensation has little left to do.
//!
//! On genus ≥ 1 the flat cone metric's handle loops turn by rotations that depend on the cones'
//! places (their Abel–Jacobi sum, [`model`](self) docs), not on their curvatures alone, and are
//! in general not multiples of `q = 2π/N`. The compensation
//! ([`compensate_with_flips`](crate::compensation::compensate_with_flips)) then moves each loop
//! to the nearest multiple by changing the metric — non-conformally, by up to 0.78 rad of
//! rotation per loop — and the quads grow or shear along the loops (botijo: log edge lengths
//! changed by 1.6, more than the cones' own distortion bound). [`shift_cones`] instead moves the
//! cones, each within a small disc of where it was placed: a loop turns by
//! `κ (s_γ(b) − s_γ(a))` when a cone of curvature κ goes from `a` to `b` (a linear model, one
//! factorization and one solve per loop), and greedy moves bring every loop near a multiple of
//! `q`; the flat cone metric is solved again after each round and the rotations measured in it.
//!
//! For cones the user did not place (automatic cones): a user's spec is theirs, and moving it
//! would repair it silently.
//!
//! ```
//! use metrosy_mesh::shapes;
//! use metrosy_remesh::Lattice;
//! use metrosy_remesh::cone_shift::{ShiftOptions, shift_cones};
//! use metrosy_mesh::VertexId;
//!
//! // A torus with a ± pair of cones: the loops turn by whatever the pair's placement gives.
//! let torus = shapes::torus(3.0, 1.0, 48, 16);
//! let cones = [(VertexId(8), 1), (VertexId(400), -1)];
//! let shift = shift_cones(&torus, &cones, &ShiftOptions::DEFAULT.with_max_move(0.5).with_min_disc(0.0)).unwrap();
//! assert!(shift.max_after() <= shift.max_before());
//! ```

mod model;
mod search;

use crate::RemeshError;
use crate::flat::FlatTriangulation;
use crate::lattice::Lattice;
use metrosy_holonomy::{BasisError, BasisOptions, Connection, DualLoop, HomologyBasis, holonomy};
use metrosy_mesh::{EdgeData, GeometryError, SurfaceMesh, VertexId, dijkstra, intrinsic};
use metrosy_sparse::SolverError;
use model::{LoopModel, ModelError};
use search::{Cone, Search, greedy, off_lattice};

/// Options of [`shift_cones`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct ShiftOptions {
    /// The lattice whose rotations (multiples of `2π/N`) the loops should turn by.
    pub lattice: Lattice,
    /// How far a cone may go from where it was, along edge paths, as a fraction of
    /// `√(surface area)` (0.03 is about two quad edges of a 5000-quad remesh).
    pub max_move: f64,
    /// Rounds of moves, each followed by a new flat cone metric and measured rotations.
    pub rounds: usize,
    /// Stop when every loop is within this of a lattice rotation (radians).
    pub tolerance: f64,
    /// Moves per round, at most.
    pub max_moves: usize,
    /// Shift only where a cone's disc holds at least this many vertices on average: on a mesh
    /// about as coarse as the remesh a one-vertex move is a large step, the linear model misses
    /// (fertility_9k at 5000 quads, 19 vertices a disc: a loop predicted at 0.18 rad off the
    /// lattice measured 0.27) and the moved cones leave curvature without a cone.
    pub min_disc: f64,
}

impl ShiftOptions {
    /// Square lattice, moves up to 0.03 √area, 3 rounds, tolerance 0.01 rad, 1000 moves a round,
    /// discs of 24 vertices or more.
    pub const DEFAULT: Self =
        Self { lattice: Lattice::Square, max_move: 0.03, rounds: 3, tolerance: 0.01, max_moves: 1000, min_disc: 24.0 };
    /// With this lattice.
    pub fn with_lattice(mut self, lattice: Lattice) -> Self {
        self.lattice = lattice;
        self
    }
    /// With this largest move (fraction of `√area`).
    pub fn with_max_move(mut self, max_move: f64) -> Self {
        self.max_move = max_move;
        self
    }
    /// With this many rounds.
    pub fn with_rounds(mut self, rounds: usize) -> Self {
        self.rounds = rounds;
        self
    }
    /// With this tolerance (radians).
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }
    /// With this smallest mean disc (vertices).
    pub fn with_min_disc(mut self, vertices: f64) -> Self {
        self.min_disc = vertices;
        self
    }
}

impl Default for ShiftOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Why the cones could not be shifted.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ShiftError {
    /// The cones do not fit the mesh or the lattice (the remesher's own checks, naming the vertex).
    #[error(transparent)]
    Cones(#[from] Box<RemeshError>),
    /// The handle loops could not be found.
    #[error(transparent)]
    Basis(#[from] BasisError),
    /// A triangle of the input or of the flat cone metric is degenerate.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// The loops' model could not be solved.
    #[error("the loops' model: {0}")]
    Solver(#[from] SolverError),
    /// An option out of its range.
    #[error("the option {name} = {value} is not {range}")]
    Option {
        /// The option's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        range: &'static str,
    },
}

impl From<ModelError> for ShiftError {
    fn from(e: ModelError) -> Self {
        match e {
            ModelError::Geometry(e) => Self::Geometry(e),
            ModelError::Solver(e) => Self::Solver(e),
        }
    }
}

/// Why [`shift_cones`] left the cones where they were.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ShiftSkip {
    /// Genus 0, or no cones: no handle loop turns by anything the cones could change.
    #[error("no handle loops (genus 0) or no cones")]
    NoHandles,
    /// The mesh is too coarse for the cones' discs ([`ShiftOptions::min_disc`]).
    #[error("the mesh is too coarse: {mean_disc:.1} vertices in a cone's disc on average, fewer than {min_disc}")]
    Coarse {
        /// Vertices per disc, on average.
        mean_disc: f64,
        /// The option's smallest.
        min_disc: f64,
    },
}

/// The cones after [`shift_cones`], and what the loops did.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct ConeShift {
    /// The cones `(vertex, k)` (curvature `2πk/N`), in vertex order.
    pub cones: Vec<(VertexId, i32)>,
    /// Each handle loop's rotation off the nearest lattice rotation before the moves, radians,
    /// in `(−q/2, q/2]` (empty on genus 0).
    pub before: Vec<f64>,
    /// The same after the moves.
    pub after: Vec<f64>,
    /// Whether `before` and `after` were measured in the flat cone metric on the input
    /// triangulation (`false`: where that metric needs flips, they are the linear model's
    /// prediction from the input's own metric).
    pub measured: bool,
    /// Cone moves made up to the configuration kept (a cone may move more than once).
    pub moves: usize,
    /// Rounds run.
    pub rounds: usize,
    /// The largest distance of a cone from where it was (edge paths, mesh units).
    pub max_distance: f64,
    /// Why nothing was done, if so (then `before` and `after` are empty).
    pub skipped: Option<ShiftSkip>,
}

impl ConeShift {
    /// The largest `|before|` (0 without loops).
    pub fn max_before(&self) -> f64 {
        self.before.iter().fold(0.0, |m, x| m.max(x.abs()))
    }
    /// The largest `|after|` (0 without loops).
    pub fn max_after(&self) -> f64 {
        self.after.iter().fold(0.0, |m, x| m.max(x.abs()))
    }
}

/// Moves `cones` (`(vertex, k)`, curvature `2πk/N` at the lattice's order N) so that the handle
/// loops of `mesh` turn by lattice rotations in the flat cone metric (module docs). Each cone
/// stays within `max_move · √area` of where it was and never goes onto or next to another; the
/// cones' curvatures do not change. After each round the flat cone metric is solved again and
/// the configuration whose largest measured rotation off the lattice is smallest is kept (the
/// cones as given if no round improves on them). On genus 0 (no handle loops), or on a mesh too
/// coarse for the moves ([`ShiftOptions::min_disc`]), the cones come back as given, and
/// [`ConeShift::skipped`] says why.
pub fn shift_cones(
    mesh: &SurfaceMesh,
    cones: &[(VertexId, i32)],
    options: &ShiftOptions,
) -> Result<ConeShift, ShiftError> {
    check(options)?;
    let lattice = options.lattice;
    let q = lattice.angle();
    lattice.spec_from_sings(mesh, lattice.order(), cones).map_err(Box::new)?;
    let mut shift = ConeShift {
        cones: cones_sorted(cones),
        before: Vec::new(),
        after: Vec::new(),
        measured: true,
        moves: 0,
        rounds: 0,
        max_distance: 0.0,
        skipped: None,
    };
    if mesh.genus() == 0 || shift.cones.is_empty() {
        shift.skipped = Some(ShiftSkip::NoHandles);
        return Ok(shift);
    }
    let input = mesh.edge_lengths();
    let basis = HomologyBasis::new(mesh, &input, &BasisOptions::default())?;
    let loops: Vec<DualLoop> = basis.handles().map(|g| g.dual_loop.clone()).collect();
    let area: f64 = intrinsic::face_areas(mesh, &input)?.iter().map(|(_, a)| a).sum();
    let radius = options.max_move * area.sqrt();
    let defects: Vec<f64> =
        intrinsic::curvatures(mesh, &intrinsic::corner_angles(mesh, &input)?).iter().map(|(_, &k)| k).collect();
    let mut state: Vec<Cone> = shift
        .cones
        .iter()
        .map(|&(v, k)| Cone {
            kappa: q * f64::from(k),
            at: v,
            disc: dijkstra::within(mesh, &input, v, radius)
                .into_iter()
                .filter(|&(w, _)| mesh.is_interior_vertex(w))
                .collect(),
        })
        .collect();
    let mean_disc = state.iter().map(|c| c.disc.len() as f64).sum::<f64>() / state.len() as f64;
    if mean_disc < options.min_disc {
        // Not measured either: the flat cone metric is the remesher's to solve.
        shift.skipped = Some(ShiftSkip::Coarse { mean_disc, min_disc: options.min_disc });
        return Ok(shift);
    }
    let (mut residuals, mut lengths) = match measure(mesh, &state, lattice, &loops)? {
        Some(m) => (m.rotations.iter().map(|&r| off_lattice(r, q)).collect::<Vec<_>>(), m.lengths),
        None => {
            shift.measured = false;
            (predicted(mesh, &input, &state, &loops, q)?, input.clone())
        }
    };
    shift.before = residuals.clone();
    let search = Search { mesh, defects: &defects, q, tolerance: options.tolerance, max_moves: options.max_moves };
    let worst = |r: &[f64]| r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    // The best measured configuration so far: a round whose moves the nonlinear metric turns
    // worse than the model said (a coarse region) is undone.
    let mut best = (worst(&residuals), positions(&state), residuals.clone(), 0);
    while shift.rounds < options.rounds && residuals.iter().any(|r| r.abs() > options.tolerance) {
        let model = LoopModel::new(mesh, &lengths, &loops)?;
        let moves = greedy(&search, &model, &mut state, &residuals);
        shift.rounds += 1;
        shift.moves += moves.count;
        if moves.count == 0 {
            break;
        }
        residuals = moves.residuals;
        if !shift.measured {
            // Without the flat cone metric on the input triangulation there is nothing to
            // measure: one round on the input's model, its prediction reported as such.
            best = (worst(&residuals), positions(&state), residuals.clone(), shift.moves);
            break;
        }
        match measure(mesh, &state, lattice, &loops)? {
            Some(m) => {
                residuals = m.rotations.iter().map(|&r| off_lattice(r, q)).collect();
                lengths = m.lengths;
                if worst(&residuals) < best.0 {
                    best = (worst(&residuals), positions(&state), residuals.clone(), shift.moves);
                }
            }
            // The moved cones' metric needs flips: back to the best measured configuration.
            None => break,
        }
    }
    let (_, at, residuals, moves) = best;
    for (c, v) in state.iter_mut().zip(at) {
        c.at = v;
    }
    shift.moves = moves;
    shift.after = residuals;
    shift.max_distance =
        state.iter().map(|c| c.disc.iter().find(|&&(w, _)| w == c.at).map_or(0.0, |&(_, d)| d)).fold(0.0, f64::max);
    let mut moved: Vec<(VertexId, i32)> = state.iter().zip(&shift.cones).map(|(c, &(_, k))| (c.at, k)).collect();
    moved.sort();
    shift.cones = moved;
    Ok(shift)
}

fn positions(cones: &[Cone]) -> Vec<VertexId> {
    cones.iter().map(|c| c.at).collect()
}

fn check(options: &ShiftOptions) -> Result<(), ShiftError> {
    let bad = |name, value, range| Err(ShiftError::Option { name, value, range });
    if !(options.max_move.is_finite() && options.max_move >= 0.0) {
        return bad("max_move", options.max_move, "finite and non-negative");
    }
    if !(options.min_disc.is_finite() && options.min_disc >= 0.0) {
        return bad("min_disc", options.min_disc, "finite and non-negative");
    }
    if !(options.tolerance.is_finite() && options.tolerance >= 0.0) {
        return bad("tolerance", options.tolerance, "finite and non-negative");
    }
    Ok(())
}

/// The cones without zero curvatures, in vertex order.
fn cones_sorted(cones: &[(VertexId, i32)]) -> Vec<(VertexId, i32)> {
    let mut c: Vec<_> = cones.iter().copied().filter(|c| c.1 != 0).collect();
    c.sort();
    c
}

/// The loops' rotations in a flat cone metric on the input triangulation, and its lengths.
struct Measured {
    rotations: Vec<f64>,
    lengths: EdgeData<f64>,
}

/// The loops' rotations in the flat cone metric of `cones` on the input triangulation, and its
/// lengths; `None` where that metric needs flips.
fn measure(
    mesh: &SurfaceMesh,
    cones: &[Cone],
    lattice: Lattice,
    loops: &[DualLoop],
) -> Result<Option<Measured>, ShiftError> {
    let q = lattice.angle();
    let sings: Vec<(VertexId, i32)> = cones.iter().map(|c| (c.at, (c.kappa / q).round() as i32)).collect();
    let (spec, _) = lattice.spec_from_sings(mesh, lattice.order(), &sings).map_err(Box::new)?;
    let flat = match FlatTriangulation::on_input(mesh, &spec, 1e-9) {
        Ok(flat) => flat,
        Err(RemeshError::IntrinsicRouteNeeded(_) | RemeshError::MetricResidual { .. }) => return Ok(None),
        Err(e) => return Err(Box::new(e).into()),
    };
    let rho = Connection::from_lengths(mesh, &flat.lengths)?;
    let rotations = loops.iter().map(|l| holonomy(&rho, l).unwrap_or(f64::NAN)).collect();
    Ok(Some(Measured { rotations, lengths: flat.lengths }))
}

/// The loops' rotations off the lattice as the input metric's linear model predicts them for
/// the flat cone metric of `cones`: `hol(γ) + s_γ · (K̂ − K)`.
fn predicted(
    mesh: &SurfaceMesh,
    input: &EdgeData<f64>,
    cones: &[Cone],
    loops: &[DualLoop],
    q: f64,
) -> Result<Vec<f64>, ShiftError> {
    let model = LoopModel::new(mesh, input, loops)?;
    let angles = intrinsic::corner_angles(mesh, input)?;
    let mut change: Vec<f64> = intrinsic::curvatures(mesh, &angles).iter().map(|(_, k)| -k).collect();
    for c in cones {
        change[c.at.index()] += c.kappa;
    }
    let rho = Connection::from_lengths(mesh, input)?;
    Ok(loops
        .iter()
        .zip(&model.sensitivity)
        .map(|(l, s)| {
            let hol = holonomy(&rho, l).unwrap_or(f64::NAN);
            off_lattice(hol + s.iter().zip(&change).map(|(a, b)| a * b).sum::<f64>(), q)
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy_mesh::shapes;
    use metrosy_metric::{Flips, NewtonOptions, vertex_scaling};

    /// A torus fine enough for the model, with a ± pair of cones.
    fn torus() -> (SurfaceMesh, Vec<(VertexId, i32)>) {
        let mesh = shapes::torus(3.0, 1.0, 96, 32);
        (mesh, vec![(VertexId(10), 1), (VertexId(32 * 48 + 20), -1)])
    }

    /// The handle loops' rotations off the lattice in the flat cone metric of `cones`, solved
    /// and measured here with the metric and holonomy crates directly.
    fn off(mesh: &SurfaceMesh, cones: &[(VertexId, i32)], loops: &[DualLoop]) -> Vec<f64> {
        let spec = metrosy_metric::ConeSpec::from_cones(mesh, cones, 4).unwrap();
        let options = NewtonOptions::default().with_flips(Flips::None);
        let metric = vertex_scaling(mesh, &mesh.edge_lengths(), &spec, &options).unwrap();
        let rho = Connection::from_lengths(mesh, &metric.lengths).unwrap();
        loops.iter().map(|l| off_lattice(holonomy(&rho, l).unwrap(), std::f64::consts::FRAC_PI_2)).collect()
    }

    /// The linear model predicts the turn of the loops when one cone moves by one vertex, as the
    /// nonlinear flat cone metric measures it, to 15 % (measured: 8 %; the move changes the metric
    /// most near the cone, where the linearization is least exact).
    #[test]
    fn the_model_predicts_a_cone_move() {
        let (mesh, cones) = torus();
        let basis = HomologyBasis::new(&mesh, &mesh.edge_lengths(), &BasisOptions::default()).unwrap();
        let loops: Vec<DualLoop> = basis.handles().map(|g| g.dual_loop.clone()).collect();
        let spec = metrosy_metric::ConeSpec::from_cones(&mesh, &cones, 4).unwrap();
        let metric =
            vertex_scaling(&mesh, &mesh.edge_lengths(), &spec, &NewtonOptions::default().with_flips(Flips::None))
                .unwrap();
        let model = LoopModel::new(&mesh, &metric.lengths, &loops).unwrap();
        let before = off(&mesh, &cones, &loops);
        let (a, kappa) = (cones[0].0, std::f64::consts::FRAC_PI_2);
        let mut checked = 0;
        for b in mesh.outgoing(a).map(|h| mesh.head(h)).take(3) {
            let moved = [(b, 1), cones[1]];
            let after = off(&mesh, &moved, &loops);
            for ((x, y), d) in before.iter().zip(&after).zip(model.turn(kappa, a, b)) {
                let measured = off_lattice(y - x, std::f64::consts::FRAC_PI_2);
                assert!((measured - d).abs() <= 0.15 * d.abs() + 1e-4, "predicted {d:e}, measured {measured:e}");
                checked += usize::from(d.abs() > 1e-3);
            }
        }
        assert!(checked >= 2, "the moves must turn some loop: {checked}");
    }

    /// `shift_cones` brings both loops of the torus from up to π/4 to within 0.05 of a lattice
    /// rotation (two cones on a 96 × 32 grid: the vertices are that coarse), as measured here,
    /// keeps the curvatures, and moves no cone farther than allowed (the test's own Dijkstra
    /// over every vertex).
    #[test]
    fn shifted_cones_turn_the_loops_by_lattice_rotations() {
        let (mesh, cones) = torus();
        let options = ShiftOptions::DEFAULT.with_max_move(0.4);
        let shift = shift_cones(&mesh, &cones, &options).unwrap();
        assert!(shift.measured && shift.skipped.is_none() && shift.moves > 0, "{shift:?}");
        let basis = HomologyBasis::new(&mesh, &mesh.edge_lengths(), &BasisOptions::default()).unwrap();
        let loops: Vec<DualLoop> = basis.handles().map(|g| g.dual_loop.clone()).collect();
        let before = off(&mesh, &cones, &loops);
        let after = off(&mesh, &shift.cones, &loops);
        let worst = |r: &[f64]| r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(worst(&before) > 0.1, "the test's cones must be off the lattice: {before:?}");
        assert!(worst(&after) <= 0.05, "after the shift: {after:?} (before {before:?})");
        for (x, y) in after.iter().zip(&shift.after) {
            assert!((x - y).abs() < 1e-6, "reported {y}, measured {x}");
        }
        let mut ks: Vec<i32> = shift.cones.iter().map(|c| c.1).collect();
        ks.sort();
        assert_eq!(ks, [-1, 1]);
        let area: f64 = intrinsic::face_areas(&mesh, &mesh.edge_lengths()).unwrap().iter().map(|(_, a)| a).sum();
        let lengths = mesh.edge_lengths();
        for &(from, k) in &cones {
            let to = shift.cones.iter().find(|c| c.1 == k).unwrap().0;
            // Bellman–Ford style relaxation: no heap shared with the code tested.
            let mut dist = vec![f64::INFINITY; mesh.num_vertices()];
            dist[from.index()] = 0.0;
            let mut changed = true;
            while changed {
                changed = false;
                for e in mesh.edges() {
                    let h = mesh.edge_halfedge(e);
                    let (i, j) = (mesh.tail(h).index(), mesh.head(h).index());
                    for (p, q) in [(i, j), (j, i)] {
                        if dist[p] + lengths[e] < dist[q] - 1e-12 {
                            dist[q] = dist[p] + lengths[e];
                            changed = true;
                        }
                    }
                }
            }
            assert!(dist[to.index()] <= 0.4 * area.sqrt() + 1e-9, "{from} → {to}: {}", dist[to.index()]);
        }
    }

    /// Genus 0 and a coarse mesh are left as they are, and say why.
    #[test]
    fn nothing_to_shift_is_said() {
        let sphere = shapes::icosphere(2);
        let cones: Vec<_> = [0, 3, 5, 7, 12, 20, 30, 40].iter().map(|&i| (VertexId(i), 1)).collect();
        let s = shift_cones(&sphere, &cones, &ShiftOptions::DEFAULT).unwrap();
        assert_eq!((s.skipped, s.moves, s.cones.clone()), (Some(ShiftSkip::NoHandles), 0, cones));
        let (mesh, cones) = (shapes::torus(3.0, 1.0, 24, 8), vec![(VertexId(3), 1), (VertexId(100), -1)]);
        let s = shift_cones(&mesh, &cones, &ShiftOptions::DEFAULT).unwrap();
        assert!(matches!(s.skipped, Some(ShiftSkip::Coarse { .. })), "{s:?}");
        assert_eq!(s.cones, cones);
        let bad = shift_cones(&mesh, &cones, &ShiftOptions::DEFAULT.with_max_move(f64::NAN));
        assert!(matches!(bad, Err(ShiftError::Option { name: "max_move", .. })));
        let outside = shift_cones(&mesh, &[(VertexId(100_000), 1)], &ShiftOptions::DEFAULT);
        assert!(matches!(outside, Err(ShiftError::Cones(_))), "{outside:?}");
    }
}
