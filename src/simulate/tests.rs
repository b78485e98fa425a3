// 2x2 block algebra reads best with explicit indices.
#![allow(clippy::needless_range_loop)]

use super::mechanics::{Model, StepData};
use super::*;
use crate::problem::{Base, Load, Problem};
use crate::viscoelastic::leading_viscous;
use num_complex::Complex64 as C64;

/// The critical values, from the crate's one source (the 256-bit references).
fn critical() -> crate::viscoelastic::ViscousCritical {
    crate::viscoelastic::ViscousCritical::from_references().unwrap()
}

#[test]
fn jacobian_matches_finite_differences() {
    let ns = 10;
    let ds = 1.0 / ns as f64;
    let cases = [TipControl::HalfSegment, TipControl::FullSegment]
        .into_iter()
        .flat_map(|tip| [Load::Tip, Load::Distributed].map(|load| (tip, load)));
    for (tip, load) in cases {
        let model = Model {
            ns,
            ds,
            ks: 300.0,
            r: DRAG_RATIO_PRINTED,
            sigma: 50.0,
            tip,
            load,
        };
        let mut st = crate::stats::SplitMix64::new(7);
        // a bent, stretched random state
        let x: Vec<[f64; 2]> = (0..=ns)
            .map(|j| {
                if j < 2 {
                    [j as f64 * ds, 0.0]
                } else {
                    let s = j as f64 * ds;
                    [s + 0.02 * st.range(-1.0, 1.0), 0.3 * s * s + 0.02 * st.range(-1.0, 1.0)]
                }
            })
            .collect();
        let hist: Vec<[f64; 2]> = x
            .iter()
            .map(|p| {
                [
                    -2.0 * p[0] + 0.01 * st.range(-1.0, 1.0),
                    -2.0 * p[1] + 0.01 * st.range(-1.0, 1.0),
                ]
            })
            .collect();
        let q: Vec<[f64; 2]> = (0..=ns).map(|_| [st.range(-1.0, 1.0), st.range(-1.0, 1.0)]).collect();
        let sd = StepData {
            alpha0: 1.5,
            dt: 1e-3,
            hist: &hist,
            gamma: 0.7,
            q: &q,
        };
        let jac = model.jacobian(&x, &sd).dense();
        let m = 2 * (ns - 1);
        let mut worst = 0.0f64;
        let jmax = jac.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
        for col in 0..m {
            let (node, d) = (2 + col / 2, col % 2);
            let h = 1e-6;
            let mut xp = x.clone();
            xp[node][d] += h;
            let mut xm = x.clone();
            xm[node][d] -= h;
            let (gp, _) = model.residual(&xp, &sd);
            let (gm, _) = model.residual(&xm, &sd);
            for row in 0..m {
                let fd = (gp[row] - gm[row]) / (2.0 * h);
                worst = worst.max((fd - jac[row][col]).abs() / jmax);
            }
        }
        assert!(
            worst < 1e-8,
            "{tip:?}, {load:?}: Jacobian vs central differences, worst {worst:e} (relative to max entry {jmax:e})"
        );
    }
}

fn linear_eta(sigma: f64, fluid: Fluid, opt: SimulationOptions, t_from: f64, t_to: f64) -> GrowthFit {
    let mut sim = Simulation::new(sigma, fluid, opt, InitialShape::Parabola { amplitude: 1e-9 }).unwrap();
    let every = ((2e-4 / opt.dt).round() as usize).max(1);
    let tr = sim.run(t_to, every).unwrap();
    fit_growth(&tr.times, &tr.tip_y(), t_from, t_to).unwrap()
}

/// The leading eigenvalue of the penalised model's linearisation: uniformly compressed by
/// `e = -sigma/(k_s + sigma)`, the bending stiffness per material length is `B = (1+e)^2`
/// while the tip force and the tension stay `sigma`, so `eta = B eta_v(sigma/B)`.
fn penalised_viscous(sigma: f64, ks: f64) -> C64 {
    let e = -sigma / (ks + sigma);
    let b = (1.0 + e) * (1.0 + e);
    b * leading_viscous(sigma / b).unwrap()
}

