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
    })
}
