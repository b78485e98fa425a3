//! Claims of the module docs, each against a closed form, the 256-bit reference, or an
//! independent route (the Gram matrix of the right eigenfunctions alone).

use super::eigenfunction::{self, Eigenfunction, Side};
use super::pseudospectra::{self, leading_eigenvalues, Compressed, Options};
use super::*;
use crate::methods::chebyshev::Chebyshev;
use crate::methods::shooting::cantilever_wavenumbers;
use crate::methods::Method;
use crate::stats::line_fit;

fn nearest(values: &[C64], z: C64) -> C64 {
    *values
        .iter()
        .min_by(|a, b| (*a - z).norm().total_cmp(&(*b - z).norm()))
        .unwrap()
}

fn sigma0() -> f64 {
    crate::viscoelastic::ViscousCritical::from_references().unwrap().sigma0
}

/// At sigma = 0 L is self-adjoint (psi = phi, real): kappa = 1 exactly, for the
/// cantilever modes eta = -k^4, 1 + cos k cosh k = 0.
#[test]
fn kappa_is_one_where_l_is_self_adjoint() {
    for k in cantilever_wavenumbers(6) {
        let kappa = condition_number(0.0, C64::new(-k.powi(4), 0.0)).unwrap();
        assert!((kappa - 1.0).abs() < 1e-12, "k = {k}: kappa = {kappa}");
    }
}

/// `d eta/d sigma = int psi (-phi'') / int psi phi` at both Hopf points equals the
/// reference's `a + b i = -D_sigma / D_eta` (256-bit): the adjoint eigenfunction and
/// the pairing `int psi phi` in kappa's denominator are right.
#[test]
fn adjoint_pairing_reproduces_the_reference_deta_dsigma() {
    for h in crate::reference::embedded().unwrap().hopf {
        let eta = C64::new(0.0, h.omega.approx);
        let c = conditioning(h.sigma.approx, eta).unwrap();
        let expected = C64::new(h.a.approx, h.b.approx);
        assert!(
            (c.deta_dsigma - expected).norm() < 1e-11 * expected.norm(),
            "sigma = {}: {} vs {expected}",
            h.sigma.approx,
            c.deta_dsigma
        );
    }
}

/// kappa ~ C |sigma - sigma_ep|^(-1/2) approaching each exceptional point from the
/// real side (the two merging eigenvalues form a Jordan block in the limit).
#[test]
fn kappa_blows_up_like_the_inverse_square_root_at_each_exceptional_point() {
    for ep in crate::reference::embedded().unwrap().exceptional {
        let (s, e) = (ep.sigma.approx, ep.eta.approx);
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for d in [1e-2, 1e-3, 1e-4, 1e-5] {
            let (values, _) = leading_eigenvalues(s - d, 8).unwrap();
            let kappa = condition_number(s - d, nearest(&values, C64::new(e, 0.0))).unwrap();
            x.push(f64::log10(d));
            y.push(kappa.log10());
        }
        let fit = line_fit(&x, &y).unwrap();
        assert!((fit.slope + 0.5).abs() < 0.05, "sigma_ep = {s}: exponent {}", fit.slope);
        assert!(y[3] > 2.5, "sigma_ep = {s}: kappa {} at 1e-5", 10f64.powf(y[3]));
    }
}

/// kappa from the adjoint eigenfunction equals the condition number within the span
/// of the K leading right eigenfunctions, `sqrt(G_jj (G^-1)_jj)` (no adjoint used),
/// which rises to it as K grows: an independent route through the Gram matrix.
#[test]
fn kappa_agrees_with_the_gram_matrix_of_the_right_eigenfunctions() {
    for sigma in [sigma0(), 20.05, 127.0, 1000.0] {
        let (values, _) = leading_eigenvalues(sigma, 30).unwrap();
        let (k12, k30) = (
            Compressed::new(sigma, &values[..12])
                .unwrap()
                .compressed_kappa()
                .unwrap(),
            Compressed::new(sigma, &values).unwrap().compressed_kappa().unwrap(),
        );
        for j in 0..4 {
            let kappa = condition_number(sigma, values[j]).unwrap();
            assert!(k12[j] <= k30[j] * (1.0 + 1e-10) && k30[j] <= kappa * (1.0 + 1e-10));
            assert!(
                (k30[j] - kappa).abs() < 1e-4 * kappa,
                "sigma {sigma}, j {j}: {} vs {kappa}",
                k30[j]
            );
        }
    }
}

