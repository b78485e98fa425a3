//! The characteristic equation in arbitrary precision: reference values of the
//! Hopf and exceptional points against which the double-precision methods'
//! true errors are measured.
//!
//! # Equations
//!
//! `L y = eta y`, `L = -d^4/ds^4 - sigma d^2/ds^2` on `[0, 1]`,
//! `y(0) = y'(0) = 0`, `y''(1) = y'''(1) = 0`. With `Y = (y, y', y'', y''')`
//! the ODE `y'''' + sigma y'' + eta y = 0` reads `Y' = A Y`,
//!
//! ```text
//! A = [[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [-eta, 0, -sigma, 0]],  Phi = expm(A).
//! ```
//!
//! Solutions with `y(0) = y'(0) = 0` start from `e3, e4`; the free-end
//! conditions give the characteristic determinant (0-based indices)
//!
//! ```text
//! D(eta, sigma) = Phi_22 Phi_33 - Phi_23 Phi_32,
//! ```
//!
//! an entire function of `eta` whose zeros are the eigenvalues; `D` is real
//! for real `(eta, sigma)`.
//!
//! - Hopf point: real `(sigma, omega)` with `D(i omega, sigma) = 0`; there
//!   `a + b i = d eta / d sigma = -D_sigma / D_eta` (implicit differentiation).
//! - Exceptional point (two real eigenvalues merge): real `(sigma, eta)` with
//!   `D = 0` and `D_eta = 0`.
//!
//! # The other problems
//!
//! The `*_for` functions take a [`Problem`]. A pinned base (`y(0) = y''(0) = 0`)
//! starts from `e2, e4` (1-based; `y'`, `y'''`), so `D = Phi_21 Phi_33 - Phi_23 Phi_31`
//! (0-based), and `D(0, sigma) = 0` for every sigma (the rigid rotation `y = s`). The
//! distributed load `y'''' + sigma (1 - s) y'' + eta y = 0` has no single exponential:
//! its two columns are summed as power series on `2^m` steps of `[0, 1]`
//! (module `variable`). A real crossing (a real eigenvalue through 0) solves
//! `D(0, sigma) = 0` (clamped) or, since `D = eta G` with the rigid mode,
//! `G(0, sigma) = D_eta(0, sigma) = 0` (pinned): [`real_crossing_for`].
//!
//! # Why high precision
//!
//! The double-precision methods (`fd2`, `fd4`, `cheb`, `shoot`) are judged by
//! their *true* errors. That needs values whose own error is negligible:
//! here every quantity is computed at 256 bits (~77 digits), repeated at 320
//! bits, and the difference is reported as the error estimate (typically
//! below 1e-60, far below any double-precision error).
//!
//! # Method
//!
//! `expm(A)` by exact power-of-two balancing, scaling and squaring, and a
//! Taylor series summed until its terms fall below the working precision
//! (module `hp`). Derivatives are carried as truncated Taylor *jets* in
//! `(delta eta, delta sigma)` (total degree 2) through the same exponential
//! and the determinant. Jets were chosen over the block-triangular Fréchet
//! trick because one pass gives all first and second derivatives of the
//! determinant directly (the Fréchet route needs 8x8 blocks per direction
//! and 12x12 or 16x16 blocks for second and mixed derivatives, then the
//! chain rule through the determinant), and because `A` stays sparse: a
//! Taylor step costs two jet products per column, and the jets cost ~15
//! complex products per scalar product instead of a 27-64 times larger
//! matrix.
//!
//! All Newton solves use the exact Jacobian from the jets and stop when the
//! relative step is below `2^-(7/8 bits)`.

mod hp;
mod variable;

use crate::problem::{finite, no_convergence, validate_sigma, Error, Result};
use crate::problem::{Base, Load, Problem};
use crate::C64;
use hp::{characteristic_for, reprec, to_f64, Cx, Order, Real};
use serde::{Deserialize, Serialize};

/// Working precisions and stopping rules for the high-precision solves: `Default` and the
/// `with_*` methods.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct ReferenceOptions {
    /// Working precision in bits (default 256, ~77 decimal digits).
    pub precision_bits: u32,
    /// Precision of the repeated solve used for the error estimate (default 320).
    pub check_precision_bits: u32,
    /// Newton iterations allowed per solve (default 40).
    pub max_iterations: usize,
    /// Significant decimal digits written (default 40; never more than agree
    /// between the two precisions).
    pub digits: usize,
}

