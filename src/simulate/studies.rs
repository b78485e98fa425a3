//! Verification studies of the nonlinear simulation (SI Sec. A), as library functions
//! returning their numbers as typed results; `tests/simulation_convergence.rs` asserts
//! on them and `follower verify-sim` ([`run_all`], then `report::simulation_studies`
//! above this layer) reports them in `verification/simulation/STUDIES.md` with SVG charts.
//!
//! On the *settled beat*, the limit cycle at `sigma = 1.3 sigma0` in a viscous fluid:
//! - [`dt_study`]: the observed order in dt of the beat's angular frequency and tip
//!   amplitude, for backward Euler and BDF2;
//! - [`ds_study`]: the observed order in ds of the same quantities (BDF2 at a small dt),
//!   with the `O(ds)` term under the `ds^2` one;
//! - [`ks_study`]: the stretching of the penalised filament, `max |l/ds - 1| ~ 1/k_s`.
//!
//! And beside them: the forward-Euler stability limit against its prediction
//! ([`explicit_study`]), the linear phase extrapolated to `k_s -> infinity`, `ds -> 0`
//! against the linear analysis ([`linear_phase_study`]), and the exponent of the
//! amplitude near onset ([`amplitude_study`]).
//!
//! The frequency and amplitude are measured by [`super::convergence`] on the tip's
//! transverse position sampled at every step, with crossings and extrema located on
//! interpolating polynomials (errors `O((omega dt)^4)`, ~1e-8 relative at the coarsest
//! step used, far below every difference fitted here). The plain sampled peak-to-peak
//! is off by up to `A (omega dt)^2 / 8`, jittering with the position of the samples: it
//! is analysed beside the refined one, for comparison only.
//!
//! Independent runs of a study are spread over the cores (rayon); the results do not
//! depend on the thread count (each run is sequential and collected in order).

use super::convergence::{run_beat, settle_to_tip_maximum, unstretched_parabola, BeatRun};
use super::explicit::{stability_limit, StabilityLimit};
use super::scene::{amplitude_scaling, extrapolate_ns_ks, linear_phase, linear_phase_extrapolated, AmplitudeScaling};
use super::{InitialShape, Scheme, Simulation, SimulationOptions};
use crate::problem::{no_convergence, Error, Result};
use crate::study::convergence::{analyse, ConvergenceStudy, KindHint};
use crate::viscoelastic::{leading_viscous, Fluid, ViscousCritical};
use faer::linalg::solvers::SolveLstsq;
use faer::Mat;
use num_complex::Complex64 as C64;
use rayon::prelude::*;
use std::time::Instant;

/// The force of every beat study: `1.3 sigma0` (sigma0 from [`ViscousCritical::from_references`]).
pub fn sigma() -> Result<f64> {
    Ok(1.3 * ViscousCritical::from_references()?.sigma0)
}

fn viscous() -> Fluid {
    Fluid { beta: 1.0, lambda: 0.0 }
}

/// The options of the beat studies: the defaults (`R = 0.6138`, full-segment tip,
/// Newton tolerance 1e-10) with `newton_max_iter = 100`: generous, because the
/// simplified Newton's chord iterations can contract slowly in the first steps from a
/// new state. The residual tolerance, not the count, sets the accuracy.
pub fn options(ns: usize, dt: f64, scheme: Scheme, ks: f64) -> SimulationOptions {
    SimulationOptions {
        ns,
        dt,
        ks,
        scheme,
        newton_max_iter: 100,
        ..Default::default()
    }
}

/// Settling time before the tip maximum the runs start from.
pub const T_SETTLE: f64 = 0.1;

/// A state on the settled beat: from a 0.05 parabola bent without stretching (the
/// beat's own amplitude is ~0.5), `t_settle` of the given options, then on to the next
/// maximum of the tip's `y`. The limit cycle attracts at ~2 Re(eta) ~ 180 (the envelope
/// settles to 1e-5 within 0.05), so after 0.1 the state is on the cycle to ~1e-8.
pub fn settled_state(opts: SimulationOptions, t_settle: f64) -> Result<Vec<[f64; 2]>> {
    let sigma = sigma()?;
    let shape = unstretched_parabola(opts.ns, 0.05, sigma, opts.ks);
    let mut sim = Simulation::new(sigma, viscous(), opts, InitialShape::Nodes(shape))?;
    settle_to_tip_maximum(&mut sim, t_settle)
}

