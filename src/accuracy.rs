//! Per-eigenvalue error estimates and automatic resolution (`spectrum --tol`).
//!
//! Every eigenvalue a method lists gets an absolute error estimate, obtained without
//! knowing the answer, from the method's own convergence:
//!
//! - **algebraic** (`fd2`, `fd4`, order `p`): the eigenvalue is followed to `N/2` and
//!   `N/4` by inverse iteration (to `2N` and `4N` where `N/4` is below the method's
//!   minimum, with the ratios turned round). In the asymptotic regime `eta_N - eta* ~ C N^-p`, so
//!   `|eta_N - eta*| ~ |eta_N - eta_N/2| / (2^p - 1)`, and the observed ratio
//!   `q = |eta_N/2 - eta_N/4| / |eta_N - eta_N/2|` is `2^p`. The estimate is twice the
//!   Richardson value when `q` lies within a factor 2 of `2^p` and the difference is
//!   below [`UNRESOLVED`] relative; otherwise the ladder is not in its asymptotic
//!   regime (too coarse, or at the rounding floor) and the estimate is
//!   `PREASYMPTOTIC` (4) times the whole difference `max(|eta_N - eta_N/2|, |eta_N/2 - eta_N/4|)`.
//! - **geometric** (`cheb`): the eigenvalue is followed to a coarser companion
//!   `N' = N - max(2, N/5)` (finer, `N + max(2, N/5)`, where `N'` is below the method's
//!   minimum). With geometric convergence the error at `N` is below the error at `N'`,
//!   which the difference measures, so `|eta_N - eta_N'|` bounds the error at `N`
//!   (twice it, `GEOMETRIC_MARGIN`, where convergence slows near the floor); a
//!   rounding term scaled by the condition number keeps it honest once both sit at
//!   the floor.
//! - **exact** (`shoot`): Newton's last correction `|D / D_eta|` plus the rounding
//!   level of `D` over `|D_eta|`, times [`SHOOT_ESTIMATE`] (see there).
//!
//! An eigenvalue is *unresolved* when its estimate exceeds [`UNRESOLVED`] of its
//! modulus, when it lies within the sum of the estimates of another listed one (the
//! two cannot be told apart), or when no estimate can be had (the follow-up at a companion resolution
//! failed): its digits are not to be trusted and the output says so. For such an
//! eigenvalue the number is how far the resolutions disagree, a lower bound on its
//! error rather than a bound (fd4 at N = 12, sigma = 1e4: the value is half the true
//! one, the disagreement a third of the error). For a resolved eigenvalue the
//! estimate is a bound: tests/error_estimates.rs checks it against the 256-bit
//! reference for every method over sigma in [0, 1e4], coarse and fine.
//!
//! **Automatic resolution** (Chebfun's rule): without `--n` a matrix method climbs its
//! ladder of resolutions until every requested eigenvalue's estimate meets the
//! tolerance `tol max(|eta|, 1)`, and reports the `N` it used and the rungs it tried.

use crate::methods::{Convergence, Method, MethodKind};
use crate::problem::{Error, Problem, Result};
use crate::spectrum::Spectrum;
use num_complex::Complex64 as C64;
use serde::Serialize;

/// Relative estimate above which an eigenvalue is reported as not resolved.
pub const UNRESOLVED: f64 = 1e-3;

/// Factor on the whole difference where the ladder is not asymptotic. Measured
/// against the reference over sigma in [0, 1e4] at N = 32 and 100 (fd2, fd4), the true
/// error reached up to 4 times `max(|eta_N - eta_N/2|, |eta_N/2 - eta_N/4|)` there.
const PREASYMPTOTIC: f64 = 4.0;

/// Factor on cheb's companion difference. `|eta_N - eta_N'| >= err(N') - err(N)`
/// bounds `err(N)` only when the error at least halves from `N'` to `N`; near the
/// floor it falls more slowly (measured at sigma = 1e4, N = 100: error 1.3e-3, the
/// difference from N = 80 1.1e-3), and the factor 2 covers that.
const GEOMETRIC_MARGIN: f64 = 2.0;

