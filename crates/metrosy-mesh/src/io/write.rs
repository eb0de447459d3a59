//! Writers: OBJ, OFF and PLY, with coordinates printed so that they read back exactly.

use super::Format;
use super::error::IoError;
use super::ply::PlyEncoding;
use nalgebra::Point3;
use std::io::{self, Write};
use std::path::Path;

/// Writes `v` and `f` records (1-based indices).
pub fn write_obj<W: Write>(mut w: W, positions: &[Point3<f64>], triangles: &[[u32; 3]]) -> io::Result<()> {
    writeln!(w, "# metrosy: {} vertices, {} triangles", positions.len(), triangles.len())?;
    for p in positions {
        writeln!(w, "v {:?} {:?} {:?}", p.x, p.y, p.z)?;
    }
    for t in triangles {
        writeln!(w, "f {} {} {}", u64::from(t[0]) + 1, u64::from(t[1]) + 1, u64::from(t[2]) + 1)?;
    }
    w.flush()
}

/// Writes an ASCII OFF file.
pub fn write_off<W: Write>(mut w: W, positions: &[Point3<f64>], triangles: &[[u32; 3]]) -> io::Result<()> {
    writeln!(w, "OFF\n{} {} 0", positions.len(), triangles.len())?;
    for p in positions {
        writeln!(w, "{:?} {:?} {:?}", p.x, p.y, p.z)?;
    }
    for t in triangles {
        writeln!(w, "3 {} {} {}", t[0], t[1], t[2])?;
    }
    w.flush()
}

/// Writes a PLY file with double coordinates and `uchar`/`uint` face lists.
pub fn write_ply<W: Write>(
    mut w: W,
    positions: &[Point3<f64>],
    triangles: &[[u32; 3]],
    encoding: PlyEncoding,
) -> io::Result<()> {
    let format = match encoding {
        PlyEncoding::Ascii => "ascii",
        PlyEncoding::BinaryLittleEndian => "binary_little_endian",
        PlyEncoding::BinaryBigEndian => "binary_big_endian",
    };
    write!(
        w,
        "ply\nformat {format} 1.0\ncomment metrosy\nelement vertex {}\nproperty double x\nproperty double y\n\
property double z\nelement face {}\nproperty list uchar uint vertex_indices\nend_header\n",
        positions.len(),
        triangles.len()
    )?;
    let big = encoding == PlyEncoding::BinaryBigEndian;
    let f = |x: f64| if big { x.to_be_bytes() } else { x.to_le_bytes() };
    let u = |x: u32| if big { x.to_be_bytes() } else { x.to_le_bytes() };
    for p in positions {
        match encoding {
            PlyEncoding::Ascii => writeln!(w, "{:?} {:?} {:?}", p.x, p.y, p.z)?,
            _ => {
                w.write_all(&f(p.x))?;
                w.write_all(&f(p.y))?;
                w.write_all(&f(p.z))?;
            }
        }
    }
    for t in triangles {
        match encoding {
            PlyEncoding::Ascii => writeln!(w, "3 {} {} {}", t[0], t[1], t[2])?,
            _ => {
                w.write_all(&[3])?;
                for &i in t {
                    w.write_all(&u(i))?;
                }
            }
        }
    }
    w.flush()
}

/// Writes a mesh file, the format by extension (`.ply` is written binary little-endian).
pub fn save(path: impl AsRef<Path>, positions: &[Point3<f64>], triangles: &[[u32; 3]]) -> Result<(), IoError> {
    let path = path.as_ref();
    let format = Format::from_path(path)?;
    let wrap = |source| IoError::Io { path: path.to_path_buf(), source };
    let file = io::BufWriter::new(std::fs::File::create(path).map_err(wrap)?);
    match format {
        Format::Obj => write_obj(file, positions, triangles),
        Format::Off => write_off(file, positions, triangles),
        _ => write_ply(file, positions, triangles, PlyEncoding::BinaryLittleEndian),
    }
    .map_err(wrap)
}
