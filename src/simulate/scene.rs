//! The `follower simulate` scene: either the linear phase (a 1e-9 perturbation, the
//! fitted eigenvalue next to the linear analysis) or a settled beat (frequency and
//! tip amplitude next to the linear frequency).

use super::analysis::{fit_growth, settled_beat};
use super::{InitialShape, Simulation, SimulationOptions, Trajectory};
use crate::problem::Result;
use crate::spectrum::serialize_complex;
use crate::viscoelastic::{leading_viscous, Fluid};
use num_complex::Complex64 as C64;
use serde::Serialize;

/// The linear period `2 pi/|Im eta|` and the recording stride that samples it 64
/// times (every step if dt is coarser).
fn period_and_stride(eta: C64, dt: f64) -> (f64, usize) {
    let period = 2.0 * std::f64::consts::PI / eta.im.abs().max(1.0);
    (period, ((period / 64.0) / dt).floor().max(1.0) as usize)
}

/// Most time steps a beat run may take before it is refused (~20 min at N_s = 100).
pub const MAX_BEAT_STEPS: f64 = 5e6;

/// What a simulation measured, with the linear prediction beside it.
#[derive(Debug, Clone, Serialize)]
pub struct SimulationSummary {
    pub sigma: f64,
    pub beta: f64,
    pub lam: f64,
    pub ns: usize,
    pub dt: f64,
    pub ks: f64,
    pub scheme: String,
    pub mode: String,
    /// The linear analysis: the physical viscoelastic eigenvalue of the leading mode.
    #[serde(serialize_with = "serialize_complex")]
    pub linear_eta: C64,
    /// Linear mode: the fitted growth rate + i frequency, its relative difference from
    /// `linear_eta`, and the fit's relative residual.
    #[serde(serialize_with = "serialize_option_complex")]
    pub fitted_eta: Option<C64>,
    pub relative_difference: Option<f64>,
    pub fit_residual: Option<f64>,
    /// Beat mode: emergent angular frequency, tip amplitude, period spread.
    pub omega: Option<f64>,
    pub amplitude: Option<f64>,
    pub period_spread: Option<f64>,
    pub steps: usize,
    pub newton_iterations: usize,
    pub factorisations: usize,
}

fn serialize_option_complex<S: serde::Serializer>(z: &Option<C64>, s: S) -> std::result::Result<S::Ok, S::Error> {
    match z {
        Some(z) => serialize_complex(z, s),
        None => s.serialize_none(),
    }
}

impl SimulationSummary {
    pub fn describe(&self) -> String {
        let head = format!(
            "sigma = {:.6}, beta = {}, lambda = {:.6e}; N_s = {}, dt = {:e}, k_s = {:e}, {}",
            self.sigma, self.beta, self.lam, self.ns, self.dt, self.ks, self.scheme
        );
        let lin = format!(
            "linear analysis: eta = {:.6} {:+.6} i",
            self.linear_eta.re, self.linear_eta.im
        );
        match (self.fitted_eta, self.omega) {
            (Some(e), _) => format!(
                "{head}\n{lin}\nsimulation (linear phase): eta = {:.6} {:+.6} i, relative difference {:.2e} (fit residual {:.1e}); \
                 the penalty shortening ~ sigma/k_s limits the agreement",
                e.re,
                e.im,
                self.relative_difference.unwrap_or(f64::NAN),
                self.fit_residual.unwrap_or(f64::NAN)
            ),
            (None, Some(w)) => format!(
                "{head}\n{lin}\nsimulation (settled beat): omega = {w:.6} (linear {:.6}), tip amplitude {:.6}, period spread {:.1e}",
                self.linear_eta.im,
                self.amplitude.unwrap_or(f64::NAN),
                self.period_spread.unwrap_or(f64::NAN)
            ),
            _ => head,
        }
    }
}

/// A simulation result: the summary and the tip trajectory.
pub struct SceneResult {
    pub summary: SimulationSummary,
    pub trajectory: Trajectory,
}

