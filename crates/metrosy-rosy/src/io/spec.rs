//! The JSON design spec: N, singularities, loops with turning numbers, base direction and metric
//! source, as written by people and scripts.
//!
//! ```json
//! {
//!   "n": 4,
//!   "singularities": [{ "vertex": 12, "k": 1 }, { "vertex": 40, "k": -1 }],
//!   "loops": [{ "faces": [3, 4, 9, 8], "turning": 0 }],
//!   "base": { "face": 0, "direction": [1.0, 0.0, 0.0] },
//!   "metric": "flat_cone",
//!   "align_boundary": false
//! }
//! ```

use crate::design::{MetricSource, RosySpec};
use metrosy_holonomy::{DualLoop, LoopError};
use metrosy_mesh::{FaceId, HalfedgeMesh, VertexId};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// One singularity of the JSON spec.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SingularityEntry {
    /// 0-based vertex.
    pub vertex: u32,
    /// Index k/N.
    pub k: i32,
}

/// A loop of the JSON spec: a closed face cycle or a closed vertex cycle, with its turning number.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoopEntry {
    /// Faces in order, each sharing an edge with the next (and the last with the first).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub faces: Option<Vec<u32>>,
    /// Vertices in order, each joined to the next by an edge.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertices: Option<Vec<u32>>,
    /// Turning number in units of 2π/N.
    pub turning: i64,
}

/// The base direction of the JSON spec.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseEntry {
    /// The face.
    pub face: u32,
    /// A 3D vector, projected into the face.
    pub direction: [f64; 3],
}

/// The JSON design spec.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecFile {
    /// Symmetry order N.
    pub n: u32,
    /// Singularities.
    #[serde(default)]
    pub singularities: Vec<SingularityEntry>,
    /// Loops with turning numbers.
    #[serde(default)]
    pub loops: Vec<LoopEntry>,
    /// Base direction.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<BaseEntry>,
    /// Metric source: `flat_cone` (default), `ricci_flow`, `linear_scaling` or `input`.
    #[serde(default)]
    pub metric: MetricSource,
    /// Align the field with the boundary (default false).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub align_boundary: bool,
    /// Refine the mesh where it cannot carry the spec (default false; see
    /// [`DesignOptions::refine`](crate::DesignOptions::refine)).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub refine: bool,
}

/// A JSON spec that does not parse or does not fit the mesh.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SpecFileError {
    /// Not valid JSON of this shape.
    #[error("spec line {line}, column {column}: {message}")]
    Json {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A loop gives neither or both of faces and vertices.
    #[error("loop {index}: give exactly one of \"faces\" or \"vertices\"")]
    LoopKind {
        /// Position in `loops`.
        index: usize,
    },
    /// An element out of range.
    #[error("{what} {value} is out of range (the mesh has {count})")]
    OutOfRange {
        /// "face", "vertex".
        what: &'static str,
        /// The value.
        value: u32,
        /// How many there are.
        count: usize,
    },
    /// A loop is not a closed cycle of the mesh.
    #[error("loop {index}: {source}")]
    Loop {
        /// Position in `loops`.
        index: usize,
        /// Why.
        source: LoopError,
    },
    /// A base direction that is not finite.
    #[error("base direction ({}, {}, {}) is not finite and non-zero", .0[0], .0[1], .0[2])]
    Base([f64; 3]),
}

impl SpecFile {
    /// Parses JSON text.
    pub fn parse(text: &str) -> Result<Self, SpecFileError> {
        serde_json::from_str(text).map_err(|e| SpecFileError::Json {
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })
    }
    /// The spec of `spec`, with loops resolved on `mesh`.
    pub fn to_spec(&self, mesh: &HalfedgeMesh) -> Result<RosySpec, SpecFileError> {
        let mut spec = RosySpec::new(self.n, self.singularities.iter().map(|s| (VertexId(s.vertex), s.k)).collect())
            .with_source(self.metric);
        spec.align_boundary = self.align_boundary;
        for (index, l) in self.loops.iter().enumerate() {
            let dual_loop = match (&l.faces, &l.vertices) {
                (Some(faces), None) => {
                    for &f in faces {
                        if f as usize >= mesh.num_faces() {
                            return Err(SpecFileError::OutOfRange { what: "face", value: f, count: mesh.num_faces() });
                        }
                    }
                    let faces: Vec<FaceId> = faces.iter().map(|&f| FaceId(f)).collect();
                    DualLoop::from_faces(mesh, &faces)
                }
                (None, Some(vertices)) => {
                    for &v in vertices {
                        if v as usize >= mesh.num_vertices() {
                            return Err(SpecFileError::OutOfRange {
                                what: "vertex",
                                value: v,
                                count: mesh.num_vertices(),
                            });
                        }
                    }
                    let vertices: Vec<VertexId> = vertices.iter().map(|&v| VertexId(v)).collect();
                    DualLoop::from_vertex_cycle(mesh, &vertices)
                }
                _ => return Err(SpecFileError::LoopKind { index }),
            }
            .map_err(|source| SpecFileError::Loop { index, source })?;
            spec = spec.with_turning(dual_loop, l.turning);
        }
        if let Some(b) = &self.base {
            if b.face as usize >= mesh.num_faces() {
                return Err(SpecFileError::OutOfRange { what: "face", value: b.face, count: mesh.num_faces() });
            }
            let d = Vector3::from(b.direction);
            if !(d.iter().all(|x| x.is_finite()) && d.norm() > 0.0) {
                return Err(SpecFileError::Base(b.direction));
            }
            spec = spec.with_base(FaceId(b.face), d);
        }
        Ok(spec)
    }
}
