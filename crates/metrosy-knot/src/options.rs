//! How a knot is drawn: ribbon width, over/under offset, style, sampling. Lengths are in units
//! of the local edge length ([`Sizing::Local`], the default) or of the mesh's mean edge length
//! ([`Sizing::Uniform`]), so that one set of options suits any mesh size; local units also suit
//! a mesh whose elements vary in size, as a conformal remesh's do.

/// The unit of [`KnotOptions::width`] and [`KnotOptions::offset`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Sizing {
    /// The local edge length ([`crate::local_unit`]): at each station the spacing of the strands
    /// through it, in the units of a regular polygon's side (at a crossing the mean of its two
    /// faces'), never more than 2.5 times the radius the surface bends to there
    /// ([`crate::units::bending_radius`]), blended smoothly along each segment. On a mesh of
    /// equal regular polygons (a square grid, a subdivided cube) it is the uniform unit.
    Local,
    /// The mesh's mean edge length, the same everywhere.
    Uniform,
}

/// The cross-section swept along each strand.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Style {
    /// A flat band lying in the surface's tangent plane, given a small thickness so that it is
    /// a closed solid.
    Ribbon,
    /// A round tube.
    Tube,
}

/// Options of [`crate::Knot::build`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct KnotOptions {
    /// Ribbon width, or tube diameter, in units of [`Self::sizing`].
    pub width: f64,
    /// Height of a strand above (over) or below (under) the surface at a crossing, in units of
    /// [`Self::sizing`]; at least half the width, so that the two strands at a crossing do not
    /// touch.
    pub offset: f64,
    /// The unit of width and offset: local (default) or the mean edge length.
    pub sizing: Sizing,
    /// Ribbon or tube.
    pub style: Style,
    /// Centre-line samples per corner segment (≥ 2).
    pub samples: usize,
    /// Points around the cross-section of a tube (≥ 3; a ribbon has 4).
    pub sides: usize,
    /// Ribbon thickness as a fraction of its width.
    pub ribbon_thickness: f64,
    /// How far from the edge, as a fraction of the edge's length, a strand turns at a wall.
    pub wall_inset: f64,
}

impl Default for KnotOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Why options cannot be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OptionsError {
    /// A value outside its range.
    #[error("{what} = {value} is out of range ({range})")]
    OutOfRange {
        /// The option.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range.
        range: &'static str,
    },
    /// The offset is too small for the width: strands would touch at crossings.
    #[error("offset {offset} is below half the width {width}: the strands would touch at crossings")]
    OffsetTooSmall {
        /// The offset.
        offset: f64,
        /// The width.
        width: f64,
    },
}

impl KnotOptions {
    /// Width 0.16, offset 0.1 in local edge lengths, tubes, 12 samples per segment, 10 sides,
    /// ribbons 0.25 thick, walls turned at 0.25 of the edge.
    pub const DEFAULT: Self = Self {
        width: 0.16,
        offset: 0.1,
        sizing: Sizing::Local,
        style: Style::Tube,
        samples: 12,
        sides: 10,
        ribbon_thickness: 0.25,
        wall_inset: 0.25,
    };
    /// With this width.
    pub fn with_width(mut self, width: f64) -> Self {
        self.width = width;
        self
    }
    /// With this over/under offset.
    pub fn with_offset(mut self, offset: f64) -> Self {
        self.offset = offset;
        self
    }
    /// With this unit of width and offset.
    pub fn with_sizing(mut self, sizing: Sizing) -> Self {
        self.sizing = sizing;
        self
    }
    /// With this style.
    pub fn with_style(mut self, style: Style) -> Self {
        self.style = style;
        self
    }
    /// With this many samples per segment.
    pub fn with_samples(mut self, samples: usize) -> Self {
        self.samples = samples;
        self
    }
    /// With this many sides per tube.
    pub fn with_sides(mut self, sides: usize) -> Self {
        self.sides = sides;
        self
    }
    /// With this ribbon thickness.
    pub fn with_ribbon_thickness(mut self, t: f64) -> Self {
        self.ribbon_thickness = t;
        self
    }
    /// With this wall inset.
    pub fn with_wall_inset(mut self, inset: f64) -> Self {
        self.wall_inset = inset;
        self
    }

    /// Checks every value.
    pub fn check(&self) -> Result<(), OptionsError> {
        let range = |what, value: f64, ok: bool, range| {
            if ok { Ok(()) } else { Err(OptionsError::OutOfRange { what, value, range }) }
        };
        range("width", self.width, self.width > 0.0 && self.width < 1.0, "0 < width < 1")?;
        range("offset", self.offset, self.offset.is_finite() && self.offset < 1.0, "offset < 1")?;
        range("samples", self.samples as f64, (2..=1000).contains(&self.samples), "2 … 1000")?;
        range("sides", self.sides as f64, (3..=64).contains(&self.sides), "3 … 64")?;
        let t = self.ribbon_thickness;
        range("ribbon thickness", t, t > 0.0 && t <= 1.0, "0 < thickness ≤ 1")?;
        let w = self.wall_inset;
        range("wall inset", w, w > 0.0 && w < 0.5, "0 < inset < 0.5")?;
        if self.offset < self.width / 2.0 {
            return Err(OptionsError::OffsetTooSmall { offset: self.offset, width: self.width });
        }
        Ok(())
    }
}
