//! The viscoelastic layer: the two routes to the bifurcation curve against each
//! other, the numbers the paper prints in Sec. 3 and 4.1 at their printed precision,
//! the asymptotic formulas' (1-beta)^2 accuracy, and the analytic statements of
//! Sec. 3.1 and SI Sec. D as properties over random parameters.

use follower::asymptotics::Asymptotics;
use follower::claims::rounds_to_printed;
use follower::study::convergence::{analyse, KindHint};
use follower::viscoelastic::{direct_bifurcation, Fluid, ViscousBranch};
use follower::C64;
use quickcheck::{QuickCheck, TestResult};
use std::sync::OnceLock;

fn branch() -> &'static ViscousBranch {
    static B: OnceLock<ViscousBranch> = OnceLock::new();
    B.get_or_init(|| ViscousBranch::default_branch().unwrap())
}

#[test]
fn algebraic_and_direct_routes_agree_to_1e_9_on_every_branch() {
    for k in 1..=9 {
        let beta = k as f64 / 10.0;
        let curve = branch().curve(beta, 10.0, 60).unwrap();
        for p in curve.branches.iter().flatten() {
            let (sigma, omega) = direct_bifurcation(Fluid::new(beta, p.lam).unwrap(), p.sigma, p.omega).unwrap();
            assert!(
                ((sigma - p.sigma) / p.sigma).abs() < 1e-9,
                "beta {beta}: sigma {sigma} vs {}",
                p.sigma
            );
            assert!(
                ((omega - p.omega) / p.omega).abs() < 1e-9,
                "beta {beta}: omega {omega} vs {}",
                p.omega
            );
        }
    }
}

#[test]
fn the_peak_is_at_de_one_over_sqrt_beta_and_is_a_maximum_of_the_direct_route() {
    for beta in [0.3, 0.5, 0.9] {
        let peak = branch().peak(beta).unwrap();
        assert!((peak.de - 1.0 / f64::sqrt(beta)).abs() < 1e-12);
        // Independent check: at fixed lambda the direct route's force is lower 1% away.
        for f in [0.99, 1.01] {
            let (s, _) = direct_bifurcation(Fluid::new(beta, peak.lam * f).unwrap(), peak.sigma, peak.omega).unwrap();
            assert!(
                s < peak.sigma,
                "beta {beta}: sigma {s} at {f} lambda_peak vs peak {}",
                peak.sigma
            );
        }
    }
}

#[test]
fn peak_location_falls_with_beta_and_is_0_72_at_beta_0_5() {
    // Paper Sec. 3.4: "for beta = 0.5, the peak occurs near lambda omega0 ~ 0.72";
    // "as beta decreases the relaxation time corresponding to this peak decreases".
    let peak = branch().peak(0.5).unwrap();
    assert!(rounds_to_printed(peak.lam_w0, "0.72"), "{}", peak.lam_w0);
    let locations: Vec<f64> = (1..=9)
        .map(|k| branch().peak(k as f64 / 10.0).unwrap().lam_w0)
        .collect();
    assert!(locations.windows(2).all(|w| w[0] < w[1]), "{locations:?}");
}

#[test]
fn three_bifurcation_points_between_the_folds_at_beta_0_1() {
    // Paper: "At beta = 0.1 for 0.1749 < lambda omega0 < 0.2955 ... three sigma values".
    let curve = branch().curve(0.1, 10.0, 400).unwrap();
    let mut folds: Vec<f64> = curve.folds.iter().map(|f| f.lam_w0).collect();
    folds.sort_by(f64::total_cmp);
    assert_eq!(folds.len(), 2);
    assert!(rounds_to_printed(folds[1], "0.2955"), "{}", folds[1]);
    // The lower fold is 0.174988: printed 0.1749 is truncated, 0.1750 rounded.
    assert!((folds[0] - 0.1749).abs() < 1e-4, "{}", folds[0]);
    // Inside the interval, every branch crosses lambda omega0 = 0.23 once: three points.
    assert_eq!(curve.points_at_lam_w0(0.23), 3);
    assert_eq!(curve.points_at_lam_w0(0.1), 1, "one point below the interval");
    assert_eq!(curve.points_at_lam_w0(0.5), 1, "one point above it");
}

#[test]
fn the_maximum_critical_force_stays_below_1_3_sigma0_for_beta_at_least_0_5() {
    // Paper Sec. 4.1: "for beta >= 0.5 the local maximum in force sigma <~ 1.3 sigma0".
    for k in 5..=9 {
        let p = branch().peak(k as f64 / 10.0).unwrap();
        assert!(p.sigma_over_sigma0 <= 1.3, "beta 0.{k}: {}", p.sigma_over_sigma0);
    }
}

