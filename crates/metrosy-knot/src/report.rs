//! `knot.json`: per strand its length and its crossings in order, over or under at each; with
//! the weave's check and the measured clearances.

use crate::clearance::Clearance;
use crate::knot::Knot;
use crate::options::Sizing;
use crate::polygon::PolygonMesh;
use serde::Serialize;

/// One crossing along a strand.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CrossingReport {
    /// The crossing edge's index.
    pub edge: u32,
    /// Its endpoints.
    pub vertices: [u32; 2],
    /// Whether the strand passes over.
    pub over: bool,
}

/// One strand.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StrandReport {
    /// Arc length of the centre line (model units).
    pub length: f64,
    /// Corner segments.
    pub segments: usize,
    /// Crossings in order along the strand.
    pub crossings: Vec<CrossingReport>,
}

/// The whole report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KnotReport {
    /// Faces, edges and walls of the mesh.
    pub faces: usize,
    /// Edges.
    pub edges: usize,
    /// Walls (boundary edges included).
    pub walls: usize,
    /// Number of strands.
    pub num_strands: usize,
    /// Weave constraints that could not be met (0: a perfect weave).
    pub weave_conflicts: usize,
    /// Consecutive crossings alike along a strand, by the independent check.
    pub not_alternating: usize,
    /// Crossings not one over and one under, by the independent check.
    pub not_one_over_one_under: usize,
    /// The largest tangent jump at a station (radians).
    pub max_tangent_jump: f64,
    /// The unit of width and offset: `local` (the local edge length) or `uniform` (the mean
    /// edge length).
    pub sizing: Sizing,
    /// Mean edge length (model units).
    pub unit: f64,
    /// Width (tube diameter) in units of `sizing`.
    pub width: f64,
    /// Over/under offset in units of `sizing`.
    pub offset: f64,
    /// The smallest and largest tube diameter at a station (model units).
    pub width_range: [f64; 2],
    /// Measured clearances.
    pub clearance: Clearance,
    /// The strands.
    pub strands: Vec<StrandReport>,
}

impl KnotReport {
    /// The report of a knot on its mesh.
    pub fn new(knot: &Knot, mesh: &PolygonMesh) -> Self {
        let strands = knot
            .strands
            .strands
            .iter()
            .zip(&knot.curves)
            .enumerate()
            .map(|(s, (strand, curve))| StrandReport {
                length: curve.length(knot.options.samples),
                segments: strand.ports.len(),
                crossings: (0..strand.crossings.len())
                    .map(|c| {
                        let e = knot.strands.crossing_edge(mesh, s, c);
                        let [a, b] = mesh.edge_vertices(e);
                        CrossingReport { edge: e.0, vertices: [a.0, b.0], over: knot.weave.over[s][c] }
                    })
                    .collect(),
            })
            .collect();
        Self {
            faces: mesh.num_faces(),
            edges: mesh.num_edges(),
            walls: knot.walls.count(),
            num_strands: knot.num_strands(),
            weave_conflicts: knot.weave.conflicts,
            not_alternating: knot.weave_check.not_alternating,
            not_one_over_one_under: knot.weave_check.not_one_over_one_under,
            max_tangent_jump: knot.max_tangent_jump(),
            sizing: knot.options.sizing,
            unit: knot.unit,
            width: knot.options.width,
            offset: knot.options.offset,
            width_range: knot.width_range().into(),
            clearance: knot.clearance,
            strands,
        }
    }
}
