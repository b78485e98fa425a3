//! Inverse iteration on the pencil `(A(sigma), B)` with one LU of `K = A - g B` per
//! shift `g`: the right iteration `v <- K^{-1} B v` and, for `eigenvalue_near`, the
//! left one `w <- K^{-H} B^T w`.
//!
//! The backward errors are read off the solves instead of recomputed: from
//! `K x = B v` and `v' = x / ||x||`,
//!
//! ```text
//! (A - eta B) v' = B v / ||x|| - (eta - g) B v',     (A - eta B)^H w' = B^T w / ||y|| - conj(eta - g) B^T w',
//! ```
//!
//! so a sweep costs the two triangular solves and the products `B v'`, `B^T w'` the
//! next sweep needs anyway. The identity holds up to the LU's backward error
//! `~ m eps ||K||`, far below [`super::BACKWARD_TOL`] relative to
//! `||A|| + |eta| ||B||`.

use super::lu::Lu;
use super::wide::dispatch;
use super::Pencil;
use crate::problem::{Error, Result};
use num_complex::Complex64 as C64;

/// Which eigenvectors to iterate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Sides {
    /// The right eigenvector only (the trust test's companion check).
    Right,
    /// Right and left (`eigenvalue_near`: the Rayleigh quotient and `eta'`).
    Both,
}

/// Converged eigenvectors (unit 2-norm; `w` empty for [`Sides::Right`]) and the
/// last estimate `eta = g + 1 / (v^H K^{-1} B v)`.
pub(super) struct Triple {
    pub(super) v: Vec<C64>,
    pub(super) w: Vec<C64>,
    pub(super) eta: C64,
    /// Sweeps used (read by the development measurement `tests::time_parts`).
    #[cfg_attr(not(test), allow(dead_code))]
    pub(super) sweeps: usize,
    /// LU factorisations used (as `sweeps`).
    #[cfg_attr(not(test), allow(dead_code))]
    pub(super) factorisations: usize,
}

const ZERO: C64 = C64::new(0.0, 0.0);

impl Pencil {
    /// `y = B x` (`transpose`: `B^T x`) for the real row-major `B` and complex `x`.
    pub(super) fn b_times(&self, x: &[C64], y: &mut [C64], transpose: bool) {
        real_times(&self.rows.j0, x, y, transpose);
    }

    /// `A x = A0 x - sigma J2 x` (`A0 = -I` clamped), given `j2x = J2 x`.
    pub(super) fn a_times_given_j2(&self, sigma: f64, x: &[C64], j2x: &[C64]) -> Vec<C64> {
        match &self.rows.a0 {
            None => x.iter().zip(j2x).map(|(x, j)| -x - sigma * j).collect(),
            Some(a0) => {
                let mut y = vec![ZERO; x.len()];
                real_times(a0, x, &mut y, false);
                y.iter_mut().zip(j2x).for_each(|(y, j)| *y -= sigma * j);
                y
            }
        }
    }

    /// `J2 x`.
    pub(super) fn j2_times(&self, x: &[C64]) -> Vec<C64> {
        let mut y = vec![ZERO; x.len()];
        real_times(&self.rows.j2, x, &mut y, false);
        y
    }

    /// The row-major `K = A(sigma) - g B` (the development measurements).
    #[cfg(test)]
    pub(super) fn shifted(&self, sigma: f64, g: C64) -> Vec<C64> {
        let (re, im) = self.shifted_parts(sigma, g);
        re.into_iter().zip(im).map(|(r, i)| C64::new(r, i)).collect()
    }

    /// `K = A(sigma) - g B` as its real and imaginary parts (row-major), entry by
    /// entry `(a0 - sigma j2 - g.re j0, 0 - g.im j0)`.
    fn shifted_parts(&self, sigma: f64, g: C64) -> (Vec<f64>, Vec<f64>) {
        let m = self.n + 1;
        let r = &self.rows;
        let mut re: Vec<f64> = match &r.a0 {
            Some(a0) => a0.iter().zip(&r.j2).map(|(a, j)| a - sigma * j).collect(),
            None => r.j2.iter().map(|j| 0.0 - sigma * j).collect(),
        };
        if r.a0.is_none() {
            for i in 0..m {
                re[i * (m + 1)] = -1.0 - sigma * r.j2[i * (m + 1)];
            }
        }
        for (x, j) in re.iter_mut().zip(&r.j0) {
            *x -= g.re * j;
        }
        let im = r.j0.iter().map(|j| 0.0 - g.im * j).collect();
        (re, im)
    }

    /// The LU of `K = A(sigma) - g B`.
    fn factor_shifted(&self, sigma: f64, g: C64) -> Lu {
        let (re, im) = self.shifted_parts(sigma, g);
        Lu::from_parts(self.n + 1, re, im)
    }

