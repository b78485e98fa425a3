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
    /// [`Pencil::quotient_dots`] of `v` and `w`, where the iteration had them at hand
    /// ([`Pencil::rayleigh_iteration`]: `B v` is its last product, so one matrix
    /// product fewer).
    pub(super) quotient: Option<(C64, C64, C64)>,
}

#[cfg(test)]
const ZERO: C64 = C64::new(0.0, 0.0);

impl Pencil {
    /// `y = B x` (`transpose`: `B^T x`) for the real row-major `B` and complex `x`
    /// (the development measurements; the iteration works on split vectors).
    #[cfg(test)]
    pub(super) fn b_times(&self, x: &[C64], y: &mut [C64], transpose: bool) {
        real_times(&self.rows.j0, x, y, transpose);
    }

    /// `(w^H B v, w^H A v, w^H J2 v)` for `A = A0 - sigma J2` (`A0 = -I` clamped):
    /// the two-sided Rayleigh quotient and `d eta/d sigma`'s numerator, each entry
    /// of `A v` formed as `-v - sigma (J2 v)` (clamped) or `A0 v - sigma (J2 v)`.
    pub(super) fn quotient_dots(&self, sigma: f64, v: &[C64], w: &[C64]) -> (C64, C64, C64) {
        quotient_dots_split(self, sigma, v, w, None)
    }

    /// The row-major `K = A(sigma) - g B` (the development measurements).
    #[cfg(test)]
    pub(super) fn shifted(&self, sigma: f64, g: C64) -> Vec<C64> {
        let (re, im) = self.shifted_parts(sigma, g);
        re.into_iter().zip(im).map(|(r, i)| C64::new(r, i)).collect()
    }

    /// `K = A(sigma) - g B` as its real and imaginary parts (row-major), entry by
    /// entry `(a0 - sigma j2 - g.re j0, 0 - g.im j0)` (the development measurements).
    #[cfg(test)]
    fn shifted_parts(&self, sigma: f64, g: C64) -> (Vec<f64>, Vec<f64>) {
        shifted_parts_split(&self.rows, self.n + 1, sigma, g)
    }

    /// The LU of `K = A(sigma) - g B`, in `recycled`'s storage if it has the room.
    fn factor_shifted(&self, sigma: f64, g: C64, recycled: Option<Lu>) -> Lu {
        let m = self.n + 1;
        Lu::factor_with(m, recycled, |re, im| shifted_into(&self.rows, m, sigma, g, re, im))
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
        inverse_iteration_split(self, sigma, shift, sweeps, sides, needed)
    }
}

dispatch! {
    /// [`Pencil::inverse_iteration`] on vectors kept as real and imaginary parts.
    fn inverse_iteration_split(p: &Pencil, sigma: f64, shift: C64, sweeps: usize, sides: Sides, needed: usize) -> Result<std::result::Result<Triple, f64>> => inverse_iteration_body
}

