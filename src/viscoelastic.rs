//! The viscoelastic layer (paper Sec. 3): the eigenvalue map, the bifurcation curve
//! `sigma_c(lambda, beta)`, its peak and folds, and the frequency at a fixed force.
//!
//! Eq. ve_eig_val: `eta_v = (1-beta) eta_ve/(lambda eta_ve + 1) + beta eta_ve`, i.e.
//! `beta lambda eta_ve^2 + (1 - lambda eta_v) eta_ve - eta_v = 0`: two viscoelastic
//! eigenvalues per viscous one. The physical one is the root with the larger real
//! part (the paper's choice, SI Sec. D); it is the continuation of `eta_v` as
//! `lambda -> 0` and tends to `eta_v/beta` as `lambda -> infinity`; the other runs off
//! like `-1/(beta lambda)` (`lambda -> 0`) and `-1/lambda` (`lambda -> infinity`).
//!
//! At a bifurcation `eta_ve = i omega` (eq. ve_eig_at_bif). Writing `De = lambda omega`
//! and `eta_v(sigma) = x + i y`:
//! `x = (1-beta) omega De/(1+De^2)`, `y = omega (beta + (1-beta)/(1+De^2))`, so the
//! ratio `r(sigma) = x/y` must equal `g(De) = (1-beta) De/(beta De^2 + 1)`.
//! `r` rises monotonically from 0 at `sigma0` (checked on the interpolant), so each
//! `De` gives exactly one `sigma`: the curve is single-valued in De, and its maximum
//! force is where `g` peaks, at `De = 1/sqrt(beta)` *exactly*, with
//! `g_max = (1-beta)/(2 sqrt beta)`. In `lambda omega0 = De omega0/omega` it can fold.
//!
//! Two routes that share no numerics: (a) algebraic, through a Chebyshev interpolant
//! in sigma of the leading viscous eigenvalue built once from the `cheb` method;
//! (b) direct, Newton on the shooting determinant `D(eta_v(i omega), sigma) = 0` at
//! fixed `lambda`.

use crate::methods::shooting::Shooting;
use crate::methods::{Method, MethodKind};
use crate::problem::{finite, fmt_significant, no_convergence, validate_sigma, Error, Problem, Result};
use crate::reference;
use crate::roots::{newton2, Newton2Options, Residual2};
use num_complex::Complex64 as C64;
use serde::Serialize;

/// A linearly viscoelastic fluid: viscosity ratio `beta = mu_s/(mu_s + mu_p)` in
/// `(0, 1]` and dimensionless relaxation time `lambda >= 0`. Built by [`Fluid::new`], which
/// validates both.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub struct Fluid {
    /// Viscosity ratio `beta = mu_s/(mu_s + mu_p)`, in `(0, 1]` (1: Newtonian).
    pub beta: f64,
    /// Dimensionless relaxation time `lambda = tau k_b/(L^4 (xi_s + xi_p))` (time in units of the viscous time scale), `>= 0`.
    pub lambda: f64,
}

impl Fluid {
    /// A validated fluid: `beta` in `(0, 1]` (`--beta`), `lambda` finite and `>= 0` (`--lam`).
    pub fn new(beta: f64, lambda: f64) -> Result<Fluid> {
        validate_beta(beta)?;
        finite("lam", lambda)?;
        if lambda < 0.0 {
            return Err(Error::InvalidParameter {
                name: "lam",
                value: lambda,
                reason: "the relaxation time lambda must be non-negative".into(),
            });
        }
        Ok(Fluid { beta, lambda })
    }

    /// Eq. ve_eig_val: the viscous eigenvalue that goes with `eta_ve`.
    pub fn to_viscous(&self, eta_ve: C64) -> C64 {
        (1.0 - self.beta) * eta_ve / (self.lambda * eta_ve + 1.0) + self.beta * eta_ve
    }

    /// Both roots of the quadratic for a given `eta_v`, physical first (larger real
    /// part). Without cancellation: with `A = beta lambda`, `B = 1 - lambda eta_v`,
    /// `C = -eta_v`, `q = -(B + s sqrt(B^2 - 4AC))/2` with the sign making `|q|`
    /// largest, the roots are `q/A` and `C/q`. `beta = 1` or `lambda = 0` give the
    /// viscous value exactly (and, for `lambda > 0`, the second root `-1/lambda`).
    pub fn to_viscoelastic(&self, eta_v: C64) -> VeRoots {
        let (beta, lambda) = (self.beta, self.lambda);
        if lambda == 0.0 {
            return VeRoots {
                physical: eta_v,
                second: None,
            };
        }
        if beta == 1.0 {
            return sorted(eta_v, C64::new(-1.0 / lambda, 0.0));
        }
        let a = beta * lambda;
        let b = 1.0 - lambda * eta_v;
        let c = -eta_v;
        let disc = (b * b - 4.0 * a * c).sqrt();
        let (plus, minus) = (b + disc, b - disc);
        let big = if plus.norm() >= minus.norm() { plus } else { minus };
        let q = -0.5 * big;
        if q.norm() == 0.0 {
            return sorted(C64::new(0.0, 0.0), C64::new(0.0, 0.0));
        }
        sorted(q / a, c / q)
    }
}

