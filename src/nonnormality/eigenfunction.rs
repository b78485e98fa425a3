//! Exact eigenfunctions of `L` and of its bilinear adjoint as sums of four scaled
//! exponentials, and the composite Gauss-Legendre rule their integrals use.

use crate::problem::{Base, Error, Result};
use crate::C64;
use faer::Mat;

/// Largest relative boundary residual `s_4 / s_1` (smallest over largest singular value
/// of the row-scaled 4x4 boundary matrix) accepted for an eigenvalue. At exact
/// eigenvalues (the 256-bit reference, sigma 0 .. 1e4) it is 1e-17 .. 2e-15; an `eta`
/// off by a relative `d` gives roughly `d |r|` (`|r| ~ |eta|^(1/4)`): `cheb`'s leading
/// pair at sigma = 1e4 (N = 96, 1.5e-11 relative) gives 1.3e-9. So 1e-8 accepts
/// eigenvalues to ~1e-10 relative and refuses a number that is not one.
pub const BOUNDARY_TOL: f64 = 1e-8;

/// Roots closer than this (relative to `max(1, max |r|)`) are treated as a repeated
/// root: the exponential pair is replaced by the pair `f_i, (f_j - f_i)/(r_j - r_i)`,
/// exact for any gap and equal to `(s - s_i) f_i` at coincidence. With separate
/// exponentials the null vector's coefficients grow like 1/gap and cancel, losing
/// `eps / gap` relative; at this threshold that is <= 1e-12 either way.
pub const REPEATED_ROOT_GAP: f64 = 1e-4;

/// Which problem's eigenfunction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// `L phi = eta phi`, `phi(0) = phi'(0) = phi''(1) = phi'''(1) = 0`.
    Right,
    /// The bilinear adjoint: `L psi = eta psi`, `psi(0) = psi'(0) = 0`,
    /// `psi''(1) + sigma psi(1) = 0`, `psi'''(1) + sigma psi'(1) = 0`.
    Left,
}

/// The four roots of `r^4 + sigma r^2 + eta = 0`: `r^2 = mu_1, mu_2` with
/// `mu_1 mu_2 = eta`, `mu_1 + mu_2 = -sigma`, the larger `mu` from the formula
/// without cancellation and the other from the product.
pub fn roots(sigma: f64, eta: C64) -> [C64; 4] {
    let s = C64::new(sigma, 0.0);
    let sq = (s * s - 4.0 * eta).sqrt();
    let q = if sq.re >= 0.0 { -(s + sq) / 2.0 } else { -(s - sq) / 2.0 };
    let (m1, m2) = if q.norm() == 0.0 { (q, q) } else { (q, eta / q) };
    let (a, b) = (m1.sqrt(), m2.sqrt());
    [a, -a, b, -b]
}

/// `(e^z - 1)/z`, by its Taylor series near 0 (no cancellation), 1 at 0.
pub fn exprel(z: C64) -> C64 {
    if z.norm() < 0.5 {
        // Terms z^k/(k+1)!: 20 terms leave < 0.5^20/21! relative.
        let (mut term, mut sum) = (C64::new(1.0, 0.0), C64::new(1.0, 0.0));
        for k in 1..20 {
            term *= z / (k as f64 + 1.0);
            sum += term;
        }
        sum
    } else {
        (z.exp() - 1.0) / z
    }
}

/// One basis function of the solution space of `y'''' + sigma y'' + eta y = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Basis {
    /// `exp(r (s - shift))`.
    Exp { r: C64, shift: f64 },
    /// `(exp(r (s - shift)) - exp(base (s - shift))) / (r - base)`: a root `r` next
    /// to `base` (see [`REPEATED_ROOT_GAP`]).
    Divided { r: C64, base: C64, shift: f64 },
}

impl Basis {
    /// The `d`-th derivative at `s`. Every value is bounded by `max|r|^d` (times `s`
    /// for the divided difference) on `[0, 1]`: the shift is 1 for `Re r > 0`.
    fn eval(self, s: f64, d: u32) -> C64 {
        match self {
            Basis::Exp { r, shift } => r.powu(d) * (r * (s - shift)).exp(),
            Basis::Divided { r, base, shift } => {
                let t = s - shift;
                let fb = (base * t).exp();
                let g = fb * t * exprel((r - base) * t);
                // g^(d) = r^d g + f_b sum_{m<d} r^m base^(d-1-m).
                let p: C64 = (0..d).map(|m| r.powu(m) * base.powu(d - 1 - m)).sum();
                r.powu(d) * g + p * fb
            }
        }
    }
}

/// An eigenfunction `sum_j c_j b_j(s)` over the (scaled) basis.
#[derive(Debug, Clone)]
pub struct Eigenfunction {
    basis: [Basis; 4],
    coefficients: [C64; 4],
    /// `max(1, max |r_j|)`: the rate the quadrature must resolve.
    pub rate: f64,
    /// `s_4 / s_1` of the row-scaled boundary matrix (see [`BOUNDARY_TOL`]).
    pub boundary_residual: f64,
}

fn basis_for(roots: [C64; 4], rho: f64) -> [Basis; 4] {
    let shift = |r: C64| if r.re > 0.0 { 1.0 } else { 0.0 };
    let mut basis = roots.map(|r| Basis::Exp { r, shift: shift(r) });
    let mut used = [false; 4];
    for i in 0..4 {
        for j in i + 1..4 {
            if !used[i] && !used[j] && (roots[j] - roots[i]).norm() < REPEATED_ROOT_GAP * rho {
                let s = shift(roots[i]);
                basis[j] = Basis::Divided {
                    r: roots[j],
                    base: roots[i],
                    shift: s,
                };
                used[i] = true;
                used[j] = true;
            }
        }
    }
    basis
}

