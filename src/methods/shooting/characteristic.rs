//! The characteristic determinant `D(eta, sigma)` from the fundamental matrix.
//!
//! With `Y = (y, y', y'', y''')`, `y'''' + sigma y'' + eta y = 0` is `Y' = A Y`,
//! `A = [[0,1,0,0],[0,0,1,0],[0,0,0,1],[-eta,0,-sigma,0]]`, and `Phi = expm(A)` maps
//! `Y(0)` to `Y(1)`. The clamped conditions leave `Y(0) = c2 e2 + c3 e3` (0-based); the
//! free end `y''(1) = y'''(1) = 0` has a non-trivial solution iff
//! `D = Phi_22 Phi_33 - Phi_23 Phi_32 = 0`. `D` is entire in `eta`. Unlike a closed
//! form in the roots of `r^4 + sigma r^2 + eta = 0`, the fundamental matrix has no
//! trouble where roots coincide (at `eta = sigma^2/4`, at `eta = 0`).
//!
//! Three formulations:
//! - [`Formulation::ClosedForm`] (default): for the tip load, `D` in closed form in the
//!   roots of `r^4 + sigma r^2 + eta` ([`super::closed_form`]): a few complex `cosh`,
//!   ~1 us for `D` and `D_eta` against ~50-80 us for the exponential below (load 10
//!   on 2 cores), and more accurate (the exponential's eigenvalues were 1e-13 to
//!   6e-11 relative off the 256-bit reference, the closed form's are within a few
//!   eps). Near the roots' coincidence `eta = sigma^2/4`, and for the distributed
//!   load, it falls back to:
//! - [`Formulation::Compound`]: `D` is the `(23, 23)` entry of
//!   `expm(A^(2))`, with `A^(2)` the 6x6 second additive compound of `A`
//!   (`d/ds (u ^ v) = A u ^ v + u ^ A v`). It grows like `e^(r1 + r2)`, as `D` does.
//! - [`Formulation::FundamentalMatrix`]: the 2x2 minor of `expm(A)`. Both columns are
//!   dominated by the fastest exponential `e^(r1)`, so the minor cancels and loses
//!   about `e^(r1 - r2)` in relative accuracy. Measured against the 256-bit reference
//!   at `sigma = 37.7` on the negative real axis (where the eigenvalues are):
//!   relative error 4e-12 at `eta = -1e4`, 1e-3 at `-1e6`, none left at `-1e7`; the
//!   compound form stays at 6e-13, 6e-11, 1e-9. Kept to show that failure.
//!
//! # The other problems ([`Problem`])
//!
//! A pinned base `y(0) = y''(0) = 0` leaves `Y(0) = c1 e1 + c3 e3`, so the 2-form starts
//! from `e1 ^ e3` and `D = Phi_21 Phi_33 - Phi_23 Phi_31`, the `(23, 13)` entry of the
//! compound ([`free_start`]). The rigid rotation `y = s` (`Y = e0 s + e1`, `A e1 = e0`
//! and `A e0 = -eta e3`) solves the problem at `eta = 0` for every `sigma`, so
//! `D(0, sigma) = 0` identically. The distributed load `y'''' + sigma (1 - s) y'' + eta y = 0`
//! has `A(s) = P + (1 - s) Q`: no single exponential; the compound system (linear in
//! `A`, so also `P^(2) + (1 - s) Q^(2)`) is propagated by the piecewise Taylor
//! recursion of [`super::taylor`]. Every problem but the paper's takes that recursion
//! ([`uses_recursion`]); the paper's keeps its exponential, bit for bit.

use super::jet::Ring;
use super::taylor::Balanced;
use crate::problem::{Base, Error, Load, Problem, Result};
use num_complex::Complex64 as C64;

/// Norm bound on the scaled matrix before the Taylor series is summed.
const THETA: f64 = 0.5;
/// Taylor terms: `THETA^(M+1)/(M+1)! = 7e-19`, below double rounding.
const TAYLOR_TERMS: usize = 15;

