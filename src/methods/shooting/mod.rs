//! Shooting: the eigenvalues of `L` as zeros of the characteristic determinant.
//!
//! `D(eta, sigma)` ([`characteristic`]) vanishes exactly at the eigenvalues; there is no
//! discretisation error, only rounding in the fundamental matrix. Eigenvalues are found
//! by complex Newton with analytic derivatives ([`jet`]), and the argument principle
//! ([`contour`]) counts the zeros in a rectangle so that completeness is certified:
//! every eigenvalue with `Re eta >= -R` lies in the rectangle of [`enclosure`], which
//! follows from the numerical range of `L` ([`crate::problem::max_real_part`]): for
//! `||y|| = 1`, `eta = -||y''||^2 - sigma <a y'', y>` with `0 <= a <= 1`, so
//! `Re eta <= -Y^2 + sigma Y` with `Y = ||y''||`, hence `Re eta <= sigma^2/4`, and
//! `|Im eta| <= sigma Y` with `Y <= sigma/2 + sqrt(sigma^2/4 + R)` whenever `Re eta >= -R`.
//! (An earlier bound through `||y'|| <= (1 + sqrt 2) ||y''||^(1/2)` reached
//! `Re eta <= 28 sigma^2`, a box ~100 times larger at the same certainty.)
//!
//! The bound is sharp at large `sigma`: the leading eigenvalues sit near `sigma^2/4`
//! (2.5e7 at `sigma = 1e4`). The count stays cheap once the quotients `D_eta/D`,
//! `D_b/D_a` are taken without overflow ([`contour::ratio`]).
//!
//! All four problems ([`Problem`]): the bound holds for each, and the rigid mode
//! `eta = 0` of a pinned base is a root of `D` like any other (seeded, found by Newton,
//! counted by the contour). The seeds use the unloaded beam of the base (cantilever or
//! pinned-free wavenumbers) shifted by the mean tension (`sigma`, or `sigma/2` for the
//! distributed load). These seeds miss the leading eigenvalues of the distributed load
//! at large sigma (they sit near `(sigma (1 - s))^2/4` at the base, not at the mean
//! tension's peak), and the count then found more roots than the seeds: Newton on `D`
//! deflated by the roots found (`Shooting::deflated_search`) completes the list
//! against the count already made, where the bisection of the enclosure took 5-8
//! times more evaluations of `D` (clamped, sigma = 1e4: 1984 against 10130; pinned:
//! 1605 against 8664). Measured on this machine (`follower spectrum --method shoot
//! --load distributed --count 6`, the whole command, load average 7-10 on 2 cores):
//! 0.09 s at sigma = 100, 0.12 s at 500, 0.4 s at 2000, 1.2 s at 1e4 (before the
//! deflation, in the same conditions: 7.2 s at 1e4), since each `D` is ~`||A'||/4`
//! Taylor steps instead of one exponential.
//! The tip load's `D` is a closed form in the roots of `r^4 + sigma r^2 + eta`
//! ([`closed_form`], ~1 us with `D_eta`), which made `follower critical --method shoot`
//! 20-30 times faster: [0, 200] in 0.1 s wall, [0, 1000] in 0.5-0.7 s of CPU (under
//! load 10 on 2 cores), against 2.2-4.5 s and 41 s with the exponential.

pub mod characteristic;
pub mod closed_form;
pub mod contour;
pub mod jet;
pub mod taylor;

use self::characteristic::{determinant_for, Formulation};
use self::contour::{count_zeros, ratio, Rect, Sample};
use self::jet::{Jet1, Jet11, Jet2};
use super::{Characteristic, Convergence, Derivatives, FirstDerivatives, Method, Tracked};
use crate::problem::{no_convergence, validate_sigma, Base, Error, Load, Problem, Result};
use crate::spectrum::{close_under_conjugation, Spectrum};
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// Most eigenvalues the shooting spectrum returns: past ~60 modes `|eta| ~ 1e8`
/// and the search box's contour costs more than the answer is worth.
pub const MAX_COUNT: usize = 60;

/// Tuning of the Newton iterations. Build by [`ShootingOptions::new`], or from `Default`
/// (tolerance `1e-15`, 60 iterations) and the `with_*` methods; [`Shooting::new`]
/// validates them.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ShootingOptions {
    /// Newton stops when the step is below `tolerance * max(1, |eta|)`
    /// (or the residual is at the rounding level of `D`).
    pub tolerance: f64,
    /// Most Newton steps per root before it reports no convergence.
    pub max_iterations: usize,
}

