//! The one or two eigenvalues nearest a real target by block shift-invert
//! ([`Method::values_near`]): what each step of the polish of an exceptional point
//! (the merging pair) and of a real crossing (the value nearest 0) evaluates, instead
//! of a full certified spectrum.
//!
//! With a real shift `g` the matrix `A - gI` is real, and so is the invariant subspace
//! of a real eigenvalue or of a real or conjugate pair: two-sided block inverse
//! iteration runs on real `dim x m` blocks (`m = 1, 2`), `V <- (A - gI)^{-1} V`,
//! `U <- (A - gI)^{-T} U`, each orthonormalised, and the values are the eigenvalues of
//! the projected `m x m` matrix `M = (U^T V)^{-1} U^T A V`, with `A V` by nested
//! differences (module doc of [`super`]). A nearly defective pair's single vectors
//! converge badly, but its two-dimensional invariant subspace is well separated from
//! the rest of the spectrum, and the projection's error is second order in the two
//! subspaces' errors (an exact left subspace gives `M` exactly for any `V`), so
//! `tr M`, `det M` and the squared gap `tr² - 4 det` are as accurate as `A V` is.
//! The convergence rate is `|eta_m - g| / |eta_(m+1) - g|`; where the block does not
//! settle within [`BLOCK_ITERATIONS`] (a complex pair competing with a real value for
//! a single real vector, or a third value about as near), the caller falls back to a
//! full spectrum.

use super::band_lu::BandLu;
use super::{seed_real, FiniteDifference};
use crate::problem::{Error, Result};
use num_complex::Complex64 as C64;

/// Block inverse-iteration steps before the caller falls back to a full spectrum.
pub(super) const BLOCK_ITERATIONS: usize = 40;

/// The residual `||A V - V M||_F`, in `eps ||A||_inf`, below which steps that stopped
/// shrinking are the rounded iteration's fixed point. Next to an exceptional point
/// (fd2 N = 6400 at 20.05 and 127.81) the block's residual stays flat at ~8.6e3 from
/// its third step, its values already at their noise (~2e-10): with a bound of 1e3 all
/// 40 steps ran and a full spectrum followed (110 ms against 3-5 ms, six calls of
/// `critical --method fd2`). A slow genuine convergence is far above: its values move
/// by the square of the subspaces' error (module doc), so a value step near 1e-6 leaves
/// a residual near 1e-3 `||A||`.
const STAGNATION_RESIDUAL: f64 = 1e5;

/// A real `dim x m` block, by columns.
type Block = Vec<Vec<f64>>;

impl FiniteDifference {
    /// The `m` (1 or 2) eigenvalues of the eigensolvers' matrix (`B` on a pinned base)
    /// nearest the real `target`, as the eigenvalues of the projected `m x m` matrix
    /// (module doc); `None` if the block does not converge.
    pub(super) fn block_near(&self, sigma: f64, target: f64, m: usize) -> Result<Option<Vec<C64>>> {
        debug_assert!((1..=2).contains(&m));
        let n = self.dim();
        // The target itself can make `A - gI` exactly singular (an exactly zero pivot):
        // shift off it then, as the tracking's start does.
        let lu = match self.real_band_lu(sigma, target) {
            Ok(lu) => lu,
            Err(_) => self.real_band_lu(sigma, target * (1.0 + 1e-12) + 1e-12)?,
        };
        // Start vectors drawn afresh for each (sigma, target): from fixed ones, the
        // block's residual error (its stopping point and the LU's rounding along the
        // way) was nearly the same at neighbouring sigma, so the scatter of the
        // exceptional point's five noise samples (`critical::noise_at_root`) missed it
        // (fd2 N = 6400 at 20.05: 2.8e-5 off the reference, 6.3e-6 estimated).
        let base = crate::stats::SplitMix64::nth(sigma.to_bits() ^ target.to_bits().rotate_left(32), 0);
        let seeds: Vec<u64> = (0..4).map(|c| crate::stats::SplitMix64::nth(base, c)).collect();
        let mut v: Block = (0..m)
            .map(|c| (0..n).map(|i| seed_real(i, seeds[c])).collect())
            .collect();
        let mut u: Block = (0..m)
            .map(|c| (0..n).map(|i| seed_real(i, seeds[2 + c])).collect())
            .collect();
        let norm_a = self.norm_inf(sigma);
        let mut last: Option<Projected> = None;
        let mut previous = f64::INFINITY;
        for iteration in 1..=BLOCK_ITERATIONS {
            v.iter_mut().zip(u.iter_mut()).for_each(|(x, y)| lu.solve_pair(x, y));
            orthonormalise(&mut v)?;
            orthonormalise(&mut u)?;
            let (now, residual) = self.projected(sigma, &v, &u)?;
            let step = last.map_or(f64::INFINITY, |l| now.distance(&l));
            last = Some(now);
            let converged = step <= 1e-14;
            // Fixed point of the rounded iteration, as in `iterate`: the steps stop
            // shrinking while the residual `||A V - V M||` is at the LU's backward
            // error (a slow but genuine convergence keeps a large residual).
            let stagnated = iteration >= 4
                && step >= 0.5 * previous
                && step <= 1e-6
                && residual <= STAGNATION_RESIDUAL * f64::EPSILON * norm_a;
            if iteration >= 2 && (converged || stagnated) {
                return Ok(Some(now.eigenvalues()));
            }
            previous = step;
        }
        Ok(None)
    }

