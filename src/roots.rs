//! A bracketed scalar root-finder shared by the critical-point and viscoelastic
//! modules.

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
}