/// One measured run from a start to t = [`RUN`] (6.7 periods), measured over the
/// [`PERIODS`] whole periods from the upward crossing of y = 0 numbered [`SKIP`] (the
/// second) on. The start is a tip maximum, so the first crossing comes ~3/4 period
/// after it at every dt, never near t = 0: the crossings counted, and so the stretch of
/// the beat measured, are the same on every rung (to within the phase error).
pub const RUN: f64 = 0.17;
/// The upward crossing of `y = 0` the measured periods start from (0-based: the second).
pub const SKIP: usize = 1;
/// Periods measured per run.
pub const PERIODS: usize = 4;

/// A run counts as settled when its periods agree to this (relative) ...
pub const SETTLED_PERIOD_SPREAD: f64 = 1e-5;
/// ... and its periods' amplitudes to this.
pub const SETTLED_AMPLITUDE_SPREAD: f64 = 1e-4;

/// The measured run from `start` ([`RUN`], [`SKIP`], [`PERIODS`]); an error unless
/// settled to [`SETTLED_PERIOD_SPREAD`] and [`SETTLED_AMPLITUDE_SPREAD`].
pub fn beat_from(start: &[[f64; 2]], opts: SimulationOptions) -> Result<BeatRun> {
    let mut sim = Simulation::new(sigma()?, viscous(), opts, InitialShape::Nodes(start.to_vec()))?;
    let run = run_beat(&mut sim, RUN, SKIP, PERIODS)?;
    if !(run.beat.period_spread < SETTLED_PERIOD_SPREAD && run.beat.amplitude_spread < SETTLED_AMPLITUDE_SPREAD) {
        return Err(no_convergence(
            "settled beat (period and amplitude spreads)",
            run.steps,
            run.beat.period_spread.max(run.beat.amplitude_spread),
            format!("N_s = {}, dt = {:e}, k_s = {:e}: {run:?}", opts.ns, opts.dt, opts.ks),
        ));
    }
    Ok(run)
}

/// `(n, f(run))` of a ladder's runs.
pub fn series(runs: &[(usize, BeatRun)], f: impl Fn(&BeatRun) -> f64) -> Vec<(usize, f64)> {
    runs.iter().map(|(n, r)| (*n, f(r))).collect()
}

// ---------------------------------------------------------------------------------------
// dt

/// N_s of the dt ladder.
pub const DT_NS: usize = 20;
/// The ladder is `dt = DT_BASE / n`, `n` in [`DT_LADDER`] (omega dt = 0.025 .. 1.5e-3).
pub const DT_BASE: f64 = 1e-4;
/// The divisors `n` of the dt ladder, `dt = DT_BASE / n`.
pub const DT_LADDER: [usize; 5] = [1, 2, 4, 8, 16];
/// The common start is settled by BDF2 at this step.
pub const DT_START: f64 = 1.25e-5;
/// The penalty of the dt and ds studies.
pub const KS: f64 = 1e4;

/// One scheme on the dt ladder.
#[derive(Debug, Clone)]
pub struct SchemeLadder {
    /// The time-stepping scheme.
    pub scheme: Scheme,
    /// `(n, run)` at `dt = DT_BASE / n`.
    pub runs: Vec<(usize, BeatRun)>,
    /// Self-convergence of the refined frequency.
    pub omega: ConvergenceStudy,
    /// Self-convergence of the refined amplitude.
    pub amplitude: ConvergenceStudy,
    /// Self-convergence of the sampled (unrefined) peak-to-peak amplitude, for comparison.
    pub sampled: ConvergenceStudy,
}

