//! Intrinsic triangulations: flips (Ptolemy for vertex scaling, hyperideal for Ricci flow), the
//! correspondence with the input edges, and carrying a metric found on one back to the input.

mod carry;
mod correspondence;
mod scaled;
mod triangulation;

pub(crate) use carry::carry_back;
pub use correspondence::ChordStart;
pub use triangulation::IntrinsicTriangulation;
pub(crate) use triangulation::{FlipKind, edge};

#[cfg(test)]
pub(crate) mod tests;
