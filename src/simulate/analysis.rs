//! Measurements on a tip signal: the linear growth rate and frequency (a Prony fit),
//! and the frequency and amplitude of a settled beat (zero crossings).

use crate::problem::{Error, Result};
use num_complex::Complex64 as C64;
use serde::Serialize;

/// A fit of `y(t) = A e^{r t} cos(w t + phi)`, i.e. of the complex pair `eta = r ± i w`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrowthFit {
    /// `r + i w`, `w >= 0`.
    pub eta: C64,
    /// RMS of the linear-prediction residual over RMS of the predicted samples: small
    /// (`<~ 1e-6`) when one complex pair dominates the window.
    pub relative_residual: f64,
    /// Samples in the window.
    pub samples: usize,
    /// The prediction stride (in samples).
    pub stride: usize,
}

fn bad(name: &'static str, value: f64, reason: impl Into<String>) -> Error {
    Error::InvalidParameter {
        name,
        value,
        reason: reason.into(),
    }
}

/// Window `[t_from, t_to]` of a uniformly sampled signal: (first index, samples, spacing).
fn window(times: &[f64], y: &[f64], t_from: f64, t_to: f64) -> Result<(usize, usize, f64)> {
    if times.len() != y.len() {
        return Err(bad(
            "signal length",
            y.len() as f64,
            "times and values differ in length",
        ));
    }
    if !(t_from.is_finite() && t_to.is_finite() && t_to > t_from) {
        return Err(bad("window", t_to - t_from, "need finite t_from < t_to"));
    }
    let idx: Vec<usize> = (0..times.len())
        .filter(|&k| times[k] >= t_from && times[k] <= t_to)
        .collect();
    if idx.len() < 8 {
        return Err(bad(
            "window samples",
            idx.len() as f64,
            "need at least 8 samples in the window",
        ));
    }
    let (i0, n) = (idx[0], idx.len());
    let tau = (times[i0 + n - 1] - times[i0]) / (n - 1) as f64;
    for k in i0..i0 + n - 1 {
        let d = times[k + 1] - times[k];
        if (d - tau).abs() > 1e-6 * tau || !y[k].is_finite() {
            return Err(bad("sampling", d, "the window must be uniformly sampled and finite"));
        }
    }
    Ok((i0, n, tau))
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

/// Equal lengths, >= 8 finite samples, >= 1 period.
fn check_beat_signal(times: &[f64], y: &[f64], periods: usize) -> Result<()> {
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
    Ok(())
}

/// Measures `periods` periods of a uniformly sampled beat, from the upward crossing of
/// `level` numbered `skip` (0-based) to the one numbered `skip + periods`. Within each
/// period the largest and smallest samples are refined by [`refined_extremum`].
pub fn measure_beat(times: &[f64], y: &[f64], level: f64, skip: usize, periods: usize) -> Result<BeatWindow> {
    check_beat_signal(times, y, periods)?;
    let c = upward_crossings(times, y, level);
    if c.len() < skip + periods + 1 {
        return Err(Error::Measurement(format!(
            "the window holds {} upward crossings of the mid level, {} needed (skip {skip}, {periods} periods): \
             the run did not settle into a beat",
            c.len(),
            skip + periods + 1
        )));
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

/// Least-squares Prony fit of order 2 on the uniformly sampled window
/// `[t_from, t_to]`: `y_{k+2s} = c1 y_{k+s} + c0 y_k` over every `k` in the window, whose
/// characteristic roots are `z = e^{eta s tau}`. A pure damped/growing cosine satisfies
/// the recurrence exactly, so the fit is exact up to the other modes left in the window
/// (start it after they have decayed) and needs no envelope or Hilbert transform. The
/// stride `s` is chosen for ~16 predictions per period (from the zero crossings in the
/// window), so the recurrence is well conditioned whatever the sampling rate, and the
/// aliasing limit `w s tau < pi` is far. The data are scaled by their maximum.
pub fn fit_growth(times: &[f64], y: &[f64], t_from: f64, t_to: f64) -> Result<GrowthFit> {
    let (i0, n, tau) = window(times, y, t_from, t_to)?;
    let t = &times[i0..i0 + n];
    let ymax = y[i0..i0 + n].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if ymax == 0.0 {
        return Err(bad("signal", 0.0, "identically zero in the window"));
    }
    let w: Vec<f64> = y[i0..i0 + n].iter().map(|v| v / ymax).collect();
    // zero crossings (both directions) for the stride
    let mut crossings = Vec::new();
    for k in 0..n - 1 {
        if (w[k] < 0.0) != (w[k + 1] < 0.0) {
            crossings.push(t[k] + (t[k + 1] - t[k]) * w[k] / (w[k] - w[k + 1]));
        }
    }
    let stride = if crossings.len() >= 2 {
        let half = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        ((2.0 * half / (16.0 * tau)).round() as usize).max(1)
    } else {
        (n / 8).max(1)
    };
    if n < 2 * stride + 3 {
        return Err(bad("window samples", n as f64, "too short for the fit stride"));
    }
    let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 0..n - 2 * stride {
        let (u0, u1, u2) = (w[k], w[k + stride], w[k + 2 * stride]);
        a11 += u1 * u1;
        a12 += u1 * u0;
        a22 += u0 * u0;
        b1 += u1 * u2;
        b2 += u0 * u2;
    }
    let det = a11 * a22 - a12 * a12;
    if det.abs() <= 1e-14 * (a11 * a22).max(f64::MIN_POSITIVE) {
        return Err(bad(
            "Prony determinant",
            det,
            "singular normal equations (signal too simple?)",
        ));
    }
    let c1 = (b1 * a22 - b2 * a12) / det;
    let c0 = (a11 * b2 - a12 * b1) / det;
    let (mut num, mut den) = (0.0, 0.0);
    for k in 0..n - 2 * stride {
        let r = w[k + 2 * stride] - c1 * w[k + stride] - c0 * w[k];
        num += r * r;
        den += w[k + 2 * stride] * w[k + 2 * stride];
    }
    let disc = C64::new(c1 * c1 + 4.0 * c0, 0.0).sqrt();
    let z1 = 0.5 * (c1 + disc);
    let z2 = 0.5 * (c1 - disc);
    let z = if z1.im.abs() > 0.0 {
        if z1.im > 0.0 {
            z1
        } else {
            z2
        }
    } else if z1.norm() >= z2.norm() {
        z1
    } else {
        z2
    };
    let eta = z.ln() / (stride as f64 * tau);
    Ok(GrowthFit {
        eta: C64::new(eta.re, eta.im.abs()),
        relative_residual: (num / den.max(f64::MIN_POSITIVE)).sqrt(),
        samples: n,
        stride,
    })
}

/// A real exponential `y = A e^{eta t}` fitted on the uniformly sampled window
/// `[t_from, t_to]` by a least-squares line through `ln |y|` (the leading mode when it
/// is real: below the first exceptional point no mode oscillates, so the Prony fit's
/// pair is not there to find). The signal must keep one sign in the window; the
/// residual is the RMS of `y - A e^{eta t}` over the RMS of `y`.
pub fn fit_real_decay(times: &[f64], y: &[f64], t_from: f64, t_to: f64) -> Result<GrowthFit> {
    let (i0, n, _) = window(times, y, t_from, t_to)?;
    let (t, w) = (&times[i0..i0 + n], &y[i0..i0 + n]);
    if !(w.iter().all(|v| *v > 0.0) || w.iter().all(|v| *v < 0.0)) {
        return Err(bad(
            "signal",
            0.0,
            "changes sign (or is zero) in the window: the leading mode is not a real exponential here",
        ));
    }
    let logs: Vec<f64> = w.iter().map(|v| v.abs().ln()).collect();
    let line = crate::stats::line_fit(t, &logs).ok_or_else(|| bad("window samples", n as f64, "no line fits"))?;
    let (num, den) = t.iter().zip(w).fold((0.0, 0.0), |(num, den), (ti, v)| {
        let model = v.signum() * (line.intercept + line.slope * ti).exp();
        (num + (v - model).powi(2), den + v * v)
    });
    Ok(GrowthFit {
        eta: C64::new(line.slope, 0.0),
        relative_residual: (num / den).sqrt(),
        samples: n,
        stride: 1,
    })
}

/// A settled (limit-cycle) beat.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Beat {
    /// Angular frequency `2 pi / <period>`.
    pub omega: f64,
    /// Half the peak-to-peak of the signal over the periods used.
    pub amplitude: f64,
    /// The level the crossings are taken about (`(max + min)/2` of the last half).
    pub mean: f64,
    /// Periods used.
    pub periods: usize,
    /// The relative spread of the individual periods.
    pub period_spread: f64,
    /// The last upward crossing of the mid level (a phase reference).
    pub last_crossing: f64,
}

/// Frequency and amplitude of the last `periods` periods of a beating signal: the
/// upward crossings of its mid level (`(max + min)/2` over the last half of the
/// record, so that a small mean offset does not bias them) and the extrema, both on
/// local interpolating polynomials (`measure_beat`).
pub fn settled_beat(times: &[f64], y: &[f64], periods: usize) -> Result<Beat> {
    check_beat_signal(times, y, periods)?;
    let half = &y[y.len() / 2..];
    let (lo, hi) = half
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let mean = 0.5 * (lo + hi);
    let n = upward_crossings(times, y, mean).len();
    if n < periods + 1 {
        return Err(Error::Measurement(format!(
            "the window holds {n} upward crossings of the mid level, {} needed for {periods} periods: the run did \
             not settle into a beat",
            periods + 1
        )));
    }
    let w = measure_beat(times, y, mean, n - periods - 1, periods)?;
    Ok(Beat {
        omega: w.omega,
        amplitude: w.amplitude,
        mean,
        periods,
        period_spread: w.period_spread,
        last_crossing: w.to,
    })
}

/// The FFT estimate of a beat's angular frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpectralPeak {
    /// Angular frequency of the interpolated peak.
    pub omega: f64,
    /// Half the spacing of the zero-padded frequency grid: a bound on the error of the
    /// interpolated peak for a signal whose fundamental dominates.
    pub resolution: f64,
}

/// Angular frequency of the largest spectral peak of the uniformly sampled window
/// `[t_from, t_to]` (rustfft): the mean removed, a Hann window against leakage, zero
/// padding to 16x the next power of two, and a parabola through the log-magnitudes of
/// the peak bin and its neighbours (exact for a Gaussian lobe, close for Hann's).
/// Independent of the zero crossings: it sees the whole window, not its crossings.
pub fn fft_frequency(times: &[f64], y: &[f64], t_from: f64, t_to: f64) -> Result<SpectralPeak> {
    let (i0, n, tau) = window(times, y, t_from, t_to)?;
    let seg = &y[i0..i0 + n];
    let mean = seg.iter().sum::<f64>() / n as f64;
    let len = 64 * n.next_power_of_two();
    let mut buf: Vec<rustfft::num_complex::Complex<f64>> = vec![rustfft::num_complex::Complex::new(0.0, 0.0); len];
    for (k, v) in seg.iter().enumerate() {
        let hann = 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / (n - 1) as f64).cos();
        buf[k].re = (v - mean) * hann;
    }
    rustfft::FftPlanner::new().plan_fft_forward(len).process(&mut buf);
    let mag: Vec<f64> = buf[..len / 2].iter().map(|z| z.norm()).collect();
    let k = (1..mag.len() - 1)
        .max_by(|&a, &b| mag[a].total_cmp(&mag[b]))
        .expect("padded length >= 16");
    if mag[k] == 0.0 {
        return Err(bad("signal", 0.0, "constant over the window: no spectral peak"));
    }
    let (a, b, c) = (mag[k - 1].ln(), mag[k].ln(), mag[k + 1].ln());
    let shift = 0.5 * (a - c) / (a - 2.0 * b + c);
    let bin = 2.0 * std::f64::consts::PI / (len as f64 * tau);
    Ok(SpectralPeak {
        omega: (k as f64 + shift) * bin,
        resolution: 0.5 * bin,
    })
}

