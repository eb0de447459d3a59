//! [`PolyhedronError`]: why a polyhedron spec was refused or its tessellation could not be made.
//! Every variant names the face, vertex or edge and the value found.

use metrosy_metric::{MetricError, SpecError};
use metrosy_sparse::SolverError;

/// A failure of the polyhedron (mixed triangle–quad) pipeline.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PolyhedronError {
    /// The spec is not JSON of the form `{"faces": [[a, b, c, d], [a, d, e], …]}`.
    #[error("the polyhedron spec is not {{\"faces\": [[a, b, c, d], …]}} JSON: {0}")]
    Json(String),
    /// The spec has no faces.
    #[error("the polyhedron has no faces")]
    Empty,
    /// A face with neither 3 nor 4 corners.
    #[error("face {face} of the polyhedron has {sides} corners; only triangles (3) and quads (4) are supported")]
    Sides {
        /// The face (0-based, in the spec's order).
        face: usize,
        /// Its number of corners.
        sides: usize,
    },
    /// A corner beyond the mesh's vertices.
    #[error("face {face} of the polyhedron names vertex {vertex}, but the mesh has {vertices} vertices")]
    VertexOutOfRange {
        /// The face.
        face: usize,
        /// The vertex id given.
        vertex: u64,
        /// The mesh's vertex count.
        vertices: usize,
    },
    /// A corner that no mesh face uses.
    #[error("face {face} of the polyhedron names vertex {vertex}, which no face of the mesh uses")]
    UnreferencedVertex {
        /// The face.
        face: usize,
        /// The vertex.
        vertex: u32,
    },
    /// A face that visits a vertex twice.
    #[error("face {face} of the polyhedron visits vertex {vertex} twice")]
    RepeatedVertex {
        /// The face.
        face: usize,
        /// The vertex.
        vertex: u32,
    },
    /// A directed edge used by two faces (the faces are not consistently oriented, or the edge
    /// is in more than two faces).
    #[error(
        "the polyhedron's edge {from} → {to} is used in that direction by faces {first} and {second}: the faces are not consistently oriented, or the edge is in more than two faces"
    )]
    DirectedEdgeTwice {
        /// Tail of the edge.
        from: u32,
        /// Head of the edge.
        to: u32,
        /// The first face using it.
        first: usize,
        /// The second.
        second: usize,
    },
    /// An edge in only one face: the polyhedron is not closed.
    #[error(
        "the polyhedron's edge {from} → {to} of face {face} has no face on its other side (no face uses {to} → {from}): the polyhedron is not closed"
    )]
    OpenEdge {
        /// Tail.
        from: u32,
        /// Head.
        to: u32,
        /// The face using it.
        face: usize,
    },
    /// Most faces of P turn clockwise about the surface's outward normal.
    #[error(
        "{reversed} of the polyhedron's {faces} faces (face {first} first) turn clockwise about the mesh's outward normal: list every face's corners counter-clockwise"
    )]
    Clockwise {
        /// Faces that look clockwise.
        reversed: usize,
        /// All faces.
        faces: usize,
        /// The first of them.
        first: usize,
    },
    /// The faces at a vertex form more than one cycle (the polyhedron is pinched there).
    #[error(
        "the faces of the polyhedron at vertex {vertex} form {cycles} cycles, not one: the polyhedron is pinched there"
    )]
    Pinched {
        /// The vertex.
        vertex: u32,
        /// Cycles found.
        cycles: usize,
    },
    /// The polyhedron's Euler characteristic differs from the mesh's.
    #[error(
        "the polyhedron has χ = {polyhedron} (genus {genus_p}), the mesh χ = {mesh}: a polyhedron of the mesh's genus is needed"
    )]
    Genus {
        /// χ of the polyhedron.
        polyhedron: i64,
        /// Its genus (when orientable and closed).
        genus_p: i64,
        /// χ of the mesh.
        mesh: i64,
    },
    /// The mesh is not one closed surface.
    #[error("the mesh has {loops} boundary loops and {components} components: the polyhedron needs one closed surface")]
    Mesh {
        /// Boundary loops.
        loops: usize,
        /// Components.
        components: usize,
    },
    /// The cone curvatures do not sum to 2πχ (impossible for a valid polyhedron; kept as a check).
    #[error("Gauss–Bonnet fails: the cone curvatures sum to {sum}, 2πχ = {expected}")]
    GaussBonnet {
        /// Σ K̂.
        sum: f64,
        /// 2πχ.
        expected: f64,
    },
    /// The target size is not a positive finite number.
    #[error("the target {what} is {value}; it must be a positive finite number")]
    Size {
        /// `"edge length"` or `"face count"`.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// The cone spec made from the polyhedron's curvatures was refused.
    #[error("the cone spec from the polyhedron's curvatures was refused: {0}")]
    Spec(#[from] SpecError),
    /// The flat cone metric with the polyhedron's curvatures could not be solved.
    #[error("the flat cone metric with the polyhedron's curvatures could not be solved: {0}")]
    Metric(#[from] MetricError),
    /// No edge path joins the two cones of a polyhedron edge without touching earlier paths or
    /// other cones, even on the refined mesh.
    #[error(
        "no edge path joins cones {from} and {to} (polyhedron edge {edge}) without crossing the {earlier} paths made before it, after {refinements} refinements of the mesh"
    )]
    PathBlocked {
        /// The polyhedron edge (index in the report's edge list).
        edge: usize,
        /// One end.
        from: u32,
        /// The other end.
        to: u32,
        /// Paths made before it.
        earlier: usize,
        /// Refinements tried.
        refinements: usize,
    },
    /// The paths leave a cone in another cyclic order than the polyhedron's edges.
    #[error(
        "at cone {vertex} the paths leave in the cyclic order {found:?} of neighbour cones, the polyhedron's order is {expected:?}: the shortest paths do not embed the polyhedron (choose cones nearer the polyhedron's shape, or a finer mesh)"
    )]
    ConeOrder {
        /// The cone.
        vertex: u32,
        /// Neighbours in the mesh's counter-clockwise order of the paths.
        found: Vec<u32>,
        /// Neighbours in the polyhedron's counter-clockwise order.
        expected: Vec<u32>,
    },
    /// A region cut out by the paths is not the disk of one polyhedron face.
    #[error(
        "the region of polyhedron face {face} cut out by the paths is not a disk bounded by that face alone: {why}"
    )]
    Patch {
        /// The polyhedron face.
        face: usize,
        /// What was found.
        why: String,
    },
    /// Refining the mesh failed.
    #[error("refining the mesh failed: {0}")]
    Refine(String),
    /// The sparse solve of a patch map failed.
    #[error("the patch map of polyhedron face {face} could not be solved: {source}")]
    Solver {
        /// The polyhedron face.
        face: usize,
        /// The solver's error.
        source: SolverError,
    },
    /// A mesh triangle's image under a patch map is not positively oriented (the map is bijective
    /// in exact arithmetic; this is round-off on a degenerate patch).
    #[error(
        "the map of polyhedron face {face} folds mesh face {mesh_face} (orientation {orientation:e}): not bijective in floating point"
    )]
    Fold {
        /// The polyhedron face.
        face: usize,
        /// The mesh face (of the refined mesh).
        mesh_face: u32,
        /// `orient2d` of its image.
        orientation: f64,
    },
    /// A lattice point of a patch was found in no image triangle.
    #[error("lattice point ({i}, {j}) of polyhedron face {face} lies in no triangle of the patch map")]
    Locate {
        /// The polyhedron face.
        face: usize,
        /// First lattice coordinate.
        i: usize,
        /// Second lattice coordinate.
        j: usize,
    },
    /// An edge path of P could not be straightened into a geodesic of the flat cone metric.
    #[error(
        "polyhedron edge {edge} ({from} → {to}) could not be straightened into a geodesic of the flat metric at mesh vertex {vertex}: {why} (MixedOptions::with_straighten(false) keeps the edge paths)"
    )]
    Straighten {
        /// The polyhedron edge.
        edge: usize,
        /// One end.
        from: u32,
        /// The other end.
        to: u32,
        /// The mesh vertex (of the refined mesh) where it failed.
        vertex: u32,
        /// What went wrong.
        why: StraightenFailure,
    },
}

