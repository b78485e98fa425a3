//! The problem being solved, its parameters and their validation, and the crate's error type.
//!
//! The viscous eigenproblem (paper eq. vis_eig_prob) is
//! `L y = eta y`, `L = -d^4/ds^4 - sigma d^2/ds^2` on `0 <= s <= 1`,
//! with `y(0) = y'(0) = y''(1) = y'''(1) = 0` (eq. lin_eq3). Beside it the library
//! solves its neighbours ([`Problem`]): a pinned base `y(0) = y''(0) = 0` and a
//! uniformly distributed follower load, `L = -d^4/ds^4 - sigma (1 - s) d^2/ds^2`.
//! `sigma` is the only parameter; every method validates it here.

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use thiserror::Error;

/// Largest follower force any method accepts. Past it the leading
/// eigenfunctions oscillate so fast that the default resolutions are no
/// longer meaningful; the paper works below 200.
pub const SIGMA_MAX: f64 = 1.0e4;

/// What went wrong, and what was tried.
///
/// Parameter names are spelled as on the command line (`sigma`, `lam-w0`, `count`),
/// so a message reads `invalid --lam-w0 -1: ...` whether the value came from a flag
/// or from a library call. [`Error::exit_code`] maps each kind to the CLI's exit code.
#[derive(Debug, Error, Clone)]
pub enum Error {
    /// A numeric parameter was NaN, infinite or outside its range.
    #[error("invalid --{name} {}: {reason}", fmt_number(*.value))]
    InvalidParameter {
        /// The flag, as on the command line (`sigma`, `lam-w0`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What the value must be.
        reason: String,
    },
    /// A text input (a name, a choice, a list) that is not accepted.
    #[error("invalid --{name} '{value}': {reason}")]
    InvalidText {
        /// The flag, as on the command line (`method`, `base`).
        name: &'static str,
        /// The text given.
        value: String,
        /// What is accepted.
        reason: String,
    },
    /// A resolution too small for the method (or too large to be useful).
    #[error("invalid --n {n} for method {method}: {reason}")]
    InvalidResolution {
        /// The method's name (`fd2`, `cheb`, ...).
        method: &'static str,
        /// The resolution given.
        n: usize,
        /// What the method needs.
        reason: String,
    },
    /// More eigenvalues asked for than the discretisation has.
    #[error(
        "--count {requested}: method {method} {} only {available} eigenvalues",
        resolves(method)
    )]
    TooManyEigenvalues {
        /// The method's name.
        method: &'static str,
        /// Eigenvalues asked for (`--count`).
        requested: usize,
        /// Eigenvalues the discretisation resolves.
        available: usize,
    },
    /// An iterative solver stopped without meeting its tolerance.
    #[error("{what}{} ({}start {start})", iterations_text(*.iterations), residual_text(*.residual, *.iterations))]
    NoConvergence {
        /// What was being solved.
        what: String,
        /// Iterations made.
        iterations: usize,
        /// The last residual (NaN when none was measured).
        residual: f64,
        /// Where the iteration started (a guess, a bracket).
        start: String,
    },
    /// A spectrum whose completeness certificate did not hold: fewer eigenvalues
    /// certified than asked.
    #[error("{what}: only {found} of the leading {count} eigenvalues certified")]
    NotCertified {
        /// What was computed, and where.
        what: String,
        /// The eigenvalues certified.
        found: usize,
        /// The eigenvalues asked for.
        count: usize,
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
    /// A measurement on computed data could not be made (a beat with too few periods
    /// in its window): the computation ran, but did not give what was asked.
    #[error("measurement failed: {0}")]
    Measurement(String),
    /// Data that does not parse or does not fit its schema (claims, references, results).
    #[error("{what}: {detail}")]
    Data {
        /// The file or record.
        what: String,
        /// What is wrong with it.
        detail: String,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        #[source]
        /// The operating system's error.
        source: Arc<std::io::Error>,
    },
}

impl Error {
    /// An I/O failure on `path`.
    pub fn io(path: impl AsRef<Path>, source: std::io::Error) -> Error {
        Error::Io {
            path: path.as_ref().to_path_buf(),
            source: Arc::new(source),
        }
    }

    /// Data (`what`: a file or a record) that does not parse or fit its schema.
    pub fn data(what: impl Into<String>, detail: impl std::fmt::Display) -> Error {
        Error::Data {
            what: what.into(),
            detail: detail.to_string(),
        }
    }

    /// The CLI's exit code: 2 for bad input or usage (parameters, resolutions, counts,
    /// unreadable or malformed files), 1 for a computation that did not succeed
    /// (no convergence, overflow, blow-up, a backend failure).
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::InvalidParameter { .. }
            | Error::InvalidText { .. }
            | Error::InvalidResolution { .. }
            | Error::TooManyEigenvalues { .. }
            | Error::Data { .. }
            | Error::Io { .. } => 2,
            Error::NoConvergence { .. }
            | Error::NotCertified { .. }
            | Error::LinearAlgebra(_)
            | Error::Overflow(_)
            | Error::BlowUp(_)
            | Error::Measurement(_) => 1,
        }
    }
}

