//! The viscoelastic layer: the two routes to the bifurcation curve against each
//! other and the curve's structure; the paper's statements of Sec. 3, 4.1 and SI D
//! (printed numbers, asymptotic accuracy, the analytic properties over random
//! parameters) through the claims themselves, whose rules stand in
//! paper_checks/claims.toml: one reading of each statement, not a second one here.

use follower::claims::{verdict, Status};
use follower::viscoelastic::{direct_bifurcation, Fluid, ViscousBranch};
use follower::C64;
use std::sync::OnceLock;

/// The claim `id` reaches `status` (the test names the statement it stands for).
fn claim(id: &str, status: Status) {
    let v = verdict(id).unwrap();
    assert_eq!(v.verdict, status, "{id}: {} — {}", v.computed, v.note);
}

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
    // Sec. 3.4: "as beta decreases the relaxation time corresponding to this peak
    // decreases"; "for beta = 0.5, the peak occurs near lambda omega0 ~ 0.72".
    claim("peak_falls_with_beta", Status::Reproduced);
    claim("peak_at_beta_0_5", Status::Reproduced);
}

#[test]
fn three_bifurcation_points_between_the_folds_at_beta_0_1() {
    // Sec. 3.4: "At beta = 0.1 for 0.1749 < lambda omega0 < 0.2955 ... three sigma
    // values": the lower fold is 0.174988, so the printed end is truncated (an erratum).
    claim("three_points_beta_0_1", Status::Erratum);
    // The curve's structure around the interval: one point below it, one above it.
    let curve = branch().curve(0.1, 10.0, 400).unwrap();
    assert_eq!(curve.folds.len(), 2);
    assert_eq!(curve.points_at_lam_w0(0.23), 3);
    assert_eq!(curve.points_at_lam_w0(0.1), 1, "one point below the interval");
    assert_eq!(curve.points_at_lam_w0(0.5), 1, "one point above it");
}

#[test]
fn the_maximum_critical_force_stays_below_1_3_sigma0_for_beta_at_least_0_5() {
    // Sec. 4.1: "for beta >= 0.5 the local maximum in force sigma <~ 1.3 sigma0".
    claim("max_force_1_3", Status::Reproduced);
}

#[test]
fn fixed_force_frequency_statements_of_section_4_1() {
    // "For beta = 0.9 the frequency at lambda omega0 = 4 is about 10% higher"; "for
    // beta = 0.5 ... nearly double"; "monotonically increasing ... levels off ...
    // increases with decreasing beta".
    claim("fixed_force_beta_0_9", Status::Reproduced);
    claim("fixed_force_beta_0_5", Status::Reproduced);
    claim("fixed_force_trends", Status::Reproduced);
}

#[test]
fn small_polymer_expansions_are_accurate_to_second_order_in_one_minus_beta() {
    // Eqs. sigma_asym_small_beta, omega_asym_small_beta: error O((1-beta)^2).
    claim("small_polymer_expansions", Status::Reproduced);
}

#[test]
fn large_relaxation_time_limit_same_force_and_omega_over_beta() {
    // Eq. freq_asym_large_lambda: sigma -> sigma0 and omega_ve -> omega_v/beta.
    claim("large_lambda_limit", Status::Reproduced);
}

#[test]
fn the_analytic_statements_hold_over_random_parameters() {
    // Sec. 3.1.1 (instability needs viscous instability), 3.1.2 (more force), 3.1.3
    // (higher frequency), 3.4 and SI D (the second root): properties over the seeded
    // samples of claims.toml.
    for id in [
        "ve_instability_needs_viscous_instability",
        "ve_needs_more_force",
        "ve_higher_frequency",
        "one_root_negative",
        "second_root_below",
    ] {
        claim(id, Status::Reproduced);
    }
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
    claim("example_1_01", Status::Reproduced);
    // Each point against the direct route (an independent solve at fixed lambda).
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