/// The table of the report: `cargo test --release --lib simulate::tests::eigenvalue_table -- --ignored --nocapture`.
#[test]
#[ignore]
fn eigenvalue_table() {
    let sigma = 1.3 * critical().sigma0;
    let ev = leading_viscous(sigma).unwrap();
    println!("eta_v {ev}");
    for (beta, lw) in [(1.0, 0.0), (0.5, 1.0)] {
        let fluid = Fluid::new(beta, lw / critical().omega0).unwrap();
        let ve = fluid.to_viscoelastic(ev).physical;
        let vp = fluid.to_viscoelastic(penalised_viscous(sigma, 1e4)).physical;
        println!("beta {beta}: eta {ve}, penalised {vp}");
        for (ns, dt) in [(20, 2e-5), (40, 2e-5), (80, 2e-5), (80, 1e-5), (100, 1e-5)] {
            for scheme in [Scheme::BackwardEuler, Scheme::Bdf2] {
                let opt = SimulationOptions {
                    ns,
                    dt,
                    scheme,
                    ..Default::default()
                };
                let t0 = std::time::Instant::now();
                let f = linear_eta(sigma, fluid, opt, 0.02, 0.1);
                println!(
                    "{scheme:?} ns {ns} dt {dt:e}: {:.4} rel {:.3e} penalised rel {:.3e} res {:.1e} ({:.2}s)",
                    f.eta,
                    (f.eta - ve).norm() / ve.norm(),
                    (f.eta - vp).norm() / vp.norm(),
                    f.relative_residual,
                    t0.elapsed().as_secs_f64()
                );
            }
        }
    }
}

fn rel(a: C64, b: C64) -> f64 {
    (a - b).norm() / b.norm()
}

/// Viscous, sigma = 1.3 sigma0: BDF2 at dt = 2e-5 (time error ~ (|eta| dt)^2 ~ 3e-5, below
/// the spatial error at these ns). Against the penalised model's eigenvalue the error
/// falls like ds^2; against the inextensible `leading_viscous` it stalls at the
/// O(sigma/k_s) shift of the penalty (~1.3e-2 at k_s = 1e4).
#[test]
fn linear_phase_matches_viscous_eigenvalue() {
    let sigma = 1.3 * critical().sigma0;
    let fluid = Fluid::new(1.0, 0.0).unwrap();
    let exact = leading_viscous(sigma).unwrap();
    let pen = penalised_viscous(sigma, 1e4);
    let mut errs = Vec::new();
    for ns in [20, 40, 80] {
        let opt = SimulationOptions {
            ns,
            dt: 2e-5,
            scheme: Scheme::Bdf2,
            ..Default::default()
        };
        let f = linear_eta(sigma, fluid, opt, 0.02, 0.1);
        assert!(
            f.relative_residual < 1e-8,
            "ns {ns}: fit residual {:e}",
            f.relative_residual
        );
        println!(
            "ns {ns}: eta {:.4}, vs eta_v {:.3e}, vs penalised {:.3e}",
            f.eta,
            rel(f.eta, exact),
            rel(f.eta, pen)
        );
        errs.push((rel(f.eta, pen), rel(f.eta, exact)));
    }
    assert!(errs[0].0 > errs[1].0 && errs[1].0 > errs[2].0, "{errs:?}");
    assert!(errs[0].0 / errs[2].0 > 8.0, "second order in ds expected: {errs:?}");
    assert!(errs[2].0 < 1.5e-3, "{errs:?}");
    assert!(errs[2].1 < 2e-2, "{errs:?}");
}

/// beta = 0.5, lambda omega0 = 1 at sigma = 1.3 sigma0 against the map of the viscous
/// eigenvalue (`Fluid::to_viscoelastic`).
#[test]
fn linear_phase_matches_viscoelastic_eigenvalue() {
    let sigma = 1.3 * critical().sigma0;
    let fluid = Fluid::new(0.5, 1.0 / critical().omega0).unwrap();
    let exact = fluid.to_viscoelastic(leading_viscous(sigma).unwrap()).physical;
    let pen = fluid.to_viscoelastic(penalised_viscous(sigma, 1e4)).physical;
    let mut errs = Vec::new();
    for ns in [40, 80] {
        let opt = SimulationOptions {
            ns,
            dt: 2e-5,
            scheme: Scheme::Bdf2,
            ..Default::default()
        };
        let f = linear_eta(sigma, fluid, opt, 0.02, 0.1);
        println!(
            "ve ns {ns}: eta {:.4} (exact {exact:.4}), vs exact {:.3e}, vs penalised {:.3e}",
            f.eta,
            rel(f.eta, exact),
            rel(f.eta, pen)
        );
        errs.push((rel(f.eta, pen), rel(f.eta, exact)));
    }
    assert!(errs[1].0 < errs[0].0 && errs[1].0 < 2e-3, "{errs:?}");
    assert!(errs[1].1 < 2.5e-2, "{errs:?}");
}