type Mat<T, const N: usize> = [[T; N]; N];

/// How `D` is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Formulation {
    /// The tip load's closed form in the roots of `r^4 + sigma r^2 + eta`
    /// ([`super::closed_form`]) away from their coincidence, [`Formulation::Compound`]
    /// there and for the distributed load.
    #[default]
    ClosedForm,
    /// The 2x2 minor propagated as a 2-form (second compound matrix).
    Compound,
    /// The 2x2 minor of the 4x4 fundamental matrix (cancels at large |eta|).
    FundamentalMatrix,
}

fn matmul<T: Ring, const N: usize>(a: &Mat<T, N>, b: &Mat<T, N>) -> Mat<T, N> {
    let mut c = [[T::zero(); N]; N];
    for i in 0..N {
        for k in 0..N {
            let aik = a[i][k];
            for j in 0..N {
                c[i][j] = c[i][j] + aik * b[k][j];
            }
        }
    }
    c
}

fn identity<T: Ring, const N: usize>() -> Mat<T, N> {
    let mut m = [[T::zero(); N]; N];
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = T::one();
    }
    m
}

/// The number of squarings `expm` uses for a matrix of 1-norm `norm`.
fn squarings(norm: f64) -> i32 {
    if norm > THETA {
        (norm / THETA).log2().ceil() as i32
    } else {
        0
    }
}

/// `expm(A)` by scaling and squaring with a Taylor series, in any jet ring.
/// The number of squarings follows from the 1-norm of the value part.
pub fn expm<T: Ring, const N: usize>(a: &Mat<T, N>) -> Result<Mat<T, N>> {
    let norm = (0..N)
        .map(|j| (0..N).map(|i| a[i][j].value().norm()).sum::<f64>())
        .fold(0.0_f64, f64::max);
    if !norm.is_finite() {
        return Err(Error::Overflow("non-finite entry in the companion matrix".into()));
    }
    let s = squarings(norm);
    let factor = 0.5_f64.powi(s);
    let mut b = *a;
    for row in b.iter_mut() {
        for x in row.iter_mut() {
            *x = x.scale(factor);
        }
    }
    // Horner: I + B (I + B/2 (I + B/3 (...)))
    let mut e = identity::<T, N>();
    for k in (1..=TAYLOR_TERMS).rev() {
        let mut t = matmul(&b, &e);
        for row in t.iter_mut() {
            for x in row.iter_mut() {
                *x = x.scale(1.0 / k as f64);
            }
        }
        for (i, row) in t.iter_mut().enumerate() {
            row[i] = row[i] + T::one();
        }
        e = t;
    }
    for _ in 0..s {
        e = matmul(&e, &e);
    }
    if e.iter().flatten().all(|x| x.is_finite()) {
        Ok(e)
    } else {
        Err(Error::Overflow(format!(
            "fundamental matrix overflows double precision (||A||_1 = {norm:e}); \
             |eta| this large is out of reach of the shooting method"
        )))
    }
}

/// The companion matrix of `y'''' + sigma y'' + eta y = 0`.
fn companion<T: Ring>(eta: T, sigma: T) -> Mat<T, 4> {
    let (z, o) = (T::zero(), T::one());
    [[z, o, z, z], [z, z, o, z], [z, z, z, o], [z - eta, z, z - sigma, z]]
}

