//! The paper's claims, checked: `follower check`.
//!
//! A printed number holds if the computed value rounds to it at its printed
//! precision ("~ 37.7" holds if the value rounds to 37.7): the tolerance comes from
//! the printed digits, never from a tolerance chosen to pass. Each value is given
//! with the method that produced it, its resolution and its error estimate.

use crate::critical::{estimate_errors, find_critical, CriticalPoints, ScanOptions};
use crate::methods::shooting::Shooting;
use crate::methods::{Method, MethodKind};
use crate::problem::Result;
use serde::Serialize;
use std::fmt;

/// The outcome of one claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Reproduced,
    /// The statement as printed is wrong; a corrected form is reproduced.
    Erratum,
    NotReproduced,
    /// Needs a scene that does not exist yet.
    Pending,
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Status::Reproduced => "reproduced",
            Status::Erratum => "erratum",
            Status::NotReproduced => "NOT reproduced",
            Status::Pending => "pending",
        })
    }
}

/// One method's value for a claim.
#[derive(Debug, Clone, Serialize)]
pub struct MethodValue {
    pub method: String,
    pub n: Option<usize>,
    pub value: f64,
    pub error: Option<f64>,
    /// Does this value agree with the printed one at its printed precision?
    pub holds: bool,
}

impl MethodValue {
    pub fn display(&self) -> String {
        match self.error {
            Some(e) => format!("{:.10} ±{e:.0e}", self.value),
            None if self.value.fract() == 0.0 => format!("{}", self.value),
            None => format!("{:.10}", self.value),
        }
    }
}

/// A claim with its verdict.
#[derive(Debug, Clone, Serialize)]
pub struct Verdict {
    pub id: String,
    /// The claim as a short quote.
    pub claim: String,
    /// Section, equation or figure.
    pub location: String,
    pub printed: String,
    pub values: Vec<MethodValue>,
    pub status: Status,
    pub note: String,
}

/// Does `value` round to `printed` at the printed number of decimals?
pub fn rounds_to_printed(value: f64, printed: &str) -> bool {
    let Ok(p) = printed.parse::<f64>() else { return false };
    let decimals = printed.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    let half_unit = 0.5 * 10f64.powi(-decimals);
    (value - p).abs() <= half_unit
}

/// The critical points of every method: shooting and Chebyshev scan the sigma range
/// themselves; the finite-difference methods are polished from Chebyshev's points
/// (a scan at their default N would cost seconds and find the same events). Each
/// value is the method's own: the seed only selects which root its Newton finds.
pub fn critical_points_all_methods() -> Result<Vec<CriticalPoints>> {
    let scan = ScanOptions::default();
    let mut out = Vec::new();
    let mut cheb_points = None;
    for kind in MethodKind::ALL {
        let method = kind.build(None)?;
        let mut points = match (kind, &cheb_points) {
            (MethodKind::Fd2 | MethodKind::Fd4, Some(seeds)) => polish_from(method.as_ref(), seeds)?,
            _ => find_critical(method.as_ref(), &scan)?,
        };
        estimate_errors(method.as_ref(), &mut points)?;
        if kind == MethodKind::Cheb {
            cheb_points = Some(points.clone());
        }
        out.push(points);
    }
    Ok(out)
}

