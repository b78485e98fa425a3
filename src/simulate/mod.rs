//! Time-dependent simulation of the discrete filament (paper eqs. model1-model2,
//! bc2-bc3; SI Sec. A, "Numerical Methods").
//!
//! The SI's form of the model,
//! `beta C(X) X_t = F(X) + F^p`, `lambda F^p_t + F^p = -(1 - beta) C(X) X_t`,
//! is discretised in space as in the `mechanics` submodule (discrete curvature and stretching
//! penalty, forces as densities, follower force at the tip) and in time by a
//! fully implicit linear multistep method: backward Euler (the SI's choice) or BDF2.
//!
//! # Elimination of the polymer force
//! Both equations use the same difference quotient `D u = (alpha0 u^{n+1} + alpha1 u^n
//! + alpha2 u^{n-1})/dt` (BE: `1, -1, 0`; BDF2: `3/2, -2, 1/2`), so with
//! `h = alpha1 F^p^n + alpha2 F^p^{n-1}` and `a = lambda alpha0/dt`,
//! `F^p^{n+1} = [-(1-beta) C V - lambda h/dt]/(1 + a)`, `V = D X`, and the step is the
//! nonlinear system `gamma C(X) V = f(X) + q` for `X^{n+1}`, with
//! `gamma = beta + (1-beta)/(1+a)` and `q = -(lambda/dt) h/(1+a)`. `lambda = 0` gives
//! `gamma = 1`, `q = 0` (viscous, whatever `beta`). BDF2 starts with one BE step.
//!
//! # Newton
//! Simplified Newton with the analytic band Jacobian (`mechanics::Model::jacobian`),
//! factorised by a band LU (`band_lu`) once per step and reused for the chord updates
//! (see `Simulation::newton` for the refresh rule). The predictor is the linear
//! extrapolation `2X^n - X^{n-1}` (`X^n` at the first step): its O(dt^2) error takes
//! 3.0 updates per step at `N_s = 100`, `sigma = 1.3 sigma0`, against 3.65 from `X^n`.
//! Converged when `|G|_inf <= newton_tol * scale` (default 1e-10) with
//! `scale = max(1, sigma, |f|_inf, |gamma C V|_inf)`, or at the rounding floor (an
//! update below `1e-14 (1 + |X|_inf)`, or one below `1e-12 (1 + |X|_inf)` that no longer
//! halves the residual: the cancellation in the discrete `X_ssss` and in the stiff
//! penalty sets a floor growing like `k_s/ds^2`). With the `X^n` predictor the beat
//! frequency carried a 3.6e-7 relative Newton error at this tolerance; with the
//! extrapolated one it agrees with a 1e-12 tolerance to 1e-15 (BE, `N_s = 100`,
//! `dt = 1e-5`) and 2.5e-13 (BDF2, `N_s = 40`, `dt = 5e-5`), which would cost 2.9 ->
//! 3.9 updates per step at the latter. At least one update is always made: in
//! the linear phase the transverse forces of a tiny perturbation lie far below the
//! force scale, and a predictor accepted untouched would keep its extrapolation error.
//! Otherwise, after `newton_max_iter` iterations, `Error::NoConvergence`; a non-finite
//! residual or update fails the step.
//!
//! # Initial state
//! Fluid at rest, `F^p = 0`. The straight part is pre-compressed to the equilibrium
//! strain `e = -sigma/(k_s + sigma)` of the penalty under the tip force (so that no
//! axial transient is excited); the first segment (`X_0`, `X_1`) is clamped at length `ds`.
//! [`InitialShape::Parabola`] adds `y = A ((s - ds)/(1 - ds))^2` at nodes `j >= 1`:
//! zero at the clamp, `A` at the tip, not an eigenfunction (its other modes decay).
//!
//! # What the linear phase reproduces (tests)
//! Linearised about the compressed state (strain `e`), the discrete model is, as
//! `ds -> 0`, `gamma y_t = -B y_ssss - sigma y_ss` with `B = (1+e)^2` in material
//! coordinates and the continuum free-end conditions, so its leading eigenvalue is
//! `B eta_v(sigma/B)` (the "penalised" eigenvalue), which differs from the inextensible
//! `eta_v(sigma)` by `O(sigma/k_s)` (1.3e-2 relative at `sigma = 1.3 sigma0`, `k_s = 1e4`).
//! With [`TipControl::FullSegment`] the measured eigenvalue converges to the penalised
//! one like `ds^2` (1.5e-2, 3.4e-3, 7.1e-4 at `ns = 20, 40, 80`); with
//! [`TipControl::HalfSegment`] only like `ds` (5.0e-2, 2.8e-2, 1.5e-2 against `eta_v` at `k_s = 1e6`), so
//! `FullSegment` (tip gradient and follower force both divided by `ds`) is the default.
//! The `ds^2` is pre-asymptotic: an `O(ds)` term with a small coefficient sits under it
//! (the eigenvalue error fits `(-4.8 + 4.0i) ds + (1326 - 1095i) ds^2` on `N_s = 20 ... 320`,
//! so `ds` dominates beyond `N_s ~ 275`; the settled beat's frequency and amplitude show
//! the same term, `tests/simulation_convergence.rs`). **Its source is the SI's clamp**
//! (found by a helper from the model's own y-y Jacobian, exact for the linear phase):
//! the clamped segment `X_0 X_1` keeps length `ds` while every other segment is
//! compressed to `ds (1 + e)`, so the curvature at node 1, `l_0 y_2/ds^3`, is too large
//! by `1/(1 + e)` against `l_a l_b = ds^2 (1+e)^2` everywhere else; the filament acts as
//! if shorter by `2|e| ds`. The ds coefficient equals `2 e d eta/dL` to 0.2% and scales
//! like `1/k_s` (`-4.82 + 4.18i`, `-0.489 + 0.428i`, `-0.050 + 0.044i` at `k_s = 1e4, 1e5,
//! 1e6`); pre-compressing the clamped segment, or rescaling the clamp tangent in
//! `kappa_1` to the current length of segment 1-2, leaves a clean `ds^2` (error x N_s^2
//! = 1328 - 1145i ... 1322 - 1129i over N_s = 20 ... 160). The model keeps the SI's clamp.
//! Also: node `j` sits at the continuum's `s = (j - 1/2) ds` (fitted offset 0.4999, the
//! clamp at the clamped segment's midpoint), so the tip node is at `1 - ds/2`, an O(ds)
//! offset in the measured tip amplitude (`1.5 y_N - 0.5 y_{N-1}` removes it). At the
//! resolutions used here (`N_s <= 160`) Richardson in `ds^2` removes the dominant error.
//!
//! With the distributed load (`mechanics`) the same holds for `L = -d^4 - sigma (1 - s) d^2`:
//! the raw linear-phase eigenvalue differs from cheb's by 1.5e-2 (sigma = 60) and 2.2e-2
//! (sigma = 100) at N_s = 20, k_s = 1e5; Richardson in 1/k_s and ds^2 from N_s = 20, 40
//! leaves 4.6e-5 and 1.1e-4, from N_s = 40, 80 1.3e-6 and 1.5e-5 (BDF2, dt = 2e-5;
//! `tests/literature.rs`). Viscoelastic (beta = 0.5, lambda = 0.005, sigma = 100) it
//! stalls near 1.5e-4, with N_s and dt alike: not explained yet.