impl Default for ReferenceOptions {
    fn default() -> Self {
        ReferenceOptions {
            precision_bits: 256,
            check_precision_bits: 320,
            max_iterations: 40,
            digits: 40,
        }
    }
}

impl ReferenceOptions {
    /// The same options at a working precision of `bits`.
    pub fn with_precision_bits(mut self, bits: u32) -> Self {
        self.precision_bits = bits;
        self
    }

    /// The same options with the error-estimating solve at `bits`.
    pub fn with_check_precision_bits(mut self, bits: u32) -> Self {
        self.check_precision_bits = bits;
        self
    }

    /// The same options allowing `max_iterations` Newton iterations per solve.
    pub fn with_max_iterations(mut self, max_iterations: usize) -> Self {
        self.max_iterations = max_iterations;
        self
    }

    /// The same options writing `digits` significant digits.
    pub fn with_digits(mut self, digits: usize) -> Self {
        self.digits = digits;
        self
    }

    fn validate(&self) -> Result<()> {
        let bad = |name: &'static str, value: f64, reason: &str| {
            Err(Error::InvalidParameter {
                name,
                value,
                reason: reason.into(),
            })
        };
        if !(64..=4096).contains(&self.precision_bits) {
            return bad("precision-bits", self.precision_bits as f64, "must lie in [64, 4096]");
        }
        if self.check_precision_bits <= self.precision_bits || self.check_precision_bits > 8192 {
            return bad(
                "check-precision-bits",
                self.check_precision_bits as f64,
                "must exceed precision-bits (and be at most 8192)",
            );
        }
        if self.max_iterations == 0 {
            return bad("max-iterations", 0.0, "must be positive");
        }
        if !(1..=1000).contains(&self.digits) {
            return bad("digits", self.digits as f64, "must lie in [1, 1000]");
        }
        Ok(())
    }
}

/// One high-precision number with its error estimate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HpValue {
    /// Decimal value, `min(digits, agreeing_digits)` significant digits.
    pub decimal: String,
    /// The same, rounded to a double.
    pub approx: f64,
    /// Absolute error estimate: max of |value - value at the check precision|
    /// and the last Newton step in this unknown (where there is one).
    pub error_estimate: f64,
    /// Significant decimal digits on which the two precisions agree.
    pub agreeing_digits: u32,
}

/// How a reference value was obtained.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// What was solved and how.
    pub method: String,
    /// Names of the unknowns, in the order of `seed`.
    pub unknowns: String,
    /// The double-precision starting point.
    pub seed: Vec<f64>,
    /// Working precision (bits).
    pub precision_bits: u32,
    /// Precision of the repeated solve (bits).
    pub check_precision_bits: u32,
    /// Newton iterations at the working precision (from the seed).
    pub iterations: usize,
    /// Newton iterations at the check precision (from the working-precision result).
    pub check_iterations: usize,
    /// Largest relative Newton step of the last iteration at the working precision.
    pub last_step: f64,
    /// |D| (and |D_eta| for exceptional points) at the working-precision solution.
    pub residual: f64,
}

/// A Hopf point `D(i omega, sigma) = 0` and `a + b i = d eta/d sigma` there.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HopfReference {
    /// The Hopf force `sigma0`.
    pub sigma: HpValue,
    /// The Hopf frequency `omega0` (`eta = i omega0`).
    pub omega: HpValue,
    /// `Re d eta/d sigma` (speed at which the pair crosses the imaginary axis).
    pub a: HpValue,
    /// `Im d eta/d sigma` (for the root with `Im eta = +omega > 0`).
    pub b: HpValue,
    /// How it was solved.
    pub provenance: Provenance,
}

/// An exceptional point: a real double zero of `D` (`D = D_eta = 0`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExceptionalReference {
    /// The force at the exceptional point.
    pub sigma: HpValue,
    /// The real double eigenvalue there.
    pub eta: HpValue,
    /// How it was solved.
    pub provenance: Provenance,
}

/// A real crossing: a real eigenvalue passing through `eta = 0` (divergence).
/// Clamped base: `D(0, sigma) = 0`. Pinned base: `D = eta G` (the rigid mode), and
/// the crossing is `G(0, sigma) = D_eta(0, sigma) = 0`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RealCrossingReference {
    /// The force at which the real eigenvalue reaches 0.
    pub sigma: HpValue,
    /// `d eta/d sigma` of the crossing eigenvalue: `-D_sigma/D_eta` (clamped),
    /// `-G_sigma/G_eta = -2 D_eta_sigma/D_eta_eta` at `eta = 0` (pinned).
    pub deta_dsigma: HpValue,
    /// How it was solved.
    pub provenance: Provenance,
}

