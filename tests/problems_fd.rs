//! fd2 and fd4 on the four problems (clamped or pinned base, tip or distributed
//! follower load), against closed forms at sigma = 0, by their own convergence at
//! sigma > 0, and with the pinned base's rigid rotation `y = s`, `eta = 0`.

use follower::accuracy::assess;
use follower::methods::finite_difference::{FiniteDifference, Order};
use follower::methods::shooting::cantilever_wavenumbers;
use follower::methods::Method;
use follower::problem::{Base, Load, Problem};
use num_complex::Complex64 as C64;

const ORDERS: [(Order, f64); 2] = [(Order::Second, 2.0), (Order::Fourth, 4.0)];

fn fd(problem: Problem, order: Order, n: usize) -> FiniteDifference {
    FiniteDifference::for_problem(problem, order, n).unwrap()
}

/// The first `count` roots of `tan k = tanh k` (the pinned-free beam), by Newton on
/// `f(k) = sin k cosh k - cos k sinh k` (no poles), `f' = 2 sin k sinh k`, from
/// `(m + 1/4) pi`, where `tan k ~ 1` meets `tanh k ~ 1`.
fn pinned_free_wavenumbers(count: usize) -> Vec<f64> {
    (1..=count)
        .map(|m| {
            let mut k = (m as f64 + 0.25) * std::f64::consts::PI;
            for _ in 0..50 {
                let f = k.sin() * k.cosh() - k.cos() * k.sinh();
                let step = f / (2.0 * k.sin() * k.sinh());
                k -= step;
                if step.abs() <= 1e-15 * k {
                    break;
                }
            }
            k
        })
        .collect()
}

/// The listed eigenvalues other than the rigid mode, upper members only.
fn elastic_modes(method: &FiniteDifference, sigma: f64, count: usize) -> Vec<C64> {
    let s = method.spectrum(sigma, count + 1).unwrap();
    let rigid = s.rigid_mode();
    s.eigenvalues
        .iter()
        .enumerate()
        .filter(|&(k, z)| Some(k) != rigid && z.im >= 0.0)
        .map(|(_, z)| *z)
        .take(count)
        .collect()
}

/// Orders `log2(err_N / err_2N)` against closed-form eigenvalues `-k^4` at sigma = 0.
fn check_sigma0_orders(problem: Problem, ks: &[f64]) {
    for (order, expected) in ORDERS {
        let ns = [100, 200, 400];
        let errors: Vec<Vec<f64>> = ns
            .iter()
            .map(|&n| {
                let modes = elastic_modes(&fd(problem, order, n), 0.0, ks.len());
                modes
                    .iter()
                    .zip(ks)
                    .map(|(z, k)| (*z - C64::new(-k.powi(4), 0.0)).norm() / k.powi(4))
                    .collect()
            })
            .collect();
        for (mode, k) in ks.iter().enumerate() {
            for w in 0..2 {
                let p = (errors[w][mode] / errors[w + 1][mode]).log2();
                assert!(
                    (p - expected).abs() <= 0.3,
                    "{} {order:?} mode {mode} (k = {k}): order {p} between N = {} and {} (errors {errors:?})",
                    problem.label(),
                    ns[w],
                    ns[w + 1]
                );
            }
        }
    }
}

#[test]
fn pinned_base_at_sigma_zero_is_the_pinned_free_beam_minus_k4_with_tan_k_equal_tanh_k() {
    let ks = pinned_free_wavenumbers(3);
    assert!((ks[0] - 3.9266).abs() < 1e-4, "k1 = {}", ks[0]);
    for load in [Load::Tip, Load::Distributed] {
        check_sigma0_orders(Problem::new(Base::Pinned, load), &ks);
    }
}

#[test]
fn clamped_base_with_distributed_load_at_sigma_zero_is_the_cantilever() {
    check_sigma0_orders(
        Problem::new(Base::Clamped, Load::Distributed),
        &cantilever_wavenumbers(3),
    );
}

/// Richardson without a reference: `log2(|eta_N - eta_2N| / |eta_2N - eta_4N|)` for the
/// three leading elastic modes at N = 200, 400, 800 (fd4's floor, ~1e-11 relative,
/// lies below its error at 800; the measured table is in the module doc).
#[test]
fn observed_orders_are_two_and_four_on_every_problem_at_positive_sigma() {
    for problem in Problem::ALL {
        for (order, expected) in ORDERS {
            for sigma in [20.0, 50.0, 100.0] {
                for target in elastic_modes(&fd(problem, order, 400), sigma, 3) {
                    let eta: Vec<C64> = [200, 400, 800]
                        .iter()
                        .map(|&n| fd(problem, order, n).eigenvalue_near(sigma, target).unwrap().eta)
                        .collect();
                    let p = ((eta[0] - eta[1]).norm() / (eta[1] - eta[2]).norm()).log2();
                    assert!(
                        (p - expected).abs() <= 0.3,
                        "{} {order:?} sigma {sigma}: order {p} on {target} ({eta:?})",
                        problem.label()
                    );
                }
            }
        }
    }
}

