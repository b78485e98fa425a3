//! Eigenvalues of a small dense real matrix: Householder reduction to upper
//! Hessenberg form, then the Francis implicit double-shift QR iteration on the
//! active window only (no Schur vectors, no update outside the unreduced block),
//! as EISPACK's `orthes` + `hqr`.
//!
//! Why not faer's `eigenvalues()`: at the orders `spectrum` meets (17 x 17 at
//! N = 16, 25 x 25 at N = 24) its multishift machinery, scaled Householder norms and
//! workspace set-up cost more than the arithmetic (measured: see [`SMALL`]). Both
//! are backward stable (orthogonal similarity transformations only), so the
//! eigenvalues agree to the conditioning of each;
//! tested against faer in this module's tests and, through `spectrum`, against the
//! 256-bit reference (`tests/cheb_accuracy.rs`). Above [`SMALL`] rows faer's
//! blocked algorithm is used instead. [`eigenvalues`] runs the AVX2 copy of itself
//! where the CPU has it (`super::wide`, the same bits).

use super::wide::dispatch;
use num_complex::Complex64 as C64;

/// Order up to which [`eigenvalues`] is used for `M` (N <= 40: the default N = 24,
/// and N = 30, the companion `critical`'s error estimates polish at): measured
/// (`chebyshev::tests::measure_dense_orders`, fastest of 301, load ~6 on 2 cores) the
/// whole `Pencil::eigenvalues` by this QR and `lu::solve_real_in_place` takes 0.43 ..
/// 0.50 of the time by faer's LU and eigenvalues at N = 16 .. 30, 0.60 at N = 36,
/// 0.63 at N = 40, 0.70 at N = 48 and 0.85 at N = 64; the random matrices of this
/// module's tests check it against faer up to order 40.
pub(super) const SMALL: usize = 41;

/// Iterations allowed per eigenvalue (EISPACK: 30, with exceptional shifts at 10 and 20).
const MAX_ITERATIONS: usize = 30;

dispatch! {
    /// The eigenvalues of the row-major `n x n` matrix `a` (overwritten), unsorted, or
    /// `None` if the QR iteration did not converge. Conjugate pairs come out as exact
    /// conjugates, the upper member first.
    pub(super) fn eigenvalues(n: usize, a: &mut [f64]) -> Option<Vec<C64>> => eigenvalues_body
}

#[inline(always)]
fn eigenvalues_body(n: usize, a: &mut [f64]) -> Option<Vec<C64>> {
    debug_assert_eq!(a.len(), n * n);
    hessenberg(n, a);
    francis(n, a)
}

/// `a <- Q^T a Q` upper Hessenberg, `Q` a product of Householder reflectors.
#[inline(always)]
fn hessenberg(n: usize, a: &mut [f64]) {
    let mut v = vec![0.0; n];
    let mut f = vec![0.0; n];
    let mut av = vec![0.0; n];
    for k in 0..n.saturating_sub(2) {
        // Reflector for the column k below the subdiagonal, rows k+1..n.
        let scale: f64 = (k + 1..n).map(|i| a[i * n + k].abs()).sum();
        if scale == 0.0 {
            continue;
        }
        let mut h = 0.0;
        for i in k + 1..n {
            v[i] = a[i * n + k] / scale;
            h += v[i] * v[i];
        }
        let g = -v[k + 1].signum() * h.sqrt();
        h -= v[k + 1] * g;
        v[k + 1] -= g;
        // H = I - v v^T / h. Left: rows k+1..n, columns k+1..n (column k is set below).
        f[k + 1..].fill(0.0);
        for i in k + 1..n {
            for (fj, aij) in f[k + 1..].iter_mut().zip(&a[i * n + k + 1..(i + 1) * n]) {
                *fj += v[i] * aij;
            }
        }
        for i in k + 1..n {
            let vi = v[i] / h;
            for (aij, fj) in a[i * n + k + 1..(i + 1) * n].iter_mut().zip(&f[k + 1..]) {
                *aij -= fj * vi;
            }
        }
        // Right: all rows, columns k+1..n. `av = A v` is accumulated a column at a time,
        // each `av_i` over `j` in increasing order from -0.0 as `Iterator::sum` adds (so
        // the same bits as one dot product per row), but the rows' sums are
        // independent, so the additions overlap instead of waiting on each other.
        av.fill(-0.0);
        for j in k + 1..n {
            let vj = v[j];
            for (avi, row) in av.iter_mut().zip(a.chunks_exact(n)) {
                *avi += vj * row[j];
            }
        }
        for (row, avi) in a.chunks_exact_mut(n).zip(&av) {
            let f = avi / h;
            for (aij, vj) in row[k + 1..].iter_mut().zip(&v[k + 1..]) {
                *aij -= f * vj;
            }
        }
        a[(k + 1) * n + k] = scale * g;
        for i in k + 2..n {
            a[i * n + k] = 0.0;
        }
    }
}

