//! # follower
//!
//! Verifies the numerics of *Effect of fluid elasticity on the emergence of
//! oscillations in an active elastic filament* (Link, Guy, Thomases, Arratia).
//!
//! A planar elastic filament, clamped at `s = 0`, is pushed at its free tip by a
//! follower force `sigma`. Linearised about the straight state, small deflections
//! `y(s) e^{eta t}` in a viscous fluid solve `L y = eta y` with
//! `L = -d^4/ds^4 - sigma d^2/ds^2` and `y(0) = y'(0) = y''(1) = y'''(1) = 0`
//! (paper eqs. lin_eq1-3, vis_eig_prob). The straight filament loses stability at a
//! Hopf point `sigma0 ~ 37.7`, `eta = ±i omega0`, `omega0 ~ 191`.
//!
//! In a linearly viscoelastic fluid (viscosity ratio `beta`, relaxation time
//! `lambda`) the eigenvalues `eta_ve` follow algebraically from the viscous ones
//! through `eta_v = (1-beta) eta_ve/(lambda eta_ve + 1) + beta eta_ve` (eq. ve_eig_val),
//! so the whole viscoelastic analysis rests on the viscous spectrum computed here.
//!
//! ## The problems
//!
//! A [`problem::Problem`] is a base condition at `s = 0` and a load; the free end is always
//! `y''(1) = y'''(1) = 0`, and `sigma` is the only parameter (dimensionless: `Gamma L^2/k_b`
//! for a tip force `Gamma`, `f L^3/k_b` for a follower density `f`).
//!
//! | [`problem::Base`] / [`problem::Load`] | operator, conditions at `s = 0` | critical points on `[0, 200]` |
//! |---|---|---|
//! | `Clamped` / `Tip` (the paper's, [`problem::Problem::PAPER`]) | `-y'''' - sigma y''`, `y(0) = y'(0) = 0` | exceptional 20.05 (Beck's column), Hopf 37.70 (`omega0` 191.26), exceptional 127.81, Hopf 174.62 |
//! | `Pinned` / `Tip` | `-y'''' - sigma y''`, `y(0) = y''(0) = 0` | real crossings 20.19, 59.68, 118.90, 197.86; no Hopf point |
//! | `Clamped` / `Distributed` | `-y'''' - sigma (1 - s) y''`, `y(0) = y'(0) = 0` | exceptional 40.05 (Leipholz's column), Hopf 76.10 (`omega` 196.59) |
//! | `Pinned` / `Distributed` | `-y'''' - sigma (1 - s) y''`, `y(0) = y''(0) = 0` | real crossings 30.57, 108.07; no Hopf point |
//!
//! (The 256-bit references, rounded; the README below has them to ten digits.) A pinned base
//! has the rigid rotation `y = s`, `eta = 0`, at every sigma.
//!
//! ## The methods
//!
//! Every method implements [`Method`] (a [`Spectrum`] at a given sigma, the eigenvalue near a
//! guess with `d eta/d sigma`, its resolution and convergence); [`MethodKind`] names and builds
//! them, and [`accuracy`] gives each eigenvalue an error estimate from the method's own
//! convergence. The discretisations share no numerics, so a bug in one shows as disagreement.
//!
//! | method | what | convergence | when to use |
//! |---|---|---|---|
//! | `shoot` ([`methods::shooting`]) | zeros of the exact characteristic determinant `D(eta, sigma)` (closed form for the tip load, Taylor recursion for the distributed one), Newton with analytic jets, completeness by the argument principle | exact equation, rounding only | the most accurate and the fastest for spectra and critical points; the one method with a [`methods::Characteristic`] |
//! | `cheb` ([`methods::chebyshev`]) | collocation on `y''''` with the four boundary conditions built into an integrated Chebyshev basis (default `N = 24`) | geometric | the matrix method of choice: a whole leading spectrum at once, automatic resolution at large sigma |
//! | `fd4` ([`methods::finite_difference`]) | fourth-order centred differences, sixth-order boundary closures (default `N = 1400`) | algebraic, order 4 | an independent cross-check |
//! | `fd2` ([`methods::finite_difference`]) | second-order centred differences with ghost points, the paper's choice (default `N = 6400`) | algebraic, order 2 | reproducing the paper's own discretisation and its errors |
//! | `textbook` ([`methods::textbook`]) | Trefethen's `cheb`: assembled `D^2`, `D^4`, boundary rows replaced (default `N = 22`) | geometric to `N ~ 20`, then the error grows `~ N^7` | the foil, showing what the integrated basis avoids; not for answers |
//!
//! Beside them, [`reference`](mod@reference) solves the characteristic equation at 256 bits
//! (a second solve at 320 bits gives each value's error): the values the tests and studies
//! compare with.
//!
//! ## The modules
//!
//! From the bottom up (no module imports one above it):
//! - [`problem`]: parameters, validation, the error type and its exit codes; [`budget`]: the
//!   time limit on long computations and their progress observer;
//! - [`spectrum`]: ordering and pairing conventions; [`stats`]: line fits, the seeded RNG;
//!   [`roots`]: the bracketed root-finder and the 2x2 Newton;
//! - [`methods`]: the independent discretisations above, with the optional
//!   [`methods::Characteristic`] capability; [`accuracy`]: per-eigenvalue error estimates and
//!   the automatic choice of resolution;
//! - [`reference`](mod@reference): the characteristic equation in arbitrary precision;
//! - [`critical`]: Hopf points, exceptional points, real crossings, `d eta/d sigma`: every
//!   polishing strategy;
//! - [`nonnormality`]: eigenvalue condition numbers and pseudospectra in `L2(0, 1)`;
//! - [`viscoelastic`], [`asymptotics`], [`experiments`]: the viscoelastic layer (the eigenvalue
//!   map, the bifurcation curve, the paper's closed forms, the concentration scene of Sec. 4.3);
//! - [`simulate`]: the nonlinear filament of SI Sec. A (numbers only);
//! - [`study`]: convergence and work-precision studies, the failure atlas (`follower converge`,
//!   `verify`, `atlas`);
//! - [`claims`]: the paper's claims, rules read from TOML, verdicts (`follower check`);
//! - [`report`], [`figures`]: terminal tables, markdown pages, SVG charts.
//!
//! Parameter structs ([`simulate::SimulationOptions`], [`viscoelastic::Fluid`],
//! [`problem::Problem`], ...) are `#[non_exhaustive]`: build them from `Default` or their
//! constructors and `with_*` methods, so that fields can be added without breaking callers.

#![doc = ""]
#![doc = "## README (its library example is compiled and run as a doc test)"]
#![doc = ""]
#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod accuracy;
pub mod asymptotics;
pub mod budget;
pub mod claims;
pub mod critical;
pub mod experiments;
pub mod figures;
pub mod methods;
pub mod nonnormality;
pub mod problem;
pub mod reference;
pub mod report;
pub mod roots;
pub mod simulate;
pub mod spectrum;
pub mod stats;
pub mod study;
pub mod viscoelastic;

pub use methods::{Method, MethodKind};
pub use num_complex::Complex64 as C64;
pub use problem::{Error, Result};
pub use spectrum::Spectrum;
