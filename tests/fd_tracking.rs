//! fd2 and fd4 critical-point scans by tracking ([`FiniteDifference::scan`]) against
//! a fresh [`Method::spectrum`] per grid point, and the development measurement of
//! where `critical`'s time goes.

use follower::budget::Progress;
use follower::critical::{estimate_errors, find_critical, ScanOptions};
use follower::methods::finite_difference::{FiniteDifference, Order};
use follower::methods::{Method, Tracked};
use follower::problem::{Problem, Result};
use follower::spectrum::Spectrum;
use follower::C64;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Kinds of call [`Timed`] records, in slot order.
const CALLS: [&str; 5] = [
    "spectrum",
    "eigenvalue_near",
    "scan",
    "values_near (exceptional)",
    "values_near (crossing)",
];

/// (calls, time) per kind of call: the method's own, then its companion's.
type Stats = Arc<Mutex<[[(usize, Duration); 5]; 2]>>;

/// Forwards to a method and times each kind of call (development measurement only);
/// `with_resolution` wraps the companion too, recorded in its own row.
struct Timed {
    inner: Box<dyn Method>,
    row: usize,
    stats: Stats,
}

impl Timed {
    fn new(inner: Box<dyn Method>) -> Self {
        Timed {
            inner,
            row: 0,
            stats: Arc::new(Mutex::new([[(0, Duration::ZERO); 5]; 2])),
        }
    }
    fn record<T>(&self, k: usize, f: impl FnOnce() -> T) -> T {
        let t = Instant::now();
        let out = f();
        let mut s = self.stats.lock().unwrap();
        s[self.row][k].0 += 1;
        s[self.row][k].1 += t.elapsed();
        out
    }
    fn report(&self, what: &str) {
        let s = self.stats.lock().unwrap();
        for (row, who) in ["own", "companion N/2"].iter().enumerate() {
            let parts: Vec<String> = CALLS
                .iter()
                .zip(s[row].iter())
                .filter(|(_, (calls, _))| *calls > 0)
                .map(|(name, (calls, time))| format!("{name} {calls} calls {:.3} s", time.as_secs_f64()))
                .collect();
            println!("{what} [{who}]: {}", parts.join(", "));
        }
    }
}

impl Method for Timed {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn problem(&self) -> Problem {
        self.inner.problem()
    }
    fn resolution(&self) -> Option<usize> {
        self.inner.resolution()
    }
    fn convergence(&self) -> follower::methods::Convergence {
        self.inner.convergence()
    }
    fn spectrum(&self, sigma: f64, count: usize) -> Result<Spectrum> {
        self.record(0, || self.inner.spectrum(sigma, count))
    }
    fn eigenvalue_near(&self, sigma: f64, guess: C64) -> Result<Tracked> {
        self.record(1, || self.inner.eigenvalue_near(sigma, guess))
    }
    fn with_resolution(&self, n: usize) -> Result<Box<dyn Method>> {
        Ok(Box::new(Timed {
            inner: self.inner.with_resolution(n)?,
            row: 1,
            stats: self.stats.clone(),
        }))
    }
    fn scan(&self, sigmas: &[f64], count: usize, progress: &dyn Progress) -> Result<Vec<Vec<C64>>> {
        self.record(2, || self.inner.scan(sigmas, count, progress))
    }
    fn values_near(&self, sigma: f64, target: f64, k: usize, count: usize) -> Result<Vec<C64>> {
        let slot = if target == 0.0 { 4 } else { 3 };
        self.record(slot, || self.inner.values_near(sigma, target, k, count))
    }
    fn scan_estimate(&self, points: usize, each: f64) -> f64 {
        self.inner.scan_estimate(points, each)
    }
}

/// Development measurement (not a check): the time of `critical`'s scan, its polish
/// (by call kind: Hopf points by `eigenvalue_near`, exceptional points and real
/// crossings by `values_near`) and the error estimate at the companion N/2.
/// `FD_ORDER=2` for fd2; `FD_PROBLEM=clamped/tip` for one problem.
/// `cargo test --release --test fd_tracking measure_where -- --ignored --nocapture`
#[test]
#[ignore]
fn measure_where_critical_spends_its_time() {
    let order = match std::env::var("FD_ORDER").as_deref() {
        Ok("2") => Order::Second,
        _ => Order::Fourth,
    };
    let only = std::env::var("FD_PROBLEM").ok();
    for problem in Problem::ALL {
        if only.as_deref().is_some_and(|p| p != problem.label()) {
            continue;
        }
        let n = match order {
            Order::Second if problem.has_rigid_mode() => 3200,
            Order::Second => 6400,
            Order::Fourth => 1400,
        };
        let fd = FiniteDifference::for_problem(problem, order, n).unwrap();
        let timed = Timed::new(Box::new(fd.clone()));
        let t = Instant::now();
        let mut points = find_critical(&timed, &ScanOptions::default()).unwrap();
        let found = t.elapsed().as_secs_f64();
        let t = Instant::now();
        estimate_errors(&timed, &mut points).unwrap();
        let estimated = t.elapsed().as_secs_f64();
        timed.report(&format!(
            "{} {} N {n} find_critical {found:.3} s, estimate_errors {estimated:.3} s",
            problem.label(),
            fd.name(),
        ));
    }
}