/// The Francis double-shift QR iteration on the Hessenberg matrix `h` (EISPACK
/// `hqr`): deflation when a subdiagonal entry is negligible next to its two
/// diagonal neighbours, 1 x 1 and 2 x 2 blocks solved in closed form.
#[inline(always)]
fn francis(n: usize, h: &mut [f64]) -> Option<Vec<C64>> {
    let at = |i: usize, j: usize| i * n + j;
    let norm: f64 = (0..n)
        .map(|i| (i.saturating_sub(1)..n).map(|j| h[at(i, j)].abs()).sum::<f64>())
        .sum();
    let mut values = vec![C64::new(0.0, 0.0); n];
    let mut shift_sum = 0.0; // exceptional shifts accumulated (EISPACK's t)
    let mut nn = n as isize - 1;
    let mut its = 0;
    while nn >= 0 {
        let top = nn as usize;
        // Find l, the start of the unreduced block ending at `top`.
        let mut l = top;
        while l > 0 {
            if negligible(n, h, l, top, norm) {
                h[at(l, l - 1)] = 0.0;
                break;
            }
            l -= 1;
        }
        let mut x = h[at(top, top)];
        if l == top {
            values[top] = C64::new(x + shift_sum, 0.0);
            nn -= 1;
            its = 0;
            continue;
        }
        let mut y = h[at(top - 1, top - 1)];
        let mut w = h[at(top, top - 1)] * h[at(top - 1, top)];
        if l == top - 1 {
            let p = 0.5 * (y - x);
            let q = p * p + w;
            let z = q.abs().sqrt();
            x += shift_sum;
            if q >= 0.0 {
                let z = p + z.copysign(p);
                let big = x + z;
                values[top - 1] = C64::new(big, 0.0);
                values[top] = C64::new(if z != 0.0 { x - w / z } else { big }, 0.0);
            } else {
                values[top - 1] = C64::new(x + p, z);
                values[top] = C64::new(x + p, -z);
            }
            nn -= 2;
            its = 0;
            continue;
        }
        if its == MAX_ITERATIONS {
            return None;
        }
        if its == 10 || its == 20 {
            // Exceptional shift.
            shift_sum += x;
            for i in 0..=top {
                h[at(i, i)] -= x;
            }
            let s = h[at(top, top - 1)].abs() + h[at(top - 1, top - 2)].abs();
            x = 0.75 * s;
            y = x;
            w = -0.4375 * s * s;
        }
        its += 1;
        double_shift_sweep(n, h, l, top, [x, y, w]);
    }
    Some(values)
}

