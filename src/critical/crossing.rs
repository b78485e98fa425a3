//! Real crossings: a real eigenvalue passing through `eta = 0` as sigma grows
//! (divergence, static buckling), the third kind of critical point beside Hopf
//! and exceptional points.
//!
//! The defining equation depends on the base:
//! - **clamped**: `D(0, sigma) = 0`, and `d eta/d sigma = -D_sigma / D_eta` there;
//! - **pinned**: the rigid rotation makes `eta = 0` a root at every sigma,
//!   `D(eta, sigma) = eta g(eta, sigma)`, so the crossing is a zero of
//!   `g(0, sigma) = D_eta(0, sigma)`; the crossing eigenvalue's slope is
//!   `-g_sigma / g_eta = -2 D_eta_sigma / D_eta_eta` (the rigid one stays at 0).
//!
//! A method with a characteristic function (shooting) solves these on `D` directly.
//! A matrix method tracks `f(sigma)`, the sum of the real parts of the eigenvalues
//! nearest 0 (one for a clamped base, two for a pinned one: the crossing eigenvalue
//! and the rigid mode, whose sum is smooth through the crossing even where the two
//! cannot be told apart), and finds its zero on the scan's bracket.

use super::{Event, RealCrossing};
use crate::methods::{Characteristic, Method};
use crate::problem::{no_convergence, validate_sigma, Problem, Result};
use crate::roots::illinois;
use num_complex::Complex64 as C64;

/// The real crossing in `bracket` (a sign change of the crossing eigenvalue seen by
/// the scan), polished with the method's own equations.
pub fn polish_real_crossing(method: &dyn Method, bracket: (f64, f64), count: usize) -> Result<RealCrossing> {
    let problem = method.problem();
    match method.characteristic() {
        Some(ch) => crossing_on_characteristic(ch, problem, bracket),
        None => crossing_by_tracking(method, bracket, count),
    }
}

/// `g(sigma)` (`D(0, sigma)` or `D_eta(0, sigma)`), its slope in sigma and rounding level.
fn crossing_function(ch: &dyn Characteristic, problem: Problem, sigma: f64) -> Result<(f64, f64, f64)> {
    validate_sigma(sigma)?;
    let d = ch.derivatives(C64::new(0.0, 0.0), sigma)?;
    Ok(if problem.has_rigid_mode() {
        (d.d_eta.re, d.d_eta_sigma.re, d.roundoff_eta)
    } else {
        (d.d.re, d.d_sigma.re, d.roundoff)
    })
}

/// The zero of `crossing_function` in `bracket`, by Illinois down to its rounding
/// level; the error is `roundoff(g) / |g_sigma|` plus the last bracket.
pub fn crossing_on_characteristic(
    ch: &dyn Characteristic,
    problem: Problem,
    (a, b): (f64, f64),
) -> Result<RealCrossing> {
    let (ga, _, _) = crossing_function(ch, problem, a)?;
    let (gb, _, _) = crossing_function(ch, problem, b)?;
    no_sign_change(ga, gb, (a, b))?;
    let what = if problem.has_rigid_mode() {
        "real crossing: D_eta(0, sigma) = 0"
    } else {
        "real crossing: D(0, sigma) = 0"
    };
    let (sigma, (_, slope, roundoff)) = illinois(
        |s| crossing_function(ch, problem, s).map(|(g, slope, r)| (g, (g, slope, r))),
        (a, b),
        (ga, gb),
        1e-15,
        |g, &(_, slope, r)| g.abs() <= r || (slope != 0.0 && (g / slope).abs() <= 1e-16 * sigma_scale(a, b)),
        what,
    )?;
    let d = ch.derivatives(C64::new(0.0, 0.0), sigma)?;
    let deta_dsigma = if problem.has_rigid_mode() {
        -2.0 * d.d_eta_sigma.re / d.d_eta_eta.re
    } else {
        -d.d_sigma.re / d.d_eta.re
    };
    let noise = roundoff / slope.abs();
    Ok(RealCrossing {
        sigma,
        deta_dsigma,
        sigma_error: Some(noise + 1e-15 * sigma.abs().max(1.0)),
    })
}

