//! [`Stroke`]: one pen stroke on the picture.

/// What a stroke draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum StrokeKind {
    /// A hatch of family 0 (single hatching) or 1 (cross-hatching).
    Hatch {
        /// The family.
        family: u8,
    },
    /// A smooth silhouette (zero set of n·v).
    Silhouette,
    /// A boundary edge chain.
    Boundary,
    /// A crease (dihedral angle above the threshold).
    Crease,
}

/// One stroke: a polyline on the picture in output pixels (y down), with its width at every
/// point (tapered at the ends of hatches).
#[derive(Clone, Debug, PartialEq)]
pub struct Stroke {
    /// What it draws.
    pub kind: StrokeKind,
    /// Points `[x, y]` in pixels.
    pub points: Vec<[f64; 2]>,
    /// Depth of every point (larger is farther), as the depth buffer measures it.
    pub depths: Vec<f64>,
    /// Width in pixels at every point.
    pub widths: Vec<f64>,
    /// For hatches, the target distance to the neighbouring strokes of the family at every
    /// point (pixels, from the tone there); empty for outlines.
    pub spacing: Vec<f64>,
}

impl Stroke {
    /// Length on the picture, in pixels.
    pub fn length(&self) -> f64 {
        self.points.windows(2).map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt()).sum()
    }
    /// The width the stroke has in most of its length (its largest).
    pub fn nominal_width(&self) -> f64 {
        self.widths.iter().copied().fold(0.0, f64::max)
    }
}