/// Rounding term of the estimates, in units of `eps kappa |eta| sqrt(|eta|)` for the
/// geometric one (cheb) and `eps |eta|` for the algebraic one. Once cheb sits at its
/// floor, the values at `N` and `N'` are two draws of the rounding and their
/// difference can fall well below either error. Measured against the 256-bit
/// reference over sigma in [0, 1e4], N = 24..200, modes 1-6, cheb's floor grows like
/// `eps sqrt(|eta|)` relative (wavenumber squared: 1e-15 on the first mode at sigma =
/// 0, 2e-13 on the sixth, 1e-11..1e-10 on the leading pair at sigma = 1e4), and like
/// the condition number `kappa` towards an exceptional point (3e-13 relative at
/// sigma = 20.0509, 5e-5 from the first one). Where a method reports the rounding of
/// its assembled matrix (`Method::rounding_level`, the textbook collocation), the
/// floor is the same factor times that level times `kappa`: QZ's backward error is a
/// small multiple of `eps ||A||` (measured up to 3 times `eps ||A||_F` at N = 64).
const FLOOR_EPS: f64 = 10.0;

/// Factor on shooting's rounding estimate `roundoff(D)/|D_eta|`: 1 where the tip load's
/// closed form gives `D` (its rounding scale covers the error,
/// `methods::shooting::characteristic::amplification_for`). Near the roots'
/// coincidence `eta = sigma^2/4` the exponential takes over; there the rounding level
/// of `D` is taken as 4 eps times the largest entry of the exponential, which covers
/// the error of `D` at moderate `|eta|`; at large `|eta|` scaling and squaring takes
/// up to ~26 squarings (sigma = 1e4) and the error of the exponential grows with them.
/// Measured against the 512-bit reference (tests/cross_validation.rs), the true error
/// at sigma = 1e4 is ~9 times the bare estimate; the factor is the number of squarings
/// plus one, applied by the shooting estimate.
pub const SHOOT_ESTIMATE: &str =
    "roundoff(D)/|D_eta| + |D/D_eta| (closed form; (squarings + 1) x the first term where the exponential takes over)";

/// How the resolution was chosen.
#[derive(Debug, Clone, Serialize, PartialEq)]
#[serde(rename_all = "lowercase")]
pub enum Choice {
    /// The user's `--n` (or a method without resolution).
    Fixed,
    /// Climbed the ladder until the tolerance was met (or the ladder ran out).
    Automatic,
}

/// Why the automatic choice stopped.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
#[serde(rename_all = "lowercase")]
pub enum Stop {
    /// Every estimate met the tolerance.
    Tolerance,
    /// The estimates stopped falling: the method's rounding floor.
    Floor,
    /// The ladder ran out before either.
    Ladder,
}

/// A spectrum with an error estimate per eigenvalue and how it was obtained.
#[derive(Debug, Clone, Serialize)]
pub struct Assessed {
    #[serde(flatten)]
    /// The eigenvalues and their provenance (flattened into the JSON object).
    pub spectrum: Spectrum,
    /// Absolute error estimate per eigenvalue (same order), `None` where none can be had.
    pub errors: Vec<Option<f64>>,
    /// Eigenvalue condition number per eigenvalue (`kappa`, continuous problem).
    pub condition: Vec<Option<f64>>,
    /// False where the estimate exceeds [`UNRESOLVED`] relative, or is missing.
    pub resolved: Vec<bool>,
    /// How the error estimates were obtained.
    pub error_method: String,
    /// The requested relative tolerance (`--tol`), if any.
    pub tolerance: Option<f64>,
    /// True when a tolerance was given and every estimate meets it.
    pub tolerance_met: Option<bool>,
    /// Whether the resolution was given or chosen automatically.
    pub resolution_choice: Choice,
    /// Why the automatic choice stopped climbing (`None` for a fixed resolution).
    pub stopped: Option<Stop>,
    /// Resolutions tried by the automatic choice, in order (the last is `n`).
    pub tried: Vec<usize>,
}

impl Assessed {
    /// Indices of eigenvalues whose estimate misses `tol max(|eta|, 1)`.
    pub fn above_tolerance(&self, tol: f64) -> Vec<usize> {
        (0..self.errors.len())
            .filter(|&k| !meets(self.spectrum.eigenvalues[k], self.errors[k], tol))
            .collect()
    }
}

