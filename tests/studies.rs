//! The convergence harness on the real methods: observed orders against the
//! theoretical ones (2 for fd2, 4 for fd4), geometric convergence to a floor for
//! Chebyshev, errors measured against the 256-bit references.

use follower::accuracy::assess;
use follower::methods::shooting::Shooting;
use follower::methods::MethodKind;
use follower::study::convergence::{ConvergenceStudy, Kind};
use follower::study::quantity::{method_at, Cache, Part, Quantity};
use follower::study::{converge, default_ladder, verify};

fn study(kind: MethodKind, q: Quantity) -> ConvergenceStudy {
    let reference = q.reference().unwrap();
    converge(
        kind,
        q,
        &default_ladder(kind),
        Some(reference),
        &mut Cache::default(),
        follower::budget::TimeLimit::default(),
        || {},
    )
    .unwrap()
}

fn assert_order(kind: MethodKind, q: Quantity, order: f64) {
    let s = study(kind, q);
    assert_eq!(s.kind, Kind::Algebraic);
    let p = s.fitted_order.expect("a fitted order");
    // "to within a few percent" of the theoretical order.
    assert!(
        (p - order).abs() <= 0.03 * order,
        "{kind} on {q}: order {p}, expected {order}"
    );
}

#[test]
fn fd2_converges_at_second_order_on_sigma0_omega0_and_a_fixed_sigma_eigenvalue() {
    assert_order(MethodKind::Fd2, Quantity::Sigma0, 2.0);
    assert_order(MethodKind::Fd2, Quantity::Omega0, 2.0);
    assert_order(
        MethodKind::Fd2,
        Quantity::Eigenvalue {
            k: 1,
            sigma: 40.0,
            part: Part::Im,
        },
        2.0,
    );
}

#[test]
fn fd4_converges_at_fourth_order_on_sigma0_omega0_and_a_fixed_sigma_eigenvalue() {
    assert_order(MethodKind::Fd4, Quantity::Sigma0, 4.0);
    assert_order(MethodKind::Fd4, Quantity::Omega0, 4.0);
    assert_order(
        MethodKind::Fd4,
        Quantity::Eigenvalue {
            k: 1,
            sigma: 40.0,
            part: Part::Im,
        },
        4.0,
    );
}

#[test]
fn finite_differences_reach_a_roundoff_floor_the_harness_finds() {
    for kind in [MethodKind::Fd2, MethodKind::Fd4] {
        let s = study(kind, Quantity::Sigma0);
        assert!(
            s.floor.is_some() && s.floor_from.is_some(),
            "{kind}: the default ladder runs past the floor"
        );
    }
}

#[test]
fn chebyshev_converges_geometrically_to_a_floor_below_1e_14_relative() {
    for q in [Quantity::Sigma0, Quantity::Omega0] {
        let s = study(MethodKind::Cheb, q);
        assert_eq!(s.kind, Kind::Geometric);
        assert!(s.rate.is_some_and(|r| r > 1.5), "{q}: rate {:?}", s.rate);
        let floor = s.floor.expect("cheb reaches its floor on the default ladder");
        // Measured (2026-12-15, default ladder): relative floors 1.9e-16 (sigma0) and
        // 1.1e-15 (omega0); ten times the larger. Since issue 13's small eigensolver
        // (chebyshev::hqr) the rungs on the floor round to the reference's own double
        // and the floor can be exactly 0.
        assert!(floor <= 1e-14 * s.reference.unwrap().abs(), "{q}: floor {floor:e}");
        assert!(floor >= 0.0, "{q}: floor {floor:e}");
        assert!(
            s.floor_from.is_some_and(|n| n <= 24),
            "{q}: floor from {:?}",
            s.floor_from
        );
    }
}

/// The work-precision study's second quantity, the real part of the leading eigenvalue
/// at sigma = 1000: its 256-bit reference agrees with shooting (double precision on the
/// same characteristic equation, Newton from its own scan) to shooting's own error
/// estimate, and each method's best error over its work-precision plan is within that
/// method's own error estimate at that N (`accuracy::assess`, which knows no reference).
#[test]
fn eigenvalue_at_sigma_1000_reference_and_every_methods_best_error_are_within_their_estimates() {
    let q = verify::work_quantities()[1];
    let Quantity::Eigenvalue {
        k: 1,
        sigma,
        part: Part::Re,
    } = q
    else {
        panic!("the second work-precision quantity is {q}")
    };
    assert_eq!(sigma, 1000.0);
    let reference = q.reference().unwrap();
    let shoot = assess(&Shooting::default(), sigma, 1, None).unwrap();
    let estimate = shoot.errors[0].expect("shooting estimates its error");
    let error = (shoot.spectrum.eigenvalues[0].re - reference).abs();
    assert!(error <= estimate, "shoot: error {error:e}, estimate {estimate:e}");
    for (kind, plan) in verify::work_plan(q) {
        let (n, error) = plan
            .iter()
            .map(|&n| {
                let value = q.compute(method_at(kind, n).unwrap().as_ref()).unwrap();
                (n, (value - reference).abs())
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        let a = assess(method_at(kind, n).unwrap().as_ref(), sigma, 1, None).unwrap();
        let estimate = a.errors[0].unwrap_or_else(|| panic!("{kind} N = {n}: no estimate"));
        assert!(
            error <= estimate,
            "{kind}: best error {error:e} at N = {n}, its estimate {estimate:e}"
        );
    }
}
