//! `D(eta, sigma)` of the tip load in closed form, from the roots of the characteristic
//! polynomial: one evaluation costs a few complex `cosh`/`sinh` instead of a matrix
//! exponential.
//!
//! With `y = e^(r s)`, `r^4 + sigma r^2 + eta = 0`, so `r^2 = mu` with
//! `mu^2 + sigma mu + eta = 0`: `mu_1 + mu_2 = -sigma`, `mu_1 mu_2 = eta`,
//! `(mu_1 - mu_2)^2 = sigma^2 - 4 eta`. In the entire functions
//! `C(mu) = cosh sqrt(mu)` and `S(mu) = sinh sqrt(mu) / sqrt(mu)`, the columns of the
//! fundamental matrix started from `e2` and `e3` are
//! `(cosh(p s) - cosh(q s))/(p^2 - q^2)` and `(sinh(p s)/p - sinh(q s)/q)/(p^2 - q^2)`
//! (`p^2 = mu_1`, `q^2 = mu_2`), and the 2x2 minor of their free-end rows is
//!
//! `D_clamped = (sigma^2 - 2 eta - 2 eta C_1 C_2 - sigma eta S_1 S_2) / (sigma^2 - 4 eta)`,
//!
//! (at `sigma = 0`, `eta = -k^4`: `(1 + cos k cosh k)/2`, the cantilever). For a pinned
//! base the columns start from `e1` and `e3` (odd in `s`) and
//!
//! `D_pinned = eta (C_1 S_2 - C_2 S_1) / (mu_1 - mu_2)`,
//!
//! with the rigid mode's factor `eta` explicit. Both are the same entries of the second
//! compound that [`super::characteristic`] exponentiates, so they agree with it to
//! rounding. The products `C_1 C_2`, `S_1 S_2` grow like `e^(Re(p + q))`, as `D` does:
//! unlike the minor of two computed columns, nothing of size `e^(2 Re p)` cancels.
//!
//! What does cancel is the numerator where the two roots `mu` meet, at
//! `eta = sigma^2/4` (the top of the spectrum at large sigma): there the numerator and
//! the denominator vanish together. The closed form is used only where
//! `|sigma^2/4 - eta| >= max(sigma/2, 1)/4`, i.e. `|mu_1 - mu_2| >= sqrt(|mu|)` on the
//! scale on which `C` and `S` vary, so that the numerator keeps all but a few bits;
//! inside that disc the caller falls back to the exponential ([`closed_form_applies`]).
//! The smaller root is formed as `eta / mu_big` (no cancellation), and `C`, `S` by their
//! power series where `|mu| <= 8` (where `(C - S)/mu` in the derivatives would cancel).

use super::jet::Ring;
use crate::problem::Base;
use num_complex::Complex64 as C64;

/// `|mu| <= SERIES_RADIUS` takes the power series of `C` and `S`.
const SERIES_RADIUS: f64 = 8.0;
/// Terms of the series: `8^k/(2k)!` is `1.3e-19` at `k = 15`.
const SERIES_TERMS: usize = 16;
/// The closed form needs `|sigma^2/4 - eta| >= COINCIDENCE * max(sigma/2, 1)`.
const COINCIDENCE: f64 = 0.25;

/// Whether the closed form is used at `(eta, sigma)`: away from the double root
/// `eta = sigma^2/4` of `mu^2 + sigma mu + eta` (module docs).
pub fn closed_form_applies(eta: C64, sigma: f64) -> bool {
    applies(0.25 * sigma * sigma - eta, sigma)
}

/// The radius of the disc about `eta = sigma^2/4` where the closed form gives way.
pub fn coincidence_radius(sigma: f64) -> f64 {
    COINCIDENCE * (0.5 * sigma).max(1.0)
}

/// [`closed_form_applies`] for `d2 = sigma^2/4 - eta`.
fn applies(d2: C64, sigma: f64) -> bool {
    d2.norm() >= coincidence_radius(sigma)
}

/// The principal square root of `z` given `r = |z|`, without the polar form (whose
/// `atan2`, `hypot` and `sincos` dominated a profile of the scan): `sqrt((r + x)/2)`
/// for the larger part, `y / 2` over it for the other.
fn principal_sqrt(z: C64, r: f64) -> C64 {
    if r == 0.0 {
        return z;
    }
    if z.re >= 0.0 {
        let a = (0.5 * (r + z.re)).sqrt();
        C64::new(a, 0.5 * z.im / a)
    } else {
        let b = (0.5 * (r - z.re)).sqrt().copysign(z.im);
        C64::new(0.5 * z.im / b, b)
    }
}

