//! Development measurement (not a test): `cheb`'s errors against the 256-bit reference
//! (`follower::reference`, Newton on the characteristic determinant in arbitrary
//! precision, seeded from cheb's own value and independent of it), printed for a
//! before/after comparison of a change to the Chebyshev code:
//! `cargo test --release --test cheb_accuracy -- --ignored --nocapture`.

use follower::critical::polish_hopf;
use follower::methods::chebyshev::Chebyshev;
use follower::problem::Problem;
use follower::reference::{eigenvalue_for, hopf, ReferenceOptions};
use follower::{Method, C64};

#[test]
#[ignore]
fn cheb_errors_against_the_reference() {
    let opts = ReferenceOptions::default();
    let reference = |problem: Problem, sigma: f64, z: C64| -> C64 {
        let r = eigenvalue_for(problem, sigma, z, &opts).unwrap();
        C64::new(r.re.approx, r.im.approx)
    };
    for problem in Problem::ALL {
        for n in [16, 24, 48] {
            let c = Chebyshev::for_problem(problem, n).unwrap();
            for sigma in [0.0, 20.05, 37.7, 100.0, 200.0, 1000.0] {
                let s = match c.spectrum(sigma, 4) {
                    Ok(s) => s,
                    Err(e) => {
                        println!("{} N = {n} sigma = {sigma}: {e}", problem.label());
                        continue;
                    }
                };
                let mut line = format!("{} N = {n} sigma = {sigma}: spectrum / near", problem.label());
                for z in s.eigenvalues.iter().filter(|z| z.im >= 0.0 && z.norm() > 1e-6) {
                    let r = reference(problem, sigma, *z);
                    let near = c.eigenvalue_near(sigma, *z * (1.0 + 1e-3)).unwrap().eta;
                    line += &format!(
                        "  {:.1e} / {:.1e}",
                        (z - r).norm() / r.norm(),
                        (near - r).norm() / r.norm()
                    );
                }
                println!("{line}");
            }
        }
    }
    let h_ref = hopf(37.7, 191.0, &opts).unwrap();
    let (sigma0, omega0) = (h_ref.sigma.approx, h_ref.omega.approx);
    let slope = C64::new(h_ref.a.approx, h_ref.b.approx);
    for n in [16, 24, 48] {
        let c = Chebyshev::new(n).unwrap();
        let h = polish_hopf(&c, 37.7, 191.0).unwrap();
        println!(
            "Hopf N = {n}: sigma0 {:.1e}, omega0 {:.1e}, d eta/d sigma {:.1e} (relative)",
            (h.sigma - sigma0).abs() / sigma0,
            (h.omega - omega0).abs() / omega0,
            (h.deta_dsigma - slope).norm() / slope.norm()
        );
    }
}

/// Development measurement (not a test): `eigenvalue_near`'s `eta` and `eta'`, and
/// the Hopf polish, against shooting (exact: Newton on the characteristic
/// determinant, independent of the collocation) and the 256-bit Hopf references, for
/// a before/after comparison of a change that moves bits:
/// `cargo test --release --test cheb_accuracy -- --ignored --nocapture near_and_polish`.
/// Each line `near problem N sigma distance k: eta eta' err_eta err_eta'` gives one
/// result in full (`{:e}`, so two runs can be compared bit for bit); the `summary`
/// lines give, per N, the largest and the median relative errors and how many of the
/// guesses fell back to the dense spectrum or failed.
#[test]
#[ignore]
fn near_and_polish_against_shooting() {
    use follower::methods::shooting::Shooting;
    faer::set_global_parallelism(faer::Par::Seq);
    let opts = ReferenceOptions::default();
    let rel = |a: C64, b: C64| (a - b).norm() / b.norm().max(1.0);
    for n in [16, 24, 40, 64] {
        let (mut errs, mut derrs, mut failed) = (Vec::new(), Vec::new(), 0usize);
        for problem in Problem::ALL {
            let shoot = Shooting::for_problem(problem).unwrap();
            let c = Chebyshev::for_problem(problem, n).unwrap();
            for sigma in [
                0.0,
                20.05,
                37.69543084031858,
                100.0,
                174.62371565767498,
                300.0,
                600.0,
                1000.0,
            ] {
                // The leading eigenvalues by shooting (exact), seeded from cheb's dense
                // values where cheb resolves them.
                let Ok(s) = c.spectrum(sigma, 4) else { continue };
                for (k, z) in s
                    .eigenvalues
                    .iter()
                    .enumerate()
                    .filter(|(_, z)| z.im >= 0.0 && z.norm() > 1e-6)
                {
                    let Ok(exact) = shoot.eigenvalue_near(sigma, *z) else {
                        continue;
                    };
                    for d in [3e-2, 1e-3, 1e-6, 1e-9] {
                        let guess = exact.eta * C64::new(1.0 + d, d);
                        match c.eigenvalue_near(sigma, guess) {
                            Ok(t) => {
                                let (e, de) = (rel(t.eta, exact.eta), rel(t.deta_dsigma, exact.deta_dsigma));
                                if (t.eta - exact.eta).norm() < 1e-3 * exact.eta.norm().max(1.0) {
                                    errs.push(e);
                                    derrs.push(de);
                                }
                                println!(
                                    "near {} {n} {sigma} {d:e} {k}: {:e} {:e} {:e} {:e} {e:.2e} {de:.2e}",
                                    problem.label(),
                                    t.eta.re,
                                    t.eta.im,
                                    t.deta_dsigma.re,
                                    t.deta_dsigma.im
                                );
                            }
                            Err(_) => failed += 1,
                        }
                    }
                }
            }
        }
        let stats = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            (
                v.last().copied().unwrap_or(f64::NAN),
                v.get(v.len() / 2).copied().unwrap_or(f64::NAN),
            )
        };
        let ((emax, emed), (dmax, dmed)) = (stats(&mut errs), stats(&mut derrs));
        println!(
            "summary N = {n}: {} results; eta err max {emax:.2e} median {emed:.2e}; eta' err max {dmax:.2e} median {dmed:.2e}; failed {failed}",
            errs.len()
        );
    }
    for (sigma_seed, omega_seed) in [(37.7, 191.0), (174.6, 1508.3)] {
        let h_ref = hopf(sigma_seed, omega_seed, &opts).unwrap();
        let (sigma0, omega0) = (h_ref.sigma.approx, h_ref.omega.approx);
        let slope = C64::new(h_ref.a.approx, h_ref.b.approx);
        for n in [16, 24, 40, 64] {
            let c = Chebyshev::new(n).unwrap();
            match polish_hopf(&c, sigma_seed, omega_seed) {
                Ok(h) => println!(
                    "hopf {sigma_seed} N = {n}: {:e} {:e} {:e} {:e}; sigma0 {:.2e}, omega0 {:.2e}, d eta/d sigma {:.2e} (relative)",
                    h.sigma,
                    h.omega,
                    h.deta_dsigma.re,
                    h.deta_dsigma.im,
                    (h.sigma - sigma0).abs() / sigma0,
                    (h.omega - omega0).abs() / omega0,
                    (h.deta_dsigma - slope).norm() / slope.norm()
                ),
                Err(e) => println!("hopf {sigma_seed} N = {n}: {e}"),
            }
        }
    }
}
