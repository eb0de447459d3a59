//! An 8-bit RGBA image and its PNG encoding.

use crate::RenderError;
use std::io::Write;
use std::path::Path;

/// An 8-bit sRGB image with alpha, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height × 4` bytes.
    pub rgba: Vec<u8>,
}

impl Image {
    /// The pixel at `(x, y)`.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = 4 * (y as usize * self.width as usize + x as usize);
        [self.rgba[i], self.rgba[i + 1], self.rgba[i + 2], self.rgba[i + 3]]
    }
    /// Encodes the image as PNG.
    pub fn write_png(&self, out: impl Write) -> Result<(), RenderError> {
        let mut enc = png::Encoder::new(out, self.width, self.height);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        // The fast level: on amphora's 1600×800 field picture (`metrosy design`, 2 loaded cores)
        // the file is 14% larger (983 kB against 866 kB) and the whole process 0.45 s shorter
        // (1.67 s against 2.12 s, medians of 3).
        enc.set_compression(png::Compression::Fast);
        let mut writer = enc.write_header().map_err(|e| RenderError::Encode(e.to_string()))?;
        writer.write_image_data(&self.rgba).map_err(|e| RenderError::Encode(e.to_string()))?;
        writer.finish().map_err(|e| RenderError::Encode(e.to_string()))
    }
    /// PNG bytes of the image.
    pub fn to_png(&self) -> Result<Vec<u8>, RenderError> {
        let mut bytes = Vec::new();
        self.write_png(&mut bytes)?;
        Ok(bytes)
    }
    /// Writes the image as a PNG file.
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<(), RenderError> {
        let path = path.as_ref();
        let bytes = self.to_png()?;
        std::fs::write(path, bytes)
            .map_err(|e| RenderError::Io { path: path.display().to_string(), message: e.to_string() })
    }
}