/// `(cross, dot)` of the two segments at each interior node `1 .. N-1`.
fn segment_products(nodes: &[[f64; 2]]) -> impl Iterator<Item = (f64, f64)> + '_ {
    nodes.windows(3).map(|w| {
        let a = [w[1][0] - w[0][0], w[1][1] - w[0][1]];
        let b = [w[2][0] - w[1][0], w[2][1] - w[1][1]];
        (a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1])
    })
}

/// Discrete curvature at the interior nodes `1 .. N-1`: the turning angle between the
/// adjacent segments over `ds` (geometric, so unaffected by the penalty's small stretch,
/// unlike the energy's `c_j/ds^3`).
pub fn curvature(nodes: &[[f64; 2]], ds: f64) -> Vec<f64> {
    segment_products(nodes).map(|(c, d)| c.atan2(d) / ds).collect()
}

/// The SI's discrete curvature (eq. disc_curv, simplified form, as in the bending
/// energy): `kappa_j = (X_j - X_{j-1}) x (X_{j+1} - X_j)/ds^3`, i.e. the turning angle's
/// sine times the two segments' stretch `(1 + e)^2` over `ds`: low by ~`2|e|` in a
/// compressed filament (1.2% at `sigma = 1.3 sigma0`, `k_s = 1e4`).
pub fn curvature_si(nodes: &[[f64; 2]], ds: f64) -> Vec<f64> {
    segment_products(nodes).map(|(c, _)| c / ds.powi(3)).collect()
}

