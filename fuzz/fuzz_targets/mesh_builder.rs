#![no_main]
//! `SurfaceMesh::new` on arbitrary soups: positions mixing small grid values with arbitrary
//! bit patterns (NaN, ±∞, subnormals, 1e308), indices mostly in range but sometimes any u32.
//! Built meshes go through the geometry and topology functions; every soup goes through the
//! explicit repairs.

use libfuzzer_sys::arbitrary::{Result, Unstructured};
use metrosy_mesh::SurfaceMesh;
use metrosy_mesh::nalgebra::Point3;
use metrosy_mesh::repair::Soup;

fn coordinate(u: &mut Unstructured<'_>) -> Result<f64> {
    let tag: u8 = u.arbitrary()?;
    Ok(match tag {
        0..=239 => f64::from(tag % 8) - 3.0,
        240..=247 => f64::from(tag - 240) * 1e-9,
        _ => f64::from_bits(u.arbitrary()?),
    })
}

fn index(u: &mut Unstructured<'_>, n: u32) -> Result<u32> {
    let tag: u8 = u.arbitrary()?;
    Ok(match tag {
        0..=249 => u32::from(tag) % n.max(1),
        250..=252 => n + u32::from(tag - 250),
        _ => u.arbitrary()?,
    })
}

fn soup(u: &mut Unstructured<'_>) -> Result<(Soup, f64)> {
    let nv = u.int_in_range(0..=48u32)?;
    let nf = u.int_in_range(0..=96usize)?;
    let tolerance = match u.arbitrary::<u8>()? {
        0..=127 => 0.0,
        t @ 128..=250 => f64::from(t - 127) * 1e-3,
        _ => f64::from_bits(u.arbitrary()?),
    };
    let mut positions = Vec::with_capacity(nv as usize);
    for _ in 0..nv {
        positions.push(Point3::new(coordinate(u)?, coordinate(u)?, coordinate(u)?));
    }
    let mut triangles = Vec::with_capacity(nf);
    for _ in 0..nf {
        triangles.push([index(u, nv)?, index(u, nv)?, index(u, nv)?]);
    }
    Ok((Soup { positions, triangles }, tolerance))
}

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let mut u = Unstructured::new(data);
    let Ok((soup, tolerance)) = soup(&mut u) else { return };
    let report = metrosy_mesh::validate(&soup.positions, &soup.triangles);
    match SurfaceMesh::new(soup.positions.clone(), soup.triangles.clone()) {
        Ok(mesh) => {
            assert!(!report.has_fatal(), "built although validation found {report}");
            // Debug strings: NaN positions in the reports are never `==`.
            assert_eq!(format!("{:?}", mesh.warnings()), format!("{:?}", report.problems));
            metrosy_fuzz::geometry(&mesh);
        }
        Err(e) => {
            assert_eq!(format!("{:?}", e.report), format!("{report:?}"), "building and validating agree");
            assert!(e.first().is_some());
            let _ = e.to_string();
        }
    }
    metrosy_fuzz::repairs(&soup, tolerance);
});