/// One eigenvalue `eta` (a zero of `D(., sigma)`) at a given double `sigma`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EigenvalueReference {
    /// The follower force (a double, given).
    pub sigma: f64,
    /// `Re eta`.
    pub re: HpValue,
    /// `Im eta`.
    pub im: HpValue,
    /// How it was solved.
    pub provenance: Provenance,
}

/// Everything recorded in `verification/references.toml`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct References {
    /// What the file is and how it was made.
    pub note: String,
    /// The Hopf points.
    pub hopf: Vec<HopfReference>,
    /// The exceptional points.
    pub exceptional: Vec<ExceptionalReference>,
}

/// Double-precision seeds: Hopf `(sigma, omega)`, exceptional `(sigma, eta)`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Seeds {
    /// Hopf points `(sigma, omega)`.
    pub hopf: Vec<(f64, f64)>,
    /// Exceptional points `(sigma, eta)`.
    pub exceptional: Vec<(f64, f64)>,
}

/// `D` and its first derivatives, rounded to doubles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Determinant {
    /// `D(eta, sigma)`.
    pub d: C64,
    /// `dD/d eta`.
    pub d_eta: C64,
    /// `dD/d sigma`.
    pub d_sigma: C64,
}

const METHOD_EXPM: &str = "D = Phi22 Phi33 - Phi23 Phi32 (0-based) of Phi = expm(A), \
A = [[0,1,0,0],[0,0,1,0],[0,0,0,1],[-eta,0,-sigma,0]], in binary floating point (dashu-float) \
at the working precision: exact power-of-two balancing, scaling to ||X||_1 <= 1/2, Taylor series \
summed to 2^-(bits+16), squaring; derivatives in (eta, sigma) carried as total-degree-2 Taylor \
jets through the exponential and the determinant.";

/// How `D` of `problem` is computed: [`METHOD_EXPM`] for the paper's problem
/// (word for word, as recorded in `verification/references.toml`).
fn method_text(problem: Problem) -> String {
    if problem.is_paper() {
        return METHOD_EXPM.into();
    }
    let minor = match problem.base {
        Base::Clamped => "D = Phi22 Phi33 - Phi23 Phi32",
        Base::Pinned => "D = Phi21 Phi33 - Phi23 Phi31",
    };
    let phi = match problem.load {
        Load::Tip => {
            "Phi = expm(A), A = [[0,1,0,0],[0,0,1,0],[0,0,0,1],[-eta,0,-sigma,0]], by exact \
                      power-of-two balancing, scaling to ||X||_1 <= 1/2, Taylor series summed to \
                      2^-(bits+16), squaring"
        }
        Load::Distributed => {
            "Phi the fundamental matrix of Y' = A(s) Y, A(s) = [[0,1,0,0],[0,0,1,0],\
                              [0,0,0,1],[-eta,0,-sigma (1 - s),0]], balanced by powers of two and \
                              summed as its Taylor series on 2^m steps of [0, 1] to 2^-(bits+16)"
        }
    };
    format!(
        "{}: {minor} (0-based) of {phi}, in binary floating point (dashu-float) at the working \
         precision; derivatives in (eta, sigma) carried as total-degree-2 Taylor jets.",
        problem.label()
    )
}

fn c64(z: &Cx) -> C64 {
    C64::new(to_f64(&z.re), to_f64(&z.im))
}

fn bits_of(b: u32) -> usize {
    b as usize
}

/// Double-precision `D(eta, sigma)` with `D_eta`, `D_sigma`, computed at `bits`.
pub fn determinant(eta: C64, sigma: f64, bits: u32) -> Result<Determinant> {
    determinant_for(Problem::PAPER, eta, sigma, bits)
}

/// [`determinant`] of `problem` (module docs: the minor and the integrator it uses).
pub fn determinant_for(problem: Problem, eta: C64, sigma: f64, bits: u32) -> Result<Determinant> {
    finite("eta (real part)", eta.re)?;
    finite("eta (imaginary part)", eta.im)?;
    finite("sigma", sigma)?;
    let b = bits_of(bits).max(64);
    let e = Cx::new(hp::real(eta.re, b)?, hp::real(eta.im, b)?);
    let der = characteristic_for(problem, &e, &hp::real(sigma, b)?, b, Order::First)?;
    Ok(Determinant {
        d: c64(&der.d),
        d_eta: c64(&der.d_eta),
        d_sigma: c64(&der.d_sigma),
    })
}

