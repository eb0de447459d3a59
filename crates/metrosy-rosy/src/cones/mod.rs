//! Automatic cones: where the singularities go when the user does not say (DESIGN §3.7).
//!
//! [`auto_cones`] places the singularities of an N-RoSy field by a [`ConeStrategy`]:
//! - [`ConeStrategy::SmoothestField`]: the globally smoothest N-RoSy field of the surface
//!   (Knöppel, Crane, Pinkall, Schröder 2013; one factorization, inverse iteration), its
//!   singularities read by principal matching;
//!
//! then pairs of opposite cones closer than [`ConeOptions::merge_rings`] rings are merged away,
//! nearest first, as many as keep the least-energy field with the remaining cones under the
//! smoothest field's own energy (a ± pair that near is mostly noise of the relaxed power field,
//! not shape; the energy says when it is not). The result is a spec for
//! [`design`](crate::design()): Poincaré–Hopf holds by construction (the indices of a field).
//!
//! ```
//! use metrosy_mesh::shapes;
//! use metrosy_rosy::cones::{ConeOptions, auto_cones};
//! use metrosy_rosy::design;
//!
//! let sphere = shapes::icosphere(3);
//! let cones = auto_cones(&sphere, &ConeOptions::for_order(4)).unwrap();
//! let total: i32 = cones.singularities.iter().map(|s| s.1).sum();
//! assert_eq!(total, 4 * 2); // Σ k = N χ
//! let d = design(&sphere, &cones.spec()).unwrap();
//! assert!(d.is_exact());
//! ```

mod distortion;
mod merge;
mod minimal;
mod rounding;
mod smoothest;

use crate::design::RosySpec;
use crate::energy::{EnergyError, dirichlet_energy, dirichlet_weights};
use crate::field::{FieldError, RosyField};
use crate::index::TopologyError;
use crate::metric_view::MetricView;
use crate::report::TopologyReport;
use metrosy_mesh::{GeometryError, SurfaceMesh, VertexId};
pub use rounding::RoundedScale;
use serde::Serialize;

/// How [`auto_cones`] chooses the cones.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum ConeStrategy {
    /// The singularities of the globally smoothest N-RoSy field (Knöppel et al. 2013).
    #[default]
    SmoothestField,
    /// Cones where the flat metric's scaling would otherwise be largest (Ben-Chen et al. 2008,
    /// greedy), until the log scale is at most [`ConeOptions::max_log_scale`]: few cones, small
    /// distortion of the flat cone metric — for remeshing. Their curvatures are then rounded to
    /// multiples of 2π/N in least squares of the rounded metric's log scale
    /// ([`AutoCones::rounding`]).
    LowDistortion,
    /// The fewest cones Poincaré–Hopf allows, `N|χ|` of index `sign(χ)/N` (none on a torus),
    /// each where the linear scaling with the cones before it is most extreme: the fewest
    /// irregular vertices of a remesh, placed for a small distortion (closed surfaces only).
    Minimal,
}

/// Options of [`auto_cones`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct ConeOptions {
    /// The symmetry order N.
    pub n: u32,
    /// The strategy.
    pub strategy: ConeStrategy,
    /// Opposite cones at most this many rings apart are merged away (0: none).
    pub merge_rings: usize,
    /// [`ConeStrategy::LowDistortion`]: add cones until the flat metric's `|log scale|` is at
    /// most this everywhere.
    pub max_log_scale: f64,
    /// [`ConeStrategy::LowDistortion`]: at most this many cones.
    pub max_cones: usize,
    /// [`ConeStrategy::LowDistortion`]: no cone within this distance (shortest edge paths, in
    /// the mesh's units) of another (0: none). For remeshing about one to two output edges:
    /// cones closer than an edge are what the quantization's rounding folds.
    pub min_separation: f64,
    /// [`ConeStrategy::LowDistortion`]: no cone of index above `max_k / N` (curvature above
    /// `2π·max_k/N`); the rounding puts the rest on other cones. For a quad remesh 2 (a cone of
    /// curvature 3π/2 would be a vertex of valence 1, which no manifold quad mesh has).
    pub max_k: i32,
    /// [`ConeStrategy::SmoothestField`]: the smoothest field aligned to the principal curvature
    /// directions on the most anisotropic faces (even N only); `None`: not aligned.
    pub alignment: Option<CurvatureAlignment>,
}

