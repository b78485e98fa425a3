//! The fundamental solutions of the distributed load at the working precision:
//! `y'''' + sigma (1 - s) y'' + eta y = 0` has a coefficient linear in `s`, so its
//! solutions are entire and a power series about any point converges on all of `[0, 1]`.
//!
//! With the balancing of [`super::hp::expm_jet`] (`z_i = y_i / 2^(p i)`, `2^p ~ rho`),
//! the balanced matrix is `M(s) = P' + (1 - s) Q'` with `P'` the superdiagonal `2^p`
//! and `-eta 2^-3p` in place `(3, 0)`, `Q'` holding `-sigma 2^-p` in place `(3, 2)`.
//! On `[s0, s0 + h]` the scaled Taylor coefficients `d_k = c_k h^k` obey
//! `d_{k+1} = (h M(s0) d_k - h^2 Q' d_{k-1}) / (k + 1)`; the series is summed until two
//! successive terms fall below `2^-(bits+16)` of the sum in every jet coefficient. The
//! steps are `2^m` of length `2^-m` (exact in binary), `h ||M'||_1 <= 4`: the terms
//! then peak at most `e^4`, a dozen bits of the working precision lost to
//! cancellation (the check precision, 64 bits more, measures what is left). Two
//! columns are carried (the free components of the base); `D` is their 2x2 minor in
//! rows `(2, 3)`, as for the tip load.

use super::hp::{one, shift, Ctx, Cx, Jet, JetMat, Real};
use crate::problem::{Error, Result};

/// Largest `h ||M'||_1` of one step.
const THETA: f64 = 4.0;

/// The columns `Phi e_j`, `Phi e_k` at `s = 1` (row-major `4 x 2` jets: entry
/// `2 i + c` is row `i` of column `c`), around `(eta, sigma)`.
pub(super) fn columns(ctx: &Ctx, eta: &Cx, sigma: &Real, start: (usize, usize)) -> Result<JetMat> {
    let bits = ctx.bits;
    let (p, norm1) = super::hp::balancing(eta, sigma)?;
    let m = ((norm1 / THETA).log2().ceil() as isize).max(0);
    // h times the balanced entries: superdiagonal, (3, 0) and (3, 2).
    let sup = shift(&one(bits), p - m);
    let x30 = ctx.jet_linear(
        eta.neg().shift(-3 * p - m),
        Cx::from_real(-shift(&one(bits), -3 * p - m), bits),
        1,
    );
    let x32 = ctx.jet_linear(
        Cx::from_real(-shift(sigma, -p - m), bits),
        Cx::from_real(-shift(&one(bits), -p - m), bits),
        2,
    );
    let unit = |row: usize, col: usize| -> Jet {
        if row == col {
            ctx.jet_const(Cx::from_real(shift(&one(bits), -p * row as isize), bits))
        } else {
            ctx.jet_zero()
        }
    };
    let mut z: Vec<Vec<Jet>> = [start.0, start.1]
        .iter()
        .map(|&c| (0..4).map(|i| unit(i, c)).collect())
        .collect();
    let steps = 1usize << m;
    for n in 0..steps {
        // 1 - s0 with s0 = n 2^-m, exact.
        let w = one(bits) - shift(&Real::from(n as u64), -m);
        for col in z.iter_mut() {
            *col = step(ctx, &sup, &x30, &x32, &w, -m, col)?;
        }
    }
    let mut out = Vec::with_capacity(8);
    for i in 0..4 {
        for col in &z {
            out.push(col[i].shift(p * i as isize));
        }
    }
    Ok(out)
}

/// One step from `s0` (`w = 1 - s0`, `h = 2^log_h`) of the balanced system.
fn step(ctx: &Ctx, sup: &Real, x30: &Jet, x32: &Jet, w: &Real, log_h: isize, z: &[Jet]) -> Result<Vec<Jet>> {
    let bits = ctx.bits;
    let tol = 2f64.powi(-(bits as i32) - 16);
    let mut sum: Vec<Jet> = z.to_vec();
    let mut prev: Vec<Jet> = vec![ctx.jet_zero(); 4];
    let mut cur: Vec<Jet> = z.to_vec();
    let x32w = x32.scale(w);
    let mut small_run = 0;
    for k in 1..=20 * bits {
        let inv_k = one(bits) / Real::from(k as u64);
        let mut next: Vec<Jet> = (0..3).map(|i| cur[i + 1].scale(sup).scale(&inv_k)).collect();
        let mut r = ctx.jet_mul(x30, &cur[0]);
        r.add_assign(&ctx.jet_mul(&x32w, &cur[2]));
        // - h^2 Q' d_{k-1}: x32 already carries one factor h.
        r = r.sub(&ctx.jet_mul(x32, &prev[2]).shift(log_h));
        next.push(r.scale(&inv_k));
        for (a, b) in sum.iter_mut().zip(&next) {
            a.add_assign(b);
        }
        let small = (0..ctx.n).all(|c| {
            let t = next.iter().map(|e| e.0[c].mag()).fold(0.0, f64::max);
            let a = sum.iter().map(|e| e.0[c].mag()).fold(0.0, f64::max);
            t <= tol * a
        });
        small_run = if small { small_run + 1 } else { 0 };
        if small_run >= 2 {
            return Ok(sum);
        }
        prev = cur;
        cur = next;
    }
    Err(Error::NoConvergence {
        what: "Taylor series of the distributed load's fundamental solutions".into(),
        iterations: 20 * bits,
        residual: f64::NAN,
        start: format!("eta = {:e} (magnitude)", z[0].0[0].mag()),
    })
}
