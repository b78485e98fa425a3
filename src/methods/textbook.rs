//! The textbook approach: Chebyshev collocation with assembled differentiation
//! matrices and boundary rows, as a reader writes it in NumPy from Trefethen's
//! `cheb` (*Spectral Methods in MATLAB*, cheb.m). It is here to be beaten, and to
//! show why [`super::chebyshev`] is built the way it is.
//!
//! # Construction (the variant most readers write)
//!
//! `D = cheb(N)` on `x_j = cos(pi j / N)`, mapped to `s = (1 + x)/2` (`D_s = 2 D`);
//! `D2 = D_s^2`, `D3 = D2 D_s`, `D4 = D2^2` by matrix products; `A = -D4 - sigma D2`,
//! `B = I`; then the four rows nearest the ends are *replaced* by the boundary
//! conditions (`y(0)`, `y'(0)` in rows `N`, `N - 1`; `y''(1)`, `y'''(1)` in rows 0 and 1)
//! and the same rows of `B` zeroed. The generalized eigenproblem `A v = eta B v` goes
//! to a dense QZ (faer's `generalized_eigen`); the four infinite eigenvalues
//! (`beta = 0`) are discarded as NumPy's `np.isfinite` would, and nothing else is:
//! **no trust filter**. `spectrum` returns the leading finite eigenvalues as they
//! come, so at large `N` spurious modes with huge real parts lead it, exactly as they
//! do for the reader's code. `eigenvalue_near` is the QZ eigenvalue nearest the
//! guess, with `d eta/d sigma = w^H A1 v / w^H B v` from the left and right
//! eigenvectors (two-sided inverse iteration at the eigenvalue).
//!
//! The other common variant eliminates the boundary rows instead of replacing them.
//! The peers (/work/shared/peers/README.md) measured both in NumPy: best 1.5e-10 at
//! N = 20 on the Hopf eigenvalue, error growing like N^6.7 past N ~ 28, 2.9e-4 at
//! N = 200 eliminated and 1e-1 with row replacement (this variant), spurious modes
//! with Re ~ 1e10 from N ~ 96.
//!
//! # Why it loses
//!
//! `D4` has entries ~ `N^8` (`||A0||_F` = 3.4e8 at N = 22, 1.4e16 at N = 200), and the
//! boundary rows mix rows of `D`, `D2`, `D3` (sizes `N^2 .. N^6`) with the identity,
//! so the pencil is badly scaled and far from normal. The rounding of the assembled
//! matrices and the QZ's backward error `eps ||A||` then swamp the spectral accuracy
//! past N ~ 20: the error stops near 1e-10 and grows like a power of `N`. The
//! spurious modes are the pencil's largest eigenvalues, `|eta|` up to ~ `||A||`,
//! which the rounding pushes off the negative real axis until one has the largest
//! real part. [`super::chebyshev`] solves for `y''''` with `y` obtained by exact
//! integration, so every matrix has norm O(1) and its floor is a few `eps`, flat to
//! N = 200.
//!
//! # Measured (release build, this project's 2-core machine, 2026-12-15)
//!
//! Relative error of the eigenvalue nearest `i omega0` at `sigma0` (reference:
//! `ViscousCritical::from_references()`, the 256-bit values), from
//! `cargo test --release --lib textbook::tests::measure -- --ignored --nocapture`:
//!
//! | N | 8 | 12 | 16 | 18 | 20 | 22 | 24 | 28 | 32 | 48 | 64 | 96 | 128 | 160 | 200 |
//! |---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|
//! | error | 7.3e-2 | 1.5e-4 | 7.0e-8 | 9.3e-10 | 6.2e-10 | **2.5e-10** | 7.3e-10 | 4.2e-9 | 7.5e-9 | 1.1e-6 | 6.4e-6 | 2.9e-5 | 1.4e-3 | 2.8e-3 | 2.3e-2 |
//!
//! - best: 2.5e-10 at N = 22 ([`DEFAULT_N`]); the Hopf point polished by tracking
//!   gives omega0 to 1.4e-10 and sigma0 to 1.6e-10 there (cheb: 4e-16).
//! - past the optimum the error grows like `N^p`, `p = 7.5` (least-squares fit of
//!   `ln error` on `ln N` over 50 rungs N = 28 .. 200, `stats::line_fit`); the
//!   rungs scatter by a factor ~5 about the line (rounding noise, not truncation).
//! - spurious eigenvalues lead the spectrum from N = 71 on: at `sigma = 0` the
//!   leading value is `1.1e7 + 8.0e10 i` at N = 71 and `6.1e12 + 3.1e14 i` at N = 200,
//!   where cheb at N = 200 has `-12.36` (every eigenvalue real and negative). From
//!   about N = 124 the Hopf Newton no longer converges in the noise.
//! - time per `spectrum(sigma0, 6)` (dense QZ with eigenvectors, median of 101):
//!   5.5e-5 s at N = 16, 1.0e-4 s at N = 22, 8.9e-3 s at N = 100, 5.0e-2 s at
//!   N = 200; building the matrices adds 2e-5 s at N = 22.
//!
//! # The four problems (issue 12)
//!
//! As the reader would adapt the script: a pinned base replaces row `N - 1` by
//! `y''(0) = 0` (`D2[N, :]`) instead of `y'(0) = 0`, and the distributed load weights
//! the `sigma` rows by the tension, `A1 = -diag(1 - s_j) D2`. Nothing else changes and
//! nothing is filtered. The QZ does not invert `A`, so the pinned base's singular
//! `A` (the rigid rotation `y = s`, `eta = 0`) needs no shift: the rigid mode comes out
//! at the pencil's rounding, `~ eps ||A||`. Measured against cheb at N = 40
//! (`tests/problems_cheb.rs`), N = 22, sigma = 0, 20, 50, 100, leading four values:
//! relative differences 1e-12 .. 4e-8 (the largest on the fourth value at sigma = 100,
//! truncation), and the rigid mode and the values near 0 at ~1e-6 absolute, the
//! assembled `D^4`'s `eps ||A||_F ~ 7e-8` times the pencil's non-normality.
//!
//! An error estimate by comparing resolutions must compare with a *coarser* `N`
//! below the optimum (e.g. N - 4): a finer one past N ~ 22 is less accurate, not
//! more, so the difference measures the finer value's rounding instead.

