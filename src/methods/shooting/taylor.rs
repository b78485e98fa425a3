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
//!
//! # Cost, bit for bit
//!
//! Six of the compound's eight entries of `P'` are balanced ones, `+-2^k`: they scale
//! the jet (`Ring::real_constant`), and `h 2^k` is folded into one scaling, where a
//! jet product cost 3 (first-order jets) to 21 (second-order) complex products; the
//! load's `-sigma` in `Q'` is real too for a jet in `eta` alone. The terms rotate through
//! three buffers in place, and `|y_i|` is compared by its square, `hypot` taken once.
//! Every sum is the former one to the bit (compared on 4800 random `(eta, sigma)`, all
//! four problems, every jet type), and `shoot/spectrum_distributed_1e4` takes 0.58-0.69
//! of its former time (2026-12-23, load 7; 156-198 ms against 261 ms at load 2). Not done: stopping a step's sum early. The
//! last term to change a bit of the sum is mostly the 21st-25th of 34, but a stop that
//! keeps every bit must bound the rest below half an ulp of the smallest part of the
//! sum (an imaginary part near zero, a derivative): such a test stopped half the
//! steps, at the 28th-34th term, and cost more than it saved; a stop on the size of the
//! sum moves the last bits of `D`.

use super::jet::Ring;
use crate::problem::{Error, Result};
use num_complex::Complex64 as C64;

/// Largest `h ||M'||_1` of one step.
pub const THETA: f64 = 4.0;
/// Taylor terms per step: `THETA^35 / 35! = 1.1e-19`.
pub const TERMS: usize = 34;

type Mat<T, const N: usize> = [[T; N]; N];

/// A structurally non-zero entry of the balanced system.
#[derive(Clone, Copy)]
enum Coef<T> {
    /// A real constant (value real, every derivative zero): applied by scaling, which
    /// is the jet product to the bit at a fraction of its cost.
    Real(f64),
    /// Any other entry (it carries `eta` or `sigma`): the full jet product.
    Jet(T),
}

impl<T: Ring> Coef<T> {
    fn of(x: T) -> Self {
        x.real_constant().map_or(Coef::Jet(x), Coef::Real)
    }
}

/// An entry of `P'` prepared for one step length `h`: `h p_ij x_j` either as one
/// scaling by `h p_ij` (exact when `p_ij` is a power of two, as the balanced constants
/// of the companion matrix are, so the same bits as scaling by `p_ij` then `h`),
/// or as `(p_ij x_j) h`.
#[derive(Clone, Copy)]
enum Stepped<T> {
    /// `x_j` scaled by `h p_ij` (exact product).
    Scaled(f64),
    /// `x_j` scaled by `p_ij`, then by `h`.
    Real(f64),
    /// `(p_ij x_j)` scaled by `h`.
    Jet(T),
}

/// Whether `x` is `+-2^k` (a normal number with an empty mantissa): multiplying by
/// it is exact barring overflow and underflow.
fn power_of_two(x: f64) -> bool {
    x.is_normal() && x.to_bits() & ((1u64 << 52) - 1) == 0
}