fn sorted(r1: C64, r2: C64) -> VeRoots {
    if r1.re >= r2.re {
        VeRoots {
            physical: r1,
            second: Some(r2),
        }
    } else {
        VeRoots {
            physical: r2,
            second: Some(r1),
        }
    }
}

/// The viscoelastic eigenvalues that go with one viscous eigenvalue.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VeRoots {
    /// The root with the larger real part (the continuation of `eta_v`).
    pub physical: C64,
    /// The additional root (SI Sec. D); `None` for a Newtonian fluid (`lambda = 0`).
    pub second: Option<C64>,
}

/// `beta` in `(0, 1]`.
pub fn validate_beta(beta: f64) -> Result<f64> {
    finite("beta", beta)?;
    if !(beta > 0.0 && beta <= 1.0) {
        return Err(Error::InvalidParameter {
            name: "beta",
            value: beta,
            reason: "viscosity ratio must lie in (0, 1]".into(),
        });
    }
    Ok(beta)
}

/// The viscous critical data the layer is built on (from the 256-bit references).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ViscousCritical {
    /// The operator whose Hopf point this is.
    pub problem: Problem,
    /// Where the numbers come from.
    pub source: &'static str,
    /// The Hopf force `sigma0` (dimensionless, `Gamma L^2/k_b` for a tip force `Gamma`).
    pub sigma0: f64,
    /// The Hopf frequency `omega0`: `eta_v = i omega0` at `sigma0`.
    pub omega0: f64,
    /// `a = Re d eta_v/d sigma` at `sigma0` (`> 0`: the pair crosses into `Re eta > 0`).
    pub a: f64,
    /// `b = Im d eta_v/d sigma` at `sigma0`.
    pub b: f64,
    /// The second crossing (174.6 for the paper's problem): above it a second pair is
    /// unstable. For a problem with no second crossing below 200, the scan's end, 200.
    pub sigma1: f64,
}

/// The range scanned for the Hopf points of a problem other than the paper's.
const SCAN_MAX: f64 = 200.0;

impl ViscousCritical {
    /// The one source of the critical values in the crate: the 256-bit references
    /// (`verification/references.toml`), read once and cached.
    pub fn from_references() -> Result<ViscousCritical> {
        static CACHE: std::sync::OnceLock<Result<ViscousCritical>> = std::sync::OnceLock::new();
        CACHE
            .get_or_init(|| {
                let r = reference::embedded()?;
                let (h0, h1) = (&r.hopf[0], &r.hopf[1]);
                Ok(ViscousCritical {
                    problem: Problem::PAPER,
                    source: "256-bit reference (verification/references.toml)",
                    sigma0: h0.sigma.approx,
                    omega0: h0.omega.approx,
                    a: h0.a.approx,
                    b: h0.b.approx,
                    sigma1: h1.sigma.approx,
                })
            })
            .clone()
    }
}

impl ViscousCritical {
    /// The critical data of `problem`: the references for the paper's; otherwise its
    /// first Hopf point on [0, 200], found by a `cheb` scan and polished by `shoot`
    /// (exact to rounding), computed once per problem and cached. An error if the
    /// problem has no Hopf point there (the layer is built on one).
    pub fn for_problem(problem: Problem) -> Result<ViscousCritical> {
        if problem.is_paper() {
            return Self::from_references();
        }
        type Cache = std::sync::Mutex<std::collections::HashMap<Problem, Result<ViscousCritical>>>;
        static CACHE: std::sync::OnceLock<Cache> = std::sync::OnceLock::new();
        let cache = CACHE.get_or_init(Default::default);
        if let Some(c) = cache.lock().expect("cache lock").get(&problem) {
            return c.clone();
        }
        let c = Self::scan(problem);
        cache.lock().expect("cache lock").insert(problem, c.clone());
        c
    }

    fn scan(problem: Problem) -> Result<ViscousCritical> {
        let limit = crate::budget::TimeLimit::DEFAULT;
        let found = crate::critical::scanned_seeds(problem)?;
        let Some(first) = found.hopf.first() else {
            let e = problem.unsupported("the viscoelastic layer");
            return Err(match e {
                Error::InvalidText { name, value, .. } => Error::InvalidText {
                    name,
                    value,
                    reason: format!("the {problem} problem has no Hopf point in [0, {SCAN_MAX}]: the viscoelastic layer is built on one"),
                },
                other => other,
            });
        };
        let (mut hopf, mut source) = (vec![*first], "cheb N = 24 scan on [0, 200]");
        hopf.extend(found.hopf.get(1).copied());
        if let Ok(shoot) = MethodKind::Shoot.build_for(problem, None, limit) {
            if let Ok(polished) = hopf
                .iter()
                .map(|h| crate::critical::polish_hopf(shoot.as_ref(), h.sigma, h.omega))
                .collect::<Result<Vec<_>>>()
            {
                (hopf, source) = (polished, "shoot polish of a cheb N = 24 scan on [0, 200]");
            }
        }
        let h0 = hopf[0];
        Ok(ViscousCritical {
            problem,
            source,
            sigma0: h0.sigma,
            omega0: h0.omega,
            a: h0.deta_dsigma.re,
            b: h0.deta_dsigma.im,
            sigma1: hopf.get(1).map_or(SCAN_MAX, |h| h.sigma),
        })
    }
}

