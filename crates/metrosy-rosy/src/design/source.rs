//! Stage 2: the source metric the design starts from (DESIGN §3.6), or the input metric with
//! the reason the requested one could not be had.

use super::spec::{DesignOptions, MetricSource, RosySpec};
use metrosy_mesh::SurfaceMesh;
use metrosy_metric::{ConeMetric, ConeSpec, linear_scaling, ricci_flow_with_progress, vertex_scaling_with_progress};

/// The requested source metric, or the input metric with the reason it had to be used.
pub(crate) fn source_metric(
    mesh: &SurfaceMesh,
    spec: &RosySpec,
    options: &DesignOptions,
    progress: &mut impl FnMut(&str),
) -> (Option<ConeMetric>, MetricSource, Option<String>) {
    if spec.source == MetricSource::Input {
        return (None, MetricSource::Input, None);
    }
    let fallback =
        |reason: String| (None, MetricSource::Input, Some(format!("{reason}; compensating the input metric instead")));
    if let Some(&(v, k)) = spec.singularities.iter().find(|s| i64::from(s.1) >= i64::from(spec.n)) {
        return fallback(format!("index {k}/{} at {v} has cone angle ≤ 0 and cannot be a cone of a metric", spec.n));
    }
    let cones = match ConeSpec::from_cones(mesh, &spec.singularities, spec.n) {
        Ok(c) => c,
        Err(e) => return fallback(e.to_string()),
    };
    let lengths = mesh.edge_lengths();
    let mut notes = Vec::new();
    if spec.source == MetricSource::RicciFlow {
        let ricci = ricci_flow_with_progress(mesh, &lengths, &cones, &options.newton, |r| {
            progress(&format!("Ricci flow: iteration {}, max residual {:.3e}", r.iteration, r.max_residual))
        });
        match ricci {
            Ok(m) => return (Some(m), MetricSource::RicciFlow, None),
            Err(e) => notes.push(format!("Ricci flow: {e}; vertex scaling instead")),
        }
    }
    let result = if spec.source == MetricSource::LinearScaling {
        linear_scaling(mesh, &lengths, &cones)
    } else {
        vertex_scaling_with_progress(mesh, &lengths, &cones, &options.newton, |r| {
            progress(&format!("flat cone metric: iteration {}, max residual {:.3e}", r.iteration, r.max_residual))
        })
    };
    let source = if spec.source == MetricSource::LinearScaling { spec.source } else { MetricSource::FlatCone };
    match result {
        Ok(m) if m.invalid_faces.is_empty() => (Some(m), source, (!notes.is_empty()).then(|| notes.join("; "))),
        Ok(m) => {
            notes.push(format!("linear scaling leaves {} invalid triangles", m.invalid_faces.len()));
            fallback(notes.join("; "))
        }
        Err(e) => {
            notes.push(e.to_string());
            fallback(notes.join("; "))
        }
    }
}
