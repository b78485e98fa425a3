//! Per-method cost of one spectrum at the Hopf point and of one Hopf-point polish,
//! at each method's default resolution (`cargo bench`).

use criterion::{criterion_group, criterion_main, Criterion};
use follower::methods::MethodKind;
use std::hint::black_box;

/// The paper's printed Hopf point, used as the working point and the seed.
const SIGMA0: f64 = 37.7;
const OMEGA0: f64 = 191.0;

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
            b.iter(|| method.polish_hopf(black_box(SIGMA0), OMEGA0).unwrap())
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
            b.iter(|| method.polish_exceptional(black_box((19.5, 20.5)), -121.0, 8).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, spectrum, hopf_polish, exceptional_polish);
criterion_main!(benches);
