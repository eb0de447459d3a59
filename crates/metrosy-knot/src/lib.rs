//! Celtic knots on polygon meshes (Lai et al. 2008, §5 "Celtic knot on surface", after Kaplan and
//! Cohen 2003): woven knotwork laid directly on a quad, triangle or mixed mesh, no patches.
//!
//! Every edge is a crossing or a wall ([`walls`]); a strand runs through the corners of the faces
//! from edge midpoint to edge midpoint, going on across a crossing and turning back at a wall
//! ([`strands`]); over and under alternate along every strand ([`weave`], checked rather than
//! assumed); the centre lines are cubic Hermite curves in each face's chart ([`chart`],
//! [`curve`]), raised or lowered at crossings and swept into tubes or ribbons ([`sweep`]).
//!
//! ```
//! use metrosy_knot::{Knot, KnotOptions, chart::FacePlanes, shapes, walls::WallRule};
//!
//! // A 4 × 6 plait bordered by walls: gcd(4, 6) = 2 strands, perfectly woven.
//! let plait = shapes::plane_grid(4, 6).unwrap();
//! let knot = Knot::build(&plait, &WallRule::None, &FacePlanes, &KnotOptions::default()).unwrap();
//! assert_eq!(knot.num_strands(), 2);
//! assert!(knot.weave_check.is_woven());
//! ```

// Unit-test builds see the dev-dependencies too, which the library does not use: lint the library alone.
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

pub mod chart;
pub mod clearance;
pub mod curve;
mod knot;
pub mod options;
pub mod output;
pub mod picture;
pub mod polygon;
pub mod report;
pub mod shapes;
pub mod strands;
pub mod sweep;
pub mod units;
pub mod walls;
pub mod weave;

pub use knot::{Knot, KnotError};
pub use options::{KnotOptions, Sizing, Style};
pub use polygon::{PolygonMesh, PolygonMeshError};
pub use units::local_unit;
