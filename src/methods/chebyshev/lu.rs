//! Dense LU with partial pivoting, `P K = L U`, of the small complex matrices
//! `K = A(sigma) - g B` that inverse iteration factors once per shift.
//!
//! Written out rather than taken from faer because the matrices are tiny (17 x 17
//! at N = 16): measured (`chebyshev::tests::time_parts`, fastest of 2001, release
//! build, load ~7 on 2 cores) the factorisation of a 17 x 17 complex matrix with one
//! solve and one adjoint solve costs 2.8e-6 s here against 3.6e-6 s through
//! `faer::Mat::partial_piv_lu` (25 x 25: 6.8e-6 against 6.6e-6; 33 x 33: 1.4e-5
//! against 1.2e-5). Same algorithm (row interchanges to the largest modulus in the
//! column, Doolittle elimination), so the same backward error
//! `|dK| <= p(m) eps |L| |U|`; tested against faer's factorisation in the module's
//! tests. Above [`SMALL`] rows faer's blocked LU is used. The small kernels run the
//! AVX2 copy of themselves where the CPU has it (`super::wide`, the same bits).
//!
//! Sixth round: the factorisation keeps `1 / u_ii` in place of `U`'s diagonal (it
//! computes the reciprocal for its multipliers anyway), so the triangular solves
//! multiply where they divided: a complex division per row was the largest single
//! cost of their dependency chains. The factors are unchanged; the solves round
//! through the reciprocal, so their results move in the last bits (the accuracy study
//! is in the commit that made the change). The storage of the last small
//! factorisation dropped is kept for the next (a thread-local spare), so that the
//! steady state allocates nothing here.
//!
//! Tried in the seventh round and dropped (criterion's `cheb/eigenvalue_near_n16`,
//! 7.9 us on the AMD EPYC of 2026-12-24, the factorisation 35% of it and the fused
//! solves 30%): the order made a compile-time constant for m = 17 and 25 (every
//! stride and trip count known to the compiler) changed nothing (+0.3%, within the
//! noise); fused multiply-adds in the elimination's update, the solves' dot products
//! and the adjoint's axpys were 3.5% slower. The kernels are bound by their short rows'
//! loop overheads and the solves' dependency chains, not by the arithmetic.
//!
//! Tried in the eighth round and dropped (a stand-alone copy of the factorisation,
//! fastest of 5 x 200000, same bits checked): rows padded to a stride of 20 with every
//! row update over whole aligned 4-wide chunks (the pivot row copied with zeros left
//! of the column, so the extra lanes subtract zero) ran 1.4x slower until the
//! multiplier's store was moved after the update (a scalar store read back by the
//! next vector load stalls store forwarding), and then equal (1.65 against 1.62 us);
//! the pivot search on `step_by` column iterators was 1.1x slower; order 16 instead of
//! 17 cost the same within the noise.
//!
//! Tried in the ninth round and dropped (the same stand-alone copy, random 17 x 17 and
//! 25 x 25 matrices, fastest of 10 x 200000, alternated, same bits checked on 2000
//! matrices): the next column's pivot found during the current column's row updates
//! (a look-ahead, so that the search's compare chain overlaps the updates, with the
//! sizes compared as the bits of non-negative floats) ran 1.06-1.14x *slower*; the
//! elimination fully unrolled for m = 17 (order and column compile-time constants in
//! every loop, one instance per column) 0.84-0.91 of the time, and 1.0-1.03 once the
//! zero-multiplier test was dropped: at most ~0.25 us of the ~1.65 us, two
//! factorisations a call, ~7% of `eigenvalue_near` (still ~6.5 us, not 5), for 17
//! specialised copies of the kernel serving one order.
//! The factorisation runs at ~8-9 GFlop/s (13k flops in 1.4-1.7 us at 3.1 GHz, measured
//! by a dependent `imul` chain), about a sixth of the core's AVX2 peak: the short rows'
//! loop overheads and the chain from one column to the next (its pivot, reciprocal and
//! multipliers wait for the previous column's updates) bound it, not the arithmetic.
//! faer's LU is slower at this order (above).

use super::wide::dispatch;
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::Mat;
use num_complex::Complex64 as C64;

/// Order up to which the hand-written factorisation is used (N <= 24, the default):
/// measured break-even with faer at m ~ 25 (see above).
pub(super) const SMALL: usize = 25;

