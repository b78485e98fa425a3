//! Critical points of the viscous spectrum, for any method.
//!
//! - **Hopf point**: a conjugate pair crosses `Re eta = 0`; there `eta = i omega`.
//! - **Exceptional point**: two real eigenvalues merge into a complex pair (or a pair
//!   splits into two reals); the eigenvalue is double and defective there.
//! - **Real crossing** ([`crossing`]): a real eigenvalue passes through 0 (divergence),
//!   how a pinned filament first loses stability. The rigid mode `eta = 0` of a pinned
//!   base is removed from every spectrum before the scan looks for events.
//! - `d eta / d sigma = a + b i` at each Hopf point (paper eq. linearization_etaV).
//!
//! A scan over a sigma grid finds where such events happen (a sign change of the real
//! part of a pair; a complex eigenvalue whose nearest neighbour one step earlier was
//! real, or the reverse). Each event is then polished by solving its defining equation
//! with the method itself ([`polish_hopf`], [`polish_exceptional`]): for matrix methods
//! `Re eta(sigma) = 0` by Newton with `eta'` from [`Method::eigenvalue_near`], and
//! `(eta_1 - eta_2)^2 = 0` by safeguarded secant. The squared gap is used because
//! it is analytic through the exceptional point and well conditioned (`O(eps)` error),
//! while each eigenvalue alone is only `O(sqrt eps)` accurate there. A method with a
//! characteristic function ([`Method::characteristic`], shooting) is polished by direct
//! Newton on `D(i omega, sigma) = 0` and `D = D_eta = 0` instead. This module owns every
//! polishing strategy and the types of the critical points; the methods know nothing of them.

pub mod crossing;

pub use crossing::polish_real_crossing;

use crate::accuracy;
use crate::budget::{Progress, Silent, TimeLimit};
use crate::methods::{Characteristic, Convergence, Method, MethodKind};
use crate::problem::{
    finite, fmt_number, no_convergence, validate_sigma, validate_sigma_range, Error, Problem, Result,
};
use crate::roots::{newton2, Newton2Options, Residual2};
use crate::spectrum::{is_real, serialize_complex};
use num_complex::Complex64 as C64;
use rayon::prelude::*;
use serde::Serialize;

/// The paper's printed Hopf points as Newton seeds `(sigma, omega)`: sigma0 ~ 37.7
/// with eta_v ~ ±191 i (Sec. 3.2) and the second crossing at 174.6, whose frequency
/// the paper does not print (~1508, from every method's scan).
pub const HOPF_SEEDS: [(f64, f64); 2] = [(37.7, 191.0), (174.6, 1508.0)];

/// The exceptional points below 200 as seeds `(sigma, eta)`: Beck's flutter load
/// ~20.05 with the double eigenvalue ~ -121, and the second merger near 127.8.
pub const EXCEPTIONAL_SEEDS: [(f64, f64); 2] = [(20.05, -121.0), (127.8, -1373.1)];

/// A Hopf point: `eta = ±i omega` at `sigma`, with `d eta/d sigma` there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HopfPoint {
    /// The critical force `sigma` (dimensionless: `Gamma L^2 / k_b`).
    pub sigma: f64,
    /// The angular frequency `omega > 0` of the crossing pair (time in the viscous unit `L^4 (xi_s + xi_p) / k_b`).
    pub omega: f64,
    /// `d eta / d sigma = a + b i` of the upper member (`a > 0`: the pair goes unstable).
    #[serde(serialize_with = "serialize_complex")]
    pub deta_dsigma: C64,
    /// Absolute error estimate of `sigma` (see [`estimate_errors`]); `None` until estimated.
    pub sigma_error: Option<f64>,
    /// Absolute error estimate of `omega`; `None` until estimated.
    pub omega_error: Option<f64>,
    /// Absolute error estimate of `d eta / d sigma` (the modulus of its complex
    /// error): a matrix method's difference from its companion resolution plus its
    /// distance from the slope of the eigenvalue along sigma ([`estimate_errors`]);
    /// `None` for shooting, whose quotient `-D_sigma / D_eta` at the polished point
    /// has no estimate of its own, and where the estimate could not be formed.
    pub deta_error: Option<f64>,
    /// How `deta_dsigma` was obtained.
    pub deta_source: SlopeSource,
}

/// How a Hopf point's `d eta / d sigma` was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SlopeSource {
    /// `-D_sigma / D_eta` of the characteristic function at the polished point
    /// (shooting).
    Characteristic,
    /// The two-sided Rayleigh quotient `w^H A_1 v / w^H B v` of the eigenvectors at
    /// the polished point (a matrix method's polish).
    RayleighQuotient,
    /// Fourth-order central differences of the eigenvalue along sigma: a matrix
    /// method's slope where its estimate is below the quotient's ([`estimate_errors`]).
    EigenvalueDifferences,
}

impl SlopeSource {
    /// The name as in the JSON.
    pub fn name(self) -> &'static str {
        match self {
            SlopeSource::Characteristic => "characteristic",
            SlopeSource::RayleighQuotient => "rayleigh_quotient",
            SlopeSource::EigenvalueDifferences => "eigenvalue_differences",
        }
    }
}

/// Direction of an exceptional point as sigma increases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Merge {
    /// Two real eigenvalues become a complex pair.
    RealToComplex,
    /// A complex pair becomes two real eigenvalues.
    ComplexToReal,
}

impl Merge {
    /// The name as in the JSON (`real_to_complex`, `complex_to_real`).
    pub fn name(self) -> &'static str {
        match self {
            Merge::RealToComplex => "real_to_complex",
            Merge::ComplexToReal => "complex_to_real",
        }
    }
}

impl std::fmt::Display for Merge {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Most grid points a scan takes (a step of 1e-300 would ask for more points than
/// memory holds; 1e5 points of the default range is a step of 2e-3; 1e5 cheb spectra
/// take ~30 s).
pub const MAX_SCAN_POINTS: f64 = 1e5;

/// An exceptional point: a double real eigenvalue `eta` at `sigma`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ExceptionalPoint {
    /// The force `sigma` at which the pair merges.
    pub sigma: f64,
    /// The double real eigenvalue there.
    pub eta: f64,
    /// Which way the pair goes as `sigma` increases.
    pub merge: Merge,
    /// Absolute error estimate of `sigma` (discretisation plus the polish's measured noise); `None` if none could be had.
    pub sigma_error: Option<f64>,
    /// Absolute error estimate of `eta`.
    pub eta_error: Option<f64>,
}

/// A real crossing: a real eigenvalue passes through 0 at `sigma` with slope
/// `d eta/d sigma` (divergence when positive).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RealCrossing {
    /// The force at which the real eigenvalue passes through 0.
    pub sigma: f64,
    /// Its slope `d eta / d sigma` there.
    pub deta_dsigma: f64,
    /// Absolute error estimate of `sigma`; `None` until estimated.
    pub sigma_error: Option<f64>,
}

/// How the scan looks for events. `#[non_exhaustive]`: start from
/// [`ScanOptions::default`] (the paper's range [0, 200], step 1, 8 eigenvalues) and
/// change it with the `with_*` methods.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ScanOptions {
    /// Lower end of the force range scanned (>= 0).
    pub sigma_min: f64,
    /// Upper end of the force range scanned (<= 1e4).
    pub sigma_max: f64,
    /// Grid step; a step whose events do not account for the change in the number of
    /// eigenvalues with `Re eta > 0` across it is cut finer (and listed unpolished
    /// where that does not settle it).
    pub step: f64,
    /// Eigenvalues followed at each grid point, at least (events among the leading
    /// `count - 2` are reported; the last two guard the window's edge): the search
    /// widens it to the number with `Re eta > 0` plus three where a grid point needs more.
    pub count: usize,
    /// Bounds the scan and its polish, estimated as twice the scan's own estimate (its
    /// points' spectra, a tracked point at a fraction of one; the polish and the CLI's
    /// error estimate at a companion resolution add about as much).
    pub time_limit: TimeLimit,
}

impl ScanOptions {
    /// The force range `[sigma_min, sigma_max]` scanned (checked when the scan starts).
    pub fn with_range(mut self, sigma_min: f64, sigma_max: f64) -> Self {
        (self.sigma_min, self.sigma_max) = (sigma_min, sigma_max);
        self
    }
    /// The grid step in sigma.
    pub fn with_step(mut self, step: f64) -> Self {
        self.step = step;
        self
    }
    /// The eigenvalues followed at each grid point.
    pub fn with_count(mut self, count: usize) -> Self {
        self.count = count;
        self
    }
    /// The bound on the scan's estimated time ([`TimeLimit::NONE`] opts out).
    pub fn with_time_limit(mut self, time_limit: TimeLimit) -> Self {
        self.time_limit = time_limit;
        self
    }
}

impl Default for ScanOptions {
    fn default() -> Self {
        ScanOptions {
            sigma_min: 0.0,
            sigma_max: 200.0,
            step: 1.0,
            count: 8,
            time_limit: TimeLimit::DEFAULT,
        }
    }
}

/// Every critical point a method finds in a range.
#[derive(Debug, Clone, Serialize)]
pub struct CriticalPoints {
    /// The operator (base condition and load).
    pub problem: Problem,
    /// The method's name (`--method`).
    pub method: String,
    /// Its resolution, `None` for shooting.
    pub n: Option<usize>,
    /// Hopf points, ascending in sigma.
    pub hopf: Vec<HopfPoint>,
    /// Exceptional points, ascending in sigma.
    pub exceptional: Vec<ExceptionalPoint>,
    /// Real crossings (divergence), ascending in sigma; the rigid mode of a pinned base is left out.
    pub real_crossings: Vec<RealCrossing>,
    /// Events the scan saw but could not polish even on a 64 times finer grid.
    pub unpolished: Vec<UnpolishedEvent>,
    /// Lower end of the range scanned.
    pub sigma_min: f64,
    /// Upper end of the range scanned.
    pub sigma_max: f64,
    /// The scan's grid step.
    pub scan_step: f64,
    /// Eigenvalues followed at each grid point ([`ScanOptions::count`], widened where
    /// the range needs more); the
    /// re-polish of an exceptional point searches as many for the merging pair
    /// ([`CriticalPoints::merge_count`]).
    pub count: usize,
    /// How the error estimates were obtained.
    pub error_estimate: String,
    /// How `n` was chosen where the method's default could not list the scan's
    /// eigenvalues and [`find_critical_for`] chose it (absent otherwise: the default
    /// or the user's `--n`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resolution_choice: Option<String>,
}