mod analysis;
mod band_lu;
pub mod convergence;
pub mod explicit;
pub(crate) mod mechanics;
pub mod scene;
pub mod studies;
pub mod sweeps;
#[cfg(test)]
mod tests;

pub use analysis::{
    curvature, fft_frequency, fit_growth, interpolate_shape, peak_of_grid, settled_beat, Beat, GrowthFit, SpectralPeak,
};

use crate::budget::{Progress, Silent, TimeLimit};
use crate::problem::{finite, no_convergence, validate_sigma, Base, Error, Load, Problem, Result};
use crate::viscoelastic::Fluid;
use band_lu::BandLu;
use mechanics::{Model, StepData};
use serde::{Deserialize, Serialize};

/// The drag ratio as the SI prints it (rounded from [`drag_ratio_si`]): the default of
/// [`SimulationOptions::r`] and the one value used wherever the SI's filament is meant.
pub const DRAG_RATIO_PRINTED: f64 = 0.6138;

/// Time steps between two reports to a [`Progress`] observer (~10 ms at N_s = 100).
pub const PROGRESS_EVERY: usize = 100;

/// `R = (1/2)(ln(2L/a) + 1/2)/(ln(2L/a) - 1/2)` with `L = 10`, `a = 0.15` (SI Sec. A):
/// 0.61378...; the SI rounds it to [`DRAG_RATIO_PRINTED`], the default here.
pub fn drag_ratio_si() -> f64 {
    let l = (2.0f64 * 10.0 / 0.15).ln();
    0.5 * (l + 0.5) / (l - 0.5)
}

