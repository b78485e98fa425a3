//! Centred finite differences of order 2 (`fd2`, the paper's choice) and 4 (`fd4`)
//! for `L y = -y'''' - sigma a(s) y'' = eta y` on the four problems ([`Problem`]):
//! a clamped (`y(0) = y'(0) = 0`, the paper's) or pinned (`y(0) = y''(0) = 0`) base,
//! a free tip `y''(1) = y'''(1) = 0`, and a tip (`a = 1`, the paper's) or uniformly
//! distributed (`a = 1 - s`) follower load.
//!
//! The distributed load, from the force balance: a follower density `-f t` per unit
//! length (`t = (1, y')` the tangent, pushing toward the base) has tangential part
//! `-f` and normal part `-f y'`. With the tension `T` (`T(1) = 0`, the tip is free),
//! tangential balance `T' = f` gives `T = -f (1 - s)`; linearised normal balance,
//! `zeta y_t = -B y'''' + (T y')' - f y' = -B y'''' - f (1 - s) y'' + f y' - f y'`:
//! the `y'` terms cancel, and with `sigma = f L³/B` this is `a(s) = 1 - s`.
//!
//! # Grid and unknowns
//! `s_j = j h`, `h = 1/N`; `y_0 = 0` is imposed (both bases), the unknowns are
//! `y_1 .. y_N`, so the matrix `A(sigma) = A_0 + sigma A_1` is `N x N`, real and
//! banded, with `A_0 = -D_4` and `A_1 = -diag(a(s_j)) D_2` (boundary conditions folded
//! in): the coefficient is taken at each grid point, and `A` stays linear in sigma,
//! so `eta' = w^H A_1 v / w^H v` holds on every problem.
//!
//! # Interior stencils
//! With the central second difference `δ² y_j = y_{j+1} - 2 y_j + y_{j-1}`:
//! - fd2: `D_4 = h^-4 δ⁴`, `D_2 = h^-2 δ²` (truncation `h²/6 y^(6)`, `h²/12 y^(4)`);
//! - fd4: `D_4 = h^-4 (δ⁴ - δ⁶/6)`, i.e. `(-1, 12, -39, 56, -39, 12, -1)/(6h⁴)`, and
//!   `D_2 = h^-2 (δ² - δ⁴/12)`, i.e. `(-1, 16, -30, 16, -1)/(12h²)` (truncation `O(h⁴)`).
//!
//! # Boundary closures: ghost points
//! Rows near the ends reach past the grid; those ghost values are eliminated through
//! linear conditions, so every row is the interior stencil applied to the grid
//! function extended by its ghosts.
//! - fd2 (second-order centred conditions):
//!   `y_{-1} = y_1` (`y'(0) = 0`); `y_{N+1} - 2y_N + y_{N-1} = 0` (`y''(1) = 0`);
//!   `y_{N+2} - 2y_{N+1} + 2y_{N-1} - y_{N-2} = 0` (`y'''(1) = 0`).
//! - fd4 (three ghosts left, four right): the conditions in sixth-order centred form,
//!   `-y_{-3} + 9y_{-2} - 45y_{-1} + 45y_1 - 9y_2 + y_3 = 0` (`60 h y'(0) = 0`),
//!   `2y_{N-3} - 27y_{N-2} + 270y_{N-1} - 490y_N + 270y_{N+1} - 27y_{N+2} + 2y_{N+3} = 0`
//!   (`180 h² y''(1) = 0`),
//!   `-7y_{N-4} + 72y_{N-3} - 338y_{N-2} + 488y_{N-1} - 488y_{N+1} + 338y_{N+2} - 72y_{N+3} + 7y_{N+4} = 0`
//!   (`240 h³ y'''(1) = 0`), closed by extrapolation `Δ⁸ y = 0` on the outermost
//!   windows (`y_{-3..5}`, `y_{-2..6}`; `y_{N-4..N+4}`, `y_{N-5..N+3}`).
//! - A pinned base replaces `y'(0) = 0` by `y''(0) = 0`, again centred at `s = 0`
//!   with `y_0 = 0`: fd2 `y_{-1} - 2y_0 + y_1 = 0`, i.e. `y_{-1} = -y_1`; fd4
//!   `2y_{-3} - 27y_{-2} + 270y_{-1} - 490y_0 + 270y_1 - 27y_2 + 2y_3 = 0`
//!   (`180 h² y''(0) = 0`, the free end's sixth-order form) with the same two `Δ⁸`
//!   windows as the clamped base. Both reproduce linear functions (a line satisfies
//!   `y''(0) = 0` and `Δ⁸ = 0`), as do the free end's rows, so `A r = 0` exactly for
//!   `r_j = j`: the rigid rotation `y = s` is an eigenvector of the discrete operator.
//!   The measured orders below show that neither the pinned base nor the variable
//!   coefficient costs an order.
//!
//!   Why these: with fourth-order conditions and `Δ⁶`/`Δ⁷` extrapolation the observed
//!   order on the Hopf eigenvalue falls to 3 (the free end is the sensitive one: its
//!   adjoint eigenfunction does not vanish there); `Δ⁹` extrapolation creates spurious
//!   eigenvalues with `Re eta ~ 1e7 .. 1e11`. The chosen closure gives order 4 with
//!   an error constant within 5% of the interior stencils' own (`~ 43/N⁴` relative at
//!   `sigma0`) and no spurious modes (dense spectra checked for `N = 12 .. 200`,
//!   `0 <= sigma <= 1e4`).
//!
//! # The pinned base's rigid mode, deflated
//! `r` is known exactly and for every sigma, so the eigensolvers work on the quotient
//! by it: in the basis `e_1 .. e_{N-1}, r` (`r_N = 1` after scaling, `r_j = s_j`) the
//! matrix is block triangular, and its block on `e_1 .. e_{N-1}` is
//! `B_ij = A_ij - s_i A_Nj` (`i, j < N`), `N - 1` square, still `B_0 + sigma B_1`,
//! banded plus the few columns where row `N` of `A` is non-zero. `B` has every
//! eigenvalue of `A` but the rigid one; its eigenvector `x` is the grid function
//! `y - y(1) s` of `A`'s, so `B x` is evaluated by nested differences of `(x, 0)`
//! (`B x = (A x~)_i - s_i (A x~)_N`). Without this, near a real crossing (an
//! eigenvalue of `A` passing close to 0: pinned/tip, sigma = 20, eta = -2.31) the
//! pair is nearly defective, and the LU's rounding `~ eps ||A||` mixed it: fd4 at
//! N = 1600 listed a false pair `2.5e-3 +- 1e-6 i` for the rigid mode and -2.3128 for
//! -2.30977 (deflated: 2.5e-11 and -2.3097651, converging at order 4). The rigid
//! eigenvalue itself is listed as the Rayleigh quotient `r^T A r / r^T r` (with
//! `r_j = j`, exact integers): exactly 0 for fd2 (its ghost `y_{-1} = -y_1` is
//! exact), ~1.5e-14 N for fd4 (the rounding of the ghost coefficients), so [`Spectrum::rigid_mode`] finds it at every sigma; no
//! shift of the eigensolvers ever lands on it, since `B` does not have it.
//! `eigenvalue_near` returns the nearer of `B`'s eigenvalue and the rigid one.
//!
//! # Roundoff, and why eigenvalues are evaluated by nested differences
//! The entries of `A` are `~N⁴`, and a factorisation of the Toeplitz-like interior
//! commits the *same* rounding in every row: eigenvalues taken from an LU of `A`
//! (shift-invert Krylov, or a dense eigensolver) carry an error `~ eps ||A||`, which
//! for fd4 dominates the truncation error from `N ~ 220` (floor ~3e-8, short of the
//! required 1e-8) and for fd2 from `N ~ 1600` (2e-6). The eigenvalue is therefore
//! evaluated as the two-sided Rayleigh quotient `eta = u^T A v / u^T v` with `A v`
//! computed by nested differences `δ²(δ²(...))` of the ghost-extended vector
//! (differences of neighbouring, nearly equal values are exact in floating point;
//! the right-end ghosts enter only through their departure from the line through
//! `y_{N-1}, y_N`, never as `O(|y|)` values). The LU only supplies `u` and `v`,
//! whose errors enter `eta` to second order. This moves the floor to ~1e-11 at
//! `N ~ 1500` (fd4) and ~1e-7 at `N ~ 10⁴` (fd2).
//!
//! # Eigensolvers
//! On a pinned base `B` stands for `A` throughout.
//! - `N <= 150`: dense eigenvalues of `A` (faer), then each reported eigenvalue is
//!   polished by two-sided inverse iteration;
//! - larger `N`: Krylov–Schur ([`partial_eigen`]) on `(A - s I)^{-1}` with a real
//!   sparse LU, then the same polishing with a complex sparse LU of `A - eta I`
//!   (faer's general one: see `FiniteDifference::polish_one` and
//!   `FiniteDifference::inverse_iteration` for why not the band LU there), so
//!   `spectrum` and `eigenvalue_near` are bit for bit what they were before the band LU.
//! - [`Method::scan`] follows the leading values from point to point (the
//!   `tracking` module: banded shift-invert steps, guarded, re-certified).
//!
//! Band against sparse LU (complex, `A - sI`, release build, median of 21, load ~6
//! on 2 cores): fd4 N = 1400 factor 0.12 ms against 1.0 ms, solve 0.030 against
//! 0.024 ms; fd2 N = 6400 0.53 ms against 7.8 ms; pinned fd4 N = 1400 (border of
//! 5 dense columns) 0.16 against 1.7 ms; pinned fd2 N = 3200 0.26 against 2.7 ms.
//!
//! The leading (largest real part) set is certified by an energy estimate, see
//! `leading_set_is_certified`.
//!
//! # Measured orders on the four problems
//! `log2(|eta_N - eta_2N| / |eta_2N - eta_4N|)` of the three leading (non-rigid)
//! eigenvalues at sigma = 0, 20, 37.7 and 100 (range over those 12 values; the
//! development test `measure_orders_on_every_problem` prints them):
//!
//! | problem | scheme | N = 50, 100, 200 | 100 .. 400 | 200 .. 800 | 400 .. 1600 | 800 .. 3200 |
//! |---|---|---|---|---|---|---|
//! | clamped/tip | fd2 | 1.77-2.48 | 1.95-2.08 | 1.99-2.02 | 2.00 | 2.00 |
//! | pinned/tip | fd2 | 1.99-2.01 | 2.00 | 2.00 | 2.00 | 2.00 |
//! | clamped/distributed | fd2 | 1.99-2.02 | 2.00 | 2.00 | 2.00 | 2.00 |
//! | pinned/distributed | fd2 | 1.99-2.00 | 2.00 | 2.00 | 2.00 | 2.00 |
//! | clamped/tip | fd4 | 3.84-3.98 | 3.92-3.99 | 3.95-3.99 | floor | floor |
//! | pinned/tip | fd4 | 3.91-3.96 | 3.97-3.99 | 3.99-4.00 | 3.83-4.30 | floor |
//! | clamped/distributed | fd4 | 3.95-5.11 | 3.97-4.81 | 3.95-4.35 | floor | floor |
//! | pinned/distributed | fd4 | -1.53-3.95 | 3.70-3.98 | 3.94-3.99 | 3.85-4.33 | floor |
//!
//! "floor": fd4's differences reach its rounding (~1e-11 .. 1e-9 relative between
//! N = 1600 and 3200) and the ratio scatters. The outliers are pre-asymptotic: 5.11
//! .. 4.35 is clamped/distributed at sigma = 37.7 on eta = -76.97, next to Leipholz's
//! exceptional point (sigma ~ 40.05), -1.53 pinned/distributed at sigma = 100 on
//! eta = 950.9 at N = 50. No problem loses an order at the boundary, so the closures
//! are kept as above.

mod band_lu;
mod near;
mod tracking;

pub use tracking::{ScanStats, RECERTIFY_EVERY, TRACK_EXTRA};

use super::{nearest_in_spectrum, validate_count, Convergence, Method, Tracked};
use crate::budget::{Progress, TimeLimit};
use crate::problem::{validate_sigma, Base, Error, Problem, Result};
use crate::spectrum::{close_under_conjugation, sort_leading, Spectrum, RIGID_TOLERANCE};
use band_lu::{BandLu, BandPattern, Scalar};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::solvers::Solve;
use faer::matrix_free::eigen::{partial_eigen, partial_eigen_scratch, PartialEigenParams};
use faer::matrix_free::LinOp;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat, Triplet};
use faer::{Mat, MatMut, MatRef, Par};
use num_complex::Complex64 as C64;
use rayon::prelude::*;
use std::sync::OnceLock;