/// Chebyshev interpolant in sigma of the leading viscous eigenvalue (`im > 0`
/// member) on `[sigma0, sigma1]`, where it is analytic and the only unstable one.
#[derive(Debug, Clone)]
pub struct ViscousBranch {
    /// Lower end of the interval in sigma, `sigma0`.
    pub lo: f64,
    /// Upper end of the interval in sigma, `sigma1` (the second crossing).
    pub hi: f64,
    coefficients: Vec<C64>,
    /// `|c_{n-1}| + |c_{n-2}|`: the size of the neglected tail.
    pub tail: f64,
    /// How the eigenvalue was obtained (method, resolution, interpolation nodes).
    pub method: String,
    /// The critical point the branch starts from.
    pub critical: ViscousCritical,
}

/// Most interpolation nodes. The leading eigenvalue is analytic on the interval, but
/// branch points at complex sigma (near-collisions with other eigenvalues) slow the
/// coefficients' decay: 48 nodes leave a tail of 8e-7; the doubling stops when the
/// tail is at rounding level.
pub const MAX_BRANCH_NODES: usize = 1024;

/// Largest `lambda omega0` accepted. Past ~1e150 the quadratic of eq. ve_eig_val
/// overflows; long before, the result equals its `lambda -> infinity` limit
/// (omega_ve/omega_v -> 1/beta) to double precision (measured at beta = 0.9:
/// omega_ve/omega_v to 10 digits from lambda omega0 = 1e6 on).
pub const LAM_W0_MAX: f64 = 1e12;

/// Chebyshev coefficients of the leading eigenvalue on `[sigma0, sigma1]` from its
/// values at `n` points of the first kind: `c_k = (2/n) sum_j f_j T_k(x_j)`.
fn chebyshev_coefficients(method: &dyn Method, critical: &ViscousCritical, n: usize) -> Result<Vec<C64>> {
    let (lo, hi) = (critical.sigma0, critical.sigma1);
    let theta = |j: usize| std::f64::consts::PI * (j as f64 + 0.5) / n as f64;
    // x_j = -cos(theta_j), ascending in sigma; T_k(x_j) = (-1)^k cos(k theta_j).
    let sigma_of = |j: usize| 0.5 * (lo + hi) - 0.5 * (hi - lo) * theta(j).cos();
    // Predictor: the previous node's eigenvalue moved along its derivative.
    let (mut prev_sigma, mut prev_eta, mut prev_d) = (lo, C64::new(0.0, critical.omega0), C64::new(0.0, 0.0));
    let mut values = Vec::with_capacity(n);
    for j in 0..n {
        let s = sigma_of(j);
        let t = method.eigenvalue_near(s, prev_eta + prev_d * (s - prev_sigma))?;
        let (eta, d) = if t.eta.im < 0.0 {
            (t.eta.conj(), t.deta_dsigma.conj())
        } else {
            (t.eta, t.deta_dsigma)
        };
        values.push(eta);
        (prev_sigma, prev_eta, prev_d) = (s, eta, d);
    }
    let mut c: Vec<C64> = (0..n)
        .map(|k| {
            let sum: C64 = values
                .iter()
                .enumerate()
                .map(|(j, v)| v * (k as f64 * theta(j)).cos())
                .sum();
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            sign * sum * (2.0 / n as f64)
        })
        .collect();
    c[0] *= 0.5;
    Ok(c)
}

impl ViscousBranch {
    /// Builds the interpolant from `method`, following the leading eigenvalue from
    /// `sigma0` node to node with `eigenvalue_near`, doubling the number of nodes from
    /// 32 until the last two coefficients fall below `1e-14 |c_0|` (at most
    /// [`MAX_BRANCH_NODES`]).
    pub fn build(method: &dyn Method, critical: ViscousCritical) -> Result<ViscousBranch> {
        let (lo, hi) = (critical.sigma0, critical.sigma1);
        let mut n = 32;
        loop {
            let coefficients = chebyshev_coefficients(method, &critical, n)?;
            let tail = coefficients[n - 1].norm() + coefficients[n - 2].norm();
            if tail <= 1e-14 * coefficients[0].norm() || 2 * n > MAX_BRANCH_NODES {
                return Ok(ViscousBranch {
                    lo,
                    hi,
                    coefficients,
                    tail,
                    method: format!(
                        "{}{} at {n} Chebyshev points in sigma on [sigma0, sigma1], interpolated",
                        method.name(),
                        method.resolution().map_or(String::new(), |r| format!(" N = {r}"))
                    ),
                    critical,
                });
            }
            n *= 2;
        }
    }

    /// The default branch: the `cheb` method at its default resolution.
    pub fn default_branch() -> Result<ViscousBranch> {
        Self::default_branch_for(Problem::PAPER)
    }

