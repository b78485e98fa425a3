//! How far `L = -d^4/ds^4 - sigma d^2/ds^2` is from normal: eigenvalue condition
//! numbers and pseudospectra in `L2(0, 1)`, from the continuous problem (exact
//! eigenfunctions and a converged quadrature, no discretisation matrix norms).
//!
//! # Eigenfunctions
//!
//! `L phi = eta phi` is `phi'''' + sigma phi'' + eta phi = 0`, so
//! `phi(s) = sum_j c_j exp(r_j s)` with `r_j` the four roots of
//! `r^4 + sigma r^2 + eta = 0`, `r^2 = (-sigma +- sqrt(sigma^2 - 4 eta))/2`.
//! Each exponential is *scaled*, `exp(r_j (s - s_j))` with `s_j = 1` where
//! `Re r_j > 0` and `0` otherwise, so every term is bounded by 1 on `[0, 1]` and
//! nothing overflows up to `sigma = 1e4` (`|eta| ~ 2.5e7`, `|r| ~ 75`). `c` is the
//! null vector (smallest right singular vector, faer's SVD) of the 4x4 boundary
//! matrix, rows `phi(0), phi'(0), phi''(1), phi'''(1)` divided by `max|r|^k` for the
//! `k`-th derivative. Repeated roots (`eta = 0`: `r = 0` twice; `sigma^2 = 4 eta`:
//! `r = +-sqrt(-sigma/2)` twice each), and roots closer than
//! [`eigenfunction::REPEATED_ROOT_GAP`], use the divided difference
//! `(e^{r_j t} - e^{r_i t})/(r_j - r_i) = t e^{r_i t} (e^z - 1)/z`, `z = (r_j - r_i) t`,
//! in place of the second exponential: the same span, exact at and near coincidence
//! (a triple root would need `sigma ~ 0` and `eta ~ 0`, never an eigenvalue: at
//! `eta = 0` the only solution is `y = 0` for every `sigma`).
//!
//! # The bilinear adjoint (integration by parts)
//!
//! For smooth `phi`, `psi` on `[0, 1]`,
//!
//! ```text
//! int psi (-phi'''') = -[psi phi''' - psi' phi'' + psi'' phi' - psi''' phi]_0^1 - int psi'''' phi,
//! int psi (-sigma phi'') = -sigma [psi phi' - psi' phi]_0^1 - sigma int psi'' phi,
//! ```
//!
//! so `int psi L phi = int (L psi) phi - B` with the same operator and
//! `B = [psi phi''' - psi' phi'' + psi'' phi' - psi''' phi + sigma (psi phi' - psi' phi)]_0^1`.
//! With `phi(0) = phi'(0) = 0` the `s = 0` end leaves `psi(0) phi'''(0) - psi'(0) phi''(0)`:
//! `phi''(0)`, `phi'''(0)` are free, so `psi(0) = psi'(0) = 0`. With
//! `phi''(1) = phi'''(1) = 0` the `s = 1` end leaves
//! `phi'(1) (psi''(1) + sigma psi(1)) - phi(1) (psi'''(1) + sigma psi'(1))`, with `phi(1)`,
//! `phi'(1)` free: `psi''(1) + sigma psi(1) = 0` and `psi'''(1) + sigma psi'(1) = 0`.
//! The transposed problem is `L psi = eta psi` with those conditions (the follower
//! force moves `sigma` into the adjoint's boundary conditions: at `sigma = 0` they are
//! the original ones, `psi = phi`, and `L` is self-adjoint).
//!
//! With a pinned base, `phi(0) = phi''(0) = 0`, the `s = 0` end leaves
//! `psi(0) phi'''(0) + phi'(0) (psi''(0) + sigma psi(0))` with `phi'(0)`, `phi'''(0)`
//! free: `psi(0) = 0` and then `psi''(0) = 0`, the pinned conditions again (the
//! follower force does not reach the base's conditions). For the distributed load,
//!
//! ```text
//! int psi (-sigma (1 - s) phi'') = -sigma [(1 - s) psi phi' - ((1 - s) psi' - psi) phi]_0^1
//!                                  - sigma int ((1 - s) psi)'' phi,
//! ```
//!
//! so the transposed operator is `-psi'''' - sigma (1 - s) psi'' + 2 sigma psi'`, not
//! `L`: its eigenfunctions (like those of `L` itself) are no sums of exponentials, and
//! [`condition_number_for`] refuses that load (not built).
//!
//! # Condition number
//!
//! The Hilbert-space adjoint `L*` has real coefficients, so its eigenfunction for
//! `conj(eta)` is `conj(psi)`, and the eigenvalue condition number in `L2(0, 1)` is
//!
//! ```text
//! kappa(eta) = ||phi|| ||psi|| / |int_0^1 psi phi ds|,
//! ```
//!
//! computed by composite Gauss-Legendre ([`eigenfunction::Quadrature`], panels sized
//! to the largest `|r|`; the tests halve the panels and see no change). A
//! perturbation `L + E` moves a simple eigenvalue by at most `kappa ||E|| + O(||E||^2)`,
//! and `d eta/d sigma = int psi (-phi'') / int psi phi` ([`Conditioning::deta_dsigma`],
//! checked against the 256-bit reference's `-D_sigma / D_eta`).
//!
//! # What kappa explains
//!
//! A backward-stable eigensolver returns the exact eigenvalue of a matrix perturbed by
//! `~ eps ||A||`; for a discretisation that converges, that is a perturbation of `L` of
//! relative size `~ p(N) eps` on the scale `|eta|`, so a *simple* eigenvalue's floor is
//! `|delta eta| ~ kappa eps |eta|`. Measured (tests below): at sigma0 the Hopf eigenvalue
//! has kappa = 1.504, and `cheb`'s dense floor there, 2.6e-15 relative at N = 32 (the
//! table in [`crate::methods::chebyshev`]), is 11.7 eps = 7.8 kappa eps (a small
//! `p(N)`); test `the_simple_eigenvalue_floor_is_kappa_eps`. Near an exceptional point
//! `sigma_ep` the two merging eigenvalues tend to a Jordan block:
//! `kappa ~ C |sigma - sigma_ep|^(-1/2)` (measured: 29.4, 92.9, 294, 930 at
//! `sigma_ep - sigma` = 1e-2 .. 1e-5 below 20.0510, 95, 300, 949, 3002 below 127.81;
//! fitted exponent -0.50), so `kappa eps` grows without bound. At the point itself
//! first-order perturbation theory fails: a perturbation of size `delta` splits a
//! double eigenvalue by `~ sqrt(delta |eta| C)`, so the error is `~ sqrt(eps kappa_0 |eta|^2)`,
//! a square root of the backward error rather than `kappa` times it. Measured: `cheb`
//! (N = 24) at `sigma_ep` returns the double eigenvalue -121.34 to 3.4e-8 relative and
//! -1373.08 to 3.2e-7 (`sqrt(eps)` = 1.5e-8); test
//! `the_exceptional_point_floor_is_a_square_root_of_eps`.
//!
//! # Pseudospectra
//!
//! See [`pseudospectra`]: the `L2(0, 1)` resolvent norm restricted to the span of the
//! `K` leading eigenfunctions, through their Gram matrix.