/// [`Pencil::inverse_iteration`]: every operation as `num_complex` performs it on
/// `Complex64` vectors, in the same order (so the same bits), on split vectors.
#[inline(always)]
fn inverse_iteration_body(
    p: &Pencil,
    sigma: f64,
    shift: C64,
    sweeps: usize,
    sides: Sides,
    needed: usize,
) -> Result<std::result::Result<Triple, f64>> {
    let m = p.n + 1;
    let both = sides == Sides::Both;
    let lu = p.factor_shifted(sigma, shift, None);
    let a_norm = ((m as f64).sqrt() + sigma * p.j2_norm).max(1.0);
    let j0 = &p.rows.j0[..];
    let mut buf = vec![0.0; 12 * m];
    let [vr, vi, wr, wi, bvr0, bvi0, btwr0, btwi0, bvr1, bvi1, btwr1, btwi1] = parts(&mut buf, m);
    let (mut bvr, mut bvi, mut btwr, mut btwi) = (bvr0, bvi0, btwr0, btwi0);
    let (mut bvr_next, mut bvi_next, mut btwr_next, mut btwi_next) = (bvr1, bvi1, btwr1, btwi1);
    let mut sbuf = vec![0.0; 4 * m];
    let [xr, xi, yr, yi] = parts(&mut sbuf, m);
    // Deterministic complex start vectors with components along every mode.
    let [v0r, v0i, bv0r, bv0i, btv0r, btv0i] = start_views(&p.rows.start, m);
    vr.copy_from_slice(v0r);
    vi.copy_from_slice(v0i);
    bvr.copy_from_slice(bv0r);
    bvi.copy_from_slice(bv0i);
    if both {
        wr.copy_from_slice(v0r);
        wi.copy_from_slice(v0i);
        btwr.copy_from_slice(btv0r);
        btwi.copy_from_slice(btv0i);
    }
    let mut converged_sweeps = 0;
    let mut residual = f64::INFINITY;
    for sweep in 1..=sweeps {
        xr.copy_from_slice(bvr);
        xi.copy_from_slice(bvi);
        if both {
            yr.copy_from_slice(btwr);
            yi.copy_from_slice(btwi);
            lu.solve_both_split(xr, xi, yr, yi);
        } else {
            lu.solve_split(xr, xi);
        }
        let finite = if both {
            all_finite(xr, xi) && all_finite(yr, yi)
        } else {
            all_finite(xr, xi)
        };
        if !finite {
            return Err(Error::LinearAlgebra(format!(
                "cheb: A - g B singular at g = {shift}, sigma = {sigma}"
            )));
        }
        let eta = shift + dot_split(vr, vi, xr, xi).inv();
        let d = eta - shift;
        let nx = norm_split(xr, xi);
        scale_into(xr, xi, nx, vr, vi);
        real_times_split(j0, vr, vi, bvr_next, bvi_next, false);
        let right = residual_norm(bvr, bvi, nx, bvr_next, bvi_next, d);
        let mut left = 0.0;
        if both {
            let ny = norm_split(yr, yi);
            scale_into(yr, yi, ny, wr, wi);
            real_times_split(j0, wr, wi, btwr_next, btwi_next, true);
            left = residual_norm(btwr, btwi, ny, btwr_next, btwi_next, d.conj());
            std::mem::swap(&mut btwr, &mut btwr_next);
            std::mem::swap(&mut btwi, &mut btwi_next);
        }
        std::mem::swap(&mut bvr, &mut bvr_next);
        std::mem::swap(&mut bvi, &mut bvi_next);
        residual = right.max(left) / (a_norm + eta.norm() * p.j0_norm);
        if residual <= super::BACKWARD_TOL {
            converged_sweeps += 1;
            if converged_sweeps == needed {
                return Ok(Ok(Triple {
                    v: joined(vr, vi),
                    w: if both { joined(wr, wi) } else { Vec::new() },
                    eta,
                    sweeps: sweep,
                    factorisations: 1,
                    quotient: None,
                }));
            }
        } else {
            converged_sweeps = 0;
        }
    }
    Ok(Err(residual))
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
    /// ... and only once a sweep at the current shift has lowered the backward error
    /// below the previous sweep's at that shift (so never on a shift's first sweep)
    /// and the two-sided correction `eta - g` agrees with the right vector's own,
    /// `1 / (v^H x)`, to 10%: a residual under `switch_below` may still be a mixture,
    /// whose quotient is poor for a non-normal pencil and can carry the iteration to
    /// another eigenvalue; a decrease and agreeing estimates show it converging to one.
    pub(super) after_decrease: bool,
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
        rayleigh_split(self, sigma, guess, sweeps, policy)
    }
}

dispatch! {
    /// [`Pencil::rayleigh_iteration`] on vectors kept as real and imaginary parts.
    fn rayleigh_split(p: &Pencil, sigma: f64, guess: C64, sweeps: usize, policy: ShiftPolicy) -> Result<std::result::Result<Triple, f64>> => rayleigh_body
}

