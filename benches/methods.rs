//! Per-method cost of one spectrum at the Hopf point and of one Hopf-point polish,
//! at each method's default resolution (`cargo bench`).

use criterion::{criterion_group, criterion_main, Criterion};
use follower::critical::{polish_exceptional, polish_hopf, EXCEPTIONAL_SEEDS, HOPF_SEEDS};
use follower::methods::MethodKind;
use std::hint::black_box;

/// The paper's printed Hopf point, used as the working point and the seed.
const SIGMA0: f64 = HOPF_SEEDS[0].0;
const OMEGA0: f64 = HOPF_SEEDS[0].1;

fn spectrum(c: &mut Criterion) {
    let mut group = c.benchmark_group("spectrum_at_sigma0_count6");
    group.sample_size(20);
    for kind in MethodKind::ALL {
        let method = kind.build(None).unwrap();
        group.bench_function(kind.name(), |b| {
            b.iter(|| method.spectrum(black_box(SIGMA0), 6).unwrap())
        });
    }
    group.finish();
}

fn hopf_polish(c: &mut Criterion) {
    let mut group = c.benchmark_group("hopf_point_polish");
    group.sample_size(20);
    for kind in MethodKind::ALL {
        let method = kind.build(None).unwrap();
        group.bench_function(kind.name(), |b| {
            b.iter(|| polish_hopf(method.as_ref(), black_box(SIGMA0), OMEGA0).unwrap())
        });
    }
    group.finish();
}

fn exceptional_polish(c: &mut Criterion) {
    let mut group = c.benchmark_group("exceptional_point_polish");
    group.sample_size(10);
    for kind in MethodKind::ALL {
        let method = kind.build(None).unwrap();
        group.bench_function(kind.name(), |b| {
            b.iter(|| polish_exceptional(method.as_ref(), black_box((19.5, 20.5)), EXCEPTIONAL_SEEDS[0].1, 8).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, spectrum, hopf_polish, exceptional_polish);
criterion_main!(benches);