/// Largest segment strain `|l/ds - 1|` a step may produce: beyond it the penalty model
/// (an inextensible filament approximated to O(sigma/k_s)) no longer describes the
/// filament, and the step is an error ([`Error::BlowUp`]).
pub const MAX_STRAIN: f64 = 0.25;

/// Time-stepping scheme, named as on the command line (`be`, `bdf2`) in JSON too.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
pub enum Scheme {
    /// Backward Euler (first order; the SI's scheme).
    #[serde(rename = "be")]
    #[value(name = "be")]
    BackwardEuler,
    /// BDF2 (second order), first step by backward Euler.
    #[serde(rename = "bdf2")]
    #[value(name = "bdf2")]
    Bdf2,
}

impl Scheme {
    /// The command-line (and JSON) name.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::BackwardEuler => "be",
            Scheme::Bdf2 => "bdf2",
        }
    }
}

/// Control length of the tip node, which divides both the energy gradient and the
/// follower (point) force there.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum TipControl {
    /// `ds/2`: the tip node owns half a segment (the lumped-mass, trapezoidal weight).
    HalfSegment,
    /// `ds`: every node weighted alike.
    FullSegment,
}

/// Discretisation options. Defaults as in the SI: `ns = 100`, `dt = 1e-5`,
/// `ks = 1e4`, `R = 0.6138`, backward Euler. Built from `Default` and the `with_*`
/// methods (`SimulationOptions::default().with_ns(20).with_scheme(Scheme::Bdf2)`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct SimulationOptions {
    /// Number of segments (`>= 8`).
    pub ns: usize,
    /// Time step.
    pub dt: f64,
    /// Stretching penalty `k_s`.
    pub ks: f64,
    /// Drag ratio `R` (tangential/normal).
    pub r: f64,
    /// Time-stepping scheme (backward Euler, as in the SI, or BDF2).
    pub scheme: Scheme,
    /// Control length of the tip node.
    pub tip: TipControl,
    /// Newton residual tolerance relative to the force scale.
    pub newton_tol: f64,
    /// Most Newton iterations per time step.
    pub newton_max_iter: usize,
    /// Record full shapes in [`Simulation::run`].
    pub store_shapes: bool,
    /// Bounds a scene's estimated time ([`scene::SEGMENT_STEPS_PER_SECOND`]); not part
    /// of a run's description.
    #[serde(skip)]
    pub time_limit: TimeLimit,
    /// The filament's load (and base: only the SI's clamp is built). Written to JSON
    /// only when it is not the paper's, so the committed sweeps read and round-trip unchanged.
    #[serde(default, skip_serializing_if = "is_paper")]
    pub problem: Problem,
}

/// Whether `problem` is the paper's (serde's `skip_serializing_if`).
pub(crate) fn is_paper(problem: &Problem) -> bool {
    problem.is_paper()
}

impl Default for SimulationOptions {
    fn default() -> Self {
        SimulationOptions {
            ns: 100,
            dt: 1e-5,
            ks: 1e4,
            r: DRAG_RATIO_PRINTED,
            scheme: Scheme::BackwardEuler,
            tip: TipControl::FullSegment,
            newton_tol: 1e-10,
            newton_max_iter: 20,
            store_shapes: false,
            time_limit: TimeLimit::DEFAULT,
            problem: Problem::PAPER,
        }
    }
}

fn positive(name: &'static str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value <= 0.0 {
        return Err(Error::InvalidParameter {
            name,
            value,
            reason: "must be positive".into(),
        });
    }
    Ok(value)
}