/// Below onset a perturbation decays, above it grows (coarse: ns = 20, dt = 1e-4, BDF2;
/// only the sign and the rough rate matter here).
#[test]
fn decays_below_onset_grows_above() {
    let fluid = Fluid::new(1.0, 0.0).unwrap();
    let opt = SimulationOptions {
        ns: 20,
        dt: 1e-4,
        scheme: Scheme::Bdf2,
        ..Default::default()
    };
    for (ratio, grows) in [(0.9, false), (1.3, true)] {
        let sigma = ratio * critical().sigma0;
        let f = linear_eta(sigma, fluid, opt, 0.02, 0.15);
        let pen = penalised_viscous(sigma, 1e4);
        println!("sigma/sigma0 = {ratio}: eta {:.3} (penalised eta_v {pen:.3})", f.eta);
        assert_eq!(f.eta.re > 0.0, grows, "{ratio}: {}", f.eta);
        assert!(rel(f.eta, pen) < 3e-2, "{ratio}: {} vs {pen}", f.eta);
    }
}

/// Observed order in dt of the linear-phase eigenvalue at fixed ns = 20, from successive
/// differences at dt = 4e-4, 2e-4, 1e-4 (the spatial error cancels).
#[test]
fn time_orders_be_one_bdf2_two() {
    let sigma = 1.3 * critical().sigma0;
    let fluid = Fluid::new(0.5, 1.0 / critical().omega0).unwrap();
    for (scheme, expect) in [(Scheme::BackwardEuler, 1.0), (Scheme::Bdf2, 2.0)] {
        let etas: Vec<C64> = [4e-4, 2e-4, 1e-4]
            .iter()
            .map(|&dt| {
                linear_eta(
                    sigma,
                    fluid,
                    SimulationOptions {
                        ns: 20,
                        dt,
                        scheme,
                        ..Default::default()
                    },
                    0.02,
                    0.1,
                )
                .eta
            })
            .collect();
        let p = ((etas[0] - etas[1]).norm() / (etas[1] - etas[2]).norm()).log2();
        println!("{scheme:?}: etas {etas:.4?}, observed order {p:.3}");
        assert!((p - expect).abs() < 0.2, "{scheme:?}: order {p}");
    }
}

#[test]
fn fits_recover_synthetic_signals() {
    let times: Vec<f64> = (0..2000).map(|k| k as f64 * 1e-4).collect();
    let y: Vec<f64> = times
        .iter()
        .map(|t| 3e-7 * (-5.0 * t).exp() * (100.0 * t + 0.4).cos())
        .collect();
    let f = fit_growth(&times, &y, 0.01, 0.19).unwrap();
    assert!(rel(f.eta, C64::new(-5.0, 100.0)) < 1e-9, "{f:?}");
    let y: Vec<f64> = times.iter().map(|t| 0.01 + 0.3 * (150.0 * t).sin()).collect();
    let b = settled_beat(&times, &y, 3).unwrap();
    assert!(
        (b.omega / 150.0 - 1.0).abs() < 1e-4 && (b.amplitude / 0.3 - 1.0).abs() < 1e-3,
        "{b:?}"
    );
}

