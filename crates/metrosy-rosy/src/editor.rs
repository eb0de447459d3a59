//! Harmonic editing of a designed field (DESIGN §3.5, the paper's §4.2).
//!
//! Orientation constraints rotate the field by a harmonic function ψ on the faces, with
//! `ψ_f = red_N(desired_f − θ_f)` at the constrained faces; length constraints set the log of
//! the length to a harmonic function with the given values there. Both solve the same face
//! (dual-graph) Laplacian with Dirichlet rows, whose symbolic analysis is done once: moving a
//! constraint costs one solve, adding or removing one a numeric refactorization and a solve.
//!
//! A rotation by a single-valued ψ changes no index and no turning number as long as principal
//! matching still reads every jump as `δ + ψ_g − ψ_f` (δ the jump before editing), i.e. while
//! `|δ + ψ_g − ψ_f| < π/N`: the sums of the jumps around every loop then change by the
//! telescoping `Σ (ψ_g − ψ_f) = 0`. [`Editor::field`] checks exactly this, edge by edge.

use crate::field::{FieldError, RosyField};
use crate::matching::{ConnectionCountError, check_connection, red_n};
use metrosy_holonomy::Connection;
use metrosy_mesh::{EdgeId, FaceData, FaceFrame, FaceId, SurfaceMesh};
use metrosy_sparse::SpdSolver;
use nalgebra::Vector3;
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// The positive weights `w_e` of the face Laplacian `(Lψ)_f = Σ_g w_fg (ψ_f − ψ_g)`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum DualWeights {
    /// `w_e = ℓ_e / |c_f − c_g|`: the edge length over the distance of the two face centroids
    /// (the dual-mesh analogue of the cotangent weights; insensitive to the mesh's density).
    #[default]
    LengthOverDistance,
    /// `w_e = 1`: the graph Laplacian of the dual graph.
    Uniform,
}

/// Options of an [`Editor`].
#[derive(Clone, Debug, Default, PartialEq)]
#[non_exhaustive]
pub struct EditorOptions {
    /// The weights of the face Laplacian.
    pub weights: DualWeights,
}

impl EditorOptions {
    /// Sets the weights of the face Laplacian.
    pub fn with_weights(mut self, weights: DualWeights) -> Self {
        self.weights = weights;
        self
    }
}

/// An editor cannot be built, a constraint is invalid, or an edit would change the topology.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EditorError {
    /// The field does not fit the mesh.
    #[error(transparent)]
    Field(#[from] FieldError),
    /// The connection does not fit the mesh.
    #[error(transparent)]
    Connection(#[from] ConnectionCountError),
    /// A constrained face is not a face of the mesh.
    #[error("{face} is out of range (mesh has {faces} faces)")]
    FaceOutOfRange {
        /// The face.
        face: FaceId,
        /// Faces of the mesh.
        faces: usize,
    },
    /// A face of an orientation constraint has zero area, so no tangent plane.
    #[error("{face} has zero area: it has no tangent plane to take a direction in")]
    DegenerateFace {
        /// The face.
        face: FaceId,
    },
    /// A desired direction is not finite, or (nearly) normal to its face.
    #[error("direction {direction:?} at {face} is not finite or has no component in the face plane")]
    BadDirection {
        /// The face.
        face: FaceId,
        /// The direction given.
        direction: [f64; 3],
    },
    /// A desired angle is not finite.
    #[error("angle {angle} at {face} is not finite")]
    BadAngle {
        /// The face.
        face: FaceId,
        /// The angle given.
        angle: f64,
    },
    /// A desired length is not a finite positive number.
    #[error("length {length} at {face} is not a finite positive number")]
    BadLength {
        /// The face.
        face: FaceId,
        /// The length given.
        length: f64,
    },
    /// A Laplacian weight is not a finite positive number (a zero-length edge, or two face
    /// centroids at the same point).
    #[error("{edge}: Laplacian weight {weight} is not a finite positive number")]
    BadWeight {
        /// The edge.
        edge: EdgeId,
        /// The weight.
        weight: f64,
    },
    /// The symbolic analysis of the Laplacian's pattern failed (cannot happen for a pattern
    /// built from a mesh; reported instead of a panic).
    #[error("the symbolic analysis of the face Laplacian's pattern ({faces} faces) failed")]
    Analysis {
        /// Faces of the mesh.
        faces: usize,
    },
    /// The Laplacian with Dirichlet rows could not be factored (cannot happen with
    /// positive weights; reported instead of a panic).
    #[error("the face Laplacian of the {system} constraints is not positive definite")]
    Factorization {
        /// "orientation" or "length".
        system: &'static str,
    },
    /// Principal matching would no longer read the jump across `edge` as `δ + ψ_g − ψ_f`: the
    /// edit would change the field's topology (see [`Editor::preserving_field`]).
    #[error("{edge}: edited jump {jump} is beyond π/N = {limit}; the edit would change the topology")]
    WouldChangeTopology {
        /// The edge.
        edge: EdgeId,
        /// `δ + ψ_g − ψ_f`.
        jump: f64,
        /// π/N.
        limit: f64,
    },
}

/// Whether setting a constraint added a new one or moved an existing one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConstraintChange {
    /// The face had no constraint of this kind: the next [`Editor::field`] refactors.
    Added,
    /// The face had one; only its value changed: the next [`Editor::field`] only solves.
    Moved,
}