/// `|x|` as a double.
fn absf(x: &Real) -> f64 {
    to_f64(x).abs()
}

fn rel_step(step: &Real, x: &Real) -> f64 {
    absf(step) / absf(x).max(1.0)
}

fn tolerance(bits: usize) -> f64 {
    2f64.powi(-((bits - bits / 8) as i32))
}

/// Result of one Newton run.
struct Run {
    /// Unknowns at the solution.
    x: Vec<Real>,
    /// Derived quantities at the solution (a, b for Hopf points).
    derived: Vec<Real>,
    iterations: usize,
    /// Last step of each unknown, absolute.
    last_abs: Vec<f64>,
    last_rel: f64,
    residual: f64,
}

/// Newton for a Hopf point from `(sigma, omega)` at `bits`.
fn hopf_run(problem: Problem, sigma: Real, omega: Real, bits: usize, max_it: usize, start: &str) -> Result<Run> {
    let (mut s, mut w) = (sigma, omega);
    let tol = tolerance(bits);
    let mut last_res = f64::NAN;
    for it in 1..=max_it {
        let eta = Cx::new(hp::zero(bits), w.clone());
        let der = characteristic_for(problem, &eta, &s, bits, Order::First)?;
        last_res = der.d.mag();
        // d/d sigma = D_sigma, d/d omega = i D_eta.
        let dw = der.d_eta.mul_i();
        let (j00, j01, j10, j11) = (&der.d_sigma.re, &dw.re, &der.d_sigma.im, &dw.im);
        let det = j00 * j11 - j01 * j10;
        if absf(&det) == 0.0 {
            return Err(no_convergence("Hopf Newton (singular Jacobian)", it, last_res, start));
        }
        let ds = (&der.d.re * j11 - j01 * &der.d.im) / &det;
        let dwv = (j00 * &der.d.im - j10 * &der.d.re) / &det;
        s -= &ds;
        w -= &dwv;
        let step = rel_step(&ds, &s).max(rel_step(&dwv, &w));
        if !step.is_finite() || absf(&s) > 1e8 || absf(&w) > 1e12 {
            return Err(no_convergence("Hopf Newton (diverged)", it, last_res, start));
        }
        if step <= tol {
            let eta = Cx::new(hp::zero(bits), w.clone());
            let der = characteristic_for(problem, &eta, &s, bits, Order::First)?;
            let slope = der.d_sigma.div(&der.d_eta).neg();
            let (a, mut b) = (slope.re, slope.im);
            if to_f64(&w) < 0.0 {
                // Report the root with positive imaginary part (the conjugate).
                w = -w;
                b = -b;
            }
            return Ok(Run {
                x: vec![s, w],
                derived: vec![a, b],
                iterations: it,
                last_abs: vec![absf(&ds), absf(&dwv)],
                last_rel: step,
                residual: der.d.mag(),
            });
        }
    }
    Err(no_convergence("Hopf Newton", max_it, last_res, start))
}

/// Newton for an exceptional point from `(sigma, eta)` (both real) at `bits`.
fn exceptional_run(problem: Problem, sigma: Real, eta: Real, bits: usize, max_it: usize, start: &str) -> Result<Run> {
    let (mut s, mut e) = (sigma, eta);
    let tol = tolerance(bits);
    let mut last_res = f64::NAN;
    for it in 1..=max_it {
        let der = characteristic_for(problem, &Cx::from_real(e.clone(), bits), &s, bits, Order::Second)?;
        last_res = der.d.mag().max(der.d_eta.mag());
        let (f0, f1) = (&der.d.re, &der.d_eta.re);
        let (j00, j01, j10, j11) = (&der.d_sigma.re, &der.d_eta.re, &der.d_eta_sigma.re, &der.d_eta_eta.re);
        let det = j00 * j11 - j01 * j10;
        if absf(&det) == 0.0 {
            return Err(no_convergence(
                "exceptional-point Newton (singular Jacobian)",
                it,
                last_res,
                start,
            ));
        }
        let ds = (f0 * j11 - j01 * f1) / &det;
        let de = (j00 * f1 - j10 * f0) / &det;
        s -= &ds;
        e -= &de;
        let step = rel_step(&ds, &s).max(rel_step(&de, &e));
        if !step.is_finite() || absf(&s) > 1e8 || absf(&e) > 1e14 {
            return Err(no_convergence(
                "exceptional-point Newton (diverged)",
                it,
                last_res,
                start,
            ));
        }
        if step <= tol {
            let der = characteristic_for(problem, &Cx::from_real(e.clone(), bits), &s, bits, Order::First)?;
            return Ok(Run {
                x: vec![s, e],
                derived: vec![],
                iterations: it,
                last_abs: vec![absf(&ds), absf(&de)],
                last_rel: step,
                residual: der.d.mag().max(der.d_eta.mag()),
            });
        }
    }
    Err(no_convergence("exceptional-point Newton", max_it, last_res, start))
}