/// A number as a person reads it: shortest round-trip decimal for moderate
/// magnitudes, shortest round-trip scientific form otherwise (`1e300`, not 301 digits).
pub fn fmt_number(value: f64) -> String {
    let a = value.abs();
    if value == 0.0 || !value.is_finite() || (1e-4..1e6).contains(&a) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

/// `value` rounded to `digits` significant digits, written as [`fmt_number`] writes it
/// (`1e150` rather than 151 digits of `{:.4}`).
pub fn fmt_significant(value: f64, digits: usize) -> String {
    let rounded = format!("{value:.*e}", digits.max(1) - 1)
        .parse::<f64>()
        .unwrap_or(value);
    fmt_number(rounded)
}

/// "last residual r, " when the iteration had one (a NaN residual means none was measured).
/// ` did not converge after N iterations`, or nothing for a check made before any
/// iteration (a bracket without a sign change read "... on the bracket did not
/// converge after 0 iterations").
fn iterations_text(iterations: usize) -> String {
    if iterations == 0 {
        String::new()
    } else {
        format!(" did not converge after {iterations} iterations")
    }
}

fn residual_text(residual: f64, iterations: usize) -> String {
    let which = if iterations == 0 { "" } else { "last " };
    if residual.is_nan() {
        String::new()
    } else {
        format!("{which}residual {}, ", fmt_number(residual))
    }
}

/// Writes `contents` to `path`, creating its parent folders.
pub fn write_file(path: impl AsRef<Path>, contents: impl AsRef<[u8]>) -> Result<()> {
    let path = path.as_ref();
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    std::fs::write(path, contents).map_err(|e| Error::io(path, e))
}

/// Creates the folder `dir` (and its parents).
pub fn create_dir(dir: impl AsRef<Path>) -> Result<()> {
    let dir = dir.as_ref();
    if dir.exists() && !dir.is_dir() {
        // create_dir_all would say "File exists", which reads as if all were well.
        let e = std::io::Error::new(std::io::ErrorKind::AlreadyExists, "exists and is not a folder");
        return Err(Error::io(dir, e));
    }
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))
}

/// How a method's eigenvalue limit is worded: shooting has no resolution, only the
/// count its certificate covers.
fn resolves(method: &str) -> &'static str {
    if method == "shoot" {
        "certifies"
    } else {
        "at this resolution resolves"
    }
}

/// The crate's result type: [`Error`](enum@Error) says what failed.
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
    validate_sigma_named("sigma", sigma)
}

/// [`validate_sigma`] of the parameter `name` (`sigma-min`, ...).
fn validate_sigma_named(name: &'static str, sigma: f64) -> Result<f64> {
    finite(name, sigma)?;
    if !(0.0..=SIGMA_MAX).contains(&sigma) {
        return Err(Error::InvalidParameter {
            name,
            value: sigma,
            reason: format!("must lie in [0, {SIGMA_MAX}] (compressive follower force)"),
        });
    }
    Ok(sigma)
}

/// Validates a closed range `[lo, hi]` of follower forces (named as the CLI's
/// `--sigma-min`, `--sigma-max`).
pub fn validate_sigma_range(lo: f64, hi: f64) -> Result<(f64, f64)> {
    validate_sigma_named("sigma-min", lo)?;
    validate_sigma_named("sigma-max", hi)?;
    if hi <= lo {
        return Err(Error::InvalidParameter {
            name: "sigma-max",
            value: hi,
            reason: format!("must exceed the lower end {lo}"),
        });
    }
    Ok((lo, hi))
}

/// How the filament is held at `s = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Base {
    /// `y(0) = y'(0) = 0` (the paper's).
    #[default]
    Clamped,
    /// `y(0) = y''(0) = 0`: a hinge, free to rotate; the rigid rotation `y = s`
    /// is then an eigenfunction with `eta = 0` at every sigma.
    Pinned,
}

/// Where the follower force acts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Load {
    /// A point force `sigma` at the free tip, along its tangent (the paper's):
    /// `L = -d^4/ds^4 - sigma d^2/ds^2`.
    #[default]
    Tip,
    /// A uniform tangential follower density, `sigma = f L^3 / B` in total
    /// (Leipholz's column; SkellySim's `f = -sigma x_s`):
    /// `L = -d^4/ds^4 - sigma (1 - s) d^2/ds^2`.
    Distributed,
}

/// Which linear operator `L` is meant: the base condition and the load. The free
/// end is always `y''(1) = y'''(1) = 0`; unit length, unit bending stiffness,
/// resistive-force drag, as in the paper. `Problem::default()` is the paper's; the others
/// are [`Problem::new`] or `Problem::default().with_base(..).with_load(..)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Problem {
    /// How the filament is held at `s = 0`.
    pub base: Base,
    /// Where the follower force acts.
    pub load: Load,
}

impl Problem {
    /// The paper's problem: clamped base, tip follower force.
    pub const PAPER: Problem = Problem {
        base: Base::Clamped,
        load: Load::Tip,
    };

