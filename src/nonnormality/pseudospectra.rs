//! The epsilon-pseudospectra of `L` in `L2(0, 1)`, independent of any discretisation.
//!
//! The epsilon-pseudospectrum is `{z : sigma_min(z I - L) < epsilon}` with
//! `sigma_min(z I - L) = 1 / ||(z I - L)^{-1}||` in `L2(0, 1)`. Following Reddy,
//! Schmid & Henningson (1993) and Trefethen & Embree (2005, ch. 43): restrict `L` to
//! the span of its `K` leading eigenfunctions `phi_1 .. phi_K` (exact, unit norm;
//! [`super::eigenfunction`]), where `L Phi = Phi Lambda`. A function `f = Phi a` has
//! `||f||^2 = a^H G a` with the Gram matrix `G_ij = int conj(phi_i) phi_j`
//! (Gauss-Legendre, converged), and with `G = R^H R` (Cholesky)
//!
//! ```text
//! sigma_min(z) = min_a ||Phi (z - Lambda) a|| / ||Phi a|| = sigma_min(z I - R Lambda R^{-1}),
//! ```
//!
//! a `K x K` singular-value problem per grid point. Nothing depends on a resolution
//! `N`: the eigenvalues come from `cheb` (at the smallest resolution on a doubling
//! ladder that resolves `K`, then polished by its two-sided Rayleigh quotient) and are
//! exact to ~1e-13; the eigenfunctions are exact. What remains is the truncation at
//! `K`: the deeper eigenfunctions are nearly orthogonal to the leading ones (the
//! fourth derivative dominates) and their eigenvalues far from the window, so the
//! result stops changing past a small `K` (test: 8 -> 12 -> 16 agree to a few
//! percent in `sigma_min` over the default window). The compressed condition numbers
//! `sqrt(G_jj (G^{-1})_jj)` converge to [`super::condition_number`] as `K` grows.
//!
//! At `sigma = 0` `L` is self-adjoint, `G = I` and `sigma_min(z) = dist(z, spectrum)`.
//! Near an exceptional point two eigenfunctions become parallel and `cond(G) ~ kappa^2`;
//! at `sigma = 20.05` (`kappa = 95`) `cond(G)` is 3.8e4, harmless (Cholesky loses
//! `~ eps cond(G)`). Right at `sigma_ep` the two computed eigenfunctions of the
//! double eigenvalue coincide to `~ sqrt(eps)`: measured at `sigma_ep` = 20.0510 and
//! 127.811, `cond(G)` = 3e15 and 4e15, so the Gram route is meaningless there and
//! [`compute`] refuses past [`MAX_GRAM_CONDITION`]: use a `sigma` a little away (at
//! `|sigma - sigma_ep|` = 1e-5, `kappa` = 930 and `cond(G)` = 3.6e6).

use super::eigenfunction::{Eigenfunction, Quadrature, Side};
use crate::methods::chebyshev::{Chebyshev, DEFAULT_N};
use crate::methods::Method;
use crate::problem::{validate_sigma, Error, Result};
use crate::spectrum::serialize_complex_list;
use crate::C64;
use faer::Mat;
use serde::Serialize;

/// Largest `K`.
pub const MAX_COUNT: usize = 40;
/// Smallest `K` (two conjugate pairs and more).
pub const MIN_COUNT: usize = 4;
/// Grid points per axis: bounds.
pub const MIN_POINTS: usize = 8;
/// Most grid points per axis.
pub const MAX_POINTS: usize = 400;
/// Largest Gram-matrix condition number accepted: `sigma_min` then keeps ~6 digits.
pub const MAX_GRAM_CONDITION: f64 = 1e10;
/// Largest `cheb` degree tried for the eigenvalues.
const MAX_CHEB_N: usize = 768;

/// A rectangle of the complex plane.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Window {
    /// The real-part range `(min, max)`.
    pub re: (f64, f64),
    /// The imaginary-part range `(min, max)`.
    pub im: (f64, f64),
}

/// What to compute: `Options::default()` (12 eigenpairs, 81 x 81 points, the default window),
/// changed by the `with_*` methods.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Options {
    /// Eigenpairs `K` kept.
    pub count: usize,
    /// Grid points per axis.
    pub points: usize,
    /// The window; `None`: around the leading eigenvalues ([`default_window`]).
    pub window: Option<Window>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            count: 12,
            points: 81,
            window: None,
        }
    }
}