/// The dt study: backward Euler, then BDF2.
#[derive(Debug, Clone)]
pub struct DtStudy {
    /// `N_s` of every rung ([`DT_NS`]).
    pub ns: usize,
    /// One ladder per scheme: backward Euler, then BDF2.
    pub schemes: Vec<SchemeLadder>,
}

/// Order in dt at fixed N_s = [`DT_NS`]. Every rung starts from the same settled state
/// (one BDF2 run at dt = [`DT_START`]) and runs to the same time; the four periods
/// measured are the same four of the beat to within the phase error. Errors by
/// self-convergence (no reference; Richardson from successive differences): the
/// spatial error is the same on every rung and cancels, so what is fitted is the time
/// error alone.
pub fn dt_study() -> Result<DtStudy> {
    let start = settled_state(options(DT_NS, DT_START, Scheme::Bdf2, KS), T_SETTLE)?;
    let jobs: Vec<(Scheme, usize)> = [Scheme::BackwardEuler, Scheme::Bdf2]
        .iter()
        .flat_map(|&s| DT_LADDER.iter().map(move |&n| (s, n)))
        .collect();
    let runs: Vec<BeatRun> = jobs
        .par_iter()
        .map(|&(scheme, n)| beat_from(&start, options(DT_NS, DT_BASE / n as f64, scheme, KS)))
        .collect::<Result<_>>()?;
    let mut schemes = Vec::new();
    for (k, scheme) in [Scheme::BackwardEuler, Scheme::Bdf2].into_iter().enumerate() {
        let runs: Vec<(usize, BeatRun)> = DT_LADDER
            .iter()
            .zip(&runs[k * DT_LADDER.len()..(k + 1) * DT_LADDER.len()])
            .map(|(&n, r)| (n, *r))
            .collect();
        let name = format!("{scheme:?}");
        let omega = analyse(
            &name,
            "omega (dt ladder)",
            &series(&runs, |r| r.beat.omega),
            None,
            KindHint::Algebraic,
        )?;
        let amplitude = analyse(
            &name,
            "tip amplitude (dt ladder)",
            &series(&runs, |r| r.beat.amplitude),
            None,
            KindHint::Algebraic,
        )?;
        let sampled = analyse(
            &name,
            "sampled tip amplitude",
            &series(&runs, |r| r.beat.sampled_amplitude),
            None,
            KindHint::Algebraic,
        )?;
        schemes.push(SchemeLadder {
            scheme,
            runs,
            omega,
            amplitude,
            sampled,
        });
    }
    Ok(DtStudy { ns: DT_NS, schemes })
}

// ---------------------------------------------------------------------------------------
// ds

/// N_s of the ds ladder.
pub const DS_LADDER: [usize; 10] = [12, 16, 24, 32, 48, 64, 96, 128, 192, 256];
/// BDF2 step of the ds ladder: its time error (~1.4e-5 relative in omega) is the same at
/// every N_s to ~3% and cancels in the differences.
pub const DS_DT: f64 = 2.5e-5;

/// A least-squares fit `v = sum_k c_k ds^(p_k)` over the rungs `N_s = from ..= to`.
#[derive(Debug, Clone, PartialEq)]
pub struct PolyFit {
    /// The coarsest `N_s` fitted.
    pub from: usize,
    /// The finest `N_s` fitted.
    pub to: usize,
    /// `(p_k, c_k)`.
    pub terms: Vec<(i32, f64)>,
    /// Root-mean-square residual.
    pub rms: f64,
}

impl PolyFit {
    /// The coefficient `c_p` of `ds^p`, if the fit has that term.
    pub fn coefficient(&self, p: i32) -> Option<f64> {
        self.terms.iter().find(|t| t.0 == p).map(|t| t.1)
    }

    /// The `ds -> 0` limit (the coefficient of `ds^0`).
    pub fn limit(&self) -> f64 {
        self.coefficient(0).unwrap_or(f64::NAN)
    }

    /// The fitted polynomial at `ds`.
    pub fn at(&self, ds: f64) -> f64 {
        self.terms.iter().map(|&(p, c)| c * ds.powi(p)).sum()
    }
}