impl SimulationOptions {
    /// The same options with `ns` segments.
    pub fn with_ns(mut self, ns: usize) -> Self {
        self.ns = ns;
        self
    }

    /// The same options with time step `dt`.
    pub fn with_dt(mut self, dt: f64) -> Self {
        self.dt = dt;
        self
    }

    /// The same options with stretching penalty `k_s = ks`.
    pub fn with_ks(mut self, ks: f64) -> Self {
        self.ks = ks;
        self
    }

    /// The same options with drag ratio `R = r`.
    pub fn with_r(mut self, r: f64) -> Self {
        self.r = r;
        self
    }

    /// The same options stepped by `scheme`.
    pub fn with_scheme(mut self, scheme: Scheme) -> Self {
        self.scheme = scheme;
        self
    }

    /// The same options with the tip node's control length `tip`.
    pub fn with_tip(mut self, tip: TipControl) -> Self {
        self.tip = tip;
        self
    }

    /// The same options with Newton tolerance `newton_tol` (relative to the force scale).
    pub fn with_newton_tol(mut self, newton_tol: f64) -> Self {
        self.newton_tol = newton_tol;
        self
    }

    /// The same options with at most `newton_max_iter` Newton iterations per step.
    pub fn with_newton_max_iter(mut self, newton_max_iter: usize) -> Self {
        self.newton_max_iter = newton_max_iter;
        self
    }

    /// The same options, recording full shapes or not.
    pub fn with_store_shapes(mut self, store_shapes: bool) -> Self {
        self.store_shapes = store_shapes;
        self
    }

    /// The same options with the bound `time_limit` on a scene's estimated time.
    pub fn with_time_limit(mut self, time_limit: TimeLimit) -> Self {
        self.time_limit = time_limit;
        self
    }

    /// The same options for the filament `problem` (only the clamped base is built).
    pub fn with_problem(mut self, problem: Problem) -> Self {
        self.problem = problem;
        self
    }

    /// Checks every field's range; the error names the flag (`--ns`, `--dt`, ...).
    pub fn validate(&self) -> Result<()> {
        if self.ns < 8 || self.ns > 100_000 {
            return Err(Error::InvalidParameter {
                name: "ns",
                value: self.ns as f64,
                reason: "the number of segments must lie in [8, 100000]".into(),
            });
        }
        positive("dt", self.dt)?;
        positive("ks", self.ks)?;
        positive("R", self.r)?;
        positive("newton-tol", self.newton_tol)?;
        if self.problem.base == Base::Pinned {
            // The discrete hinge itself is easy (X_0 fixed, X_1 free, no curvature at
            // node 0), but its rigid rotation is neutral (eta = 0) and dominates the tip's
            // transverse displacement, which every measurement here fits: a pinned linear
            // phase needs the rotation projected out first.
            return Err(Error::InvalidText {
                name: "base",
                value: "pinned".into(),
                reason: "the simulation models the SI's clamped base only (the pinned filament's neutral rigid \
                         rotation would dominate the tip measurements); use --base clamped"
                    .into(),
            });
        }
        if self.newton_max_iter == 0 {
            return Err(Error::InvalidParameter {
                name: "newton-max-iter",
                value: 0.0,
                reason: "at least one Newton iteration".into(),
            });
        }
        Ok(())
    }
}

/// The initial shape.
#[derive(Debug, Clone, PartialEq)]
pub enum InitialShape {
    /// Pre-compressed straight filament plus `y = amplitude ((s - ds)/(1 - ds))^2`.
    Parabola {
        /// The tip's deflection `y(1)` (units of the length `L`).
        amplitude: f64,
    },
    /// All `ns + 1` nodes given (`X_0 = (0,0)`, `X_1 = (ds,0)` are enforced, not read).
    Nodes(Vec<[f64; 2]>),
}

/// A recorded run.
#[derive(Debug, Clone, Serialize)]
pub struct Trajectory {
    /// The recorded times (dimensionless, the viscous time scale).
    pub times: Vec<f64>,
    /// Tip position `X_N` at each recorded time.
    pub tip: Vec<[f64; 2]>,
    /// Full shapes at each recorded time, if asked for.
    pub shapes: Option<Vec<Vec<[f64; 2]>>>,
    /// Newton iterations over the run.
    pub newton_iterations: usize,
    /// Jacobian factorisations during the run.
    pub factorisations: usize,
    /// Time steps taken.
    pub steps: usize,
}

