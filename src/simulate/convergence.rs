//! Measurements for convergence studies of the settled beat (`tests/simulation_convergence.rs`).
//!
//! [`settled_beat`](super::settled_beat) takes the frequency from linearly interpolated
//! crossings and the amplitude from the largest and smallest *samples*. Sampled every
//! step, the latter is off by up to `A (omega h)^2 / 8` (`h` the sampling interval),
//! depending on where the samples fall relative to the peak: an `O(dt^2)` error that
//! jitters from one time step to the next, as large as BDF2's truncation error, so it
//! would spoil an observed order. Here crossings and extrema are located on local
//! interpolating polynomials (cubic for crossings, quartic for extrema), whose errors
//! are `O((omega h)^4)` and `O((omega h)^5)`: ~1e-8 relative at 64 samples per period
//! and ~1e-10 at 256 (unit test below; the coarsest time step of the study samples the
//! beat 255 times a period), far below the truncation errors measured.
//!
//! A run ([`run_beat`]) steps the simulation, records the tip's transverse position at
//! every step and the largest segment strain, and measures a fixed number of whole
//! periods counted from a fixed upward crossing after its start, so that runs started
//! from the same state at different time steps are measured over the same stretch of
//! the beat (their windows differ only by the phase error, `O(dt^p)`).

use super::Simulation;
use crate::problem::{Error, Result};

fn bad(name: &'static str, value: f64, reason: impl Into<String>) -> Error {
    Error::InvalidParameter {
        name,
        value,
        reason: reason.into(),
    }
}

/// The Lagrange polynomial through `(nodes[i], values[i])`, evaluated at `u`.
fn lagrange(u: f64, nodes: &[f64], values: &[f64]) -> f64 {
    let mut sum = 0.0;
    for (i, (&xi, &vi)) in nodes.iter().zip(values).enumerate() {
        let mut w = 1.0;
        for (j, &xj) in nodes.iter().enumerate() {
            if j != i {
                w *= (u - xj) / (xi - xj);
            }
        }
        sum += w * vi;
    }
    sum
}

/// Upward crossings of `level` in a uniformly sampled signal, each located as the root
/// of the cubic through the four samples around it (`k-1 .. k+2` for `y_k < level <=
/// y_{k+1}`); crossings without two samples on either side are left out.
pub fn upward_crossings(times: &[f64], y: &[f64], level: f64) -> Vec<f64> {
    let nodes = [-1.0, 0.0, 1.0, 2.0];
    let mut c = Vec::new();
    for k in 1..y.len().saturating_sub(2) {
        if !(y[k] < level && y[k + 1] >= level) {
            continue;
        }
        let v = [y[k - 1] - level, y[k] - level, y[k + 1] - level, y[k + 2] - level];
        // bracketed: p(0) < 0 <= p(1); bisection to round-off
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if lagrange(mid, &nodes, &v) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let u = 0.5 * (lo + hi);
        c.push(times[k] + u * (times[k + 1] - times[k]));
    }
    c
}

/// The extreme value near the sample `k` (a discrete maximum if `sign = 1`, minimum if
/// `-1`): the extremum of the quartic through samples `k-2 .. k+2` on `[-1, 1]`
/// (golden-section search; the quartic is unimodal there for a resolved peak).
fn refined_extremum(y: &[f64], k: usize, sign: f64) -> f64 {
    let nodes = [-2.0, -1.0, 0.0, 1.0, 2.0];
    let v = [
        sign * y[k - 2],
        sign * y[k - 1],
        sign * y[k],
        sign * y[k + 1],
        sign * y[k + 2],
    ];
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (-1.0f64, 1.0f64);
    for _ in 0..80 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if lagrange(c, &nodes, &v) > lagrange(d, &nodes, &v) {
            b = d;
        } else {
            a = c;
        }
    }
    sign * lagrange(0.5 * (a + b), &nodes, &v).max(v[2])
}

/// Frequency and amplitude of `periods` whole periods of a beat.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeatWindow {
    /// `2 pi periods / (c_last - c_first)`, `c` the interpolated upward crossings.
    pub omega: f64,
    /// Mean over the periods of half the interpolated peak-to-peak.
    pub amplitude: f64,
    /// The same from the largest and smallest samples, unrefined (as
    /// [`settled_beat`](super::settled_beat) measures it): for comparison.
    pub sampled_amplitude: f64,
    pub periods: usize,
    /// Largest relative deviation of a single period, and of a single period's
    /// amplitude, from the means (small on a settled beat).
    pub period_spread: f64,
    pub amplitude_spread: f64,
    /// The first and last crossing of the window.
    pub from: f64,
    pub to: f64,
}

