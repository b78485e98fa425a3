//! The finite differences' polish by block shift-invert ([`Method::values_near`]: the
//! pair nearest an exceptional point, the values nearest 0 at a real crossing) against
//! two independent references: the same polish on full certified spectra (the
//! trait's default, [`nearest_in_spectrum`], the path every polish took before), and
//! shooting's critical points (the exact characteristic equation), which fd must meet
//! within its own discretisation error.

use follower::critical::{estimate_errors, find_critical, CriticalPoints, ScanOptions};
use follower::methods::finite_difference::{FiniteDifference, Order};
use follower::methods::shooting::Shooting;
use follower::methods::{nearest_in_spectrum, Method, Tracked};
use follower::problem::{Problem, Result};
use follower::spectrum::Spectrum;
use follower::C64;

/// fd with [`Method::values_near`] left at the trait's default: every value from a
/// full certified spectrum (the old polish).
struct FullSpectra<'a>(&'a FiniteDifference);

impl Method for FullSpectra<'_> {
    fn name(&self) -> &'static str {
        self.0.name()
    }
    fn problem(&self) -> Problem {
        self.0.problem()
    }
    fn resolution(&self) -> Option<usize> {
        self.0.resolution()
    }
    fn convergence(&self) -> follower::methods::Convergence {
        self.0.convergence()
    }
    fn spectrum(&self, sigma: f64, count: usize) -> Result<Spectrum> {
        self.0.spectrum(sigma, count)
    }
    fn eigenvalue_near(&self, sigma: f64, guess: C64) -> Result<Tracked> {
        self.0.eigenvalue_near(sigma, guess)
    }
    fn with_resolution(&self, n: usize) -> Result<Box<dyn Method>> {
        self.0.with_resolution(n)
    }
}

/// The pairs and values nearest a target agree with a full spectrum's, on every
/// problem, around the exceptional points and at and around the real crossings below
/// 200 (the targets are shooting's), for both orders: the crossing's values nearest
/// 0 to their noise (2e-9 absolute); for a pair, its mean and squared gap, the smooth quantities the polish
/// solves on. Not at the exceptional point itself, where the full spectrum's single
/// vectors of a nearly defective pair put noise ~4e-8 relative on its mean (fd4
/// N = 300, `measure_pair_smoothness`; the block's: 2e-12).
#[test]
fn values_near_a_target_are_the_full_spectrums_on_every_problem() {
    for problem in Problem::ALL {
        let exact = find_critical(&Shooting::for_problem(problem).unwrap(), &ScanOptions::default()).unwrap();
        for (order, n) in [(Order::Fourth, 300), (Order::Second, 400)] {
            let fd = FiniteDifference::for_problem(problem, order, n).unwrap();
            for e in &exact.exceptional {
                for ds in [-0.3, -0.01, 0.01, 0.3] {
                    let sigma = e.sigma + ds;
                    let fast = fd.values_near(sigma, e.eta, 2, 8).unwrap();
                    let full = nearest_in_spectrum(&fd, sigma, e.eta, 2, 8).unwrap();
                    let (m_fast, m_full) = (0.5 * (fast[0] + fast[1]), 0.5 * (full[0] + full[1]));
                    let (g_fast, g_full) = ((fast[0] - fast[1]).powi(2), (full[0] - full[1]).powi(2));
                    let scale = e.eta.abs().max(1.0);
                    assert!(
                        (m_fast - m_full).norm() <= 1e-10 * scale && (g_fast - g_full).norm() <= 1e-8 * scale * scale,
                        "{} {order:?} sigma {sigma}: block {fast:?} full {full:?}",
                        problem.label()
                    );
                }
            }
            let take = if problem.has_rigid_mode() { 2 } else { 1 };
            for c in &exact.real_crossings {
                for ds in [-0.3, -1e-3, 0.0, 1e-3, 0.3] {
                    let sigma = (c.sigma + ds).max(0.0);
                    let sum = |v: Vec<C64>| -> f64 { v.iter().map(|z| z.re).sum() };
                    let fast = sum(fd.values_near(sigma, 0.0, take, 8).unwrap());
                    let full = sum(nearest_in_spectrum(&fd, sigma, 0.0, take, 8).unwrap());
                    // Both carry their LU vectors' noise, ~5e-10 absolute on a value
                    // near 0 (`measure_crossing_smoothness`).
                    assert!(
                        (fast - full).abs() <= 2e-9,
                        "{} {order:?} sigma {sigma}: block {fast} full {full}",
                        problem.label()
                    );
                }
            }
        }
    }
}

