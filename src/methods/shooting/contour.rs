//! Counting zeros of `D(eta)` inside a rectangle by the argument principle.
//!
//! `N = (1/2 pi) [arg D]` around the boundary. The change of argument is summed
//! over segments short enough that `log D` is nearly linear on each: the predicted
//! change `D'/D dz` is small at both ends and agrees with the measured one. A segment
//! that fails the test is bisected. This is the usual adaptive phase tracking; it is
//! not interval arithmetic, but each accepted segment has `|d log D| <= 1/2`, so a
//! missed full turn would need `log D` to be far from linear on a segment where its
//! derivative is small at both ends and its total change small.

use crate::problem::{Error, Result};
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// Value, eta-derivative and rounding level of `D` at a point.
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    /// `D(eta, sigma)`.
    pub d: C64,
    /// `dD/d eta` at the same point.
    pub d_eta: C64,
    /// Absolute rounding level of `d`: below it `|D|` is noise.
    pub roundoff: f64,
}

/// An axis-aligned rectangle `[re0, re1] x [im0, im1]` in the eta-plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left edge, `Re eta`.
    pub re0: f64,
    /// Right edge, `Re eta`.
    pub re1: f64,
    /// Bottom edge, `Im eta`.
    pub im0: f64,
    /// Top edge, `Im eta`.
    pub im1: f64,
}

impl Rect {
    /// Whether `z` lies in the closed rectangle (edges included).
    pub fn contains(&self, z: C64) -> bool {
        (self.re0..=self.re1).contains(&z.re) && (self.im0..=self.im1).contains(&z.im)
    }
    /// The midpoint `((re0 + re1)/2, (im0 + im1)/2)`.
    pub fn center(&self) -> C64 {
        C64::new(0.5 * (self.re0 + self.re1), 0.5 * (self.im0 + self.im1))
    }
    /// `re1 - re0`.
    pub fn width(&self) -> f64 {
        self.re1 - self.re0
    }
    /// `im1 - im0`.
    pub fn height(&self) -> f64 {
        self.im1 - self.im0
    }
    /// Counter-clockwise corners.
    fn corners(&self) -> [C64; 4] {
        [
            C64::new(self.re0, self.im0),
            C64::new(self.re1, self.im0),
            C64::new(self.re1, self.im1),
            C64::new(self.re0, self.im1),
        ]
    }
    /// Splits across the longer side at fraction `t` of it.
    pub fn split(&self, t: f64) -> (Rect, Rect) {
        if self.width() >= self.height() {
            let x = self.re0 + t * self.width();
            (Rect { re1: x, ..*self }, Rect { re0: x, ..*self })
        } else {
            let y = self.im0 + t * self.height();
            (Rect { im1: y, ..*self }, Rect { im0: y, ..*self })
        }
    }
}

/// `a / b` without the overflow of the textbook formula.
///
/// `num_complex` divides as `a conj(b) / |b|^2`, and `|b|^2` overflows once
/// `|b| > sqrt(f64::MAX) ~ 1.3e154`: the quotient becomes `inf/inf = NaN` (or `0` for
/// `D_eta / D`). Measured: at `sigma = 1e4` `|D| ~ 1e154` on the bottom edge of the
/// enclosure (`eta ~ 2.1e9 - 5.1e9 i`), where every segment was bisected to the
/// rounding floor and the count failed. Both operands are first scaled by the same
/// power of two (exact in binary floating point), so where the textbook formula does
/// not overflow the quotient is the same to the bit.
pub fn ratio(a: C64, b: C64) -> C64 {
    let big = b.re.abs().max(b.im.abs());
    if !(big.is_finite() && big > 0.0) {
        return a / b;
    }
    // 2^-e with e the binary exponent of `big`, so that the scaled `|b|` lies in [1, 2);
    // clamped so that `2^-e` itself is a normal number (subnormal `b`).
    // (Read from the bits: `log2` and `powi` showed in a profile of the scan.)
    let e = ((((big.to_bits() >> 52) & 0x7ff) as i32) - 1023).clamp(-1020, 1020);
    let k = f64::from_bits(((1023 - e) as u64) << 52);
    (a * k) / (b * k)
}

/// Largest accepted predicted change of `log D` over one segment.
const MAX_LOG_STEP: f64 = 0.5;
/// Largest accepted disagreement between predicted and measured change.
const MAX_MISMATCH: f64 = 0.1;
/// Initial segments per edge.
const INITIAL_SEGMENTS: usize = 16;