/// The Hopf point near the seed `(sigma, omega)`, polished with the method's own
/// equations: direct Newton on the characteristic function where the method has one
/// ([`hopf_on_characteristic`]), Newton on `Re eta(sigma) = 0` along
/// [`Method::eigenvalue_near`] otherwise ([`polish_hopf_by_tracking`]).
pub fn polish_hopf(method: &dyn Method, sigma: f64, omega: f64) -> Result<HopfPoint> {
    match method.characteristic() {
        Some(d) => hopf_on_characteristic(d, sigma, omega),
        None => polish_hopf_by_tracking(method, sigma, omega),
    }
}

/// The exceptional point in a sigma bracket near the real eigenvalue `eta`: direct
/// Newton on `D = D_eta = 0` from the bracket's midpoint where the method has a
/// characteristic function ([`exceptional_on_characteristic`]), the squared gap of the
/// nearest pair among the `count` leading eigenvalues otherwise
/// ([`polish_exceptional_by_discriminant`]).
pub fn polish_exceptional(
    method: &dyn Method,
    bracket: (f64, f64),
    eta: f64,
    count: usize,
) -> Result<ExceptionalPoint> {
    match method.characteristic() {
        Some(d) => exceptional_on_characteristic(d, 0.5 * (bracket.0 + bracket.1), eta),
        None => polish_exceptional_by_discriminant(method, bracket, eta, count),
    }
}

/// The Hopf point near the seed by Newton on `Re, Im D(i omega, sigma) = 0`
/// (`d/d sigma = D_sigma`, `d/d omega = i D_eta`); the errors are the rounding
/// bounds `|J^-1| roundoff(D)` plus the last step.
pub fn hopf_on_characteristic(ch: &dyn Characteristic, sigma_seed: f64, omega_seed: f64) -> Result<HopfPoint> {
    validate_sigma(sigma_seed)?;
    finite("omega", omega_seed)?;
    let what = "Hopf Newton on D(i omega, sigma) = 0";
    let evaluations = std::cell::Cell::new(0);
    let residual = |x: [f64; 2]| -> Result<Residual2> {
        evaluations.set(evaluations.get() + 1);
        let start = || format!("sigma = {sigma_seed}, omega = {omega_seed}");
        iterate_in_range(what, x[0], evaluations.get() - 1, start)?;
        let d = ch.first_derivatives(C64::new(0.0, x[1]), x[0])?;
        let i_de = C64::i() * d.d_eta;
        Ok((
            [d.d.re, d.d.im],
            [[d.d_sigma.re, i_de.re], [d.d_sigma.im, i_de.im]],
            [d.roundoff, d.roundoff],
        ))
    };
    let options = Newton2Options {
        tolerance: ch.tolerance(),
        max_iterations: ch.max_iterations(),
        stop_at_noise: false,
        stagnation: 0.0,
    };
    let solution = newton2([sigma_seed, omega_seed], options, what, residual)?;
    let [sigma, omega] = solution.x;
    let d = ch.first_derivatives(C64::new(0.0, omega), sigma)?;
    Ok(HopfPoint {
        sigma,
        omega,
        deta_dsigma: -d.d_sigma / d.d_eta,
        sigma_error: Some(solution.uncertainty[0]),
        omega_error: Some(solution.uncertainty[1]),
        deta_error: None,
        deta_source: SlopeSource::Characteristic,
    })
}

/// The exceptional point near the seed: `D = D_eta = 0` for real `(eta, sigma)` by
/// Newton (at ten times the characteristic's tolerance: the system is solved at a
/// double root, where `D_eta` itself carries the rounding of `D`). Which way the pair
/// goes follows from `D` near the double root, `D ~ D_sigma (sigma - sigma*) +
/// D_eta_eta (eta - eta*)^2 / 2`: the two roots are real below `sigma*` exactly
/// when `D_sigma / D_eta_eta > 0`.
pub fn exceptional_on_characteristic(
    ch: &dyn Characteristic,
    sigma_seed: f64,
    eta_seed: f64,
) -> Result<ExceptionalPoint> {
    validate_sigma(sigma_seed)?;
    finite("eta", eta_seed)?;
    let what = "exceptional-point Newton on D = D_eta = 0";
    let evaluations = std::cell::Cell::new(0);
    let residual = |x: [f64; 2]| -> Result<Residual2> {
        evaluations.set(evaluations.get() + 1);
        let start = || format!("sigma = {sigma_seed}, eta = {eta_seed}");
        iterate_in_range(what, x[1], evaluations.get() - 1, start)?;
        let d = ch.derivatives(C64::new(x[0], 0.0), x[1])?;
        Ok((
            [d.d.re, d.d_eta.re],
            [[d.d_eta.re, d.d_sigma.re], [d.d_eta_eta.re, d.d_eta_sigma.re]],
            [d.roundoff, d.roundoff_eta],
        ))
    };
    let options = Newton2Options {
        tolerance: 10.0 * ch.tolerance(),
        max_iterations: ch.max_iterations(),
        stop_at_noise: false,
        stagnation: 0.0,
    };
    let solution = newton2([eta_seed, sigma_seed], options, what, residual)?;
    let [eta, sigma] = solution.x;
    let d = ch.derivatives(C64::new(eta, 0.0), sigma)?;
    let merge = if (d.d_sigma * d.d_eta_eta.conj()).re > 0.0 {
        Merge::RealToComplex
    } else {
        Merge::ComplexToReal
    };
    Ok(ExceptionalPoint {
        sigma,
        eta,
        merge,
        sigma_error: Some(solution.uncertainty[1]),
        eta_error: Some(solution.uncertainty[0]),
    })
}

/// A Newton iterate outside the force range `[0, 1e4]`: a seed too far from the point
/// (a coarse scan step) or a method too coarse or noisy for it sends Newton there, a
/// failure to converge (exit 1, and the scan cuts its step finer), not the caller's
/// bad input (the seed itself is validated as input).
fn iterate_in_range(what: &str, sigma: f64, iterations: usize, start: impl FnOnce() -> String) -> Result<()> {
    if validate_sigma(sigma).is_ok() {
        return Ok(());
    }
    Err(no_convergence(
        &format!("{what} (the iterate left the force range [0, 1e4])"),
        iterations,
        f64::NAN,
        format!("{}; iterate sigma = {sigma}", start()),
    ))
}

/// Newton on `Re eta(sigma) = 0`, following the eigenvalue near `i omega_seed`.
/// Stops when the step is at roundoff (1e-14 relative) or, at a method's noise floor,
/// when the step stops shrinking while already below 1e-4 relative (fd2 past its
/// floor, N ~ 25600, carries noise ~1e-6 relative).
pub fn polish_hopf_by_tracking(method: &dyn Method, sigma_seed: f64, omega_seed: f64) -> Result<HopfPoint> {
    const MAX_ITERATIONS: usize = 40;
    let mut sigma = sigma_seed;
    let mut guess = C64::new(0.0, omega_seed);
    let mut previous = f64::INFINITY;
    for it in 1..=MAX_ITERATIONS {
        let t = method.eigenvalue_near(sigma, guess)?;
        let slope = t.deta_dsigma.re;
        if slope == 0.0 || !slope.is_finite() {
            return Err(no_convergence(
                "Hopf Newton (Re eta' = 0)",
                it,
                t.eta.re,
                format!("sigma = {sigma_seed}"),
            ));
        }
        let step = t.eta.re / slope;
        sigma -= step;
        iterate_in_range("Hopf Newton on Re eta(sigma)", sigma, it, || {
            format!("sigma = {sigma_seed}, omega = {omega_seed}")
        })?;
        guess = t.eta - t.deta_dsigma * step;
        let scale = sigma.abs().max(1.0);
        let converged = step.abs() <= 1e-14 * scale;
        let stagnated = step.abs() <= 1e-4 * scale && step.abs() >= 0.5 * previous;
        if converged || stagnated {
            // Converged, the last step is at roundoff and Newton's own linear
            // prediction `eta - eta' step` is the eigenvalue at the new sigma to
            // O(step^2) ~ 1e-26 relative, so no further solve is needed (a fifth of a
            // cheb polish). At a noise floor the step is the size of the noise: the
            // point is solved again there, and the step kept as an error term
            // (estimate_errors adds the discretisation estimate).
            let (eta, deta) = if converged {
                (guess, t.deta_dsigma)
            } else {
                let t = method.eigenvalue_near(sigma, guess)?;
                (t.eta, t.deta_dsigma)
            };
            let noise = if converged { None } else { Some(step.abs()) };
            return Ok(HopfPoint {
                sigma,
                omega: eta.im.abs(),
                deta_dsigma: if eta.im < 0.0 { deta.conj() } else { deta },
                sigma_error: noise,
                omega_error: noise.map(|n| n * deta.im.abs()),
                deta_error: None,
                deta_source: SlopeSource::RayleighQuotient,
            });
        }
        previous = step.abs();
    }
    Err(no_convergence(
        "Hopf Newton on Re eta(sigma)",
        MAX_ITERATIONS,
        previous,
        format!("sigma = {sigma_seed}, omega = {omega_seed}"),
    ))
}

/// The two eigenvalues of the method's spectrum nearest `eta` ([`Method::values_near`]:
/// fd's block shift-invert, whose start vectors depend on `(sigma, eta)` so that
/// `noise_at_root`'s five samples scatter with its error, see
/// `FiniteDifference::block_near`).
fn nearest_pair(method: &dyn Method, sigma: f64, eta: f64, count: usize) -> Result<(C64, C64)> {
    match method.values_near(sigma, eta, 2, count)?.as_slice() {
        [a, b, ..] => Ok((*a, *b)),
        v => Err(Error::TooManyEigenvalues {
            method: method.name(),
            requested: 2,
            available: v.len(),
        }),
    }
}