/// How much work an [`Editor`] has done.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EditorStats {
    /// Symbolic analyses of the Laplacian's pattern (1: done once, at construction).
    pub symbolic_analyses: usize,
    /// Numeric factorizations for the orientation constraints.
    pub orientation_factorizations: usize,
    /// Numeric factorizations for the length constraints.
    pub length_factorizations: usize,
    /// Triangular solves (one per system per [`Editor::field`] with constraints of that kind).
    pub solves: usize,
}

impl EditorStats {
    /// All numeric factorizations.
    pub fn factorizations(&self) -> usize {
        self.orientation_factorizations + self.length_factorizations
    }
}

/// The edited field and whether its topology is that of the field before editing.
#[derive(Clone, Debug, PartialEq)]
pub struct EditResult {
    /// The edited field.
    pub field: RosyField,
    /// The harmonic rotation ψ applied to every face (0 in components without orientation
    /// constraints).
    pub rotation: FaceData<f64>,
    /// Whether principal matching reads every jump of the edited field as `δ + ψ_g − ψ_f`
    /// (to `1e-9`), so that every index and turning number is unchanged.
    pub preserved: bool,
    /// Interior edges where it does not.
    pub violations: usize,
    /// The edge of largest `|δ + ψ_g − ψ_f|` (`None` without interior edges).
    pub worst_edge: Option<EdgeId>,
    /// That largest `|δ + ψ_g − ψ_f|`.
    pub max_jump: f64,
    /// π/N.
    pub jump_limit: f64,
}

/// One interior edge of the dual graph: faces `f = face(h)`, `g = face(twin h)` of its canonical
/// halfedge h, with `ρ(h)` and the jump δ(h) before editing.
#[derive(Clone, Copy, Debug)]
struct DualEdge {
    edge: EdgeId,
    f: u32,
    g: u32,
    rho: f64,
    delta: f64,
}

impl DualEdge {
    /// `δ + ψ_g − ψ_f`, and whether principal matching of `edited` reads it.
    fn reading(&self, edited: &RosyField, rotation: &FaceData<f64>) -> (f64, bool) {
        let (f, g) = (FaceId(self.f), FaceId(self.g));
        let expected = self.delta + rotation[g] - rotation[f];
        let read = red_n(edited.angle(g) - edited.angle(f) - self.rho, edited.n());
        let reads_right = (read - expected).abs() <= READING_TOLERANCE;
        (expected, reads_right)
    }
}

/// The constraints of one kind and the factorization of their Dirichlet Laplacian.
#[derive(Default)]
struct System {
    /// Face → desired angle (orientation) or log length (length).
    values: BTreeMap<FaceId, f64>,
    /// The faces the current factorization was made for.
    factored_for: Option<Vec<FaceId>>,
    solver: Option<SpdSolver>,
    factorizations: usize,
}

