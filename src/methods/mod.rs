//! Independent discretisations of `L = -d^4/ds^4 - sigma d^2/ds^2` with
//! `y(0) = y'(0) = y''(1) = y'''(1) = 0`, behind one small interface.
//!
//! The modules share nothing numerical: each builds its own operator (or
//! characteristic function) from the equations, so that a bug in one shows up as
//! disagreement with the others.
//!
//! | method | what it discretises | convergence |
//! |---|---|---|
//! | `fd2`, `fd4` ([`finite_difference`]) | centred differences on a uniform grid, ghost points | algebraic, order 2 / 4 |
//! | `cheb` ([`chebyshev`]) | collocation at Chebyshev–Lobatto points on y'''', boundary conditions built into the integrated basis | geometric |
//! | `shoot` ([`shooting`]) | the 2x2 characteristic determinant `D(eta, sigma)` from the fundamental matrix | exact equation, roundoff only |
//! | `textbook` ([`textbook`]) | the textbook approach: Trefethen's `cheb`, assembled `D^2`, `D^4`, boundary rows replaced; here to be beaten | geometric to N ~ 20, then error grows ~ N^7 |

pub mod chebyshev;
pub mod finite_difference;
pub mod shooting;
pub mod textbook;

use crate::budget::Progress;
use crate::problem::{Error, Problem, Result};
use crate::spectrum::Spectrum;
use num_complex::Complex64 as C64;
use serde::Serialize;
use std::fmt;
use std::str::FromStr;

/// How a method's discretisation error falls with its resolution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Convergence {
    /// error ~ C N^-order
    Algebraic {
        /// The order p of error ~ C N^-p (2 for fd2, 4 for fd4).
        order: f64,
    },
    /// error ~ C rho^-N
    Geometric,
    /// No discretisation error: the exact characteristic equation, roundoff only.
    Exact,
}

/// One eigenvalue followed in `sigma`: its value and `d eta / d sigma`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tracked {
    /// The eigenvalue eta (a growth rate: Re eta > 0 grows, Im eta is the angular frequency).
    pub eta: C64,
    /// Its derivative along the force, `d eta / d sigma = a + b i`.
    pub deta_dsigma: C64,
}

/// The common interface: a spectrum at a given sigma, the resolution, the name.
pub trait Method: Send + Sync {
    /// Short name as used on the command line (`fd2`, `fd4`, `cheb`, `shoot`, `textbook`).
    fn name(&self) -> &'static str;
    /// The operator this method discretises (base condition and load).
    fn problem(&self) -> Problem;
    /// Resolution (grid intervals, polynomial degree), `None` for shooting.
    fn resolution(&self) -> Option<usize>;
    /// How the discretisation error falls with the resolution.
    fn convergence(&self) -> Convergence;
    /// The `count` leading eigenvalues at `sigma` (sorted per [`crate::spectrum`]).
    fn spectrum(&self, sigma: f64, count: usize) -> Result<Spectrum>;
    /// The method's eigenvalue nearest `guess` at `sigma`, with `d eta/d sigma`
    /// (for matrix methods by first-order perturbation with the left eigenvector,
    /// `eta' = w^H A_1 v / w^H v` where `A(sigma) = A_0 + sigma A_1`; for shooting
    /// by implicit differentiation, `eta' = -D_sigma / D_eta`).
    fn eigenvalue_near(&self, sigma: f64, guess: C64) -> Result<Tracked>;
    /// The same method at another resolution (for error estimates by comparison).
    /// Methods without a resolution return a copy of themselves.
    fn with_resolution(&self, n: usize) -> Result<Box<dyn Method>>;
    /// The absolute perturbation of the operator that the method's own rounding
    /// amounts to, where it is the dominant floor: an eigenvalue's rounding error is
    /// then about `kappa` times it ([`crate::accuracy`] uses it as a lower bound on
    /// the error estimate). `None` where the floor is modelled in `accuracy` instead.
    fn rounding_level(&self, _sigma: f64) -> Option<f64> {
        None
    }
    /// The method's characteristic function, if it has one (shooting): critical
    /// points are then solved on `D` directly instead of by tracking eigenvalues.
    fn characteristic(&self) -> Option<&dyn Characteristic> {
        None
    }
    /// The `count` leading eigenvalues at each of `sigmas` (ascending), each list in
    /// [`crate::spectrum`] order, reporting one unit per point to `progress`: what a
    /// critical-point scan needs. The default solves afresh at every point; a method
    /// may instead follow its eigenvalues from one point to the next, provided each
    /// list is the one [`Method::spectrum`] gives, to the method's accuracy.
    fn scan(&self, sigmas: &[f64], count: usize, progress: &dyn Progress) -> Result<Vec<Vec<C64>>> {
        sigmas
            .iter()
            .map(|&sigma| {
                let values = self.spectrum(sigma, count)?.eigenvalues;
                progress.advance(1);
                Ok(values)
            })
            .collect()
    }
    /// The `k` eigenvalues nearest the real `target` at `sigma` among the `count`
    /// leading ones, nearest first: what each step of a polish evaluates (the merging
    /// pair of an exceptional point, `k = 2`; the values nearest 0 of a real crossing).
    /// The default takes them from a full [`Method::spectrum`]; a method may find them
    /// more cheaply (finite differences: block shift-invert at `target`), provided they
    /// are the same values to the method's accuracy, and provided it refuses wherever
    /// the default does: bad input, and a spectrum the method itself would refuse at
    /// that `(sigma, count)` (cheb's unresolved leading values at a coarse N), so that
    /// a polish or a study never gets values from an override that its
    /// [`Method::spectrum`] would not have given. (A cheaper cheb override that
    /// confirmed only the chosen values went on where the default refused, at N = 8-12
    /// in verify's exceptional-point study, and was withdrawn.)
    fn values_near(&self, sigma: f64, target: f64, k: usize, count: usize) -> Result<Vec<C64>> {
        nearest_in_spectrum(self, sigma, target, k, count)
    }
    /// The estimated wall time of [`Method::scan`] over `points` grid points, given
    /// `each`, the seconds one [`Method::spectrum`] took at the top of the range (the
    /// dearest point): `points * each` unless the method's scan is cheaper per point.
    fn scan_estimate(&self, points: usize, each: f64) -> f64 {
        points as f64 * each
    }
}

