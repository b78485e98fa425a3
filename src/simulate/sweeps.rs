//! The paper's simulation scenes, each run beside the linear analysis and in parallel
//! over the cores (rayon):
//! - Fig. fig_shapes: `beta = 0.5`, `sigma/sigma0 = 1.3`, a sweep over `lambda omega0`
//!   (frequency against the linear prediction, tip amplitude), and at the highlighted
//!   `lambda omega0 = 0, 0.75, 3.5` the shapes, the curvature kymograph and the peak
//!   curvature, the latter also extrapolated to an inextensible, continuous filament;
//! - Fig. fig_vcc and SI Fig. fig_vcc_simlsa: `sigma/sigma0 = 1.5`, `k_b/L^4 = 0.25`,
//!   `c = 0-80` ppm through the concentration model of [`crate::experiments`].
//!
//! # Resolution (the coarsest that settles each scene's question)
//! The claims these sweeps settle are about differences of 2-20% (simulation against
//! linear analysis, trends over lambda omega0 or c). `follower sweep-sim` defaults to
//! `N_s = 40`, BDF2, `dt = 5e-5`, `k_s = 1e4`: measured at beta = 0.5, lambda omega0 =
//! 3.5, the time error of BDF2 at dt = 5e-5 is 2.5e-4 relative in the frequency (1e-3
//! at 1e-4, 6e-5 at 2.5e-5), the grid error at N_s = 40 ~0.2% (N_s = 80, 160 move the
//! frequency by +0.12%, +0.02%) and the penalty's ~0.3% (k_s = 1e4 to 1e5). The
//! printed peak curvatures (three digits) need more: the highlights are extrapolated in
//! `ds^2` and `1/k_s` from `N_s = 80, 160`, `k_s = 1e4, 1e5` ([`extrapolated_beat`]).

use super::scene::{self, extrapolate_ns_ks, BeatShapes, SimulationSummary};
use super::SimulationOptions;
use crate::experiments::{Prediction, Rheology};
use crate::problem::{Error, Result};
use crate::viscoelastic::{leading_viscous, Fluid, ViscousBranch, ViscousCritical};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// One run of a sweep: its parameters, the linear analysis and what the simulation measured.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SweepPoint {
    /// The swept parameter (`lambda omega0`, or `c` in ppm).
    pub x: f64,
    /// Viscosity ratio `beta`.
    pub beta: f64,
    /// Relaxation time `lambda` (dimensionless).
    pub lam: f64,
    /// Linear analysis at this force: `Im eta_ve` of the leading mode.
    pub lsa_frequency: f64,
    /// Linear analysis: whether that mode grows (`Re eta_ve > 0`).
    pub lsa_unstable: bool,
    /// The simulation; `None` where the linear analysis says the rest state is stable
    /// (nothing to settle), with the reason in `note`.
    pub simulation: Option<SimulationSummary>,
    /// Why there is no simulation.
    pub note: Option<String>,
}

/// A highlighted run of Fig. fig_shapes: at the sweep's resolution (with shapes and
/// kymograph), and extrapolated to `k_s -> infinity`, `ds -> 0`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Highlight {
    /// `lambda omega0` of the run.
    pub lam_w0: f64,
    /// The run at the sweep's resolution.
    pub at_resolution: SimulationSummary,
    /// Its settled beat's shapes and kymograph (not written to JSON).
    #[serde(skip)]
    pub shapes: Option<BeatShapes>,
    /// The beat extrapolated to `k_s -> infinity`, `ds -> 0`.
    pub extrapolated: Option<ExtrapolatedBeat>,
    /// The same run at the SI's defaults (`N_s = 100`, backward Euler, `dt = 1e-5`, `k_s = 1e4`).
    pub at_si_defaults: Option<SimulationSummary>,
}

