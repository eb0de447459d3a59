//! Flat cone metrics for metrosy (DESIGN §3.1; the paper's §4.1.1): a conformal change of a
//! mesh's edge lengths with prescribed curvature `K̂` at chosen cones and none elsewhere.
//!
//! Three solvers return the same [`ConeMetric`]: [`linear_scaling`] (one solve, approximate),
//! [`vertex_scaling`] (exact; Newton on the Springborn–Schröder–Pinkall energy, by default on an
//! intrinsic Delaunay triangulation kept by Ptolemy flips, Gillespie–Springborn–Crane 2021, and
//! carried back to the input faces: see [`Flips`] and [`IntrinsicTriangulation`]) and
//! [`ricci_flow`] (exact; Newton on the inversive-distance Ricci energy). Targets come from a
//! [`ConeSpec`], validated before any solve (Gauss–Bonnet per closed component). The sparse
//! solver underneath, [`SpdSolver`], is public for reuse.
//!
//! ```
//! use metrosy_mesh::{shapes, VertexId};
//! use metrosy_metric::{ConeSpec, NewtonOptions, vertex_scaling};
//!
//! // Flat everywhere but at the icosahedron's 12 vertices, cones of curvature π/3 (index 1/6):
//! // the metric of an icosahedron, on a subdivided sphere.
//! let sphere = shapes::icosphere(2);
//! let cones: Vec<_> = (0..12).map(|i| (VertexId::new(i), 1)).collect();
//! let spec = ConeSpec::from_cones(&sphere, &cones, 6).unwrap();
//! let metric = vertex_scaling(&sphere, &sphere.edge_lengths(), &spec, &NewtonOptions::default()).unwrap();
//! assert!(metric.max_residual <= 1e-10);
//! assert!(metric.curvature.iter().all(|(v, &k)| (k - spec.target()[v]).abs() <= 1e-9));
//! ```

mod assembly;
mod cetm;
mod delaunay;
mod error;
mod finish;
mod inversive;
mod linear;
mod lobachevsky;
mod metric;
mod newton;
mod options;
mod ricci;
mod scheme;
mod setup;
mod solver;
mod spec;

pub use assembly::LaplacianPattern;
pub use cetm::{vertex_scaling, vertex_scaling_with_progress};
pub use delaunay::IntrinsicTriangulation;
pub use error::MetricError;
pub use linear::linear_scaling;
pub use metric::{ConeMetric, Convergence, InvalidTriangles, IterationRecord, Method, STALL_ACCEPTANCE, Triangulation};
pub use options::{Flips, LineSearch, NewtonOptions};
pub use ricci::{ricci_flow, ricci_flow_with_progress};
pub use solver::{LaplacianSolver, SolverError, SpdSolver};
pub use spec::{Boundary, ConeSpec, SpecError};
