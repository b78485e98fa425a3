//! Work-precision: error against the median wall time of one computation.
//!
//! Each computation is repeated until the timing is stable (at least
//! [`MIN_REPEATS`] runs and [`MIN_SECONDS`] in total, at most [`MAX_REPEATS`]; a
//! computation whose first run takes longer than [`LONG_SECONDS`] runs
//! [`LONG_REPEATS`] times); the median is reported with the spread `(p90 - p10) / median`. Timings depend on the
//! machine and its load: they are labelled with the machine wherever they are written.

use crate::methods::MethodKind;
use crate::problem::{Error, Result};
use crate::report::chart::{work_precision_chart, Chart, Series};
use crate::report::table::method_label;
use crate::study::quantity::{method_at_for, Quantity};
use serde::Serialize;
use std::time::Instant;

/// Fewest timed runs of one computation.
pub const MIN_REPEATS: usize = 5;
/// Most timed runs of one computation (a very fast one stops here before [`MIN_SECONDS`]).
pub const MAX_REPEATS: usize = 200;
/// Least total seconds of timed runs, so that a fast computation is timed well above
/// the timer's resolution (tens of nanoseconds; a 1 ms computation still gets 50
/// runs). It was 0.2 s, to which the rows of `follower verify` taking 1-50 ms each ran:
/// the timed runs of its 69 rows summed to 12.8 s, now 7.8 s, 3.0 of them fd2's three
/// runs at N = 25600 (2026-12-23, load 7 on 2 cores). The medians, old and new run
/// back to back: ratio 0.99 in the median row, 0.87-1.08 in all but two (fd2 at N = 800
/// and 3200, 2.7 and 0.6, rows whose spread was 0.5-1.8 in one run or the other).
pub const MIN_SECONDS: f64 = 0.05;
/// A first run longer than this (fd2 at N = 25600 on the eigenvalue at sigma = 1000
/// takes ~1 s, fd4 at N = 4096-6000 and fd2 at 6400 0.1-0.25 s) needs fewer repeats:
/// timer resolution and scheduling jitter are a few milliseconds, far below it.
pub const LONG_SECONDS: f64 = 0.1;
/// Runs of a long computation: the median of three is robust to one outlier (a
/// run slowed by another process).
pub const LONG_REPEATS: usize = 3;

/// One method at one resolution.
#[derive(Debug, Clone, Serialize)]
pub struct WorkRow {
    /// The method's name (`MethodKind::name`).
    pub method: String,
    /// The rung: the resolution `N`, or for shooting the Newton tolerance exponent
    /// (`10^-n`); see `quantity::method_at`.
    pub n: Option<usize>,
    /// The quantity computed at this rung.
    pub value: f64,
    /// `|value - reference|`.
    pub error: f64,
    /// Median seconds of one computation of the quantity (method construction included).
    pub seconds: f64,
    /// `(p90 - p10) / median` of the repeated timings.
    pub spread: f64,
    /// Timed runs the median is over.
    pub repeats: usize,
}

/// A work-precision study of one quantity.
#[derive(Debug, Clone, Serialize)]
pub struct WorkPrecision {
    /// The operator.
    pub problem: crate::problem::Problem,
    /// The quantity's label (its `Display`).
    pub quantity: String,
    /// The 256-bit reference value the errors are taken against.
    pub reference: f64,
    /// The machine the timings were taken on ([`machine`]).
    pub machine: String,
    /// One row per `(method, n)` that gave a value, in the plan's order.
    pub rows: Vec<WorkRow>,
    /// The rungs that gave no value, and why: a resolution too coarse for the quantity
    /// (cheb's N = 8 at sigma = 1e4), or a computation that did not succeed there
    /// (shooting at a loose Newton tolerance at large sigma). Bad input still fails the
    /// study.
    pub notes: Vec<String>,
}

impl WorkPrecision {
    /// Error against median time, one line per method, Pareto front marked.
    pub fn chart(&self) -> Chart {
        let series = MethodKind::ALL
            .iter()
            .map(|k| {
                let points = self
                    .rows
                    .iter()
                    .filter(|r| r.method == k.name())
                    .map(|r| (r.seconds, r.error))
                    .collect();
                Series::new(method_label(k.name(), None), points)
            })
            .collect();
        work_precision_chart(
            format!("work-precision: {} ({})", self.quantity, self.machine),
            series,
            true,
        )
    }
}