impl ShootingOptions {
    /// Newton tolerance `tolerance` (relative step size) and at most `max_iterations`
    /// steps per root ([`Shooting::new`] validates them).
    pub fn new(tolerance: f64, max_iterations: usize) -> Self {
        ShootingOptions {
            tolerance,
            max_iterations,
        }
    }

    /// The same options with Newton tolerance `tolerance` (relative step size).
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    /// The same options with at most `max_iterations` Newton steps per root.
    pub fn with_max_iterations(mut self, max_iterations: usize) -> Self {
        self.max_iterations = max_iterations;
        self
    }
}

impl Default for ShootingOptions {
    fn default() -> Self {
        ShootingOptions {
            tolerance: 1e-15,
            max_iterations: 60,
        }
    }
}

/// The shooting method.
#[derive(Debug, Clone, Default)]
pub struct Shooting {
    /// The base and load whose characteristic determinant `D(eta, sigma)` is solved.
    pub problem: Problem,
    /// Newton tolerance and iteration limit.
    pub options: ShootingOptions,
    /// How `D` is evaluated (closed form, second compound or fundamental matrix).
    pub formulation: Formulation,
}

/// A zero of `D` found by Newton.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// The eigenvalue, a zero of `D(., sigma)`.
    pub eta: C64,
    /// Rounding-limited uncertainty `roundoff(D)/|D_eta|` plus the last step.
    pub uncertainty: f64,
    /// Newton iterations taken.
    pub iterations: usize,
}

/// Roots `k` of the cantilever equation `1 + cos k cosh k = 0`, by Newton on
/// `cos k + 1/cosh k` (bounded, unlike the product) from `(n - 1/2) pi`.
pub fn cantilever_wavenumbers(count: usize) -> Vec<f64> {
    (1..=count)
        .map(|n| {
            let mut k = (n as f64 - 0.5) * PI;
            for _ in 0..50 {
                let f = k.cos() + 1.0 / k.cosh();
                let df = -k.sin() - k.tanh() / k.cosh();
                let step = f / df;
                k -= step;
                if step.abs() < 1e-16 * k {
                    break;
                }
            }
            k
        })
        .collect()
}

/// Roots `k` of `tan k = tanh k` (the pinned-free beam, `eta_n = -k_n^4` at
/// `sigma = 0` beside the rigid mode), by Newton on `sin k - cos k tanh k` from
/// `(n + 1/4) pi`.
pub fn pinned_wavenumbers(count: usize) -> Vec<f64> {
    (1..=count)
        .map(|n| {
            let mut k = (n as f64 + 0.25) * PI;
            for _ in 0..50 {
                let f = k.sin() - k.cos() * k.tanh();
                let df = k.cos() + k.sin() * k.tanh() - k.cos() / k.cosh().powi(2);
                let step = f / df;
                k -= step;
                if step.abs() < 1e-16 * k {
                    break;
                }
            }
            k
        })
        .collect()
}

/// The wavenumbers of the unloaded beam with this base (free tip).
fn base_wavenumbers(base: Base, count: usize) -> Vec<f64> {
    match base {
        Base::Clamped => cantilever_wavenumbers(count),
        Base::Pinned => pinned_wavenumbers(count),
    }
}

/// The rectangle that holds every eigenvalue with `Re eta >= -r` (module docs).
pub fn enclosure(sigma: f64, r: f64) -> Rect {
    let y_max = crate::problem::max_curvature_norm(sigma, r);
    // Any taller box is as good (its left edge still cuts at Re = -r); a minimum
    // height keeps the contour away from the real eigenvalues when sigma -> 0.
    let h = (sigma * y_max).max(0.25 * r.max(0.0));
    // The right edge clears the disc about sigma^2/4 where the closed form of D gives
    // way to the exponential (50 times dearer), so the count never evaluates there.
    Rect {
        re0: -r,
        re1: crate::problem::max_real_part(sigma) + 1.0 + closed_form::coincidence_radius(sigma),
        im0: -(h + 1.0),
        im1: h + 1.0,
    }
}