pub mod eigenfunction;
pub mod pseudospectra;

use crate::problem::{finite, validate_sigma, Base, Error, Load, Problem, Result};
use crate::C64;
use eigenfunction::{Eigenfunction, Quadrature, Side, BOUNDARY_TOL};
use rayon::prelude::*;
use serde::Serialize;

/// The conditioning of one eigenvalue.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Conditioning {
    /// `||phi|| ||psi|| / |int psi phi|` in `L2(0, 1)`.
    pub kappa: f64,
    /// `int psi (-phi'') / int psi phi` (first-order perturbation in `sigma`).
    #[serde(serialize_with = "crate::spectrum::serialize_complex")]
    pub deta_dsigma: C64,
    /// The larger of the two boundary matrices' `s_4/s_1` (how exactly `eta` is an
    /// eigenvalue; see [`eigenfunction::BOUNDARY_TOL`]).
    pub boundary_residual: f64,
    /// Quadrature points used.
    pub nodes: usize,
}

fn check_eta(sigma: f64, eta: C64) -> Result<()> {
    validate_sigma(sigma)?;
    finite("eta (real part)", eta.re)?;
    finite("eta (imaginary part)", eta.im)?;
    Ok(())
}

/// Right and left eigenfunctions of `eta`, each checked to be an eigenfunction.
pub(crate) fn eigenpair(sigma: f64, eta: C64) -> Result<(Eigenfunction, Eigenfunction)> {
    eigenpair_for(Base::Clamped, sigma, eta)
}

