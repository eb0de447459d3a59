//! N-RoSy fields for metrosy (DESIGN §2, §3.3, §3.4, §3.6): fields as one angle per face,
//! principal matching, the index at every vertex and the turning number along a dual loop,
//! parallel propagation of a (compensated) connection, rotation compensation (least-norm and
//! bounded), forced vertices, and Directional's `.sings`/`.rawfield` formats.
//!
//! The root holds what a design needs: [`design()`] / [`design_with`] with [`RosySpec`],
//! [`DesignOptions`] and the resulting [`Design`]; the field ([`RosyField`]), its measured
//! topology ([`TopologyReport`]), a metric's connection ([`MetricView`]) and the harmonic
//! [`Editor`]. Each stage underneath is a public module of its own (table below).
//!
//! ```
//! use metrosy_mesh::shapes;
//! use metrosy_rosy::propagate::{PropagationOptions, parallel_field};
//! use metrosy_rosy::{MetricView, TopologyReport};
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
//! use metrosy_rosy::compensation::{compensation, vertex_targets};
//! use metrosy_rosy::propagate::{PropagationOptions, parallel_field};
//! use metrosy_rosy::{MetricView, TopologyReport};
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
//! | the design pipeline and refinement | [`design`](mod@design) | [`design()`], [`design_with`], [`Design`], [`DesignStatus`], [`design::DesignEvent`], [`design::DesignReport`] |
//! | a field, one angle per face | [`field`] | [`RosyField`] |
//! | principal matching, jumps | [`matching`] | [`matching::jumps`], [`matching::red_n`] |
//! | index and turning number, loop targets | [`index`] | [`index::vertex_indices`], [`index::turning_number`], [`index::loop_turning`] |
//! | the measured topology | [`report`] | [`TopologyReport`], [`report::Comparison`] |
//! | a metric's connection and defects | [`metric_view`] | [`MetricView`] |
//! | parallel propagation | [`propagate`] | [`propagate::parallel_field`] |
//! | rotation compensation (harmonic 1-form) | [`compensation`] | [`compensation::compensation()`], [`compensation::Compensator`] |
//! | automatic cones (the smoothest field's singularities) | [`cones`] | [`cones::auto_cones`] |
//! | the field's Dirichlet energy (smoothness) | [`energy`] | [`energy::dirichlet_energy`], [`energy::dirichlet_weights`] |
//! | forced vertices, spread singularities | [`forced`], [`spread`] | [`forced::ForcedVertex`], [`spread::SpreadBall`] |
//! | the source's field read in 3D | [`transfer`] | [`transfer::source_form`] |
//! | boundary alignment | [`align`] | [`align::AlignmentReport`] |
//! | harmonic editing | [`editor`] | [`Editor`] |
//! | streamlines | [`streamlines`] | [`streamlines::trace_streamlines`] |
//! | Directional's formats, the JSON spec | [`io`] (sings, rawfield, spec) | [`io::read_sings`], [`io::write_rawfield`], [`io::SpecFile`] |
//!
//! Conventions: angles are counter-clockwise from each face's first halfedge in the face's own
//! layout; `δ(h) = red_N(θ_g − θ_f − ρ(h))`; `2π ind(v) = K(v) + Σ δ` over the halfedges into v.

// Unit-test builds see the dev-dependencies too, which the library does not use: lint the library alone.
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

pub mod align;
mod clusters;
pub mod compensation;
pub mod cones;
pub mod design;
pub mod editor;
pub mod energy;
pub mod field;
pub mod forced;
pub mod index;
pub mod io;
pub mod matching;
pub mod metric_view;
pub mod propagate;
mod repair;
pub mod report;
pub mod spread;
pub mod streamlines;
pub mod transfer;

pub use design::{Design, DesignError, DesignOptions, DesignStatus, MetricSource, RosySpec, design, design_with};
pub use editor::Editor;
pub use field::RosyField;
pub use metric_view::MetricView;
pub use report::TopologyReport;