/// Halving the quadrature panels leaves kappa unchanged to rounding, up to sigma = 1e4.
#[test]
fn quadrature_is_converged() {
    for sigma in [0.0, sigma0(), 1e4] {
        let (values, _) = leading_eigenvalues(sigma, 8).unwrap();
        for &eta in &values {
            let a = conditioning_with(sigma, eta, None).unwrap();
            let b = conditioning_with(sigma, eta, Some(a.nodes / 8)).unwrap();
            assert!((a.kappa - b.kappa).abs() < 1e-12 * a.kappa, "sigma {sigma}, eta {eta}");
        }
    }
}

/// At sigma = 1e4 (|eta| ~ 2.5e7) the scaled exponentials stay bounded: at the leading
/// pair (2.4803e7 +- 9636i, issue 11; cheb's value polished by the 256-bit reference)
/// the boundary conditions hold to rounding and kappa is finite and moderate.
#[test]
fn large_sigma_is_stable() {
    let (values, _) = leading_eigenvalues(1e4, 4).unwrap();
    assert!((values[0].re - 2.4803e7).abs() < 1e3 && (values[0].im.abs() - 9636.0).abs() < 1.0);
    let opts = crate::reference::ReferenceOptions::default();
    let r = crate::reference::eigenvalue(1e4, values[0], &opts).unwrap();
    let exact = C64::new(r.re.approx, r.im.approx);
    let c = conditioning(1e4, exact).unwrap();
    assert!(c.boundary_residual < 1e-10 && (1.0..10.0).contains(&c.kappa), "{c:?}");
}

/// A number that is not an eigenvalue is refused with the name `eta`.
#[test]
fn a_non_eigenvalue_is_refused() {
    let k = cantilever_wavenumbers(1)[0];
    let e = condition_number(0.0, C64::new(-k.powi(4) * (1.0 + 1e-5), 0.0)).unwrap_err();
    assert!(matches!(e, Error::InvalidText { name: "eta", .. }), "{e}");
    assert!(condition_number(f64::NAN, C64::new(-1.0, 0.0)).is_err());
    assert!(condition_number(1.0, C64::new(f64::INFINITY, 0.0)).is_err());
}

/// The repeated-root fallback spans solutions of the ODE: at `eta = 0` (r = 0 twice)
/// and `eta = sigma^2/4` (two double roots) the function from the null vector solves
/// `y'''' + sigma y'' + eta y = 0` to rounding and is not zero.
#[test]
fn repeated_roots_still_give_solutions_of_the_ode() {
    for (sigma, eta) in [(10.0, 0.0), (10.0, 25.0), (10.0, 25.0 + 1e-9), (400.0, 40000.0)] {
        let eta = C64::new(eta, 0.0);
        let f = Eigenfunction::new(sigma, eta, Side::Right).unwrap();
        let scale: f64 = (0..=10).map(|i| f.eval(i as f64 / 10.0, 0).norm()).fold(0.0, f64::max);
        assert!(scale > 1e-3, "sigma {sigma}, eta {eta}: zero function");
        for i in 0..=10 {
            let s = i as f64 / 10.0;
            let ode = f.eval(s, 4) + sigma * f.eval(s, 2) + eta * f.eval(s, 0);
            let size = f.eval(s, 4).norm() + sigma * f.eval(s, 2).norm() + eta.norm() * scale + scale;
            assert!(ode.norm() < 1e-13 * size, "sigma {sigma}, eta {eta}, s {s}: {ode}");
        }
    }
}

