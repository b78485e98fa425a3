//! The failure atlas: every method over a grid of `(sigma, N)`, against the 256-bit
//! reference — numbers only (the page and the heat maps are `report::atlas`).
//!
//! At each point the method is asked for its `count` leading eigenvalues with their
//! error estimates ([`crate::accuracy::assess`]). Each listed eigenvalue `eta_k` is
//! matched to its nearest reference eigenvalue `eta*_k` (nearest pairs first, each
//! reference eigenvalue matched at most once), and
//!
//! - `error = max_k |eta_k - eta*_k| / max(|eta*_k|, 1)` (the true error),
//! - `estimate = max_k e_k / max(|eta_k|, 1)` with `e_k` the method's absolute estimate
//!   (`None` when any `e_k` is missing).
//!
//! The outcome is `ok`, `refused` (bad-input errors: a resolution outside the method's
//! range, more eigenvalues asked than the discretisation resolves), `failed` (the solve
//! did not converge, linear algebra, overflow) or `spurious`: an answer with a listed
//! eigenvalue farther than [`SPURIOUS`] of its modulus from its reference
//! eigenvalue, or a leading mode missing from the list (a reference eigenvalue among
//! the leading `count` that no listed eigenvalue matches, while one beyond them is).
//!
//! The reference list at each sigma is computed once: shooting's `count + EXTRA`
//! leading eigenvalues, each polished by Newton at 256 bits
//! ([`crate::reference::eigenvalue`]); the extra ones catch a method that skips a mode.

use crate::accuracy::{self, Assessed};
use crate::methods::chebyshev;
use crate::methods::finite_difference::{MAX_N_FD2, MAX_N_FD4, MIN_N_FD2, MIN_N_FD4};
use crate::methods::shooting::Shooting;
use crate::methods::{textbook, Method, MethodKind};
use crate::problem::{validate_sigma, Error, Problem, Result, SIGMA_MAX};
use crate::reference::{self, ReferenceOptions};
use crate::spectrum::sort_leading;
use num_complex::Complex64 as C64;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Leading eigenvalues judged at each point: three conjugate pairs (or six real
/// modes below the first exceptional point), as many as `spectrum` lists by default
/// and enough to see the higher modes fail before the leading one.
pub const COUNT: usize = 6;

/// Reference eigenvalues computed beyond `count`, so that a skipped mode is seen.
pub const EXTRA: usize = 4;

/// Relative distance to the nearest reference eigenvalue beyond which a listed
/// eigenvalue has no counterpart (spurious).
pub const SPURIOUS: f64 = 0.1;

/// Error below which a method "works" on the page.
pub const WORKS: f64 = 1e-8;

/// The follower forces of the grid: 0, then roughly log-spaced to `SIGMA_MAX`, with the
/// paper's points (the first exceptional point ~20.05, the Hopf point ~37.7, the second
/// exceptional point ~127.8, the second Hopf point ~174.6) as columns of their own.
pub const SIGMAS: [f64; 14] = [
    0.0, 1.0, 5.0, 20.05, 37.7, 70.0, 127.8, 174.6, 300.0, 500.0, 1000.0, 2000.0, 3000.0, SIGMA_MAX,
];

/// The resolutions of the atlas for each method, from its smallest accepted `N` to its
/// largest (shooting: one row without a resolution). Sparse so the whole atlas runs in
/// about a minute: cheb's dense work grows like N^3 (its largest accepted N, 1000,
/// would alone take minutes over the grid), so its ladder stops at 500.
pub fn ladder(kind: MethodKind) -> Vec<Option<usize>> {
    let doubling = |lo: usize, first: usize, hi: usize| {
        let mut v = vec![lo];
        let mut n = first;
        while n <= hi {
            v.push(n);
            n *= 2;
        }
        v
    };
    let rungs = match kind {
        MethodKind::Shoot => return vec![None],
        MethodKind::Cheb => {
            let mut v = vec![chebyshev::MIN_N, 12, 16, 24, 32, 48, 64, 96, 128, 200, 300, 500];
            v.retain(|&n| n <= chebyshev::MAX_N);
            v
        }
        MethodKind::Fd4 => doubling(MIN_N_FD4, 16, MAX_N_FD4),
        MethodKind::Fd2 => doubling(MIN_N_FD2, 8, MAX_N_FD2),
        // From its minimum through its optimum (N ~ 22) to where spurious modes lead
        // (N >= 71) and its largest accepted N.
        MethodKind::Textbook => {
            let mut v = vec![textbook::MIN_N, 8, 12, 16, 20, 24, 32, 48, 64, 96, 128, 200, 400];
            v.retain(|&n| n <= textbook::MAX_N);
            v
        }
    };
    rungs.into_iter().map(Some).collect()
}

/// What the method did at one point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    /// An answer, every listed eigenvalue matched to a reference one.
    Ok,
    /// Bad input at this point: a resolution outside the method's range, or more
    /// eigenvalues asked than the discretisation resolves.
    Refused,
    /// The solve did not converge (or linear algebra, overflow).
    Failed,
    /// An answer with a listed eigenvalue farther than [`SPURIOUS`] (relative) from its
    /// reference, or a leading mode missing from the list.
    Spurious,
}

