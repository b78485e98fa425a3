//! The root-finders shared by the critical-point and viscoelastic modules: a
//! bracketed scalar one ([`illinois`]) and Newton in two real unknowns ([`newton2`]).

use crate::problem::{no_convergence, Result};

/// A root of `f` on a sign-changing bracket `[a, b]` (`fa = f(a)`, `fb = f(b)` given)
/// by the Illinois variant of regula falsi, with a bisection step whenever the
/// bracket has not halved in two steps, so it terminates also on a noisy function.
/// `f` returns its value and a payload (carried to the answer); the iteration stops
/// when the bracket is below `rel_tol` relative or `small(f, &payload)` holds.
pub fn illinois<T>(
    mut f: impl FnMut(f64) -> Result<(f64, T)>,
    (mut a, mut b): (f64, f64),
    (mut fa, mut fb): (f64, f64),
    rel_tol: f64,
    small: impl Fn(f64, &T) -> bool,
    what: &str,
) -> Result<(f64, T)> {
    const MAX_ITERATIONS: usize = 200;
    if a > b {
        (a, b, fa, fb) = (b, a, fb, fa);
    }
    let mut retained = 0u8; // steps since the bracket last halved
    for _ in 0..MAX_ITERATIONS {
        let width = b - a;
        let mut x = (a * fb - b * fa) / (fb - fa);
        if retained >= 2 || !(x > a && x < b) {
            x = 0.5 * (a + b);
            retained = 0;
        }
        let (fx, payload) = f(x)?;
        if fx == 0.0 || width <= rel_tol * x.abs().max(1.0) || small(fx, &payload) {
            return Ok((x, payload));
        }
        if (fx > 0.0) == (fa > 0.0) {
            a = x;
            fa = fx;
            fb *= 0.5;
        } else {
            b = x;
            fb = fx;
            fa *= 0.5;
        }
        retained = if b - a < 0.5 * width { 0 } else { retained + 1 };
    }
    Err(no_convergence(what, MAX_ITERATIONS, f64::NAN, format!("[{a}, {b}]")))
}

/// One evaluation for [`newton2`]: `F(x)`, its Jacobian `J[i][k] = dF_i/dx_k`, and the
/// rounding level of each component of `F`.
pub type Residual2 = ([f64; 2], [[f64; 2]; 2], [f64; 2]);

/// When [`newton2`] stops: [`Newton2Options::new`] and the `with_*` methods.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Newton2Options {
    /// Converged when every step component is below `tolerance * max(1, |x_k|)`.
    pub tolerance: f64,
    /// Most Newton steps before [`crate::Error::NoConvergence`].
    pub max_iterations: usize,
    /// Also converged when `F` is at its rounding level, `sum_k (F_k / noise_k)^2 <= 1`: past
    /// that point a step is noise (at a fold the Jacobian is singular and steps from
    /// noise would wander).
    pub stop_at_noise: bool,
    /// Also converged when the relative step stops shrinking (at least half the previous
    /// one) while already below this: the noise floor of a nearly singular system.
    /// 0 disables the test.
    pub stagnation: f64,
}

impl Newton2Options {
    /// Stops on the step test alone: `tolerance`, at most `max_iterations` steps, no noise
    /// or stagnation test.
    pub fn new(tolerance: f64, max_iterations: usize) -> Self {
        Newton2Options {
            tolerance,
            max_iterations,
            stop_at_noise: false,
            stagnation: 0.0,
        }
    }

    /// The same options, also stopping at the rounding level of `F` (or not).
    pub fn with_stop_at_noise(mut self, stop_at_noise: bool) -> Self {
        self.stop_at_noise = stop_at_noise;
        self
    }

    /// The same options, also stopping when the relative step stagnates below `stagnation`.
    pub fn with_stagnation(mut self, stagnation: f64) -> Self {
        self.stagnation = stagnation;
        self
    }
}

/// A solution of `F(x) = 0` from [`newton2`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Newton2Solution {
    /// The root `x` with `F(x) ~ 0`.
    pub x: [f64; 2],
    /// Rounding-limited uncertainty `|J^-1| noise(F)` (componentwise) plus the last step.
    pub uncertainty: [f64; 2],
    /// Newton steps taken.
    pub iterations: usize,
}

