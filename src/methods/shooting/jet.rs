//! Truncated Taylor jets in `(eta, sigma)`, so that one matrix exponential carries
//! `D`, its first derivatives and the second derivatives the exceptional point needs.
//!
//! Scaling-and-squaring evaluates a polynomial in the entries of `A(eta, sigma)` with
//! ring operations only; carried out in a ring of truncated jets it returns the jet of
//! that polynomial, whose derivatives approximate those of `expm` as well as its
//! value does (the approximation is analytic and uniform near the point).

use num_complex::Complex64 as C64;
use std::ops::{Add, Mul, Sub};

/// The ring operations the matrix exponential needs.
pub trait Ring: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {
    /// The additive identity (a constant `0`).
    fn zero() -> Self;
    /// The multiplicative identity (a constant `1`).
    fn one() -> Self;
    /// Multiplication by a real scalar.
    fn scale(self, s: f64) -> Self;
    /// The value part (order-0 coefficient).
    fn value(self) -> C64;
    /// The `d/d eta` coefficient (zero for plain numbers).
    fn eta_part(self) -> C64;
    /// Whether every coefficient is finite (no overflow or NaN).
    fn is_finite(self) -> bool;
    /// The jet of `g(self)` for an analytic `g` with `[g, g', g'']` = `f` at the value.
    fn compose(self, f: [C64; 3]) -> Self;
    /// `Some(r)` when `self` is the real constant `r` (imaginary part and every
    /// derivative zero): then `self * x` is `x.scale(r)` to the bit (up to the sign of
    /// a zero), and the scaling costs a fraction of the product.
    fn real_constant(self) -> Option<f64>;
}

/// `Some(z.re)` when `z` is real and every `rest` is zero.
fn real_if(z: C64, rest: &[C64]) -> Option<f64> {
    (z.im == 0.0 && rest.iter().all(|x| x.re == 0.0 && x.im == 0.0)).then_some(z.re)
}

impl Ring for C64 {
    fn zero() -> Self {
        C64::new(0.0, 0.0)
    }
    fn one() -> Self {
        C64::new(1.0, 0.0)
    }
    fn scale(self, s: f64) -> Self {
        self * s
    }
    fn value(self) -> C64 {
        self
    }
    fn eta_part(self) -> C64 {
        C64::new(0.0, 0.0)
    }
    fn is_finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
    fn compose(self, f: [C64; 3]) -> Self {
        f[0]
    }
    fn real_constant(self) -> Option<f64> {
        real_if(self, &[])
    }
}

/// First-order jet in `eta` only: `f + f_eta d_eta`. Cheap; enough for Newton
/// on eigenvalues and for step control along argument-principle contours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jet1 {
    /// The value `f`.
    pub v: C64,
    /// The derivative `f_eta`.
    pub e: C64,
}

impl Jet1 {
    /// `v + de` (the variable eta at `v`).
    pub fn variable(v: C64) -> Self {
        Jet1 {
            v,
            e: C64::new(1.0, 0.0),
        }
    }
    /// `v` with zero derivative.
    pub fn constant(v: C64) -> Self {
        Jet1 {
            v,
            e: C64::new(0.0, 0.0),
        }
    }
}

impl Add for Jet1 {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Jet1 {
            v: self.v + o.v,
            e: self.e + o.e,
        }
    }
}
impl Sub for Jet1 {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Jet1 {
            v: self.v - o.v,
            e: self.e - o.e,
        }
    }
}
impl Mul for Jet1 {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Jet1 {
            v: self.v * o.v,
            e: self.v * o.e + self.e * o.v,
        }
    }
}
impl Ring for Jet1 {
    fn zero() -> Self {
        Jet1::constant(C64::new(0.0, 0.0))
    }
    fn one() -> Self {
        Jet1::constant(C64::new(1.0, 0.0))
    }
    fn scale(self, s: f64) -> Self {
        Jet1 {
            v: self.v * s,
            e: self.e * s,
        }
    }
    fn value(self) -> C64 {
        self.v
    }
    fn eta_part(self) -> C64 {
        self.e
    }
    fn is_finite(self) -> bool {
        self.v.is_finite() && self.e.is_finite()
    }
    fn compose(self, f: [C64; 3]) -> Self {
        Jet1 {
            v: f[0],
            e: f[1] * self.e,
        }
    }
    fn real_constant(self) -> Option<f64> {
        real_if(self.v, &[self.e])
    }
}

/// First-order jet in `(eta, sigma)`: `f + f_eta de + f_sigma ds`. What Newton on the
/// Hopf point and `eta' = -D_sigma/D_eta` need, at about half the cost of [`Jet2`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jet11 {
    /// The value `f`.
    pub v: C64,
    /// The derivative `f_eta`.
    pub e: C64,
    /// The derivative `f_sigma`.
    pub s: C64,
}