impl Outcome {
    /// Every outcome, in declaration order.
    pub const ALL: [Outcome; 4] = [Outcome::Ok, Outcome::Refused, Outcome::Failed, Outcome::Spurious];

    /// The lowercase name used in atlas.json and on the page.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Ok => "ok",
            Outcome::Refused => "refused",
            Outcome::Failed => "failed",
            Outcome::Spurious => "spurious",
        }
    }
}

/// One `(sigma, N)` of one method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// The follower force.
    pub sigma: f64,
    /// The resolution `N` (`None` for shooting, which has none).
    pub n: Option<usize>,
    /// Worst relative true error over the listed eigenvalues (`None` without an answer).
    pub error: Option<f64>,
    /// Worst relative error estimate (`None` without an answer or where one is missing).
    pub estimate: Option<f64>,
    /// Wall time of the spectrum with its error estimates.
    pub seconds: f64,
    /// What the method did here.
    pub outcome: Outcome,
}

/// One method's points, sigma-major in the order of the grid, N ascending.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodAtlas {
    /// The method's name (`MethodKind::name`).
    pub method: String,
    /// Its points over the grid.
    pub points: Vec<Point>,
}

/// Why a point was not `ok`: the error's kind and message, or what made it spurious.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Note {
    /// The method's name.
    pub method: String,
    /// The point's follower force.
    pub sigma: f64,
    /// The point's resolution (`None` for shooting).
    pub n: Option<usize>,
    /// `InvalidResolution`, `TooManyEigenvalues`, `NoConvergence`, .., or `spurious`.
    pub kind: String,
    /// The error's message, or which eigenvalue was spurious or missing.
    pub message: String,
}

/// An eigenvalue whose estimate is below its true error (both absolute).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Miss {
    /// The method's name.
    pub method: String,
    /// The point's follower force.
    pub sigma: f64,
    /// The point's resolution (`None` for shooting).
    pub n: Option<usize>,
    /// Position in the method's list (0 = leading).
    pub index: usize,
    /// `Re eta` of the listed eigenvalue.
    pub re: f64,
    /// `Im eta` of the listed eigenvalue.
    pub im: f64,
    /// Absolute true error `|eta - eta*|` against its matched reference eigenvalue.
    pub error: f64,
    /// The method's absolute error estimate (`None` where it gave none).
    pub estimate: Option<f64>,
    /// Whether the method called this eigenvalue resolved: a miss on a resolved
    /// eigenvalue is a broken promise, on an unresolved one the estimate was only a
    /// lower bound by definition (`follower::accuracy`).
    pub resolved: bool,
}

/// The reference list at one sigma.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReferenceColumn {
    /// The operator (the paper's unless said).
    #[serde(default)]
    pub problem: Problem,
    /// The follower force.
    pub sigma: f64,
    /// `[re, im]`, sorted leading first, both members of each pair.
    pub eigenvalues: Vec<[f64; 2]>,
    /// Largest relative error estimate of the high-precision solves.
    pub worst_estimate: f64,
    /// Largest working precision needed (256 bits, more where that did not converge).
    pub precision_bits: u32,
}