/// Newton in `sigma` on `F(sigma) = D(0, sigma)` (clamped) or `D_eta(0, sigma)`
/// (pinned) at `bits`; `derived` holds `d eta/d sigma` of the crossing eigenvalue.
fn real_crossing_run(problem: Problem, sigma: Real, bits: usize, max_it: usize, start: &str) -> Result<Run> {
    let mut s = sigma;
    let tol = tolerance(bits);
    let zero = Cx::zero(bits);
    let pinned = problem.has_rigid_mode();
    let mut last_res = f64::NAN;
    for it in 1..=max_it {
        let der = characteristic_for(problem, &zero, &s, bits, Order::Second)?;
        let (f, df) = if pinned {
            (&der.d_eta.re, &der.d_eta_sigma.re)
        } else {
            (&der.d.re, &der.d_sigma.re)
        };
        last_res = absf(f);
        if absf(df) == 0.0 {
            return Err(no_convergence(
                "real-crossing Newton (zero derivative)",
                it,
                last_res,
                start,
            ));
        }
        let ds = f / df;
        s -= &ds;
        let step = rel_step(&ds, &s);
        if !step.is_finite() || absf(&s) > 1e8 {
            return Err(no_convergence("real-crossing Newton (diverged)", it, last_res, start));
        }
        if step <= tol {
            let der = characteristic_for(problem, &zero, &s, bits, Order::Second)?;
            let (slope, residual) = if pinned {
                let two = hp::real(2.0, bits)?;
                (-(&two * &der.d_eta_sigma.re) / &der.d_eta_eta.re, der.d_eta.mag())
            } else {
                (-der.d_sigma.re.clone() / &der.d_eta.re, der.d.mag())
            };
            return Ok(Run {
                x: vec![s],
                derived: vec![slope],
                iterations: it,
                last_abs: vec![absf(&ds)],
                last_rel: step,
                residual,
            });
        }
    }
    Err(no_convergence("real-crossing Newton", max_it, last_res, start))
}

/// Newton for one complex eigenvalue `eta` at fixed (high-precision) `sigma`.
fn eigenvalue_run(problem: Problem, sigma: &Real, eta: Cx, bits: usize, max_it: usize, start: &str) -> Result<Run> {
    let mut e = eta;
    let tol = tolerance(bits);
    let mut last_res = f64::NAN;
    let mut previous_step = f64::INFINITY;
    for it in 1..=max_it {
        let der = characteristic_for(problem, &e, sigma, bits, Order::First)?;
        last_res = der.d.mag();
        if der.d_eta.mag() == 0.0 {
            return Err(no_convergence("eigenvalue Newton (D_eta = 0)", it, last_res, start));
        }
        let de = der.d.div(&der.d_eta);
        e = e.sub(&de);
        let scale = e.mag().max(1.0);
        let step = de.mag() / scale;
        if !step.is_finite() || scale > 1e14 {
            return Err(no_convergence("eigenvalue Newton (diverged)", it, last_res, start));
        }
        // The 2x2 minor of expm(A) loses ~e^(r1 - r2) to cancellation at large |eta|
        // (23 of 77 digits at eta = -5e5, sigma = 20), so Newton can stall above `tol`:
        // a step that no longer halves, with half the digits or more, is the noise
        // level, and the last step (the error estimate) says how many digits are left.
        let stalled = it >= 3 && step <= tolerance(2 * bits / 3) && step >= 0.5 * previous_step;
        previous_step = step;
        if step <= tol || stalled {
            let der = characteristic_for(problem, &e, sigma, bits, Order::Value)?;
            return Ok(Run {
                x: vec![e.re, e.im],
                derived: vec![],
                iterations: it,
                last_abs: vec![absf(&de.re), absf(&de.im)],
                last_rel: step,
                residual: der.d.mag(),
            });
        }
    }
    Err(no_convergence("eigenvalue Newton", max_it, last_res, start))
}

/// Decimal string of `x` with `digits` significant digits.
fn decimal(x: &Real, digits: usize) -> String {
    x.clone().with_base_and_precision::<10>(digits).value().to_string()
}