/// [`Pencil::rayleigh_iteration`]: every operation as `num_complex` performs it on
/// `Complex64` vectors, in the same order (so the same bits), on split vectors.
#[inline(always)]
fn rayleigh_body(
    p: &Pencil,
    sigma: f64,
    guess: C64,
    sweeps: usize,
    policy: ShiftPolicy,
) -> Result<std::result::Result<Triple, f64>> {
    let m = p.n + 1;
    let a_norm = ((m as f64).sqrt() + sigma * p.j2_norm).max(1.0);
    let j0 = &p.rows.j0[..];
    let mut shift = guess;
    let mut lu = p.factor_shifted(sigma, shift, None);
    let mut buf = Scratch::zeroed(16 * m);
    let [vr, vi, wr, wi, bvr, bvi, btwr, btwi, xr, xi, yr, yi, bxr, bxi, btyr, btyi] = parts(&mut buf.0, m);
    let [v0r, v0i, bv0r, bv0i, btv0r, btv0i] = start_views(&p.rows.start, m);
    vr.copy_from_slice(v0r);
    vi.copy_from_slice(v0i);
    wr.copy_from_slice(v0r);
    wi.copy_from_slice(v0i);
    bvr.copy_from_slice(bv0r);
    bvi.copy_from_slice(bv0i);
    btwr.copy_from_slice(btv0r);
    btwi.copy_from_slice(btv0i);
    let mut residual = f64::INFINITY;
    // The backward error of the last sweep at the current shift (none yet).
    let mut previous = f64::INFINITY;
    let mut factorisations = 1;
    for sweep in 1..=sweeps {
        xr.copy_from_slice(bvr);
        xi.copy_from_slice(bvi);
        yr.copy_from_slice(btwr);
        yi.copy_from_slice(btwi);
        lu.solve_both_split(xr, xi, yr, yi);
        if !(all_finite(xr, xi) && all_finite(yr, yi)) {
            return Err(Error::LinearAlgebra(format!(
                "cheb: A - g B singular at g = {shift}, sigma = {sigma}"
            )));
        }
        real_times_both_split(j0, [xr, xi, yr, yi], [bxr, bxi, btyr, btyi]);
        let (ybx, ybv) = two_dots(yr, yi, bxr, bxi, bvr, bvi);
        // The right vector's own estimate: x ~ v / (eta - g) for an eigenvector v.
        let one_sided = dot_split(vr, vi, xr, xi).inv();
        let mut d = ybv / ybx;
        if !(d.re.is_finite() && d.im.is_finite()) {
            // y ⟂ B x (a defective pair, or a start with no left component).
            d = one_sided;
        }
        let eta = shift + d;
        let [nx, ny, right, left] = sweep_norms([xr, xi, yr, yi], [bvr, bvi, bxr, bxi], [btwr, btwi, btyr, btyi], d);
        let (right, left) = (right / nx, left / ny);
        scale_into(xr, xi, nx, vr, vi);
        scale_into(bxr, bxi, nx, bvr, bvi);
        scale_into(yr, yi, ny, wr, wi);
        scale_into(btyr, btyi, ny, btwr, btwi);
        residual = right.max(left) / (a_norm + eta.norm() * p.j0_norm);
        if residual <= super::BACKWARD_TOL {
            // `B v` is the last product, scaled with `v`.
            let wbv = dot_split(wr, wi, bvr, bvi);
            let (v, w) = (joined(vr, vi), joined(wr, wi));
            drop(buf); // so that the quotient's scratch is the thread's spare
            let quotient = Some(quotient_dots_split(p, sigma, &v, &w, Some(wbv)));
            return Ok(Ok(Triple {
                v,
                w,
                eta,
                sweeps: sweep,
                factorisations,
                quotient,
            }));
        }
        // Converging to one eigenvector: a lower backward error than the last sweep's
        // at this shift, and the two-sided correction within 10% of the right vector's
        // own (they differ to first order in the vectors' error; a mixture's differ
        // wildly).
        let converging = !policy.after_decrease
            || (previous.is_finite() && residual < previous && (d - one_sided).norm() <= 0.1 * d.norm());
        previous = residual;
        if residual <= policy.switch_below && residual > policy.refactor_above && eta != shift && converging {
            shift = eta;
            lu = p.factor_shifted(sigma, shift, Some(lu));
            factorisations += 1;
            previous = f64::INFINITY;
        }
    }
    Ok(Err(residual))
}