impl Jet11 {
    /// `v` with zero derivatives.
    pub fn constant(v: C64) -> Self {
        let z = C64::new(0.0, 0.0);
        Jet11 { v, e: z, s: z }
    }
    /// `v + de` (the variable eta).
    pub fn eta(v: C64) -> Self {
        Jet11 {
            e: C64::new(1.0, 0.0),
            ..Jet11::constant(v)
        }
    }
    /// `v + ds` (the variable sigma).
    pub fn sigma(v: C64) -> Self {
        Jet11 {
            s: C64::new(1.0, 0.0),
            ..Jet11::constant(v)
        }
    }
}

impl Add for Jet11 {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Jet11 {
            v: self.v + o.v,
            e: self.e + o.e,
            s: self.s + o.s,
        }
    }
}
impl Sub for Jet11 {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Jet11 {
            v: self.v - o.v,
            e: self.e - o.e,
            s: self.s - o.s,
        }
    }
}
impl Mul for Jet11 {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Jet11 {
            v: self.v * o.v,
            e: self.v * o.e + self.e * o.v,
            s: self.v * o.s + self.s * o.v,
        }
    }
}
impl Ring for Jet11 {
    fn zero() -> Self {
        Jet11::constant(C64::new(0.0, 0.0))
    }
    fn one() -> Self {
        Jet11::constant(C64::new(1.0, 0.0))
    }
    fn scale(self, k: f64) -> Self {
        Jet11 {
            v: self.v * k,
            e: self.e * k,
            s: self.s * k,
        }
    }
    fn value(self) -> C64 {
        self.v
    }
    fn eta_part(self) -> C64 {
        self.e
    }
    fn is_finite(self) -> bool {
        self.v.is_finite() && self.e.is_finite() && self.s.is_finite()
    }
    fn compose(self, f: [C64; 3]) -> Self {
        Jet11 {
            v: f[0],
            e: f[1] * self.e,
            s: f[1] * self.s,
        }
    }
    fn real_constant(self) -> Option<f64> {
        real_if(self.v, &[self.e, self.s])
    }
}

/// Second-order jet in `(eta, sigma)`: Taylor coefficients of
/// `1, de, ds, de^2, de ds, ds^2` (so `f_ee = 2 c[3]`, `f_es = c[4]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jet2 {
    /// The coefficients of `1, de, ds, de^2, de ds, ds^2`, in that order.
    pub c: [C64; 6],
}

impl Jet2 {
    /// `v` with zero derivatives.
    pub fn constant(v: C64) -> Self {
        let z = C64::new(0.0, 0.0);
        Jet2 { c: [v, z, z, z, z, z] }
    }
    /// `v + de` (the variable eta).
    pub fn eta(v: C64) -> Self {
        let mut j = Jet2::constant(v);
        j.c[1] = C64::new(1.0, 0.0);
        j
    }
    /// `v + ds` (the variable sigma).
    pub fn sigma(v: C64) -> Self {
        let mut j = Jet2::constant(v);
        j.c[2] = C64::new(1.0, 0.0);
        j
    }
}