    /// The default branch of `problem` ([`ViscousCritical::for_problem`]).
    pub fn default_branch_for(problem: Problem) -> Result<ViscousBranch> {
        let method = MethodKind::Cheb.build_for(problem, None, crate::budget::TimeLimit::DEFAULT)?;
        ViscousBranch::build(method.as_ref(), ViscousCritical::for_problem(problem)?)
    }

    /// `eta_v(sigma)` and `d eta_v/d sigma` by Clenshaw's recurrence.
    pub fn eval(&self, sigma: f64) -> Result<(C64, C64)> {
        finite("sigma", sigma)?;
        let slack = 1e-12 * self.hi;
        if sigma < self.lo - slack || sigma > self.hi + slack {
            return Err(Error::InvalidParameter {
                name: "sigma",
                value: sigma,
                reason: format!(
                    "the viscous branch covers [{:.6}, {:.6}] (sigma0 to the second crossing, where the leading pair \
                     is the only unstable one)",
                    self.lo, self.hi
                ),
            });
        }
        let x = (2.0 * sigma - self.lo - self.hi) / (self.hi - self.lo);
        let dx = 2.0 / (self.hi - self.lo);
        // Value and derivative: b_k = c_k + 2x b_{k+1} - b_{k+2}; d_k = 2 b_{k+1} + 2x d_{k+1} - d_{k+2}.
        let (mut b1, mut b2) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
        let (mut d1, mut d2) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
        for k in (1..self.coefficients.len()).rev() {
            let b0 = self.coefficients[k] + 2.0 * x * b1 - b2;
            let d0 = 2.0 * b1 + 2.0 * x * d1 - d2;
            (b2, b1) = (b1, b0);
            (d2, d1) = (d1, d0);
        }
        let value = self.coefficients[0] + x * b1 - b2;
        let deriv = b1 + x * d1 - d2;
        Ok((value, deriv * dx))
    }

    /// `r(sigma) = Re eta_v / Im eta_v` and its derivative.
    fn ratio(&self, sigma: f64) -> Result<(f64, f64, C64, C64)> {
        let (eta, d) = self.eval(sigma)?;
        let r = eta.re / eta.im;
        let dr = (d.re * eta.im - eta.re * d.im) / (eta.im * eta.im);
        Ok((r, dr, eta, d))
    }

    /// The sigma of the bifurcation point at `(beta, de)`: where `r(sigma) = g(beta, de)`,
    /// by safeguarded Newton on `[lo, hi]`. Out of reach, the error names the user's
    /// `beta` (not the ratio it implies).
    fn sigma_for_ratio(&self, beta: f64, de: f64) -> Result<f64> {
        let target = g(beta, de).0;
        let (r_hi, _, _, _) = self.ratio(self.hi)?;
        if !(0.0..=r_hi).contains(&target) {
            // g peaks at De = 1/sqrt(beta) with (1 - beta)/(2 sqrt(beta)), which stays
            // within r_hi for sqrt(beta) >= sqrt(r_hi^2 + 1) - r_hi.
            let least = (r_hi.hypot(1.0) - r_hi).powi(2);
            return Err(Error::InvalidParameter {
                name: "beta",
                value: beta,
                reason: format!(
                    "the bifurcation at De = {} would need Re/Im eta_v = {}, beyond {} reached at the second \
                     crossing sigma = {}: outside the single-unstable-pair range (the whole curve stays within it \
                     for beta >= {})",
                    fmt_significant(de, 5),
                    fmt_significant(target, 5),
                    fmt_significant(r_hi, 5),
                    fmt_significant(self.hi, 7),
                    fmt_significant(least, 3),
                ),
            });
        }
        let (mut a, mut b) = (self.lo, self.hi);
        let mut s = self.lo + (self.hi - self.lo) * target / r_hi;
        for it in 0..100 {
            let (r, dr, _, _) = self.ratio(s)?;
            let f = r - target;
            if f > 0.0 {
                b = s;
            } else {
                a = s;
            }
            let mut next = s - f / dr;
            if !(next > a && next < b && next.is_finite()) {
                next = 0.5 * (a + b);
            }
            if (next - s).abs() <= 1e-15 * s || b - a <= 1e-15 * s {
                return Ok(next);
            }
            s = next;
            if it == 99 {
                break;
            }
        }
        Err(no_convergence("sigma for a given Re/Im ratio", 100, f64::NAN, target))
    }

    /// Checks that `r(sigma)` rises monotonically on the branch (the premise of the
    /// single-valuedness in De and of the peak at `De = 1/sqrt(beta)`).
    pub fn ratio_is_monotone(&self) -> Result<bool> {
        let samples = 400;
        let mut prev = f64::NEG_INFINITY;
        for i in 0..=samples {
            let s = self.lo + (self.hi - self.lo) * i as f64 / samples as f64;
            let (r, dr, _, _) = self.ratio(s)?;
            if r < prev || dr <= 0.0 {
                return Ok(false);
            }
            prev = r;
        }
        Ok(true)
    }
}