/// [`eigenpair`] for the tip load with either base.
fn eigenpair_for(base: Base, sigma: f64, eta: C64) -> Result<(Eigenfunction, Eigenfunction)> {
    check_eta(sigma, eta)?;
    let phi = Eigenfunction::for_base(base, sigma, eta, Side::Right)?;
    let psi = Eigenfunction::for_base(base, sigma, eta, Side::Left)?;
    let residual = phi.boundary_residual.max(psi.boundary_residual);
    if residual > BOUNDARY_TOL {
        return Err(Error::InvalidText {
            name: "eta",
            value: format!("{eta}"),
            reason: format!(
                "not an eigenvalue of L at sigma = {sigma}: the boundary conditions hold only to \
                 {residual:.1e} relative (at most {BOUNDARY_TOL:e}; pass an eigenvalue converged \
                 to ~1e-10 relative or better)"
            ),
        });
    }
    Ok((phi, psi))
}

/// [`Conditioning`] of the eigenvalue `eta` at `sigma` with the quadrature of
/// `panels` panels (`None`: sized to the eigenfunction's rate).
pub fn conditioning_with(sigma: f64, eta: C64, panels: Option<usize>) -> Result<Conditioning> {
    conditioning_base(Base::Clamped, sigma, eta, panels)
}

/// [`Conditioning`] of an eigenvalue of `problem`'s operator (quadrature sized
/// automatically): the tip load with either base. The distributed load is refused
/// (module docs; not built).
pub fn conditioning_for(problem: Problem, sigma: f64, eta: C64) -> Result<Conditioning> {
    if problem.load != Load::Tip {
        return Err(Error::InvalidText {
            name: "load",
            value: problem.load.name().into(),
            reason: "the condition number is built for the tip load only".into(),
        });
    }
    conditioning_base(problem.base, sigma, eta, None)
}

fn conditioning_base(base: Base, sigma: f64, eta: C64, panels: Option<usize>) -> Result<Conditioning> {
    let (phi, psi) = eigenpair_for(base, sigma, eta)?;
    let q = match panels {
        Some(p) => Quadrature::composite(p.max(1)),
        None => Quadrature::for_rate(phi.rate),
    };
    let (f, g) = (phi.values(&q, 0), psi.values(&q, 0));
    let pairing = q.bilinear(&g, &f);
    let f2: Vec<C64> = phi.values(&q, 2).into_iter().map(|v| -v).collect();
    let kappa = q.norm(&f) * q.norm(&g) / pairing.norm();
    if !kappa.is_finite() {
        return Err(Error::Overflow(format!(
            "condition number of eta = {eta} at sigma = {sigma}: int psi phi = {pairing} (a defective eigenvalue?)"
        )));
    }
    Ok(Conditioning {
        kappa,
        deta_dsigma: q.bilinear(&g, &f2) / pairing,
        boundary_residual: phi.boundary_residual.max(psi.boundary_residual),
        nodes: q.nodes.len(),
    })
}