    /// The four problems the library solves, the paper's first.
    pub const ALL: [Problem; 4] = [
        Problem::PAPER,
        Problem::new(Base::Pinned, Load::Tip),
        Problem::new(Base::Clamped, Load::Distributed),
        Problem::new(Base::Pinned, Load::Distributed),
    ];

    /// The problem with this base and load.
    pub const fn new(base: Base, load: Load) -> Problem {
        Problem { base, load }
    }

    /// The same problem with base `base`.
    pub const fn with_base(self, base: Base) -> Problem {
        Problem { base, ..self }
    }

    /// The same problem with load `load`.
    pub const fn with_load(self, load: Load) -> Problem {
        Problem { load, ..self }
    }

    /// Whether this is the paper's problem.
    pub fn is_paper(self) -> bool {
        self == Problem::PAPER
    }

    /// The coefficient `a(s)` of `L = -d^4/ds^4 - sigma a(s) d^2/ds^2`: the
    /// compressive tension over `sigma` (`1` for the tip load, `1 - s` for the
    /// distributed one).
    pub fn tension(self, s: f64) -> f64 {
        match self.load {
            Load::Tip => 1.0,
            Load::Distributed => 1.0 - s,
        }
    }

    /// Whether `eta = 0` is an eigenvalue at every sigma (the rigid rotation
    /// `y = s` of a pinned base: `L s = 0` and it meets all four conditions).
    pub fn has_rigid_mode(self) -> bool {
        self.base == Base::Pinned
    }

    /// Short label, as the CLI spells it: `clamped/tip`.
    pub fn label(self) -> String {
        format!("{}/{}", self.base.name(), self.load.name())
    }

    /// The refusal of a method (or study) that does not solve this problem.
    pub fn unsupported(self, what: &str) -> Error {
        let (name, value) = if self.base != Base::Clamped {
            ("base", self.base.name())
        } else {
            ("load", self.load.name())
        };
        Error::InvalidText {
            name,
            value: value.into(),
            reason: format!("{what} solves only the paper's problem (--base clamped --load tip)"),
        }
    }
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} base, {} load", self.base.name(), self.load.name())
    }
}

impl Base {
    /// The command-line name (`clamped`, `pinned`).
    pub fn name(self) -> &'static str {
        match self {
            Base::Clamped => "clamped",
            Base::Pinned => "pinned",
        }
    }
}

impl Load {
    /// The command-line name (`tip`, `distributed`).
    pub fn name(self) -> &'static str {
        match self {
            Load::Tip => "tip",
            Load::Distributed => "distributed",
        }
    }
}

/// An upper bound on the real part of every eigenvalue of `L` at `sigma`, for all
/// four problems: `Re eta <= sigma^2 / 4`.
///
/// For `||y|| = 1` (L2 on `[0, 1]`), two integrations by parts give
/// `<-y'''', y> = -y'''(1) conj y(1) + y'''(0) conj y(0) + y''(1) conj y'(1) - y''(0) conj y'(0) - ||y''||^2`,
/// and every boundary term vanishes: `y''(1) = y'''(1) = 0` at the free end,
/// `y(0) = 0` at either base, and `y'(0) = 0` (clamped) or `y''(0) = 0` (pinned).
/// So `eta = <L y, y> = -Y^2 - sigma <a y'', y>` with `Y = ||y''||` and
/// `0 <= a(s) <= 1` ([`Problem::tension`]), hence `|<a y'', y>| <= Y`,
/// `Re eta <= -Y^2 + sigma Y <= sigma^2 / 4` and `|Im eta| <= sigma Y`.
/// The leading eigenvalues approach the bound (~ `sigma^2/4` at large sigma).
/// A discrete eigenvalue beyond it is spurious for certain.
pub fn max_real_part(sigma: f64) -> f64 {
    0.25 * sigma * sigma
}

/// The largest `||y''||` of a unit eigenfunction whose eigenvalue has
/// `Re eta >= -r`: the larger root of `-Y^2 + sigma Y = -r` ([`max_real_part`]).
pub fn max_curvature_norm(sigma: f64, r: f64) -> f64 {
    0.5 * sigma + (0.25 * sigma * sigma + r.max(0.0)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_are_short() {
        assert_eq!(fmt_number(1e300), "1e300");
        assert_eq!(fmt_number(-1.0), "-1");
        assert_eq!(fmt_number(37.7), "37.7");
        assert_eq!(fmt_number(2.5e-7), "2.5e-7");
        assert_eq!(fmt_number(f64::NAN), "NaN");
        let e = validate_sigma(1e300).unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid --sigma 1e300: must lie in [0, 10000] (compressive follower force)"
        );
        assert_eq!(e.exit_code(), 2);
    }

    #[test]
    fn sigma_rejects_nan_infinity_and_negative() {
        assert!(validate_sigma(f64::NAN).is_err());
        assert!(validate_sigma(f64::INFINITY).is_err());
        assert!(validate_sigma(-1.0).is_err());
        assert!(validate_sigma(37.7).is_ok());
    }
}
