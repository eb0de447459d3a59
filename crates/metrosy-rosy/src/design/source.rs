//! Stage 2: the source metric the design starts from (DESIGN §3.6), or the input metric with
//! the reason the requested one could not be had.

use super::fallback::{Fallback, FallbackReason};
use super::progress::DesignEvent;
use super::spec::{DesignOptions, MetricSource, RosySpec};
use metrosy_mesh::SurfaceMesh;
use metrosy_metric::{ConeMetric, ConeSpec, Method, cone_metric};

/// The requested source metric, or the input metric with the reason it had to be used.
pub(crate) fn source_metric(
    mesh: &SurfaceMesh,
    spec: &RosySpec,
    options: &DesignOptions,
    progress: &mut impl FnMut(&DesignEvent<'_>),
) -> (Option<ConeMetric>, MetricSource, Option<Fallback>) {
    if spec.source == MetricSource::Input {
        return (None, MetricSource::Input, None);
    }
    let mut reasons = Vec::new();
    let fallback = |reasons| (None, MetricSource::Input, Some(Fallback { reasons, used: MetricSource::Input }));
    if let Some(&(vertex, k)) = spec.singularities.iter().find(|s| i64::from(s.1) >= i64::from(spec.n)) {
        return fallback(vec![FallbackReason::NoConeAngle { vertex, k, n: spec.n }]);
    }
    let cones = match ConeSpec::from_cones(mesh, &spec.singularities, spec.n) {
        Ok(c) => c,
        Err(e) => return fallback(vec![FallbackReason::ConeSpec(e)]),
    };
    let lengths = mesh.edge_lengths();
    let mut solve = |method| {
        cone_metric(method, mesh, &lengths, &cones, &options.newton, |record| {
            progress(&DesignEvent::Metric { method, record })
        })
    };
    if spec.source == MetricSource::RicciFlow {
        match solve(Method::RicciFlow) {
            Ok(m) => return (Some(m), MetricSource::RicciFlow, None),
            Err(e) => reasons.push(FallbackReason::RicciFlow(e)),
        }
    }
    let (method, source) = if spec.source == MetricSource::LinearScaling {
        (Method::LinearScaling, MetricSource::LinearScaling)
    } else {
        (Method::VertexScaling, MetricSource::FlatCone)
    };
    match solve(method) {
        Ok(m) if m.invalid_faces.is_empty() => {
            let note = (!reasons.is_empty()).then_some(Fallback { reasons, used: source });
            (Some(m), source, note)
        }
        Ok(m) => {
            reasons.push(FallbackReason::InvalidTriangles { faces: m.invalid_faces.len() });
            fallback(reasons)
        }
        Err(e) => {
            reasons.push(FallbackReason::Metric(e));
            fallback(reasons)
        }
    }
}
