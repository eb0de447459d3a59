//! Clusters of the 3D re-solve: the vertex sets that units of k were moved between
//! (crate::clusters) folded into reported balls, and each forced set as a [`ForcedVertex`].

use crate::clusters::ForcedSet;
use crate::forced::ForcedVertex;
use crate::metric_view::MetricView;
use crate::spread::SpreadBall;
use metrosy_mesh::{SurfaceMesh, VertexId};
use petgraph::unionfind::UnionFind;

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
    let mut sets_of = UnionFind::<usize>::new(nv);
    let mut member = vec![false; nv];
    for ball in balls.iter() {
        let first = ball.distribution[0].0.index();
        for &(u, _) in &ball.distribution {
            member[u.index()] = true;
            sets_of.union(first, u.index());
        }
    }
    for set in sets {
        for &(a, b, _) in &set.moves {
            member[a.index()] = true;
            member[b.index()] = true;
            sets_of.union(a.index(), b.index());
        }
    }
    // The centre of a cluster: its ball's vertex, else the first vertex a unit was moved from.
    let mut centre = vec![None; nv];
    for set in sets {
        for &(a, _, _) in &set.moves {
            centre[sets_of.find(a.index())].get_or_insert(a);
        }
    }
    let mut ball_of_root = std::collections::HashMap::new();
    for (i, ball) in balls.iter().enumerate() {
        let r = sets_of.find(ball.distribution[0].0.index());
        centre[r] = Some(ball.vertex);
        ball_of_root.entry(r).or_insert_with(Vec::new).push(i);
    }
    // Clusters in the order of their first vertex, each with its members in vertex order.
    let mut groups: std::collections::BTreeMap<usize, (usize, Vec<VertexId>)> = std::collections::BTreeMap::new();
    let mut first_of_root = std::collections::HashMap::new();
    for (v, &m) in member.iter().enumerate() {
        if m {
            let r = sets_of.find(v);
            let first = *first_of_root.entry(r).or_insert(v);
            groups.entry(first).or_insert_with(|| (r, Vec::new())).1.push(VertexId::new(v));
        }
    }
    let old: Vec<SpreadBall> = std::mem::take(balls);
    for (root, members) in groups.into_values() {
        let vertex = centre[root].unwrap_or(members[0]);
        let rings = ball_of_root.get(&root).into_iter().flatten().map(|&i| old[i].rings).max().unwrap_or(0);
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
        vertex: group.first().copied().unwrap_or(VertexId(0)),
        k: group.iter().map(|&v| k[v]).sum(),
        defect: group.iter().map(|&v| view.defects()[v]).sum(),
        valence: set.crossing,
        demand: set.demand.abs(),
        capacity: set.capacity,
        group: group.clone(),
        fix: crate::forced::fix_text(
            group.first().copied().unwrap_or(VertexId(0)),
            &group,
            group.iter().map(|&v| view.defects()[v]).sum(),
            group.iter().map(|&v| k[v]).sum(),
            set.crossing,
            n,
        ),
    }
}