/// One point of the bifurcation curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BifurcationPoint {
    /// Relaxation time `lambda` (dimensionless).
    pub lam: f64,
    /// `lambda omega0`, the paper's horizontal axis.
    pub lam_w0: f64,
    /// Critical follower force `sigma_c(lambda, beta)`.
    pub sigma: f64,
    /// `sigma_c/sigma0`.
    pub sigma_over_sigma0: f64,
    /// Frequency at the bifurcation, `eta_ve = i omega`.
    pub omega: f64,
    /// `omega/omega0`.
    pub omega_over_omega0: f64,
    /// Deborah number `De = lambda omega`.
    pub de: f64,
}

/// `g(De) = (1-beta) De/(beta De^2 + 1)` and `g'(De)`.
fn g(beta: f64, de: f64) -> (f64, f64) {
    let den = beta * de * de + 1.0;
    (
        (1.0 - beta) * de / den,
        (1.0 - beta) * (1.0 - beta * de * de) / (den * den),
    )
}

/// `h(De) = beta + (1-beta)/(1+De^2)` (so `omega = Im eta_v / h`) and `h'(De)`.
fn h(beta: f64, de: f64) -> (f64, f64) {
    let q = 1.0 + de * de;
    (beta + (1.0 - beta) / q, -(1.0 - beta) * 2.0 * de / (q * q))
}

impl ViscousBranch {
    /// Route (a): the bifurcation point with Deborah number `de` (eq. ve_eig_at_bif).
    pub fn point_at_de(&self, beta: f64, de: f64) -> Result<BifurcationPoint> {
        validate_beta(beta)?;
        if !(de.is_finite() && de > 0.0) || beta == 1.0 {
            return Err(Error::InvalidParameter {
                name: "De",
                value: de,
                reason: "a bifurcation curve needs De > 0 and beta < 1".into(),
            });
        }
        let sigma = self.sigma_for_ratio(beta, de)?;
        let (eta, _) = self.eval(sigma)?;
        let omega = eta.im / h(beta, de).0;
        Ok(self.point(sigma, omega, de))
    }

    fn point(&self, sigma: f64, omega: f64, de: f64) -> BifurcationPoint {
        let c = &self.critical;
        let lam = de / omega;
        BifurcationPoint {
            lam,
            lam_w0: lam * c.omega0,
            sigma,
            sigma_over_sigma0: sigma / c.sigma0,
            omega,
            omega_over_omega0: omega / c.omega0,
            de,
        }
    }

    /// `d lambda / d De` along the curve (zero at a fold in lambda):
    /// `lambda = De/omega`, `omega = y(sigma)/h(De)`, `sigma'(De) = g'(De)/r'(sigma)`.
    fn dlam_dde(&self, beta: f64, de: f64) -> Result<f64> {
        let (omega, domega) = self.omega_along(beta, de)?;
        Ok((omega - de * domega) / (omega * omega))
    }

    /// `omega` and `d omega/d De` along the curve.
    fn omega_along(&self, beta: f64, de: f64) -> Result<(f64, f64)> {
        let sigma = self.sigma_for_ratio(beta, de)?;
        let (_, dr, eta, d) = self.ratio(sigma)?;
        let ds = g(beta, de).1 / dr;
        let (hv, hd) = h(beta, de);
        Ok((eta.im / hv, d.im * ds / hv - eta.im * hd / (hv * hv)))
    }

    /// The maximum of the emergent frequency along the curve (`d omega/d De = 0`),
    /// bracketed on a log grid in De and polished; `None` if omega is monotone.
    pub fn frequency_peak(&self, beta: f64, de_grid: &[f64]) -> Result<Option<BifurcationPoint>> {
        let mut prev: Option<(f64, f64)> = None;
        for &de in de_grid {
            let f = self.omega_along(beta, de)?.1;
            if let Some((d0, f0)) = prev {
                if f0 > 0.0 && f <= 0.0 {
                    let root = bisect_secant(|x| Ok(self.omega_along(beta, x)?.1), d0, de, f0, f)?;
                    let sigma = self.sigma_for_ratio(beta, root)?;
                    let omega = self.eval(sigma)?.0.im / h(beta, root).0;
                    return Ok(Some(self.point(sigma, omega, root)));
                }
            }
            prev = Some((de, f));
        }
        Ok(None)
    }

    /// The bifurcation points at a fixed force: `g(De) = r(sigma)` is the quadratic
    /// `beta r De^2 - (1-beta) De + r = 0`, with roots (smaller one without
    /// cancellation as `c/q`) whose product is `1/beta`. None above the peak, one
    /// (double) at it, two below it (the two-Hopf interval of Sec. 3.3.2).
    pub fn points_at_sigma(&self, beta: f64, sigma: f64) -> Result<Vec<BifurcationPoint>> {
        validate_beta(beta)?;
        let (r, _, eta, _) = self.ratio(sigma)?;
        let (a, b, c) = (beta * r, -(1.0 - beta), r);
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 || r <= 0.0 {
            return Ok(Vec::new());
        }
        let q = -0.5 * (b - disc.sqrt());
        let mut des = vec![c / q, q / a];
        des.dedup();
        Ok(des
            .into_iter()
            .map(|de| self.point(sigma, eta.im / h(beta, de).0, de))
            .collect())
    }