use super::{validate_count, Convergence, Method, Tracked};
use crate::problem::{finite, validate_sigma, Base, Error, Load, Problem, Result};
use crate::spectrum::Spectrum;
use faer::linalg::solvers::Solve;
use faer::Mat;
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// Default degree `N`: where the Hopf eigenvalue is most accurate (see the module
/// documentation for the measurement).
pub const DEFAULT_N: usize = 22;

/// Smallest accepted `N`: four of the `N + 1` rows are boundary conditions, and the
/// rows at `s = 0` (`j = N, N - 1`) and at `s = 1` (`j = 0, 1`) must be distinct
/// with at least one collocation row left, so `N + 1 >= 5`.
pub const MIN_N: usize = 4;

/// Largest accepted `N`: past it the error of the Hopf eigenvalue is ~1 or worse
/// (it grows like a power of `N`, see the module documentation) and the dense QZ
/// takes most of a second per spectrum; nothing is learnt beyond.
pub const MAX_N: usize = 400;

/// Sweeps of two-sided inverse iteration for the eigenvectors of an eigenvalue
/// already known to ~1e-10 relative: each sweep gains a factor
/// `|eta - g| / gap ~ 1e-10`, so three leave the vectors at rounding level.
const VECTOR_SWEEPS: usize = 3;

/// Trefethen's `cheb(N)`: the Chebyshev–Lobatto points `x_j = cos(pi j / N)` and the
/// differentiation matrix on them, written as cheb.m writes it:
/// `D_ij = (c_i / c_j) / (x_i - x_j)` off the diagonal (`c_0 = c_N = 2`, else 1, times
/// `(-1)^j`), and the diagonal by the "negative sum trick" `D_ii = -sum_{j != i} D_ij`
/// (cheb.m: `D = D - diag(sum(D'))` after putting 1 on the diagonal).
pub fn cheb(n: usize) -> (Mat<f64>, Vec<f64>) {
    let x: Vec<f64> = (0..=n).map(|j| (PI * j as f64 / n as f64).cos()).collect();
    let c: Vec<f64> = (0..=n)
        .map(|j| {
            let end = if j == 0 || j == n { 2.0 } else { 1.0 };
            if j % 2 == 0 {
                end
            } else {
                -end
            }
        })
        .collect();
    let mut d = Mat::from_fn(n + 1, n + 1, |i, j| {
        let dx = x[i] - x[j] + if i == j { 1.0 } else { 0.0 };
        (c[i] * (1.0 / c[j])) / dx
    });
    for i in 0..=n {
        let row_sum: f64 = (0..=n).map(|j| d[(i, j)]).sum();
        d[(i, i)] -= row_sum;
    }
    (d, x)
}