#[test]
fn fixed_force_frequency_statements_of_section_4_1() {
    // Force 1% above the maximum critical force of each beta.
    let ratio = |beta: f64, lam_w0: f64| {
        let sigma = 1.01 * branch().peak(beta).unwrap().sigma;
        branch().fixed_force(beta, sigma, lam_w0).unwrap().omega_ratio
    };
    // "For beta = 0.9 the frequency at lambda omega0 = 4 is about 10% higher".
    assert!(rounds_to_printed(ratio(0.9, 4.0), "1.1"), "{}", ratio(0.9, 4.0));
    // "for beta = 0.5 ... nearly double the viscous frequency at the same force".
    let r = ratio(0.5, 4.0);
    assert!((1.9..2.0).contains(&r), "{r}");
    // "monotonically increasing ... levels off for large lambda omega0"; "increases with decreasing beta".
    let grid: Vec<f64> = (0..=40).map(|i| 10f64.powf(-2.0 + 3.0 * i as f64 / 40.0)).collect();
    for beta in [0.5, 0.6, 0.7, 0.8, 0.9] {
        let rs: Vec<f64> = grid.iter().map(|&l| ratio(beta, l)).collect();
        assert!(rs.windows(2).all(|w| w[1] > w[0]), "beta {beta}: not monotone");
        // Levelling off: the last half decade (lambda omega0 ~ 3 to 10) adds under 10%
        // of the whole rise from 0.01.
        let (total, last) = (rs[40] - rs[0], rs[40] - rs[33]);
        assert!(
            last < 0.1 * total,
            "beta {beta}: does not level off ({last} of {total})"
        );
    }
    assert!(ratio(0.5, 4.0) > ratio(0.7, 4.0) && ratio(0.7, 4.0) > ratio(0.9, 4.0));
}

#[test]
fn small_polymer_expansions_are_accurate_to_second_order_in_one_minus_beta() {
    // Eqs. sigma_asym_small_beta, omega_asym_small_beta: error O((1-beta)^2), measured
    // with the study harness on 1-beta = 1/n (the direct route at fixed lambda).
    let asym = Asymptotics::new(branch().critical);
    for lam_w0 in [0.3, 1.0, 3.0] {
        let lam = lam_w0 / asym.critical.omega0;
        let (mut s_rungs, mut w_rungs) = (Vec::new(), Vec::new());
        for n in [10usize, 20, 40, 80, 160] {
            let beta = 1.0 - 1.0 / n as f64;
            let (s0, w0) = (
                asym.sigma_small_polymer(beta, lam_w0).unwrap(),
                asym.omega_small_polymer(beta, lam_w0).unwrap(),
            );
            let (s, w) = direct_bifurcation(Fluid::new(beta, lam).unwrap(), s0, w0).unwrap();
            s_rungs.push((n, s - s0));
            w_rungs.push((n, w - w0));
        }
        for (what, rungs) in [("sigma", s_rungs), ("omega", w_rungs)] {
            let study = analyse("asymptotic", what, &rungs, Some(0.0), KindHint::Algebraic).unwrap();
            let p = study.fitted_order.unwrap();
            assert!((p - 2.0).abs() < 0.1, "{what} at lambda omega0 = {lam_w0}: order {p}");
        }
    }
}

#[test]
fn large_relaxation_time_limit_same_force_and_omega_over_beta() {
    // Eq. freq_asym_large_lambda: sigma -> sigma0 and omega_ve -> omega_v/beta.
    for beta in [0.2, 0.5, 0.9] {
        let c = branch().critical;
        let lam = 1e5 / c.omega0;
        let (s, w) = direct_bifurcation(Fluid::new(beta, lam).unwrap(), c.sigma0, c.omega0 / beta).unwrap();
        assert!(
            (s / c.sigma0 - 1.0).abs() < 1e-3,
            "beta {beta}: sigma/sigma0 {}",
            s / c.sigma0
        );
        assert!(
            (w * beta / c.omega0 - 1.0).abs() < 1e-3,
            "beta {beta}: omega beta/omega0 {}",
            w * beta / c.omega0
        );
    }
}

fn qc() -> QuickCheck {
    QuickCheck::new().tests(200)
}

/// Random (sigma on the branch, beta in (0, 1), lambda omega0 in [1e-3, 1e3]).
fn params(s: u16, b: u16, l: u16) -> (f64, f64, f64) {
    let c = branch().critical;
    let sigma = c.sigma0 * 0.95 + (c.sigma1 - c.sigma0 * 0.95) * (s as f64 / u16::MAX as f64);
    let beta = (b as f64 + 1.0) / (u16::MAX as f64 + 2.0);
    let lam_w0 = 10f64.powf(-3.0 + 6.0 * l as f64 / u16::MAX as f64);
    (sigma.clamp(c.sigma0, c.sigma1), beta, lam_w0 / c.omega0)
}