impl Trajectory {
    /// Appends a later run of the same simulation (its first sample repeats this one's last).
    pub fn append(&mut self, later: Trajectory) {
        let skip = usize::from(self.times.last() == later.times.first());
        self.times.extend_from_slice(&later.times[skip..]);
        self.tip.extend_from_slice(&later.tip[skip..]);
        match (self.shapes.as_mut(), later.shapes) {
            (Some(a), Some(b)) => a.extend(b.into_iter().skip(skip)),
            _ => self.shapes = None,
        }
        self.newton_iterations += later.newton_iterations;
        self.factorisations += later.factorisations;
        self.steps += later.steps;
    }

    /// The tip's transverse displacement `y_N(t)`.
    pub fn tip_y(&self) -> Vec<f64> {
        self.tip.iter().map(|p| p[1]).collect()
    }
}

/// A filament in time.
pub struct Simulation {
    model: Model,
    fluid: Fluid,
    options: SimulationOptions,
    /// `X^n`, `X^{n-1}` (all nodes).
    x: Vec<[f64; 2]>,
    x_prev: Option<Vec<[f64; 2]>>,
    /// `F^p^n`, `F^p^{n-1}` (densities, all nodes; fixed ones 0).
    fp: Vec<[f64; 2]>,
    fp_prev: Vec<[f64; 2]>,
    time: f64,
    steps: usize,
    newton_iterations: usize,
    factorisations: usize,
    newton_matrix: Option<NewtonMatrix>,
}

fn x_max(x: &[[f64; 2]]) -> f64 {
    x.iter().flatten().fold(0.0, |m, v| m.max(v.abs()))
}

/// The straight equilibrium of the discrete filament under the distributed load
/// (`mechanics`): the node balances `k_s (e_b - e_a) = sigma w_i (2 + e_a + e_b)/2` at
/// interior node `i` (segments `a = i-1`, `b = i`) and `-k_s e = sigma w_N (1 + e)` at
/// the tip, solved from the tip down; the clamped segment keeps length `ds`.
fn straight_under_distributed_load(model: &Model) -> Vec<[f64; 2]> {
    let (ns, ds, ks, sigma) = (model.ns, model.ds, model.ks, model.sigma);
    let mut e = vec![0.0; ns];
    let w = model.weight(ns);
    e[ns - 1] = -sigma * w / (ks + sigma * w);
    for i in (2..ns).rev() {
        let w = model.weight(i);
        e[i - 1] = (ks * e[i] - 0.5 * sigma * w * (2.0 + e[i])) / (ks + 0.5 * sigma * w);
    }
    let mut x = vec![[0.0; 2], [ds, 0.0]];
    for j in 1..ns {
        let last = x[j][0];
        x.push([last + ds * (1.0 + e[j]), 0.0]);
    }
    x
}

/// A factorised Newton matrix and the step coefficients `(alpha0/dt, gamma)` it belongs to.
struct NewtonMatrix {
    lu: BandLu,
    key: (f64, f64),
}

