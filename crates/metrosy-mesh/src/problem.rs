//! Everything that can be wrong with a triangle soup, each naming the element.

use crate::ids::{FaceId, VertexId};
use std::fmt;

/// One problem found while validating a triangle mesh.
///
/// [`Problem::is_fatal`] tells whether it prevents building a [`SurfaceMesh`](crate::SurfaceMesh);
/// non-fatal problems (unreferenced vertices, zero-area faces) are kept as warnings on the mesh.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Problem {
    /// No vertices or no faces.
    #[error("empty mesh: {vertices} vertices and {faces} faces")]
    Empty {
        /// Number of vertices given.
        vertices: usize,
        /// Number of faces given.
        faces: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("{vertex} has a non-finite coordinate ({}, {}, {})", .position[0], .position[1], .position[2])]
    NonFiniteCoordinate {
        /// The vertex.
        vertex: VertexId,
        /// Its coordinates as given.
        position: [f64; 3],
    },
    /// A face refers to a vertex that does not exist.
    #[error("{face}, corner {corner}: vertex index {index} is out of range (the mesh has {vertex_count} vertices)")]
    IndexOutOfRange {
        /// The face.
        face: FaceId,
        /// Its corner (0, 1 or 2).
        corner: usize,
        /// The index given.
        index: u64,
        /// Number of vertices.
        vertex_count: usize,
    },
    /// A face uses the same vertex twice.
    #[error("{face} uses {vertex} twice")]
    RepeatedVertex {
        /// The face.
        face: FaceId,
        /// The repeated vertex.
        vertex: VertexId,
    },
    /// Two faces have the same three vertices.
    #[error("{face} repeats {first} (vertices {} {} {})", .vertices[0].0, .vertices[1].0, .vertices[2].0)]
    DuplicateFace {
        /// The later face.
        face: FaceId,
        /// The first face with these vertices.
        first: FaceId,
        /// The shared vertices.
        vertices: [VertexId; 3],
    },
    /// More than two faces share an edge.
    #[error("non-manifold edge {}–{}: shared by {} faces ({})", .vertices[0].0, .vertices[1].0, .faces.len(), list(.faces))]
    NonManifoldEdge {
        /// The edge's end points.
        vertices: [VertexId; 2],
        /// Every face that uses it.
        faces: Vec<FaceId>,
    },
    /// The faces around a vertex form more than one fan (a pinch point, or an end point of a
    /// non-manifold edge): fans are joined across edges with exactly two faces.
    #[error("non-manifold {vertex}: its faces form {fans} separate fans")]
    NonManifoldVertex {
        /// The vertex.
        vertex: VertexId,
        /// Number of fans.
        fans: usize,
    },
    /// Two faces traverse a shared edge in the same direction, but the mesh is orientable:
    /// flipping `faces_to_flip` faces would make it consistent.
    #[error("inconsistent orientation: {} edges are traversed the same way by both faces (first: {}–{}); flipping {} faces would fix it", .edges, .first_edge[0].0, .first_edge[1].0, .faces_to_flip)]
    InconsistentOrientation {
        /// Number of conflicting edges.
        edges: usize,
        /// End points of the first conflicting edge.
        first_edge: [VertexId; 2],
        /// Size of the smaller set of faces whose flip makes every component consistent.
        faces_to_flip: usize,
    },
    /// No consistent orientation exists (a Möbius band or Klein bottle).
    #[error("non-orientable surface: no consistent orientation exists (contradiction at edge {}–{}, faces {} and {})", .edge[0].0, .edge[1].0, .faces[0].0, .faces[1].0)]
    NonOrientable {
        /// End points of an edge where orientation propagation contradicts itself.
        edge: [VertexId; 2],
        /// The two faces of that edge.
        faces: [FaceId; 2],
    },
    /// Vertices that no face uses (non-fatal; they are kept so that numbering is preserved).
    #[error("{} unreferenced vertices (first: {})", .vertices.len(), .vertices.first().map_or(0, |v| v.0))]
    UnreferencedVertices {
        /// The unused vertices.
        vertices: Vec<VertexId>,
    },
    /// A face with zero (or numerically zero) area in the embedding (non-fatal).
    #[error("{face} has zero area ({area:e})")]
    ZeroAreaFace {
        /// The face.
        face: FaceId,
        /// Its area.
        area: f64,
    },
}

fn list(faces: &[FaceId]) -> String {
    let mut s: Vec<String> = faces.iter().take(6).map(|f| f.0.to_string()).collect();
    if faces.len() > 6 {
        s.push("…".into());
    }
    format!("faces {}", s.join(", "))
}

impl Problem {
    /// Whether the problem prevents building a manifold mesh.
    pub fn is_fatal(&self) -> bool {
        !matches!(self, Problem::UnreferencedVertices { .. } | Problem::ZeroAreaFace { .. })
    }
    /// A stable machine-readable name for the kind of problem.
    pub fn kind(&self) -> &'static str {
        match self {
            Problem::Empty { .. } => "empty",
            Problem::NonFiniteCoordinate { .. } => "non_finite_coordinate",
            Problem::IndexOutOfRange { .. } => "index_out_of_range",
            Problem::RepeatedVertex { .. } => "repeated_vertex",
            Problem::DuplicateFace { .. } => "duplicate_face",
            Problem::NonManifoldEdge { .. } => "non_manifold_edge",
            Problem::NonManifoldVertex { .. } => "non_manifold_vertex",
            Problem::InconsistentOrientation { .. } => "inconsistent_orientation",
            Problem::NonOrientable { .. } => "non_orientable",
            Problem::UnreferencedVertices { .. } => "unreferenced_vertices",
            Problem::ZeroAreaFace { .. } => "zero_area_face",
        }
    }
}

/// Every problem found in one mesh, fatal ones first.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ValidationReport {
    /// The problems, in the order found.
    pub problems: Vec<Problem>,
}

impl ValidationReport {
    /// Whether any problem is fatal.
    pub fn has_fatal(&self) -> bool {
        self.problems.iter().any(Problem::is_fatal)
    }
    /// The fatal problems.
    pub fn fatal(&self) -> impl Iterator<Item = &Problem> {
        self.problems.iter().filter(|p| p.is_fatal())
    }
    /// The non-fatal problems.
    pub fn warnings(&self) -> impl Iterator<Item = &Problem> {
        self.problems.iter().filter(|p| !p.is_fatal())
    }
}

impl fmt::Display for ValidationReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let fatal = self.fatal().count();
        write!(f, "{fatal} fatal problem(s)")?;
        let shown = 12;
        for p in self.fatal().take(shown) {
            write!(f, "\n  - {p}")?;
        }
        if fatal > shown {
            write!(f, "\n  - … and {} more", fatal - shown)?;
        }
        Ok(())
    }
}

/// A mesh that could not be built; carries every problem found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("not a manifold triangle mesh: {report}")]
pub struct MeshError {
    /// Every problem found, fatal and non-fatal.
    pub report: ValidationReport,
}

impl MeshError {
    /// The first fatal problem.
    pub fn first(&self) -> Option<&Problem> {
        self.report.fatal().next()
    }
}