/// `(eta_1 - eta_2)^2 = 0` on a bracket by the Illinois variant of regula falsi,
/// with a bisection step whenever the bracket fails to halve (so it always
/// terminates, also on a method's noise floor). Stops when the bracket is below
/// 1e-12 relative or the squared gap is below the noise of the pair (1e-12 |eta|^2:
/// the eigenvalues of the finest fd2 carry ~1e-7 relative discretisation error but
/// their gap is far smoother).
pub fn polish_exceptional_by_discriminant(
    method: &dyn Method,
    bracket: (f64, f64),
    eta_guess: f64,
    count: usize,
) -> Result<ExceptionalPoint> {
    let gap2 = |sigma: f64, eta: f64| -> Result<(f64, f64)> {
        let (a, b) = nearest_pair(method, sigma, eta, count)?;
        Ok((((a - b) * (a - b)).re, 0.5 * (a + b).re))
    };
    let (lo, hi) = bracket;
    let (f_lo, e_lo) = gap2(lo, eta_guess)?;
    let (f_hi, e_hi) = gap2(hi, eta_guess)?;
    if f_lo * f_hi > 0.0 {
        return Err(no_convergence(
            "exceptional point: the squared gap does not change sign on the bracket",
            0,
            f_lo,
            format!("[{lo}, {hi}]"),
        ));
    }
    let merge = if f_lo > 0.0 {
        Merge::RealToComplex
    } else {
        Merge::ComplexToReal
    };
    let mut eta = 0.5 * (e_lo + e_hi);
    let (sigma, (gap, eta)) = crate::roots::illinois(
        |sigma| {
            let (f, e) = gap2(sigma, eta)?;
            eta = e;
            Ok((f, (f, e)))
        },
        (lo, hi),
        (f_lo, f_hi),
        1e-12,
        |f, &(_, e)| f.abs() <= 1e-12 * e * e,
        "exceptional point (regula falsi on the squared gap)",
    )?;
    // A sign change seen only between the bracket's ends, because at the far end the
    // pair nearest the guess is another pair, draws the regula falsi onto that end with
    // the squared gap of the near end's pair, of the order of |eta|^2: `critical
    // --step 50` listed such a "point" at the grid point sigma = 100 (eta = 1160, the
    // real part of a pair that merges nowhere near). A merging pair's squared gap falls
    // to its noise (the stopping test's 1e-12 |eta|^2) before the iterate reaches an end.
    let at_end = (sigma - lo).abs().min((sigma - hi).abs()) <= 1e-9 * sigma.abs().max(1.0);
    if at_end && gap.abs() > 1e-6 * eta * eta {
        return Err(no_convergence(
            "exceptional point: the squared gap changes sign only between the bracket's ends (another pair \
             nearest the guess at one end), not at a merging pair",
            0,
            gap,
            format!("[{lo}, {hi}], ending at sigma = {sigma}"),
        ));
    }
    let at_root = noise_at_root(&gap2, sigma, eta)?;
    // The parabola's root averages the noise of five samples; where the regula falsi
    // stopped on a zero of the noise away from it, their distance is error too.
    let distance = at_root.root_distance;
    Ok(ExceptionalPoint {
        sigma: at_root.sigma,
        eta: at_root.eta,
        merge,
        sigma_error: Some(at_root.sigma_noise + distance),
        eta_error: Some(at_root.eta_noise + distance * at_root.eta_slope.abs()),
    })
}

/// The exceptional point re-read from five samples about a root, with the noise on it.
struct AtRoot {
    /// The root of the squared gap's least-squares parabola (the polished root where
    /// the parabola's lies outside the samples).
    sigma: f64,
    /// The distance from the polished root to the parabola's.
    root_distance: f64,
    /// The pair's mean on its least-squares parabola at that root.
    eta: f64,
    /// `d eta / d sigma` of the mean's parabola there.
    eta_slope: f64,
    /// Twice the gap's RMS scatter about its parabola, mapped to sigma by the slope.
    sigma_noise: f64,
    /// Twice the mean's RMS scatter about its parabola.
    eta_noise: f64,
}

/// The noise a method's eigenvalues put on the exceptional point. The squared gap
/// and the pair's mean are smooth on `sigma* ± 2e-5 sigma*`, so the scatter of five
/// samples about their least-squares parabolas is rounding noise: for matrix methods it
/// grows like `eps ||A||` (~N^4 for finite differences), the conditioning of a nearly
/// defective pair. The parabolas' root is the point with that noise averaged (fd2
/// N = 6400 at 20.05: a regula falsi stopped 2.8e-5 from the reference on a zero of the
/// noise, with a scatter of 3.9e-6). Parabolas, not lines: the gap's curvature biases a
/// line's root by `c2 2 delta^2 / c1` (7e-10 for cheb at 20.05, 300 times its error).
fn noise_at_root<F>(gap2: &F, sigma: f64, eta: f64) -> Result<AtRoot>
where
    F: Fn(f64, f64) -> Result<(f64, f64)>,
{
    let delta = 1e-5 * sigma.abs().max(1.0);
    let samples = (-2..=2)
        .map(|j| gap2(sigma + j as f64 * delta, eta))
        .collect::<Result<Vec<_>>>()?;
    let gap = SymmetricParabola::fit(samples.iter().map(|s| s.0));
    let mean = SymmetricParabola::fit(samples.iter().map(|s| s.1));
    // The parabola's root nearest the polished one, by two Newton steps from 0 (in
    // units of delta).
    let mut j = 0.0;
    for _ in 0..2 {
        j -= gap.value(j) / gap.slope(j);
    }
    if !j.is_finite() {
        return Err(no_convergence("exceptional point noise fit", 0, f64::NAN, sigma));
    }
    // A root outside the samples' span would be an extrapolation: the polished one
    // stays, and the distance to the parabola's root is still counted as error.
    let j_root = if j.abs() <= 2.0 { j } else { 0.0 };
    let slope = gap.slope(j_root) / delta;
    Ok(AtRoot {
        sigma: sigma + j_root * delta,
        root_distance: j.abs() * delta,
        eta: mean.value(j_root),
        eta_slope: mean.slope(j_root) / delta,
        sigma_noise: 2.0 * gap.residual_std / slope.abs(),
        eta_noise: 2.0 * mean.residual_std,
    })
}

/// The least-squares parabola through samples at `j = -2, ..., 2`, in the orthogonal
/// basis `1, j, j^2 - 2`, and the RMS of its residuals (2 degrees of freedom).
struct SymmetricParabola {
    c0: f64,
    c1: f64,
    c2: f64,
    residual_std: f64,
}

impl SymmetricParabola {
    fn fit(ys: impl Iterator<Item = f64>) -> Self {
        let ys: Vec<f64> = ys.collect();
        let js = [-2.0, -1.0, 0.0, 1.0, 2.0];
        let c0 = ys.iter().sum::<f64>() / 5.0;
        let c1 = js.iter().zip(&ys).map(|(j, y)| j * y).sum::<f64>() / 10.0;
        let c2 = js.iter().zip(&ys).map(|(j, y)| (j * j - 2.0) * y).sum::<f64>() / 14.0;
        let mut fit = SymmetricParabola {
            c0,
            c1,
            c2,
            residual_std: 0.0,
        };
        let ss: f64 = js.iter().zip(&ys).map(|(&j, y)| (y - fit.value(j)).powi(2)).sum();
        fit.residual_std = (ss / 2.0).sqrt();
        fit
    }
    fn value(&self, j: f64) -> f64 {
        self.c0 + self.c1 * j + self.c2 * (j * j - 2.0)
    }
    fn slope(&self, j: f64) -> f64 {
        self.c1 + 2.0 * self.c2 * j
    }
}

/// The grid step a scan of `[lo, hi]` takes for the `step` asked: that step, or the
/// range's width where the step is wider (a range narrower than the default step of 1
/// is scanned as one interval); at most [`MAX_SCAN_POINTS`] steps.
fn scan_step(lo: f64, hi: f64, step: f64) -> Result<f64> {
    // The bound is computed, and its last bits are noise (1e-7 came out as
    // 1.0000000000005116e-7): it is met to 1e-9 relative and shown rounded up to four
    // significant digits, so that the value shown is accepted.
    let smallest = (hi - lo) / MAX_SCAN_POINTS * (1.0 - 1e-9);
    if !(step.is_finite() && step >= smallest) {
        let unit = 10f64.powi(smallest.log10().floor() as i32 - 3);
        let up = (smallest / unit).ceil() * unit;
        let shown = format!("{up:.3e}").parse::<f64>().unwrap_or(up);
        return Err(Error::InvalidParameter {
            name: "step",
            value: step,
            reason: format!(
                "must be at least {} (the range in at most {MAX_SCAN_POINTS:e} steps)",
                fmt_number(shown)
            ),
        });
    }
    Ok(step.min(hi - lo))
}

/// A method's leading spectra on a uniform sigma grid: the one scan behind the
/// critical-point search, the figures of the viscous spectrum and the claims about it.
#[derive(Debug, Clone)]
pub struct SpectrumScan {
    /// The method's name (`--method`).
    pub method: String,
    /// Its resolution, `None` for shooting.
    pub n: Option<usize>,
    /// The grid `lo, lo + step, ..., hi` (the last step may be shorter).
    pub sigmas: Vec<f64>,
    /// The `count` leading eigenvalues at each grid point ([`crate::spectrum`] order).
    pub eigenvalues: Vec<Vec<C64>>,
    /// That `count` (the critical-point search's may exceed the one asked for: it
    /// widens it to hold every value with `Re eta > 0` and the next to cross).
    pub count: usize,
}

impl SpectrumScan {
    /// Computes the `count` leading eigenvalues at every grid point of `[lo, hi]`,
    /// refusing a scan estimated past [`TimeLimit::DEFAULT`].
    pub fn compute(method: &dyn Method, range: (f64, f64), step: f64, count: usize) -> Result<SpectrumScan> {
        Self::compute_within(method, range, step, count, TimeLimit::DEFAULT, &Silent)
    }

    /// [`SpectrumScan::compute`] under `limit` (estimated from one spectrum, timed at
    /// the top of the range, times the grid points), reporting each spectrum to `progress`.
    pub fn compute_within(
        method: &dyn Method,
        range: (f64, f64),
        step: f64,
        count: usize,
        limit: TimeLimit,
        progress: &dyn Progress,
    ) -> Result<SpectrumScan> {
        Self::compute_inner(method, range, step, count, (limit, 1.0), false, progress)
    }