/// Least squares on the columns `(ds/ds_max)^p` (scaled to at most 1, so that the
/// columns are of comparable size whatever the powers), `ds = 1/N_s`, by faer's
/// Householder QR; the rms residual is that of the unscaled problem.
pub fn poly_fit(rungs: &[(usize, f64)], from: usize, to: usize, powers: &[i32]) -> Result<PolyFit> {
    let pts: Vec<(f64, f64)> = rungs
        .iter()
        .filter(|(n, _)| *n >= from && *n <= to)
        .map(|&(n, v)| (1.0 / n as f64, v))
        .collect();
    let (m, k) = (pts.len(), powers.len());
    if m <= k || k == 0 {
        return Err(Error::InvalidParameter {
            name: "rungs in the fit",
            value: m as f64,
            reason: format!("need more rungs than the {k} terms"),
        });
    }
    let h = pts.iter().map(|p| p.0).fold(0.0, f64::max);
    let a = Mat::<f64>::from_fn(m, k, |i, j| (pts[i].0 / h).powi(powers[j]));
    let b = Mat::<f64>::from_fn(m, 1, |i, _| pts[i].1);
    let x = a.qr().solve_lstsq(&b);
    let fit = PolyFit {
        from,
        to,
        terms: powers
            .iter()
            .enumerate()
            .map(|(j, &p)| (p, x[(j, 0)] / h.powi(p)))
            .collect(),
        rms: 0.0,
    };
    let rms = (pts.iter().map(|&(ds, v)| (v - fit.at(ds)).powi(2)).sum::<f64>() / m as f64).sqrt();
    Ok(PolyFit { rms, ..fit })
}

/// Richardson's second-order combination on pairs `(N_s, 2 N_s)`, `R = (4 v(2N) - v(N))/3`,
/// for `from <= N_s <= to`: removes a `ds^2` term exactly.
pub fn richardson_ds2(v: &[(usize, f64)], from: usize, to: usize) -> Result<Vec<(usize, f64)>> {
    v.iter()
        .filter(|(n, _)| *n >= from && *n <= to)
        .map(|&(n, a)| {
            let b = v
                .iter()
                .find(|(m, _)| *m == 2 * n)
                .ok_or_else(|| Error::InvalidParameter {
                    name: "N_s",
                    value: n as f64,
                    reason: "the ladder has no rung 2 N_s".into(),
                })?;
            Ok((n, (4.0 * b.1 - a) / 3.0))
        })
        .collect()
}

/// The ds study.
#[derive(Debug, Clone)]
pub struct DsStudy {
    /// The BDF2 step of every rung ([`DS_DT`]).
    pub dt: f64,
    /// `(N_s, run)` on [`DS_LADDER`].
    pub runs: Vec<(usize, BeatRun)>,
    /// Raw omega on N_s = 12 .. 48 (the first five rungs).
    pub omega_coarse: ConvergenceStudy,
    /// Raw omega on the whole ladder.
    pub omega: ConvergenceStudy,
    /// Raw amplitude on the whole ladder.
    pub amplitude: ConvergenceStudy,
    /// The amplitude's successive differences along the ladder.
    pub amplitude_differences: Vec<f64>,
    /// The Richardson-combined amplitude (`ds^2` removed) on N_s = 12 .. 128.
    pub amplitude_ds2_removed: ConvergenceStudy,
    /// The Richardson-combined omega (`ds^2` removed) on N_s = 24 .. 128.
    pub omega_ds2_removed: ConvergenceStudy,
    /// Least squares over N_s = 48 .. 256: omega in `1, ds, ds^2, ds^3`.
    pub omega_fit: PolyFit,
    /// The same without the `ds` term.
    pub omega_fit_no_ds: PolyFit,
    /// Least squares over N_s = 48 .. 256: amplitude in `1, ds, ds^2`.
    pub amplitude_fit: PolyFit,
    /// The same without the `ds` term.
    pub amplitude_fit_no_ds: PolyFit,
}