/// The pencil `A(sigma) v = eta B v` of one degree `N`, `A(sigma) = A0 + sigma A1`.
///
/// With `s = (1 + x)/2` the derivative in `s` is `D_s = 2 D`; `D2 = D_s D_s`,
/// `D3 = D2 D_s`, `D4 = D2 D2` by matrix products. Collocation rows are
/// `-D4 - sigma D2`; node `j = 0` is `s = 1` and `j = N` is `s = 0`, and the four
/// rows nearest the ends are replaced by the boundary conditions:
///
/// ```text
/// row N:     y(0)    = 0   ->  e_N^T
/// row N - 1: y'(0)   = 0   ->  D_s[N, :]     (pinned base: y''(0) = 0 -> D2[N, :])
/// row 0:     y''(1)  = 0   ->  D2[0, :]
/// row 1:     y'''(1) = 0   ->  D3[0, :]
/// ```
///
/// The distributed load weights the `sigma` rows by the tension, `A1 = -diag(1 - s_j) D2`.
///
/// `B` is the identity with those four rows zeroed, so the pencil has four infinite
/// eigenvalues and `N - 3` finite ones.
#[derive(Debug, Clone)]
struct Pencil {
    n: usize,
    a0: Mat<f64>,
    a1: Mat<f64>,
    b: Mat<f64>,
}

/// The rows replaced by boundary conditions.
fn boundary_rows(n: usize) -> [usize; 4] {
    [0, 1, n - 1, n]
}

impl Pencil {
    fn new(problem: Problem, n: usize) -> Pencil {
        let (d, x) = cheb(n);
        let ds = Mat::from_fn(n + 1, n + 1, |i, j| 2.0 * d[(i, j)]);
        let d2 = &ds * &ds;
        let d3 = &d2 * &ds;
        let d4 = &d2 * &d2;
        let bc = boundary_rows(n);
        let mut a0 = Mat::from_fn(n + 1, n + 1, |i, j| -d4[(i, j)]);
        let tension: Vec<f64> = x.iter().map(|x| problem.tension(0.5 * (1.0 + x))).collect();
        let mut a1 = match problem.load {
            Load::Tip => Mat::from_fn(n + 1, n + 1, |i, j| -d2[(i, j)]),
            Load::Distributed => Mat::from_fn(n + 1, n + 1, |i, j| -tension[i] * d2[(i, j)]),
        };
        let mut b = Mat::from_fn(n + 1, n + 1, |i, j| if i == j { 1.0 } else { 0.0 });
        for j in 0..=n {
            for &r in &bc {
                a1[(r, j)] = 0.0;
                b[(r, j)] = 0.0;
            }
            a0[(n, j)] = if j == n { 1.0 } else { 0.0 };
            a0[(n - 1, j)] = match problem.base {
                Base::Clamped => ds[(n, j)],
                Base::Pinned => d2[(n, j)],
            };
            a0[(0, j)] = d2[(0, j)];
            a0[(1, j)] = d3[(0, j)];
        }
        Pencil { n, a0, a1, b }
    }

    /// `A0 + sigma A1`, entry by entry (the same rounding as `-D4 - sigma D2`).
    fn a(&self, sigma: f64) -> Mat<f64> {
        Mat::from_fn(self.n + 1, self.n + 1, |i, j| self.a0[(i, j)] + sigma * self.a1[(i, j)])
    }

    /// The QZ eigenvalues `alpha / beta` of `(A(sigma), B)`, with the infinite ones
    /// (`beta` = 0, or a quotient that is not finite: NumPy's `np.isfinite` after
    /// `scipy.linalg.eig(A, B)`) discarded. Unsorted. (faer's QZ returns `beta`
    /// exactly 0 for the four boundary rows. Its eigenvalues-only path,
    /// `gevd_real` without eigenvectors, returned all-zero `alpha, beta` from N = 32
    /// on in faer 0.24.4, so the full decomposition is used.)
    fn eigenvalues(&self, sigma: f64) -> Result<Vec<C64>> {
        let g = self.a(sigma).generalized_eigen(&self.b).map_err(|e| {
            Error::LinearAlgebra(format!(
                "textbook: QZ of the collocation pencil at N = {}, sigma = {sigma}: {e:?}",
                self.n
            ))
        })?;
        let (alpha, beta) = (g.S_a().column_vector(), g.S_b().column_vector());
        Ok((0..alpha.nrows())
            .filter(|&k| beta[k] != C64::new(0.0, 0.0))
            .map(|k| alpha[k] / beta[k])
            .filter(|z| z.re.is_finite() && z.im.is_finite())
            .collect())
    }