/// Runs the scene. The time window follows the linear period `2 pi/Im eta`.
pub fn run(sigma: f64, fluid: Fluid, options: SimulationOptions, linear: bool, periods: usize) -> Result<SceneResult> {
    options.validate()?;
    let eta_v = leading_viscous(sigma)?;
    let linear_eta = fluid.to_viscoelastic(eta_v).physical;
    let (period, sample_every) = period_and_stride(linear_eta, options.dt);
    let amplitude = if linear { 1e-9 } else { 1e-3 };
    let mut sim = Simulation::new(sigma, fluid, options, InitialShape::Parabola { amplitude })?;
    let mut summary = SimulationSummary {
        sigma,
        beta: fluid.beta,
        lam: fluid.lambda,
        ns: options.ns,
        dt: options.dt,
        ks: options.ks,
        scheme: format!("{:?}", options.scheme),
        mode: if linear { "linear".into() } else { "beat".into() },
        linear_eta,
        fitted_eta: None,
        relative_difference: None,
        fit_residual: None,
        omega: None,
        amplitude: None,
        period_spread: None,
        steps: 0,
        newton_iterations: 0,
        factorisations: 0,
    };
    let trajectory = if linear {
        // Skip the first period (transient of the parabola), fit the next six.
        let t = sim.run(7.0 * period, sample_every)?;
        // The run's last sample lands on t_end, off the sampling grid: stop the window short of it.
        let fit = fit_growth(&t.times, &t.tip_y(), period, 6.9 * period)?;
        summary.fitted_eta = Some(fit.eta);
        summary.relative_difference = Some((fit.eta - linear_eta).norm() / linear_eta.norm());
        summary.fit_residual = Some(fit.relative_residual);
        t
    } else {
        // Growth from 1e-3 to saturation takes ~ln(1e3)/Re eta; then the recorded periods.
        if linear_eta.re <= 0.0 {
            return Err(crate::problem::Error::InvalidParameter {
                name: "sigma",
                value: sigma,
                reason: format!(
                    "the rest state is linearly stable here (Re eta = {:.4}): there is no beat to settle; use --linear \
                     for the decay rate",
                    linear_eta.re
                ),
            });
        }
        let settle = 7.0 / linear_eta.re;
        let steps = (settle + (periods as f64 + 1.0) * period) / options.dt;
        if steps > MAX_BEAT_STEPS {
            return Err(crate::problem::Error::InvalidParameter {
                name: "dt",
                value: options.dt,
                reason: format!(
                    "settling the beat needs ~{steps:.1e} steps (growth rate {:.3} this close to onset); the limit is \
                     {MAX_BEAT_STEPS:e}: raise dt or move away from onset",
                    linear_eta.re
                ),
            });
        }
        let t = sim.run(settle + (periods as f64 + 1.0) * period, sample_every)?;
        let beat = settled_beat(&t.times, &t.tip_y(), periods)?;
        summary.omega = Some(beat.omega);
        summary.amplitude = Some(beat.amplitude);
        summary.period_spread = Some(beat.period_spread);
        t
    };
    summary.steps = trajectory.steps;
    summary.newton_iterations = trajectory.newton_iterations;
    summary.factorisations = trajectory.factorisations;
    Ok(SceneResult { summary, trajectory })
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
    let eta = fluid.to_viscoelastic(leading_viscous(sigma)?).physical;
    let (period, every) = period_and_stride(eta, options.dt);
    let mut sim = Simulation::new(sigma, fluid, options, InitialShape::Parabola { amplitude: 1e-9 })?;
    let t = sim.run(5.0 * period, every)?;
    Ok(fit_growth(&t.times, &t.tip_y(), period, 4.9 * period)?.eta)
}

/// The linear phase extrapolated to an inextensible, continuous filament: the
/// penalty error is linear in `1/k_s` (shortening ~ sigma/k_s) and the grid error
/// quadratic in `ds`, so two Richardson steps on `k_s = k, 10k` and `N_s = n, 2n`
/// remove both (the time error of BDF2 at the given dt is left, and says so).
pub fn linear_phase_extrapolated(sigma: f64, fluid: Fluid, options: SimulationOptions) -> Result<C64> {
    let at = |ns: usize, ks: f64| linear_phase(sigma, fluid, SimulationOptions { ns, ks, ..options });
    let (n, k) = (options.ns, options.ks);
    let no_penalty = |ns: usize| -> Result<C64> { Ok((10.0 * at(ns, 10.0 * k)? - at(ns, k)?) / 9.0) };
    Ok((4.0 * no_penalty(2 * n)? - no_penalty(n)?) / 3.0)
}

/// The settled beat's shape against the eigenfunction of `L` (Sec. 4.2: near the
/// bifurcation the shape is the eigenfunction, whatever the fluid). The transverse
/// displacement of each node over the last `periods` periods is projected on
/// `e^{-i omega t}` (omega the measured beat frequency); the misfit is
/// `min_alpha ||Y - alpha phi|| / ||Y||` with `phi` the leading eigenfunction at the
/// nodes' material positions.
pub fn shape_misfit(sigma: f64, fluid: Fluid, options: SimulationOptions, periods: usize) -> Result<f64> {
    let options = SimulationOptions {
        store_shapes: true,
        ..options
    };
    let result = run(sigma, fluid, options, false, periods)?;
    let omega = result.summary.omega.expect("beat mode measures omega");
    let t = &result.trajectory;
    let shapes = t.shapes.as_ref().expect("shapes stored");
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
    let s: Vec<f64> = (0..=ns).map(|j| j as f64 / ns as f64).collect();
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
