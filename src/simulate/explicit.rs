//! Where an explicit scheme fails: forward Euler on the viscous discrete filament,
//! `X^{n+1} = X^n + dt C^{-1} f(X^n)` with `C^{-1} = I + (1/R - 1) t t`.
//!
//! Its stability limit is set by the stiffest mode: bending, eigenvalue ~ 16/ds^4 under
//! unit normal drag, gives `dt < ds^4/8`; the stretching penalty, ~ 4 k_s/ds^2 under
//! tangential drag R, gives `dt < R ds^2/(2 k_s)`. At `k_s = 1e4` the penalty binds
//! below `N_s ~ 64` and bending above it: the backward-Euler and BDF2 steps of
//! [`super::Simulation`] have no such limit, which is why the SI's dt = 1e-5 works
//! with N_s = 100 (forward Euler would need dt < 1.25e-9 there).

use super::mechanics::Model;
use super::TipControl;
use crate::problem::{Error, Result};
use serde::Serialize;

/// The measured and predicted stability limits at one resolution.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct StabilityLimit {
    /// Number of segments `N_s`.
    pub ns: usize,
    /// Stretching penalty `k_s`.
    pub ks: f64,
    /// Largest dt (to 0.2%) for which forward Euler stays bounded over the test run.
    pub measured: f64,
    /// `min(ds^4/8, R ds^2/(2 k_s))`.
    pub predicted: f64,
}

/// Does forward Euler at `dt` stay bounded for `steps` steps from a tiny perturbation?
fn stays_bounded(model: &Model, dt: f64, steps: usize) -> bool {
    let n = model.ns;
    let mut x: Vec<[f64; 2]> = (0..=n)
        .map(|j| {
            let s = j as f64 * model.ds;
            [s, if j >= 2 { 1e-8 * s * s } else { 0.0 }]
        })
        .collect();
    let start = 1e-8;
    for _ in 0..steps {
        let f = model.force_density(&x);
        // All velocities from the old positions, then the update.
        let v: Vec<[f64; 2]> = (2..=n).map(|i| model.drag_inverse(&x, i, f[i])).collect();
        for (i, vi) in (2..=n).zip(v) {
            x[i][0] += dt * vi[0];
            x[i][1] += dt * vi[1];
        }
        let dev = x.iter().map(|p| p[1].abs()).fold(0.0, f64::max);
        if !dev.is_finite() || dev > 1e6 * start {
            return false;
        }
    }
    true
}

/// The forward-Euler stability limit at `ns` segments (below onset, sigma = sigma0/2,
/// so that no physical growth is mistaken for instability), by bisection in log dt.
pub fn stability_limit(ns: usize, ks: f64, r: f64) -> Result<StabilityLimit> {
    if !((8..=400).contains(&ns) && ks.is_finite() && ks > 0.0) {
        return Err(Error::InvalidParameter {
            name: "ns",
            value: ns as f64,
            reason: "need 8 <= ns <= 400 and a positive finite k_s".into(),
        });
    }
    let ds = 1.0 / ns as f64;
    let model = Model {
        ns,
        ds,
        ks,
        r,
        sigma: 18.85,
        tip: TipControl::FullSegment,
        load: crate::problem::Load::Tip,
    };
    let predicted = (ds.powi(4) / 8.0).min(r * ds * ds / (2.0 * ks));
    let steps = 3000;
    // An asymmetric bracket, so that no bisection point lands on the prediction itself.
    let (mut lo, mut hi) = (predicted / 17.0, predicted * 23.0);
    if !stays_bounded(&model, lo, steps) || stays_bounded(&model, hi, steps) {
        return Err(Error::NoConvergence {
            what: "bracketing the forward-Euler stability limit".into(),
            iterations: 0,
            residual: f64::NAN,
            start: format!("dt in [{lo:e}, {hi:e}]"),
        });
    }
    while hi / lo > 1.002 {
        let mid = (lo * hi).sqrt();
        if stays_bounded(&model, mid, steps) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(StabilityLimit {
        ns,
        ks,
        measured: lo,
        predicted,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forward_euler_limit_follows_the_penalty_then_bending() {
        // Penalty-bound (R ds^2/(2 k_s)) at small N_s, bending-bound (ds^4/8) at large N_s:
        // measured within a factor 2 of the prediction, and the ds^4 slope at large N_s.
        let r = crate::simulate::DRAG_RATIO_PRINTED;
        let limits: Vec<StabilityLimit> = [16, 32, 128, 256]
            .iter()
            .map(|&n| stability_limit(n, 1e4, r).unwrap())
            .collect();
        for l in &limits {
            let ratio = l.measured / l.predicted;
            assert!(
                (0.5..2.0).contains(&ratio),
                "N_s = {}: measured {:e}, predicted {:e}",
                l.ns,
                l.measured,
                l.predicted
            );
        }
        let slope = (limits[2].measured / limits[3].measured).ln() / 2f64.ln();
        assert!(
            (slope - 4.0).abs() < 0.3,
            "dt_max ~ ds^{slope} between N_s = 128 and 256"
        );
        let slope_small = (limits[0].measured / limits[1].measured).ln() / 2f64.ln();
        assert!(
            (slope_small - 2.0).abs() < 0.3,
            "dt_max ~ ds^{slope_small} between N_s = 16 and 32"
        );
    }
}
