//! Reading and writing triangle meshes: OBJ, OFF and PLY in, OBJ, OFF and PLY out.
//!
//! Readers return the file's triangle soup as a [`MeshSource`], in the file's numbering
//! (unreferenced vertices kept; face `i` is the `i`-th triangle of the file, polygons
//! fan-triangulated in place). Nothing is repaired: [`load`] builds the mesh and fails with
//! every problem found; see [`crate::repair`] to fix a soup first.
//!
//! ```
//! use metrosy_mesh::io;
//!
//! let text = b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
//! let source = io::obj::parse(text).unwrap();
//! assert_eq!((source.triangles.len(), source.polygons_triangulated), (2, 1));
//! let mesh = source.build().unwrap();
//! assert_eq!(mesh.num_boundary_loops(), 1);
//!
//! let mut out = Vec::new();
//! io::write_off(&mut out, mesh.positions().as_slice(), &mesh.triangles()).unwrap();
//! assert_eq!(io::off::parse(&out).unwrap().triangles, mesh.triangles());
//! ```

mod error;
mod fan;
pub mod obj;
pub mod off;
pub mod ply;
pub mod polygons;
mod text;
mod write;

pub use error::{IoError, ParseError, ParseErrorKind};
pub use ply::PlyEncoding;
pub use polygons::{PolygonSoup, parse_polygons, read_polygons};
pub use write::{save, write_obj, write_off, write_ply};

use crate::mesh::SurfaceMesh;
use crate::problem::{MeshError, ValidationReport};
use nalgebra::Point3;
use std::path::Path;

/// A file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Format {
    /// Wavefront OBJ.
    Obj,
    /// ASCII Object File Format.
    Off,
    /// PLY, ascii.
    PlyAscii,
    /// PLY, binary little-endian.
    PlyBinaryLittleEndian,
    /// PLY, binary big-endian.
    PlyBinaryBigEndian,
}

impl Format {
    /// The format a path's extension names (`obj`, `off`, `ply`, any case); PLY files are
    /// sniffed for their encoding when read, so this returns [`Format::PlyAscii`] for them.
    pub fn from_path(path: &Path) -> Result<Self, IoError> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("obj") => Ok(Format::Obj),
            Some("off") => Ok(Format::Off),
            Some("ply") => Ok(Format::PlyAscii),
            _ => Err(IoError::UnknownFormat {
                path: path.to_path_buf(),
                extension: path.extension().map(|e| e.to_string_lossy().into_owned()),
            }),
        }
    }
}

/// A triangle soup as read from a file, before validation.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshSource {
    /// Vertex positions, in file order.
    pub positions: Vec<Point3<f64>>,
    /// Triangles, in file order (each polygon replaced in place by its fan).
    pub triangles: Vec<[u32; 3]>,
    /// Number of polygons with more than three corners that were fan-triangulated.
    pub polygons_triangulated: usize,
    /// The format read.
    pub format: Format,
}

impl MeshSource {
    /// Validates the soup without building it.
    pub fn validate(&self) -> ValidationReport {
        crate::validate(&self.positions, &self.triangles)
    }
    /// Builds the mesh; fails with every problem found.
    pub fn build(self) -> Result<SurfaceMesh, MeshError> {
        SurfaceMesh::new(self.positions, self.triangles)
    }
}

/// Parses bytes in a given format.
pub fn parse(bytes: &[u8], format: Format) -> Result<MeshSource, ParseError> {
    match format {
        Format::Obj => obj::parse(bytes),
        Format::Off => off::parse(bytes),
        Format::PlyAscii | Format::PlyBinaryLittleEndian | Format::PlyBinaryBigEndian => ply::parse(bytes),
    }
}

/// Reads a mesh file (format by extension) into a soup.
pub fn read_source(path: impl AsRef<Path>) -> Result<MeshSource, IoError> {
    let path = path.as_ref();
    let format = Format::from_path(path)?;
    let bytes = std::fs::read(path).map_err(|source| IoError::Io { path: path.to_path_buf(), source })?;
    parse(&bytes, format).map_err(|error| IoError::Parse { path: path.to_path_buf(), error })
}

