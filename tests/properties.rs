//! Properties over random follower forces (quickcheck): conjugate symmetry of every
//! method's spectrum, D vanishing at the matrix methods' eigenvalues, and the
//! finite-difference error falling as N grows.

use follower::methods::shooting::Shooting;
use follower::methods::MethodKind;
use follower::{Method, C64};
use quickcheck::{QuickCheck, TestResult};

/// A follower force in [0, 200] from a random integer.
fn sigma_of(x: u16) -> f64 {
    200.0 * x as f64 / u16::MAX as f64
}

fn qc(tests: u64) -> QuickCheck {
    QuickCheck::new().tests(tests).max_tests(10 * tests)
}

#[test]
fn every_spectrum_is_closed_under_conjugation() {
    fn prop(x: u16) -> TestResult {
        let sigma = sigma_of(x);
        for kind in MethodKind::ALL {
            let s = kind.build(None).unwrap().spectrum(sigma, 6).unwrap();
            for z in s.eigenvalues.iter().filter(|z| z.im != 0.0) {
                let partner = s.eigenvalues.iter().any(|w| (w - z.conj()).norm() <= 1e-12 * z.norm());
                // The last entry may be the first half of a pair cut by the count.
                let last = s.eigenvalues.last() == Some(z);
                if !partner && !last {
                    return TestResult::error(format!("{kind} at sigma = {sigma}: {z} has no conjugate"));
                }
            }
        }
        TestResult::passed()
    }
    qc(12).quickcheck(prop as fn(u16) -> TestResult);
}

#[test]
fn characteristic_determinant_vanishes_at_matrix_eigenvalues() {
    // The Newton step |D/D_eta| is the distance to the nearest zero of D to first
    // order; it must be within each method's accuracy at its default resolution.
    fn prop(x: u16) -> TestResult {
        let sigma = sigma_of(x);
        let sh = Shooting::default();
        // Tolerances: ten times the worst relative distance measured over the four
        // leading eigenvalues on sigma = 0.37, 2.37, ..., 200 at the default resolutions
        // (2026-12-15): cheb 1.1e-12 (the floor eps |eta_4 / eta_1|), fd4 1.9e-9, fd2 7.5e-6.
        for (kind, tol) in [
            (MethodKind::Cheb, 1e-11),
            (MethodKind::Fd4, 2e-8),
            (MethodKind::Fd2, 8e-5),
        ] {
            let s = kind.build(None).unwrap().spectrum(sigma, 4).unwrap();
            for &eta in &s.eigenvalues {
                let d = sh.sample(eta, sigma).unwrap();
                let distance = (d.d / d.d_eta).norm();
                if distance > tol * eta.norm().max(1.0) {
                    return TestResult::error(format!(
                        "{kind} at sigma = {sigma}: eta = {eta} is {distance:e} from a zero of D"
                    ));
                }
            }
        }
        TestResult::passed()
    }
    qc(12).quickcheck(prop as fn(u16) -> TestResult);
}

#[test]
fn finite_difference_error_falls_as_n_grows() {
    fn prop(x: u16, n: u8) -> TestResult {
        let sigma = sigma_of(x);
        let n1 = 40 + n as usize; // 40..295, then doubled
        let truth = Shooting::default().spectrum(sigma, 1).unwrap().eigenvalues[0];
        for kind in [MethodKind::Fd2, MethodKind::Fd4] {
            let err = |n: usize| -> f64 {
                let s = kind.build(Some(n)).unwrap().spectrum(sigma, 1).unwrap();
                (s.eigenvalues[0] - truth).norm()
            };
            let (e1, e2) = (err(n1), err(2 * n1));
            // Past the roundoff floor the error no longer falls: stop at 1e-11 relative.
            if e2 >= e1 && e1 > 1e-11 * truth.norm() {
                return TestResult::error(format!(
                    "{kind} at sigma = {sigma}: error {e1:e} at N = {n1}, {e2:e} at N = {}",
                    2 * n1
                ));
            }
        }
        TestResult::passed()
    }
    qc(10).quickcheck(prop as fn(u16, u8) -> TestResult);
}

#[test]
fn determinant_is_real_on_the_real_axis_and_conjugate_symmetric() {
    fn prop(x: u16, re: i16, im: i16) -> bool {
        let sigma = sigma_of(x);
        let eta = C64::new(re as f64 / 10.0, im as f64 / 10.0);
        let sh = Shooting::default();
        let a = sh.sample(eta, sigma).unwrap();
        let b = sh.sample(eta.conj(), sigma).unwrap();
        (a.d - b.d.conj()).norm() <= a.roundoff + b.roundoff
    }
    qc(50).quickcheck(prop as fn(u16, i16, i16) -> bool);
}