/// A bracket whose ends have the same sign holds no crossing to polish.
fn no_sign_change(fa: f64, fb: f64, (a, b): (f64, f64)) -> Result<()> {
    if (fa > 0.0) != (fb > 0.0) || fa == 0.0 || fb == 0.0 {
        return Ok(());
    }
    Err(no_convergence(
        "real crossing: no sign change of the crossing eigenvalue in the bracket",
        0,
        f64::NAN,
        format!("[{a}, {b}]"),
    ))
}

fn sigma_scale(a: f64, b: f64) -> f64 {
    a.abs().max(b.abs()).max(1.0)
}

/// `f(sigma)`: the sum of the real parts of the one (clamped) or two (pinned)
/// eigenvalues nearest 0 among the `count` leading ones ([`Method::values_near`] 0).
fn nearest_zero_sum(method: &dyn Method, sigma: f64, count: usize) -> Result<f64> {
    let take = if method.problem().has_rigid_mode() { 2 } else { 1 };
    Ok(method.values_near(sigma, 0.0, take, count)?.iter().map(|z| z.re).sum())
}

/// Step of the centred differences for `d eta/d sigma` on a matrix method, relative
/// to `max(1, sigma)`: Richardson on steps `h` and `h/2` leaves `~ h^4 f^(5)`
/// truncation against the method's noise `/ h`.
const SLOPE_STEP: f64 = 1e-3;

/// The zero of `nearest_zero_sum` on `bracket` (a matrix method), and its slope by a
/// centred difference (the rigid mode's contribution is constant).
pub fn crossing_by_tracking(method: &dyn Method, (a, b): (f64, f64), count: usize) -> Result<RealCrossing> {
    let fa = nearest_zero_sum(method, a, count)?;
    let fb = nearest_zero_sum(method, b, count)?;
    no_sign_change(fa, fb, (a, b))?;
    let (sigma, _) = illinois(
        |s| nearest_zero_sum(method, s, count).map(|f| (f, ())),
        (a, b),
        (fa, fb),
        1e-14,
        |_, _| false,
        "real crossing: the eigenvalue nearest 0 tracked to Re eta = 0",
    )?;
    // Centred (h and h/2 kept inside sigma >= 0), then Richardson: (4 D(h/2) - D(h)) / 3.
    let h = SLOPE_STEP * sigma.abs().max(1.0).min(2.0 * sigma.max(1e-3));
    let centred = |h: f64| -> Result<f64> {
        Ok((nearest_zero_sum(method, sigma + h, count)? - nearest_zero_sum(method, sigma - h, count)?) / (2.0 * h))
    };
    let slope = (4.0 * centred(0.5 * h)? - centred(h)?) / 3.0;
    Ok(RealCrossing {
        sigma,
        deta_dsigma: slope,
        sigma_error: Some(crossing_noise(method, sigma, count)?),
    })
}

/// The noise a matrix method's eigenvalues put on a real crossing, as
/// `critical::noise_at_root` measures it on an exceptional point but about a line,
/// not a parabola: the scatter of five samples about their least-squares line, twice
/// its RMS over the line's slope (fd's block draws its start vectors per sigma, so the
/// samples' errors are not the same). The samples are `1e-7 sigma*` apart: `f`'s
/// curvature then leaves `~ f'' h² / f'` (~1e-15 relative) in the scatter, far below
/// the rounding, where `1e-5` apart (the exceptional points' spacing) it reached ~1e-9
/// at pinned fd4's second crossing and swamped it. Without it the estimate was the
/// Richardson difference alone, which fell short where fd4 reaches its floor
/// (pinned/tip N = 1400 at sigma = 20.19: 8.3e-11 off shooting, 3.7e-11 estimated).
fn crossing_noise(method: &dyn Method, sigma: f64, count: usize) -> Result<f64> {
    let delta = 1e-7 * sigma.abs().max(1.0);
    // Samples kept inside sigma >= 0 (a crossing at sigma ~ 0 is shifted right).
    let start = (sigma - 2.0 * delta).max(0.0);
    let xs: Vec<f64> = (0..5).map(|j| start + j as f64 * delta).collect();
    let ys = xs
        .iter()
        .map(|&x| nearest_zero_sum(method, x, count))
        .collect::<Result<Vec<_>>>()?;
    let fit = crate::stats::line_fit(&xs, &ys)
        .ok_or_else(|| no_convergence("real crossing noise fit", 0, f64::NAN, sigma))?;
    if fit.slope == 0.0 || !fit.slope.is_finite() {
        return Err(no_convergence("real crossing noise fit: no slope", 0, fit.slope, sigma));
    }
    Ok(2.0 * fit.residual_std() / fit.slope.abs())
}