/// Combines the working-precision and check-precision values of one quantity.
fn hp_value(primary: &Real, check: &Real, step: f64, bits: usize, digits: usize) -> HpValue {
    let cb = check.precision().max(bits);
    let diff = absf(&(reprec(primary, cb) - check));
    let mag = absf(check);
    let max_digits = (bits as f64 * std::f64::consts::LOG10_2).floor() as u32;
    let agreeing = if diff == 0.0 {
        max_digits
    } else if mag == 0.0 {
        0
    } else {
        (-(diff / mag).log10()).floor().clamp(0.0, max_digits as f64) as u32
    };
    let shown = digits.min(agreeing.max(1) as usize);
    HpValue {
        decimal: decimal(primary, shown),
        approx: to_f64(primary),
        error_estimate: diff.max(step),
        agreeing_digits: agreeing,
    }
}

/// Runs `run` at the working precision from the seed, then again at the check
/// precision from the working result.
fn two_precisions<F>(start: Vec<Real>, opts: &ReferenceOptions, run: F) -> Result<(Run, Run)>
where
    F: Fn(Vec<Real>, usize, usize) -> Result<Run>,
{
    opts.validate()?;
    let (b, cb) = (bits_of(opts.precision_bits), bits_of(opts.check_precision_bits));
    let start_b = start.iter().map(|x| reprec(x, b)).collect();
    let primary = run(start_b, b, opts.max_iterations)?;
    let start_c = primary.x.iter().map(|x| reprec(x, cb)).collect();
    let check = run(start_c, cb, opts.max_iterations)?;
    Ok((primary, check))
}

fn provenance(method: String, unknowns: &str, seed: Vec<f64>, opts: &ReferenceOptions, p: &Run, c: &Run) -> Provenance {
    Provenance {
        method,
        unknowns: unknowns.into(),
        seed,
        precision_bits: opts.precision_bits,
        check_precision_bits: opts.check_precision_bits,
        iterations: p.iterations,
        check_iterations: c.iterations,
        last_step: p.last_rel,
        residual: p.residual,
    }
}

/// Solves `D(i omega, sigma) = 0` for real `(sigma, omega)` by Newton from the
/// seed, and returns `a + b i = -D_sigma/D_eta` there.
pub fn hopf(sigma_seed: f64, omega_seed: f64, opts: &ReferenceOptions) -> Result<HopfReference> {
    hopf_for(Problem::PAPER, sigma_seed, omega_seed, opts)
}

/// [`hopf`] for `problem`.
pub fn hopf_for(problem: Problem, sigma_seed: f64, omega_seed: f64, opts: &ReferenceOptions) -> Result<HopfReference> {
    validate_sigma(sigma_seed)?;
    finite("omega seed", omega_seed)?;
    let start = format!("sigma = {sigma_seed}, omega = {omega_seed}");
    let b0 = bits_of(opts.precision_bits).max(64);
    let x0 = vec![hp::real(sigma_seed, b0)?, hp::real(omega_seed, b0)?];
    let (p, c) = two_precisions(x0, opts, |x, bits, it| {
        hopf_run(problem, x[0].clone(), x[1].clone(), bits, it, &start)
    })?;
    let (bits, d) = (bits_of(opts.precision_bits), opts.digits);
    Ok(HopfReference {
        sigma: hp_value(&p.x[0], &c.x[0], p.last_abs[0], bits, d),
        omega: hp_value(&p.x[1], &c.x[1], p.last_abs[1], bits, d),
        a: hp_value(&p.derived[0], &c.derived[0], 0.0, bits, d),
        b: hp_value(&p.derived[1], &c.derived[1], 0.0, bits, d),
        provenance: provenance(
            format!(
                "Newton on (Re D, Im D)(i omega, sigma) = 0 with the exact Jacobian \
                 (D_sigma, i D_eta); a + b i = -D_sigma/D_eta at the solution (implicit \
                 differentiation). {} Error estimate: max(|value - value \
                 re-solved at check_precision_bits|, last Newton step).",
                method_text(problem)
            ),
            "sigma, omega",
            vec![sigma_seed, omega_seed],
            opts,
            &p,
            &c,
        ),
    })
}

/// Solves `D = 0`, `D_eta = 0` for real `(sigma, eta)` (a real double
/// eigenvalue: two real eigenvalues merge into a complex pair) by Newton.
pub fn exceptional(sigma_seed: f64, eta_seed: f64, opts: &ReferenceOptions) -> Result<ExceptionalReference> {
    exceptional_for(Problem::PAPER, sigma_seed, eta_seed, opts)
}