    /// Inverse iteration with one LU of `A - g B` (`g = shift`) until the backward
    /// error `||(A - eta B) v|| / (||A|| + |eta| ||B||)` (and, with [`Sides::Both`],
    /// the same for `w^H`) is at most [`super::BACKWARD_TOL`] on `needed`
    /// consecutive sweeps. `Ok(Err(residual))` when it does not converge in `sweeps`;
    /// `Err` when `A - g B` is singular to rounding (`g` an eigenvalue).
    pub(super) fn inverse_iteration(
        &self,
        sigma: f64,
        shift: C64,
        sweeps: usize,
        sides: Sides,
        needed: usize,
    ) -> Result<std::result::Result<Triple, f64>> {
        let m = self.n + 1;
        let both = sides == Sides::Both;
        let lu = self.factor_shifted(sigma, shift);
        let a_norm = ((m as f64).sqrt() + sigma * self.j2_norm).max(1.0);
        // Deterministic complex start vectors with components along every mode.
        let mut v: Vec<C64> = (0..m).map(|j| C64::new(1.0, 0.3 + j as f64 / m as f64)).collect();
        normalise(&mut v);
        let mut w = if both { v.clone() } else { Vec::new() };
        let (mut bv, mut bv_next) = (vec![ZERO; m], vec![ZERO; m]);
        let (mut btw, mut btw_next) = (vec![ZERO; w.len()], vec![ZERO; w.len()]);
        let (mut x, mut y) = (vec![ZERO; m], vec![ZERO; w.len()]);
        self.b_times(&v, &mut bv, false);
        if both {
            self.b_times(&w, &mut btw, true);
        }
        let mut converged_sweeps = 0;
        let mut residual = f64::INFINITY;
        for sweep in 1..=sweeps {
            x.copy_from_slice(&bv);
            if both {
                y.copy_from_slice(&btw);
                lu.solve_both(&mut x, &mut y);
            } else {
                lu.solve(&mut x);
            }
            if x.iter().chain(&y).any(|z| !(z.re.is_finite() && z.im.is_finite())) {
                return Err(Error::LinearAlgebra(format!(
                    "cheb: A - g B singular at g = {shift}, sigma = {sigma}"
                )));
            }
            let eta = shift + dot(&v, &x).inv();
            let d = eta - shift;
            let nx = normalise_into(&x, &mut v);
            self.b_times(&v, &mut bv_next, false);
            let right = norm(bv.iter().zip(&bv_next).map(|(old, new)| old / nx - d * new));
            let mut left = 0.0;
            if both {
                let ny = normalise_into(&y, &mut w);
                self.b_times(&w, &mut btw_next, true);
                left = norm(btw.iter().zip(&btw_next).map(|(old, new)| old / ny - d.conj() * new));
                std::mem::swap(&mut btw, &mut btw_next);
            }
            std::mem::swap(&mut bv, &mut bv_next);
            residual = right.max(left) / (a_norm + eta.norm() * self.j0_norm);
            if residual <= super::BACKWARD_TOL {
                converged_sweeps += 1;
                if converged_sweeps == needed {
                    return Ok(Ok(Triple {
                        v,
                        w,
                        eta,
                        sweeps: sweep,
                        factorisations: 1,
                    }));
                }
            } else {
                converged_sweeps = 0;
            }
        }
        Ok(Err(residual))
    }
}

/// When [`Pencil::rayleigh_iteration`] moves its shift to the Rayleigh quotient.
#[derive(Debug, Clone, Copy)]
pub(super) struct ShiftPolicy {
    /// The quotient replaces the shift only once the backward error is at most this:
    /// the vectors are then dominated by one eigenvector (the one the fixed-shift
    /// iteration is converging to), so the quotient lies next to that eigenvalue and
    /// the new shift keeps the iteration on it.
    pub(super) switch_below: f64,
    /// ... and only while it is above this: below, one or two more sweeps at the old
    /// shift finish the job for less than a new factorisation.
    pub(super) refactor_above: f64,
}

