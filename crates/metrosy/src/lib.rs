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

pub use metrosy_holonomy as holonomy;
pub use metrosy_mesh as mesh;
pub use metrosy_metric as metric;
pub use metrosy_rosy as rosy;

pub use metrosy_rosy::{
    Design, DesignError, DesignOptions, DesignRefinement, DesignStatus, MetricSource, RosyField, RosySpec,
    TopologyReport, design, design_with,
};