impl Options {
    /// The same options keeping `count` eigenpairs.
    pub fn with_count(mut self, count: usize) -> Self {
        self.count = count;
        self
    }

    /// The same options with `points` grid points per axis.
    pub fn with_points(mut self, points: usize) -> Self {
        self.points = points;
        self
    }

    /// The same options over `window` (`None`: around the leading eigenvalues).
    pub fn with_window(mut self, window: Option<Window>) -> Self {
        self.window = window;
        self
    }
}

/// `sigma_min(z I - L)` on a grid, with what it was computed from.
#[derive(Debug, Clone, Serialize)]
pub struct Pseudospectra {
    /// The follower force `sigma`.
    pub sigma: f64,
    /// `K`, the eigenpairs the resolvent is restricted to.
    pub count: usize,
    #[serde(serialize_with = "serialize_complex_list")]
    /// The `K` leading eigenvalues, in [`crate::spectrum`] order.
    pub eigenvalues: Vec<C64>,
    /// Each eigenvalue's condition number ([`super::condition_number`]).
    pub kappa: Vec<f64>,
    /// `sqrt(G_jj (G^-1)_jj)`: each eigenvalue's condition number within the span.
    pub compressed_kappa: Vec<f64>,
    /// 2-norm condition number of the Gram matrix.
    pub gram_condition: f64,
    /// The `cheb` degree whose eigenvalues were polished.
    pub eigenvalue_n: usize,
    /// How `sigma_min` was computed, in words.
    pub how: String,
    /// The window of the grid.
    pub window: Window,
    /// Grid abscissae (real parts).
    pub re: Vec<f64>,
    /// Grid ordinates (imaginary parts), ascending.
    pub im: Vec<f64>,
    /// `log10 sigma_min` at `(re[i], im[j])` as `log10_sigma_min[j][i]`.
    pub log10_sigma_min: Vec<Vec<f64>>,
}

/// The `count` leading eigenvalues at `sigma` and the `cheb` degree that resolved
/// them: the smallest on `24, 48, ..., 768` whose trusted prefix holds `count`,
/// each value polished by [`Method::eigenvalue_near`].
pub fn leading_eigenvalues(sigma: f64, count: usize) -> Result<(Vec<C64>, usize)> {
    let mut n = DEFAULT_N;
    loop {
        let cheb = Chebyshev::new(n)?;
        match cheb.spectrum(sigma, count) {
            Ok(s) => {
                let values = s
                    .eigenvalues
                    .iter()
                    .map(|&z| cheb.eigenvalue_near(sigma, z).map(|t| t.eta))
                    .collect::<Result<Vec<_>>>()?;
                return Ok((crate::spectrum::sort_leading(values), n));
            }
            Err(Error::TooManyEigenvalues { .. }) if 2 * n <= MAX_CHEB_N => n *= 2,
            Err(e) => return Err(e),
        }
    }
}

/// The window around the leading eigenvalues: the leading three (a pair and the next,
/// where the spectrum is least normal), padded by a quarter of their real extent, the
/// imaginary half-height at least a fifth of it.
pub fn default_window(eigenvalues: &[C64]) -> Window {
    let lead = &eigenvalues[..eigenvalues.len().min(3)];
    let (lo, hi) = lead.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), z| {
        (a.min(z.re), b.max(z.re))
    });
    let width = (hi - lo).max(0.2 * hi.abs().max(lo.abs())).max(1.0);
    let top = lead.iter().map(|z| z.im.abs()).fold(0.2 * width, f64::max);
    let pad = 0.25 * width;
    Window {
        re: (lo - pad, hi + pad),
        im: (-(top + pad), top + pad),
    }
}

/// Complex Cholesky `G = L L^H` of a Hermitian positive definite matrix.
fn cholesky(g: &[Vec<C64>]) -> Result<Vec<Vec<C64>>> {
    let k = g.len();
    let mut l = vec![vec![C64::new(0.0, 0.0); k]; k];
    for j in 0..k {
        let d = g[j][j].re - (0..j).map(|m| l[j][m].norm_sqr()).sum::<f64>();
        if d.is_nan() || d <= 0.0 {
            return Err(Error::LinearAlgebra(format!(
                "Gram matrix of the eigenfunctions is not positive definite at column {j} \
                 (two eigenfunctions parallel: an exceptional point?)"
            )));
        }
        l[j][j] = C64::new(d.sqrt(), 0.0);
        for i in j + 1..k {
            let s: C64 = (0..j).map(|m| l[i][m] * l[j][m].conj()).sum();
            l[i][j] = (g[i][j] - s) / l[j][j];
        }
    }
    Ok(l)
}

