//! LU factorisation with partial pivoting of a band matrix (LAPACK's `gbtrf`/`gbtrs`
//! scheme, row-oriented).
//!
//! The Newton matrix of a time step couples each node to its two neighbours on each
//! side, so with two unknowns per node it has `kl = ku = 5` off-diagonals. faer has no
//! band factorisation; its general sparse LU spends most of its time on the symbolic
//! reach of each column, ~30 us per factorisation at `N_s = 100` against ~4 us here,
//! and the factorisation dominates a step (the Jacobian must be refreshed about every
//! step: the stiff penalty rotates with the filament).

use crate::problem::{Error, Result};

/// `P A = L U` of an `m x m` band matrix with `kl` sub- and `ku` super-diagonals.
/// Row `i` stores columns `i - kl ..= i + kl + ku` (the extra `kl` hold the fill of
/// row interchanges), `L` below the diagonal, `U` on and above it.
#[derive(Debug, Clone)]
pub(crate) struct BandLu {
    m: usize,
    kl: usize,
    ku: usize,
    /// Row-major, `width = 2 kl + ku + 1` entries per row; column `c` of row `i` at `c + kl - i`.
    rows: Vec<f64>,
    /// Row interchanged with row `k` at step `k`.
    pivots: Vec<usize>,
}

impl BandLu {
    fn width(&self) -> usize {
        2 * self.kl + self.ku + 1
    }

    fn at(&self, i: usize, c: usize) -> usize {
        i * self.width() + c + self.kl - i
    }

    /// An all-zero matrix, to be filled with [`BandLu::add`] and then factorised.
    pub fn zeros(m: usize, kl: usize, ku: usize) -> BandLu {
        let width = 2 * kl + ku + 1;
        BandLu {
            m,
            kl,
            ku,
            rows: vec![0.0; m * width],
            pivots: vec![0; m],
        }
    }

    /// `A[i][c] += v`; `c` must lie in the band `i - kl ..= i + ku`.
    pub fn add(&mut self, i: usize, c: usize, v: f64) {
        debug_assert!(c + self.kl >= i && c <= i + self.ku && i < self.m && c < self.m);
        let k = self.at(i, c);
        self.rows[k] += v;
    }

    /// Factorises in place. A zero pivot (an exactly singular matrix) is an error.
    pub fn factorise(&mut self) -> Result<()> {
        let (m, kl, ku, w) = (self.m, self.kl, self.ku, self.width());
        for k in 0..m {
            let last_row = (k + kl).min(m - 1);
            let last_col = (k + kl + ku).min(m - 1);
            let mut p = k;
            let mut big = self.rows[self.at(k, k)].abs();
            for r in k + 1..=last_row {
                let v = self.rows[self.at(r, k)].abs();
                if v > big {
                    big = v;
                    p = r;
                }
            }
            if big == 0.0 || !big.is_finite() {
                return Err(Error::LinearAlgebra(format!(
                    "band LU: pivot {big:e} in column {k} of {m} (singular or non-finite Newton matrix)"
                )));
            }
            self.pivots[k] = p;
            // columns k ..= last_col of row r are the slice starting at at(r, k)
            let len = last_col + 1 - k;
            if p != k {
                let (ik, ip) = (self.at(k, k), self.at(p, k));
                let (head, tail) = self.rows.split_at_mut(ip);
                head[ik..ik + len].swap_with_slice(&mut tail[..len]);
            }
            let ik = self.at(k, k);
            // row r starts (r - k)(w - 1) after row k, past row k's len <= w - kl entries
            let (head, tail) = self.rows.split_at_mut(ik + len);
            let pivot_row = &head[ik..];
            for r in k + 1..=last_row {
                let ir = (r - k) * (w - 1) - len;
                let row = &mut tail[ir..ir + len];
                let l = row[0] / pivot_row[0];
                row[0] = l;
                if l != 0.0 {
                    for (a, b) in row[1..].iter_mut().zip(&pivot_row[1..]) {
                        *a -= l * b;
                    }
                }
            }
        }
        Ok(())
    }

    /// Solves `A x = b` in place with the factors.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let (m, kl, ku) = (self.m, self.kl, self.ku);
        assert_eq!(
            b.len(),
            m,
            "band LU: right-hand side of length {} for order {m}",
            b.len()
        );
        for k in 0..m {
            b.swap(k, self.pivots[k]);
            let bk = b[k];
            // L's column k: rows k+1 ..= k+kl, each (w - 1) entries after the previous
            let last = (k + kl).min(m - 1);
            let (w, first) = (self.width(), self.at(k, k));
            for (i, br) in b[k + 1..=last].iter_mut().enumerate() {
                *br -= self.rows[first + (i + 1) * (w - 1)] * bk;
            }
        }
        for k in (0..m).rev() {
            let last = (k + kl + ku).min(m - 1);
            let ik = self.at(k, k);
            let row = &self.rows[ik + 1..ik + 1 + last - k];
            let s: f64 = row.iter().zip(&b[k + 1..=last]).map(|(u, x)| u * x).sum();
            b[k] = (b[k] - s) / self.rows[ik];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::prelude::*;

    /// A band matrix with small diagonals (so pivoting happens), solved against faer's
    /// dense partial-pivoting LU: an independent factorisation of the same matrix.
    #[test]
    fn agrees_with_dense_lu_and_pivots() {
        let (m, kl, ku) = (23, 5, 5);
        let entry = |i: usize, c: usize| -> f64 {
            let d = c as f64 - i as f64;
            if i == c {
                0.01 * (1.0 + i as f64)
            } else {
                ((i * 7 + c * 13) % 11) as f64 / 11.0 - 0.4 + 0.05 * d
            }
        };
        let mut band = BandLu::zeros(m, kl, ku);
        let dense = Mat::<f64>::from_fn(m, m, |i, c| if c + kl >= i && c <= i + ku { entry(i, c) } else { 0.0 });
        for i in 0..m {
            for c in i.saturating_sub(kl)..=(i + ku).min(m - 1) {
                band.add(i, c, entry(i, c));
            }
        }
        band.factorise().unwrap();
        assert!(
            band.pivots.iter().enumerate().any(|(k, &p)| p != k),
            "the test should exercise pivoting"
        );
        let rhs: Vec<f64> = (0..m).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut x = rhs.clone();
        band.solve_in_place(&mut x);
        let b = Col::<f64>::from_fn(m, |i| rhs[i]);
        let y = dense.partial_piv_lu().solve(&b);
        for i in 0..m {
            assert!(
                (x[i] - y[i]).abs() < 1e-11 * (1.0 + y[i].abs()),
                "{i}: {} vs {}",
                x[i],
                y[i]
            );
        }
    }

    #[test]
    fn singular_matrix_is_an_error() {
        let mut band = BandLu::zeros(4, 1, 1);
        band.add(0, 0, 1.0);
        band.add(1, 1, 1.0);
        band.add(3, 3, 1.0);
        assert!(band.factorise().is_err());
    }
}
