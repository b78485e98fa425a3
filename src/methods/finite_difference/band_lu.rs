//! `P A = L U` with partial pivoting of a band matrix with a dense right border, in
//! the scheme of LAPACK's `gbtrf`/`gbtrs`, real or complex.
//!
//! The finite-difference operator is banded (`±2` or `±3` in the interior, up to
//! `±5` in fd4's ghost-closure rows at the ends); on a pinned base the deflated matrix
//! `B_ij = A_ij - s_i A_Nj` (module doc of [`super`]) adds a rank-one term whose
//! columns are those where the last row of `A` is non-zero, the last few: they are
//! stored as a dense border, so the factorisation is exact (no Sherman–Morrison
//! update, which would need the ill-conditioned leading block of `A` alone).
//!
//! The band is uniform only in its storage: each column keeps the last row it can
//! reach and each row the last column, updated as pivoting spreads fill, so the work
//! is that of the narrow interior stencil. The values of `A_0` and `A_1` are kept in
//! the band storage ([`BandPattern`], once per scheme), so a factorisation fills its
//! band in one pass; the tracking's inverse iteration solves with `A` and `A^T` in one
//! pair of interleaved sweeps ([`BandLu::solve_pair`]). faer's general
//! sparse LU spends most of its time on the symbolic reach of each column (the
//! simulation's band LU, `simulate::band_lu`, measured the same); the timings are in
//! the [`super`] module doc.
//!
//! The solves are chains of dependent operations, one row's result feeding the next
//! row: they keep each pivot's reciprocal `1 / u_kk` (computed once the pivot is
//! chosen; the multipliers `l = a (1 / u_kk)` use it too, as LAPACK's `getf2` does)
//! and multiply by it instead of dividing (a complex division is a chain of its own);
//! the back substitutions subtract their terms farthest first, so the value just
//! produced enters last, and the forward interchange keeps `x_k` in a register. The
//! results move in their last bits (`a (1 / u)` rounds twice). Measured on the 2-core
//! EPYC (`measure_tracking_kernels`, best of 20 runs, old and new alternated, load
//! ~1.5): the paired solve 0.75-0.86 of its old time (fd2 N = 6400: real 117 -> 96 us,
//! complex 178 -> 134 us), the factorisation real 1.02-1.04 (the reciprocal's
//! division), complex 0.95-0.97; `critical --method fd2` / `fd4` 0.95 / 0.97 of the
//! old task-clock single-threaded (6 alternated runs), 0.96 of the old wall time on
//! 2 threads (fd2 1.63 -> 1.57 s). Computing the reciprocal without using it for the
//! multipliers (after each column, or in a pass after the elimination) made the
//! factorisation 5-10% slower.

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

/// The positions and the values `A_0`, `A_1` of a matrix `A_0 + sigma A_1` in the band
/// storage of [`BandLu`], built once per scheme: a factorisation then fills its band
/// with one pass over these arrays (no zeroing, no per-entry index arithmetic), and
/// starts from the reach the positions alone determine.
#[derive(Debug, Clone)]
pub(crate) struct BandPattern {
    m: usize,
    kl: usize,
    ku: usize,
    split: usize,
    band0: Vec<f64>,
    band1: Vec<f64>,
    border0: Vec<f64>,
    border1: Vec<f64>,
    col_end: Vec<usize>,
    row_end: Vec<usize>,
}

impl BandPattern {
    /// The pattern of the entries `(row, col, a0, a1)` (repeated positions summed; a
    /// band entry must satisfy `row - kl <= col <= row + ku`), the last `border`
    /// columns dense.
    pub fn new(
        m: usize,
        kl: usize,
        ku: usize,
        border: usize,
        entries: impl Iterator<Item = (usize, usize, f64, f64)>,
    ) -> Self {
        let split = m - border.min(m);
        let width = 2 * kl + ku + 1;
        let nb = m - split;
        let mut p = BandPattern {
            m,
            kl,
            ku,
            split,
            band0: vec![0.0; m * width],
            band1: vec![0.0; m * width],
            border0: vec![0.0; m * nb],
            border1: vec![0.0; m * nb],
            col_end: (0..split).collect(),
            row_end: (0..m).map(|i| i.min(split.saturating_sub(1))).collect(),
        };
        for (r, c, a0, a1) in entries {
            if c >= split {
                p.border0[r * nb + c - split] += a0;
                p.border1[r * nb + c - split] += a1;
            } else {
                debug_assert!(c + kl >= r && c <= r + ku, "({r}, {c}) outside the band {kl}, {ku}");
                let k = r * width + c + kl - r;
                p.band0[k] += a0;
                p.band1[k] += a1;
                p.col_end[c] = p.col_end[c].max(r);
                p.row_end[r] = p.row_end[r].max(c);
            }
        }
        p
    }
}

