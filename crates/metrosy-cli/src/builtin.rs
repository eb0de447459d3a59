//! The meshes the command line knows by name (`builtin:NAME`).

use metrosy::mesh::{SurfaceMesh, shapes};

/// Names accepted after `builtin:`.
pub(crate) const NAMES: &[&str] = &["genus2", "genus3", "genus4", "genus5", "torus", "sphere", "square", "annulus"];

/// The built-in mesh called `name`, if there is one.
pub(crate) fn mesh(name: &str) -> Option<SurfaceMesh> {
    Some(match name {
        "torus" => shapes::torus(3.0, 1.0, 48, 24),
        "sphere" => shapes::icosphere(3),
        "square" => shapes::grid(24),
        "annulus" => shapes::annulus(1.0, 2.0, 64, 12),
        g if g.starts_with("genus") => {
            let genus: usize = g["genus".len()..].parse().ok().filter(|g| (1..=5).contains(g))?;
            shapes::genus_surface(genus, 3)
        }
        _ => return None,
    })
}
