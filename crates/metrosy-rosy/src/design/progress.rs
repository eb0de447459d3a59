//! What a design reports while it runs: one typed event per step of a long stage, each with the
//! sentence a command line prints for it (`Display`).

use crate::compensation::CompensatorStats;
use metrosy_mesh::VertexId;
use metrosy_metric::{IterationRecord, Method};
use std::f64::consts::PI;
use std::fmt;

/// An event of [`design_with`](crate::design_with)'s `progress`, in the order the stages run:
/// the source metric's Newton steps, the compensations, spreading, the 3D re-solve's repairs and,
/// with refinement, every round.
///
/// ```
/// use metrosy_mesh::{VertexId, shapes};
/// use metrosy_rosy::{DesignOptions, RosySpec, design_with};
/// use metrosy_rosy::design::DesignEvent;
///
/// let sphere = shapes::icosphere(2);
/// let spec = RosySpec::new(4, (0..8).map(|i| (VertexId::new(i), 1)).collect());
/// let mut steps = 0;
/// design_with(&sphere, &spec, &DesignOptions::default(), |e| {
///     if let DesignEvent::Metric { record, .. } = e {
///         steps = record.iteration;
///     }
/// })
/// .unwrap();
/// assert!(steps > 0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum DesignEvent<'a> {
    /// The source metric's state before its first Newton step and after every step.
    Metric {
        /// The solver: vertex scaling (the flat cone metric) or Ricci flow.
        method: Method,
        /// The iteration, its residual and step.
        record: &'a IterationRecord,
    },
    /// The compensation in the source metric is solved.
    SourceCompensation {
        /// Its largest |ω|.
        max_omega: f64,
    },
    /// A singularity too large for its vertex is spread over a ball of rings.
    Spreading {
        /// The prescribed vertex.
        vertex: VertexId,
        /// Its index numerator.
        k: i32,
        /// The ball's vertices.
        vertices: usize,
        /// The ball's rings.
        rings: usize,
    },
    /// The 3D re-solve needed reweighting rounds to keep every |ω| under the limit.
    Reweighted {
        /// Rounds taken.
        rounds: usize,
        /// The largest |ω| after them.
        max_omega: f64,
        /// The order N (the limit is π/N).
        n: u32,
    },
    /// The smoothest field could not keep every jump under the margin; the near-source solve was
    /// tried too, and kept if it does (otherwise the smoothest field goes on to the exact repair).
    NearSourceFallback {
        /// The smoothest field's largest |ω|.
        smoothest_max: f64,
        /// The near-source field's.
        near_max: f64,
        /// The margin (the jump bound aimed at).
        margin: f64,
    },
    /// What the compensation's sparse solver did: analyses, factorizations, solves.
    SolverWork(CompensatorStats),
    /// The exact repair brought |ω| under π/N, beyond the jump margin.
    BeyondMargin {
        /// The largest |ω| after the repair.
        max_omega: f64,
    },
    /// An aligned field keeps |ω| over π/N to keep the boundary aligned: not exact.
    AlignedOverLimit {
        /// The largest |ω|.
        max_omega: f64,
    },
    /// Sets of vertices that together cannot be regular were given index.
    GroupForced {
        /// How many sets.
        sets: usize,
    },
    /// Refinement: vertices whose ring cannot carry their demand have their link edges split.
    RefineVertices {
        /// The vertices.
        vertices: usize,
        /// Edges split.
        split: usize,
    },
    /// Refinement: a closed dual curve that cannot carry what it encloses; the edges it does not
    /// cross are split.
    RefineCurve {
        /// Edges the curve crosses.
        crossing: usize,
        /// What it must carry.
        flux: f64,
        /// What it can carry.
        capacity: f64,
        /// Edges to split.
        split: usize,
    },
    /// A curve through boundary faces whose flux is set by the boundary's integers: refinement
    /// cannot change it, so it is not refined.
    Unrefinable {
        /// Edges the curve crosses.
        crossing: usize,
        /// What it must carry.
        flux: f64,
        /// How much of it inconsistent corner and tie counts set.
        excess: f64,
    },
    /// Every refinement round allowed was used; the design runs on the mesh as it is.
    RefineRoundsUsed {
        /// The rounds.
        rounds: usize,
    },
    /// The design refined the mesh.
    Refined {
        /// Rounds taken.
        rounds: usize,
        /// Faces of the input.
        input_faces: usize,
        /// Faces of the refined mesh.
        faces: usize,
    },
}

impl fmt::Display for DesignEvent<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Metric { method, record } => {
                let name = if method == Method::RicciFlow { "Ricci flow" } else { "flat cone metric" };
                write!(f, "{name}: iteration {}, max residual {:.3e}", record.iteration, record.max_residual)
            }
            Self::SourceCompensation { max_omega } => {
                write!(f, "compensation in the source metric: max |ω| {max_omega:.4}")
            }
            Self::Spreading { vertex, k, vertices, rings } => {
                write!(f, "spreading k = {k} at {vertex} over {vertices} vertices ({rings} rings)")
            }
            Self::Reweighted { rounds, max_omega, n } => write!(
                f,
                "3D re-solve: {rounds} reweighting rounds, max |ω| {max_omega:.4} (limit π/N = {:.4})",
                PI / f64::from(n)
            ),
            Self::NearSourceFallback { smoothest_max, near_max, margin } => write!(
                f,
                "3D re-solve: the smoothest field needs max |ω| {smoothest_max:.6}, the near-source one {near_max:.6} \
                 (margin {margin:.6}); keeping the {}",
                if near_max < margin { "near-source one" } else { "smoothest (to the exact repair)" }
            ),
            Self::SolverWork(w) => write!(
                f,
                "compensation: {} symbolic analyses ({} seeded by the metric's ordering), {} factorizations, {} solves",
                w.analyses, w.seeded_analyses, w.factorizations, w.solves
            ),
            Self::BeyondMargin { max_omega } => {
                write!(f, "3D re-solve: beyond the jump margin, max |ω| {max_omega:.6} < π/N")
            }
            Self::AlignedOverLimit { max_omega } => {
                write!(f, "3D re-solve: max |ω| {max_omega:.4} stays over π/N to keep the boundary aligned: not exact")
            }
            Self::GroupForced { sets } => write!(f, "3D re-solve: {sets} group-forced vertex sets given index"),
            Self::RefineVertices { vertices, split } => {
                write!(f, "refine: {vertices} vertices cannot carry their demand; split {split} edges")
            }
            Self::RefineCurve { crossing, flux, capacity, split } => write!(
                f,
                "refine: a curve of {crossing} edges must carry {flux:.3} but can carry {capacity:.3}; splitting \
                 {split} edges"
            ),
            Self::Unrefinable { crossing, flux, excess } => write!(
                f,
                "refine: a curve of {crossing} edges through the boundary faces must carry {:.3}, {excess:.3} of it \
                 set by inconsistent corner and tie counts, which refinement cannot change; not refined",
                flux.abs()
            ),
            Self::RefineRoundsUsed { rounds } => {
                write!(f, "refine: all {rounds} rounds used; designing on this mesh without further refinement")
            }
            Self::Refined { rounds, input_faces, faces } => {
                write!(f, "refined: {rounds} rounds, {input_faces} → {faces} faces")
            }
        }
    }
}