    /// The maximum critical force: `De = 1/sqrt(beta)` exactly (module docs).
    pub fn peak(&self, beta: f64) -> Result<BifurcationPoint> {
        self.point_at_de(beta, 1.0 / beta.sqrt())
    }

    /// Every fold in `lambda omega0` (where `d lambda/d De = 0`), found by sign changes
    /// on a log grid in De and polished by bisection-safeguarded secant.
    pub fn folds(&self, beta: f64, de_grid: &[f64]) -> Result<Vec<BifurcationPoint>> {
        let mut out = Vec::new();
        let mut prev: Option<(f64, f64)> = None;
        for &de in de_grid {
            let f = self.dlam_dde(beta, de)?;
            if let Some((d0, f0)) = prev {
                if f0 * f < 0.0 {
                    let root = bisect_secant(|x| self.dlam_dde(beta, x), d0, de, f0, f)?;
                    let sigma = self.sigma_for_ratio(beta, root)?;
                    let omega = self.eval(sigma)?.0.im / h(beta, root).0;
                    out.push(self.point(sigma, omega, root));
                }
            }
            prev = Some((de, f));
        }
        Ok(out)
    }

    /// The whole curve for one beta: De on a log grid (`points` samples) spanning
    /// `lambda omega0` up to `lam_w0_max`, plus the peak, split into branches that are
    /// monotone in lambda (split at the folds).
    pub fn curve(&self, beta: f64, lam_w0_max: f64, points: usize) -> Result<BifurcationCurve> {
        validate_beta(beta)?;
        if beta == 1.0 {
            return Err(Error::InvalidParameter {
                name: "beta",
                value: beta,
                reason: "beta = 1 is a Newtonian fluid: the bifurcation stays at sigma0 for every lambda".into(),
            });
        }
        finite("lam-w0-max", lam_w0_max)?;
        // The curve is drawn from De = 1e-4; below lambda omega0 = 1e-3 it differs from
        // sigma0 by less than (1 - beta) 1e-3 relative (eq. sigma_asym_small_beta).
        if lam_w0_max < 1e-3 {
            return Err(Error::InvalidParameter {
                name: "lam-w0-max",
                value: lam_w0_max,
                reason: "the largest lambda omega0 of the curve must be at least 1e-3 (below it the curve is sigma0 \
                         to (1 - beta) 1e-3 relative)"
                    .into(),
            });
        }
        if lam_w0_max > LAM_W0_MAX {
            return Err(Error::InvalidParameter {
                name: "lam-w0-max",
                value: lam_w0_max,
                reason: format!(
                    "must be at most {LAM_W0_MAX:e} (past it the curve equals its lambda -> infinity limit to double \
                     precision)"
                ),
            });
        }
        if !(8..=100_000).contains(&points) {
            return Err(Error::InvalidParameter {
                name: "points",
                value: points as f64,
                reason: "must lie in [8, 100000]".into(),
            });
        }
        // omega ranges over [omega0, omega(sigma1)/beta], so De = lam omega in
        // [lam omega0 ... ]: a grid from 1e-4 to lam_w0_max * (omega_max/omega0) covers it.
        let (eta_hi, _) = self.eval(self.hi)?;
        let de_max = lam_w0_max * eta_hi.im / (beta * self.critical.omega0);
        let de_min = 1e-4_f64.min(de_max / 10.0);
        let grid: Vec<f64> = (0..points)
            .map(|i| de_min * (de_max / de_min).powf(i as f64 / (points - 1) as f64))
            .collect();
        let peak = self.peak(beta)?;
        let folds = self.folds(beta, &grid)?;
        let mut all: Vec<BifurcationPoint> = grid
            .iter()
            .map(|&de| self.point_at_de(beta, de))
            .collect::<Result<_>>()?;
        all.push(peak);
        all.extend(folds.iter().copied());
        all.sort_by(|a, b| a.de.total_cmp(&b.de));
        all.retain(|p| p.lam_w0 <= lam_w0_max * (1.0 + 1e-12));
        // Split at the folds (points exactly at a fold end one branch and start the next).
        let mut branches: Vec<Vec<BifurcationPoint>> = vec![Vec::new()];
        for p in all {
            let at_fold = folds.iter().any(|f| f.de == p.de);
            branches.last_mut().expect("non-empty").push(p);
            if at_fold {
                branches.push(vec![p]);
            }
        }
        branches.retain(|b| b.len() > 1);
        if branches.is_empty() {
            return Err(Error::InvalidParameter {
                name: "lam-w0-max",
                value: lam_w0_max,
                reason: "no two points of the curve lie below it".into(),
            });
        }
        Ok(BifurcationCurve {
            problem: self.critical.problem,
            beta,
            branches,
            peak,
            folds,
            viscous: self.method.clone(),
            tail: self.tail,
        })
    }
}

/// Root of `f` on a sign-changing bracket ([`crate::roots::illinois`], 1e-14 relative).
fn bisect_secant(f: impl Fn(f64) -> Result<f64>, a: f64, b: f64, fa: f64, fb: f64) -> Result<f64> {
    let (x, _) = crate::roots::illinois(
        |x| Ok((f(x)?, ())),
        (a, b),
        (fa, fb),
        1e-14,
        |_, _| false,
        "root on a De bracket",
    )?;
    Ok(x)
}