/// The factors of an `m x m` matrix whose entries lie within `kl` sub- and `ku`
/// super-diagonals, except in the last `border` columns, which are dense.
#[derive(Debug, Clone)]
pub(crate) struct BandLu<T> {
    m: usize,
    kl: usize,
    /// First border column, `m - border`.
    split: usize,
    /// Band columns `< split`, row-major, `2 kl + ku + 1` per row; column `c` of row
    /// `i` at `i * width + c + kl - i`.
    band: Vec<T>,
    width: usize,
    /// Border columns `split ..`, row-major, `m - split` per row.
    border: Vec<T>,
    /// Row interchanged with row `k` at step `k`.
    pivots: Vec<usize>,
    /// `1 / u_kk`, the reciprocal of each pivot, computed once ([`Self::store_inverse_pivot`]):
    /// the multipliers `l = a (1 / u_kk)` and the solves' `x_k = s (1 / u_kk)` multiply
    /// instead of dividing inside their chains of dependent operations.
    inverse_pivots: Vec<T>,
    /// Last row that can be non-zero in band column `k` (the reach of `L`'s column).
    col_end: Vec<usize>,
    /// Last band column that can be non-zero in row `i` (the reach of `U`'s row).
    row_end: Vec<usize>,
}

impl<T: Scalar> BandLu<T> {
    fn nb(&self) -> usize {
        self.m - self.split
    }

    fn band_at(&self, i: usize, c: usize) -> usize {
        i * self.width + c + self.kl - i
    }

    /// Factorises the matrix with the given entries (`(row, col, value)`, repeated
    /// positions summed; a band entry must satisfy `row - kl <= col <= row + ku`).
    /// An exactly zero pivot is an error.
    #[cfg(test)]
    pub fn factor(
        m: usize,
        kl: usize,
        ku: usize,
        border: usize,
        entries: impl Iterator<Item = (usize, usize, T)>,
    ) -> Result<Self> {
        // The pattern's positions, then the values summed in the storage.
        let entries: Vec<(usize, usize, T)> = entries.collect();
        let pattern = BandPattern::new(m, kl, ku, border, entries.iter().map(|&(r, c, _)| (r, c, 0.0, 0.0)));
        let zeros = |len: usize| vec![T::ZERO; len];
        let mut lu = Self::filled(&pattern, zeros(pattern.band0.len()), zeros(pattern.border0.len()));
        let nb = lu.nb();
        for (r, c, v) in entries {
            if c >= lu.split {
                lu.border[r * nb + c - lu.split] = lu.border[r * nb + c - lu.split] + v;
            } else {
                let k = lu.band_at(r, c);
                lu.band[k] = lu.band[k] + v;
            }
        }
        lu.eliminate()?;
        Ok(lu)
    }

    /// Factorises `A_0 + sigma A_1 - shift I` of `pattern` (as [`Self::factor`] of its
    /// entries with the diagonal `-shift` added last, operation for operation).
    pub fn factor_shifted(pattern: &BandPattern, sigma: f64, shift: T) -> Result<Self> {
        let values = |a0: &[f64], a1: &[f64]| -> Vec<T> {
            a0.iter().zip(a1).map(|(&a0, &a1)| T::real(a0 + sigma * a1)).collect()
        };
        let mut lu = Self::filled(
            pattern,
            values(&pattern.band0, &pattern.band1),
            values(&pattern.border0, &pattern.border1),
        );
        let (w, kl, nb, split) = (lu.width, lu.kl, lu.nb(), lu.split);
        let minus = T::ZERO - shift;
        for i in 0..lu.m {
            if i < split {
                let k = i * w + kl;
                lu.band[k] = lu.band[k] + minus;
            } else {
                let k = i * nb + i - split;
                lu.border[k] = lu.border[k] + minus;
            }
        }
        lu.eliminate()?;
        Ok(lu)
    }

