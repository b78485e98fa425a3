//! Piecewise Taylor recursion for `Y' = (P + (1 - s) Q) Y` on `[0, s_end]`, in any jet
//! ring: the fundamental solutions of the distributed load, whose coefficient
//! `sigma (1 - s)` makes the fundamental matrix no longer one matrix exponential.
//!
//! # Scheme
//!
//! The coefficients are polynomial (linear) in `s`, so every solution is entire and its
//! Taylor series about any `s0` converges everywhere. On a step `[s0, s0 + h]`, with
//! `M(s0 + t) = M0 + t M1`, `M0 = P + (1 - s0) Q`, `M1 = -Q`, the coefficients
//! `d_k = c_k h^k` of `z(s0 + t) = sum c_k t^k` obey the three-term recursion
//!
//! ```text
//! d_{k+1} = (h M0 d_k + h^2 M1 d_{k-1}) / (k + 1),       z(s0 + h) = sum_k d_k,
//! ```
//!
//! two sparse matrix-vector products per term (the companion matrix and its compound
//! have 4 and 8 structurally non-zero entries). The system is first balanced by the
//! exact power-of-two similarity `S = diag(rho^w_i)` (weights 0..3 for `Y`, `i + j`
//! for the 2-form `e_i ^ e_j`), `rho ~ max(|eta|^(1/4), sigma^(1/2))`, which brings
//! every entry of the companion matrix to `O(rho)`; the step is `h = theta / ||M'||_1`
//! with [`THETA`] and [`TERMS`] terms (truncation `theta^(K+1)/(K+1)! < 2^-56`).
//!
//! # Why this scheme (measured)
//!
//! Test `measure_the_recursion_step` (tests/problems_shoot.rs, ignored) evaluates `D`
//! of the clamped/distributed problem at 20 points (sigma = 0, 50, 500, 2000; eta from
//! -1e6 to the leading eigenvalues) against the 256-bit reference. Worst relative error
//! of `D` and time per evaluation (plain complex numbers, this machine):
//!
//! | theta | terms | steps (sum) | worst rel. error | time |
//! |---|---|---|---|---|
//! | 0.5 | 16 | 2143 | 2.9e-13 | 104 us |
//! | 1 | 19 | 1074 | 8.7e-14 | 57 us |
//! | 2 | 25 | 540 | 2.4e-14 | 44 us |
//! | 4 | 34 | 273 | 3.0e-14 | 32 us |
//! | 8 | 48 | 140 | 3.1e-13 | 20 us |
//!
//! (the paper's one exponential: 18 us). Short steps accumulate more roundings; long
//! ones sum terms that peak at `e^theta/sqrt(2 pi theta)` times the result and cancel.
//! theta = 4 is the cheapest at the best level. The six leading eigenvalues of the
//! distributed load come out within 8.4e-16 relative of the reference (both bases,
//! sigma = 0..500, tests/problems_shoot.rs), at the rounding of `eta` itself; those of
//! the pinned base with the tip load (also through this recursion) within 5.2e-14
//! relative to `max(1, |eta|)` (the worst: 1.2e-13 absolute on `eta = -2.31` at sigma = 20,
//! beside the real crossing). Not built, so not measured: a Magnus scheme (commutators of the 6x6
//! compound per step), a global power series (one step; its terms would peak near
//! `e^(0.3 rho)` times the result, ~4 digits lost at `|eta| = 1e6`), a Chebyshev
//! representation of the fundamental matrix (a dense solve per evaluation).

use super::jet::Ring;
use crate::problem::{Error, Result};

/// Largest `h ||M'||_1` of one step.
pub const THETA: f64 = 4.0;
/// Taylor terms per step: `THETA^35 / 35! = 1.1e-19`.
pub const TERMS: usize = 34;

type Mat<T, const N: usize> = [[T; N]; N];

/// The balanced system `z' = (P' + (1 - s) Q') z`, kept as its structurally non-zero
/// entries.
pub struct Balanced<T, const N: usize> {
    /// `(i, j, p_ij)` for the non-zero entries of `P'`.
    p: Vec<(usize, usize, T)>,
    /// `(i, j, q_ij)` for the non-zero entries of `Q'`.
    q: Vec<(usize, usize, T)>,
    /// `S = diag(scale)`: `y_i = scale_i z_i`.
    pub scale: [f64; N],
    /// Steps of the uniform grid on `[0, 1]` (fewer on a shorter interval).
    pub steps_per_unit: usize,
    /// Taylor terms per step.
    pub terms: usize,
}

/// The result of one propagation.
pub struct Propagated<T, const N: usize> {
    /// The propagated columns in the original (unbalanced) variables.
    pub columns: Vec<[T; N]>,
    /// Largest `|y_i|` of the value part over the grid, per row, in original variables:
    /// the scale at which each component was rounded.
    pub largest: [f64; N],
    /// The same for the `d/d eta` part.
    pub largest_eta: [f64; N],
    /// Steps taken.
    pub steps: usize,
}

