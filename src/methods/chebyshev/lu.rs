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
//! tests. Above [`SMALL`] rows faer's blocked LU is used.

use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::Mat;
use num_complex::Complex64 as C64;

/// Order up to which the hand-written factorisation is used (N <= 24, the default):
/// measured break-even with faer at m ~ 25 (see above).
pub(super) const SMALL: usize = 25;

/// `P K = L U` of a square complex matrix, or faer's for a large one.
pub(super) enum Lu {
    /// Row-major `L` (unit lower, below the diagonal) and `U` in one array; `perm[i]`
    /// is the row of `K` that became row `i`.
    Small {
        m: usize,
        lu: Vec<C64>,
        perm: Vec<usize>,
    },
    Large(PartialPivLu<C64>),
}

impl Lu {
    /// Factors the row-major `m x m` matrix `k` (consumed).
    pub(super) fn new(m: usize, mut k: Vec<C64>) -> Lu {
        debug_assert_eq!(k.len(), m * m);
        if m > SMALL {
            let mat = Mat::<C64>::from_fn(m, m, |i, j| k[i * m + j]);
            return Lu::Large(mat.partial_piv_lu());
        }
        let mut perm: Vec<usize> = (0..m).collect();
        for c in 0..m {
            let pivot = (c..m)
                .max_by(|&a, &b| l1(k[a * m + c]).total_cmp(&l1(k[b * m + c])))
                .unwrap_or(c);
            if pivot != c {
                for j in 0..m {
                    k.swap(c * m + j, pivot * m + j);
                }
                perm.swap(c, pivot);
            }
            let d = k[c * m + c];
            if d == C64::new(0.0, 0.0) {
                continue; // singular: the solves return non-finite values
            }
            let inv = d.inv();
            let (top, rest) = k.split_at_mut((c + 1) * m);
            let row_c = &top[c * m..c * m + m];
            for row in rest.chunks_exact_mut(m) {
                let f = row[c] * inv;
                row[c] = f;
                if f != C64::new(0.0, 0.0) {
                    for (x, &u) in row[c + 1..].iter_mut().zip(&row_c[c + 1..]) {
                        *x -= f * u;
                    }
                }
            }
        }
        Lu::Small { m, lu: k, perm }
    }

    /// `x <- K^{-1} x`, with `scratch` of length `m`.
    pub(super) fn solve(&self, x: &mut [C64], scratch: &mut [C64]) {
        match self {
            Lu::Small { m, lu, perm } => {
                let m = *m;
                for (s, &p) in scratch.iter_mut().zip(perm) {
                    *s = x[p];
                }
                for i in 0..m {
                    let sum = dot(&lu[i * m..i * m + i], &scratch[..i]);
                    scratch[i] -= sum;
                }
                for i in (0..m).rev() {
                    let row = &lu[i * m..(i + 1) * m];
                    let sum = dot(&row[i + 1..], &scratch[i + 1..m]);
                    scratch[i] = (scratch[i] - sum) / row[i];
                }
                x.copy_from_slice(&scratch[..m]);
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

    /// `x <- K^{-H} x` (`K^H = U^H L^H P`), with `scratch` of length `m`.
    pub(super) fn solve_adjoint(&self, x: &mut [C64], scratch: &mut [C64]) {
        match self {
            Lu::Small { m, lu, perm } => {
                let m = *m;
                let y = &mut scratch[..m];
                y.copy_from_slice(&x[..m]);
                // U^H z = x: forward, column i of U is row i of U^H.
                for i in 0..m {
                    let zi = y[i] / lu[i * m + i].conj();
                    y[i] = zi;
                    for (yj, u) in y[i + 1..].iter_mut().zip(&lu[i * m + i + 1..(i + 1) * m]) {
                        *yj -= u.conj() * zi;
                    }
                }
                // L^H t = z: backward.
                for i in (0..m).rev() {
                    let ti = y[i];
                    for (yj, l) in y[..i].iter_mut().zip(&lu[i * m..i * m + i]) {
                        *yj -= l.conj() * ti;
                    }
                }
                for (i, &p) in perm.iter().enumerate() {
                    x[p] = y[i];
                }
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

/// `sum a_i b_i` with four partial sums (the triangular solves are chains of these;
/// one accumulator would serialise them on the adder's latency).
pub(super) fn dot(a: &[C64], b: &[C64]) -> C64 {
    let mut acc = [C64::new(0.0, 0.0); 4];
    let (a4, b4) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (a4.remainder(), b4.remainder());
    for (x, y) in a4.zip(b4) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    for (x, y) in ra.iter().zip(rb) {
        acc[0] += x * y;
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// `|re| + |im|`, the pivot size (as LAPACK's `izamax`).
fn l1(z: C64) -> f64 {
    z.re.abs() + z.im.abs()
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
            let mut scratch = vec![C64::new(0.0, 0.0); m];
            let (mut x, mut y) = (b.clone(), b.clone());
            lu.solve(&mut x, &mut scratch);
            lu.solve_adjoint(&mut y, &mut scratch);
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

    /// The same solution as faer's partial-pivoting LU, to the conditioning of `K`.
    #[test]
    fn agrees_with_faer() {
        let m = 17;
        let k = matrix(m, 7);
        let b: Vec<C64> = (0..m).map(|i| C64::new(i as f64, 1.0)).collect();
        let mut x = b.clone();
        Lu::new(m, k.clone()).solve(&mut x, &mut vec![C64::new(0.0, 0.0); m]);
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
