//! A quantization that cannot collapse cones, after QGP (Campen, Bommes, Kobbelt 2015,
//! "Quantized global parametrization"), for the square lattice:
//!
//! 1. [`trace`]: the cones' separatrices in the unquantized map `s·u⁰`, traced together into a
//!    motorcycle graph;
//! 2. [`tmesh`]: its T-mesh — cones and junctions, T-arcs, rectangular T-faces;
//! 3. [`lengths`]: integer T-arc lengths, opposite sides of every T-face equal, all ≥ 0, no
//!    zero-length chain joining two cones;
//! 4. [`integrate`]: those lengths as integer rows on the cone positions and seam translations
//!    (integration along the T-mesh from the pinned cone), which the quantization eliminates
//!    with the seamless constraints before it re-solves the reals.
//!
//! Simplified from the paper: the motorcycle graph stops a separatrix at the first traced one it
//! meets in processing order (advanced a triangle at a time by travelled length), not at exact
//! arrival times; separatrices never end at cones (they would only on exactly aligned cones);
//! the integer lengths are found by greedy rounding with repair rounds for the inequalities,
//! not by an exact mixed-integer solver; and the re-solve is the greedy strategy's (Dirichlet
//! energy with the integers fixed, stiffening where triangles fold), so the T-faces are not
//! kept as iso-line rectangles inside the map — only the integers come from the T-mesh.

pub mod error;
pub mod integrate;
pub mod lengths;
pub mod tmesh;
pub mod trace;

use crate::RemeshError;
use crate::lattice::Lattice;
use crate::layout::SeamlessLayout;
pub use error::QgpError;
use integrate::{IntegerRows, integer_rows};
use lengths::{Lengths, integer_lengths};
use metrosy_mesh::{HalfedgeMesh, VertexId};
use tmesh::TMesh;
use trace::{Charts, Motorcycles, trace_motorcycles};

/// Opposite sides of the unquantized T-faces may differ by this much (lattice units) from the
/// tracing's round-off; more means the traces are inconsistent.
const BALANCE_TOLERANCE: f64 = 1e-6;

/// What the T-mesh quantization made.
#[derive(Clone, Debug, PartialEq)]
pub struct QgpReport {
    /// The T-mesh.
    pub tmesh: TMesh,
    /// Its integer lengths.
    pub lengths: Lengths,
    /// Separatrices traced.
    pub separatrices: usize,
    /// Triangles crossed by all separatrices together.
    pub steps: usize,
    /// Largest difference of opposite sides of an unquantized T-face (lattice units).
    pub max_imbalance: f64,
    /// T-arc rows left out of the elimination: expanded in the unknowns still free they had no
    /// unit pivot (a T-arc crossing seams so that its translations add up with a factor), so
    /// their integers were rounded greedily instead.
    pub skipped_rows: usize,
}

/// The motorcycle graph of `layout` scaled by `s` with `cones` (their port count is read from
/// the layout: `4 − k` at a cone of curvature `kπ/2`).
pub fn motorcycles(
    mesh: &HalfedgeMesh,
    layout: &SeamlessLayout,
    cones: &[VertexId],
    s: f64,
) -> Result<Motorcycles, RemeshError> {
    if layout.lattice != Lattice::Square {
        return Err(QgpError::Lattice.into());
    }
    if cones.is_empty() {
        return Err(QgpError::NoCones.into());
    }
    let charts = Charts::new(mesh, layout, s);
    Ok(trace_motorcycles(mesh, &charts, cones)?)
}

/// The T-mesh, its integer lengths, and the rows they put on the quantization's unknowns.
pub fn prepare(
    mesh: &HalfedgeMesh,
    layout: &SeamlessLayout,
    cones: &[VertexId],
    s: f64,
) -> Result<(QgpReport, IntegerRows), RemeshError> {
    let graph = motorcycles(mesh, layout, cones, s)?;
    let tmesh = TMesh::new(&graph, cones)?;
    let real: Vec<f64> = tmesh.arcs.iter().map(|a| a.length).collect();
    let (face, max_imbalance) = tmesh.max_imbalance(&real);
    if max_imbalance.is_nan() || max_imbalance > BALANCE_TOLERANCE {
        return Err(QgpError::Unbalanced { face, difference: max_imbalance }.into());
    }
    let lengths = integer_lengths(&tmesh)?;
    let rows = integer_rows(layout, &tmesh, &lengths.lengths);
    let steps = graph.separatrices.iter().map(|s| s.steps.len()).sum();
    let report =
        QgpReport { separatrices: graph.separatrices.len(), steps, tmesh, lengths, max_imbalance, skipped_rows: 0 };
    Ok((report, rows))
}
