//! Shooting and the 256-bit reference on the four problems: clamped or pinned base,
//! tip or distributed follower load.
//!
//! Truths: closed forms at sigma = 0 (the cantilever `1 + cos k cosh k = 0` for a
//! clamped base under either load, the pinned-free beam `tan k = tanh k` plus the
//! rigid mode, both solved by Newton here), and the 256-bit reference
//! (`follower::reference::*_for`, an independent evaluation of `D` in arbitrary
//! precision: matrix exponential for the tip load, power series for the distributed
//! one, 4x4 minor rather than shooting's 2-form). Literature: Beck's column (clamped,
//! tip load) flutters at `sigma = 20.05` and Leipholz's column (clamped, distributed
//! load) at `40.05`, both printed to four digits in the survey of Langthjem & Sugiyama
//! (J. Sound Vib. 238, 2000); undamped, flutter is the first exceptional point of `L`.

use follower::accuracy::assess;
use follower::methods::shooting::{enclosure, Shooting};
use follower::problem::{Base, Load, Problem};
use follower::reference::{determinant_for, eigenvalue_for, exceptional_for, real_crossing_for, ReferenceOptions};
use follower::{Method, C64};

const PINNED_TIP: Problem = Problem::new(Base::Pinned, Load::Tip);
const CLAMPED_DISTRIBUTED: Problem = Problem::new(Base::Clamped, Load::Distributed);
const PINNED_DISTRIBUTED: Problem = Problem::new(Base::Pinned, Load::Distributed);

/// Newton on `f` from `k0` (`df` its derivative).
fn newton(f: impl Fn(f64) -> f64, df: impl Fn(f64) -> f64, k0: f64) -> f64 {
    let mut k = k0;
    for _ in 0..60 {
        let step = f(k) / df(k);
        k -= step;
        if step.abs() <= 1e-16 * k.abs() {
            break;
        }
    }
    k
}

/// The eigenvalues at sigma = 0 in decreasing order: `-k^4` with `cos k + 1/cosh k = 0`
/// (clamped) or `sin k - cos k tanh k = 0` (pinned, after the rigid mode `0`).
fn unloaded(base: Base, count: usize) -> Vec<f64> {
    let pi = std::f64::consts::PI;
    match base {
        Base::Clamped => (1..=count)
            .map(|n| {
                let k = newton(
                    |k| k.cos() + 1.0 / k.cosh(),
                    |k| -k.sin() - k.tanh() / k.cosh(),
                    (n as f64 - 0.5) * pi,
                );
                -k.powi(4)
            })
            .collect(),
        Base::Pinned => std::iter::once(0.0)
            .chain((1..count).map(|n| {
                let k = newton(
                    |k| k.sin() - k.cos() * k.tanh(),
                    |k| k.cos() + k.sin() * k.tanh() - k.cos() / k.cosh().powi(2),
                    (n as f64 + 0.25) * pi,
                );
                -k.powi(4)
            }))
            .collect(),
    }
}

#[test]
fn unloaded_spectra_are_the_cantilever_and_the_pinned_free_beam() {
    for problem in Problem::ALL {
        let s = Shooting::for_problem(problem).unwrap().spectrum(0.0, 6).unwrap();
        for (eta, exact) in s.eigenvalues.iter().zip(unloaded(problem.base, 6)) {
            assert!(
                (eta - exact).norm() <= 1e-13 * exact.abs().max(1.0),
                "{}: {eta} vs {exact}",
                problem.label()
            );
        }
        assert_eq!(
            s.rigid_mode().is_some(),
            problem.has_rigid_mode(),
            "{}",
            problem.label()
        );
    }
}

