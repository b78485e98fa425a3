//! Arbitrary-precision building blocks: complex numbers over `dashu-float`,
//! second-order Taylor jets in `(delta eta, delta sigma)`, the jet-valued 4x4
//! matrix exponential, and the characteristic determinant with its derivatives.
//!
//! Only `+`, `-`, `*` and exact power-of-two shifts are used on the hot path
//! (plus one reciprocal per Taylor term), so no transcendental function of
//! `dashu-float` is needed: the matrix exponential is a pure polynomial
//! computation and its accuracy is set by the working precision alone.

use crate::problem::{Base, Error, Load, Problem, Result};
use dashu_float::{round::mode::HalfEven, FBig};

/// Binary arbitrary-precision real, rounded to nearest (ties to even).
pub(crate) type Real = FBig<HalfEven, 2>;

/// `x` as a [`Real`] carrying `bits` of precision (the conversion is exact).
pub(crate) fn real(x: f64, bits: usize) -> Result<Real> {
    let v = Real::try_from(x).map_err(|_| Error::InvalidParameter {
        name: "high-precision value",
        value: x,
        reason: "must be a finite number".into(),
    })?;
    Ok(v.with_precision(bits).value())
}

/// Zero carrying `bits` of precision (so that sums with it are rounded at `bits`).
pub(crate) fn zero(bits: usize) -> Real {
    Real::ZERO.with_precision(bits).value()
}

/// One carrying `bits` of precision.
pub(crate) fn one(bits: usize) -> Real {
    Real::ONE.with_precision(bits).value()
}

/// Rounded to a double (magnitudes here never overflow a double).
pub(crate) fn to_f64(x: &Real) -> f64 {
    x.to_f64().value()
}

/// `x * 2^k`, exact.
pub(crate) fn shift(x: &Real, k: isize) -> Real {
    x.clone() << k
}

/// `x` rounded to a new precision (more or fewer bits).
pub(crate) fn reprec(x: &Real, bits: usize) -> Real {
    x.clone().with_precision(bits).value()
}

/// A complex number over [`Real`].
#[derive(Clone, Debug)]
pub(crate) struct Cx {
    pub re: Real,
    pub im: Real,
}

impl Cx {
    pub fn new(re: Real, im: Real) -> Self {
        Cx { re, im }
    }
    pub fn zero(bits: usize) -> Self {
        Cx::new(zero(bits), zero(bits))
    }
    pub fn from_real(re: Real, bits: usize) -> Self {
        Cx::new(re, zero(bits))
    }
    pub fn sub(&self, o: &Cx) -> Cx {
        Cx::new(&self.re - &o.re, &self.im - &o.im)
    }
    pub fn neg(&self) -> Cx {
        Cx::new(-self.re.clone(), -self.im.clone())
    }
    pub fn add_assign(&mut self, o: &Cx) {
        self.re += &o.re;
        self.im += &o.im;
    }
    pub fn mul(&self, o: &Cx) -> Cx {
        Cx::new(&self.re * &o.re - &self.im * &o.im, &self.re * &o.im + &self.im * &o.re)
    }
    /// `self * r` for a real `r`.
    pub fn scale(&self, r: &Real) -> Cx {
        Cx::new(&self.re * r, &self.im * r)
    }
    /// `self * 2^k`, exact.
    pub fn shift(&self, k: isize) -> Cx {
        Cx::new(shift(&self.re, k), shift(&self.im, k))
    }
    /// `self * i`.
    pub fn mul_i(&self) -> Cx {
        Cx::new(-self.im.clone(), self.re.clone())
    }
    pub fn div(&self, o: &Cx) -> Cx {
        let den = &o.re * &o.re + &o.im * &o.im;
        Cx::new(
            (&self.re * &o.re + &self.im * &o.im) / &den,
            (&self.im * &o.re - &self.re * &o.im) / &den,
        )
    }
    /// `|re| + |im|` as a double: a cheap magnitude for norms and tolerances.
    pub fn mag(&self) -> f64 {
        to_f64(&self.re).abs() + to_f64(&self.im).abs()
    }
}

