//! A knot on a polygon mesh, from the walls to the swept strands: the pipeline of this crate.

use crate::chart::{ChartSource, FaceChart};
use crate::clearance::{Clearance, measure};
use crate::curve::{Layout, StrandCurve};
use crate::options::{KnotOptions, OptionsError, Sizing};
use crate::polygon::PolygonMesh;
use crate::strands::Strands;
use crate::sweep::{SweptMesh, sweep};
use crate::units::station_units;
use crate::walls::{WallError, WallRule, Walls};
use crate::weave::{Weave, WeaveCheck};
use metrosy_mesh::FaceId;

/// Why a knot cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KnotError {
    /// Bad options.
    #[error(transparent)]
    Options(#[from] OptionsError),
    /// Bad walls.
    #[error(transparent)]
    Walls(#[from] WallError),
    /// A face without a chart (zero area, or a zero-length edge).
    #[error("face {0:?} is degenerate: it has no chart")]
    DegenerateFace(FaceId),
}

/// A woven knot on a polygon mesh.
#[derive(Clone, Debug)]
pub struct Knot {
    /// Which edges are walls.
    pub walls: Walls,
    /// The strands (medial-graph cycles).
    pub strands: Strands,
    /// Over and under at every crossing.
    pub weave: Weave,
    /// The independent check of the weave.
    pub weave_check: WeaveCheck,
    /// Each strand's centre line.
    pub curves: Vec<StrandCurve>,
    /// The tubes or ribbons.
    pub swept: SweptMesh,
    /// Measured centre-line clearances.
    pub clearance: Clearance,
    /// The mesh's mean edge length: the unit of the options' lengths under [`Sizing::Uniform`].
    pub unit: f64,
    /// Per halfedge, the unit of the options' lengths at its edge's station in its face: under
    /// [`Sizing::Local`] the [`crate::units::local_unit`], at most 2.5 times the
    /// [`crate::units::bending_radius`], under [`Sizing::Uniform`] `unit`. A crossing uses the
    /// mean of its two halfedges'.
    pub halfedge_unit: Vec<f64>,
    /// +1, or −1 when the mesh is closed and its faces turn inwards (negative signed volume):
    /// the side of the face normals that over strands are raised to, so that over is always
    /// outside.
    pub up: f64,
    /// The options used.
    pub options: KnotOptions,
}

impl Knot {
    /// Builds the knot: walls, strands, weave, curves in `charts`, swept cross-sections.
    pub fn build(
        mesh: &PolygonMesh,
        walls: &WallRule,
        charts: &dyn ChartSource,
        options: &KnotOptions,
    ) -> Result<Self, KnotError> {
        options.check()?;
        let walls = Walls::new(mesh, walls)?;
        let charts: Vec<FaceChart> = mesh
            .faces()
            .map(|f| charts.chart(mesh, f).ok_or(KnotError::DegenerateFace(f)))
            .collect::<Result<_, _>>()?;
        let strands = Strands::trace(mesh, &walls);
        let weave = Weave::assign(&strands);
        let weave_check = weave.check(&strands);
        let unit = mesh.mean_edge_length();
        let halfedge_unit: Vec<f64> = match options.sizing {
            Sizing::Uniform => vec![unit; mesh.num_halfedges()],
            Sizing::Local => station_units(mesh, &charts),
        };
        let up = if mesh.signed_volume() < 0.0 && mesh.edges().all(|e| !mesh.is_boundary_edge(e)) { -1.0 } else { 1.0 };
        let layout = Layout {
            mesh,
            charts: &charts,
            walls: &walls,
            scale: &halfedge_unit,
            width: options.width,
            offset: options.offset,
            up,
            inset: options.wall_inset,
        };
        let curves = layout.curves(&strands, &weave);
        let swept = sweep(&curves, options.samples, options.style, options.sides, options.ribbon_thickness);
        let clearance = measure(&strands, &curves, options.samples);
        Ok(Self {
            walls,
            strands,
            weave,
            weave_check,
            curves,
            swept,
            clearance,
            unit,
            halfedge_unit,
            up,
            options: options.clone(),
        })
    }

    /// Number of strands.
    pub fn num_strands(&self) -> usize {
        self.strands.len()
    }

    /// The smallest and largest tube diameter (ribbon width) at a station, in model units.
    pub fn width_range(&self) -> (f64, f64) {
        self.curves
            .iter()
            .flat_map(|c| c.segments.iter().map(|s| s.from.width))
            .fold((f64::INFINITY, 0.0), |(lo, hi), w| (lo.min(w), hi.max(w)))
    }

    /// The largest tangent jump at a station over all strands (radians).
    pub fn max_tangent_jump(&self) -> f64 {
        self.curves.iter().map(StrandCurve::max_tangent_jump).fold(0.0, f64::max)
    }
}