/// Harmonic editing of an N-RoSy field with orientation and length constraints (DESIGN §3.5).
///
/// The face Laplacian (weights per [`DualWeights`]) is stored with its full pattern, one row
/// and column per face. For a given set of constrained faces, their rows and columns keep their
/// stored entries but with value 0 off the diagonal and 1 on it (the known values go to the
/// right-hand side), so every constraint set has the same pattern: the symbolic analysis is
/// done once, adding or removing a constraint costs one numeric factorization, and moving one
/// (new direction or length at the same face) only a solve. The faces of a component without
/// constraints of a kind are fixed the same way, which keeps the matrix definite and leaves
/// that component's field as it was.
///
/// Lengths: in a component with length constraints the log of the length is the harmonic
/// function with the constrained values, replacing the field's magnitudes there; elsewhere the
/// magnitudes stay (1 for a field without them).
///
/// ```
/// use metrosy_mesh::{FaceId, nalgebra::Vector3, shapes};
/// use metrosy_rosy::{Editor, MetricView, TopologyReport};
/// use metrosy_rosy::editor::EditorOptions;
/// use metrosy_rosy::propagate::{PropagationOptions, parallel_field};
///
/// let torus = shapes::torus(3.0, 1.0, 24, 12);
/// let metric = MetricView::of_embedding(&torus).unwrap();
/// let field = parallel_field(&torus, metric.connection(), 4, &PropagationOptions::default()).unwrap().field;
/// let mut editor = Editor::new(&torus, field.clone(), metric.connection(), &EditorOptions::default()).unwrap();
/// editor.set_orientation(FaceId(0), Vector3::new(0.0, 0.0, 1.0)).unwrap();
/// editor.set_length(FaceId(100), 2.0).unwrap();
/// let edit = editor.field().unwrap();
/// assert!((edit.field.magnitude(FaceId(100)) - 2.0).abs() < 1e-12);
/// // Moving a constraint is a solve, not a factorization.
/// let before = editor.stats();
/// editor.set_orientation(FaceId(0), Vector3::new(0.3, 0.1, 1.0)).unwrap();
/// let edit = editor.field().unwrap();
/// assert_eq!(editor.stats().factorizations(), before.factorizations());
/// // One orientation constraint on a closed surface: ψ is constant, the topology is kept.
/// assert!(edit.preserved);
/// let old = TopologyReport::new(&torus, &field, &metric).unwrap();
/// let new = TopologyReport::new(&torus, &edit.field, &metric).unwrap();
/// assert_eq!(old.singularities, new.singularities);
/// ```
pub struct Editor {
    field: RosyField,
    frames: Vec<Option<FaceFrame>>,
    face_component: Vec<u32>,
    num_components: usize,
    /// Neighbours of every face with the (summed) weight to each, CSR: `adj[adj_ptr[f]..adj_ptr[f+1]]`.
    adj_ptr: Vec<usize>,
    adj: Vec<(u32, f64)>,
    /// Weighted degree `Σ_g w_fg` of every face.
    degree: Vec<f64>,
    edges: Vec<DualEdge>,
    /// Row of every stored entry of the face Laplacian's pattern (both triangles).
    rows: Vec<usize>,
    /// The pattern analysed once; every factorization starts from a copy of it.
    analysed: SpdSolver,
    /// Column of every stored entry (the pattern holds rows).
    entry_col: Vec<u32>,
    /// Weight of every stored off-diagonal entry (the Laplacian's is −w).
    entry_weight: Vec<f64>,
    orientation: System,
    length: System,
    solves: usize,
    symbolic_analyses: usize,
}

/// Tolerance on `|red_N(θ'_g − θ'_f − ρ) − (δ + ψ_g − ψ_f)|`: a misread jump is off by ≈ 2π/N.
const READING_TOLERANCE: f64 = 1e-9;

impl std::fmt::Debug for Editor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Editor")
            .field("n", &self.field.n())
            .field("faces", &self.frames.len())
            .field("components", &self.num_components)
            .field("stats", &self.stats())
            .finish_non_exhaustive()
    }
}