/// The rectangle that holds every eigenvalue with `Re eta >= 0`, left edge on the
/// imaginary axis.
pub fn unstable_enclosure(sigma: f64) -> Rect {
    Rect {
        re0: 0.0,
        ..enclosure(sigma, 0.0)
    }
}

impl Shooting {
    /// Shooting with the default options for `problem`.
    pub fn for_problem(problem: Problem) -> Result<Self> {
        Ok(Shooting {
            problem,
            ..Shooting::default()
        })
    }

    /// Shooting on the paper's problem with `options`; the tolerance must lie in
    /// `(0, 1e-2)` (else [`Error::InvalidParameter`] naming `tolerance`).
    pub fn new(options: ShootingOptions) -> Result<Self> {
        if !(options.tolerance.is_finite() && options.tolerance > 0.0 && options.tolerance < 1e-2) {
            return Err(Error::InvalidParameter {
                name: "tolerance",
                value: options.tolerance,
                reason: "Newton tolerance must lie in (0, 1e-2)".into(),
            });
        }
        Ok(Shooting {
            problem: Problem::PAPER,
            options,
            formulation: Formulation::default(),
        })
    }

    /// `D` and `D_eta` at `(eta, sigma)`.
    pub fn sample(&self, eta: C64, sigma: f64) -> Result<Sample> {
        let det = determinant_for(
            self.problem,
            Jet1::variable(eta),
            Jet1::constant(C64::new(sigma, 0.0)),
            self.formulation,
        )?;
        Ok(Sample {
            d: det.d.v,
            d_eta: det.d.e,
            roundoff: det.roundoff,
        })
    }

    /// `D` with first and second derivatives at `(eta, sigma)`.
    pub fn derivatives(&self, eta: C64, sigma: f64) -> Result<Derivatives> {
        let det = determinant_for(
            self.problem,
            Jet2::eta(eta),
            Jet2::sigma(C64::new(sigma, 0.0)),
            self.formulation,
        )?;
        let c = det.d.c;
        Ok(Derivatives {
            d: c[0],
            d_eta: c[1],
            d_sigma: c[2],
            d_eta_eta: 2.0 * c[3],
            d_eta_sigma: c[4],
            roundoff: det.roundoff,
            roundoff_eta: det.roundoff_eta,
        })
    }

    /// `D` with its first derivatives in `eta` and `sigma` at `(eta, sigma)`.
    pub fn first_derivatives(&self, eta: C64, sigma: f64) -> Result<FirstDerivatives> {
        let det = determinant_for(
            self.problem,
            Jet11::eta(eta),
            Jet11::sigma(C64::new(sigma, 0.0)),
            self.formulation,
        )?;
        Ok(FirstDerivatives {
            d: det.d.v,
            d_eta: det.d.e,
            d_sigma: det.d.s,
            roundoff: det.roundoff,
        })
    }

    /// Complex Newton on `D(., sigma)` from `guess`.
    pub fn newton(&self, sigma: f64, guess: C64) -> Result<Root> {
        let mut eta = guess;
        let mut last_step = f64::INFINITY;
        for it in 1..=self.options.max_iterations {
            let s = self
                .sample(eta, sigma)
                .map_err(|e| no_convergence(&format!("Newton on D(eta, {sigma}) ({e})"), it, f64::NAN, guess))?;
            let floor = s.roundoff / s.d_eta.norm();
            let step = ratio(s.d, s.d_eta);
            if s.d.norm() <= s.roundoff {
                // At the noise level the Newton step is still the best correction
                // available (it costs nothing more): take it.
                if step.re.is_finite() && step.im.is_finite() && step.norm() <= floor {
                    eta -= step;
                }
                return Ok(Root {
                    eta,
                    uncertainty: floor + last_step.min(floor),
                    iterations: it,
                });
            }
            if !step.re.is_finite() || !step.im.is_finite() {
                return Err(no_convergence("Newton on D (zero derivative)", it, s.d.norm(), guess));
            }
            eta -= step;
            let tol = self.options.tolerance * eta.norm().max(1.0);
            if step.norm() <= tol.max(floor) {
                return Ok(Root {
                    eta,
                    uncertainty: floor + step.norm(),
                    iterations: it,
                });
            }
            last_step = step.norm();
        }
        Err(no_convergence(
            &format!("Newton on D(eta, sigma = {sigma})"),
            self.options.max_iterations,
            last_step,
            guess,
        ))
    }