    /// The scan; `factor` times its estimate is what `limit` bounds (the critical-point
    /// search polishes each event with a few spectra more). With `widen`, `count` is
    /// raised until the top of the range lists what [`count_for_window`] asks for.
    #[allow(clippy::too_many_arguments)]
    fn compute_inner(
        method: &dyn Method,
        (lo, hi): (f64, f64),
        step: f64,
        mut count: usize,
        (limit, factor): (TimeLimit, f64),
        widen: bool,
        progress: &dyn Progress,
    ) -> Result<SpectrumScan> {
        let (lo, hi) = validate_sigma_range(lo, hi)?;
        let step = scan_step(lo, hi, step)?;
        let steps = ((hi - lo) / step).ceil() as usize;
        let sigmas: Vec<f64> = (0..=steps).map(|i| (lo + i as f64 * step).min(hi)).collect();
        progress.plan(sigmas.len() as u64);
        // The top of the range first, timed (shooting's spectrum is dearest there): the
        // estimate of the whole scan before it starts.
        let asked = count;
        let mut widenings = 0;
        let (top, mut each) = loop {
            widenings += 1;
            let clock = std::time::Instant::now();
            let top = method.spectrum(hi, count)?.eigenvalues;
            let each = clock.elapsed().as_secs_f64();
            // Raised to what the top needs (after a doubling, where every value listed
            // had Re eta > 0, lowered to it again), never below the count asked for.
            match count_for_window(&top, method.problem().has_rigid_mode()) {
                _ if !widen || widenings > 8 => break (top, each),
                Some(needed) if needed.max(asked) != count => count = needed.max(asked),
                None if count < MAX_SCAN_COUNT => count = (2 * count).min(MAX_SCAN_COUNT),
                _ => break (top, each),
            }
        };
        progress.advance(1);
        // The polish takes `factor - 1` times the scan's own time. It was modelled as
        // that many full spectra per grid point, also where the scan follows its
        // eigenvalues for a fraction of one: fd2's `critical --load distributed
        // --sigma-max 1000` was refused as ~417 s and takes 15 s. Measured for fd4 and
        // fd2 on both loads over [0, 200] and [0, 1000] (default N, 2026-12-24), the
        // scan with its polish took 0.10-0.37 of one spectrum per point; this model
        // says 0.6.
        let mut estimate = factor * method.scan_estimate(sigmas.len(), each);
        if limit.seconds().is_some_and(|bound| estimate > bound) {
            // The process's first spectrum of this size also pays for its cold start
            // (fd2 at N = 6400: 0.32 s against 0.09 s once warm): timed once more before
            // the scan is refused.
            let clock = std::time::Instant::now();
            method.spectrum(hi, count)?;
            each = each.min(clock.elapsed().as_secs_f64());
            estimate = factor * method.scan_estimate(sigmas.len(), each);
        }
        limit.check(
            estimate,
            "step",
            step,
            &format!(
                "{} spectra of {}{} (~{estimate:.2} s){}",
                sigmas.len(),
                method.name(),
                method.resolution().map_or(String::new(), |n| format!(" at N = {n}")),
                if factor > 1.0 {
                    ", and as much again to polish"
                } else {
                    ""
                }
            ),
            "raise --step, lower --n or narrow the range",
        )?;
        let mut eigenvalues = method.scan(&sigmas[..sigmas.len() - 1], count, progress)?;
        eigenvalues.push(top);
        Ok(SpectrumScan {
            method: method.name().to_string(),
            n: method.resolution(),
            sigmas,
            eigenvalues,
            count,
        })
    }

    /// `(sigma, eigenvalues)` along the grid.
    pub fn points(&self) -> impl Iterator<Item = (f64, &[C64])> {
        self.sigmas
            .iter()
            .copied()
            .zip(self.eigenvalues.iter().map(Vec::as_slice))
    }
}

/// An event seen between two grid points, before polishing.
#[derive(Debug, Clone, Copy)]
enum Event {
    Hopf { sigma: f64, omega: f64 },
    Exceptional { bracket: (f64, f64), eta: f64 },
    RealCrossing { bracket: (f64, f64) },
}

/// The listed values without the rigid mode (the value nearest 0) when `rigid`.
fn without_rigid_mode(values: &[C64], rigid: bool) -> Vec<C64> {
    let mut v = values.to_vec();
    if rigid {
        if let Some(k) = (0..v.len()).min_by(|&a, &b| v[a].norm().total_cmp(&v[b].norm())) {
            v.remove(k);
        }
    }
    v
}

/// The events between two consecutive spectra, and whether they account for the
/// change of the unstable count between them ([`unstable_count`]): a Hopf point moves
/// a pair across `Re eta = 0` (`+-2`), a real crossing one value (`+-1`), an
/// exceptional point none. A step too coarse for its events (an exceptional point and
/// the Hopf point of the pair it forms in one step: `critical --step 100` found
/// neither Hopf point of [0, 200]) fails the test, and is cut finer.
struct StepEvents {
    events: Vec<Event>,
    /// `(change, explained)` where the events do not account for the change.
    unaccounted: Option<(i64, i64)>,
}

/// How many of the first `watched` values (both members of a pair) have
/// `Re eta > 0`; `None` where all of them do (more may lie beyond the window).
fn unstable_count(values: &[C64], watched: usize) -> Option<i64> {
    unstable_among(&values[..watched.min(values.len())]).map(|n| n as i64)
}

/// How many of `values` have `Re eta > 0`; `None` where all of them do.
fn unstable_among(values: &[C64]) -> Option<usize> {
    let unstable = values.iter().filter(|z| z.re > 0.0).count();
    (unstable < values.len()).then_some(unstable)
}

/// Values a critical-point scan lists beyond those with `Re eta > 0`: the next to
/// cross (a real value, or the upper member of a pair, which the leading order lists
/// first; `events_between` watches upper members), and the two of the guard band below
/// the watched window (`count - 2`). A pair that crosses within a step fills the
/// window at its far end, which then asks for more ([`find_critical_observed`]).
const STABLE_MARGIN: usize = 3;

/// The most values a critical-point scan widens its count to (beyond, the method is
/// asked for what it lists and says what it resolves).
const MAX_SCAN_COUNT: usize = 64;

/// The count of leading values a critical-point scan must list at a grid point whose
/// spectrum is `values` (leading order) so that its watched window holds every value
/// with `Re eta > 0` and the next to cross: their number plus [`STABLE_MARGIN`], plus
/// the rigid mode of a pinned base; `None` where every listed value (the rigid mode
/// aside) has `Re eta > 0`, so that the number is not known. A fixed count of 8 missed
/// every event past the point where the unstable values filled the window: the paper's
/// problem has 8 with `Re eta > 0` at sigma = 1000, and `critical --sigma-max 1000`
/// listed neither the fourth Hopf point (near 710) nor the pinned base's real crossings
/// past ~415.
fn count_for_window(values: &[C64], rigid: bool) -> Option<usize> {
    unstable_among(&without_rigid_mode(values, rigid)).map(|n| n + STABLE_MARGIN + usize::from(rigid))
}

/// Events between two consecutive spectra (upper representatives, sorted); with
/// `rigid` the rigid mode is removed from both first.
fn events_between(s0: f64, e0: &[C64], s1: f64, e1: &[C64], watched: usize, rigid: bool) -> StepEvents {
    let (e0, e1) = (&without_rigid_mode(e0, rigid)[..], &without_rigid_mode(e1, rigid)[..]);
    let watched = if rigid { watched.saturating_sub(1) } else { watched };
    let change = unstable_count(e1, watched)
        .zip(unstable_count(e0, watched))
        .map(|(n1, n0)| n1 - n0);
    let nearest = |z: C64, list: &[C64]| -> Option<C64> {
        list.iter()
            .copied()
            .min_by(|a, b| (a - z).norm().total_cmp(&(b - z).norm()))
    };
    let mut events = Vec::new();
    let upper = |v: &[C64]| -> Vec<C64> { v.iter().take(watched).copied().filter(|z| z.im >= 0.0).collect() };
    let (u0, u1) = (upper(e0), upper(e1));
    let mut explained = 0;
    for (event, moved) in crossing::crossings_between(s0, &u0, s1, &u1) {
        events.push(event);
        explained += moved;
    }
    for &z1 in &u1 {
        let Some(z0) = nearest(z1, &u0) else { continue };
        let complex = (!is_real(z0), !is_real(z1));
        if complex == (true, true) && (z0.re > 0.0) != (z1.re > 0.0) {
            let t = z0.re / (z0.re - z1.re);
            events.push(Event::Hopf {
                sigma: s0 + t * (s1 - s0),
                omega: z0.im + t * (z1.im - z0.im),
            });
            explained += if z1.re > 0.0 { 2 } else { -2 };
        }
        if complex == (false, true) {
            events.push(Event::Exceptional {
                bracket: (s0, s1),
                eta: z1.re,
            });
        }
    }
    for &z0 in &u0 {
        let Some(z1) = nearest(z0, &u1) else { continue };
        if !is_real(z0) && is_real(z1) {
            events.push(Event::Exceptional {
                bracket: (s0, s1),
                eta: z0.re,
            });
        }
    }
    StepEvents {
        events,
        unaccounted: change
            .filter(|&change| change != explained)
            .map(|change| (change, explained)),
    }
}

/// Scans `[sigma_min, sigma_max]` and polishes every Hopf and exceptional point.
pub fn find_critical(method: &dyn Method, options: &ScanOptions) -> Result<CriticalPoints> {
    find_critical_observed(method, options, &Silent)
}

