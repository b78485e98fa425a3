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
    /// Samples in the window and the prediction stride (in samples).
    pub samples: usize,
    pub stride: usize,
}

fn bad(name: &'static str, value: f64, reason: &str) -> Error {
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

/// Linear interpolated crossings of `y - level` going upwards.
fn up_crossings(times: &[f64], y: &[f64], level: f64) -> Vec<f64> {
    let mut c = Vec::new();
    for k in 0..y.len().saturating_sub(1) {
        let (a, b) = (y[k] - level, y[k + 1] - level);
        if a < 0.0 && b >= 0.0 {
            c.push(times[k] + (times[k + 1] - times[k]) * a / (a - b));
        }
    }
    c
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

/// A settled (limit-cycle) beat.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Beat {
    /// Angular frequency `2 pi / <period>`.
    pub omega: f64,
    /// Half the peak-to-peak of the signal over the periods used.
    pub amplitude: f64,
    /// The level the crossings are taken about (`(max + min)/2` of the last half).
    pub mean: f64,
    /// Periods used, and the relative spread of the individual periods.
    pub periods: usize,
    pub period_spread: f64,
    /// The last upward crossing of the mid level (a phase reference).
    pub last_crossing: f64,
}

/// Frequency and amplitude of the last `periods` periods of a beating signal, from the
/// linearly interpolated upward crossings of its mid level (`(max + min)/2` over the
/// last half of the record, so that a small mean offset does not bias the crossings).
pub fn settled_beat(times: &[f64], y: &[f64], periods: usize) -> Result<Beat> {
    if times.len() != y.len() || times.len() < 4 {
        return Err(bad(
            "signal length",
            y.len() as f64,
            "need equal lengths and >= 4 samples",
        ));
    }
    if periods == 0 {
        return Err(bad("periods", 0.0, "at least one period"));
    }
    if y.iter().chain(times).any(|v| !v.is_finite()) {
        return Err(bad("signal", f64::NAN, "non-finite sample"));
    }
    let half = &y[y.len() / 2..];
    let (lo, hi) = half
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let mean = 0.5 * (lo + hi);
    let c = up_crossings(times, y, mean);
    if c.len() < periods + 1 {
        return Err(bad(
            "crossings",
            c.len() as f64,
            &format!("need {} upward crossings for {periods} periods", periods + 1),
        ));
    }
    let c = &c[c.len() - periods - 1..];
    let period = (c[periods] - c[0]) / periods as f64;
    let spread = c
        .windows(2)
        .map(|p| ((p[1] - p[0]) - period).abs() / period)
        .fold(0.0f64, f64::max);
    let (mut ymin, mut ymax) = (f64::INFINITY, f64::NEG_INFINITY);
    for (k, &tk) in times.iter().enumerate() {
        if tk >= c[0] && tk <= c[periods] {
            ymin = ymin.min(y[k]);
            ymax = ymax.max(y[k]);
        }
    }
    Ok(Beat {
        omega: 2.0 * std::f64::consts::PI / period,
        amplitude: 0.5 * (ymax - ymin),
        mean,
        periods,
        period_spread: spread,
        last_crossing: c[periods],
    })
}

/// The FFT estimate of a beat's angular frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpectralPeak {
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

/// Discrete curvature at the interior nodes `1 .. N-1`: the turning angle between the
/// adjacent segments over `ds` (geometric, so unaffected by the penalty's small stretch,
/// unlike the energy's `c_j/ds^3`).
pub fn curvature(nodes: &[[f64; 2]], ds: f64) -> Vec<f64> {
    nodes
        .windows(3)
        .map(|w| {
            let a = [w[1][0] - w[0][0], w[1][1] - w[0][1]];
            let b = [w[2][0] - w[1][0], w[2][1] - w[1][1]];
            (a[0] * b[1] - a[1] * b[0]).atan2(a[0] * b[0] + a[1] * b[1]) / ds
        })
        .collect()
}

/// The SI's discrete curvature (eq. disc_curv, simplified form, as in the bending
/// energy): `kappa_j = (X_j - X_{j-1}) x (X_{j+1} - X_j)/ds^3`, i.e. the turning angle's
/// sine times the two segments' stretch `(1 + e)^2` over `ds`: low by ~`2|e|` in a
/// compressed filament (1.2% at `sigma = 1.3 sigma0`, `k_s = 1e4`).
pub fn curvature_si(nodes: &[[f64; 2]], ds: f64) -> Vec<f64> {
    nodes
        .windows(3)
        .map(|w| {
            let a = [w[1][0] - w[0][0], w[1][1] - w[0][1]];
            let b = [w[2][0] - w[1][0], w[2][1] - w[1][1]];
            (a[0] * b[1] - a[1] * b[0]) / ds.powi(3)
        })
        .collect()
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

/// The largest `|kappa|` over a grid `kappa[time][node]`, refined by parabolas through
/// the neighbouring samples in time and in arc length (the sampled maximum alone is
/// low by up to `(pi/samples per period)^2/2`, 1e-3 at 64 per period).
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
    let mut refined = peak;
    if k > 0 && k + 1 < kappa.len() {
        refined += parabola_vertex(kappa[k - 1][j].abs(), peak, kappa[k + 1][j].abs()).1 - peak;
    }
    let row = &kappa[k];
    if j > 0 && j + 1 < row.len() {
        refined += parabola_vertex(row[j - 1].abs(), peak, row[j + 1].abs()).1 - peak;
    }
    refined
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
    let idx = [k - 1, k, k + 1, k + 2];
    let weight = |m: usize| -> f64 {
        idx.iter()
            .filter(|&&q| q != idx[m])
            .map(|&q| (t - times[q]) / (times[idx[m]] - times[q]))
            .product()
    };
    let w: Vec<f64> = (0..4).map(weight).collect();
    Ok((0..shapes[k].len())
        .map(|node| {
            let mut p = [0.0; 2];
            for (m, &q) in idx.iter().enumerate() {
                p[0] += w[m] * shapes[q][node][0];
                p[1] += w[m] * shapes[q][node][1];
            }
            p
        })
        .collect())
}