/// Real crossings between two consecutive spectra: a real eigenvalue (the rigid mode
/// of a pinned base removed first) whose nearest neighbour one step earlier is real
/// with the other sign; each with the change it makes to the count of eigenvalues
/// with `Re eta > 0` (`+1` into the right half-plane, `-1` out).
pub(super) fn crossings_between(s0: f64, u0: &[C64], s1: f64, u1: &[C64]) -> Vec<(Event, i64)> {
    let mut events = Vec::new();
    for &z1 in u1.iter().filter(|z| crate::spectrum::is_real(**z)) {
        let Some(z0) = u0
            .iter()
            .copied()
            .min_by(|a, b| (a - z1).norm().total_cmp(&(b - z1).norm()))
        else {
            continue;
        };
        if crate::spectrum::is_real(z0) && (z0.re > 0.0) != (z1.re > 0.0) {
            events.push((
                Event::RealCrossing { bracket: (s0, s1) },
                if z1.re > 0.0 { 1 } else { -1 },
            ));
        }
    }
    events
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::Derivatives;
    use crate::problem::{Base, Load};

    /// `D = eta^p (eta - (sigma - 2))`: a crossing at sigma = 2 with slope 1, plus
    /// (for `p = 1`) a root at 0 for every sigma, as a pinned base's rigid mode.
    struct Crossing(i32);
    impl Characteristic for Crossing {
        fn derivatives(&self, eta: C64, sigma: f64) -> Result<Derivatives> {
            let g = eta - (sigma - 2.0);
            let one = C64::new(1.0, 0.0);
            let (d, d_eta, d_sigma, d_eta_eta, d_eta_sigma) = if self.0 == 0 {
                (g, one, -one, C64::new(0.0, 0.0), C64::new(0.0, 0.0))
            } else {
                (eta * g, g + eta, -eta, 2.0 * one, -one)
            };
            Ok(Derivatives {
                d,
                d_eta,
                d_sigma,
                d_eta_eta,
                d_eta_sigma,
                roundoff: 1e-16,
                roundoff_eta: 1e-16,
            })
        }
        fn tolerance(&self) -> f64 {
            1e-15
        }
        fn max_iterations(&self) -> usize {
            60
        }
    }

    #[test]
    fn crossings_solve_their_own_equation_on_either_base() {
        // Closed form: sigma* = 2, d eta/d sigma = 1, for D = g (clamped) and D = eta g (pinned).
        for (p, base) in [(0, Base::Clamped), (1, Base::Pinned)] {
            let problem = Problem::new(base, Load::Tip);
            let c = crossing_on_characteristic(&Crossing(p), problem, (1.3, 2.9)).unwrap();
            assert!((c.sigma - 2.0).abs() < 1e-14, "{base:?}: {c:?}");
            assert!((c.deta_dsigma - 1.0).abs() < 1e-14, "{base:?}: {c:?}");
            assert!(c.sigma_error.unwrap() < 1e-13);
        }
    }

    #[test]
    fn a_bracket_without_a_sign_change_is_refused() {
        let e = crossing_on_characteristic(&Crossing(0), Problem::PAPER, (3.0, 4.0)).unwrap_err();
        assert_eq!(e.exit_code(), 1, "{e}");
    }
}
