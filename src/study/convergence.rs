//! Convergence analysis of a resolution ladder, independent of the method.
//!
//! Input: rungs `(n, value)` at strictly increasing resolution `n` (any ladder:
//! `10, 12, 16, 20, 24, 32, 48` and `50, 100, …, 800` alike; nothing assumes a
//! fixed refinement ratio), an optional reference value and a [`KindHint`].
//! Output: a serialisable [`ConvergenceStudy`]. The rules, each with its
//! threshold and the reason for it:
//!
//! * **Errors.** With a reference, `e_i = |v_i - ref|`. Without one
//!   (self-convergence), `e_i` is estimated from `d_i = v_{i+1} - v_i` as
//!   `|d_i| / |1 - s/G_i|`, where `G_i = e_i/e_{i+1}` is the gain of the pair
//!   predicted by the three-rung observed order (algebraic, `G = (n_{i+1}/n_i)^p`)
//!   or rate (geometric, `G = rho^(n_{i+1}-n_i)`) and `s = ±1` marks monotone or
//!   oscillatory convergence. This is Richardson's estimate with a general ratio
//!   (it is exact for `v* + C n^-p` and for `v* + C rho^-n`); the finer triple
//!   containing the pair is used. Where no positive order can be observed (equal
//!   values, noise) the plain difference `|d_i|` is used and the rungs are named
//!   in the notes. The finest rung has no finer neighbour, so its `error` is
//!   `None`: estimating it by extrapolation would only restate the fit. Its
//!   uncertainty is what [`ConvergenceStudy::gci`] reports.
//! * **Exact zeros.** An error `<= TINY` (`1e-300`: the value equals the
//!   reference to the last bit) has no logarithm; its local orders are `None`
//!   and the rung is at or below the floor.
//! * **Local slopes.** For a step `i-1 -> i`, `s_i = ln(e_{i-1}/e_i) / Δx_i` with
//!   `x = ln n` (algebraic: the local order) or `x = n` (geometric: the
//!   logarithm of the local rate). `Row::order` always holds the algebraic
//!   local order; `Row::rate = exp(s_i)` is given for geometric studies.
//! * **Floor.** A step is *stalled* if the error grew or held (`s_i <= 0`) or
//!   fell by less than [`STALL_FRACTION`] (one third) of the median slope of the
//!   earlier steps: in log terms it achieved less than a third of the
//!   established decrease, which truncation error does not do but roundoff
//!   (growth like `n^2` for fd, or a jittering plateau) does. The ladder has
//!   reached a floor if an error is exactly zero, if the error minimum lies
//!   before the finest rung (the finer rungs do not improve on it), or if the
//!   final step is stalled. The floor starts at the minimum (or first zero) and
//!   extends back over the stalled steps leading to it (and over a step into an
//!   exact zero when the step before it is stalled: a zero on a plateau); `floor` is the median of
//!   the errors from there up to the minimum (the level reached before any
//!   growth). Exception: an isolated dip (the error changing sign near a rung)
//!   is not a floor: the minimum has at least three finer rungs, the last two
//!   steps are not stalled, and from the rung before the minimum to the finest
//!   the error fell at no less than a third of the earlier trend. Rungs from `floor_from` on are excluded from every fit.
//! * **Asymptotic range.** Among the pre-floor rungs, the contiguous window of at
//!   least three rungs whose every local slope lies within [`ORDER_TOLERANCE`]
//!   (10%) of the window's least-squares slope; the window ending at the finest
//!   such rung wins, then the longest. This skips pre-asymptotic coarse rungs
//!   and any pre-floor rung already bent by roundoff. If no such window exists,
//!   the last two pre-floor rungs are used (said in the notes); fewer than two
//!   rungs with an error (with a reference: 2 rungs; self-convergence: 3 rungs)
//!   give no fit (`None`), never a made-up number.
//! * **Kind (Auto).** Least-squares fits of `ln e` against `ln n` and against `n`
//!   over the rungs before the error minimum (all rungs if the minimum is the
//!   finest one); the smaller rms residual decides, ties and fewer than
//!   [`MIN_AUTO_RUNGS`] rungs give algebraic (two points fit either model
//!   exactly). Without a reference the decision uses `|v_i - v_{i+1}|`, which
//!   has the shape of the error in both models.
//! * **Richardson and GCI.** From the last three pre-floor rungs `a < b < c` the
//!   observed order `p` (or `ln rho`) is the unique positive root of Roache's /
//!   Celik et al. (2008) equation with a general ratio,
//!   `ln|d_ab/d_bc| = t A + ln(e^(t B) - s) - ln(e^(t A) - s)`
//!   (`A`, `B` the fine and coarse steps in `x`). The right side increases
//!   strictly in `t > 0`, so a bracketed bisection always converges; if the
//!   left side lies outside the range (no positive order) there is no
//!   extrapolation. With `G = e^(t A)`: `v_ext = v_c + (v_c - v_b)/(s G - 1)`
//!   and `GCI = 1.25 |v_c - v_b| / (G - 1)` (Roache's safety factor for three
//!   grids; absolute, not relative).

use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

use crate::problem::{Error, Result};

/// Errors at or below this are exact agreement (no logarithm is taken).
pub const TINY: f64 = 1e-300;
/// A step is stalled if its slope is below this fraction of the earlier trend.
pub const STALL_FRACTION: f64 = 1.0 / 3.0;
/// Relative agreement of local slopes with the fitted slope in the asymptotic range.
pub const ORDER_TOLERANCE: f64 = 0.1;
/// Roache's factor of safety for a three-grid study.
pub const GCI_SAFETY_FACTOR: f64 = 1.25;
/// Fewest rungs on which Auto compares the two fits (two fit both exactly).
pub const MIN_AUTO_RUNGS: usize = 3;

/// How the error falls with the resolution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// `e ~ C n^-p`.
    Algebraic,
    /// `e ~ C rho^-n`.
    Geometric,
}

/// What the caller knows about the kind of convergence.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum KindHint {
    /// Fit `e ~ C n^-p` ([`Kind::Algebraic`]).
    Algebraic,
    /// Fit `e ~ C rho^-n` ([`Kind::Geometric`]).
    Geometric,
    /// Decide from the data (smaller residual of the two fits).
    Auto,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Algebraic => "algebraic",
            Kind::Geometric => "geometric",
        }
    }

    /// Step from `n0` to `n1` in the fit coordinate (`ln n` or `n`).
    fn gap(self, n0: usize, n1: usize) -> f64 {
        match self {
            Kind::Algebraic => (n1 as f64 / n0 as f64).ln(),
            Kind::Geometric => n1 as f64 - n0 as f64,
        }
    }

    fn coordinate(self, n: usize) -> f64 {
        match self {
            Kind::Algebraic => (n as f64).ln(),
            Kind::Geometric => n as f64,
        }
    }

    fn slope_word(self) -> &'static str {
        match self {
            Kind::Algebraic => "order",
            Kind::Geometric => "rate",
        }
    }
}