/// Development measurement: eta' at shooting's Hopf point against shooting's.
#[test]
#[ignore]
fn measure_slope_against_shooting() {
    // follower critical --method shoot: sigma0, omega0, eta'.
    let (s0, w0) = (37.695430840318394, 191.25863576525086);
    let slope = C64::new(7.344802561137416, 5.342850285135589);
    for (order, n) in [(Order::Fourth, 1400), (Order::Second, 6400), (Order::Fourth, 400)] {
        let fd = FiniteDifference::for_problem(Problem::PAPER, order, n).unwrap();
        let t = fd.eigenvalue_near(s0, C64::new(0.0, w0)).unwrap();
        println!(
            "{} N {n}: eta {} (err {:.2e}), eta' {} (rel err {:.2e})",
            fd.name(),
            t.eta,
            (t.eta - C64::new(0.0, w0)).norm() / w0,
            t.deta_dsigma,
            (t.deta_dsigma - slope).norm() / slope.norm()
        );
    }
}

/// Development measurement: the tracked scan's guards over [0, 200] and [0, 1000]
/// (step 1, count 8) on every problem, and its time against fresh spectra.
#[test]
#[ignore]
fn measure_tracking_fallbacks() {
    let order = match std::env::var("FD_ORDER").as_deref() {
        Ok("2") => Order::Second,
        _ => Order::Fourth,
    };
    let top: f64 = std::env::var("FD_TOP")
        .ok()
        .and_then(|t| t.parse().ok())
        .unwrap_or(200.0);
    for problem in Problem::ALL {
        let n = match order {
            Order::Second if problem.has_rigid_mode() => 3200,
            Order::Second => 6400,
            Order::Fourth => 1400,
        };
        let fd = FiniteDifference::for_problem(problem, order, n)
            .unwrap()
            .with_time_limit(follower::budget::TimeLimit::NONE);
        let sigmas: Vec<f64> = (0..=top as usize).map(|i| i as f64).collect();
        let t = Instant::now();
        let (values, stats) = fd.tracked_scan(&sigmas, 8, &follower::budget::Silent).unwrap();
        let tracked = t.elapsed().as_secs_f64();
        let mut worst = 0.0f64;
        let t = Instant::now();
        for (s, list) in sigmas.iter().zip(&values).step_by(if top > 300.0 { 25 } else { 5 }) {
            let fresh = fd.spectrum(*s, 8).unwrap().eigenvalues;
            let scale = fresh.iter().map(|z| z.norm()).fold(1.0, f64::max);
            for (a, b) in list.iter().zip(&fresh) {
                worst = worst.max((a - b).norm() / scale);
            }
        }
        println!(
            "{} {} N {n} [0, {top}]: tracked scan {tracked:.3} s ({:?}); fresh spectra at every 5th/25th point {:.3} s; worst difference {worst:.1e}",
            problem.label(),
            fd.name(),
            stats,
            t.elapsed().as_secs_f64()
        );
    }
}

/// The tracked scan lists, at every grid point, the leading values a fresh certified
/// spectrum lists (the reference: `spectrum`'s Krylov–Schur with the energy-bound
/// certificate), on every problem, through the exceptional points below sigma = 60
/// (clamped/tip at 20.05, Leipholz's clamped/distributed at 40.05) and the pinned
/// real crossing at 20.19.
#[test]
fn the_tracked_scan_lists_what_fresh_spectra_list_on_every_problem() {
    let sigmas: Vec<f64> = (0..=60).map(|i| i as f64).collect();
    for problem in Problem::ALL {
        for (order, n) in [(Order::Fourth, 300), (Order::Second, 400)] {
            let fd = FiniteDifference::for_problem(problem, order, n).unwrap();
            let (values, stats) = fd.tracked_scan(&sigmas, 8, &follower::budget::Silent).unwrap();
            assert!(
                stats.tracked > 0,
                "{} {order:?}: nothing tracked ({stats:?})",
                problem.label()
            );
            for (s, list) in sigmas.iter().zip(&values) {
                let fresh = fd.spectrum(*s, 8).unwrap().eigenvalues;
                assert_eq!(list.len(), fresh.len());
                let scale = fresh.iter().map(|z| z.norm()).fold(1.0, f64::max);
                for (a, b) in list.iter().zip(&fresh) {
                    // The band and sparse LUs' rounding enter the Rayleigh quotients
                    // to second order: ~1e-12 relative here.
                    assert!(
                        (a - b).norm() <= 1e-9 * scale,
                        "{} {order:?} N {n} sigma {s}: tracked {list:?} fresh {fresh:?}",
                        problem.label()
                    );
                }
            }
        }
    }
}