impl Simulation {
    /// A filament at rest in `initial` shape under follower force `sigma` in `fluid`; validates all three.
    pub fn new(sigma: f64, fluid: Fluid, options: SimulationOptions, initial: InitialShape) -> Result<Simulation> {
        validate_sigma(sigma)?;
        options.validate()?;
        // re-validate the fluid (its fields are public)
        let fluid = Fluid::new(fluid.beta, fluid.lambda)?;
        let ns = options.ns;
        let ds = 1.0 / ns as f64;
        let model = Model {
            ns,
            ds,
            ks: options.ks,
            r: options.r,
            sigma,
            tip: options.tip,
            load: options.problem.load,
        };
        let x = match initial {
            InitialShape::Parabola { amplitude } => {
                finite("amplitude", amplitude)?;
                if amplitude.abs() > 0.5 {
                    return Err(Error::InvalidParameter {
                        name: "amplitude",
                        value: amplitude,
                        reason: "the initial perturbation must be small (|A| <= 0.5)".into(),
                    });
                }
                let mut x: Vec<[f64; 2]> = match options.problem.load {
                    Load::Tip => {
                        let e = -sigma / (options.ks + sigma);
                        (0..=ns)
                            .map(|j| {
                                if j == 0 {
                                    [0.0, 0.0]
                                } else {
                                    [ds + (j - 1) as f64 * ds * (1.0 + e), 0.0]
                                }
                            })
                            .collect()
                    }
                    Load::Distributed => straight_under_distributed_load(&model),
                };
                for (j, p) in x.iter_mut().enumerate().skip(1) {
                    let z = (j as f64 * ds - ds) / (1.0 - ds);
                    p[1] = amplitude * z * z;
                }
                x
            }
            InitialShape::Nodes(mut nodes) => {
                if nodes.len() != ns + 1 {
                    return Err(Error::InvalidResolution {
                        method: "simulate initial nodes",
                        n: nodes.len(),
                        reason: format!("need ns + 1 = {} nodes", ns + 1),
                    });
                }
                for p in &nodes {
                    finite("initial node", p[0])?;
                    finite("initial node", p[1])?;
                }
                for w in nodes.windows(2).skip(1) {
                    if (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) == 0.0 {
                        return Err(Error::InvalidParameter {
                            name: "initial node spacing",
                            value: 0.0,
                            reason: "two consecutive nodes coincide".into(),
                        });
                    }
                }
                nodes[0] = [0.0, 0.0];
                nodes[1] = [ds, 0.0];
                nodes
            }
        };
        let zero = vec![[0.0; 2]; ns + 1];
        Ok(Simulation {
            model,
            fluid,
            options,
            x,
            x_prev: None,
            fp: zero.clone(),
            fp_prev: zero,
            time: 0.0,
            steps: 0,
            newton_iterations: 0,
            factorisations: 0,
            newton_matrix: None,
        })
    }

    /// The current time (dimensionless).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The current node positions `X_0 ... X_N` (units of `L`).
    pub fn nodes(&self) -> &[[f64; 2]] {
        &self.x
    }

    /// The tip node `X_N`.
    pub fn tip(&self) -> [f64; 2] {
        self.x[self.model.ns]
    }

    /// Polymer force densities `F^p` at the nodes.
    pub fn polymer_force(&self) -> &[[f64; 2]] {
        &self.fp
    }

    /// The options it was built with.
    pub fn options(&self) -> &SimulationOptions {
        &self.options
    }

    /// Turns the recording of full shapes in [`Simulation::run`] on or off.
    pub fn record_shapes(&mut self, on: bool) {
        self.options.store_shapes = on;
    }

    /// Newton iterations so far.
    pub fn newton_iterations(&self) -> usize {
        self.newton_iterations
    }

    /// Jacobian factorisations so far (simplified Newton reuses them across steps).
    pub fn factorisations(&self) -> usize {
        self.factorisations
    }

