//! Local refinement where the mesh cannot carry the spec ([`DesignOptions::refine`]): the design
//! is then exact vertex by vertex, with no spreading.
//!
//! With principal matching every jump is below π/N, so a closed dual curve crossing `c` edges
//! can carry a flux (the turning `Σ (2πk/N − K)` of what it encloses) below `c·π/N` and no more;
//! around one vertex the curve is its ring and `c` its valence (DESIGN §2, §3.4a). Refinement
//! raises `c` exactly where that fails, by red–green edge splits ([`metrosy_mesh::refine`]),
//! which keep the surface, every input vertex's id, position and angle defect, and add flat
//! vertices only:
//! - a vertex whose demand its ring cannot carry gets the edges opposite it in its faces split:
//!   its valence doubles and its triangles are halved, not flattened;
//! - a closed dual curve that the exact repair proves infeasible (a negative cycle of its
//!   difference constraints) gets, in every face it passes through, the edge it does not cross
//!   split: one more crossing edge per face, so its capacity about doubles.
//!
//! Both are checked first in the embedding with the vertex constraints alone (cheap: one
//! factorization per round); a curve around a handle, whose flux depends on the loops' turning
//! numbers, is found by the design itself, which then refines and designs again. With boundary
//! alignment the check has every constraint of the 3D re-solve (corners, ties, tied boundary
//! faces, and the loops at the turning numbers of the alignment's reference field), so it refines
//! curves between boundary faces and around handles too. Each round aims at the jump margin's
//! bound with 3% to spare, so that the design's own re-solve, which stays near the source
//! metric's field, meets it.
//!
//! A curve through the boundary faces carries the flux of the reference field plus what the
//! snaps at its ends add (crate::align); flux beyond that would be set by inconsistent corner and
//! tie counts, which refinement cannot change: such a curve is reported, not refined, and the
//! design's status says it is not exact.

use super::outcome::DesignError;
use super::pipeline::{user_loops, validate};
use super::progress::DesignEvent;
use super::spec::{DesignOptions, RosySpec};
use crate::align::BoundaryAlignment;
use crate::clusters::{enclose, value};
use crate::compensation::{Compensator, has_interior_edge};
use crate::repair::{RepairFailure, repair};
use metrosy_mesh::refine::{Refinement, link_edges};
use metrosy_mesh::{EdgeId, FaceId, HalfedgeId, SurfaceMesh, VertexId};
use serde::Serialize;
use std::f64::consts::PI;

/// Why a place was refined.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RefineReason {
    /// A vertex whose ring could not carry its demand.
    Vertex {
        /// The vertex (an input vertex keeps its id).
        vertex: VertexId,
        /// Its prescribed k.
        k: i32,
        /// Interior edges at it before the round.
        edges: usize,
        /// `|2πk/N − K(v)|`.
        demand: f64,
        /// What its edges could carry under the aimed bound.
        capacity: f64,
    },
    /// A closed dual curve whose crossing edges could not carry the flux across it.
    Curve {
        /// Faces the curve passes through.
        faces: usize,
        /// Edges it crosses.
        crossing: usize,
        /// The flux it must carry.
        flux: f64,
        /// What its edges could carry under the bound.
        capacity: f64,
    },
}

/// One round of refinement.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RefineRound {
    /// What was refined and why.
    pub reasons: Vec<RefineReason>,
    /// Edges split.
    pub split_edges: usize,
}

/// The refined mesh of a design and how it came about.
#[derive(Clone, Debug)]
pub struct DesignRefinement {
    /// The mesh, its input vertices and the input face of every face.
    pub refinement: Refinement,
    /// The rounds, in order.
    pub rounds: Vec<RefineRound>,
}

impl DesignRefinement {
    /// The mesh the field lives on.
    pub fn mesh(&self) -> &SurfaceMesh {
        &self.refinement.mesh
    }

    fn split(&mut self, edges: &[EdgeId], reasons: Vec<RefineReason>) -> Result<(), DesignError> {
        let mut edges = edges.to_vec();
        edges.sort_unstable();
        edges.dedup();
        self.refinement = self.refinement.then_split(&edges)?;
        self.rounds.push(RefineRound { reasons, split_edges: edges.len() });
        Ok(())
    }
}

/// The bound refinement aims at: the re-solve's repair aim (0.98 of the margin) with 3% to spare.
pub(crate) fn aimed_bound(options: &DesignOptions, n: u32) -> f64 {
    0.97 * 0.98 * options.jump_margin * PI / f64::from(n)
}

/// Interior edges at `v`: the jumps its ring (or, on the boundary, its fan) has.
fn interior_edges(mesh: &SurfaceMesh, v: VertexId) -> usize {
    mesh.outgoing(v).filter(|&h| !mesh.is_boundary_edge(mesh.edge(h))).count()
}

