//! Axis ranges and ticks, in plot coordinates (log10 of the data on a log axis).
//!
//! - **Log axes** show whole decades as major ticks labelled `1e-12` style (plain
//!   `0.01`, `0.1`, `1`, .., `1000` when every label of the axis is one of those; at
//!   most about nine labels, thinned to every 2nd/3rd.. decade beyond), with light
//!   minor grid lines at 2..9 times each decade. The range is padded a little around
//!   the data; when the data spans less than about one decade it is widened to whole
//!   decades, so a single point or all-equal values still give a readable axis.
//! - **Linear axes** get 1-2-5 steps with 5 to 8 labelled ticks where such a step
//!   exists (else the count nearest that), labels with a fixed number of decimals
//!   (`0.0`, `0.5`, `1.0`), or `2.5e-6` style when all ticks are below 1e-3 or
//!   reach 1e6; minor grid lines halfway between.
//!
//! Tick values are built as `n * 10^e` in integers first, so they print without
//! float noise.

/// An axis in plot coordinates: range, labelled ticks, minor grid lines.
pub(super) struct AxisSpec {
    pub lo: f64,
    pub hi: f64,
    pub major: Vec<f64>,
    pub minor: Vec<f64>,
    log: bool,
    /// Decimals of linear tick labels.
    decimals: usize,
    /// Linear tick labels as `2.5e-6` (all ticks tiny or huge).
    scientific: bool,
    /// Category names (a categorical axis: `categories[i]` labels `[i, i + 1]`).
    categories: Vec<String>,
}

pub(super) fn log_axis(values: impl Iterator<Item = f64>, default: (f64, f64)) -> AxisSpec {
    let (min, max) = min_max(values).unwrap_or(default);
    let span = max - min;
    let pad = (0.04 * span).max(0.08);
    let (mut lo, mut hi) = (min - pad, max + pad);
    if hi.floor() - lo.ceil() < 1.0 {
        // Fewer than two labelled decades: widen to whole decades.
        lo = (min - 0.05).floor();
        hi = (max + 0.05).ceil();
        if hi - lo < 1.0 {
            hi = lo + 1.0;
        }
    }
    log_ticks(lo, hi)
}

/// Decade ticks of a log axis spanning `[lo, hi]` (log10 units).
fn log_ticks(lo: f64, hi: f64) -> AxisSpec {
    let (first, last) = (lo.ceil() as i64, hi.floor() as i64);
    let decades = (last - first + 1).max(1);
    let step = (decades + 8) / 9; // at most ~9 labels
    let major: Vec<f64> = (first..=last)
        .filter(|e| e.rem_euclid(step) == 0)
        .map(|e| e as f64)
        .collect();
    let mut minor = Vec::new();
    for e in (lo.floor() as i64)..=(hi.ceil() as i64) {
        if step == 1 {
            if hi - lo <= 12.0 {
                minor.extend((2..10).map(|k| e as f64 + (k as f64).log10()));
            }
        } else if e.rem_euclid(step) != 0 {
            minor.push(e as f64);
        }
    }
    minor.retain(|&v| v >= lo && v <= hi);
    AxisSpec {
        lo,
        hi,
        major,
        minor,
        log: true,
        decimals: 0,
        scientific: false,
        categories: Vec::new(),
    }
}

/// A categorical axis over `[0, labels.len()]`: one labelled tick at the middle of
/// each unit cell, no minor grid.
pub(super) fn categorical_axis(labels: &[String]) -> AxisSpec {
    AxisSpec {
        lo: 0.0,
        hi: labels.len() as f64,
        major: (0..labels.len()).map(|i| i as f64 + 0.5).collect(),
        minor: Vec::new(),
        log: false,
        decimals: 0,
        scientific: false,
        categories: labels.to_vec(),
    }
}