/// One rung of the ladder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The rung: resolution `N`, or for shooting the Newton tolerance exponent.
    pub n: usize,
    /// The quantity computed at this rung.
    pub value: f64,
    /// `|value - reference|`, or the self-convergence estimate (`None` for the
    /// finest rung without a reference).
    pub error: Option<f64>,
    /// Local algebraic order from the previous rung: `ln(e_{i-1}/e_i)/ln(n_i/n_{i-1})`.
    pub order: Option<f64>,
    /// Local geometric rate from the previous rung, `(e_{i-1}/e_i)^(1/(n_i-n_{i-1}))`
    /// (geometric studies only).
    pub rate: Option<f64>,
}

/// The analysis of one ladder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceStudy {
    /// The operator (the paper's unless the study says otherwise).
    pub problem: crate::problem::Problem,
    /// The method's name (`MethodKind::name`).
    pub method: String,
    /// The quantity's label.
    pub quantity: String,
    /// The value errors are taken against (`None`: self-convergence).
    pub reference: Option<f64>,
    /// The ladder, `n` ascending.
    pub rows: Vec<Row>,
    /// The kind of convergence fitted (given, or chosen by [`KindHint::Auto`]).
    pub kind: Kind,
    /// Least-squares order `p` of `ln e` vs `ln n` over the asymptotic range (algebraic).
    pub fitted_order: Option<f64>,
    /// `rho` in `e ~ C rho^-n`, least squares of `ln e` vs `n` over the asymptotic range (geometric).
    pub rate: Option<f64>,
    /// Roundoff floor level (median error from `floor_from` to the minimum).
    pub floor: Option<f64>,
    /// The `n` where the floor starts.
    pub floor_from: Option<usize>,
    /// First and last `n` used in the fit.
    pub asymptotic_range: Option<(usize, usize)>,
    /// Why the asymptotic range is what it is (or why there is none).
    pub range_reason: String,
    /// Richardson-extrapolated value from the last three pre-floor rungs.
    pub richardson: Option<f64>,
    /// Grid Convergence Index of the finest pre-floor value, absolute.
    pub gci: Option<f64>,
    /// Three-rung observed order behind `richardson`/`gci` (algebraic).
    pub observed_order: Option<f64>,
    /// Three-rung observed rate behind `richardson`/`gci` (geometric).
    pub observed_rate: Option<f64>,
    /// Caveats of the analysis (kind assumed, no fit, oscillation, ...), one line each.
    pub notes: Vec<String>,
}

fn invalid(name: &'static str, value: f64, reason: String) -> Error {
    Error::InvalidParameter { name, value, reason }
}

fn validate(rungs: &[(usize, f64)], reference: Option<f64>) -> Result<()> {
    if rungs.len() < 2 {
        return Err(Error::InvalidText {
            name: "ladder",
            value: rungs.iter().map(|r| r.0.to_string()).collect::<Vec<_>>().join(","),
            reason: format!(
                "a convergence study needs at least 2 rungs with a value, got {}",
                rungs.len()
            ),
        });
    }
    for (i, &(n, v)) in rungs.iter().enumerate() {
        if n == 0 {
            return Err(invalid("n", 0.0, format!("resolution of rung {i} must be positive")));
        }
        if !v.is_finite() {
            return Err(invalid("value", v, format!("value at n = {n} must be finite")));
        }
        if i > 0 {
            let prev = rungs[i - 1].0;
            if n <= prev {
                return Err(invalid(
                    "n",
                    n as f64,
                    format!("resolutions must increase strictly: n = {n} follows n = {prev}"),
                ));
            }
            if n as f64 <= prev as f64 {
                return Err(invalid(
                    "n",
                    n as f64,
                    format!("n = {n} and n = {prev} are indistinguishable in double precision"),
                ));
            }
        }
    }
    if let Some(r) = reference {
        if !r.is_finite() {
            return Err(invalid("reference", r, "reference value must be finite".into()));
        }
    }
    Ok(())
}

/// Least-squares line `y = slope x + intercept`, with the rms residual.
/// Fit of `ln e` vs the kind's coordinate over `idx`; returns the decay slope
/// (`p` or `ln rho`, positive when converging) and the rms residual.
fn fit_decay(kind: Kind, ns: &[usize], es: &[f64], idx: std::ops::RangeInclusive<usize>) -> Option<(f64, f64)> {
    let xs: Vec<f64> = idx.clone().map(|i| kind.coordinate(ns[i])).collect();
    let ys: Vec<f64> = idx.map(|i| es[i].ln()).collect();
    crate::stats::line_fit(&xs, &ys).map(|f| (-f.slope, f.rms()))
}

/// `s_j` for the step `j-1 -> j` (positive when the error falls).
fn local_slope(kind: Kind, ns: &[usize], es: &[f64], j: usize) -> Option<f64> {
    let (e0, e1) = (es[j - 1], es[j]);
    if e0 <= TINY || e1 <= TINY {
        return None;
    }
    let s = (e0.ln() - e1.ln()) / kind.gap(ns[j - 1], ns[j]);
    s.is_finite().then_some(s)
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let k = v.len();
    Some(if k % 2 == 1 {
        v[k / 2]
    } else {
        0.5 * (v[k / 2 - 1] + v[k / 2])
    })
}

/// Index of the first exact zero, else of the first minimum.
fn minimum_index(es: &[f64]) -> usize {
    if let Some(z) = es.iter().position(|&e| e <= TINY) {
        return z;
    }
    let mut k = 0;
    for (i, &e) in es.iter().enumerate() {
        if e < es[k] {
            k = i;
        }
    }
    k
}

/// `ln(e^x - s)` for `x > 0`, `s = ±1`, without overflow or cancellation.
fn ln_exp_minus(x: f64, s: f64) -> f64 {
    if s > 0.0 {
        if x > 30.0 {
            x + (-(-x).exp()).ln_1p()
        } else {
            x.exp_m1().ln()
        }
    } else {
        x + (-x).exp().ln_1p()
    }
}

/// Observed order (algebraic: `p`; geometric: `ln rho`) from three rungs
/// `a < b < c` with a general ratio, and the sign `s` (+1 monotone, -1
/// oscillatory). Safeguarded: bisection on a strictly increasing function.
fn three_rung(kind: Kind, n: [usize; 3], v: [f64; 3]) -> Option<(f64, f64)> {
    let d_ab = v[1] - v[0];
    let d_bc = v[2] - v[1];
    if !(d_ab.abs() > TINY && d_bc.abs() > TINY) {
        return None;
    }
    let s = if (d_ab > 0.0) == (d_bc > 0.0) { 1.0 } else { -1.0 };
    let lnq = d_ab.abs().ln() - d_bc.abs().ln();
    let coarse = kind.gap(n[0], n[1]);
    let fine = kind.gap(n[1], n[2]);
    let g = |t: f64| t * fine + ln_exp_minus(t * coarse, s) - ln_exp_minus(t * fine, s) - lnq;
    let g0 = if s > 0.0 { (coarse / fine).ln() - lnq } else { -lnq };
    if g0.is_nan() || g0 >= 0.0 {
        return None;
    }
    let mut hi = 700.0 / coarse.max(fine);
    let g_hi = g(hi);
    if g_hi.is_nan() || g_hi <= 0.0 {
        return None;
    }
    let mut lo = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo <= 1e-15 * hi {
            break;
        }
    }
    let t = 0.5 * (lo + hi);
    (t.is_finite() && t > 0.0).then_some((t, s))
}