impl Add for Jet2 {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        let mut c = self.c;
        for (x, y) in c.iter_mut().zip(o.c) {
            *x += y;
        }
        Jet2 { c }
    }
}
impl Sub for Jet2 {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        let mut c = self.c;
        for (x, y) in c.iter_mut().zip(o.c) {
            *x -= y;
        }
        Jet2 { c }
    }
}
impl Mul for Jet2 {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let (a, b) = (self.c, o.c);
        Jet2 {
            c: [
                a[0] * b[0],
                a[0] * b[1] + a[1] * b[0],
                a[0] * b[2] + a[2] * b[0],
                a[0] * b[3] + a[1] * b[1] + a[3] * b[0],
                a[0] * b[4] + a[1] * b[2] + a[2] * b[1] + a[4] * b[0],
                a[0] * b[5] + a[2] * b[2] + a[5] * b[0],
            ],
        }
    }
}
impl Ring for Jet2 {
    fn zero() -> Self {
        Jet2::constant(C64::new(0.0, 0.0))
    }
    fn one() -> Self {
        Jet2::constant(C64::new(1.0, 0.0))
    }
    fn scale(self, s: f64) -> Self {
        let mut c = self.c;
        for x in c.iter_mut() {
            *x *= s;
        }
        Jet2 { c }
    }
    fn value(self) -> C64 {
        self.c[0]
    }
    fn eta_part(self) -> C64 {
        self.c[1]
    }
    fn is_finite(self) -> bool {
        self.c.iter().all(|z| z.is_finite())
    }
    /// `g(v + delta) = g + g' delta + g''/2 delta^2`, with `delta^2` truncated to
    /// `c1^2 de^2 + 2 c1 c2 de ds + c2^2 ds^2`.
    fn compose(self, f: [C64; 3]) -> Self {
        let c = self.c;
        let half = 0.5 * f[2];
        Jet2 {
            c: [
                f[0],
                f[1] * c[1],
                f[1] * c[2],
                f[1] * c[3] + half * c[1] * c[1],
                f[1] * c[4] + f[2] * c[1] * c[2],
                f[1] * c[5] + half * c[2] * c[2],
            ],
        }
    }
    fn real_constant(self) -> Option<f64> {
        real_if(self.c[0], &self.c[1..])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jet2_product_rule_matches_closed_form() {
        // f = eta^2 sigma at (2, 3): f_e = 2 eta sigma = 12, f_s = eta^2 = 4,
        // f_ee = 2 sigma = 6 (coefficient 3), f_es = 2 eta = 4.
        let e = Jet2::eta(C64::new(2.0, 0.0));
        let s = Jet2::sigma(C64::new(3.0, 0.0));
        let f = e * e * s;
        let re: Vec<f64> = f.c.iter().map(|z| z.re).collect();
        assert_eq!(re, vec![12.0, 12.0, 4.0, 3.0, 4.0, 0.0]);
    }

    /// The first-order jet is the first-order part of the second-order one.
    #[test]
    fn jet11_is_the_first_order_part_of_jet2() {
        let (e, s) = (C64::new(2.0, 1.0), C64::new(3.0, -0.5));
        let f2 = Jet2::eta(e) * Jet2::eta(e) * Jet2::sigma(s) - Jet2::sigma(s).scale(4.0);
        let f1 = Jet11::eta(e) * Jet11::eta(e) * Jet11::sigma(s) - Jet11::sigma(s).scale(4.0);
        assert_eq!([f1.v, f1.e, f1.s], [f2.c[0], f2.c[1], f2.c[2]]);
    }

    /// Composition agrees with the ring's own product: `g(x) = x^2` through
    /// `compose` is `x * x`, for a jet in both variables.
    #[test]
    fn compose_of_the_square_is_the_product() {
        let x = Jet2::eta(C64::new(2.0, 1.0)) * Jet2::sigma(C64::new(3.0, -0.5)) + Jet2::eta(C64::new(0.5, 0.0));
        let v = x.value();
        let g = x.compose([v * v, 2.0 * v, C64::new(2.0, 0.0)]);
        let p = x * x;
        for (a, b) in g.c.iter().zip(p.c) {
            assert!((a - b).norm() <= 1e-14 * b.norm().max(1.0), "{a} vs {b}");
        }
        let j = Jet1::variable(v);
        assert_eq!(j.compose([v * v, 2.0 * v, C64::new(2.0, 0.0)]), j * j);
    }

    /// Where `real_constant` says a jet is the real `r`, the ring's product by it is
    /// `scale(r)` bit for bit (the recursion of `taylor` relies on it), and a jet with
    /// an imaginary part or a derivative is not a real constant.
    #[test]
    fn a_real_constant_multiplies_as_its_scaling_to_the_bit() {
        let x = Jet2 {
            c: [
                C64::new(1.5e3, -2.25e-4),
                C64::new(-3.0, 7.1),
                C64::new(0.3, 1e-9),
                C64::new(-8e5, 2.0),
                C64::new(1.0 / 3.0, -0.7),
                C64::new(9.9, 0.1),
            ],
        };
        for r in [0.125, -1.0, 3.7e-3, -12345.678, 1.0 / 3.0] {
            let k = Jet2::constant(C64::new(r, 0.0));
            assert_eq!(k.real_constant(), Some(r));
            let (a, b) = (k * x, x.scale(r));
            for (p, q) in a.c.iter().zip(b.c) {
                assert_eq!(
                    (p.re.to_bits(), p.im.to_bits()),
                    (q.re.to_bits(), q.im.to_bits()),
                    "r = {r}"
                );
            }
            let j1 = Jet1 { v: x.c[0], e: x.c[1] };
            assert_eq!(Jet1::constant(C64::new(r, 0.0)) * j1, j1.scale(r));
            let j11 = Jet11 {
                v: x.c[0],
                e: x.c[1],
                s: x.c[2],
            };
            assert_eq!(Jet11::constant(C64::new(r, 0.0)) * j11, j11.scale(r));
            assert_eq!(C64::new(r, 0.0) * x.c[3], x.c[3].scale(r));
        }
        assert_eq!(Jet2::constant(C64::new(1.0, 1e-300)).real_constant(), None);
        assert_eq!(Jet2::eta(C64::new(2.0, 0.0)).real_constant(), None);
        assert_eq!(Jet11::sigma(C64::new(2.0, 0.0)).real_constant(), None);
        assert_eq!(Jet1::variable(C64::new(2.0, 0.0)).real_constant(), None);
        assert_eq!(C64::new(2.0, -0.5).real_constant(), None);
    }
}