/// A simple eigenvalue's floor is ~ kappa eps |eta| (a backward-stable solver): cheb's
/// Hopf eigenvalue at sigma0 (N = 32) is within 100 kappa eps |eta| of i omega0.
#[test]
fn the_simple_eigenvalue_floor_is_kappa_eps() {
    let c = crate::viscoelastic::ViscousCritical::from_references().unwrap();
    let eta = C64::new(0.0, c.omega0);
    let kappa = condition_number(c.sigma0, eta).unwrap();
    let s = Chebyshev::new(32).unwrap().spectrum(c.sigma0, 4).unwrap();
    let error = (nearest(&s.eigenvalues, eta) - eta).norm();
    assert!(
        error <= 100.0 * kappa * f64::EPSILON * c.omega0,
        "error {error:e}, kappa {kappa}"
    );
}

/// At an exceptional point itself the double eigenvalue is found only to ~ sqrt(eps):
/// cheb (N = 24) at each sigma_ep misses the reference eta_ep by far more than a simple
/// eigenvalue's floor, and by no more than a few hundred sqrt(eps) |eta|.
#[test]
fn the_exceptional_point_floor_is_a_square_root_of_eps() {
    for ep in crate::reference::embedded().unwrap().exceptional {
        let (s, e) = (ep.sigma.approx, C64::new(ep.eta.approx, 0.0));
        let values = Chebyshev::new(24).unwrap().spectrum(s, 6).unwrap().eigenvalues;
        let error = (nearest(&values, e) - e).norm() / e.norm();
        assert!(
            error > 1e4 * f64::EPSILON && error < 300.0 * f64::EPSILON.sqrt(),
            "sigma_ep {s}: {error:e}"
        );
    }
}

/// sigma = 0: L is normal, G = I, and sigma_min(z) = dist(z, spectrum) exactly.
#[test]
fn pseudospectra_of_the_self_adjoint_case_are_distances() {
    let options = Options {
        count: 8,
        points: 11,
        window: None,
    };
    let p = pseudospectra::compute(0.0, &options).unwrap();
    let exact: Vec<f64> = cantilever_wavenumbers(8).iter().map(|k| -k.powi(4)).collect();
    for (j, &y) in p.im.iter().enumerate() {
        for (i, &x) in p.re.iter().enumerate() {
            let d = exact
                .iter()
                .map(|&e| C64::new(x - e, y).norm())
                .fold(f64::INFINITY, f64::min);
            let got = 10f64.powf(p.log10_sigma_min[j][i]);
            assert!((got - d).abs() < 1e-10 * d.max(1.0), "z = {x} + {y}i: {got} vs {d}");
        }
    }
}

/// sigma_min vanishes at the eigenvalues, never exceeds the distance to one (the
/// eigenfunction is a test function), and near eta_j is |z - eta_j| / kappa_j.
#[test]
fn sigma_min_is_bounded_by_the_distance_and_set_by_kappa() {
    for sigma in [sigma0(), 20.05, 127.8] {
        let (values, _) = leading_eigenvalues(sigma, 16).unwrap();
        let c = Compressed::new(sigma, &values).unwrap();
        for &eta in &values[..4] {
            assert!(c.sigma_min(eta).unwrap() < 1e-9 * eta.norm());
            let kappa = condition_number(sigma, eta).unwrap();
            let h = 1e-6 * eta.norm();
            let near = c.sigma_min(eta + h).unwrap() * kappa / h;
            assert!((near - 1.0).abs() < 0.02, "sigma {sigma}, eta {eta}: {near}");
        }
        let w = pseudospectra::default_window(&values);
        for i in 0..15 {
            for j in 0..15 {
                let z = C64::new(
                    w.re.0 + (w.re.1 - w.re.0) * i as f64 / 14.0,
                    w.im.0 + (w.im.1 - w.im.0) * j as f64 / 14.0,
                );
                let d = values.iter().map(|e| (z - e).norm()).fold(f64::INFINITY, f64::min);
                assert!(c.sigma_min(z).unwrap() <= d * (1.0 + 1e-9), "z = {z}");
            }
        }
    }
}