/// `D` and the derivatives the critical-point equations need, at one point
/// `(eta, sigma)`, with the rounding levels of `D` and `D_eta`.
#[derive(Debug, Clone, Copy)]
pub struct Derivatives {
    /// The characteristic function `D(eta, sigma)`.
    pub d: C64,
    /// `dD / d eta`.
    pub d_eta: C64,
    /// `dD / d sigma`.
    pub d_sigma: C64,
    /// `d^2 D / d eta^2` (zero with `D` and `D_eta` at no point but an exceptional one).
    pub d_eta_eta: C64,
    /// `d^2 D / d eta d sigma`.
    pub d_eta_sigma: C64,
    /// The absolute rounding level of `d` (what a computed zero of `D` can be trusted to).
    pub roundoff: f64,
    /// The absolute rounding level of `d_eta`.
    pub roundoff_eta: f64,
}

/// `D` and its first derivatives at one point, with the rounding level of `D`.
#[derive(Debug, Clone, Copy)]
pub struct FirstDerivatives {
    /// The characteristic function `D(eta, sigma)`.
    pub d: C64,
    /// `dD / d eta`.
    pub d_eta: C64,
    /// `dD / d sigma`.
    pub d_sigma: C64,
    /// The absolute rounding level of `d`.
    pub roundoff: f64,
}

/// A characteristic function `D(eta, sigma)`: analytic in both, zero in `eta` exactly
/// at the eigenvalues, real for real `(eta, sigma)`.
pub trait Characteristic: Send + Sync {
    /// `D` with first and second derivatives at `(eta, sigma)`.
    fn derivatives(&self, eta: C64, sigma: f64) -> Result<Derivatives>;
    /// `D` with first derivatives only (what the Hopf point's Newton needs); by default
    /// the first-order part of [`Characteristic::derivatives`].
    fn first_derivatives(&self, eta: C64, sigma: f64) -> Result<FirstDerivatives> {
        let d = self.derivatives(eta, sigma)?;
        Ok(FirstDerivatives {
            d: d.d,
            d_eta: d.d_eta,
            d_sigma: d.d_sigma,
            roundoff: d.roundoff,
        })
    }
    /// Relative step at which Newton on `D` stops.
    fn tolerance(&self) -> f64;
    /// Newton iterations allowed per solve.
    fn max_iterations(&self) -> usize;
}

/// The methods the CLI knows (`--method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum MethodKind {
    /// Shooting: zeros of the exact characteristic determinant (no resolution).
    Shoot,
    /// Chebyshev collocation in the integrated basis (--n: polynomial degree).
    Cheb,
    /// Second-order finite differences (--n: grid intervals).
    Fd2,
    /// Fourth-order finite differences (--n: grid intervals).
    Fd4,
    /// The textbook approach: Chebyshev collocation with assembled D^2, D^4 and
    /// boundary rows replaced (--n: polynomial degree); here to be beaten.
    Textbook,
}

impl MethodKind {
    /// Every method, in the order tables list them (exact first, the foil last).
    pub const ALL: [MethodKind; 5] = [
        MethodKind::Shoot,
        MethodKind::Cheb,
        MethodKind::Fd4,
        MethodKind::Fd2,
        MethodKind::Textbook,
    ];