impl<T: Ring, const N: usize> Balanced<T, N> {
    /// Balances `P + (1 - s) Q` with `scale_i = 2^(p w_i)`, `2^p ~ rho`. The patterns
    /// mark the structurally non-zero entries of `P` and `Q` (a jet with zero value
    /// part may still carry a derivative, so values alone do not decide).
    /// The step bound is `h ||M'||_1 <= theta` with `terms` Taylor terms per step
    /// ([`THETA`], [`TERMS`] by default).
    #[allow(clippy::too_many_arguments)]
    pub fn with_step(
        p: &Mat<T, N>,
        q: &Mat<T, N>,
        p_pattern: &[[bool; N]; N],
        q_pattern: &[[bool; N]; N],
        weights: [i32; N],
        rho: f64,
        theta: f64,
        terms: usize,
    ) -> Result<Self> {
        let e = rho.max(1.0).log2().round() as i32;
        let scale = weights.map(|w| 2f64.powi(e * w));
        let mut ps = Vec::new();
        let mut qs = Vec::new();
        let mut norm = [0.0_f64; N];
        for i in 0..N {
            for j in 0..N {
                let f = scale[j] / scale[i];
                let (pij, qij) = (p[i][j].scale(f), q[i][j].scale(f));
                norm[j] += (pij + qij).value().norm().max(pij.value().norm());
                if p_pattern[i][j] {
                    ps.push((i, j, pij));
                }
                if q_pattern[i][j] {
                    qs.push((i, j, qij));
                }
            }
        }
        let norm = norm.iter().fold(0.0_f64, |a, &b| a.max(b));
        if !norm.is_finite() {
            return Err(Error::Overflow("non-finite entry in the companion matrix".into()));
        }
        let steps_per_unit = ((norm / theta).ceil() as usize).max(1);
        Ok(Balanced {
            p: ps,
            q: qs,
            scale,
            steps_per_unit,
            terms,
        })
    }

    /// `(M0 x, M1 x)` at `s0` for one vector, from the sparse entries.
    fn apply(&self, s0: f64, x: &[T; N], y: &[T; N], h: f64) -> [T; N] {
        let mut out = [T::zero(); N];
        let w = 1.0 - s0;
        for &(i, j, pij) in &self.p {
            out[i] = out[i] + (pij * x[j]).scale(h);
        }
        for &(i, j, qij) in &self.q {
            // h (1 - s0) Q x_k - h^2 Q x_{k-1}
            out[i] = out[i] + qij * (x[j].scale(h * w) - y[j].scale(h * h));
        }
        out
    }

    /// One step of length `h` from `s0`.
    fn step(&self, s0: f64, h: f64, z: &[T; N]) -> [T; N] {
        let mut sum = *z;
        let (mut prev, mut cur) = ([T::zero(); N], *z);
        for k in 0..self.terms {
            let mut next = self.apply(s0, &cur, &prev, h);
            let inv = 1.0 / (k + 1) as f64;
            for x in next.iter_mut() {
                *x = x.scale(inv);
            }
            for (s, x) in sum.iter_mut().zip(&next) {
                *s = *s + *x;
            }
            prev = cur;
            cur = next;
        }
        sum
    }

    /// Propagates `columns` (original variables, at `s = 0`) to `s_end`.
    pub fn propagate(&self, columns: &[[T; N]], s_end: f64) -> Result<Propagated<T, N>> {
        let steps = ((self.steps_per_unit as f64 * s_end).ceil() as usize).max(1);
        let h = s_end / steps as f64;
        let mut zs: Vec<[T; N]> = columns
            .iter()
            .map(|c| std::array::from_fn(|i| c[i].scale(1.0 / self.scale[i])))
            .collect();
        let mut largest = [0.0_f64; N];
        let mut largest_eta = [0.0_f64; N];
        let mut record = |zs: &[[T; N]]| {
            for z in zs {
                for i in 0..N {
                    largest[i] = largest[i].max(z[i].value().norm() * self.scale[i]);
                    largest_eta[i] = largest_eta[i].max(z[i].eta_part().norm() * self.scale[i]);
                }
            }
        };
        record(&zs);
        for n in 0..steps {
            let s0 = n as f64 * h;
            for z in zs.iter_mut() {
                *z = self.step(s0, h, z);
            }
            record(&zs);
        }
        let columns: Vec<[T; N]> = zs
            .iter()
            .map(|z| std::array::from_fn(|i| z[i].scale(self.scale[i])))
            .collect();
        if !columns.iter().flatten().all(|x| x.is_finite()) || !largest.iter().all(|x| x.is_finite()) {
            return Err(Error::Overflow(
                "fundamental solutions overflow double precision; |eta| this large is out of reach \
                 of the shooting method"
                    .into(),
            ));
        }
        Ok(Propagated {
            columns,
            largest,
            largest_eta,
            steps,
        })
    }
}
