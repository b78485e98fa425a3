//! Convergence and work-precision studies.
//!
//! - [`convergence`]: the analysis of a resolution ladder (observed orders, fitted
//!   order or geometric rate, roundoff floor, Richardson and GCI);
//! - [`quantity`]: what is measured and its reference value;
//! - [`workprecision`]: error against median wall time;
//! - [`verify`]: the standard studies written to verification/REPORT.md;
//! - [`atlas`]: every method over a grid of (sigma, N) against the reference (the failure atlas).

pub mod atlas;
pub mod convergence;
pub mod neighbours;
pub mod quantity;
pub mod verify;
pub mod workprecision;

use crate::budget::TimeLimit;
use crate::methods::{Convergence, MethodKind};
use crate::problem::{Error, Result};
use crate::report::chart::{convergence_chart, Axes, Chart, ReferenceSlope, Series};
use crate::report::table::method_label;
use convergence::{analyse, ConvergenceStudy, KindHint};
use quantity::{Cache, Quantity};

/// Why a rung gave no value, in the study's words: a rung too coarse to list the
/// eigenvalues its quantity follows is not the user's `--count` (studies have none).
pub(crate) fn rung_failure(e: &Error) -> String {
    match e {
        Error::TooManyEigenvalues {
            method,
            requested,
            available,
        } => format!(
            "method {method} at this resolution resolves only {available} of the {requested} eigenvalues the \
             quantity follows"
        ),
        e => e.to_string(),
    }
}

/// The default ladder of a method: from coarse to past its roundoff floor (fd2's
/// floor is near N = 12800, fd4's near 1500, cheb's reached by N = 16; textbook's
/// optimum near N = 22, past which it grows). For shooting
/// the rung is the Newton tolerance exponent (`10^-n`).
pub fn default_ladder(kind: MethodKind) -> Vec<usize> {
    match kind {
        MethodKind::Fd2 => vec![25, 50, 100, 200, 400, 800, 1600, 3200, 6400, 12800, 25600],
        MethodKind::Fd4 => vec![12, 16, 24, 32, 48, 64, 100, 200, 400, 800, 1400, 2400, 4800],
        MethodKind::Cheb => vec![8, 10, 12, 14, 16, 18, 20, 24, 28, 32, 40, 48, 64, 96, 128],
        MethodKind::Shoot => (3..=15).collect(),
        // The story only: geometric descent to the optimum (N ~ 22), the growth past it
        // (~ N^7.5), the spurious leading modes from N = 71. It stops at 128: past ~124
        // the Hopf Newton fails in the noise, after 40 dense QZs of 25-50 ms each
        // (tests/textbook.rs covers N = 200).
        MethodKind::Textbook => vec![8, 12, 16, 20, 22, 24, 28, 32, 48, 64, 96, 128],
    }
}

/// What the harness is told about a method's convergence.
pub fn kind_hint(kind: MethodKind) -> KindHint {
    match kind.build(None).map(|m| m.convergence()) {
        Ok(Convergence::Algebraic { .. }) => KindHint::Algebraic,
        Ok(Convergence::Geometric) => KindHint::Geometric,
        _ => KindHint::Auto,
    }
}