/// How [`ConeStrategy::SmoothestField`] aligns the smoothest field to curvature (Knöppel et al.
/// 2013's aligned fields: `(A − t λ₀ M) z = M q`, `q` the principal directions' N-th power).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[non_exhaustive]
pub struct CurvatureAlignment {
    /// The share of the faces, most anisotropic first, whose principal directions pull: (0, 1].
    pub fraction: f64,
    /// `t` in [0, 1): near 1 the smoothest field, smaller follows the curvature more.
    pub smoothness: f64,
}

impl CurvatureAlignment {
    /// The 10 % most anisotropic faces, smoothness 0.5.
    pub const DEFAULT: Self = Self { fraction: 0.1, smoothness: 0.5 };
    /// With this share of the faces.
    pub fn with_fraction(mut self, fraction: f64) -> Self {
        self.fraction = fraction;
        self
    }
    /// With this smoothness `t`.
    pub fn with_smoothness(mut self, t: f64) -> Self {
        self.smoothness = t;
        self
    }
}

impl Default for CurvatureAlignment {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl ConeOptions {
    /// N = 4, the smoothest field's cones, pairs within 3 rings merged.
    pub const DEFAULT: Self = Self {
        n: 4,
        strategy: ConeStrategy::SmoothestField,
        merge_rings: 3,
        max_log_scale: 1.0,
        max_cones: 400,
        min_separation: 0.0,
        max_k: i32::MAX,
        alignment: None,
    };

    /// The default options for order `n`.
    pub fn for_order(n: u32) -> Self {
        Self { n, ..Self::DEFAULT }
    }
    /// With this order N.
    pub fn with_order(mut self, n: u32) -> Self {
        self.n = n;
        self
    }
    /// With this strategy.
    pub fn with_strategy(mut self, strategy: ConeStrategy) -> Self {
        self.strategy = strategy;
        self
    }
    /// Merging opposite cones at most `rings` apart.
    pub fn with_merge_rings(mut self, rings: usize) -> Self {
        self.merge_rings = rings;
        self
    }
    /// With this distortion bound for [`ConeStrategy::LowDistortion`].
    pub fn with_max_log_scale(mut self, bound: f64) -> Self {
        self.max_log_scale = bound;
        self
    }
    /// With cones at least `distance` apart for [`ConeStrategy::LowDistortion`].
    pub fn with_min_separation(mut self, distance: f64) -> Self {
        self.min_separation = distance;
        self
    }
    /// With no cone of index above `max_k / N` for [`ConeStrategy::LowDistortion`].
    pub fn with_max_k(mut self, max_k: i32) -> Self {
        self.max_k = max_k;
        self
    }
    /// With the smoothest field aligned to curvature ([`ConeStrategy::SmoothestField`]).
    pub fn with_alignment(mut self, alignment: Option<CurvatureAlignment>) -> Self {
        self.alignment = alignment;
        self
    }
    /// With at most this many cones for [`ConeStrategy::LowDistortion`].
    pub fn with_max_cones(mut self, count: usize) -> Self {
        self.max_cones = count;
        self
    }
}

impl Default for ConeOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Why cones cannot be placed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ConeError {
    /// N = 0.
    #[error("symmetry order N = 0")]
    ZeroOrder,
    /// Gauss–Bonnet cannot be met with every cone at most `max_k`.
    #[error("{cones} cones at most k = {max_k} each cannot carry the surface's total curvature")]
    Capped {
        /// The cap.
        max_k: i32,
        /// How many cones there were.
        cones: usize,
    },
    /// The mesh has a degenerate triangle.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// The field could not be made.
    #[error(transparent)]
    Field(#[from] FieldError),
    /// Its singularities could not be read.
    #[error(transparent)]
    Topology(#[from] TopologyError),
    /// The smoothest field's system could not be factored.
    #[error("the connection Laplacian could not be factored")]
    Factorization,
    /// [`ConeStrategy::Minimal`] on a surface with boundary, whose total curvature χ does not fix.
    #[error("minimal cones need a closed surface; this one has {loops} boundary loops")]
    Boundary {
        /// Boundary loops of the mesh.
        loops: usize,
    },
    /// [`ConeStrategy::Minimal`] on a mesh of several components (each has its own χ).
    #[error("minimal cones need one connected surface; this mesh has {count} components")]
    Components {
        /// Connected components of the mesh.
        count: usize,
    },
    /// An option of [`ConeStrategy::LowDistortion`] is out of its range.
    #[error("the option {name} = {value} is not {range}")]
    Option {
        /// The option's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        range: &'static str,
    },
}

/// Cones chosen by [`auto_cones`], and why.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct AutoCones {
    /// The order N.
    pub n: u32,
    /// The cones `(vertex, k)`, index k/N, in vertex order.
    pub singularities: Vec<(VertexId, i32)>,
    /// The strategy that chose them.
    pub strategy: ConeStrategy,
    /// Opposite pairs merged away.
    pub merged_pairs: usize,
    /// The smoothest field they were read from (for [`ConeStrategy::SmoothestField`]).
    pub field: Option<RosyField>,
    /// That field's Dirichlet energy ([`crate::energy`]): merging stops before the least-energy
    /// field with the remaining cones would exceed it.
    pub smoothest_energy: f64,
    /// [`ConeStrategy::LowDistortion`]: the largest `|log scale|` of the flat metric with the
    /// chosen cones before rounding, anywhere (above the bound only inside the separation discs
    /// or when `max_cones` stopped the greedy; NaN for the other strategy).
    pub max_log_scale: f64,
    /// [`ConeStrategy::LowDistortion`] on one closed component: the log scale of the linear
    /// scaling with the rounded cones, by the nearest multiples and by least squares, and which
    /// was kept; `None` otherwise.
    pub rounding: Option<RoundedScale>,
    /// The curvature alignment of the smoothest field, if it was aligned.
    pub alignment: Option<CurvatureAlignment>,
}

impl AutoCones {
    /// The spec of a design with these cones.
    pub fn spec(&self) -> RosySpec {
        RosySpec::new(self.n, self.singularities.clone())
    }