/// Beat measurements extrapolated by [`extrapolate_ns_ks`] from four runs. The
/// frequency is extrapolated as it is; the amplitude and the curvatures through their
/// squares: near a Hopf point the squared amplitude is linear in the distance to the
/// discrete model's onset, which moves like `ds^2` and `1/k_s`, whereas the amplitude
/// has a square-root singularity there (at `lambda omega0 = 0.75`, 0.2% above the
/// inextensible onset, the amplitude itself is far from linear in `1/k_s`; its square
/// is linear from `k_s = 1e4`, measured: ratios 10.4, 10.1 over `k_s = 1e4 ... 1e7`).
/// Away from onset both forms are smooth and agree.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ExtrapolatedBeat {
    /// `(quantity, extrapolated value, grid correction, penalty correction)`, the
    /// corrections in the quantity's own units (for squared ones, the value's change).
    pub quantities: Vec<(String, f64, f64, f64)>,
    /// The four runs: `(N_s, k_s, summary)`.
    pub runs: Vec<(usize, f64, SimulationSummary)>,
}

impl ExtrapolatedBeat {
    /// `(extrapolated value, grid correction, penalty correction)` of the quantity `name`.
    pub fn get(&self, name: &str) -> Option<(f64, f64, f64)> {
        self.quantities.iter().find(|q| q.0 == name).map(|q| (q.1, q.2, q.3))
    }
}

/// The highlighted `lambda omega0` of Fig. fig_shapes.
pub const SHAPES_HIGHLIGHTS: [f64; 3] = [0.0, 0.75, 3.5];

/// Fig. fig_shapes.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ShapesScene {
    /// Viscosity ratio `beta`.
    pub beta: f64,
    /// The follower force over `sigma0`.
    pub sigma_over_sigma0: f64,
    /// The discretisation of every run.
    pub options: SimulationOptions,
    /// Periods measured per run.
    pub periods: usize,
    /// The sweep in `lambda omega0`.
    pub sweep: Vec<SweepPoint>,
    /// The highlighted runs ([`SHAPES_HIGHLIGHTS`]).
    pub highlights: Vec<Highlight>,
}

/// Fig. fig_vcc / fig_vcc_simlsa: the simulation and the linear analysis per concentration.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct VccScene {
    /// The follower force over `sigma0`.
    pub sigma_over_sigma0: f64,
    /// The assumed `k_b/L^4` that turns `tau(c)` into `lambda(c)` (Sec. 4.3).
    pub kb_over_l4: f64,
    /// The discretisation of every run.
    pub options: SimulationOptions,
    /// Periods measured per run.
    pub periods: usize,
    /// The rheology fits of SI Sec. B.
    pub rheology: Rheology,
    /// One point per concentration.
    pub points: Vec<VccPoint>,
}

/// One concentration of [`VccScene`]: the run, the linear prediction, and the simulation's ratios.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct VccPoint {
    /// The run (`x` is the concentration `c`, ppm).
    pub run: SweepPoint,
    /// The linear analysis' prediction at this concentration.
    pub lsa: Prediction,
    /// Simulation: `omega(c)/omega(0)` (dimensional, Fig. fig_vcc(a)).
    pub omega_ratio: Option<f64>,
    /// Simulation: `omega_ve/omega_N` at the same viscosity (Fig. fig_vcc(b)).
    pub ve_over_newtonian: Option<f64>,
    /// Simulation: `De = lambda omega_ve` (Fig. fig_vcc(b)).
    pub de: Option<f64>,
}

fn one_run(
    sigma: f64,
    fluid: Fluid,
    x: f64,
    options: SimulationOptions,
    periods: usize,
) -> Result<(SweepPoint, Option<BeatShapes>)> {
    let eta = fluid.to_viscoelastic(leading_viscous(sigma)?).physical;
    let mut point = SweepPoint {
        x,
        beta: fluid.beta,
        lam: fluid.lambda,
        lsa_frequency: eta.im,
        lsa_unstable: eta.re > 0.0,
        simulation: None,
        note: None,
    };
    if eta.re <= 0.0 {
        point.note = Some(format!(
            "linearly stable (Re eta = {:.4}): the filament stays at rest",
            eta.re
        ));
        return Ok((point, None));
    }
    let result = scene::run(sigma, fluid, options, false, periods)?;
    point.simulation = Some(result.summary);
    Ok((point, result.shapes))
}

/// Runs jobs in parallel, calling `progress` after each; the first error wins.
fn parallel<J: Sync, T: Send>(
    jobs: &[J],
    progress: &(dyn Fn() + Sync),
    f: impl Fn(&J) -> Result<T> + Sync,
) -> Result<Vec<T>> {
    jobs.par_iter()
        .map(|j| {
            let r = f(j);
            progress();
            r
        })
        .collect()
}