fn choose_kind(hint: KindHint, ns: &[usize], es: &[f64], what: &str, notes: &mut Vec<String>) -> Kind {
    match hint {
        KindHint::Algebraic => Kind::Algebraic,
        KindHint::Geometric => Kind::Geometric,
        KindHint::Auto => {
            let m = es.len();
            let k = minimum_index(es);
            let end = if k + 1 == m && es[k] > TINY { m } else { k };
            if end < MIN_AUTO_RUNGS {
                notes.push(format!(
                    "kind: algebraic assumed (Auto needs {MIN_AUTO_RUNGS} rungs of {what} before the error minimum, has {end})"
                ));
                return Kind::Algebraic;
            }
            let alg = fit_decay(Kind::Algebraic, ns, es, 0..=end - 1);
            let geo = fit_decay(Kind::Geometric, ns, es, 0..=end - 1);
            match (alg, geo) {
                (Some((_, ra)), Some((_, rg))) => {
                    let kind = if rg < ra { Kind::Geometric } else { Kind::Algebraic };
                    notes.push(format!(
                        "kind: {} chosen by Auto (rms residual of ln({what}): {ra:.3e} vs ln n, {rg:.3e} vs n, over n = {}..{})",
                        kind.name(),
                        ns[0],
                        ns[end - 1]
                    ));
                    kind
                }
                _ => {
                    notes.push("kind: algebraic assumed (Auto fits failed)".into());
                    Kind::Algebraic
                }
            }
        }
    }
}

/// Self-convergence error estimates for rungs `0..m-1` (see the module docs).
fn self_convergence_errors(kind: Kind, ns: &[usize], vs: &[f64], notes: &mut Vec<String>) -> Vec<f64> {
    let m = ns.len();
    let mut es = Vec::with_capacity(m - 1);
    let mut plain = Vec::new();
    for i in 0..m - 1 {
        let d = (vs[i + 1] - vs[i]).abs();
        let est = if m >= 3 {
            let j = if i + 2 < m { i } else { i - 1 };
            three_rung(kind, [ns[j], ns[j + 1], ns[j + 2]], [vs[j], vs[j + 1], vs[j + 2]]).and_then(|(t, s)| {
                let gain = (t * kind.gap(ns[i], ns[i + 1])).exp();
                let e = d / (1.0 - s / gain).abs();
                (gain > 1.0 && e.is_finite()).then_some(e)
            })
        } else {
            None
        };
        match est {
            Some(e) => es.push(e),
            None => {
                plain.push(ns[i].to_string());
                es.push(d);
            }
        }
    }
    notes.push(format!(
        "self-convergence: e_i = |v_i - v_(i+1)| / |1 - s/G_i| with the three-rung observed {}; the finest rung n = {} has no finer neighbour, so no error estimate (its uncertainty is the GCI)",
        kind.slope_word(),
        ns[m - 1]
    ));
    if !plain.is_empty() {
        notes.push(format!(
            "plain differences |v_i - v_(i+1)| used at n = {} (no positive three-rung {})",
            plain.join(", "),
            kind.slope_word()
        ));
    }
    es
}

struct FloorInfo {
    start: usize,
    level: f64,
}

fn detect_floor(kind: Kind, ns: &[usize], es: &[f64], notes: &mut Vec<String>) -> Option<FloorInfo> {
    let m = es.len();
    if m == 0 {
        return None;
    }
    let slopes: Vec<Option<f64>> = (0..m)
        .map(|j| if j == 0 { None } else { local_slope(kind, ns, es, j) })
        .collect();
    let stalled = |j: usize| -> bool {
        if es[j - 1] <= TINY {
            return true;
        }
        let Some(sj) = slopes[j] else {
            return false;
        };
        if sj <= 0.0 {
            return true;
        }
        match median(slopes[1..j].iter().flatten().copied().collect()) {
            Some(trend) => sj < STALL_FRACTION * trend.max(0.0),
            None => false,
        }
    };
    // A step into an exact zero has no slope; it belongs to the floor when the step
    // before it is stalled (a zero met on a plateau is rounding luck, not convergence).
    let walk_back = |mut f: usize| {
        while f >= 1 && (stalled(f) || (es[f] <= TINY && f >= 2 && stalled(f - 1))) {
            f -= 1;
        }
        f
    };
    let k = minimum_index(es);
    let start = if es[k] <= TINY {
        Some(walk_back(k))
    } else if k + 1 < m {
        // Isolated dip: the last two steps fall normally and, across the dip,
        // the error from rung k-1 to the finest made at least a stall fraction
        // of the trend's progress (a roundoff tail that jitters down does not).
        let trend_before = if k >= 2 {
            median(slopes[1..k].iter().flatten().copied().collect())
        } else {
            None
        };
        let across =
            (k >= 1 && es[k - 1] > TINY).then(|| (es[k - 1].ln() - es[m - 1].ln()) / kind.gap(ns[k - 1], ns[m - 1]));
        let dip = k + 3 < m
            && !stalled(m - 1)
            && !stalled(m - 2)
            && matches!((trend_before, across), (Some(t), Some(a)) if t > 0.0 && a >= STALL_FRACTION * t);
        if dip {
            notes.push(format!(
                "error minimum at n = {} is an isolated dip (the error keeps falling after it): not a floor",
                ns[k]
            ));
            None
        } else {
            Some(walk_back(k))
        }
    } else if m >= 2 && stalled(m - 1) {
        Some(walk_back(m - 1))
    } else {
        None
    };
    let start = start?;
    let level = median(es[start..=k].to_vec()).unwrap_or(es[k]);
    notes.push(format!(
        "floor {level:.3e} from n = {} (error minimum {:.3e} at n = {}); rungs from n = {} on excluded from the fit",
        ns[start], es[k], ns[k], ns[start]
    ));
    Some(FloorInfo { start, level })
}

struct RangeInfo {
    a: usize,
    b: usize,
    slope: f64,
}