/// [`exceptional`] for `problem`.
pub fn exceptional_for(
    problem: Problem,
    sigma_seed: f64,
    eta_seed: f64,
    opts: &ReferenceOptions,
) -> Result<ExceptionalReference> {
    validate_sigma(sigma_seed)?;
    finite("eta seed", eta_seed)?;
    let start = format!("sigma = {sigma_seed}, eta = {eta_seed}");
    let b0 = bits_of(opts.precision_bits).max(64);
    let x0 = vec![hp::real(sigma_seed, b0)?, hp::real(eta_seed, b0)?];
    let (p, c) = two_precisions(x0, opts, |x, bits, it| {
        exceptional_run(problem, x[0].clone(), x[1].clone(), bits, it, &start)
    })?;
    let (bits, d) = (bits_of(opts.precision_bits), opts.digits);
    Ok(ExceptionalReference {
        sigma: hp_value(&p.x[0], &c.x[0], p.last_abs[0], bits, d),
        eta: hp_value(&p.x[1], &c.x[1], p.last_abs[1], bits, d),
        provenance: provenance(
            format!(
                "Newton on (D, D_eta)(eta, sigma) = 0 for real eta, sigma with the exact \
                 Jacobian [[D_sigma, D_eta], [D_eta_sigma, D_eta_eta]]. {} Error \
                 estimate: max(|value - value re-solved at check_precision_bits|, last \
                 Newton step).",
                method_text(problem)
            ),
            "sigma, eta",
            vec![sigma_seed, eta_seed],
            opts,
            &p,
            &c,
        ),
    })
}

/// A real crossing of `problem` near `sigma_seed`: the `sigma` at which a real
/// eigenvalue passes through 0, solved by Newton in `sigma` on its defining equation
/// ([`RealCrossingReference`]), with `d eta/d sigma` there.
pub fn real_crossing_for(problem: Problem, sigma_seed: f64, opts: &ReferenceOptions) -> Result<RealCrossingReference> {
    validate_sigma(sigma_seed)?;
    let start = format!("sigma = {sigma_seed}");
    let b0 = bits_of(opts.precision_bits).max(64);
    let x0 = vec![hp::real(sigma_seed, b0)?];
    let (p, c) = two_precisions(x0, opts, |x, bits, it| {
        real_crossing_run(problem, x[0].clone(), bits, it, &start)
    })?;
    let (bits, d) = (bits_of(opts.precision_bits), opts.digits);
    let equation = if problem.has_rigid_mode() {
        "D_eta(0, sigma) = 0 (D = eta G with the rigid mode; the crossing is G(0, sigma) = 0), \
         Newton step D_eta / D_eta_sigma; d eta/d sigma = -2 D_eta_sigma / D_eta_eta"
    } else {
        "D(0, sigma) = 0, Newton step D / D_sigma; d eta/d sigma = -D_sigma / D_eta"
    };
    Ok(RealCrossingReference {
        sigma: hp_value(&p.x[0], &c.x[0], p.last_abs[0], bits, d),
        deta_dsigma: hp_value(&p.derived[0], &c.derived[0], 0.0, bits, d),
        provenance: provenance(
            format!(
                "Newton in sigma on {equation}. {} Error estimate: max(|value - value \
                 re-solved at check_precision_bits|, last Newton step).",
                method_text(problem)
            ),
            "sigma",
            vec![sigma_seed],
            opts,
            &p,
            &c,
        ),
    })
}

/// One eigenvalue at a given `sigma`: Newton on `D(eta, sigma) = 0` from `eta_seed`.
/// The reference against which a double-precision eigenvalue's true error is measured.
pub fn eigenvalue(sigma: f64, eta_seed: C64, opts: &ReferenceOptions) -> Result<EigenvalueReference> {
    eigenvalue_for(Problem::PAPER, sigma, eta_seed, opts)
}

