//! The independent discretisations against each other and against the 256-bit
//! references (verification/references.toml) on every critical point below
//! sigma = 200, and on the closed-form cantilever spectrum at sigma = 0.

use follower::critical::critical_points_all_methods;
use follower::critical::CriticalPoints;
use follower::methods::shooting::cantilever_wavenumbers;
use follower::methods::MethodKind;
use follower::reference::embedded;
use std::sync::OnceLock;

/// The critical points of every method at its default resolution (computed once).
fn all() -> &'static [CriticalPoints] {
    static ALL: OnceLock<Vec<CriticalPoints>> = OnceLock::new();
    ALL.get_or_init(|| critical_points_all_methods().unwrap())
}

/// Each method's estimate must cover its true error against the reference. The
/// estimates are Richardson (fd), a resolution comparison (cheb) or a rounding
/// bound (shoot); a factor 2 allows for a pre-asymptotic Richardson estimate, and
/// 1e-13 relative for the reference's conversion to double and the polish tolerance.
fn covered(value: f64, estimate: Option<f64>, truth: f64) -> bool {
    let est = estimate.expect("every method reports an error estimate");
    (value - truth).abs() <= 2.0 * est + 1e-13 * truth.abs()
}

#[test]
fn every_method_finds_the_same_two_hopf_and_two_exceptional_points() {
    for c in all() {
        assert_eq!(c.hopf.len(), 2, "{}: Hopf points {:?}", c.method, c.hopf);
        assert_eq!(
            c.exceptional.len(),
            2,
            "{}: exceptional points {:?}",
            c.method,
            c.exceptional
        );
    }
}

#[test]
fn hopf_points_agree_with_the_reference_within_each_methods_error_estimate() {
    let refs = embedded().unwrap();
    for c in all() {
        for (h, r) in c.hopf.iter().zip(&refs.hopf) {
            assert!(
                covered(h.sigma, h.sigma_error, r.sigma.approx),
                "{}: sigma {} ± {:?} vs {}",
                c.method,
                h.sigma,
                h.sigma_error,
                r.sigma.decimal
            );
            assert!(
                covered(h.omega, h.omega_error, r.omega.approx),
                "{}: omega {} ± {:?} vs {}",
                c.method,
                h.omega,
                h.omega_error,
                r.omega.decimal
            );
        }
    }
}

#[test]
fn exceptional_points_agree_with_the_reference_within_each_methods_error_estimate() {
    let refs = embedded().unwrap();
    for c in all() {
        for (e, r) in c.exceptional.iter().zip(&refs.exceptional) {
            assert!(
                covered(e.sigma, e.sigma_error, r.sigma.approx),
                "{}: sigma {} ± {:?} vs {}",
                c.method,
                e.sigma,
                e.sigma_error,
                r.sigma.decimal
            );
            assert!(
                covered(e.eta, e.eta_error, r.eta.approx),
                "{}: eta {} ± {:?} vs {}",
                c.method,
                e.eta,
                e.eta_error,
                r.eta.decimal
            );
        }
    }
}

#[test]
fn default_resolutions_reach_the_required_accuracy_on_the_hopf_point() {
    // Required: shoot ~1e-13, cheb >= 1e-10, fd4 >= 1e-8, fd2 >= 1e-5 (relative).
    let refs = embedded().unwrap();
    let (s0, w0) = (refs.hopf[0].sigma.approx, refs.hopf[0].omega.approx);
    for c in all() {
        let need = match c.method.as_str() {
            "shoot" => 1e-13,
            "cheb" => 1e-10,
            "fd4" => 1e-8,
            "fd2" => 1e-5,
            m => panic!("unknown method {m}"),
        };
        let h = &c.hopf[0];
        assert!(((h.sigma - s0) / s0).abs() < need, "{}: sigma0 {}", c.method, h.sigma);
        assert!(((h.omega - w0) / w0).abs() < need, "{}: omega0 {}", c.method, h.omega);
    }
}

#[test]
fn deta_dsigma_by_adjoint_perturbation_matches_implicit_differentiation() {
    // Matrix methods: w^H A1 v / w^H v; shooting: -D_sigma/D_eta; reference: 256 bits.
    let refs = embedded().unwrap();
    let (a, b) = (refs.hopf[0].a.approx, refs.hopf[0].b.approx);
    for c in all() {
        let d = c.hopf[0].deta_dsigma;
        // Ten times the worst relative error of a and b measured at the default
        // resolutions (2026-12-15): shoot 1.2e-14, cheb 6.0e-16, fd4 1.2e-7, fd2 2.5e-5.
        let tol = match c.method.as_str() {
            "shoot" => 1.2e-13,
            "cheb" => 6e-15,
            "fd4" => 1.2e-6,
            _ => 2.5e-4,
        };
        assert!(
            ((d.re - a) / a).abs() < tol && ((d.im - b) / b).abs() < tol,
            "{}: {d} vs {a} + {b} i",
            c.method
        );
    }
}

#[test]
fn zero_force_reproduces_the_cantilever_eigenvalues() {
    // Closed form: eta_n = -k_n^4 with 1 + cos k cosh k = 0.
    let ks = cantilever_wavenumbers(4);
    for kind in MethodKind::ALL {
        let s = kind.build(None).unwrap().spectrum(0.0, 4).unwrap();
        // About ten times the worst relative error of the four measured at the default
        // resolutions (2026-12-15): shoot 0 (exact to the bit; the bound is the rounding of
        // -k^4), cheb 1.0e-14, fd4 1.1e-10, fd2 7.6e-7.
        let tol = match kind {
            MethodKind::Shoot => 1e-15,
            MethodKind::Cheb => 1e-13,
            MethodKind::Fd4 => 1.1e-9,
            MethodKind::Fd2 => 7.6e-6,
        };
        for (eta, k) in s.eigenvalues.iter().zip(&ks) {
            let exact = -k.powi(4);
            assert!(eta.im == 0.0, "{kind}: real spectrum at sigma = 0");
            assert!(((eta.re - exact) / exact).abs() < tol, "{kind}: {eta} vs {exact}");
        }
    }
}