/// The eigenfunction of `L` for an eigenvalue `eta` at the points `s`, normalised to
/// `y(1) = 1`: `y(s) = [Phi(s) (c2 e2 + c3 e3)]_0` with `(c2, c3)` in the null space of
/// the free-end block of `Phi(1)` (the clamped end is built in). The 4x4 fundamental
/// matrix is accurate for the leading modes (|eta| up to ~1e4), where it is used.
pub fn eigenfunction(eta: C64, sigma: f64, s: &[f64]) -> Result<Vec<C64>> {
    let a = |scale: f64| {
        let mut m = companion(eta, C64::new(sigma, 0.0));
        for row in m.iter_mut() {
            for x in row.iter_mut() {
                *x *= scale;
            }
        }
        m
    };
    let phi = expm(&a(1.0))?;
    // Null vector of [[Phi22, Phi23], [Phi32, Phi33]]: take the better-scaled row.
    let (r0, r1) = ([phi[2][2], phi[2][3]], [phi[3][2], phi[3][3]]);
    let row = if r0[0].norm() + r0[1].norm() >= r1[0].norm() + r1[1].norm() {
        r0
    } else {
        r1
    };
    let (c2, c3) = (row[1], -row[0]);
    let mut y = Vec::with_capacity(s.len());
    for &si in s {
        let p = expm(&a(si))?;
        y.push(p[0][2] * c2 + p[0][3] * c3);
    }
    let tip = phi[0][2] * c2 + phi[0][3] * c3;
    if tip.norm() == 0.0 {
        return Err(Error::Overflow("eigenfunction vanishes at the tip".into()));
    }
    Ok(y.into_iter().map(|v| v / tip).collect())
}

/// Index pairs `i < j` of the 2-forms `e_i ^ e_j`, in the order used by the compound.
const PAIRS: [(usize, usize); 6] = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];

fn pair_index(i: usize, j: usize) -> usize {
    PAIRS.iter().position(|&p| p == (i, j)).expect("i < j < 4")
}

/// The second additive compound: `A^(2) (e_k ^ e_l) = A e_k ^ e_l + e_k ^ A e_l`.
fn second_compound<T: Ring>(a: &Mat<T, 4>) -> Mat<T, 6> {
    let mut c = [[T::zero(); 6]; 6];
    for (col, &(k, l)) in PAIRS.iter().enumerate() {
        for (m, row) in a.iter().enumerate() {
            // a_mk e_m ^ e_l and a_ml e_k ^ e_m, with e_p ^ e_q = -e_q ^ e_p.
            for (coef, p, q) in [(row[k], m, l), (row[l], k, m)] {
                if p < q {
                    let r = pair_index(p, q);
                    c[r][col] = c[r][col] + coef;
                } else if p > q {
                    let r = pair_index(q, p);
                    c[r][col] = c[r][col] - coef;
                }
            }
        }
    }
    c
}

/// The number of squarings `expm` takes for `D(eta, sigma)` in the compound form:
/// the rounding of `D` grows with it (each squaring adds a few eps relative), which
/// is why error estimates scale the rounding level by it (`accuracy`).
pub fn squarings_for(eta: C64, sigma: f64) -> i32 {
    let a = second_compound(&companion(eta, C64::new(sigma, 0.0)));
    let norm = (0..6)
        .map(|j| (0..6).map(|i| a[i][j].norm()).sum::<f64>())
        .fold(0.0_f64, f64::max);
    squarings(norm)
}

/// `D` as a jet, and the rounding level of its value: entries of the exponential
/// carry errors of a few eps times the largest entry it holds.
pub struct Determinant<T> {
    /// `D(eta, sigma)` with the derivatives the jet type `T` carries.
    pub d: T,
    /// Absolute rounding level of the value of `D`.
    pub roundoff: f64,
    /// The same for the `d/d eta` part of the jet.
    pub roundoff_eta: f64,
}

/// The 0-based components `(j, k)` of `Y(0) = (y, y', y'', y''')` left free by the base:
/// `y''(0), y'''(0)` when clamped (`y = y' = 0`), `y'(0), y'''(0)` when pinned
/// (`y = y'' = 0`). The free end always asks rows `(2, 3)` of `Y(1)` to vanish, so
/// `D = det [[Phi_2j, Phi_2k], [Phi_3j, Phi_3k]]`, the `(23, jk)` entry of the second
/// compound of `Phi`.
pub fn free_start(base: Base) -> (usize, usize) {
    match base {
        Base::Clamped => (2, 3),
        Base::Pinned => (1, 3),
    }
}

