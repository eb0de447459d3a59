//! One entry point for every solver: [`cone_metric`] picks the method and reports each Newton step.

use crate::error::MetricError;
use crate::metric::{ConeMetric, IterationRecord, Method};
use crate::options::NewtonOptions;
use crate::spec::ConeSpec;
use crate::{cetm, linear, ricci};
use metrosy_mesh::{EdgeData, HalfedgeMesh};

/// The flat cone metric of `spec` by `method`, calling `progress` with the initial state and
/// after every Newton step (never for [`Method::LinearScaling`], which is one solve and ignores
/// `options`).
///
/// [`vertex_scaling`](crate::vertex_scaling), [`ricci_flow`](crate::ricci_flow) and
/// [`linear_scaling`](crate::linear_scaling) are this function without progress; their docs
/// say how each converges and fails.
///
/// ```
/// use metrosy_mesh::{shapes, VertexId};
/// use metrosy_metric::{ConeSpec, Method, NewtonOptions, cone_metric};
///
/// let sphere = shapes::icosphere(2);
/// let cones: Vec<_> = (0..12).map(|i| (VertexId::new(i), 1)).collect();
/// let spec = ConeSpec::from_cones(&sphere, &cones, 6).unwrap();
/// let mut steps = Vec::new();
/// let options = NewtonOptions::default();
/// let metric = cone_metric(Method::VertexScaling, &sphere, &sphere.edge_lengths(), &spec, &options, |r| {
///     steps.push(r.max_residual)
/// })
/// .unwrap();
/// assert_eq!(steps.len(), metric.iterations + 1); // the initial state, then every step
/// assert!(steps.last().unwrap() <= &1e-10);
/// ```
pub fn cone_metric(
    method: Method,
    mesh: &HalfedgeMesh,
    lengths: &EdgeData<f64>,
    spec: &ConeSpec,
    options: &NewtonOptions,
    mut progress: impl FnMut(&IterationRecord),
) -> Result<ConeMetric, MetricError> {
    match method {
        Method::LinearScaling => linear::linear_scaling(mesh, lengths, spec),
        Method::VertexScaling => cetm::solve(mesh, lengths, spec, options, &mut progress),
        Method::RicciFlow => ricci::solve(mesh, lengths, spec, options, &mut progress),
    }
}