    /// Number of zeros of `D(., sigma)` inside `rect`.
    pub fn count_in(&self, sigma: f64, rect: &Rect) -> Result<i64> {
        let f = |z: C64| self.sample(z, sigma);
        Ok(count_zeros(&f, rect)?.0)
    }

    /// The number of eigenvalues with `Re eta > 0`, certified by the argument
    /// principle over [`unstable_enclosure`]. Fails at a crossing (zero on the contour).
    pub fn count_unstable(&self, sigma: f64) -> Result<i64> {
        validate_sigma(sigma)?;
        self.count_in(sigma, &unstable_enclosure(sigma))
    }

    /// All zeros inside `rect`, given their number `n`, by recursive bisection of the
    /// rectangle with a count on each piece and Newton once a piece holds one zero.
    fn isolate(&self, sigma: f64, rect: Rect, n: i64, depth: usize, out: &mut Vec<C64>) -> Result<()> {
        if n <= 0 {
            return Ok(());
        }
        let center = rect.center();
        if n == 1 {
            if let Ok(root) = self.newton(sigma, center) {
                if rect.contains(root.eta) {
                    out.push(root.eta);
                    return Ok(());
                }
            }
        }
        let size = rect.width().max(rect.height());
        if depth > 80 || size <= 1e-9 * center.norm().max(1.0) {
            // A cluster (a double root at an exceptional point): Newton converges
            // linearly to it; report it with its multiplicity.
            let eta = self.newton(sigma, center).map(|r| r.eta).unwrap_or(center);
            out.extend(std::iter::repeat_n(eta, n as usize));
            return Ok(());
        }
        // Off-centre cuts keep the real axis (where real eigenvalues sit) off the cuts.
        for t in [0.5123, 0.4571, 0.5437, 0.3917] {
            let (a, b) = rect.split(t);
            if let Ok(na) = self.count_in(sigma, &a) {
                self.isolate(sigma, a, na, depth + 1, out)?;
                return self.isolate(sigma, b, n - na, depth + 1, out);
            }
        }
        Err(no_convergence(
            "isolating zeros of D (every cut met a zero)",
            depth,
            size,
            center,
        ))
    }

    /// Newton from seeds near where eigenvalues are expected: the cantilever values
    /// shifted by `sigma k^2`, and complex points between neighbours (pairs born at
    /// exceptional points; `thorough` seeds more of them). Fast; completeness is
    /// checked afterwards by the argument principle.
    ///
    /// The leading eigenvalues sit near the top of `-k^4 + sigma k^2`, at
    /// `k* = sqrt(sigma/2)` (value `sigma^2/4`), i.e. mode `k*/pi + 1/2`. Once that mode
    /// lies past the first `count + 4` (sigma above ~400 for count 1), the same seeds
    /// are added for the `count + 4` modes either side of it: without them Newton
    /// from the low modes never reaches the leading pair and the enclosure had to be
    /// searched by bisection (measured at sigma = 1e4, count 2: 0.9 s).
    fn seeded_roots(&self, sigma: f64, count: usize, thorough: bool) -> Vec<C64> {
        let group = count + 4;
        // The mean tension over sigma: 1 for the tip load, 1/2 for the distributed one.
        let tension = match self.problem.load {
            Load::Tip => sigma,
            Load::Distributed => 0.5 * sigma,
        };
        let peak = ((0.5 * tension).sqrt() / PI + 0.5).round() as usize;
        let near_peak = (peak >= group).then(|| peak.saturating_sub(group).max(group)..peak + group);
        let ks = base_wavenumbers(self.problem.base, near_peak.as_ref().map_or(group, |g| g.end));
        // The rigid mode of a pinned base, eta = 0 at every sigma.
        let mut seeds: Vec<C64> = if self.problem.has_rigid_mode() {
            vec![C64::new(0.0, 0.0)]
        } else {
            Vec::new()
        };
        for (i, range) in std::iter::once(0..group).chain(near_peak).enumerate() {
            let centres: Vec<f64> = ks[range].iter().map(|k| -k.powi(4) + tension * k * k).collect();
            seeds.extend(centres.iter().map(|&x| C64::new(x, 0.0)));
            let (pairs, fractions): (usize, &[f64]) = if thorough {
                (centres.len() - 1, &[0.1, 0.5, 1.0])
            } else if i == 0 {
                (count.div_ceil(2).min(centres.len() - 1), &[0.5])
            } else {
                (centres.len() - 1, &[0.5])
            };
            for w in centres.windows(2).take(pairs) {
                let mid = 0.5 * (w[0] + w[1]);
                let gap = (w[0] - w[1]).abs();
                seeds.extend(fractions.iter().map(|f| C64::new(mid, f * gap)));
            }
        }
        let mut roots: Vec<C64> = Vec::new();
        for seed in seeds {
            if let Ok(root) = self.newton(sigma, seed) {
                let z = if root.eta.im < 0.0 { root.eta.conj() } else { root.eta };
                if !roots.iter().any(|r| (r - z).norm() <= 1e-8 * z.norm().max(1.0)) {
                    roots.push(z);
                }
            }
        }
        roots
    }