/// The bifurcation curve of one beta.
#[derive(Debug, Clone, Serialize)]
pub struct BifurcationCurve {
    /// The operator of the viscous spectrum underneath.
    pub problem: Problem,
    /// Viscosity ratio `beta`.
    pub beta: f64,
    /// The curve in increasing `De`, split at the folds into branches monotone in `lambda`.
    pub branches: Vec<Vec<BifurcationPoint>>,
    /// The force maximum over every lambda, at `De = 1/sqrt(beta)` exactly (polished);
    /// it may lie past the `lam_w0_max` of the branches (they hold it where it does not).
    pub peak: BifurcationPoint,
    /// The folds in `lambda omega0` (where `d lambda/d De = 0`), in increasing `De`.
    pub folds: Vec<BifurcationPoint>,
    /// How the viscous eigenvalue was obtained.
    pub viscous: String,
    /// Tail of the interpolant (its error estimate).
    pub tail: f64,
}

impl BifurcationCurve {
    /// How many bifurcation points the curve has at `lambda omega0 = lam_w0`: the
    /// branches (monotone in lambda) whose range contains it.
    pub fn points_at_lam_w0(&self, lam_w0: f64) -> usize {
        self.branches
            .iter()
            .filter(|b| {
                let (lo, hi) = b
                    .iter()
                    .fold((f64::INFINITY, 0.0_f64), |(l, h), p| (l.min(p.lam_w0), h.max(p.lam_w0)));
                lo < lam_w0 && lam_w0 < hi
            })
            .count()
    }
}

/// Route (b): the bifurcation at fixed `lambda` by Newton on the shooting determinant
/// `D(eta_v(i omega), sigma) = 0`, with `eta_v(i omega)` from eq. ve_eig_at_bif and
/// `d eta_v/d omega = i (beta + (1-beta)/(1 + i lambda omega)^2)`.
pub fn direct_bifurcation(fluid: Fluid, sigma_seed: f64, omega_seed: f64) -> Result<(f64, f64)> {
    // The exponential's D, not the closed form's: on a fold of the curve the
    // fixed-lambda system has a root only to the accuracy of the seed's lambda
    // (measured at beta = 0.1: |D| stays >= 2e-13 along Newton's path, 20 times the
    // closed form's rounding level, and Newton wandered for 60 steps); the
    // exponential's coarser noise level (4 eps times its largest entry) accepts the
    // algebraic route's seed there, as before the closed form existed.
    let sh = Shooting {
        formulation: crate::methods::shooting::characteristic::Formulation::Compound,
        ..Shooting::default()
    };
    let (beta, lambda) = (fluid.beta, fluid.lambda);
    let seed = [validate_sigma(sigma_seed)?, finite("omega", omega_seed)?];
    let residual = |x: [f64; 2]| -> Result<Residual2> {
        let (sigma, omega) = (validate_sigma(x[0])?, x[1]);
        let iw = C64::new(0.0, omega);
        let dv = C64::i() * (beta + (1.0 - beta) / ((1.0 + lambda * iw) * (1.0 + lambda * iw)));
        let d = sh.derivatives(fluid.to_viscous(iw), sigma)?;
        let dw = d.d_eta * dv;
        Ok((
            [d.d.re, d.d.im],
            [[d.d_sigma.re, dw.re], [d.d_sigma.im, dw.im]],
            [d.roundoff, d.roundoff],
        ))
    };
    // At the rounding level of D the point is a root: at a fold in lambda the
    // fixed-lambda Jacobian is singular and further steps would only amplify noise;
    // a step that stops shrinking below 1e-11 is that noise floor too.
    let options = Newton2Options {
        tolerance: 1e-15,
        max_iterations: 60,
        stop_at_noise: true,
        stagnation: 1e-11,
    };
    let solution = newton2(
        seed,
        options,
        "direct bifurcation Newton on D(eta_v(i omega), sigma)",
        residual,
    )?;
    Ok((solution.x[0], solution.x[1]))
}

/// The frequency at a fixed follower force (paper Sec. 4.1).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct FixedForce {
    /// The operator of the viscous spectrum underneath.
    pub problem: Problem,
    /// Viscosity ratio `beta`.
    pub beta: f64,
    /// Relaxation time `lambda` (dimensionless).
    pub lam: f64,
    /// `lambda omega0`.
    pub lam_w0: f64,
    /// The fixed follower force `sigma`.
    pub sigma: f64,
    /// `sigma/sigma0`.
    pub sigma_over_sigma0: f64,
    #[serde(serialize_with = "crate::spectrum::serialize_complex")]
    /// The leading viscous eigenvalue at `sigma` (`Im > 0` member).
    pub eta_v: C64,
    #[serde(serialize_with = "crate::spectrum::serialize_complex")]
    /// Its physical viscoelastic image (eq. ve_eig_val, larger real part).
    pub eta_ve: C64,
    /// `Im eta_ve / Im eta_v`: the viscoelastic frequency over the viscous one at the same force.
    pub omega_ratio: f64,
    /// `Im eta_ve / omega0`.
    pub omega_over_omega0: f64,
    /// `Re eta_ve > 0`: the rest state is unstable, and the frequency is the emergent one.
    pub unstable: bool,
}