/// Order in ds: BDF2 at dt = [`DS_DT`], N_s in [`DS_LADDER`], each run settled from the
/// unstretched parabola (the limit cycle does not depend on the start).
pub fn ds_study() -> Result<DsStudy> {
    let runs: Vec<(usize, BeatRun)> = DS_LADDER
        .par_iter()
        .rev() // longest first: better load balance
        .map(|&ns| {
            let opts = options(ns, DS_DT, Scheme::Bdf2, KS);
            Ok((ns, beat_from(&settled_state(opts, T_SETTLE)?, opts)?))
        })
        .collect::<Result<Vec<_>>>()?
        .into_iter()
        .rev()
        .collect();
    let omega = series(&runs, |r| r.beat.omega);
    let amplitude = series(&runs, |r| r.beat.amplitude);
    let alg = KindHint::Algebraic;
    Ok(DsStudy {
        dt: DS_DT,
        omega_coarse: analyse("BDF2", "omega (N_s ladder)", &omega[..5], None, alg)?,
        omega: analyse("BDF2", "omega (N_s ladder)", &omega, None, alg)?,
        amplitude: analyse("BDF2", "tip amplitude (N_s ladder)", &amplitude, None, alg)?,
        amplitude_differences: amplitude.windows(2).map(|w| w[1].1 - w[0].1).collect(),
        amplitude_ds2_removed: analyse(
            "BDF2",
            "tip amplitude, ds^2 removed",
            &richardson_ds2(&amplitude, 12, 128)?,
            None,
            alg,
        )?,
        omega_ds2_removed: analyse(
            "BDF2",
            "omega, ds^2 removed",
            &richardson_ds2(&omega, 24, 128)?,
            None,
            alg,
        )?,
        omega_fit: poly_fit(&omega, 48, 256, &[0, 1, 2, 3])?,
        omega_fit_no_ds: poly_fit(&omega, 48, 256, &[0, 2, 3])?,
        amplitude_fit: poly_fit(&amplitude, 48, 256, &[0, 1, 2])?,
        amplitude_fit_no_ds: poly_fit(&amplitude, 48, 256, &[0, 2])?,
        runs,
    })
}

// ---------------------------------------------------------------------------------------
// k_s

/// The penalties of the k_s study, at N_s = 20, BDF2, dt = [`KS_DT`].
pub const KS_LADDER: [f64; 4] = [1e3, 1e4, 1e5, 1e6];
/// N_s of the k_s study.
pub const KS_NS: usize = 20;
/// BDF2 step of the k_s study.
pub const KS_DT: f64 = 5e-5;

/// One penalty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KsRung {
    /// The penalty `k_s`.
    pub ks: f64,
    /// The settled beat at this penalty.
    pub run: BeatRun,
    /// The straight compressed filament's strain `sigma/(k_s + sigma)`.
    pub static_strain: f64,
    /// `max strain / static_strain`.
    pub ratio: f64,
}

/// The k_s study: the penalty's stretching against `k_s`.
#[derive(Debug, Clone)]
pub struct KsStudy {
    /// One rung per penalty of [`KS_LADDER`].
    pub rungs: Vec<KsRung>,
    /// The max strain against the reference 0, `n = k_s`.
    pub strain: ConvergenceStudy,
}

/// The penalty's stretching: the largest `|l/ds - 1|` over the settled beat at each
/// `k_s` in [`KS_LADDER`], fitted as the algebraic order against the reference 0.
pub fn ks_study() -> Result<KsStudy> {
    let rungs: Vec<KsRung> = KS_LADDER
        .par_iter()
        .map(|&ks| {
            let opts = options(KS_NS, KS_DT, Scheme::Bdf2, ks);
            let run = beat_from(&settled_state(opts, T_SETTLE)?, opts)?;
            let sigma = sigma()?;
            let static_strain = sigma / (ks + sigma);
            Ok(KsRung {
                ks,
                run,
                static_strain,
                ratio: run.max_strain / static_strain,
            })
        })
        .collect::<Result<_>>()?;
    let pts: Vec<(usize, f64)> = rungs.iter().map(|r| (r.ks as usize, r.run.max_strain)).collect();
    let strain = analyse("BDF2", "max strain vs k_s", &pts, Some(0.0), KindHint::Algebraic)?;
    Ok(KsStudy { rungs, strain })
}