/// fd2 resolution. Relative error of the Hopf eigenvalue at `sigma0` is `6.65/N²`
/// (measured, release build: 1.04e-5 at 800, 2.60e-6 at 1600, 1.60e-7 at 6400);
/// from `N ~ 12800` roundoff in the shift-invert vectors takes over (`spectrum`
/// 5e-7 at 12800, erratic 1e-7 .. 4e-6 beyond), so 6400 is the most accurate
/// resolution before the floor.
pub const DEFAULT_N_FD2: usize = 6400;
/// fd4 resolution. Error `43/N⁴` relative at the Hopf point (2.6e-8 at 200,
/// 1.0e-10 at 800, 1.1e-11 at 1400); the floor (~1e-11) sets in at 1400-1600 and
/// the error grows past 2000 (3e-10 at 2400, 9e-8 at 6400).
pub const DEFAULT_N_FD4: usize = 1400;

/// Smallest fd2 resolution: the closures at the two ends then involve disjoint
/// unknowns (`y_1` on the left, `y_{N-2..N}` on the right).
pub const MIN_N_FD2: usize = 4;
/// Smallest fd4 resolution: disjoint closures (`y_{1..6}` left, `y_{N-5..N}` right).
pub const MIN_N_FD4: usize = 12;
/// Largest fd2 resolution: past the floor the error grows (4e-5 at 25600, 1e-3 at
/// 51200, no convergence at 1e5), so larger N only buys worse answers.
pub const MAX_N_FD2: usize = 32_768;
/// Largest fd4 resolution (same reason; 9e-8 at 6400).
pub const MAX_N_FD4: usize = 8_192;

/// Factor on sigma in the disc bound of `leading_set_is_certified`.
const REGION_SAFETY: f64 = 1.25;
/// Up to this size a dense eigensolve is cheaper than shift-invert Krylov.
const DENSE_MAX_N: usize = 150;

/// Seconds per `N m^2` and per `m^3` (`m = count + 2`) of the shift-invert path: its
/// Krylov basis of ~4m vectors of length N is re-orthogonalised at every restart, and
/// the projected ~4m x 4m eigenproblem is dense. Measured on this project's machine
/// (whole process): fd2 at N = 6400, count 60 in 0.66 s, 200 in 6.4 s, 300 in 18.7 s;
/// N = 12800, count 60 in 1.44 s. The model errs up to ~1.6x high.
const SHIFT_INVERT_SECONDS: (f64, f64) = (2.5e-8, 5e-7);

/// The estimated time of the shift-invert path for `count` eigenvalues at `n` intervals
/// (see `SHIFT_INVERT_SECONDS`); the dense path (`n <= 150`) takes milliseconds.
pub fn spectrum_seconds(n: usize, count: usize) -> f64 {
    if n <= DENSE_MAX_N {
        return 0.0;
    }
    let m = count as f64 + 2.0;
    let (per_nm2, per_m3) = SHIFT_INVERT_SECONDS;
    per_nm2 * n as f64 * m * m + per_m3 * m * m * m
}

/// Time of a tracked scan point relative to a certified spectrum's (measured, see
/// the `tracking` module; re-certification and fallbacks included).
const TRACKING_FRACTION: f64 = 0.3;

/// Inverse-iteration steps before giving up.
const MAX_INVERSE_ITERATIONS: usize = 60;

/// How long an inverse iteration may run, and from which step a stagnated one (steps
/// no longer shrinking, the residual at the LU's backward error) counts as converged.
#[derive(Debug, Clone, Copy)]
struct Steps {
    max: usize,
    stagnation_from: usize,
}

impl Steps {
    /// A polish from seeded vectors: up to [`MAX_INVERSE_ITERATIONS`], stagnation
    /// judged from the fourth step.
    const POLISH: Steps = Steps {
        max: MAX_INVERSE_ITERATIONS,
        stagnation_from: 4,
    };
}
/// Inverse iteration re-factors at the current Rayleigh quotient every this many
/// steps (at most twice) when a poor guess makes the fixed-shift rate slow.
const REFACTOR_EVERY: usize = 10;

/// The order of the centred differences (and of the boundary closures).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    /// Second order: the 5-point `y''''` and 3-point `y''` stencils (`fd2`, the paper's scheme).
    Second,
    /// Fourth order: the 7-point `y''''` and 5-point `y''` stencils (`fd4`).
    Fourth,
}

/// A ghost value as a combination of unknowns, `(k, c)`: at the left end
/// `y_ghost = sum c y_{k}`, at the right end `y_ghost = sum c y_{N-k}`.
type GhostRow = Vec<(usize, f64)>;

/// A linear condition `sum_t c_t y_{b+t} = 0` at boundary point `b` (0 or N).
type Condition = Vec<(i64, f64)>;

/// Finite differences on the uniform grid `s_j = j/N`, ghost points carrying the
/// boundary conditions: the generalised eigenproblem `(A_0 + sigma A_1) y = eta y`.
#[derive(Debug, Clone)]
pub struct FiniteDifference {
    problem: Problem,
    order: Order,
    n: usize,
    /// Coefficient of `δ⁶` in `h⁴ D_4 = δ⁴ - c6 δ⁶`.
    c6: f64,
    /// Coefficient of `δ⁴` in `h² D_2 = δ² - c4 δ⁴`.
    c4: f64,
    /// Stencil half-width (2 or 3).
    width: usize,
    /// Ghosts `y_{-1}, y_{-2}, ...` in terms of `y_1, y_2, ...` (k = index).
    left: Vec<GhostRow>,
    /// Ghosts `y_{N+1}, y_{N+2}, ...` in terms of `y_N, y_{N-1}, ...` (k = N - index).
    right: Vec<GhostRow>,
    /// `y_{N+g} - y_N - g (y_N - y_{N-1}) = sum_i gamma_i δ²y_{N-i}` (`i >= 1`) for the
    /// right ghosts, `(i, gamma)`: the ghost rows reproduce linear functions, and with
    /// `z = y -` that line, `z_{N-k} = sum_{i<k} (k-i) δ²y_{N-i}`, so
    /// `gamma_i = sum_{k>i} (k-i) c_k`.
    right_curvature: Vec<GhostRow>,
    /// Refuses a spectrum estimated past it ([`spectrum_seconds`]).
    time_limit: TimeLimit,
    /// The eigensolvers' matrix and its band shape, built once.
    structure: Structure,
}

/// The entries `(row, col, B_0, B_1)` of the matrix the eigensolvers see
/// ([`FiniteDifference::operator_entries`]) and the shape [`BandLu`] factors them in.
#[derive(Debug, Clone, Default)]
struct Structure {
    entries: Vec<(usize, usize, f64, f64)>,
    kl: usize,
    ku: usize,
    /// Trailing dense columns: on a pinned base those of the rank-one deflation term.
    border: usize,
    /// The sparse LU's pattern and ordering, shared by every shift and sigma: built on
    /// the first sparse LU, not with the scheme (a `converge` ladder constructs schemes
    /// at thousands of N only to estimate their time).
    sparse: OnceLock<Option<SparsePattern>>,
    /// The band LU's pattern with `A_0`, `A_1` in its storage, built on first use.
    band: OnceLock<BandPattern>,
    /// The last `||A(sigma)||_inf` ([`FiniteDifference::norm_inf`]).
    norm: NormCache,
}

/// `(sigma bits, ||A(sigma)||_inf)` of the last sigma asked for; a clone starts empty.
#[derive(Debug, Default)]
struct NormCache(std::sync::Mutex<Option<(u64, f64)>>);

impl Clone for NormCache {
    fn clone(&self) -> Self {
        NormCache::default()
    }
}

impl Structure {
    /// The cached pattern ([`SparsePattern::of`]), computed on first use.
    fn sparse_pattern(&self, dim: usize) -> Option<&SparsePattern> {
        self.sparse
            .get_or_init(|| SparsePattern::of(&self.entries, dim))
            .as_ref()
    }
}

/// The sparsity pattern of `A - sI` (the entries plus the diagonal) with its symbolic
/// LU (COLAMD ordering, elimination structure), computed once: both depend on the
/// positions only, so an LU from them is the one `sp_lu` computes from triplets, bit
/// for bit, without re-ordering (the ordering took ~11% of fd4 `critical`).
#[derive(Debug, Clone)]
struct SparsePattern {
    pattern: SymbolicSparseColMat<usize>,
    lu: SymbolicLu<usize>,
    /// Where entry `k` of the structure's entries lands among the values.
    slot: Vec<usize>,
    /// The diagonal positions `with_diagonal` adds (a structural zero on the
    /// diagonal), each with its value slot.
    missing_diagonal: Vec<usize>,
}

impl SparsePattern {
    /// The pattern of `entries` plus the missing diagonal positions, or `None` if two
    /// entries share a position (then triplet assembly, which sums them, is used).
    fn of(entries: &[(usize, usize, f64, f64)], dim: usize) -> Option<SparsePattern> {
        let positions: Vec<(usize, usize, ())> = entries.iter().map(|&(r, c, _, _)| (r, c, ())).collect();
        let all = with_diagonal(positions, dim, ());
        // Label each triplet by its index (exact in f64) to read where it lands.
        let triplets: Vec<Triplet<usize, usize, f64>> = all
            .iter()
            .enumerate()
            .map(|(k, &(r, c, ()))| Triplet::new(r, c, k as f64))
            .collect();
        let labelled = SparseColMat::try_new_from_triplets(dim, dim, &triplets).ok()?;
        if labelled.val().len() != all.len() {
            return None;
        }
        let mut slot = vec![0usize; all.len()];
        for (position, &label) in labelled.val().iter().enumerate() {
            slot[label as usize] = position;
        }
        let lu = SymbolicLu::try_new(labelled.symbolic()).ok()?;
        let missing_diagonal = slot.split_off(entries.len());
        Some(SparsePattern {
            pattern: labelled.symbolic().to_owned().ok()?,
            lu,
            slot,
            missing_diagonal,
        })
    }

    /// LU of the matrix with entry `k` equal to `value(k)` and `shift` subtracted on
    /// the missing diagonal positions (the values `with_diagonal` would add).
    fn factor<T: faer::traits::ComplexField + Copy>(
        &self,
        value: impl Fn(usize) -> T,
        missing: T,
    ) -> std::result::Result<Lu<usize, T>, faer::sparse::linalg::LuError> {
        let mut values = vec![missing; self.pattern.row_idx().len()];
        for (k, &s) in self.slot.iter().enumerate() {
            values[s] = value(k);
        }
        for &s in &self.missing_diagonal {
            values[s] = missing;
        }
        Lu::try_new_with_symbolic(self.lu.clone(), SparseColMatRef::new(self.pattern.as_ref(), &values))
    }
}

impl Structure {
    fn of(entries: Vec<(usize, usize, f64, f64)>, dim: usize, pinned: bool) -> Structure {
        // The deflation term -s_i A_Nj fills whole columns j; every other entry is banded.
        let split = if pinned {
            let mut per_column = vec![0usize; dim];
            entries.iter().for_each(|e| per_column[e.1] += 1);
            (0..dim).find(|&c| per_column[c] == dim).unwrap_or(dim)
        } else {
            dim
        };
        let (mut kl, mut ku) = (0, 0);
        for &(r, c, _, _) in entries.iter().filter(|e| e.1 < split) {
            kl = kl.max(r.saturating_sub(c));
            ku = ku.max(c.saturating_sub(r));
        }
        Structure {
            entries,
            kl,
            ku,
            border: dim - split,
            sparse: OnceLock::new(),
            band: OnceLock::new(),
            norm: NormCache::default(),
        }
    }
}

impl FiniteDifference {
    /// The same scheme under another bound on a spectrum's estimated time (the default
    /// is [`TimeLimit::DEFAULT`]; [`TimeLimit::NONE`] computes any count up to N/4).
    pub fn with_time_limit(mut self, time_limit: TimeLimit) -> Self {
        self.time_limit = time_limit;
        self
    }

    /// The scheme of `order` on `n` intervals (`MIN_N_FD* <= n <= MAX_N_FD*`).
    pub fn new(order: Order, n: usize) -> Result<Self> {
        Self::for_problem(Problem::PAPER, order, n)
    }