/// `P K = L U` of a square complex matrix, or faer's for a large one.
pub(super) enum Lu {
    /// Row-major `L` (unit lower, below the diagonal) and `U` in one array, real and
    /// imaginary parts apart (so the elimination's updates and the solves' dot
    /// products run on plain `f64` slices, which the compiler vectorises; measured at
    /// load ~10, `chebyshev::tests::measure_rayleigh`: the 25 x 25 factorisation 7.0e-6 s
    /// against 1.2e-5 s on `Complex64` pairs, and `time_parts`' factorisation with
    /// both solves 0.75 (m = 17) and 0.95 (m = 25) of faer's time, against 0.78 and
    /// 1.03 before); `perm[i]`
    /// is the row of `K` that became row `i`. The arithmetic is `num_complex`'s, term
    /// for term, so the factors are those of the same elimination on `Complex64`.
    /// The diagonal holds `1 / u_ii` (`(inf, 0)` for an exactly zero pivot, so that
    /// the solves return non-finite values as a division by zero did).
    Small {
        m: usize,
        re: Vec<f64>,
        im: Vec<f64>,
        perm: [usize; SMALL],
    },
    Large(PartialPivLu<C64>),
}

impl Lu {
    /// Factors the row-major `m x m` matrix `k` (consumed; the tests).
    #[cfg(test)]
    pub(super) fn new(m: usize, k: Vec<C64>) -> Lu {
        debug_assert_eq!(k.len(), m * m);
        Lu::from_parts(m, k.iter().map(|z| z.re).collect(), k.iter().map(|z| z.im).collect())
    }

    /// Factors the row-major `m x m` matrix `re + i im` (consumed).
    pub(super) fn from_parts(m: usize, mut re: Vec<f64>, mut im: Vec<f64>) -> Lu {
        debug_assert!(re.len() == m * m && im.len() == m * m);
        if m > SMALL {
            let mat = Mat::<C64>::from_fn(m, m, |i, j| C64::new(re[i * m + j], im[i * m + j]));
            return Lu::Large(mat.partial_piv_lu());
        }
        let mut perm: [usize; SMALL] = std::array::from_fn(|i| i);
        factor_small(m, &mut re, &mut im, &mut perm[..m]);
        Lu::Small { m, re, im, perm }
    }

    /// Factors the row-major `m x m` matrix that `fill(re, im)` writes (every entry)
    /// into `m^2`-long parts: `recycled`'s storage when it has it, else the
    /// thread's spare (see [`SPARE`]), else new.
    pub(super) fn factor_with(m: usize, recycled: Option<Lu>, fill: impl FnOnce(&mut [f64], &mut [f64])) -> Lu {
        let (mut re, mut im) = match recycled {
            Some(mut lu) => lu.take_storage(),
            None => SPARE.with(|spare| spare.take()),
        };
        if re.len() != m * m || im.len() != m * m {
            (re, im) = (vec![0.0; m * m], vec![0.0; m * m]);
        }
        fill(&mut re, &mut im);
        Lu::from_parts(m, re, im)
    }

    /// The small factorisation's parts (empty for a large one), leaving it empty.
    fn take_storage(&mut self) -> (Vec<f64>, Vec<f64>) {
        match self {
            Lu::Small { re, im, .. } => (std::mem::take(re), std::mem::take(im)),
            Lu::Large(_) => (Vec::new(), Vec::new()),
        }
    }

    /// `x <- K^{-1} x`.
    pub(super) fn solve(&self, x: &mut [C64]) {
        match self {
            Lu::Small { m, re, im, perm } => {
                solve_small(*m, re, im, &perm[..*m], x);
            }
            Lu::Large(lu) => {
                let mut b = Mat::<C64>::from_fn(x.len(), 1, |i, _| x[i]);
                lu.solve_in_place(&mut b);
                for (i, z) in x.iter_mut().enumerate() {
                    *z = b[(i, 0)];
                }
            }
        }
    }

    /// [`Lu::solve`] on `x = xr + i xi` kept as its parts.
    pub(super) fn solve_split(&self, xr: &mut [f64], xi: &mut [f64]) {
        match self {
            Lu::Small { m, re, im, perm } => solve_split_small(*m, re, im, &perm[..*m], xr, xi),
            Lu::Large(_) => {
                let mut x: Vec<C64> = xr.iter().zip(&*xi).map(|(&r, &i)| C64::new(r, i)).collect();
                self.solve(&mut x);
                split_into(&x, xr, xi);
            }
        }
    }