/// The largest `error / max(|eta|, 1)` (infinite where an estimate is missing).
fn worst_relative(a: &Assessed) -> f64 {
    a.spectrum
        .eigenvalues
        .iter()
        .zip(&a.errors)
        .map(|(z, e)| e.map_or(f64::INFINITY, |e| e / z.norm().max(1.0)))
        .fold(0.0, f64::max)
}

fn meets(eta: C64, error: Option<f64>, tol: f64) -> bool {
    error.is_some_and(|e| e <= tol * eta.norm().max(1.0))
}

/// The spectrum of `method` at `sigma` with per-eigenvalue error estimates.
pub fn assess(method: &dyn Method, sigma: f64, count: usize, tol: Option<f64>) -> Result<Assessed> {
    if let Some(t) = tol {
        validate_tolerance(t)?;
    }
    let spectrum = method.spectrum(sigma, count)?;
    let condition = condition_numbers(method.problem(), sigma, &spectrum.eigenvalues);
    let (errors, error_method) = estimate_errors(method, &spectrum, &condition)?;
    let mut assessed = finish(spectrum, errors, error_method, tol, Choice::Fixed, Vec::new());
    assessed.condition = condition;
    Ok(assessed)
}

/// The condition number of each eigenvalue of the continuous problem
/// ([`crate::nonnormality::condition_number`], from the exact eigenfunction and its
/// adjoint). It belongs to the true eigenvalue, not to the method's approximation of
/// it: a listed value is first carried to the root of the characteristic equation
/// by Newton (shooting), and `None` is given where that root lies farther than
/// [`UNRESOLVED`] relative away (the listed value approximates no eigenvalue well
/// enough to say which) or where kappa cannot be formed (an exceptional point itself).
fn condition_numbers(problem: Problem, sigma: f64, etas: &[C64]) -> Vec<Option<f64>> {
    let Ok(exact) = crate::methods::shooting::Shooting::for_problem(problem) else {
        return vec![None; etas.len()];
    };
    etas.iter()
        .map(|&eta| {
            let root = exact.newton(sigma, eta).ok()?.eta;
            if (root - eta).norm() > UNRESOLVED * eta.norm().max(1.0) {
                return None;
            }
            crate::nonnormality::condition_number_for(problem, sigma, root).ok()
        })
        .collect()
}

fn finish(
    spectrum: Spectrum,
    errors: Vec<Option<f64>>,
    error_method: String,
    tolerance: Option<f64>,
    resolution_choice: Choice,
    tried: Vec<usize>,
) -> Assessed {
    let mut resolved: Vec<bool> = spectrum
        .eigenvalues
        .iter()
        .zip(&errors)
        .map(|(z, e)| meets(*z, *e, UNRESOLVED))
        .collect();
    // Two listed values closer than their estimates allow cannot be told apart: at
    // fd4 N = 8192 rounding split the first real eigenvalue into a false pair
    // -12.36239 +- 4e-7 i (estimate 9e-5) and the sixth mode fell off the list.
    // A pinned base's rigid mode is exactly 0, known without error: an eigenvalue
    // crossing it (a real crossing) is told apart from it by that, not by estimates.
    let etas = &spectrum.eigenvalues;
    let rigid = spectrum.rigid_mode();
    for i in 0..etas.len() {
        for j in i + 1..etas.len() {
            if rigid == Some(i) || rigid == Some(j) {
                continue;
            }
            let (Some(ei), Some(ej)) = (errors[i], errors[j]) else {
                continue;
            };
            if (etas[i] - etas[j]).norm() <= ei + ej {
                (resolved[i], resolved[j]) = (false, false);
            }
        }
    }
    let tolerance_met = tolerance.map(|t| spectrum.eigenvalues.iter().zip(&errors).all(|(z, e)| meets(*z, *e, t)));
    Assessed {
        condition: vec![None; spectrum.eigenvalues.len()],
        spectrum,
        errors,
        resolved,
        error_method,
        tolerance,
        tolerance_met,
        resolution_choice,
        stopped: None,
        tried,
    }
}

