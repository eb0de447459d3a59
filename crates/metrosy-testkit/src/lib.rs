//! What the tests, benches and examples of metrosy share, independent of the mesh types so that
//! every crate's tests can use it (metrosy-mesh's included):
//!
//! - [`Rng`]: a small deterministic generator (SplitMix64), so that a seed (from proptest or a
//!   constant) gives a whole random input, reproducibly;
//! - [`meshes_dir`], [`mesh_file`], [`shared_file`]: where the shared meshes and reference files
//!   are. When they are absent a test says so on stderr and skips, except under `CI=true`,
//!   where absence is a failure: CI never passes by skipping.
//!
//! What needs the mesh types (loading a shared mesh) is in `metrosy-tests`, built on these.

// Unit-test builds see the dev-dependencies too, which the library does not use: lint the library alone.
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

mod rng;
mod shared;

pub use rng::Rng;
pub use shared::{mesh_file, meshes_dir, on_ci, shared_file, shared_file_if_present};
