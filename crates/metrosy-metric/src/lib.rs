//! Flat cone metrics for metrosy (DESIGN §3.1; the paper's §4.1.1): a conformal change of a
//! mesh's edge lengths with prescribed curvature `K̂` at chosen cones and none elsewhere.
//!
//! Three solvers return the same [`ConeMetric`]: [`linear_scaling`] (one solve, approximate),
//! [`vertex_scaling`] (exact; Newton on the Springborn–Schröder–Pinkall energy, by default on an
//! intrinsic Delaunay triangulation kept by Ptolemy flips, Gillespie–Springborn–Crane 2021, and
//! carried back to the input faces: see [`Flips`] and [`IntrinsicTriangulation`]) and
//! [`ricci_flow`] (exact; Newton on the inversive-distance Ricci energy, by default on the
//! weighted Delaunay triangulation of the decorated surface, kept by flips that preserve it,
//! Bobenko–Lutz 2023, and carried back the same way). Both exact solvers run on one damped
//! Newton driver. Targets come from a [`ConeSpec`], validated before any solve (Gauss–Bonnet per
//! closed component). The sparse solver underneath, [`SpdSolver`], is public for reuse.
//!
//! # Convergence and round-off
//!
//! A solve stops when `max |K̂ − K| ≤` [`NewtonOptions::tolerance`] at the free vertices
//! ([`Convergence::Tolerance`]), or when that residual is within its round-off bound and a full
//! Newton step no longer halves it ([`Convergence::RoundOff`]): the tolerance is then below what
//! `f64` can evaluate on this mesh. A solve that stops above the bound (no step decreases the
//! residual, or the iteration limit) still returns its metric, flagged
//! [`Convergence::Stalled`], when `max |K̂ − K| ≤` [`STALL_ACCEPTANCE`] (1e-8); only above that is
//! it [`MetricError::NotConverged`]. [`ConeMetric::round_off`] and
//! [`IterationRecord::round_off`] report the bound.
//!
//! The bound is a first-order bound on the rounding error of the computed residual
//! `r_i = Θ_i(u) − Θ̂_i` at the final factors (unit round-off `ε`):
//! `b_i = ε (Σ_c s_c + (d_i + 3) Θ_i + Θ̂_i)`, the sum over the `d_i` corners `c` at vertex `i`.
//! Each length has a relative error `δ_e ε` with `δ_e = 4 + |2 log ℓ_e| + 2(|u_i| + |u_j|)` (the
//! sums and exponentials that make it, the rounding of `u` itself standing for the exact
//! solution's, and the subtractions inside the angle formula); a corner `α` opposite side `a`
//! between sides `b`, `c` (opposite angles `β`, `γ`) moves by `∂α/∂ log a = cot β + cot γ`,
//! `∂α/∂ log b = −cot γ`, `∂α/∂ log c = −cot β`, so `s_c = |cot β + cot γ| δ_a + |cot γ| δ_b +
//! |cot β| δ_c` — large next to needle triangles, so the bound follows the mesh's quality; the
//! angle formula itself, the sum of the `d_i` corners and the subtraction of the target add
//! `ε ((d_i + 3) Θ_i + Θ̂_i)`. The driver compares the free residual with `max b_i` over the
//! free vertices. A gauge vertex (pinned, one per closed component) has no equation of its own:
//! its residual is minus the sum of the free residuals of its component plus the spec's
//! Gauss–Bonnet defect, so its bound is `b_g + sqrt(Σ_i b_i²) + |Σ K̂ − 2πχ|` (the square root is
//! the random-walk growth of a sum of independent errors, `≈ sqrt(V) b`, not the worst case).
//! [`ConeMetric::round_off`] is the largest of these over every vertex with a target. On the
//! shared meshes it is 7e-14 (cat_head) to 1.7e-11 (botijo, venus_100k), and a tolerance of
//! 1e-16 ends at round-off one or two steps after 1e-10 would have (`docs/ROBUSTNESS.md`).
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
//!
//! What lives where: `spec` ([`ConeSpec`]), `options` ([`NewtonOptions`], [`Flips`]), `newton` (the one
//! damped-Newton driver every exact solver runs on, its convergence rules and round-off bound), `scheme`
//! and `setup` (what a solver evaluates, the free and pinned unknowns), `cetm` ([`vertex_scaling`]),
//! `ricci` and `inversive` ([`ricci_flow`], weighted Delaunay flips), `linear` ([`linear_scaling`]),
//! `solve` ([`cone_metric`]: any of the three by [`Method`], with progress),
//! `delaunay` (intrinsic triangulations, Ptolemy flips, the correspondence carried back:
//! [`IntrinsicTriangulation`]), `metric` and `finish` ([`ConeMetric`], [`Convergence`]), `error`
//! ([`MetricError`]); the sparse solver is `metrosy-sparse`'s ([`SpdSolver`]).

// Unit-test builds see the dev-dependencies too, which the library does not use: lint the library alone.
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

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
mod solve;
mod spec;

pub use cetm::vertex_scaling;
pub use delaunay::{ChordStart, IntrinsicTriangulation};
pub use error::MetricError;
pub use linear::linear_scaling;
pub use metric::{ConeMetric, Convergence, InvalidTriangles, IterationRecord, Method, STALL_ACCEPTANCE, Triangulation};
pub use metrosy_sparse::Par;
/// The sparse solver underneath, from `metrosy-sparse` (re-exported: it is part of this crate's API).
pub use metrosy_sparse::{LaplacianPattern, LaplacianSolver, SolverError, SpdSolver};
pub use options::{Flips, LineSearch, Merit, NewtonOptions};
pub use ricci::ricci_flow;
pub use solve::cone_metric;
pub use spec::{Boundary, ConeSpec, SpecError};