    /// The unfactored storage of `pattern` holding `band` and `border`.
    fn filled(pattern: &BandPattern, band: Vec<T>, border: Vec<T>) -> Self {
        let p = pattern;
        BandLu {
            m: p.m,
            kl: p.kl,
            split: p.split,
            band,
            width: 2 * p.kl + p.ku + 1,
            border,
            pivots: vec![0; p.m],
            inverse_pivots: vec![T::ZERO; p.m],
            col_end: p.col_end.clone(),
            row_end: p.row_end.clone(),
        }
    }

    fn eliminate(&mut self) -> Result<()> {
        self.eliminate_band()?;
        self.eliminate_border()
    }

    /// Stores `inverse = 1 / u_kk` (computed once the pivot is chosen, the
    /// multipliers `l = a (1 / u_kk)` use it) at the end of column `k`'s elimination,
    /// so that its check stays off the chain from one pivot to the next. A pivot whose
    /// reciprocal overflows (`|u_kk|` below `2^-1024 ~ 5.6e-309`, or `~1.6e-162`
    /// complex, where `|u_kk|^2` underflows: singular to working precision, the entries
    /// being `O(1)` or larger) is an error, as an exactly zero or non-finite pivot is.
    #[inline(always)]
    fn store_inverse_pivot(&mut self, k: usize, pivot: T, inverse: T) -> Result<()> {
        if !inverse.is_finite() {
            return Err(Error::LinearAlgebra(format!(
                "band LU: pivot {k} is {} (no finite reciprocal)",
                pivot.abs1()
            )));
        }
        self.inverse_pivots[k] = inverse;
        Ok(())
    }

    /// Gaussian elimination of the band columns, tracking the reach of the fill: the
    /// interior's columns by [`Self::eliminate_column_in_window`], monomorphised on the
    /// interior stencil's lower reach, the rest (the wide closure columns at the ends,
    /// or any other stencil) by [`Self::eliminate_column`]; both give the same bits.
    fn eliminate_band(&mut self) -> Result<()> {
        // The interior stencil: the middle column's lower reach in the unfactored pattern.
        let middle = self.split / 2;
        let interior_kl = if self.split > 0 {
            self.col_end[middle] - middle
        } else {
            0
        };
        match interior_kl {
            2 if self.kl + self.ku() >= 4 => self.eliminate_band_with::<2, 4>(),
            3 if self.kl + self.ku() >= 6 => self.eliminate_band_with::<3, 6>(),
            _ => (0..self.split).try_for_each(|k| self.eliminate_column(k)),
        }
    }

    /// The upper bandwidth of the storage, `width - 2 kl - 1`.
    fn ku(&self) -> usize {
        self.width - 2 * self.kl - 1
    }

    /// The band columns, each by the fixed window `KL` rows by `R` columns where it holds
    /// all of the column's work ([`Self::eliminate_column_in_window`]), by the general
    /// step elsewhere.
    fn eliminate_band_with<const KL: usize, const R: usize>(&mut self) -> Result<()> {
        for k in 0..self.split {
            let fits = self.col_end[k] == k + KL
                && k + R < self.split
                && self.row_end[k..=k + KL].iter().all(|&end| end <= k + R);
            if fits {
                self.eliminate_column_in_window::<KL, R>(k)?;
            } else {
                self.eliminate_column(k)?;
            }
        }
        Ok(())
    }