#[cfg(test)]
dispatch! {
    /// `y = M x` (`transpose`: `M^T x`), `M` real row-major and square.
    fn real_times(mat: &[f64], x: &[C64], y: &mut [C64], transpose: bool) => real_times_body
}

#[cfg(test)]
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

#[cfg(test)]
dispatch! {
    /// [`Pencil::shifted_parts`] of the rows `r` of order `m`.
    fn shifted_parts_split(r: &super::RowMajor, m: usize, sigma: f64, g: C64) -> (Vec<f64>, Vec<f64>) => shifted_parts_body
}

#[cfg(test)]
#[inline(always)]
fn shifted_parts_body(r: &super::RowMajor, m: usize, sigma: f64, g: C64) -> (Vec<f64>, Vec<f64>) {
    let (mut re, mut im) = (vec![0.0; m * m], vec![0.0; m * m]);
    shifted_into_body(r, m, sigma, g, &mut re, &mut im, m);
    (re, im)
}

dispatch! {
    /// `K = A(sigma) - g B` of the rows `r` of order `m` into `re`, `im` (row-major).
    fn shifted_into(r: &super::RowMajor, m: usize, sigma: f64, g: C64, re: &mut [f64], im: &mut [f64]) => shifted_into_rows
}

#[inline(always)]
fn shifted_into_rows(r: &super::RowMajor, m: usize, sigma: f64, g: C64, re: &mut [f64], im: &mut [f64]) {
    shifted_into_body(r, m, sigma, g, re, im, m);
}

/// `K`'s entries `(a0 - sigma j2 - g.re j0, 0 - g.im j0)` (clamped: `a0 = -I`), rows
/// `s` apart in `re`, `im`, the `s - m` padding entries of each row zero.
#[inline(always)]
fn shifted_into_body(r: &super::RowMajor, m: usize, sigma: f64, g: C64, re: &mut [f64], im: &mut [f64], s: usize) {
    for i in 0..m {
        let (out_re, out_im) = (&mut re[i * s..(i + 1) * s], &mut im[i * s..(i + 1) * s]);
        let (j2, j0) = (&r.j2[i * m..(i + 1) * m], &r.j0[i * m..(i + 1) * m]);
        match &r.a0 {
            Some(a0) => {
                let a0 = &a0[i * m..(i + 1) * m];
                for ((((x, y), a), j2), j0) in out_re.iter_mut().zip(out_im.iter_mut()).zip(a0).zip(j2).zip(j0) {
                    (*x, *y) = ((a - sigma * j2) - g.re * j0, 0.0 - g.im * j0);
                }
            }
            None => {
                for (((x, y), j2), j0) in out_re.iter_mut().zip(out_im.iter_mut()).zip(j2).zip(j0) {
                    (*x, *y) = ((0.0 - sigma * j2) - g.re * j0, 0.0 - g.im * j0);
                }
                out_re[i] = (-1.0 - sigma * j2[i]) - g.re * j0[i];
            }
        }
        out_re[m..].fill(0.0);
        out_im[m..].fill(0.0);
    }
}

thread_local! {
    /// The work vectors of the last [`Scratch`] dropped on this thread.
    static SCRATCH: std::cell::Cell<Vec<f64>> = const { std::cell::Cell::new(Vec::new()) };
}

/// Zeroed work vectors taken from the thread's spare and given back on drop, so that
/// `eigenvalue_near`'s iteration and quotient allocate none in steady state (a second
/// one alive at the same time allocates its own).
struct Scratch(Vec<f64>);

impl Scratch {
    fn zeroed(len: usize) -> Scratch {
        let mut v = SCRATCH.with(|spare| spare.take());
        v.clear();
        v.resize(len, 0.0);
        Scratch(v)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let v = std::mem::take(&mut self.0);
        SCRATCH.with(|spare| spare.set(v));
    }
}

