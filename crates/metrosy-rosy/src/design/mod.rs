//! The design pipeline (DESIGN §1, §3): spec → source metric → compensation in the source →
//! read in the 3D frames → constrained re-solve in 3D → parallel field → topology report; with
//! [`DesignOptions::refine`], local refinement first where the mesh cannot carry the spec.
//!
//! - [`spec`](RosySpec): what the user asks for, and [`DesignOptions`];
//! - `pipeline`: one pass on one mesh, in named stages;
//! - `source`: the source metric; `merge`: clusters of the re-solve as reported balls;
//! - [`refine`](DesignRefinement): where and why the mesh was refined;
//! - [`outcome`](Design): the design, its [`DesignStatus`], and [`DesignError`];
//! - [`report`](DesignReport): the design as serializable data, and why it is not exact;
//! - [`progress`](DesignEvent): what a design reports while it runs; [`fallback`](Fallback): why
//!   the requested source metric was replaced.

mod fallback;
mod merge;
mod outcome;
mod pipeline;
mod progress;
mod refine;
mod report;
mod source;
mod spec;

pub use fallback::{Fallback, FallbackReason};
pub use outcome::{Design, DesignError, DesignStatus, DesignedLoop, LoopKind, Spread, Timings};
pub use progress::DesignEvent;
pub use refine::{DesignRefinement, RefineReason, RefineRound};
pub use report::{
    DesignReport, IterationSummary, LoopSummary, MetricSummary, Moved, RefinementSummary, SpreadSummary,
    TriangulationSummary,
};
pub use spec::{DesignOptions, FieldObjective, MetricSource, RosySpec, TurningConstraint};

use metrosy_mesh::SurfaceMesh;
use pipeline::{Pass, run_pass};
use std::time::Instant;

/// Designs the field of `spec` on `mesh` with default options.
///
/// ```
/// use metrosy_mesh::{VertexId, shapes};
/// use metrosy_rosy::{RosySpec, design};
///
/// // A cross field on a sphere with eight singularities of index +1/4 (Σ = 2 = χ).
/// let sphere = shapes::icosphere(3);
/// let sings: Vec<_> = [0, 1, 2, 3, 4, 5, 6, 7].map(|v| (VertexId(v), 1)).to_vec();
/// let d = design(&sphere, &RosySpec::new(4, sings)).unwrap();
/// assert!(d.is_exact());
/// ```
pub fn design(mesh: &SurfaceMesh, spec: &RosySpec) -> Result<Design, DesignError> {
    design_with(mesh, spec, &DesignOptions::default(), |_| {})
}

/// Designs the field; `progress` hears about each stage.
///
/// With [`DesignOptions::refine`], the field lives on the refined mesh
/// ([`Design::refinement`]): every input vertex keeps its id and position, so the spec's
/// singularities are where they were, and every face knows the input face it lies in.
///
/// ```
/// use metrosy_mesh::{VertexId, shapes};
/// use metrosy_rosy::{DesignOptions, DesignStatus, RosySpec, design_with};
///
/// // One singularity of index −2 (N = 4) at a vertex of valence 6: its ring can show at most
/// // |k| = 2, so without refinement the index is spread over a ball of vertices.
/// let mesh = shapes::genus_surface(2, 3);
/// let v = mesh.vertices().find(|&v| mesh.valence(v) == 6).unwrap();
/// let spec = RosySpec::new(4, vec![(v, -8)]);
/// let spread = design_with(&mesh, &spec, &DesignOptions::default(), |_| {}).unwrap();
/// assert_ne!(spread.status(), DesignStatus::Exact);
/// let exact = design_with(&mesh, &spec, &DesignOptions::default().with_refine(true), |_| {}).unwrap();
/// assert!(exact.is_exact());
/// let refined = exact.refinement.as_ref().unwrap().mesh();
/// assert_eq!(refined.position(v), mesh.position(v));
/// ```
pub fn design_with(
    mesh: &SurfaceMesh,
    spec: &RosySpec,
    options: &DesignOptions,
    mut progress: impl FnMut(&DesignEvent<'_>),
) -> Result<Design, DesignError> {
    if !options.refine {
        return match run_pass(mesh, spec, options, &mut progress, false)? {
            Pass::Done(d) => Ok(*d),
            Pass::Infeasible { .. } => unreachable!("a pass stops at an infeasible curve only when asked to"),
        };
    }
    if !spec.turning.is_empty() {
        return Err(DesignError::RefineWithUserLoops);
    }
    let clock = Instant::now();
    let mut r = refine::prepass(mesh, spec, options, &mut progress)?;
    let mut seconds = clock.elapsed().as_secs_f64();
    loop {
        let last = r.rounds.len() >= options.max_refine_rounds;
        if last && options.max_refine_rounds > 0 {
            progress(&DesignEvent::RefineRoundsUsed { rounds: options.max_refine_rounds });
        }
        match run_pass(r.mesh(), spec, options, &mut progress, !last)? {
            Pass::Done(mut d) => {
                d.timings.refine = seconds;
                if !r.refinement.is_identity() {
                    progress(&DesignEvent::Refined {
                        rounds: r.rounds.len(),
                        input_faces: mesh.num_faces(),
                        faces: r.mesh().num_faces(),
                    });
                    d.refinement = Some(r);
                }
                return Ok(*d);
            }
            Pass::Infeasible { cut, flux, capacity } => {
                let clock = Instant::now();
                refine::split_curve(&mut r, &cut, flux, capacity, &mut progress)?;
                seconds += clock.elapsed().as_secs_f64();
            }
        }
    }
}