#[test]
fn instability_in_the_viscoelastic_fluid_implies_instability_in_the_viscous_one() {
    // Sec. 3.1.1, for every viscous eigenvalue in the paper's range and both roots.
    fn prop(s: u16, b: u16, l: u16) -> TestResult {
        let (sigma, beta, lam) = params(s, b, l);
        let eta_v = branch().eval(sigma).unwrap().0;
        let roots = Fluid::new(beta, lam).unwrap().to_viscoelastic(eta_v);
        let unstable_ve = roots.physical.re > 0.0 || roots.second.is_some_and(|z| z.re > 0.0);
        TestResult::from_bool(!unstable_ve || eta_v.re > 0.0)
    }
    qc().quickcheck(prop as fn(u16, u16, u16) -> TestResult);
}

#[test]
fn the_viscoelastic_onset_needs_more_force_than_sigma0() {
    // Sec. 3.1.2: every point of the curve has sigma > sigma0.
    fn prop(b: u16, d: u16) -> TestResult {
        let beta = 0.05 + 0.94 * (b as f64 / u16::MAX as f64);
        let de = 10f64.powf(-3.0 + 6.0 * d as f64 / u16::MAX as f64);
        match branch().point_at_de(beta, de) {
            Ok(p) => TestResult::from_bool(p.sigma > branch().critical.sigma0),
            Err(_) => TestResult::discard(),
        }
    }
    qc().quickcheck(prop as fn(u16, u16) -> TestResult);
}

#[test]
fn the_frequency_is_higher_when_the_viscoelastic_state_is_unstable() {
    // Sec. 3.1.3: Re eta_ve > 0 implies Im eta_ve > Im eta_v (upper members).
    fn prop(s: u16, b: u16, l: u16) -> TestResult {
        let (sigma, beta, lam) = params(s, b, l);
        let eta_v = branch().eval(sigma).unwrap().0;
        let eta_ve = Fluid::new(beta, lam).unwrap().to_viscoelastic(eta_v).physical;
        if eta_ve.re <= 0.0 {
            return TestResult::discard();
        }
        TestResult::from_bool(eta_ve.im > eta_v.im)
    }
    qc().quickcheck(prop as fn(u16, u16, u16) -> TestResult);
}

#[test]
fn the_second_root_has_real_part_below_minus_one_over_lambda() {
    // SI Sec. D: "the real part of this other eigenvalue was always less than -1/lambda".
    fn prop(s: u16, b: u16, l: u16) -> TestResult {
        let (sigma, beta, lam) = params(s, b, l);
        let eta_v = branch().eval(sigma).unwrap().0;
        let second = Fluid::new(beta, lam).unwrap().to_viscoelastic(eta_v).second.unwrap();
        TestResult::from_bool(second.re < -1.0 / lam)
    }
    qc().quickcheck(prop as fn(u16, u16, u16) -> TestResult);
}

#[test]
fn bad_viscoelastic_input_is_an_error() {
    assert!(branch().curve(0.0, 10.0, 50).is_err());
    assert!(branch().curve(1.5, 10.0, 50).is_err());
    assert!(branch().curve(0.5, f64::NAN, 50).is_err());
    assert!(branch().curve(0.5, 10.0, 2).is_err());
    assert!(
        branch().fixed_force(0.5, 200.0, 1.0).is_err(),
        "beyond the second crossing"
    );
    assert!(branch().fixed_force(0.5, 40.0, -1.0).is_err());
    assert!(direct_bifurcation(Fluid::new(0.5, 0.01).unwrap(), f64::NAN, 191.0).is_err());
    let _ = C64::new(0.0, 0.0);
}

#[test]
fn two_bifurcation_points_at_1_01_sigma0_for_beta_0_95() {
    // Paper Fig. asym_sigma_freq: "the two red dots mark the bifurcation points ... for
    // sigma = 1.01 sigma0"; the higher relaxation time has the higher frequency.
    let c = branch().critical;
    let dots = branch().points_at_sigma(0.95, 1.01 * c.sigma0).unwrap();
    assert_eq!(dots.len(), 2);
    assert!(dots[0].lam < dots[1].lam && dots[0].omega < dots[1].omega);
    for p in &dots {
        let (s, w) = direct_bifurcation(Fluid::new(0.95, p.lam).unwrap(), p.sigma, p.omega).unwrap();
        assert!(((s - p.sigma) / p.sigma).abs() < 1e-9 && ((w - p.omega) / p.omega).abs() < 1e-9);
    }
    // Above the peak there is none.
    let top = branch().peak(0.95).unwrap().sigma;
    assert!(branch().points_at_sigma(0.95, 1.001 * top).unwrap().is_empty());
}