/// `R Lambda R^{-1}` with `R = L^H` upper triangular.
fn similarity(l: &[Vec<C64>], lambda: &[C64]) -> Mat<C64> {
    let k = l.len();
    let r = Mat::<C64>::from_fn(k, k, |i, j| if j >= i { l[j][i].conj() } else { C64::new(0.0, 0.0) });
    // R^{-1} by back substitution, column by column.
    let mut rinv = Mat::<C64>::zeros(k, k);
    for c in 0..k {
        for i in (0..=c).rev() {
            let rhs = if i == c { C64::new(1.0, 0.0) } else { C64::new(0.0, 0.0) };
            let s: C64 = (i + 1..=c).map(|m| r[(i, m)] * rinv[(m, c)]).sum();
            rinv[(i, c)] = (rhs - s) / r[(i, i)];
        }
    }
    Mat::<C64>::from_fn(k, k, |i, j| (i..k).map(|m| r[(i, m)] * lambda[m] * rinv[(m, j)]).sum())
}

/// The compression of `L` to its `K` leading eigenfunctions, in an orthonormal basis.
pub struct Compressed {
    /// `R Lambda R^{-1}`.
    pub a: Mat<C64>,
    /// The `K` eigenvalues, diagonal of `Lambda`.
    pub eigenvalues: Vec<C64>,
    /// The Gram matrix `G = R^H R` of the unit eigenfunctions in `L2(0, 1)`.
    pub gram: Vec<Vec<C64>>,
}

impl Compressed {
    /// From eigenvalues at `sigma` (each an eigenvalue to ~1e-10 relative or better).
    pub fn new(sigma: f64, eigenvalues: &[C64]) -> Result<Compressed> {
        let phis = eigenvalues
            .iter()
            .map(|&eta| {
                super::eigenpair(sigma, eta)?;
                Eigenfunction::new(sigma, eta, Side::Right)
            })
            .collect::<Result<Vec<_>>>()?;
        let rate = phis.iter().map(|p| p.rate).fold(1.0, f64::max);
        let q = Quadrature::for_rate(rate);
        let values: Vec<Vec<C64>> = phis
            .iter()
            .map(|p| {
                let v = p.values(&q, 0);
                let n = q.norm(&v);
                v.into_iter().map(|x| x / n).collect()
            })
            .collect();
        let gram: Vec<Vec<C64>> = values
            .iter()
            .map(|a| values.iter().map(|b| q.inner(a, b)).collect())
            .collect();
        let l = cholesky(&gram)?;
        Ok(Compressed {
            a: similarity(&l, eigenvalues),
            eigenvalues: eigenvalues.to_vec(),
            gram,
        })
    }

    /// `sigma_min(z I - R Lambda R^{-1})`.
    pub fn sigma_min(&self, z: C64) -> Result<f64> {
        let k = self.a.nrows();
        let m = Mat::<C64>::from_fn(k, k, |i, j| if i == j { z - self.a[(i, j)] } else { -self.a[(i, j)] });
        let s = m
            .singular_values()
            .map_err(|e| Error::LinearAlgebra(format!("singular values at z = {z}: {e:?}")))?;
        Ok(s.last().copied().unwrap_or(0.0))
    }

    /// The 2-norm condition number of the Gram matrix.
    pub fn gram_condition(&self) -> Result<f64> {
        let k = self.gram.len();
        let s = Mat::<C64>::from_fn(k, k, |i, j| self.gram[i][j])
            .singular_values()
            .map_err(|e| Error::LinearAlgebra(format!("singular values of the Gram matrix: {e:?}")))?;
        Ok(s[0] / s[k - 1])
    }

    /// `sqrt(G_jj (G^{-1})_jj)` for each eigenvalue: its condition number within the
    /// span (a lower bound on the true kappa, reached as `K` grows).
    pub fn compressed_kappa(&self) -> Result<Vec<f64>> {
        let k = self.gram.len();
        let g = Mat::<C64>::from_fn(k, k, |i, j| self.gram[i][j]);
        let mut e = Mat::<C64>::zeros(k, k);
        for i in 0..k {
            e[(i, i)] = C64::new(1.0, 0.0);
        }
        use faer::linalg::solvers::Solve;
        let inv = g.partial_piv_lu().solve(&e);
        Ok((0..k).map(|j| (self.gram[j][j].re * inv[(j, j)].re).sqrt()).collect())
    }
}