/// `A r = 0` exactly for `r_j = j` in exact arithmetic; what is listed is the rounding of
/// the Rayleigh quotient, measured ~1.5e-14 N (fd4) and exactly 0 (fd2, whose ghost
/// `y_{-1} = -y_1` is exact), far inside 1e-8 over both ranges of N.
#[test]
fn the_pinned_rigid_mode_is_listed_at_zero_to_rounding_at_every_sigma() {
    for load in [Load::Tip, Load::Distributed] {
        let problem = Problem::new(Base::Pinned, load);
        for (order, _) in ORDERS {
            for n in [60, 400, 3200] {
                let method = fd(problem, order, n);
                for sigma in [0.0, 20.0, 37.7, 100.0] {
                    let s = method.spectrum(sigma, 6).unwrap();
                    let k = s.rigid_mode().expect("a pinned base lists its rigid mode");
                    assert!(
                        s.eigenvalues[k].norm() <= 1e-8,
                        "{} {order:?} N {n} sigma {sigma}: rigid {}",
                        problem.label(),
                        s.eigenvalues[k]
                    );
                    let near = method.eigenvalue_near(sigma, C64::new(0.0, 0.0)).unwrap();
                    assert!(near.eta.norm() <= 1e-8 && near.deta_dsigma.norm() <= 1e-8);
                }
            }
        }
    }
}

/// `eta' = w^H A_1 v / w^H v` (`B_1` on a pinned base) against the eigenvalue's own
/// centred difference in sigma, at the paper's Hopf point too.
#[test]
fn deta_dsigma_matches_a_centred_difference_in_sigma_on_every_problem() {
    for problem in Problem::ALL {
        for (order, n) in [(Order::Second, 300), (Order::Fourth, 120)] {
            let method = fd(problem, order, n);
            for sigma in [20.0, 37.7, 50.0, 100.0] {
                for guess in elastic_modes(&method, sigma, 2) {
                    let t = method.eigenvalue_near(sigma, guess).unwrap();
                    let quotient = |d: f64| {
                        let p = method.eigenvalue_near(sigma + d, t.eta).unwrap().eta;
                        let m = method.eigenvalue_near(sigma - d, t.eta).unwrap().eta;
                        (p - m) / (2.0 * d)
                    };
                    let d = 1e-3;
                    let (q1, q2) = (quotient(d), quotient(2.0 * d));
                    // Truncation O(d²): q(d) - q(2d) ~ -3 err(d); roundoff ~ eps|eta|/d.
                    let own_error = (q1 - q2).norm() / 3.0 + 1e-12 * t.eta.norm() / d;
                    assert!(
                        (t.deta_dsigma - q1).norm() <= 2.0 * own_error,
                        "{} {order:?} sigma {sigma}: eta' = {} vs quotient {q1} (own error {own_error:e})",
                        problem.label(),
                        t.deta_dsigma
                    );
                }
            }
        }
    }
}

/// `accuracy::assess`'s Richardson estimate at N covers the distance to fd4 at 4N (whose
/// own error is 256 times smaller); the rigid mode's truth is 0.
#[test]
fn fd4_error_estimates_cover_the_difference_to_fd4_at_four_times_n() {
    for problem in Problem::ALL {
        for sigma in [20.0, 50.0, 100.0] {
            let (coarse, fine) = (fd(problem, Order::Fourth, 200), fd(problem, Order::Fourth, 800));
            let a = assess(&coarse, sigma, 6, None).unwrap();
            let rigid = a.spectrum.rigid_mode();
            let resolved = a.resolved.iter().filter(|&&r| r).count();
            assert!(
                resolved >= 3,
                "{} sigma {sigma}: {resolved} of 6 resolved",
                problem.label()
            );
            for (k, &eta) in a.spectrum.eigenvalues.iter().enumerate() {
                if !a.resolved[k] {
                    continue;
                }
                let truth = if Some(k) == rigid {
                    C64::new(0.0, 0.0)
                } else {
                    fine.eigenvalue_near(sigma, eta).unwrap().eta
                };
                let estimate = a.errors[k].unwrap();
                assert!(
                    (eta - truth).norm() <= estimate,
                    "{} sigma {sigma} #{k}: {eta} vs {truth} at 4N, estimate {estimate:e}",
                    problem.label()
                );
            }
        }
    }
}