/// The number of zeros of `D` inside `rect` (with multiplicity), and the number of
/// evaluations it took. Fails if a zero lies on, or within rounding of, the contour.
pub fn count_zeros<F>(f: &F, rect: &Rect) -> Result<(i64, usize)>
where
    F: Fn(C64) -> Result<Sample>,
{
    let corners = rect.corners();
    let scale = corners.iter().map(|z| z.norm()).fold(1.0, f64::max);
    let mut total = 0.0;
    let mut evaluations = 0usize;
    let mut eval = |z: C64| -> Result<Sample> {
        evaluations += 1;
        let s = f(z)?;
        if s.d.norm() <= 8.0 * s.roundoff {
            return Err(Error::NoConvergence {
                what: "argument-principle count (a zero lies on the contour)".into(),
                iterations: 0,
                residual: s.d.norm(),
                start: format!("contour point {z}"),
            });
        }
        Ok(s)
    };
    for k in 0..4 {
        let (a, b) = (corners[k], corners[(k + 1) % 4]);
        let mut points = Vec::with_capacity(INITIAL_SEGMENTS + 1);
        for i in 0..=INITIAL_SEGMENTS {
            let z = a + (b - a) * (i as f64 / INITIAL_SEGMENTS as f64);
            points.push((z, eval(z)?));
        }
        // Depth-first over segments, left to right.
        let mut stack: Vec<((C64, Sample), (C64, Sample))> = points.windows(2).rev().map(|w| (w[0], w[1])).collect();
        while let Some(((za, fa), (zb, fb))) = stack.pop() {
            let dz = zb - za;
            let pa = ratio(fa.d_eta, fa.d) * dz;
            let pb = ratio(fb.d_eta, fb.d) * dz;
            let measured = ratio(fb.d, fa.d).ln();
            let ok = pa.norm() <= MAX_LOG_STEP
                && pb.norm() <= MAX_LOG_STEP
                && (measured - 0.5 * (pa + pb)).norm() <= MAX_MISMATCH;
            if ok {
                total += measured.im;
                continue;
            }
            if dz.norm() <= 1e-13 * scale {
                return Err(Error::NoConvergence {
                    what: "argument-principle count (phase not resolved on the contour)".into(),
                    iterations: evaluations,
                    residual: dz.norm(),
                    start: format!("segment at {za}"),
                });
            }
            let zm = za + 0.5 * dz;
            let fm = eval(zm)?;
            stack.push(((zm, fm), (zb, fb)));
            stack.push(((za, fa), (zm, fm)));
        }
    }
    let winding = total / (2.0 * PI);
    let n = winding.round();
    if (winding - n).abs() > 0.05 {
        return Err(Error::NoConvergence {
            what: "argument-principle count (winding number not an integer)".into(),
            iterations: evaluations,
            residual: (winding - n).abs(),
            start: format!("{rect:?}"),
        });
    }
    Ok((n as i64, evaluations))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `ratio` is the plain quotient to the bit where that does not overflow, and
    /// stays finite and right where `|b|^2` overflows (the plain one gives NaN).
    #[test]
    fn ratio_survives_where_the_textbook_quotient_overflows() {
        let (a, b) = (C64::new(3.0, -7.5), C64::new(0.3, 1.9));
        assert_eq!(ratio(a, b), a / b);
        let (a, b) = (a * 1e160, b * 1e160);
        assert!((a / b).re.is_nan());
        let q = ratio(a, b);
        assert!((q - C64::new(3.0, -7.5) / C64::new(0.3, 1.9)).norm() <= 1e-15 * q.norm());
        assert!((ratio(C64::new(1.0, 0.0), b) * b - 1.0).norm() <= 1e-15);
        let tiny = C64::new(3e-310, -1e-310);
        assert!((ratio(tiny, tiny) - 1.0).norm() <= 1e-10);
    }

    /// A polynomial with known zeros: the count is exact, whatever the rectangle.
    #[test]
    fn counts_zeros_of_a_polynomial() {
        let zeros = [
            C64::new(1.0, 1.0),
            C64::new(1.0, -1.0),
            C64::new(-3.0, 0.0),
            C64::new(0.2, 0.1),
        ];
        let f = |z: C64| -> Result<Sample> {
            let d: C64 = zeros.iter().map(|&r| z - r).product();
            let d_eta: C64 = zeros.iter().map(|&r| d / (z - r)).sum();
            Ok(Sample {
                d,
                d_eta,
                roundoff: 1e-15,
            })
        };
        let r = Rect {
            re0: -0.5,
            re1: 2.0,
            im0: -2.0,
            im1: 2.5,
        };
        assert_eq!(count_zeros(&f, &r).unwrap().0, 3);
        let all = Rect {
            re0: -10.0,
            re1: 10.0,
            im0: -10.0,
            im1: 10.0,
        };
        assert_eq!(count_zeros(&f, &all).unwrap().0, 4);
    }
}