/// `|re| + |im|`: an upper bound on `|z|` within a factor `sqrt 2`, for rounding scales.
fn l1(z: C64) -> f64 {
    z.re.abs() + z.im.abs()
}

/// `1/n!` for `n < 2 SERIES_TERMS`.
const INVERSE_FACTORIALS: [f64; 2 * SERIES_TERMS] = {
    let mut t = [1.0; 2 * SERIES_TERMS];
    let mut n = 1;
    while n < 2 * SERIES_TERMS {
        t[n] = t[n - 1] / n as f64;
        n += 1;
    }
    t
};

/// `[g, g', g'']` of `C(mu) = cosh sqrt(mu)` and of `S(mu) = sinh sqrt(mu)/sqrt(mu)`.
/// `t = sqrt(mu)`. They satisfy `C' = S/2`, `S' = (C - S)/(2 mu)` and `4 mu S'' + 6 S' - S = 0`.
fn cosh_sinh(mu: C64, t: C64) -> ([C64; 3], [C64; 3]) {
    if mu.norm_sqr() <= SERIES_RADIUS * SERIES_RADIUS {
        // C = sum mu^k/(2k)!, S = sum mu^k/(2k+1)!, summed by Horner with derivatives:
        // (value, first, second) of p(mu) = coef + mu q(mu).
        let zero = C64::new(0.0, 0.0);
        let (mut c, mut s) = ([zero; 3], [zero; 3]);
        for k in (0..SERIES_TERMS).rev() {
            for (acc, coef) in [
                (&mut c, INVERSE_FACTORIALS[2 * k]),
                (&mut s, INVERSE_FACTORIALS[2 * k + 1]),
            ] {
                acc[2] = 2.0 * acc[1] + mu * acc[2];
                acc[1] = acc[0] + mu * acc[1];
                acc[0] = coef + mu * acc[0];
            }
        }
        return (c, s);
    }
    // cosh and sinh of t = x + iy share cosh x, sinh x, cos y and sin y.
    let (sin_y, cos_y) = t.im.sin_cos();
    let (cosh_x, sinh_x) = (t.re.cosh(), t.re.sinh());
    let ch = C64::new(cosh_x * cos_y, sinh_x * sin_y);
    let sh = C64::new(sinh_x * cos_y, cosh_x * sin_y) / t;
    let s1 = (ch - sh) / (2.0 * mu);
    ([ch, 0.5 * sh, 0.5 * s1], [sh, s1, (sh - 6.0 * s1) / (4.0 * mu)])
}

fn recip<T: Ring>(x: T) -> T {
    let v = x.value();
    let r = 1.0 / v;
    x.compose([r, -r * r, 2.0 * r * r * r])
}

/// The principal square root of a jet whose value has modulus `r`.
fn sqrt<T: Ring>(x: T, r: f64) -> T {
    let w = principal_sqrt(x.value(), r);
    x.compose([w, 0.5 / w, -0.25 / (w * x.value())])
}