/// Whether the subdiagonal entry `h[k][k-1]` of the block ending at `top` may be set
/// to zero: LAPACK `dlahqr`'s test (Ahues and Tisseur), which compares it with its
/// neighbours in a way that keeps small eigenvalues of graded matrices relatively
/// accurate (EISPACK's `|h[k][k-1]| + s == s` alone lost up to a factor 5 on the
/// non-leading eigenvalues of `M`, measured with `tests/cheb_accuracy.rs`).
#[inline(always)]
fn negligible(n: usize, h: &[f64], k: usize, top: usize, norm: f64) -> bool {
    let at = |i: usize, j: usize| i * n + j;
    let ulp = f64::EPSILON;
    let small = f64::MIN_POSITIVE * (n as f64 / ulp);
    let sub = h[at(k, k - 1)].abs();
    if sub <= small {
        return true;
    }
    let mut tst = h[at(k - 1, k - 1)].abs() + h[at(k, k)].abs();
    if tst == 0.0 {
        if k >= 2 {
            tst += h[at(k - 1, k - 2)].abs();
        }
        if k < top {
            tst += h[at(k + 1, k)].abs();
        }
        if tst == 0.0 {
            tst = norm;
        }
    }
    if sub > ulp * tst {
        return false;
    }
    let sup = h[at(k - 1, k)].abs();
    let (ab, ba) = (sub.max(sup), sub.min(sup));
    let diff = (h[at(k - 1, k - 1)] - h[at(k, k)]).abs();
    let hkk = h[at(k, k)].abs();
    let (aa, bb) = (hkk.max(diff), hkk.min(diff));
    let s = aa + ab;
    ba * (ab / s) <= small.max(ulp * (bb * (aa / s)))
}

