//! Remeshing by metric compensation for metrosy (the paper's §3.5 "Tessellation", Theorem 3.5,
//! and §5 "Remeshing"): a flat cone metric whose holonomy lies in a planar lattice's symmetry
//! group `G_T` is developed into a seamless layout, quantized so that every transition is a
//! lattice symmetry and every cone a lattice point, and the lattice is read back as a quad or
//! triangle mesh whose only irregular vertices are the cones.
//!
//! The stages, one module each:
//!
//! | module | what |
//! |---|---|
//! | [`lattice`] | [`Lattice::Square`] / [`Lattice::Triangular`]: rotation groups, integer rotations, spec checks |
//! | [`flat`] | the flat triangulation developed ([`FlatTriangulation`]) and the hook to 3D ([`SurfaceMap`]) |
//! | [`cut`] | the cut graph through the cones and the handles, and its seam arcs |
//! | [`layout`] | development into per-corner coordinates, transitions per arc |
//! | [`constraints`] | exact elimination of the seamless constraints (integer pivots) |
//! | [`quantize`] | integer translations and cone positions: from the cones' separatrix T-mesh (QGP) or by greedy rounding |
//! | [`extract`] | lattice points, traced iso-lines and faces of the quantized map (QEx-like) |
//! | [`validate`] | the output refused unless it is the promised remesh, counted from its face list |
//! | [`measure`] | counts, valences, angle and edge-length errors, Hausdorff distance |
//! | [`output`] | OBJ text of the remesh and of the parametrization |
//! | [`pipeline`] | [`remesh`]: all of the above on the input triangulation |
//! | [`cone_shift`] | cones moved so that the handle loops turn by lattice rotations (less left to compensate) |
//! | [`compensation`] | metric compensation: the handles' rotations into the lattice's group (with or without flips); the metric pulled toward the input's lengths within a corner budget ([`compensation::pull`]) |
//! | [`locate`] | where a point of an intrinsic (flipped) triangulation lies on the input surface |
//! | [`intrinsic`] | the intrinsic route: a flat triangulation from an intrinsic one, its surface map |
//! | [`loop_turning`] | loop targets of the compensation from a designed field's turning numbers |
//! | [`route`] | which metric the pipeline lays out: input triangulation, intrinsic, compensated |
//! | [`unfold`] | the input split where its faces fold in the metric, so that every output vertex is located |
//! | [`polyhedron`] | mixed triangle–quad remeshing from a user polyhedron (the paper's obelisk, Fig. 1 c–d) |
//!
//! ```
//! use metrosy_mesh::{shapes, VertexId};
//! use metrosy_remesh::{Lattice, flat::FlatTriangulation, cut::Cut, layout::{SeamlessLayout, LayoutOptions}};
//!
//! // The metric of a cube on a sphere: 8 cones of curvature π/2 (index 1/4).
//! let sphere = shapes::icosphere(2);
//! let cones: Vec<_> = [0, 3, 5, 7, 12, 20, 30, 40].iter().map(|&i| (VertexId(i), 1)).collect();
//! let (spec, _) = Lattice::Square.spec_from_sings(&sphere, 4, &cones).unwrap();
//! let flat = FlatTriangulation::on_input(&sphere, &spec, 1e-9).unwrap();
//! let vs: Vec<_> = cones.iter().map(|c| c.0).collect();
//! let cut = Cut::new(&flat.connectivity, &flat.lengths, &vs).unwrap();
//! let root = sphere.vertex_faces(vs[0]).next().unwrap();
//! let layout = SeamlessLayout::new(&flat, cut, Lattice::Square, root, &LayoutOptions::default()).unwrap();
//! assert!(layout.max_rotation_error() <= 1e-9);
//! ```

// Unit-test builds see the dev-dependencies too, which the library does not use: lint the library alone.
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

pub mod compensation;
pub mod cone_shift;
pub mod constraints;
pub mod cut;
mod error;
pub mod extract;
pub mod flat;
pub mod intrinsic;
pub mod lattice;
pub mod layout;
pub mod locate;
pub mod loop_turning;
pub mod measure;
pub mod output;
pub mod pipeline;
pub mod polyhedron;
pub mod quantize;
pub mod route;
pub mod unfold;
pub mod validate;

pub use error::RemeshError;
pub use flat::{FlatTriangulation, InputSurface, SurfaceMap};
pub use lattice::Lattice;
pub use loop_turning::{LoopTurning, LoopTurningError};
pub use pipeline::{Remesh, RemeshOptions, Size, remesh, remesh_flat, remesh_with_loops};
