//! What to draw: a mesh, polylines on it and markers at points.

use metrosy_mesh::SurfaceMesh;
use nalgebra::Point3;

/// An sRGB colour with straight alpha.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rgba(pub [u8; 4]);

impl Rgba {
    /// An opaque colour.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Self([r, g, b, 255])
    }
    /// The same colour with alpha `a`.
    pub const fn with_alpha(self, a: u8) -> Self {
        Self([self.0[0], self.0[1], self.0[2], a])
    }
    /// `#rrggbb` for SVG.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0[0], self.0[1], self.0[2])
    }
}

/// A polyline in space (a streamline, a loop), drawn with depth test against the surface.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyline {
    /// Its points.
    pub points: Vec<Point3<f64>>,
    /// Colour.
    pub color: Rgba,
    /// Width in output pixels.
    pub width: f32,
    /// Whether the last point connects back to the first.
    pub closed: bool,
}

/// A disc at a point (a singularity), drawn on top of the surface where its centre is visible.
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    /// Centre.
    pub position: Point3<f64>,
    /// Fill colour.
    pub color: Rgba,
    /// Radius in output pixels.
    pub radius: f32,
}

/// A mesh with polylines and markers.
#[derive(Clone, Debug)]
pub struct Scene<'a> {
    /// The surface, shaded.
    pub mesh: &'a SurfaceMesh,
    /// Lines drawn over the surface.
    pub polylines: Vec<Polyline>,
    /// Discs drawn over everything.
    pub markers: Vec<Marker>,
}

impl<'a> Scene<'a> {
    /// Just the surface.
    pub fn new(mesh: &'a SurfaceMesh) -> Self {
        Self { mesh, polylines: Vec::new(), markers: Vec::new() }
    }
    /// Adds a polyline.
    pub fn with_polyline(mut self, line: Polyline) -> Self {
        self.polylines.push(line);
        self
    }
    /// Adds a marker.
    pub fn with_marker(mut self, marker: Marker) -> Self {
        self.markers.push(marker);
        self
    }
}
