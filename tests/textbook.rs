//! The textbook collocation (`--method textbook`, issue 11 item 6) is here to lose:
//! its best on the Hopf eigenvalue is about 1e-10, its error grows like a power of N
//! past the optimum, and spurious modes lead its spectrum at large N. These tests pin
//! those failures down, so that they stay visible.

use follower::methods::shooting::cantilever_wavenumbers;
use follower::methods::textbook::{Textbook, DEFAULT_N};
use follower::stats::line_fit;
use follower::viscoelastic::ViscousCritical;
use follower::{Method, C64};
use std::process::Command;

/// Relative error of the eigenvalue nearest `i omega0` at `sigma0` (reference: the
/// 256-bit values behind `ViscousCritical::from_references`).
fn hopf_error(n: usize) -> f64 {
    let vc = ViscousCritical::from_references().unwrap();
    let truth = C64::new(0.0, vc.omega0);
    let t = Textbook::new(n).unwrap();
    let eta = t.eigenvalue_near(vc.sigma0, truth).unwrap().eta;
    (eta - truth).norm() / truth.norm()
}

/// Bound: ten times the peers' best for this discretisation (NumPy, Trefethen-style
/// collocation, 1.5e-10 at N = 20, /work/shared/peers/README.md): the same algorithm
/// with another QZ and another order of summation lands within an order of magnitude.
/// It must not reach cheb's floor either (4e-16): 1e-13 is far above that.
#[test]
fn omega0_at_the_default_resolution_is_about_1e_10_and_no_better() {
    let e = hopf_error(DEFAULT_N);
    assert!(e < 1.5e-9, "N = {DEFAULT_N}: error {e:e}");
    assert!(
        e > 1e-13,
        "N = {DEFAULT_N}: error {e:e} at a floor the textbook approach cannot reach"
    );
    let leading = Textbook::new(DEFAULT_N)
        .unwrap()
        .spectrum(ViscousCritical::from_references().unwrap().sigma0, 2)
        .unwrap()
        .leading()
        .unwrap();
    let w0 = ViscousCritical::from_references().unwrap().omega0;
    assert!((leading - C64::new(0.0, w0)).norm() < 1.5e-9 * w0, "leading {leading}");
}

/// Issue 11: the error grows like N^6-8 past N ~ 20 (the peers: ~N^6.7). The fit is
/// over rungs from N = 28 (past the optimum) to 200; the assertion allows 5..10, and
/// N = 200 must be worse than the default by more than (200/22)^3 ~ 750.
#[test]
fn error_grows_like_a_power_of_n_past_the_optimum() {
    let ns = [28usize, 32, 40, 48, 64, 96, 128, 160, 200];
    let errors: Vec<f64> = ns.iter().map(|&n| hopf_error(n)).collect();
    let xs: Vec<f64> = ns.iter().map(|&n| (n as f64).ln()).collect();
    let ys: Vec<f64> = errors.iter().map(|e| e.ln()).collect();
    let p = line_fit(&xs, &ys).unwrap().slope;
    assert!((5.0..10.0).contains(&p), "growth exponent {p}, errors {errors:?}");
    let (best, worst) = (hopf_error(DEFAULT_N), errors[errors.len() - 1]);
    assert!(worst > 750.0 * best, "N = 200: {worst:e} vs N = {DEFAULT_N}: {best:e}");
}

/// No trust filter: at N = 200 the leading "eigenvalue" at sigma = 0 is spurious
/// (the true spectrum is real and negative, led by -k_1^4 ~ -12.36), while at N = 48
/// the leading one is still the cantilever's first mode.
#[test]
fn spurious_modes_lead_the_spectrum_at_large_n() {
    let k1 = cantilever_wavenumbers(1)[0];
    let first = -k1.powi(4);
    let moderate = Textbook::new(48).unwrap().spectrum(0.0, 1).unwrap().eigenvalues[0];
    assert!(
        (moderate.re - first).abs() < 1e-6 * first.abs() && moderate.im == 0.0,
        "N = 48: {moderate}"
    );
    let large = Textbook::new(200).unwrap().spectrum(0.0, 1).unwrap().eigenvalues[0];
    assert!(large.re > 0.0 && large.norm() > 1e6, "N = 200: {large}");
}

fn follower(args: &[&str]) -> std::process::Output {
    let dir = std::env::temp_dir().join(format!("follower-textbook-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    Command::new(env!("CARGO_BIN_EXE_follower"))
        .args(args)
        .current_dir(&dir)
        .output()
        .unwrap()
}

/// The CLI's leading pair at sigma = 37.7 against cheb's (the independent
/// collocation, at its floor of ~1e-15 there) to the textbook's 1.5e-9 (see above).
#[test]
fn cli_spectrum_with_the_textbook_method() {
    // Without --n the textbook method chooses its N too; here its default N is asked for.
    let n = DEFAULT_N.to_string();
    let out = follower(&[
        "spectrum", "--method", "textbook", "--sigma", "37.7", "--json", "--count", "2", "--n", &n,
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["method"], "textbook");
    assert_eq!(json["n"], DEFAULT_N);
    let eta = |k: usize| {
        C64::new(
            json["eigenvalues"][k][0].as_f64().unwrap(),
            json["eigenvalues"][k][1].as_f64().unwrap(),
        )
    };
    let cheb = follower::MethodKind::Cheb
        .build(None)
        .unwrap()
        .spectrum(37.7, 2)
        .unwrap()
        .eigenvalues;
    for (k, c) in cheb.iter().enumerate() {
        assert!((eta(k) - c).norm() < 1.5e-9 * c.norm(), "{} vs {c}", eta(k));
    }
    let out = follower(&["spectrum", "--method", "textbook", "--sigma", "37.7"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && text.contains("the textbook approach"), "{text}");
    let out = follower(&["spectrum", "--method", "textbook", "--n", "3", "--sigma", "37.7"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("invalid --n 3") && !err.contains("panicked"), "{err}");
}