/// [`eigenvalue`] for `problem`.
pub fn eigenvalue_for(
    problem: Problem,
    sigma: f64,
    eta_seed: C64,
    opts: &ReferenceOptions,
) -> Result<EigenvalueReference> {
    validate_sigma(sigma)?;
    finite("eta seed (real part)", eta_seed.re)?;
    finite("eta seed (imaginary part)", eta_seed.im)?;
    let start = format!("sigma = {sigma}, eta = {eta_seed}");
    let b0 = bits_of(opts.precision_bits).max(64);
    let x0 = vec![hp::real(eta_seed.re, b0)?, hp::real(eta_seed.im, b0)?];
    let (p, c) = two_precisions(x0, opts, |x, bits, it| {
        let s = hp::real(sigma, bits)?;
        eigenvalue_run(problem, &s, Cx::new(x[0].clone(), x[1].clone()), bits, it, &start)
    })?;
    let (bits, d) = (bits_of(opts.precision_bits), opts.digits);
    Ok(EigenvalueReference {
        sigma,
        re: hp_value(&p.x[0], &c.x[0], p.last_abs[0], bits, d),
        im: hp_value(&p.x[1], &c.x[1], p.last_abs[1], bits, d),
        provenance: provenance(
            format!(
                "Complex Newton eta <- eta - D/D_eta at fixed sigma. {} Error \
                 estimate: max(|value - value re-solved at check_precision_bits|, last \
                 Newton step).",
                method_text(problem)
            ),
            "Re eta, Im eta",
            vec![eta_seed.re, eta_seed.im],
            opts,
            &p,
            &c,
        ),
    })
}

/// Top-level note written into the references file.
fn note(opts: &ReferenceOptions) -> String {
    format!(
        "High-precision reference values for L y = eta y, L = -d^4/ds^4 - sigma d^2/ds^2 on [0,1], \
         y(0) = y'(0) = y''(1) = y'''(1) = 0. Eigenvalues are the zeros of the characteristic \
         determinant D(eta, sigma) = det [[Phi22, Phi23], [Phi32, Phi33]] of Phi = expm(A) \
         (0-based), computed at {} bits and repeated at {} bits; error_estimate is an absolute \
         error estimate (difference between the two precisions, or the last Newton step if \
         larger) and agreeing_digits the significant digits on which they agree. Hopf points: \
         D(i omega, sigma) = 0, a + b i = d eta/d sigma = -D_sigma/D_eta. Exceptional points: \
         D = D_eta = 0 with eta, sigma real. Seeds come from double-precision scans. Generated \
         by follower::reference::compute.",
        opts.precision_bits, opts.check_precision_bits
    )
}

/// Solves every seed and collects the results (the `follower reference` command).
pub fn compute(seeds: &Seeds, opts: &ReferenceOptions) -> Result<References> {
    opts.validate()?;
    let hopf = seeds
        .hopf
        .iter()
        .map(|&(s, w)| hopf(s, w, opts))
        .collect::<Result<Vec<_>>>()?;
    let exceptional = seeds
        .exceptional
        .iter()
        .map(|&(s, e)| exceptional(s, e, opts))
        .collect::<Result<Vec<_>>>()?;
    Ok(References {
        note: note(opts),
        hopf,
        exceptional,
    })
}

impl References {
    /// The TOML text of `verification/references.toml`.
    pub fn to_toml(&self) -> String {
        let text = toml::to_string_pretty(self).expect("References serialise to TOML");
        // The serialiser writes tiny floats positionally (0.000...0766); rewrite
        // long `key = float` lines in scientific notation (same value, valid TOML).
        let mut out = String::with_capacity(text.len());
        for line in text.lines() {
            let rewritten = line.split_once(" = ").and_then(|(key, val)| {
                let plain_key = key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
                let v: f64 = val.parse().ok().filter(|_| plain_key && val.len() > 24)?;
                Some(format!("{key} = {v:e}"))
            });
            out.push_str(rewritten.as_deref().unwrap_or(line));
            out.push('\n');
        }
        out
    }

    /// Parses a references file.
    pub fn from_toml(text: &str) -> Result<References> {
        toml::from_str(text).map_err(|e| Error::data("references TOML", e))
    }
}

/// Seeds from the double-precision shooting scan of `[0, 200]`, then [`compute`]
/// at `bits` (checked at `bits + 64`): the `follower reference` command.
pub fn compute_from_scan(bits: u32) -> Result<References> {
    use crate::critical::{find_critical, ScanOptions};
    let scan = find_critical(&crate::methods::shooting::Shooting::default(), &ScanOptions::default())?;
    let seeds = Seeds {
        hopf: scan.hopf.iter().map(|h| (h.sigma, h.omega)).collect(),
        exceptional: scan.exceptional.iter().map(|e| (e.sigma, e.eta)).collect(),
    };
    let opts = ReferenceOptions {
        precision_bits: bits,
        check_precision_bits: bits + 64,
        ..Default::default()
    };
    compute(&seeds, &opts)
}

/// The references shipped with the crate (`verification/references.toml`).
pub fn embedded() -> Result<References> {
    References::from_toml(include_str!("../../verification/references.toml"))
}

#[cfg(test)]
mod tests;
