//! The convergence harness on the real methods: observed orders against the
//! theoretical ones (2 for fd2, 4 for fd4), geometric convergence to a floor for
//! Chebyshev, errors measured against the 256-bit references.

use follower::methods::MethodKind;
use follower::study::convergence::{ConvergenceStudy, Kind};
use follower::study::quantity::{Cache, Part, Quantity};
use follower::study::{converge, default_ladder};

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
        // 1.1e-15 (omega0); ten times the larger.
        assert!(floor <= 1e-14 * s.reference.unwrap().abs(), "{q}: floor {floor:e}");
        assert!(floor > 0.0, "{q}: a floor of exactly zero is a lucky rung, not a level");
        assert!(
            s.floor_from.is_some_and(|n| n <= 24),
            "{q}: floor from {:?}",
            s.floor_from
        );
    }
}
