//! Dual loops carried through a Ptolemy flip of an intrinsic triangulation, in the same homotopy
//! class.
//!
//! A loop passes the flipped edge's quad in runs: it enters through one of the four sides,
//! crosses the old diagonal back and forth, and leaves through a side. After the flip the run
//! enters and leaves the same way; between, it crosses the new diagonal when the two sides lie
//! in different new triangles, nothing otherwise, and a run that leaves through the side it came
//! in by is a backtrack, cancelled. (The same rewriting as the metric crate's for input edges,
//! Gillespie, Sharp, Crane 2021, on dual paths.)

use metrosy_metric::IntrinsicTriangulation;

/// The halfedges of `e`'s quad before a flip, `[a, a1, a2, b, b1, b2]` (`a = 2e`, `a1 =
/// next a`, …), and its two faces.
fn quad(tri: &IntrinsicTriangulation, e: usize) -> ([u32; 6], [usize; 2]) {
    let a = 2 * e as u32;
    let b = a ^ 1;
    let n = |h: u32| tri.next_halfedge(h);
    let faces = [tri.halfedge_face(a).unwrap_or(usize::MAX), tri.halfedge_face(b).unwrap_or(usize::MAX)];
    ([a, n(a), n(n(a)), b, n(b), n(n(b))], faces)
}

/// The loop `crossings` (a closed dual loop of `tri`) after the flip of `e`, computed on `tri`
/// before the flip; `None` if it vanishes (a loop inside the quad, contractible).
pub(crate) fn through_flip(tri: &IntrinsicTriangulation, e: usize, crossings: &[u32]) -> Option<Vec<u32>> {
    let ([a, _, a2, b, b1, _], faces) = quad(tri, e);
    let in_quad = |h: u32| tri.halfedge_face(h).is_some_and(|f| faces.contains(&f));
    // After the flip, face(a) holds a, a2, b1 and face(b) holds b, b2, a1.
    let first_new = |h: u32| h == a2 || h == b1;
    if !crossings.iter().any(|&h| in_quad(h)) {
        return Some(crossings.to_vec());
    }
    // Start at a crossing that leaves a face outside the quad, so that no run wraps around.
    let start = crossings.iter().position(|&h| !in_quad(h))?;
    let m = crossings.len();
    let mut out: Vec<u32> = Vec::with_capacity(m + 1);
    // The last crossing not of the old diagonal: before an exit from the quad, the entry.
    let mut previous = crossings[start];
    for k in 0..m {
        let h = crossings[(start + k) % m];
        if h == a || h == b {
            continue;
        }
        if in_quad(h) {
            // h leaves through side h; the run came in across `previous`, by side twin(previous).
            let side_in = previous ^ 1;
            if side_in != h && first_new(side_in) != first_new(h) {
                out.push(if first_new(side_in) { a } else { b });
            }
        }
        out.push(h);
        previous = h;
    }
    // Backtracks (a run leaving by the side it came in by, or the loop's own) cancelled, also
    // across the start.
    let mut reduced: Vec<u32> = Vec::with_capacity(out.len());
    for h in out {
        push_reduced(&mut reduced, h);
    }
    let mut lo = 0;
    while reduced.len() - lo >= 2 && reduced[reduced.len() - 1] ^ 1 == reduced[lo] {
        reduced.pop();
        lo += 1;
    }
    reduced.drain(..lo);
    (!reduced.is_empty()).then_some(reduced)
}

fn push_reduced(out: &mut Vec<u32>, h: u32) {
    if out.last() == Some(&(h ^ 1)) {
        out.pop();
    } else {
        out.push(h);
    }
}