    /// [`Self::eliminate_column`] where column `k` reaches exactly `KL` rows down and
    /// rows `k ..= k + KL` reach at most `R` columns right (`R <= kl + ku`, `k + R <
    /// split`): the same operations on loops of fixed length, so that they unroll.
    /// The window's extra entries beyond a row's reach are `+0` in storage (no
    /// operation ever wrote them), and stay so: a swap exchanges two of them, and
    /// `x - l u` with `x = +0`, `u = +0` and a finite `l` is `+0` again (U's entries
    /// are never `-0`: they start as sums of `+0` and non-zero values, and a rounded
    /// difference is `-0` only from `-0` operands). The reach bookkeeping is the
    /// general step's, value for value.
    #[inline(always)]
    fn eliminate_column_in_window<const KL: usize, const R: usize>(&mut self, k: usize) -> Result<()> {
        let (w, kl, nb) = (self.width, self.kl, self.nb());
        let diagonal = k * w + kl;
        // (k + j, k) lies at diagonal + j (w - 1).
        let mut p = 0;
        let mut best = self.band[diagonal].abs1();
        for j in 1..=KL {
            let a = self.band[diagonal + j * (w - 1)].abs1();
            if a.total_cmp(&best) != std::cmp::Ordering::Less {
                (p, best) = (j, a);
            }
        }
        self.pivots[k] = k + p;
        let pivot = self.band[diagonal + p * (w - 1)];
        if pivot == T::ZERO || !pivot.is_finite() {
            return Err(Error::LinearAlgebra(format!("band LU: pivot {k} is {}", pivot.abs1())));
        }
        let inverse = T::real(1.0) / pivot;
        if p != 0 {
            // Rows k and k + p over columns k ..= k + R (beyond their reach both +0).
            let (a, b) = (diagonal, diagonal + p * (w - 1));
            let (upper, lower) = self.band.split_at_mut(b);
            let (row_k, row_p) = (&mut upper[a..a + R + 1], &mut lower[..R + 1]);
            for j in 0..=R {
                std::mem::swap(&mut row_k[j], &mut row_p[j]);
            }
            for c in 0..nb {
                self.border.swap(k * nb + c, (k + p) * nb + c);
            }
            let end_k = self.row_end[k];
            for c in k + 1..=k + R {
                if c <= end_k {
                    self.col_end[c] = self.col_end[c].max(k + p);
                }
            }
            self.row_end.swap(k, k + p);
        }
        let reach = self.row_end[k];
        let last = k + KL;
        let mut pivot_row = [T::ZERO; R];
        pivot_row.copy_from_slice(&self.band[diagonal + 1..diagonal + 1 + R]);
        for j in 1..=KL {
            // (k + j, k) and then (k + j, k + 1 ..= k + R).
            let at = diagonal + j * (w - 1);
            let l = self.band[at] * inverse;
            self.band[at] = l;
            if l == T::ZERO {
                continue;
            }
            let row: &mut [T; R] = (&mut self.band[at + 1..at + 1 + R]).try_into().expect("R entries");
            for (x, &u) in row.iter_mut().zip(&pivot_row) {
                *x = *x - l * u;
            }
            if nb > 0 {
                let i = k + j;
                let (upper, lower) = self.border.split_at_mut(i * nb);
                for (x, &u) in lower[..nb].iter_mut().zip(&upper[k * nb..k * nb + nb]) {
                    *x = *x - l * u;
                }
            }
            self.row_end[k + j] = self.row_end[k + j].max(reach);
        }
        for c in k + 1..=k + R {
            if c <= reach {
                self.col_end[c] = self.col_end[c].max(last);
            }
        }
        self.store_inverse_pivot(k, pivot, inverse)
    }

