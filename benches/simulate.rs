//! The nonlinear simulation's speed (`cargo bench --bench simulate`): time steps at the
//! SI's resolution (N_s = 100, dt = 1e-5, backward Euler; and BDF2) on a settled beat
//! at sigma = 1.3 sigma0, viscous and viscoelastic, on one core. A step is one band-LU
//! factorisation plus ~3.7 chord updates (src/simulate/mod.rs).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use follower::simulate::{InitialShape, Scheme, Simulation, SimulationOptions};
use follower::viscoelastic::{Fluid, ViscousCritical};

fn settled(fluid: Fluid, options: SimulationOptions) -> Simulation {
    let mut sim = Simulation::new(
        1.3 * ViscousCritical::from_references().unwrap().sigma0,
        fluid,
        options,
        InitialShape::Parabola { amplitude: 0.3 },
    )
    .unwrap();
    sim.run(0.05, 1000).unwrap();
    sim
}

fn steps(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let mut group = c.benchmark_group("simulate_100_steps");
    group.sample_size(20);
    group.throughput(Throughput::Elements(100));
    for (name, fluid, scheme, ns) in [
        ("viscous_be", Fluid::new(1.0, 0.0).unwrap(), Scheme::BackwardEuler, 100),
        ("viscous_bdf2", Fluid::new(1.0, 0.0).unwrap(), Scheme::Bdf2, 100),
        (
            "beta0.5_lw3.5_be",
            Fluid::new(0.5, 3.5 / ViscousCritical::from_references().unwrap().omega0).unwrap(),
            Scheme::BackwardEuler,
            100,
        ),
        ("viscous_bdf2", Fluid::new(1.0, 0.0).unwrap(), Scheme::Bdf2, 40),
    ] {
        let options = SimulationOptions::default().with_ns(ns).with_scheme(scheme);
        let mut sim = settled(fluid, options);
        group.bench_function(BenchmarkId::new(name, ns), |b| {
            b.iter(|| {
                for _ in 0..100 {
                    sim.step().unwrap();
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, steps);
criterion_main!(benches);