    /// Right and left eigenvectors of the (simple) eigenvalue `eta` by two-sided
    /// inverse iteration with one complex LU of `A - g B`, `g` just off `eta`:
    /// `v <- (A - g B)^{-1} B v`, `w <- (A - g B)^{-H} B^T w`.
    fn vectors(&self, sigma: f64, eta: C64) -> Result<(Vec<C64>, Vec<C64>)> {
        let m = self.n + 1;
        let g = eta + C64::new(1e-10, 1e-10) * eta.norm().max(1.0);
        let k = Mat::<C64>::from_fn(m, m, |i, j| {
            C64::new(self.a0[(i, j)] + sigma * self.a1[(i, j)], 0.0) - g * self.b[(i, j)]
        });
        let lu = k.partial_piv_lu();
        let start = |j: usize| C64::new(1.0, 0.3 + j as f64 / m as f64);
        let mut v = Mat::<C64>::from_fn(m, 1, |i, _| start(i));
        let mut w = v.clone();
        for _ in 0..VECTOR_SWEEPS {
            let mut bv = Mat::<C64>::from_fn(m, 1, |i, _| (0..m).map(|j| self.b[(i, j)] * v[(j, 0)]).sum());
            let mut btw = Mat::<C64>::from_fn(m, 1, |i, _| (0..m).map(|j| self.b[(j, i)] * w[(j, 0)]).sum());
            lu.solve_in_place(&mut bv);
            lu.solve_adjoint_in_place(&mut btw);
            let (nv, nw) = (bv.norm_l2(), btw.norm_l2());
            if !(nv.is_finite() && nw.is_finite() && nv > 0.0 && nw > 0.0) {
                return Err(Error::LinearAlgebra(format!(
                    "textbook: inverse iteration at eta = {eta}, sigma = {sigma}, N = {}: A - g B is singular",
                    self.n
                )));
            }
            v = Mat::from_fn(m, 1, |i, _| bv[(i, 0)] / nv);
            w = Mat::from_fn(m, 1, |i, _| btw[(i, 0)] / nw);
        }
        Ok(((0..m).map(|i| v[(i, 0)]).collect(), (0..m).map(|i| w[(i, 0)]).collect()))
    }
}

/// `x^H M y` for a real matrix `M`.
fn bilinear(x: &[C64], mat: &Mat<f64>, y: &[C64]) -> C64 {
    (0..x.len())
        .map(|i| x[i].conj() * (0..y.len()).map(|j| mat[(i, j)] * y[j]).sum::<C64>())
        .sum()
}

/// Textbook Chebyshev collocation of degree `N` (see the module documentation).
#[derive(Debug, Clone)]
pub struct Textbook {
    problem: Problem,
    n: usize,
    pencil: Pencil,
}

impl Textbook {
    /// The method at degree `n` (`n + 1` Lobatto points), `MIN_N <= n <= MAX_N`.
    pub fn new(n: usize) -> Result<Self> {
        Self::for_problem(Problem::PAPER, n)
    }

    /// The method for `problem` at degree `n`.
    pub fn for_problem(problem: Problem, n: usize) -> Result<Self> {
        if !(MIN_N..=MAX_N).contains(&n) {
            return Err(Error::InvalidResolution {
                method: "textbook",
                n,
                reason: format!(
                    "must lie in [{MIN_N}, {MAX_N}]: below, the four boundary rows leave no collocation \
                     row; above, the assembled D^4 (entries ~ N^8) leaves no correct digit and the dense \
                     QZ takes most of a second"
                ),
            });
        }
        Ok(Textbook {
            problem,
            n,
            pencil: Pencil::new(problem, n),
        })
    }