fn select_range(
    kind: Kind,
    ns: &[usize],
    es: &[f64],
    end: usize,
    floor: Option<&FloorInfo>,
    self_convergence: bool,
    notes: &mut Vec<String>,
) -> (Option<RangeInfo>, String) {
    let word = kind.slope_word();
    let mut tail = String::new();
    if let Some(f) = floor {
        let _ = write!(tail, "; rungs from the floor (n >= {}) excluded", ns[f.start]);
    }
    if self_convergence {
        tail.push_str("; finest rung has no self-convergence estimate");
    }
    if end < 2 {
        let need = if self_convergence {
            "self-convergence needs at least 3 pre-floor rungs (2 error estimates)"
        } else {
            "a fitted order needs at least 2 pre-floor rungs with a nonzero error"
        };
        notes.push(format!("no fit: {need}, have {end}"));
        return (None, format!("no fit: {need}{tail}"));
    }
    let passes = |a: usize, b: usize| -> Option<f64> {
        let (slope, _) = fit_decay(kind, ns, es, a..=b)?;
        if slope.is_nan() || slope <= 0.0 {
            return None;
        }
        let ok = (a + 1..=b)
            .all(|j| local_slope(kind, ns, es, j).is_some_and(|s| (s - slope).abs() <= ORDER_TOLERANCE * slope));
        ok.then_some(slope)
    };
    for b in (2..end).rev() {
        for a in 0..=b - 2 {
            if let Some(slope) = passes(a, b) {
                let mut reason = format!(
                    "local {word}s of n = {}..{} within {:.0}% of the fitted {word}",
                    ns[a],
                    ns[b],
                    100.0 * ORDER_TOLERANCE
                );
                if a > 0 {
                    let _ = write!(reason, "; {a} coarser rung(s) not yet asymptotic");
                }
                if b + 1 < end {
                    let _ = write!(reason, "; {} finer pre-floor rung(s) off the trend", end - 1 - b);
                }
                reason.push_str(&tail);
                return (Some(RangeInfo { a, b, slope }), reason);
            }
        }
    }
    let (a, b) = (end - 2, end - 1);
    match fit_decay(kind, ns, es, a..=b).filter(|(s, _)| *s > 0.0) {
        Some((slope, _)) => {
            notes.push(format!(
                "{word} from the last two pre-floor rungs only (n = {}, {}): not confirmed by a third rung",
                ns[a], ns[b]
            ));
            (
                Some(RangeInfo { a, b, slope }),
                format!(
                    "no three consecutive pre-floor rungs agree within {:.0}%; last two pre-floor rungs used{tail}",
                    100.0 * ORDER_TOLERANCE
                ),
            )
        }
        None => {
            notes.push(format!(
                "no fit: the error does not fall between the last two pre-floor rungs (n = {}, {})",
                ns[a], ns[b]
            ));
            (None, format!("no fit: no converging pre-floor rungs{tail}"))
        }
    }
}

/// The error sequence a ladder is judged by, and its kind: the distances to the
/// reference, or (self-convergence) the estimates from successive differences.
fn ladder_errors(
    ns: &[usize],
    vs: &[f64],
    reference: Option<f64>,
    kind: KindHint,
    notes: &mut Vec<String>,
) -> Result<(Kind, Vec<f64>)> {
    let m = ns.len();
    match reference {
        Some(r) => {
            let es: Vec<f64> = vs.iter().map(|v| (v - r).abs()).collect();
            if let Some(i) = es.iter().position(|e| !e.is_finite()) {
                return Err(invalid(
                    "value",
                    vs[i],
                    format!("difference to the reference {r:e} at n = {} overflows", ns[i]),
                ));
            }
            Ok((choose_kind(kind, ns, &es, "e", notes), es))
        }
        None => {
            let ds: Vec<f64> = (0..m - 1).map(|i| (vs[i + 1] - vs[i]).abs()).collect();
            if let Some(i) = ds.iter().position(|d| !d.is_finite()) {
                return Err(invalid(
                    "value",
                    vs[i + 1],
                    format!("difference of the values at n = {} and {} overflows", ns[i], ns[i + 1]),
                ));
            }
            let kind = choose_kind(kind, &ns[..m - 1], &ds, "|v_i - v_(i+1)|", notes);
            Ok((kind, self_convergence_errors(kind, ns, vs, notes)))
        }
    }
}

/// Richardson extrapolation and the GCI from the last three pre-floor values.
#[derive(Default)]
struct Extrapolation {
    richardson: Option<f64>,
    gci: Option<f64>,
    observed_order: Option<f64>,
    observed_rate: Option<f64>,
}

/// [`Extrapolation`] from the three rungs before `value_end` (the floor's start, or
/// the ladder's end), with notes where the rungs disagree with the fitted range.
fn extrapolate(
    kind: Kind,
    ns: &[usize],
    vs: &[f64],
    value_end: usize,
    range: Option<&RangeInfo>,
    notes: &mut Vec<String>,
) -> Extrapolation {
    let mut out = Extrapolation::default();
    if value_end < 3 {
        notes.push(format!("Richardson/GCI: need 3 pre-floor rungs, have {value_end}"));
        return out;
    }
    let (a, b, c) = (value_end - 3, value_end - 2, value_end - 1);
    let Some((t, s)) = three_rung(kind, [ns[a], ns[b], ns[c]], [vs[a], vs[b], vs[c]]) else {
        notes.push(format!(
            "Richardson/GCI: no positive three-rung {} from n = {}, {}, {}",
            kind.slope_word(),
            ns[a],
            ns[b],
            ns[c]
        ));
        return out;
    };
    let gain = (t * kind.gap(ns[b], ns[c])).exp();
    let ext = vs[c] + (vs[c] - vs[b]) / (s * gain - 1.0);
    let u = GCI_SAFETY_FACTOR * (vs[c] - vs[b]).abs() / (gain - 1.0);
    if !(gain > 1.0 && ext.is_finite() && u.is_finite()) {
        notes.push("Richardson/GCI: extrapolation overflows (gain too close to 1)".into());
        return out;
    }
    out.richardson = Some(ext);
    out.gci = Some(u);
    match kind {
        Kind::Algebraic => out.observed_order = Some(t),
        Kind::Geometric => out.observed_rate = Some(t.exp()).filter(|r| r.is_finite()),
    }
    if s < 0.0 {
        notes.push("oscillatory convergence over the Richardson rungs (s = -1)".into());
    }
    if let Some(r) = range {
        if (t - r.slope).abs() > ORDER_TOLERANCE * r.slope {
            notes.push(format!(
                "three-rung observed {} differs from the fitted one by more than {:.0}%: Richardson/GCI unreliable",
                kind.slope_word(),
                100.0 * ORDER_TOLERANCE
            ));
        }
        if a < r.a || c > r.b + 1 {
            notes.push(format!(
                "Richardson rungs n = {}, {}, {} lie partly outside the asymptotic range",
                ns[a], ns[b], ns[c]
            ));
        }
    }
    out
}

/// One row per rung: value, error and the local order (and rate, geometric).
fn ladder_rows(kind: Kind, ns: &[usize], vs: &[f64], errors: &[f64]) -> Vec<Row> {
    let me = errors.len();
    (0..ns.len())
        .map(|i| {
            let (order, rate) = if i >= 1 && i < me {
                let order = local_slope(Kind::Algebraic, ns, errors, i);
                let rate = match kind {
                    Kind::Geometric => local_slope(Kind::Geometric, ns, errors, i)
                        .map(f64::exp)
                        .filter(|r| r.is_finite()),
                    Kind::Algebraic => None,
                };
                (order, rate)
            } else {
                (None, None)
            };
            Row {
                n: ns[i],
                value: vs[i],
                error: errors.get(i).copied(),
                order,
                rate,
            }
        })
        .collect()
}

