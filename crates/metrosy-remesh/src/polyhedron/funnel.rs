//! The shortest path through a developed triangle strip (a sleeve): the funnel algorithm
//! (Lee and Preparata 1984; here the "simple stupid funnel" form, Mononen 2010).
//!
//! Why this is enough for geodesics of a flat cone metric: a strip of triangles that contains no
//! cone develops isometrically into the plane (triangle by triangle across the shared edges,
//! overlapping itself if it winds), and the shortest path from its first to its last point that
//! stays in the strip is a polyline that bends only at strip vertices, each bend turning around
//! the vertex on the side away from the strip. The straightener makes such strips from a path
//! and repeats at the vertices where the result still bends.

/// A point of the developed strip and the mesh vertex it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Point {
    /// Position in the development.
    pub(crate) p: [f64; 2],
    /// The mesh vertex.
    pub(crate) v: u32,
}

/// One portal (shared edge) of the strip, as seen travelling along it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Portal {
    /// The end on the traveller's left.
    pub(crate) left: Point,
    /// The end on the right.
    pub(crate) right: Point,
}

/// A bend of the shortest path: the vertex and the portal index it was found at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Bend {
    /// The vertex.
    pub(crate) at: Point,
    /// The portal whose end it is (the first portal after which the path goes straight to the
    /// next bend).
    pub(crate) portal: usize,
}

/// Twice the signed area of `(a, b, c)`: positive when `c` is left of the ray `a → b`.
pub(crate) fn cross(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// The shortest path from `start` through `portals` in order to `end`: the bends in between
/// (not `start` or `end`). Every portal must separate the part before it from the part after.
pub(crate) fn funnel(start: Point, portals: &[Portal], end: Point) -> Vec<Bend> {
    let mut all = Vec::with_capacity(portals.len() + 1);
    all.extend_from_slice(portals);
    all.push(Portal { left: end, right: end });
    let mut bends = Vec::new();
    let mut apex = (start, 0usize);
    // The funnel's two ends and the portals they came from: [right, left]. The sides mirror
    // each other: `sign` turns the right side's tests (a new end narrows the funnel when it is
    // left of the apex → end ray, and crosses over when it is right of the other side's) into
    // the left side's.
    let mut sides = [apex; 2];
    let mut i = 0;
    // Every restart begins after a new bend's portal, which is later than the previous
    // bend's, so the loop ends (O(portals²) in the worst case; strips are short).
    let mut guard = 0usize;
    let limit = (all.len() + 1).saturating_mul(all.len() + 1);
    'portals: while i < all.len() && guard <= limit {
        guard += 1;
        let Portal { left: l, right: r } = all[i];
        for (side, new, sign) in [(0, r, 1.0), (1, l, -1.0)] {
            let (end, other) = (sides[side], sides[1 - side]);
            if sign * cross(apex.0.p, end.0.p, new.p) < 0.0 {
                continue;
            }
            if same(apex.0, end.0) || sign * cross(apex.0.p, other.0.p, new.p) < 0.0 {
                sides[side] = (new, i);
            } else if other.1 == all.len() - 1 {
                // The other end is the end point: done.
                break 'portals;
            } else {
                // It crosses the other side: that side's end is a bend, the new apex.
                bends.push(Bend { at: other.0, portal: other.1 });
                apex = other;
                sides = [apex; 2];
                i = apex.1 + 1;
                continue 'portals;
            }
        }
        i += 1;
    }
    bends
}

fn same(a: Point, b: Point) -> bool {
    a.v == b.v && a.p == b.p
}

/// Where the segment `a → b` crosses the portal `right → left`: the fraction from `right`
/// (`None` when they are parallel).
pub(crate) fn crossing(a: [f64; 2], b: [f64; 2], portal: &Portal) -> Option<f64> {
    let (r, l) = (portal.right.p, portal.left.p);
    let d = [b[0] - a[0], b[1] - a[1]];
    let e = [l[0] - r[0], l[1] - r[1]];
    let den = d[0] * e[1] - d[1] * e[0];
    if den == 0.0 || !den.is_finite() {
        return None;
    }
    // a + s d = r + t e  ⇒  t = ((r − a) × d) / (d × e) with × the 2D cross product.
    let ra = [r[0] - a[0], r[1] - a[1]];
    let t = (ra[0] * d[1] - ra[1] * d[0]) / den;
    t.is_finite().then_some(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(x: f64, y: f64, v: u32) -> Point {
        Point { p: [x, y], v }
    }

    #[test]
    fn a_straight_corridor_has_no_bend() {
        // Portals x = 1, 2, 3 from y = −1 (right) to y = 1 (left), travelling along +x.
        let portals: Vec<Portal> =
            (1..4).map(|k| Portal { left: pt(k as f64, 1.0, 10 + k), right: pt(k as f64, -1.0, 20 + k) }).collect();
        assert!(funnel(pt(0.0, 0.0, 0), &portals, pt(4.0, 0.0, 1)).is_empty());
        let t = crossing([0.0, 0.0], [4.0, 0.0], &portals[1]).unwrap();
        assert!((t - 0.5).abs() < 1e-15);
    }

    #[test]
    fn a_corner_is_a_bend() {
        // An L-shaped corridor: along +x, then up; the inner corner (1, 1) is a bend.
        let portals = [
            Portal { left: pt(1.0, 1.0, 5), right: pt(1.0, 0.0, 6) },
            Portal { left: pt(1.0, 1.0, 5), right: pt(2.0, 0.0, 7) },
            Portal { left: pt(1.0, 1.0, 5), right: pt(2.0, 1.0, 8) },
        ];
        let bends = funnel(pt(0.0, 0.5, 0), &portals, pt(1.5, 3.0, 1));
        assert_eq!(bends.len(), 1);
        assert_eq!(bends[0].at.v, 5);
    }
}