    /// The scheme of `order` on `n` intervals for `problem`.
    pub fn for_problem(problem: Problem, order: Order, n: usize) -> Result<Self> {
        let (name, lo, hi) = match order {
            Order::Second => ("fd2", MIN_N_FD2, MAX_N_FD2),
            Order::Fourth => ("fd4", MIN_N_FD4, MAX_N_FD4),
        };
        if n < lo || n > hi {
            return Err(Error::InvalidResolution {
                method: name,
                n,
                reason: format!(
                    "must lie in [{lo}, {hi}]: below, the boundary closures overlap; above, roundoff (~eps N^4) swamps the discretisation"
                ),
            });
        }
        let (c6, c4, width) = match order {
            Order::Second => (0.0, 0.0, 2),
            Order::Fourth => (1.0 / 6.0, 1.0 / 12.0, 3),
        };
        let (left_conds, left_ghosts) = left_conditions(order, problem.base);
        let (right_conds, right_ghosts) = right_conditions(order);
        // Left: offsets t >= 1 are y_t; right: offsets t <= 0 are y_{N+t}, k = -t.
        let left = eliminate_ghosts(&left_conds, &left_ghosts, |t| (t >= 1).then_some(t as usize))?;
        let right = eliminate_ghosts(&right_conds, &right_ghosts, |t| (t <= 0).then_some((-t) as usize))?;
        let right_curvature = right
            .iter()
            .map(|row| {
                let kmax = row.iter().map(|&(k, _)| k).max().unwrap_or(0);
                (1..kmax)
                    .map(|i| {
                        (
                            i,
                            row.iter()
                                .filter(|&&(k, _)| k > i)
                                .map(|&(k, c)| (k - i) as f64 * c)
                                .sum::<f64>(),
                        )
                    })
                    .collect()
            })
            .collect();
        Ok(FiniteDifference {
            problem,
            order,
            n,
            c6,
            c4,
            width,
            left,
            right,
            right_curvature,
            time_limit: TimeLimit::DEFAULT,
            structure: Structure::default(),
        }
        .with_structure())
    }

    /// Builds the eigensolvers' matrix once (it is sigma-independent: `B_0`, `B_1`).
    fn with_structure(mut self) -> Self {
        let entries = self.operator_entries();
        self.structure = Structure::of(entries, self.dim(), self.problem.has_rigid_mode());
        self
    }

    /// The coefficient `a(s_j)` of the sigma term in row `j` ([`Problem::tension`]; 1
    /// for the tip load, so the paper's rows are the same numbers).
    fn tension(&self, j: usize) -> f64 {
        self.problem.tension(j as f64 / self.n as f64)
    }

    /// `h⁴ D_4` and `h² D_2` stencils over offsets `-width ..= width`.
    fn stencils(&self) -> (Vec<f64>, Vec<f64>) {
        match self.order {
            Order::Second => (vec![1.0, -4.0, 6.0, -4.0, 1.0], vec![0.0, 1.0, -2.0, 1.0, 0.0]),
            Order::Fourth => (
                vec![-1.0 / 6.0, 2.0, -13.0 / 2.0, 28.0 / 3.0, -13.0 / 2.0, 2.0, -1.0 / 6.0],
                vec![0.0, -1.0 / 12.0, 4.0 / 3.0, -5.0 / 2.0, 4.0 / 3.0, -1.0 / 12.0, 0.0],
            ),
        }
    }

    /// Entries `(row, col, A_0, A_1)` of the folded operator, rows and columns 0-based
    /// (unknown `y_j` is index `j - 1`), one entry per position.
    fn entries(&self) -> Vec<(usize, usize, f64, f64)> {
        let n = self.n;
        let w = self.width as i64;
        let (d4, d2) = self.stencils();
        let (h4, h2) = ((n as f64).powi(4), (n as f64).powi(2));
        let mut out = Vec::with_capacity(n * (2 * self.width + 1) + 64);
        let mut row: Vec<(usize, f64, f64)> = Vec::new();
        for j in 1..=n as i64 {
            row.clear();
            let tension = self.tension(j as usize);
            let mut add = |col: usize, a0: f64, a1: f64| {
                if let Some(e) = row.iter_mut().find(|e| e.0 == col) {
                    e.1 += a0;
                    e.2 += a1;
                } else {
                    row.push((col, a0, a1));
                }
            };
            for o in -w..=w {
                let (a0, a1) = (-d4[(o + w) as usize] * h4, -d2[(o + w) as usize] * h2 * tension);
                let t = j + o;
                if t >= 1 && t <= n as i64 {
                    add(t as usize, a0, a1);
                } else if t < 0 {
                    for &(k, c) in &self.left[(-t - 1) as usize] {
                        add(k, a0 * c, a1 * c);
                    }
                } else if t > n as i64 {
                    for &(k, c) in &self.right[(t - n as i64 - 1) as usize] {
                        if k < n {
                            add(n - k, a0 * c, a1 * c);
                        }
                    }
                }
            }
            out.extend(row.iter().map(|&(c, a0, a1)| (j as usize - 1, c - 1, a0, a1)));
        }
        out
    }

    /// The eigenvalue nearest `guess` other than a pinned base's rigid mode (on a
    /// clamped base, [`Method::eigenvalue_near`]): inverse iteration on the deflated
    /// matrix (module doc), which stays simple and well conditioned through a real
    /// crossing, where the full matrix's pair at 0 is nearly defective. A real
    /// crossing is a zero of its `eta(sigma)`, with `eta'` from `w^H B_1 v / w^H v`.
    pub fn elastic_eigenvalue_near(&self, sigma: f64, guess: C64) -> Result<Tracked> {
        validate_sigma(sigma)?;
        self.inverse_iteration(sigma, guess)
    }

    /// `||A(sigma)||_inf`, the scale of the LU's backward error: computed once per
    /// sigma (the last one is kept: a tracking step asks for it from every track).
    fn norm_inf(&self, sigma: f64) -> f64 {
        let mut last = self.structure.norm.0.lock().unwrap_or_else(|e| e.into_inner());
        match *last {
            Some((bits, norm)) if bits == sigma.to_bits() => norm,
            _ => {
                let mut rows = vec![0.0f64; self.dim()];
                for &(r, _, a0, a1) in &self.structure.entries {
                    rows[r] += (a0 + sigma * a1).abs();
                }
                let norm = rows.into_iter().fold(0.0, f64::max);
                *last = Some((sigma.to_bits(), norm));
                norm
            }
        }
    }

    /// `(A_0 v, A_1 v)` by nested differences of the ghost-extended vector: each
    /// level `δ²` subtracts neighbours of nearly equal size, which is exact in
    /// floating point, so the result is accurate relative to `|A v|`, not `|A||v|`.
    fn apply<T: Scalar>(&self, v: &[T]) -> (Vec<T>, Vec<T>) {
        let n = self.n;
        let w = self.width;
        let gl = self.left.len();
        // First differences dd[p] = y_{p+1-gl} - y_{p-gl}, p = 0 .. gl + n + gr - 1.
        let mut y = vec![T::ZERO; gl + n + 1];
        y[gl + 1..].copy_from_slice(v);
        for (g, rowc) in self.left.iter().enumerate() {
            y[gl - 1 - g] = rowc.iter().fold(T::ZERO, |acc, &(k, c)| acc + v[k - 1] * c);
        }
        let dd: Vec<T> = y.windows(2).map(|p| p[1] - p[0]).collect();
        let delta1 = |x: &[T]| -> Vec<T> { x.windows(2).map(|p| p[1] - p[0]).collect() };
        // s2[q] = δ² y at index q + 1 - gl; the interior part first.
        let mut s2 = delta1(&dd);
        // Right ghosts through their departure from the line through y_{N-1}, y_N,
        // `Z_g = y_{N+g} - y_N - g (y_N - y_{N-1}) = sum_i gamma_i δ²y_{N-i}`: only
        // O(h²|y''|) quantities enter, never the O(|y|) ghost values, so the
        // boundary rows are as accurate as the interior ones.
        let at = |s2: &[T], j: usize| s2[j + gl - 1];
        let z: Vec<T> = self
            .right_curvature
            .iter()
            .map(|row| row.iter().fold(T::ZERO, |acc, &(i, g)| acc + at(&s2, n - i) * g))
            .collect();
        for g in 0..z.len() {
            let zm = if g >= 1 { z[g - 1] } else { T::ZERO };
            let zmm = if g >= 2 { z[g - 2] } else { T::ZERO };
            s2.push(z[g] - zm * 2.0 + zmm);
        }
        let delta2 = |x: &[T]| -> Vec<T> { delta1(&delta1(x)) };
        // s2[i] is δ² at y-index i+1, s4[i] at i+2, s6[i] at i+3.
        let s4 = delta2(&s2);
        let s6 = if w == 3 { delta2(&s4) } else { Vec::new() };
        let (h4, h2) = ((n as f64).powi(4), (n as f64).powi(2));
        let mut a0v = Vec::with_capacity(n);
        let mut a1v = Vec::with_capacity(n);
        for j in 1..=n {
            let i = gl + j;
            let (d4, d2) = if w == 3 {
                (s4[i - 2] - s6[i - 3] * self.c6, s2[i - 1] - s4[i - 2] * self.c4)
            } else {
                (s4[i - 2], s2[i - 1])
            };
            a0v.push(-d4 * h4);
            a1v.push(-d2 * h2 * self.tension(j));
        }
        (a0v, a1v)
    }

    /// Size of the matrix the eigensolvers see: `N`, or `N - 1` for a pinned base
    /// (the rigid mode deflated, module doc).
    fn dim(&self) -> usize {
        if self.problem.has_rigid_mode() {
            self.n - 1
        } else {
            self.n
        }
    }

    /// Entries of the matrix the eigensolvers see: `A` itself, or on a pinned base
    /// the deflated `B = A_ij - s_i A_Nj` (`i, j < N`, module doc), one per position.
    fn operator_entries(&self) -> Vec<(usize, usize, f64, f64)> {
        let entries = self.entries();
        if !self.problem.has_rigid_mode() {
            return entries;
        }
        let last = self.n - 1;
        let last_row: Vec<(usize, f64, f64)> = entries
            .iter()
            .filter(|e| e.0 == last && e.1 < last)
            .map(|&(_, c, a0, a1)| (c, a0, a1))
            .collect();
        let mut out: Vec<(usize, usize, f64, f64)> = entries.into_iter().filter(|e| e.0 < last && e.1 < last).collect();
        for r in 0..last {
            let s = (r + 1) as f64 / self.n as f64;
            out.extend(last_row.iter().map(|&(c, a0, a1)| (r, c, -s * a0, -s * a1)));
        }
        out.sort_by_key(|e| (e.1, e.0));
        let mut merged: Vec<(usize, usize, f64, f64)> = Vec::with_capacity(out.len());
        for e in out {
            match merged.last_mut() {
                Some(m) if (m.0, m.1) == (e.0, e.1) => {
                    m.2 += e.2;
                    m.3 += e.3;
                }
                _ => merged.push(e),
            }
        }
        merged
    }

    /// `(A_0 v, A_1 v)` for the matrix the eigensolvers see, by nested differences
    /// ([`Self::apply`]); on a pinned base `B x = (A x~)_i - s_i (A x~)_N` with
    /// `x~ = (x, 0)`, the grid function `y - y(1) s` of the eigenfunction `y`.
    fn operator_apply<T: Scalar>(&self, v: &[T]) -> (Vec<T>, Vec<T>) {
        if !self.problem.has_rigid_mode() {
            return self.apply(v);
        }
        let n = self.n;
        let mut extended = v.to_vec();
        extended.push(T::ZERO);
        let (mut a0v, mut a1v) = self.apply(&extended);
        let (tip0, tip1) = (a0v[n - 1], a1v[n - 1]);
        a0v.truncate(n - 1);
        a1v.truncate(n - 1);
        for (i, (b0, b1)) in a0v.iter_mut().zip(a1v.iter_mut()).enumerate() {
            let s = (i + 1) as f64 / n as f64;
            *b0 = *b0 - tip0 * s;
            *b1 = *b1 - tip1 * s;
        }
        (a0v, a1v)
    }

    /// The rigid rotation's eigenvalue (a pinned base): the Rayleigh quotient
    /// `r^T A r / r^T r` of the exact discrete eigenvector `r_j = j` (`A r = 0` in exact
    /// arithmetic, module doc), with `eta' = r^T A_1 r / r^T r`; both are rounding.
    fn rigid_eigenvalue(&self, sigma: f64) -> Tracked {
        let r: Vec<C64> = (1..=self.n).map(|j| C64::new(j as f64, 0.0)).collect();
        let (a0r, a1r) = self.apply(&r);
        let rr = dot(&r, &r);
        let ra1r = dot(&r, &a1r);
        Tracked {
            eta: (dot(&r, &a0r) + ra1r * sigma) / rr,
            deta_dsigma: ra1r / rr,
        }
    }