/// The runs of [`extrapolate_ns_ks`] from `options`: `(N_s, k_s)` for `N_s = n, 2n`, `k_s = k, 10k`.
fn extrapolation_grid(options: SimulationOptions) -> [SimulationOptions; 4] {
    [(0usize, 0i32), (0, 1), (1, 0), (1, 1)].map(|(i, j)| SimulationOptions {
        ns: options.ns << i,
        ks: options.ks * 10f64.powi(j),
        ..options
    })
}

/// Extrapolates frequency, amplitude and peak curvatures from the four runs of
/// [`extrapolation_grid`] (in its order).
fn extrapolate_runs(runs: Vec<(usize, f64, SimulationSummary)>) -> Result<ExtrapolatedBeat> {
    let names = ["frequency", "tip_amplitude", "max_curvature", "max_curvature_si"];
    let mut quantities = Vec::new();
    for name in names {
        let value = |s: &SimulationSummary| -> Result<f64> {
            let v = match name {
                "frequency" => s.frequency,
                "tip_amplitude" => s.tip_amplitude,
                "max_curvature" => s.max_curvature,
                _ => s.max_curvature_si,
            };
            v.ok_or_else(|| {
                crate::problem::no_convergence(
                    "simulate: settled beat for the extrapolation",
                    scene::SETTLE_ATTEMPTS,
                    s.amplitude_drift.unwrap_or(f64::NAN),
                    s.unsettled_reason.clone().unwrap_or_default(),
                )
            })
        };
        let squared = name != "frequency";
        let f = |s: &SimulationSummary| -> Result<f64> { Ok(if squared { value(s)?.powi(2) } else { value(s)? }) };
        let q = [[f(&runs[0].2)?, f(&runs[1].2)?], [f(&runs[2].2)?, f(&runs[3].2)?]];
        let (v, [grid, penalty]) = extrapolate_ns_ks(q);
        if squared {
            if v < 0.0 {
                return Err(Error::InvalidParameter {
                    name: "resolution",
                    value: runs[0].0 as f64,
                    reason: format!("the extrapolated square of {name} is negative ({v:.3e}): the runs are not in the asymptotic range (onset too close for this N_s, k_s)"),
                });
            }
            let root = v.sqrt();
            let fine = (v - grid).max(0.0).sqrt();
            let finest = (v - grid - penalty).max(0.0).sqrt();
            quantities.push((name.to_string(), root, root - fine, fine - finest));
        } else {
            quantities.push((name.to_string(), v, grid, penalty));
        }
    }
    Ok(ExtrapolatedBeat { quantities, runs })
}

/// A beat extrapolated to `k_s -> infinity`, `ds -> 0` from four runs (in parallel).
pub fn extrapolated_beat(
    sigma: f64,
    fluid: Fluid,
    options: SimulationOptions,
    periods: usize,
    progress: &(dyn Fn() + Sync),
) -> Result<ExtrapolatedBeat> {
    let runs = parallel(&extrapolation_grid(options), progress, |o| {
        Ok((o.ns, o.ks, scene::run(sigma, fluid, *o, false, periods)?.summary))
    })?;
    extrapolate_runs(runs)
}

