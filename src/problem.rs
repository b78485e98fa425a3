//! Parameters of the linearised problem, their validation, and the crate's error type.
//!
//! The viscous eigenproblem (paper eq. vis_eig_prob) is
//! `L y = eta y`, `L = -d^4/ds^4 - sigma d^2/ds^2` on `0 <= s <= 1`,
//! with `y(0) = y'(0) = y''(1) = y'''(1) = 0` (eq. lin_eq3).
//! `sigma` is the only parameter; every method validates it here.

use thiserror::Error;

/// Largest follower force any method accepts. Past it the leading
/// eigenfunctions oscillate so fast that the default resolutions are no
/// longer meaningful; the paper works below 200.
pub const SIGMA_MAX: f64 = 1.0e4;

/// What went wrong, and what was tried.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum Error {
    /// A parameter was NaN, infinite or outside its range.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        name: &'static str,
        value: f64,
        reason: String,
    },
    /// A resolution too small for the method (or too large to be useful).
    #[error("invalid resolution {n} for method {method}: {reason}")]
    InvalidResolution {
        method: &'static str,
        n: usize,
        reason: String,
    },
    /// More eigenvalues asked for than the discretisation has.
    #[error("asked for {requested} eigenvalues but method {method} at this resolution resolves only {available}")]
    TooManyEigenvalues {
        method: &'static str,
        requested: usize,
        available: usize,
    },
    /// An iterative solver stopped without meeting its tolerance.
    #[error("{what} did not converge after {iterations} iterations (last residual {residual:e}, start {start})")]
    NoConvergence {
        what: String,
        iterations: usize,
        residual: f64,
        start: String,
    },
    /// A linear-algebra backend failure (singular factorisation, eigen failure).
    #[error("linear algebra failure in {0}")]
    LinearAlgebra(String),
    /// A number overflowed double precision (for instance the fundamental
    /// matrix at very large |eta|).
    #[error("overflow: {0}")]
    Overflow(String),
    /// A time-dependent simulation left the regime its model is valid in (a blow-up).
    #[error("blow-up: {0}")]
    BlowUp(String),
    /// Input/output failure (files of references, claims).
    #[error("i/o: {0}")]
    Io(String),
}

pub type Result<T> = std::result::Result<T, Error>;

/// The error of an iteration that stopped short: what it solved, how far it got,
/// and where it started.
pub fn no_convergence(what: &str, iterations: usize, residual: f64, start: impl std::fmt::Display) -> Error {
    Error::NoConvergence {
        what: what.into(),
        iterations,
        residual,
        start: start.to_string(),
    }
}

/// Checks that `value` is finite.
pub fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            reason: "must be a finite number".into(),
        })
    }
}

/// Validates the follower force: finite and `0 <= sigma <= SIGMA_MAX`.
/// Negative sigma (a tensile tip force) is outside the paper's model
/// ("since the force is compressive, sigma is always positive").
pub fn validate_sigma(sigma: f64) -> Result<f64> {
    finite("sigma", sigma)?;
    if !(0.0..=SIGMA_MAX).contains(&sigma) {
        return Err(Error::InvalidParameter {
            name: "sigma",
            value: sigma,
            reason: format!("must lie in [0, {SIGMA_MAX}] (compressive follower force)"),
        });
    }
    Ok(sigma)
}

/// Validates a closed range `[lo, hi]` of follower forces.
pub fn validate_sigma_range(lo: f64, hi: f64) -> Result<(f64, f64)> {
    validate_sigma(lo)?;
    validate_sigma(hi)?;
    if hi <= lo {
        return Err(Error::InvalidParameter {
            name: "sigma-max",
            value: hi,
            reason: format!("must exceed the lower end {lo}"),
        });
    }
    Ok((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sigma_rejects_nan_infinity_and_negative() {
        assert!(validate_sigma(f64::NAN).is_err());
        assert!(validate_sigma(f64::INFINITY).is_err());
        assert!(validate_sigma(-1.0).is_err());
        assert!(validate_sigma(37.7).is_ok());
    }
}