    /// Newton on `D(eta) / prod (eta - r)` over the known roots `r` (with their
    /// conjugates): the known zeros are divided out, so Newton is drawn to the others.
    /// Seeds lie just above the real axis across `rect` (the leading eigenvalues of a
    /// strongly loaded filament sit near it), right to left, until `rect` holds `n`
    /// roots. Each root found is polished by plain Newton on `D` (as every other
    /// root) and kept only if that lands on a root not yet known. Returns the known
    /// roots with those found, closed under conjugation and sorted.
    fn deflated_search(&self, sigma: f64, rect: &Rect, n: i64, mut known: Vec<C64>) -> Vec<C64> {
        let seeds = 2 * (n as usize).saturating_sub(known.iter().filter(|z| rect.contains(**z)).count()) + 4;
        let width = rect.width() / seeds as f64;
        let is_known = |known: &[C64], z: C64| known.iter().any(|r| (r - z).norm() <= 1e-8 * z.norm().max(1.0));
        for j in 0..seeds {
            if known.iter().filter(|z| rect.contains(**z)).count() as i64 >= n {
                break;
            }
            let mut z = C64::new(rect.re1 - (j as f64 + 0.5) * width, 0.25 * width);
            let mut converged = false;
            for _ in 0..self.options.max_iterations {
                let Ok(s) = self.sample(z, sigma) else { break };
                let pole: C64 = known.iter().map(|r| 1.0 / (z - r)).sum();
                let step = 1.0 / (ratio(s.d_eta, s.d) - pole);
                if !(step.re.is_finite() && step.im.is_finite()) {
                    break;
                }
                z -= step;
                if step.norm() <= 1e-10 * z.norm().max(1.0) {
                    converged = true;
                    break;
                }
            }
            if !converged {
                continue;
            }
            if let Ok(root) = self.newton(sigma, z) {
                let z = if root.eta.im < 0.0 { root.eta.conj() } else { root.eta };
                if !is_known(&known, z) {
                    let upper: Vec<C64> = known.iter().copied().filter(|r| r.im >= 0.0).chain([z]).collect();
                    known = close_under_conjugation(&upper);
                }
            }
        }
        known
    }

    /// The seeded roots, if the argument principle confirms that they are all the
    /// eigenvalues with real part above a cut past the `count`-th one.
    fn certified_roots(&self, sigma: f64, count: usize, thorough: bool) -> Result<Option<Vec<C64>>> {
        let all = close_under_conjugation(&self.seeded_roots(sigma, count, thorough));
        // The cut R sits midway between the count-th eigenvalue and the next one
        // with a smaller real part.
        let Some(kth) = all.get(count.saturating_sub(1)) else {
            return Ok(None);
        };
        let Some(next) = all.iter().find(|z| z.re < kth.re - 1e-9 * kth.norm().max(1.0)) else {
            return Ok(None);
        };
        let rect = enclosure(sigma, -0.5 * (kth.re + next.re));
        let inside = all.iter().filter(|z| rect.contains(**z)).count() as i64;
        let n = self.count_in(sigma, &rect)?;
        if n == inside {
            return Ok(Some(all));
        }
        // The count says some roots in the rectangle were missed: look for them with
        // Newton on D deflated by the roots found (the count already made certifies the
        // completed list; a double root is not found this way and is left to `isolate`).
        if n > inside {
            let completed = self.deflated_search(sigma, &rect, n, all.clone());
            if completed.iter().filter(|z| rect.contains(**z)).count() as i64 == n {
                return Ok(Some(completed));
            }
        }
        if !thorough {
            return Ok(None);
        }
        let mut found = Vec::new();
        self.isolate(sigma, rect, n, 0, &mut found)?;
        Ok(Some(found))
    }
}

