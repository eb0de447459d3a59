//! Why a design did not use the metric its spec asked for, with the metric crate's errors kept.

use super::spec::MetricSource;
use metrosy_mesh::VertexId;
use metrosy_metric::{MetricError, SpecError};
use std::fmt;

/// One reason a requested source metric was not used.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum FallbackReason {
    /// An index `k/N` with `k ≥ N` leaves its cone no angle (`2π(1 − k/N) ≤ 0`): no metric has
    /// such a cone.
    NoConeAngle {
        /// The vertex.
        vertex: VertexId,
        /// The index numerator.
        k: i32,
        /// The order N.
        n: u32,
    },
    /// The metric crate refused the singularities as a cone spec.
    ConeSpec(SpecError),
    /// Ricci flow failed; vertex scaling was tried next.
    RicciFlow(MetricError),
    /// The flat cone (or linear) metric failed.
    Metric(MetricError),
    /// Linear scaling left triangles that violate the triangle inequality.
    InvalidTriangles {
        /// How many.
        faces: usize,
    },
}

impl fmt::Display for FallbackReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoConeAngle { vertex, k, n } => {
                write!(f, "index {k}/{n} at {vertex} has cone angle ≤ 0 and cannot be a cone of a metric")
            }
            Self::ConeSpec(e) => write!(f, "{e}"),
            Self::RicciFlow(e) => write!(f, "Ricci flow: {e}; vertex scaling instead"),
            Self::Metric(e) => write!(f, "{e}"),
            Self::InvalidTriangles { faces } => write!(f, "linear scaling leaves {faces} invalid triangles"),
        }
    }
}

/// Why the source a spec asked for was replaced, and by what ([`Design::fallback`](crate::Design::fallback)).
///
/// `Display` gives the reasons in order, and, when the design fell back to the input metric,
/// says so.
#[derive(Clone, Debug, PartialEq)]
pub struct Fallback {
    /// The reasons, in the order the sources were tried.
    pub reasons: Vec<FallbackReason>,
    /// The source used instead.
    pub used: MetricSource,
}

impl fmt::Display for Fallback {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, reason) in self.reasons.iter().enumerate() {
            if i > 0 {
                f.write_str("; ")?;
            }
            write!(f, "{reason}")?;
        }
        if self.used == MetricSource::Input {
            f.write_str("; compensating the input metric instead")?;
        }
        Ok(())
    }
}
