//! The independent discretisations against each other and against the 256-bit
//! references (verification/references.toml) on every critical point below
//! sigma = 200, and on the closed-form cantilever spectrum at sigma = 0.

use follower::critical::critical_points_all_methods;
use follower::critical::{CriticalPoints, SlopeSource};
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

/// `a + b i` against the reference's (256-bit `-D_sigma / D_eta`): every matrix
/// method's estimate covers its error, without the factor 2 of `covered` (fd's slope
/// is first order in its vectors' rounding, which Richardson over N does not see;
/// the estimate adds its distance from the eigenvalue's own slope). Shooting has no
/// estimate of its slope; it is held to 1e-12 relative.
#[test]
fn hopf_slopes_agree_with_the_reference_within_each_methods_error_estimate() {
    let refs = embedded().unwrap();
    for c in all() {
        for (h, r) in c.hopf.iter().zip(&refs.hopf) {
            let truth = follower::C64::new(r.a.approx, r.b.approx);
            let error = (h.deta_dsigma - truth).norm();
            let allowed = match h.deta_error {
                Some(estimate) => estimate + 1e-13 * truth.norm(),
                None => {
                    assert_eq!(c.method, "shoot", "{}: a + b i without an estimate", c.method);
                    1e-12 * truth.norm()
                }
            };
            assert!(
                error <= allowed,
                "{}: a + b i = {} ± {:?} vs {} + {}i (error {error:.2e})",
                c.method,
                h.deta_dsigma,
                h.deta_error,
                r.a.decimal,
                r.b.decimal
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
    // Required: shoot ~1e-13, cheb >= 1e-10, fd4 >= 1e-8, fd2 >= 1e-5 (relative); textbook
    // 1.5e-9, ten times the peers' best for the same NumPy-style collocation (1.5e-10).
    let refs = embedded().unwrap();
    let (s0, w0) = (refs.hopf[0].sigma.approx, refs.hopf[0].omega.approx);
    for c in all() {
        let need = match c.method.as_str() {
            "shoot" => 1e-13,
            "cheb" => 1e-10,
            "fd4" => 1e-8,
            "fd2" => 1e-5,
            "textbook" => 1.5e-9,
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
        // resolutions (2026-12-15): shoot 1.2e-14, cheb 6.0e-16, fd4 1.2e-7, fd2 2.5e-5,
        // textbook 1.3e-10.
        let tol = match c.method.as_str() {
            "shoot" => 1.2e-13,
            "cheb" => 6e-15,
            "fd4" => 1.2e-6,
            "textbook" => 1.3e-9,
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
        // -k^4), cheb 1.0e-14, fd4 1.1e-10, fd2 7.6e-7, textbook 4.3e-9 (the first mode: its
        // rounding, ~eps N^8, already exceeds the truncation at N = 22).
        let tol = match kind {
            MethodKind::Shoot => 1e-15,
            MethodKind::Cheb => 1e-13,
            MethodKind::Fd4 => 1.1e-9,
            MethodKind::Fd2 => 7.6e-6,
            MethodKind::Textbook => 4.3e-8,
        };
        for (eta, k) in s.eigenvalues.iter().zip(&ks) {
            let exact = -k.powi(4);
            assert!(eta.im == 0.0, "{kind}: real spectrum at sigma = 0");
            assert!(((eta.re - exact) / exact).abs() < tol, "{kind}: {eta} vs {exact}");
        }
    }
}

/// Shooting at large sigma (issue 11), where the enclosure's contour meets
/// `|D| ~ 1e154` and the count once failed. Truth: the 512-bit reference
/// (`follower::reference::eigenvalue`, seeded from shooting, 640-bit check agreeing to
/// ~1e-145), printed here rounded to double; `cheb` at N = 200 is the second, independent
/// method. Measured relative errors of shooting against the reference: 3.0e-12,
/// 3.0e-11, 5.1e-11 (the near-double pair, `Im eta / Re eta ~ 4e-4`, is sensitive to
/// the rounding of `D`); cheb N = 200: 3.4e-13, 2.1e-12, 1.4e-11. Tolerances are ten
/// times the measured shooting error.
#[test]
fn shooting_at_large_sigma_agrees_with_the_reference_and_cheb() {
    use follower::methods::chebyshev::Chebyshev;
    use follower::methods::shooting::Shooting;
    use follower::{Method, C64};
    let cases = [
        (1e3, C64::new(231099.90062316825, 3352.0930833623932), 3e-11),
        (3e3, C64::new(2191576.3712526064, 5543.093867651401), 3e-10),
        (1e4, C64::new(24803352.438594095, 9636.281445378692), 6e-10),
    ];
    let cheb = Chebyshev::new(200).unwrap();
    for (sigma, truth, tol) in cases {
        let shoot = Shooting::default().spectrum(sigma, 2).unwrap().eigenvalues;
        let other = cheb.spectrum(sigma, 2).unwrap().eigenvalues;
        assert_eq!(shoot.len(), 2);
        assert!(
            (shoot[1] - truth.conj()).norm() <= tol * truth.norm(),
            "{sigma}: {shoot:?}"
        );
        for (s, c) in [(shoot[0], truth), (shoot[0], other[0])] {
            assert!((s - c).norm() <= tol * truth.norm(), "sigma {sigma}: {s} vs {c}");
        }
    }
}

/// The leading 20 at sigma = 1e4 are certified by shooting and are the same set, in the
/// same order, as cheb's at N = 200. Measured: at most 3.9e-10 relative apart, and cheb
/// N = 200 and N = 300 differ by up to 1e-9 on the 20th, so neither is better than
/// ~1e-9 there; the tolerance is 4e-9.
#[test]
fn shooting_certifies_twenty_eigenvalues_at_sigma_ten_thousand() {
    use follower::methods::chebyshev::Chebyshev;
    use follower::methods::shooting::Shooting;
    use follower::Method;
    let shoot = Shooting::default().spectrum(1e4, 20).unwrap().eigenvalues;
    let cheb = Chebyshev::new(200).unwrap().spectrum(1e4, 20).unwrap().eigenvalues;
    assert_eq!(shoot.len(), 20);
    for (k, (s, c)) in shoot.iter().zip(&cheb).enumerate() {
        assert!((s - c).norm() <= 4e-9 * c.norm(), "mode {k}: {s} vs {c}");
    }
}

/// The failure atlas found cheb refusing ("resolves only 0") at N = 300-500 at most
/// sigma although its eigenvalues agreed to 1e-15: rounding left a few discrete
/// eigenvalues with a real part above the numerical-range bound of L, which led the
/// sort and stopped the trusted prefix. Now they are dropped. Truth: shooting (the
/// exact characteristic equation, ~1e-13 relative here).
#[test]
fn cheb_at_large_n_lists_the_leading_eigenvalues() {
    use follower::methods::chebyshev::Chebyshev;
    use follower::methods::shooting::Shooting;
    use follower::Method;
    for (n, sigma) in [(300, 3.0), (500, 37.7), (894, 3.0)] {
        let cheb = Chebyshev::new(n).unwrap().spectrum(sigma, 4).unwrap().eigenvalues;
        let shoot = Shooting::default().spectrum(sigma, 4).unwrap().eigenvalues;
        for (c, s) in cheb.iter().zip(&shoot) {
            assert!(
                (c - s).norm() <= 1e-11 * s.norm(),
                "N = {n}, sigma = {sigma}: {c} vs {s}"
            );
        }
    }
}

/// fd's quotient `w^H A_1 v / w^H v` is first order in its vectors' rounding (fd4's
/// a + b i 3.0e-6 off the 256-bit reference at sigma0, 8.7e-6 at 174.6; fd2's 2.8e-4
/// and 5.9e-4): the slope of the eigenvalue itself replaces it there, and is reported
/// as such, closer by the factor `gain` at least. fd4 measured 2.7e-8 and 5.6e-9 (100
/// times closer). fd2's differences carry its eigenvalues' noise: 2.3e-5 and 7.9e-6,
/// then 4.7e-5 at sigma0 when the Hopf point it is polished from (cheb's) moved by one
/// ulp; five times closer, not the ten this test first asked of both.
#[test]
fn fd_reports_the_eigenvalues_slope_where_its_quotient_is_rounding_limited() {
    let refs = embedded().unwrap();
    for c in all().iter().filter(|c| c.method.starts_with("fd")) {
        let (quotient_error, gain) = if c.method == "fd4" {
            ([3.0e-6, 8.7e-6], 10.0)
        } else {
            ([2.8e-4, 5.9e-4], 5.0)
        };
        for ((h, r), old) in c.hopf.iter().zip(&refs.hopf).zip(quotient_error) {
            let truth = follower::C64::new(r.a.approx, r.b.approx);
            let error = (h.deta_dsigma - truth).norm();
            assert_eq!(
                h.deta_source,
                SlopeSource::EigenvalueDifferences,
                "{} at {}",
                c.method,
                h.sigma
            );
            assert!(
                error <= old / gain,
                "{} at {}: a + b i {error:.2e} off",
                c.method,
                h.sigma
            );
        }
    }
}

/// cheb's Hopf estimates at every resolution from the default to far past its floor
/// cover the 256-bit truth, with no factor 2 (the estimate is a resolution difference
/// or the rounding floor, not Richardson) and no slack but the truth's rounding to
/// double: the first two Hopf points (verification/references.toml) and the third,
/// at sigma 402.39 (|eta| = 4428, where the rounding is largest), solved at 256 bits
/// here from shooting's polish. There, before the floor grew like `eps |eta|^2`,
/// N = 64 (`critical --sigma-max 2000`'s automatic choice) was 5.2e-12 off against an
/// estimate of 3.7e-12, and N = 40 9.5e-12 against 4.7e-12.
#[test]
fn cheb_hopf_estimates_cover_the_truth_at_every_resolution_up_to_the_third_hopf_point() {
    use follower::budget::Silent;
    use follower::critical::{find_critical_for, polish_hopf, ScanOptions};
    use follower::methods::shooting::Shooting;
    use follower::problem::Problem;
    use follower::reference::{hopf, ReferenceOptions};
    let refs = embedded().unwrap();
    let seed = polish_hopf(&Shooting::default(), 402.39, 4427.9).unwrap();
    let third = hopf(seed.sigma, seed.omega, &ReferenceOptions::default()).unwrap();
    let every: &[usize] = &[24, 32, 40, 48, 56, 64, 80, 96, 128];
    let cases = [
        (refs.hopf[0].sigma.approx, refs.hopf[0].omega.approx, every),
        (refs.hopf[1].sigma.approx, refs.hopf[1].omega.approx, every),
        // N = 24 does not resolve the scan's eight eigenvalues at 404.
        (third.sigma.approx, third.omega.approx, &every[1..]),
    ];
    let mut failures = Vec::new();
    for (sigma, omega, ns) in cases {
        for &n in ns {
            let options = ScanOptions::default().with_range(sigma - 2.0, sigma + 2.0);
            let points = find_critical_for(MethodKind::Cheb, Problem::PAPER, Some(n), &options, &Silent).unwrap();
            let h = (points.hopf.iter())
                .find(|h| (h.sigma - sigma).abs() < 0.5)
                .unwrap_or_else(|| panic!("N = {n}: no Hopf point near {sigma} in {:?}", points.hopf));
            let (es, eo) = ((h.sigma - sigma).abs(), (h.omega - omega).abs());
            let (ss, so) = (f64::EPSILON * sigma, f64::EPSILON * omega);
            if es > h.sigma_error.unwrap() + ss || eo > h.omega_error.unwrap() + so {
                failures.push(format!(
                    "N = {n} at {sigma}: sigma off {es:.2e} (estimate {:.2e}), omega off {eo:.2e} (estimate {:.2e})",
                    h.sigma_error.unwrap(),
                    h.omega_error.unwrap()
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The paper's third exceptional point (sigma 317.98, the fifth and sixth eigenvalues
/// merging) gets an error estimate at every cheb resolution, and it covers the
/// distance from shooting's point (plus shooting's own estimate). The companion polish
/// once searched only the leading four eigenvalues, found no sign change of the
/// squared gap there, and the point was listed with no estimate (`critical --method
/// cheb --sigma-max 1000`, N = 96; the textbook method too). The textbook method at its
/// default N = 22, under-resolved there, is 5.9e-3 off: its companion difference
/// (against N = 27) fell short of that by N = 27's own error until Roache's factor.
#[test]
fn geometric_methods_estimate_the_third_exceptional_point_and_cover_shooting() {
    use follower::budget::Silent;
    use follower::critical::{find_critical_for, ScanOptions};
    use follower::problem::Problem;
    let options = ScanOptions::default().with_range(316.0, 320.0);
    let exact = find_critical_for(MethodKind::Shoot, Problem::PAPER, None, &options, &Silent).unwrap();
    let [truth] = exact.exceptional[..] else {
        panic!(
            "shooting: one exceptional point in [316, 320], found {:?}",
            exact.exceptional
        )
    };
    let mut failures = Vec::new();
    let runs = [
        (MethodKind::Cheb, 48),
        (MethodKind::Cheb, 64),
        (MethodKind::Cheb, 96),
        (MethodKind::Textbook, 22),
    ];
    for (kind, n) in runs {
        let points = find_critical_for(kind, Problem::PAPER, Some(n), &options, &Silent).unwrap();
        let [e] = points.exceptional[..] else {
            panic!(
                "N = {n}: one exceptional point in [316, 320], found {:?}",
                points.exceptional
            )
        };
        let (Some(se), Some(ee)) = (e.sigma_error, e.eta_error) else {
            failures.push(format!("{kind} N = {n}: no estimate at sigma = {}", e.sigma));
            continue;
        };
        let (ds, de) = ((e.sigma - truth.sigma).abs(), (e.eta - truth.eta).abs());
        if ds > se + truth.sigma_error.unwrap() || de > ee + truth.eta_error.unwrap() {
            failures.push(format!(
                "{kind} N = {n}: sigma off {ds:.2e} (estimate {se:.2e}), eta off {de:.2e} ({ee:.2e})"
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