/// Monomials of a total-degree-2 jet in `(e, s) = (delta eta, delta sigma)`:
/// `1, e, s, e^2, e s, s^2`. Jets of order 0, 1, 2 keep the first 1, 3, 6.
const MONOMIALS: [(u8, u8); 6] = [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)];

fn monomial_index(pe: u8, ps: u8) -> Option<usize> {
    MONOMIALS.iter().position(|&m| m == (pe, ps))
}

/// Products `(i, j, k)`: monomial i times monomial j is monomial k (degree <= 2).
fn product_table() -> Vec<(usize, usize, usize)> {
    let mut t = Vec::new();
    for (i, &(ei, si)) in MONOMIALS.iter().enumerate() {
        for (j, &(ej, sj)) in MONOMIALS.iter().enumerate() {
            if let Some(k) = monomial_index(ei + ej, si + sj) {
                t.push((i, j, k));
            }
        }
    }
    t
}

/// How many derivatives to carry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Order {
    /// The value only.
    Value,
    /// Value and first derivatives in eta and sigma.
    First,
    /// Up to the second derivatives (eta-eta, eta-sigma, sigma-sigma).
    Second,
}

impl Order {
    fn terms(self) -> usize {
        match self {
            Order::Value => 1,
            Order::First => 3,
            Order::Second => 6,
        }
    }
}

/// Arithmetic context: precision, jet length and the product table.
pub(crate) struct Ctx {
    pub bits: usize,
    pub(super) n: usize,
    table: Vec<(usize, usize, usize)>,
}

impl Ctx {
    pub fn new(bits: usize, order: Order) -> Self {
        let n = order.terms();
        let table = product_table().into_iter().filter(|&(_, _, k)| k < n).collect();
        Ctx { bits, n, table }
    }

    pub(super) fn jet_zero(&self) -> Jet {
        Jet(vec![Cx::zero(self.bits); self.n])
    }

    pub(super) fn jet_const(&self, c: Cx) -> Jet {
        let mut j = self.jet_zero();
        j.0[0] = c;
        j
    }

    /// `c + slope * (delta variable)`, variable index 1 (eta) or 2 (sigma).
    pub(super) fn jet_linear(&self, c: Cx, slope: Cx, var: usize) -> Jet {
        let mut j = self.jet_const(c);
        if var < self.n {
            j.0[var] = slope;
        }
        j
    }

    pub(super) fn jet_mul(&self, a: &Jet, b: &Jet) -> Jet {
        let mut out = self.jet_zero();
        for &(i, j, k) in &self.table {
            let p = a.0[i].mul(&b.0[j]);
            out.0[k].add_assign(&p);
        }
        out
    }
}

/// Truncated Taylor polynomial: coefficients of the monomials in [`MONOMIALS`].
#[derive(Clone, Debug)]
pub(crate) struct Jet(pub Vec<Cx>);

impl Jet {
    pub(super) fn add_assign(&mut self, o: &Jet) {
        for (a, b) in self.0.iter_mut().zip(&o.0) {
            a.add_assign(b);
        }
    }
    pub(super) fn sub(&self, o: &Jet) -> Jet {
        Jet(self.0.iter().zip(&o.0).map(|(a, b)| a.sub(b)).collect())
    }
    pub(super) fn scale(&self, r: &Real) -> Jet {
        Jet(self.0.iter().map(|a| a.scale(r)).collect())
    }
    pub(super) fn shift(&self, k: isize) -> Jet {
        Jet(self.0.iter().map(|a| a.shift(k)).collect())
    }
}

/// A 4x4 matrix of jets, row major.
pub(super) type JetMat = Vec<Jet>;

fn mat_mul(ctx: &Ctx, a: &JetMat, b: &JetMat) -> JetMat {
    let mut c = Vec::with_capacity(16);
    for i in 0..4 {
        for j in 0..4 {
            let mut acc = ctx.jet_zero();
            for l in 0..4 {
                acc.add_assign(&ctx.jet_mul(&a[4 * i + l], &b[4 * l + j]));
            }
            c.push(acc);
        }
    }
    c
}

/// The characteristic determinant and its derivatives at one point.
#[derive(Clone, Debug)]
pub(crate) struct Derivs {
    pub d: Cx,
    pub d_eta: Cx,
    pub d_sigma: Cx,
    pub d_eta_eta: Cx,
    pub d_eta_sigma: Cx,
    #[allow(dead_code)]
    pub d_sigma_sigma: Cx,
}