/// The pinned base's first real crossing (pinned/tip: an eigenvalue near -2.31 at
/// sigma = 20 reaches 0 before sigma = 37.7) found on the deflated matrix by the
/// secant method in sigma, and cross-checked by its own `eta'`: Newton's step
/// `-eta / eta'` from either side of the root lands on it. fd4 at N = 400 and 800
/// agree to fd4's truncation (order 4: 1/16 of the N = 200-400 difference, within 2x).
#[test]
fn the_pinned_real_crossing_is_a_simple_zero_of_the_deflated_eigenvalue() {
    let problem = Problem::new(Base::Pinned, Load::Tip);
    let crossing = |n: usize| {
        let method = fd(problem, Order::Fourth, n);
        let mut guess = C64::new(-2.31, 0.0);
        let (mut s0, mut s1) = (20.0, 20.5);
        let mut e0 = method.elastic_eigenvalue_near(s0, guess).unwrap().eta.re;
        for _ in 0..50 {
            let t = method.elastic_eigenvalue_near(s1, guess).unwrap();
            guess = t.eta;
            let step = -t.eta.re * (s1 - s0) / (t.eta.re - e0);
            (s0, e0, s1) = (s1, t.eta.re, s1 + step);
            if step.abs() <= 1e-13 * s1 {
                break;
            }
        }
        let at = method.elastic_eigenvalue_near(s1, C64::new(0.0, 0.0)).unwrap();
        let below = method.elastic_eigenvalue_near(s1 - 0.01, at.eta).unwrap();
        let newton = s1 - 0.01 - below.eta.re / below.deta_dsigma.re;
        assert!(
            (newton - s1).abs() <= 1e-3,
            "N {n}: Newton from below lands at {newton}, secant root {s1}"
        );
        assert!(at.eta.norm() <= 1e-9 && at.deta_dsigma.re > 0.0, "N {n}: {at:?}");
        s1
    };
    let (c200, c400, c800) = (crossing(200), crossing(400), crossing(800));
    eprintln!("pinned/tip real crossing, fd4: N = 200 {c200}, 400 {c400}, 800 {c800}");
    assert!((20.0..37.7).contains(&c800), "crossing at {c800}");
    // `spectrum` there lists both: the rigid value and the crossing one near 0, each
    // polished on its own (the shift-invert value alone is off by ~eps ||B|| ~ 1e-3).
    let s = fd(problem, Order::Fourth, 800).spectrum(c800, 4).unwrap();
    let rigid = s.rigid_mode().unwrap();
    let near: Vec<C64> = (0..4).filter(|&k| k != rigid).map(|k| s.eigenvalues[k]).collect();
    assert!(
        near.iter().any(|z| z.norm() <= 1e-7),
        "at the crossing {c800}: {:?}",
        s.eigenvalues
    );
    let (d1, d2) = ((c200 - c400).abs(), (c400 - c800).abs());
    assert!(d2 <= 2.0 * d1 / 16.0 && d2 >= d1 / 32.0, "differences {d1:e}, {d2:e}");
}

/// fd4 against the independent methods: shooting on the exact characteristic equation
/// and Chebyshev collocation (default resolutions), at the three leading elastic
/// modes. Each must lie within fd4's own error estimate at N = 800 (Richardson over
/// 800, 400, 200), which must call the eigenvalue resolved.
#[test]
fn fd4_agrees_with_shooting_and_chebyshev_within_its_estimate_on_every_problem() {
    use follower::budget::TimeLimit;
    use follower::methods::MethodKind;
    for problem in Problem::ALL {
        let shoot = MethodKind::Shoot.build_for(problem, None, TimeLimit::DEFAULT).unwrap();
        let cheb = MethodKind::Cheb.build_for(problem, None, TimeLimit::DEFAULT).unwrap();
        let method = fd(problem, Order::Fourth, 800);
        for sigma in [20.0, 50.0, 100.0] {
            let a = assess(&method, sigma, 6, None).unwrap();
            let rigid = a.spectrum.rigid_mode();
            let mut compared = 0;
            for (k, &eta) in a.spectrum.eigenvalues.iter().enumerate() {
                if Some(k) == rigid || eta.im < 0.0 || compared == 3 {
                    continue;
                }
                compared += 1;
                assert!(a.resolved[k], "{} sigma {sigma}: {eta} not resolved", problem.label());
                let estimate = a.errors[k].unwrap();
                for other in [&shoot, &cheb] {
                    let z = other.eigenvalue_near(sigma, eta).unwrap().eta;
                    assert!(
                        (z - eta).norm() <= estimate,
                        "{} sigma {sigma}: fd4 {eta} vs {} {z} (|diff| {:e}, estimate {estimate:e})",
                        problem.label(),
                        other.name(),
                        (z - eta).norm()
                    );
                }
            }
            assert_eq!(compared, 3, "{} sigma {sigma}", problem.label());
        }
    }
}