impl Editor {
    /// An editor of `field` on `mesh`, whose topology is measured with `connection` (usually the
    /// embedding's, [`Connection::of_embedding`]). Builds the face Laplacian and analyses its
    /// pattern; fails on a field or connection that does not fit, or a weight that is not
    /// finite and positive.
    pub fn new(
        mesh: &SurfaceMesh,
        field: RosyField,
        connection: &Connection,
        options: &EditorOptions,
    ) -> Result<Self, EditorError> {
        field.check_mesh(mesh)?;
        check_connection(mesh, connection)?;
        let nf = mesh.num_faces();
        let frames: Vec<Option<FaceFrame>> = mesh.faces().map(|f| mesh.face_frame(f)).collect();
        let centroid = |f: FaceId| {
            let [a, b, c] = mesh.face_vertices(f).map(|v| mesh.position(v).coords);
            (a + b + c) / 3.0
        };
        let n = field.n();
        let mut edges = Vec::new();
        let mut neighbours: Vec<Vec<(u32, f64)>> = vec![Vec::new(); nf];
        for e in mesh.edges() {
            let h = mesh.edge_halfedge(e);
            let (Some(f), Some(g)) = (mesh.face(h), mesh.opposite_face(h)) else { continue };
            let rho = connection.angle(h);
            let delta = red_n(field.angle(g) - field.angle(f) - rho, n);
            edges.push(DualEdge { edge: e, f: f.0, g: g.0, rho, delta });
            if f == g {
                continue; // a self-loop adds nothing to a Laplacian
            }
            let w = match options.weights {
                DualWeights::Uniform => 1.0,
                DualWeights::LengthOverDistance => {
                    let [a, b] = mesh.edge_vertices(e);
                    (mesh.position(b) - mesh.position(a)).norm() / (centroid(g) - centroid(f)).norm()
                }
            };
            if !(w.is_finite() && w > 0.0) {
                return Err(EditorError::BadWeight { edge: e, weight: w });
            }
            neighbours[f.index()].push((g.0, w));
            neighbours[g.index()].push((f.0, w));
        }
        // Merge faces adjacent across several edges, sort, and lay out CSR and CSC (the matrix
        // is symmetric: column f holds f's neighbours and f itself, in row order).
        let (mut adj_ptr, mut adj, mut degree) = (Vec::with_capacity(nf + 1), Vec::new(), Vec::with_capacity(nf));
        let (mut col_ptr, mut row_idx) = (Vec::with_capacity(nf + 1), Vec::new());
        let (mut entry_col, mut entry_weight) = (Vec::new(), Vec::new());
        adj_ptr.push(0);
        col_ptr.push(0);
        for (f, list) in neighbours.iter_mut().enumerate() {
            list.sort_by_key(|&(g, _)| g);
            let start = adj.len();
            for &(g, w) in list.iter() {
                let len = adj.len();
                match adj.last_mut() {
                    Some((last, acc)) if len > start && *last == g => *acc += w,
                    _ => adj.push((g, w)),
                }
            }
            degree.push(adj[start..].iter().map(|&(_, w)| w).sum());
            adj_ptr.push(adj.len());
            let mut diagonal_done = false;
            for &(g, w) in &adj[start..] {
                if !diagonal_done && g as usize > f {
                    row_idx.push(f);
                    entry_col.push(f as u32);
                    entry_weight.push(0.0);
                    diagonal_done = true;
                }
                row_idx.push(g as usize);
                entry_col.push(f as u32);
                entry_weight.push(w);
            }
            if !diagonal_done {
                row_idx.push(f);
                entry_col.push(f as u32);
                entry_weight.push(0.0);
            }
            col_ptr.push(row_idx.len());
        }
        let rows = row_idx.clone();
        let analysed =
            SpdSolver::from_columns(nf, col_ptr, row_idx, &[]).map_err(|_| EditorError::Analysis { faces: nf })?;
        let comps = mesh.components();
        Ok(Self {
            field,
            frames,
            face_component: comps.face_component.as_slice().to_vec(),
            num_components: comps.components.len(),
            adj_ptr,
            adj,
            degree,
            edges,
            rows,
            analysed,
            entry_col,
            entry_weight,
            orientation: System::default(),
            length: System::default(),
            solves: 0,
            // The pattern is analysed here and nowhere else: every later factorization reuses it.
            symbolic_analyses: 1,
        })
    }