impl Method for Shooting {
    fn problem(&self) -> Problem {
        self.problem
    }

    fn name(&self) -> &'static str {
        "shoot"
    }
    fn resolution(&self) -> Option<usize> {
        None
    }
    fn convergence(&self) -> Convergence {
        Convergence::Exact
    }

    /// The leading `count` eigenvalues, certified complete: Newton from seeds, then
    /// the argument principle over the enclosure of `Re eta >= -R` (R between the
    /// last kept and the next eigenvalue) must count exactly the roots found; if not,
    /// more seeds, and last the rectangle is searched exhaustively by bisection.
    fn spectrum(&self, sigma: f64, count: usize) -> Result<Spectrum> {
        validate_sigma(sigma)?;
        super::validate_count("shoot", count, MAX_COUNT)?;
        let quick = self.certified_roots(sigma, count, false).ok().flatten();
        let roots = match quick {
            Some(r) => r,
            None => self.certified_roots(sigma, count, true)?.unwrap_or_default(),
        };
        if roots.len() < count {
            return Err(Error::NotCertified {
                what: format!(
                    "shooting spectrum at sigma = {sigma} (Newton tolerance {:e}; the argument principle's count)",
                    self.options.tolerance
                ),
                found: roots.len(),
                count,
            });
        }
        Ok(Spectrum::new(self.problem, sigma, "shoot", None, roots, count))
    }

    fn eigenvalue_near(&self, sigma: f64, guess: C64) -> Result<Tracked> {
        validate_sigma(sigma)?;
        if !(guess.re.is_finite() && guess.im.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "guess",
                value: f64::NAN,
                reason: "eigenvalue guess must be finite".into(),
            });
        }
        let root = self.newton(sigma, guess)?;
        let d = self.first_derivatives(root.eta, sigma)?;
        Ok(Tracked {
            eta: root.eta,
            deta_dsigma: -ratio(d.d_sigma, d.d_eta),
        })
    }

    fn with_resolution(&self, _n: usize) -> Result<Box<dyn Method>> {
        Ok(Box::new(self.clone()))
    }

    fn characteristic(&self) -> Option<&dyn Characteristic> {
        Some(self)
    }
}

impl Characteristic for Shooting {
    fn derivatives(&self, eta: C64, sigma: f64) -> Result<Derivatives> {
        Shooting::derivatives(self, eta, sigma)
    }
    fn first_derivatives(&self, eta: C64, sigma: f64) -> Result<FirstDerivatives> {
        Shooting::first_derivatives(self, eta, sigma)
    }
    fn tolerance(&self) -> f64 {
        self.options.tolerance
    }
    fn max_iterations(&self) -> usize {
        self.options.max_iterations
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_force_spectrum_is_the_cantilever_closed_form() {
        // Closed form: eta_n = -k_n^4 with 1 + cos k cosh k = 0.
        let s = Shooting::default().spectrum(0.0, 5).unwrap();
        for (eta, k) in s.eigenvalues.iter().zip(cantilever_wavenumbers(5)) {
            let exact = -k.powi(4);
            assert!((eta - exact).norm() <= 1e-13 * exact.abs(), "{eta} vs {exact}");
        }
    }

    #[test]
    fn exactly_one_unstable_pair_between_the_two_crossings() {
        // Paper: "for sigma0 < sigma < 174.6 there is only the single pair".
        let sh = Shooting::default();
        assert_eq!(sh.count_unstable(30.0).unwrap(), 0);
        assert_eq!(sh.count_unstable(100.0).unwrap(), 2);
        assert_eq!(sh.count_unstable(180.0).unwrap(), 4);
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let sh = Shooting::default();
        assert!(sh.spectrum(f64::NAN, 4).is_err());
        assert!(sh.spectrum(10.0, 0).is_err());
        assert!(sh.spectrum(10.0, MAX_COUNT + 1).is_err());
        assert!(sh.eigenvalue_near(10.0, C64::new(f64::NAN, 0.0)).is_err());
        assert!(Shooting::new(ShootingOptions {
            tolerance: -1.0,
            max_iterations: 5
        })
        .is_err());
    }
}
