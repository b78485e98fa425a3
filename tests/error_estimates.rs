//! The per-eigenvalue error estimates of `follower::accuracy` against the truth.
//!
//! Truth: the 256-bit reference (`follower::reference::eigenvalue`, an independent
//! evaluation of the characteristic equation in arbitrary precision), seeded from
//! shooting. Every estimate must cover the true error of its eigenvalue, for every
//! method, at moderate and large sigma, at coarse and fine resolutions; where a method
//! refuses (too few trusted eigenvalues) nothing is listed and nothing is checked.

use follower::accuracy::{assess, automatic, Assessed};
use follower::budget::TimeLimit;
use follower::methods::shooting::Shooting;
use follower::methods::MethodKind;
use follower::problem::Problem;
use follower::reference::{eigenvalue, ReferenceOptions};
use follower::{Error, Method, C64};

/// The leading `count` eigenvalues at `sigma` to ~1e-70, with both members of each pair.
fn truth(sigma: f64, count: usize) -> Vec<C64> {
    let opts = ReferenceOptions::default();
    Shooting::default()
        .spectrum(sigma, count)
        .unwrap()
        .eigenvalues
        .iter()
        .map(|&z| {
            let r = eigenvalue(sigma, z, &opts).unwrap();
            C64::new(r.re.approx, r.im.approx)
        })
        .collect()
}

/// `(k, error, estimate)` for each listed eigenvalue reported resolved whose estimate
/// misses its error (an unresolved one's estimate is a lower bound by definition).
fn uncovered(a: &Assessed, truth: &[C64]) -> Vec<(usize, f64, Option<f64>)> {
    let mut out = Vec::new();
    for (k, (z, e)) in a.spectrum.eigenvalues.iter().zip(&a.errors).enumerate() {
        if !a.resolved[k] {
            continue;
        }
        let t = truth
            .iter()
            .min_by(|x, y| (*x - z).norm().total_cmp(&(*y - z).norm()))
            .unwrap();
        let error = (t - z).norm();
        if e.is_none_or(|e| e < error) {
            out.push((k, error, *e));
        }
    }
    out
}

fn check(sigmas: &[f64], cases: &[(MethodKind, &[usize])], count: usize) {
    let mut failures = Vec::new();
    for &sigma in sigmas {
        // A few more than listed, so that a poorly resolved value finds its true partner.
        let truth = truth(sigma, count + 2);
        for &(kind, ns) in cases {
            let resolutions: Vec<Option<usize>> = if ns.is_empty() {
                vec![None]
            } else {
                ns.iter().map(|&n| Some(n)).collect()
            };
            for n in resolutions {
                let method = kind.build(n).unwrap();
                let count = if kind == MethodKind::Fd2 || kind == MethodKind::Fd4 {
                    count.min(n.unwrap() / 4)
                } else {
                    count
                };
                match assess(method.as_ref(), sigma, count, None) {
                    Ok(a) => {
                        for miss in uncovered(&a, &truth) {
                            failures.push(format!(
                                "sigma {sigma} {kind} N = {n:?}: (k, error, estimate) = {miss:?}"
                            ));
                        }
                    }
                    Err(Error::TooManyEigenvalues { .. }) => {}
                    Err(e) => failures.push(format!("sigma {sigma} {kind} N = {n:?}: {e}")),
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} misses:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The paper's range, including both exceptional points (the second at 127.8 and the
/// first approached to 5e-5 at 20.0509), where the estimates' rounding floor matters.
#[test]
fn estimates_cover_the_true_error_over_the_papers_range() {
    check(
        &[0.0, 20.0, 20.0509, 37.7, 100.0, 127.8, 200.0],
        &[
            (MethodKind::Shoot, &[]),
            (MethodKind::Cheb, &[24, 48, 100, 200]),
            (MethodKind::Fd4, &[16, 32, 100, 400, 1400]),
            (MethodKind::Fd2, &[32, 100, 400, 1600]),
            (MethodKind::Textbook, &[12, 20, 32, 64, 128]),
        ],
        6,
    );
}

/// Large sigma (issue 11: 1e3, 3e3, 1e4), coarse and fine: fd2 at N = 32 once returned
/// two real eigenvalues at sigma = 1e4 where the truth is a complex pair, with nothing
/// to warn; its estimate must now cover that error and call it unresolved.
#[test]
fn estimates_cover_the_true_error_at_large_sigma() {
    check(
        &[1e3, 3e3, 1e4],
        &[
            (MethodKind::Shoot, &[]),
            (MethodKind::Cheb, &[48, 100, 200]),
            (MethodKind::Fd4, &[12, 32, 100, 400]),
            (MethodKind::Fd2, &[32, 100, 400, 1600]),
            (MethodKind::Textbook, &[32, 64, 128]),
        ],
        6,
    );
}

#[test]
fn a_coarse_fd2_at_sigma_ten_thousand_is_reported_unresolved() {
    let method = MethodKind::Fd2.build(Some(32)).unwrap();
    let a = assess(method.as_ref(), 1e4, 2, None).unwrap();
    assert!(a.resolved.iter().all(|r| !r), "{:?}", a.errors);
    // Even unresolved, the disagreement covers the error here (truth: the reference).
    let truth = truth(1e4, 4);
    for (z, e) in a.spectrum.eigenvalues.iter().zip(&a.errors) {
        let error = truth.iter().map(|t| (t - z).norm()).fold(f64::INFINITY, f64::min);
        assert!(e.unwrap() >= error, "{z}: error {error}, estimate {e:?}");
    }
}

/// Without --n the ladder is climbed until the default tolerance or the floor; the
/// chosen resolution's estimates cover the truth and meet the tolerance where the
/// floor allows (cheb: 1e-12 at sigma0; at sigma = 2500, where cheb's floor is
/// ~1e-11 relative, it stops at the floor).
#[test]
fn automatic_resolution_meets_its_tolerance_or_stops_at_the_floor() {
    use follower::accuracy::Stop;
    for (kind, sigma, stop) in [
        (MethodKind::Cheb, 37.7, Stop::Tolerance),
        (MethodKind::Fd4, 37.7, Stop::Tolerance),
        (MethodKind::Cheb, 2500.0, Stop::Floor),
    ] {
        let a = automatic(kind, Problem::PAPER, sigma, 4, None, TimeLimit::default()).unwrap();
        assert_eq!(a.stopped, Some(stop), "{kind} at {sigma}: tried {:?}", a.tried);
        assert_eq!(a.spectrum.n, a.tried.iter().copied().find(|&n| Some(n) == a.spectrum.n));
        assert!(
            uncovered(&a, &truth(sigma, 8)).is_empty(),
            "{kind} at {sigma}: {:?}",
            a.errors
        );
    }
    let strict = automatic(
        MethodKind::Cheb,
        Problem::PAPER,
        37.7,
        4,
        Some(1e-15),
        TimeLimit::default(),
    )
    .unwrap();
    assert_eq!(strict.tolerance_met, Some(false), "1e-15 is below cheb's floor");
}
