//! Options of the Newton solvers.

use metrosy_sparse::Par;

/// Backtracking line search: try steps `1, shrink, shrink², …` and accept the first that keeps
/// every triangle valid and decreases enough (Armijo on the energy, or on the residual norm).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct LineSearch {
    /// Factor the step shrinks by after a rejected trial, in (0, 1).
    pub shrink: f64,
    /// Armijo constant `c` in `E(u + tδ) ≤ E(u) + c t ∇E·δ` (or `‖r(u + tδ)‖ ≤ (1 − c t) ‖r(u)‖`).
    pub sufficient_decrease: f64,
    /// Rejected trials before the line search gives up.
    pub max_backtracks: usize,
    /// A step that the triangle inequality cuts below this length is *blocked*…
    pub blocked_step: f64,
    /// …and after this many consecutive blocked iterations the target is taken to need a
    /// different triangulation: [`crate::MetricError::DegenerateTriangles`]. (Newton then creeps
    /// towards the boundary of the set of valid metrics, where the minimiser lies.)
    pub blocked_iterations: usize,
    /// What a trial step must decrease.
    pub merit: Merit,
}

/// What the line search's trial steps must decrease ([`LineSearch::merit`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Merit {
    /// The residual norm `‖K̂ − K‖`: each trial needs only the angle sums. Newton's direction
    /// lowers it wherever the Hessian is non-singular; an iteration whose search finds no step
    /// is searched again on the energy. The default: on the shared meshes it takes the same
    /// steps as [`Merit::Energy`] at half the cost per trial (the energy's Lobachevsky terms
    /// are half of a pass over the faces), and the iteration history then has no energy.
    #[default]
    Residual,
    /// The scheme's convex energy (Armijo's condition), for schemes that have one, while its
    /// decrease is above its rounding error, the residual below: the line search whose
    /// convergence the energy's convexity guarantees, with the energy in the history.
    Energy,
}

impl Default for LineSearch {
    fn default() -> Self {
        Self {
            shrink: 0.5,
            sufficient_decrease: 1e-4,
            max_backtracks: 40,
            blocked_step: 1.0 / 16.0,
            blocked_iterations: 6,
            merit: Merit::Residual,
        }
    }
}

impl LineSearch {
    /// Sets [`LineSearch::shrink`].
    pub fn with_shrink(mut self, shrink: f64) -> Self {
        self.shrink = shrink;
        self
    }
    /// Sets [`LineSearch::sufficient_decrease`].
    pub fn with_sufficient_decrease(mut self, c: f64) -> Self {
        self.sufficient_decrease = c;
        self
    }
    /// Sets [`LineSearch::blocked_step`] and [`LineSearch::blocked_iterations`].
    pub fn with_blocking(mut self, step: f64, iterations: usize) -> Self {
        self.blocked_step = step;
        self.blocked_iterations = iterations;
        self
    }
    /// Sets [`LineSearch::merit`].
    pub fn with_merit(mut self, merit: Merit) -> Self {
        self.merit = merit;
        self
    }
    /// Sets [`LineSearch::max_backtracks`].
    pub fn with_max_backtracks(mut self, n: usize) -> Self {
        self.max_backtracks = n;
        self
    }
}

/// Whether an exact solver may change the triangulation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Flips {
    /// Intrinsic Delaunay flips inside the Newton solve (Gillespie, Springborn, Crane 2021):
    /// every Gauss–Bonnet-valid spec with cone angles > 0 converges, on any manifold mesh.
    /// For Ricci flow, weighted Delaunay flips that keep the decorated surface (Bobenko, Lutz
    /// 2023), which converged on every shared mesh and spec tried (their uniformization theorem
    /// assumes circles that never intersect, which is not checked). The result is carried back
    /// to the input triangulation (see [`crate::ConeMetric`]).
    #[default]
    Delaunay,
    /// Keep the input triangulation (Springborn, Schröder, Pinkall 2008, as the paper uses
    /// it): `ℓ̃_ij = e^{(u_i+u_j)/2} ℓ_ij` (or the circle packing's lengths) on the input edges,
    /// which fails with [`crate::MetricError::DegenerateTriangles`] when a triangle would have to
    /// degenerate.
    None,
}

/// Options of the Newton solvers ([`crate::vertex_scaling`], [`crate::ricci_flow`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct NewtonOptions {
    /// Stop when `max |K̂ − K| ≤ tolerance` over the free vertices (or earlier, when the residual
    /// stalls within its round-off bound: see the crate docs).
    pub tolerance: f64,
    /// Newton steps before stopping: with the metric flagged [`crate::Convergence::Stalled`] when
    /// its residual is at most [`crate::STALL_ACCEPTANCE`], else with
    /// [`crate::MetricError::NotConverged`].
    pub max_iterations: usize,
    /// The line search.
    pub line_search: LineSearch,
    /// Whether the solver flips edges: intrinsic Delaunay flips for vertex scaling, weighted
    /// Delaunay flips for Ricci flow.
    pub flips: Flips,
    /// Threads for the passes over the faces and the Hessian's factorization: `Par::Seq` (the
    /// default) for one, `Par::rayon(n)` for `n` tasks on the current rayon pool (the caller
    /// sizes the pool, e.g. with `rayon::ThreadPoolBuilder::install`; `n = 0` for all of it).
    /// The passes do not change the result (faces are computed in parallel and summed in their
    /// order); faer's parallel factorization rounds differently from the sequential one, so
    /// the metric can differ in its last digits (1e-14 of the residual on a 1.3M-face mesh).
    pub parallelism: Par,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 100,
            line_search: LineSearch::default(),
            flips: Flips::default(),
            parallelism: Par::Seq,
        }
    }
}

impl NewtonOptions {
    /// Sets [`NewtonOptions::tolerance`].
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }
    /// Sets [`NewtonOptions::max_iterations`].
    pub fn with_max_iterations(mut self, n: usize) -> Self {
        self.max_iterations = n;
        self
    }
    /// Sets [`NewtonOptions::flips`].
    pub fn with_flips(mut self, flips: Flips) -> Self {
        self.flips = flips;
        self
    }
    /// Sets [`NewtonOptions::parallelism`].
    pub fn with_parallelism(mut self, parallelism: Par) -> Self {
        self.parallelism = parallelism;
        self
    }
    /// Sets [`NewtonOptions::line_search`].
    pub fn with_line_search(mut self, line_search: LineSearch) -> Self {
        self.line_search = line_search;
        self
    }
}
