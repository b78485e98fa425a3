//! The `follower simulate` scene: either the linear phase (a 1e-9 perturbation, the
//! fitted eigenvalue next to the linear analysis) or a settled beat (frequency by zero
//! crossings and by FFT, tip amplitude, peak curvature, 20 shapes over a period and the
//! curvature kymograph, next to the linear frequency).

use super::analysis::{
    curvature, curvature_si, fft_frequency, fit_growth, fit_real_decay, interpolate_shape, max_strain, peak_of_grid,
    settled_beat,
};
use super::{InitialShape, Simulation, SimulationOptions, Trajectory};
use crate::budget::{Progress, Silent};
use crate::problem::{Error, Problem, Result};
use crate::spectrum::serialize_complex;
use crate::viscoelastic::{leading_viscous, leading_viscous_for, Fluid};
use num_complex::Complex64 as C64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Samples recorded per linear period.
pub const SAMPLES_PER_PERIOD: f64 = 64.0;

/// The linear period `2 pi/|Im eta|` and the recording stride that samples it
/// [`SAMPLES_PER_PERIOD`] times (every step if dt is coarser).
fn period_and_stride(eta: C64, dt: f64) -> (f64, usize) {
    // A real eigenvalue has no period: its time scale is 2 pi e-folding times.
    let rate = if eta.im != 0.0 { eta.im.abs() } else { eta.re.abs() };
    let period = 2.0 * PI / rate.max(1.0);
    (period, ((period / SAMPLES_PER_PERIOD) / dt).floor().max(1.0) as usize)
}

/// Fewest time steps per period of the linear beat a run accepts: coarser steps
/// cannot resolve the oscillation (the dt study runs at 250 to 4000 per period).
pub const MIN_STEPS_PER_PERIOD: f64 = 16.0;

/// Segment-steps (time steps times N_s; a step's band LU and chord updates are linear
/// in N_s) per second on this project's machine: backward Euler at sigma = 50 ran 35,113
/// steps in 3.35 s at N_s = 100 and in 13.5 s at N_s = 400 (the machine shared with
/// other builds; `cargo bench --bench simulate` measures it idle, up to twice as fast).
pub const SEGMENT_STEPS_PER_SECOND: f64 = 1e6;

/// Refuses a run of `steps` time steps past the options' [`crate::budget::TimeLimit`]
/// (estimated at [`SEGMENT_STEPS_PER_SECOND`]), naming N_s when it is above the SI's 100
/// and the time step otherwise.
fn check_work(options: &SimulationOptions, steps: f64, what: &str) -> Result<()> {
    let (ns, dt) = (options.ns, options.dt);
    let work = steps * ns as f64;
    let (flag, value) = if ns > 100 { ("ns", ns as f64) } else { ("dt", dt) };
    options.time_limit.check(
        work / SEGMENT_STEPS_PER_SECOND,
        flag,
        value,
        &format!("{what} needs ~{steps:.1e} steps at N_s = {ns} ({work:.1e} segment-steps)"),
        "raise --dt, lower --ns or --periods, or move away from onset",
    )
}

/// A beat is settled when, over the recorded window, the periods agree to
/// [`SETTLED_PERIOD_SPREAD`] and the tip amplitudes of the window's two halves to
/// [`SETTLED_AMPLITUDE_DRIFT`]; otherwise the window is recorded again, at most
/// [`SETTLE_ATTEMPTS`] times.
pub const SETTLED_PERIOD_SPREAD: f64 = 5e-3;
/// Largest relative change of the tip amplitude between the window's halves of a settled beat.
pub const SETTLED_AMPLITUDE_DRIFT: f64 = 1e-3;
/// Most recordings of the window before a beat is reported unsettled.
pub const SETTLE_ATTEMPTS: usize = 6;

/// Snapshots of the shape per period.
pub const SNAPSHOTS: usize = 20;

