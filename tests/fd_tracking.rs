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
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Forwards to a method and times each kind of call (development measurement only).
struct Timed<'a> {
    inner: &'a dyn Method,
    /// (calls, time) of spectrum, eigenvalue_near, scan.
    stats: Mutex<[(usize, Duration); 3]>,
}

impl<'a> Timed<'a> {
    fn new(inner: &'a dyn Method) -> Self {
        Timed {
            inner,
            stats: Mutex::new([(0, Duration::ZERO); 3]),
        }
    }
    fn record<T>(&self, k: usize, f: impl FnOnce() -> T) -> T {
        let t = Instant::now();
        let out = f();
        let mut s = self.stats.lock().unwrap();
        s[k].0 += 1;
        s[k].1 += t.elapsed();
        out
    }
    fn report(&self, what: &str) {
        let s = self.stats.lock().unwrap();
        println!(
            "{what}: spectrum {} calls {:.3} s, eigenvalue_near {} calls {:.3} s, scan {} calls {:.3} s",
            s[0].0,
            s[0].1.as_secs_f64(),
            s[1].0,
            s[1].1.as_secs_f64(),
            s[2].0,
            s[2].1.as_secs_f64()
        );
    }
}

impl Method for Timed<'_> {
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
        self.inner.with_resolution(n)
    }
    fn scan(&self, sigmas: &[f64], count: usize, progress: &dyn Progress) -> Result<Vec<Vec<C64>>> {
        self.record(2, || self.inner.scan(sigmas, count, progress))
    }
    fn scan_estimate(&self, points: usize, each: f64) -> f64 {
        self.inner.scan_estimate(points, each)
    }
}

/// Development measurement (not a check): the time of `critical`'s scan, its polish
/// and the error estimate at N/2, by call kind.
/// `cargo test --release --test fd_tracking measure -- --ignored --nocapture`
#[test]
#[ignore]
fn measure_where_critical_spends_its_time() {
    let order = match std::env::var("FD_ORDER").as_deref() {
        Ok("2") => Order::Second,
        _ => Order::Fourth,
    };
    for problem in Problem::ALL {
        let n = match order {
            Order::Second if problem.has_rigid_mode() => 3200,
            Order::Second => 6400,
            Order::Fourth => 1400,
        };
        let fd = FiniteDifference::for_problem(problem, order, n).unwrap();
        let timed = Timed::new(&fd);
        let t = Instant::now();
        let mut points = find_critical(&timed, &ScanOptions::default()).unwrap();
        let found = t.elapsed();
        timed.report(&format!(
            "{} {} find_critical {:.3} s",
            problem.label(),
            fd.name(),
            found.as_secs_f64()
        ));
        let half = fd.with_resolution(n / 2).unwrap();
        let timed_half = Timed::new(half.as_ref());
        let t = Instant::now();
        // estimate_errors builds its own companion; time it whole, then its calls at N/2.
        estimate_errors(&fd, &mut points).unwrap();
        println!("  estimate_errors {:.3} s", t.elapsed().as_secs_f64());
        drop(timed_half);
    }
}