/// [`find_critical`], reporting each spectrum of the scan to `progress`.
pub fn find_critical_observed(
    method: &dyn Method,
    options: &ScanOptions,
    progress: &dyn Progress,
) -> Result<CriticalPoints> {
    if options.count < 4 {
        return Err(Error::InvalidParameter {
            name: "count",
            value: options.count as f64,
            reason: "the scan needs at least 4 eigenvalues".into(),
        });
    }
    let rigid = method.problem().has_rigid_mode();
    let mut count = options.count;
    // The count is widened at the top of the range (where the most values have
    // Re eta > 0); a grid point below that needs more (their number is not monotone in
    // sigma everywhere) has the scan run again with its count, once.
    let mut rescanned = false;
    let (scan, window) = loop {
        let scan = SpectrumScan::compute_inner(
            method,
            (options.sigma_min, options.sigma_max),
            options.step,
            count,
            (options.time_limit, 2.0),
            true,
            progress,
        )?;
        let short = scan.points().find_map(|(sigma, values)| {
            let needed = count_for_window(values, rigid);
            needed
                .is_none_or(|needed| needed > scan.count)
                .then_some((sigma, needed))
        });
        match short {
            Some((_, needed)) if !rescanned && scan.count < MAX_SCAN_COUNT => {
                count = needed.unwrap_or(2 * scan.count).clamp(scan.count + 1, MAX_SCAN_COUNT);
                rescanned = true;
            }
            _ => break (scan, short.map(|(sigma, _)| sigma)),
        }
    };
    let count = scan.count;
    let (lo, hi) = (options.sigma_min, options.sigma_max);
    // The scan steps' polishes are independent: on the cores (rayon), each step's
    // as alone, joined in order (the first failure in order decides, as in a
    // sequential loop).
    let steps: Vec<_> = scan.points().zip(scan.points().skip(1)).collect();
    let per_step: Vec<Result<Found>> = steps
        .par_iter()
        .map(|&(w0, w1)| {
            let mut found = Found::default();
            polish_events(method, w0, w1, count, REFINE_DEPTH, &mut found)?;
            Ok(found)
        })
        .collect();
    let mut found = Found::default();
    for step in per_step {
        found.append(step?);
    }
    if let Some(sigma) = window {
        found.unpolished.push(UnpolishedEvent {
            kind: "scan_window",
            sigma_bracket: (sigma, sigma),
            reason: format!(
                "the scan's {count} leading eigenvalues do not hold every one with Re eta > 0 and the next to cross \
                 at sigma = {sigma}: events there may be missing (narrow the range)"
            ),
        });
    }
    let Found {
        mut hopf,
        mut exceptional,
        mut real_crossings,
        unpolished,
    } = found;
    hopf.sort_by(|a, b| a.sigma.total_cmp(&b.sigma));
    exceptional.sort_by(|a, b| a.sigma.total_cmp(&b.sigma));
    real_crossings.sort_by(|a, b| a.sigma.total_cmp(&b.sigma));
    Ok(CriticalPoints {
        problem: method.problem(),
        method: method.name().to_string(),
        n: method.resolution(),
        hopf,
        exceptional,
        real_crossings,
        unpolished,
        sigma_min: lo,
        sigma_max: hi,
        scan_step: scan_step(lo, hi, options.step)?,
        count,
        error_estimate: own_estimate(method),
        resolution_choice: None,
    })
}

/// How the errors of freshly polished points were obtained: a method with a
/// characteristic function (shooting) carries the rounding of `D` through its Newton
/// solve; a matrix method has none until [`estimate_errors`] compares it with a
/// companion resolution.
fn own_estimate(method: &dyn Method) -> String {
    if method.characteristic().is_some() {
        "the rounding of D carried through the Newton solve (the characteristic equation is exact: no discretisation error)"
            .into()
    } else {
        "none".into()
    }
}

impl Found {
    /// `other`'s points after these.
    fn append(&mut self, mut other: Found) {
        self.hopf.append(&mut other.hopf);
        self.exceptional.append(&mut other.exceptional);
        self.real_crossings.append(&mut other.real_crossings);
        self.unpolished.append(&mut other.unpolished);
    }
}

/// Levels of bracket refinement before an event is reported unpolished: 8^2 = 64
/// sub-steps per scan step.
const REFINE_DEPTH: usize = 2;

/// Critical points found so far, and the events that could not be polished.
#[derive(Default)]
struct Found {
    hopf: Vec<HopfPoint>,
    exceptional: Vec<ExceptionalPoint>,
    real_crossings: Vec<RealCrossing>,
    unpolished: Vec<UnpolishedEvent>,
}

/// Polishes the events seen between two spectra of a scan. Where a polish does not
/// converge (at large sigma several exceptional points can share one scan step, and
/// the pair nearest the guess is then not the pair that merges), the step is cut in
/// eight, the events are located on the finer grid and polished there, `depth`
/// levels deep; an event still unpolished is recorded, not fatal, so that the points
/// found are reported with it.
fn polish_events(
    method: &dyn Method,
    (s0, e0): (f64, &[C64]),
    (s1, e1): (f64, &[C64]),
    count: usize,
    depth: usize,
    found: &mut Found,
) -> Result<()> {
    let StepEvents { events, unaccounted } =
        events_between(s0, e0, s1, e1, count - 2, method.problem().has_rigid_mode());
    // Two events in one step share its bracket, and each polish finds one root in it:
    // three real crossings in [0, 250] (`--step 250`) were all polished to the last.
    if (unaccounted.is_some() || events.len() > 1) && depth > 0 {
        return polish_finer(method, (s0, s1), count, depth, found);
    }
    let before = (found.hopf.len(), found.exceptional.len(), found.real_crossings.len());
    let mut failure = None;
    // A point polished outside the step is another event (Newton on the characteristic
    // equation from a coarse seed found an exceptional point at sigma = 6826 for the
    // step [750, 1000]), not this one.
    let inside = |sigma: f64, what: &str| -> Result<()> {
        let slack = 1e-9 * sigma.abs().max(1.0);
        if sigma >= s0 - slack && sigma <= s1 + slack {
            return Ok(());
        }
        Err(no_convergence(
            &format!("{what}: polished outside the scan step it was seen in"),
            0,
            f64::NAN,
            format!("[{s0}, {s1}], polished at sigma = {sigma}"),
        ))
    };
    for event in &events {
        let outcome = match *event {
            Event::Hopf { sigma, omega } => polish_hopf(method, sigma, omega)
                .and_then(|h| inside(h.sigma, "Hopf point").map(|()| found.hopf.push(h))),
            Event::Exceptional { bracket, eta } => polish_exceptional(method, bracket, eta, count)
                .and_then(|e| inside(e.sigma, "exceptional point").map(|()| found.exceptional.push(e))),
            Event::RealCrossing { bracket } => polish_real_crossing(method, bracket, count)
                .and_then(|c| inside(c.sigma, "real crossing").map(|()| found.real_crossings.push(c))),
        };
        match outcome {
            Ok(()) => {}
            Err(e @ (Error::NoConvergence { .. } | Error::NotCertified { .. } | Error::LinearAlgebra(_))) => {
                failure = Some((*event, e))
            }
            Err(e) => return Err(e),
        }
    }
    if let Some((change, explained)) = unaccounted {
        found.unpolished.push(UnpolishedEvent {
            kind: if (change - explained) % 2 == 0 {
                "hopf"
            } else {
                "real_crossing"
            },
            sigma_bracket: (s0, s1),
            reason: format!(
                "the count of eigenvalues with Re eta > 0 changes by {change} across this sub-step of the scan, \
                 but the events seen there account for {explained}: events closer together than the scan \
                 resolves (lower --step)"
            ),
        });
    }
    let Some((event, error)) = failure else { return Ok(()) };
    if depth == 0 {
        found.unpolished.push(UnpolishedEvent::new(event, (s0, s1), &error));
        return Ok(());
    }
    // Start again on a finer grid: drop what this step found, so nothing is counted twice.
    found.hopf.truncate(before.0);
    found.exceptional.truncate(before.1);
    found.real_crossings.truncate(before.2);
    polish_finer(method, (s0, s1), count, depth, found)
}

/// [`polish_events`] on the step `[s0, s1]` cut in eight, one level less deep.
fn polish_finer(
    method: &dyn Method,
    (s0, s1): (f64, f64),
    count: usize,
    depth: usize,
    found: &mut Found,
) -> Result<()> {
    let grid: Vec<f64> = (0..=8).map(|i| s0 + (s1 - s0) * i as f64 / 8.0).collect();
    let spectra = method.scan(&grid, count, &Silent)?;
    for i in 0..8 {
        let (a, b) = (
            (grid[i], spectra[i].as_slice()),
            (grid[i + 1], spectra[i + 1].as_slice()),
        );
        polish_events(method, a, b, count, depth - 1, found)?;
    }
    Ok(())
}