/// What a simulation measured, with the linear prediction beside it.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SimulationSummary {
    /// The filament's base and load (written only when not the paper's, so the
    /// committed sweeps round-trip; `follower simulate --json` always names it).
    #[serde(default, skip_serializing_if = "super::is_paper")]
    pub problem: Problem,
    /// Follower force `sigma`.
    pub sigma: f64,
    /// Viscosity ratio `beta`.
    pub beta: f64,
    /// Relaxation time `lambda` (dimensionless).
    pub lam: f64,
    /// Number of segments `N_s`.
    pub ns: usize,
    /// Time step (dimensionless).
    pub dt: f64,
    /// Stretching penalty `k_s`.
    pub ks: f64,
    /// Time-stepping scheme (`be`, `bdf2`).
    pub scheme: String,
    /// `linear` (growth from a small perturbation) or `beat` (the settled limit cycle).
    pub mode: String,
    /// The linear stability analysis: the physical viscoelastic eigenvalue of the leading mode.
    #[serde(
        serialize_with = "serialize_complex",
        deserialize_with = "crate::spectrum::deserialize_complex"
    )]
    pub lsa_eta: C64,
    /// Linear mode: the measured growth rate + i angular frequency (Prony fit of the
    /// tip's transverse displacement).
    #[serde(
        serialize_with = "serialize_option_complex",
        deserialize_with = "crate::spectrum::deserialize_option_complex"
    )]
    pub linear_eta: Option<C64>,
    /// Linear mode: `|linear_eta - lsa_eta|/|lsa_eta|`.
    pub relative_difference: Option<f64>,
    /// Linear mode: the Prony fit's relative residual ([`super::GrowthFit`]).
    pub fit_residual: Option<f64>,
    /// Beat mode: whether the beat settled ([`SETTLED_PERIOD_SPREAD`], [`SETTLED_AMPLITUDE_DRIFT`]).
    pub settled: bool,
    /// Beat mode: why it did not settle.
    pub unsettled_reason: Option<String>,
    /// Angular frequency from the interpolated upward zero crossings of the tip's
    /// transverse displacement (null unless settled).
    pub frequency: Option<f64>,
    /// The angular frequency of the FFT peak of the same window.
    pub frequency_fft: Option<f64>,
    /// Its resolution bound ([`super::SpectralPeak::resolution`]).
    pub frequency_fft_resolution: Option<f64>,
    /// Half the peak-to-peak transverse tip displacement (units of L).
    pub tip_amplitude: Option<f64>,
    /// Largest |curvature| (units of 1/L, turning angle per ds) over the window.
    pub max_curvature: Option<f64>,
    /// The same with the SI's discrete curvature `(X_j - X_{j-1}) x (X_{j+1} - X_j)/ds^3` (eq. disc_curv).
    pub max_curvature_si: Option<f64>,
    /// Largest relative deviation of a period from the mean.
    pub period_spread: Option<f64>,
    /// The relative change of the amplitude between the window's halves.
    pub amplitude_drift: Option<f64>,
    /// Largest segment strain `|l/ds - 1|` over the window (the penalty's O(sigma/k_s)).
    pub max_strain: Option<f64>,
    /// Time steps taken.
    pub steps: usize,
    /// Newton iterations over the run.
    pub newton_iterations: usize,
    /// Jacobian factorisations over the run.
    pub factorisations: usize,
    /// Wall time of the run (s); the only field that varies between runs.
    pub seconds: f64,
}

fn serialize_option_complex<S: serde::Serializer>(z: &Option<C64>, s: S) -> std::result::Result<S::Ok, S::Error> {
    match z {
        Some(z) => serialize_complex(z, s),
        None => s.serialize_none(),
    }
}

