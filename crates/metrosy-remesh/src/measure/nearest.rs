//! Nearest-triangle distances by a bounding-volume hierarchy.
//!
//! The Hausdorff distance asks, for tens of thousands of sample points, how far the nearest
//! triangle of the other mesh is. A uniform grid sized by the mean edge length fails exactly when
//! the answer matters: a remesh whose faces differ in size by orders of magnitude (a badly placed
//! cone makes a few quads span half the model) puts each large triangle in thousands of cells, and
//! a point far from the other surface searches shells of cells whose number grows with the cube
//! of the distance (20 s for one amphora remesh). A hierarchy of axis-aligned boxes, split at the
//! median of the longest axis, answers every query in time that depends on neither.

use metrosy_mesh::nalgebra::{Point3, Vector3};

/// Leaves hold at most this many triangles.
const LEAF: usize = 4;

/// An axis-aligned box.
#[derive(Clone, Copy, Debug)]
struct Aabb {
    lo: Point3<f64>,
    hi: Point3<f64>,
}

impl Aabb {
    const EMPTY: Self = Self {
        lo: Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY),
        hi: Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY),
    };

    fn grow(&mut self, p: &Point3<f64>) {
        self.lo = self.lo.inf(p);
        self.hi = self.hi.sup(p);
    }

    /// Squared distance from `p` to the box (0 inside).
    fn distance2(&self, p: &Point3<f64>) -> f64 {
        let d = Vector3::from_fn(|i, _| (self.lo[i] - p[i]).max(0.0).max(p[i] - self.hi[i]));
        d.norm_squared()
    }
}

/// A node: a box and either two children or a range of triangles.
#[derive(Clone, Copy, Debug)]
struct Node {
    bounds: Aabb,
    /// Children (`first`, `first + 1`... as indices into `nodes`) when `count == 0`; else the
    /// triangles `order[first..first + count]`.
    first: u32,
    count: u32,
}

/// Triangles and their hierarchy, for [`Nearest::distance`].
pub(crate) struct Nearest<'a> {
    tris: &'a [[Point3<f64>; 3]],
    order: Vec<u32>,
    nodes: Vec<Node>,
}

impl<'a> Nearest<'a> {
    pub(crate) fn new(tris: &'a [[Point3<f64>; 3]]) -> Self {
        let mut order: Vec<u32> = (0..tris.len() as u32).collect();
        let centroid = |t: u32| {
            let t = &tris[t as usize];
            Point3::from((t[0].coords + t[1].coords + t[2].coords) / 3.0)
        };
        let mut nodes = Vec::with_capacity(2 * tris.len() / LEAF + 1);
        nodes.push(Node { bounds: Aabb::EMPTY, first: 0, count: 0 });
        // (node, range of `order`) still to be split.
        let mut todo = vec![(0usize, 0usize, tris.len())];
        while let Some((node, start, end)) = todo.pop() {
            let mut bounds = Aabb::EMPTY;
            let mut centres = Aabb::EMPTY;
            for &t in &order[start..end] {
                tris[t as usize].iter().for_each(|p| bounds.grow(p));
                centres.grow(&centroid(t));
            }
            nodes[node].bounds = bounds;
            let extent = centres.hi - centres.lo;
            if end - start <= LEAF || extent.max() <= 0.0 {
                nodes[node].first = start as u32;
                nodes[node].count = (end - start) as u32;
                continue;
            }
            let axis = extent.imax();
            let mid = start + (end - start) / 2;
            order[start..end]
                .select_nth_unstable_by(mid - start, |&a, &b| centroid(a)[axis].total_cmp(&centroid(b)[axis]));
            let left = nodes.len();
            nodes.push(Node { bounds: Aabb::EMPTY, first: 0, count: 0 });
            nodes.push(Node { bounds: Aabb::EMPTY, first: 0, count: 0 });
            nodes[node].first = left as u32;
            todo.push((left, start, mid));
            todo.push((left + 1, mid, end));
        }
        Self { tris, order, nodes }
    }

    /// Distance from `p` to the nearest triangle (∞ without triangles): branch and bound, the
    /// nearer child first, a box skipped when it is no nearer than the best so far.
    pub(crate) fn distance(&self, p: &Point3<f64>) -> f64 {
        if self.tris.is_empty() {
            return f64::INFINITY;
        }
        let mut best2 = f64::INFINITY;
        let mut stack = vec![(0u32, self.nodes[0].bounds.distance2(p))];
        while let Some((n, d2)) = stack.pop() {
            if d2 >= best2 {
                continue;
            }
            let node = &self.nodes[n as usize];
            if node.count > 0 {
                let range = node.first as usize..(node.first + node.count) as usize;
                for &t in &self.order[range] {
                    let d = super::point_triangle(p, &self.tris[t as usize]);
                    best2 = best2.min(d * d);
                }
                continue;
            }
            let (a, b) = (node.first, node.first + 1);
            let (da, db) = (self.nodes[a as usize].bounds.distance2(p), self.nodes[b as usize].bounds.distance2(p));
            // Pushed far first, so the near child is searched first.
            if da <= db {
                stack.push((b, db));
                stack.push((a, da));
            } else {
                stack.push((a, da));
                stack.push((b, db));
            }
        }
        best2.sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against every triangle one by one, on triangles of sizes 10⁻³ to 10².
    #[test]
    fn the_hierarchy_finds_the_brute_force_nearest() {
        let mut tris = Vec::new();
        let mut x = 0.37f64;
        let mut next = || {
            x = (x * 3.7 + 0.123).fract();
            x
        };
        for i in 0..300 {
            let scale = 10f64.powi(i % 6 - 3);
            let o = Point3::new(next() * 10.0, next() * 10.0, next() * 10.0);
            let a = o + Vector3::new(next(), next(), next()) * scale;
            let b = o + Vector3::new(next(), next(), next()) * scale;
            tris.push([o, a, b]);
        }
        let tree = Nearest::new(&tris);
        for _ in 0..200 {
            let p = Point3::new(next() * 14.0 - 2.0, next() * 14.0 - 2.0, next() * 14.0 - 2.0);
            let brute = tris.iter().map(|t| super::super::point_triangle(&p, t)).fold(f64::INFINITY, f64::min);
            assert!(
                (tree.distance(&p) - brute).abs() <= 1e-12 * (1.0 + brute),
                "{p}: {} vs {brute}",
                tree.distance(&p)
            );
        }
        assert_eq!(Nearest::new(&[]).distance(&Point3::origin()), f64::INFINITY);
    }
}