    /// Every finite eigenvalue of the pencil at `sigma`, unsorted: what the reader's
    /// `eig` returns after the infinite ones are dropped.
    pub fn raw_eigenvalues(&self, sigma: f64) -> Result<Vec<C64>> {
        validate_sigma(sigma)?;
        self.pencil.eigenvalues(sigma)
    }
}

impl Method for Textbook {
    fn problem(&self) -> Problem {
        self.problem
    }

    fn name(&self) -> &'static str {
        "textbook"
    }
    fn resolution(&self) -> Option<usize> {
        Some(self.n)
    }
    fn convergence(&self) -> Convergence {
        Convergence::Geometric
    }

    /// `eps ||A(sigma)||_F` over the collocation rows: the assembled `D^4` (entries
    /// ~N^8) carries rounding of that size, which is why its error grows with `N`
    /// past N ~ 22 (the QZ backward error is of the same order).
    fn rounding_level(&self, sigma: f64) -> Option<f64> {
        let p = &self.pencil;
        let interior = 2..p.n - 1;
        let norm2: f64 = interior
            .flat_map(|i| (0..=p.n).map(move |j| (i, j)))
            .map(|(i, j)| (p.a0[(i, j)] + sigma * p.a1[(i, j)]).powi(2))
            .sum();
        Some(f64::EPSILON * norm2.sqrt())
    }

    /// The `count` leading finite eigenvalues, unfiltered: at large `N` spurious
    /// modes with huge real parts lead, as they do for the reader's code.
    fn spectrum(&self, sigma: f64, count: usize) -> Result<Spectrum> {
        validate_sigma(sigma)?;
        if count == 0 {
            validate_count("textbook", 0, 0)?;
        }
        let values = self.pencil.eigenvalues(sigma)?;
        validate_count("textbook", count, values.len())?;
        Ok(Spectrum::new(
            self.problem,
            sigma,
            "textbook",
            Some(self.n),
            values,
            count,
        ))
    }

    /// The QZ eigenvalue nearest `guess` (ties: the `im >= 0` member), as the reader
    /// picks it, and `eta' = w^H A1 v / w^H B v` with `A1 = -D2` on the collocation
    /// rows (zero on the boundary rows): differentiate `A v = eta B v` and multiply
    /// by the left eigenvector, `w^H (A - eta B) = 0`.
    fn eigenvalue_near(&self, sigma: f64, guess: C64) -> Result<Tracked> {
        validate_sigma(sigma)?;
        finite("guess (real part)", guess.re)?;
        finite("guess (imaginary part)", guess.im)?;
        let p = &self.pencil;
        let eta = crate::spectrum::nearest_to(p.eigenvalues(sigma)?, guess)
            .ok_or_else(|| Error::LinearAlgebra("textbook: no finite eigenvalue".into()))?;
        let (v, w) = p.vectors(sigma, eta)?;
        let wbv = bilinear(&w, &p.b, &v);
        if wbv.norm() <= 1e3 * f64::EPSILON {
            return Err(Error::LinearAlgebra(format!(
                "textbook: w^H B v = {wbv:e} at sigma = {sigma}, N = {}: defective eigenvalue \
                 (exceptional point), d eta/d sigma is unbounded",
                self.n
            )));
        }
        let deta_dsigma = bilinear(&w, &p.a1, &v) / wbv;
        Ok(Tracked { eta, deta_dsigma })
    }

    fn with_resolution(&self, n: usize) -> Result<Box<dyn Method>> {
        Ok(Box::new(Textbook::for_problem(self.problem, n)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::shooting::cantilever_wavenumbers;
    use crate::viscoelastic::ViscousCritical;

    fn rel(a: C64, b: C64) -> f64 {
        (a - b).norm() / b.norm()
    }

    /// cheb.m's matrices for N = 1 and 2 are printed in *Spectral Methods in MATLAB*
    /// (Ch. 6): `D_1 = [1/2 -1/2; 1/2 -1/2]`, `D_2 = [3/2 -2 1/2; 1/2 0 -1/2; -1/2 2 -3/2]`.
    #[test]
    fn cheb_reproduces_trefethens_small_matrices() {
        let (d1, _) = cheb(1);
        let want1 = [[0.5, -0.5], [0.5, -0.5]];
        let (d2, x2) = cheb(2);
        let want2 = [[1.5, -2.0, 0.5], [0.5, 0.0, -0.5], [-0.5, 2.0, -1.5]];
        for (i, row) in want1.iter().enumerate() {
            for (j, w) in row.iter().enumerate() {
                assert!((d1[(i, j)] - w).abs() < 1e-15, "D1[{i},{j}] = {}", d1[(i, j)]);
            }
        }
        for (i, row) in want2.iter().enumerate() {
            for (j, w) in row.iter().enumerate() {
                assert!((d2[(i, j)] - w).abs() < 1e-15, "D2[{i},{j}] = {}", d2[(i, j)]);
            }
        }
        assert!((x2[1]).abs() < 1e-16);
    }

    /// The pencil has exactly four infinite eigenvalues (the four zero rows of `B`,
    /// returned by the QZ with `beta = 0`), so `N - 3` finite ones.
    #[test]
    fn four_boundary_rows_give_four_infinite_eigenvalues() {
        for n in [MIN_N, 8, DEFAULT_N, 100] {
            let t = Textbook::new(n).unwrap();
            assert_eq!(t.raw_eigenvalues(37.7).unwrap().len(), n - 3, "N = {n}");
        }
    }

    /// Closed form: `eta_j = -k_j^4` with `1 + cos k cosh k = 0`. The bound is the
    /// rounding of the assembled pencil, not a measurement: a backward-stable QZ
    /// perturbs `A` by `~ p(N) eps ||A||` with `||A|| ~ ||D_s^4||` (entries ~ N^8), and
    /// the pencil is far from normal, so the absolute error is allowed
    /// `100 eps ||A0||_F` (10 for `p(N)`, 10 for the non-normality). N = 28 is past the
    /// optimum: truncation of mode 4 (`k_4 ~ 11`) is below the rounding there.
    #[test]
    fn sigma_zero_reproduces_the_cantilever_eigenvalues() {
        let n = 28;
        let t = Textbook::new(n).unwrap();
        let bound = 100.0 * f64::EPSILON * t.pencil.a0.norm_l2();
        let s = t.spectrum(0.0, 4).unwrap();
        for (eta, k) in s.eigenvalues.iter().zip(cantilever_wavenumbers(4)) {
            let exact = -k.powi(4);
            assert_eq!(eta.im, 0.0, "real spectrum at sigma = 0: {eta}");
            assert!((eta.re - exact).abs() < bound, "{eta} vs {exact}, bound {bound:e}");
            let near = t.eigenvalue_near(0.0, C64::new(1.01 * exact, 0.0)).unwrap();
            assert!((near.eta.re - exact).abs() < bound, "near: {} vs {exact}", near.eta);
        }
    }

    /// Centred quotient `q(h)` against `eta'` from the left/right eigenvectors:
    /// truncation `~ |q(h) - q(2h)| / 3`, plus the eigenvalue's own rounding noise
    /// over the step, `delta / h` with `delta = 1.5e-9 |eta|` (ten times the peers'
    /// best relative error of this discretisation, 1.5e-10: the noise is that large
    /// at the optimum and not smooth in sigma).
    #[test]
    fn derivative_agrees_with_centred_difference_quotient() {
        let t = Textbook::new(DEFAULT_N).unwrap();
        for (sigma, guess) in [(5.0, C64::new(-13.0, 0.0)), (37.7, C64::new(0.0, 191.0))] {
            let tr = t.eigenvalue_near(sigma, guess).unwrap();
            let at = |s: f64| t.eigenvalue_near(s, tr.eta).unwrap().eta;
            let h = 1e-2;
            let q = |h: f64| (at(sigma + h) - at(sigma - h)) / (2.0 * h);
            let (q1, q2) = (q(h), q(2.0 * h));
            let bound = 2.0 * (q1 - q2).norm() / 3.0 + 1.5e-9 * tr.eta.norm() / h;
            let err = (tr.deta_dsigma - q1).norm();
            assert!(
                err <= bound,
                "sigma = {sigma}: eta' = {} vs q = {q1}, bound {bound:e}",
                tr.deta_dsigma
            );
        }
    }

    #[test]
    fn bad_inputs_are_errors_not_panics() {
        for n in [0, 3, MAX_N + 1] {
            assert!(
                matches!(Textbook::new(n), Err(Error::InvalidResolution { .. })),
                "n = {n}"
            );
        }
        let t = Textbook::new(DEFAULT_N).unwrap();
        assert!(t.with_resolution(3).is_err());
        assert!(matches!(t.spectrum(1.0, 0), Err(Error::InvalidParameter { .. })));
        assert!(matches!(
            t.spectrum(1.0, DEFAULT_N),
            Err(Error::TooManyEigenvalues { .. })
        ));
        for sigma in [f64::NAN, f64::INFINITY, -1.0, 2.0 * crate::problem::SIGMA_MAX] {
            assert!(matches!(t.spectrum(sigma, 1), Err(Error::InvalidParameter { .. })));
            assert!(matches!(
                t.eigenvalue_near(sigma, C64::new(0.0, 1.0)),
                Err(Error::InvalidParameter { .. })
            ));
        }
        assert!(matches!(
            t.eigenvalue_near(1.0, C64::new(f64::NAN, 0.0)),
            Err(Error::InvalidParameter { .. })
        ));
    }

    /// Development measurement (not a test): the tables of the module documentation.
    /// `cargo test --release --lib textbook::tests::measure -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn measure() {
        let vc = ViscousCritical::from_references().unwrap();
        let (s0, w0) = (vc.sigma0, vc.omega0);
        let refs = crate::reference::embedded().unwrap();
        let (ra, rb) = (refs.hopf[0].a.approx, refs.hopf[0].b.approx);
        let truth = C64::new(0.0, w0);
        let cheb = crate::methods::chebyshev::Chebyshev::new(200).unwrap();
        let cheb0 = cheb.spectrum(0.0, 1).unwrap().eigenvalues[0];
        let mut fit = (Vec::new(), Vec::new());
        let ns: Vec<usize> = (8..=40)
            .chain((44..=64).step_by(4))
            .chain(65..=80)
            .chain((84..=200).step_by(8))
            .collect();
        for n in ns {
            let t = Textbook::new(n).unwrap();
            let raw = t.raw_eigenvalues(s0).unwrap();
            let near = raw
                .iter()
                .min_by(|a, b| (*a - truth).norm().total_cmp(&(*b - truth).norm()))
                .unwrap();
            let lead0 = t.spectrum(0.0, 1).unwrap().eigenvalues[0];
            let e = rel(*near, truth);
            if n >= 28 {
                fit.0.push((n as f64).ln());
                fit.1.push(e.ln());
            }
            let polish = if n <= 64 || n % 8 == 0 {
                let h = crate::critical::polish_hopf(&t, 37.7, 191.0);
                h.map_or("no convergence".to_string(), |h| {
                    format!(
                        "sigma0 {:.2e} omega0 {:.2e} a {:.1e} b {:.1e}",
                        (h.sigma - s0).abs() / s0,
                        (h.omega - w0).abs() / w0,
                        ((h.deta_dsigma.re - ra) / ra).abs(),
                        ((h.deta_dsigma.im - rb) / rb).abs()
                    )
                })
            } else {
                String::new()
            };
            let modes: Vec<String> = t
                .spectrum(0.0, 4)
                .unwrap()
                .eigenvalues
                .iter()
                .zip(cantilever_wavenumbers(4))
                .map(|(z, k)| format!("{:.1e}", (z.re + k.powi(4)).abs()))
                .collect();
            println!(
                "N {n:4} eig@s0 {e:.2e} | {polish} | lead(0) {lead0:.3e} vs cheb200 {:.1e} | sigma=0 abs err {} bound {:.1e}",
                rel(lead0, cheb0),
                modes.join(" "),
                10.0 * f64::EPSILON * t.pencil.a0.norm_l2()
            );
        }
        let f = crate::stats::line_fit(&fit.0, &fit.1).unwrap();
        println!("growth exponent p (N = 28..200, {} points): {:.2}", f.points, f.slope);
        for n in [16, DEFAULT_N, 100, 200] {
            let t = Textbook::new(n).unwrap();
            let mut times: Vec<f64> = (0..101)
                .map(|_| {
                    let start = std::time::Instant::now();
                    std::hint::black_box(t.spectrum(s0, 6).unwrap());
                    start.elapsed().as_secs_f64()
                })
                .collect();
            times.sort_by(f64::total_cmp);
            let build = std::time::Instant::now();
            std::hint::black_box(Textbook::new(n).unwrap());
            println!(
                "N {n}: spectrum median {:.2e} s, build {:.2e} s",
                times[50],
                build.elapsed().as_secs_f64()
            );
        }
    }
}