/// `--tol` must be a relative tolerance in `[1e-16, 0.1]`.
pub fn validate_tolerance(tol: f64) -> Result<()> {
    if !(1e-16..=0.1).contains(&tol) {
        return Err(Error::InvalidParameter {
            name: "tol",
            value: tol,
            reason: "must be a relative tolerance in [1e-16, 0.1] (below 1e-16 is below double rounding)".into(),
        });
    }
    Ok(())
}

/// The default tolerance of the automatic choice: a little above each method's floor
/// on the leading eigenvalues over the paper's range, so that the ladder stops where
/// more resolution no longer buys digits.
pub fn default_tolerance(kind: MethodKind) -> f64 {
    match kind {
        MethodKind::Shoot | MethodKind::Cheb => 1e-12,
        MethodKind::Fd4 => 1e-9,
        MethodKind::Fd2 => 1e-6,
        // Its best is ~2.5e-10 on omega0 at N = 22 (src/methods/textbook.rs).
        MethodKind::Textbook => 1e-8,
    }
}

/// The resolutions the automatic choice climbs, coarsest first.
pub fn ladder(kind: MethodKind) -> Vec<usize> {
    match kind {
        MethodKind::Shoot => Vec::new(),
        MethodKind::Cheb => vec![16, 24, 32, 48, 64, 96, 128, 192, 256, 384, 512],
        MethodKind::Fd4 => vec![100, 200, 400, 800, 1600, 3200, 6400],
        MethodKind::Fd2 => vec![400, 800, 1600, 3200, 6400, 12800, 25600],
        // Past N ~ 22 its error grows like N^7.5: climbing further only loses digits.
        MethodKind::Textbook => vec![12, 16, 20, 24, 32],
    }
}

/// Climbs [`ladder`] until every one of the `count` leading eigenvalues meets
/// `tol max(|eta|, 1)` (default [`default_tolerance`]), or until the floor: a rung
/// whose worst relative estimate is not below half the previous one's (rounding has
/// taken over; the better of the two is kept). A rung that cannot list `count`
/// eigenvalues yet (cheb's trust test, fd's `N/4`) is passed over. Where it
/// stopped is recorded in `stopped`; with a user's `tol`, `tolerance_met` says
/// whether it was met (the CLI exits 1 if not).
///
/// fd2/fd4 rungs run under `limit` (a rung estimated past it is refused, with the reason).
pub fn automatic(
    kind: MethodKind,
    problem: Problem,
    sigma: f64,
    count: usize,
    tol: Option<f64>,
    limit: crate::budget::TimeLimit,
) -> Result<Assessed> {
    if let Some(t) = tol {
        validate_tolerance(t)?;
    }
    let target = tol.unwrap_or(default_tolerance(kind));
    let rungs = ladder(kind);
    if rungs.is_empty() {
        let method = kind.build_for(problem, None, limit)?;
        return assess(method.as_ref(), sigma, count, tol);
    }
    let mut tried = Vec::new();
    let mut best: Option<Assessed> = None;
    let mut last_error = None;
    let mut stopped = Stop::Ladder;
    for n in rungs {
        tried.push(n);
        let method = kind.build_for(problem, Some(n), limit)?;
        match assess(method.as_ref(), sigma, count, tol) {
            Ok(a) => {
                let met = a.above_tolerance(target).is_empty();
                // The floor: more resolution no longer halves the worst estimate of a
                // resolved rung (unresolved rungs disagree at random and prove nothing).
                let floor = best
                    .as_ref()
                    .is_some_and(|b| worst_relative(b) <= UNRESOLVED && worst_relative(&a) >= 0.5 * worst_relative(b));
                if best.as_ref().is_none_or(|b| worst_relative(&a) <= worst_relative(b)) {
                    best = Some(a);
                }
                if met || floor {
                    stopped = if met { Stop::Tolerance } else { Stop::Floor };
                    break;
                }
            }
            Err(e @ (Error::TooManyEigenvalues { .. } | Error::NoConvergence { .. } | Error::NotCertified { .. })) => {
                last_error = Some(e)
            }
            Err(e) => return Err(e),
        }
    }
    match best {
        Some(mut a) => {
            a.resolution_choice = Choice::Automatic;
            a.stopped = Some(stopped);
            a.tried = tried;
            Ok(a)
        }
        None => Err(last_error.expect("a non-empty ladder either answered or failed")),
    }
}