/// The whole atlas (serialised as verification/atlas/atlas.json).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Atlas {
    /// The operator (the paper's unless said).
    #[serde(default)]
    pub problem: Problem,
    /// One entry per method, in [`MethodKind::ALL`]'s order.
    pub methods: Vec<MethodAtlas>,
    /// Leading eigenvalues judged at each point ([`COUNT`]).
    pub count: usize,
    /// Working precision of the reference solves, in bits (256).
    pub reference_precision_bits: u32,
    /// The grid's follower forces ([`SIGMAS`]).
    pub sigmas: Vec<f64>,
    /// Relative distance beyond which a listed eigenvalue is spurious ([`SPURIOUS`]).
    pub spurious_threshold: f64,
    /// Error below which a method "works" on the page ([`WORKS`]).
    pub works_below: f64,
    /// The reference list at each sigma of the grid.
    pub references: Vec<ReferenceColumn>,
    /// Why each point that is not `ok` is what it is, in point order.
    pub notes: Vec<Note>,
    /// Every eigenvalue (at an answered point) whose estimate is below its true error.
    pub misses: Vec<Miss>,
    /// Wall time of the whole atlas, references included.
    pub seconds: f64,
}

/// The grid's follower forces up to `sigma_max` (in `[0, SIGMA_MAX]`).
pub fn sigmas(sigma_max: f64) -> Result<Vec<f64>> {
    if !(0.0..=SIGMA_MAX).contains(&sigma_max) {
        return Err(Error::InvalidParameter {
            name: "sigma-max",
            value: sigma_max,
            reason: format!("must lie in [0, {SIGMA_MAX}] (the follower forces the methods accept)"),
        });
    }
    Ok(SIGMAS.iter().copied().filter(|&s| s <= sigma_max).collect())
}

/// Number of `(method, sigma, N)` points of the atlas up to `sigma_max`.
pub fn size(sigma_max: f64) -> Result<usize> {
    let columns = sigmas(sigma_max)?.len();
    Ok(MethodKind::ALL.iter().map(|&k| ladder(k).len() * columns).sum())
}

/// Runs the atlas up to `sigma_max`; `progress(done, total)` after each point.
pub fn run(sigma_max: f64, progress: impl FnMut(usize, usize)) -> Result<Atlas> {
    run_for(Problem::PAPER, sigma_max, progress)
}