    /// What a report says of these cones: the strategy, counts, and why.
    pub fn summary(&self) -> ConeSummary {
        let why = match self.strategy {
            ConeStrategy::LowDistortion => format!(
                "cones where the flat metric's scaling was largest (Ben-Chen et al. 2008, greedy) until its |log \
                 scale| was {:.3}, curvatures rounded to multiples of 2π/{} with Gauss–Bonnet kept{}, {} opposite \
                 pairs merged away",
                self.max_log_scale,
                self.n,
                self.rounding.map_or(String::new(), |r| if r.least_squares {
                    format!(
                        " and chosen in least squares of the rounded metric's log scale (its RMS {:.3}; {:.3} with \
                         the nearest multiples, above the bound)",
                        r.least_squares_rms, r.nearest_rms
                    )
                } else {
                    format!(" (the rounded metric's RMS log scale {:.3}, within the bound)", r.nearest_rms)
                }),
                self.merged_pairs
            ),
            ConeStrategy::Minimal => format!(
                "the fewest cones Poincaré–Hopf allows ({} of index ±1/{}), each where the linear scaling (Ben-Chen \
                 et al. 2008) with the cones before it was most extreme; the flat metric's |log scale| is then {:.3}",
                self.singularities.len(),
                self.n,
                self.max_log_scale
            ),
            ConeStrategy::SmoothestField => format!(
                "the singularities of the globally smoothest {}-RoSy field (Knöppel et al. 2013){}, {} opposite \
                 pairs merged away while the least-energy field with the rest stayed under that field's energy {:.4}",
                self.n,
                self.alignment.map_or(String::new(), |a| format!(
                    " aligned to the principal curvature directions on the {:.0} % most anisotropic faces \
                     (smoothness {})",
                    100.0 * a.fraction,
                    a.smoothness
                )),
                self.merged_pairs,
                self.smoothest_energy
            ),
        };
        ConeSummary {
            strategy: self.strategy,
            alignment: self.alignment,
            cones: self.singularities.len(),
            merged_pairs: self.merged_pairs,
            smoothest_energy: self.smoothest_energy,
            rounding: self.rounding,
            why,
        }
    }
}

/// [`AutoCones`] in a report (`"auto_cones"` of `report.json`).
#[derive(Clone, Debug, Serialize)]
pub struct ConeSummary {
    /// The strategy that chose the cones.
    pub strategy: ConeStrategy,
    /// The smoothest field's curvature alignment, if any.
    pub alignment: Option<CurvatureAlignment>,
    /// How many cones.
    pub cones: usize,
    /// Opposite pairs merged away.
    pub merged_pairs: usize,
    /// The smoothest field's Dirichlet energy.
    pub smoothest_energy: f64,
    /// The log scale of the low-distortion cones' rounded metric (see [`AutoCones::rounding`]).
    pub rounding: Option<RoundedScale>,
    /// Why these cones, in a sentence.
    pub why: String,
}

/// Share of the smoothest field's energy that the least-energy field with the merged cones may
/// reach: a margin under it for the jump bound and the rounded turning numbers of the design.
const MERGE_SHARE: f64 = 0.95;

/// Places the cones of an N-RoSy field on `mesh` by `options.strategy` (module docs).
pub fn auto_cones(mesh: &SurfaceMesh, options: &ConeOptions) -> Result<AutoCones, ConeError> {
    if options.n == 0 {
        return Err(ConeError::ZeroOrder);
    }
    let view = MetricView::of_embedding(mesh)?;
    if options.strategy == ConeStrategy::Minimal {
        let apart = options.min_separation;
        if !(apart.is_finite() && apart >= 0.0) {
            return Err(ConeError::Option { name: "min_separation", value: apart, range: "finite and ≥ 0" });
        }
        let (singularities, worst) = minimal::minimal(mesh, &view, options.n, apart)?;
        return Ok(AutoCones {
            n: options.n,
            singularities,
            strategy: options.strategy,
            merged_pairs: 0,
            smoothest_energy: f64::NAN,
            max_log_scale: worst,
            rounding: None,
            field: None,
            alignment: None,
        });
    }
    if options.strategy == ConeStrategy::LowDistortion {
        let bound = options.max_log_scale;
        if !(bound.is_finite() && bound > 0.0) {
            return Err(ConeError::Option { name: "max_log_scale", value: bound, range: "positive and finite" });
        }
        let apart = options.min_separation;
        if !(apart.is_finite() && apart >= 0.0) {
            return Err(ConeError::Option { name: "min_separation", value: apart, range: "finite and ≥ 0" });
        }
        let distortion::Placed { cones: found, worst, rounding } =
            distortion::low_distortion(mesh, &view, options, bound, apart)?;
        let pairs = merge::opposite_pairs(mesh, &found, options.merge_rings);
        let (singularities, merged_pairs) = merge::without_all(mesh, &found, &pairs);
        return Ok(AutoCones {
            n: options.n,
            singularities,
            strategy: options.strategy,
            merged_pairs,
            smoothest_energy: f64::NAN,
            max_log_scale: worst,
            rounding,
            field: None,
            alignment: None,
        });
    }
    if let Some(a) = &options.alignment {
        if options.n % 2 != 0 {
            let value = f64::from(options.n);
            return Err(ConeError::Option { name: "n (curvature alignment)", value, range: "even" });
        }
        if !(a.fraction > 0.0 && a.fraction <= 1.0) {
            return Err(ConeError::Option { name: "alignment.fraction", value: a.fraction, range: "in (0, 1]" });
        }
        if !(0.0..1.0).contains(&a.smoothness) {
            return Err(ConeError::Option { name: "alignment.smoothness", value: a.smoothness, range: "in [0, 1)" });
        }
    }
    let (field, _) = smoothest::smoothest_field(mesh, &view, options.n, options.alignment.as_ref())?;
    let report = TopologyReport::new(mesh, &field, &view)?;
    let read: Vec<(VertexId, i32)> = report.singularities.iter().map(|s| (s.vertex, s.k)).collect();
    let budget =
        dirichlet_energy(mesh, &field, view.connection(), &dirichlet_weights(mesh, view.lengths())?).map_err(|e| {
            match e {
                EnergyError::Matching(m) => ConeError::Topology(m.into()),
                _ => ConeError::Factorization,
            }
        })?;
    let pairs = merge::opposite_pairs(mesh, &read, options.merge_rings);
    let (singularities, merged_pairs) =
        merge::merge_within(mesh, &view, options.n, &read, &pairs, MERGE_SHARE * budget)?;
    Ok(AutoCones {
        n: options.n,
        singularities,
        strategy: options.strategy,
        merged_pairs,
        smoothest_energy: budget,
        max_log_scale: f64::NAN,
        rounding: None,
        field: Some(field),
        alignment: options.alignment,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use metrosy_mesh::shapes;

    /// Minimal cones are for one closed surface: a boundary or a second component is refused.
    #[test]
    fn minimal_cones_refuse_boundaries_and_several_components() {
        let minimal = ConeOptions::for_order(4).with_strategy(ConeStrategy::Minimal);
        let sphere = shapes::icosphere(2);
        assert_eq!(auto_cones(&sphere, &minimal).unwrap().singularities.len(), 8);
        let grid = shapes::grid(4);
        assert!(matches!(auto_cones(&grid, &minimal), Err(ConeError::Boundary { loops: 1 })));
        let nv = sphere.num_vertices() as u32;
        let shift = metrosy_mesh::nalgebra::Vector3::new(3.0, 0.0, 0.0);
        let positions: Vec<_> = sphere
            .positions()
            .iter()
            .map(|(_, p)| *p)
            .chain(sphere.positions().iter().map(|(_, p)| p + shift))
            .collect();
        let triangles: Vec<[u32; 3]> =
            sphere.triangles().iter().copied().chain(sphere.triangles().iter().map(|t| t.map(|v| v + nv))).collect();
        let two = SurfaceMesh::new(positions, triangles).unwrap();
        let e = auto_cones(&two, &minimal).unwrap_err();
        assert_eq!(e, ConeError::Components { count: 2 });
        assert!(e.to_string().contains("2 components"), "{e}");
    }

    #[test]
    fn a_curvature_alignment_needs_an_even_order_and_options_in_range() {
        let mesh = shapes::torus(3.0, 1.0, 24, 8);
        let aligned =
            |n: u32, a: CurvatureAlignment| auto_cones(&mesh, &ConeOptions::for_order(n).with_alignment(Some(a)));
        let e = aligned(3, CurvatureAlignment::DEFAULT).unwrap_err();
        assert_eq!(e, ConeError::Option { name: "n (curvature alignment)", value: 3.0, range: "even" });
        for (a, name) in [
            (CurvatureAlignment::DEFAULT.with_fraction(0.0), "alignment.fraction"),
            (CurvatureAlignment::DEFAULT.with_fraction(f64::NAN), "alignment.fraction"),
            (CurvatureAlignment::DEFAULT.with_smoothness(1.0), "alignment.smoothness"),
        ] {
            assert!(matches!(aligned(4, a), Err(ConeError::Option { name: got, .. }) if got == name), "{name}");
        }
        // On a torus the aligned field keeps Poincaré–Hopf (Σ k = 0) and reports its alignment.
        let ok = aligned(4, CurvatureAlignment::DEFAULT).unwrap();
        assert_eq!(ok.singularities.iter().map(|s| s.1).sum::<i32>(), 0);
        assert_eq!(ok.summary().alignment, Some(CurvatureAlignment::DEFAULT));
        assert!(ok.summary().why.contains("aligned to the principal curvature directions"));
    }

    #[test]
    fn a_bound_or_separation_out_of_range_is_a_typed_error_naming_it() {
        let mesh = shapes::icosphere(2);
        let low = ConeOptions::for_order(4).with_strategy(ConeStrategy::LowDistortion);
        for bound in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            match auto_cones(&mesh, &low.with_max_log_scale(bound)) {
                Err(ConeError::Option { name: "max_log_scale", value, .. }) => {
                    assert!(value == bound || value.is_nan() && bound.is_nan())
                }
                other => panic!("bound {bound}: {other:?}"),
            }
        }
        let e = auto_cones(&mesh, &low.with_min_separation(-0.5)).unwrap_err();
        assert_eq!(e, ConeError::Option { name: "min_separation", value: -0.5, range: "finite and ≥ 0" });
        assert!(e.to_string().contains("min_separation = -0.5"));
    }

    /// A cap on k holds after the rounding and Gauss–Bonnet's correction (which then puts the
    /// total on the other cones), or the placement says it cannot.
    #[test]
    fn a_cap_on_k_holds_and_gauss_bonnet_still_does() {
        let mesh = shapes::icosphere(3);
        let low = ConeOptions::for_order(4).with_strategy(ConeStrategy::LowDistortion).with_max_log_scale(0.3);
        for cap in [1, 2] {
            let a = auto_cones(&mesh, &low.with_max_k(cap)).unwrap();
            assert!(a.singularities.iter().all(|s| s.1 <= cap), "cap {cap}: {:?}", a.singularities);
            let total: i32 = a.singularities.iter().map(|s| s.1).sum();
            assert_eq!(i64::from(total), 4 * mesh.euler_characteristic(), "cap {cap}");
        }
        // Eight units of curvature (χ = 2, N = 4) cannot sit on fewer than 8 cones of k ≤ 1.
        let few = low.with_max_log_scale(50.0).with_max_k(1);
        match auto_cones(&mesh, &few) {
            Ok(a) => assert!(a.singularities.iter().all(|s| s.1 <= 1)),
            Err(e) => assert!(matches!(e, ConeError::Capped { max_k: 1, .. }), "{e}"),
        }
    }
}