    /// [`Lu::solve_both`] on `x = xr + i xi` and `y = yr + i yi` kept as their parts.
    pub(super) fn solve_both_split(&self, xr: &mut [f64], xi: &mut [f64], yr: &mut [f64], yi: &mut [f64]) {
        match self {
            Lu::Small { m, re, im, perm } => solve_both_split_small(*m, re, im, &perm[..*m], xr, xi, yr, yi),
            Lu::Large(_) => {
                let mut x: Vec<C64> = xr.iter().zip(&*xi).map(|(&r, &i)| C64::new(r, i)).collect();
                let mut y: Vec<C64> = yr.iter().zip(&*yi).map(|(&r, &i)| C64::new(r, i)).collect();
                self.solve(&mut x);
                self.solve_adjoint(&mut y);
                split_into(&x, xr, xi);
                split_into(&y, yr, yi);
            }
        }
    }

    /// `x <- K^{-1} x` and `y <- K^{-H} y` together: the same arithmetic as
    /// [`Lu::solve`] and [`Lu::solve_adjoint`] in the same order (so the same bits),
    /// with the two forward and the two backward substitutions in one loop each, so
    /// that the two independent chains overlap (what each sweep of the two-sided
    /// iteration asks for). The tests' (the iteration calls [`Lu::solve_both_split`]).
    #[cfg(test)]
    pub(super) fn solve_both(&self, x: &mut [C64], y: &mut [C64]) {
        let Lu::Small { m, re, im, perm } = self else {
            self.solve(x);
            self.solve_adjoint(y);
            return;
        };
        solve_both_small(*m, re, im, &perm[..*m], x, y);
    }

    /// `x <- K^{-H} x` (`K^H = U^H L^H P`).
    pub(super) fn solve_adjoint(&self, x: &mut [C64]) {
        match self {
            Lu::Small { m, re, im, perm } => {
                solve_adjoint_small(*m, re, im, &perm[..*m], x);
            }
            Lu::Large(lu) => {
                let mut b = Mat::<C64>::from_fn(x.len(), 1, |i, _| x[i]);
                lu.solve_adjoint_in_place(&mut b);
                for (i, z) in x.iter_mut().enumerate() {
                    *z = b[(i, 0)];
                }
            }
        }
    }
}

thread_local! {
    /// The parts of the last small factorisation dropped on this thread, for the next
    /// one (so that `eigenvalue_near` allocates no LU storage in steady state).
    static SPARE: std::cell::Cell<(Vec<f64>, Vec<f64>)> = const { std::cell::Cell::new((Vec::new(), Vec::new())) };
}

impl Drop for Lu {
    fn drop(&mut self) {
        let parts = self.take_storage();
        if !parts.0.is_empty() {
            SPARE.with(|spare| spare.set(parts));
        }
    }
}

dispatch! {
    /// The small factorisation in place (see [`Lu::Small`]).
    fn factor_small(m: usize, re: &mut [f64], im: &mut [f64], perm: &mut [usize]) => factor_small_body
}

#[inline(always)]
fn factor_small_body(m: usize, re: &mut [f64], im: &mut [f64], perm: &mut [usize]) {
    for c in 0..m {
        // The last row of largest |re| + |im| (as `max_by` with `total_cmp` picks it).
        let (mut pivot, mut largest) = (c, re[c * m + c].abs() + im[c * m + c].abs());
        for r in c + 1..m {
            let size = re[r * m + c].abs() + im[r * m + c].abs();
            if size.total_cmp(&largest).is_ge() {
                (pivot, largest) = (r, size);
            }
        }
        if pivot != c {
            for j in 0..m {
                re.swap(c * m + j, pivot * m + j);
                im.swap(c * m + j, pivot * m + j);
            }
            perm.swap(c, pivot);
        }
        let d = C64::new(re[c * m + c], im[c * m + c]);
        if d == C64::new(0.0, 0.0) {
            // Singular: the solves return non-finite values.
            (re[c * m + c], im[c * m + c]) = (f64::INFINITY, 0.0);
            continue;
        }
        let inv = d.inv();
        (re[c * m + c], im[c * m + c]) = (inv.re, inv.im);
        let (top_re, rest_re) = re.split_at_mut((c + 1) * m);
        let (top_im, rest_im) = im.split_at_mut((c + 1) * m);
        let (u_re, u_im) = (&top_re[c * m + c + 1..(c + 1) * m], &top_im[c * m + c + 1..(c + 1) * m]);
        for (row_re, row_im) in rest_re.chunks_exact_mut(m).zip(rest_im.chunks_exact_mut(m)) {
            let f = C64::new(row_re[c], row_im[c]) * inv;
            (row_re[c], row_im[c]) = (f.re, f.im);
            if f != C64::new(0.0, 0.0) {
                // x -= f u, as num_complex computes f u.
                let (xr, xi) = (&mut row_re[c + 1..], &mut row_im[c + 1..]);
                for ((xr, xi), (ur, ui)) in xr.iter_mut().zip(xi.iter_mut()).zip(u_re.iter().zip(u_im)) {
                    *xr -= f.re * ur - f.im * ui;
                    *xi -= f.re * ui + f.im * ur;
                }
            }
        }
    }
}