/// The largest |end| of a window: beyond, `sigma_min(z I - L)` is `|z|` to
/// rounding, and `2 MAX_WINDOW` stays far from overflow.
const MAX_WINDOW: f64 = 1e12;

fn check_options(o: &Options) -> Result<()> {
    if !(MIN_COUNT..=MAX_COUNT).contains(&o.count) {
        return Err(Error::InvalidParameter {
            name: "count",
            value: o.count as f64,
            reason: format!("the eigenpairs kept must number {MIN_COUNT} to {MAX_COUNT}"),
        });
    }
    if !(MIN_POINTS..=MAX_POINTS).contains(&o.points) {
        return Err(Error::InvalidParameter {
            name: "grid",
            value: o.points as f64,
            reason: format!("grid points per axis must number {MIN_POINTS} to {MAX_POINTS}"),
        });
    }
    if let Some(w) = o.window {
        // Ends beyond MAX_WINDOW overflowed the grid: `--window 0,1e308,-1e308,1e308`
        // gave IM_MAX - IM_MIN = inf, a grid of NaN and "linear algebra failure at
        // z = 0+NaNi" (exit 1) instead of this message.
        let ok = |(a, b): (f64, f64)| a.abs() <= MAX_WINDOW && b.abs() <= MAX_WINDOW && a < b;
        if !ok(w.re) || !ok(w.im) {
            return Err(Error::InvalidText {
                name: "window",
                value: [w.re.0, w.re.1, w.im.0, w.im.1]
                    .map(crate::problem::fmt_number)
                    .join(","),
                reason: format!(
                    "need RE_MIN < RE_MAX and IM_MIN < IM_MAX, each within +-{MAX_WINDOW:e} (the leading \
                     eigenvalues it keeps lie within +-3e8 for sigma in [0, 1e4])"
                ),
            });
        }
    }
    Ok(())
}

fn grid((a, b): (f64, f64), n: usize) -> Vec<f64> {
    (0..n).map(|i| a + (b - a) * i as f64 / (n - 1) as f64).collect()
}

/// `sigma_min(z I - L)` on the grid of `options` at `sigma`.
pub fn compute(sigma: f64, options: &Options) -> Result<Pseudospectra> {
    validate_sigma(sigma)?;
    check_options(options)?;
    let (eigenvalues, n) = leading_eigenvalues(sigma, options.count)?;
    let c = Compressed::new(sigma, &eigenvalues)?;
    let gram_condition = c.gram_condition()?;
    if gram_condition > MAX_GRAM_CONDITION {
        return Err(Error::LinearAlgebra(format!(
            "pseudospectra at sigma = {sigma}: the Gram matrix of the eigenfunctions has condition number \
             {gram_condition:.1e} (above {MAX_GRAM_CONDITION:e}): two eigenfunctions are parallel, sigma is at \
             an exceptional point; take a sigma ~1e-4 away from it"
        )));
    }
    let window = options.window.unwrap_or_else(|| default_window(&eigenvalues));
    let (re, im) = (grid(window.re, options.points), grid(window.im, options.points));
    let log10_sigma_min = im
        .iter()
        .map(|&y| {
            re.iter()
                .map(|&x| c.sigma_min(C64::new(x, y)).map(|s| s.max(f64::MIN_POSITIVE).log10()))
                .collect::<Result<Vec<_>>>()
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Pseudospectra {
        sigma,
        count: eigenvalues.len(),
        kappa: eigenvalues
            .iter()
            .map(|&z| super::condition_number(sigma, z))
            .collect::<Result<Vec<_>>>()?,
        compressed_kappa: c.compressed_kappa()?,
        gram_condition,
        eigenvalue_n: n,
        how: format!(
            "sigma_min(z I - R Lambda R^-1), G = R^H R the L2(0,1) Gram matrix (16-point Gauss-Legendre \
             panels) of the {} leading exact eigenfunctions (scaled exponentials, boundary null vectors); \
             eigenvalues from cheb at N = {n}, polished by its two-sided Rayleigh quotient",
            eigenvalues.len()
        ),
        eigenvalues,
        window,
        re,
        im,
        log10_sigma_min,
    })
}