/// Ticks of an axis spanning exactly `[lo, hi]` (plot coordinates); an end within
/// roundoff of a tick still gets it (`0.6 / 0.2` is `2.9999999999999996`).
pub(super) fn fixed_axis(lo: f64, hi: f64, log: bool) -> AxisSpec {
    let eps = 1e-9 * (hi - lo);
    let (a, b) = (lo - eps, hi + eps);
    let mut spec = if log { log_ticks(a, b) } else { linear_ticks(a, b) };
    (spec.lo, spec.hi) = (lo, hi);
    spec
}

/// `n * 10^e` as the f64 nearest to that decimal (both operands exact for the
/// magnitudes that occur, and IEEE division/multiplication round correctly), so
/// tick values print without float noise.
fn decimal(n: i64, e: i32) -> f64 {
    if e >= 0 {
        n as f64 * 10f64.powi(e)
    } else {
        n as f64 / 10f64.powi(-e)
    }
}

/// Linear axis: a little padding around the data, then a 1-2-5 step giving 5 to 8
/// labelled ticks where possible (else the count closest to that), minor grid
/// lines halfway between.
pub(super) fn linear_axis(values: impl Iterator<Item = f64>, default: (f64, f64)) -> AxisSpec {
    let (min, max) = min_max(values).unwrap_or(default);
    let span = max - min;
    let pad = if span > 0.0 {
        0.05 * span
    } else if min == 0.0 {
        1.0
    } else if min.abs() < 1.0 {
        0.1 * min.abs()
    } else {
        (0.1 * min.abs()).max(1.0)
    };
    linear_ticks(min - pad, max + pad)
}

/// 1-2-5 ticks of a linear axis spanning exactly `[lo, hi]`.
fn linear_ticks(lo: f64, hi: f64) -> AxisSpec {
    let mut spec = AxisSpec {
        lo,
        hi,
        major: Vec::new(),
        minor: Vec::new(),
        log: false,
        decimals: 0,
        scientific: false,
        categories: Vec::new(),
    };
    if !(hi - lo).is_finite() || hi <= lo {
        return spec;
    }
    // Candidate steps m * 10^e around (hi - lo) / 6, smallest first.
    let e0 = ((hi - lo) / 6.0).log10().floor() as i32;
    let ticks = |m: i64, e: i32| -> (i64, i64) {
        let step = decimal(m, e);
        ((lo / step).ceil() as i64, (hi / step).floor() as i64)
    };
    // Prefer 5..=8 ticks, then a count close to 6.5; ties go to the larger step
    // (fewer, less crowded labels).
    let mut best: Option<(i64, i32, (bool, f64))> = None;
    for e in e0 - 1..=e0 + 2 {
        for m in [1, 2, 5] {
            let (first, last) = ticks(m, e);
            let count = (last - first + 1) as f64;
            let key = (!(5.0..=8.0).contains(&count), (count - 6.5).abs());
            if best.is_none_or(|(_, _, b)| key <= b) {
                best = Some((m, e, key));
            }
        }
    }
    let Some((m, e, _)) = best else { return spec };
    let (first, last) = ticks(m, e);
    spec.major = (first..=last).map(|k| decimal(k * m, e)).collect();
    // Halfway points: (2k + 1) m / 2 * 10^e = (2k + 1) * 5m * 10^(e - 1).
    spec.minor = (first - 1..=last)
        .map(|k| decimal((2 * k + 1) * 5 * m, e - 1))
        .filter(|&v| v >= lo && v <= hi)
        .collect();
    spec.decimals = (-e).max(0) as usize;
    let biggest = spec.major.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    spec.scientific = biggest >= 1e6 || (biggest > 0.0 && biggest < 1e-3);
    spec
}

pub(super) fn min_max(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((a, b)) => Some((a.min(v), b.max(v))),
    })
}

impl AxisSpec {
    /// Pixel of plot coordinate `v` on a span from pixel `a` (at `lo`) to `b` (at `hi`),
    /// either way round; far outside values are held within a span of either end.
    pub fn pixel(&self, v: f64, (a, b): (i32, i32)) -> i32 {
        let t = if self.hi > self.lo {
            (v - self.lo) / (self.hi - self.lo)
        } else {
            0.5
        };
        a + ((b - a) as f64 * t.clamp(-1.0, 2.0)).round() as i32
    }