/// `D` of the tip load on `base` at `(eta, sigma)` in the ring of the arguments, and the
/// rounding scales of its value and eta part; `None` where [`closed_form_applies`] is
/// false.
///
/// Everything is written in the computed roots `mu_1, mu_2` (`sigma^2 - 2 eta =
/// mu_1^2 + mu_2^2`, `-sigma eta = (mu_1 + mu_2) mu_1 mu_2`, denominator
/// `(mu_1 - mu_2)^2` from their difference), so that the result is `D` at roots
/// perturbed by a few eps relative, which is a relative perturbation of `(eta, sigma)`
/// of the same size; dividing by `sigma^2 - 4 eta` instead would amplify the roots'
/// rounding by `|mu| / |mu_1 - mu_2|` near their coincidence (measured: 1e3 times the
/// rounding scale at sigma = 1e4). The rounding scale is the largest term's magnitude
/// bound over the denominator, times `1 + |p| + |q|` for the roots' rounding inside
/// `cosh` and `sinh` (an error `eps |p|` in `p` is a relative error `eps |p|` in `e^p`).
pub fn determinant<T: Ring>(base: Base, eta: T, sigma: T) -> Option<(T, f64, f64)> {
    let d2 = sigma * sigma.scale(0.25) - eta;
    let r2 = d2.value().norm();
    if !applies(d2.value(), sigma.value().re) {
        return None;
    }
    // d^2 = sigma^2/4 - eta; mu_1 = -(sigma/2 + d) (|.| >= |sigma/2 - d| as Re d >= 0
    // and sigma >= 0), mu_2 = eta/mu_1 without cancellation.
    let d = sqrt(d2, r2);
    let mu1 = T::zero() - (sigma.scale(0.5) + d);
    let mu2 = eta * recip(mu1);
    let (a1, a2) = (mu1.value().norm(), mu2.value().norm());
    let family = |mu: T, modulus: f64| {
        let t = principal_sqrt(mu.value(), modulus);
        let (c, s) = cosh_sinh(mu.value(), t);
        // |cosh t| and |sinh t| are at most cosh(Re t); |sinh t / t| then over |t|.
        let (bound, size) = (t.re.abs().cosh(), modulus.sqrt());
        (mu.compose(c), mu.compose(s), (bound, bound / size.max(1.0), size))
    };
    let ((c1, s1, m1), (c2, s2, m2)) = (family(mu1, a1), family(mu2, a2));
    let product = mu1 * mu2;
    let diff = mu1 - mu2;
    // Terms of the numerator (at most three; the pinned base's third is zero) with
    // magnitude bounds of each.
    let (terms, bounds, denominator): ([T; 3], [f64; 3], T) = match base {
        Base::Clamped => (
            [
                mu1 * mu1 + mu2 * mu2,
                T::zero() - product.scale(2.0) * c1 * c2,
                (mu1 + mu2) * product * s1 * s2,
            ],
            [
                a1 * a1 + a2 * a2,
                2.0 * a1 * a2 * m1.0 * m2.0,
                (a1 + a2) * a1 * a2 * m1.1 * m2.1,
            ],
            diff * diff,
        ),
        Base::Pinned => (
            [product * c1 * s2, T::zero() - product * c2 * s1, T::zero()],
            [a1 * a2 * m1.0 * m2.1, a1 * a2 * m2.0 * m1.1, 0.0],
            diff,
        ),
    };
    let numerator = terms[0] + terms[1] + terms[2];
    let value = numerator * recip(denominator);
    let scale = denominator.value().norm();
    let growth = 1.0 + m1.2 + m2.2;
    let big = growth * bounds.iter().fold(0.0, |a: f64, &b| a.max(b)) / scale;
    let big_eta = growth
        * (terms.iter().map(|t| l1(t.eta_part())).fold(0.0, f64::max) + l1(value.value()) * l1(denominator.eta_part()))
        / scale;
    Some((value, big, big_eta))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inverse_factorial(n: usize) -> f64 {
        1.0 / (1..=n).map(|k| k as f64).product::<f64>()
    }

    /// The series and the closed forms of `C`, `S` and their derivatives agree where
    /// both are accurate (just past the series radius, evaluated both ways).
    #[test]
    fn series_and_closed_forms_meet_at_the_radius() {
        for mu in [C64::new(9.0, 0.0), C64::new(-9.5, 1.0), C64::new(3.0, 8.6)] {
            let t = mu.sqrt();
            let (c, s) = (t.cosh(), t.sinh() / t);
            let (series_c, series_s) = {
                // Force the series by summing it here directly.
                let mut c = [C64::new(0.0, 0.0); 3];
                let mut s = [C64::new(0.0, 0.0); 3];
                for k in 0..40 {
                    let (ck, sk) = (inverse_factorial(2 * k), inverse_factorial(2 * k + 1));
                    let kf = k as f64;
                    c[0] += ck * mu.powi(k as i32);
                    s[0] += sk * mu.powi(k as i32);
                    if k >= 1 {
                        c[1] += ck * kf * mu.powi(k as i32 - 1);
                        s[1] += sk * kf * mu.powi(k as i32 - 1);
                    }
                    if k >= 2 {
                        c[2] += ck * kf * (kf - 1.0) * mu.powi(k as i32 - 2);
                        s[2] += sk * kf * (kf - 1.0) * mu.powi(k as i32 - 2);
                    }
                }
                (c, s)
            };
            let (closed_c, closed_s) = cosh_sinh(mu, mu.sqrt());
            assert!((closed_c[0] - c).norm() <= 1e-14 * c.norm());
            assert!((closed_s[0] - s).norm() <= 1e-14 * s.norm());
            for i in 0..3 {
                assert!(
                    (closed_c[i] - series_c[i]).norm() <= 1e-12 * series_c[i].norm(),
                    "C^({i}) at {mu}"
                );
                assert!(
                    (closed_s[i] - series_s[i]).norm() <= 1e-12 * series_s[i].norm(),
                    "S^({i}) at {mu}"
                );
            }
        }
    }

    /// At `sigma = 0` the clamped form is the cantilever's `(1 + cos k cosh k)/2` and
    /// the pinned one `-(k/2)(cosh k sin k - cos k sinh k)` (`eta = -k^4`), closed forms
    /// derived from the same columns by hand.
    #[test]
    fn zero_force_is_the_unloaded_beam() {
        for &k in &[0.9_f64, 1.875, 3.9266, 7.2, 11.0] {
            let eta = C64::new(-k.powi(4), 0.0);
            let zero = C64::new(0.0, 0.0);
            let (d, big, _) = determinant(Base::Clamped, eta, zero).unwrap();
            let exact = 0.5 * (1.0 + k.cos() * k.cosh());
            assert!(
                (d - exact).norm() <= 8.0 * f64::EPSILON * big,
                "clamped k = {k}: {d} vs {exact}"
            );
            let (d, big, _) = determinant(Base::Pinned, eta, zero).unwrap();
            let exact = -0.5 * k * (k.cosh() * k.sin() - k.cos() * k.sinh());
            assert!(
                (d - exact).norm() <= 8.0 * f64::EPSILON * big,
                "pinned k = {k}: {d} vs {exact}"
            );
        }
    }
}