/// `K` consecutive `m`-long slices of `buf` (which holds at least `K m`).
fn parts<const K: usize>(buf: &mut [f64], m: usize) -> [&mut [f64]; K] {
    let mut chunks = buf.chunks_exact_mut(m);
    std::array::from_fn(|_| chunks.next().expect("the buffer holds K parts"))
}

/// The split vector as `Complex64`s.
fn joined(re: &[f64], im: &[f64]) -> Vec<C64> {
    re.iter().zip(im).map(|(&r, &i)| C64::new(r, i)).collect()
}

/// The iterations' start `v0` ([`start_vector`]) with `B v0` and `B^T v0`, for
/// `B = j0` (row-major, order `m`): `[re v0 | im v0 | B v0 | B^T v0]`, parts apart,
/// computed as the iterations computed them per call before (so the same bits).
pub(super) fn start_parts(j0: &[f64], m: usize) -> Vec<f64> {
    let mut buf = vec![0.0; 6 * m];
    let [vr, vi, bvr, bvi, btvr, btvi] = parts(&mut buf, m);
    start_vector(vr, vi);
    real_times_split(j0, vr, vi, bvr, bvi, false);
    real_times_split(j0, vr, vi, btvr, btvi, true);
    buf
}

/// The six parts of [`start_parts`]' buffer.
fn start_views(buf: &[f64], m: usize) -> [&[f64]; 6] {
    let mut chunks = buf.chunks_exact(m);
    std::array::from_fn(|_| chunks.next().expect("the start holds six parts"))
}

/// The deterministic start `v_j = 1 + (0.3 + j/m) i`, unit 2-norm (components along
/// every mode).
#[inline(always)]
fn start_vector(vr: &mut [f64], vi: &mut [f64]) {
    let m = vr.len();
    for (j, (r, i)) in vr.iter_mut().zip(vi.iter_mut()).enumerate() {
        (*r, *i) = (1.0, 0.3 + j as f64 / m as f64);
    }
    let n = norm_split(vr, vi);
    for (r, i) in vr.iter_mut().zip(vi.iter_mut()) {
        *r /= n;
        *i /= n;
    }
}

/// Whether every part is finite (`0 x` is `NaN` exactly for a non-finite `x`; four
/// lanes so that the test vectorises).
#[inline(always)]
fn all_finite(re: &[f64], im: &[f64]) -> bool {
    let mut lanes = [0.0; 4];
    for (r4, i4) in re.chunks(4).zip(im.chunks(4)) {
        for (k, (r, i)) in r4.iter().zip(i4).enumerate() {
            lanes[k] += r * 0.0 + i * 0.0;
        }
    }
    lanes.iter().all(|l| *l == 0.0)
}

dispatch! {
    /// [`Pencil::quotient_dots`] on split vectors.
    fn quotient_dots_split(p: &Pencil, sigma: f64, v: &[C64], w: &[C64], wbv: Option<C64>) -> (C64, C64, C64) => quotient_dots_body
}

/// [`Pencil::quotient_dots`], with `num_complex`'s operations part by part; `wbv`,
/// when given, is `w^H B v` (and `B v` is not formed).
#[inline(always)]
fn quotient_dots_body(p: &Pencil, sigma: f64, v: &[C64], w: &[C64], wbv: Option<C64>) -> (C64, C64, C64) {
    let m = v.len();
    let mut buf = Scratch::zeroed(10 * m);
    let [vr, vi, wr, wi, bvr, bvi, jr, ji, ar, ai] = parts(&mut buf.0, m);
    for (j, z) in v.iter().enumerate() {
        (vr[j], vi[j]) = (z.re, z.im);
    }
    for (j, z) in w.iter().enumerate() {
        (wr[j], wi[j]) = (z.re, z.im);
    }
    if wbv.is_none() {
        real_times_split(&p.rows.j0, vr, vi, bvr, bvi, false);
    }
    real_times_split(&p.rows.j2, vr, vi, jr, ji, false);
    match &p.rows.a0 {
        None => {
            for j in 0..m {
                ar[j] = -vr[j] - sigma * jr[j];
                ai[j] = -vi[j] - sigma * ji[j];
            }
        }
        Some(a0) => {
            real_times_split(a0, vr, vi, ar, ai, false);
            for j in 0..m {
                ar[j] -= sigma * jr[j];
                ai[j] -= sigma * ji[j];
            }
        }
    }
    (
        wbv.unwrap_or_else(|| dot_split(wr, wi, bvr, bvi)),
        dot_split(wr, wi, ar, ai),
        dot_split(wr, wi, jr, ji),
    )
}