/// Measures `periods` periods of a uniformly sampled beat, from the upward crossing of
/// `level` numbered `skip` (0-based) to the one numbered `skip + periods`. Within each
/// period the largest and smallest samples are refined by [`refined_extremum`].
pub fn measure_beat(times: &[f64], y: &[f64], level: f64, skip: usize, periods: usize) -> Result<BeatWindow> {
    if times.len() != y.len() || times.len() < 8 {
        return Err(bad(
            "signal length",
            y.len() as f64,
            "need equal lengths and >= 8 samples",
        ));
    }
    if periods == 0 {
        return Err(bad("periods", 0.0, "at least one period"));
    }
    if y.iter().chain(times).any(|v| !v.is_finite()) {
        return Err(bad("signal", f64::NAN, "non-finite sample"));
    }
    let c = upward_crossings(times, y, level);
    if c.len() < skip + periods + 1 {
        return Err(bad(
            "crossings",
            c.len() as f64,
            format!(
                "need {} upward crossings (skip {skip}, {periods} periods)",
                skip + periods + 1
            ),
        ));
    }
    let c = &c[skip..=skip + periods];
    let period = (c[periods] - c[0]) / periods as f64;
    let period_spread = c
        .windows(2)
        .map(|p| ((p[1] - p[0]) - period).abs() / period)
        .fold(0.0f64, f64::max);
    let mut halves = Vec::with_capacity(periods);
    let mut sampled = 0.0;
    for p in c.windows(2) {
        let inside: Vec<usize> = (0..times.len())
            .filter(|&k| times[k] >= p[0] && times[k] < p[1])
            .collect();
        let (&first, &last) = (
            inside.first().expect("a period spans samples"),
            inside.last().expect("a period spans samples"),
        );
        let kmax = (first..=last)
            .max_by(|&a, &b| y[a].total_cmp(&y[b]))
            .expect("non-empty");
        let kmin = (first..=last)
            .min_by(|&a, &b| y[a].total_cmp(&y[b]))
            .expect("non-empty");
        if kmax < 2 || kmin < 2 || kmax + 2 >= y.len() || kmin + 2 >= y.len() {
            return Err(bad("window", kmax as f64, "an extremum lies at the end of the record"));
        }
        halves.push(0.5 * (refined_extremum(y, kmax, 1.0) - refined_extremum(y, kmin, -1.0)));
        sampled += 0.5 * (y[kmax] - y[kmin]) / periods as f64;
    }
    let amplitude = halves.iter().sum::<f64>() / periods as f64;
    let amplitude_spread = halves
        .iter()
        .map(|a| (a - amplitude).abs() / amplitude.abs())
        .fold(0.0f64, f64::max);
    Ok(BeatWindow {
        omega: 2.0 * std::f64::consts::PI / period,
        amplitude,
        sampled_amplitude: sampled,
        periods,
        period_spread,
        amplitude_spread,
        from: c[0],
        to: c[periods],
    })
}

/// Largest `|segment length / ds - 1|` over the segments (the first one, clamped at
/// length `ds`, included).
pub fn max_strain(nodes: &[[f64; 2]]) -> f64 {
    let ds = 1.0 / (nodes.len() - 1) as f64;
    nodes
        .windows(2)
        .map(|w| ((w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) / ds - 1.0).abs())
        .fold(0.0f64, f64::max)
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
    pub beat: BeatWindow,
    /// Largest `|segment length / ds - 1|` over the nodes at the steps in the window.
    pub max_strain: f64,
    pub steps: usize,
    pub newton_iterations: usize,
}

/// Steps `sim` from its current time to `t_end`, recording the tip's `y` and the largest
/// segment strain at every step, and measures `periods` periods from the upward
/// crossing of 0 numbered `skip` ([`measure_beat`]).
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A symmetric beat with odd harmonics, sampled `per` times a period at an
    /// arbitrary offset: the interpolated measurement is exact to ~(2 pi/per)^4.
    #[test]
    fn interpolated_measurement_recovers_a_sampled_signal() {
        let (w, a) = (246.3f64, 0.5f64);
        let y = |t: f64| a * (w * t + 0.3).sin() + 0.04 * a * (3.0 * w * t + 1.1).sin();
        // exact amplitude: extremum of the continuous signal (dense search)
        let period = 2.0 * std::f64::consts::PI / w;
        let exact = (0..200_000)
            .map(|k| y(k as f64 * period / 200_000.0))
            .fold(0.0f64, f64::max);
        // a non-integer number of samples per period, so the sample phase drifts
        for per in [64.37, 256.9] {
            let h = period / per;
            let times: Vec<f64> = (0..(8.0 * per) as usize).map(|k| 1.234e-4 + k as f64 * h).collect();
            let ys: Vec<f64> = times.iter().map(|&t| y(t)).collect();
            let b = measure_beat(&times, &ys, 0.0, 1, 5).unwrap();
            let plain = super::super::settled_beat(&times, &ys, 5).unwrap();
            println!(
                "{per} samples/period: omega {:.2e}, amplitude {:.2e} (sample-based {:.2e})",
                b.omega / w - 1.0,
                b.amplitude / exact - 1.0,
                plain.amplitude / exact - 1.0
            );
            // interpolation errors: cubic O(h^4) for crossings, quartic O(h^5) for extrema
            let step = 2.0 * std::f64::consts::PI / per;
            assert!((b.omega / w - 1.0).abs() < step.powi(4), "{b:?}");
            assert!((b.amplitude / exact - 1.0).abs() < step.powi(5), "{b:?}");
            assert!(
                b.period_spread < step.powi(4) && b.amplitude_spread < step.powi(5),
                "{b:?}"
            );
        }
    }

    #[test]
    fn strain_of_a_stretched_polygon() {
        let nodes = [[0.0, 0.0], [0.25, 0.0], [0.5, 0.0], [0.75, 0.0], [1.0 + 0.01, 0.0]];
        assert!((max_strain(&nodes) - 0.04).abs() < 1e-12);
    }
}