// ---------------------------------------------------------------------------------------
// forward Euler

/// N_s of the forward-Euler study.
pub const EXPLICIT_NS: [usize; 5] = [16, 32, 64, 128, 256];

/// The forward-Euler stability limit against N_s.
#[derive(Debug, Clone)]
pub struct ExplicitStudy {
    /// The penalty `k_s` ([`KS`]).
    pub ks: f64,
    /// The drag ratio `R`.
    pub r: f64,
    /// The limit at each N_s of [`EXPLICIT_NS`].
    pub limits: Vec<StabilityLimit>,
    /// `(N_a, N_b, measured exponent, predicted exponent)` of `dt_max ~ ds^p` between
    /// successive resolutions.
    pub exponents: Vec<(usize, usize, f64, f64)>,
    /// Where `ds^4/8 = R ds^2/(2 k_s)`: `N_s = 1/(2 sqrt(R/k_s))`.
    pub crossover_ns: f64,
}

/// The forward-Euler stability limit at each N_s in [`EXPLICIT_NS`], `k_s = 1e4`,
/// `R = 0.6138` ([`stability_limit`]).
pub fn explicit_study() -> Result<ExplicitStudy> {
    let (ks, r) = (KS, SimulationOptions::default().r);
    let limits: Vec<StabilityLimit> = EXPLICIT_NS
        .par_iter()
        .map(|&n| stability_limit(n, ks, r))
        .collect::<Result<_>>()?;
    let exponents = limits
        .windows(2)
        .map(|w| {
            let g = (w[1].ns as f64 / w[0].ns as f64).ln();
            (
                w[0].ns,
                w[1].ns,
                (w[0].measured / w[1].measured).ln() / g,
                (w[0].predicted / w[1].predicted).ln() / g,
            )
        })
        .collect();
    Ok(ExplicitStudy {
        ks,
        r,
        limits,
        exponents,
        crossover_ns: 0.5 * (ks / r).sqrt(),
    })
}

// ---------------------------------------------------------------------------------------
// linear phase

/// The linear phase's resolution: BDF2, dt = 2e-5, N_s = 20 and 40, k_s = 1e5 and 1e6
/// (as `tests/simulation.rs`; the SI's N_s = 100, dt = 1e-5, k_s = 1e4 would need
/// ~10x the steps and still carry the 1e-2 penalty shift).
pub fn linear_options() -> SimulationOptions {
    SimulationOptions {
        ns: 20,
        dt: 2e-5,
        ks: 1e5,
        scheme: Scheme::Bdf2,
        ..Default::default()
    }
}

/// One fluid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearCase {
    /// Viscosity ratio `beta`.
    pub beta: f64,
    /// `lambda omega0`.
    pub lam_w0: f64,
    /// The linear analysis (physical viscoelastic eigenvalue of the leading mode).
    pub linear: C64,
    /// The simulation's fitted eigenvalue at `[N_s = n, 2n][k_s = k, 10k]`.
    pub corners: [[C64; 2]; 2],
    /// The eigenvalue extrapolated by [`linear_phase_extrapolated`].
    pub extrapolated: C64,
    /// `|extrapolated - linear|/|linear|`.
    pub relative_difference: f64,
    /// The grid correction the extrapolation applied, relative to |linear|.
    pub grid_correction: f64,
    /// The penalty correction the extrapolation applied, relative to |linear|.
    pub penalty_correction: f64,
}

/// The linear phase of the simulation against the linear analysis.
#[derive(Debug, Clone)]
pub struct LinearStudy {
    /// The follower force (`1.3 sigma0`).
    pub sigma: f64,
    /// The discretisation the extrapolation starts from ([`linear_options`]).
    pub options: SimulationOptions,
    /// One case per fluid.
    pub cases: Vec<LinearCase>,
}

