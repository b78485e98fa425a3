//! Measurements for convergence studies of the settled beat ([`super::studies`], asserted by
//! `tests/simulation_convergence.rs`).
//!
//! The measurements themselves (`measure_beat`: crossings and extrema on local
//! interpolating polynomials) are in the analysis module, shared with the scenes.
//!
//! A run ([`run_beat`]) steps the simulation, records the tip's transverse position at
//! every step and the largest segment strain, and measures a fixed number of whole
//! periods counted from a fixed upward crossing after its start, so that runs started
//! from the same state at different time steps are measured over the same stretch of
//! the beat (their windows differ only by the phase error, `O(dt^p)`).

use super::analysis::{max_strain, measure_beat, BeatWindow};
use super::Simulation;
use crate::problem::{Error, Result};

fn bad(name: &'static str, value: f64, reason: impl Into<String>) -> Error {
    Error::InvalidParameter {
        name,
        value,
        reason: reason.into(),
    }
}

/// The tip's `y`, or an error if the state is not finite (a diverged step must not
/// pass for a measurement).
fn finite_tip(sim: &Simulation) -> Result<f64> {
    if sim.nodes().iter().flatten().all(|v| v.is_finite()) {
        Ok(sim.tip()[1])
    } else {
        Err(Error::NoConvergence {
            what: format!("simulation state at t = {:e} (non-finite nodes)", sim.time()),
            iterations: sim.newton_iterations(),
            residual: f64::NAN,
            start: "the previous steps".into(),
        })
    }
}

/// The initial shape of [`InitialShape::Parabola`](super::InitialShape::Parabola) bent
/// without stretching: the first segment clamped along x with length `ds`, every
/// other segment at the penalty's equilibrium strain `e = -sigma/(k_s + sigma)` and
/// turned to the parabola's slope `2 A z/(1 - ds)`, `z = (s - ds)/(1 - ds)`, at its
/// midpoint. The parabola itself stretches its segments by up to ~`2 A^2`, an axial
/// force ~`2 A^2 k_s` that the first implicit steps must absorb at once (with the
/// Newton iteration of commit c91c1c4 this diverged, silently, to a NaN state at
/// `k_s = 1e5`, `A = 0.05`, `dt = 5e-5`); this start has no axial transient.
pub fn unstretched_parabola(ns: usize, amplitude: f64, sigma: f64, ks: f64) -> Vec<[f64; 2]> {
    let ds = 1.0 / ns as f64;
    let e = -sigma / (ks + sigma);
    let mut nodes = vec![[0.0, 0.0], [ds, 0.0]];
    for j in 1..ns {
        let z = ((j as f64 + 0.5) * ds - ds) / (1.0 - ds);
        let theta = (2.0 * amplitude * z / (1.0 - ds)).atan();
        let l = ds * (1.0 + e);
        let p = nodes[j];
        nodes.push([p[0] + l * theta.cos(), p[1] + l * theta.sin()]);
    }
    nodes
}

/// Steps `sim` for at least `t_settle`, then on to the next maximum of the tip's
/// transverse position, and returns the nodes there: a state on the settled beat at a
/// phase far from the upward crossings of 0 (a quarter period away), so that the
/// crossings counted by [`run_beat`] from it are the same at every time step.
pub fn settle_to_tip_maximum(sim: &mut Simulation, t_settle: f64) -> Result<Vec<[f64; 2]>> {
    let steps = (t_settle / sim.options().dt).ceil() as usize;
    for _ in 0..steps {
        sim.step()?;
    }
    finite_tip(sim)?;
    let limit = (1.0 / sim.options().dt).ceil() as usize + 2;
    let mut prev = sim.nodes().to_vec();
    let mut rising = false;
    for _ in 0..limit {
        let y_prev = prev[prev.len() - 1][1];
        sim.step()?;
        let y = finite_tip(sim)?;
        // `prev` rose above its predecessor and the new state falls below it
        if rising && y < y_prev && y_prev > 0.0 {
            return Ok(prev);
        }
        rising = y > y_prev;
        prev = sim.nodes().to_vec();
    }
    Err(bad(
        "t_settle",
        t_settle,
        "no maximum of the tip position within unit time",
    ))
}

/// A measured run: the beat over its window and the largest segment strain in it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeatRun {
    /// The beat measured over the window.
    pub beat: BeatWindow,
    /// Largest `|segment length / ds - 1|` over the nodes at the steps in the window.
    pub max_strain: f64,
    /// Time steps taken.
    pub steps: usize,
    /// Newton iterations over those steps.
    pub newton_iterations: usize,
}

/// Steps `sim` from its current time to `t_end`, recording the tip's `y` and the largest
/// segment strain at every step, and measures `periods` periods from the upward
/// crossing of 0 numbered `skip` (`measure_beat`).
pub fn run_beat(sim: &mut Simulation, t_end: f64, skip: usize, periods: usize) -> Result<BeatRun> {
    let dt = sim.options().dt;
    let steps = ((t_end - sim.time()) / dt).round();
    if !(steps.is_finite() && steps >= 8.0) {
        return Err(bad("t_end", t_end, "at least 8 steps after the current time"));
    }
    let steps = steps as usize;
    let mut times = Vec::with_capacity(steps + 1);
    let mut y = Vec::with_capacity(steps + 1);
    let mut strain = Vec::with_capacity(steps + 1);
    let record = |sim: &Simulation, times: &mut Vec<f64>, y: &mut Vec<f64>, strain: &mut Vec<f64>| {
        times.push(sim.time());
        y.push(sim.tip()[1]);
        strain.push(max_strain(sim.nodes()));
    };
    record(sim, &mut times, &mut y, &mut strain);
    let mut newton_iterations = 0;
    for _ in 0..steps {
        newton_iterations += sim.step()?;
        finite_tip(sim)?;
        record(sim, &mut times, &mut y, &mut strain);
    }
    let beat = measure_beat(&times, &y, 0.0, skip, periods)?;
    let max_strain = times
        .iter()
        .zip(&strain)
        .filter(|(&t, _)| t >= beat.from && t <= beat.to)
        .map(|(_, &e)| e)
        .fold(0.0f64, f64::max);
    Ok(BeatRun {
        beat,
        max_strain,
        steps,
        newton_iterations,
    })
}
