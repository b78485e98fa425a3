//! Chebyshev collocation (`cheb`) and the textbook collocation on the four problems of
//! issue 12 (clamped or pinned base, tip or distributed follower load).
//!
//! References: at sigma = 0 the closed forms of the free beam (cantilever
//! `1 + cos k cosh k = 0`, pinned-free `tan k = tanh k`, `eta = -k^4`, and the pinned
//! base's rigid rotation `eta = 0`); for the pinned base under a tip load at sigma > 0
//! the characteristic determinant of the exponential solutions (constant
//! coefficients, written out here); elsewhere cheb at two resolutions, and the
//! textbook collocation (an independent construction: assembled `D^k`, boundary rows,
//! QZ) at its best N.

use follower::methods::chebyshev::{Chebyshev, DEFAULT_N};
use follower::methods::shooting::cantilever_wavenumbers;
use follower::methods::textbook::Textbook;
use follower::problem::{Base, Load, Problem};
use follower::{Method, C64};
use std::f64::consts::PI;

/// Roots of the pinned-free frequency equation `tan k = tanh k`, written
/// `sin k cosh k - cos k sinh k = 0` and divided by `cosh k`:
/// `f(k) = sin k - cos k tanh k`, by Newton from `(j + 1/4) pi` (the root lies within
/// `e^{-2k}` of it).
fn pinned_wavenumbers(count: usize) -> Vec<f64> {
    (1..=count)
        .map(|j| {
            let mut k = (j as f64 + 0.25) * PI;
            for _ in 0..50 {
                let f = k.sin() - k.cos() * k.tanh();
                let df = k.cos() + k.sin() * k.tanh() - k.cos() / k.cosh().powi(2);
                let step = f / df;
                k -= step;
                if step.abs() < 1e-16 * k {
                    break;
                }
            }
            k
        })
        .collect()
}

fn pinned(load: Load) -> Problem {
    Problem::new(Base::Pinned, load)
}

/// `max(1, max_k |eta_k|)` over a listed spectrum: the scale the rigid mode's
/// rounding is measured against (as in `spectrum::rigid_mode_index`).
fn scale(values: &[C64]) -> f64 {
    values.iter().map(|z| z.norm()).fold(1.0, f64::max)
}

/// At sigma = 0 both loads vanish: the clamped base is the cantilever, the pinned
/// base the pinned-free beam plus the rigid rotation. Bound 1e-12 relative: cheb's
/// floor at N = 24 is `~ eps |eta_j / eta_1|` (module doc), ~1e-14 for these modes.
#[test]
fn cheb_at_sigma_zero_reproduces_the_free_beams() {
    for problem in Problem::ALL {
        let c = Chebyshev::for_problem(problem, DEFAULT_N).unwrap();
        let s = c.spectrum(0.0, 5).unwrap();
        let mut values = s.eigenvalues.clone();
        let wavenumbers = if problem.has_rigid_mode() {
            let k = s.rigid_mode().expect("pinned base: the rigid mode is listed");
            assert_eq!(k, 0, "{problem}: eta = 0 leads at sigma = 0: {values:?}");
            assert!(values[0].norm() < 1e-12, "{problem}: rigid mode {}", values[0]);
            values.remove(0);
            pinned_wavenumbers(4)
        } else {
            assert_eq!(s.rigid_mode(), None);
            cantilever_wavenumbers(5)
        };
        for (z, k) in values.iter().zip(&wavenumbers) {
            let exact = -k.powi(4);
            assert_eq!(z.im, 0.0, "{problem}: real spectrum at sigma = 0: {z}");
            assert!((z.re - exact).abs() < 1e-12 * exact.abs(), "{problem}: {z} vs {exact}");
        }
    }
}

/// The characteristic determinant of the pinned base under a tip load: `y = sum c_k
/// e^{l_k s}` with `l^4 + sigma l^2 + eta = 0`, and the four conditions
/// `y(0) = y''(0) = y''(1) = y'''(1) = 0` as a 4x4 determinant (complex, by
/// Gaussian elimination with partial pivoting). Valid for `eta != 0` and
/// `sigma^2 != 4 eta` (distinct roots).
fn pinned_tip_determinant(eta: C64, sigma: f64) -> C64 {
    let disc = (C64::new(sigma * sigma, 0.0) - 4.0 * eta).sqrt();
    let squares = [(-sigma + disc) / 2.0, (-sigma - disc) / 2.0];
    let roots: Vec<C64> = squares.iter().flat_map(|q| [q.sqrt(), -q.sqrt()]).collect();
    let mut m: Vec<Vec<C64>> = (0..4)
        .map(|row| {
            roots
                .iter()
                .map(|&l| match row {
                    0 => C64::new(1.0, 0.0),
                    1 => l * l,
                    2 => l * l * l.exp(),
                    _ => l * l * l * l.exp(),
                })
                .collect()
        })
        .collect();
    let mut det = C64::new(1.0, 0.0);
    for col in 0..4 {
        let pivot = (col..4)
            .max_by(|&a, &b| m[a][col].norm().total_cmp(&m[b][col].norm()))
            .unwrap();
        if pivot != col {
            m.swap(pivot, col);
            det = -det;
        }
        det *= m[col][col];
        let pivot_row = m[col].clone();
        for row in m.iter_mut().skip(col + 1) {
            let f = row[col] / pivot_row[col];
            for (x, p) in row.iter_mut().zip(&pivot_row).skip(col) {
                *x -= f * p;
            }
        }
    }
    det
}