/// Every critical point as `follower critical` finds them (the CLI and the Python
/// module both call this): `kind` built at `n` (its default without) under the
/// options' time limit, the scan and polish of [`find_critical_observed`], then the
/// error estimates at a companion resolution ([`estimate_errors`]). A method that
/// resolves too few eigenvalues somewhere in the range is told by its resolution, not
/// by a `--count` the user never typed. Without `n`, where the default resolution
/// cannot list them (cheb's N = 24 above sigma ~ 300), the resolution is chosen as
/// `follower spectrum` chooses it at the top of the range ([`accuracy::automatic`] for
/// the scan's count of eigenvalues), and [`CriticalPoints::resolution_choice`] says so.
pub fn find_critical_for(
    kind: MethodKind,
    problem: Problem,
    n: Option<usize>,
    options: &ScanOptions,
    progress: &dyn Progress,
) -> Result<CriticalPoints> {
    // Without `--n`, a scan that needs more eigenvalues than its N resolves chooses N
    // again for that count, as often as the count it needs grows: the count widens
    // with the range (33 at sigma = 1e4), and cheb's N = 96, chosen for the first 8,
    // once failed as "invalid --n '96'", a flag the user had not typed.
    let mut chosen_n = n;
    let mut choice: Option<(usize, Vec<usize>)> = None;
    let (method, mut points) = loop {
        let method = kind.build_for(problem, chosen_n, options.time_limit)?;
        match find_critical_observed(method.as_ref(), options, progress) {
            Err(Error::TooManyEigenvalues { requested, .. })
                if n.is_none()
                    && !accuracy::ladder(kind).is_empty()
                    && choice.as_ref().is_none_or(|&(before, _)| requested > before) =>
            {
                let chosen = accuracy::automatic(kind, problem, options.sigma_max, requested, None, options.time_limit)
                    .map_err(|e| scan_hint(e, None))?;
                chosen_n = chosen.spectrum.n;
                choice = Some((requested, chosen.tried));
            }
            // The N chosen for the count still lists fewer: not a resolution the user
            // can raise, but a method that cannot confirm that many values somewhere in
            // the range (cheb deep in the spectrum near an exceptional point: at
            // sigma = 3884.05 its trust test stops at the 18th of the 33 values
            // `--sigma-max 1e4` needs, at N = 96, 128 and 160 alike).
            Err(Error::TooManyEigenvalues {
                requested, available, ..
            }) if n.is_none() && chosen_n.is_some() => {
                return Err(Error::InvalidParameter {
                    name: "sigma-max",
                    value: options.sigma_max,
                    reason: format!(
                        "the scan needs {requested} eigenvalues at every sigma up to it, and {kind} confirms only \
                         {available} somewhere in the range even at N = {}, which its ladder chose for {requested} \
                         at the top (deep in the spectrum, near an exceptional point, the coalescing values can \
                         fail its agreement test between resolutions); use --method shoot (exact) for this range or lower \
                         --sigma-max",
                        chosen_n.unwrap_or_default()
                    ),
                });
            }
            other => break (method, other.map_err(|e| scan_hint(e, n))?),
        }
    };
    if let Some((requested, tried)) = choice {
        let top = options.sigma_max;
        let tried: Vec<String> = tried.iter().map(usize::to_string).collect();
        points.resolution_choice = Some(format!(
            "chosen: the default N resolves fewer than the scan's {requested} eigenvalues in the range; N = {} \
             is where {kind}'s ladder (tried {}) met its tolerance {:e} at sigma = {top} or stopped falling, as \
             `follower spectrum --sigma {top} --method {kind} --count {requested}` chooses",
            chosen_n.map_or("-".into(), |n| n.to_string()),
            tried.join(", "),
            accuracy::default_tolerance(kind),
        ));
    }
    estimate_errors(method.as_ref(), &mut points)?;
    Ok(points)
}

/// `TooManyEigenvalues` from a scan in the CLI's words (`n`: the `--n` given).
fn scan_hint(e: Error, n: Option<usize>) -> Error {
    match e {
        Error::TooManyEigenvalues {
            method,
            requested,
            available,
        } => Error::InvalidText {
            name: "n",
            value: n.map_or("(default)".into(), |n| n.to_string()),
            reason: format!(
                "the scan needs {requested} eigenvalues at every sigma up to --sigma-max and {method} at this \
                 resolution resolves only {available} somewhere in the range; raise --n (see \
                 `follower spectrum --sigma SIGMA_MAX --method {method} --count {requested}`, which \
                 chooses and reports an N) or lower --sigma-max"
            ),
        },
        other => other,
    }
}

/// An event the scan saw but could not polish, with the reason.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct UnpolishedEvent {
    /// `hopf`, `exceptional`, `real_crossing`, or `scan_window` (the scan's count
    /// did not hold every value with `Re eta > 0` at a grid point).
    pub kind: &'static str,
    /// The finest bracket it was seen in.
    pub sigma_bracket: (f64, f64),
    /// Why the polish failed (the solver's error message).
    pub reason: String,
}

impl UnpolishedEvent {
    fn new(event: Event, sigma_bracket: (f64, f64), error: &Error) -> Self {
        let kind = match event {
            Event::Hopf { .. } => "hopf",
            Event::Exceptional { .. } => "exceptional",
            Event::RealCrossing { .. } => "real_crossing",
        };
        UnpolishedEvent {
            kind,
            sigma_bracket,
            reason: error.to_string(),
        }
    }
}

/// `a Hopf point seen in sigma [lo, hi] could not be polished: reason` (the CLI's
/// message; it read "a exceptional event").
impl std::fmt::Display for UnpolishedEvent {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (lo, hi) = (fmt_number(self.sigma_bracket.0), fmt_number(self.sigma_bracket.1));
        match self.kind {
            "scan_window" => write!(f, "the scan at sigma = {lo}: {}", self.reason),
            kind => {
                let what = match kind {
                    "hopf" => "a Hopf point",
                    "exceptional" => "an exceptional point",
                    "real_crossing" => "a real crossing",
                    other => other,
                };
                write!(
                    f,
                    "{what} seen in sigma [{lo}, {hi}] could not be polished: {}",
                    self.reason
                )
            }
        }
    }
}

/// The rounding level of a geometric method's eigenvalue at a Hopf point, as a
/// multiple of `eps |eta|^2` (`|eta| = omega`): the floor of its Hopf estimates.
/// Measured for cheb at N = 24, 32, ..., 160 against 256-bit references (the paper's
/// problem: 37.70, 174.62, 402.39) and shooting (the distributed load: 76.10,
/// 346.81): the errors of `Re eta` (`a` times sigma's) and of `Im eta` reach 0.046
/// and 0.067 `eps |eta|^2` against the references, 0.051 and 0.093 against shooting
/// (whose own error is part of that), and do not grow with N. The rounding grows
/// like `|eta|^2`, faster than the spectrum's `eps |eta|^1.5` law
/// (`accuracy::geometric_rounding`): with that law and no margin the estimate at
/// 402.39 was 3.7e-12 against a true 5.2e-12 (N = 64) and 9.5e-12 (N = 40). The
/// factor 0.2 is three times the largest ratio measured against the references.
const HOPF_ROUNDING: f64 = 0.2;

/// Roache's safety factor of the grid convergence index where the observed order
/// matches the formal one (P. J. Roache, Verification and Validation in Computational
/// Science and Engineering, 1998).
const GCI_SAFETY: f64 = 1.25;

/// The resolution a method is compared with for its error estimate, and the factor
/// that turns the difference into an estimate of the error at the method's own N.
fn companion_resolution(method: &dyn Method) -> Option<(usize, f64, String)> {
    let n = method.resolution()?;
    match method.convergence() {
        Convergence::Algebraic { order } => {
            // Richardson's |v(N) - v(N/2)| / (2^p - 1) equals the error only
            // asymptotically: higher-order terms put it on either side (fd4's second
            // Hopf point: 2.577e-8 off shooting, 2.572e-8 estimated; pinned fd2's
            // crossings at 118.9 and 197.9: error/estimate 1.000). Roache's grid
            // convergence index multiplies it by a safety factor, 1.25 where the order
            // is verified (verification/REPORT.md fits 2.00 and 4.0 on these quantities).
            let coarse = n / 2;
            let factor = GCI_SAFETY / (2f64.powf(order) - 1.0);
            Some((
                coarse,
                factor,
                format!(
                    "grid convergence index: {GCI_SAFETY} |v(N) - v(N/2)| / (2^{order} - 1) with N = {n} (Richardson \
                     with Roache's safety factor for a verified order)"
                ),
            ))
        }
        Convergence::Geometric => {
            // With geometric convergence the finer value is far more accurate, so the
            // difference estimates the error of the value at N itself, short by the
            // finer value's own error: Roache's factor covers that up to a fifth of the
            // difference. Without it the textbook method's third exceptional point (N =
            // 22 against 27, sigma 317.98, where N = 22 is under-resolved) was 5.879e-3
            // off shooting against an estimate of 5.874e-3.
            let finer = n + (n / 4).max(4);
            Some((
                finer,
                GCI_SAFETY,
                format!(
                    "{GCI_SAFETY} |v(N) - v({finer})| with N = {n} (geometric convergence: the difference is the error \
                     at N but for the finer value's own, which Roache's safety factor covers)"
                ),
            ))
        }
        Convergence::Exact => None,
    }
}

/// Eigenvalues searched for the merging pair when re-polishing an exceptional point
/// at least: in [0, 200] both mergers happen among the leading four. Beyond, the
/// pair lies deeper (the paper's third, at 317.98, is the fifth and sixth values), so
/// the companion searches the scan's own count where that is more: with four, cheb's
/// companion found no sign change of the squared gap there and the point was listed
/// without an estimate.
const EXCEPTIONAL_COUNT: usize = 4;

impl CriticalPoints {
    /// Eigenvalues a re-polish of these exceptional points searches for the merging
    /// pair: the scan's count, at least four (the leading four hold both mergers in [0, 200]).
    pub fn merge_count(&self) -> usize {
        self.count.max(EXCEPTIONAL_COUNT)
    }
}

/// Fills in the error estimates of matrix methods by re-polishing each point at a
/// companion resolution from the point found (no second scan), added to any noise
/// estimate the polish measured. Shooting keeps its rounding-level estimates.
pub fn estimate_errors(method: &dyn Method, points: &mut CriticalPoints) -> Result<()> {
    let Some((companion_n, factor, how)) = companion_resolution(method) else {
        return Ok(());
    };
    let coarse = method.with_resolution(companion_n)?;
    // Where the companion cannot polish a point (too coarse for it: at large sigma a
    // coarser grid may not resolve that pair at all) the point has no estimate.
    let geometric = matches!(method.convergence(), Convergence::Geometric);
    let count = points.merge_count();
    // Each Hopf point's estimates are independent: on the cores (rayon), each as alone.
    (points.hopf.par_iter_mut()).for_each(|h| estimate_hopf(method, coarse.as_ref(), factor, geometric, h));
    // Each exceptional point's companion polish is independent: on the cores (rayon).
    points.exceptional.par_iter_mut().for_each(|e| {
        let width = 1e-3 * e.sigma.abs().max(1.0);
        let mut bracket = (e.sigma - width, e.sigma + width);
        let mut c = polish_exceptional(coarse.as_ref(), bracket, e.eta, count);
        for _ in 0..6 {
            if c.is_ok() {
                break;
            }
            bracket = (bracket.0 - 4.0 * width, bracket.1 + 4.0 * width);
            c = polish_exceptional(coarse.as_ref(), bracket, e.eta, count);
        }
        let Ok(c) = c else {
            (e.sigma_error, e.eta_error) = (None, None);
            return;
        };
        // The discretisation estimate plus the noise measured at the point itself.
        e.sigma_error = Some(factor * (e.sigma - c.sigma).abs() + e.sigma_error.unwrap_or(0.0));
        e.eta_error = Some(factor * (e.eta - c.eta).abs() + e.eta_error.unwrap_or(0.0));
    });
    for c in points.real_crossings.iter_mut() {
        c.sigma_error = crossing_companion(coarse.as_ref(), c.sigma)
            .map(|other| factor * (c.sigma - other).abs() + c.sigma_error.unwrap_or(0.0));
    }
    let by_differences: Vec<String> = (points.hopf.iter())
        .filter(|h| h.deta_source == SlopeSource::EigenvalueDifferences)
        .map(|h| format!("{:.1}", h.sigma))
        .collect();
    let mut slope = String::from(
        "a + b i: the Rayleigh quotient's same difference plus its distance from the slope of eta along sigma \
         (central differences), or those differences themselves where the quotient lies outside their own \
         estimate (their companion difference and spreads)",
    );
    if !by_differences.is_empty() {
        slope += &format!(" (by differences at sigma = {})", by_differences.join(", "));
    }
    points.error_estimate = if geometric {
        format!("{how}; Hopf points at least the rounding level {HOPF_ROUNDING} eps |eta|^2 carried by d eta/d sigma; {slope}")
    } else {
        format!("{how}; {slope}")
    };
    let missing: Vec<String> = (points.hopf.iter())
        .filter(|h| h.sigma_error.is_none())
        .map(|h| format!("Hopf point at sigma = {:.4}", h.sigma))
        .chain(
            (points.exceptional.iter().filter(|e| e.sigma_error.is_none()))
                .map(|e| format!("exceptional point at sigma = {:.4}", e.sigma)),
        )
        .chain(
            (points.real_crossings.iter().filter(|c| c.sigma_error.is_none()))
                .map(|c| format!("real crossing at sigma = {:.4}", c.sigma)),
        )
        .collect();
    if !missing.is_empty() {
        points.error_estimate += &format!(
            "; no estimate (the companion at N = {companion_n} could not polish it): {}",
            missing.join(", ")
        );
    }
    Ok(())
}

