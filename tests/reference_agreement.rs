//! The double-precision shooting method against the 256-bit references in
//! verification/references.toml (an independent implementation in arbitrary
//! precision): they must agree to ~1e-14, and shooting's own rounding-level
//! uncertainty must cover its true error.

use follower::critical::{exceptional_on_characteristic, hopf_on_characteristic};
use follower::methods::shooting::Shooting;
use follower::reference::embedded;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn shooting_hopf_points_agree_with_the_reference_to_1e_14() {
    let refs = embedded().unwrap();
    let sh = Shooting::default();
    assert_eq!(refs.hopf.len(), 2, "two Hopf points below sigma = 200");
    for h in &refs.hopf {
        // Seed 0.1% off so Newton has work to do.
        let s = hopf_on_characteristic(&sh, h.sigma.approx * 1.001, h.omega.approx * 0.999).unwrap();
        assert!(
            rel(s.sigma, h.sigma.approx) < 5e-14,
            "sigma {} vs {}",
            s.sigma,
            h.sigma.decimal
        );
        assert!(
            rel(s.omega, h.omega.approx) < 5e-14,
            "omega {} vs {}",
            s.omega,
            h.omega.decimal
        );
        assert!((s.sigma - h.sigma.approx).abs() <= s.sigma_error.unwrap());
        assert!((s.omega - h.omega.approx).abs() <= s.omega_error.unwrap());
        assert!(rel(s.deta_dsigma.re, h.a.approx) < 1e-12);
        assert!(rel(s.deta_dsigma.im, h.b.approx) < 1e-12);
    }
}

#[test]
fn shooting_exceptional_points_agree_with_the_reference() {
    let refs = embedded().unwrap();
    let sh = Shooting::default();
    assert_eq!(refs.exceptional.len(), 2, "two exceptional points below sigma = 200");
    for e in &refs.exceptional {
        let s = exceptional_on_characteristic(&sh, e.sigma.approx * 1.001, e.eta.approx * 0.999).unwrap();
        assert!(
            rel(s.sigma, e.sigma.approx) < 5e-14,
            "sigma {} vs {}",
            s.sigma,
            e.sigma.decimal
        );
        // The double eigenvalue is less well determined than sigma (D_eta vanishes there).
        assert!(rel(s.eta, e.eta.approx) < 5e-13, "eta {} vs {}", s.eta, e.eta.decimal);
        assert!((s.sigma - e.sigma.approx).abs() <= s.sigma_error.unwrap());
        assert!((s.eta - e.eta.approx).abs() <= s.eta_error.unwrap());
    }
}

#[test]
fn the_first_exceptional_point_is_becks_flutter_load() {
    // Beck's column: the clamped-free follower-force flutter load 20.05 (classical).
    let refs = embedded().unwrap();
    assert_eq!((refs.exceptional[0].sigma.approx * 100.0).round() / 100.0, 20.05);
}