/// Runs the ladder and analyses it against the reference (or by self-convergence
/// when `reference` is `None`). `progress` is called after each rung.
pub fn converge(
    kind: MethodKind,
    quantity: Quantity,
    ladder: &[usize],
    reference: Option<f64>,
    cache: &mut Cache,
    limit: TimeLimit,
    mut progress: impl FnMut(),
) -> Result<ConvergenceStudy> {
    // Every rung is checked before any runs (and before the time estimate, which would
    // otherwise speak of a rung the method cannot build), the order first (the analysis
    // checks it too, but after the runs, and as resolutions `n`).
    let typed = || ladder.iter().map(usize::to_string).collect::<Vec<_>>().join(",");
    if let Some(w) = ladder.windows(2).find(|w| w[1] <= w[0]) {
        return Err(Error::InvalidText {
            name: "ladder",
            value: typed(),
            reason: format!("rungs must increase strictly: {} follows {}", w[1], w[0]),
        });
    }
    for &n in ladder {
        quantity::method_at_for(cache.problem(), kind, n).map_err(as_ladder_error)?;
    }
    let mut rungs = Vec::with_capacity(ladder.len());
    let mut failed = Vec::new();
    // The dearest rung first, timed: it sets the estimate, and its value is cached.
    if let Some(&top) = ladder.last() {
        let clock = std::time::Instant::now();
        let _ = cache.value(kind, top, quantity);
        check_ladder_time(kind, ladder, top, clock.elapsed().as_secs_f64(), limit)?;
    }
    for &n in ladder {
        // A rung where the method cannot deliver the quantity (too coarse to resolve
        // the eigenvalues involved) is reported, not fatal; bad input still is.
        match cache.value(kind, n, quantity) {
            Ok(v) => rungs.push((n, v)),
            Err(e @ Error::InvalidResolution { .. }) => return Err(as_ladder_error(e)),
            Err(e @ (Error::InvalidParameter { .. } | Error::InvalidText { .. })) => return Err(e),
            Err(e) => failed.push(format!("n = {n}: no value ({})", rung_failure(&e))),
        }
        progress();
    }
    let mut study = match analyse(kind.name(), &quantity.to_string(), &rungs, reference, kind_hint(kind)) {
        // Too few rungs left: the ladder as typed, and why the others gave no value.
        Err(Error::InvalidText {
            name: "ladder", reason, ..
        }) if !failed.is_empty() => {
            return Err(Error::InvalidText {
                name: "ladder",
                value: typed(),
                reason: format!("{reason}; {}", failed.join("; ")),
            })
        }
        other => other?,
    };
    study.problem = cache.problem();
    study.notes.extend(failed);
    Ok(study)
}

/// A rung is a value of --ladder: say so (the method's own message names --n).
fn as_ladder_error(e: Error) -> Error {
    match e {
        Error::InvalidResolution { method, n, reason } => Error::InvalidText {
            name: "ladder",
            value: n.to_string(),
            reason: format!("rung {n} for method {method}: {reason}"),
        },
        other => other,
    }
}

/// Refuses a ladder estimated past `limit` from the time of its dearest rung (the
/// last, `top`) scaled to the others by the method's cost in N: linear for fd (banded
/// solves), cubic for the dense collocations, flat for shooting (its rungs are Newton
/// tolerances). The estimate errs high (small rungs cost less than the scaling says).
fn check_ladder_time(kind: MethodKind, ladder: &[usize], top: usize, top_s: f64, limit: TimeLimit) -> Result<()> {
    let power = match kind {
        MethodKind::Fd2 | MethodKind::Fd4 => 1,
        MethodKind::Cheb | MethodKind::Textbook => 3,
        MethodKind::Shoot => 0,
    };
    let scale = top.max(1) as f64;
    let estimate: f64 = ladder.iter().map(|&n| top_s * (n as f64 / scale).powi(power)).sum();
    limit.check(
        estimate,
        "ladder",
        top as f64,
        &format!(
            "{} rungs of {kind} up to N = {top}, that one timed at {top_s:.2} s",
            ladder.len()
        ),
        "drop rungs or the largest ones",
    )
}

/// Error against N for one or more studies of the same quantity: log-log with
/// reference slopes for algebraic methods, semi-log for geometric ones.
pub fn chart(title: &str, studies: &[&ConvergenceStudy]) -> Chart {
    let geometric = studies.iter().all(|s| s.kind == convergence::Kind::Geometric);
    let series = studies
        .iter()
        .map(|s| {
            let points = s.rows.iter().filter_map(|r| r.error.map(|e| (r.n as f64, e))).collect();
            Series::new(method_label(&s.method, None), points)
        })
        .collect();
    let slopes = if geometric {
        studies
            .iter()
            .filter_map(|s| s.rate.map(ReferenceSlope::geometric))
            .collect()
    } else {
        studies
            .iter()
            .filter_map(|s| s.fitted_order.map(|p| ReferenceSlope::algebraic(p.round())))
            .collect()
    };
    let axes = if geometric { Axes::SemiLogY } else { Axes::LogLog };
    convergence_chart(title, axes, series, slopes)
}