/// Median and relative p10-p90 spread of repeated runs of `f`, and the count.
pub fn time_median<T>(mut f: impl FnMut() -> Result<T>) -> Result<(f64, f64, usize)> {
    let mut times: Vec<f64> = Vec::new();
    let start = Instant::now();
    let enough = |times: &[f64]| {
        let min = if times.first().is_some_and(|&t| t > LONG_SECONDS) {
            LONG_REPEATS
        } else {
            MIN_REPEATS
        };
        times.len() >= min && (start.elapsed().as_secs_f64() >= MIN_SECONDS || times.len() >= MAX_REPEATS)
    };
    while !enough(&times) {
        let t = Instant::now();
        std::hint::black_box(f()?);
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let q = |p: f64| times[((times.len() - 1) as f64 * p).round() as usize];
    let median = q(0.5);
    let spread = if median > 0.0 { (q(0.9) - q(0.1)) / median } else { 0.0 };
    Ok((median, spread, times.len()))
}

/// A short description of this machine (CPU model and core count) for labels.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    format!(
        "{cpu}, {cores} cores, {} {}",
        std::env::consts::OS,
        std::env::consts::ARCH
    )
}

/// Times every `(method, n)` on `quantity`; `progress` is called after each row.
pub fn run(quantity: Quantity, plan: &[(MethodKind, Vec<usize>)], progress: impl FnMut()) -> Result<WorkPrecision> {
    run_for(crate::problem::Problem::PAPER, quantity, plan, progress)
}

/// [`run`] for `problem`.
pub fn run_for(
    problem: crate::problem::Problem,
    quantity: Quantity,
    plan: &[(MethodKind, Vec<usize>)],
    progress: impl FnMut(),
) -> Result<WorkPrecision> {
    let reference = quantity.reference_for(problem)?;
    run_against(problem, quantity, reference, plan, progress)
}

/// [`run_for`] against a `reference` already computed (`quantity.reference_for(problem)`;
/// `follower verify` computes it beside its other studies, not in the timed part).
pub fn run_against(
    problem: crate::problem::Problem,
    quantity: Quantity,
    reference: f64,
    plan: &[(MethodKind, Vec<usize>)],
    mut progress: impl FnMut(),
) -> Result<WorkPrecision> {
    let mut rows = Vec::new();
    let mut notes = Vec::new();
    for (kind, ladder) in plan {
        for &n in ladder {
            // The value is the timed runs' own (each run computes the same number).
            let mut value = f64::NAN;
            let timed = time_median(|| {
                value = quantity.compute(method_at_for(problem, *kind, n)?.as_ref())?;
                Ok(value)
            });
            // A rung of the plan (the study's own, not the user's) that cannot resolve the
            // quantity, or a computation that did not succeed there, is a note.
            match timed {
                Ok((seconds, spread, repeats)) => rows.push(WorkRow {
                    method: kind.name().into(),
                    // For shooting the rung is the Newton tolerance exponent (10^-n).
                    n: Some(n),
                    value,
                    error: (value - reference).abs(),
                    seconds,
                    spread,
                    repeats,
                }),
                Err(e) if e.exit_code() == 2 && !matches!(e, Error::TooManyEigenvalues { .. }) => return Err(e),
                Err(e) => notes.push(format!(
                    "{} n = {n}: no value ({})",
                    kind.name(),
                    super::rung_failure(&e)
                )),
            }
            progress();
        }
    }
    Ok(WorkPrecision {
        problem,
        quantity: quantity.to_string(),
        reference,
        machine: machine(),
        rows,
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timing_repeats_at_least_the_minimum_and_reports_a_finite_spread() {
        let mut calls = 0;
        let (median, spread, repeats) = time_median(|| {
            calls += 1;
            Ok((0..1000).sum::<u64>())
        })
        .unwrap();
        assert!(repeats >= MIN_REPEATS && calls == repeats);
        assert!(median >= 0.0 && spread.is_finite());
    }

    /// Once the whole study failed (exit 1) on its first rung without a value:
    /// shooting at Newton tolerance 1e-4 does not certify the leading eigenvalue at
    /// sigma = 1e4, and cheb's N = 24 does not resolve it (`converge` noted such rungs).
    #[test]
    fn rungs_without_a_value_are_notes_and_the_others_rows() {
        let quantity: Quantity = "eigenvalue-1-re@10000".parse().unwrap();
        let plan = [(MethodKind::Shoot, vec![4, 16]), (MethodKind::Cheb, vec![24, 96])];
        let w = run(quantity, &plan, || {}).unwrap();
        let rows: Vec<(&str, Option<usize>)> = w.rows.iter().map(|r| (r.method.as_str(), r.n)).collect();
        assert_eq!(rows, [("shoot", Some(16)), ("cheb", Some(96))]);
        assert_eq!(w.notes.len(), 2, "{:?}", w.notes);
        assert!(
            w.notes[0].starts_with("shoot n = 4: no value") && w.notes[0].contains("certified"),
            "{:?}",
            w.notes
        );
        assert!(w.notes[1].starts_with("cheb n = 24: no value"), "{:?}", w.notes);
        // Shooting's value at 1e-16 is the reference's to rounding (256 bits, 2.48e7).
        assert!(w.rows[0].error <= 1e-8 * w.reference.abs(), "{:?}", w.rows[0]);
    }
}