/// A Hopf point's estimates ([`estimate_errors`]): its companion polish at `coarse`,
/// the geometric rounding floor, and `a + b i` against the eigenvalue's differences.
fn estimate_hopf(method: &dyn Method, coarse: &dyn Method, factor: f64, geometric: bool, h: &mut HopfPoint) {
    let Ok(c) = polish_hopf(coarse, h.sigma, h.omega) else {
        (h.sigma_error, h.omega_error, h.deta_error) = (None, None, None);
        return;
    };
    // A geometric method's difference from its companion can fall below its
    // rounding (both values are draws of it): at least the Hopf eigenvalue's rounding
    // level [`HOPF_ROUNDING`] `eps |eta|^2`, carried to the Hopf point by the slope,
    // d sigma = d(Re eta)/a and d omega = d(Im eta) + b d sigma.
    let (sigma_floor, omega_floor) = if geometric {
        let floor = HOPF_ROUNDING * f64::EPSILON * h.omega * h.omega;
        let ratio = h.deta_dsigma.im.abs() / h.deta_dsigma.re.abs();
        (floor / h.deta_dsigma.re.abs(), floor * (1.0 + ratio))
    } else {
        (0.0, 0.0)
    };
    h.sigma_error = Some((factor * (h.sigma - c.sigma).abs()).max(sigma_floor) + h.sigma_error.unwrap_or(0.0));
    h.omega_error = Some((factor * (h.omega - c.omega).abs()).max(omega_floor) + h.omega_error.unwrap_or(0.0));
    // The slope's difference from its companion, plus its distance from the slope
    // of the eigenvalue itself (`slope_of_eigenvalue`). The quotient
    // `w^H A_1 v / w^H v` is first order in its vectors' rounding, which grows with
    // N and which a companion does not see: fd4's a + b i at sigma0 was 4e-8 off
    // shooting at N = 350, 3e-6 at 1400 and 5e-5 at 2800 (fd2 at 6400: 3e-4)
    // against a companion difference of 3e-7, and textbook's at 174.6 9.08e-6
    // against 9.04e-6. The eigenvalue is second order in the vectors, so its
    // differences along sigma are not (cheb's estimate rises from ~1e-14 to the
    // differences' own ~1e-11, still below the 1e-10 the table prints).
    //
    // Those differences are a slope of their own, with their own estimate: their
    // difference from the companion's differences plus both spreads. Where the
    // quotient lies farther from them than that, the differences show it off and
    // are the reported slope (fd4's a + b i at sigma0: 2.7e-8 from shooting's,
    // estimated 8.0e-8, against the quotient's 3.0e-6; fd2's 2.3e-5 against
    // 2.8e-4); elsewhere (cheb: the quotient 1e-14 off, the differences 3e-11) the
    // quotient stays, with the estimate above.
    let companion = factor * (h.deta_dsigma - c.deta_dsigma).norm();
    let Some((slope, spread)) = slope_of_eigenvalue(method, h) else {
        h.deta_error = None;
        return;
    };
    let quotient_error = companion + (h.deta_dsigma - slope).norm() + spread;
    let differences_error = slope_of_eigenvalue(coarse, &c)
        .map(|(coarse_slope, coarse_spread)| factor * (slope - coarse_slope).norm() + spread + coarse_spread);
    match differences_error {
        Some(error) if (h.deta_dsigma - slope).norm() > error => {
            (h.deta_dsigma, h.deta_error) = (slope, Some(error));
            h.deta_source = SlopeSource::EigenvalueDifferences;
        }
        _ => h.deta_error = Some(quotient_error),
    }
}

/// `d eta / d sigma` of the Hopf pair by differences of its eigenvalue along sigma,
/// with how far two step sizes disagree: the fourth-order central difference
/// `(8 (eta(s + d) - eta(s - d)) - (eta(s + 2d) - eta(s - 2d))) / 12 d` at
/// `d = 1e-3 max(sigma, 1)`, and its distance from the same at `d / 2` as its error:
/// the half step's truncation is 16 times smaller (~ d^4) and its rounding (the
/// eigenvalues' divided by the step) twice as large, so the distance is at least the
/// step d's error in either regime (fd2 at sigma0: 2.3e-5 off, distance 3.0e-5; the
/// half step's own error, 6.6e-6 against 7.8e-8 for fd4, was once not covered).
/// `None` where a neighbouring eigenvalue is not found.
fn slope_of_eigenvalue(method: &dyn Method, h: &HopfPoint) -> Option<(C64, f64)> {
    let eta = C64::new(0.0, h.omega);
    let at = |offset: f64| {
        method
            .eigenvalue_near(h.sigma + offset, eta + h.deta_dsigma * offset)
            .ok()
            .map(|t| if t.eta.im < 0.0 { t.eta.conj() } else { t.eta })
    };
    let d = 1e-3 * h.sigma.abs().max(1.0);
    // eta at sigma + k d/2, k = +-1, +-2, +-4: the step d/2 uses k = 1, 2, the step d
    // k = 2, 4 (six solves, the one at +-d shared).
    // The six solves are independent: on the cores (rayon), each as alone, in order.
    let offsets = [0.5, -0.5, 1.0, -1.0, 2.0, -2.0];
    let values: Vec<Option<C64>> = offsets.par_iter().map(|&k| at(k * d)).collect();
    let [p1, m1, p2, m2, p4, m4] = values[..] else {
        return None;
    };
    let (p1, m1, p2, m2, p4, m4) = (p1?, m1?, p2?, m2?, p4?, m4?);
    let fourth_order = |h: f64, (p1, m1): (C64, C64), (p2, m2): (C64, C64)| (8.0 * (p1 - m1) - (p2 - m2)) / (12.0 * h);
    let fine = fourth_order(0.5 * d, (p1, m1), (p2, m2));
    let coarse = fourth_order(d, (p2, m2), (p4, m4));
    Some((coarse, (coarse - fine).norm()))
}

/// The critical points of every method: shooting and Chebyshev scan the sigma range
/// themselves; the finite-difference methods and the textbook collocation are polished
/// from Chebyshev's points (a scan at their default N would cost seconds and find the
/// same events). Each
/// value is the method's own: the seed only selects which root its Newton finds.
pub fn critical_points_all_methods() -> Result<Vec<CriticalPoints>> {
    let scan = ScanOptions::default();
    let mut out = Vec::new();
    let mut cheb_points = None;
    for kind in MethodKind::ALL {
        let method = kind.build(None)?;
        let mut points = match (kind, &cheb_points) {
            (MethodKind::Fd2 | MethodKind::Fd4 | MethodKind::Textbook, Some(seeds)) => {
                polish_from(method.as_ref(), seeds)?
            }
            _ => find_critical(method.as_ref(), &scan)?,
        };
        estimate_errors(method.as_ref(), &mut points)?;
        if kind == MethodKind::Cheb {
            cheb_points = Some(points.clone());
        }
        out.push(points);
    }
    Ok(out)
}

/// The companion method's real crossing near `sigma`, on brackets widened until the
/// crossing eigenvalue changes sign in one (`None` if none does).
fn crossing_companion(method: &dyn Method, sigma: f64) -> Option<f64> {
    let mut width = 1e-3 * sigma.abs().max(1.0);
    for _ in 0..6 {
        let bracket = ((sigma - width).max(0.0), sigma + width);
        if let Ok(c) = polish_real_crossing(method, bracket, EXCEPTIONAL_COUNT + 2) {
            return Some(c.sigma);
        }
        width *= 4.0;
    }
    None
}

/// The critical points of `problem` on [0, 200] by a `cheb` scan at its default N,
/// computed once per problem and cached: the seeds from which studies and the
/// viscoelastic layer polish a problem other than the paper's (whose seeds are the
/// printed values, [`HOPF_SEEDS`], [`EXCEPTIONAL_SEEDS`]).
pub fn scanned_seeds(problem: Problem) -> Result<CriticalPoints> {
    type Cache = std::sync::Mutex<std::collections::HashMap<Problem, Result<CriticalPoints>>>;
    static CACHE: std::sync::OnceLock<Cache> = std::sync::OnceLock::new();
    let cache = CACHE.get_or_init(Default::default);
    if let Some(c) = cache.lock().expect("cache lock").get(&problem) {
        return c.clone();
    }
    let cheb = MethodKind::Cheb.build_for(problem, None, TimeLimit::DEFAULT)?;
    let found = find_critical(cheb.as_ref(), &ScanOptions::default());
    cache.lock().expect("cache lock").insert(problem, found.clone());
    found
}

