//! [`QgpError`]: why the T-mesh quantization could not be made. Every variant names the element
//! and the value.

use metrosy_mesh::{FaceId, VertexId};

/// A failure of the T-mesh (QGP) quantization.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum QgpError {
    /// The strategy is for the square lattice only (the triangle lattice keeps greedy rounding).
    #[error("the T-mesh quantization is implemented for the square lattice only (use greedy rounding for triangles)")]
    Lattice,
    /// Without cones there are no separatrices, so no T-mesh.
    #[error("the T-mesh quantization needs at least one cone (without cones use greedy rounding)")]
    NoCones,
    /// A cone whose corners hold fewer than two lattice directions (`4 − k`: a valence below 2,
    /// or a degenerate parameter corner).
    #[error("cone {vertex} has {found} separatrix directions (at least 2 needed)")]
    Ports {
        /// The cone.
        vertex: VertexId,
        /// Directions found around it.
        found: usize,
    },
    /// A separatrix left its face through no edge (a degenerate parameter triangle).
    #[error("separatrix {separatrix} is lost in face {face}")]
    Lost {
        /// The separatrix.
        separatrix: usize,
        /// The face.
        face: FaceId,
    },
    /// A separatrix met no other one within the step limit.
    #[error("separatrix {separatrix} (from cone {cone}) met no other one in {steps} face steps")]
    Unterminated {
        /// The separatrix.
        separatrix: usize,
        /// Its cone.
        cone: VertexId,
        /// Steps made.
        steps: usize,
    },
    /// A face of the traced graph is not a rectangle (it has `corners` convex corners instead of
    /// 4: an annulus of parallel separatrices, or a degenerate trace).
    #[error("T-face {face} has {corners} corners, not 4 (starting at T-arc {arc})")]
    NotRectangle {
        /// The T-face.
        face: usize,
        /// Its convex corners.
        corners: usize,
        /// Its first T-arc.
        arc: usize,
    },
    /// A T-face's opposite sides differ in the unquantized map (the traces are inconsistent).
    #[error("T-face {face}: opposite sides differ by {difference:e} before quantization")]
    Unbalanced {
        /// The T-face.
        face: usize,
        /// The difference of the side lengths.
        difference: f64,
    },
    /// The integer lengths violate a constraint after every repair round.
    #[error("no integer T-arc lengths found in {rounds} rounds: {what} (T-arc {arc}, value {value})")]
    Lengths {
        /// Repair rounds made.
        rounds: usize,
        /// Which constraint is violated.
        what: &'static str,
        /// A T-arc involved.
        arc: usize,
        /// Its value.
        value: i64,
    },
    /// The length system's normal matrix is singular.
    #[error("the T-arc lengths' normal matrix is not positive definite ({free} free lengths)")]
    Singular {
        /// Free lengths after the face constraints.
        free: usize,
    },
}