/// The linear phase at `sigma = 1.3 sigma0`, viscous and `beta = 0.5`, `lambda omega0 = 1`,
/// extrapolated by [`linear_phase_extrapolated`] from [`linear_options`], against the
/// linear analysis; the four runs are repeated by [`linear_phase`] for the table.
pub fn linear_phase_study() -> Result<LinearStudy> {
    let c = ViscousCritical::from_references()?;
    let sigma = 1.3 * c.sigma0;
    let options = linear_options();
    let cases = [(1.0, 0.0), (0.5, 1.0)]
        .par_iter()
        .map(|&(beta, lam_w0)| {
            let fluid = Fluid::new(beta, lam_w0 / c.omega0)?;
            let linear = fluid.to_viscoelastic(leading_viscous(sigma)?).physical;
            let at = |i: usize, j: usize| {
                let (ns, ks) = (options.ns << i, options.ks * 10f64.powi(j as i32));
                linear_phase(sigma, fluid, SimulationOptions { ns, ks, ..options })
            };
            let corners = [[at(0, 0)?, at(0, 1)?], [at(1, 0)?, at(1, 1)?]];
            let extrapolated = linear_phase_extrapolated(sigma, fluid, options)?;
            let (_, [grid, penalty]) = extrapolate_ns_ks(corners);
            Ok(LinearCase {
                beta,
                lam_w0,
                linear,
                corners,
                extrapolated,
                relative_difference: (extrapolated - linear).norm() / linear.norm(),
                grid_correction: grid.norm() / linear.norm(),
                penalty_correction: penalty.norm() / linear.norm(),
            })
        })
        .collect::<Result<_>>()?;
    Ok(LinearStudy { sigma, options, cases })
}

// ---------------------------------------------------------------------------------------
// amplitude near onset

/// The amplitude exponent as `claims.rs` computes it: N_s = 12, dt = 2e-4, BDF2, viscous,
/// `sigma/sigma_c - 1 = 0.02, 0.04, 0.08`, three periods recorded.
pub fn amplitude_options() -> SimulationOptions {
    SimulationOptions {
        ns: 12,
        dt: 2e-4,
        scheme: Scheme::Bdf2,
        ..Default::default()
    }
}

/// `sigma/sigma_c - 1` of the amplitude exponent as `claims.rs` computes it.
pub const AMPLITUDE_EPS: [f64; 3] = [0.02, 0.04, 0.08];

/// The cross-check of `tests/simulation.rs`: N_s = 20, dt = 1e-4, BDF2,
/// `sigma/sigma_c - 1 =` [`AMPLITUDE_EPS_FINER`], four periods.
pub fn amplitude_options_finer() -> SimulationOptions {
    SimulationOptions {
        ns: 20,
        dt: 1e-4,
        scheme: Scheme::Bdf2,
        ..Default::default()
    }
}

/// `sigma/sigma_c - 1` of the cross-check in `tests/simulation.rs`.
pub const AMPLITUDE_EPS_FINER: [f64; 4] = [0.01, 0.02, 0.04, 0.08];

/// The exponent at both settings.
#[derive(Debug, Clone)]
pub struct AmplitudeStudy {
    /// As `claims.rs` ([`amplitude_options`], [`AMPLITUDE_EPS`], three periods).
    pub claims: AmplitudeScaling,
    /// As `tests/simulation.rs` ([`amplitude_options_finer`], [`AMPLITUDE_EPS_FINER`], four periods).
    pub finer: AmplitudeScaling,
}

/// The amplitude exponent near onset (`A ~ (sigma - sigma_c)^(1/2)` at a supercritical Hopf point) at both settings.
pub fn amplitude_study() -> Result<AmplitudeStudy> {
    let (claims, finer) = rayon::join(
        || amplitude_scaling(viscous(), amplitude_options(), &AMPLITUDE_EPS, 3),
        || amplitude_scaling(viscous(), amplitude_options_finer(), &AMPLITUDE_EPS_FINER, 4),
    );
    Ok(AmplitudeStudy {
        claims: claims?,
        finer: finer?,
    })
}

