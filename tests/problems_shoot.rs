//! Shooting and the 256-bit reference on the four problems (clamped/pinned base, tip/distributed load).

use follower::accuracy::assess;
use follower::methods::shooting::Shooting;
use follower::problem::{Base, Load, Problem};
use follower::reference::{eigenvalue_for, ReferenceOptions};
use follower::{Method, C64};

#[test]
#[ignore]
fn explore() {
    let opts = ReferenceOptions::default();
    for p in Problem::ALL {
        for sigma in [0.0, 20.0, 50.0, 100.0, 500.0, 2000.0, 1e4] {
            let sh = Shooting::for_problem(p).unwrap();
            let t = std::time::Instant::now();
            let a = match assess(&sh, sigma, 6, None) {
                Ok(a) => a,
                Err(e) => {
                    println!("{} sigma {sigma}: {e}", p.label());
                    continue;
                }
            };
            let dt = t.elapsed().as_secs_f64();
            for (k, z) in a.spectrum.eigenvalues.iter().enumerate() {
                let r = eigenvalue_for(p, sigma, *z, &opts).unwrap();
                let tr = C64::new(r.re.approx, r.im.approx);
                let err = (tr - z).norm();
                let est = a.errors[k].unwrap_or(f64::NAN);
                println!(
                    "{} sigma {sigma} t {dt:.3}: {z:.6e} err {err:.2e} rel {:.2e} est {est:.2e} ratio {:.2}",
                    p.label(),
                    err / z.norm().max(1.0),
                    est / err
                );
            }
        }
    }
    let _ = (Base::Pinned, Load::Tip);
}

#[test]
#[ignore]
fn explore_d() {
    use follower::methods::shooting::characteristic::{
        determinant_for, distributed_determinant_with, squarings_for, steps_for, Formulation,
    };
    use follower::reference::determinant_for as ref_det;
    let opts = ReferenceOptions::default();
    for p in Problem::ALL {
        for sigma in [20.0, 500.0, 2000.0] {
            let sh = Shooting::for_problem(p).unwrap();
            let spec = sh.spectrum(sigma, 6).unwrap();
            for z in spec.eigenvalues.iter().filter(|z| z.im >= 0.0) {
                let r = eigenvalue_for(p, sigma, *z, &opts).unwrap();
                let tr = C64::new(r.re.approx, r.im.approx);
                let dref = ref_det(p, tr, sigma, 256).unwrap();
                let d = determinant_for(p, tr, C64::new(sigma, 0.0), Formulation::Compound).unwrap();
                let amp = if p.load == Load::Tip {
                    squarings_for(tr, sigma) as usize
                } else {
                    steps_for(tr, sigma).unwrap()
                };
                println!(
                    "{} sigma {sigma} eta {tr:.5e}: |dD| {:.2e} roundoff {:.2e} ratio {:.2} amp {amp} |D_eta| {:.2e} eta-floor eps|eta||D_eta| ratio {:.2}",
                    p.label(),
                    (d.d - dref.d).norm(),
                    d.roundoff,
                    (d.d - dref.d).norm() / d.roundoff,
                    dref.d_eta.norm(),
                    (d.d - dref.d).norm() / (f64::EPSILON * tr.norm() * dref.d_eta.norm()),
                );
            }
        }
    }
    // theta / terms sweep on clamped/distributed
    let p = Problem::new(Base::Clamped, Load::Distributed);
    for (theta, terms) in [(0.5, 16), (1.0, 19), (2.0, 25), (4.0, 34), (8.0, 48)] {
        let mut worst: f64 = 0.0;
        let mut steps_total = 0;
        let t = std::time::Instant::now();
        let mut evals = 0;
        for sigma in [0.0, 50.0, 500.0, 2000.0] {
            for eta in [
                C64::new(-1e2, 0.0),
                C64::new(-1e4, 0.0),
                C64::new(-1e6, 0.0),
                C64::new(100.0, 300.0),
                C64::new(0.2 * sigma * sigma, 0.05 * sigma * sigma),
            ] {
                let dref = ref_det(p, eta, sigma, 256).unwrap();
                let (d, steps) = distributed_determinant_with(Base::Clamped, eta, sigma, theta, terms).unwrap();
                for _ in 0..20 {
                    let _ = distributed_determinant_with(Base::Clamped, eta, sigma, theta, terms).unwrap();
                    evals += 1;
                }
                steps_total += steps;
                worst = worst.max((d - dref.d).norm() / dref.d.norm());
            }
        }
        println!(
            "theta {theta} terms {terms}: worst rel D err {worst:.2e}, steps {steps_total}, {:.1} us/eval",
            t.elapsed().as_secs_f64() * 1e6 / evals as f64
        );
    }
    let t = std::time::Instant::now();
    for _ in 0..400 {
        let _ = determinant_for(
            Problem::PAPER,
            C64::new(-1e4, 0.0),
            C64::new(500.0, 0.0),
            Formulation::Compound,
        )
        .unwrap();
    }
    println!("tip expm: {:.1} us/eval", t.elapsed().as_secs_f64() * 1e6 / 400.0);
}