    /// One time step; returns the number of Newton iterations it took.
    pub fn step(&mut self) -> Result<usize> {
        let dt = self.options.dt;
        let n = self.model.ns;
        let bdf2 = self.options.scheme == Scheme::Bdf2 && self.x_prev.is_some();
        let (a0, a1, a2) = if bdf2 { (1.5, -2.0, 0.5) } else { (1.0, -1.0, 0.0) };
        let xp = self.x_prev.as_ref().unwrap_or(&self.x);
        let hist: Vec<[f64; 2]> = self
            .x
            .iter()
            .zip(xp)
            .map(|(u, v)| [a1 * u[0] + a2 * v[0], a1 * u[1] + a2 * v[1]])
            .collect();
        let (beta, lambda) = (self.fluid.beta, self.fluid.lambda);
        let a = lambda * a0 / dt;
        let gamma = beta + (1.0 - beta) / (1.0 + a);
        let hfp: Vec<[f64; 2]> = self
            .fp
            .iter()
            .zip(&self.fp_prev)
            .map(|(u, v)| [a1 * u[0] + a2 * v[0], a1 * u[1] + a2 * v[1]])
            .collect();
        let q: Vec<[f64; 2]> = hfp
            .iter()
            .map(|h| [-(lambda / dt) * h[0] / (1.0 + a), -(lambda / dt) * h[1] / (1.0 + a)])
            .collect();
        let mut x: Vec<[f64; 2]> = if self.x_prev.is_some() {
            self.x
                .iter()
                .zip(xp)
                .map(|(u, v)| [2.0 * u[0] - v[0], 2.0 * u[1] - v[1]])
                .collect()
        } else {
            self.x.clone()
        };
        let sd = StepData {
            alpha0: a0,
            dt,
            hist: &hist,
            gamma,
            q: &q,
        };
        let iterations = self.newton(&mut x, &sd)?;
        let strain = analysis::max_strain(&x);
        if strain > MAX_STRAIN {
            return Err(Error::BlowUp(format!(
                "step {} (t = {:.6e}): a segment strained by {strain:.3} (limit {MAX_STRAIN}); the filament has left the \
                 small-stretch regime of the penalty model (k_s = {:e} too soft for sigma = {}, or an unstable step)",
                self.steps + 1,
                self.time + dt,
                self.options.ks,
                self.model.sigma
            )));
        }
        // polymer force at the new level
        let v = self.model.velocity(&x, &sd);
        let mut fp_new = vec![[0.0; 2]; n + 1];
        for i in 2..=n {
            let cv = self.model.drag(&x, i, v[i]);
            for d in 0..2 {
                fp_new[i][d] = (-(1.0 - beta) * cv[d] - lambda * hfp[i][d] / dt) / (1.0 + a);
            }
        }
        self.fp_prev = std::mem::replace(&mut self.fp, fp_new);
        self.x_prev = Some(std::mem::replace(&mut self.x, x));
        self.steps += 1;
        self.time = self.steps as f64 * dt;
        self.newton_iterations += iterations;
        Ok(iterations)
    }

    /// Factorises the Newton matrix `dG/dX` at `x` (a band matrix, [`BandLu`]).
    fn factorise(&mut self, x: &[[f64; 2]], sd: &StepData) -> Result<()> {
        let m = 2 * (self.model.ns - 1);
        let mut lu = BandLu::zeros(m, 5, 5);
        for (r, c, v) in self.model.jacobian(x, sd).triplets() {
            lu.add(r, c, v);
        }
        lu.factorise()?;
        self.newton_matrix = Some(NewtonMatrix {
            lu,
            key: (sd.alpha0 / sd.dt, sd.gamma),
        });
        self.factorisations += 1;
        Ok(())
    }