/// `J^-1` of a real 2x2 matrix; `None` when singular or not finite.
fn inverse2(j: [[f64; 2]; 2]) -> Option<[[f64; 2]; 2]> {
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    (det != 0.0 && det.is_finite()).then(|| [[j[1][1] / det, -j[0][1] / det], [-j[1][0] / det, j[0][0] / det]])
}

/// Newton in two real unknowns with the exact Jacobian from `residual`.
pub fn newton2<F>(mut x: [f64; 2], options: Newton2Options, what: &str, residual: F) -> Result<Newton2Solution>
where
    F: Fn([f64; 2]) -> Result<Residual2>,
{
    let start = format!("({}, {})", x[0], x[1]);
    let mut last_relative = f64::INFINITY;
    for it in 1..=options.max_iterations {
        let (f, j, noise) = residual(x)?;
        let inv = inverse2(j)
            .ok_or_else(|| no_convergence(&format!("{what} (singular Jacobian)"), it, f[0].hypot(f[1]), &start))?;
        let bound = |k: usize, step: [f64; 2]| inv[k][0].abs() * noise[0] + inv[k][1].abs() * noise[1] + step[k].abs();
        if options.stop_at_noise && (f[0] / noise[0]).powi(2) + (f[1] / noise[1]).powi(2) <= 1.0 {
            let none = [0.0; 2];
            return Ok(Newton2Solution {
                x,
                uncertainty: [bound(0, none), bound(1, none)],
                iterations: it,
            });
        }
        // Cramer's rule: the step to the last bit as the determinant gives it.
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let step = [
            (f[0] * j[1][1] - f[1] * j[0][1]) / det,
            (j[0][0] * f[1] - j[1][0] * f[0]) / det,
        ];
        x = [x[0] - step[0], x[1] - step[1]];
        if !(x[0].is_finite() && x[1].is_finite()) {
            break;
        }
        let small = |k: usize| step[k].abs() <= options.tolerance * x[k].abs().max(1.0);
        let relative = (step[0] / x[0]).abs().max((step[1] / x[1]).abs());
        let stagnated = relative <= options.stagnation && relative >= 0.5 * last_relative;
        if (small(0) && small(1)) || stagnated {
            return Ok(Newton2Solution {
                x,
                uncertainty: [bound(0, step), bound(1, step)],
                iterations: it,
            });
        }
        last_relative = relative;
    }
    Err(no_convergence(what, options.max_iterations, f64::NAN, start))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_simple_root_and_carries_the_payload() {
        let f = |x: f64| Ok((x * x - 2.0, x * 10.0));
        let (x, p) = illinois(f, (0.0, 2.0), (-2.0, 2.0), 1e-15, |_, _| false, "sqrt 2").unwrap();
        assert!((x - 2f64.sqrt()).abs() < 1e-14);
        assert!((p - 10.0 * x).abs() < 1e-12);
    }

    #[test]
    fn terminates_on_a_noisy_function() {
        // A step-like function with a noise floor: the bisection safeguard still closes the bracket.
        let f = |x: f64| Ok((if x > 0.3 { 1.0 } else { -1.0 }, ()));
        let (x, _) = illinois(f, (0.0, 1.0), (-1.0, 1.0), 1e-12, |_, _| false, "step").unwrap();
        assert!((x - 0.3).abs() < 1e-11);
    }

    #[test]
    fn newton2_solves_a_circle_and_line_quadratically() {
        // x^2 + y^2 = 2, x = y: the root (1, 1) in closed form.
        let options = Newton2Options {
            tolerance: 1e-15,
            max_iterations: 30,
            stop_at_noise: false,
            stagnation: 0.0,
        };
        let r = newton2([2.0, 0.5], options, "circle", |x| {
            Ok((
                [x[0] * x[0] + x[1] * x[1] - 2.0, x[0] - x[1]],
                [[2.0 * x[0], 2.0 * x[1]], [1.0, -1.0]],
                [4.0 * f64::EPSILON, f64::EPSILON],
            ))
        })
        .unwrap();
        assert!((r.x[0] - 1.0).abs() < 4e-16 && (r.x[1] - 1.0).abs() < 4e-16, "{r:?}");
        assert!(r.iterations <= 8 && r.uncertainty[0] < 1e-14);
        // A singular Jacobian is an error, not a NaN.
        assert!(newton2([0.0, 0.0], options, "singular", |_| Ok((
            [1.0, 1.0],
            [[0.0; 2]; 2],
            [0.0; 2]
        )))
        .is_err());
    }
}