/// Statistics of one matrix exponential (for diagnostics and tests).
#[derive(Clone, Copy, Debug)]
#[cfg_attr(not(test), allow(dead_code))]
pub(crate) struct ExpmStats {
    pub balance_exponent: isize,
    pub squarings: usize,
    pub taylor_terms: usize,
}

/// The exact power-of-two balancing `p` of the companion matrix (`2^p ~ max(|eta|^(1/4),
/// sigma^(1/2), 1)`) and the 1-norm of the balanced matrix `A'`, whose entries are
/// the superdiagonal `2^p`, `(3,0) = -eta 2^-3p` and `(3,2) = -sigma 2^-p`.
pub(crate) fn balancing(eta: &Cx, sigma: &Real) -> Result<(isize, f64)> {
    let eta_mag = eta.mag();
    let sig_mag = to_f64(sigma).abs();
    if !eta_mag.is_finite() || !sig_mag.is_finite() {
        return Err(Error::InvalidParameter {
            name: "eta",
            value: eta_mag,
            reason: "characteristic determinant needs finite arguments".into(),
        });
    }
    let rho = eta_mag.powf(0.25).max(sig_mag.sqrt()).max(1.0);
    let p = rho.log2().round() as isize;
    let norm1 = (2f64.powi(p as i32) + eta_mag * 2f64.powi(-3 * p as i32))
        .max(2f64.powi(p as i32) + sig_mag * 2f64.powi(-p as i32))
        .max(1.0);
    Ok((p, norm1))
}

/// `Phi = expm(A)` as jets in `(delta eta, delta sigma)` around `(eta, sigma)`,
/// with `A = [[0,1,0,0],[0,0,1,0],[0,0,0,1],[-eta,0,-sigma,0]]`.
///
/// 1. Balancing (exact): `A' = S^-1 A S`, `S = diag(1, 2^p, 2^2p, 2^3p)` with
///    `2^p ~ max(|eta|^(1/4), |sigma|^(1/2))`, so that the companion matrix's
///    large corner entries no longer dominate its norm; `Phi_ij = 2^(p(i-j)) Phi'_ij`.
/// 2. Scaling: `X = A' / 2^s` with `||X||_1 <= 1/2`.
/// 3. Taylor series of `exp(X)` summed until a term falls below
///    `2^-(bits+16)` of the sum (in every jet coefficient). `X` has five
///    non-zero entries, so each term costs two jet products per column.
/// 4. `s` squarings of the jet matrix.
pub(crate) fn expm_jet(ctx: &Ctx, eta: &Cx, sigma: &Real) -> Result<(JetMat, ExpmStats)> {
    let bits = ctx.bits;
    let (p, norm1) = balancing(eta, sigma)?;
    let s = (norm1.log2().ceil() as isize + 1).max(0);
    // X = A' / 2^s, as jets (d/d eta of eta is 1, d/d sigma of sigma is 1).
    let sup = shift(&one(bits), p - s);
    let x30 = ctx.jet_linear(
        eta.neg().shift(-3 * p - s),
        Cx::from_real(-shift(&one(bits), -3 * p - s), bits),
        1,
    );
    let x32 = ctx.jet_linear(
        Cx::from_real(-shift(sigma, -p - s), bits),
        Cx::from_real(-shift(&one(bits), -p - s), bits),
        2,
    );
    // Taylor series: term_k = X term_{k-1} / k, sum of terms.
    let identity = |i: usize, j: usize| {
        if i == j {
            ctx.jet_const(Cx::from_real(one(bits), bits))
        } else {
            ctx.jet_zero()
        }
    };
    let mut term: JetMat = (0..16).map(|ij| identity(ij / 4, ij % 4)).collect();
    let mut sum = term.clone();
    let tol = 2f64.powi(-(bits as i32) - 16);
    let mut k = 0usize;
    let mut small_run = 0;
    loop {
        k += 1;
        if k > 20 * bits {
            return Err(Error::NoConvergence {
                what: "Taylor series of the matrix exponential".into(),
                iterations: k,
                residual: f64::NAN,
                start: format!("eta = {:e} (magnitude), sigma = {}", eta.mag(), to_f64(sigma)),
            });
        }
        let inv_k = one(bits) / Real::from(k as u64);
        let mut next: JetMat = Vec::with_capacity(16);
        for i in 0..3 {
            for j in 0..4 {
                next.push(term[4 * (i + 1) + j].scale(&sup).scale(&inv_k));
            }
        }
        for j in 0..4 {
            let mut r = ctx.jet_mul(&x30, &term[j]);
            r.add_assign(&ctx.jet_mul(&x32, &term[8 + j]));
            next.push(r.scale(&inv_k));
        }
        term = next;
        for (a, b) in sum.iter_mut().zip(&term) {
            a.add_assign(b);
        }
        // Every jet coefficient of the new term must be negligible against the
        // same coefficient of the sum, twice in a row (terms decay like 2^-k/k!).
        let small = (0..ctx.n).all(|m| {
            let t = term.iter().map(|e| e.0[m].mag()).fold(0.0, f64::max);
            let a = sum.iter().map(|e| e.0[m].mag()).fold(0.0, f64::max);
            t <= tol * a
        });
        small_run = if small { small_run + 1 } else { 0 };
        if small_run >= 2 {
            break;
        }
    }
    for _ in 0..s {
        sum = mat_mul(ctx, &sum, &sum);
    }
    // Undo the balancing.
    let phi: JetMat = sum
        .iter()
        .enumerate()
        .map(|(ij, e)| e.shift(p * ((ij / 4) as isize - (ij % 4) as isize)))
        .collect();
    Ok((
        phi,
        ExpmStats {
            balance_exponent: p,
            squarings: s as usize,
            taylor_terms: k,
        },
    ))
}