/// `D(eta, sigma)` of the paper's problem in the jet ring of the arguments (seed
/// `eta`, `sigma` as jets).
pub fn determinant<T: Ring>(eta: T, sigma: T, formulation: Formulation) -> Result<Determinant<T>> {
    determinant_for(Problem::PAPER, eta, sigma, formulation)
}

/// `D(eta, sigma)` of `problem`: one matrix exponential for the paper's problem, the
/// piecewise Taylor recursion ([`super::taylor`]) for the others ([`uses_recursion`]).
pub fn determinant_for<T: Ring>(
    problem: Problem,
    eta: T,
    sigma: T,
    formulation: Formulation,
) -> Result<Determinant<T>> {
    let closed = match (formulation, problem.load) {
        (Formulation::ClosedForm, Load::Tip) => super::closed_form::determinant(problem.base, eta, sigma),
        _ => None,
    };
    let (d, big, big_eta) = match closed {
        Some(found) => found,
        None if uses_recursion(problem) => integrated(problem, eta, sigma, formulation)?,
        None => constant_coefficient(problem.base, eta, sigma, formulation)?,
    };
    // Measured against the 256-bit reference: |D| at the exact Hopf point and
    // exceptional points is 0.5-1 eps * big; four times that is the noise level used.
    let roundoff = 4.0 * f64::EPSILON * big;
    let roundoff_eta = 4.0 * f64::EPSILON * big_eta;
    if !d.is_finite() || !roundoff.is_finite() {
        return Err(Error::Overflow("characteristic determinant overflows".into()));
    }
    Ok(Determinant {
        d,
        roundoff,
        roundoff_eta,
    })
}

fn largest(v: &mut dyn Iterator<Item = C64>) -> f64 {
    v.map(|x| x.norm()).fold(0.0_f64, f64::max)
}

/// `D`, and the largest entries (value and eta part) it was formed from, for
/// `y'''' + sigma y'' + eta y = 0`: `Phi = expm(A)`.
fn constant_coefficient<T: Ring>(base: Base, eta: T, sigma: T, formulation: Formulation) -> Result<(T, f64, f64)> {
    let a = companion(eta, sigma);
    let (j, k) = free_start(base);
    Ok(match formulation {
        Formulation::ClosedForm | Formulation::Compound => {
            let e = expm(&second_compound(&a))?;
            let big = largest(&mut e.iter().flatten().map(|x| x.value()));
            let big_eta = largest(&mut e.iter().flatten().map(|x| x.eta_part()));
            (e[5][pair_index(j, k)], big, big_eta)
        }
        Formulation::FundamentalMatrix => {
            let phi = expm(&a)?;
            let big = largest(&mut phi.iter().flatten().map(|x| x.value()));
            let big_eta = largest(&mut phi.iter().flatten().map(|x| x.eta_part()));
            (
                phi[2][j] * phi[3][k] - phi[2][k] * phi[3][j],
                big * big,
                2.0 * big * big_eta,
            )
        }
    })
}

/// The balancing radius `max(|eta|^(1/4), |sigma|^(1/2), 1)`: the size of the roots
/// of `r^4 + sigma r^2 + eta`.
fn radius<T: Ring>(eta: T, sigma: T) -> f64 {
    eta.value().norm().powf(0.25).max(sigma.value().norm().sqrt()).max(1.0)
}

/// `P` and `Q` of `A(s) = P + (1 - s) Q`: for the distributed load `P` is the companion
/// matrix without the load and `Q` holds the load's `-sigma` in place `(3, 2)`
/// (`y'''' + sigma (1 - s) y'' + eta y = 0`); for the tip load `P` is the whole
/// companion matrix and `Q = 0`.
fn parts<T: Ring>(load: Load, eta: T, sigma: T) -> (Mat<T, 4>, Mat<T, 4>) {
    let mut q = [[T::zero(); 4]; 4];
    match load {
        Load::Tip => (companion(eta, sigma), q),
        Load::Distributed => {
            q[3][2] = T::zero() - sigma;
            (companion(eta, T::zero()), q)
        }
    }
}