    /// The method's name on the command line (`--method`).
    pub fn name(self) -> &'static str {
        match self {
            MethodKind::Shoot => "shoot",
            MethodKind::Cheb => "cheb",
            MethodKind::Fd2 => "fd2",
            MethodKind::Fd4 => "fd4",
            MethodKind::Textbook => "textbook",
        }
    }

    /// The default resolution: what reaches the method's best accuracy on the
    /// Hopf point without waste (see each module for the measurement behind it).
    pub fn default_resolution(self) -> Option<usize> {
        match self {
            MethodKind::Shoot => None,
            MethodKind::Cheb => Some(chebyshev::DEFAULT_N),
            MethodKind::Fd2 => Some(finite_difference::DEFAULT_N_FD2),
            MethodKind::Fd4 => Some(finite_difference::DEFAULT_N_FD4),
            MethodKind::Textbook => Some(textbook::DEFAULT_N),
        }
    }

    /// The default resolution for `problem`: [`MethodKind::default_resolution`], except
    /// fd2 on a pinned base, N = 3200: at 6400 the rounding of the deflated matrix
    /// (the rigid mode removed by a rank-one update, `finite_difference`) duplicates
    /// the leading eigenvalue into a false complex pair (58.8167 +- 1.7e-6 i at
    /// sigma = 25, measured), and `critical` then reports false exceptional points;
    /// N = 3200 is clean on [0, 200] (4 times 6400's truncation error, order 2).
    pub fn default_resolution_for(self, problem: Problem) -> Option<usize> {
        match self {
            MethodKind::Fd2 if problem.has_rigid_mode() => Some(3200),
            _ => self.default_resolution(),
        }
    }

    /// [`MethodKind::build`] with fd2/fd4 under `limit` (the other methods' costs are
    /// bounded by their count caps).
    pub fn build_within(self, n: Option<usize>, limit: crate::budget::TimeLimit) -> Result<Box<dyn Method>> {
        self.build_for(Problem::PAPER, n, limit)
    }

    /// Builds the method for the paper's problem at resolution `n` (default if `None`).
    pub fn build(self, n: Option<usize>) -> Result<Box<dyn Method>> {
        self.build_for(Problem::PAPER, n, crate::budget::TimeLimit::DEFAULT)
    }

    /// Builds the method for `problem` at resolution `n` (default if `None`), with
    /// fd2/fd4 under `limit` (the other methods' costs are bounded by their count caps).
    pub fn build_for(
        self,
        problem: Problem,
        n: Option<usize>,
        limit: crate::budget::TimeLimit,
    ) -> Result<Box<dyn Method>> {
        let n_or_default = n.or(self.default_resolution_for(problem));
        Ok(match self {
            MethodKind::Shoot => {
                if let Some(n) = n {
                    return Err(Error::InvalidResolution {
                        method: "shoot",
                        n,
                        reason: "shooting solves the exact characteristic equation and takes no resolution".into(),
                    });
                }
                Box::new(shooting::Shooting::for_problem(problem)?)
            }
            MethodKind::Cheb => Box::new(chebyshev::Chebyshev::for_problem(problem, n_or_default.unwrap())?),
            MethodKind::Fd2 => Box::new(
                finite_difference::FiniteDifference::for_problem(
                    problem,
                    finite_difference::Order::Second,
                    n_or_default.unwrap(),
                )?
                .with_time_limit(limit),
            ),
            MethodKind::Fd4 => Box::new(
                finite_difference::FiniteDifference::for_problem(
                    problem,
                    finite_difference::Order::Fourth,
                    n_or_default.unwrap(),
                )?
                .with_time_limit(limit),
            ),
            MethodKind::Textbook => Box::new(textbook::Textbook::for_problem(problem, n_or_default.unwrap())?),
        })
    }
}

impl fmt::Display for MethodKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for MethodKind {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "shoot" => Ok(MethodKind::Shoot),
            "cheb" => Ok(MethodKind::Cheb),
            "fd2" => Ok(MethodKind::Fd2),
            "fd4" => Ok(MethodKind::Fd4),
            "textbook" => Ok(MethodKind::Textbook),
            other => Err(format!(
                "unknown method '{other}' (expected shoot, cheb, fd2, fd4 or textbook)"
            )),
        }
    }
}

/// The `k` values of `method`'s spectrum (`count` leading) nearest `target`, nearest
/// first: [`Method::values_near`]'s default, and a method's fallback where its cheaper
/// path does not converge.
pub fn nearest_in_spectrum<M: Method + ?Sized>(
    method: &M,
    sigma: f64,
    target: f64,
    k: usize,
    count: usize,
) -> Result<Vec<C64>> {
    let mut v = method.spectrum(sigma, count)?.eigenvalues;
    if v.len() < k {
        return Err(Error::TooManyEigenvalues {
            method: method.name(),
            requested: k,
            available: v.len(),
        });
    }
    v.sort_by(|a, b| (a - target).norm().total_cmp(&(b - target).norm()));
    v.truncate(k);
    Ok(v)
}

/// Checks the requested eigenvalue count against what a method resolves.
pub fn validate_count(method: &'static str, count: usize, available: usize) -> Result<()> {
    if count == 0 {
        return Err(Error::InvalidParameter {
            name: "count",
            value: 0.0,
            reason: "must be at least 1".into(),
        });
    }
    if count > available {
        return Err(Error::TooManyEigenvalues {
            method,
            requested: count,
            available,
        });
    }
    Ok(())
}
