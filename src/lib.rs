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
//! Modules, from the bottom up (no module imports one above it):
//! - [`problem`]: parameters, validation, the error type and its exit codes; [`budget`]: the
//!   time limit on long computations and their progress observer;
//! - [`spectrum`]: ordering and pairing conventions; [`stats`]: line fits, the seeded RNG;
//!   [`roots`]: the bracketed root-finder and the 2x2 Newton;
//! - [`methods`]: independent discretisations (`fd2`, `fd4`, `cheb`, `shoot`, and the
//!   textbook collocation `textbook`, the foil), with the optional
//!   [`methods::Characteristic`] capability;
//! - [`reference`]: the characteristic equation in arbitrary precision;
//! - [`critical`]: Hopf points, exceptional points, `d eta/d sigma`: every polishing strategy;
//! - [`nonnormality`]: eigenvalue condition numbers and pseudospectra in `L2(0, 1)`;
//! - [`viscoelastic`], [`asymptotics`], [`experiments`]: the viscoelastic layer;
//! - [`simulate`]: the nonlinear filament of SI Sec. A (numbers only);
//! - [`study`]: convergence and work-precision studies (`follower converge`, `verify`);
//! - [`claims`]: the paper's claims, rules read from TOML, verdicts (`follower check`);
//! - [`report`], [`figures`]: terminal tables, markdown pages, SVG charts.

#![doc = ""]
#![doc = "## README (its library example is compiled and run as a doc test)"]
#![doc = ""]
#![doc = include_str!("../README.md")]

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

#[cfg(feature = "python")]
mod python;

pub use methods::{Method, MethodKind};
pub use num_complex::Complex64 as C64;
pub use problem::{Error, Result};
pub use spectrum::Spectrum;