/// Analyses a convergence ladder; see the module documentation for the rules.
pub fn analyse(
    method: &str,
    quantity: &str,
    rungs: &[(usize, f64)],
    reference: Option<f64>,
    kind: KindHint,
) -> Result<ConvergenceStudy> {
    validate(rungs, reference)?;
    let ns: Vec<usize> = rungs.iter().map(|r| r.0).collect();
    let vs: Vec<f64> = rungs.iter().map(|r| r.1).collect();
    let mut notes = Vec::new();
    let (kind, errors) = ladder_errors(&ns, &vs, reference, kind, &mut notes)?;
    let ens = &ns[..errors.len()];
    let floor = detect_floor(kind, ens, &errors, &mut notes);
    let pre_end = floor.as_ref().map_or(errors.len(), |f| f.start);
    let (range, range_reason) = select_range(
        kind,
        ens,
        &errors,
        pre_end,
        floor.as_ref(),
        reference.is_none(),
        &mut notes,
    );
    let (fitted_order, rate) = match (&range, kind) {
        (Some(r), Kind::Algebraic) => (Some(r.slope), None),
        (Some(r), Kind::Geometric) => {
            let rho = r.slope.exp();
            if rho.is_finite() {
                (None, Some(rho))
            } else {
                notes.push(format!("fitted ln(rate) {:.3e} exceeds double range", r.slope));
                (None, None)
            }
        }
        (None, _) => (None, None),
    };
    // Without a reference and without a floor the finest value counts as pre-floor.
    let value_end = floor.as_ref().map_or(ns.len(), |f| f.start);
    let ext = extrapolate(kind, &ns, &vs, value_end, range.as_ref(), &mut notes);
    Ok(ConvergenceStudy {
        problem: crate::problem::Problem::PAPER,
        method: method.to_string(),
        quantity: quantity.to_string(),
        reference,
        rows: ladder_rows(kind, &ns, &vs, &errors),
        kind,
        fitted_order,
        rate,
        floor: floor.as_ref().map(|f| f.level),
        floor_from: floor.as_ref().map(|f| ens[f.start]),
        asymptotic_range: range.as_ref().map(|r| (ens[r.a], ens[r.b])),
        range_reason,
        richardson: ext.richardson,
        gci: ext.gci,
        observed_order: ext.observed_order,
        observed_rate: ext.observed_rate,
        notes,
    })
}

fn opt(x: Option<f64>, f: impl Fn(f64) -> String) -> String {
    x.map_or_else(|| "-".to_string(), f)
}