impl ViscousBranch {
    /// `omega_ve/omega_v` at `sigma`, `lambda omega0`, `beta` (sigma on the branch).
    pub fn fixed_force(&self, beta: f64, sigma: f64, lam_w0: f64) -> Result<FixedForce> {
        fixed_force_from(self.critical, self.eval(sigma)?.0, beta, sigma, lam_w0)
    }
}

/// The leading viscous eigenvalue (`im >= 0` member) at any sigma, from one `cheb`
/// spectrum: for a single force no interpolant is needed.
pub fn leading_viscous(sigma: f64) -> Result<C64> {
    let s = MethodKind::Cheb.build(None)?.spectrum(validate_sigma(sigma)?, 1)?;
    let eta = s.eigenvalues[0];
    Ok(C64::new(eta.re, eta.im.abs()))
}

/// [`leading_viscous`] of `problem`; a pinned base's rigid mode (`eta = 0` at every
/// sigma, a rotation that drag does not resist in the linear analysis) is passed over.
pub fn leading_viscous_for(problem: Problem, sigma: f64) -> Result<C64> {
    if problem.is_paper() {
        return leading_viscous(sigma);
    }
    let method = MethodKind::Cheb.build_for(problem, None, crate::budget::TimeLimit::DEFAULT)?;
    let s = method.spectrum(validate_sigma(sigma)?, 3)?;
    let rigid = s.rigid_mode();
    let eta = s
        .eigenvalues
        .iter()
        .enumerate()
        .find(|(k, _)| Some(*k) != rigid)
        .map(|(_, z)| *z)
        .expect("three eigenvalues listed, at most one rigid");
    Ok(C64::new(eta.re, eta.im.abs()))
}

/// The fixed-force frequency from a given viscous eigenvalue.
pub fn fixed_force_from(c: ViscousCritical, eta_v: C64, beta: f64, sigma: f64, lam_w0: f64) -> Result<FixedForce> {
    {
        if lam_w0 < 0.0 {
            return Err(Error::InvalidParameter {
                name: "lam-w0",
                value: lam_w0,
                reason: "the relaxation time lambda omega0 must be non-negative".into(),
            });
        }
        let fluid = Fluid::new(beta, finite("lam-w0", lam_w0)? / c.omega0)?;
        let eta_ve = fluid.to_viscoelastic(eta_v).physical;
        Ok(FixedForce {
            problem: c.problem,
            beta,
            lam: fluid.lambda,
            lam_w0,
            sigma,
            sigma_over_sigma0: sigma / c.sigma0,
            eta_v,
            eta_ve,
            omega_ratio: eta_ve.im / eta_v.im,
            omega_over_omega0: eta_ve.im / c.omega0,
            unstable: eta_ve.re > 0.0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_and_its_inverse_are_consistent_without_cancellation() {
        for &(beta, lambda) in &[(0.5, 1e-12), (0.5, 1e-3), (0.1, 2.0), (0.9, 1e6), (1.0, 0.7)] {
            let f = Fluid::new(beta, lambda).unwrap();
            let eta_v = C64::new(17.1, 203.4);
            let roots = f.to_viscoelastic(eta_v);
            // The physical root maps back (the forward map is well conditioned there).
            let back = f.to_viscous(roots.physical);
            assert!(
                (back - eta_v).norm() <= 1e-12 * eta_v.norm(),
                "beta {beta}, lambda {lambda}: {back}"
            );
            // Both roots solve the quadratic to rounding relative to its terms (the
            // forward map cancels at the second root, ~ -1/(beta lambda)).
            for z in [Some(roots.physical), roots.second].into_iter().flatten() {
                let terms = [beta * lambda * z * z, z, -lambda * eta_v * z, -eta_v];
                let residual: C64 = terms.iter().sum();
                let scale: f64 = terms.iter().map(|t| t.norm()).sum();
                assert!(
                    residual.norm() <= 1e-14 * scale,
                    "beta {beta}, lambda {lambda}: root {z}"
                );
            }
        }
        // lambda -> 0: the physical root is eta_v, the other -1/(beta lambda) (SI Sec. D).
        let f = Fluid::new(0.5, 1e-9).unwrap();
        let r = f.to_viscoelastic(C64::new(3.0, 100.0));
        assert!((r.physical - C64::new(3.0, 100.0)).norm() < 1e-5);
        assert!((r.second.unwrap().re * 0.5 * 1e-9 + 1.0).abs() < 1e-6);
    }

    #[test]
    fn bad_fluid_parameters_are_errors() {
        assert!(Fluid::new(0.0, 1.0).is_err());
        assert!(Fluid::new(1.5, 1.0).is_err());
        assert!(Fluid::new(f64::NAN, 1.0).is_err());
        assert!(Fluid::new(0.5, -1.0).is_err());
        assert!(Fluid::new(0.5, f64::INFINITY).is_err());
    }
}