dispatch! {
    /// [`Lu::solve`] of [`Lu::Small`].
    fn solve_small(m: usize, re: &[f64], im: &[f64], perm: &[usize], x: &mut [C64]) => solve_small_body
}

#[inline(always)]
fn solve_small_body(m: usize, re: &[f64], im: &[f64], perm: &[usize], x: &mut [C64]) {
    let (mut xr, mut xi) = ([0.0; SMALL], [0.0; SMALL]);
    split_into(x, &mut xr[..m], &mut xi[..m]);
    solve_split_small_body(m, re, im, perm, &mut xr[..m], &mut xi[..m]);
    for ((z, r), i) in x.iter_mut().zip(&xr).zip(&xi) {
        *z = C64::new(*r, *i);
    }
}

dispatch! {
    /// [`Lu::solve_split`] of [`Lu::Small`].
    fn solve_split_small(m: usize, re: &[f64], im: &[f64], perm: &[usize], xr: &mut [f64], xi: &mut [f64]) => solve_split_small_body
}

#[inline(always)]
fn solve_split_small_body(m: usize, re: &[f64], im: &[f64], perm: &[usize], xr: &mut [f64], xi: &mut [f64]) {
    let (mut sr, mut si) = ([0.0; SMALL], [0.0; SMALL]);
    for ((r, i), &p) in sr.iter_mut().zip(si.iter_mut()).zip(perm) {
        (*r, *i) = (xr[p], xi[p]);
    }
    for i in 0..m {
        let (dr, di) = dot_parts(&re[i * m..i * m + i], &im[i * m..i * m + i], &sr[..i], &si[..i]);
        sr[i] -= dr;
        si[i] -= di;
    }
    for i in (0..m).rev() {
        let row = i * m + i + 1..(i + 1) * m;
        let (dr, di) = dot_parts(&re[row.clone()], &im[row], &sr[i + 1..m], &si[i + 1..m]);
        let z = C64::new(sr[i] - dr, si[i] - di) * C64::new(re[i * m + i], im[i * m + i]);
        (sr[i], si[i]) = (z.re, z.im);
    }
    xr.copy_from_slice(&sr[..m]);
    xi.copy_from_slice(&si[..m]);
}

/// The parts of `x` into `re`, `im`.
fn split_into(x: &[C64], re: &mut [f64], im: &mut [f64]) {
    for ((z, r), i) in x.iter().zip(re.iter_mut()).zip(im.iter_mut()) {
        (*r, *i) = (z.re, z.im);
    }
}

dispatch! {
    /// [`Lu::solve_adjoint`] of [`Lu::Small`].
    fn solve_adjoint_small(m: usize, re: &[f64], im: &[f64], perm: &[usize], x: &mut [C64]) => solve_adjoint_small_body
}

