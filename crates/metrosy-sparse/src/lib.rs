//! The sparse symmetric positive definite solver that metrosy's metric and field crates stand on
//! (DESIGN §1): [`SpdSolver`], one symbolic analysis per pattern and one numeric factorization
//! per set of values over faer's supernodal Cholesky, with pinned (Dirichlet) unknowns; and
//! [`LaplacianPattern`], a mesh's vertex Laplacian on a fixed pattern whose values are refilled
//! from edge weights by a scatter. Newton steps of the metric, the compensation's vertex system
//! and the editor's face Laplacian all reuse one analysis each.
//!
//! ```
//! use metrosy_mesh::shapes;
//! use metrosy_sparse::{LaplacianPattern, SpdSolver};
//!
//! let sphere = shapes::icosphere(2);
//! let mut pattern = LaplacianPattern::new(&sphere);
//! pattern.fill(&sphere.edge_data(1.0)); // the graph Laplacian
//! // One vertex pinned: the rest is positive definite.
//! let mut solver = SpdSolver::new(pattern.matrix().symbolic(), &[0]).unwrap();
//! solver.factorize(pattern.matrix().as_ref()).unwrap();
//! let mut rhs = vec![1.0; sphere.num_vertices()];
//! rhs[0] = 0.0;
//! let u = solver.solve(&rhs).unwrap();
//! assert_eq!(u.len(), sphere.num_vertices());
//! assert!(pattern.apply(&u)[1..].iter().all(|r| (r - 1.0).abs() < 1e-9));
//! ```

// Unit-test builds see the dev-dependencies too, which the library does not use: lint the library alone.
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

mod ordering;
mod pattern;
mod solver;

pub use faer::Par;
pub use ordering::{FillOrdering, SEED_WORK_GROWTH};
pub use pattern::LaplacianPattern;
pub use solver::{LaplacianSolver, SolverError, SpdSolver};