impl Pencil {
    /// Two-sided Rayleigh-quotient iteration from `guess`: right and left inverse
    /// iteration with `K = A - g B`, the shift `g` moved to the two-sided quotient of
    /// the new vectors when `policy` says so, until the backward error of the pair
    /// (as [`Pencil::inverse_iteration`]'s, with the quotient as the eigenvalue) is at
    /// most [`super::BACKWARD_TOL`] once. From `K x = B v`, `K^H y = B^T w`:
    ///
    /// ```text
    /// rho = y^H A x / y^H B x = g + y^H B v / y^H B x,
    /// (A - rho B) x = B v - (rho - g) B x,   (A - rho B)^H y = B^T w - conj(rho - g) B^T y,
    /// ```
    ///
    /// so the quotient and both residuals cost two dot products beyond the solves and
    /// the products `B x`, `B^T y` the next sweep needs. The two-sided quotient's error
    /// is the product of the two vectors' errors, so after a shift update the
    /// convergence is cubic. Returns the pair, unit 2-norm, and `eta = rho`.
    pub(super) fn rayleigh_iteration(
        &self,
        sigma: f64,
        guess: C64,
        sweeps: usize,
        policy: ShiftPolicy,
    ) -> Result<std::result::Result<Triple, f64>> {
        let m = self.n + 1;
        let a_norm = ((m as f64).sqrt() + sigma * self.j2_norm).max(1.0);
        let mut shift = guess;
        let mut lu = self.factor_shifted(sigma, shift);
        let mut v: Vec<C64> = (0..m).map(|j| C64::new(1.0, 0.3 + j as f64 / m as f64)).collect();
        normalise(&mut v);
        let mut w = v.clone();
        let (mut bv, mut bx) = (vec![ZERO; m], vec![ZERO; m]);
        let (mut btw, mut bty) = (vec![ZERO; m], vec![ZERO; m]);
        let (mut x, mut y) = (vec![ZERO; m], vec![ZERO; m]);
        self.b_times(&v, &mut bv, false);
        self.b_times(&w, &mut btw, true);
        let mut residual = f64::INFINITY;
        let mut factorisations = 1;
        for sweep in 1..=sweeps {
            x.copy_from_slice(&bv);
            y.copy_from_slice(&btw);
            lu.solve_both(&mut x, &mut y);
            if x.iter().chain(&y).any(|z| !(z.re.is_finite() && z.im.is_finite())) {
                return Err(Error::LinearAlgebra(format!(
                    "cheb: A - g B singular at g = {shift}, sigma = {sigma}"
                )));
            }
            self.b_times(&x, &mut bx, false);
            self.b_times(&y, &mut bty, true);
            let ybx = dot(&y, &bx);
            let mut d = dot(&y, &bv) / ybx;
            if !(d.re.is_finite() && d.im.is_finite()) {
                // y ⟂ B x (a defective pair, or a start with no left component):
                // the right vector's own estimate, x ~ v / (eta - g).
                d = dot(&v, &x).inv();
            }
            let eta = shift + d;
            let (nx, ny) = (norm(x.iter().copied()), norm(y.iter().copied()));
            let right = norm(bv.iter().zip(&bx).map(|(old, new)| old - d * new)) / nx;
            let left = norm(btw.iter().zip(&bty).map(|(old, new)| old - d.conj() * new)) / ny;
            for ((vi, bvi), (xi, bxi)) in v.iter_mut().zip(bv.iter_mut()).zip(x.iter().zip(&bx)) {
                *vi = xi / nx;
                *bvi = bxi / nx;
            }
            for ((wi, btwi), (yi, btyi)) in w.iter_mut().zip(btw.iter_mut()).zip(y.iter().zip(&bty)) {
                *wi = yi / ny;
                *btwi = btyi / ny;
            }
            residual = right.max(left) / (a_norm + eta.norm() * self.j0_norm);
            if residual <= super::BACKWARD_TOL {
                return Ok(Ok(Triple {
                    v,
                    w,
                    eta,
                    sweeps: sweep,
                    factorisations,
                }));
            }
            if residual <= policy.switch_below && residual > policy.refactor_above && eta != shift {
                shift = eta;
                lu = self.factor_shifted(sigma, shift);
                factorisations += 1;
            }
        }
        Ok(Err(residual))
    }
}

dispatch! {
    /// `y = M x` (`transpose`: `M^T x`), `M` real row-major and square.
    fn real_times(mat: &[f64], x: &[C64], y: &mut [C64], transpose: bool) => real_times_body
}

#[inline(always)]
fn real_times_body(mat: &[f64], x: &[C64], y: &mut [C64], transpose: bool) {
    let m = x.len();
    if transpose {
        y.fill(ZERO);
        for (row, xi) in mat.chunks_exact(m).zip(x) {
            for (yj, &a) in y.iter_mut().zip(row) {
                *yj += xi * a;
            }
        }
    } else {
        // Four partial sums per row (see `lu::dot`).
        for (row, yi) in mat.chunks_exact(m).zip(y.iter_mut()) {
            let mut acc = [ZERO; 4];
            let (r4, x4) = (row.chunks_exact(4), x.chunks_exact(4));
            let (rr, rx) = (r4.remainder(), x4.remainder());
            for (a, z) in r4.zip(x4) {
                for k in 0..4 {
                    acc[k] += z[k] * a[k];
                }
            }
            for (&a, z) in rr.iter().zip(rx) {
                acc[0] += z * a;
            }
            *yi = (acc[0] + acc[1]) + (acc[2] + acc[3]);
        }
    }
}

/// Euclidean norm.
fn norm(x: impl Iterator<Item = C64>) -> f64 {
    x.map(|z| z.norm_sqr()).sum::<f64>().sqrt()
}

/// `x^H y`.
pub(super) fn dot(x: &[C64], y: &[C64]) -> C64 {
    x.iter().zip(y).map(|(a, b)| a.conj() * b).sum()
}

fn normalise(x: &mut [C64]) {
    let n = norm(x.iter().copied());
    for z in x.iter_mut() {
        *z /= n;
    }
}

/// `out = x / ||x||`; returns `||x||`.
fn normalise_into(x: &[C64], out: &mut [C64]) -> f64 {
    let n = norm(x.iter().copied());
    for (o, z) in out.iter_mut().zip(x) {
        *o = z / n;
    }
    n
}