#[inline(always)]
fn solve_adjoint_small_body(m: usize, re: &[f64], im: &[f64], perm: &[usize], x: &mut [C64]) {
    let (mut yr, mut yi) = ([0.0; SMALL], [0.0; SMALL]);
    for ((r, i), z) in yr.iter_mut().zip(yi.iter_mut()).zip(&x[..m]) {
        (*r, *i) = (z.re, z.im);
    }
    // U^H z = x: forward, column i of U is row i of U^H.
    for i in 0..m {
        let z = C64::new(yr[i], yi[i]) * C64::new(re[i * m + i], im[i * m + i]).conj();
        (yr[i], yi[i]) = (z.re, z.im);
        let row = i * m + i + 1..(i + 1) * m;
        conj_axpy(&re[row.clone()], &im[row], z, &mut yr[i + 1..m], &mut yi[i + 1..m]);
    }
    // L^H t = z: backward.
    for i in (0..m).rev() {
        let t = C64::new(yr[i], yi[i]);
        conj_axpy(
            &re[i * m..i * m + i],
            &im[i * m..i * m + i],
            t,
            &mut yr[..i],
            &mut yi[..i],
        );
    }
    for (i, &p) in perm.iter().enumerate() {
        x[p] = C64::new(yr[i], yi[i]);
    }
}

#[cfg(test)]
dispatch! {
    /// [`Lu::solve_both`] of [`Lu::Small`].
    fn solve_both_small(m: usize, re: &[f64], im: &[f64], perm: &[usize], x: &mut [C64], y: &mut [C64]) => solve_both_small_body
}

#[cfg(test)]
#[inline(always)]
fn solve_both_small_body(m: usize, re: &[f64], im: &[f64], perm: &[usize], x: &mut [C64], y: &mut [C64]) {
    let (mut xr, mut xi) = ([0.0; SMALL], [0.0; SMALL]);
    let (mut yr, mut yi) = ([0.0; SMALL], [0.0; SMALL]);
    split_into(x, &mut xr[..m], &mut xi[..m]);
    split_into(y, &mut yr[..m], &mut yi[..m]);
    solve_both_split_small_body(m, re, im, perm, &mut xr[..m], &mut xi[..m], &mut yr[..m], &mut yi[..m]);
    for ((z, r), i) in x.iter_mut().zip(&xr).zip(&xi) {
        *z = C64::new(*r, *i);
    }
    for ((z, r), i) in y.iter_mut().zip(&yr).zip(&yi) {
        *z = C64::new(*r, *i);
    }
}