/// Refines `mesh` until every vertex can carry its demand and no separating curve is proven
/// infeasible, in the embedding, for the vertex constraints of `spec`.
pub(crate) fn prepass(
    mesh: &SurfaceMesh,
    spec: &RosySpec,
    options: &DesignOptions,
    progress: &mut impl FnMut(&DesignEvent<'_>),
) -> Result<DesignRefinement, DesignError> {
    let n = spec.n;
    let aim = aimed_bound(options, n);
    let mut r = DesignRefinement { refinement: Refinement::identity(mesh), rounds: Vec::new() };
    let mut k = vec![0i32; mesh.num_vertices()];
    for &(v, kv) in &spec.singularities {
        if let Some(slot) = k.get_mut(v.index()) {
            *slot = kv;
        }
    }
    while r.rounds.len() < options.max_refine_rounds {
        let cur = &r.refinement.mesh;
        let validated = validate(cur, spec)?;
        let mut targets = validated.targets3;
        let align = match spec.align_boundary {
            true => Some(BoundaryAlignment::new(cur, &validated.view3, n, &spec.singularities, &user_loops(spec))?),
            false => None,
        };
        if let Some(a) = &align {
            a.add_targets(&validated.view3, &mut targets);
        }
        // Vertices first: all of them in one round.
        let mut edges = Vec::new();
        let mut reasons = Vec::new();
        for (v, t) in targets.iter() {
            let Some(t) = *t else { continue };
            let count = interior_edges(cur, v);
            if has_interior_edge(cur, v) && t.abs() >= count as f64 * aim {
                edges.extend(link_edges(cur, v));
                let kv = k.get(v.index()).copied().unwrap_or(0);
                reasons.push(RefineReason::Vertex {
                    vertex: v,
                    k: kv,
                    edges: count,
                    demand: t.abs(),
                    capacity: count as f64 * aim,
                });
            }
        }
        if !edges.is_empty() {
            let vertices = reasons.len();
            r.split(&edges, reasons)?;
            let split = r.rounds.last().map_or(0, |round| round.split_edges);
            progress(&DesignEvent::RefineVertices { vertices, split });
            continue;
        }
        // Then regions: any ω with the vertex sums, brought under the bound by the exact repair,
        // or the curve that proves it cannot be. Aligned, with the ties, the tied boundary faces
        // and the reference field's loops too: these are all the 3D re-solve's constraints, so
        // every curve found is a proof for it, also one through the boundary faces or around a
        // handle.
        let open = align.as_ref().map(|a| a.open_constraints(cur, &validated.view3)).unwrap_or_default();
        let loops = align.as_ref().map(|a| a.loop_constraints()).unwrap_or_default();
        let omega = Compensator::new(cur).compensation_with(&targets, &loops, &open)?;
        let mut per_edge: Vec<f64> = cur.edges().map(|e| omega.omega[cur.edge_halfedge(e)]).collect();
        let caps = vec![aim; cur.num_edges()];
        match repair(cur, &mut per_edge, &caps, &open.tied_faces) {
            Ok(_) | Err(RepairFailure::Budget) => break,
            Err(RepairFailure::Infeasible(cut)) => {
                if align.is_none() && enclose(cur, &cut.iter().map(|&h| cur.edge(h)).collect::<Vec<_>>()).is_none() {
                    break;
                }
                let signed = cut.iter().map(|&h| value(cur, &per_edge, h)).sum::<f64>();
                if let Some(excess) = align.as_ref().map(|a| a.integer_excess(&cut, signed)).filter(|&x| x > 1e-6) {
                    progress(&DesignEvent::Unrefinable { crossing: cut.len(), flux: signed, excess });
                    break;
                }
                split_curve(&mut r, &cut, signed.abs(), cut.len() as f64 * aim, progress)?;
            }
        }
    }
    Ok(r)
}

/// Splits, in every face the curve `cut` passes through, the edges it does not cross.
pub(crate) fn split_curve(
    r: &mut DesignRefinement,
    cut: &[HalfedgeId],
    flux: f64,
    capacity: f64,
    progress: &mut impl FnMut(&DesignEvent<'_>),
) -> Result<(), DesignError> {
    let mesh = &r.refinement.mesh;
    let crossed: std::collections::HashSet<EdgeId> = cut.iter().map(|&h| mesh.edge(h)).collect();
    let mut faces: Vec<FaceId> = cut.iter().flat_map(|&h| [mesh.face(h), mesh.face(mesh.twin(h))]).flatten().collect();
    faces.sort_unstable();
    faces.dedup();
    let edges: Vec<EdgeId> = faces.iter().flat_map(|&f| mesh.face_edges(f)).filter(|e| !crossed.contains(e)).collect();
    progress(&DesignEvent::RefineCurve { crossing: crossed.len(), flux, capacity, split: edges.len() });
    let reason = RefineReason::Curve { faces: faces.len(), crossing: crossed.len(), flux, capacity };
    r.split(&edges, vec![reason])
}