    /// The tick label of `v`.
    pub fn label(&self, v: f64) -> String {
        if !self.categories.is_empty() {
            let i = (v.floor().max(0.0) as usize).min(self.categories.len() - 1);
            self.categories[i].clone()
        } else if self.log {
            let e = v.round() as i64;
            let plain = self.major.iter().all(|&m| (-2.0..=3.0).contains(&m));
            if plain {
                format!("{}", decimal(1, e.clamp(-2, 3) as i32))
            } else {
                format!("1e{e}")
            }
        } else if self.scientific {
            if v == 0.0 {
                "0".into()
            } else {
                format!("{v:e}")
            }
        } else {
            let s = format!("{:.*}", self.decimals, v);
            if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
                format!("{:.*}", self.decimals, 0.0)
            } else {
                s
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_ticks_are_clean_decimals() {
        let ranges = [
            (0.0, 1.0),
            (0.1, 0.7),
            (-0.3, 0.3),
            (0.0, 0.33),
            (1.0, 48.0),
            (-7.3, 12.9),
            (1e-9, 7e-9),
            (2.5e6, 9.1e6),
            (100.0, 100.2),
            (0.987, 1.013),
            (5.0, 5.0),
            (0.0, 0.0),
            (-1e-4, 3e-4),
        ];
        for (a, b) in ranges {
            let ax = linear_axis([a, b].into_iter(), (0.0, 1.0));
            let n = ax.major.len();
            assert!((4..=9).contains(&n), "{a}..{b}: {n} ticks {:?}", ax.major);
            for &v in &ax.major {
                assert!(v >= ax.lo && v <= ax.hi);
                let l = ax.label(v);
                assert!(l.len() <= 8, "{a}..{b}: label {l:?}");
                assert!(!l.contains("0000") && !l.contains("9999"), "{a}..{b}: label {l:?}");
                let parsed: f64 = l.parse().unwrap();
                assert!((parsed - v).abs() <= 1e-9 * v.abs().max(1e-300), "{l} vs {v}");
            }
            let labels: Vec<String> = ax.major.iter().map(|&v| ax.label(v)).collect();
            let mut dedup = labels.clone();
            dedup.dedup();
            assert_eq!(dedup, labels, "{a}..{b}: repeated labels");
        }
        let ax = linear_axis([0.0, 0.7].into_iter(), (0.0, 1.0));
        let labels: Vec<String> = ax.major.iter().map(|&v| ax.label(v)).collect();
        assert_eq!(labels, ["0.0", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7"]);
    }

    #[test]
    fn log_axes_label_decades_plainly_within_0_01_to_1000() {
        let log = log_axis([-2.0, 2.0].into_iter(), (0.0, 1.0));
        let labels: Vec<String> = log.major.iter().map(|&v| log.label(v)).collect();
        assert_eq!(labels, ["0.01", "0.1", "1", "10", "100"]);
        let wide = log_axis([-14.0, 0.0].into_iter(), (0.0, 1.0));
        let labels: Vec<String> = wide.major.iter().map(|&v| wide.label(v)).collect();
        assert_eq!(
            labels,
            ["1e-14", "1e-12", "1e-10", "1e-8", "1e-6", "1e-4", "1e-2", "1e0"]
        );
        // Less than a decade of data is widened to whole decades.
        let narrow = log_axis([0.2, 0.3].into_iter(), (0.0, 1.0));
        assert_eq!((narrow.lo, narrow.hi), (0.0, 1.0));
    }

    #[test]
    fn fixed_range_keeps_ends_within_roundoff_of_a_tick() {
        let ax = fixed_axis(0.0, 0.6 / 0.2, false);
        assert_eq!(ax.major.last(), Some(&3.0));
        assert_eq!((ax.lo, ax.hi), (0.0, 0.6 / 0.2));
        assert_eq!(ax.pixel(ax.lo, (10, 110)), 10);
        assert_eq!(ax.pixel(ax.hi, (110, 10)), 10);
    }
}