    /// Real band LU of `A(sigma) - g I`.
    fn real_band_lu(&self, sigma: f64, g: f64) -> Result<BandLu<f64>> {
        self.band_lu(sigma, g)
    }

    /// `M = (U^T V)^{-1} U^T A V` (for `m = 1` the Rayleigh quotient) and the
    /// residual `||A V - V M||_F` (`V` orthonormal).
    fn projected(&self, sigma: f64, v: &Block, u: &Block) -> Result<(Projected, f64)> {
        let av: Block = v
            .iter()
            .map(|x| {
                let (a0, a1) = self.operator_apply(x);
                a0.iter().zip(&a1).map(|(p, q)| p + sigma * q).collect()
            })
            .collect();
        let m = v.len();
        let dot = |a: &[f64], b: &[f64]| -> f64 { a.iter().zip(b).map(|(x, y)| x * y).sum() };
        let p: Vec<Vec<f64>> = (0..m).map(|i| (0..m).map(|j| dot(&u[i], &v[j])).collect()).collect();
        let q: Vec<Vec<f64>> = (0..m).map(|i| (0..m).map(|j| dot(&u[i], &av[j])).collect()).collect();
        // M = P^{-1} Q (for m = 2, adj(P) Q / det P).
        let det_p = if m == 1 {
            p[0][0]
        } else {
            p[0][0] * p[1][1] - p[0][1] * p[1][0]
        };
        if det_p == 0.0 || !det_p.is_finite() {
            return Err(Error::LinearAlgebra(format!(
                "block inverse iteration: det U^T V = {det_p}"
            )));
        }
        let mm: Vec<Vec<f64>> = if m == 1 {
            vec![vec![q[0][0] / det_p]]
        } else {
            let adj = [[p[1][1], -p[0][1]], [-p[1][0], p[0][0]]];
            (0..2)
                .map(|i| {
                    (0..2)
                        .map(|j| (adj[i][0] * q[0][j] + adj[i][1] * q[1][j]) / det_p)
                        .collect()
                })
                .collect()
        };
        let residual = (0..m)
            .map(|j| {
                (0..v[0].len())
                    .map(|r| {
                        let vm: f64 = (0..m).map(|i| v[i][r] * mm[i][j]).sum();
                        (av[j][r] - vm).powi(2)
                    })
                    .sum::<f64>()
            })
            .sum::<f64>()
            .sqrt();
        let projected = if m == 1 {
            Projected::One(mm[0][0])
        } else {
            // The discriminant as `((M00 - M11)/2)² + M01 M10`, not `(tr/2)² - det`,
            // which would cancel to `eps |eta|²` next to a double eigenvalue.
            let half = 0.5 * (mm[0][0] - mm[1][1]);
            Projected::Pair {
                mean: 0.5 * (mm[0][0] + mm[1][1]),
                disc: half * half + mm[0][1] * mm[1][0],
            }
        };
        Ok((projected, residual))
    }
}

/// The projected matrix by its invariants (its basis turns from one step to the
/// next): a Rayleigh quotient, or the mean of `M`'s eigenvalues and their
/// discriminant, `(eta_1 - eta_2)² / 4`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Projected {
    One(f64),
    Pair { mean: f64, disc: f64 },
}

impl Projected {
    /// The size of the eigenvalues, at least 1.
    fn scale(&self) -> f64 {
        match *self {
            Projected::One(a) => a.abs().max(1.0),
            Projected::Pair { mean, disc } => mean.abs().max(disc.abs().sqrt()).max(1.0),
        }
    }

    /// The change from `other`, relative to the eigenvalues' size (squared for the
    /// discriminant).
    fn distance(&self, other: &Projected) -> f64 {
        let s = self.scale();
        match (*self, *other) {
            (Projected::One(a), Projected::One(b)) => (a - b).abs() / s,
            (Projected::Pair { mean: a, disc: p }, Projected::Pair { mean: b, disc: q }) => {
                ((a - b).abs() / s).max((p - q).abs() / (s * s))
            }
            _ => f64::INFINITY,
        }
    }

    /// The eigenvalues, the upper member of a complex pair first.
    fn eigenvalues(&self) -> Vec<C64> {
        match *self {
            Projected::One(a) => vec![C64::new(a, 0.0)],
            Projected::Pair { mean, disc } if disc >= 0.0 => {
                let r = disc.sqrt();
                vec![C64::new(mean + r, 0.0), C64::new(mean - r, 0.0)]
            }
            Projected::Pair { mean, disc } => {
                let r = (-disc).sqrt();
                vec![C64::new(mean, r), C64::new(mean, -r)]
            }
        }
    }
}

/// Modified Gram–Schmidt on the columns of `x`.
fn orthonormalise(x: &mut Block) -> Result<()> {
    for c in 0..x.len() {
        let (done, rest) = x.split_at_mut(c);
        let col = &mut rest[0];
        for q in done.iter() {
            let r: f64 = q.iter().zip(col.iter()).map(|(a, b)| a * b).sum();
            col.iter_mut().zip(q).for_each(|(a, b)| *a -= r * b);
        }
        let norm = col.iter().map(|a| a * a).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(Error::LinearAlgebra(format!(
                "block inverse iteration: a column of norm {norm}"
            )));
        }
        col.iter_mut().for_each(|a| *a /= norm);
    }
    Ok(())
}
