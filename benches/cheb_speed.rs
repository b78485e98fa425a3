//! Chebyshev collocation's issue-13 targets (`cargo bench --bench cheb_speed`): all
//! eigenvalues at N = 16, the eigenvalue near a guess at N = 16, the Hopf polish at
//! N = 16 and at the default N = 24, and the spectrum a critical scan asks for
//! (count 8 at N = 24) on each of the four problems.

use criterion::{criterion_group, criterion_main, Criterion};
use follower::critical::polish_hopf;
use follower::methods::chebyshev::Chebyshev;
use follower::methods::Method;
use follower::problem::Problem;
use num_complex::Complex64 as C64;
use std::hint::black_box;

const SIGMA: f64 = 37.7;

fn targets(c: &mut Criterion) {
    // As the CLI runs (main.rs): one thread.
    faer::set_global_parallelism(faer::Par::Seq);
    let mut group = c.benchmark_group("cheb");
    let n16 = Chebyshev::new(16).unwrap();
    let n24 = Chebyshev::new(24).unwrap();
    group.bench_function("spectrum_n16_count2", |b| {
        b.iter(|| n16.spectrum(black_box(SIGMA), 2).unwrap())
    });
    group.bench_function("eigenvalue_near_n16", |b| {
        b.iter(|| n16.eigenvalue_near(black_box(SIGMA), C64::new(1.0, 190.0)).unwrap())
    });
    group.bench_function("polish_hopf_n16", |b| {
        b.iter(|| polish_hopf(&n16, black_box(SIGMA), 191.0).unwrap())
    });
    group.bench_function("polish_hopf_n24", |b| {
        b.iter(|| polish_hopf(&n24, black_box(SIGMA), 191.0).unwrap())
    });
    for problem in Problem::ALL {
        let m = Chebyshev::for_problem(problem, 24).unwrap();
        group.bench_function(
            format!("spectrum_n24_count8_{}", problem.label().replace('/', "-")),
            |b| b.iter(|| m.spectrum(black_box(SIGMA), 8).unwrap()),
        );
    }
    group.finish();
}

criterion_group!(benches, targets);
criterion_main!(benches);