/// The critical points of both polishes, with their error estimates at N/2.
fn both_polishes(fd: &FiniteDifference) -> (CriticalPoints, CriticalPoints) {
    let mut fast = find_critical(fd, &ScanOptions::default()).unwrap();
    estimate_errors(fd, &mut fast).unwrap();
    let old = FullSpectra(fd);
    let mut full = follower::critical::polish_from(&old, &fast).unwrap();
    estimate_errors(&old, &mut full).unwrap();
    (fast, full)
}

/// On every problem at a resolution where fd's discretisation error is well above
/// its noise (fd4 N = 300: ~1e-7 relative; fd2 N = 400: ~4e-5), the block polish
/// finds the exceptional points and real crossings the full-spectrum polish finds,
/// within the noise each measured, and both lie within fd's own error estimate
/// (Richardson against N/2, times 3) of shooting's.
#[test]
fn the_block_polish_meets_the_full_spectrum_polish_and_shooting() {
    for problem in Problem::ALL {
        let exact = find_critical(&Shooting::for_problem(problem).unwrap(), &ScanOptions::default()).unwrap();
        for (order, n) in [(Order::Fourth, 300), (Order::Second, 400)] {
            let fd = FiniteDifference::for_problem(problem, order, n).unwrap();
            let (fast, full) = both_polishes(&fd);
            let label = format!("{} {order:?} N {n}", problem.label());
            assert_eq!(fast.exceptional.len(), exact.exceptional.len(), "{label}");
            assert_eq!(fast.real_crossings.len(), exact.real_crossings.len(), "{label}");
            for (f, s) in fast.exceptional.iter().zip(&exact.exceptional) {
                let err = f.sigma_error.unwrap();
                assert_eq!(f.merge, s.merge, "{label}");
                // The block's exceptional points against shooting's (the full polish's
                // differ from the block's by the full spectra's larger noise).
                assert!(
                    (f.sigma - s.sigma).abs() <= 3.0 * err,
                    "{label}: block {f:?} shoot {s:?}"
                );
                assert!(
                    (f.eta - s.eta).abs() <= 3.0 * f.eta_error.unwrap(),
                    "{label}: block {f:?} shoot {s:?}"
                );
            }
            for ((f, o), s) in fast
                .real_crossings
                .iter()
                .zip(&full.real_crossings)
                .zip(&exact.real_crossings)
            {
                let err = f.sigma_error.unwrap();
                assert!(
                    (f.sigma - o.sigma).abs() <= 1e-3 * err,
                    "{label}: block {f:?} full {o:?}"
                );
                assert!(
                    (f.sigma - s.sigma).abs() <= 3.0 * err,
                    "{label}: block {f:?} shoot {s:?}"
                );
                assert!(
                    (f.deta_dsigma - s.deta_dsigma).abs() <= 1e-3 * s.deta_dsigma.abs(),
                    "{label}: block {f:?} shoot {s:?}"
                );
            }
        }
    }
}