/// `y = M x` (`transpose`: `M^T x`) on split vectors: [`real_times`]' operations
/// (`Complex64 * f64` is `(re a, im a)`), part by part.
#[inline(always)]
fn real_times_split(mat: &[f64], xr: &[f64], xi: &[f64], yr: &mut [f64], yi: &mut [f64], transpose: bool) {
    let m = xr.len();
    if transpose {
        yr.fill(0.0);
        yi.fill(0.0);
        for ((row, &zr), &zi) in mat.chunks_exact(m).zip(xr).zip(xi) {
            for ((yr, yi), &a) in yr.iter_mut().zip(yi.iter_mut()).zip(row) {
                *yr += zr * a;
                *yi += zi * a;
            }
        }
    } else {
        for (row, (yr, yi)) in mat.chunks_exact(m).zip(yr.iter_mut().zip(yi.iter_mut())) {
            (*yr, *yi) = row_times_split(row, xr, xi);
        }
    }
}

/// `row . (xr + i xi)` for a real row, with four partial sums (see `lu::dot_parts`).
#[inline(always)]
fn row_times_split(row: &[f64], xr: &[f64], xi: &[f64]) -> (f64, f64) {
    let (mut ar, mut ai) = ([0.0; 4], [0.0; 4]);
    let (r4, xr4, xi4) = (row.chunks_exact(4), xr.chunks_exact(4), xi.chunks_exact(4));
    let (rr, rxr, rxi) = (r4.remainder(), xr4.remainder(), xi4.remainder());
    for ((a, zr), zi) in r4.zip(xr4).zip(xi4) {
        for k in 0..4 {
            ar[k] += zr[k] * a[k];
            ai[k] += zi[k] * a[k];
        }
    }
    for ((&a, zr), zi) in rr.iter().zip(rxr).zip(rxi) {
        ar[0] += zr * a;
        ai[0] += zi * a;
    }
    ((ar[0] + ar[1]) + (ar[2] + ar[3]), (ai[0] + ai[1]) + (ai[2] + ai[3]))
}

/// `B x` and `B^T y` in one pass over the rows of `B` (`mat`, row-major and square):
/// [`real_times_split`]'s operations for each, in the same order (so the same bits).
#[inline(always)]
fn real_times_both_split(mat: &[f64], xy: [&[f64]; 4], out: [&mut [f64]; 4]) {
    let [xr, xi, yr, yi] = xy;
    let [bxr, bxi, btyr, btyi] = out;
    let m = xr.len();
    btyr.fill(0.0);
    btyi.fill(0.0);
    for (row, ((bxr, bxi), (&zr, &zi))) in mat
        .chunks_exact(m)
        .zip(bxr.iter_mut().zip(bxi.iter_mut()).zip(yr.iter().zip(yi)))
    {
        (*bxr, *bxi) = row_times_split(row, xr, xi);
        for ((tr, ti), &a) in btyr.iter_mut().zip(btyi.iter_mut()).zip(row) {
            *tr += zr * a;
            *ti += zi * a;
        }
    }
}

/// `x^H y` as [`dot`] forms it (`conj(x_j) y_j` summed in order from zero).
#[inline(always)]
fn dot_split(xr: &[f64], xi: &[f64], yr: &[f64], yi: &[f64]) -> C64 {
    let (mut re, mut im) = (0.0, 0.0);
    for ((ar, ai), (br, bi)) in xr.iter().zip(xi).zip(yr.iter().zip(yi)) {
        let ci = -ai;
        re += ar * br - ci * bi;
        im += ar * bi + ci * br;
    }
    C64::new(re, im)
}

