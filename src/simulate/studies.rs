//! Verification studies of the nonlinear simulation (SI Sec. A), as library functions
//! returning their numbers; `tests/simulation_convergence.rs` asserts on them and
//! `follower verify-sim` ([`run_all`], [`write`]) reports them in
//! `verification/simulation/STUDIES.md` with SVG charts.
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
use crate::report::chart::{convergence_chart, line_chart, Axes, Chart, ReferenceSlope, Series, SeriesStyle};
use crate::study::convergence::{analyse, ConvergenceStudy, KindHint};
use crate::viscoelastic::{leading_viscous, Fluid, ViscousCritical};
use num_complex::Complex64 as C64;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// The viscous onset `sigma0` (`references.toml`, to the digits of a double).
pub const SIGMA0: f64 = 37.69543084031858;

/// The force of every beat study: `1.3 sigma0`.
pub fn sigma() -> f64 {
    1.3 * SIGMA0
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
    let shape = unstretched_parabola(opts.ns, 0.05, sigma(), opts.ks);
    let mut sim = Simulation::new(sigma(), viscous(), opts, InitialShape::Nodes(shape))?;
    settle_to_tip_maximum(&mut sim, t_settle)
}

/// One measured run from a start to t = [`RUN`] (6.7 periods), measured over the
/// [`PERIODS`] whole periods from the upward crossing of y = 0 numbered [`SKIP`] (the
/// second) on. The start is a tip maximum, so the first crossing comes ~3/4 period
/// after it at every dt, never near t = 0: the crossings counted, and so the stretch of
/// the beat measured, are the same on every rung (to within the phase error).
pub const RUN: f64 = 0.17;
pub const SKIP: usize = 1;
pub const PERIODS: usize = 4;

/// A run counts as settled when its periods agree to this (relative) ...
pub const SETTLED_PERIOD_SPREAD: f64 = 1e-5;
/// ... and its periods' amplitudes to this.
pub const SETTLED_AMPLITUDE_SPREAD: f64 = 1e-4;

/// The measured run from `start` ([`RUN`], [`SKIP`], [`PERIODS`]); an error unless
/// settled to [`SETTLED_PERIOD_SPREAD`] and [`SETTLED_AMPLITUDE_SPREAD`].
pub fn beat_from(start: &[[f64; 2]], opts: SimulationOptions) -> Result<BeatRun> {
    let mut sim = Simulation::new(sigma(), viscous(), opts, InitialShape::Nodes(start.to_vec()))?;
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

fn series(runs: &[(usize, BeatRun)], f: impl Fn(&BeatRun) -> f64) -> Vec<(usize, f64)> {
    runs.iter().map(|(n, r)| (*n, f(r))).collect()
}

// ---------------------------------------------------------------------------------------
// dt

/// N_s of the dt ladder.
pub const DT_NS: usize = 20;
/// The ladder is `dt = DT_BASE / n`, `n` in [`DT_LADDER`] (omega dt = 0.025 .. 1.5e-3).
pub const DT_BASE: f64 = 1e-4;
pub const DT_LADDER: [usize; 5] = [1, 2, 4, 8, 16];
/// The common start is settled by BDF2 at this step.
pub const DT_START: f64 = 1.25e-5;
/// The penalty of the dt and ds studies.
pub const KS: f64 = 1e4;

/// One scheme on the dt ladder.
#[derive(Debug, Clone)]
pub struct SchemeLadder {
    pub scheme: Scheme,
    /// `(n, run)` at `dt = DT_BASE / n`.
    pub runs: Vec<(usize, BeatRun)>,
    /// Self-convergence of the refined frequency and amplitude, and of the sampled amplitude.
    pub omega: ConvergenceStudy,
    pub amplitude: ConvergenceStudy,
    pub sampled: ConvergenceStudy,
}

/// The dt study: backward Euler, then BDF2.
#[derive(Debug, Clone)]
pub struct DtStudy {
    pub ns: usize,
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
    pub from: usize,
    pub to: usize,
    /// `(p_k, c_k)`.
    pub terms: Vec<(i32, f64)>,
    /// Root-mean-square residual.
    pub rms: f64,
}

impl PolyFit {
    /// The `ds -> 0` limit (the coefficient of `ds^0`).
    pub fn limit(&self) -> f64 {
        self.terms.iter().find(|t| t.0 == 0).map_or(f64::NAN, |t| t.1)
    }

    /// `c_0 + c_1 ds + ...`: the limit to 7 significant digits, the rest to 3.
    pub fn formula(&self, name: &str) -> String {
        let mut s = format!("{name} = ");
        for (k, &(p, c)) in self.terms.iter().enumerate() {
            let sign = match (k, c < 0.0) {
                (0, true) => "-",
                (0, false) => "",
                (_, true) => " - ",
                (_, false) => " + ",
            };
            let power = match p {
                0 => String::new(),
                1 => " ds".into(),
                _ => format!(" ds^{p}"),
            };
            let _ = write!(s, "{sign}{}{power}", significant(c.abs(), if p == 0 { 7 } else { 3 }));
        }
        s
    }
}

/// `x >= 0` with `digits` significant digits, in plain notation.
fn significant(x: f64, digits: i32) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let decimals = (digits - 1 - x.log10().floor() as i32).max(0) as usize;
    format!("{x:.decimals$}")
}