/// Development measurement (not a check): both polishes at the default resolutions on
/// every problem, against shooting: the values, their estimates and the time.
/// `cargo test --release --test fd_polish measure -- --ignored --nocapture`
#[test]
#[ignore]
fn measure_both_polishes_at_the_default_resolution() {
    let order = match std::env::var("FD_ORDER").as_deref() {
        Ok("2") => Order::Second,
        _ => Order::Fourth,
    };
    for problem in Problem::ALL {
        let exact = find_critical(&Shooting::for_problem(problem).unwrap(), &ScanOptions::default()).unwrap();
        let n = follower::methods::MethodKind::Fd4
            .default_resolution_for(problem)
            .unwrap();
        let n = match order {
            Order::Fourth => n,
            Order::Second => follower::methods::MethodKind::Fd2
                .default_resolution_for(problem)
                .unwrap(),
        };
        let fd = FiniteDifference::for_problem(problem, order, n).unwrap();
        let t = std::time::Instant::now();
        let mut fast = find_critical(&fd, &ScanOptions::default()).unwrap();
        let t_find = t.elapsed().as_secs_f64();
        let t = std::time::Instant::now();
        estimate_errors(&fd, &mut fast).unwrap();
        let t_est = t.elapsed().as_secs_f64();
        let old = FullSpectra(&fd);
        let t = std::time::Instant::now();
        let mut full = follower::critical::polish_from(&old, &fast).unwrap();
        estimate_errors(&old, &mut full).unwrap();
        let t_old = t.elapsed().as_secs_f64();
        println!(
            "{} {} N {n}: find {t_find:.3} s, estimate {t_est:.3} s; old polish + estimate {t_old:.3} s",
            problem.label(),
            fd.name()
        );
        for ((f, o), s) in fast.exceptional.iter().zip(&full.exceptional).zip(&exact.exceptional) {
            println!(
                "  EP block sigma {:.15} ± {:.1e} eta {:.12} ± {:.1e} | full sigma {:.15} ± {:.1e} eta {:.12} ± {:.1e} | shoot {:.15} {:.12} (block off {:.1e}, full off {:.1e})",
                f.sigma,
                f.sigma_error.unwrap_or(f64::NAN),
                f.eta,
                f.eta_error.unwrap_or(f64::NAN),
                o.sigma,
                o.sigma_error.unwrap_or(f64::NAN),
                o.eta,
                o.eta_error.unwrap_or(f64::NAN),
                s.sigma,
                s.eta,
                (f.sigma - s.sigma).abs(),
                (o.sigma - s.sigma).abs()
            );
        }
        for ((f, o), s) in fast
            .real_crossings
            .iter()
            .zip(&full.real_crossings)
            .zip(&exact.real_crossings)
        {
            println!(
                "  RC block sigma {:.15} ± {:.1e} slope {:.10} | full {:.15} ± {:.1e} slope {:.10} | shoot {:.15} {:.10}",
                f.sigma,
                f.sigma_error.unwrap_or(f64::NAN),
                f.deta_dsigma,
                o.sigma,
                o.sigma_error.unwrap_or(f64::NAN),
                o.deta_dsigma,
                s.sigma,
                s.deta_dsigma
            );
        }
    }
}

/// Development measurement: the pair's mean and squared gap on sigma* ± 1e-4 from
/// both paths, and their scatter about a line.
#[test]
#[ignore]
fn measure_pair_smoothness() {
    let n: usize = std::env::var("FD_N").ok().and_then(|s| s.parse().ok()).unwrap_or(300);
    let order = match std::env::var("FD_ORDER").as_deref() {
        Ok("2") => Order::Second,
        _ => Order::Fourth,
    };
    for problem in [Problem::PAPER] {
        let exact = find_critical(&Shooting::for_problem(problem).unwrap(), &ScanOptions::default()).unwrap();
        let fd = FiniteDifference::for_problem(problem, order, n).unwrap();
        for e in &exact.exceptional {
            let xs: Vec<f64> = (-6..=6).map(|j| j as f64 * 2e-6 * e.sigma).collect();
            for (name, f) in [
                (
                    "block",
                    Box::new(|s: f64| fd.values_near(s, e.eta, 2, 8).unwrap()) as Box<dyn Fn(f64) -> Vec<C64>>,
                ),
                (
                    "full",
                    Box::new(|s: f64| nearest_in_spectrum(&fd, s, e.eta, 2, 8).unwrap()),
                ),
            ] {
                let t = std::time::Instant::now();
                let vals: Vec<(f64, f64)> = xs
                    .iter()
                    .map(|x| {
                        let v = f(e.sigma + x);
                        ((0.5 * (v[0] + v[1])).re, ((v[0] - v[1]) * (v[0] - v[1])).re)
                    })
                    .collect();
                let el = t.elapsed().as_secs_f64() / xs.len() as f64;
                let fit = |ys: Vec<f64>| {
                    let f = follower::stats::line_fit(&xs, &ys).unwrap();
                    (f.slope, f.residual_std())
                };
                let (sm, rm) = fit(vals.iter().map(|v| v.0).collect());
                let (sg, rg) = fit(vals.iter().map(|v| v.1).collect());
                println!(
                    "{} N {n} EP {:.4}: {name}: mean {:.12} slope {sm:.4e} rms {rm:.2e}; gap2 {:.6e} slope {sg:.4e} rms {rg:.2e}; {el:.2e} s/eval",
                    fd.name(),
                    e.sigma,
                    vals[6].0,
                    vals[6].1
                );
            }
        }
    }
}