/// `(y^H a, y^H b)`: two [`dot_split`]s in one pass (two independent chains).
#[inline(always)]
fn two_dots(yr: &[f64], yi: &[f64], ar: &[f64], ai: &[f64], br: &[f64], bi: &[f64]) -> (C64, C64) {
    let (mut a_re, mut a_im, mut b_re, mut b_im) = (0.0, 0.0, 0.0, 0.0);
    for j in 0..yr.len() {
        let (cr, ci) = (yr[j], -yi[j]);
        a_re += cr * ar[j] - ci * ai[j];
        a_im += cr * ai[j] + ci * ar[j];
        b_re += cr * br[j] - ci * bi[j];
        b_im += cr * bi[j] + ci * br[j];
    }
    (C64::new(a_re, a_im), C64::new(b_re, b_im))
}

/// Euclidean norm as [`norm`] forms it (`re^2 + im^2` summed in order).
#[inline(always)]
fn norm_split(re: &[f64], im: &[f64]) -> f64 {
    let mut sum = 0.0;
    for (r, i) in re.iter().zip(im) {
        sum += r * r + i * i;
    }
    sum.sqrt()
}

/// `||old / divisor - c new||` with `Complex64`'s operations (`c new` as
/// `num_complex` multiplies; `old / 1.0` is `old` exactly).
#[inline(always)]
fn residual_norm(old_r: &[f64], old_i: &[f64], divisor: f64, new_r: &[f64], new_i: &[f64], c: C64) -> f64 {
    let mut sum = 0.0;
    for j in 0..old_r.len() {
        let (pr, pi) = (c.re * new_r[j] - c.im * new_i[j], c.re * new_i[j] + c.im * new_r[j]);
        let (r, i) = (old_r[j] / divisor - pr, old_i[j] / divisor - pi);
        sum += r * r + i * i;
    }
    sum.sqrt()
}

/// `[||x||, ||y||, ||bv - d bx||, ||btw - conj(d) bty||]` as [`norm_split`] and
/// [`residual_norm`] form them, the four sums in one pass (four independent chains).
#[inline(always)]
fn sweep_norms(xy: [&[f64]; 4], right: [&[f64]; 4], left: [&[f64]; 4], d: C64) -> [f64; 4] {
    let [xr, xi, yr, yi] = xy;
    let [bvr, bvi, bxr, bxi] = right;
    let [btwr, btwi, btyr, btyi] = left;
    let c = d.conj();
    let mut sums = [0.0; 4];
    for j in 0..xr.len() {
        sums[0] += xr[j] * xr[j] + xi[j] * xi[j];
        sums[1] += yr[j] * yr[j] + yi[j] * yi[j];
        let (pr, pi) = (d.re * bxr[j] - d.im * bxi[j], d.re * bxi[j] + d.im * bxr[j]);
        let (r, i) = (bvr[j] - pr, bvi[j] - pi);
        sums[2] += r * r + i * i;
        let (pr, pi) = (c.re * btyr[j] - c.im * btyi[j], c.re * btyi[j] + c.im * btyr[j]);
        let (r, i) = (btwr[j] - pr, btwi[j] - pi);
        sums[3] += r * r + i * i;
    }
    sums.map(f64::sqrt)
}

/// `out = x / s` part by part, as `x (1 / s)` (one division; the rounding of `1 / s`
/// scales the vector by `1 + O(eps)`, which neither the unit norm's use nor the
/// residuals' can see).
#[inline(always)]
fn scale_into(xr: &[f64], xi: &[f64], s: f64, out_r: &mut [f64], out_i: &mut [f64]) {
    let inv = 1.0 / s;
    for ((o, x), (p, y)) in out_r.iter_mut().zip(xr).zip(out_i.iter_mut().zip(xi)) {
        *o = x * inv;
        *p = y * inv;
    }
}
