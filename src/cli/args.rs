//! Value parsers for the numeric flags: each flag is checked where it enters, so a
//! message names the flag and the value as typed (`invalid value '-1' for '--lam-w0'`).
//! Ranges that belong to the model (beta in (0, 1], sigma in [0, SIGMA_MAX]) are the
//! library's; the parsers repeat them only to stop the value at the flag.

use follower::problem::{fmt_number, SIGMA_MAX};

/// Largest `lambda omega0` accepted ([`follower::viscoelastic::LAM_W0_MAX`], which the
/// library checks too).
pub use follower::viscoelastic::LAM_W0_MAX;

/// Largest `lambda` (in units of the viscous relaxation time), the same bound as
/// [`LAM_W0_MAX`] for omega0 ~ 191.
pub const LAM_MAX: f64 = 1e10;

/// Smallest time step accepted: at 1e-8 a beat of a few periods already takes
/// ~1e7 steps, hours at N_s = 100 (the SI uses 1e-5).
pub const DT_MIN: f64 = 1e-8;

fn number(s: &str) -> Result<f64, String> {
    let x: f64 = s.trim().parse().map_err(|_| "not a number".to_string())?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err("must be a finite number".into())
    }
}

fn within(s: &str, lo: f64, hi: f64, what: &str) -> Result<f64, String> {
    let x = number(s)?;
    if (lo..=hi).contains(&x) {
        Ok(x)
    } else {
        Err(format!("{what} must lie in [{}, {}]", fmt_number(lo), fmt_number(hi)))
    }
}

/// A count or a resolution, in digits: clap's own parser answered `--count 1e3` with
/// "invalid digit found in string".
pub fn whole(s: &str) -> Result<usize, String> {
    use std::num::IntErrorKind;
    s.trim().parse::<usize>().map_err(|e| match e.kind() {
        IntErrorKind::PosOverflow => format!("too large (at most {})", usize::MAX),
        IntErrorKind::Empty => "empty: a whole number is needed".into(),
        _ => "must be a whole number written in digits (1000, not 1e3 or 3.5)".into(),
    })
}

/// [`whole`], within `[lo, hi]`.
pub fn whole_in(lo: usize, hi: usize) -> impl Fn(&str) -> Result<usize, String> + Clone + Send + Sync + 'static {
    move |s| {
        let n = whole(s)?;
        if (lo..=hi).contains(&n) {
            Ok(n)
        } else {
            Err(format!("must lie in [{lo}, {hi}]"))
        }
    }
}

/// Any finite number (the library checks the model's range and names the flag).
pub fn finite(s: &str) -> Result<f64, String> {
    number(s)
}

/// A finite number `> 0`.
pub fn positive(s: &str) -> Result<f64, String> {
    let x = number(s)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err("must be positive".into())
    }
}

/// A finite number `>= 0`.
pub fn non_negative(s: &str) -> Result<f64, String> {
    let x = number(s)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        Err("must be non-negative".into())
    }
}

/// The follower force: `0 <= sigma <= SIGMA_MAX` (compressive; the paper works below 200).
pub fn sigma(s: &str) -> Result<f64, String> {
    within(s, 0.0, SIGMA_MAX, "the compressive follower force sigma")
}

/// `lambda omega0` in `[0, LAM_W0_MAX]`.
pub fn lam_w0(s: &str) -> Result<f64, String> {
    within(s, 0.0, LAM_W0_MAX, "the relaxation time lambda omega0")
}

/// `lambda` in `[0, LAM_MAX]`.
pub fn lam(s: &str) -> Result<f64, String> {
    within(s, 0.0, LAM_MAX, "the relaxation time lambda")
}

/// A time step in `[DT_MIN, 1]` (the library then asks for 16 steps per period).
pub fn dt(s: &str) -> Result<f64, String> {
    within(s, DT_MIN, 1.0, "the time step")
}

/// Largest stretching stiffness `k_s` accepted. Measured at N_s = 16, sigma = 40: the
/// linear-phase eigenvalue is the same to 6 digits from k_s = 1e8 to 1e12, its fit
/// residual has grown 1e4-fold at 1e14, and at 1e300 Newton's update is NaN.
pub const KS_MAX: f64 = 1e12;

/// A stretching stiffness in `(0, KS_MAX]`.
pub fn ks(s: &str) -> Result<f64, String> {
    let x = positive(s)?;
    if x <= KS_MAX {
        Ok(x)
    } else {
        Err(format!(
            "the stretching stiffness k_s must lie in (0, {}]",
            fmt_number(KS_MAX)
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parsers_reject_what_their_flag_cannot_mean() {
        assert_eq!(finite("nan").unwrap_err(), "must be a finite number");
        assert_eq!(finite("abc").unwrap_err(), "not a number");
        assert!(positive("0").is_err() && positive("1e-300").is_ok());
        assert!(non_negative("-1").is_err() && non_negative("0").is_ok());
        assert!(sigma("1e300").is_err() && sigma("37.7").is_ok());
        assert!(lam_w0("1e300").is_err() && lam_w0("4").is_ok());
        assert!(dt("1e-300").is_err() && dt("1e-5").is_ok());
    }
}

/// `--base` and `--load`: which operator (default: the paper's clamped base, tip load).
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct ProblemArgs {
    /// How the filament is held at s = 0: clamped (y = y' = 0, the paper's) or
    /// pinned (y = y'' = 0; adds the rigid rotation eta = 0 at every sigma).
    #[arg(long, value_enum, default_value_t = follower::problem::Base::Clamped)]
    pub base: follower::problem::Base,
    /// Where the follower force acts: tip (a point force, the paper's) or
    /// distributed (a uniform density, sigma = f L^3/B in total).
    #[arg(long, value_enum, default_value_t = follower::problem::Load::Tip)]
    pub load: follower::problem::Load,
}

impl ProblemArgs {
    /// The problem the flags name.
    pub fn problem(self) -> follower::problem::Problem {
        follower::problem::Problem::new(self.base, self.load)
    }
}