/// The spectrum as `follower spectrum` computes it (the CLI and the Python module
/// both call this): without `n`, a method with a [`ladder`] chooses its resolution
/// ([`automatic`]); with `n` (or for `shoot`) the spectrum at that resolution is
/// [`assess`]ed. A fixed `n` too coarse for `count` eigenvalues is told that omitting
/// it lets the method choose.
pub fn spectrum_for(
    kind: MethodKind,
    problem: Problem,
    sigma: f64,
    n: Option<usize>,
    count: usize,
    tol: Option<f64>,
    limit: crate::budget::TimeLimit,
) -> Result<Assessed> {
    if n.is_none() && !ladder(kind).is_empty() {
        return automatic(kind, problem, sigma, count, tol, limit);
    }
    let method = kind.build_for(problem, n, limit)?;
    assess(method.as_ref(), sigma, count, tol).map_err(|e| with_hint(e, n))
}

/// A fixed `--n` that cannot list the requested eigenvalues: say that omitting it
/// lets the method choose its resolution.
fn with_hint(e: Error, n: Option<usize>) -> Error {
    match e {
        Error::TooManyEigenvalues {
            method,
            requested,
            available,
        } if n.is_some() => Error::InvalidParameter {
            name: "n",
            value: n.unwrap_or_default() as f64,
            reason: format!(
                "{method} at this resolution resolves only {available} of the {requested} eigenvalues asked \
                 (--count); raise --n (or lower it where rounding defeats the agreement between resolutions: the \
                 atlas shows where), or omit it to let {method} choose its resolution"
            ),
        },
        other => other,
    }
}

/// Absolute error estimates for the eigenvalues of `spectrum` (computed by `method`)
/// and a sentence saying how they were obtained.
///
/// `condition` holds the eigenvalue condition numbers (same order) that scale the
/// rounding floor of the geometric estimate; `None` entries count as 1.
pub fn estimate_errors(
    method: &dyn Method,
    spectrum: &Spectrum,
    condition: &[Option<f64>],
) -> Result<(Vec<Option<f64>>, String)> {
    let sigma = spectrum.sigma;
    let etas = &spectrum.eigenvalues;
    match (method.convergence(), method.resolution()) {
        (Convergence::Exact, _) | (_, None) => {
            // The tip load's D is a closed form (one matrix exponential or, on a
            // pinned base, the recursion near eta = sigma^2/4); the distributed load's
            // comes from the Taylor recursion, whose rounding grows with sqrt(steps)
            // (methods::shooting::characteristic::amplification_for).
            let text = match method.problem().load {
                crate::problem::Load::Tip => SHOOT_ESTIMATE,
                crate::problem::Load::Distributed => "(sqrt(steps) + 1) x roundoff(D)/|D_eta| + |D/D_eta|",
            };
            Ok((
                etas.iter().map(|&z| shoot_estimate(method, sigma, z)).collect(),
                format!("exact characteristic equation: {text}"),
            ))
        }
        (Convergence::Algebraic { order }, Some(n)) => algebraic_estimates(method, sigma, etas, n, order),
        (Convergence::Geometric, Some(n)) => geometric_estimates(method, sigma, etas, condition, n),
    }
}

/// Shooting's estimate at a computed root `eta`, `None` if `D` cannot be evaluated.
fn shoot_estimate(method: &dyn Method, sigma: f64, eta: C64) -> Option<f64> {
    let characteristic = method.characteristic()?;
    let d = characteristic.derivatives(eta, sigma).ok()?;
    let factor = crate::methods::shooting::characteristic::amplification_for(method.problem(), eta, sigma);
    let estimate = factor * d.roundoff / d.d_eta.norm() + (d.d / d.d_eta).norm();
    estimate.is_finite().then_some(estimate)
}