/// Newton (secant derivative) on the determinant from cheb's value. The
/// determinant's rounding is `~ eps max|entry|^4`, so the root is known to
/// `~ 1e-13 |eta|` here (sigma <= 100, `|l| <= 12`); the bound 1e-10 relative is
/// far above that and far below a wrong eigenvalue.
#[test]
fn cheb_on_a_pinned_tip_loaded_filament_matches_the_exponential_determinant() {
    let c = Chebyshev::for_problem(pinned(Load::Tip), DEFAULT_N).unwrap();
    for sigma in [5.0, 20.0, 37.7, 60.0, 100.0] {
        let s = c.spectrum(sigma, 6).unwrap();
        let rigid = s.rigid_mode().expect("rigid mode listed");
        for (k, &z) in s.eigenvalues.iter().enumerate() {
            if k == rigid || z.im < 0.0 {
                continue;
            }
            let mut eta = z;
            for _ in 0..30 {
                let h = 1e-7 * eta.norm().max(1.0);
                let d = pinned_tip_determinant(eta, sigma);
                let slope =
                    (pinned_tip_determinant(eta + h, sigma) - pinned_tip_determinant(eta - h, sigma)) / (2.0 * h);
                let step = d / slope;
                eta -= step;
                if step.norm() < 1e-15 * eta.norm() {
                    break;
                }
            }
            let err = (z - eta).norm() / eta.norm();
            assert!(err < 1e-10, "sigma = {sigma}: cheb {z} vs determinant {eta}: {err:e}");
        }
    }
}

/// Two resolutions agree to the floor. The floor of the inverted problem with shift
/// `tau` (0 clamped, `sigma^2/2 + 100` pinned) is `~ eps |eta - tau|^2 / d`, `d` the
/// distance from `tau` to the spectrum (module doc): at most ~1e-13 of the spectrum's
/// scale for sigma <= 150. Bound 1e-11 of the scale, and 1e-9 relative to `|eta|`
/// itself for the non-rigid values (cheb's trust test admits 1e-6).
#[test]
fn cheb_at_two_resolutions_agrees_to_the_floor_on_every_problem() {
    for problem in Problem::ALL {
        let coarse = Chebyshev::for_problem(problem, DEFAULT_N).unwrap();
        let fine = Chebyshev::for_problem(problem, 60).unwrap();
        for sigma in [20.0, 50.0, 100.0, 150.0] {
            let a = coarse.spectrum(sigma, 6).unwrap().eigenvalues;
            let b = fine.spectrum(sigma, 6).unwrap().eigenvalues;
            let sc = scale(&b);
            for (x, y) in a.iter().zip(&b) {
                let d = (x - y).norm();
                assert!(d <= 1e-11 * sc, "{problem}, sigma = {sigma}: {x} vs {y} (scale {sc})");
                if y.norm() > 1e-6 * sc {
                    assert!(d <= 1e-9 * y.norm(), "{problem}, sigma = {sigma}: {x} vs {y}");
                }
            }
        }
    }
}