    fn sparse<T: Copy + faer::traits::ComplexField>(
        &self,
        entries: &[(usize, usize, T)],
    ) -> Result<SparseColMat<usize, T>> {
        let triplets: Vec<Triplet<usize, usize, T>> = entries.iter().map(|&(r, c, v)| Triplet::new(r, c, v)).collect();
        SparseColMat::try_new_from_triplets(self.dim(), self.dim(), &triplets)
            .map_err(|e| Error::LinearAlgebra(format!("{} sparse assembly: {e:?}", self.name())))
    }

    /// Sparse LU of the matrix whose entry `k` (of the structure's entries) is
    /// `value(k)`, with `missing` on the diagonal positions the entries lack: on the
    /// cached pattern where there is one, by triplet assembly otherwise. `what` names
    /// the LU in an error.
    fn sparse_lu<T: faer::traits::ComplexField + Copy>(
        &self,
        value: impl Fn(usize) -> T,
        missing: T,
        what: std::fmt::Arguments<'_>,
    ) -> Result<Lu<usize, T>> {
        let lu = match self.structure.sparse_pattern(self.dim()) {
            Some(pattern) => pattern.factor(value, missing),
            None => {
                let entries = &self.structure.entries;
                let entries: Vec<(usize, usize, T)> = (0..entries.len())
                    .map(|k| (entries[k].0, entries[k].1, value(k)))
                    .collect();
                self.sparse(&with_diagonal(entries, self.dim(), missing))?.sp_lu()
            }
        };
        lu.map_err(|e| Error::LinearAlgebra(format!("{} {what}: {e:?}", self.name())))
    }

    /// Complex sparse LU of `A(sigma) - shift I`.
    fn sparse_complex_lu(&self, sigma: f64, shift: C64) -> Result<Lu<usize, C64>> {
        let entries = &self.structure.entries;
        let value = |k: usize| {
            let (r, c, a0, a1) = entries[k];
            let a = C64::new(a0 + sigma * a1, 0.0);
            if r == c {
                a - shift
            } else {
                a
            }
        };
        self.sparse_lu(value, -shift, format_args!("complex LU at shift {shift}"))
    }

    /// Band LU of `A(sigma) - shift I` (the pinned base's rank-one columns as its
    /// border), on the band pattern built on first use.
    fn band_lu<T: Scalar>(&self, sigma: f64, shift: T) -> Result<BandLu<T>> {
        let s = &self.structure;
        let pattern = s.band.get_or_init(|| {
            let entries = s.entries.iter().copied();
            BandPattern::new(self.dim(), s.kl, s.ku, s.border, entries)
        });
        BandLu::factor_shifted(pattern, sigma, shift)
            .map_err(|e| Error::LinearAlgebra(format!("{} LU of A - sI at sigma = {sigma}: {e}", self.name())))
    }

    /// Complex band LU of `A(sigma) - shift I` (the tests hold it against the sparse one).
    #[cfg(test)]
    fn complex_lu(&self, sigma: f64, shift: C64) -> Result<BandLu<C64>> {
        self.band_lu(sigma, shift)
    }

    /// Real sparse LU of `A(sigma) - shift I`: one per spectrum, so the band LU would
    /// save ~1 ms of a spectrum's ~15 (fd4 N = 1400) but change its last bits, which
    /// the committed atlas pins.
    fn real_lu(&self, sigma: f64, shift: f64) -> Result<Lu<usize, f64>> {
        let entries = &self.structure.entries;
        let value = |k: usize| {
            let (r, c, a0, a1) = entries[k];
            a0 + sigma * a1 - if r == c { shift } else { 0.0 }
        };
        self.sparse_lu(value, -shift, format_args!("real LU at shift {shift}"))
    }

    /// Two-sided inverse iteration with `A - g I` from seeded vectors, with faer's
    /// sparse LU ([`Self::iterate`]): every polish and [`Method::eigenvalue_near`].
    ///
    /// Why not the band LU here: its eigenvalues agree (the Rayleigh quotient is
    /// second order in the vectors' errors), but `eta'` is first order, and the band
    /// LU's vectors carry more of the `~ eps ||A||` rounding: at the Hopf point against
    /// shooting's `eta'`, fd4 N = 1400 is off by 4.6e-7 relative with it, 9e-9 with
    /// the sparse LU (fd2 N = 6400: 6.5e-5 against 2e-5), and the exceptional points'
    /// measured noise grows alike. One step of refinement of `v` by the accurate
    /// residual (nested differences) took fd4 only to 2.5e-7: `u`, for which no
    /// accurate `A^T u` exists, dominates.
    fn inverse_iteration(&self, sigma: f64, guess: C64) -> Result<Tracked> {
        let n = self.dim();
        let v = seed_vector(n, 0x9e37_79b9_7f4a_7c15);
        let u = seed_vector(n, 0xd1b5_4a32_d192_ed03);
        self.iterate(sigma, guess, v, u, Steps::POLISH)
            .map(|found| found.tracked)
    }

    /// A spectrum's polish of one value: [`Self::inverse_iteration`] (the eigenvalue
    /// only is kept, second order in the vectors). With the band LU `critical --method
    /// fd4` was ~1.7x faster (3.9 s against 6.8 s under load ~8-10), but near an
    /// exceptional point, where the pair is nearly defective and the Rayleigh quotient
    /// is no longer second order in the vectors, its noisier vectors raised the measured
    /// noise of the exceptional point at sigma = 20.05 from 1e-5 to 2.4e-4 (its error
    /// against shooting from 9e-6 to 2e-5): a lost digit, so the polish keeps the sparse LU.
    fn polish_one(&self, sigma: f64, guess: C64) -> Result<Tracked> {
        self.inverse_iteration(sigma, guess)
    }

    /// [`Self::inverse_iterate`] with the sparse LU of `A - g I` (the polish).
    fn iterate(&self, sigma: f64, guess: C64, v: Vec<C64>, u: Vec<C64>, steps: Steps) -> Result<Found> {
        self.inverse_iterate(sigma, guess, v, u, steps, |shift| self.sparse_complex_lu(sigma, shift))
    }

    /// Two-sided inverse iteration with `A - g I` (`g = guess`, factored by `factor`
    /// and re-factored at the Rayleigh quotient if convergence is slow) from `v` and
    /// `u`: `v <- (A - gI)^{-1} v`, `u <- (A - gI)^{-T} u`, `eta = u^T A v / u^T v`,
    /// `eta' = u^T A_1 v / u^T v` (`u` is the conjugate of the left eigenvector `w`,
    /// so this is `w^H A_1 v / w^H v`). One loop for the polish's sparse LU and the
    /// tracking's band LU, real or complex ([`ShiftedSolve`]).
    fn inverse_iterate<T: Scalar, L: ShiftedSolve<T>>(
        &self,
        sigma: f64,
        guess: T,
        mut v: Vec<T>,
        mut u: Vec<T>,
        steps: Steps,
        factor: impl Fn(T) -> Result<L>,
    ) -> Result<Found<T>> {
        let max_iterations = steps.max;
        let mut shift = guess;
        let mut lu = factor(shift)?;
        // ||A||_inf, wanted only by the stagnation test (computed on first use).
        let mut norm_a = None;
        let mut eta = guess;
        let mut previous_step = f64::INFINITY;
        let mut refactors = 0;
        let mut step = f64::INFINITY;
        for iteration in 1..=max_iterations {
            lu.solve_pair(&mut v, &mut u)?;
            let (a0v, a1v) = self.operator_apply(&v);
            let [uv, ua1v, ua0v] = dots(&u, [&v, &a1v, &a0v]);
            let next = (ua0v + ua1v * sigma) / uv;
            if !next.is_finite() {
                return Err(Error::LinearAlgebra(format!(
                    "{}: inverse iteration at shift {shift} produced a non-finite Rayleigh quotient (u^T v = {uv})",
                    self.name()
                )));
            }
            step = (next - eta).modulus();
            eta = next;
            let scale = eta.modulus().max(1.0);
            let converged = step <= 1e-14 * scale;
            // Fixed point of the rounded iteration: steps stop shrinking while the
            // residual is at the LU's backward error (~eps ||A||); a slow but genuine
            // convergence from a poor guess keeps a large residual.
            // (The residual and the norm only where the cheap tests pass.)
            let stagnated = !converged
                && iteration >= steps.stagnation_from
                && step >= 0.5 * previous_step
                && step <= 1e-6 * scale
                && {
                    let residual = a0v
                        .iter()
                        .zip(&a1v)
                        .zip(&v)
                        .map(|((&a, &b), &x)| (a + b * sigma - eta * x).norm_sqr())
                        .sum::<f64>()
                        .sqrt();
                    residual <= 1e3 * f64::EPSILON * *norm_a.get_or_insert_with(|| self.norm_inf(sigma))
                };
            if iteration >= 2 && (converged || stagnated) {
                return Ok(Found {
                    tracked: Tracked {
                        eta: eta.complex(),
                        deta_dsigma: (ua1v / uv).complex(),
                    },
                    v,
                    u,
                    iterations: iteration,
                });
            }
            if iteration % REFACTOR_EVERY == 0 && refactors < 2 {
                shift = eta;
                lu = factor(shift)?;
                refactors += 1;
            }
            previous_step = step;
        }
        Err(Error::NoConvergence {
            what: format!(
                "{} two-sided inverse iteration (N = {}, sigma = {sigma})",
                self.name(),
                self.n
            ),
            iterations: max_iterations,
            residual: step / eta.modulus().max(1.0),
            start: format!("guess {guess}, last shift {shift}"),
        })
    }

    /// At least the `count` leading eigenvalues before their polish: all of them
    /// densely (`N <= 150`), or the certified set of shift-invert Krylov–Schur with
    /// the LU `lu` names.
    fn certified_values(&self, sigma: f64, count: usize, lu: KrylovLu) -> Result<Vec<C64>> {
        if self.n <= DENSE_MAX_N {
            self.dense_eigenvalues(sigma)
        } else {
            match lu {
                KrylovLu::Sparse => self.shift_invert_eigenvalues(sigma, count, |s| self.real_lu(sigma, s)),
                KrylovLu::Band => self.shift_invert_eigenvalues(sigma, count, |s| self.band_lu(sigma, s)),
            }
        }
    }

    /// All eigenvalues by a dense eigensolver (small N only).
    fn dense_eigenvalues(&self, sigma: f64) -> Result<Vec<C64>> {
        let mut a = Mat::<f64>::zeros(self.dim(), self.dim());
        for &(r, c, a0, a1) in &self.structure.entries {
            a[(r, c)] = a0 + sigma * a1;
        }
        let mut values = a
            .eigenvalues()
            .map_err(|e| Error::LinearAlgebra(format!("{} dense eigenvalues: {e:?}", self.name())))?;
        values.extend(self.rigid_value(sigma));
        Ok(values)
    }

    /// The rigid mode's eigenvalue where the base is pinned (the eigensolvers see
    /// the deflated matrix, which lacks it).
    fn rigid_value(&self, sigma: f64) -> Option<C64> {
        self.problem.has_rigid_mode().then(|| self.rigid_eigenvalue(sigma).eta)
    }

    /// At least the `count` leading eigenvalues by shift-invert Krylov–Schur around
    /// `s = sigma²/4` (the largest real part any eigenvalue can have), enlarging the
    /// computed set until `leading_set_is_certified` holds.
    fn shift_invert_eigenvalues<L: RealSolve>(
        &self,
        sigma: f64,
        count: usize,
        factor: impl Fn(f64) -> Result<L>,
    ) -> Result<Vec<C64>> {
        let n = self.dim();
        let mut shift = sigma * sigma / 4.0;
        let mut lu = None;
        for _ in 0..3 {
            match factor(shift) {
                Ok(f) => {
                    lu = Some(f);
                    break;
                }
                Err(_) => shift = shift * (1.0 + 1e-3) + 1.0,
            }
        }
        let op = ShiftInvert {
            lu: lu.ok_or_else(|| {
                Error::LinearAlgebra(format!("{}: LU of A - sI failed near s = {shift}", self.name()))
            })?,
            n,
        };
        let v0 = faer::Col::<f64>::from_fn(n, |i| seed_real(i, 0x2545_f491_4f6c_dd1d));
        // |mu| scale for the (absolute) Ritz residual tolerance.
        let mut x = Mat::<f64>::from_fn(n, 1, |i, _| v0[i]);
        for _ in 0..3 {
            let nrm = x.norm_l2();
            x = Mat::from_fn(n, 1, |i, _| x[(i, 0)] / nrm);
            op.lu.solve(x.as_mut());
        }
        let mu_scale = x.norm_l2();
        let cap = n / 2;
        let mut m = (count + 2).min(cap);
        loop {
            let params = PartialEigenParams {
                min_dim: (2 * m).max(32).min(n),
                max_dim: (4 * m).max(64).min(n),
                ..Default::default()
            };
            let mut vecs = Mat::<C64>::zeros(n, m);
            let mut mus = vec![C64::new(0.0, 0.0); m];
            let mut mem = MemBuffer::new(partial_eigen_scratch(&op, m, Par::Seq, params));
            let info = partial_eigen(
                vecs.as_mut(),
                &mut mus,
                &op,
                v0.as_ref(),
                1e-12 * mu_scale,
                Par::Seq,
                MemStack::new(&mut mem),
                params,
            );
            let got = info.n_converged_eigen.min(m);
            let values: Vec<C64> = mus[..got]
                .iter()
                .filter(|mu| mu.norm() > 0.0)
                .map(|&mu| C64::new(shift, 0.0) + mu.inv())
                .collect();
            if got + 1 >= m && leading_set_is_certified(&values, shift, sigma, count) {
                let mut values = values;
                values.extend(self.rigid_value(sigma));
                return Ok(values);
            }
            if m >= cap {
                return Err(Error::NoConvergence {
                    what: format!(
                        "{} shift-invert Krylov-Schur: leading {count} eigenvalues not certified (N = {}, sigma = {sigma})",
                        self.name(),
                        self.n
                    ),
                    iterations: m,
                    residual: f64::NAN,
                    start: format!("shift {shift}, {got} of {m} eigenvalues converged"),
                });
            }
            m = (2 * m).min(cap);
        }
    }

