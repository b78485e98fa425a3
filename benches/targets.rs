//! One criterion bench per target of issue 13 (`cargo bench --bench targets`), the
//! library called directly on the paper's problem at the resolution the issue names.
//! Names are `<method>/<task>` and stable: criterion writes each median to
//! `target/criterion/<method>/<task>/new/estimates.json`, where `benches/peers/run`
//! and the README read them.
//!
//! Before timing, each bench computes its result once and records it in
//! `target/criterion/follower-targets.json` (the Hopf point found, or the eigenvalue
//! nearest `i omega0` at `sigma0`), so that the runner can put an error beside the
//! time; `sigma0` is shooting's polished Hopf point, the one `follower critical
//! --method shoot` reports. Settings: the micro benches 20-30 samples in 2 s; the
//! whole scans 10 samples (criterion's minimum: with one warm-up run that is 11 runs
//! of the scan, which is what makes `critical_0_1000` and fd2 dominate the total).

use criterion::{criterion_group, criterion_main, BenchmarkGroup, Criterion};
use follower::budget::TimeLimit;
use follower::critical::{estimate_errors, find_critical, polish_hopf, CriticalPoints, ScanOptions, HOPF_SEEDS};
use follower::methods::{Method, MethodKind};
use follower::problem::{Base, Load, Problem};
use follower::C64;
use serde_json::{json, Map, Value};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

/// The guess of the `eigenvalue_near` benches (issue 13: "1 + 190i at sigma0").
const GUESS: C64 = C64::new(1.0, 190.0);

type Group<'a> = BenchmarkGroup<'a, criterion::measurement::WallTime>;

/// Where the results beside the medians go (criterion's own folder).
fn results_path() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| PathBuf::from("target"), PathBuf::from);
    target.join("criterion").join("follower-targets.json")
}

/// Adds `value` under `bench` to the results file, keeping the other benches'
/// entries (a filtered run updates only what it ran).
fn record(bench: &str, value: Value) {
    let path = results_path();
    let mut all: Map<String, Value> = std::fs::read_to_string(&path)
        .ok()
        .and_then(|s| serde_json::from_str(&s).ok())
        .unwrap_or_default();
    all.insert(bench.to_string(), value);
    if let Some(dir) = path.parent() {
        let _ = std::fs::create_dir_all(dir);
    }
    let text = serde_json::to_string_pretty(&Value::Object(all)).expect("plain JSON values");
    if let Err(e) = std::fs::write(&path, text) {
        eprintln!("warning: could not write {}: {e}", path.display());
    }
}

fn method(kind: MethodKind, n: Option<usize>) -> Box<dyn Method> {
    faer::set_global_parallelism(faer::Par::Seq);
    kind.build_for(Problem::PAPER, n, TimeLimit::NONE)
        .expect("the bench's method builds")
}

/// Shooting's Hopf point: the `(sigma0, omega0)` every result is compared with.
fn hopf_point() -> (f64, f64) {
    let (sigma, omega) = HOPF_SEEDS[0];
    let p = polish_hopf(method(MethodKind::Shoot, None).as_ref(), sigma, omega).expect("shooting's Hopf point");
    (p.sigma, p.omega)
}

/// The eigenvalue nearest `i omega0` in a list.
fn nearest(values: &[C64], omega0: f64) -> C64 {
    let target = C64::new(0.0, omega0);
    *values
        .iter()
        .min_by(|a, b| (*a - target).norm().total_cmp(&(*b - target).norm()))
        .expect("a non-empty spectrum")
}

fn eta_json(eta: C64, sigma0: f64) -> Value {
    json!({ "sigma": sigma0, "eta": [eta.re, eta.im] })
}

fn hopf_json(sigma: f64, omega: f64) -> Value {
    json!({ "hopf_sigma": sigma, "hopf_omega": omega })
}

/// `follower critical` as src/cli/linear.rs runs it: the scan and polish, then the
/// error estimates (the CLI's progress bar is hidden with --json; here it is silent).
/// Without the time limit (`--no-time-limit`): it is a guard on an estimate, and on a
/// loaded machine the estimate for [0, 1000] passes 180 s and refuses the scan.
fn critical_cli(m: &dyn Method, sigma_max: f64) -> CriticalPoints {
    let options = ScanOptions::default()
        .with_range(0.0, sigma_max)
        .with_time_limit(TimeLimit::NONE);
    let mut points = find_critical(m, &options).expect("critical scan");
    estimate_errors(m, &mut points).expect("critical error estimates");
    points
}

/// Benches `routine` as `name` in `group`, recording `result` (computed once, untimed,
/// and only when criterion selects the bench) under `<group>/<name>`.
fn bench<R>(group: &mut Group, m: &dyn Method, name: &str, result: impl Fn() -> Value, routine: impl Fn() -> R) {
    let full = format!("{}/{name}", m.name());
    let mut recorded = false;
    group.bench_function(name, |b| {
        if !recorded {
            record(&full, result());
            recorded = true;
        }
        b.iter(&routine)
    });
}

fn bench_hopf_polish(group: &mut Group, name: &str, m: &dyn Method) {
    let (sigma, omega) = HOPF_SEEDS[0];
    let result = || {
        let p = polish_hopf(m, sigma, omega).expect("Hopf polish");
        hopf_json(p.sigma, p.omega)
    };
    bench(group, m, name, result, || {
        polish_hopf(m, black_box(sigma), omega).unwrap()
    });
}

