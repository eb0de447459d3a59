//! N-RoSy fields for metrosy (DESIGN §2, §3.3, §3.4, §3.6): fields as one angle per face,
//! principal matching, the index at every vertex and the turning number along a dual loop,
//! parallel propagation of a (compensated) connection, rotation compensation (least-norm and
//! bounded), forced vertices, and Directional's `.sings`/`.rawfield` formats.
//!
//! ```
//! use metrosy_mesh::shapes;
//! use metrosy_rosy::{MetricView, PropagationOptions, TopologyReport, parallel_field};
//!
//! // A parallel 4-RoSy field of the sphere's own connection: its indices sum to χ = 2.
//! let sphere = shapes::icosphere(2);
//! let metric = MetricView::of_embedding(&sphere).unwrap();
//! let p = parallel_field(&sphere, metric.connection(), 4, &PropagationOptions::default()).unwrap();
//! let report = TopologyReport::new(&sphere, &p.field, &metric).unwrap();
//! let total: i32 = report.singularities.iter().map(|s| s.k).sum();
//! assert_eq!(total, 4 * 2);
//! assert!(report.poincare_hopf_holds());
//! ```
//!
//! Prescribing singularities on the 3D connection (Theorem 3.4):
//!
//! ```
//! use metrosy_mesh::{VertexId, shapes};
//! use metrosy_rosy::{MetricView, PropagationOptions, TopologyReport, compensation, parallel_field, vertex_targets};
//!
//! let sphere = shapes::icosphere(2);
//! let metric = MetricView::of_embedding(&sphere).unwrap();
//! // Two singularities of index +1 (N = 1, k = 1): a vector field with a source and a sink.
//! let spec = [(VertexId(0), 1), (VertexId(3), 1)];
//! let targets = vertex_targets(&sphere, &metric, 1, &spec).unwrap();
//! let omega = compensation(&sphere, &targets, &[]).unwrap();
//! assert!(omega.fits(1));
//! let rho = metric.connection().compensated(&omega.omega);
//! let field = parallel_field(&sphere, &rho, 1, &PropagationOptions::default()).unwrap().field;
//! assert!(TopologyReport::new(&sphere, &field, &metric).unwrap().compare(&spec).is_exact());
//! ```
//!
//! What lives where (the paper's concepts, one module each):
//!
//! | concept | module | main items |
//! |---|---|---|
//! | a field, one angle per face | `field` | [`RosyField`] |
//! | principal matching, jumps | `matching` | [`jumps`], [`red_n`] |
//! | index and turning number | `topology` | [`vertex_indices`], [`turning_number`], [`loop_turning`] |
//! | the measured topology | `report` | [`TopologyReport`], [`Comparison`] |
//! | a metric's connection and defects | `metric_view` | [`MetricView`] |
//! | parallel propagation | `propagate` | [`parallel_field`], [`PropagationOptions`] |
//! | rotation compensation (harmonic 1-form) | `compensation/` | [`compensation()`], [`Compensator`], [`bounded_compensation`] |
//! | the exact bounded repair, forced curves | `repair`, `clusters`, `forced`, `spread` | [`ForcedVertex`], [`SpreadBall`] |
//! | the source's field read in 3D | `transfer` | [`source_form`] |
//! | boundary alignment | `align` | [`AlignmentReport`] |
//! | the design pipeline and refinement | `design/` | [`design()`], [`design_with`], [`Design`], [`DesignStatus`], [`DesignRefinement`] |
//! | harmonic editing | `editor` | [`Editor`] |
//! | streamlines | `streamlines` | [`trace_streamlines`] |
//! | Directional's formats, the JSON spec | [`io`] (`io/`: sings, rawfield, spec) | [`io::read_sings`], [`io::write_rawfield`], [`SpecFile`] |
//!
//! Conventions: angles are counter-clockwise from each face's first halfedge in the face's own
//! layout; `δ(h) = red_N(θ_g − θ_f − ρ(h))`; `2π ind(v) = K(v) + Σ δ` over the halfedges into v.

mod align;
mod clusters;
mod compensation;
mod design;
mod editor;
mod field;
mod forced;
pub mod io;
mod matching;
mod metric_view;
mod propagate;
mod repair;
mod report;

mod spread;
mod streamlines;
mod topology;
mod transfer;

pub use align::{AlignmentError, AlignmentReport};
pub use compensation::{
    BoundOptions, BoundedCompensation, Compensation, CompensationError, Compensator, CompensatorStats, LoopConstraint,
    OpenConstraints, bounded_compensation, bounded_compensation_near, compensation, least_turning, loop_target,
    vertex_targets,
};
pub use design::{
    Design, DesignError, DesignOptions, DesignRefinement, DesignStatus, DesignedLoop, LoopKind, MetricSource,
    RefineReason, RefineRound, RosySpec, Spread, Timings, TurningConstraint, design, design_with,
};
pub use editor::{ConstraintChange, DualWeights, EditResult, Editor, EditorError, EditorOptions, EditorStats};
pub use field::{FieldError, RosyField, VertexDirection};
pub use forced::{ForcedVertex, forced_vertices};
pub use io::spec::{BaseEntry, LoopEntry, SingularityEntry, SpecFile, SpecFileError};
pub use matching::{ConnectionCountError, MatchingError, check_connection, jumps, red_n};
pub use metric_view::MetricView;
pub use propagate::{BaseDirection, ParallelField, PropagationError, PropagationOptions, parallel_field};
pub use report::{Comparison, ComponentBalance, IndexDifference, LoopTurning, Singularity, TopologyReport};
pub use spread::SpreadBall;
pub use streamlines::{Streamline, StreamlineError, StreamlineOptions, trace_streamlines};
pub use topology::{
    TopologyError, TurningNumber, VertexIndices, index_by_defect, loop_turning, turning_number, vertex_indices,
};
pub use transfer::source_form;