/// Least squares by Householder QR on the columns `ds^p / ds_max^p` (scaled to unit
/// size), `ds = 1/N_s`.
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
    // Column-major: `cols[c][i]`, with the right-hand side as the last column.
    let mut cols: Vec<Vec<f64>> = powers
        .iter()
        .map(|&q| pts.iter().map(|p| (p.0 / h).powi(q)).collect())
        .collect();
    cols.push(pts.iter().map(|p| p.1).collect());
    for j in 0..k {
        let norm = cols[j][j..].iter().map(|x| x * x).sum::<f64>().sqrt();
        let alpha = if cols[j][j] > 0.0 { -norm } else { norm };
        let mut v = cols[j][j..].to_vec();
        v[0] -= alpha;
        let vv: f64 = v.iter().map(|x| x * x).sum();
        if vv == 0.0 {
            continue;
        }
        for col in cols[j..].iter_mut() {
            let d = col[j..].iter().zip(&v).map(|(x, y)| x * y).sum::<f64>() * 2.0 / vv;
            for (x, y) in col[j..].iter_mut().zip(&v) {
                *x -= d * y;
            }
        }
    }
    let b = &cols[k];
    let mut x = vec![0.0; k];
    for j in (0..k).rev() {
        let s: f64 = (j + 1..k).map(|c| cols[c][j] * x[c]).sum();
        x[j] = (b[j] - s) / cols[j][j];
    }
    let rms = (b[k..].iter().map(|r| r * r).sum::<f64>() / m as f64).sqrt();
    Ok(PolyFit {
        from,
        to,
        terms: powers.iter().zip(&x).map(|(&p, &c)| (p, c / h.powi(p))).collect(),
        rms,
    })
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
    pub dt: f64,
    pub runs: Vec<(usize, BeatRun)>,
    /// Raw omega on N_s = 12 .. 48 (the first five rungs) and on the whole ladder.
    pub omega_coarse: ConvergenceStudy,
    pub omega: ConvergenceStudy,
    /// Raw amplitude on the whole ladder, and its successive differences.
    pub amplitude: ConvergenceStudy,
    pub amplitude_differences: Vec<f64>,
    /// The Richardson-combined sequences (`ds^2` removed): amplitude on N_s = 12 .. 128,
    /// omega on N_s = 24 .. 128.
    pub amplitude_ds2_removed: ConvergenceStudy,
    pub omega_ds2_removed: ConvergenceStudy,
    /// Least squares over N_s = 48 .. 256: omega in `1, ds, ds^2, ds^3` and without the
    /// `ds` term; amplitude in `1, ds, ds^2` and without the `ds` term.
    pub omega_fit: PolyFit,
    pub omega_fit_no_ds: PolyFit,
    pub amplitude_fit: PolyFit,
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
pub const KS_NS: usize = 20;
pub const KS_DT: f64 = 5e-5;

/// One penalty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KsRung {
    pub ks: f64,
    pub run: BeatRun,
    /// The straight compressed filament's strain `sigma/(k_s + sigma)`.
    pub static_strain: f64,
    /// `max strain / static_strain`.
    pub ratio: f64,
}