fn bench_eigenvalue_near(group: &mut Group, name: &str, m: &dyn Method, sigma0: f64) {
    let result = || eta_json(m.eigenvalue_near(sigma0, GUESS).unwrap().eta, sigma0);
    bench(group, m, name, result, || {
        m.eigenvalue_near(black_box(sigma0), GUESS).unwrap()
    });
}

fn bench_spectrum(group: &mut Group, name: &str, m: &dyn Method, (sigma0, omega0): (f64, f64), count: usize) {
    let result = || eta_json(nearest(&m.spectrum(sigma0, count).unwrap().eigenvalues, omega0), sigma0);
    bench(group, m, name, result, || m.spectrum(black_box(sigma0), count).unwrap());
}

fn bench_critical(group: &mut Group, name: &str, m: &dyn Method, sigma_max: f64) {
    let result = || {
        let points = critical_cli(m, sigma_max);
        let first = points.hopf.first().expect("a Hopf point in the range");
        hopf_json(first.sigma, first.omega)
    };
    bench(group, m, name, result, || critical_cli(m, black_box(sigma_max)));
}

/// A group of micro benches (microseconds to milliseconds).
fn fast<'a>(c: &'a mut Criterion, name: &str, samples: usize) -> Group<'a> {
    let mut group = c.benchmark_group(name);
    group.sample_size(samples);
    group.warm_up_time(Duration::from_millis(500));
    group.measurement_time(Duration::from_secs(2));
    group
}

/// Whole scans (0.05-40 s today): criterion's minimum of 10 samples, one run each.
fn slow(group: &mut Group) {
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(1));
    group.measurement_time(Duration::from_secs(1));
}

fn shoot(c: &mut Criterion) {
    let hopf = hopf_point();
    let m = method(MethodKind::Shoot, None);
    let mut group = fast(c, "shoot", 30);
    bench_hopf_polish(&mut group, "hopf_polish", m.as_ref());
    bench_eigenvalue_near(&mut group, "eigenvalue_near", m.as_ref(), hopf.0);
    group.sample_size(20);
    bench_spectrum(&mut group, "spectrum_count6", m.as_ref(), hopf, 6);
    slow(&mut group);
    bench_critical(&mut group, "critical_0_200", m.as_ref(), 200.0);
    bench_critical(&mut group, "critical_0_1000", m.as_ref(), 1000.0);
    bench_spectrum_distributed(&mut group);
    group.finish();
}

/// The clamped filament under the distributed load at sigma = 1e4, count 6 (`follower
/// spectrum --method shoot --load distributed --sigma 1e4`): no closed form, every `D`
/// is the Taylor recursion. Records the leading eigenvalue.
fn bench_spectrum_distributed(group: &mut Group) {
    let problem = Problem::new(Base::Clamped, Load::Distributed);
    let m = MethodKind::Shoot
        .build_for(problem, None, TimeLimit::NONE)
        .expect("the bench's method builds");
    let sigma = 1e4;
    let result = || eta_json(m.spectrum(sigma, 6).unwrap().eigenvalues[0], sigma);
    bench(group, m.as_ref(), "spectrum_distributed_1e4", result, || {
        m.spectrum(black_box(sigma), 6).unwrap()
    });
}

fn cheb(c: &mut Criterion) {
    let hopf = hopf_point();
    let m16 = method(MethodKind::Cheb, Some(16));
    let m = method(MethodKind::Cheb, None);
    let mut group = fast(c, "cheb", 30);
    bench_hopf_polish(&mut group, "hopf_polish_n16", m16.as_ref());
    bench_hopf_polish(
        &mut group,
        &format!("hopf_polish_n{}", m.resolution().unwrap()),
        m.as_ref(),
    );
    bench_eigenvalue_near(&mut group, "eigenvalue_near_n16", m16.as_ref(), hopf.0);
    bench_spectrum(&mut group, "spectrum_n16", m16.as_ref(), hopf, 2);
    slow(&mut group);
    bench_critical(&mut group, "critical_0_200", m.as_ref(), 200.0);
    group.finish();
}

/// fd4 and fd2: `critical` over [0, 200] at the default N, and the certified spectrum
/// (count 8, Krylov–Schur and its polish) at the Hopf point there; fd2 also one
/// eigenvalue near the guess at N = 1600 and 6400, beside SciPy's sparse shift-invert.
fn finite_differences(c: &mut Criterion) {
    let hopf = hopf_point();
    for kind in [MethodKind::Fd4, MethodKind::Fd2] {
        let m = method(kind, None);
        let mut group = fast(c, kind.name(), 20);
        if kind == MethodKind::Fd2 {
            for n in [1600, 6400] {
                let mn = method(kind, Some(n));
                bench_eigenvalue_near(&mut group, &format!("eigenvalue_near_n{n}"), mn.as_ref(), hopf.0);
            }
        }
        bench_spectrum(&mut group, "spectrum_count8", m.as_ref(), hopf, 8);
        slow(&mut group);
        bench_critical(&mut group, "critical_0_200", m.as_ref(), 200.0);
        group.finish();
    }
}

criterion_group!(benches, shoot, cheb, finite_differences);
criterion_main!(benches);
