//! Clusters of the 3D re-solve: the vertex sets that units of k were moved between
//! (crate::clusters) folded into reported balls, and each forced set as a [`ForcedVertex`].

use crate::clusters::ForcedSet;
use crate::forced::ForcedVertex;
use crate::metric_view::MetricView;
use crate::spread::SpreadBall;
use metrosy_mesh::{SurfaceMesh, VertexId};

/// Folds the vertices the forced sets moved k between into clusters: each move joins its two
/// ends, a move touching a spread ball joins that ball. Every cluster keeps the prescribed total.
pub(crate) fn merge_clusters(
    mesh: &SurfaceMesh,
    balls: &mut Vec<SpreadBall>,
    prescribed: &metrosy_mesh::VertexData<i32>,
    assigned: &metrosy_mesh::VertexData<i32>,
    sets: &[ForcedSet],
) {
    let nv = mesh.num_vertices();
    let mut parent: Vec<usize> = (0..nv).collect();
    fn find(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    let union = |parent: &mut Vec<usize>, a: usize, b: usize| {
        let (ra, rb) = (find(parent, a), find(parent, b));
        if ra != rb {
            parent[ra.max(rb)] = ra.min(rb);
        }
    };
    let mut member = vec![false; nv];
    for ball in balls.iter() {
        let first = ball.distribution[0].0.index();
        for &(u, _) in &ball.distribution {
            member[u.index()] = true;
            union(&mut parent, first, u.index());
        }
    }
    let mut centre = vec![None; nv];
    for set in sets {
        for &(a, b, _) in &set.moves {
            member[a.index()] = true;
            member[b.index()] = true;
            union(&mut parent, a.index(), b.index());
        }
    }
    for set in sets {
        for &(a, _, _) in &set.moves {
            let r = find(&mut parent, a.index());
            centre[r].get_or_insert(a);
        }
    }
    for ball in balls.iter() {
        let r = find(&mut parent, ball.distribution[0].0.index());
        centre[r] = Some(ball.vertex);
    }
    // Clusters in vertex order of their roots, each with its members in vertex order.
    let mut groups: std::collections::BTreeMap<usize, Vec<VertexId>> = std::collections::BTreeMap::new();
    for (v, &m) in member.iter().enumerate() {
        if m {
            let r = find(&mut parent, v);
            groups.entry(r).or_default().push(VertexId::new(v));
        }
    }
    let old: Vec<SpreadBall> = std::mem::take(balls);
    for (root, members) in groups {
        let vertex = centre[root].unwrap_or(members[0]);
        let rings = old.iter().filter(|b| members.contains(&b.distribution[0].0)).map(|b| b.rings).max().unwrap_or(0);
        balls.push(SpreadBall {
            vertex,
            k: members.iter().map(|&u| prescribed[u]).sum(),
            rings,
            distribution: members.iter().map(|&u| (u, assigned[u])).collect(),
        });
    }
}

/// A group-forced set, reported as a forced vertex whose `group` lists the set (for a curve that
/// does not separate, the vertices units were moved from).
pub(crate) fn group_forced(
    view: &MetricView,
    k: &metrosy_mesh::VertexData<i32>,
    set: &ForcedSet,
    n: u32,
) -> ForcedVertex {
    let mut group = set.vertices.clone();
    if group.is_empty() {
        group = set.moves.iter().map(|m| m.0).collect();
        group.sort_unstable();
        group.dedup();
    }
    ForcedVertex {
        vertex: group.first().map_or(0, |v| v.0),
        k: group.iter().map(|&v| k[v]).sum(),
        defect: group.iter().map(|&v| view.defects()[v]).sum(),
        valence: set.crossing,
        demand: set.demand.abs(),
        capacity: set.capacity,
        group: group.iter().map(|v| v.0).collect(),
        fix: crate::forced::fix_text(
            group.first().map_or(0, |v| v.0),
            &group.iter().map(|v| v.0).collect::<Vec<_>>(),
            group.iter().map(|&v| view.defects()[v]).sum(),
            group.iter().map(|&v| k[v]).sum(),
            set.crossing,
            n,
        ),
    }
}