    /// The field before editing.
    pub fn base_field(&self) -> &RosyField {
        &self.field
    }
    /// Work done so far.
    pub fn stats(&self) -> EditorStats {
        EditorStats {
            symbolic_analyses: self.symbolic_analyses,
            orientation_factorizations: self.orientation.factorizations,
            length_factorizations: self.length.factorizations,
            solves: self.solves,
        }
    }
    /// The orientation constraints: face and desired angle in the face's frame.
    pub fn orientation_constraints(&self) -> impl Iterator<Item = (FaceId, f64)> + '_ {
        self.orientation.values.iter().map(|(&f, &a)| (f, a))
    }
    /// The length constraints: face and desired length.
    pub fn length_constraints(&self) -> impl Iterator<Item = (FaceId, f64)> + '_ {
        self.length.values.iter().map(|(&f, &l)| (f, l.exp()))
    }

    fn check_face(&self, face: FaceId) -> Result<(), EditorError> {
        if face.index() >= self.frames.len() {
            return Err(EditorError::FaceOutOfRange { face, faces: self.frames.len() });
        }
        Ok(())
    }

    /// Asks for the field at `face` to point along `direction` (projected into the face's
    /// plane); setting it again at the same face moves the constraint. Fails if the face is out
    /// of range or has zero area, or the direction is not finite or (nearly: its projection is
    /// under `1e-9` of its length) normal to the face.
    pub fn set_orientation(&mut self, face: FaceId, direction: Vector3<f64>) -> Result<ConstraintChange, EditorError> {
        self.check_face(face)?;
        let frame = self.frames[face.index()].ok_or(EditorError::DegenerateFace { face })?;
        let planar = direction - frame.normal * frame.normal.dot(&direction);
        let norm = direction.norm();
        if !(norm.is_finite() && norm > 0.0 && planar.norm() > 1e-9 * norm) {
            return Err(EditorError::BadDirection { face, direction: [direction.x, direction.y, direction.z] });
        }
        Ok(insert(&mut self.orientation, face, frame.angle_of(&planar)))
    }
    /// Asks for the field at `face` to have the angle `angle` in the face's frame (DESIGN §2);
    /// like [`set_orientation`](Self::set_orientation).
    pub fn set_orientation_angle(&mut self, face: FaceId, angle: f64) -> Result<ConstraintChange, EditorError> {
        self.check_face(face)?;
        if !angle.is_finite() {
            return Err(EditorError::BadAngle { face, angle });
        }
        Ok(insert(&mut self.orientation, face, angle))
    }
    /// Asks for the field at `face` to have length `length` (finite, > 0); setting it again at
    /// the same face moves the constraint.
    pub fn set_length(&mut self, face: FaceId, length: f64) -> Result<ConstraintChange, EditorError> {
        self.check_face(face)?;
        if !(length.is_finite() && length > 0.0) {
            return Err(EditorError::BadLength { face, length });
        }
        Ok(insert(&mut self.length, face, length.ln()))
    }
    /// Removes the orientation constraint at `face`; `Ok(false)` if it had none.
    pub fn remove_orientation(&mut self, face: FaceId) -> Result<bool, EditorError> {
        self.check_face(face)?;
        Ok(self.orientation.values.remove(&face).is_some())
    }
    /// Removes the length constraint at `face`; `Ok(false)` if it had none.
    pub fn remove_length(&mut self, face: FaceId) -> Result<bool, EditorError> {
        self.check_face(face)?;
        Ok(self.length.values.remove(&face).is_some())
    }
    /// Removes every constraint.
    pub fn clear(&mut self) {
        self.orientation.values.clear();
        self.length.values.clear();
    }

    /// The edited field: `θ + ψ` with ψ harmonic, `ψ_f = red_N(desired_f − θ_f)` at the
    /// orientation constraints (so the field there points exactly as asked, modulo 2π/N), and
    /// the harmonic log-length through the length constraints. Refactors a system only if its
    /// set of constrained faces changed since its last factorization. Reports whether the
    /// topology is kept (see [`EditResult`]); never fails on a topology change (see
    /// [`preserving_field`](Self::preserving_field)).
    pub fn field(&mut self) -> Result<EditResult, EditorError> {
        let n = self.field.n();
        let psi = self.solve_system(false)?;
        let rotation: FaceData<f64> = match &psi {
            Some(x) => FaceData::from_vec(x.clone()),
            None => FaceData::filled(self.frames.len(), 0.0),
        };
        let mut edited = self.field.rotated(&rotation)?;
        if let Some(log_len) = self.solve_system(true)? {
            let has = self.components_with(&self.length);
            let magnitudes: FaceData<f64> = (0..self.frames.len())
                .map(|f| {
                    let face = FaceId(f as u32);
                    match self.length.values.get(&face) {
                        Some(&l) => l.exp(),
                        None if has[self.face_component[f] as usize] => log_len[f].exp(),
                        None => self.field.magnitude(face),
                    }
                })
                .collect();
            edited = edited.with_magnitudes(magnitudes)?;
        }
        let jump_limit = PI / n as f64;
        let (mut violations, mut worst_edge, mut max_jump) = (0, None, 0.0f64);
        for e in &self.edges {
            let (expected, reads_right) = e.reading(&edited, &rotation);
            if !reads_right {
                violations += 1;
            }
            if worst_edge.is_none() || expected.abs() > max_jump {
                max_jump = expected.abs();
                worst_edge = Some(e.edge);
            }
        }
        Ok(EditResult {
            field: edited,
            rotation,
            preserved: violations == 0,
            violations,
            worst_edge,
            max_jump,
            jump_limit,
        })
    }

    /// The edited field, if the edit keeps every index and turning number; otherwise
    /// [`EditorError::WouldChangeTopology`] at the first edge where principal matching misreads.
    pub fn preserving_field(&mut self) -> Result<RosyField, EditorError> {
        let result = self.field()?;
        if result.preserved {
            return Ok(result.field);
        }
        for e in &self.edges {
            let (expected, reads_right) = e.reading(&result.field, &result.rotation);
            if !reads_right {
                return Err(EditorError::WouldChangeTopology {
                    edge: e.edge,
                    jump: expected,
                    limit: result.jump_limit,
                });
            }
        }
        Ok(result.field)
    }

    /// Which components hold a constraint of `system`.
    fn components_with(&self, system: &System) -> Vec<bool> {
        let mut has = vec![false; self.num_components];
        for f in system.values.keys() {
            has[self.face_component[f.index()] as usize] = true;
        }
        has
    }

    /// Solves the orientation (ψ) or length (log length) system; `None` without constraints.
    fn solve_system(&mut self, length: bool) -> Result<Option<Vec<f64>>, EditorError> {
        let name = if length { "length" } else { "orientation" };
        let system = if length { &self.length } else { &self.orientation };
        if system.values.is_empty() {
            return Ok(None);
        }
        let nf = self.frames.len();
        let has = self.components_with(system);
        // Fixed faces: the constrained ones and all faces of unconstrained components.
        let mut fixed: Vec<bool> = self.face_component.iter().map(|&c| !has[c as usize]).collect();
        for f in system.values.keys() {
            fixed[f.index()] = true;
        }
        let faces: Vec<FaceId> = system.values.keys().copied().collect();
        if system.factored_for.as_ref() != Some(&faces) || system.solver.is_none() {
            let rows = &self.rows;
            let values: Vec<f64> = (0..rows.len())
                .map(|k| {
                    let (r, c) = (rows[k], self.entry_col[k] as usize);
                    if r == c {
                        if fixed[r] { 1.0 } else { self.degree[r] }
                    } else if fixed[r] || fixed[c] {
                        0.0
                    } else {
                        -self.entry_weight[k]
                    }
                })
                .collect();
            let mut solver = self.analysed.clone();
            solver.factorize_values(&values).map_err(|_| EditorError::Factorization { system: name })?;
            let system = if length { &mut self.length } else { &mut self.orientation };
            system.solver = Some(solver);
            system.factored_for = Some(faces);
            system.factorizations += 1;
        }
        let system = if length { &self.length } else { &self.orientation };
        let n = self.field.n();
        // Right-hand side: the known values on the fixed rows, and their couplings moved to the
        // free rows next to them (fixed faces of unconstrained components hold 0).
        let mut b = vec![0.0; nf];
        for (&face, &value) in &system.values {
            let f = face.index();
            let x = if length { value } else { red_n(value - self.field.angle(face), n) };
            b[f] = x;
            for &(g, w) in &self.adj[self.adj_ptr[f]..self.adj_ptr[f + 1]] {
                if !fixed[g as usize] {
                    b[g as usize] += w * x;
                }
            }
        }
        let solver = system.solver.as_ref().ok_or(EditorError::Factorization { system: name })?;
        let mut x = solver.solve(&b).map_err(|_| EditorError::Factorization { system: name })?;
        // The fixed rows are identity rows: their values are the known ones, exactly.
        for f in (0..nf).filter(|&f| fixed[f]) {
            x[f] = b[f];
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(EditorError::Factorization { system: name });
        }
        self.solves += 1;
        Ok(Some(x))
    }
}

fn insert(system: &mut System, face: FaceId, value: f64) -> ConstraintChange {
    match system.values.insert(face, value) {
        Some(_) => ConstraintChange::Moved,
        None => ConstraintChange::Added,
    }
}