impl ConvergenceStudy {
    /// A table (n, value, error, order[, rate]) and a summary; deterministic.
    pub fn to_markdown(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "### {}: {}", self.method, self.quantity);
        match self.reference {
            Some(r) => {
                let _ = writeln!(out, "reference: {r:.15e}");
            }
            None => {
                let _ = writeln!(out, "reference: none (self-convergence)");
            }
        }
        out.push('\n');
        let geo = self.kind == Kind::Geometric;
        if geo {
            out.push_str("| n | value | error | order | rate |\n|---:|---:|---:|---:|---:|\n");
        } else {
            out.push_str("| n | value | error | order |\n|---:|---:|---:|---:|\n");
        }
        for r in &self.rows {
            let _ = write!(
                out,
                "| {} | {:.15e} | {} | {} |",
                r.n,
                r.value,
                opt(r.error, |e| format!("{e:.3e}")),
                opt(r.order, |p| format!("{p:.3}"))
            );
            if geo {
                let _ = write!(out, " {} |", opt(r.rate, |p| format!("{p:.4}")));
            }
            out.push('\n');
        }
        out.push('\n');
        let fit = match (self.kind, self.fitted_order, self.rate) {
            (Kind::Algebraic, Some(p), _) => format!("fitted order {p:.3}"),
            (Kind::Geometric, _, Some(rho)) => format!("fitted rate {rho:.4}"),
            _ => "no fit".to_string(),
        };
        let range = self
            .asymptotic_range
            .map_or_else(|| "no range".to_string(), |(a, b)| format!("over n = {a}..{b}"));
        let floor = match (self.floor, self.floor_from) {
            (Some(l), Some(n)) => format!("floor {l:.3e} from n = {n}"),
            _ => "no floor".to_string(),
        };
        let rich = match (self.richardson, self.gci) {
            (Some(v), Some(u)) => format!("Richardson {v:.15e}, GCI {u:.3e}"),
            _ => "no Richardson/GCI".to_string(),
        };
        let _ = writeln!(out, "**summary**: {}; {fit} {range}; {floor}; {rich}", self.kind.name());
        let _ = writeln!(out, "range: {}", self.range_reason);
        for n in &self.notes {
            let _ = writeln!(out, "- {n}");
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quickcheck::{QuickCheck, TestResult};

    /// Relative noise put on synthetic errors; far below every tolerance it implies.
    const NOISE: f64 = 1e-9;

    use crate::stats::SplitMix64 as Rng;

    /// Worst-case change of a least-squares slope when every `y_i` moves by at
    /// most `dy`: `dy * sum|x - mean| / sum (x - mean)^2`.
    fn slope_bound(xs: &[f64], dy: f64) -> f64 {
        let mx = xs.iter().sum::<f64>() / xs.len() as f64;
        let abs: f64 = xs.iter().map(|x| (x - mx).abs()).sum();
        let sq: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
        dy * abs / sq
    }

    fn qc(tests: u64) -> QuickCheck {
        QuickCheck::new().tests(tests).max_tests(10 * tests)
    }

    fn all_finite(s: &ConvergenceStudy) -> bool {
        let scalars = [
            s.fitted_order,
            s.rate,
            s.floor,
            s.richardson,
            s.gci,
            s.observed_order,
            s.observed_rate,
        ];
        scalars.iter().flatten().all(|x| x.is_finite())
            && s.rows
                .iter()
                .all(|r| r.value.is_finite() && [r.error, r.order, r.rate].iter().flatten().all(|x| x.is_finite()))
    }

    #[test]
    fn an_exact_zero_on_a_plateau_does_not_move_the_floor_to_the_zero() {
        // Geometric decay 10^-2n to a plateau of ~1e-14 from n = 8, with one rung that
        // happens to hit the reference exactly (as cheb's sigma0 does at some N): the
        // floor starts where the plateau does, at its median level, not at the zero.
        let es = [1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-14, 0.7e-14, 1.4e-14, 0.0, 1.4e-14];
        let rungs: Vec<(usize, f64)> = es.iter().enumerate().map(|(i, e)| (2 * i + 2, *e)).collect();
        let s = analyse("synthetic", "e", &rungs, Some(0.0), KindHint::Geometric).unwrap();
        assert_eq!(s.floor_from, Some(12), "{:?}", s.notes);
        // The level is the median of the errors from the floor's start to the minimum
        // (module docs): median(1e-14, 0.7e-14, 1.4e-14, 0) = 0.85e-14.
        assert!(s.floor.is_some_and(|l| (l - 0.85e-14).abs() < 1e-28), "{:?}", s.floor);
    }

    #[test]
    fn fitted_order_recovers_p_of_noisy_power_law_on_random_nonuniform_ladders() {
        fn prop(seed: u64) -> TestResult {
            let mut g = Rng::new(seed);
            let p = g.range(1.0, 6.0);
            let c = 10f64.powf(g.range(-3.0, 3.0));
            let m = g.integer(4, 10);
            let mut ns = vec![g.integer(4, 40)];
            while ns.len() < m {
                let last = *ns.last().unwrap() as f64;
                ns.push((last * g.range(1.05, 2.0)).ceil() as usize);
            }
            // reference 0: the error is the value itself, so no cancellation.
            let rungs: Vec<(usize, f64)> = ns
                .iter()
                .map(|&n| (n, c * (n as f64).powf(-p) * (1.0 + NOISE * g.range(-1.0, 1.0))))
                .collect();
            let s = analyse("synthetic", "e", &rungs, Some(0.0), KindHint::Algebraic).unwrap();
            let auto = analyse("synthetic", "e", &rungs, Some(0.0), KindHint::Auto).unwrap();
            let xs: Vec<f64> = ns.iter().map(|&n| (n as f64).ln()).collect();
            // |ln(1 + eta)| <= 1.0000001 * NOISE; 1e-12 covers the rounding of ln.
            let bound = slope_bound(&xs, 1.000_000_1 * NOISE) + 1e-12;
            let fit = s.fitted_order.unwrap();
            TestResult::from_bool(
                (fit - p).abs() <= bound.min(1e-3)
                    && s.floor.is_none()
                    && s.asymptotic_range == Some((ns[0], ns[m - 1]))
                    && auto.kind == Kind::Algebraic
                    && auto.fitted_order == s.fitted_order
                    && all_finite(&s),
            )
        }
        qc(300).quickcheck(prop as fn(u64) -> TestResult);
    }

    #[test]
    fn fitted_rate_recovers_rho_of_noisy_geometric_sequence() {
        fn prop(seed: u64) -> TestResult {
            let mut g = Rng::new(seed);
            let rho = g.range(1.2, 4.0);
            let c = 10f64.powf(g.range(-3.0, 3.0));
            let m = g.integer(4, 10);
            let mut ns = vec![g.integer(2, 20)];
            while ns.len() < m {
                let last = *ns.last().unwrap();
                ns.push(last + g.integer(1, 8));
            }
            let rungs: Vec<(usize, f64)> = ns
                .iter()
                .map(|&n| (n, c * rho.powf(-(n as f64)) * (1.0 + NOISE * g.range(-1.0, 1.0))))
                .collect();
            let s = analyse("synthetic", "e", &rungs, Some(0.0), KindHint::Geometric).unwrap();
            let auto = analyse("synthetic", "e", &rungs, Some(0.0), KindHint::Auto).unwrap();
            let xs: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
            let bound = slope_bound(&xs, 1.000_000_1 * NOISE) + 1e-12;
            let fit = s.rate.unwrap();
            // |ln rho_fit - ln rho| <= bound  =>  |rho_fit/rho - 1| <= e^bound - 1.
            TestResult::from_bool(
                (fit / rho - 1.0).abs() <= bound.exp_m1() * 1.01
                    && s.fitted_order.is_none()
                    && s.floor.is_none()
                    && s.asymptotic_range == Some((ns[0], ns[m - 1]))
                    && s.rows[1..].iter().all(|r| r.rate.is_some())
                    && auto.kind == Kind::Geometric
                    && all_finite(&s),
            )
        }
        qc(300).quickcheck(prop as fn(u64) -> TestResult);
    }

    #[test]
    fn floor_found_where_order_two_decay_turns_into_n_squared_growth() {
        // e = n^-2 up to n = 1600, then grows like n^2 (roundoff) from that level.
        let nf = 1600.0f64;
        let ns = [50usize, 100, 200, 400, 800, 1600, 3200, 6400, 12800];
        let rungs: Vec<(usize, f64)> = ns
            .iter()
            .map(|&n| {
                let x = n as f64;
                (
                    n,
                    if x <= nf {
                        x.powi(-2)
                    } else {
                        nf.powi(-2) * (x / nf).powi(2)
                    },
                )
            })
            .collect();
        let s = analyse("fd2", "eta1", &rungs, Some(0.0), KindHint::Algebraic).unwrap();
        assert_eq!(s.floor_from, Some(1600));
        assert_eq!(s.floor, Some(nf.powi(-2)));
        assert_eq!(s.asymptotic_range, Some((50, 800)));
        // Exact power law up to rounding of ln (a few ulp of ln e ~ 20).
        assert!((s.fitted_order.unwrap() - 2.0).abs() < 1e-12);
        assert!(all_finite(&s));
    }

    #[test]
    fn floor_of_truncation_plus_roundoff_bowl_excludes_the_growing_rungs() {
        // e = n^-2 + b n^2 on a non-uniform ladder, minimum near n0 = 700.
        let b = 700f64.powi(-4);
        let ns = [
            10usize, 12, 16, 20, 24, 32, 48, 64, 96, 128, 192, 256, 384, 512, 768, 1024, 1536, 2048,
        ];
        let e = |n: usize| (n as f64).powi(-2) + b * (n as f64).powi(2);
        let rungs: Vec<(usize, f64)> = ns.iter().map(|&n| (n, e(n))).collect();
        let s = analyse("fd2", "eta1", &rungs, Some(0.0), KindHint::Algebraic).unwrap();
        let argmin = ns.iter().copied().min_by(|&x, &y| e(x).total_cmp(&e(y))).unwrap();
        let from = s.floor_from.unwrap();
        assert!(from <= argmin, "floor from {from} after the minimum {argmin}");
        let (lo, hi) = s.asymptotic_range.unwrap();
        assert!(hi < from);
        // The roundoff share b n^4 of the error in the fitted rungs bounds the bias.
        let share = b * (hi as f64).powi(4);
        let xs: Vec<f64> = ns
            .iter()
            .filter(|&&n| n >= lo && n <= hi)
            .map(|&n| (n as f64).ln())
            .collect();
        let bound = slope_bound(&xs, share.ln_1p());
        assert!(
            (s.fitted_order.unwrap() - 2.0).abs() <= bound,
            "{} vs bound {bound}",
            s.fitted_order.unwrap()
        );
        assert!(s.floor.unwrap() >= e(argmin) && s.floor.unwrap() <= e(from));
    }

    #[test]
    fn pre_asymptotic_coarse_rungs_are_skipped() {
        // e = n^-2 + 100 n^-4: local order ~3 at n = 10, -> 2 from above.
        let ns = [10usize, 12, 16, 20, 24, 32, 48, 64, 96, 128, 192, 256];
        let rungs: Vec<(usize, f64)> = ns
            .iter()
            .map(|&n| (n, (n as f64).powi(-2) + 100.0 * (n as f64).powi(-4)))
            .collect();
        let s = analyse("fd2", "eta1", &rungs, Some(0.0), KindHint::Algebraic).unwrap();
        let (lo, hi) = s.asymptotic_range.unwrap();
        assert!(lo > 10 && hi == 256, "{lo}..{hi}");
        // The range rule keeps every local order within 10% of the fit, and they
        // all exceed 2, so the fit lies in [2, 2 * 1.1 ...]; the finest is closest.
        let p = s.fitted_order.unwrap();
        assert!(p > 2.0 && p < 2.0 * (1.0 + ORDER_TOLERANCE), "{p}");
        assert!(s.range_reason.contains("not yet asymptotic"));
    }

    /// v_k = v* + C n_k^-p without a reference.
    fn self_convergence_case(ns: &[usize], v_star: f64, c: f64, p: f64) {
        let rungs: Vec<(usize, f64)> = ns.iter().map(|&n| (n, v_star + c * (n as f64).powf(-p))).collect();
        let s = analyse("fd4", "eta1", &rungs, None, KindHint::Algebraic).unwrap();
        let m = ns.len();
        let finest_err = (c * (ns[m - 1] as f64).powf(-p)).abs();
        let last_d = (rungs[m - 1].1 - rungs[m - 2].1).abs();
        // Values carry rounding <= eps |v| each; differences <= 2 eps |v|.
        let delta = 2.0 * f64::EPSILON * (v_star.abs() + c.abs());
        let r = (ns[m - 1] as f64 / ns[m - 2] as f64).powf(p);
        let rich = s.richardson.unwrap();
        // |v_ext - v*| <= delta (1 + 2/(r^p - 1)) from the extrapolation formula, x4 for
        // the rounding inside it and of the observed order.
        let rich_bound = 4.0 * delta * (1.0 + 2.0 / (r - 1.0));
        assert!(
            (rich - v_star).abs() <= rich_bound,
            "{} > {rich_bound}",
            (rich - v_star).abs()
        );
        assert!((rich - v_star).abs() < 1e-6 * finest_err);
        // Observed order: relative error of the difference ratio ~ 2 delta / last_d,
        // divided by ln of the smallest step ratio; x10 margin.
        let min_ln = ns
            .windows(2)
            .map(|w| (w[1] as f64 / w[0] as f64).ln())
            .fold(f64::INFINITY, f64::min);
        let p_bound = 10.0 * 2.0 * delta / last_d / min_ln;
        assert!((s.observed_order.unwrap() - p).abs() <= p_bound);
        assert!((s.fitted_order.unwrap() - p).abs() <= p_bound);
        assert!(
            s.gci.unwrap() >= finest_err,
            "GCI {} < true error {finest_err}",
            s.gci.unwrap()
        );
        assert!(s.rows[m - 1].error.is_none());
        assert!(s.floor.is_none());
        assert!(all_finite(&s));
    }

    #[test]
    fn self_convergence_richardson_recovers_limit_order_and_gci_covers_finest_error() {
        self_convergence_case(&[10, 14, 20, 28, 40], 1.234_567, 0.5, 2.0);
        self_convergence_case(&[16, 20, 24, 32, 48, 64], -37.7, 3.0, 4.0);
        self_convergence_case(&[50, 100, 200, 400, 800], 12.0, -2.0, 1.5);
    }

    #[test]
    fn self_convergence_geometric_recovers_rate_and_limit() {
        let (v_star, c, rho) = (5.0, 1.0, 1.5f64);
        let ns = [4usize, 6, 9, 12, 16, 20];
        let rungs: Vec<(usize, f64)> = ns.iter().map(|&n| (n, v_star + c * rho.powf(-(n as f64)))).collect();
        let s = analyse("cheb", "eta1", &rungs, None, KindHint::Auto).unwrap();
        assert_eq!(s.kind, Kind::Geometric);
        let delta = 2.0 * f64::EPSILON * (v_star + c);
        let finest = c * rho.powf(-20.0);
        assert!((s.richardson.unwrap() - v_star).abs() <= 8.0 * delta);
        assert!(s.gci.unwrap() >= finest);
        // The estimates are exact up to rounding of the values (relative delta/e).
        let worst = delta / (c * rho.powf(-16.0));
        assert!(
            (s.rate.unwrap() / rho - 1.0).abs() <= 10.0 * worst,
            "{}",
            s.rate.unwrap()
        );
    }

    #[test]
    fn exact_zero_error_gives_no_nan_and_counts_as_floor() {
        let rungs = [
            (8usize, 1.0 + 1e-2),
            (10, 1.0 + 1e-4),
            (12, 1.0 + 1e-6),
            (14, 1.0),
            (16, 1.0),
        ];
        let s = analyse("cheb", "eta1", &rungs, Some(1.0), KindHint::Geometric).unwrap();
        assert!(all_finite(&s));
        assert_eq!(s.floor_from, Some(14));
        assert_eq!(s.floor, Some(0.0));
        assert_eq!(s.asymptotic_range, Some((8, 12)));
        assert!(s.rows[3].order.is_none() && s.rows[4].order.is_none());
        let json = serde_json::to_string(&s).unwrap();
        assert!(json.contains("\"kind\":\"geometric\""));
        // Every error zero: no fit, no NaN.
        let flat = [(10usize, 2.0), (20, 2.0), (40, 2.0)];
        for r in [Some(2.0), None] {
            let s = analyse("fd2", "eta1", &flat, r, KindHint::Auto).unwrap();
            assert!(all_finite(&s));
            assert!(s.fitted_order.is_none() && s.rate.is_none() && s.richardson.is_none());
            assert_eq!(s.floor_from, Some(10));
            assert!(s.notes.iter().any(|n| n.starts_with("no fit")));
        }
    }

    #[test]
    fn too_few_rungs_give_no_fit_with_a_note_not_a_number() {
        // Two rungs with a reference: the order of the two, flagged.
        let two = [(10usize, 1.01), (20, 1.0025)];
        let s = analyse("fd2", "eta1", &two, Some(1.0), KindHint::Algebraic).unwrap();
        assert!((s.fitted_order.unwrap() - 2.0).abs() < 1e-9);
        assert!(s.notes.iter().any(|n| n.contains("last two pre-floor rungs only")));
        assert!(s.richardson.is_none());
        // Two rungs without a reference: one estimate, no fit.
        let s = analyse("fd2", "eta1", &two, None, KindHint::Algebraic).unwrap();
        assert!(s.fitted_order.is_none());
        assert!(s.notes.iter().any(|n| n.contains("self-convergence needs at least 3")));
        assert!(all_finite(&s));
    }

    #[test]
    fn bad_inputs_are_invalid_parameter_errors() {
        let is_invalid = |r: Result<ConvergenceStudy>| {
            matches!(
                r,
                Err(Error::InvalidParameter { .. } | Error::InvalidText { name: "ladder", .. })
            )
        };
        let ok = [(10usize, 1.0), (20, 0.5)];
        assert!(is_invalid(analyse("m", "q", &[], None, KindHint::Auto)));
        assert!(is_invalid(analyse("m", "q", &[(10, 1.0)], Some(1.0), KindHint::Auto)));
        assert!(is_invalid(analyse(
            "m",
            "q",
            &[(10, 1.0), (10, 0.5)],
            None,
            KindHint::Auto
        )));
        assert!(is_invalid(analyse(
            "m",
            "q",
            &[(20, 1.0), (10, 0.5)],
            None,
            KindHint::Auto
        )));
        assert!(is_invalid(analyse(
            "m",
            "q",
            &[(0, 1.0), (10, 0.5)],
            None,
            KindHint::Auto
        )));
        assert!(is_invalid(analyse(
            "m",
            "q",
            &[(10, f64::NAN), (20, 0.5)],
            None,
            KindHint::Auto
        )));
        assert!(is_invalid(analyse(
            "m",
            "q",
            &[(10, 1.0), (20, f64::INFINITY)],
            None,
            KindHint::Auto
        )));
        assert!(is_invalid(analyse("m", "q", &ok, Some(f64::NAN), KindHint::Auto)));
        assert!(is_invalid(analyse(
            "m",
            "q",
            &ok,
            Some(f64::NEG_INFINITY),
            KindHint::Auto
        )));
        assert!(is_invalid(analyse(
            "m",
            "q",
            &[(10, f64::MAX), (20, -f64::MAX)],
            None,
            KindHint::Auto
        )));
        assert!(is_invalid(analyse(
            "m",
            "q",
            &[(10, f64::MAX), (20, 1.0)],
            Some(-f64::MAX),
            KindHint::Auto
        )));
        let big = 1usize << 60;
        assert!(is_invalid(analyse(
            "m",
            "q",
            &[(big, 1.0), (big + 1, 0.5)],
            None,
            KindHint::Auto
        )));
    }

    #[test]
    fn arbitrary_finite_ladders_never_panic_and_never_produce_nan() {
        fn prop(raw: Vec<(u16, i32)>, with_ref: bool, hint: u8) -> TestResult {
            let mut n = 0usize;
            let rungs: Vec<(usize, f64)> = raw
                .iter()
                .map(|&(dn, v)| {
                    n += 1 + dn as usize % 50;
                    (n, v as f64 * 1e-3)
                })
                .collect();
            let hint = [KindHint::Algebraic, KindHint::Geometric, KindHint::Auto][hint as usize % 3];
            match analyse("m", "q", &rungs, with_ref.then_some(0.5), hint) {
                Ok(s) => TestResult::from_bool(all_finite(&s) && s.rows.len() == rungs.len()),
                Err(Error::InvalidText { name: "ladder", .. }) => TestResult::from_bool(rungs.len() < 2),
                Err(_) => TestResult::failed(),
            }
        }
        qc(500).quickcheck(prop as fn(Vec<(u16, i32)>, bool, u8) -> TestResult);
    }

    #[test]
    fn markdown_is_deterministic_and_has_table_and_summary() {
        let rungs: Vec<(usize, f64)> = [10usize, 12, 16, 20, 24, 32, 48]
            .iter()
            .map(|&n| (n, 2.0 + (n as f64).powi(-4)))
            .collect();
        let a = analyse("fd4", "eta1", &rungs, None, KindHint::Auto).unwrap();
        let b = analyse("fd4", "eta1", &rungs, None, KindHint::Auto).unwrap();
        let (ma, mb) = (a.to_markdown(), b.to_markdown());
        assert_eq!(ma, mb);
        assert!(ma.contains("| n | value | error | order |"));
        assert!(ma.contains("| 48 | 2.000000188380112e0 | - | - |"), "{ma}");
        assert!(
            ma.contains("**summary**: algebraic; fitted order 4.000 over n = 10..32; no floor;"),
            "{ma}"
        );
        assert!(!ma.contains("NaN") && !ma.contains("inf"));
        let back: ConvergenceStudy = serde_json::from_str(&serde_json::to_string(&a).unwrap()).unwrap();
        // serde_json's default float parser may be off by one ulp: compare structure.
        assert_eq!(
            (back.kind, back.rows.len(), back.asymptotic_range),
            (a.kind, a.rows.len(), a.asymptotic_range)
        );
        assert!((back.fitted_order.unwrap() / a.fitted_order.unwrap() - 1.0).abs() <= 2.0 * f64::EPSILON);
    }

    #[test]
    fn jittering_plateau_starts_the_floor_where_the_geometric_fall_stalls() {
        let es = [
            1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-14, 3e-15, 8e-16, 2e-15, 1.1e-15,
        ];
        let rungs: Vec<(usize, f64)> = es.iter().enumerate().map(|(i, &e)| (4 + 2 * i, e)).collect();
        let s = analyse("cheb", "eta1", &rungs, Some(0.0), KindHint::Auto).unwrap();
        assert_eq!(s.kind, Kind::Geometric);
        // 1e-14 -> 3e-15 falls by ln(3.3)/2 = 0.6 per unit n, under a third of
        // the trend ln(100)/2 = 2.3: the floor starts at the 1e-14 rung (n = 16).
        assert_eq!(s.floor_from, Some(16));
        assert_eq!(s.floor, Some(3e-15));
        assert_eq!(s.asymptotic_range, Some((4, 14)));
        assert!((s.rate.unwrap() - 10.0).abs() < 1e-12);
    }

    #[test]
    fn isolated_dip_from_a_sign_change_is_not_a_floor() {
        // e = |n^-2 - 50 n^-3| changes sign at n = 50; the rung n = 49 dips.
        let ns = [10usize, 20, 30, 40, 49, 60, 80, 120, 160, 240];
        let rungs: Vec<(usize, f64)> = ns
            .iter()
            .map(|&n| (n, 1.0 + (n as f64).powi(-2) - 50.0 * (n as f64).powi(-3)))
            .collect();
        let s = analyse("fd2", "eta1", &rungs, Some(1.0), KindHint::Algebraic).unwrap();
        assert!(s.floor.is_none(), "{:?}", s.notes);
        assert!(s.notes.iter().any(|n| n.contains("isolated dip")));
        // And a roundoff tail that jitters down after the minimum stays a floor.
        let es = [1e-6, 2.5e-7, 6.25e-8, 1.6e-8, 4e-9, 1e-9, 8e-9, 3e-9, 1.5e-9];
        let rungs: Vec<(usize, f64)> = es.iter().enumerate().map(|(i, &e)| (50usize << i, e)).collect();
        let s = analyse("fd2", "eta1", &rungs, Some(0.0), KindHint::Algebraic).unwrap();
        assert_eq!(s.floor_from, Some(1600));
    }
}
