//! How long a computation may run, and how it reports its progress.
//!
//! Every long computation estimates its cost before it starts and refuses one past a
//! [`TimeLimit`] (by default [`TimeLimit::DEFAULT_SECONDS`]) with the flag that drives the
//! cost, the estimate and the way out (`--no-time-limit` on the command line,
//! [`TimeLimit::NONE`] in the library). While it runs it reports to a [`Progress`]
//! observer: the library's default, [`Silent`], draws nothing; the CLI draws a bar.

use crate::problem::{fmt_number, Error, Result};

/// The longest computation started without an explicit opt-out, in estimated seconds on
/// this project's machine (2 cores; the estimates' rates are measured there).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeLimit {
    seconds: Option<f64>,
}

impl TimeLimit {
    /// A few minutes: past this a mistyped flag (`--ns 100000`, `--count 1000`) is more
    /// likely than a wish to wait.
    pub const DEFAULT_SECONDS: f64 = 180.0;
    /// The default bound.
    pub const DEFAULT: TimeLimit = TimeLimit {
        seconds: Some(Self::DEFAULT_SECONDS),
    };
    /// No bound (`--no-time-limit`).
    pub const NONE: TimeLimit = TimeLimit { seconds: None };

    /// [`TimeLimit::NONE`] when `unlimited` (the CLI's `--no-time-limit`), else the default.
    pub fn unless(unlimited: bool) -> TimeLimit {
        if unlimited {
            Self::NONE
        } else {
            Self::DEFAULT
        }
    }

    /// The bound in seconds, `None` when there is none.
    pub fn seconds(self) -> Option<f64> {
        self.seconds
    }

    /// Refuses work estimated at `estimate_s` seconds past the bound. The error names
    /// `flag` (the user's flag that drives the cost, without dashes) at `value`, says
    /// `what` is estimated, what else to change (`remedy`, e.g. "raise --dt or lower
    /// --ns") and that `--no-time-limit` runs it anyway.
    pub fn check(self, estimate_s: f64, flag: &'static str, value: f64, what: &str, remedy: &str) -> Result<()> {
        match self.seconds {
            Some(limit) if estimate_s.is_nan() || estimate_s > limit => Err(Error::InvalidParameter {
                name: flag,
                value,
                reason: format!(
                    "{what}: estimated ~{} s, past the {} s time limit; {remedy}, or pass --no-time-limit",
                    fmt_estimate(estimate_s),
                    fmt_number(limit)
                ),
            }),
            _ => Ok(()),
        }
    }
}

impl Default for TimeLimit {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Seconds to two significant digits (`1.2e+04` past 1e5: no false precision).
fn fmt_estimate(s: f64) -> String {
    if s.is_finite() && s < 1e5 {
        format!("{s:.0}")
    } else {
        format!("{s:.1e}")
    }
}

/// What a long computation tells its caller as it runs, in units it chooses (time
/// steps, spectra, rungs of a ladder).
pub trait Progress: Sync {
    /// `total` units are planned; called again when the plan grows (another window of
    /// a beat that has not settled).
    fn plan(&self, total: u64) {
        let _ = total;
    }
    /// `done` more units are finished.
    fn advance(&self, done: u64) {
        let _ = done;
    }
}

/// Reports nothing: the library's default.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bound_refuses_past_it_names_the_flag_and_the_way_out() {
        let limit = TimeLimit::DEFAULT;
        assert!(limit
            .check(TimeLimit::DEFAULT_SECONDS, "ns", 100.0, "x", "lower --ns")
            .is_ok());
        let e = limit
            .check(2.0 * TimeLimit::DEFAULT_SECONDS, "ns", 1e5, "a run", "lower --ns")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("--ns") && e.contains("360 s") && e.contains("--no-time-limit"),
            "{e}"
        );
        // A NaN estimate is not "within" the bound.
        assert!(limit.check(f64::NAN, "ns", 1.0, "x", "y").is_err());
        assert!(TimeLimit::NONE.check(f64::INFINITY, "ns", 1.0, "x", "y").is_ok());
        assert_eq!(TimeLimit::unless(true), TimeLimit::NONE);
        assert_eq!(TimeLimit::unless(false), TimeLimit::default());
    }
}