/// The pseudospectra do not change once K is past a small number: K = 12 and 24 agree
/// on the default window of K = 12 to 0.01 in log10 sigma_min.
#[test]
fn pseudospectra_are_independent_of_the_truncation() {
    for sigma in [20.05, sigma0(), 127.8] {
        let (values, _) = leading_eigenvalues(sigma, 24).unwrap();
        let (a, b) = (
            Compressed::new(sigma, &values[..12]).unwrap(),
            Compressed::new(sigma, &values).unwrap(),
        );
        let w = pseudospectra::default_window(&values[..12]);
        let mut worst: f64 = 0.0;
        for i in 0..21 {
            for j in 0..21 {
                let z = C64::new(
                    w.re.0 + (w.re.1 - w.re.0) * i as f64 / 20.0,
                    w.im.0 + (w.im.1 - w.im.0) * j as f64 / 20.0,
                );
                worst = worst.max((a.sigma_min(z).unwrap().log10() - b.sigma_min(z).unwrap().log10()).abs());
            }
        }
        assert!(worst < 0.01, "sigma {sigma}: log10 sigma_min differs by {worst}");
    }
}

/// The eigenfunction from the scaled exponentials equals shooting's (the fundamental
/// matrix `expm(A s)`, an independent construction), both normalised to `y(1) = 1`,
/// to `1e-12 e^{max Re r}`: the fundamental matrix loses `~ eps e^{max Re r}` by
/// cancellation (1.3e-9 at the fourth mode at sigma = 0, `r = +-11`, `+-11 i`, where
/// ours is within 5e-15 of the closed form, see the next test).
#[test]
fn eigenfunction_matches_the_fundamental_matrix() {
    for sigma in [0.0, sigma0(), 127.0] {
        let (values, _) = leading_eigenvalues(sigma, 6).unwrap();
        let s: Vec<f64> = (0..=20).map(|i| i as f64 / 20.0).collect();
        for &eta in &values {
            let growth = eigenfunction::roots(sigma, eta)
                .iter()
                .map(|r| r.re.abs())
                .fold(0.0, f64::max);
            let tol = 1e-12 * growth.exp();
            let shoot = crate::methods::shooting::characteristic::eigenfunction(eta, sigma, &s).unwrap();
            let f = Eigenfunction::new(sigma, eta, Side::Right).unwrap();
            let tip = f.eval(1.0, 0);
            for (&si, &y) in s.iter().zip(&shoot) {
                let ours = f.eval(si, 0) / tip;
                assert!(
                    (ours - y).norm() < tol,
                    "sigma {sigma}, eta {eta}, s {si}: {ours} vs {y}"
                );
            }
        }
    }
}

/// At sigma = 0 the eigenfunctions are the cantilever modes, in closed form
/// `cosh ks - cos ks - c (sinh ks - sin ks)`, `c = (cosh k + cos k)/(sinh k + sin k)`.
#[test]
fn eigenfunction_is_the_cantilever_mode_at_sigma_zero() {
    for k in cantilever_wavenumbers(5) {
        let f = Eigenfunction::new(0.0, C64::new(-k.powi(4), 0.0), Side::Right).unwrap();
        // cosh ks - c sinh ks = ((1 - c) e^{ks} + (1 + c) e^{-ks})/2 with 1 - c without
        // cancellation: (sin k - cos k - e^{-k}) / (sinh k + sin k).
        let exact = |s: f64| {
            let d = k.sinh() + k.sin();
            let (c, one_minus_c) = ((k.cosh() + k.cos()) / d, (k.sin() - k.cos() - (-k).exp()) / d);
            (one_minus_c * (k * s).exp() + (1.0 + c) * (-k * s).exp()) / 2.0 - (k * s).cos() + c * (k * s).sin()
        };
        for i in 1..=20 {
            let s = i as f64 / 20.0;
            let (ours, closed) = (f.eval(s, 0) / f.eval(1.0, 0), exact(s) / exact(1.0));
            assert!((ours - closed).norm() < 1e-12, "k {k}, s {s}: {ours} vs {closed}");
        }
    }
}
