//! metrosy designs N-RoSy direction fields on triangle meshes with exactly the topology you
//! ask for: singularities where you put them with the indices k/N you give, turning numbers you
//! prescribe along the loops of a homology basis, nothing else.
//!
//! ```
//! use metrosy::mesh::{VertexId, shapes};
//! use metrosy::{RosySpec, design};
//!
//! // A genus-2 surface (χ = −2) and a cross field (N = 4) with eight singularities of index −1/4.
//! let mesh = shapes::genus_surface(2, 3);
//! let spec = RosySpec::new(4, (0..8).map(|i| (VertexId(40 * i), -1)).collect());
//! let d = design(&mesh, &spec).unwrap();
//! assert!(d.is_exact());
//! let vectors = d.field.vectors(&mesh).unwrap(); // 4 unit tangent vectors per face
//! assert_eq!(vectors.len(), 4 * mesh.num_faces());
//! ```
//!
//! Files in, files out — the path a downstream crate takes (here on files it writes itself):
//!
//! ```
//! use metrosy::mesh::{io, shapes, VertexId};
//! use metrosy::rosy::io::{read_rawfield, read_sings, write_rawfield, write_sings, RawfieldOptions};
//! use metrosy::{DesignOptions, RosySpec, design_with};
//!
//! let dir = std::env::temp_dir().join(format!("metrosy-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir)?;
//! let torus = shapes::torus(3.0, 1.0, 24, 12);
//! io::save(dir.join("torus.obj"), torus.positions().as_slice(), &torus.triangles())?;
//! write_sings(dir.join("pair.sings"), 4, &[(VertexId(5), 1), (VertexId(150), -1)])?;
//!
//! let mesh = io::load(dir.join("torus.obj"))?;
//! let spec = RosySpec::from(read_sings(dir.join("pair.sings"), Some(&mesh))?);
//! // Refine only where the mesh cannot carry the spec: the field is exact vertex by vertex.
//! let d = design_with(&mesh, &spec, &DesignOptions::default().with_refine(true), |_| {})?;
//! assert!(d.is_exact());
//! let on = d.refinement.as_ref().map_or(&mesh, |r| r.mesh()); // the mesh the field lives on
//! write_rawfield(dir.join("pair.rawfield"), &d.field, on)?;
//! let back = read_rawfield(dir.join("pair.rawfield"), on, &RawfieldOptions::default())?;
//! assert_eq!(back.n(), 4);
//! std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! It follows *Metric-Driven RoSy Fields Design* (Lai, Jin, Xie, He, Palacios, Zhang, Hu, Gu,
//! 2008): the metric is deformed conformally into a flat cone metric whose cones are the
//! singularities ([`metric`]), a direction is transported in it ([`holonomy`]), a harmonic
//! 1-form cancels the holonomy of the handles, and the field is read back on the input surface
//! with its topology checked independently ([`rosy`]). The crates:
//!
//! | module | crate | what |
//! |---|---|---|
//! | [`mesh`] | `metrosy-mesh` | halfedge meshes, validation, IO, intrinsic geometry |
//! | [`metric`] | `metrosy-metric` | cone specs, linear scaling, exact vertex scaling, Ricci flow |
//! | [`holonomy`] | `metrosy-holonomy` | connections, dual loops, homology basis, (general) holonomy |
//! | [`rosy`] | `metrosy-rosy` | fields, compensation, topology report, the design pipeline |
//! | `hatch` (feature `hatch`) | `metrosy-hatch` | pen-and-ink hatching along a cross field (§5, Figs. 14–15) |
//! | `remesh` (feature `remesh`) | `metrosy-remesh` | seamless layouts, quantization, quad / triangle remeshing (Theorem 3.5), metric compensation, the intrinsic locator |
//! | `knot` (feature `knot`) | `metrosy-knot` | Celtic knots on polygon meshes (§5, Figs. 1, 12, 13, 16) |

// Unit-test builds see the dev-dependencies too, which the library does not use: lint the library alone.
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

#[cfg(feature = "hatch")]
pub use metrosy_hatch as hatch;
pub use metrosy_holonomy as holonomy;
#[cfg(feature = "knot")]
pub use metrosy_knot as knot;
pub use metrosy_mesh as mesh;
pub use metrosy_metric as metric;
/// Remeshing by metric compensation (feature `remesh`).
#[cfg(feature = "remesh")]
pub use metrosy_remesh as remesh;
pub use metrosy_rosy as rosy;

pub use metrosy_rosy::design::{DesignRefinement, DesignReport};
pub use metrosy_rosy::{
    Design, DesignError, DesignOptions, DesignStatus, MetricSource, RosyField, RosySpec, TopologyReport, design,
    design_with,
};