/// Shooting's leading eigenvalues against the 256-bit reference seeded by them, with
/// the error estimate of `accuracy` covering the true error.
#[test]
fn shooting_matches_the_reference_and_its_estimates_cover_the_error() {
    let opts = ReferenceOptions::default();
    let mut failures = Vec::new();
    for problem in [PINNED_TIP, CLAMPED_DISTRIBUTED, PINNED_DISTRIBUTED] {
        let mut worst = 0.0_f64;
        let shoot = Shooting::for_problem(problem).unwrap();
        for sigma in [0.0, 20.0, 50.0, 100.0, 500.0] {
            let a = assess(&shoot, sigma, 6, None).unwrap();
            for (k, &z) in a.spectrum.eigenvalues.iter().enumerate() {
                let r = eigenvalue_for(problem, sigma, z, &opts).unwrap();
                let truth = C64::new(r.re.approx, r.im.approx);
                let error = (truth - z).norm();
                let estimate = a.errors[k].unwrap_or(0.0);
                worst = worst.max(error / truth.norm().max(1.0));
                // Measured 1e-16..2e-15 relative; 1e-13 leaves room for other machines.
                if error > 1e-13 * truth.norm().max(1.0) || error > estimate {
                    failures.push(format!(
                        "{} sigma {sigma}: {z} vs {truth}: error {error:e}, estimate {estimate:e}",
                        problem.label()
                    ));
                }
            }
            eprintln!(
                "{} sigma {sigma}: worst relative error so far {worst:.1e}",
                problem.label()
            );
            // The rigid mode is listed whenever it is among the leading six.
            let last = a.spectrum.eigenvalues.last().unwrap().re;
            if problem.has_rigid_mode() && last < -1e-9 {
                let k = a.spectrum.rigid_mode().expect("the rigid mode is listed");
                assert!(a.spectrum.eigenvalues[k].norm() <= 1e-12, "{}", problem.label());
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// At sigma = 0 the number of eigenvalues with `Re eta >= -R` is known in closed form;
/// the argument principle over shooting's enclosure counts exactly that many (the
/// rigid mode included), so a certified spectrum misses none.
#[test]
fn the_argument_principle_counts_every_eigenvalue_and_the_rigid_mode() {
    for problem in Problem::ALL {
        let shoot = Shooting::for_problem(problem).unwrap();
        let exact = unloaded(problem.base, 8);
        for n in [1usize, 3, 6] {
            // R midway between the n-th and the (n+1)-th eigenvalue.
            let r = -0.5 * (exact[n - 1] + exact[n]);
            let count = shoot.count_in(0.0, &enclosure(0.0, r)).unwrap();
            assert_eq!(count, n as i64, "{} R = {r}", problem.label());
        }
    }
}

/// `eta = 0` is a root of `D(., sigma)` for every sigma with a pinned base, in the
/// double-precision shooting and the reference; not with a clamped one.
#[test]
fn a_pinned_base_has_the_rigid_mode_at_every_sigma() {
    let zero = C64::new(0.0, 0.0);
    for problem in Problem::ALL {
        let shoot = Shooting::for_problem(problem).unwrap();
        for sigma in [0.0, 7.0, 37.7, 150.0, 1000.0] {
            let d = shoot.derivatives(zero, sigma).unwrap();
            let r = determinant_for(problem, zero, sigma, 256).unwrap();
            if problem.has_rigid_mode() {
                assert!(d.d.norm() <= d.roundoff, "{} sigma {sigma}: {}", problem.label(), d.d);
                assert!(
                    r.d.norm() <= 1e-60 * r.d_eta.norm(),
                    "{} sigma {sigma}",
                    problem.label()
                );
            } else {
                assert!(r.d.norm() > 1e-6, "{} sigma {sigma}: {}", problem.label(), r.d);
            }
            // D_eta and D_sigma at eta = 0 agree with the reference's.
            assert!((d.d_eta - r.d_eta).norm() <= 1e-11 * r.d_eta.norm().max(1e-3));
            assert!((d.d_sigma - r.d_sigma).norm() <= 1e-11 * r.d_sigma.norm().max(1e-3));
        }
    }
}

/// The real crossing of a pinned base (a real eigenvalue through 0 beside the rigid
/// mode): located with shooting's derivatives (`D_eta(0, sigma) = 0`, Newton step
/// `D_eta / D_eta_sigma`) and solved independently by the reference; `d eta/d sigma`
/// of the crossing eigenvalue, `-2 D_eta_sigma / D_eta_eta`, agrees too.
#[test]
fn pinned_real_crossings_agree_with_the_reference() {
    let zero = C64::new(0.0, 0.0);
    for problem in [PINNED_TIP, PINNED_DISTRIBUTED] {
        let shoot = Shooting::for_problem(problem).unwrap();
        let g = |sigma: f64| shoot.derivatives(zero, sigma).unwrap();
        // The first sign change of D_eta(0, sigma) on a grid (the spectra at 20 and 50
        // show the first flexible eigenvalue crossing 0 in between).
        let grid: Vec<f64> = (0..=60).map(|i| i as f64).collect();
        let w = grid
            .windows(2)
            .find(|w| g(w[0]).d_eta.re.signum() != g(w[1]).d_eta.re.signum())
            .expect("a crossing below sigma = 60");
        let mut sigma = 0.5 * (w[0] + w[1]);
        for _ in 0..30 {
            let d = g(sigma);
            let step = d.d_eta.re / d.d_eta_sigma.re;
            sigma -= step;
            if step.abs() <= 1e-15 * sigma {
                break;
            }
        }
        let d = g(sigma);
        let slope = -2.0 * d.d_eta_sigma.re / d.d_eta_eta.re;
        let r = real_crossing_for(problem, 0.5 * (w[0] + w[1]), &ReferenceOptions::default()).unwrap();
        eprintln!(
            "{}: real crossing {} (shooting {sigma}), slope {}",
            problem.label(),
            r.sigma.decimal,
            r.deta_dsigma.decimal
        );
        assert!(
            (sigma - r.sigma.approx).abs() <= 1e-12 * sigma,
            "{}: {sigma} vs {}",
            problem.label(),
            r.sigma.decimal
        );
        assert!((slope - r.deta_dsigma.approx).abs() <= 1e-9 * slope.abs());
        // The crossing eigenvalue has grown past 0 just beyond, as the slope says.
        let after = shoot.spectrum(sigma + 0.01, 3).unwrap();
        let near = after
            .eigenvalues
            .iter()
            .filter(|z| z.norm() > 1e-9)
            .min_by(|a, b| a.norm().total_cmp(&b.norm()))
            .unwrap();
        assert!((near.re - 0.01 * slope).abs() <= 1e-3 * (0.01 * slope).abs() + 1e-6);
    }
}

/// The first exceptional point `(sigma, eta)` of `problem` below `sigma_max`: where the
/// two leading real eigenvalues of shooting's spectrum have merged, refined by the
/// reference (`D = D_eta = 0`).
fn first_exceptional(problem: Problem, sigma_max: f64) -> (f64, f64) {
    let shoot = Shooting::for_problem(problem).unwrap();
    let steps = (sigma_max / 0.25) as usize;
    let (mut before, mut eta) = (0.0, 0.0);
    for i in 0..=steps {
        let sigma = i as f64 * 0.25;
        let s = shoot.spectrum(sigma, 2).unwrap();
        if s.eigenvalues[0].im.abs() > 0.0 {
            break;
        }
        before = sigma;
        eta = 0.5 * (s.eigenvalues[0].re + s.eigenvalues[1].re);
    }
    let r = exceptional_for(problem, before, eta, &ReferenceOptions::default()).unwrap();
    (r.sigma.approx, r.eta.approx)
}

/// Beck's column: `P L^2 / EI = 20.05` (Langthjem & Sugiyama 2000, Beck 1952).
#[test]
fn becks_column_flutters_at_its_printed_load() {
    let (sigma, eta) = first_exceptional(Problem::PAPER, 30.0);
    eprintln!("Beck: sigma {sigma}, eta {eta}");
    assert!((sigma - 20.05).abs() <= 0.005, "{sigma}");
}

/// Leipholz's column: `q L^3 / EI = 40.05` (Langthjem & Sugiyama 2000, Leipholz 1964).
#[test]
fn leipholzs_column_flutters_at_its_printed_load() {
    let (sigma, eta) = first_exceptional(CLAMPED_DISTRIBUTED, 60.0);
    eprintln!("Leipholz: sigma {sigma}, eta {eta}");
    assert!((sigma - 40.05).abs() <= 0.005, "{sigma}");
}

/// The step of the distributed load's recursion: worst relative error of `D` against
/// the reference at 20 points, per (theta, terms) (the table in `shooting::taylor`).
#[test]
#[ignore = "a measurement: prints the table of shooting::taylor's docs"]
fn measure_the_recursion_step() {
    use follower::methods::shooting::characteristic::integrated_determinant_with;
    let cases: Vec<(f64, C64)> = [0.0, 50.0, 500.0, 2000.0]
        .iter()
        .flat_map(|&sigma: &f64| {
            [
                C64::new(-1e2, 0.0),
                C64::new(-1e4, 0.0),
                C64::new(-1e6, 0.0),
                C64::new(100.0, 300.0),
                C64::new(0.2 * sigma * sigma, 0.05 * sigma * sigma),
            ]
            .into_iter()
            .map(move |e| (sigma, e))
        })
        .collect();
    let truth: Vec<C64> = cases
        .iter()
        .map(|&(s, e)| determinant_for(CLAMPED_DISTRIBUTED, e, s, 256).unwrap().d)
        .collect();
    for (theta, terms) in [(0.5, 16), (1.0, 19), (2.0, 25), (4.0, 34), (8.0, 48)] {
        let (mut worst, mut steps) = (0.0_f64, 0);
        for (&(sigma, eta), t) in cases.iter().zip(&truth) {
            let (d, n) = integrated_determinant_with(CLAMPED_DISTRIBUTED, eta, sigma, theta, terms).unwrap();
            steps += n;
            worst = worst.max((d - t).norm() / t.norm());
        }
        println!("| {theta} | {terms} | {steps} | {worst:.1e} |");
    }
}

/// The condition number of the pinned base (tip load): `kappa = 1` at sigma = 0 where
/// `L` is self-adjoint (the closed form of the paper's problem there too), and the
/// pairing with the adjoint eigenfunction (pinned conditions at the base, the
/// follower's at the tip) gives `d eta/d sigma = int psi (-phi'') / int psi phi`
/// equal to shooting's `-D_sigma / D_eta`: a wrong adjoint condition would not.
#[test]
fn pinned_condition_numbers_use_the_right_adjoint() {
    use follower::nonnormality::{condition_number_for, conditioning_for};
    for eta in unloaded(Base::Pinned, 4).into_iter().skip(1) {
        let kappa = condition_number_for(PINNED_TIP, 0.0, C64::new(eta, 0.0)).unwrap();
        assert!((kappa - 1.0).abs() <= 1e-10, "eta {eta}: kappa {kappa}");
    }
    let shoot = Shooting::for_problem(PINNED_TIP).unwrap();
    for sigma in [10.0, 30.0, 100.0] {
        for &z in shoot
            .spectrum(sigma, 4)
            .unwrap()
            .eigenvalues
            .iter()
            .filter(|z| z.norm() > 1e-6)
        {
            let t = shoot.eigenvalue_near(sigma, z).unwrap();
            let c = conditioning_for(PINNED_TIP, sigma, t.eta).unwrap();
            assert!(c.kappa >= 1.0 - 1e-12);
            assert!(
                (c.deta_dsigma - t.deta_dsigma).norm() <= 1e-8 * t.deta_dsigma.norm(),
                "sigma {sigma}, eta {}: {} vs {}",
                t.eta,
                c.deta_dsigma,
                t.deta_dsigma
            );
        }
    }
    assert!(condition_number_for(CLAMPED_DISTRIBUTED, 10.0, C64::new(-20.0, 0.0)).is_err());
}

/// SkellySim's clamped filament with a uniform follower density
/// (examples/stokes_tests/clamped_buckling): its tests assert decaying oscillations at
/// sigma = 72 and growing ones at 80. The leading pair of the clamped/distributed
/// operator crosses `Re eta = 0` in between, at the Hopf point the reference solves
/// (seeded from shooting's leading pair at 76).
#[test]
fn skellysim_bracket_holds_and_the_onset_lies_inside() {
    let shoot = Shooting::for_problem(CLAMPED_DISTRIBUTED).unwrap();
    let leading = |sigma: f64| shoot.spectrum(sigma, 2).unwrap().eigenvalues[0];
    assert!(leading(72.0).re < 0.0 && leading(72.0).im > 0.0);
    assert!(leading(80.0).re > 0.0 && leading(80.0).im > 0.0);
    let seed = leading(76.0);
    let h = follower::reference::hopf_for(CLAMPED_DISTRIBUTED, 76.0, seed.im, &ReferenceOptions::default()).unwrap();
    eprintln!(
        "clamped/distributed Hopf: sigma {}, omega {}, a {}",
        h.sigma.decimal, h.omega.decimal, h.a.decimal
    );
    assert!((72.0..80.0).contains(&h.sigma.approx));
    assert!(h.a.approx > 0.0, "the pair moves right through the axis");
    // Shooting's leading pair at the reference onset sits on the axis.
    let at = leading(h.sigma.approx);
    assert!(at.re.abs() <= 1e-9 * at.norm() && (at.im - h.omega.approx).abs() <= 1e-9 * h.omega.approx);
}