impl SimulationSummary {
    /// The summary in a few lines of text (the CLI's output).
    pub fn describe(&self) -> String {
        let problem = if self.problem.is_paper() {
            String::new()
        } else {
            format!("{}: ", self.problem.label())
        };
        let head = format!(
            "{problem}sigma = {:.6}, beta = {}, lambda = {:.6e}; N_s = {}, dt = {:e}, k_s = {:e}, {}; {} steps in {:.2} s",
            self.sigma, self.beta, self.lam, self.ns, self.dt, self.ks, self.scheme, self.steps, self.seconds
        );
        let lin = format!(
            "linear analysis: eta = {:.6} {:+.6} i",
            self.lsa_eta.re, self.lsa_eta.im
        );
        if let Some(e) = self.linear_eta {
            return format!(
                "{head}\n{lin}\nsimulation (linear phase): eta = {:.6} {:+.6} i, relative difference {:.2e} (fit residual {:.1e}); \
                 the penalty shortening ~ sigma/k_s limits the agreement",
                e.re,
                e.im,
                self.relative_difference.unwrap_or(f64::NAN),
                self.fit_residual.unwrap_or(f64::NAN)
            );
        }
        match (self.frequency, &self.unsettled_reason) {
            (Some(w), _) => format!(
                "{head}\n{lin}\nsimulation (settled beat): omega = {w:.6} by zero crossings, {:.6} +- {:.1e} by FFT \
                 (linear {:.6}); tip amplitude {:.6}; max curvature {:.4} (SI's discrete form {:.4}); period spread {:.1e}, amplitude drift {:.1e}, \
                 max strain {:.1e}",
                self.frequency_fft.unwrap_or(f64::NAN),
                self.frequency_fft_resolution.unwrap_or(f64::NAN),
                self.lsa_eta.im,
                self.tip_amplitude.unwrap_or(f64::NAN),
                self.max_curvature.unwrap_or(f64::NAN),
                self.max_curvature_si.unwrap_or(f64::NAN),
                self.period_spread.unwrap_or(f64::NAN),
                self.amplitude_drift.unwrap_or(f64::NAN),
                self.max_strain.unwrap_or(f64::NAN)
            ),
            (None, Some(why)) => format!("{head}\n{lin}\nsimulation: NOT SETTLED ({why}); no frequency is reported"),
            _ => head,
        }
    }
}

/// One period of the settled beat: shapes at phases `m/20` after an upward zero
/// crossing of the tip, and the curvature kymograph.
#[derive(Debug, Clone, Serialize)]
pub struct BeatShapes {
    /// `(phase in [0, 1), nodes)` per snapshot, interpolated in time.
    pub snapshots: Vec<(f64, Vec<[f64; 2]>)>,
    /// Kymograph over the last two periods: its times (rows).
    pub kymograph_times: Vec<f64>,
    /// The interior nodes' arc lengths (columns, units of L).
    pub kymograph_s: Vec<f64>,
    /// The curvature divided by its largest |value| there, `kymograph[row][column]`.
    pub kymograph: Vec<Vec<f64>>,
}

/// A simulation result: the summary, the tip trajectory, and (a settled beat) its shapes.
pub struct SceneResult {
    /// What was measured.
    pub summary: SimulationSummary,
    /// The tip trajectory of the whole run.
    pub trajectory: Trajectory,
    /// A settled beat's shapes and kymograph.
    pub shapes: Option<BeatShapes>,
    /// The settled recorded window, with full shapes.
    pub window: Option<Trajectory>,
}

fn bad(name: &'static str, value: f64, reason: String) -> Error {
    Error::InvalidParameter { name, value, reason }
}

/// What one recorded window of a beat measured.
struct Window {
    beat: super::Beat,
    drift: f64,
}

fn measure_window(rec: &Trajectory, periods: usize) -> Result<Window> {
    let y = rec.tip_y();
    let beat = settled_beat(&rec.times, &y, periods)?;
    let period = 2.0 * PI / beat.omega;
    let t0 = beat.last_crossing - periods as f64 * period;
    let half = |a: f64, b: f64| {
        let (lo, hi) = rec
            .times
            .iter()
            .zip(&y)
            .filter(|(t, _)| **t >= a && **t <= b)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (_, v)| {
                (lo.min(*v), hi.max(*v))
            });
        0.5 * (hi - lo)
    };
    let mid = t0 + (periods / 2) as f64 * period;
    let (a1, a2) = (half(t0, mid), half(mid, beat.last_crossing));
    Ok(Window {
        beat,
        drift: (a2 - a1).abs() / a2.max(f64::MIN_POSITIVE),
    })
}