/// Re-polishes another method's critical points with `method`.
fn polish_from(method: &dyn Method, seeds: &CriticalPoints) -> Result<CriticalPoints> {
    let hopf = seeds
        .hopf
        .iter()
        .map(|h| method.polish_hopf(h.sigma, h.omega))
        .collect::<Result<Vec<_>>>()?;
    let exceptional = seeds
        .exceptional
        .iter()
        .map(|e| {
            let w = 0.5;
            method.polish_exceptional((e.sigma - w, e.sigma + w), e.eta, 4)
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(CriticalPoints {
        method: method.name().into(),
        n: method.resolution(),
        hopf,
        exceptional,
        error_estimate: "none".into(),
        ..seeds.clone()
    })
}

/// A claim on a printed number, checked against every method's value.
fn printed_number(
    id: &str,
    claim: &str,
    location: &str,
    printed: &str,
    values: Vec<(String, Option<usize>, f64, Option<f64>)>,
) -> Verdict {
    let values: Vec<MethodValue> = values
        .into_iter()
        .map(|(method, n, value, error)| MethodValue {
            holds: rounds_to_printed(value, printed),
            method,
            n,
            value,
            error,
        })
        .collect();
    let all = values.iter().all(|v| v.holds);
    let status = if all && !values.is_empty() {
        Status::Reproduced
    } else {
        Status::NotReproduced
    };
    let failing: Vec<&str> = values.iter().filter(|v| !v.holds).map(|v| v.method.as_str()).collect();
    let note = if all {
        format!("every method's value rounds to the printed {printed}")
    } else {
        format!("does not round to {printed}: {}", failing.join(", "))
    };
    Verdict {
        id: id.into(),
        claim: claim.into(),
        location: location.into(),
        printed: printed.into(),
        values,
        status,
        note,
    }
}

/// Per-method values of the `index`-th Hopf point through `pick`.
fn hopf_values(
    all: &[CriticalPoints],
    index: usize,
    pick: impl Fn(&crate::critical::HopfPoint) -> (f64, Option<f64>),
) -> Vec<(String, Option<usize>, f64, Option<f64>)> {
    all.iter()
        .filter_map(|c| {
            c.hopf.get(index).map(|h| {
                let (v, e) = pick(h);
                (c.method.clone(), c.n, v, e)
            })
        })
        .collect()
}

/// "For sigma0 < sigma < 174.6 there is only the single pair of eigenvalues with
/// positive real part": the argument-principle count over the enclosure of the right
/// half-plane at every integer sigma strictly between the two crossings.
fn single_unstable_pair(sigma0: f64, sigma1: f64) -> Result<Verdict> {
    let sh = Shooting::default();
    let start = sigma0.floor() as i64 + 1;
    let end = sigma1.ceil() as i64 - 1;
    let mut bad = Vec::new();
    for s in start..=end {
        let n = sh.count_unstable(s as f64)?;
        if n != 2 {
            bad.push(format!("{s}: {n}"));
        }
    }
    let holds = bad.is_empty();
    Ok(Verdict {
        id: "single_unstable_pair".into(),
        claim: "for sigma0 < sigma < 174.6 there is only the single pair of eigenvalues with positive real part".into(),
        location: "Sec. 3.2, Fig. viscous_eig(c)".into(),
        printed: "1 (pair)".into(),
        values: vec![MethodValue {
            method: "shoot".into(),
            n: None,
            value: if holds { 1.0 } else { f64::NAN },
            error: None,
            holds,
        }],
        status: if holds {
            Status::Reproduced
        } else {
            Status::NotReproduced
        },
        note: if holds {
            format!(
                "argument principle over the right-half-plane enclosure counts exactly 2 zeros of D at every integer sigma in [{start}, {end}]; \
                 the count can change only where an eigenvalue crosses Re = 0, and the scan found crossings only at {sigma0:.4} and {sigma1:.4}"
            )
        } else {
            format!("counts differ from 2 at: {}", bad.join("; "))
        },
    })
}

/// Every claim this version checks.
pub fn check_all() -> Result<Vec<Verdict>> {
    let all = critical_points_all_methods()?;
    let mut verdicts = vec![
        printed_number(
            "sigma0",
            "the critical strength of the follower force ... is sigma0 ~ 37.7",
            "Sec. 3.2",
            "37.7",
            hopf_values(&all, 0, |h| (h.sigma, h.sigma_error)),
        ),
        printed_number(
            "omega0",
            "the eigenvalues corresponding to the bifurcation are eta_v ~ ±191 i",
            "Sec. 3.2",
            "191",
            hopf_values(&all, 0, |h| (h.omega, h.omega_error)),
        ),
        printed_number(
            "second_crossing",
            "for sigma0 < sigma < 174.6 there is only the single pair ... (second pair crosses at 174.6)",
            "Sec. 3.2",
            "174.6",
            hopf_values(&all, 1, |h| (h.sigma, h.sigma_error)),
        ),
    ];
    let shoot = all.iter().find(|c| c.method == "shoot");
    if let Some(c) = shoot.filter(|c| c.hopf.len() >= 2) {
        verdicts.push(single_unstable_pair(c.hopf[0].sigma, c.hopf[1].sigma)?);
    }
    Ok(verdicts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printed_precision_rule() {
        assert!(rounds_to_printed(37.6954, "37.7"));
        assert!(!rounds_to_printed(37.64, "37.7"));
        assert!(rounds_to_printed(191.2586, "191"));
        assert!(!rounds_to_printed(191.6, "191"));
        assert!(rounds_to_printed(174.6237, "174.6"));
    }
}
