//! Convergence of the nonlinear simulation (SI Sec. A) on the *settled beat*, the
//! limit cycle at sigma = 1.3 sigma0 in a viscous fluid (the linear phase is covered
//! by the unit tests in `src/simulate/tests.rs`):
//!
//! 1. the observed order in dt of the beat's angular frequency and tip amplitude, for
//!    backward Euler and BDF2;
//! 2. the observed order in ds of the same quantities (BDF2 at a small dt);
//! 3. the stretching of the penalised filament, `max |segment length/ds - 1| ~ 1/k_s`.
//!
//! The studies themselves (runs, ladders, analyses) are library functions in
//! `follower::simulate::studies`, also reported by `follower verify-sim`
//! (`verification/simulation/STUDIES.md`); here they are asserted.
//!
//! The frequency and amplitude are measured by `follower::simulate::convergence` on the
//! tip's transverse position sampled at every step, with crossings and extrema located
//! on interpolating polynomials (errors `O((omega dt)^4)`, ~1e-8 relative at the
//! coarsest step used, far below every difference fitted here). The plain sampled
//! peak-to-peak of `settled_beat` is off by up to `A (omega dt)^2 / 8`, jittering with
//! the position of the samples: as large as BDF2's own error, so it is only printed.
//!
//! Cost: ~1e6 steps at N_s = 12 .. 256 in all; ~5-7 s in release on two cores (the three
//! tests run in parallel, and each study spreads its runs over rayon's pool; the N_s
//! ladder is the longest).

use follower::simulate::convergence::BeatRun;
use follower::simulate::studies::{self, SETTLED_AMPLITUDE_SPREAD, SETTLED_PERIOD_SPREAD};
use follower::study::convergence::ConvergenceStudy;

/// Every run of a study is on the settled beat (the library refuses others; asserted
/// here as well, with the same limits: period spread 1e-5, amplitude spread 1e-4).
fn assert_settled(runs: &[(usize, BeatRun)]) {
    for (n, run) in runs {
        assert!(
            run.beat.period_spread < SETTLED_PERIOD_SPREAD && run.beat.amplitude_spread < SETTLED_AMPLITUDE_SPREAD,
            "{n}: not settled: {run:?}"
        );
    }
}

fn print_study(s: &ConvergenceStudy) {
    println!(
        "{} {}: fitted order {:?} over {:?}, three-rung order {:?}, Richardson {:?} (GCI {:?}), floor {:?}",
        s.method, s.quantity, s.fitted_order, s.asymptotic_range, s.observed_order, s.richardson, s.gci, s.floor_from
    );
    for r in &s.rows {
        println!(
            "    n {:4}  value {:.12e}  error {:?}  local order {:?}",
            r.n, r.value, r.error, r.order
        );
    }
    for note in &s.notes {
        println!("    note: {note}");
    }
}