/// Reads and builds a mesh (format by extension); fails with the file's path and every problem.
pub fn load(path: impl AsRef<Path>) -> Result<SurfaceMesh, IoError> {
    let path = path.as_ref();
    read_source(path)?.build().map_err(|source| IoError::Mesh { path: path.to_path_buf(), source })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    fn temp(name: &str) -> std::path::PathBuf {
        std::env::temp_dir().join(format!("metrosy-io-{}-{name}", std::process::id()))
    }

    #[test]
    fn round_trips_through_files() {
        let mesh = shapes::torus(3.0, 1.0, 9, 7);
        let (p, t) = (mesh.positions().as_slice(), mesh.triangles());
        for ext in ["obj", "off", "ply", "OBJ"] {
            let path = temp(&format!("torus.{ext}"));
            save(&path, p, &t).unwrap();
            let back = read_source(&path).unwrap();
            assert_eq!((back.positions.as_slice(), &back.triangles), (p, &t), "{ext}");
            let built = load(&path).unwrap();
            assert_eq!(built.genus(), 1);
            std::fs::remove_file(&path).unwrap();
        }
    }

    #[test]
    fn errors_carry_the_path() {
        let path = temp("bad.off");
        std::fs::write(&path, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 x\n3 0 1 2\n").unwrap();
        let e = read_source(&path).unwrap_err();
        assert_eq!(e.parse_error().and_then(|p| p.line), Some(5));
        assert!(e.to_string().contains("bad.off") && e.to_string().contains("line 5"), "{e}");
        std::fs::write(&path, "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n").unwrap();
        let e = load(&path).unwrap_err();
        assert!(e.mesh_error().is_some() && e.to_string().contains("bad.off"), "{e}");
        std::fs::remove_file(&path).unwrap();
        let stl = read_source(temp("x.stl")).unwrap_err();
        assert!(matches!(stl, IoError::UnknownFormat { .. }));
        assert!(stl.to_string().contains("unknown mesh format .stl (expected .obj, .off or .ply)"), "{stl}");
        assert!(matches!(read_source(temp("missing.obj")), Err(IoError::Io { .. })));
    }

    fn samples() -> Vec<(Format, Vec<u8>)> {
        let mesh = shapes::icosphere(0);
        let (p, t) = (mesh.positions().as_slice(), mesh.triangles());
        let mut out = Vec::new();
        let mut b = Vec::new();
        write_obj(&mut b, p, &t).unwrap();
        out.push((Format::Obj, b));
        let mut b = Vec::new();
        write_off(&mut b, p, &t).unwrap();
        out.push((Format::Off, b));
        for enc in [PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian, PlyEncoding::BinaryBigEndian] {
            let mut b = Vec::new();
            write_ply(&mut b, p, &t, enc).unwrap();
            out.push((Format::PlyAscii, b));
        }
        out
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

        /// Readers never panic, and what they accept only refers to vertices that exist.
        #[test]
        fn readers_never_panic(
            which in 0usize..5,
            cut in proptest::prelude::any::<proptest::sample::Index>(),
            edits in proptest::collection::vec((proptest::prelude::any::<proptest::sample::Index>(), proptest::prelude::any::<u8>()), 0..6),
            noise in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..200),
        ) {
            let (format, mut bytes) = samples().swap_remove(which);
            for (at, byte) in edits {
                let i = at.index(bytes.len());
                bytes[i] = byte;
            }
            bytes.truncate(cut.index(bytes.len() + 1));
            for data in [&bytes[..], &noise[..]] {
                if let Ok(source) = parse(data, format) {
                    let n = source.positions.len();
                    proptest::prop_assert!(source.triangles.iter().flatten().all(|&i| (i as usize) < n));
                }
            }
        }
    }
}