// ---------------------------------------------------------------------------------------
// everything

/// Every study, with its wall time.
#[derive(Debug, Clone)]
pub struct SimulationStudies {
    /// Order in dt.
    pub dt: DtStudy,
    /// Order in ds.
    pub ds: DsStudy,
    /// The penalty's stretching.
    pub ks: KsStudy,
    /// The forward-Euler stability limit.
    pub explicit: ExplicitStudy,
    /// The linear phase against the linear analysis.
    pub linear: LinearStudy,
    /// The amplitude exponent near onset.
    pub amplitude: AmplitudeStudy,
    /// `(study, seconds)`: machine-dependent.
    pub seconds: Vec<(String, f64)>,
    /// [`crate::study::workprecision::machine`] and the thread count.
    pub machine: String,
}

/// Runs the studies one after the other (each parallel inside); `progress` is called
/// with the name of each before it starts.
pub fn run_all(progress: &dyn Fn(&str)) -> Result<SimulationStudies> {
    let mut seconds = Vec::new();
    let timed = |name: &str| {
        progress(name);
        let t = Instant::now();
        move |seconds: &mut Vec<(String, f64)>, name: &str| seconds.push((name.into(), t.elapsed().as_secs_f64()))
    };
    let done = timed("dt");
    let dt = dt_study()?;
    done(&mut seconds, "dt (BE, BDF2)");
    let done = timed("ds");
    let ds = ds_study()?;
    done(&mut seconds, "ds");
    let done = timed("k_s");
    let ks = ks_study()?;
    done(&mut seconds, "k_s");
    let done = timed("explicit");
    let explicit = explicit_study()?;
    done(&mut seconds, "forward-Euler limits");
    let done = timed("linear phase");
    let linear = linear_phase_study()?;
    done(&mut seconds, "linear phase");
    let done = timed("amplitude");
    let amplitude = amplitude_study()?;
    done(&mut seconds, "amplitude exponent");
    Ok(SimulationStudies {
        dt,
        ds,
        ks,
        explicit,
        linear,
        amplitude,
        seconds,
        machine: format!(
            "{}; {} rayon threads",
            crate::study::workprecision::machine(),
            rayon::current_num_threads()
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An exact polynomial in ds on the ds ladder's fitted rungs is recovered to the
    /// rounding of the values: `c_p` to `K eps max|v| / ds_max^p` (the scaled problem's
    /// error, `K` its amplification, unscaled by `ds_max^p`), with `K = 1e3` (~30 is
    /// measured with the powers 0..3 on N_s = 48..256), and the residual to `K eps max|v|`.
    #[test]
    fn poly_fit_recovers_an_exact_polynomial_in_ds() {
        let terms = [(0, 248.3), (1, 5.28), (2, -905.0), (3, 53.1)];
        let rungs: Vec<(usize, f64)> = DS_LADDER
            .iter()
            .map(|&n| {
                let ds = 1.0 / n as f64;
                (n, terms.iter().map(|&(p, c)| c * ds.powi(p)).sum())
            })
            .collect();
        let fit = poly_fit(&rungs, 48, 256, &[0, 1, 2, 3]).unwrap();
        let (k, h, v): (f64, f64, f64) = (1e3, 1.0 / 48.0, 248.3);
        for (&(p, c), &(q, d)) in terms.iter().zip(&fit.terms) {
            assert_eq!(p, q);
            let tol = k * f64::EPSILON * v / h.powi(p);
            assert!((c - d).abs() <= tol, "ds^{p}: {d} against {c} (tolerance {tol:e})");
        }
        assert!(fit.rms <= k * f64::EPSILON * v, "rms {:e}", fit.rms);
        assert_eq!(fit.limit(), fit.coefficient(0).unwrap());
        // fewer rungs than terms is refused
        assert!(poly_fit(&rungs, 192, 256, &[0, 1, 2]).is_err());
    }
}