/// Order in dt at fixed N_s = 20. Every rung starts from the same settled state (one
/// BDF2 run at dt = 1.25e-5) and runs to the same time; the four periods measured are
/// the same four of the beat to within the phase error.
///
/// Ladder dt = 1e-4/n, n = 1, 2, 4, 8, 16 (omega dt = 0.025 .. 1.5e-3). Errors by
/// self-convergence (no reference; the harness' Richardson estimate from successive
/// differences): the spatial error is the same on every rung and cancels, so what is
/// fitted is the time error alone. Expected orders from the schemes' theory: backward
/// Euler's local truncation error is O(dt^2), global O(dt); BDF2's O(dt^3), global O(dt^2)
/// (its backward-Euler first step adds O(dt^2) once). The frequency and amplitude of
/// the limit cycle inherit the global order (they are smooth functions of the discrete
/// flow map over a period). Tolerance 0.1: the measured local orders lie within 0.05
/// of these; an O(dt) defect in BDF2 (e.g. a lagged drag or a wrong history
/// coefficient) would give 1, far outside.
///
/// Cross-check: both schemes must extrapolate to the same dt -> 0 limit (same spatial
/// model), within the sum of their GCIs.
#[test]
fn time_step_orders_of_the_settled_beat_be_one_bdf2_two() {
    let t0 = std::time::Instant::now();
    let study = studies::dt_study().unwrap();
    let mut limits = Vec::new();
    for (ladder, expect) in study.schemes.iter().zip([1.0, 2.0]) {
        let scheme = ladder.scheme;
        assert_settled(&ladder.runs);
        for (n, r) in &ladder.runs {
            println!(
                "{scheme:?} dt = 1e-4/{n}: window {:.6}..{:.6}, omega {:.10}, amplitude {:.10} (sampled {:.10})",
                r.beat.from, r.beat.to, r.beat.omega, r.beat.amplitude, r.beat.sampled_amplitude
            );
        }
        let (so, sa) = (&ladder.omega, &ladder.amplitude);
        print_study(so);
        print_study(sa);
        print_study(&ladder.sampled);
        for s in [so, sa] {
            let p = s.fitted_order.expect("an order is fitted");
            assert!(
                (p - expect).abs() < 0.1,
                "{} {}: order {p}, expected {expect}",
                s.method,
                s.quantity
            );
            let (lo, hi) = s.asymptotic_range.expect("a fit range");
            assert!(lo <= 2 && hi >= 8, "{}: fit range {lo}..{hi} too short", s.quantity);
            assert!(s.floor.is_none(), "{}: unexpected floor", s.quantity);
        }
        limits.push((
            (so.richardson.unwrap(), so.gci.unwrap()),
            (sa.richardson.unwrap(), sa.gci.unwrap()),
        ));
    }
    let (be, bdf) = (limits[0], limits[1]);
    for (what, a, b) in [("omega", be.0, bdf.0), ("amplitude", be.1, bdf.1)] {
        println!(
            "{what} limit: BE {:.10} (GCI {:.1e}), BDF2 {:.10} (GCI {:.1e})",
            a.0, a.1, b.0, b.1
        );
        assert!(
            (a.0 - b.0).abs() <= a.1 + b.1,
            "{what}: BE and BDF2 limits differ: {a:?} {b:?}"
        );
    }
    println!("time ladder: {:.1} s", t0.elapsed().as_secs_f64());
}

/// Order in ds: BDF2 at dt = 2.5e-5 (its time error, ~1.4e-5 relative in omega, is the
/// same at every N_s to ~3% and cancels in the differences), N_s = 12 .. 256, each run
/// settled from the unstretched parabola (the limit cycle does not depend on the start).
///
/// What the ladder shows (errors by self-convergence):
/// - omega: on N_s = 12 .. 48 the observed order is 2, the order of the ds^2 error of the
///   discrete operator, which dominates there; but it is pre-asymptotic. Least squares
///   over N_s = 48 .. 256 give `omega = 248.2855 + 5.3 ds - 905 ds^2 + 53 ds^3` (rms 1e-6),
///   and `TipControl::HalfSegment` (exploratory runs, not repeated here) the same limit
///   with `+ 229 ds`: an O(ds) term ~170 times smaller than the ds^2 one and of opposite
///   sign, so the error passes through zero near N_s ~ 170 and the local orders on the
///   full ladder climb from 2.05 to 3.2 instead of settling.
/// - amplitude: `A = 0.4990 - 0.387 ds + 7.3 ds^2` (rms 2e-7; HalfSegment: same limit,
///   `- 1.07 ds`): the two terms cancel near N_s ~ 19, so the raw ladder is not monotone
///   and has no order (asserted as such below).
///
/// The O(ds) term is isolated by Richardson's second-order combination on pairs
/// (N_s, 2 N_s), `R = (4 v(2N) - v(N))/3`, which removes the ds^2 term exactly: a
/// second-order discretisation would leave O(ds^3) (order >= 3); measured: order 1 for
/// both the amplitude (N_s = 12 .. 128) and omega (N_s = 24 .. 128), tolerance 0.15.
/// The same term is in the linear eigenvalue (BDF2 runs at N_s = 20 .. 320, not repeated
/// here: `eta = eta_pen + (-4.8 + 4.0i) ds + (1326 - 1095i) ds^2 + ...`, whose limit is the
/// penalised eigenvalue to 1e-3, while a fit without the ds term is 40x worse), so the
/// "ds^2" of the linear phase measured at N_s = 20, 40, 80 is the same pre-asymptotic
/// regime. It persists with isotropic drag (R = 1) and with either tip control; its
/// source is the SI's clamp, whose segment is not pre-compressed (src/simulate/mod.rs).
#[test]
fn grid_orders_of_the_settled_beat() {
    let t0 = std::time::Instant::now();
    let study = studies::ds_study().unwrap();
    assert_settled(&study.runs);
    for (ns, r) in &study.runs {
        println!(
            "N_s {ns}: omega {:.10}, amplitude {:.10}, max strain {:.4e}",
            r.beat.omega, r.beat.amplitude, r.max_strain
        );
    }
    for fit in [
        &study.omega_fit,
        &study.omega_fit_no_ds,
        &study.amplitude_fit,
        &study.amplitude_fit_no_ds,
    ] {
        println!("least squares on N_s = {}..{}: {:?}", fit.from, fit.to, fit);
    }

    // Raw omega, N_s = 12 .. 48: order 2 (pre-asymptotic, see above; the local orders
    // rise from 2.05 to 2.09 as the opposite-signed O(ds) term gains weight).
    let so = &study.omega_coarse;
    print_study(so);
    let p = so.fitted_order.expect("an order is fitted");
    assert!((p - 2.0).abs() < 0.15, "omega: ds order {p} on N_s = 12..48");
    print_study(&study.omega);

    // Raw amplitude: the differences change sign (no monotone convergence, no order).
    print_study(&study.amplitude);
    let d = &study.amplitude_differences;
    assert!(
        d[0] < 0.0 && d[1] < 0.0 && d[4] > 0.0 && d[5] > 0.0,
        "amplitude differences {d:?}"
    );

    // Richardson-combined sequences: order 1.
    for s in [&study.amplitude_ds2_removed, &study.omega_ds2_removed] {
        let what = &s.quantity;
        print_study(s);
        let p = s.fitted_order.expect("an order is fitted");
        assert!(
            (p - 1.0).abs() < 0.15,
            "{what}: order {p}; a second-order discretisation would give >= 3"
        );
    }
    println!("N_s ladder: {:.1} s", t0.elapsed().as_secs_f64());
}