/// The eigenvalue of `other` that `eta` continues to (inverse iteration from `eta`).
fn follow(other: &dyn Method, sigma: f64, eta: C64) -> Option<C64> {
    other.eigenvalue_near(sigma, eta).ok().map(|t| t.eta)
}

fn algebraic_estimates(
    method: &dyn Method,
    sigma: f64,
    etas: &[C64],
    n: usize,
    order: f64,
) -> Result<(Vec<Option<f64>>, String)> {
    // Coarser rungs where the method accepts N/4, finer ones (2N, 4N) where it does not.
    let coarser = (method.with_resolution(n / 2), method.with_resolution(n / 4));
    let (rungs, finer) = match coarser {
        (Ok(a), Ok(b)) => ([a, b], false),
        _ => ([method.with_resolution(2 * n)?, method.with_resolution(4 * n)?], true),
    };
    let (n1, n2) = if finer { (2 * n, 4 * n) } else { (n / 2, n / 4) };
    let expected = 2f64.powf(order);
    // |eta_N - eta*| from d1 = |eta_N - eta_N1| in the asymptotic regime.
    let richardson = if finer {
        expected / (expected - 1.0)
    } else {
        1.0 / (expected - 1.0)
    };
    let errors = etas
        .iter()
        .map(|&eta| {
            let e1 = follow(rungs[0].as_ref(), sigma, eta)?;
            let e2 = follow(rungs[1].as_ref(), sigma, e1)?;
            let (d1, d2) = ((eta - e1).norm(), (e1 - e2).norm());
            // Coarser: d(N/2, N/4) / d(N, N/2) = 2^p; finer: d(N, 2N) / d(2N, 4N) = 2^p.
            let q = if finer { d1 / d2 } else { d2 / d1 };
            let small = d1.max(d2) <= UNRESOLVED * eta.norm().max(1.0);
            let asymptotic = q >= expected / 2.0 && q <= expected * 2.0 && small;
            let floor = FLOOR_EPS * f64::EPSILON * eta.norm();
            let estimate = if asymptotic {
                2.0 * richardson * d1
            } else {
                PREASYMPTOTIC * d1.max(d2)
            };
            Some(estimate.max(floor))
        })
        .collect();
    Ok((
        errors,
        format!(
            "Richardson from N = {n}, {n1}, {n2} (order {order}, factor 2 margin; {PREASYMPTOTIC} times \
             the whole difference where the observed ratio is not within 2x of 2^{order})"
        ),
    ))
}

/// The rounding floor of a geometrically convergent method's eigenvalue `eta` (before
/// the condition number): `FLOOR_EPS eps |eta| sqrt(max(|eta|, 1))` (`FLOOR_EPS` = 10).
pub fn geometric_rounding(eta: C64) -> f64 {
    FLOOR_EPS * f64::EPSILON * eta.norm() * eta.norm().max(1.0).sqrt()
}

fn geometric_estimates(
    method: &dyn Method,
    sigma: f64,
    etas: &[C64],
    condition: &[Option<f64>],
    n: usize,
) -> Result<(Vec<Option<f64>>, String)> {
    let step = (n / 5).max(2);
    let (other, m) = match method.with_resolution(n - step) {
        Ok(m) => (m, n - step),
        Err(_) => (method.with_resolution(n + step)?, n + step),
    };
    let rounding = method.rounding_level(sigma).unwrap_or(0.0);
    let errors = etas
        .iter()
        .enumerate()
        .map(|(k, &eta)| {
            let e = follow(other.as_ref(), sigma, eta)?;
            let kappa = condition.get(k).copied().flatten().unwrap_or(1.0);
            let floor = FLOOR_EPS * (geometric_rounding(eta) / FLOOR_EPS).max(rounding) * kappa;
            Some((GEOMETRIC_MARGIN * (eta - e).norm()).max(floor))
        })
        .collect();
    Ok((
        errors,
        if rounding > 0.0 {
            format!("twice the difference from N = {m}, at least {FLOOR_EPS} kappa eps ||A||_F = {rounding:.1e} kappa (the rounding of the assembled matrix)")
        } else {
            format!(
                "twice the difference from N = {m}, at least {FLOOR_EPS} eps kappa |eta|^1.5 (geometric convergence)"
            )
        },
    ))
}