/// A settled beat above onset (coarse ns = 20, dt = 1e-4, from a finite perturbation):
/// periodic to < 1e-3 over the last periods, with a finite amplitude.
#[test]
fn settled_beat_above_onset() {
    let sigma = 1.3 * critical().sigma0;
    let opt = SimulationOptions {
        ns: 20,
        dt: 1e-4,
        scheme: Scheme::Bdf2,
        ..Default::default()
    };
    let mut sim = Simulation::new(
        sigma,
        Fluid::new(1.0, 0.0).unwrap(),
        opt,
        InitialShape::Parabola { amplitude: 0.05 },
    )
    .unwrap();
    let tr = sim.run(0.8, 1).unwrap();
    let b = settled_beat(&tr.times, &tr.tip_y(), 5).unwrap();
    let lin = penalised_viscous(sigma, 1e4).im;
    println!(
        "beat: {b:?}, linear omega {lin:.2}, Newton iterations/step {:.2}",
        tr.newton_iterations as f64 / tr.steps as f64
    );
    assert!(b.period_spread < 1e-3, "{b:?}");
    assert!(b.amplitude > 0.05 && b.amplitude < 1.0, "{b:?}");
    assert!(b.omega > 0.5 * lin && b.omega < 1.5 * lin, "{b:?}");
}

/// A run at the SI's resolution records the state at the start, every `sample_every`
/// steps, and at the end, shapes included when asked (speed: benches/simulate.rs).
#[test]
fn run_records_samples_and_shapes() {
    let mut sim = Simulation::new(
        1.3 * critical().sigma0,
        Fluid::new(0.5, 1.0 / critical().omega0).unwrap(),
        SimulationOptions {
            store_shapes: true,
            ..Default::default()
        },
        InitialShape::Parabola { amplitude: 1e-3 },
    )
    .unwrap();
    let tr = sim.run(300.0 * 1e-5, 100).unwrap();
    assert_eq!(tr.steps, 300);
    assert_eq!(tr.shapes.as_ref().map(|s| s.len()), Some(tr.times.len()));
    assert_eq!(tr.times.len(), 4);
    assert!(tr.factorisations >= 1 && tr.factorisations <= tr.newton_iterations);
}

/// A harmonic-rich periodic signal: the FFT peak and the zero crossings give the same
/// frequency (exactly 150) within the FFT's stated resolution.
#[test]
fn fft_and_zero_crossings_agree_on_a_synthetic_beat() {
    let omega = 150.0;
    let tau = 2.0 * std::f64::consts::PI / omega / 64.0;
    let times: Vec<f64> = (0..64 * 12).map(|k| k as f64 * tau).collect();
    let y: Vec<f64> = times
        .iter()
        .map(|t| 0.02 + 0.3 * (omega * t).sin() + 0.08 * (2.0 * omega * t + 0.3).sin())
        .collect();
    let b = settled_beat(&times, &y, 10).unwrap();
    let f = fft_frequency(&times, &y, times[0], times[times.len() - 1]).unwrap();
    assert!((b.omega - omega).abs() < 1e-3 * omega, "{b:?}");
    assert!((f.omega - omega).abs() <= f.resolution, "{f:?}");
    assert!((f.omega - b.omega).abs() <= f.resolution, "{f:?} {b:?}");
}

/// Nodes on a circle of radius rho, spaced by the arc `ds = rho dtheta`: the turning
/// angle over ds is 1/rho exactly, and the SI's form is `sin(dtheta) (2 rho
/// sin(dtheta/2))^2/ds^3` (closed forms).
#[test]
fn curvatures_of_a_circle() {
    let (rho, dtheta) = (0.7, 0.05);
    let ds = rho * dtheta;
    let nodes: Vec<[f64; 2]> = (0..12)
        .map(|k| [rho * (k as f64 * dtheta).sin(), rho * (1.0 - (k as f64 * dtheta).cos())])
        .collect();
    let chord = 2.0 * rho * (0.5 * dtheta).sin();
    for k in curvature(&nodes, ds) {
        assert!((k - 1.0 / rho).abs() < 1e-12, "{k}");
    }
    for k in analysis::curvature_si(&nodes, ds) {
        let exact = dtheta.sin() * chord * chord / ds.powi(3);
        assert!((k - exact).abs() < 1e-12, "{k} {exact}");
    }
}