/// Fig. fig_shapes at `options`: the sweep over `lam_w0s` (the highlights included, so
/// their shapes come from the same runs), and with `extrapolate_from = Some(n)` the
/// highlights extrapolated from `N_s = n, 2n`, `k_s = k, 10k` (four more runs each) and
/// run once at the SI's defaults.
pub fn shapes_scene(
    options: SimulationOptions,
    periods: usize,
    lam_w0s: &[f64],
    extrapolate_from: Option<usize>,
    progress: &(dyn Fn() + Sync),
) -> Result<ShapesScene> {
    let (beta, ratio) = (0.5, 1.3);
    let c = ViscousCritical::from_references()?;
    let sigma = ratio * c.sigma0;
    let mut xs: Vec<f64> = lam_w0s.iter().chain(&SHAPES_HIGHLIGHTS).copied().collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    for &x in &xs {
        if !(x.is_finite() && x >= 0.0) {
            return Err(Error::InvalidParameter {
                name: "lam-w0",
                value: x,
                reason: "lambda omega0 must be finite and >= 0".into(),
            });
        }
    }
    let runs = parallel(&xs, progress, |&x| {
        one_run(sigma, Fluid::new(beta, x / c.omega0)?, x, options, periods)
    })?;
    // The highlights' extra runs, all in one parallel batch: the extrapolation grid
    // and the SI's own defaults (N_s = 100, BE, dt = 1e-5, k_s = 1e4).
    let extra: Vec<(f64, Option<usize>, SimulationOptions)> = if let Some(ns) = extrapolate_from {
        SHAPES_HIGHLIGHTS
            .iter()
            .flat_map(|&x| {
                let grid = extrapolation_grid(SimulationOptions { ns, ..options })
                    .into_iter()
                    .enumerate()
                    .map(move |(k, o)| (x, Some(k), o));
                grid.chain(std::iter::once((x, None, SimulationOptions::default())))
            })
            .collect()
    } else {
        Vec::new()
    };
    let extra_runs = parallel(&extra, progress, |&(x, _, o)| {
        Ok(scene::run(sigma, Fluid::new(beta, x / c.omega0)?, o, false, periods)?.summary)
    })?;
    let mut highlights = Vec::new();
    let mut sweep = Vec::new();
    for (point, shapes) in runs {
        if SHAPES_HIGHLIGHTS.contains(&point.x) {
            let mine = || extra.iter().zip(&extra_runs).filter(|(e, _)| e.0 == point.x);
            let grid: Vec<(usize, f64, SimulationSummary)> = mine()
                .filter(|(e, _)| e.1.is_some())
                .map(|(e, r)| (e.2.ns, e.2.ks, r.clone()))
                .collect();
            highlights.push(Highlight {
                lam_w0: point.x,
                at_resolution: point.simulation.clone().ok_or_else(|| Error::InvalidParameter {
                    name: "lam-w0",
                    value: point.x,
                    reason: "a highlighted run of Fig. fig_shapes is linearly stable".into(),
                })?,
                shapes,
                extrapolated: if extrapolate_from.is_some() {
                    Some(extrapolate_runs(grid)?)
                } else {
                    None
                },
                at_si_defaults: mine().find(|(e, _)| e.1.is_none()).map(|(_, r)| r.clone()),
            });
        }
        sweep.push(point);
    }
    Ok(ShapesScene {
        beta,
        sigma_over_sigma0: ratio,
        options,
        periods,
        sweep,
        highlights,
    })
}

/// Fig. fig_vcc at `options` for the concentrations `cs` (ppm).
pub fn vcc_scene(
    options: SimulationOptions,
    periods: usize,
    cs: &[f64],
    progress: &(dyn Fn() + Sync),
) -> Result<VccScene> {
    let (ratio, kb) = (1.5, 0.25);
    let rheology = Rheology::default();
    let branch = ViscousBranch::default_branch()?;
    let sigma = ratio * branch.critical.sigma0;
    let lsa: Vec<Prediction> = cs
        .iter()
        .map(|&c| rheology.predict(&branch, c, kb, ratio))
        .collect::<Result<_>>()?;
    if !cs.contains(&0.0) {
        return Err(Error::InvalidParameter {
            name: "c",
            value: cs.first().copied().unwrap_or(f64::NAN),
            reason: "the concentrations must include c = 0 (the ratios are relative to it)".into(),
        });
    }
    let runs = parallel(&lsa, progress, |p| {
        Ok(one_run(sigma, Fluid::new(p.beta, p.lam)?, p.c, options, periods)?.0)
    })?;
    let omega0 = runs
        .iter()
        .find(|r| r.x == 0.0)
        .and_then(|r| r.simulation.as_ref().and_then(|s| s.frequency));
    let points = runs
        .into_iter()
        .zip(lsa)
        .map(|(run, lsa)| {
            let w = run.simulation.as_ref().and_then(|s| s.frequency);
            let ratio = w.zip(omega0).map(|(w, w0)| w / w0);
            VccPoint {
                omega_ratio: ratio.map(|r| r * lsa.beta),
                ve_over_newtonian: ratio,
                de: w.map(|w| run.lam * w),
                run,
                lsa,
            }
        })
        .collect();
    Ok(VccScene {
        sigma_over_sigma0: ratio,
        kb_over_l4: kb,
        options,
        periods,
        rheology,
        points,
    })
}