/// The penalty's stretching: for k_s -> infinity the filament tends to the inextensible
/// one, whose tension T(s, t) is finite, and the strain is T/k_s. So the largest
/// |segment length/ds - 1| over the settled beat falls like 1/k_s, with relative
/// corrections O(T/k_s) (the strain itself: 6e-2 at k_s = 1e3), which bound the local
/// exponents' deviation from 1. Fitted as the algebraic order of the strain against the
/// reference 0 with n = k_s (tolerance 0.05, several times that deviation).
///
/// Static estimate: the straight, compressed filament has strain sigma/(k_s + sigma)
/// exactly (uniform tension sigma). In the beat the drag adds to the tension, so the
/// maximum is larger by a factor that is itself independent of k_s (the inextensible
/// filament's max |T|/sigma): asserted to lie between 1 and 2 and to be the same at every
/// k_s >= 1e4 to 1%.
#[test]
fn stretching_falls_like_one_over_ks() {
    let t0 = std::time::Instant::now();
    let study = studies::ks_study().unwrap();
    let runs: Vec<(usize, BeatRun)> = study.rungs.iter().map(|r| (r.ks as usize, r.run)).collect();
    assert_settled(&runs);
    for r in &study.rungs {
        let stat = r.static_strain;
        println!(
            "k_s {:e}: max strain {:.6e}, static sigma/(k_s + sigma) {stat:.6e}, ratio {:.5}; omega {:.6}, amplitude {:.6}",
            r.ks,
            r.run.max_strain,
            r.ratio,
            r.run.beat.omega,
            r.run.beat.amplitude
        );
    }
    let ratios: Vec<f64> = study.rungs.iter().map(|r| r.ratio).collect();
    let s = &study.strain;
    print_study(s);
    let p = s.fitted_order.expect("an exponent is fitted");
    assert!((p - 1.0).abs() < 0.05, "strain ~ k_s^-{p}, expected k_s^-1");
    assert_eq!(s.asymptotic_range, Some((1000, 1_000_000)), "{:?}", s.notes);
    assert!(ratios.iter().all(|&q| q > 1.0 && q < 2.0), "{ratios:?}");
    assert!(
        ratios[1..].iter().all(|&q| (q / ratios[3] - 1.0).abs() < 0.01),
        "{ratios:?}"
    );
    println!("k_s ladder: {:.1} s", t0.elapsed().as_secs_f64());
}