    /// Column `k` of the Gaussian elimination in general: the pivot among rows
    /// `k ..= col_end[k]`, the interchange, the multipliers and the update of the rows
    /// below over the pivot row's reach, and the reach of the fill.
    fn eliminate_column(&mut self, k: usize) -> Result<()> {
        let (w, kl, nb) = (self.width, self.kl, self.nb());
        {
            let last = self.col_end[k];
            // The last row of largest magnitude, as `Iterator::max_by` picks it.
            let mut p = k;
            let mut best = self.band[k * w + kl].abs1();
            for r in k + 1..=last {
                let a = self.band[r * w + k + kl - r].abs1();
                if a.total_cmp(&best) != std::cmp::Ordering::Less {
                    (p, best) = (r, a);
                }
            }
            self.pivots[k] = p;
            let pivot = self.band[p * w + k + kl - p];
            if pivot == T::ZERO || !pivot.is_finite() {
                return Err(Error::LinearAlgebra(format!("band LU: pivot {k} is {}", pivot.abs1())));
            }
            let inverse = T::real(1.0) / pivot;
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
            let len = reach - k;
            // Row k's entries right of the pivot, (k, k+1 ..= reach).
            let pivot_row = k * w + kl + 1;
            for i in k + 1..=last {
                let at_ik = i * w + k + kl - i;
                let l = self.band[at_ik] * inverse;
                self.band[at_ik] = l;
                if l == T::ZERO {
                    continue;
                }
                // (i, k+1 ..= reach) follow (i, k): rows i > k do not overlap row k's.
                let (upper, lower) = self.band.split_at_mut(at_ik + 1);
                let source = &upper[pivot_row..pivot_row + len];
                for (x, &u) in lower[..len].iter_mut().zip(source) {
                    *x = *x - l * u;
                }
                if nb > 0 {
                    let (upper, lower) = self.border.split_at_mut(i * nb);
                    for (x, &u) in lower[..nb].iter_mut().zip(&upper[k * nb..k * nb + nb]) {
                        *x = *x - l * u;
                    }
                }
                self.row_end[i] = self.row_end[i].max(reach);
            }
            for c in k + 1..=reach {
                self.col_end[c] = self.col_end[c].max(last);
            }
            self.store_inverse_pivot(k, pivot, inverse)
        }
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
            let inverse = T::real(1.0) / pivot;
            for i in k + 1..self.m {
                let l = self.border[i * nb + kc] * inverse;
                self.border[i * nb + kc] = l;
                for c in kc + 1..nb {
                    let u = self.border[k * nb + c];
                    let x = &mut self.border[i * nb + c];
                    *x = *x - l * u;
                }
            }
            self.store_inverse_pivot(k, pivot, inverse)?;
        }
        Ok(())
    }

    /// `x <- A^{-1} x`.
    pub fn solve(&self, x: &mut [T]) {
        for k in 0..self.m {
            self.forward(x, k);
        }
        for i in (0..self.m).rev() {
            self.backward(x, i);
        }
    }

    /// `x <- A^{-T} x` (the transpose, not the conjugate transpose).
    #[cfg(test)]
    pub fn solve_transpose(&self, x: &mut [T]) {
        for i in 0..self.m {
            self.forward_transpose(x, i);
        }
        for k in (0..self.m).rev() {
            self.backward_transpose(x, k);
        }
    }

    /// `v <- A^{-1} v` and `u <- A^{-T} u` in one pair of sweeps: each is
    /// [`Self::solve`] and [`Self::solve_transpose`] operation for operation (the same
    /// bits), interleaved so that the two chains of dependent operations overlap.
    pub fn solve_pair(&self, v: &mut [T], u: &mut [T]) {
        for k in 0..self.m {
            self.forward(v, k);
            self.forward_transpose(u, k);
        }
        for i in (0..self.m).rev() {
            self.backward(v, i);
            self.backward_transpose(u, i);
        }
    }

    /// Step `k` of `L^{-1} P`: the interchange, then column `k` of `L` (the band
    /// columns' multipliers lie at a stride of `width - 1` down the storage).
    // A manual swap: `x_k` stays in a register, `slice::swap` would re-read it.
    #[allow(clippy::manual_swap)]
    #[inline(always)]
    fn forward(&self, x: &mut [T], k: usize) {
        let (nb, split, w, kl) = (self.nb(), self.split, self.width, self.kl);
        // The interchange, `x_k` kept in a register (not re-read after the swap).
        let p = self.pivots[k];
        let xk = x[p];
        x[p] = x[k];
        x[k] = xk;
        if xk == T::ZERO {
            return;
        }
        if k < split {
            let end = self.col_end[k];
            let mut at = (k + 1) * w + k + kl - (k + 1);
            for xi in &mut x[k + 1..=end] {
                *xi = *xi - self.band[at] * xk;
                at += w - 1;
            }
        } else {
            for (i, xi) in x.iter_mut().enumerate().skip(k + 1) {
                *xi = *xi - self.border[i * nb + k - split] * xk;
            }
        }
    }

    /// Row `i` of `U`'s back substitution (its band part contiguous from the diagonal):
    /// `x_i = (x_i - sum_c u_ic x_c) (1 / u_ii)`, the terms subtracted farthest first,
    /// so that `x_{i+1}`, the value the previous row has just produced, enters last and
    /// the chain from one row to the next is one product, one difference and the
    /// reciprocal's product.
    #[inline(always)]
    fn backward(&self, x: &mut [T], i: usize) {
        let (m, nb, split, w, kl) = (self.m, self.nb(), self.split, self.width, self.kl);
        let mut s = x[i];
        if i >= split {
            let row = &self.border[i * nb..i * nb + nb];
            for (c, &a) in (i + 1..m).zip(&row[i + 1 - split..]).rev() {
                s = s - a * x[c];
            }
        } else {
            if nb > 0 {
                for (&a, &xc) in self.border[i * nb..i * nb + nb].iter().zip(&x[split..]).rev() {
                    s = s - a * xc;
                }
            }
            let end = self.row_end[i];
            let row = &self.band[i * w + kl + 1..i * w + kl + end - i + 1];
            for (&a, &xc) in row.iter().zip(&x[i + 1..=end]).rev() {
                s = s - a * xc;
            }
        }
        x[i] = s * self.inverse_pivots[i];
    }

    /// Step `i` of `U^{-T}`, by columns of `U^T` (rows of `U`).
    #[inline(always)]
    fn forward_transpose(&self, x: &mut [T], i: usize) {
        let (m, nb, split, w, kl) = (self.m, self.nb(), self.split, self.width, self.kl);
        let zi = x[i] * self.inverse_pivots[i];
        x[i] = zi;
        if zi == T::ZERO {
            return;
        }
        if i < split {
            let end = self.row_end[i];
            let row = &self.band[i * w + kl + 1..i * w + kl + end - i + 1];
            for (xc, &a) in x[i + 1..=end].iter_mut().zip(row) {
                *xc = *xc - a * zi;
            }
        }
        let from = split.max(i + 1);
        if from < m {
            let row = &self.border[i * nb + from - split..i * nb + nb];
            for (xc, &a) in x[from..].iter_mut().zip(row) {
                *xc = *xc - a * zi;
            }
        }
    }

    /// Step `k` of `P^T L^{-T}`, last first: column `k` of `L` (its terms farthest
    /// first, as in [`Self::backward`], `x_{k+1}` last), then the interchange.
    #[inline(always)]
    fn backward_transpose(&self, x: &mut [T], k: usize) {
        let (m, nb, split, w, kl) = (self.m, self.nb(), self.split, self.width, self.kl);
        let mut s = x[k];
        if k < split {
            // (k + j, k) lies at k w + kl + j (w - 1).
            let diagonal = k * w + kl;
            for j in (1..=self.col_end[k] - k).rev() {
                s = s - self.band[diagonal + j * (w - 1)] * x[k + j];
            }
        } else {
            for i in (k + 1..m).rev() {
                s = s - self.border[i * nb + k - split] * x[i];
            }
        }
        let p = self.pivots[k];
        x[k] = x[p];
        x[p] = s;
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

    /// The fused sweeps give the separate solves' results bit for bit.
    #[test]
    fn the_paired_solve_is_the_two_solves() {
        for (m, kl, ku, border) in [(30, 3, 3, 0), (40, 3, 9, 8), (60, 4, 2, 5)] {
            let (entries, _) = random_matrix(m, kl, ku, border, 17 + m as u64);
            let lu = BandLu::factor(m, kl, ku, border, entries.into_iter()).unwrap();
            let b: Vec<C64> = (0..m)
                .map(|i| C64::new(random(3, i as u64), random(5, i as u64)))
                .collect();
            let c: Vec<C64> = b.iter().rev().copied().collect();
            let (mut x, mut y) = (b.clone(), c.clone());
            lu.solve(&mut x);
            lu.solve_transpose(&mut y);
            let (mut v, mut u) = (b, c);
            lu.solve_pair(&mut v, &mut u);
            assert_eq!((x, y), (v, u), "m {m} kl {kl} ku {ku} border {border}");
        }
    }

    #[test]
    fn a_singular_matrix_is_an_error() {
        let entries = vec![(0, 0, 1.0), (0, 1, 2.0), (1, 0, 2.0), (1, 1, 4.0)];
        assert!(BandLu::<f64>::factor(2, 1, 1, 0, entries.into_iter()).is_err());
    }

    /// A pivot without a finite reciprocal (`1 / 1e-310` overflows; `|1e-200 i|^2`
    /// underflows to 0) is an error naming it, in the band and in the border.
    #[test]
    fn a_pivot_without_a_finite_reciprocal_is_an_error() {
        let real = vec![(0, 0, 1.0), (1, 1, 1e-310)];
        for border in [0, 1] {
            let error = BandLu::<f64>::factor(2, 1, 1, border, real.clone().into_iter()).unwrap_err();
            assert!(error.to_string().contains("pivot 1"), "border {border}: {error}");
        }
        let complex = vec![(0, 0, C64::new(0.0, 1e-200)), (1, 1, C64::new(1.0, 0.0))];
        let error = BandLu::<C64>::factor(2, 1, 1, 0, complex.into_iter()).unwrap_err();
        assert!(error.to_string().contains("pivot 0"), "{error}");
        // Just above the threshold (2^-1024) the reciprocal is finite: 2^-1020 and its
        // reciprocal are exact, so the solve is.
        let tiny = 2f64.powi(-1020);
        let lu = BandLu::<f64>::factor(1, 0, 0, 0, [(0, 0, tiny)].into_iter()).unwrap();
        let mut x = [3.0 * tiny];
        lu.solve(&mut x);
        assert_eq!(x, [3.0]);
    }
}