/// Cubic motion in time is interpolated exactly; a sampled paraboloid's peak is found
/// exactly between the samples (both closed forms).
#[test]
fn shape_interpolation_and_grid_peak_are_exact_on_polynomials() {
    let times: Vec<f64> = (0..8).map(|k| 0.1 * k as f64).collect();
    let shape_at = |t: f64| -> Vec<[f64; 2]> { (0..3).map(|j| [j as f64 + t * t * t, 2.0 * t - t * t]).collect() };
    let shapes: Vec<Vec<[f64; 2]>> = times.iter().map(|&t| shape_at(t)).collect();
    let got = interpolate_shape(&times, &shapes, 0.337).unwrap();
    for (g, e) in got.iter().zip(shape_at(0.337)) {
        assert!(
            (g[0] - e[0]).abs() < 1e-13 && (g[1] - e[1]).abs() < 1e-13,
            "{g:?} {e:?}"
        );
    }
    assert!(interpolate_shape(&times, &shapes, 0.05).is_err());
    let grid: Vec<Vec<f64>> = (0..7)
        .map(|k| {
            (0..9)
                .map(|j| 2.0 - (k as f64 - 3.3).powi(2) * 0.1 - (j as f64 - 4.6).powi(2) * 0.05)
                .collect()
        })
        .collect();
    // peak 2 at (3.3, 4.6): each parabola through three samples is exact
    assert!((peak_of_grid(&grid) - 2.0).abs() < 1e-12, "{}", peak_of_grid(&grid));
}

/// The scene's two frequency estimates of a simulated beat agree within the FFT's
/// resolution (issue: "the two must agree").
#[test]
fn simulated_beat_fft_agrees_with_zero_crossings() {
    let opt = SimulationOptions {
        ns: 16,
        dt: 1e-4,
        scheme: Scheme::Bdf2,
        ..Default::default()
    };
    let s = scene::run(1.3 * critical().sigma0, Fluid::new(1.0, 0.0).unwrap(), opt, false, 6)
        .unwrap()
        .summary;
    assert!(s.settled, "{s:?}");
    let (w, f, r) = (
        s.frequency.unwrap(),
        s.frequency_fft.unwrap(),
        s.frequency_fft_resolution.unwrap(),
    );
    assert!((w - f).abs() <= r, "zero crossings {w}, FFT {f} +- {r}");
    assert!(s.max_curvature.unwrap() > 1.0 && s.max_strain.unwrap() < 0.01, "{s:?}");
}

/// A penalty too soft for the force (k_s = 20 at sigma = 1.3 sigma0: equilibrium strain
/// sigma/(k_s + sigma) = 0.71) leaves the small-stretch regime: an error, not a number.
#[test]
fn leaving_the_small_stretch_regime_is_a_blow_up_error() {
    let opt = SimulationOptions {
        ns: 16,
        ks: 20.0,
        ..Default::default()
    };
    let mut sim = Simulation::new(
        1.3 * critical().sigma0,
        Fluid::new(1.0, 0.0).unwrap(),
        opt,
        InitialShape::Parabola { amplitude: 0.01 },
    )
    .unwrap();
    match sim.run(1e-3, 10) {
        Err(Error::BlowUp(m)) => assert!(m.contains("small-stretch"), "{m}"),
        other => panic!("expected a blow-up error, got {:?}", other.map(|t| t.steps)),
    }
}

