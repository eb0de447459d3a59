//! Intrinsic Delaunay triangulations for vertex scaling: Ptolemy flips, the correspondence with
//! the input edges, and the Newton solve that flips as it goes.

mod correspondence;
mod scaling;
mod triangulation;

pub(crate) use scaling::vertex_scaling_with_flips;
pub use triangulation::IntrinsicTriangulation;

#[cfg(test)]
mod tests;