    /// Polishes the leading `count` of `values` (upper members; conjugates follow)
    /// by inverse iteration. A polish that fails or jumps to another eigenvalue
    /// keeps the solver's value.
    fn polished(&self, sigma: f64, values: Vec<C64>, count: usize) -> Vec<C64> {
        // A pinned base's rigid value is exact as listed, and the deflated matrix
        // the polish works on does not have it: it neither merges with nor repels
        // an eigenvalue passing close to 0 (a real crossing).
        let rigid = self.rigid_value(sigma);
        let all: Vec<C64> = sort_leading(values);
        let mut upper: Vec<C64> = Vec::new();
        for &z in all.iter().take(count).filter(|&&z| Some(z) != rigid) {
            let z = if z.im < 0.0 { z.conj() } else { z };
            if !upper.iter().any(|u| (u - z).norm() <= 1e-8 * z.norm().max(1.0)) {
                upper.push(z);
            }
        }
        // The polish must stay closer to z than half the distance to any other
        // computed eigenvalue (z's conjugate is the same pair); the solver's own
        // error (~eps N⁴, from the LU) is far below that.
        let separation = |z: C64| {
            let tiny = 1e-12 * z.norm().max(1.0);
            all.iter()
                .filter(|&&w| Some(w) != rigid)
                .filter(|w| (*w - z).norm() > tiny && (w.conj() - z).norm() > tiny)
                .map(|w| (w - z).norm())
                .fold(f64::INFINITY, f64::min)
        };
        // Each value's polish is its own inverse iteration: on the cores (rayon), in order.
        let mut refined: Vec<C64> = upper
            .par_iter()
            .map(|&z| match self.polish_one(sigma, z) {
                Ok(t) if (t.eta - z).norm() < 0.5 * separation(z) => C64::new(t.eta.re, t.eta.im.abs()),
                _ => z,
            })
            .collect();
        refined.extend(rigid);
        close_under_conjugation(&refined)
    }
}

/// Can the `count` leading eigenvalues be read off `values`, the eigenvalues of
/// `A` nearest to the real shift `s >= 0` (every other one lies at distance
/// `>= r = max |z - s|`)?
///
/// For `L y = eta y`, `||y|| = 1`, integrating by parts with the boundary
/// conditions gives `eta = -||y''||² - sigma ∫ y'' ȳ`, and `|∫ y'' ȳ| <= ||y''||`, so
/// with `t = ||y''||`: `|eta + t²| <= sigma t`. Every eigenvalue lies in a disc
/// `D(-t², sigma t)`, hence `Re eta <= sigma²/4`; those with `Re eta >= x` have
/// `t <= t_x = (sigma + sqrt(sigma² - 4x))/2` and `|eta - s| <= t_x² + s + sigma t_x`.
/// If that bound is below `r`, with `x` the `count`-th largest real part found, no
/// eigenvalue outside `values` can be among the leading `count`. Resolved discrete
/// spectra obey the same bound; under-resolved fd4 spectra (`sqrt(sigma) ~ N`)
/// overshoot `sigma²/4` by up to ~6%, so the discs are taken with
/// `REGION_SAFETY * sigma` (checked against dense spectra in the tests).
fn leading_set_is_certified(values: &[C64], s: f64, sigma: f64, count: usize) -> bool {
    let sigma = REGION_SAFETY * sigma;
    if values.len() <= count {
        return false;
    }
    let sorted = sort_leading(values.to_vec());
    let x = sorted[count - 1].re;
    let r = values.iter().map(|z| (z - s).norm()).fold(0.0, f64::max);
    let disc = sigma * sigma - 4.0 * x;
    if disc < 0.0 {
        return true;
    }
    let t = 0.5 * (sigma + disc.sqrt());
    t * t + s + sigma * t < r * (1.0 - 1e-9)
}

/// A condition given by its weights over the offsets `-half ..= half`.
fn centred(w: &[f64]) -> Condition {
    let half = (w.len() / 2) as i64;
    w.iter().enumerate().map(|(i, &c)| (i as i64 - half, c)).collect()
}

/// `180 h² y''` at a boundary point in sixth-order centred form.
const CENTRED_D2_SIXTH: [f64; 7] = [2.0, -27.0, 270.0, -490.0, 270.0, -27.0, 2.0];

/// The base's ghost conditions at `s = 0` and the ghosts they determine (module doc).
fn left_conditions(order: Order, base: Base) -> (Vec<Condition>, Vec<i64>) {
    match (order, base) {
        // y_{-1} = y_1: y'(0) = 0.
        (Order::Second, Base::Clamped) => (vec![vec![(1, 1.0), (-1, -1.0)]], vec![-1]),
        // y_{-1} - 2 y_0 + y_1 = 0: y''(0) = 0 (y_0 = 0 drops out).
        (Order::Second, Base::Pinned) => (vec![vec![(1, 1.0), (0, -2.0), (-1, 1.0)]], vec![-1]),
        (Order::Fourth, base) => {
            let condition = match base {
                Base::Clamped => centred(&[-1.0, 9.0, -45.0, 0.0, 45.0, -9.0, 1.0]),
                Base::Pinned => centred(&CENTRED_D2_SIXTH),
            };
            (
                vec![condition, forward_difference(8, -3), forward_difference(8, -2)],
                vec![-1, -2, -3],
            )
        }
    }
}

/// The free end's ghost conditions at `s = 1` (`y''(1) = y'''(1) = 0`) and their ghosts.
fn right_conditions(order: Order) -> (Vec<Condition>, Vec<i64>) {
    match order {
        Order::Second => (
            vec![
                vec![(1, 1.0), (0, -2.0), (-1, 1.0)],
                vec![(2, 1.0), (1, -2.0), (-1, 2.0), (-2, -1.0)],
            ],
            vec![1, 2],
        ),
        Order::Fourth => (
            vec![
                centred(&CENTRED_D2_SIXTH),
                centred(&[-7.0, 72.0, -338.0, 488.0, 0.0, -488.0, 338.0, -72.0, 7.0]),
                forward_difference(8, -4),
                forward_difference(8, -5),
            ],
            vec![1, 2, 3, 4],
        ),
    }
}

/// Solves the ghost conditions for the ghost values in terms of the unknowns.
/// `unknown(t)` maps an offset to an unknown's `k`, or `None` for `y_0 = 0`.
fn eliminate_ghosts(
    conds: &[Condition],
    ghosts: &[i64],
    unknown: impl Fn(i64) -> Option<usize>,
) -> Result<Vec<GhostRow>> {
    let g = ghosts.len();
    let kmax = conds
        .iter()
        .flatten()
        .filter(|(t, _)| !ghosts.contains(t))
        .filter_map(|&(t, _)| unknown(t))
        .max()
        .unwrap_or(0);
    let m = Mat::<f64>::from_fn(g, g, |r, c| {
        conds[r].iter().filter(|(t, _)| *t == ghosts[c]).map(|(_, v)| v).sum()
    });
    let rhs = Mat::<f64>::from_fn(g, kmax + 1, |r, k| {
        -conds[r]
            .iter()
            .filter(|(t, _)| !ghosts.contains(t) && unknown(*t) == Some(k))
            .map(|(_, v)| v)
            .sum::<f64>()
    });
    let x = m.partial_piv_lu().solve(&rhs);
    let rows: Vec<GhostRow> = (0..g)
        .map(|gi| {
            (0..=kmax)
                .filter(|&k| x[(gi, k)] != 0.0)
                .map(|k| (k, x[(gi, k)]))
                .collect()
        })
        .collect();
    if rows.iter().flatten().any(|(_, c)| !c.is_finite()) {
        return Err(Error::LinearAlgebra("ghost-point conditions are singular".into()));
    }
    Ok(rows)
}

/// `Δ^m` over `y_{j0 .. j0+m}`: `sum_k (-1)^(m-k) C(m,k) y_{j0+k}`.
fn forward_difference(m: usize, j0: i64) -> Condition {
    let mut c = 1.0;
    (0..=m)
        .map(|k| {
            if k > 0 {
                c = c * (m + 1 - k) as f64 / k as f64;
            }
            let sign = if (m - k).is_multiple_of(2) { 1.0 } else { -1.0 };
            (j0 + k as i64, sign * c)
        })
        .collect()
}

/// Adds `value` on the diagonal positions missing from `entries` (so a shift
/// reaches every row even where `A` has a structural zero on the diagonal).
fn with_diagonal<T: Copy>(mut entries: Vec<(usize, usize, T)>, n: usize, value: T) -> Vec<(usize, usize, T)> {
    let mut has = vec![false; n];
    for &(r, c, _) in &entries {
        if r == c {
            has[r] = true;
        }
    }
    entries.extend((0..n).filter(|&i| !has[i]).map(|i| (i, i, value)));
    entries
}

/// Solves by the Krylov–Schur operator (the development measurements count them).
#[cfg(test)]
static SOLVES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// Which LU of `A - sI` a Krylov–Schur set uses: faer's sparse one, whose Ritz values
/// [`Method::spectrum`] polishes (the polish starts from their bits, which the
/// committed atlas pins), or the band LU ([`BandLu`]), for the scan's
/// re-certification, which only asks which eigenvalues are leading
/// (`tracking::agrees_with_certified`: the tracked values against these to `10 eps
/// ||A||`). Measured (`measure_spectrum_phases`, count 8 and 12, sigma 0 .. 200): the
/// band LU's Ritz values lie as near the polished ones as the sparse LU's (0.002-0.19
/// `eps ||A||_inf` against 0.002-0.16 on clamped/tip fd4 and fd2; 0.09-7.2 against
/// 0.2-11.8 on pinned/tip fd4), and the set costs ~10% less (fd2 N = 6400: 27-30 ms
/// against 29-31 ms; the real factor 0.2 against 0.9 ms): faer's Arnoldi
/// orthogonalisation of its 64 vectors, not the 64 solves, is most of a set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum KrylovLu {
    Sparse,
    Band,
}

/// A real LU as the Krylov–Schur operator applies it: `x <- (A - sI)^{-1} x` per column.
trait RealSolve: Sync + std::fmt::Debug {
    fn solve(&self, x: MatMut<'_, f64>);
}

impl RealSolve for Lu<usize, f64> {
    fn solve(&self, x: MatMut<'_, f64>) {
        self.solve_in_place(x);
    }
}

impl RealSolve for BandLu<f64> {
    fn solve(&self, mut x: MatMut<'_, f64>) {
        let mut column = vec![0.0; x.nrows()];
        for j in 0..x.ncols() {
            column.iter_mut().enumerate().for_each(|(i, c)| *c = x[(i, j)]);
            BandLu::solve(self, &mut column);
            column.iter().enumerate().for_each(|(i, &c)| x[(i, j)] = c);
        }
    }
}

/// `(A - sI)^{-1}` as an operator for the Krylov–Schur eigensolver.
#[derive(Debug)]
struct ShiftInvert<L> {
    lu: L,
    n: usize,
}

impl<L: RealSolve> LinOp<f64> for ShiftInvert<L> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.n
    }
    fn ncols(&self) -> usize {
        self.n
    }
    fn apply(&self, mut out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _stack: &mut MemStack) {
        #[cfg(test)]
        SOLVES.fetch_add(rhs.ncols(), std::sync::atomic::Ordering::Relaxed);
        out.copy_from(rhs);
        self.lu.solve(out);
    }
    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, stack: &mut MemStack) {
        self.apply(out, rhs, par, stack);
    }
}