/// Development measurement: the crossing function (values nearest 0, summed) on
/// sigma* ± 1.2e-5 sigma* from both paths, and its scatter about a line.
#[test]
#[ignore]
fn measure_crossing_smoothness() {
    let n: usize = std::env::var("FD_N").ok().and_then(|s| s.parse().ok()).unwrap_or(300);
    let order = match std::env::var("FD_ORDER").as_deref() {
        Ok("2") => Order::Second,
        _ => Order::Fourth,
    };
    for problem in Problem::ALL.into_iter().filter(|p| p.has_rigid_mode()) {
        let exact = find_critical(&Shooting::for_problem(problem).unwrap(), &ScanOptions::default()).unwrap();
        let fd = FiniteDifference::for_problem(problem, order, n).unwrap();
        for c in &exact.real_crossings {
            let xs: Vec<f64> = (-6..=6).map(|j| j as f64 * 2e-6 * c.sigma).collect();
            for (name, f) in [
                (
                    "block",
                    Box::new(|s: f64| fd.values_near(s, 0.0, 2, 8).unwrap()) as Box<dyn Fn(f64) -> Vec<C64>>,
                ),
                (
                    "full",
                    Box::new(|s: f64| nearest_in_spectrum(&fd, s, 0.0, 2, 8).unwrap()),
                ),
            ] {
                let t = std::time::Instant::now();
                let ys: Vec<f64> = xs.iter().map(|x| f(c.sigma + x).iter().map(|z| z.re).sum()).collect();
                let el = t.elapsed().as_secs_f64() / xs.len() as f64;
                let fit = follower::stats::line_fit(&xs, &ys).unwrap();
                println!(
                    "{} {} N {n} crossing {:.4}: {name}: f {:.6e} slope {:.6e} rms {:.2e} (in sigma {:.1e}); {el:.2e} s/eval",
                    problem.label(),
                    fd.name(),
                    c.sigma,
                    ys[6],
                    fit.slope,
                    fit.residual_std(),
                    fit.residual_std() / fit.slope.abs()
                );
            }
        }
    }
}

/// Development measurement (not a check): `values_near` where the block settles (4-6
/// steps) against where it does not within its step limit and falls back to a full
/// spectrum: fd2 N = 6400 next to the exceptional points at 20.05 and 127.81, the
/// (sigma, target) pairs `critical --method fd2` asked for (six such calls there).
/// `cargo test --release --test fd_polish measure_block_fallbacks -- --ignored --nocapture`
#[test]
#[ignore]
fn measure_block_fallbacks() {
    let fd = FiniteDifference::new(Order::Second, 6400).unwrap();
    let cases = [
        ("falls back", 20.050951424419832, -121.34249179486999),
        ("falls back", 127.81092266292204, -1373.0809153560936),
        ("settles", 20.0, -121.3),
        ("settles", 127.0, -1373.0),
    ];
    for (what, sigma, target) in cases {
        let best = (0..3)
            .map(|_| {
                let t = std::time::Instant::now();
                std::hint::black_box(fd.values_near(sigma, target, 2, 8).unwrap());
                t.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min);
        let full = nearest_in_spectrum(&fd, sigma, target, 2, 8).unwrap();
        let block = fd.values_near(sigma, target, 2, 8).unwrap();
        println!(
            "{what}: sigma {sigma} target {target}: values_near {:.1} ms, {:?} (full spectrum {:?})",
            best * 1e3,
            block,
            full
        );
    }
}