/// [`Conditioning`] of the eigenvalue `eta` at `sigma` (quadrature sized automatically).
pub fn conditioning(sigma: f64, eta: C64) -> Result<Conditioning> {
    conditioning_with(sigma, eta, None)
}

/// The eigenvalue condition number `kappa = ||phi|| ||psi|| / |int psi phi|` in
/// `L2(0, 1)` of the eigenvalue `eta` of `L` at `sigma` (module docs).
///
/// `eta` must be an eigenvalue to ~1e-10 relative or better (the leading ones from any
/// converged method are): kappa's relative error is then about `kappa` times `eta`'s.
/// A number that is not an eigenvalue is refused (`Error::InvalidText` naming `eta`,
/// exit code 2) when the boundary conditions hold worse than
/// [`eigenfunction::BOUNDARY_TOL`]; a defective eigenvalue (an exceptional point
/// itself) gives `kappa ~ 1/sqrt(eps)` or `Error::Overflow`.
///
/// ```
/// use follower::nonnormality::condition_number;
/// use follower::C64;
/// // sigma = 0: L is self-adjoint, kappa = 1 (first cantilever mode, eta = -k^4).
/// let k = follower::methods::shooting::cantilever_wavenumbers(1)[0];
/// let kappa = condition_number(0.0, C64::new(-k.powi(4), 0.0)).unwrap();
/// assert!((kappa - 1.0).abs() < 1e-12);
/// ```
pub fn condition_number(sigma: f64, eta: C64) -> Result<f64> {
    conditioning(sigma, eta).map(|c| c.kappa)
}

/// [`condition_number`] of an eigenvalue of `problem`'s operator.
pub fn condition_number_for(problem: Problem, sigma: f64, eta: C64) -> Result<f64> {
    if problem.is_paper() {
        return condition_number(sigma, eta);
    }
    conditioning_for(problem, sigma, eta).map(|c| c.kappa)
}

/// kappa of the leading eigenvalues (one per conjugate pair, by real part) at each
/// `sigma` of a grid.
#[derive(Debug, Clone, Serialize)]
pub struct KappaCurve {
    /// The follower forces of the grid.
    pub sigma: Vec<f64>,
    /// `kappa[i][m]`: the `m`-th leading eigenvalue at `sigma[i]`.
    pub kappa: Vec<Vec<f64>>,
    /// The exceptional points (256-bit reference) the grid is refined towards.
    pub exceptional: Vec<f64>,
}

/// [`KappaCurve`] of the `modes` leading eigenvalues on `[0, sigma_max]`: a uniform
/// grid of `step`, refined towards each exceptional point of the reference below
/// `sigma_max` at distances `10^-1 .. 10^-5` on both sides (where kappa blows up).
/// The grid's points are computed in parallel (rayon), each as it would be alone.
pub fn kappa_curve(sigma_max: f64, step: f64, modes: usize) -> Result<KappaCurve> {
    let exceptional: Vec<f64> = crate::reference::embedded()?
        .exceptional
        .iter()
        .map(|e| e.sigma.approx)
        .filter(|&s| s < sigma_max)
        .collect();
    let mut sigma: Vec<f64> = (0..=(sigma_max / step).round() as usize)
        .map(|i| i as f64 * step)
        .collect();
    for &s in &exceptional {
        for k in 1..=5 {
            let d = 10f64.powi(-k);
            sigma.extend([s - d, s + d]);
        }
    }
    sigma.sort_by(f64::total_cmp);
    // The points are independent (each its own spectrum and eigenfunctions): in
    // parallel, in order.
    let kappa = sigma
        .par_iter()
        .map(|&s| {
            let (values, _) = pseudospectra::leading_eigenvalues(s, 2 * modes + 2)?;
            values
                .iter()
                .filter(|z| z.im >= 0.0)
                .take(modes)
                .map(|&z| condition_number(s, z))
                .collect::<Result<Vec<f64>>>()
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(KappaCurve {
        sigma,
        kappa,
        exceptional,
    })
}

#[cfg(test)]
mod tests;