/// The rigid rotation `y = s`: listed (found by `Spectrum::rigid_mode`) at every
/// sigma, at the rounding level `~ eps tau` (1e-12 of the scale allows 1e3 times
/// that), and followed by `eigenvalue_near` with `d eta/d sigma = 0` (its
/// eigenvector does not see sigma). Absent for a clamped base.
#[test]
fn the_pinned_base_lists_its_rigid_mode_at_the_rounding_level() {
    for problem in Problem::ALL {
        let c = Chebyshev::for_problem(problem, DEFAULT_N).unwrap();
        for sigma in [0.0, 10.0, 37.7, 100.0, 200.0] {
            let s = c.spectrum(sigma, 6).unwrap();
            if !problem.has_rigid_mode() {
                assert_eq!(s.rigid_mode(), None, "{problem}, sigma = {sigma}");
                continue;
            }
            let k = s
                .rigid_mode()
                .unwrap_or_else(|| panic!("{problem}, sigma = {sigma}: {:?}", s.eigenvalues));
            let sc = scale(&s.eigenvalues);
            assert!(
                s.eigenvalues[k].norm() <= 1e-12 * sc,
                "{problem}, sigma = {sigma}: {}",
                s.eigenvalues[k]
            );
            let t = c.eigenvalue_near(sigma, C64::new(0.0, 0.0)).unwrap();
            assert!(t.eta.norm() <= 1e-12 * sc, "{problem}, sigma = {sigma}: near {}", t.eta);
            assert!(
                t.deta_dsigma.norm() <= 1e-10,
                "{problem}, sigma = {sigma}: eta' {}",
                t.deta_dsigma
            );
        }
    }
}

/// `d eta/d sigma` from the left and right eigenvectors (`A1 = -diag(a) J2`) against
/// the centred quotient `q(h)`: truncation `~ |q(h) - q(2h)| / 3`, rounding
/// `~ delta / h` with `delta = 1e-13 |eta|` (the floor of the values differenced).
#[test]
fn cheb_derivative_in_sigma_matches_a_centred_difference_on_every_problem() {
    for problem in Problem::ALL {
        let c = Chebyshev::for_problem(problem, DEFAULT_N).unwrap();
        for sigma in [10.0, 37.7, 100.0] {
            let s = c.spectrum(sigma, 6).unwrap();
            for (k, &z) in s.eigenvalues.iter().enumerate() {
                if Some(k) == s.rigid_mode() || z.im < 0.0 {
                    continue;
                }
                let t = c.eigenvalue_near(sigma, z).unwrap();
                let at = |x: f64| c.eigenvalue_near(x, t.eta).unwrap().eta;
                let h = 1e-3;
                let q = |h: f64| (at(sigma + h) - at(sigma - h)) / (2.0 * h);
                let (q1, q2) = (q(h), q(2.0 * h));
                let bound = 2.0 * (q1 - q2).norm() / 3.0 + 1e-13 * t.eta.norm().max(1.0) / h;
                let err = (t.deta_dsigma - q1).norm();
                assert!(
                    err <= bound,
                    "{problem}, sigma = {sigma}, eta = {}: eta' = {} vs q = {q1} (bound {bound:e})",
                    t.eta,
                    t.deta_dsigma
                );
            }
        }
    }
}

/// cheb's default N resolves at least 6 eigenvalues on the paper's range for every
/// problem (the module doc lists what it resolves: at least 8).
#[test]
fn cheb_default_resolution_resolves_six_eigenvalues_on_zero_to_two_hundred() {
    for problem in Problem::ALL {
        let c = Chebyshev::for_problem(problem, DEFAULT_N).unwrap();
        for k in 0..=40 {
            let sigma = 5.0 * k as f64;
            assert!(c.spectrum(sigma, 6).is_ok(), "{problem}, sigma = {sigma}");
        }
    }
}

/// The textbook collocation (assembled `D^k`, rows replaced: `y''(0)` for a pinned
/// base, `diag(1 - s) D2` for the distributed load) at its best N = 22 against cheb
/// at N = 40 (floor ~1e-13). Bound: `1e-7 |eta|` for the textbook's truncation at
/// N = 22 (measured up to 4e-8 on the fourth value at sigma = 100, so this is a
/// measured margin of 2.5, not a derivation) plus `100 eps ||A||_F`
/// (`Method::rounding_level`) for the QZ's absolute backward error on the assembled
/// `D^4`, which is what the rigid mode and the values near 0 see (~1e-6 at sigma = 20).
#[test]
fn textbook_at_its_best_n_agrees_with_cheb_on_every_problem() {
    for problem in Problem::ALL {
        let c = Chebyshev::for_problem(problem, 40).unwrap();
        let t = Textbook::for_problem(problem, 22).unwrap();
        for sigma in [0.0, 20.0, 50.0, 100.0] {
            let a = t.spectrum(sigma, 4).unwrap();
            let b = c.spectrum(sigma, 4).unwrap();
            let rounding = t.rounding_level(sigma).unwrap();
            for (x, y) in a.eigenvalues.iter().zip(&b.eigenvalues) {
                let d = (x - y).norm();
                assert!(
                    d <= 1e-7 * y.norm() + 100.0 * rounding,
                    "{problem}, sigma = {sigma}: textbook {x} vs cheb {y} (rounding {rounding:e})"
                );
            }
            assert_eq!(a.rigid_mode(), b.rigid_mode(), "{problem}, sigma = {sigma}");
        }
    }
}