/// Re-polishes another method's critical points with `method` (each value the
/// method's own: the seed only selects which root its Newton finds).
pub fn polish_from(method: &dyn Method, seeds: &CriticalPoints) -> Result<CriticalPoints> {
    let hopf = seeds
        .hopf
        .iter()
        .map(|h| polish_hopf(method, h.sigma, h.omega))
        .collect::<Result<Vec<_>>>()?;
    let exceptional = seeds
        .exceptional
        .iter()
        .map(|e| {
            let w = 0.5;
            polish_exceptional(method, (e.sigma - w, e.sigma + w), e.eta, seeds.merge_count())
        })
        .collect::<Result<Vec<_>>>()?;
    let real_crossings = seeds
        .real_crossings
        .iter()
        .map(|c| polish_real_crossing(method, ((c.sigma - 0.5).max(0.0), c.sigma + 0.5), 6))
        .collect::<Result<Vec<_>>>()?;
    Ok(CriticalPoints {
        problem: method.problem(),
        method: method.name().into(),
        n: method.resolution(),
        hopf,
        exceptional,
        real_crossings,
        error_estimate: own_estimate(method),
        resolution_choice: None,
        ..seeds.clone()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::shooting::Shooting;

    #[test]
    fn shooting_finds_two_hopf_and_two_exceptional_points_below_200() {
        // Paper: sigma0 ~ 37.7 (omega0 ~ 191) and the second crossing at 174.6;
        // Beck's flutter load ~ 20.05 is the first exceptional point.
        let c = find_critical(&Shooting::default(), &ScanOptions::default()).unwrap();
        assert_eq!(c.hopf.len(), 2);
        assert_eq!((c.hopf[0].sigma * 10.0).round() / 10.0, 37.7);
        assert_eq!(c.hopf[0].omega.round(), 191.0);
        assert_eq!((c.hopf[1].sigma * 10.0).round() / 10.0, 174.6);
        assert!(!c.exceptional.is_empty());
        assert_eq!((c.exceptional[0].sigma * 100.0).round() / 100.0, 20.05);
    }

    /// The window's count: the values with `Re eta > 0` plus the margin (and the rigid
    /// mode of a pinned base); unknown where every listed value has `Re eta > 0`.
    #[test]
    fn the_window_holds_every_unstable_value_and_the_next_pair() {
        let c = |re: f64, im: f64| C64::new(re, im);
        let clamped = [c(5.0, 3.0), c(5.0, -3.0), c(-1.0, 0.0), c(-7.0, 0.0)];
        assert_eq!(count_for_window(&clamped, false), Some(2 + STABLE_MARGIN));
        let pinned = [c(4.0, 0.0), c(0.0, 0.0), c(-2.0, 0.0)];
        assert_eq!(count_for_window(&pinned, true), Some(1 + STABLE_MARGIN + 1));
        assert_eq!(count_for_window(&[c(5.0, 3.0), c(5.0, -3.0)], false), None);
        assert_eq!(count_for_window(&[c(4.0, 0.0), c(0.0, 0.0)], true), None);
    }

    /// A step in which a pair forms (an exceptional point) and crosses into
    /// `Re eta > 0` (a Hopf point) shows only the first at its ends: the unstable count
    /// moves by 2 and the events seen account for 0, so the step is cut finer. A Hopf
    /// point seen at both ends of a step accounts for its 2.
    #[test]
    fn a_step_whose_events_miss_the_unstable_count_is_flagged() {
        let c = |re: f64, im: f64| C64::new(re, im);
        let real = [c(-10.0, 0.0), c(-20.0, 0.0), c(-500.0, 0.0), c(-900.0, 0.0)];
        let crossed = [c(3.0, 40.0), c(3.0, -40.0), c(-500.0, 0.0), c(-900.0, 0.0)];
        let step = events_between(0.0, &real, 100.0, &crossed, 4, false);
        assert!(step.events.iter().any(|e| matches!(e, Event::Exceptional { .. })));
        assert_eq!(step.unaccounted, Some((2, 0)));
        let stable = [c(-3.0, 40.0), c(-3.0, -40.0), c(-500.0, 0.0), c(-900.0, 0.0)];
        let step = events_between(30.0, &stable, 40.0, &crossed, 4, false);
        assert!(matches!(step.events[..], [Event::Hopf { .. }]));
        assert_eq!(step.unaccounted, None);
    }

    /// `D = eta^2 + c (sigma - 1)`: a double root at (sigma, eta) = (1, 0); real roots
    /// below sigma = 1 for c > 0 (closed form `eta = ±sqrt(c (1 - sigma))`).
    struct Quadratic(f64);
    impl Characteristic for Quadratic {
        fn derivatives(&self, eta: C64, sigma: f64) -> Result<crate::methods::Derivatives> {
            Ok(crate::methods::Derivatives {
                d: eta * eta + self.0 * (sigma - 1.0),
                d_eta: 2.0 * eta,
                d_sigma: C64::new(self.0, 0.0),
                d_eta_eta: C64::new(2.0, 0.0),
                d_eta_sigma: C64::new(0.0, 0.0),
                roundoff: 1e-16,
                roundoff_eta: 1e-16,
            })
        }
        fn tolerance(&self) -> f64 {
            1e-15
        }
        fn max_iterations(&self) -> usize {
            60
        }
    }

    #[test]
    fn merge_direction_follows_the_sign_of_d_sigma_over_d_eta_eta() {
        for (c, merge) in [(3.0, Merge::RealToComplex), (-3.0, Merge::ComplexToReal)] {
            let e = exceptional_on_characteristic(&Quadratic(c), 1.2, 0.1).unwrap();
            assert!((e.sigma - 1.0).abs() < 1e-12 && e.eta.abs() < 1e-6, "{e:?}");
            assert_eq!(e.merge, merge);
        }
    }

    #[test]
    fn shooting_and_chebyshev_agree_on_every_merge_direction() {
        // Independent classifications: the sign of D_sigma / D_eta_eta (shoot) and the
        // sign of the squared gap below the point (cheb). A loose Newton tolerance (as in
        // a study ladder) must not change the direction.
        let loose = Shooting::new(crate::methods::shooting::ShootingOptions {
            tolerance: 1e-8,
            max_iterations: 60,
        })
        .unwrap();
        let cheb = MethodKind::Cheb.build(None).unwrap();
        for (sigma, eta) in EXCEPTIONAL_SEEDS {
            let bracket = (sigma - 0.5, sigma + 0.5);
            let s = polish_exceptional(&Shooting::default(), bracket, eta, 4).unwrap();
            let l = polish_exceptional(&loose, bracket, eta, 4).unwrap();
            let c = polish_exceptional(cheb.as_ref(), bracket, eta, 4).unwrap();
            assert_eq!(s.merge, c.merge, "at sigma = {sigma}");
            assert_eq!(l.merge, c.merge, "loose tolerance at sigma = {sigma}");
            assert!((s.sigma - c.sigma).abs() < 1e-9 * sigma, "{} vs {}", s.sigma, c.sigma);
        }
    }

    #[test]
    fn shooting_hopf_point_rounds_to_the_papers_printed_values() {
        // Paper: sigma0 ~ 37.7, omega0 ~ 191 (seeded from the printed values).
        let h = polish_hopf(&Shooting::default(), HOPF_SEEDS[0].0, HOPF_SEEDS[0].1).unwrap();
        assert_eq!((h.sigma * 10.0).round() / 10.0, 37.7);
        assert_eq!(h.omega.round(), 191.0);
        assert!(polish_hopf(&Shooting::default(), f64::INFINITY, 191.0).is_err());
    }

    #[test]
    fn a_step_wider_than_the_range_scans_one_interval_and_the_least_step_shown_is_accepted() {
        assert_eq!(scan_step(37.69, 37.70, 1.0).unwrap(), 37.70 - 37.69);
        assert_eq!(scan_step(0.0, 200.0, 0.5).unwrap(), 0.5);
        for (lo, hi) in [(37.69, 37.70), (0.0, 200.0), (0.0, 1e4), (1.0, 3.0)] {
            let Err(Error::InvalidParameter { reason, .. }) = scan_step(lo, hi, 1e-12) else {
                panic!("a step of 1e-12 over [{lo}, {hi}] was accepted");
            };
            let shown: f64 = reason
                .trim_start_matches("must be at least ")
                .split(' ')
                .next()
                .and_then(|t| t.parse().ok())
                .unwrap_or_else(|| panic!("no bound in {reason:?}"));
            let mantissa = format!("{shown:e}");
            assert!(
                mantissa.split('e').next().unwrap().len() <= 5,
                "four digits at most: {reason}"
            );
            assert!(scan_step(lo, hi, shown).is_ok(), "{reason}");
        }
    }

    #[test]
    fn the_symmetric_parabola_recovers_a_parabola_and_its_root() {
        // y = (j - 0.3)(j + 7) = j^2 + 6.7 j - 2.1: residual 0, root 0.3 (closed form).
        let p = SymmetricParabola::fit(
            [-2.0f64, -1.0, 0.0, 1.0, 2.0]
                .into_iter()
                .map(|j| (j - 0.3) * (j + 7.0)),
        );
        assert!(p.residual_std < 1e-14, "{}", p.residual_std);
        assert!((p.value(0.3)).abs() < 1e-14 && (p.slope(0.3) - 7.3).abs() < 1e-14);
        // A line gets no curvature; noise about it shows in the residual.
        let noisy = SymmetricParabola::fit([1.0, -1.0, 1.0, -1.0, 1.0].into_iter());
        assert!(noisy.residual_std > 0.5);
    }

    #[test]
    fn scan_rejects_bad_ranges() {
        let sh = Shooting::default();
        let bad = ScanOptions {
            sigma_max: f64::NAN,
            ..Default::default()
        };
        assert!(find_critical(&sh, &bad).is_err());
        let bad = ScanOptions {
            step: 0.0,
            ..Default::default()
        };
        assert!(find_critical(&sh, &bad).is_err());
        let bad = ScanOptions {
            sigma_min: 50.0,
            sigma_max: 10.0,
            ..Default::default()
        };
        assert!(find_critical(&sh, &bad).is_err());
    }
}
