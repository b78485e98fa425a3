//! `P A = L U` with partial pivoting of a band matrix with a dense right border, in
//! the scheme of LAPACK's `gbtrf`/`gbtrs`, real or complex.
//!
//! The finite-difference operator is banded (`±2` or `±3` in the interior, up to
//! `±9` in the ghost-closure rows at the ends); on a pinned base the deflated matrix
//! `B_ij = A_ij - s_i A_Nj` (module doc of [`super`]) adds a rank-one term whose
//! columns are those where the last row of `A` is non-zero, the last few: they are
//! stored as a dense border, so the factorisation is exact (no Sherman–Morrison
//! update, which would need the ill-conditioned leading block of `A` alone).
//!
//! The band is uniform only in its storage: each column keeps the last row it can
//! reach and each row the last column, updated as pivoting spreads fill, so the work
//! is that of the narrow interior stencil (fd4 at N = 1400: ~25 k multiply-adds for
//! a factorisation where the uniform `±9` band would take ~250 k). faer's general
//! sparse LU spends most of its time on the symbolic reach of each column (the
//! simulation's band LU, `simulate::band_lu`, measured the same); the timings are in
//! the [`super`] module doc.
// The triangular sweeps read and write `x` at indices set by the band's reach: index
// loops say that more plainly than iterator chains.
#![allow(clippy::needless_range_loop)]

use crate::problem::{Error, Result};
use num_complex::Complex64 as C64;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// The arithmetic the factorisation (and the tracking's inverse iteration) needs,
/// for `f64` and `C64`.
pub(crate) trait Scalar:
    Copy
    + PartialEq
    + std::fmt::Display
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    const ZERO: Self;
    /// `|re| + |im|`, LAPACK's pivoting magnitude for complex entries.
    fn abs1(self) -> f64;
    fn is_finite(self) -> bool;
    /// `|z|`.
    fn modulus(self) -> f64;
    /// `|z|²`.
    fn norm_sqr(self) -> f64;
    /// The value as a complex number.
    fn complex(self) -> C64;
    /// A real number as this type.
    fn real(x: f64) -> Self;
}

impl Scalar for f64 {
    const ZERO: f64 = 0.0;
    fn abs1(self) -> f64 {
        self.abs()
    }
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    fn modulus(self) -> f64 {
        self.abs()
    }
    fn norm_sqr(self) -> f64 {
        self * self
    }
    fn complex(self) -> C64 {
        C64::new(self, 0.0)
    }
    fn real(x: f64) -> f64 {
        x
    }
}

impl Scalar for C64 {
    const ZERO: C64 = C64::new(0.0, 0.0);
    fn abs1(self) -> f64 {
        self.re.abs() + self.im.abs()
    }
    fn is_finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
    fn modulus(self) -> f64 {
        self.norm()
    }
    fn norm_sqr(self) -> f64 {
        C64::norm_sqr(&self)
    }
    fn complex(self) -> C64 {
        self
    }
    fn real(x: f64) -> C64 {
        C64::new(x, 0.0)
    }
}

/// The factors of an `m x m` matrix whose entries lie within `kl` sub- and `ku`
/// super-diagonals, except in the last `border` columns, which are dense.
#[derive(Debug, Clone)]
pub(crate) struct BandLu<T> {
    m: usize,
    kl: usize,
    ku: usize,
    /// First border column, `m - border`.
    split: usize,
    /// Band columns `< split`, row-major, `2 kl + ku + 1` per row; column `c` of row
    /// `i` at `i * width + c + kl - i`.
    band: Vec<T>,
    /// Border columns `split ..`, row-major, `m - split` per row.
    border: Vec<T>,
    /// Row interchanged with row `k` at step `k`.
    pivots: Vec<usize>,
    /// Last row that can be non-zero in band column `k` (the reach of `L`'s column).
    col_end: Vec<usize>,
    /// Last band column that can be non-zero in row `i` (the reach of `U`'s row).
    row_end: Vec<usize>,
}

impl<T: Scalar> BandLu<T> {
    fn width(&self) -> usize {
        2 * self.kl + self.ku + 1
    }

    fn nb(&self) -> usize {
        self.m - self.split
    }

    fn band_at(&self, i: usize, c: usize) -> usize {
        i * self.width() + c + self.kl - i
    }

    /// Factorises the matrix with the given entries (`(row, col, value)`, repeated
    /// positions summed; a band entry must satisfy `row - kl <= col <= row + ku`).
    /// An exactly zero pivot is an error.
    pub fn factor(
        m: usize,
        kl: usize,
        ku: usize,
        border: usize,
        entries: impl Iterator<Item = (usize, usize, T)>,
    ) -> Result<Self> {
        let split = m - border.min(m);
        let width = 2 * kl + ku + 1;
        let mut lu = BandLu {
            m,
            kl,
            ku,
            split,
            band: vec![T::ZERO; m * width],
            border: vec![T::ZERO; m * (m - split)],
            pivots: vec![0; m],
            col_end: (0..split).collect(),
            row_end: (0..m).map(|i| i.min(split.saturating_sub(1))).collect(),
        };
        let nb = m - split;
        for (r, c, v) in entries {
            if c >= split {
                lu.border[r * nb + c - split] = lu.border[r * nb + c - split] + v;
            } else {
                debug_assert!(c + kl >= r && c <= r + ku, "({r}, {c}) outside the band {kl}, {ku}");
                let k = lu.band_at(r, c);
                lu.band[k] = lu.band[k] + v;
                lu.col_end[c] = lu.col_end[c].max(r);
                lu.row_end[r] = lu.row_end[r].max(c);
            }
        }
        lu.eliminate_band()?;
        lu.eliminate_border()?;
        Ok(lu)
    }