dispatch! {
    /// [`Lu::solve_both_split`] of [`Lu::Small`].
    #[allow(clippy::too_many_arguments)]
    fn solve_both_split_small(m: usize, re: &[f64], im: &[f64], perm: &[usize], xr: &mut [f64], xi: &mut [f64], yr: &mut [f64], yi: &mut [f64]) => solve_both_split_small_body
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn solve_both_split_small_body(
    m: usize,
    re: &[f64],
    im: &[f64],
    perm: &[usize],
    xr: &mut [f64],
    xi: &mut [f64],
    y_re: &mut [f64],
    y_im: &mut [f64],
) {
    let (mut sr, mut si) = ([0.0; SMALL], [0.0; SMALL]);
    let (mut yr, mut yi) = ([0.0; SMALL], [0.0; SMALL]);
    for ((r, i), &p) in sr.iter_mut().zip(si.iter_mut()).zip(perm) {
        (*r, *i) = (xr[p], xi[p]);
    }
    yr[..m].copy_from_slice(&y_re[..m]);
    yi[..m].copy_from_slice(&y_im[..m]);
    // L s = P x and U^H z = y, forward.
    for i in 0..m {
        let lower = i * m..i * m + i;
        let (dr, di) = dot_parts(&re[lower.clone()], &im[lower], &sr[..i], &si[..i]);
        sr[i] -= dr;
        si[i] -= di;
        let z = C64::new(yr[i], yi[i]) * C64::new(re[i * m + i], im[i * m + i]).conj();
        (yr[i], yi[i]) = (z.re, z.im);
        let upper = i * m + i + 1..(i + 1) * m;
        conj_axpy(&re[upper.clone()], &im[upper], z, &mut yr[i + 1..m], &mut yi[i + 1..m]);
    }
    // U x = s and L^H t = z, backward.
    for i in (0..m).rev() {
        let upper = i * m + i + 1..(i + 1) * m;
        let (dr, di) = dot_parts(&re[upper.clone()], &im[upper], &sr[i + 1..m], &si[i + 1..m]);
        let z = C64::new(sr[i] - dr, si[i] - di) * C64::new(re[i * m + i], im[i * m + i]);
        (sr[i], si[i]) = (z.re, z.im);
        let t = C64::new(yr[i], yi[i]);
        let lower = i * m..i * m + i;
        conj_axpy(&re[lower.clone()], &im[lower], t, &mut yr[..i], &mut yi[..i]);
    }
    xr.copy_from_slice(&sr[..m]);
    xi.copy_from_slice(&si[..m]);
    for (i, &p) in perm.iter().enumerate() {
        (y_re[p], y_im[p]) = (yr[i], yi[i]);
    }
}

dispatch! {
    /// `X <- K^{-1} X` for the real row-major `m x m` matrix `k` (overwritten by its
    /// factors) and the real row-major `m x c` block `x`, by Gaussian elimination with
    /// partial pivoting (the largest `|k_ic|` in each column), the right-hand sides
    /// eliminated with `k` and then back-substituted row by row: every update is an axpy
    /// along a row, which the compiler vectorises. What `Pencil::eigenvalues` needs for
    /// `M = (A - tau B)^{-1} B` at the orders of its own QR, where faer's
    /// general-purpose LU and solve cost more in set-up than in arithmetic. Returns
    /// `false` (and leaves `x` undefined) if a pivot is exactly zero.
    pub(super) fn solve_real_in_place(m: usize, k: &mut [f64], x: &mut [f64]) -> bool => solve_real_in_place_body
}

#[inline(always)]
fn solve_real_in_place_body(m: usize, k: &mut [f64], x: &mut [f64]) -> bool {
    debug_assert_eq!(k.len(), m * m);
    let c = x.len() / m.max(1);
    debug_assert_eq!(x.len(), m * c);
    for col in 0..m {
        let pivot = (col..m)
            .max_by(|&a, &b| k[a * m + col].abs().total_cmp(&k[b * m + col].abs()))
            .unwrap_or(col);
        if pivot != col {
            for j in 0..m {
                k.swap(col * m + j, pivot * m + j);
            }
            for j in 0..c {
                x.swap(col * c + j, pivot * c + j);
            }
        }
        let d = k[col * m + col];
        if d == 0.0 {
            return false;
        }
        let (top_k, rest_k) = k.split_at_mut((col + 1) * m);
        let pivot_row = &top_k[col * m + col + 1..];
        let (top_x, rest_x) = x.split_at_mut((col + 1) * c);
        let pivot_x = &top_x[col * c..];
        for (row, row_x) in rest_k.chunks_exact_mut(m).zip(rest_x.chunks_exact_mut(c)) {
            let f = row[col] / d;
            if f == 0.0 {
                continue;
            }
            for (a, u) in row[col + 1..].iter_mut().zip(pivot_row) {
                *a -= f * u;
            }
            for (a, u) in row_x.iter_mut().zip(pivot_x) {
                *a -= f * u;
            }
        }
    }
    for i in (0..m).rev() {
        let (head, tail) = x.split_at_mut((i + 1) * c);
        let row_x = &mut head[i * c..];
        for (j, solved) in (i + 1..m).zip(tail.chunks_exact(c)) {
            let u = k[i * m + j];
            if u != 0.0 {
                for (a, s) in row_x.iter_mut().zip(solved) {
                    *a -= u * s;
                }
            }
        }
        let d = k[i * m + i];
        for a in row_x.iter_mut() {
            *a /= d;
        }
    }
    true
}

/// `sum a_j b_j` for `a = ar + i ai`, `b = br + i bi`, with four partial sums (the
/// triangular solves are chains of these; one accumulator would serialise them on
/// the adder's latency); each product as `num_complex` forms it.
#[inline(always)]
fn dot_parts(ar: &[f64], ai: &[f64], br: &[f64], bi: &[f64]) -> (f64, f64) {
    let (mut re, mut im) = ([0.0; 4], [0.0; 4]);
    let n4 = ar.len() / 4 * 4;
    for j in (0..n4).step_by(4) {
        for k in 0..4 {
            re[k] += ar[j + k] * br[j + k] - ai[j + k] * bi[j + k];
            im[k] += ar[j + k] * bi[j + k] + ai[j + k] * br[j + k];
        }
    }
    for ((ar, ai), (br, bi)) in ar[n4..].iter().zip(&ai[n4..]).zip(br[n4..].iter().zip(&bi[n4..])) {
        re[0] += ar * br - ai * bi;
        im[0] += ar * bi + ai * br;
    }
    ((re[0] + re[1]) + (re[2] + re[3]), (im[0] + im[1]) + (im[2] + im[3]))
}

/// `y -= conj(u) z` for the row `u = ur + i ui` (as `num_complex` forms `conj(u) z`).
#[inline(always)]
fn conj_axpy(ur: &[f64], ui: &[f64], z: C64, yr: &mut [f64], yi: &mut [f64]) {
    for ((yr, yi), (ur, ui)) in yr.iter_mut().zip(yi.iter_mut()).zip(ur.iter().zip(ui)) {
        *yr -= ur * z.re - (-ui) * z.im;
        *yi -= ur * z.im + (-ui) * z.re;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Seeded complex test matrix with entries of mixed scale and a small leading
    /// pivot (so rows must be interchanged).
    fn matrix(m: usize, seed: u64) -> Vec<C64> {
        let mut state = seed;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let mut k: Vec<C64> = (0..m * m).map(|_| C64::new(next(), next())).collect();
        k[0] = C64::new(1e-12, 0.0);
        k
    }

    /// Residuals `||K x - b||` and `||K^H y - b||` relative to `||K||_F ||x||`, for
    /// sizes on both sides of [`SMALL`]: below `10 sqrt(m) eps`, the backward error
    /// of partial pivoting with modest growth.
    #[test]
    fn solves_have_backward_error_of_order_eps() {
        for m in [1, 2, 9, 17, 25, SMALL, SMALL + 10] {
            let k = matrix(m, m as u64);
            let b: Vec<C64> = (0..m).map(|i| C64::new(1.0 + i as f64, -0.5)).collect();
            let lu = Lu::new(m, k.clone());
            let (mut x, mut y) = (b.clone(), b.clone());
            lu.solve(&mut x);
            lu.solve_adjoint(&mut y);
            let k_norm = k.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
            let norm = |v: &[C64]| v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
            let kx: Vec<C64> = (0..m)
                .map(|i| (0..m).map(|j| k[i * m + j] * x[j]).sum::<C64>() - b[i])
                .collect();
            let khy: Vec<C64> = (0..m)
                .map(|i| (0..m).map(|j| k[j * m + i].conj() * y[j]).sum::<C64>() - b[i])
                .collect();
            let bound = 10.0 * (m as f64).sqrt() * f64::EPSILON;
            assert!(norm(&kx) <= bound * k_norm * norm(&x), "m = {m}: solve {:e}", norm(&kx));
            assert!(
                norm(&khy) <= bound * k_norm * norm(&y),
                "m = {m}: adjoint {:e}",
                norm(&khy)
            );
        }
    }

    /// The fused solve of both sides (split parts, what the iteration runs) gives the
    /// separate solves' bits, on both sides of [`SMALL`].
    #[test]
    fn fused_solves_equal_separate_ones_bit_for_bit() {
        for m in [2, 9, 17, SMALL, SMALL + 3] {
            let lu = Lu::new(m, matrix(m, 3 + m as u64));
            let b: Vec<C64> = (0..m)
                .map(|i| C64::new(0.5 - i as f64, 1.0 / (1.0 + i as f64)))
                .collect();
            let (mut x, mut y) = (b.clone(), b.clone());
            lu.solve(&mut x);
            lu.solve_adjoint(&mut y);
            let (mut both_x, mut both_y) = (b.clone(), b.clone());
            lu.solve_both(&mut both_x, &mut both_y);
            assert_eq!(x, both_x, "m = {m}: K^-1");
            assert_eq!(y, both_y, "m = {m}: K^-H");
        }
    }

    /// The same solution as faer's partial-pivoting LU, to the conditioning of `K`.
    #[test]
    fn agrees_with_faer() {
        let m = 17;
        let k = matrix(m, 7);
        let b: Vec<C64> = (0..m).map(|i| C64::new(i as f64, 1.0)).collect();
        let mut x = b.clone();
        Lu::new(m, k.clone()).solve(&mut x);
        let mat = Mat::<C64>::from_fn(m, m, |i, j| k[i * m + j]);
        let mut reference = Mat::<C64>::from_fn(m, 1, |i, _| b[i]);
        mat.partial_piv_lu().solve_in_place(&mut reference);
        let scale = (0..m).map(|i| reference[(i, 0)].norm()).fold(0.0, f64::max);
        for i in 0..m {
            assert!(
                (x[i] - reference[(i, 0)]).norm() <= 1e-10 * scale,
                "{i}: {} vs {}",
                x[i],
                reference[(i, 0)]
            );
        }
    }
}