    /// Simplified Newton on the step's residual. The first update uses the previous
    /// step's factorisation (its Jacobian is O(dt) old); the Jacobian is then refreshed
    /// once, at that first iterate, and kept for the remaining (chord) updates unless
    /// they contract slowly (update ratio > 1/10, or past the 6th update: a large dt at
    /// the BE-to-BDF2 switch contracts at 0.23 per chord update). A fresh Jacobian every update (full
    /// Newton) takes the same 3.7 updates per step at `N_s = 100`, `sigma = 1.3 sigma0`,
    /// with 3.7 factorisations instead of 1; refreshing only on slow contraction takes 5.4
    /// updates with 0.8 (the stiff penalty rotates with the filament, so an old Jacobian
    /// contracts poorly). Coefficients `(alpha0/dt, gamma)` that changed (the BE start of
    /// BDF2) also force a refresh. Besides the residual test, the iteration stops at the
    /// rounding floor: an update below `1e-12 (1 + |X|)` that no longer reduces the
    /// residual by half (the floor grows like `eps k_s/ds^2`: 2.6e-10 relative at
    /// `N_s = 12`, `dt = 2e-4`, above the default tolerance). NaN anywhere fails the step.
    fn newton(&mut self, x: &mut [[f64; 2]], sd: &StepData) -> Result<usize> {
        let tol = self.options.newton_tol;
        let max_iter = self.options.newton_max_iter;
        let key = (sd.alpha0 / sd.dt, sd.gamma);
        let mut last = f64::INFINITY;
        let mut last_step = f64::INFINITY;
        let mut slow = false;
        for it in 0..max_iter {
            let (g, scale) = self.model.residual(x, sd);
            // a NaN would slip through f64::max
            if g.iter().any(|v| !v.is_finite()) || !scale.is_finite() {
                last = f64::NAN;
                break;
            }
            let res = g.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
            let previous = last;
            last = res / scale;
            if it > 1 && last_step <= 1e-12 * (1.0 + x_max(x)) && last > 0.5 * previous {
                return Ok(it);
            }
            // at least one Newton update: a predictor already inside the tolerance
            // (the transverse forces of a tiny perturbation are far below the force
            // scale) would otherwise be accepted with its O(dt^2) extrapolation error
            if it > 0 && res <= tol * scale {
                return Ok(it);
            }
            if it == 1 || slow || self.newton_matrix.as_ref().is_none_or(|nm| nm.key != key) {
                self.factorise(x, sd)?;
            }
            let mut delta = g;
            self.newton_matrix
                .as_ref()
                .expect("factorised above")
                .lu
                .solve_in_place(&mut delta);
            let mut step = 0.0f64;
            let mut xmax = 0.0f64;
            let mut finite = true;
            for i in 2..=self.model.ns {
                for d in 0..2 {
                    let dv = delta[2 * (i - 2) + d];
                    x[i][d] -= dv;
                    finite &= dv.is_finite();
                    step = step.max(dv.abs());
                    xmax = xmax.max(x[i][d].abs());
                }
            }
            if !finite {
                last_step = f64::NAN;
                break;
            }
            if step <= 1e-14 * (1.0 + xmax) {
                return Ok(it + 1);
            }
            // slow contraction of the chord iteration: refresh at the current iterate
            slow = step > 0.1 * last_step || it >= 6;
            last_step = step;
        }
        Err(no_convergence(
            &format!(
                "simulate Newton step {} (t = {:.6e}, dt = {:e}, ns = {}, sigma = {}, last update {:e}, relative residual)",
                self.steps + 1,
                self.time,
                self.options.dt,
                self.model.ns,
                self.model.sigma,
                last_step
            ),
            max_iter,
            last,
            if self.options.scheme == Scheme::Bdf2 && self.x_prev.is_some() {
                "BDF2 extrapolation 2X^n - X^(n-1)"
            } else {
                "previous state X^n"
            },
        ))
    }

    /// Steps to `t_end` (rounded to whole steps), recording the state at the start and
    /// every `sample_every` steps (and at the end).
    pub fn run(&mut self, t_end: f64, sample_every: usize) -> Result<Trajectory> {
        self.run_observed(t_end, sample_every, &Silent)
    }

    /// [`Simulation::run`], reporting every [`PROGRESS_EVERY`] time steps to `progress`.
    pub fn run_observed(&mut self, t_end: f64, sample_every: usize, progress: &dyn Progress) -> Result<Trajectory> {
        finite("t_end", t_end)?;
        if t_end < self.time {
            return Err(Error::InvalidParameter {
                name: "t_end",
                value: t_end,
                reason: format!("must not precede the current time {}", self.time),
            });
        }
        if sample_every == 0 {
            return Err(Error::InvalidParameter {
                name: "sample_every",
                value: 0.0,
                reason: "at least 1".into(),
            });
        }
        let steps = ((t_end - self.time) / self.options.dt).round() as usize;
        let store = self.options.store_shapes;
        let mut tr = Trajectory {
            times: vec![self.time],
            tip: vec![self.tip()],
            shapes: store.then(|| vec![self.x.clone()]),
            newton_iterations: 0,
            factorisations: 0,
            steps: 0,
        };
        let factorisations_before = self.factorisations;
        for k in 1..=steps {
            tr.newton_iterations += self.step()?;
            tr.steps += 1;
            if k % PROGRESS_EVERY == 0 {
                progress.advance(PROGRESS_EVERY as u64);
            }
            if k % sample_every == 0 || k == steps {
                tr.times.push(self.time);
                tr.tip.push(self.tip());
                if let Some(s) = tr.shapes.as_mut() {
                    s.push(self.x.clone());
                }
            }
        }
        progress.advance((steps % PROGRESS_EVERY) as u64);
        tr.factorisations = self.factorisations - factorisations_before;
        Ok(tr)
    }
}
