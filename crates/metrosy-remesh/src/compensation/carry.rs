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

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy_holonomy::{BasisOptions, HomologyBasis};
    use metrosy_mesh::shapes;

    /// Whether `c` is a closed dual loop of `tri`: each crossing enters the face the next leaves.
    fn closed(tri: &IntrinsicTriangulation, c: &[u32]) -> bool {
        (0..c.len()).all(|i| tri.halfedge_face(c[i] ^ 1) == tri.halfedge_face(c[(i + 1) % c.len()]))
    }

    /// A carried loop stays a closed dual loop, and flipping an edge twice (back to the old
    /// diagonal) gives back the old loop exactly: the rewriting is the flip's own inverse, as a
    /// homotopy-preserving rewriting must be. (That the class is kept is measured end to end in
    /// `tests/compensation_flips.rs`.)
    #[test]
    fn loops_stay_closed_and_flips_undo() {
        let mesh = shapes::torus(3.0, 1.0, 16, 8);
        let lengths = mesh.edge_lengths();
        let basis = HomologyBasis::new(&mesh, &lengths, &BasisOptions::default()).unwrap();
        let mut tri = IntrinsicTriangulation::from_input(&mesh, &lengths).unwrap();
        let mut loops: Vec<Vec<u32>> = basis
            .handles()
            .map(|g| {
                g.dual_loop
                    .halfedges()
                    .iter()
                    .map(|&h| 2 * mesh.edge(h).index() as u32 + u32::from(mesh.edge_halfedge(mesh.edge(h)) != h))
                    .collect()
            })
            .collect();
        assert!(loops.iter().all(|c| closed(&tri, c)));
        let mut flipped = 0;
        for step in 0..400usize {
            let e = (step * 7919) % tri.num_edges();
            if !tri.is_flippable(e) {
                continue;
            }
            let before = loops.clone();
            for c in &mut loops {
                *c = through_flip(&tri, e, c).unwrap();
            }
            tri.flip_ptolemy(e);
            flipped += 1;
            assert!(loops.iter().all(|c| closed(&tri, c)), "after flipping {e}");
            if step % 5 == 0 {
                // Flip the same edge again: back to the old quad diagonal, and the old loops
                // (up to where the cyclic sequence starts).
                let mut again = loops.clone();
                for c in &mut again {
                    *c = through_flip(&tri, e, c).unwrap();
                }
                let mut undo = tri.clone();
                assert!(undo.flip_ptolemy(e));
                // Flipped twice, the diagonal is back with its halfedges' ids swapped.
                let swap = |h: u32| if (h >> 1) as usize == e { h ^ 1 } else { h };
                for (a, b) in again.iter().zip(&before) {
                    let a: Vec<u32> = a.iter().map(|&h| swap(h)).collect();
                    assert!(closed(&undo, &a.iter().map(|&h| swap(h)).collect::<Vec<_>>()));
                    assert_eq!(a.len(), b.len(), "flip of {e} twice changed a loop's length");
                    let k = (0..b.len()).find(|&k| b[k] == a[0]);
                    assert!(k.is_some_and(|k| (0..a.len()).all(|i| a[i] == b[(k + i) % b.len()])));
                }
            }
        }
        assert!(flipped > 100);
    }
}