/// One implicit double-shift QR sweep on the block `l..=top` with the shifts the
/// eigenvalues of the trailing 2 x 2 block (`x`, `y` its diagonal, `w` the product
/// of its off-diagonal entries): look for two consecutive small subdiagonal
/// entries to start at row `m`, then chase the 3 x 3 bulge with reflectors.
#[inline(always)]
fn double_shift_sweep(n: usize, h: &mut [f64], l: usize, top: usize, [x, y, w]: [f64; 3]) {
    let at = |i: usize, j: usize| i * n + j;
    let (mut p, mut q, mut r);
    let mut m = top - 2;
    loop {
        let z = h[at(m, m)];
        let rr = x - z;
        let ss = y - z;
        p = (rr * ss - w) / h[at(m + 1, m)] + h[at(m, m + 1)];
        q = h[at(m + 1, m + 1)] - z - rr - ss;
        r = h[at(m + 2, m + 1)];
        let s = p.abs() + q.abs() + r.abs();
        p /= s;
        q /= s;
        r /= s;
        if m == l {
            break;
        }
        let u = h[at(m, m - 1)].abs() * (q.abs() + r.abs());
        let v = p.abs() * (h[at(m - 1, m - 1)].abs() + z.abs() + h[at(m + 1, m + 1)].abs());
        if u + v == v {
            break;
        }
        m -= 1;
    }
    for i in m + 2..=top {
        h[at(i, i - 2)] = 0.0;
        if i != m + 2 {
            h[at(i, i - 3)] = 0.0;
        }
    }
    for k in m..top {
        let mut scale = 1.0;
        if k != m {
            p = h[at(k, k - 1)];
            q = h[at(k + 1, k - 1)];
            r = if k != top - 1 { h[at(k + 2, k - 1)] } else { 0.0 };
            scale = p.abs() + q.abs() + r.abs();
            if scale != 0.0 {
                p /= scale;
                q /= scale;
                r /= scale;
            }
        }
        let s = (p * p + q * q + r * r).sqrt().copysign(p);
        if s == 0.0 {
            continue;
        }
        if k == m {
            if l != m {
                h[at(k, k - 1)] = -h[at(k, k - 1)];
            }
        } else {
            h[at(k, k - 1)] = -s * scale;
        }
        p += s;
        let (xk, yk, zk) = (p / s, q / s, r / s);
        q /= p;
        r /= p;
        // Rows k, k+1 (, k+2), columns k..=top (the active window only), as slices of
        // the rows so that the independent columns run without bounds checks, several
        // to a vector (each entry's operations as before, in the same order).
        let (row_k, below) = h[k * n..].split_at_mut(n);
        let (row_k1, below) = below.split_at_mut(n);
        let (hk, hk1) = (&mut row_k[k..=top], &mut row_k1[k..=top]);
        if k != top - 1 {
            let hk2 = &mut below[k..=top];
            for ((a, b), c) in hk.iter_mut().zip(hk1.iter_mut()).zip(hk2.iter_mut()) {
                let pj = *a + q * *b + r * *c;
                *c -= pj * zk;
                *b -= pj * yk;
                *a -= pj * xk;
            }
        } else {
            for (a, b) in hk.iter_mut().zip(hk1.iter_mut()) {
                let pj = *a + q * *b;
                *b -= pj * yk;
                *a -= pj * xk;
            }
        }
        // Columns k, k+1 (, k+2), rows l..=min(top, k+3).
        let rows = &mut h[l * n..(top.min(k + 3) + 1) * n];
        if k != top - 1 {
            for row in rows.chunks_exact_mut(n) {
                if let [a, b, c] = &mut row[k..k + 3] {
                    let pi = xk * *a + yk * *b + zk * *c;
                    *c -= pi * r;
                    *b -= pi * q;
                    *a -= pi;
                }
            }
        } else {
            for row in rows.chunks_exact_mut(n) {
                if let [a, b] = &mut row[k..k + 2] {
                    let pi = xk * *a + yk * *b;
                    *b -= pi * q;
                    *a -= pi;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    fn seeded(n: usize, seed: u64) -> Vec<f64> {
        let mut state = seed;
        (0..n * n)
            .map(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
            })
            .collect()
    }

    /// Each eigenvalue of seeded random matrices (n = 1..40) within
    /// `100 n eps ||A||_F` of faer's (random matrices are well conditioned but not
    /// normal; the bound is the backward error times a modest condition number), and
    /// the multiset matched one to one.
    #[test]
    fn agrees_with_faer_on_random_matrices() {
        for n in 1..=40 {
            for seed in 0..3u64 {
                let a = seeded(n, 1000 * n as u64 + seed);
                let mat = Mat::<f64>::from_fn(n, n, |i, j| a[i * n + j]);
                let norm = mat.norm_l2();
                let mut reference = mat.eigenvalues().unwrap();
                let mut work = a.clone();
                let ours = eigenvalues(n, &mut work).expect("converges");
                assert_eq!(ours.len(), n);
                for z in ours {
                    let (k, d) = reference
                        .iter()
                        .enumerate()
                        .map(|(k, r)| (k, (r - z).norm()))
                        .min_by(|a, b| a.1.total_cmp(&b.1))
                        .unwrap();
                    assert!(
                        d <= 100.0 * n as f64 * f64::EPSILON * norm,
                        "n = {n}, seed {seed}: {z} off by {d:e}"
                    );
                    reference.swap_remove(k);
                }
            }
        }
    }

    /// Closed forms: a companion matrix of `(x - 1)(x - 2)(x^2 + 1)` and a matrix
    /// with zero subdiagonal blocks (deflation from the start).
    #[test]
    fn closed_form_spectra() {
        // x^4 - 3x^3 + 3x^2 - 3x + 2 = (x - 1)(x - 2)(x^2 + 1).
        let mut c = vec![0.0; 16];
        c[0..4].copy_from_slice(&[3.0, -3.0, 3.0, -2.0]);
        for i in 1..4 {
            c[i * 4 + i - 1] = 1.0;
        }
        let mut got = eigenvalues(4, &mut c).unwrap();
        got.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        let want = [
            C64::new(0.0, -1.0),
            C64::new(0.0, 1.0),
            C64::new(1.0, 0.0),
            C64::new(2.0, 0.0),
        ];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).norm() <= 1e-14, "{g} vs {w}");
        }
        let mut d = vec![0.0; 9];
        d[0] = 5.0;
        d[4] = -1.0;
        d[8] = 2.0;
        d[1] = 7.0;
        let mut got = eigenvalues(3, &mut d).unwrap();
        got.sort_by(|a, b| a.re.total_cmp(&b.re));
        assert_eq!(got, vec![C64::new(-1.0, 0.0), C64::new(2.0, 0.0), C64::new(5.0, 0.0)]);
    }
}
