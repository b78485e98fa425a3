//! The nonlinear filament near onset: the settled amplitude follows the Hopf normal
//! form, amplitude ~ (sigma - sigma_c)^(1/2) (paper Sec. 4.2), with sigma_c the
//! discrete model's own onset.

use follower::simulate::scene::amplitude_scaling;
use follower::simulate::{Scheme, SimulationOptions};
use follower::viscoelastic::Fluid;

#[test]
fn settled_amplitude_grows_like_the_square_root_of_the_distance_to_onset() {
    let options = SimulationOptions::default()
        .with_ns(20)
        .with_dt(1e-4)
        .with_scheme(Scheme::Bdf2);
    let a = amplitude_scaling(Fluid::new(1.0, 0.0).unwrap(), options, &[0.01, 0.02, 0.04, 0.08], 4).unwrap();
    // Normal form: exponent 1/2 plus O(sigma - sigma_c) corrections over the range.
    assert!((a.exponent - 0.5).abs() < 0.02, "exponent {}", a.exponent);
    // The beat frequency rises with the force, from near the linear Hopf frequency.
    assert!(a.runs.windows(2).all(|w| w[1].2 > w[0].2));
    assert!(
        (a.runs[0].2
            / follower::viscoelastic::ViscousCritical::from_references()
                .unwrap()
                .omega0
            - 1.0)
            .abs()
            < 0.03,
        "omega near onset {}",
        a.runs[0].2
    );
}

#[test]
fn extrapolated_linear_phase_reproduces_the_linear_eigenvalue_to_1e_4() {
    // Viscous and viscoelastic: Richardson in 1/k_s (k_s = 1e5, 1e6) and in ds^2
    // (N_s = 20, 40) at dt = 2e-5 (BDF2), against the linear analysis.
    use follower::simulate::scene::linear_phase_extrapolated;
    use follower::viscoelastic::leading_viscous;
    let c = follower::viscoelastic::ViscousCritical::from_references().unwrap();
    let sigma = 1.3 * c.sigma0;
    let options = SimulationOptions::default()
        .with_ns(20)
        .with_dt(2e-5)
        .with_ks(1e5)
        .with_scheme(Scheme::Bdf2);
    for (beta, lam_w0) in [(1.0, 0.0), (0.5, 1.0)] {
        let fluid = Fluid::new(beta, lam_w0 / c.omega0).unwrap();
        let linear = fluid.to_viscoelastic(leading_viscous(sigma).unwrap()).physical;
        let simulated = linear_phase_extrapolated(sigma, fluid, options).unwrap();
        let rel = (simulated - linear).norm() / linear.norm();
        assert!(rel < 1e-4, "beta {beta}: {simulated} vs {linear} ({rel:e})");
    }
}

#[test]
fn settled_shape_tends_to_the_eigenfunction_of_l_near_onset() {
    // Paper Sec. 4.2: near the bifurcation the shape is the eigenfunction of L.
    // The misfit (after the best complex scaling) falls as sigma -> sigma0.
    use follower::simulate::scene::shape_misfit;
    let c = follower::viscoelastic::ViscousCritical::from_references().unwrap();
    let options = SimulationOptions::default()
        .with_ns(20)
        .with_dt(1e-4)
        .with_scheme(Scheme::Bdf2);
    let misfit = |r: f64| shape_misfit(r * c.sigma0, Fluid::new(1.0, 0.0).unwrap(), options, 3).unwrap();
    let (near, mid, far) = (misfit(1.02), misfit(1.1), misfit(1.3));
    assert!(near < mid && mid < far, "{near} {mid} {far}");
    // With the nodes at their continuum positions (j - 1/2) ds the discrete linear
    // eigenvector matches phi to 5e-3 at N_s = 20 (falling like ds^2); at 1.02 sigma0
    // the nonlinearity adds to it (measured 1.2e-2; 3e-2 with the nodes at j ds).
    assert!(
        near < 0.02,
        "near onset the shape is the eigenfunction to the grid's accuracy: {near}"
    );
}

#[test]
fn below_the_first_exceptional_point_the_linear_phase_is_a_real_decay() {
    // No mode oscillates there: the fitted eigenvalue is real. At sigma = 0 it is the
    // cantilever's -k_1^4 (closed form, 1 + cos k cosh k = 0; measured 4.4e-5 relative at
    // the SI's defaults, the O(ds^2) error); at sigma = 10 the linear analysis (measured
    // 4.2e-4: the penalty's O(sigma/k_s) = 1e-3 shortening and ds^2).
    use follower::methods::shooting::cantilever_wavenumbers;
    use follower::simulate::scene::run;
    let options = SimulationOptions::default();
    let k1 = cantilever_wavenumbers(1)[0];
    let at_rest = run(0.0, Fluid::new(1.0, 0.0).unwrap(), options, true, 2)
        .unwrap()
        .summary;
    let eta = at_rest.linear_eta.unwrap();
    assert_eq!(eta.im, 0.0);
    assert!((eta.re / -k1.powi(4) - 1.0).abs() < 2e-4, "{eta} vs {}", -k1.powi(4));
    let pushed = run(10.0, Fluid::new(1.0, 0.0).unwrap(), options, true, 2)
        .unwrap()
        .summary;
    assert!(pushed.relative_difference.unwrap() < 2e-3, "{pushed:?}");
    assert!(pushed.fit_residual.unwrap() < 1e-6, "{pushed:?}");
}