/// `x <- M^{-1} x` (or `M^{-T} x`) with a sparse LU, then `x <- x/||x||`.
fn sparse_solve(lu: &Lu<usize, C64>, x: &mut [C64], transpose: bool) -> Result<()> {
    let mut m = Mat::<C64>::from_fn(x.len(), 1, |i, _| x[i]);
    if transpose {
        lu.solve_transpose_in_place(m.as_mut());
    } else {
        lu.solve_in_place(m.as_mut());
    }
    x.iter_mut().enumerate().for_each(|(i, z)| *z = m[(i, 0)]);
    normalise(x)
}

/// `x <- x / ||x||`.
fn normalise<T: Scalar>(x: &mut [T]) -> Result<()> {
    let norm = x.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(Error::LinearAlgebra(format!("LU solve gave a vector of norm {norm}")));
    }
    x.iter_mut().for_each(|z| *z = *z / norm);
    Ok(())
}

/// [`normalise`] of `v`, then of `u` (the same error first), their sums of squares
/// in one pass: two independent chains, each [`normalise`]'s operation for operation.
fn normalise_pair<T: Scalar>(v: &mut [T], u: &mut [T]) -> Result<()> {
    let (mut sv, mut su) = (0.0f64, 0.0f64);
    for (a, b) in v.iter().zip(u.iter()) {
        sv += a.norm_sqr();
        su += b.norm_sqr();
    }
    // Lengths differ only by a caller's mistake: the rest of the longer, in order.
    sv += v.iter().skip(u.len()).map(|z| z.norm_sqr()).sum::<f64>();
    su += u.iter().skip(v.len()).map(|z| z.norm_sqr()).sum::<f64>();
    let (nv, nu) = (sv.sqrt(), su.sqrt());
    for norm in [nv, nu] {
        if !(norm.is_finite() && norm > 0.0) {
            return Err(Error::LinearAlgebra(format!("LU solve gave a vector of norm {norm}")));
        }
    }
    v.iter_mut().for_each(|z| *z = *z / nv);
    u.iter_mut().for_each(|z| *z = *z / nu);
    Ok(())
}

/// A factored `A - g I` as inverse iteration uses it: the polish's sparse LU or the
/// tracking's band LU.
trait ShiftedSolve<T> {
    /// `v <- (A - gI)^{-1} v / ||.||` and `u <- (A - gI)^{-T} u / ||.||`.
    fn solve_pair(&self, v: &mut [T], u: &mut [T]) -> Result<()>;
}

impl ShiftedSolve<C64> for Lu<usize, C64> {
    fn solve_pair(&self, v: &mut [C64], u: &mut [C64]) -> Result<()> {
        sparse_solve(self, v, false)?;
        sparse_solve(self, u, true)
    }
}

impl<T: Scalar> ShiftedSolve<T> for BandLu<T> {
    /// Both solves in one pair of interleaved sweeps ([`BandLu::solve_pair`]).
    fn solve_pair(&self, v: &mut [T], u: &mut [T]) -> Result<()> {
        BandLu::solve_pair(self, v, u);
        normalise_pair(v, u)
    }
}

/// A converged inverse iteration: the eigenvalue, its right and (transposed) left
/// vectors (real for a real shift in the tracking), and the steps it took.
#[derive(Debug, Clone)]
struct Found<T = C64> {
    tracked: Tracked,
    v: Vec<T>,
    u: Vec<T>,
    iterations: usize,
}

/// Bilinear `u^T v` (no conjugation).
fn dot<T: Scalar>(u: &[T], v: &[T]) -> T {
    u.iter().zip(v).fold(T::ZERO, |acc, (&a, &b)| acc + a * b)
}

/// `[dot(u, x_0), dot(u, x_1), dot(u, x_2)]` in one pass: three independent chains,
/// each [`dot`]'s operation for operation (the same bits, overlapped).
fn dots<T: Scalar>(u: &[T], xs: [&[T]; 3]) -> [T; 3] {
    let mut acc = [T::ZERO; 3];
    for (i, &a) in u.iter().enumerate().take(xs.iter().map(|x| x.len()).min().unwrap_or(0)) {
        for (s, x) in acc.iter_mut().zip(xs) {
            *s = *s + a * x[i];
        }
    }
    acc
}