    /// Gaussian elimination of the band columns, tracking the reach of the fill.
    fn eliminate_band(&mut self) -> Result<()> {
        let (w, kl, nb) = (self.width(), self.kl, self.nb());
        for k in 0..self.split {
            let last = self.col_end[k];
            let p = (k..=last)
                .max_by(|&a, &b| {
                    self.band[self.band_at(a, k)]
                        .abs1()
                        .total_cmp(&self.band[self.band_at(b, k)].abs1())
                })
                .unwrap_or(k);
            self.pivots[k] = p;
            let pivot = self.band[self.band_at(p, k)];
            if pivot == T::ZERO || !pivot.is_finite() {
                return Err(Error::LinearAlgebra(format!("band LU: pivot {k} is {}", pivot.abs1())));
            }
            if p != k {
                let reach = self.row_end[k].max(self.row_end[p]);
                for c in k..=reach {
                    let (a, b) = (self.band_at(k, c), self.band_at(p, c));
                    self.band.swap(a, b);
                }
                for c in 0..nb {
                    self.border.swap(k * nb + c, p * nb + c);
                }
                // Old row k now sits at p: its columns reach down to row p.
                for c in k + 1..=self.row_end[k] {
                    self.col_end[c] = self.col_end[c].max(p);
                }
                self.row_end.swap(k, p);
            }
            let reach = self.row_end[k];
            let row_k = k * w + kl;
            for i in k + 1..=last {
                let at_ik = self.band_at(i, k);
                let l = self.band[at_ik] / pivot;
                self.band[at_ik] = l;
                if l == T::ZERO {
                    continue;
                }
                let row_i = i * w + kl;
                for c in k + 1..=reach {
                    let u = self.band[row_k + c - k];
                    let x = &mut self.band[row_i + c - i];
                    *x = *x - l * u;
                }
                for c in 0..nb {
                    let u = self.border[k * nb + c];
                    let x = &mut self.border[i * nb + c];
                    *x = *x - l * u;
                }
                self.row_end[i] = self.row_end[i].max(reach);
            }
            for c in k + 1..=reach {
                self.col_end[c] = self.col_end[c].max(last);
            }
        }
        Ok(())
    }

    /// Dense elimination of the border block (rows and columns `split ..`), whose
    /// band part the previous stage has already eliminated.
    fn eliminate_border(&mut self) -> Result<()> {
        let nb = self.nb();
        for k in self.split..self.m {
            let kc = k - self.split;
            let p = (k..self.m)
                .max_by(|&a, &b| {
                    self.border[a * nb + kc]
                        .abs1()
                        .total_cmp(&self.border[b * nb + kc].abs1())
                })
                .unwrap_or(k);
            self.pivots[k] = p;
            // Columns before kc hold this stage's multipliers, which stay in place
            // (the solves apply each interchange before its own column of L).
            for c in kc..nb {
                self.border.swap(k * nb + c, p * nb + c);
            }
            let pivot = self.border[k * nb + kc];
            if pivot == T::ZERO || !pivot.is_finite() {
                return Err(Error::LinearAlgebra(format!("band LU: pivot {k} is {}", pivot.abs1())));
            }
            for i in k + 1..self.m {
                let l = self.border[i * nb + kc] / pivot;
                self.border[i * nb + kc] = l;
                for c in kc + 1..nb {
                    let u = self.border[k * nb + c];
                    let x = &mut self.border[i * nb + c];
                    *x = *x - l * u;
                }
            }
        }
        Ok(())
    }

    /// The multiplier `L[i][k]` (`i > k`).
    fn l(&self, i: usize, k: usize) -> T {
        if k >= self.split {
            self.border[i * self.nb() + k - self.split]
        } else {
            self.band[self.band_at(i, k)]
        }
    }

    /// Last row of `L`'s column `k`.
    fn l_end(&self, k: usize) -> usize {
        if k >= self.split {
            self.m - 1
        } else {
            self.col_end[k]
        }
    }