#[cfg(test)]
mod against_the_reference {
    use super::super::characteristic::{determinant_for, Formulation};
    use super::super::jet::Jet1;
    use super::super::{enclosure, Shooting};
    use super::*;
    use crate::methods::Method;
    use crate::problem::{Load, Problem};
    use crate::reference::{eigenvalue_for, ReferenceOptions};

    /// On both bases, from sigma = 0 to 1e4: the closed form's `D` is within its own
    /// rounding scale of the 256-bit reference at the leading eigenvalues (moved off
    /// by 1e-9 relative) and at random points of the certified enclosure, and the
    /// eigenvalues it gives are within 4 eps relative of the reference's. (Measured
    /// with 30 points per sigma at 9 sigma: `|delta D|` at most 0.37 of the scale,
    /// eigenvalues 2e-16 to 3e-15; the compound exponential's eigenvalues were
    /// 1e-13 to 6e-11 off on the clamped base.)
    #[test]
    fn determinant_and_eigenvalues_meet_the_reference() {
        for base in [Base::Clamped, Base::Pinned] {
            let problem = Problem::new(base, Load::Tip);
            let shoot = Shooting::for_problem(problem).unwrap();
            for sigma in [0.0, 37.7, 500.0, 1e4] {
                let spectrum = shoot.spectrum(sigma, 6).unwrap();
                let rect = enclosure(sigma, -spectrum.eigenvalues[5].re);
                let mut points: Vec<C64> = spectrum.eigenvalues.iter().map(|z| z * (1.0 + 1e-9)).collect();
                let mut rng = crate::stats::SplitMix64::new(7);
                for _ in 0..8 {
                    points.push(C64::new(
                        rect.re0 + rng.uniform() * rect.width(),
                        rect.im0 + rng.uniform() * rect.height(),
                    ));
                }
                let s = Jet1::constant(C64::new(sigma, 0.0));
                for &eta in &points {
                    let truth = crate::reference::determinant_for(problem, eta, sigma, 256).unwrap().d;
                    let d = determinant_for(problem, Jet1::variable(eta), s, Formulation::ClosedForm).unwrap();
                    assert!(
                        (d.d.v - truth).norm() <= d.roundoff,
                        "{base:?} sigma {sigma} eta {eta}: {} vs {truth} (scale {:e})",
                        d.d.v,
                        d.roundoff
                    );
                }
                for &z in &spectrum.eigenvalues {
                    let r = eigenvalue_for(problem, sigma, z, &ReferenceOptions::default()).unwrap();
                    let r = C64::new(r.re.approx, r.im.approx);
                    assert!(
                        (z - r).norm() <= 4.0 * f64::EPSILON * r.norm().max(1.0),
                        "{base:?} sigma {sigma}: {z} vs {r}"
                    );
                }
            }
        }
    }
}