/// Shapes and kymograph of the last period(s) of a settled, recorded window.
fn beat_shapes(rec: &Trajectory, beat: &super::Beat, ds: f64) -> Result<(BeatShapes, [f64; 2], f64)> {
    let shapes = rec.shapes.as_ref().expect("the window records shapes");
    let period = 2.0 * PI / beat.omega;
    let t0 = beat.last_crossing - period;
    let snapshots = (0..SNAPSHOTS)
        .map(|m| {
            let phase = m as f64 / SNAPSHOTS as f64;
            Ok((phase, interpolate_shape(&rec.times, shapes, t0 + phase * period)?))
        })
        .collect::<Result<Vec<_>>>()?;
    let window_start = beat.last_crossing - beat.periods as f64 * period;
    let mut kymo_rows = Vec::new();
    let mut all_rows = Vec::new();
    let mut all_rows_si = Vec::new();
    let mut strain = 0.0f64;
    for (t, shape) in rec.times.iter().zip(shapes) {
        if *t < window_start || *t > beat.last_crossing {
            continue;
        }
        let k = curvature(shape, ds);
        strain = strain.max(max_strain(shape));
        if *t >= beat.last_crossing - 2.0 * period {
            kymo_rows.push((*t, k.clone()));
        }
        all_rows.push(k);
        all_rows_si.push(curvature_si(shape, ds));
    }
    let peak = [peak_of_grid(&all_rows), peak_of_grid(&all_rows_si)];
    let kymo_peak = kymo_rows
        .iter()
        .flat_map(|(_, r)| r.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let n_interior = shapes[0].len() - 2;
    Ok((
        BeatShapes {
            snapshots,
            kymograph_times: kymo_rows.iter().map(|r| r.0).collect(),
            // interior node j at the continuum s = (j - 1/2) ds (parent module)
            kymograph_s: (1..=n_interior).map(|j| (j as f64 - 0.5) * ds).collect(),
            kymograph: kymo_rows
                .into_iter()
                .map(|(_, r)| r.into_iter().map(|v| v / kymo_peak).collect())
                .collect(),
        },
        peak,
        strain,
    ))
}

/// Runs the scene. The time window follows the linear period `2 pi/Im eta`. A beat
/// grows from a 1e-3 parabola for `7/Re eta`, then windows of `periods + 1.5` linear
/// periods are recorded until one is settled (at most [`SETTLE_ATTEMPTS`]).
pub fn run(sigma: f64, fluid: Fluid, options: SimulationOptions, linear: bool, periods: usize) -> Result<SceneResult> {
    run_observed(sigma, fluid, options, linear, periods, &Silent)
}

/// [`run`], reporting its time steps to `progress` (the plan grows with each window
/// recorded again).
pub fn run_observed(
    sigma: f64,
    fluid: Fluid,
    options: SimulationOptions,
    linear: bool,
    periods: usize,
    progress: &dyn Progress,
) -> Result<SceneResult> {
    let clock = std::time::Instant::now();
    options.validate()?;
    if !linear && periods < 2 {
        return Err(bad(
            "periods",
            periods as f64,
            "a settled beat needs at least 2 recorded periods (the two halves are compared)".into(),
        ));
    }
    let eta_v = leading_viscous_for(options.problem, sigma)?;
    let lsa_eta = fluid.to_viscoelastic(eta_v).physical;
    let (period, sample_every) = period_and_stride(lsa_eta, options.dt);
    if options.dt > period / MIN_STEPS_PER_PERIOD {
        return Err(bad(
            "dt",
            options.dt,
            format!(
                "must resolve the linear beat: at most its period 2 pi/omega = {:.4e} over {MIN_STEPS_PER_PERIOD}",
                period
            ),
        ));
    }
    let amplitude = if linear { 1e-9 } else { 1e-3 };
    let mut sim = Simulation::new(sigma, fluid, options, InitialShape::Parabola { amplitude })?;
    let mut summary = SimulationSummary {
        problem: options.problem,
        sigma,
        beta: fluid.beta,
        lam: fluid.lambda,
        ns: options.ns,
        dt: options.dt,
        ks: options.ks,
        scheme: options.scheme.name().into(),
        mode: if linear { "linear".into() } else { "beat".into() },
        lsa_eta,
        linear_eta: None,
        relative_difference: None,
        fit_residual: None,
        settled: false,
        unsettled_reason: None,
        frequency: None,
        frequency_fft: None,
        frequency_fft_resolution: None,
        tip_amplitude: None,
        max_curvature: None,
        max_curvature_si: None,
        period_spread: None,
        amplitude_drift: None,
        max_strain: None,
        steps: 0,
        newton_iterations: 0,
        factorisations: 0,
        seconds: 0.0,
    };
    let (trajectory, shapes, window) = if linear {
        (
            record_linear_phase(&mut sim, period, sample_every, &mut summary, progress)?,
            None,
            None,
        )
    } else {
        beat_phase(&mut sim, period, sample_every, periods, &mut summary, progress)?
    };
    summary.steps = trajectory.steps;
    summary.newton_iterations = trajectory.newton_iterations;
    summary.factorisations = trajectory.factorisations;
    summary.seconds = clock.elapsed().as_secs_f64();
    Ok(SceneResult {
        summary,
        trajectory,
        shapes,
        window,
    })
}

/// The linear phase: skip the first period (the transient of the parabola), fit the
/// growth of the next six to a damped oscillation; a real leading eigenvalue is fitted
/// as a real decay ([`record_real_decay`]).
fn record_linear_phase(
    sim: &mut Simulation,
    period: f64,
    sample_every: usize,
    summary: &mut SimulationSummary,
    progress: &dyn Progress,
) -> Result<Trajectory> {
    if summary.lsa_eta.im == 0.0 {
        return record_real_decay(sim, summary, progress);
    }
    check_work(&sim.options, 7.0 * period / summary.dt, "the linear phase (7 periods)")?;
    progress.plan((7.0 * period / summary.dt).round() as u64);
    let t = sim.run_observed(7.0 * period, sample_every, progress)?;
    // The run's last sample lands on t_end, off the sampling grid: stop the window short of it.
    let fit = fit_growth(&t.times, &t.tip_y(), period, 6.9 * period)?;
    summary.linear_eta = Some(fit.eta);
    summary.relative_difference = Some((fit.eta - summary.lsa_eta).norm() / summary.lsa_eta.norm());
    summary.fit_residual = Some(fit.relative_residual);
    Ok(t)
}

/// The linear phase of a real leading eigenvalue `eta_1`: wait until every other mode
/// has fallen 1e-6 below it (`ln 1e6 / gap`, the gap to the next mode of the linear
/// analysis: the next viscous eigenvalue and the additional roots of eq. ve_eig_val),
/// then fit a real exponential over two e-folding times of `eta_1`.
fn record_real_decay(
    sim: &mut Simulation,
    summary: &mut SimulationSummary,
    progress: &dyn Progress,
) -> Result<Trajectory> {
    let (eta1, dt) = (summary.lsa_eta, summary.dt);
    let fluid = Fluid::new(summary.beta, summary.lam)?;
    let viscous = crate::methods::MethodKind::Cheb
        .build_for(summary.problem, None, sim.options.time_limit)?
        .spectrum(summary.sigma, 2)?
        .eigenvalues;
    let others: Vec<C64> = viscous
        .iter()
        .enumerate()
        .flat_map(|(k, eta_v)| {
            let r = fluid.to_viscoelastic(*eta_v);
            let physical = (k > 0).then_some(r.physical);
            physical.into_iter().chain(r.second)
        })
        .collect();
    let gap = others.iter().map(|z| eta1.re - z.re).fold(f64::INFINITY, f64::min);
    if gap.is_nan() || gap <= 0.0 {
        return Err(bad(
            "sigma",
            summary.sigma,
            format!(
                "the leading eigenvalue {:.4} is not separated from the next mode (gap {gap:.3e})",
                eta1.re
            ),
        ));
    }
    let t_from = 1e6f64.ln() / gap;
    let t_to = t_from + 2.0 / eta1.re.abs();
    check_work(
        &sim.options,
        t_to / dt,
        &format!("the real decay's window (to t = {t_to:.3e})"),
    )?;
    progress.plan((t_to / dt).round() as u64);
    let sample_every = (((t_to - t_from) / 256.0) / dt).floor().max(1.0) as usize;
    let t = sim.run_observed(t_to, sample_every, progress)?;
    // The run's last sample lands on t_end, off the sampling grid: stop the window short of it.
    let fit = fit_real_decay(&t.times, &t.tip_y(), t_from, t_to - 1.5 * sample_every as f64 * dt)?;
    summary.linear_eta = Some(fit.eta);
    summary.relative_difference = Some((fit.eta - eta1).norm() / eta1.norm());
    summary.fit_residual = Some(fit.relative_residual);
    Ok(t)
}

/// The settled beat: grow from 1e-3 to saturation, then record windows of `periods`
/// periods until one is settled ([`SETTLE_ATTEMPTS`] at most), and measure it.
fn beat_phase(
    sim: &mut Simulation,
    period: f64,
    sample_every: usize,
    periods: usize,
    summary: &mut SimulationSummary,
    progress: &dyn Progress,
) -> Result<(Trajectory, Option<BeatShapes>, Option<Trajectory>)> {
    let (sigma, lsa_eta, dt) = (summary.sigma, summary.lsa_eta, summary.dt);
    if lsa_eta.re <= 0.0 {
        return Err(bad(
            "sigma",
            sigma,
            format!(
                "the rest state is linearly stable here (Re eta = {:.4}): there is no beat to settle; use --linear \
                 for the decay rate",
                lsa_eta.re
            ),
        ));
    }
    // Growth from 1e-3 to saturation takes ~ln(1e3)/Re eta; then the recorded windows.
    let settle = 7.0 / lsa_eta.re;
    let window = (periods as f64 + 1.5) * period;
    let what = format!(
        "settling the beat (growth rate {:.3}) and recording {periods} periods",
        lsa_eta.re
    );
    check_work(&sim.options, (settle + window) / dt, &what)?;
    progress.plan((settle / dt).round() as u64);
    sim.record_shapes(false);
    let mut t = sim.run_observed(settle, sample_every, progress)?;
    for attempt in 1..=SETTLE_ATTEMPTS {
        sim.record_shapes(true);
        progress.plan(((sim.time() + window) / dt).round() as u64);
        let rec = sim.run_observed(sim.time() + window, sample_every, progress)?;
        let w = measure_window(&rec, periods)?;
        summary.period_spread = Some(w.beat.period_spread);
        summary.amplitude_drift = Some(w.drift);
        if w.beat.period_spread <= SETTLED_PERIOD_SPREAD && w.drift <= SETTLED_AMPLITUDE_DRIFT {
            let shapes = record_settled_beat(&rec, &w, periods, summary)?;
            let settled = rec.clone();
            let mut rec = rec;
            rec.shapes = None;
            t.append(rec);
            return Ok((t, Some(shapes), Some(settled)));
        }
        if attempt == SETTLE_ATTEMPTS {
            summary.unsettled_reason = Some(format!(
                "after {attempt} windows of {periods} periods: period spread {:.1e} (limit {SETTLED_PERIOD_SPREAD:e}), \
                 amplitude drift {:.1e} (limit {SETTLED_AMPLITUDE_DRIFT:e})",
                w.beat.period_spread, w.drift
            ));
        }
        let mut rec = rec;
        rec.shapes = None;
        t.append(rec);
    }
    Ok((t, None, None))
}

/// The measurements of a settled window into the summary: frequency by crossings and
/// by the FFT peak, amplitude, peak curvature and strain; returns the beat's shapes.
fn record_settled_beat(
    rec: &Trajectory,
    w: &Window,
    periods: usize,
    summary: &mut SimulationSummary,
) -> Result<BeatShapes> {
    let p = 2.0 * PI / w.beat.omega;
    let fft = fft_frequency(
        &rec.times,
        &rec.tip_y(),
        w.beat.last_crossing - periods as f64 * p,
        w.beat.last_crossing,
    )?;
    let (beat_shapes, peak, strain) = beat_shapes(rec, &w.beat, 1.0 / summary.ns as f64)?;
    summary.settled = true;
    summary.frequency = Some(w.beat.omega);
    summary.frequency_fft = Some(fft.omega);
    summary.frequency_fft_resolution = Some(fft.resolution);
    summary.tip_amplitude = Some(w.beat.amplitude);
    summary.max_curvature = Some(peak[0]);
    summary.max_curvature_si = Some(peak[1]);
    summary.max_strain = Some(strain);
    Ok(beat_shapes)
}

/// Near-onset scaling of the settled beat (Sec. 4.2: the amplitude of a Hopf
/// bifurcation grows like `(sigma - sigma_c)^(1/2)`).
#[derive(Debug, Clone, Serialize)]
pub struct AmplitudeScaling {
    /// The discrete model's own onset: the zero of the fitted linear growth rate,
    /// interpolated between two forces around sigma0 (the penalty moves it off sigma0).
    pub sigma_c: f64,
    /// `(sigma/sigma_c - 1, tip amplitude, beat frequency)` per run.
    pub runs: Vec<(f64, f64, f64)>,
    /// Least-squares slope of ln amplitude against ln(sigma - sigma_c).
    pub exponent: f64,
}

/// Settled amplitudes at `sigma_c (1 + eps)` for each `eps`; each run starts near its
/// expected amplitude to shorten the approach to the limit cycle.
pub fn amplitude_scaling(
    fluid: Fluid,
    options: SimulationOptions,
    eps: &[f64],
    periods: usize,
) -> Result<AmplitudeScaling> {
    options.validate()?;
    let sigma0 = crate::viscoelastic::ViscousCritical::from_references()?.sigma0;
    if !options.problem.is_paper() {
        return Err(options
            .problem
            .unsupported("the amplitude scaling (about the paper's sigma0)"));
    }
    let growth = |sigma: f64| -> Result<f64> {
        let eta = fluid.to_viscoelastic(leading_viscous(sigma)?).physical;
        let (period, every) = period_and_stride(eta, options.dt);
        let mut sim = Simulation::new(sigma, fluid, options, InitialShape::Parabola { amplitude: 1e-9 })?;
        let t = sim.run(5.0 * period, every)?;
        Ok(fit_growth(&t.times, &t.tip_y(), period, 4.9 * period)?.eta.re)
    };
    let (s1, s2) = (0.98 * sigma0, 1.04 * sigma0);
    let (g1, g2) = (growth(s1)?, growth(s2)?);
    let sigma_c = s1 - g1 * (s2 - s1) / (g2 - g1);
    let mut runs = Vec::new();
    for &e in eps {
        let sigma = sigma_c * (1.0 + e);
        let eta = fluid.to_viscoelastic(leading_viscous(sigma)?).physical;
        let (period, every) = period_and_stride(eta, options.dt);
        let mut sim = Simulation::new(
            sigma,
            fluid,
            options,
            InitialShape::Parabola {
                amplitude: (1.5 * e.sqrt()).min(0.4),
            },
        )?;
        // Relaxation to the limit cycle at rate ~2r, r the discrete model's own linear
        // growth rate (interpolated; the continuum's can still be negative here): six
        // e-folds, then the record.
        let r = (g2 - g1) / (s2 - s1) * (sigma - sigma_c);
        let settle = 3.0 / r;
        let t = sim.run(settle + (periods as f64 + 1.0) * period, every)?;
        let beat = settled_beat(&t.times, &t.tip_y(), periods)?;
        runs.push((e, beat.amplitude, beat.omega));
    }
    let pts: Vec<(f64, f64)> = runs.iter().map(|r| ((r.0 * sigma_c).ln(), r.1.ln())).collect();
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let exponent =
        pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>() / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    Ok(AmplitudeScaling {
        sigma_c,
        runs,
        exponent,
    })
}

/// The linear-phase eigenvalue of the simulation at one resolution (a 1e-9
/// perturbation, fitted on periods 1 to 5).
pub fn linear_phase(sigma: f64, fluid: Fluid, options: SimulationOptions) -> Result<C64> {
    let eta = fluid
        .to_viscoelastic(leading_viscous_for(options.problem, sigma)?)
        .physical;
    let (period, every) = period_and_stride(eta, options.dt);
    let mut sim = Simulation::new(sigma, fluid, options, InitialShape::Parabola { amplitude: 1e-9 })?;
    let t = sim.run(5.0 * period, every)?;
    Ok(fit_growth(&t.times, &t.tip_y(), period, 4.9 * period)?.eta)
}

/// Richardson extrapolation to an inextensible (`k_s -> infinity`), continuous
/// (`ds -> 0`) filament from `q[i][j]` computed at `N_s = n 2^i`, `k_s = k 10^j`: the
/// penalty error is linear in `1/k_s` (shortening ~ sigma/k_s) and the grid error
/// quadratic in `ds`. Returns the extrapolated value and the two corrections
/// (grid, penalty) it applied, a measure of its error (the time error is left).
pub fn extrapolate_ns_ks<T>(q: [[T; 2]; 2]) -> (T, [T; 2])
where
    T: Copy + std::ops::Sub<Output = T> + std::ops::Mul<f64, Output = T> + std::ops::Div<f64, Output = T>,
{
    let no_penalty = |row: [T; 2]| (row[1] * 10.0 - row[0]) / 9.0;
    let (coarse, fine) = (no_penalty(q[0]), no_penalty(q[1]));
    let value = (fine * 4.0 - coarse) / 3.0;
    (value, [value - fine, fine - q[1][0]])
}

/// The linear phase extrapolated by [`extrapolate_ns_ks`] from `N_s = n, 2n` and
/// `k_s = k, 10k` (the time error of BDF2 at the given dt is left, and says so).
pub fn linear_phase_extrapolated(sigma: f64, fluid: Fluid, options: SimulationOptions) -> Result<C64> {
    let at = |i: usize, j: usize| {
        let (ns, ks) = (options.ns << i, options.ks * 10f64.powi(j as i32));
        linear_phase(sigma, fluid, SimulationOptions { ns, ks, ..options })
    };
    Ok(extrapolate_ns_ks([[at(0, 0)?, at(0, 1)?], [at(1, 0)?, at(1, 1)?]]).0)
}

/// The settled beat's shape against the eigenfunction of `L` (Sec. 4.2: near the
/// bifurcation the shape is the eigenfunction, whatever the fluid). The transverse
/// displacement of each node over the last `periods` periods is projected on
/// `e^{-i omega t}` (omega the measured beat frequency); the misfit is
/// `min_alpha ||Y - alpha phi|| / ||Y||` with `phi` the leading eigenfunction at the
/// nodes' continuum positions `(j - 1/2) ds` (fitted, see the parent module; `j ds`
/// would add an O(ds) misfit of its own).
pub fn shape_misfit(sigma: f64, fluid: Fluid, options: SimulationOptions, periods: usize) -> Result<f64> {
    if !options.problem.is_paper() {
        return Err(options
            .problem
            .unsupported("the shape comparison (the paper's eigenfunction)"));
    }
    let result = run(sigma, fluid, options, false, periods)?;
    let (Some(omega), Some(t)) = (result.summary.frequency, result.window.as_ref()) else {
        return Err(crate::problem::no_convergence(
            "simulate: settled beat for the shape comparison",
            SETTLE_ATTEMPTS,
            result.summary.amplitude_drift.unwrap_or(f64::NAN),
            result.summary.unsettled_reason.unwrap_or_default(),
        ));
    };
    let shapes = t.shapes.as_ref().expect("the settled window records shapes");
    let t_end = *t.times.last().expect("non-empty");
    let window = periods as f64 * 2.0 * std::f64::consts::PI / omega;
    let ns = options.ns;
    let mut amplitude = vec![C64::new(0.0, 0.0); ns + 1];
    for (k, (&time, shape)) in t.times.iter().zip(shapes).enumerate().skip(1) {
        if time < t_end - window || k + 1 == t.times.len() {
            continue;
        }
        let phase = C64::from_polar(1.0, -omega * time);
        for (a, node) in amplitude.iter_mut().zip(shape) {
            *a += node[1] * phase;
        }
    }
    // node j sits at the continuum's s = (j - 1/2) ds (the clamp at the clamped
    // segment's midpoint; node 0 at the clamp itself, where phi = 0 as y_0 = 0)
    let s: Vec<f64> = (0..=ns).map(|j| (j as f64 - 0.5).max(0.0) / ns as f64).collect();
    let phi = crate::methods::shooting::characteristic::eigenfunction(leading_viscous(sigma)?, sigma, &s)?;
    let dot = |u: &[C64], v: &[C64]| -> C64 { u.iter().zip(v).map(|(a, b)| a.conj() * b).sum() };
    let alpha = dot(&phi, &amplitude) / dot(&phi, &phi);
    let residual: f64 = amplitude
        .iter()
        .zip(&phi)
        .map(|(y, p)| (y - alpha * p).norm_sqr())
        .sum::<f64>()
        .sqrt();
    let norm: f64 = amplitude.iter().map(|y| y.norm_sqr()).sum::<f64>().sqrt();
    Ok(residual / norm)
}