/// The balanced system `z' = (P' + (1 - s) Q') z`, kept as its structurally non-zero
/// entries.
pub struct Balanced<T, const N: usize> {
    /// `(i, j, p_ij)` for the non-zero entries of `P'`.
    p: Vec<(usize, usize, Coef<T>)>,
    /// `(i, j, q_ij)` for the non-zero entries of `Q'`.
    q: Vec<(usize, usize, Coef<T>)>,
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

/// The largest `|z|` met by one component, compared by `|z|^2` with the modulus
/// (`hypot`) taken once at the end rather than at every step (`hypot` was a tenth of
/// the recursion's profile); compared by `hypot` itself where `|z|^2` would overflow
/// (`|z| > 1e154`) or lose digits (`|z| < 1e-150`). Like `f64::max`, NaN is passed over.
#[derive(Clone, Copy)]
enum Largest {
    /// Nothing seen yet.
    None,
    /// The largest `|z|` is below `2^-500`: its modulus.
    Tiny(f64),
    /// `|z|^2` and `z`.
    Square(f64, C64),
    /// The largest `|z|^2` overflows: its modulus.
    Huge(f64),
}

/// `2^-1000`: squares above it carry their full precision.
const SMALLEST_SQUARE: f64 = 9.332636185032189e-302;

impl Largest {
    fn see(&mut self, z: C64) {
        let square = z.norm_sqr();
        if square.is_finite() && square >= SMALLEST_SQUARE {
            match *self {
                Largest::Square(s, _) if s >= square => {}
                Largest::Huge(_) => {}
                _ => *self = Largest::Square(square, z),
            }
        } else if !square.is_nan() {
            let modulus = z.norm();
            let tiny = square.is_finite();
            match *self {
                Largest::None => {
                    *self = if tiny {
                        Largest::Tiny(modulus)
                    } else {
                        Largest::Huge(modulus)
                    }
                }
                Largest::Tiny(m) if tiny && modulus > m => *self = Largest::Tiny(modulus),
                Largest::Huge(m) if !tiny && modulus > m => *self = Largest::Huge(modulus),
                Largest::Tiny(_) | Largest::Square(..) if !tiny => *self = Largest::Huge(modulus),
                _ => {}
            }
        }
    }
    fn norm(self) -> f64 {
        match self {
            Largest::None => 0.0,
            Largest::Tiny(m) | Largest::Huge(m) => m,
            Largest::Square(_, z) => z.norm(),
        }
    }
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
                    ps.push((i, j, Coef::of(pij)));
                }
                if q_pattern[i][j] {
                    qs.push((i, j, Coef::of(qij)));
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

    /// The entries of `P'` prepared for steps of length `h`.
    fn stepped(&self, h: f64) -> Vec<(usize, usize, Stepped<T>)> {
        self.p
            .iter()
            .map(|&(i, j, c)| {
                let c = match c {
                    Coef::Real(r) if power_of_two(r) && (r * h).is_normal() => Stepped::Scaled(r * h),
                    Coef::Real(r) => Stepped::Real(r),
                    Coef::Jet(x) => Stepped::Jet(x),
                };
                (i, j, c)
            })
            .collect()
    }

    /// `next = h M0 x + h^2 M1 y` at `s0` (`M0 = P' + (1 - s0) Q'`, `M1 = -Q'`) from the
    /// sparse entries, `p` prepared by [`Balanced::stepped`] for this `h`.
    #[allow(clippy::too_many_arguments)]
    fn apply(
        &self,
        p: &[(usize, usize, Stepped<T>)],
        h: f64,
        hw: f64,
        hh: f64,
        x: &[T; N],
        y: &[T; N],
        next: &mut [T; N],
    ) {
        *next = [T::zero(); N];
        for &(i, j, c) in p {
            let t = match c {
                Stepped::Scaled(rh) => x[j].scale(rh),
                Stepped::Real(r) => x[j].scale(r).scale(h),
                Stepped::Jet(pij) => (pij * x[j]).scale(h),
            };
            next[i] = next[i] + t;
        }
        for &(i, j, c) in &self.q {
            // h (1 - s0) Q x_k - h^2 Q x_{k-1}
            let d = x[j].scale(hw) - y[j].scale(hh);
            let t = match c {
                Coef::Real(r) => d.scale(r),
                Coef::Jet(qij) => qij * d,
            };
            next[i] = next[i] + t;
        }
    }

    /// One step of length `h` from `s0`, in place: `z <- sum_k d_k`.
    fn step(&self, p: &[(usize, usize, Stepped<T>)], s0: f64, h: f64, z: &mut [T; N]) {
        let (hw, hh) = (h * (1.0 - s0), h * h);
        // d_k, d_(k-1), d_(k+1) rotate through three buffers (no copies).
        let mut d = [*z, [T::zero(); N], [T::zero(); N]];
        for k in 0..self.terms {
            let [a, b, c] = &mut d;
            let (cur, prev, next) = match k % 3 {
                0 => (&*a, &*c, b),
                1 => (&*b, &*a, c),
                _ => (&*c, &*b, a),
            };
            self.apply(p, h, hw, hh, cur, prev, next);
            let inv = 1.0 / (k + 1) as f64;
            for (s, x) in z.iter_mut().zip(next.iter_mut()) {
                *x = x.scale(inv);
                *s = *s + *x;
            }
        }
    }

    /// Propagates `columns` (original variables, at `s = 0`) to `s_end`.
    pub fn propagate(&self, columns: &[[T; N]], s_end: f64) -> Result<Propagated<T, N>> {
        let steps = ((self.steps_per_unit as f64 * s_end).ceil() as usize).max(1);
        let h = s_end / steps as f64;
        let p = self.stepped(h);
        let mut zs: Vec<[T; N]> = columns
            .iter()
            .map(|c| std::array::from_fn(|i| c[i].scale(1.0 / self.scale[i])))
            .collect();
        let mut largest = [Largest::None; N];
        let mut largest_eta = [Largest::None; N];
        let mut record = |zs: &[[T; N]]| {
            for z in zs {
                for i in 0..N {
                    largest[i].see(z[i].value());
                    largest_eta[i].see(z[i].eta_part());
                }
            }
        };
        record(&zs);
        for n in 0..steps {
            let s0 = n as f64 * h;
            for z in zs.iter_mut() {
                self.step(&p, s0, h, z);
            }
            record(&zs);
        }
        // The scales are powers of two: the largest modulus scaled is the largest scaled modulus.
        let largest: [f64; N] = std::array::from_fn(|i| largest[i].norm() * self.scale[i]);
        let largest_eta: [f64; N] = std::array::from_fn(|i| largest_eta[i].norm() * self.scale[i]);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// `Largest` keeps the largest modulus of what it saw, as the running `max` of
    /// `hypot` did, also past `|z| = 1e154` where `|z|^2` overflows, and passes NaN over.
    #[test]
    fn largest_is_the_running_maximum_of_the_modulus() {
        let mut seed = 7u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for decades in [1.0, 30.0, 320.0, 600.0] {
            let mut largest = Largest::None;
            let mut max = 0.0_f64;
            for _ in 0..500 {
                let z = C64::new(next(), next()) * 10f64.powf(decades * next());
                largest.see(z);
                max = max.max(z.norm());
                assert_eq!(largest.norm(), max, "decades {decades}");
            }
            largest.see(C64::new(f64::NAN, 1.0));
            assert_eq!(largest.norm(), max);
        }
        let mut big = Largest::None;
        big.see(C64::new(1e200, 0.0));
        big.see(C64::new(3e200, 1e200));
        big.see(C64::new(1.0, 0.0));
        assert_eq!(big.norm(), C64::new(3e200, 1e200).norm());
        assert_eq!(Largest::None.norm(), 0.0);
        let mut small = Largest::None;
        small.see(C64::new(1e-170, 0.0));
        small.see(C64::new(0.0, 3e-165));
        small.see(C64::new(0.0, 0.0));
        assert_eq!(small.norm(), 3e-165);
    }

    /// Powers of two, and only they, are recognised (scaling by them is exact).
    #[test]
    fn powers_of_two_are_recognised() {
        for x in [1.0, 0.5, -4.0, 2f64.powi(-60), 2f64.powi(300)] {
            assert!(power_of_two(x), "{x}");
        }
        for x in [3.0, -0.75, 0.0, f64::INFINITY, f64::NAN, 1e-310, 1.0 + f64::EPSILON] {
            assert!(!power_of_two(x), "{x}");
        }
    }
}
