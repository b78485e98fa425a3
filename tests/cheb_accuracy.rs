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