/// `D(eta, sigma) = Phi_22 Phi_33 - Phi_23 Phi_32` (0-based) and derivatives up to `order`.
#[cfg(test)]
pub(crate) fn characteristic(eta: &Cx, sigma: &Real, bits: usize, order: Order) -> Result<Derivs> {
    characteristic_for(Problem::PAPER, eta, sigma, bits, order)
}

/// `D(eta, sigma) = Phi_2j Phi_3k - Phi_2k Phi_3j` of `problem`, with `(j, k)` the
/// components of `Y(0)` the base leaves free (`(2, 3)` clamped, `(1, 3)` pinned):
/// `Phi` by [`expm_jet`] for the tip load, by the power series of
/// [`super::variable`] for the distributed one.
pub(crate) fn characteristic_for(
    problem: Problem,
    eta: &Cx,
    sigma: &Real,
    bits: usize,
    order: Order,
) -> Result<Derivs> {
    let ctx = Ctx::new(bits, order);
    let (j, k) = match problem.base {
        Base::Clamped => (2, 3),
        Base::Pinned => (1, 3),
    };
    let d = match problem.load {
        Load::Tip => {
            let (phi, _) = expm_jet(&ctx, eta, sigma)?;
            ctx.jet_mul(&phi[8 + j], &phi[12 + k])
                .sub(&ctx.jet_mul(&phi[8 + k], &phi[12 + j]))
        }
        Load::Distributed => {
            // Entry 2 i + c: row i of column c.
            let c = super::variable::columns(&ctx, eta, sigma, (j, k))?;
            ctx.jet_mul(&c[4], &c[7]).sub(&ctx.jet_mul(&c[5], &c[6]))
        }
    };
    let z = Cx::zero(bits);
    let get = |k: usize| d.0.get(k).cloned().unwrap_or_else(|| z.clone());
    Ok(Derivs {
        d: get(0),
        d_eta: get(1),
        d_sigma: get(2),
        d_eta_eta: get(3).shift(1),
        d_eta_sigma: get(4),
        d_sigma_sigma: get(5).shift(1),
    })
}

/// The plain (jet-free) matrix exponential, for tests.
#[cfg(test)]
pub(crate) fn expm_value(eta: &Cx, sigma: &Real, bits: usize) -> Result<(Vec<Cx>, ExpmStats)> {
    let ctx = Ctx::new(bits, Order::Value);
    let (phi, st) = expm_jet(&ctx, eta, sigma)?;
    Ok((phi.into_iter().map(|j| j.0[0].clone()).collect(), st))
}
