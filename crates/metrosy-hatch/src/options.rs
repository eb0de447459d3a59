//! [`HatchOptions`]: the picture, the light, the strokes' spacing and width, the outlines.

use metrosy_render::RenderOptions;

/// How to hatch. Lengths on the picture are in output pixels; lengths in space are fractions
/// of the mesh's bounding box diagonal.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct HatchOptions {
    /// Size and views of the picture (as [`metrosy_render::render`] frames them).
    pub render: RenderOptions,
    /// Direction towards the light in each view's own axes: x right, y up, z towards the
    /// viewer (so every view is lit alike).
    pub light: [f64; 3],
    /// Stroke width in pixels at the tone where cross-hatching starts (thinner in lighter tones).
    pub stroke_width: f64,
    /// Distance in pixels between neighbouring strokes at the tone where cross-hatching starts
    /// (wider in lighter tones, so that ink coverage follows tone).
    pub stroke_spacing: f64,
    /// Tones (darkness, 0 white … 1 black) below this get no strokes.
    pub highlight: f64,
    /// Tones above this get the second family of strokes (cross-hatching).
    pub dark: f64,
    /// Longest stroke, in pixels.
    pub max_length: f64,
    /// Shortest stroke kept, in pixels.
    pub min_length: f64,
    /// Length in pixels over which a stroke's width tapers at both ends.
    pub taper: f64,
    /// A stroke stops when it comes closer than `stop_ratio × spacing` to another of its family
    /// (Jobard–Lefer's d_test / d_sep).
    pub stop_ratio: f64,
    /// Strokes stay this far (fraction of the diagonal) from the field's singularities.
    pub singularity_distance: f64,
    /// Depth test tolerance, a fraction of the diagonal.
    pub depth_tolerance: f64,
    /// Strokes stop where the surface turns more than this far from the viewer: `|n·v|` below it.
    pub min_facing: f64,
    /// Draw smooth silhouettes and boundary edges.
    pub outlines: bool,
    /// Also draw creases whose dihedral angle (between the face normals, radians) exceeds this.
    pub crease_angle: Option<f64>,
}

impl HatchOptions {
    /// The defaults: an 1600×800 picture, light from the upper left in front, 1.2 px strokes
    /// 6 px apart at the cross-hatching tone, outlines on, no creases.
    pub const DEFAULT: Self = Self {
        render: RenderOptions::DEFAULT,
        light: [-0.6, 0.7, 0.6],
        stroke_width: 1.2,
        stroke_spacing: 6.0,
        highlight: 0.15,
        dark: 0.5,
        max_length: 160.0,
        min_length: 4.0,
        taper: 6.0,
        stop_ratio: 0.7,
        singularity_distance: 0.015,
        depth_tolerance: 0.004,
        min_facing: 0.08,
        outlines: true,
        crease_angle: None,
    };
    /// With these picture options.
    pub fn with_render(mut self, render: RenderOptions) -> Self {
        self.render = render;
        self
    }
    /// With the light from this direction (view axes: x right, y up, z towards the viewer).
    pub fn with_light(mut self, light: [f64; 3]) -> Self {
        self.light = light;
        self
    }
    /// With this stroke width (pixels).
    pub fn with_stroke_width(mut self, width: f64) -> Self {
        self.stroke_width = width;
        self
    }
    /// With this stroke spacing (pixels).
    pub fn with_stroke_spacing(mut self, spacing: f64) -> Self {
        self.stroke_spacing = spacing;
        self
    }
    /// With this highlight threshold.
    pub fn with_highlight(mut self, tone: f64) -> Self {
        self.highlight = tone;
        self
    }
    /// With this cross-hatching threshold.
    pub fn with_dark(mut self, tone: f64) -> Self {
        self.dark = tone;
        self
    }
    /// With this longest stroke (pixels).
    pub fn with_max_length(mut self, length: f64) -> Self {
        self.max_length = length;
        self
    }
    /// With this shortest stroke (pixels).
    pub fn with_min_length(mut self, length: f64) -> Self {
        self.min_length = length;
        self
    }
    /// With this taper length (pixels).
    pub fn with_taper(mut self, length: f64) -> Self {
        self.taper = length;
        self
    }
    /// With this stop ratio.
    pub fn with_stop_ratio(mut self, ratio: f64) -> Self {
        self.stop_ratio = ratio;
        self
    }
    /// With this distance from the singularities (fraction of the diagonal).
    pub fn with_singularity_distance(mut self, distance: f64) -> Self {
        self.singularity_distance = distance;
        self
    }
    /// With this depth tolerance (fraction of the diagonal).
    pub fn with_depth_tolerance(mut self, tolerance: f64) -> Self {
        self.depth_tolerance = tolerance;
        self
    }
    /// With this smallest `|n·v|` where strokes go on.
    pub fn with_min_facing(mut self, facing: f64) -> Self {
        self.min_facing = facing;
        self
    }
    /// With or without outlines.
    pub fn with_outlines(mut self, outlines: bool) -> Self {
        self.outlines = outlines;
        self
    }
    /// With creases above this dihedral angle (radians), or none.
    pub fn with_crease_angle(mut self, angle: Option<f64>) -> Self {
        self.crease_angle = angle;
        self
    }

    /// The first option that is out of range, as `(name, value)`.
    pub(crate) fn invalid(&self) -> Option<(&'static str, f64)> {
        let positive = [
            ("stroke_width", self.stroke_width),
            ("stroke_spacing", self.stroke_spacing),
            ("max_length", self.max_length),
            ("taper", self.taper),
            ("depth_tolerance", self.depth_tolerance),
        ];
        if let Some(&bad) = positive.iter().find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
            return Some(bad);
        }
        let unit = [
            ("highlight", self.highlight),
            ("dark", self.dark),
            ("stop_ratio", self.stop_ratio),
            ("min_facing", self.min_facing),
        ];
        if let Some(&bad) = unit.iter().find(|(_, v)| !(v.is_finite() && (0.0..1.0).contains(v))) {
            return Some(bad);
        }
        if self.dark <= self.highlight {
            return Some(("dark", self.dark));
        }
        for (name, v) in [("min_length", self.min_length), ("singularity_distance", self.singularity_distance)] {
            if !(v.is_finite() && v >= 0.0) {
                return Some((name, v));
            }
        }
        if let Some(a) = self.crease_angle.filter(|a| !(a.is_finite() && *a > 0.0)) {
            return Some(("crease_angle", a));
        }
        let [x, y, z] = self.light;
        let norm = (x * x + y * y + z * z).sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return Some(("light", norm));
        }
        if self.stroke_width >= self.stroke_spacing {
            return Some(("stroke_width", self.stroke_width));
        }
        None
    }
}

impl Default for HatchOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}
