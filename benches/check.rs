//! The main job, end to end: every claim of the paper (`cargo bench --bench check`).

use criterion::{criterion_group, criterion_main, Criterion};

fn check(c: &mut Criterion) {
    let mut group = c.benchmark_group("follower_check");
    group.sample_size(10);
    group.bench_function("all_claims", |b| b.iter(|| follower::claims::check(None).unwrap()));
    group.finish();
}

criterion_group!(benches, check);
criterion_main!(benches);