/// [`run`] for `problem`.
pub fn run_for(problem: Problem, sigma_max: f64, mut progress: impl FnMut(usize, usize)) -> Result<Atlas> {
    let start = Instant::now();
    let grid = sigmas(sigma_max)?;
    let total = size(sigma_max)?;
    let opts = ReferenceOptions::default();
    let references = grid
        .iter()
        .map(|&s| reference_column_for(problem, s, COUNT + EXTRA, &opts))
        .collect::<Result<Vec<_>>>()?;
    let mut methods = Vec::new();
    let mut notes = Vec::new();
    let mut misses = Vec::new();
    let mut done = 0;
    for kind in MethodKind::ALL {
        let mut points = Vec::new();
        for column in &references {
            for n in ladder(kind) {
                let judged = judge(kind, n, column)?;
                if let Some(note) = judged.note {
                    notes.push(note);
                }
                misses.extend(judged.misses);
                points.push(judged.point);
                done += 1;
                progress(done, total);
            }
        }
        methods.push(MethodAtlas {
            method: kind.name().into(),
            points,
        });
    }
    Ok(Atlas {
        problem,
        methods,
        count: COUNT,
        reference_precision_bits: opts.precision_bits,
        sigmas: grid,
        spurious_threshold: SPURIOUS,
        works_below: WORKS,
        references,
        notes,
        misses,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// Shooting's `count` leading eigenvalues at `sigma`, each polished at 256 bits (the
/// upper member of each pair; the lower one is its conjugate, the operator being real).
pub fn reference_column(sigma: f64, count: usize, opts: &ReferenceOptions) -> Result<ReferenceColumn> {
    reference_column_for(Problem::PAPER, sigma, count, opts)
}

/// [`reference_column`] for `problem` (a pinned base's rigid mode included: it is an
/// eigenvalue every method must list).
pub fn reference_column_for(
    problem: Problem,
    sigma: f64,
    count: usize,
    opts: &ReferenceOptions,
) -> Result<ReferenceColumn> {
    validate_sigma(sigma)?;
    let seeds = Shooting::for_problem(problem)?.spectrum(sigma, count)?;
    let mut values = Vec::new();
    let mut worst: f64 = 0.0;
    let mut bits = opts.precision_bits;
    for seed in seeds.upper() {
        let (r, used) = polished(problem, sigma, seed, opts)?;
        bits = bits.max(used);
        let eta = C64::new(r.re.approx, r.im.approx);
        let scale = eta.norm().max(1.0);
        // Newton at 256 bits must polish shooting's root, not jump to another one.
        if (eta - seed).norm() > 1e-6 * scale {
            return Err(Error::data(
                "atlas reference",
                format!("at sigma = {sigma} Newton from {seed} went to {eta}"),
            ));
        }
        worst = worst.max(r.re.error_estimate.max(r.im.error_estimate) / scale);
        values.push(eta);
        if eta.im != 0.0 {
            values.push(eta.conj());
        }
    }
    if values.len() < count {
        return Err(Error::data(
            "atlas reference",
            format!(
                "at sigma = {sigma} shooting listed {} eigenvalues, {count} asked",
                values.len()
            ),
        ));
    }
    Ok(ReferenceColumn {
        problem,
        sigma,
        eigenvalues: sort_leading(values).iter().map(|z| [z.re, z.im]).collect(),
        worst_estimate: worst,
        precision_bits: bits,
    })
}

/// The 256-bit Newton solve of `seed`, repeated at twice and four times the precision
/// where it does not converge: high modes at small sigma (|eta| ~ 1e6) lose more bits
/// to cancellation in the fundamental matrix than 256 leave. Returns the bits used.
fn polished(
    problem: Problem,
    sigma: f64,
    seed: C64,
    opts: &ReferenceOptions,
) -> Result<(reference::EigenvalueReference, u32)> {
    let mut last = None;
    for factor in [1, 2, 4] {
        let o = ReferenceOptions {
            precision_bits: opts.precision_bits * factor,
            check_precision_bits: opts.check_precision_bits * factor,
            ..opts.clone()
        };
        match reference::eigenvalue_for(problem, sigma, seed, &o) {
            Ok(r) => return Ok((r, o.precision_bits)),
            Err(e @ Error::NoConvergence { .. }) => last = Some(e),
            Err(e) => return Err(e),
        }
    }
    Err(last.expect("three attempts"))
}

/// A point with why it is what it is and the eigenvalues whose estimate missed.
#[derive(Debug, Clone, PartialEq)]
pub struct Judged {
    /// The point with its errors, time and outcome.
    pub point: Point,
    /// Why it is not `ok` (`None` when it is).
    pub note: Option<Note>,
    /// Its eigenvalues whose estimate is below the true error.
    pub misses: Vec<Miss>,
}

/// Runs `kind` at resolution `n` on `column.sigma` and judges it against the column
/// (one point of [`run`]).
pub fn judge(kind: MethodKind, n: Option<usize>, column: &ReferenceColumn) -> Result<Judged> {
    let sigma = column.sigma;
    let note = |kind_name: &str, message: String| Note {
        method: kind.name().into(),
        sigma,
        n,
        kind: kind_name.into(),
        message,
    };
    let start = Instant::now();
    let answer = kind
        .build_for(column.problem, n, crate::budget::TimeLimit::DEFAULT)
        .and_then(|m| accuracy::assess(m.as_ref(), sigma, COUNT, None));
    let seconds = start.elapsed().as_secs_f64();
    let mut point = Point {
        sigma,
        n,
        error: None,
        estimate: None,
        seconds,
        outcome: Outcome::Ok,
    };
    let assessed = match answer {
        Ok(a) => a,
        Err(e) => {
            point.outcome = classify(&e)?;
            let note = Some(note(error_kind(&e), e.to_string()));
            return Ok(Judged {
                point,
                note,
                misses: Vec::new(),
            });
        }
    };
    let reference: Vec<C64> = column.eigenvalues.iter().map(|&[re, im]| C64::new(re, im)).collect();
    let compared = compare(&assessed, &reference);
    point.error = Some(compared.error);
    point.estimate = compared.estimate;
    let misses = compared
        .misses
        .iter()
        .map(|&(index, error, estimate)| {
            let eta = assessed.spectrum.eigenvalues[index];
            Miss {
                method: kind.name().into(),
                sigma,
                n,
                index,
                re: eta.re,
                im: eta.im,
                error,
                estimate,
                resolved: assessed.resolved[index],
            }
        })
        .collect();
    let note = compared.spurious.map(|why| {
        point.outcome = Outcome::Spurious;
        note("spurious", why)
    });
    Ok(Judged { point, note, misses })
}

/// Refused (bad input at this point: the method's range or resolving power) or failed
/// (the solve itself); anything else is not the method's answer and stops the atlas.
fn classify(e: &Error) -> Result<Outcome> {
    match e {
        Error::InvalidParameter { .. }
        | Error::InvalidText { .. }
        | Error::InvalidResolution { .. }
        | Error::TooManyEigenvalues { .. } => Ok(Outcome::Refused),
        Error::NoConvergence { .. }
        | Error::NotCertified { .. }
        | Error::LinearAlgebra(_)
        | Error::Overflow(_)
        | Error::BlowUp(_)
        | Error::Measurement(_) => Ok(Outcome::Failed),
        Error::Data { .. } | Error::Io { .. } => Err(e.clone()),
    }
}

/// The error variant's name, as the page groups them.
pub fn error_kind(e: &Error) -> &'static str {
    match e {
        Error::InvalidParameter { .. } => "InvalidParameter",
        Error::InvalidText { .. } => "InvalidText",
        Error::InvalidResolution { .. } => "InvalidResolution",
        Error::TooManyEigenvalues { .. } => "TooManyEigenvalues",
        Error::NoConvergence { .. } => "NoConvergence",
        Error::NotCertified { .. } => "NotCertified",
        Error::LinearAlgebra(_) => "LinearAlgebra",
        Error::Overflow(_) => "Overflow",
        Error::BlowUp(_) => "BlowUp",
        Error::Measurement(_) => "Measurement",
        Error::Data { .. } => "Data",
        Error::Io { .. } => "Io",
    }
}

/// An answer against the reference list.
struct Compared {
    error: f64,
    estimate: Option<f64>,
    /// Why the answer is spurious, if it is.
    spurious: Option<String>,
    /// `(index, absolute error, absolute estimate)` where the estimate is below the error.
    misses: Vec<(usize, f64, Option<f64>)>,
}

fn relative(z: C64, scale: C64) -> f64 {
    z.norm() / scale.norm().max(1.0)
}

/// Pairs each listed eigenvalue with a distinct reference eigenvalue, nearest pairs
/// first (greedy on the distance): a duplicate or a real pair where the truth is a
/// complex pair cannot claim one reference twice. `reference` holds more than the list.
fn assign(etas: &[C64], reference: &[C64]) -> Vec<usize> {
    let mut pairs: Vec<(f64, usize, usize)> = etas
        .iter()
        .enumerate()
        .flat_map(|(k, &eta)| {
            reference
                .iter()
                .enumerate()
                .map(move |(r, &z)| ((eta - z).norm(), k, r))
        })
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut matched = vec![usize::MAX; etas.len()];
    let mut taken = vec![false; reference.len()];
    for (_, k, r) in pairs {
        if matched[k] == usize::MAX && !taken[r] {
            matched[k] = r;
            taken[r] = true;
        }
    }
    matched
}

fn nearest(eta: C64, reference: &[C64]) -> usize {
    (0..reference.len())
        .min_by(|&i, &j| (eta - reference[i]).norm().total_cmp(&(eta - reference[j]).norm()))
        .unwrap_or(0)
}

/// Matches the list to the reference ([`assign`]) and applies the rules of the module
/// doc. `reference` is sorted leading first.
fn compare(a: &Assessed, reference: &[C64]) -> Compared {
    let etas = &a.spectrum.eigenvalues;
    let matched = assign(etas, reference);
    let mut error: f64 = 0.0;
    let mut misses = Vec::new();
    let mut far = None;
    for (k, (&eta, &r)) in etas.iter().zip(&matched).enumerate() {
        let abs = (eta - reference[r]).norm();
        let rel = relative(eta - reference[r], reference[r]);
        error = error.max(rel);
        if rel > SPURIOUS && far.is_none() {
            let nearest = nearest(eta, reference);
            let duplicate = if nearest == r {
                String::new()
            } else {
                format!(
                    " (its nearest, {}, is matched to a closer listed eigenvalue: a duplicate)",
                    show(reference[nearest])
                )
            };
            far = Some(format!(
                "eigenvalue {} = {} is {} (relative) from its reference eigenvalue {}{duplicate}",
                k + 1,
                show(eta),
                short(rel),
                show(reference[r])
            ));
        }
        if a.errors[k].is_none_or(|e| e < abs) {
            misses.push((k, abs, a.errors[k]));
        }
    }
    let estimate = etas
        .iter()
        .zip(&a.errors)
        .map(|(z, e)| e.map(|e| e / z.norm().max(1.0)))
        .try_fold(0.0, |acc: f64, e| e.map(|e| acc.max(e)));
    let spurious = far.or_else(|| missing_mode(&matched, reference));
    Compared {
        error,
        estimate,
        spurious,
        misses,
    }
}

/// A leading reference eigenvalue that the list skips while it matches one beyond: a
/// mode missing from the leading list. A tie in real part (within 1e-9 relative) is
/// not a skip (the order of equal real parts is the sort's, not the physics').
fn missing_mode(matched: &[usize], reference: &[C64]) -> Option<String> {
    let deepest = matched.iter().copied().max()?;
    let skipped = (0..matched.len()).find(|i| !matched.contains(i))?;
    let gap = reference[skipped].re - reference[deepest].re;
    (gap > 1e-9 * reference[skipped].norm().max(1.0)).then(|| {
        format!(
            "the leading list skips reference eigenvalue {} = {} but lists one matching \
             reference eigenvalue {} = {}",
            skipped + 1,
            show(reference[skipped]),
            deepest + 1,
            show(reference[deepest])
        )
    })
}

fn short(x: f64) -> String {
    format!("{x:.1e}")
}

fn show(z: C64) -> String {
    if z.im == 0.0 {
        format!("{:.6e}", z.re)
    } else {
        format!(
            "{:.6e} {} {:.4e}i",
            z.re,
            if z.im < 0.0 { '-' } else { '+' },
            z.im.abs()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_ladder_spans_its_methods_accepted_range() {
        for kind in MethodKind::ALL {
            let rungs = ladder(kind);
            assert!(!rungs.is_empty(), "{kind}");
            for n in &rungs {
                assert!(kind.build(*n).is_ok(), "{kind} N = {n:?} is not accepted");
            }
            if let Some(Some(lo)) = rungs.first() {
                // One below the smallest rung is refused: the ladder starts at the minimum.
                assert!(kind.build(Some(lo - 1)).is_err(), "{kind} accepts N = {}", lo - 1);
            }
            assert!(rungs.windows(2).all(|w| w[0] < w[1]), "{kind} {rungs:?}");
        }
    }

    #[test]
    fn the_grid_holds_zero_the_papers_points_and_the_largest_force() {
        let g = sigmas(SIGMA_MAX).unwrap();
        for s in [0.0, 20.05, 37.7, 127.8, 174.6, 500.0, 1000.0, 3000.0, SIGMA_MAX] {
            assert!(g.contains(&s), "{s}");
        }
        assert!(g.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(sigmas(0.0).unwrap(), vec![0.0]);
        for bad in [f64::NAN, -1.0, 1e4 + 1.0, f64::INFINITY] {
            assert!(matches!(
                sigmas(bad),
                Err(Error::InvalidParameter { name: "sigma-max", .. })
            ));
        }
    }

    #[test]
    fn each_reference_eigenvalue_is_claimed_once_and_skips_are_seen() {
        let r = [
            C64::new(10.0, 3.0),
            C64::new(10.0, -3.0),
            C64::new(5.0, 0.0),
            C64::new(-40.0, 0.0),
        ];
        // Two reals where the truth is a pair: each takes one member, no skip.
        let reals = [C64::new(10.5, 0.0), C64::new(9.5, 0.0)];
        let m = assign(&reals, &r);
        assert_eq!(m, vec![0, 1]);
        assert!(missing_mode(&m, &r).is_none());
        // A duplicate of the leading value takes the next nearest: the pair's partner.
        let dup = [C64::new(10.0, 3.0), C64::new(10.0, 3.0), C64::new(5.0, 0.0)];
        assert_eq!(assign(&dup, &r), vec![0, 1, 2]);
        // The list skips 5 and lists -40: a missing mode.
        let skip = [C64::new(10.0, 3.0), C64::new(10.0, -3.0), C64::new(-40.0, 0.0)];
        let m = assign(&skip, &r);
        assert_eq!(m, vec![0, 1, 3]);
        assert!(missing_mode(&m, &r).unwrap().contains("skips reference eigenvalue 3"));
        // Equal real parts in another order are not a skip.
        let rt = [
            C64::new(3.0, 0.0),
            C64::new(1.0, 2.0),
            C64::new(1.0, -2.0),
            C64::new(1.0, 5.0),
            C64::new(1.0, -5.0),
        ];
        let tie = [C64::new(3.0, 0.0), C64::new(1.0, 5.0), C64::new(1.0, -5.0)];
        let m = assign(&tie, &rt);
        assert_eq!(m, vec![0, 3, 4]);
        assert!(missing_mode(&m, &rt).is_none());
    }
}