/// Deterministic pseudo-random entry in `[-1, 1)` (splitmix64 of `i` and `seed`).
fn seed_real(i: usize, seed: u64) -> f64 {
    let z = crate::stats::SplitMix64::nth(seed, i as u64);
    (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// Deterministic complex starting vector (no eigenvector is orthogonal to it in practice).
fn seed_vector(n: usize, seed: u64) -> Vec<C64> {
    (0..n)
        .map(|i| C64::new(seed_real(2 * i, seed), seed_real(2 * i + 1, seed)))
        .collect()
}

impl Method for FiniteDifference {
    fn problem(&self) -> Problem {
        self.problem
    }

    fn name(&self) -> &'static str {
        match self.order {
            Order::Second => "fd2",
            Order::Fourth => "fd4",
        }
    }
    fn resolution(&self) -> Option<usize> {
        Some(self.n)
    }
    fn convergence(&self) -> Convergence {
        Convergence::Algebraic {
            order: match self.order {
                Order::Second => 2.0,
                Order::Fourth => 4.0,
            },
        }
    }
    /// The `count` leading eigenvalues; `count <= N/4`, the modes with at least
    /// eight grid intervals per wavelength (mode k has wavelength ~ 2/(k - 1/2)).
    fn spectrum(&self, sigma: f64, count: usize) -> Result<Spectrum> {
        let sigma = validate_sigma(sigma)?;
        validate_count(self.name(), count, self.n / 4)?;
        self.time_limit.check(
            spectrum_seconds(self.n, count),
            "count",
            count as f64,
            &format!(
                "{} eigenvalues of {} at N = {} by shift-invert Krylov iteration (time ~ N count^2 + count^3)",
                count,
                self.name(),
                self.n
            ),
            &format!("lower --count or --n (N <= {DENSE_MAX_N} computes all N/4 densely)"),
        )?;
        let values = self.certified_values(sigma, count, KrylovLu::Sparse)?;
        let values = self.polished(sigma, values, count);
        Ok(Spectrum::new(
            self.problem,
            sigma,
            self.name(),
            Some(self.n),
            values,
            count,
        ))
    }
    fn eigenvalue_near(&self, sigma: f64, guess: C64) -> Result<Tracked> {
        let sigma = validate_sigma(sigma)?;
        if !(guess.re.is_finite() && guess.im.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "guess",
                value: if guess.re.is_finite() { guess.im } else { guess.re },
                reason: "must be a finite complex number".into(),
            });
        }
        if !self.problem.has_rigid_mode() {
            return self.inverse_iteration(sigma, guess);
        }
        // The deflated matrix's eigenvalue nearest the guess, or the rigid mode's if
        // that lies nearer (or the iteration fails from a guess at the rigid mode).
        let rigid = self.rigid_eigenvalue(sigma);
        let at_rigid = (guess - rigid.eta).norm() <= RIGID_TOLERANCE * guess.norm().max(1.0);
        match self.inverse_iteration(sigma, guess) {
            Ok(t) if (t.eta - guess).norm() < (rigid.eta - guess).norm() => Ok(t),
            Ok(_) => Ok(rigid),
            Err(_) if at_rigid => Ok(rigid),
            Err(e) => Err(e),
        }
    }
    fn with_resolution(&self, n: usize) -> Result<Box<dyn Method>> {
        Ok(Box::new(
            FiniteDifference::for_problem(self.problem, self.order, n)?.with_time_limit(self.time_limit),
        ))
    }
    /// By tracking ([`FiniteDifference::tracked_scan`], its guards in the `tracking`
    /// module doc) where shift-invert is the path (`N > 150`); a dense spectrum per
    /// point below, where one costs milliseconds.
    fn scan(&self, sigmas: &[f64], count: usize, progress: &dyn Progress) -> Result<Vec<Vec<C64>>> {
        if self.n <= DENSE_MAX_N || count + TRACK_EXTRA > self.n / 4 {
            return sigmas
                .iter()
                .map(|&sigma| {
                    let values = self.spectrum(sigma, count)?.eigenvalues;
                    progress.advance(1);
                    Ok(values)
                })
                .collect();
        }
        self.tracked_scan(sigmas, count, progress).map(|(values, _)| values)
    }
    /// By block shift-invert at `target` (the `near` module) for one or two values
    /// where shift-invert is the path (`N > 150`), from a full spectrum otherwise or
    /// where the block does not converge. On a pinned base the rigid value is a
    /// candidate beside the deflated matrix's values; where it lies at the target
    /// (a real crossing's values nearest 0) it is one of the `k` and the block follows
    /// `k - 1` values of `B` (another value of `B` as near would be a double
    /// eigenvalue at 0, which the deflation separates, module doc).
    fn values_near(&self, sigma: f64, target: f64, k: usize, count: usize) -> Result<Vec<C64>> {
        let sigma = validate_sigma(sigma)?;
        validate_count(self.name(), count, self.n / 4)?;
        if !target.is_finite() {
            return Err(Error::InvalidParameter {
                name: "target",
                value: target,
                reason: "must be finite".into(),
            });
        }
        if self.n <= DENSE_MAX_N || !(1..=2).contains(&k) {
            return nearest_in_spectrum(self, sigma, target, k, count);
        }
        let rigid = self.rigid_value(sigma);
        let at_target = rigid.is_some_and(|r| (r - target).norm() <= RIGID_TOLERANCE * target.abs().max(1.0));
        let m = k - usize::from(at_target);
        let mut values = if m == 0 {
            Vec::new()
        } else {
            match self.block_near(sigma, target, m) {
                Ok(Some(v)) => v,
                // Not converged, or an exactly singular shift twice: a full spectrum.
                Ok(None) | Err(_) => return nearest_in_spectrum(self, sigma, target, k, count),
            }
        };
        values.extend(rigid);
        values.sort_by(|a, b| (a - target).norm().total_cmp(&(b - target).norm()));
        values.truncate(k);
        Ok(values)
    }
    /// A tracked point costs about `TRACKING_FRACTION` of a certified spectrum.
    fn scan_estimate(&self, points: usize, each: f64) -> f64 {
        if self.n <= DENSE_MAX_N {
            return points as f64 * each;
        }
        points as f64 * each * TRACKING_FRACTION
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Roots of `1 + cos k cosh k = 0` by bisection (the sigma = 0 eigenvalues are `-k⁴`).
    fn clamped_free_k(brackets: &[(f64, f64)]) -> Vec<f64> {
        let f = |k: f64| 1.0 + k.cos() * k.cosh();
        brackets
            .iter()
            .map(|&(mut a, mut b)| {
                assert!(f(a) * f(b) < 0.0);
                for _ in 0..200 {
                    let m = 0.5 * (a + b);
                    if f(a) * f(m) <= 0.0 {
                        b = m;
                    } else {
                        a = m;
                    }
                }
                0.5 * (a + b)
            })
            .collect()
    }

    fn observed_order(coarse: f64, fine: f64) -> f64 {
        (coarse / fine).log2()
    }

    fn check_sigma0_order(order: Order, ns: [usize; 3], expected: f64) {
        let ks = clamped_free_k(&[(1.5, 2.5), (4.0, 5.0), (7.5, 8.5)]);
        let errors: Vec<Vec<f64>> = ns
            .iter()
            .map(|&n| {
                let s = FiniteDifference::new(order, n).unwrap().spectrum(0.0, 3).unwrap();
                s.eigenvalues
                    .iter()
                    .zip(&ks)
                    .map(|(z, k)| {
                        let exact = -k.powi(4);
                        assert_eq!(z.im, 0.0, "sigma = 0 eigenvalues are real");
                        (z.re - exact).abs() / exact.abs()
                    })
                    .collect()
            })
            .collect();
        for mode in 0..3 {
            for w in 0..2 {
                let p = observed_order(errors[w][mode], errors[w + 1][mode]);
                assert!(
                    (p - expected).abs() <= 0.2,
                    "{order:?} mode {mode}: order {p} between N = {} and {} (errors {:?})",
                    ns[w],
                    ns[w + 1],
                    errors
                );
            }
        }
    }

    #[test]
    fn fd2_sigma_zero_reproduces_minus_k4_at_second_order() {
        // 160 takes the shift-invert path, the others the dense one.
        check_sigma0_order(Order::Second, [40, 80, 160], 2.0);
    }

    #[test]
    fn fd4_sigma_zero_reproduces_minus_k4_at_fourth_order() {
        check_sigma0_order(Order::Fourth, [40, 80, 160], 4.0);
    }

    /// Order from three resolutions without a reference: `|eta_N - eta_2N| / |eta_2N - eta_4N|`.
    fn self_convergence_order(order: Order, ns: [usize; 3], sigma: f64, guess: C64) -> f64 {
        let eta: Vec<C64> = ns
            .iter()
            .map(|&n| {
                FiniteDifference::new(order, n)
                    .unwrap()
                    .eigenvalue_near(sigma, guess)
                    .unwrap()
                    .eta
            })
            .collect();
        observed_order((eta[0] - eta[1]).norm(), (eta[1] - eta[2]).norm())
    }

    #[test]
    fn fd2_converges_at_second_order_near_the_hopf_point() {
        let p = self_convergence_order(Order::Second, [100, 200, 400], 37.7, C64::new(0.0, 191.0));
        assert!((p - 2.0).abs() <= 0.1, "observed order {p}");
    }

    #[test]
    fn fd4_converges_at_fourth_order_near_the_hopf_point() {
        let p = self_convergence_order(Order::Fourth, [40, 80, 160], 37.7, C64::new(0.0, 191.0));
        assert!((p - 4.0).abs() <= 0.2, "observed order {p}");
    }

    #[test]
    fn spectrum_at_sigma_40_comes_in_conjugate_pairs_with_an_unstable_leading_pair() {
        for (order, n) in [
            (Order::Second, 60),
            (Order::Second, 400),
            (Order::Fourth, 60),
            (Order::Fourth, 200),
        ] {
            let s = FiniteDifference::new(order, n).unwrap().spectrum(40.0, 6).unwrap();
            assert_eq!(s.eigenvalues.len(), 6);
            for z in &s.eigenvalues {
                if z.im != 0.0 {
                    assert!(
                        s.eigenvalues.iter().any(|w| *w == z.conj()),
                        "{order:?} N = {n}: {z} has no conjugate in {:?}",
                        s.eigenvalues
                    );
                }
            }
            let lead = s.leading().unwrap();
            assert!(lead.re > 0.0 && lead.im > 0.0, "{order:?} N = {n}: leading {lead}");
        }
    }

    /// The six leading values, polished as a spectrum polishes them, from the dense
    /// eigenvalues, from shift-invert Krylov–Schur with the sparse LU (a spectrum's), and
    /// with the band LU (with its dense border on a pinned base: the re-certification's).
    fn six_polished_three_ways(fd: &FiniteDifference, sigma: f64) -> (Vec<C64>, Vec<C64>, Vec<C64>) {
        let dense = fd.polished(sigma, fd.dense_eigenvalues(sigma).unwrap(), 6);
        let krylov = |values: Vec<C64>| fd.polished(sigma, values, 6);
        let sparse = krylov(fd.shift_invert_eigenvalues(sigma, 6, |s| fd.real_lu(sigma, s)).unwrap());
        let band = krylov(fd.shift_invert_eigenvalues(sigma, 6, |s| fd.band_lu(sigma, s)).unwrap());
        (dense, sparse, band)
    }

    #[test]
    fn shift_invert_agrees_with_the_dense_spectrum() {
        for order in [Order::Second, Order::Fourth] {
            let fd = FiniteDifference::new(order, 120).unwrap();
            for sigma in [0.0, 20.0, 40.0, 175.0, 1000.0] {
                let (dense, sparse, band) = six_polished_three_ways(&fd, sigma);
                for k in 0..6 {
                    let tol = 1e-10 * dense[k].norm().max(1.0);
                    assert!(
                        (dense[k] - sparse[k]).norm() <= tol && (dense[k] - band[k]).norm() <= tol,
                        "{order:?} sigma {sigma} #{k}: dense {} shift-invert {} (band LU {})",
                        dense[k],
                        sparse[k],
                        band[k]
                    );
                }
            }
        }
    }

    /// The deflated matrix `B` of a pinned base has the spectrum of the full `A` without
    /// its eigenvalue 0: the dense eigenvalues of `A` (assembled directly) match those
    /// of `B` plus the rigid value, and shift-invert agrees with the dense path. Not
    /// near a real crossing: at sigma = 20 (pinned/tip, an eigenvalue at -2.31 about to
    /// cross 0) the dense eigenvalues of `A` itself put the rigid one at -2e-5, the
    /// near-defective pair's rounding that the deflation removes.
    #[test]
    fn the_deflated_pinned_operator_keeps_every_eigenvalue_but_the_rigid_one() {
        for load in [crate::problem::Load::Tip, crate::problem::Load::Distributed] {
            let problem = Problem::new(Base::Pinned, load);
            for order in [Order::Second, Order::Fourth] {
                let fd = FiniteDifference::for_problem(problem, order, 120).unwrap();
                for sigma in [0.0, 50.0, 100.0] {
                    let mut a = Mat::<f64>::zeros(fd.n, fd.n);
                    for (r, c, a0, a1) in fd.entries() {
                        a[(r, c)] = a0 + sigma * a1;
                    }
                    let full = sort_leading(a.eigenvalues().unwrap());
                    let deflated = sort_leading(fd.dense_eigenvalues(sigma).unwrap());
                    // The leading 12 (resolved) values; eps ||A|| ~ 1e-6 here.
                    for k in 0..12 {
                        assert!(
                            (full[k] - deflated[k]).norm() <= 1e-5 * full[k].norm().max(1.0),
                            "{} {order:?} sigma {sigma} #{k}: A {} vs B {}",
                            problem.label(),
                            full[k],
                            deflated[k]
                        );
                    }
                    let (dense, sparse, band) = six_polished_three_ways(&fd, sigma);
                    for k in 0..6 {
                        let tol = 1e-10 * dense[k].norm().max(1.0);
                        assert!(
                            (dense[k] - sparse[k]).norm() <= tol && (dense[k] - band[k]).norm() <= tol,
                            "{} {order:?} sigma {sigma} #{k}: dense {} shift-invert {} (band LU {})",
                            problem.label(),
                            dense[k],
                            sparse[k],
                            band[k]
                        );
                    }
                }
            }
        }
    }

    /// The certificate in `leading_set_is_certified` needs every discrete
    /// eigenvalue inside `D(-t², REGION_SAFETY sigma t)` for some `t >= 0`
    /// (`D(-t², sigma t)` for the continuous L), resolved or not.
    #[test]
    fn every_discrete_eigenvalue_obeys_the_energy_bound() {
        for (problem, order) in Problem::ALL
            .into_iter()
            .flat_map(|p| [(p, Order::Second), (p, Order::Fourth)])
        {
            for n in [12, 25, 48, 100] {
                let fd = FiniteDifference::for_problem(problem, order, n).unwrap();
                for sigma in [0.0, 20.05, 37.7, 174.6, 1000.0, 1.0e4] {
                    let sig = REGION_SAFETY * sigma;
                    // The rigid value is 0 (inside every disc) up to its rounding.
                    let rigid = fd.rigid_value(sigma);
                    for z in fd
                        .dense_eigenvalues(sigma)
                        .unwrap()
                        .into_iter()
                        .filter(|&z| Some(z) != rigid)
                    {
                        // |z + τ|² <= sig² τ for some τ = t² >= 0: a quadratic in τ.
                        let tau = (0.5 * sig * sig - z.re).max(0.0);
                        let g = (z.re + tau).powi(2) + z.im * z.im - sig * sig * tau;
                        assert!(
                            g <= 1e-9 * z.norm_sqr(),
                            "{} {order:?} N {n} sigma {sigma}: {z} lies outside the discs",
                            problem.label()
                        );
                    }
                }
            }
        }
    }

    /// The band LU (with the pinned base's dense border) is backward stable on every
    /// operator, as faer's general sparse LU is: residual `||(A - sI) x - b||_inf <=
    /// 10 N eps ||A - sI||_inf ||x||_inf`, for `x = (A - sI)^{-1} b` and `(A - sI)^{-T} b`.
    #[test]
    fn the_band_lu_is_backward_stable_on_every_operator() {
        for (problem, order, n) in Problem::ALL
            .into_iter()
            .flat_map(|p| [(p, Order::Second, 40), (p, Order::Fourth, 60), (p, Order::Fourth, 400)])
        {
            let fd = FiniteDifference::for_problem(problem, order, n).unwrap();
            let (sigma, shift) = (37.7, C64::new(3.0, 191.0));
            let band = fd.complex_lu(sigma, shift).unwrap();
            let sparse = fd.sparse_complex_lu(sigma, shift).unwrap();
            let dim = fd.dim();
            let b = seed_vector(dim, 11);
            let residual = |x: &[C64], transpose: bool| {
                let mut r: Vec<C64> = (0..dim).map(|i| -b[i] - shift * x[i]).collect();
                for &(row, col, a0, a1) in &fd.structure.entries {
                    let (i, j) = if transpose { (col, row) } else { (row, col) };
                    r[i] += x[j] * (a0 + sigma * a1);
                }
                r.iter().map(|z| z.norm()).fold(0.0, f64::max)
            };
            let bound = |x: &[C64]| {
                10.0 * dim as f64
                    * f64::EPSILON
                    * (fd.norm_inf(sigma) + shift.norm())
                    * x.iter().map(|z| z.norm()).fold(0.0, f64::max)
            };
            for transpose in [false, true] {
                let mut x = b.clone();
                let mut m = Mat::<C64>::from_fn(dim, 1, |i, _| b[i]);
                if transpose {
                    band.solve_transpose(&mut x);
                    sparse.solve_transpose_in_place(m.as_mut());
                } else {
                    band.solve(&mut x);
                    sparse.solve_in_place(m.as_mut());
                }
                let y: Vec<C64> = (0..dim).map(|i| m[(i, 0)]).collect();
                let (rb, rs) = (residual(&x, transpose), residual(&y, transpose));
                assert!(
                    rb <= bound(&x) && rs <= bound(&y),
                    "{} {order:?} N {n} transpose {transpose}: residual band {rb:e} sparse {rs:e}, bound {:e}",
                    problem.label(),
                    bound(&x)
                );
            }
        }
    }

    /// The pinned base with the tip load.
    const PINNED: Problem = Problem::new(Base::Pinned, crate::problem::Load::Tip);

    /// The development measurements' cases: the defaults of `critical`, and fd4 pinned.
    const MEASURED: [(Problem, Order, usize); 3] = [
        (Problem::PAPER, Order::Fourth, 1400),
        (Problem::PAPER, Order::Second, 6400),
        (PINNED, Order::Fourth, 1400),
    ];

    /// Development measurement (not a check): band against sparse LU, factor and solve.
    /// `cargo test --release --lib finite_difference::tests::measure_band -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn measure_band_against_sparse_lu() {
        let median = |mut t: Vec<f64>| {
            t.sort_by(f64::total_cmp);
            t[t.len() / 2]
        };
        for (problem, order, n) in MEASURED.into_iter().chain([(PINNED, Order::Second, 3200)]) {
            let fd = FiniteDifference::for_problem(problem, order, n).unwrap();
            let (sigma, shift) = (37.7, C64::new(3.0, 191.0));
            let time = |f: &mut dyn FnMut()| {
                median(
                    (0..21)
                        .map(|_| {
                            let t = std::time::Instant::now();
                            f();
                            t.elapsed().as_secs_f64()
                        })
                        .collect(),
                )
            };
            let band_factor = time(&mut || {
                fd.complex_lu(sigma, shift).unwrap();
            });
            let sparse_factor = time(&mut || {
                fd.sparse_complex_lu(sigma, shift).unwrap();
            });
            let band = fd.complex_lu(sigma, shift).unwrap();
            let sparse = fd.sparse_complex_lu(sigma, shift).unwrap();
            let mut x = seed_vector(fd.dim(), 3);
            let band_solve = time(&mut || band.solve(&mut x));
            let mut m = Mat::<C64>::from_fn(fd.dim(), 1, |i, _| x[i]);
            let sparse_solve = time(&mut || sparse.solve_in_place(m.as_mut()));
            let near_band = time(&mut || {
                fd.eigenvalue_near(sigma, C64::new(0.0, 191.0)).unwrap();
            });
            println!(
                "{} {} N {n}: complex factor band {:.3e} s sparse {:.3e} s; solve band {:.3e} s sparse {:.3e} s; eigenvalue_near {:.3e} s; band kl {} ku {} border {}",
                problem.label(),
                fd.name(),
                band_factor,
                sparse_factor,
                band_solve,
                sparse_solve,
                near_band,
                fd.structure.kl,
                fd.structure.ku,
                fd.structure.border
            );
        }
    }

    /// Development measurement (not a check): the tracking's band kernels, real and
    /// complex, factor and paired solve, at the defaults of `critical`.
    /// `cargo test --release --lib finite_difference::tests::measure_tracking_kernels -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn measure_tracking_kernels() {
        let best = |f: &mut dyn FnMut()| {
            (0..31)
                .map(|_| {
                    let t = std::time::Instant::now();
                    for _ in 0..10 {
                        f();
                    }
                    t.elapsed().as_secs_f64() / 10.0
                })
                .fold(f64::INFINITY, f64::min)
        };
        for (problem, order, n) in MEASURED {
            let fd = FiniteDifference::for_problem(problem, order, n).unwrap();
            let sigma = 37.7;
            let real_factor = best(&mut || {
                std::hint::black_box(fd.band_lu(sigma, -120.0f64).unwrap());
            });
            let complex_factor = best(&mut || {
                std::hint::black_box(fd.band_lu(sigma, C64::new(3.0, 191.0)).unwrap());
            });
            let lu = fd.band_lu(sigma, -120.0f64).unwrap();
            let (mut v, mut u): (Vec<f64>, Vec<f64>) = (
                (0..fd.dim()).map(|i| seed_real(i, 1)).collect(),
                (0..fd.dim()).map(|i| seed_real(i, 2)).collect(),
            );
            let real_solve = best(&mut || {
                lu.solve_pair(&mut v, &mut u);
                v.iter_mut().chain(u.iter_mut()).for_each(|x| *x *= 1e-3);
            });
            let lu = fd.band_lu(sigma, C64::new(3.0, 191.0)).unwrap();
            let (mut v, mut u) = (seed_vector(fd.dim(), 1), seed_vector(fd.dim(), 2));
            let complex_solve = best(&mut || {
                lu.solve_pair(&mut v, &mut u);
                v.iter_mut().chain(u.iter_mut()).for_each(|x| *x *= 1e-3);
            });
            println!(
                "{} {} N {n} (kl {} ku {} border {}): factor real {:.1} us complex {:.1} us; solve pair real {:.1} us complex {:.1} us",
                problem.label(),
                fd.name(),
                fd.structure.kl,
                fd.structure.ku,
                fd.structure.border,
                real_factor * 1e6,
                complex_factor * 1e6,
                real_solve * 1e6,
                complex_solve * 1e6
            );
        }
    }

    /// Development measurement (not a check): a certified spectrum's phases (the
    /// Krylov–Schur set, its polish) and the operator's solves, at the defaults of
    /// `critical` (count 12, the scan's watch, and 8 at the top of the range).
    /// `cargo test --release --lib finite_difference::tests::measure_spectrum_phases -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn measure_spectrum_phases() {
        for (problem, order, n) in MEASURED {
            let fd = FiniteDifference::for_problem(problem, order, n).unwrap();
            for (sigma, count) in [(0.0, 12), (37.7, 12), (200.0, 8), (200.0, 12)] {
                let best = |f: &mut dyn FnMut()| {
                    (0..5)
                        .map(|_| {
                            let t = std::time::Instant::now();
                            f();
                            t.elapsed().as_secs_f64()
                        })
                        .fold(f64::INFINITY, f64::min)
                };
                SOLVES.store(0, std::sync::atomic::Ordering::Relaxed);
                let values = fd.certified_values(sigma, count, KrylovLu::Sparse).unwrap();
                let solves = SOLVES.load(std::sync::atomic::Ordering::Relaxed);
                let krylov = best(&mut || {
                    std::hint::black_box(fd.certified_values(sigma, count, KrylovLu::Sparse).unwrap());
                });
                let band_values = fd.certified_values(sigma, count, KrylovLu::Band).unwrap();
                let band_krylov = best(&mut || {
                    std::hint::black_box(fd.certified_values(sigma, count, KrylovLu::Band).unwrap());
                });
                let polish = best(&mut || {
                    std::hint::black_box(fd.polished(sigma, values.clone(), count));
                });
                let polished = fd.polished(sigma, values.clone(), count);
                let lu = best(&mut || {
                    std::hint::black_box(fd.real_lu(sigma, sigma * sigma / 4.0).unwrap());
                });
                // Distance of each listed (polished) value to the nearest Ritz value, in eps ||A||.
                let unit = f64::EPSILON * fd.norm_inf(sigma);
                let worst = |ritz: &[C64]| {
                    polished
                        .iter()
                        .map(|z| ritz.iter().map(|w| (w - z).norm()).fold(f64::INFINITY, f64::min))
                        .fold(0.0, f64::max)
                        / unit
                };
                println!(
                    "{} {} N {n} sigma {sigma} count {count}: krylov sparse {:.2} ms ({} solves, {} values, real LU {:.2} ms, Ritz off {:.3} eps||A||), band {:.2} ms ({} values, Ritz off {:.3}), polish {:.2} ms",
                    problem.label(),
                    fd.name(),
                    krylov * 1e3,
                    solves,
                    values.len(),
                    lu * 1e3,
                    worst(&values),
                    band_krylov * 1e3,
                    band_values.len(),
                    worst(&band_values),
                    polish * 1e3
                );
            }
        }
    }

    #[test]
    fn bad_inputs_are_errors_not_panics() {
        use Error::*;
        assert!(matches!(
            FiniteDifference::new(Order::Second, MIN_N_FD2 - 1),
            Err(InvalidResolution { .. })
        ));
        assert!(matches!(
            FiniteDifference::new(Order::Fourth, MIN_N_FD4 - 1),
            Err(InvalidResolution { .. })
        ));
        assert!(matches!(
            FiniteDifference::new(Order::Second, 1_000_000_000),
            Err(InvalidResolution { .. })
        ));
        assert!(matches!(
            FiniteDifference::new(Order::Fourth, MAX_N_FD4 + 1),
            Err(InvalidResolution { .. })
        ));
        for (order, n) in [(Order::Second, MIN_N_FD2), (Order::Fourth, MIN_N_FD4)] {
            let fd = FiniteDifference::new(order, n).unwrap();
            assert!(fd.spectrum(37.7, n / 4).is_ok(), "{order:?} at its minimum N");
            assert!(fd.with_resolution(n - 1).is_err());
        }
        let fd = FiniteDifference::new(Order::Fourth, 40).unwrap();
        for sigma in [f64::NAN, f64::INFINITY, -1.0, 2.0e4] {
            assert!(matches!(
                fd.spectrum(sigma, 3),
                Err(InvalidParameter { name: "sigma", .. })
            ));
            assert!(matches!(
                fd.eigenvalue_near(sigma, C64::new(0.0, 1.0)),
                Err(InvalidParameter { .. })
            ));
        }
        assert!(matches!(
            fd.spectrum(10.0, 0),
            Err(InvalidParameter { name: "count", .. })
        ));
        assert!(matches!(
            fd.spectrum(10.0, 11),
            Err(TooManyEigenvalues {
                requested: 11,
                available: 10,
                ..
            })
        ));
        assert!(matches!(
            fd.eigenvalue_near(10.0, C64::new(f64::NAN, 0.0)),
            Err(InvalidParameter { name: "guess", .. })
        ));
    }

    /// Development measurement (not a check): error of the Hopf eigenvalue against
    /// a reference given in the environment, `FD_REF_SIGMA0`, `FD_REF_OMEGA0`.
    /// `cargo test --release --lib finite_difference::tests::measure -- --ignored --nocapture`
    #[test]
    fn nested_differences_apply_the_assembled_matrix() {
        for (problem, order, n) in Problem::ALL
            .into_iter()
            .flat_map(|p| [(p, Order::Second, 20), (p, Order::Fourth, 30)])
        {
            let fd = FiniteDifference::for_problem(problem, order, n).unwrap();
            let n = fd.dim();
            let v = seed_vector(n, 7);
            let (a0v, a1v) = fd.operator_apply(&v);
            let mut m0 = vec![C64::new(0.0, 0.0); n];
            let mut m1 = vec![C64::new(0.0, 0.0); n];
            let mut scale = vec![0.0f64; n];
            for (r, c, a0, a1) in fd.operator_entries() {
                m0[r] += v[c] * a0;
                m1[r] += v[c] * a1;
                scale[r] += a0.abs() * v[c].norm();
            }
            for r in 0..n {
                assert!(
                    (a0v[r] - m0[r]).norm() <= 1e-13 * scale[r],
                    "{} {order:?} row {r}: {} vs {}",
                    problem.label(),
                    a0v[r],
                    m0[r]
                );
                assert!(
                    (a1v[r] - m1[r]).norm() <= 1e-13 * scale[r],
                    "{} {order:?} row {r}: {} vs {}",
                    problem.label(),
                    a1v[r],
                    m1[r]
                );
            }
        }
    }

    /// Development measurement (not a check): observed orders `log2(|eta_N - eta_2N| /
    /// |eta_2N - eta_4N|)` of the three leading eigenvalues (the rigid mode left out)
    /// on every problem, the table in the module doc.
    /// `cargo test --release --lib finite_difference::tests::measure_orders -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn measure_orders_on_every_problem() {
        let ns = [50, 100, 200, 400, 800, 1600, 3200];
        for problem in Problem::ALL {
            for order in [Order::Second, Order::Fourth] {
                for sigma in [0.0, 20.0, 37.7, 100.0] {
                    let seeds = FiniteDifference::for_problem(problem, order, 800)
                        .unwrap()
                        .spectrum(sigma, 8)
                        .unwrap();
                    let rigid = seeds.rigid_mode();
                    let targets: Vec<C64> = seeds
                        .eigenvalues
                        .iter()
                        .enumerate()
                        .filter(|&(k, z)| Some(k) != rigid && z.im >= 0.0)
                        .map(|(_, z)| *z)
                        .take(3)
                        .collect();
                    for target in targets {
                        let etas: Vec<C64> = ns
                            .iter()
                            .map(|&n| {
                                FiniteDifference::for_problem(problem, order, n)
                                    .unwrap()
                                    .eigenvalue_near(sigma, target)
                                    .map(|t| t.eta)
                                    .unwrap_or(C64::new(f64::NAN, f64::NAN))
                            })
                            .collect();
                        let orders: Vec<String> = etas
                            .windows(3)
                            .map(|e| format!("{:5.2}", observed_order((e[0] - e[1]).norm(), (e[1] - e[2]).norm())))
                            .collect();
                        println!(
                            "{} {:?} sigma {sigma:6} eta {:.6} rel.diff(1600,3200) {:.1e} orders {}",
                            problem.label(),
                            order,
                            etas[6],
                            (etas[5] - etas[6]).norm() / etas[6].norm(),
                            orders.join(" ")
                        );
                    }
                }
            }
        }
    }

    #[test]
    #[ignore]
    fn measure_hopf_error_against_reference() {
        let (Ok(s0), Ok(w0)) = (std::env::var("FD_REF_SIGMA0"), std::env::var("FD_REF_OMEGA0")) else {
            eprintln!("set FD_REF_SIGMA0 and FD_REF_OMEGA0");
            return;
        };
        let (s0, w0): (f64, f64) = (s0.parse().unwrap(), w0.parse().unwrap());
        let target = C64::new(0.0, w0);
        for (order, ns) in [
            (Order::Second, vec![400, 800, 1600, 3200, 6400, 12800, 16384, 20000]),
            (
                Order::Fourth,
                vec![
                    50, 100, 200, 300, 400, 600, 800, 1000, 1200, 1400, 1600, 2000, 2400, 3200, 6400,
                ],
            ),
        ] {
            let mut prev: Option<f64> = None;
            for n in ns {
                let fd = FiniteDifference::new(order, n).unwrap();
                let near = fd.eigenvalue_near(s0, target).unwrap().eta;
                let e = (near - target).norm() / w0;
                let s = fd.spectrum(s0, 6).unwrap();
                let es = (s.leading().unwrap() - target).norm() / w0;
                let mut times: Vec<f64> = (0..5)
                    .map(|_| {
                        let t = std::time::Instant::now();
                        fd.spectrum(s0, 6).unwrap();
                        t.elapsed().as_secs_f64()
                    })
                    .collect();
                times.sort_by(|a, b| a.partial_cmp(b).unwrap());
                let p = prev.map(|q| format!("{:.2}", (q / e).ln())).unwrap_or_default();
                println!(
                    "{} N={n:6} near {e:.3e}  spectrum {es:.3e}  ln-ratio {p}  spectrum(σ0,6) median {:.2e} s",
                    fd.name(),
                    times[2]
                );
                prev = Some(e);
            }
        }
    }
}