impl Eigenfunction {
    /// The eigenfunction of `side` for the eigenvalue `eta` at `sigma`, as the null
    /// vector (smallest right singular vector) of the 4x4 boundary matrix whose row
    /// for a `k`-th derivative is scaled by `1/rate^k`. Normalised to unit L2 norm
    /// later by the caller; here `|c| = 1`.
    pub fn new(sigma: f64, eta: C64, side: Side) -> Result<Eigenfunction> {
        Eigenfunction::for_base(Base::Clamped, sigma, eta, side)
    }

    /// [`Eigenfunction::new`] for the tip load with either base: a pinned base
    /// replaces the row `phi'(0)` by `phi''(0)` for both sides (module docs: the
    /// adjoint of a pinned base is pinned).
    pub fn for_base(base: Base, sigma: f64, eta: C64, side: Side) -> Result<Eigenfunction> {
        let r = roots(sigma, eta);
        let rho = r.iter().map(|r| r.norm()).fold(1.0, f64::max);
        let basis = basis_for(r, rho);
        let second = match base {
            Base::Clamped => 1,
            Base::Pinned => 2,
        };
        let m = Mat::<C64>::from_fn(4, 4, |row, col| {
            let b = basis[col];
            let (v, order) = match (row, side) {
                (0, _) => (b.eval(0.0, 0), 0),
                (1, _) => (b.eval(0.0, second), second as i32),
                (2, Side::Right) => (b.eval(1.0, 2), 2),
                (_, Side::Right) => (b.eval(1.0, 3), 3),
                (2, Side::Left) => (b.eval(1.0, 2) + sigma * b.eval(1.0, 0), 2),
                (_, Side::Left) => (b.eval(1.0, 3) + sigma * b.eval(1.0, 1), 3),
            };
            v / rho.powi(order)
        });
        let svd = m
            .svd()
            .map_err(|e| Error::LinearAlgebra(format!("SVD of the boundary matrix at eta = {eta}: {e:?}")))?;
        let s = svd.S().column_vector();
        let (s1, s4) = (s[0].re, s[3].re);
        let v = svd.V();
        let coefficients = [v[(0, 3)], v[(1, 3)], v[(2, 3)], v[(3, 3)]];
        Ok(Eigenfunction {
            basis,
            coefficients,
            rate: rho,
            boundary_residual: if s1 > 0.0 { s4 / s1 } else { f64::INFINITY },
        })
    }

    /// The `d`-th derivative at `s`.
    pub fn eval(&self, s: f64, d: u32) -> C64 {
        self.basis
            .iter()
            .zip(&self.coefficients)
            .map(|(b, c)| c * b.eval(s, d))
            .sum()
    }

    /// Values (`d = 0`) at every node of `q`.
    pub fn values(&self, q: &Quadrature, d: u32) -> Vec<C64> {
        q.nodes.iter().map(|&s| self.eval(s, d)).collect()
    }
}

/// A composite Gauss-Legendre rule on `[0, 1]`.
#[derive(Debug, Clone)]
pub struct Quadrature {
    /// Quadrature points in `[0, 1]`.
    pub nodes: Vec<f64>,
    /// Their weights (summing to 1).
    pub weights: Vec<f64>,
}

/// Gauss-Legendre points per panel.
pub const GAUSS_POINTS: usize = 16;

/// Panel length times the largest `|r|` the rule is built for: 16-point Gauss is
/// exact to rounding for `exp(r s)` over a panel when `|r| h <= 4` (the error bound
/// `(|r| h / 2)^32 / 32!` is ~1e-26 there). [`crate::nonnormality`]'s tests halve it
/// and see no change.
pub const PANEL_RATE: f64 = 4.0;

/// Nodes and weights of `n`-point Gauss-Legendre on `[-1, 1]` (Newton on `P_n` from
/// the Chebyshev-like guess `cos(pi (i + 3/4)/(n + 1/2))`).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let step = p1 / dp;
            z -= step;
            if step.abs() < 1e-16 {
                break;
            }
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    (x, w)
}

impl Quadrature {
    /// `panels` equal panels of [`GAUSS_POINTS`] points.
    pub fn composite(panels: usize) -> Quadrature {
        let (x, w) = gauss_legendre(GAUSS_POINTS);
        let h = 1.0 / panels as f64;
        let mut q = Quadrature {
            nodes: Vec::with_capacity(panels * GAUSS_POINTS),
            weights: Vec::with_capacity(panels * GAUSS_POINTS),
        };
        for p in 0..panels {
            let a = p as f64 * h;
            for (xi, wi) in x.iter().zip(&w) {
                q.nodes.push(a + h * (xi + 1.0) / 2.0);
                q.weights.push(h * wi / 2.0);
            }
        }
        q
    }

    /// The rule for functions with exponential rates up to `rate` (see [`PANEL_RATE`]).
    pub fn for_rate(rate: f64) -> Quadrature {
        Quadrature::composite(((rate / PANEL_RATE).ceil() as usize).max(2))
    }

    /// `int_0^1 a b ds` (no conjugation).
    pub fn bilinear(&self, a: &[C64], b: &[C64]) -> C64 {
        self.weights
            .iter()
            .zip(a.iter().zip(b))
            .map(|(w, (x, y))| w * x * y)
            .sum()
    }

    /// `int_0^1 conj(a) b ds`.
    pub fn inner(&self, a: &[C64], b: &[C64]) -> C64 {
        self.weights
            .iter()
            .zip(a.iter().zip(b))
            .map(|(w, (x, y))| w * x.conj() * y)
            .sum()
    }

    /// The L2(0, 1) norm.
    pub fn norm(&self, a: &[C64]) -> f64 {
        self.inner(a, a).re.sqrt()
    }
}
