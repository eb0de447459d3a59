//! Holonomy for metrosy: the discrete connection of a metric, dual loops, homology generators
//! by tree-cotree, holonomy (rotation) and general holonomy (rigid motion by development).
//!
//! ```
//! use metrosy_holonomy::{BasisOptions, Connection, DualLoop, HomologyBasis, develop, holonomy, reduce_angle};
//! use metrosy_mesh::{intrinsic, shapes};
//!
//! let torus = shapes::torus(3.0, 1.0, 24, 12);
//! let lengths = torus.edge_lengths();
//! let rho = Connection::from_lengths(&torus, &lengths).unwrap();
//!
//! // Around a vertex, the holonomy is the angle defect (mod 2π).
//! let k = intrinsic::curvatures(&torus, &intrinsic::corner_angles(&torus, &lengths).unwrap());
//! let v = metrosy_mesh::VertexId(5);
//! let around = DualLoop::around_vertex(&torus, v).unwrap();
//! assert!(reduce_angle(holonomy(&rho, &around).unwrap() - k[v]).abs() < 1e-10);
//!
//! // Tree-cotree: 2g = 2 handle generators on a torus.
//! let basis = HomologyBasis::new(&torus, &lengths, &BasisOptions::default()).unwrap();
//! assert_eq!(basis.components[0].genus, 1);
//! for g in basis.handles() {
//!     // The rotation of the general holonomy is the holonomy.
//!     let d = develop(&torus, &lengths, &g.dual_loop).unwrap();
//!     let hol = holonomy(&rho, &g.dual_loop).unwrap();
//!     assert!(reduce_angle(d.holonomy.rotation - hol).abs() < 1e-9);
//! }
//! ```
//!
//! Conventions are DESIGN §2: a dual loop is the sequence of halfedges it crosses, crossing `h`
//! leaves `face(h)`; `hol(γ) = Σ ρ(h_i)`. Choices made here:
//!
//! - [`DualLoop::from_vertex_cycle`] pushes a primal cycle off to its **left**, so the dual loop
//!   runs beside it in the same direction (homotopic to it).
//! - The **general holonomy** ([`Development::holonomy`]) is the rigid motion carrying the first
//!   face's layout after the loop back onto its starting layout (its canonical layout: first
//!   halfedge along +x from the origin). That is how going around the loop acts on the developed
//!   plane of the first face, so its rotation is `hol(γ)` mod 2π. Its inverse, mapping the start
//!   layout onto the end layout (the deck transformation of the paper's Fig. 7), is
//!   [`Development::deck`]; its rotation is `−hol(γ)`.
//! - Handle generators close through the dual tree at the lowest common ancestor of the faces of
//!   the leftover edge; going up to the dual root and back only adds backtracking, which changes
//!   neither holonomy nor homotopy class (the general holonomy up to conjugation).
//! - Boundaries: the primal tree is built with every boundary loop contracted to a point (it
//!   contains all boundary edges but one per loop), so the 2g leftover edges are the handles of
//!   the surface with its holes capped; each boundary gets the loop through the faces along it,
//!   interior on its left; all but the longest of each component are independent.

// Unit-test builds see the dev-dependencies too, which the library does not use: lint the library alone.
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

mod basis;
mod connection;
mod develop;
mod dual_loop;
mod holonomy;
mod motion;
mod primal_tree;
mod tessellation;

pub use basis::{BasisError, BasisOptions, ComponentTopology, Generator, GeneratorKind, HomologyBasis};
pub use connection::Connection;
pub use develop::{
    CutGraph, DevelopError, Development, DiskLayout, FaceLayout, canonical_layout, develop, develop_disk, unfold,
};
pub use dual_loop::{DualLoop, LoopError};
pub use holonomy::{SizeMismatch, holonomy, holonomy_reduced, reduce_angle};
pub use motion::RigidMotion;
pub use tessellation::{Tessellation, TessellationCheck, TessellationError, check_tessellation};