    /// `x <- A^{-1} x`.
    pub fn solve(&self, x: &mut [T]) {
        let (m, nb, split) = (self.m, self.nb(), self.split);
        for k in 0..m {
            x.swap(k, self.pivots[k]);
            let xk = x[k];
            if xk != T::ZERO {
                for i in k + 1..=self.l_end(k) {
                    x[i] = x[i] - self.l(i, k) * xk;
                }
            }
        }
        for i in (0..m).rev() {
            let mut s = x[i];
            let diagonal = if i >= split {
                for c in i + 1..m {
                    s = s - self.border[i * nb + c - split] * x[c];
                }
                self.border[i * nb + i - split]
            } else {
                for c in i + 1..=self.row_end[i] {
                    s = s - self.band[self.band_at(i, c)] * x[c];
                }
                for c in split..m {
                    s = s - self.border[i * nb + c - split] * x[c];
                }
                self.band[self.band_at(i, i)]
            };
            x[i] = s / diagonal;
        }
    }

    /// `x <- A^{-T} x` (the transpose, not the conjugate transpose).
    pub fn solve_transpose(&self, x: &mut [T]) {
        let (m, nb, split) = (self.m, self.nb(), self.split);
        // U^T z = x, by columns of U^T (rows of U).
        for i in 0..m {
            let diagonal = if i >= split {
                self.border[i * nb + i - split]
            } else {
                self.band[self.band_at(i, i)]
            };
            let zi = x[i] / diagonal;
            x[i] = zi;
            if zi == T::ZERO {
                continue;
            }
            if i < split {
                for c in i + 1..=self.row_end[i] {
                    x[c] = x[c] - self.band[self.band_at(i, c)] * zi;
                }
            }
            for c in split.max(i + 1)..m {
                x[c] = x[c] - self.border[i * nb + c - split] * zi;
            }
        }
        // Then the elementary factors of L and the interchanges, last first.
        for k in (0..m).rev() {
            let mut s = x[k];
            for i in k + 1..=self.l_end(k) {
                s = s - self.l(i, k) * x[i];
            }
            x[k] = s;
            x.swap(k, self.pivots[k]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::SplitMix64;

    fn random(seed: u64, i: u64) -> f64 {
        (SplitMix64::nth(seed, i) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    type Entry = (usize, usize, C64);

    /// A random band-plus-border matrix (entries in the band with probability ~1/2,
    /// so pivoting and fill occur) as entries and as a dense matrix.
    fn random_matrix(m: usize, kl: usize, ku: usize, border: usize, seed: u64) -> (Vec<Entry>, Vec<Vec<C64>>) {
        let mut dense = vec![vec![C64::new(0.0, 0.0); m]; m];
        let mut entries = Vec::new();
        let mut t = 0u64;
        for r in 0..m {
            for c in 0..m {
                let in_band = c + kl >= r && c <= r + ku;
                if !(in_band || c >= m - border) {
                    continue;
                }
                t += 2;
                if random(seed, t) < 0.0 && r != c {
                    continue;
                }
                let v = C64::new(random(seed, t + 1), random(seed ^ 7, t));
                dense[r][c] = v;
                entries.push((r, c, v));
            }
        }
        (entries, dense)
    }

    fn multiply(a: &[Vec<C64>], x: &[C64], transpose: bool) -> Vec<C64> {
        let m = x.len();
        (0..m)
            .map(|i| (0..m).map(|j| if transpose { a[j][i] } else { a[i][j] } * x[j]).sum())
            .collect()
    }

    /// Residuals `||A x - b|| <= C eps m ||A|| ||x||` over sizes, bands and borders.
    #[test]
    fn solves_band_plus_border_systems_to_rounding() {
        for (m, kl, ku, border) in [
            (1, 0, 0, 0),
            (5, 1, 1, 0),
            (30, 3, 3, 0),
            (40, 9, 9, 0),
            (40, 3, 9, 8),
            (25, 2, 2, 3),
            (12, 9, 9, 12),
            (60, 4, 2, 5),
        ] {
            let (entries, dense) = random_matrix(m, kl, ku, border, m as u64 * 31 + kl as u64);
            let lu = BandLu::factor(m, kl, ku, border, entries.into_iter()).unwrap();
            let b: Vec<C64> = (0..m)
                .map(|i| C64::new(random(3, i as u64), random(5, i as u64)))
                .collect();
            let norm_a = dense
                .iter()
                .map(|r| r.iter().map(|z| z.norm()).sum::<f64>())
                .fold(0.0, f64::max);
            for transpose in [false, true] {
                let mut x = b.clone();
                if transpose {
                    lu.solve_transpose(&mut x);
                } else {
                    lu.solve(&mut x);
                }
                let ax = multiply(&dense, &x, transpose);
                let residual = ax.iter().zip(&b).map(|(p, q)| (p - q).norm()).fold(0.0, f64::max);
                let scale = norm_a * x.iter().map(|z| z.norm()).fold(0.0, f64::max);
                assert!(
                    residual <= 100.0 * f64::EPSILON * m as f64 * scale,
                    "m {m} kl {kl} ku {ku} border {border} transpose {transpose}: residual {residual:e}, scale {scale:e}"
                );
            }
        }
    }

    #[test]
    fn a_singular_matrix_is_an_error() {
        let entries = vec![(0, 0, 1.0), (0, 1, 2.0), (1, 0, 2.0), (1, 1, 4.0)];
        assert!(BandLu::<f64>::factor(2, 1, 1, 0, entries.into_iter()).is_err());
    }
}
