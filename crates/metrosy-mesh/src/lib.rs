//! Halfedge triangle meshes for metrosy: typed element handles, validation that names every
//! problem, mesh IO, and geometry computed from edge lengths alone.
//!
//! ```
//! use metrosy_mesh::{intrinsic, shapes};
//!
//! let torus = shapes::torus(3.0, 1.0, 24, 12);
//! assert_eq!(torus.genus(), 1);
//! let angles = intrinsic::corner_angles(&torus, &torus.edge_lengths()).unwrap();
//! let k = intrinsic::curvatures(&torus, &angles);
//! assert!(intrinsic::gauss_bonnet_defect(&torus, &k).abs() < 1e-9);
//! ```
//!
//! Files are read with [`io::load`] (OBJ, OFF, PLY; every error names the file and, for text,
//! the line); a soup that does not validate can be fixed first with the explicit steps of
//! [`repair`], each of which reports what it changed.
//!
//! Conventions (DESIGN §2): faces are counter-clockwise seen from outside; face `f` owns
//! halfedges `3f..3f+3`, the first of which is the origin of its angle frame; numbering of
//! vertices and faces is that of the input.

// Unit-test builds see the dev-dependencies too, which the library does not use: lint the library alone.
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

mod build;
pub mod curvature;
pub mod dijkstra;
mod embedding;
mod gluing;
mod halfedge;
mod ids;
pub mod intrinsic;
pub mod io;
mod laplacian;
mod mesh;
mod problem;
pub mod refine;
pub mod repair;
pub mod sampling;
pub mod shapes;

pub use build::validate;
pub use embedding::FaceFrame;
pub use gluing::GluingError;
pub use halfedge::{HalfedgeMesh, Outgoing};
pub use ids::{
    EdgeData, EdgeId, ElementId, FaceData, FaceId, HalfedgeData, HalfedgeId, MeshData, VertexData, VertexId,
};
pub use intrinsic::{GeometryError, TriangleInequalityError};
pub use laplacian::{cotan_laplacian, lumped_mass, mass_matrix};
pub use mesh::{BoundaryLoop, Component, Components, SurfaceMesh};
pub use problem::{MeshError, Problem, ValidationReport};

pub use nalgebra;