/// Which entries of a matrix can be non-zero (probed at `eta = 1 + i`, `sigma = 1`,
/// where no structural entry vanishes; a jet with zero value may carry a derivative).
fn pattern<const N: usize>(m: &Mat<C64, N>) -> [[bool; N]; N] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[i][j] != C64::new(0.0, 0.0)))
}

fn probe(load: Load) -> (Mat<C64, 4>, Mat<C64, 4>) {
    parts(load, C64::new(1.0, 1.0), C64::new(1.0, 0.0))
}

/// The balanced 4x4 system of `load` (also used for eigenfunctions).
pub(crate) fn system<T: Ring>(load: Load, eta: T, sigma: T) -> Result<Balanced<T, 4>> {
    let (p, q) = parts(load, eta, sigma);
    let (pp, pq) = probe(load);
    let (theta, terms) = (super::taylor::THETA, super::taylor::TERMS);
    Balanced::with_step(
        &p,
        &q,
        &pattern(&pp),
        &pattern(&pq),
        [0, 1, 2, 3],
        radius(eta, sigma),
        theta,
        terms,
    )
}

/// The balanced compound (2-form) system of `load`, weights `i + j`.
fn compound_system<T: Ring>(load: Load, eta: T, sigma: T, theta: f64, terms: usize) -> Result<Balanced<T, 6>> {
    let (p, q) = parts(load, eta, sigma);
    let (pp, pq) = probe(load);
    let (pp, pq) = (pattern(&second_compound(&pp)), pattern(&second_compound(&pq)));
    let weights = PAIRS.map(|(a, b)| (a + b) as i32);
    let (p, q) = (second_compound(&p), second_compound(&q));
    Balanced::with_step(&p, &q, &pp, &pq, weights, radius(eta, sigma), theta, terms)
}

/// `D` of `problem` by the recursion (compound form) with the step bound `theta` and
/// `terms` Taylor terms per step in place of the defaults, and the steps taken: the
/// measurements behind the choices in [`super::taylor`].
#[doc(hidden)]
pub fn integrated_determinant_with(
    problem: Problem,
    eta: C64,
    sigma: f64,
    theta: f64,
    terms: usize,
) -> Result<(C64, usize)> {
    let (j, k) = free_start(problem.base);
    let out = compound_system(problem.load, eta, C64::new(sigma, 0.0), theta, terms)?
        .propagate(&[unit(pair_index(j, k))], 1.0)?;
    Ok((out.columns[0][5], out.steps))
}

/// The unit vector `e_i`.
fn unit<T: Ring, const N: usize>(i: usize) -> [T; N] {
    std::array::from_fn(|m| if m == i { T::one() } else { T::zero() })
}

fn max_of(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |a, &b| a.max(b))
}

/// `D` by the piecewise Taylor recursion: the 2-form `e_j ^ e_k` propagated by the
/// compound system (or the two columns by the 4x4 one). Returns `D` and the scale of
/// its rounding (value and eta part): the largest component met on the way, and
/// `|eta D_eta|`, the change of `D` under a relative perturbation `eps` of the
/// coefficients, which each product of the recursion makes (measured against the
/// 256-bit reference: `|delta D|` up to 8 eps `|eta D_eta|` where the components stay
/// far below it, at the leading eigenvalues of the distributed load at sigma = 500-2000).
fn integrated<T: Ring>(problem: Problem, eta: T, sigma: T, formulation: Formulation) -> Result<(T, f64, f64)> {
    let (j, k) = free_start(problem.base);
    let (theta, terms) = (super::taylor::THETA, super::taylor::TERMS);
    let (d, big, big_eta) = match formulation {
        Formulation::ClosedForm | Formulation::Compound => {
            let out =
                compound_system(problem.load, eta, sigma, theta, terms)?.propagate(&[unit(pair_index(j, k))], 1.0)?;
            (out.columns[0][5], max_of(&out.largest), max_of(&out.largest_eta))
        }
        Formulation::FundamentalMatrix => {
            let out = system(problem.load, eta, sigma)?.propagate(&[unit(j), unit(k)], 1.0)?;
            let (u, v) = (out.columns[0], out.columns[1]);
            let (big, big_eta) = (max_of(&out.largest), max_of(&out.largest_eta));
            (u[2] * v[3] - v[2] * u[3], big * big, 2.0 * big * big_eta)
        }
    };
    let backward = eta.value().norm() * d.eta_part().norm();
    Ok((d, big + backward, big_eta))
}