#[derive(Debug, Clone)]
pub struct KsStudy {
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
            let static_strain = sigma() / (ks + sigma());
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

pub const EXPLICIT_NS: [usize; 5] = [16, 32, 64, 128, 256];

#[derive(Debug, Clone)]
pub struct ExplicitStudy {
    pub ks: f64,
    pub r: f64,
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
    pub beta: f64,
    pub lam_w0: f64,
    /// The linear analysis (physical viscoelastic eigenvalue of the leading mode).
    pub linear: C64,
    /// The simulation's fitted eigenvalue at `[N_s = n, 2n][k_s = k, 10k]`.
    pub corners: [[C64; 2]; 2],
    /// [`linear_phase_extrapolated`] and its relative difference from `linear`.
    pub extrapolated: C64,
    pub relative_difference: f64,
    /// The corrections the extrapolation applied (grid, penalty), relative to |linear|.
    pub grid_correction: f64,
    pub penalty_correction: f64,
}

#[derive(Debug, Clone)]
pub struct LinearStudy {
    pub sigma: f64,
    pub options: SimulationOptions,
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

pub const AMPLITUDE_EPS_FINER: [f64; 4] = [0.01, 0.02, 0.04, 0.08];

/// The exponent at both settings.
#[derive(Debug, Clone)]
pub struct AmplitudeStudy {
    /// As `claims.rs` ([`amplitude_options`], [`AMPLITUDE_EPS`], three periods).
    pub claims: AmplitudeScaling,
    /// As `tests/simulation.rs` ([`amplitude_options_finer`], [`AMPLITUDE_EPS_FINER`], four periods).
    pub finer: AmplitudeScaling,
}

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
    pub dt: DtStudy,
    pub ds: DsStudy,
    pub ks: KsStudy,
    pub explicit: ExplicitStudy,
    pub linear: LinearStudy,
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

// ---------------------------------------------------------------------------------------
// report

fn scheme_name(s: Scheme) -> &'static str {
    match s {
        Scheme::BackwardEuler => "BE",
        Scheme::Bdf2 => "BDF2",
    }
}

fn e3(x: f64) -> String {
    format!("{x:.3e}")
}

fn opt3(x: Option<f64>) -> String {
    x.map_or_else(|| "-".into(), |v| format!("{v:.3}"))
}

fn range(s: &ConvergenceStudy) -> String {
    s.asymptotic_range
        .map_or_else(|| "-".into(), |(a, b)| format!("{a}..{b}"))
}

fn c64(z: C64) -> String {
    format!("{:.6} {:+.6} i", z.re, z.im)
}

/// `(n, error / value)` of a study's rows with an error.
fn relative_errors(s: &ConvergenceStudy) -> Vec<(f64, f64)> {
    s.rows
        .iter()
        .filter_map(|r| r.error.map(|e| (r.n as f64, e / r.value.abs())))
        .collect()
}

/// One row of an order table: quantity, fitted order, range, three-rung order,
/// Richardson limit, GCI.
fn order_row(md: &mut String, label: &str, s: &ConvergenceStudy) {
    let _ = writeln!(
        md,
        "| {label} | {} | {} | {} | {} | {} |",
        opt3(s.fitted_order),
        range(s),
        opt3(s.observed_order),
        s.richardson.map_or_else(|| "-".into(), |v| format!("{v:.10}")),
        s.gci.map_or_else(|| "-".into(), e3)
    );
}

const ORDER_HEAD: &str =
    "| quantity | fitted order | over n | three-rung order | Richardson limit | GCI |\n|---|---:|---:|---:|---:|---:|";

fn harness_tables(md: &mut String, studies: &[&ConvergenceStudy]) {
    md.push_str(
        "Harness tables (`follower::study::convergence::analyse`, self-convergence unless a reference is shown):\n\n",
    );
    for s in studies {
        // one heading level below the section
        md.push_str(&s.to_markdown().replacen("### ", "#### ", 1));
        md.push('\n');
    }
}

/// The charts, each `(file name, chart)`.
pub fn charts(s: &SimulationStudies) -> Vec<(&'static str, Chart)> {
    let mut out = Vec::new();

    // dt
    let mut dt_series = Vec::new();
    for l in &s.dt.schemes {
        let name = scheme_name(l.scheme);
        dt_series.push(Series::new(format!("{name} omega"), relative_errors(&l.omega)));
        dt_series.push(Series::new(
            format!("{name} tip amplitude"),
            relative_errors(&l.amplitude),
        ));
    }
    let mut c = convergence_chart(
        format!(
            "Settled beat, N_s = {}: relative error estimates against the time step",
            s.dt.ns
        ),
        Axes::LogLog,
        dt_series,
        vec![ReferenceSlope::new(1.0, "dt^1"), ReferenceSlope::new(2.0, "dt^2")],
    );
    c.x_label = format!("{DT_BASE:e}/dt");
    c.x_range = Some((0.8, 10.0));
    c.y_label = "|error| / value (Richardson estimate)".into();
    out.push(("study_dt.svg", c));

    // work against precision: the frequency error (against BDF2's Richardson limit)
    // against the Newton updates spent, a machine-independent measure of work (a
    // step's cost is one factorisation plus the updates' residuals and solves, alike
    // for both schemes)
    if let Some(reference) =
        s.dt.schemes
            .iter()
            .find(|l| l.scheme == Scheme::Bdf2)
            .and_then(|l| l.omega.richardson)
    {
        let series: Vec<Series> =
            s.dt.schemes
                .iter()
                .map(|l| {
                    let pts = l
                        .runs
                        .iter()
                        .map(|(_, r)| {
                            (
                                r.newton_iterations as f64,
                                ((r.beat.omega - reference) / reference).abs(),
                            )
                        })
                        .filter(|p| p.1 > 0.0)
                        .collect();
                    Series::new(format!("{} omega", scheme_name(l.scheme)), pts)
                })
                .collect();
        let mut c = convergence_chart(
            format!(
                "Settled beat, N_s = {}: frequency error against work (dt ladder)",
                s.dt.ns
            ),
            Axes::LogLog,
            series,
            vec![ReferenceSlope::new(1.0, "work^-1"), ReferenceSlope::new(2.0, "work^-2")],
        );
        c.x_label = "Newton updates over the run".into();
        c.y_label = "|omega - omega(BDF2, dt -> 0)| / omega".into();
        out.push(("study_work.svg", c));
    }

    // ds
    let d = &s.ds;
    let against = |v: &[(usize, f64)], limit: f64| -> Vec<(f64, f64)> {
        v.iter()
            .map(|&(n, x)| (n as f64, ((x - limit) / limit).abs()))
            .collect()
    };
    let omega = series(&d.runs, |r| r.beat.omega);
    let amplitude = series(&d.runs, |r| r.beat.amplitude);
    let (wl, al) = (d.omega_fit.limit(), d.amplitude_fit.limit());
    let row_values = |st: &ConvergenceStudy| -> Vec<(usize, f64)> { st.rows.iter().map(|r| (r.n, r.value)).collect() };
    let mut c = convergence_chart(
        "Settled beat, BDF2: distance from the least-squares ds -> 0 limit against N_s",
        Axes::LogLog,
        vec![
            Series::new("omega", against(&omega, wl)),
            Series::new("tip amplitude", against(&amplitude, al)),
            Series::new("omega, ds^2 removed", against(&row_values(&d.omega_ds2_removed), wl)),
            Series::new(
                "tip amplitude, ds^2 removed",
                against(&row_values(&d.amplitude_ds2_removed), al),
            ),
        ],
        vec![ReferenceSlope::new(1.0, "ds^1"), ReferenceSlope::new(2.0, "ds^2")],
    );
    c.x_label = "N_s (ds = 1/N_s)".into();
    c.y_label = "|v - v_fit(ds = 0)| / v_fit(ds = 0)".into();
    out.push(("study_ds.svg", c));

    // k_s
    let mut c = convergence_chart(
        format!("Settled beat, N_s = {KS_NS}: stretching against the penalty k_s"),
        Axes::LogLog,
        vec![
            Series::new(
                "max |l/ds - 1| over the beat",
                s.ks.rungs.iter().map(|r| (r.ks, r.run.max_strain)).collect(),
            ),
            Series::new(
                "static sigma/(k_s + sigma)",
                s.ks.rungs.iter().map(|r| (r.ks, r.static_strain)).collect(),
            )
            .with_style(SeriesStyle::Line),
        ],
        vec![ReferenceSlope::new(1.0, "1/k_s")],
    );
    c.x_label = "k_s".into();
    c.y_label = "strain".into();
    out.push(("study_ks.svg", c));

    // forward Euler
    let x = &s.explicit;
    let dense: Vec<f64> = (0..=40)
        .map(|k| 12.0 * (320.0f64 / 12.0).powf(k as f64 / 40.0))
        .collect();
    let bending = |n: f64| n.powi(-4) / 8.0;
    let penalty = |n: f64| x.r / (2.0 * x.ks * n * n);
    let mut c = line_chart(
        format!("Forward Euler: largest stable dt (k_s = {:e}, R = {})", x.ks, x.r),
        "N_s (ds = 1/N_s)",
        "largest stable dt",
        Axes::LogLog,
        vec![
            Series::new("bending ds^4/8", dense.iter().map(|&n| (n, bending(n))).collect())
                .with_style(SeriesStyle::Line),
            Series::new(
                "penalty R ds^2/(2 k_s)",
                dense.iter().map(|&n| (n, penalty(n))).collect(),
            )
            .with_style(SeriesStyle::Line),
            Series::new(
                "predicted min of the two",
                dense.iter().map(|&n| (n, bending(n).min(penalty(n)))).collect(),
            )
            .with_style(SeriesStyle::Line),
            Series::new(
                "measured (bisection)",
                x.limits.iter().map(|l| (l.ns as f64, l.measured)).collect(),
            )
            .with_style(SeriesStyle::Markers),
        ],
    );
    c.vlines = vec![(x.crossover_ns, format!("crossover N_s = {:.1}", x.crossover_ns))];
    out.push(("study_explicit.svg", c));

    // amplitude
    let a = &s.amplitude;
    let label = |o: SimulationOptions, x: &AmplitudeScaling| {
        format!("N_s = {}, dt = {:e}: exponent {:.4}", o.ns, o.dt, x.exponent)
    };
    let mut c = convergence_chart(
        "Settled tip amplitude near onset (viscous, BDF2)",
        Axes::LogLog,
        vec![
            Series::new(
                label(amplitude_options(), &a.claims),
                a.claims.runs.iter().map(|r| (r.0, r.1)).collect(),
            ),
            Series::new(
                label(amplitude_options_finer(), &a.finer),
                a.finer.runs.iter().map(|r| (r.0, r.1)).collect(),
            ),
        ],
        vec![ReferenceSlope::new(-0.5, "(sigma/sigma_c - 1)^(1/2)")],
    );
    c.x_label = "sigma/sigma_c - 1".into();
    c.y_label = "tip amplitude".into();
    // The data span less than a decade: tight fixed ranges instead of whole decades.
    c.x_range = Some((0.007, 0.12));
    c.y_range = Some((0.05, 1.0));
    out.push(("study_amplitude.svg", c));
    out
}

/// The report `STUDIES.md`: deterministic apart from its last section (timings).
pub fn markdown(s: &SimulationStudies) -> String {
    let mut md = String::new();
    let w = |md: &mut String, t: &str| {
        md.push_str(t);
        md.push('\n');
    };
    let be = &s.dt.schemes[0];
    let bdf = &s.dt.schemes[1];
    let d = &s.ds;
    let k = &s.ks;
    let x = &s.explicit;
    let a = &s.amplitude;
    let opts = options(DT_NS, DT_BASE, Scheme::Bdf2, KS);

    w(
        &mut md,
        "# Verification studies of the nonlinear simulation (SI Sec. A)\n",
    );
    w(
        &mut md,
        "Generated by `follower verify-sim` (`src/simulate/studies.rs`); the same computations are asserted \
         by `tests/simulation_convergence.rs` (sections 1-3), the unit test of `src/simulate/explicit.rs` (section 4, \
         N_s = 16, 32, 128, 256), `tests/simulation.rs` (sections 5 and 6 at N_s = 20) and the claim \
         `amplitude_scaling` of `claims.rs` (section 6 at N_s = 12). Everything above the last section (timings) regenerates identically.\n",
    );
    let _ = writeln!(
        md,
        "Common setting: the discrete filament of `src/simulate` (SI Sec. A), drag ratio R = {}, full-segment tip \
         control, Newton residual tolerance {:e} of the force scale. The beat studies (1-3) run at sigma = 1.3 sigma0 \
         = {:.6} in a viscous fluid, where the rest state is unstable and the filament settles on a limit cycle \
         (omega ~ 246, tip amplitude ~ 0.5). Each run starts from a state on the cycle (t = {T_SETTLE} from a 0.05 \
         parabola bent without stretching, then on to a tip maximum), runs to t = {RUN} and is measured over \
         {PERIODS} whole periods from the upward zero crossing of the tip's y numbered {} on: omega from the \
         interpolated crossings, the amplitude as half the interpolated peak-to-peak (both on local polynomials, \
         errors O((omega dt)^4)). Every run is checked to be settled (period spread < {SETTLED_PERIOD_SPREAD:e}, \
         amplitude spread < {SETTLED_AMPLITUDE_SPREAD:e}). Errors are by self-convergence (Richardson from \
         successive differences; `follower::study::convergence`), orders fitted over the harness' asymptotic range.\n",
        opts.r,
        opts.newton_tol,
        sigma(),
        SKIP + 1
    );

    // summary
    w(&mut md, "## Summary\n");
    w(
        &mut md,
        "| study | quantity | observed | expected |\n|---|---|---:|---|",
    );
    for l in [be, bdf] {
        let (name, expect) = match l.scheme {
            Scheme::BackwardEuler => ("dt, backward Euler", "1"),
            Scheme::Bdf2 => ("dt, BDF2", "2"),
        };
        for st in [&l.omega, &l.amplitude] {
            let _ = writeln!(
                md,
                "| {name} | {} | order {} | {expect} |",
                st.quantity,
                opt3(st.fitted_order)
            );
        }
    }
    let _ = writeln!(
        md,
        "| ds, BDF2 | omega, N_s = 12..48 | order {} | 2 (pre-asymptotic) |",
        opt3(d.omega_coarse.fitted_order)
    );
    let _ = writeln!(
        md,
        "| ds, BDF2 | omega, ds^2 removed (N_s = 24..128) | order {} | >= 3 for a second-order model; 1 measured: an O(ds) term |",
        opt3(d.omega_ds2_removed.fitted_order)
    );
    let _ = writeln!(
        md,
        "| ds, BDF2 | tip amplitude, ds^2 removed (N_s = 12..128) | order {} | as above |",
        opt3(d.amplitude_ds2_removed.fitted_order)
    );
    let _ = writeln!(
        md,
        "| k_s | max strain over the beat | exponent {} | 1 |",
        opt3(k.strain.fitted_order)
    );
    for &(na, nb, m, p) in [x.exponents.first(), x.exponents.last()].into_iter().flatten() {
        let _ = writeln!(
            md,
            "| forward Euler | dt_max ~ ds^p, N_s = {na} -> {nb} | p = {m:.3} | {p:.3} (predicted) |"
        );
    }
    for c in &s.linear.cases {
        let _ = writeln!(
            md,
            "| linear phase, beta = {}, lambda omega0 = {} | extrapolated eta vs linear analysis | {} relative | < 1e-4 (tested) |",
            c.beta,
            c.lam_w0,
            e3(c.relative_difference)
        );
    }
    let _ = writeln!(
        md,
        "| amplitude near onset, N_s = {} (as claims.rs) | exponent of (sigma - sigma_c) | {:.4} | 1/2 (Hopf normal form) |",
        amplitude_options().ns,
        a.claims.exponent
    );
    let _ = writeln!(
        md,
        "| amplitude near onset, N_s = {} (as tests/simulation.rs) | exponent of (sigma - sigma_c) | {:.4} | 1/2 |\n",
        amplitude_options_finer().ns,
        a.finer.exponent
    );

    // 1. dt
    w(&mut md, "## 1. Time step: backward Euler and BDF2\n");
    let _ = writeln!(
        md,
        "**What.** The observed order in dt of the settled beat's omega and tip amplitude. **How.** N_s = {}, k_s = {KS:e}; \
         every rung starts from the same settled state (BDF2 at dt = {DT_START:e}) and runs to the same time, so the four \
         periods measured are the same four of the beat (to within the phase error) and the spatial error, the same on \
         every rung, cancels in the differences. Ladder dt = {DT_BASE:e}/n, n = {:?}.\n",
        s.dt.ns, DT_LADDER
    );
    w(
        &mut md,
        "| n | dt | omega dt | BE omega | BE amplitude | BDF2 omega | BDF2 amplitude | BDF2 sampled amplitude |\n|---:|---:|---:|---:|---:|---:|---:|---:|",
    );
    for ((n, rb), (_, rd)) in be.runs.iter().zip(&bdf.runs) {
        let dt = DT_BASE / *n as f64;
        let _ = writeln!(
            md,
            "| {n} | {dt:.4e} | {:.2e} | {:.10} | {:.10} | {:.10} | {:.10} | {:.10} |",
            rd.beat.omega * dt,
            rb.beat.omega,
            rb.beat.amplitude,
            rd.beat.omega,
            rd.beat.amplitude,
            rd.beat.sampled_amplitude
        );
    }
    md.push('\n');
    w(&mut md, ORDER_HEAD);
    order_row(&mut md, "BE omega", &be.omega);
    order_row(&mut md, "BE tip amplitude", &be.amplitude);
    order_row(&mut md, "BE sampled tip amplitude", &be.sampled);
    order_row(&mut md, "BDF2 omega", &bdf.omega);
    order_row(&mut md, "BDF2 tip amplitude", &bdf.amplitude);
    order_row(&mut md, "BDF2 sampled tip amplitude", &bdf.sampled);
    md.push('\n');
    for (what, sb, sd) in [
        ("omega", &be.omega, &bdf.omega),
        ("tip amplitude", &be.amplitude, &bdf.amplitude),
    ] {
        if let (Some(vb), Some(ub), Some(vd), Some(ud)) = (sb.richardson, sb.gci, sd.richardson, sd.gci) {
            let _ =
                writeln!(
                md,
                "- dt -> 0 limits of {what}: BE {vb:.10}, BDF2 {vd:.10}; difference {} against the sum of GCIs {}: {}.",
                e3((vb - vd).abs()),
                e3(ub + ud),
                if (vb - vd).abs() <= ub + ud { "consistent" } else { "INCONSISTENT" }
            );
        }
    }
    w(
        &mut md,
        "\n**Interpretation.** Backward Euler is first order and BDF2 second order in dt on both quantities, over the \
         whole ladder (no floor, no pre-asymptotic rungs): the orders of the schemes' global error, which the \
         frequency and amplitude of the limit cycle inherit. Both schemes extrapolate to the same limit, as they \
         must (same spatial model). An O(dt) defect in BDF2 (a lagged drag, a wrong history coefficient) would show \
         as order 1. The sampled amplitude (largest and smallest samples, unrefined) happens to converge at order ~2 \
         for BDF2 as well, but its error, up to A (omega dt)^2/8, jitters with the sampling: it is shown for \
         comparison, not used.\n",
    );
    w(&mut md, "![dt study](study_dt.svg)\n");
    {
        // error ratio BE/BDF2 at the same dt (the same work to within the update counts)
        let by = |sch: Scheme| s.dt.schemes.iter().find(|l| l.scheme == sch);
        let reference = by(Scheme::Bdf2).and_then(|l| l.omega.richardson);
        if let (Some(be), Some(bdf2), Some(r)) = (by(Scheme::BackwardEuler), by(Scheme::Bdf2), reference) {
            let ratios: Vec<String> = be
                .runs
                .iter()
                .zip(&bdf2.runs)
                .map(|((n, a), (_, b))| {
                    format!(
                        "{:.0} at dt = {:.3e} ({} vs {} updates)",
                        ((a.beat.omega - r) / (b.beat.omega - r)).abs(),
                        DT_BASE / *n as f64,
                        a.newton_iterations,
                        b.newton_iterations
                    )
                })
                .collect();
            w(
                &mut md,
                &format!(
                    "Work against precision on the same runs: the frequency error against BDF2's Richardson limit, \
                     against the Newton updates spent (a step costs about the same in both schemes: one band-LU \
                     factorisation and ~3 chord updates). Backward Euler's error over BDF2's at the same dt: {}.\n\n\
                     ![work against precision](study_work.svg)\n",
                    ratios.join(", ")
                ),
            );
        }
    }
    harness_tables(
        &mut md,
        &[&be.omega, &be.amplitude, &bdf.omega, &bdf.amplitude, &bdf.sampled],
    );

    // 2. ds
    w(&mut md, "## 2. Grid: ds = 1/N_s\n");
    let _ = writeln!(
        md,
        "**What.** The observed order in ds of the same quantities. **How.** BDF2 at dt = {:e} (its time error, {} relative \
         in omega at N_s = {DT_NS} by section 1, varies little with N_s and cancels in the differences), k_s = {KS:e}, N_s = {:?}, \
         each run settled from the unstretched parabola. Beside the raw sequences: Richardson's second-order \
         combination on pairs (N_s, 2 N_s), R = (4 v(2N) - v(N))/3, which removes a ds^2 term exactly (a second-order \
         discretisation would leave O(ds^3)), and least-squares polynomials in ds over N_s = 48..256. Relative \
         distances are from the least-squares limit (with the ds term).\n",
        d.dt,
        bdf.runs
            .iter()
            .find(|(n, _)| (DT_BASE / *n as f64 - d.dt).abs() < 1e-12)
            .zip(bdf.omega.richardson)
            .map_or_else(|| "-".into(), |((_, r), l)| e3((r.beat.omega - l) / l)),
        DS_LADDER
    );
    w(
        &mut md,
        "| N_s | omega | (omega - limit)/limit | tip amplitude | (A - limit)/limit | max strain | R omega (ds^2 removed) | R amplitude |\n|---:|---:|---:|---:|---:|---:|---:|---:|",
    );
    let (wl, al) = (d.omega_fit.limit(), d.amplitude_fit.limit());
    let find = |st: &ConvergenceStudy, n: usize| {
        st.rows
            .iter()
            .find(|r| r.n == n)
            .map_or_else(|| "-".into(), |r| format!("{:.10}", r.value))
    };
    for (n, r) in &d.runs {
        let _ = writeln!(
            md,
            "| {n} | {:.10} | {:+.3e} | {:.10} | {:+.3e} | {:.4e} | {} | {} |",
            r.beat.omega,
            (r.beat.omega - wl) / wl,
            r.beat.amplitude,
            (r.beat.amplitude - al) / al,
            r.max_strain,
            find(&d.omega_ds2_removed, *n),
            find(&d.amplitude_ds2_removed, *n)
        );
    }
    md.push('\n');
    w(&mut md, ORDER_HEAD);
    order_row(&mut md, "omega, N_s = 12..48", &d.omega_coarse);
    order_row(&mut md, "omega, N_s = 12..256", &d.omega);
    order_row(&mut md, "tip amplitude, N_s = 12..256", &d.amplitude);
    order_row(&mut md, "omega, ds^2 removed", &d.omega_ds2_removed);
    order_row(&mut md, "tip amplitude, ds^2 removed", &d.amplitude_ds2_removed);
    md.push('\n');
    let local = |st: &ConvergenceStudy| {
        st.rows
            .iter()
            .filter_map(|r| r.order.map(|p| format!("{p:.2}")))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(md, "Local orders of raw omega on N_s = 12..256: {}.\n", local(&d.omega));
    let _ = writeln!(
        md,
        "Successive differences of the raw amplitude: {} (they change sign: no monotone convergence, no order).\n",
        d.amplitude_differences
            .iter()
            .map(|v| format!("{v:+.2e}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    w(&mut md, "| least squares, N_s = 48..256 | rms residual |\n|---|---:|");
    for (name, f) in [
        ("omega", &d.omega_fit),
        ("omega", &d.omega_fit_no_ds),
        ("A", &d.amplitude_fit),
        ("A", &d.amplitude_fit_no_ds),
    ] {
        let _ = writeln!(md, "| `{}` | {} |", f.formula(name), e3(f.rms));
    }
    let zero = |f: &PolyFit| {
        let c = |p: i32| f.terms.iter().find(|t| t.0 == p).map_or(0.0, |t| t.1);
        -c(2) / c(1)
    };
    let (zw, za) = (zero(&d.omega_fit), zero(&d.amplitude_fit));
    let coef = |f: &PolyFit, p: i32| f.terms.iter().find(|t| t.0 == p).map_or(f64::NAN, |t| t.1);
    let _ =
        writeln!(
        md,
        "\n**Interpretation.** On coarse grids (N_s = 12..48) omega converges at order 2, the order of the ds^2 error \
         of the discrete operator, which dominates there. It is pre-asymptotic: an O(ds) term with a small \
         coefficient sits under it. In omega its coefficient ({:+.2}) is ~{:.0} times smaller than the ds^2 one \
         ({:+.0}) and of opposite sign, so the error passes through zero near N_s ~ {zw:.0} and the local orders climb \
         from 2 to ~3 instead of settling; in the amplitude ({:+.3} ds against {:+.2} ds^2) the two cancel near \
         N_s ~ {za:.0}, so the raw ladder is not monotone and has no order. Dropping the ds term from the fits raises \
         the rms residual {:.0}x (omega) and {:.0}x (amplitude), and the Richardson-combined sequences, which would \
         converge at order >= 3 for a second-order discretisation, converge at order 1 for both quantities. The same \
         term is in the linear eigenvalue (see `src/simulate/mod.rs`). Exploratory runs recorded in \
         `tests/simulation_convergence.rs` (not repeated here) find it with either tip control (the half-segment \
         tip has the same limit with a larger ds coefficient) and with isotropic drag (R = 1). **Its source is the \
         SI's clamp** (`src/simulate/mod.rs`): the clamped segment is not pre-compressed like the others, so the \
         curvature at node 1 is too large by 1/(1+e) and the filament acts as if shorter by 2|e| ds; the linear \
         eigenvalue's ds coefficient is 2e d(eta)/dL to 0.2% and scales like 1/k_s. In the amplitude a second O(ds) \
         part is where it is measured: node N sits at the continuum's s = 1 - ds/2. Practically: at the SI's N_s = 100 the frequency is ~{:.1e} and the \
         amplitude ~{:.1e} (relative) from the ds -> 0 limit, and Richardson in ds^2 alone, as the scenes use it, \
         leaves the O(ds) part (amplitude: (R(48) - limit)/limit = {:+.1e}).\n",
        coef(&d.omega_fit, 1),
        (coef(&d.omega_fit, 2) / coef(&d.omega_fit, 1)).abs(),
        coef(&d.omega_fit, 2),
        coef(&d.amplitude_fit, 1),
        coef(&d.amplitude_fit, 2),
        d.omega_fit_no_ds.rms / d.omega_fit.rms,
        d.amplitude_fit_no_ds.rms / d.amplitude_fit.rms,
        ((d.omega_fit.terms.iter().map(|t| t.1 * 0.01f64.powi(t.0)).sum::<f64>() - wl) / wl).abs(),
        ((d.amplitude_fit.terms.iter().map(|t| t.1 * 0.01f64.powi(t.0)).sum::<f64>() - al) / al).abs(),
        d.amplitude_ds2_removed
            .rows
            .iter()
            .find(|r| r.n == 48)
            .map_or(f64::NAN, |r| (r.value - al) / al)
    );
    w(&mut md, "![ds study](study_ds.svg)\n");
    harness_tables(
        &mut md,
        &[
            &d.omega_coarse,
            &d.omega,
            &d.amplitude,
            &d.omega_ds2_removed,
            &d.amplitude_ds2_removed,
        ],
    );

    // 3. k_s
    w(&mut md, "## 3. Penalty: stretching ~ 1/k_s\n");
    let _ = writeln!(
        md,
        "**What.** The largest segment strain max |l/ds - 1| over the settled beat against the stretching penalty \
         k_s. **How.** N_s = {KS_NS}, BDF2, dt = {KS_DT:e}, k_s = {}; fitted as the algebraic order of the strain \
         against the reference 0 with n = k_s. Beside it the static strain of the straight compressed filament, \
         sigma/(k_s + sigma) (uniform tension sigma).\n",
        KS_LADDER.map(|k| format!("{k:e}")).join(", ")
    );
    w(
        &mut md,
        "| k_s | max strain | static sigma/(k_s + sigma) | ratio | omega | tip amplitude |\n|---:|---:|---:|---:|---:|---:|",
    );
    for r in &k.rungs {
        let _ = writeln!(
            md,
            "| {:e} | {:.6e} | {:.6e} | {:.5} | {:.6} | {:.6} |",
            r.ks, r.run.max_strain, r.static_strain, r.ratio, r.run.beat.omega, r.run.beat.amplitude
        );
    }
    md.push('\n');
    w(&mut md, ORDER_HEAD);
    order_row(&mut md, "max strain vs k_s", &k.strain);
    let last = k.rungs.last().expect("four rungs");
    let si = k.rungs.iter().find(|r| r.ks == 1e4).unwrap_or(last);
    let _ = writeln!(
        md,
        "\n**Interpretation.** The strain falls like 1/k_s (exponent {}): as k_s -> infinity the filament tends to \
         the inextensible one, whose tension T is finite, and the strain is T/k_s, with relative corrections O(T/k_s). \
         The beat's maximum exceeds the static strain by a factor {:.3}..{:.3}, independent of k_s from 1e4 on (the \
         drag adds to the tension: the inextensible filament's max |T|/sigma). The penalty also shifts the beat by \
         O(1/k_s): at the SI's k_s = 1e4, omega is {:+.2e} and the amplitude {:+.2e} (relative) from their values at \
         k_s = 1e6 (N_s = {KS_NS}).\n",
        opt3(k.strain.fitted_order),
        k.rungs.iter().map(|r| r.ratio).fold(f64::INFINITY, f64::min),
        k.rungs.iter().map(|r| r.ratio).fold(0.0, f64::max),
        si.run.beat.omega / last.run.beat.omega - 1.0,
        si.run.beat.amplitude / last.run.beat.amplitude - 1.0
    );
    w(&mut md, "![k_s study](study_ks.svg)\n");
    harness_tables(&mut md, &[&k.strain]);

    // 4. forward Euler
    w(&mut md, "## 4. Forward Euler's stability limit\n");
    let _ = writeln!(
        md,
        "**What.** Why the simulation steps implicitly: the largest dt for which forward Euler, \
         X^(n+1) = X^n + dt C^-1 f(X^n), stays bounded, against the stiffest modes' prediction \
         min(ds^4/8, R ds^2/(2 k_s)) (bending: eigenvalue ~16/ds^4 under unit normal drag; the penalty: ~4 k_s/ds^2 \
         under tangential drag R). **How.** `follower::simulate::explicit::stability_limit`: below onset \
         (sigma = 18.85 ~ sigma0/2, so that no physical growth is mistaken for instability), 3000 steps from a 1e-8 \
         perturbation, bounded = growth below 1e6; bisection in log dt to 0.2%. k_s = {:e}, R = {}.\n",
        x.ks, x.r
    );
    w(
        &mut md,
        "| N_s | measured dt_max | ds^4/8 | R ds^2/(2 k_s) | predicted | measured/predicted | bound by |\n|---:|---:|---:|---:|---:|---:|---|",
    );
    for l in &x.limits {
        let ds = 1.0 / l.ns as f64;
        let (b, p) = (ds.powi(4) / 8.0, x.r * ds * ds / (2.0 * x.ks));
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {:.3} | {} |",
            l.ns,
            e3(l.measured),
            e3(b),
            e3(p),
            e3(l.predicted),
            l.measured / l.predicted,
            if p < b { "penalty" } else { "bending" }
        );
    }
    w(
        &mut md,
        "\n| N_s | exponent p of dt_max ~ ds^p, measured | predicted |\n|---|---:|---:|",
    );
    for &(na, nb, m, p) in &x.exponents {
        let _ = writeln!(md, "| {na} -> {nb} | {m:.3} | {p:.3} |");
    }
    let ratios: Vec<f64> = x.limits.iter().map(|l| l.measured / l.predicted).collect();
    let _ = writeln!(
        md,
        "\n**Interpretation.** The limit follows the penalty's R ds^2/(2 k_s) on coarse grids and bending's ds^4/8 on \
         fine ones, crossing over at N_s = sqrt(k_s/R)/2 = {:.1}, and the measured limits lie {:.1}-{:.1}% above the \
         prediction at every N_s, the crossover included (16/ds^4 and 4 k_s/ds^2 are the discrete operators' \
         largest eigenvalues up to lower-order terms). The backward-Euler and BDF2 steps have no such limit: at the SI's \
         N_s = 100 forward Euler would need dt < {} against the SI's dt = 1e-5.\n",
        x.crossover_ns,
        100.0 * (ratios.iter().cloned().fold(f64::INFINITY, f64::min) - 1.0),
        100.0 * (ratios.iter().cloned().fold(0.0, f64::max) - 1.0),
        e3((0.01f64.powi(4) / 8.0).min(x.r * 1e-4 / (2.0 * x.ks)))
    );
    w(&mut md, "![forward Euler](study_explicit.svg)\n");

    // 5. linear phase
    let lo = &s.linear.options;
    w(&mut md, "## 5. Linear phase against the linear analysis\n");
    let _ = writeln!(
        md,
        "**What.** The growth rate and frequency of a 1e-9 perturbation of the straight filament at sigma = 1.3 sigma0 \
         = {:.6}, against the leading eigenvalue of the linear stability analysis (physical viscoelastic eigenvalue). \
         **How.** `follower::simulate::scene::linear_phase_extrapolated`: the eigenvalue fitted on periods 1..5 of the \
         tip (Prony), at N_s = {}, {} and k_s = {:e}, {:e}, extrapolated linearly in 1/k_s and quadratically in ds. \
         Resolution: {}, dt = {:e} (a cheap one, as `tests/simulation.rs`; not the SI's N_s = 100, dt = 1e-5, \
         backward Euler, k_s = 1e4, whose penalty alone shifts eta by ~1e-2). Two fluids: viscous, and beta = 0.5, \
         lambda omega0 = 1.\n",
        s.linear.sigma,
        lo.ns,
        2 * lo.ns,
        lo.ks,
        10.0 * lo.ks,
        scheme_name(lo.scheme),
        lo.dt
    );
    w(
        &mut md,
        "| beta | lambda omega0 | linear analysis eta | simulated, N_s = n, k_s = k | N_s = n, 10k | N_s = 2n, k | N_s = 2n, 10k | extrapolated | relative difference | grid / penalty corrections |\n|---:|---:|---|---|---|---|---|---|---:|---|",
    );
    for c in &s.linear.cases {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} / {} |",
            c.beta,
            c.lam_w0,
            c64(c.linear),
            c64(c.corners[0][0]),
            c64(c.corners[0][1]),
            c64(c.corners[1][0]),
            c64(c.corners[1][1]),
            c64(c.extrapolated),
            e3(c.relative_difference),
            e3(c.grid_correction),
            e3(c.penalty_correction)
        );
    }
    let raw: Vec<String> = s
        .linear
        .cases
        .iter()
        .map(|c| e3((c.corners[1][1] - c.linear).norm() / c.linear.norm()))
        .collect();
    let _ = writeln!(
        md,
        "\n**Interpretation.** Extrapolated, the simulation reproduces the linear eigenvalue to {} (viscous) and {} \
         (viscoelastic), against {} and {} at the finest single run (N_s = {}, k_s = {:e}): the simulation and the \
         linear analysis (the leading eigenvalue of the continuum problem by the Chebyshev method, mapped to the \
         fluid by `Fluid::to_viscoelastic`) agree once the \
         penalty's O(1/k_s) shift and the grid error are removed. What is left includes BDF2's time error at \
         dt = {:e} and the O(ds) term of section 2 (not removed by the ds^2 extrapolation).\n",
        e3(s.linear.cases[0].relative_difference),
        e3(s.linear.cases[1].relative_difference),
        raw[0],
        raw[1],
        2 * lo.ns,
        10.0 * lo.ks,
        lo.dt
    );

    // 6. amplitude
    let (ao, af) = (amplitude_options(), amplitude_options_finer());
    w(&mut md, "## 6. Amplitude near onset\n");
    let _ = writeln!(
        md,
        "**What.** The settled tip amplitude against the distance to onset; the Hopf normal form gives \
         amplitude ~ (sigma - sigma_c)^(1/2) (paper Sec. 4.2). **How.** `follower::simulate::scene::amplitude_scaling`, \
         viscous, k_s = {:e}, BDF2, with sigma_c the discrete model's own onset (the zero of its fitted linear growth \
         rate, interpolated between 0.98 and 1.04 sigma0; the penalty and the grid move it off sigma0); exponent = \
         least-squares slope of ln A against ln(sigma - sigma_c). Two settings: as `claims.rs` runs it (N_s = {}, \
         dt = {:e}, sigma/sigma_c - 1 = {:?}, three periods recorded) and as `tests/simulation.rs` (N_s = {}, \
         dt = {:e}, sigma/sigma_c - 1 = {:?}, four periods).\n",
        ao.ks, ao.ns, ao.dt, AMPLITUDE_EPS, af.ns, af.dt, AMPLITUDE_EPS_FINER
    );
    w(
        &mut md,
        "| N_s | sigma_c | sigma_c/sigma0 | sigma/sigma_c - 1 | tip amplitude | omega |\n|---:|---:|---:|---:|---:|---:|",
    );
    for (o, x) in [(ao, &a.claims), (af, &a.finer)] {
        for r in &x.runs {
            let _ = writeln!(
                md,
                "| {} | {:.6} | {:.6} | {} | {:.6} | {:.6} |",
                o.ns,
                x.sigma_c,
                x.sigma_c / SIGMA0,
                r.0,
                r.1,
                r.2
            );
        }
    }
    let pairs = |x: &AmplitudeScaling| {
        x.runs
            .windows(2)
            .map(|w| format!("{:.4}", (w[1].1 / w[0].1).ln() / (w[1].0 / w[0].0).ln()))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(
        md,
        "\n**Interpretation.** Fitted exponents {:.4} (N_s = {}; pairwise {}) and {:.4} (N_s = {}; pairwise {}): \
         the normal form's 1/2 up to O(sigma - sigma_c) corrections, which make the pairwise exponents fall with \
         the distance from onset. The amplitudes themselves carry the grid error of section 2 (at 1.3 sigma0: a few % \
         at N_s = 12, less at 20); it enters the exponent only through its variation with sigma.\n",
        a.claims.exponent,
        ao.ns,
        pairs(&a.claims),
        a.finer.exponent,
        af.ns,
        pairs(&a.finer)
    );
    w(&mut md, "![amplitude](study_amplitude.svg)\n");

    // timings
    w(&mut md, "## Timings (machine-dependent)\n");
    let _ = writeln!(md, "Machine: {}.\n", s.machine);
    w(&mut md, "| study | wall seconds |\n|---|---:|");
    for (name, t) in &s.seconds {
        let _ = writeln!(md, "| {name} | {t:.1} |");
    }
    let _ = writeln!(md, "| total | {:.1} |", s.seconds.iter().map(|t| t.1).sum::<f64>());
    md
}

/// Writes `STUDIES.md` and the charts into `out`; returns the file names written.
pub fn write(s: &SimulationStudies, out: &Path) -> Result<Vec<String>> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(&out, e))?;
    let mut files = Vec::new();
    for (name, chart) in charts(s) {
        chart.write(&out.join(name))?;
        files.push(name.to_string());
    }
    let path = out.join("STUDIES.md");
    std::fs::write(&path, markdown(s)).map_err(|e| Error::io(&path, e))?;
    files.push("STUDIES.md".into());
    Ok(files)
}