#[test]
fn bad_inputs_are_errors() {
    let f = Fluid::new(1.0, 0.0).unwrap();
    let ok = SimulationOptions::default();
    let shape = || InitialShape::Parabola { amplitude: 1e-6 };
    let bad_opts = [
        SimulationOptions { ns: 4, ..ok },
        SimulationOptions { dt: 0.0, ..ok },
        SimulationOptions { dt: f64::NAN, ..ok },
        SimulationOptions {
            dt: f64::INFINITY,
            ..ok
        },
        SimulationOptions { ks: -1.0, ..ok },
        SimulationOptions { r: 0.0, ..ok },
        SimulationOptions {
            newton_max_iter: 0,
            ..ok
        },
    ];
    for o in bad_opts {
        assert!(Simulation::new(40.0, f, o, shape()).is_err(), "{o:?}");
    }
    for s in [-1.0, f64::NAN, f64::INFINITY] {
        assert!(Simulation::new(s, f, ok, shape()).is_err());
    }
    for (beta, lambda) in [(0.0, 0.1), (1.5, 0.1), (f64::NAN, 0.1), (0.5, -1.0), (0.5, f64::NAN)] {
        assert!(Fluid::new(beta, lambda).is_err());
        assert!(Simulation::new(40.0, Fluid { beta, lambda }, ok, shape()).is_err());
    }
    assert!(Simulation::new(40.0, f, ok, InitialShape::Parabola { amplitude: f64::NAN }).is_err());
    assert!(Simulation::new(40.0, f, ok, InitialShape::Nodes(vec![[0.0, 0.0]; 5])).is_err());
    let coarse = SimulationOptions { ns: 10, ..ok };
    let mut sim = Simulation::new(40.0, f, coarse, shape()).unwrap();
    assert!(sim.run(f64::NAN, 1).is_err());
    assert!(sim.run(1e-3, 0).is_err());
    assert!(sim.run(-1.0, 1).is_err());
    // Newton starved of iterations: NoConvergence, not a panic
    let starved = SimulationOptions {
        ns: 10,
        dt: 1e-3,
        newton_max_iter: 1,
        newton_tol: 1e-14,
        ..ok
    };
    let mut sim = Simulation::new(40.0, f, starved, InitialShape::Parabola { amplitude: 0.3 }).unwrap();
    assert!(matches!(sim.step(), Err(Error::NoConvergence { .. })));
    // measurements
    let t: Vec<f64> = (0..100).map(|k| k as f64).collect();
    assert!(fit_growth(&t, &vec![0.0; 100], 0.0, 99.0).is_err());
    assert!(fit_growth(&t, &vec![1.0; 99], 0.0, 99.0).is_err());
    assert!(fit_growth(&t, &t, 5.0, 1.0).is_err());
    assert!(settled_beat(&t, &vec![1.0; 100], 3).is_err());
    assert!(settled_beat(&t, &t, 0).is_err());
}

#[test]
fn printed_drag_ratio_is_the_si_formula_rounded_to_its_four_digits() {
    // SI Sec. A: R = (1/2)(ln(2L/a) + 1/2)/(ln(2L/a) - 1/2), L = 10, a = 0.15, printed 0.6138.
    assert_eq!((drag_ratio_si() * 1e4).round() / 1e4, DRAG_RATIO_PRINTED);
}

/// The straight state built for the distributed load (`straight_under_distributed_load`,
/// the axial balance solved by hand) is an equilibrium of the force code: a step from it
/// moves no node (a wrong strain profile would start an axial transient of O(sigma/k_s)).
#[test]
fn the_straight_state_under_the_distributed_load_is_an_equilibrium() {
    for tip in [TipControl::HalfSegment, TipControl::FullSegment] {
        let opt = SimulationOptions {
            ns: 16,
            dt: 1e-4,
            tip,
            problem: Problem::new(Base::Clamped, Load::Distributed),
            ..Default::default()
        };
        let fluid = Fluid::new(1.0, 0.0).unwrap();
        let mut sim = Simulation::new(80.0, fluid, opt, InitialShape::Parabola { amplitude: 0.0 }).unwrap();
        let before = sim.nodes().to_vec();
        // the base tension balances the whole load: k_s e of the first free segment
        let first = (before[2][0] - before[1][0]) * 16.0 - 1.0;
        assert!(
            (opt.ks * first + 80.0).abs() < 80.0 * 2.0 / 16.0,
            "{tip:?}: base tension {}",
            opt.ks * first
        );
        sim.step().unwrap();
        let moved = sim
            .nodes()
            .iter()
            .zip(&before)
            .fold(0.0f64, |m, (a, b)| m.max((a[0] - b[0]).abs() + (a[1] - b[1]).abs()));
        assert!(
            moved < 1e-13,
            "{tip:?}: a step from the straight state moved a node by {moved:e}"
        );
    }
}

/// `--base pinned` is refused by name (exit 2), not simulated with a clamp.
#[test]
fn a_pinned_base_is_refused_naming_base() {
    let opt = SimulationOptions {
        problem: Problem::new(Base::Pinned, Load::Tip),
        ..Default::default()
    };
    let e = Simulation::new(
        40.0,
        Fluid::new(1.0, 0.0).unwrap(),
        opt,
        InitialShape::Parabola { amplitude: 1e-3 },
    )
    .err()
    .expect("refused");
    assert!(e.to_string().starts_with("invalid --base 'pinned'"), "{e}");
    assert_eq!(e.exit_code(), 2);
}