/// The vertex `(offset, value)` of the parabola through `(-1, a), (0, b), (1, c)`.
fn parabola_vertex(a: f64, b: f64, c: f64) -> (f64, f64) {
    let den = a - 2.0 * b + c;
    if den == 0.0 {
        return (0.0, b);
    }
    let x = (0.5 * (a - c) / den).clamp(-1.0, 1.0);
    (x, b + 0.25 * (c - a) * x)
}

/// The largest `|kappa|` over a grid `kappa[time][node]`, refined along time and
/// along arc length by the extremum of the local quartic (`refined_extremum`; a
/// parabola within two samples of an edge). The sampled maximum alone is low by up to
/// `(pi/samples per period)^2/2`, 1.2e-3 at 64 per period.
pub fn peak_of_grid(kappa: &[Vec<f64>]) -> f64 {
    let mut best = (0, 0, 0.0f64);
    for (k, row) in kappa.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            if v.abs() > best.2 {
                best = (k, j, v.abs());
            }
        }
    }
    let (k, j, peak) = best;
    let refine = |line: &[f64], i: usize| -> f64 {
        if i >= 2 && i + 2 < line.len() {
            refined_extremum(line, i, 1.0)
        } else if i >= 1 && i + 1 < line.len() {
            parabola_vertex(line[i - 1], line[i], line[i + 1]).1
        } else {
            line[i]
        }
    };
    let column: Vec<f64> = kappa.iter().map(|r| r[j].abs()).collect();
    let row: Vec<f64> = kappa[k].iter().map(|v| v.abs()).collect();
    peak + (refine(&column, k) - peak) + (refine(&row, j) - peak)
}

/// Shapes at time `t` by 4-point Lagrange interpolation in time of uniformly sampled
/// shapes (error `O(tau^4)`, ~1e-5 of the amplitude at 64 samples per period).
pub fn interpolate_shape(times: &[f64], shapes: &[Vec<[f64; 2]>], t: f64) -> Result<Vec<[f64; 2]>> {
    if times.len() != shapes.len() || times.len() < 4 {
        return Err(bad("shapes", shapes.len() as f64, "need >= 4 shapes with their times"));
    }
    if !(t >= times[1] && t <= times[times.len() - 2]) {
        return Err(bad("snapshot time", t, "outside the interior of the recorded window"));
    }
    let k = times.partition_point(|&s| s <= t).clamp(2, times.len() - 2) - 1;
    let nodes = [times[k - 1], times[k], times[k + 1], times[k + 2]];
    Ok((0..shapes[k].len())
        .map(|node| {
            let at = |d: usize| lagrange(t, &nodes, &[0, 1, 2, 3].map(|m| shapes[k - 1 + m][node][d]));
            [at(0), at(1)]
        })
        .collect())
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