/// Why an edge of P could not be straightened ([`PolyhedronError::Straighten`]).
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StraightenFailure {
    /// The geodesic passes through a cone that is not its end (it would turn about it).
    #[error("the shortest path runs through a cone")]
    ThroughCone,
    /// The geodesic touches the path of another edge of P.
    #[error("the shortest path touches the path of polyhedron edge {other}")]
    TouchesEdge {
        /// The other edge.
        other: usize,
    },
    /// Rounds ran out with a vertex still bending.
    #[error("after {rounds} rounds the path still bends with an angle of {angle} rad on one side")]
    NotConverged {
        /// Rounds made.
        rounds: usize,
        /// The smallest side angle left.
        angle: f64,
    },
    /// The inserted crossings did not make consecutive path vertices neighbours (the triangle
    /// strip overlaps itself).
    #[error("the straightened path's next vertex {next} is not joined to it by an edge")]
    NotAnEdgePath {
        /// The next vertex.
        next: u32,
    },
    /// The straightened path visits a vertex twice.
    #[error("the straightened path visits it twice")]
    NotSimple,
    /// A triangle there has no valid flat shape, or a neighbour was missing.
    #[error("a triangle at it is degenerate in the flat metric")]
    Degenerate,
    /// The flat metric folds some input faces (it lives on an intrinsic triangulation only).
    #[error("the flat metric folds {faces} input faces, so the mesh's triangles do not carry it")]
    FoldedMetric {
        /// Folded faces.
        faces: usize,
    },
}