/// The steps the recursion takes on `[0, 1]` for `load` at `(eta, sigma)` (compound form).
pub fn steps_for(load: Load, eta: C64, sigma: f64) -> Result<usize> {
    let (theta, terms) = (super::taylor::THETA, super::taylor::TERMS);
    Ok(compound_system(load, eta, C64::new(sigma, 0.0), theta, terms)?.steps_per_unit)
}

/// Whether `D` of `problem` is formed by the recursion rather than one matrix
/// exponential: every problem but the paper's. The distributed load needs it; for the
/// pinned base with the tip load the exponential's rounding is not covered by its
/// `roundoff` (measured against the 256-bit reference at sigma = 500, eta = 5.32e4:
/// `|delta D|` = 71 roundoff with 17 squarings, where the recursion stays within
/// 2 eps `|eta D_eta|`), so it takes the recursion too. The paper's problem keeps its
/// exponential (its estimates are covered, tests/error_estimates.rs).
pub fn uses_recursion(problem: Problem) -> bool {
    !problem.is_paper()
}

/// The factor by which the rounding of `D` at `(eta, sigma)` may exceed its
/// [`Determinant::roundoff`] in an eigenvalue estimate (`accuracy`): the matrix
/// exponential's squarings plus one, each squaring adding a few eps relative; for
/// the recursion `sqrt(steps) + 1`, the growth of independent roundings over the
/// steps (measured: `|delta D|` at most 2 roundoff at the leading eigenvalues of the
/// three other problems, sigma = 20-2000, where `sqrt(steps) + 1` is 3.2-9).
///
/// Where the closed form of the tip load applies ([`super::closed_form`], the default
/// formulation) the factor is 1: its rounding scale already carries the roots'
/// rounding, and measured against the 256-bit reference (38 points per sigma at
/// sigma = 0-1e4, both bases, the leading 8 eigenvalues and random points of the
/// enclosure) `|delta D|` stays below 0.37 of it.
pub fn amplification_for(problem: Problem, eta: C64, sigma: f64) -> f64 {
    if problem.load == Load::Tip && super::closed_form::closed_form_applies(eta, sigma) {
        1.0
    } else if uses_recursion(problem) {
        steps_for(problem.load, eta, sigma).map_or(f64::INFINITY, |n| (n as f64).sqrt() + 1.0)
    } else {
        squarings_for(eta, sigma) as f64 + 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::super::jet::Jet2;
    use super::*;

    /// At sigma = 0 the determinant has the closed form
    /// D = (1 + cos k cosh k)/2 with eta = -k^4 (cantilever).
    #[test]
    fn determinant_at_zero_force_is_the_cantilever_closed_form() {
        for &k in &[0.7_f64, 1.875, 3.1, 4.69, 6.0, 12.0] {
            let eta = C64::new(-k.powi(4), 0.0);
            let det = determinant(eta, C64::new(0.0, 0.0), Formulation::Compound).unwrap();
            let closed = 0.5 * (1.0 + k.cos() * k.cosh());
            // The determinant's own rounding estimate must cover the true error.
            assert!(
                (det.d - closed).norm() <= det.roundoff,
                "k = {k}: {} vs {closed} (roundoff {:e})",
                det.d,
                det.roundoff
            );
        }
    }

    /// Both formulations agree where the minor does not cancel; far out on the
    /// negative real axis the naive one has lost every digit while the compound one
    /// keeps most. Truth: the independent 256-bit implementation in `reference`.
    #[test]
    fn compound_keeps_digits_where_the_fundamental_matrix_minor_cancels() {
        let sigma = 37.7;
        let eval = |eta: C64| {
            let truth = crate::reference::determinant(eta, sigma, 256).unwrap().d;
            let a = determinant(eta, C64::new(sigma, 0.0), Formulation::Compound).unwrap();
            let b = determinant(eta, C64::new(sigma, 0.0), Formulation::FundamentalMatrix).unwrap();
            (truth, a, b)
        };
        let (truth, a, b) = eval(C64::new(-50.0, 180.0));
        assert!((a.d - truth).norm() <= a.roundoff);
        assert!((b.d - truth).norm() <= b.roundoff);
        let (truth, a, b) = eval(C64::new(-1.0e7, 0.0));
        assert!(
            (a.d - truth).norm() <= a.roundoff,
            "the rounding estimate covers the error"
        );
        assert!(
            (a.d - truth).norm() <= 1e-6 * truth.norm(),
            "compound keeps 6 digits at eta = -1e7"
        );
        assert!((b.d - truth).norm() >= truth.norm(), "the 4x4 minor has no digit left");
    }

    /// The distributed load's two formulations (the propagated 2-form and the minor of
    /// two propagated columns) agree with the 256-bit reference within their own
    /// rounding levels, on both bases, where the minor does not cancel.
    #[test]
    fn both_formulations_of_the_recursion_meet_the_reference() {
        for base in [Base::Clamped, Base::Pinned] {
            let problem = Problem::new(base, Load::Distributed);
            for (eta, sigma) in [(C64::new(-50.0, 80.0), 30.0), (C64::new(-900.0, 0.0), 120.0)] {
                let truth = crate::reference::determinant_for(problem, eta, sigma, 256).unwrap().d;
                for f in [Formulation::Compound, Formulation::FundamentalMatrix] {
                    let d = determinant_for(problem, eta, C64::new(sigma, 0.0), f).unwrap();
                    assert!(
                        (d.d - truth).norm() <= d.roundoff,
                        "{base:?} {f:?} eta {eta}: {} vs {truth} (roundoff {:e})",
                        d.d,
                        d.roundoff
                    );
                }
            }
        }
    }

    /// The jet derivatives agree with central difference quotients of the value.
    #[test]
    fn jet_derivatives_match_difference_quotients() {
        let (eta, sigma) = (C64::new(3.0, 190.0), 37.0);
        let j = determinant(Jet2::eta(eta), Jet2::sigma(C64::new(sigma, 0.0)), Formulation::Compound)
            .unwrap()
            .d;
        let f = |e: C64, s: f64| determinant(e, C64::new(s, 0.0), Formulation::Compound).unwrap().d;
        let h = 1e-4;
        let de = (f(eta + h, sigma) - f(eta - h, sigma)) / (2.0 * h);
        let ds = (f(eta, sigma + h) - f(eta, sigma - h)) / (2.0 * h);
        // Second difference: truncation ~h^2, cancellation ~eps/h^2.
        let h2 = 1e-2;
        let dee = (f(eta + h2, sigma) - 2.0 * f(eta, sigma) + f(eta - h2, sigma)) / (h2 * h2);
        let des = (f(eta + h2, sigma + h2) - f(eta + h2, sigma - h2) - f(eta - h2, sigma + h2)
            + f(eta - h2, sigma - h2))
            / (4.0 * h2 * h2);
        assert!((j.c[1] - de).norm() < 1e-6 * j.c[1].norm());
        assert!((j.c[2] - ds).norm() < 1e-6 * j.c[2].norm());
        assert!((2.0 * j.c[3] - dee).norm() < 1e-3 * dee.norm());
        assert!((j.c[4] - des).norm() < 1e-3 * des.norm());
    }
}
