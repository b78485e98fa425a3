//! SVG charts: convergence studies and work-precision diagrams.
//!
//! A [`Chart`] renders to a self-contained SVG string ([`Chart::to_svg`]) with
//! plotters' SVG backend; text is emitted as `<text>` elements, so no system font
//! library is needed and the output is byte-identical for identical input (no
//! timestamps, no randomness, no hash-map iteration order).
//!
//! Conventions:
//! - **Axes** ([`Axes`]): log-log, semi-log in y or in x, or linear.
//! - **Log axes** show whole decades as major ticks labelled `1e-12` style (plain
//!   `0.01`, `0.1`, `1`, .., `1000` when every label of the axis is one of those; at most
//!   about nine labels, thinned to every 2nd/3rd.. decade beyond), with light minor grid lines at 2..9 times each decade. The range
//!   is padded a little around the data; when the data spans less than about one
//!   decade it is widened to whole decades, so a single point or all-equal values
//!   still give a readable axis.
//! - **Linear axes** get 1-2-5 steps with 5 to 8 labelled ticks where such a step
//!   exists (else the count nearest that), labels with a fixed number of decimals
//!   (`0.0`, `0.5`, `1.0`), or `2.5e-6` style when all ticks are below 1e-3 or
//!   reach 1e6; minor grid lines halfway between.
//! - **Zeros and bad values.** On a log y axis an error of exactly `0` (the roundoff
//!   floor) is *clamped* to [`ZERO_FLOOR`] = 1e-17 and drawn with a hollow marker;
//!   a legend note says so. Negative or non-finite values (and, on a log x axis,
//!   non-positive x) are *dropped*; the legend notes how many. On a linear axis
//!   every finite value is kept.
//! - **Colours** come from a fixed palette (Tableau 10, as in matplotlib) by series
//!   index, cycling after ten; marker shapes cycle too, so lines stay distinguishable
//!   in grey scale.
//! - **Reference slopes** ([`ReferenceSlope`]) are dashed dark-grey lines. On
//!   [`Axes::LogLog`] a slope of `order` p is `e ∝ x^-p`; on [`Axes::SemiLogY`]
//!   `order` is the base `rho` of `e ∝ rho^-x`. Each guide is anchored on the series
//!   whose observed rate (least-squares fit of its unclamped points) is closest to
//!   it: it passes a factor [`SLOPE_OFFSET`] = 2 above that series' first point (the
//!   one of smallest x) and runs to the series' last x, clipped to the plot.
//!   They need a log y axis: on [`Axes::SemiLogX`] / [`Axes::Linear`] they are an
//!   error.
//! - **Series styles** ([`SeriesStyle`]): line with markers (default), line only,
//!   or markers only (highlighted points, drawn a little larger, on top of every
//!   line). [`Series::with_color`] overrides the palette colour.
//! - **Vertical lines** ([`Chart::vlines`]) are light-grey dashes across the plot,
//!   under the data, each labelled above the plot frame (in up to three rows when
//!   labels would overlap).
//! - Points of a series are connected in the order given (for a work-precision
//!   diagram: the order of the resolutions, not sorted by time).
//! - The legend sits in its own column right of the plot, so it never hides data.

use std::path::Path;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::prelude::*;

use crate::problem::{Error, Result};

/// Where an error of exactly zero is drawn on a log axis.
pub const ZERO_FLOOR: f64 = 1e-17;

/// Factor by which a reference slope passes above its anchor point.
pub const SLOPE_OFFSET: f64 = 2.0;

/// Tableau 10 (matplotlib's default cycle), indexed by series.
const PALETTE: [(u8, u8, u8); 10] = [
    (0x1f, 0x77, 0xb4),
    (0xff, 0x7f, 0x0e),
    (0x2c, 0xa0, 0x2c),
    (0xd6, 0x27, 0x28),
    (0x94, 0x67, 0xbd),
    (0x8c, 0x56, 0x4b),
    (0xe3, 0x77, 0xc2),
    (0x7f, 0x7f, 0x7f),
    (0xbc, 0xbd, 0x22),
    (0x17, 0xbe, 0xcf),
];

/// Marker radius in pixels (marker-only series: one more).
const MARKER_R: i32 = 4;
const FONT: &str = "sans-serif";
const TITLE_SIZE: u32 = 22;
const AXIS_DESC_SIZE: u32 = 17;
const TICK_SIZE: u32 = 14;
const LEGEND_SIZE: u32 = 15;
const SLOPE_COLOR: RGBColor = RGBColor(0x44, 0x44, 0x44);
/// Drawn colour of dashed lines: plotters' SVG backend has no dash support, so they
/// are drawn solid in this (otherwise unused) colour and rewritten afterwards to
/// `stroke="#444444" stroke-dasharray="9 6"`, giving real, smooth SVG dashes.
const DASH_TAG: RGBColor = RGBColor(0x44, 0x44, 0x45);
const DASH_TAG_ATTR: &str = "stroke=\"#444445\"";
const DASH_ATTR: &str = "stroke=\"#444444\" stroke-dasharray=\"9 6\"";
/// Vertical guide lines: drawn in this tag colour, rewritten to a lighter grey dash.
const VLINE_TAG: RGBColor = RGBColor(0x99, 0x99, 0x9a);
const VLINE_TAG_ATTR: &str = "stroke=\"#99999A\"";
const VLINE_ATTR: &str = "stroke=\"#999999\" stroke-dasharray=\"6 4\"";
const VLINE_TEXT: RGBColor = RGBColor(0x55, 0x55, 0x55);
/// Height of one row of vertical-line labels above the plot.
const VLINE_ROW_H: u32 = TICK_SIZE + 4;
/// At most this many rows of vertical-line labels (later ones overlap the last row).
const VLINE_MAX_ROWS: usize = 3;
const GRID_MAJOR: RGBColor = RGBColor(0xd8, 0xd8, 0xd8);
const GRID_MINOR: RGBColor = RGBColor(0xf0, 0xf0, 0xf0);

/// Colour of series `index` (deterministic, cycling through the palette).
pub fn series_color(index: usize) -> RGBColor {
    let (r, g, b) = PALETTE[index % PALETTE.len()];
    RGBColor(r, g, b)
}

/// How a [`Series`] is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeriesStyle {
    /// Points connected by a line, no markers (a single point still gets its marker).
    Line,
    /// Markers only, no connecting line: highlighted points on top of curves.
    Markers,
    /// A line with a marker at every point.
    #[default]
    LineAndMarkers,
}

/// One method (or curve, or set of highlighted points).
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: SeriesStyle,
    /// Overrides the palette colour of the series' index (e.g. red highlight dots).
    pub color: Option<RGBColor>,
}

impl Series {
    /// A line with markers, coloured by its index in the chart.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: label.into(),
            points,
            style: SeriesStyle::LineAndMarkers,
            color: None,
        }
    }

    pub fn with_style(mut self, style: SeriesStyle) -> Self {
        self.style = style;
        self
    }

    pub fn with_color(mut self, color: RGBColor) -> Self {
        self.color = Some(color);
        self
    }
}

/// A dashed guide line: `e ∝ x^-order` on [`Axes::LogLog`], `e ∝ order^-x`
/// (`order` = rho) on [`Axes::SemiLogY`]. Anchoring: see the module docs.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceSlope {
    pub order: f64,
    pub label: String,
}

impl ReferenceSlope {
    pub fn new(order: f64, label: impl Into<String>) -> Self {
        ReferenceSlope {
            order,
            label: label.into(),
        }
    }

    /// Algebraic guide `N^-order`, labelled e.g. `N^-4`.
    pub fn algebraic(order: f64) -> Self {
        ReferenceSlope::new(order, format!("N^-{}", fmt_num(order)))
    }

    /// Geometric guide `rho^-N` (for [`Axes::SemiLogY`]).
    pub fn geometric(rho: f64) -> Self {
        ReferenceSlope::new(rho, format!("rho^-N, rho = {}", fmt_num(rho)))
    }
}

/// Axis scales.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Axes {
    /// log x, log y: algebraic convergence, work-precision.
    #[default]
    LogLog,
    /// linear x, log y: geometric convergence.
    SemiLogY,
    /// log x, linear y: e.g. a quantity against a parameter spanning decades.
    SemiLogX,
    /// linear x, linear y.
    Linear,
}

impl Axes {
    /// Whether the x axis is logarithmic.
    pub fn log_x(self) -> bool {
        matches!(self, Axes::LogLog | Axes::SemiLogX)
    }

    /// Whether the y axis is logarithmic.
    pub fn log_y(self) -> bool {
        matches!(self, Axes::LogLog | Axes::SemiLogY)
    }
}

/// A chart, rendered by [`Chart::to_svg`].
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub axes: Axes,
    pub series: Vec<Series>,
    pub slopes: Vec<ReferenceSlope>,
    /// Width and height in pixels (at least 320 x 240 is used).
    pub size: (u32, u32),
    /// Highlight the Pareto front of all points (see [`pareto_front`]) as a wide
    /// translucent band under the series.
    pub mark_pareto: bool,
    /// Vertical guide lines `(x, label)`, dashed grey across the plot, each labelled
    /// above the plot frame (e.g. fold locations). They widen the x range to
    /// include them; on a log x axis those at `x <= 0` (and any non-finite) are
    /// omitted with a legend note.
    pub vlines: Vec<(f64, String)>,
}

impl Default for Chart {
    fn default() -> Self {
        Chart {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            axes: Axes::LogLog,
            series: Vec::new(),
            slopes: Vec::new(),
            size: (900, 600),
            mark_pareto: false,
            vlines: Vec::new(),
        }
    }
}

/// Error against resolution `N`: [`Axes::LogLog`] for algebraic methods (slopes
/// like [`ReferenceSlope::algebraic`]`(2.0)`), [`Axes::SemiLogY`] for geometric ones
/// (optional [`ReferenceSlope::geometric`]).
pub fn convergence_chart(
    title: impl Into<String>,
    axes: Axes,
    series: Vec<Series>,
    slopes: Vec<ReferenceSlope>,
) -> Chart {
    Chart {
        title: title.into(),
        x_label: "N (resolution)".into(),
        y_label: "error".into(),
        axes,
        series,
        slopes,
        ..Chart::default()
    }
}

/// Error against median wall time, log-log, one line per method (points are
/// `(time in s, error)`), optionally with the Pareto front of all points marked.
pub fn work_precision_chart(title: impl Into<String>, series: Vec<Series>, mark_pareto: bool) -> Chart {
    Chart {
        title: title.into(),
        x_label: "median wall time (s)".into(),
        y_label: "error".into(),
        axes: Axes::LogLog,
        series,
        slopes: Vec::new(),
        mark_pareto,
        ..Chart::default()
    }
}

/// A general chart of curves: `series` on `axes` (no reference slopes, no Pareto
/// front; set [`Chart::vlines`] and friends on the result as needed).
pub fn line_chart(
    title: impl Into<String>,
    x_label: impl Into<String>,
    y_label: impl Into<String>,
    axes: Axes,
    series: Vec<Series>,
) -> Chart {
    Chart {
        title: title.into(),
        x_label: x_label.into(),
        y_label: y_label.into(),
        axes,
        series,
        ..Chart::default()
    }
}

/// Indices of the points no other point beats in both coordinates (both
/// minimised: time and error): `i` is on the front unless some `j` has
/// `x_j <= x_i`, `y_j <= y_i` and is strictly better in one. Duplicated front points
/// are all kept; non-finite points are ignored. Sorted by increasing `x`
/// (hence decreasing `y`), ties by index.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..points.len())
        .filter(|&i| points[i].0.is_finite() && points[i].1.is_finite())
        .collect();
    idx.sort_by(|&a, &b| {
        let (pa, pb) = (points[a], points[b]);
        pa.0.total_cmp(&pb.0).then(pa.1.total_cmp(&pb.1)).then(a.cmp(&b))
    });
    let mut front = Vec::new();
    let mut last: Option<(f64, f64)> = None;
    for i in idx {
        let p = points[i];
        match last {
            Some(l) if p.1 > l.1 || (p.1 == l.1 && p.0 != l.0) => {}
            _ => {
                front.push(i);
                last = Some(p);
            }
        }
    }
    front
}

/// A point in plot coordinates (log10 where the axis is logarithmic).
#[derive(Debug, Clone, Copy)]
struct PlotPoint {
    x: f64,
    y: f64,
    /// An exact zero clamped to [`ZERO_FLOOR`].
    clamped: bool,
}

struct Prepared {
    series: Vec<Vec<PlotPoint>>,
    clamped: usize,
    dropped: usize,
}

fn prepare(chart: &Chart) -> Prepared {
    let (log_x, log_y) = (chart.axes.log_x(), chart.axes.log_y());
    let mut clamped = 0;
    let mut dropped = 0;
    let series = chart
        .series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .filter_map(|&(x, y)| {
                    let px = if log_x {
                        (x.is_finite() && x > 0.0).then(|| x.log10())
                    } else {
                        x.is_finite().then_some(x)
                    };
                    let py = if !log_y {
                        y.is_finite().then_some((y, false))
                    } else if y == 0.0 {
                        Some((ZERO_FLOOR.log10(), true))
                    } else {
                        (y.is_finite() && y > 0.0).then(|| (y.log10(), false))
                    };
                    match (px, py) {
                        (Some(x), Some((y, c))) => {
                            clamped += usize::from(c);
                            Some(PlotPoint { x, y, clamped: c })
                        }
                        _ => {
                            dropped += 1;
                            None
                        }
                    }
                })
                .collect()
        })
        .collect();
    Prepared {
        series,
        clamped,
        dropped,
    }
}

/// An axis in plot coordinates: range, labelled ticks, minor grid lines.
struct AxisSpec {
    lo: f64,
    hi: f64,
    major: Vec<f64>,
    minor: Vec<f64>,
    log: bool,
    /// Decimals of linear tick labels.
    decimals: usize,
    /// Linear tick labels as `2.5e-6` (all ticks tiny or huge).
    scientific: bool,
}

fn log_axis(values: impl Iterator<Item = f64>, default: (f64, f64)) -> AxisSpec {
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
    }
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
fn linear_axis(values: impl Iterator<Item = f64>, default: (f64, f64)) -> AxisSpec {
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
    let (lo, hi) = (min - pad, max + pad);
    let mut spec = AxisSpec {
        lo,
        hi,
        major: Vec::new(),
        minor: Vec::new(),
        log: false,
        decimals: 0,
        scientific: false,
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

/// An [`AxisSpec`] as a plotters coordinate: linear map of `[lo, hi]`, major
/// ticks as bold key points, minor ones as light points.
#[derive(Clone, Copy)]
struct KeyedAxis<'a>(&'a AxisSpec);

impl Ranged for KeyedAxis<'_> {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let (lo, hi) = (self.0.lo, self.0.hi);
        let t = if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
        let len = (limit.1 - limit.0) as f64;
        limit.0 + (len * t.clamp(-1.0, 2.0)).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.0.minor.clone()
        } else {
            self.0.major.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.0.lo..self.0.hi
    }
}

fn min_max(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((a, b)) => Some((a.min(v), b.max(v))),
    })
}

impl AxisSpec {
    fn label(&self, v: f64) -> String {
        if self.log {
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

fn fmt_num(v: f64) -> String {
    if v == v.round() && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{}", (v * 1000.0).round() / 1000.0)
    }
}

/// Least-squares slope of y against x; `None` with fewer than two distinct x.
fn ls_slope(points: &[PlotPoint]) -> Option<f64> {
    let pts: Vec<&PlotPoint> = points.iter().filter(|p| !p.clamped).collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.x).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.y).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.x - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.x - mx) * (p.y - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// A reference line in plot coordinates, `y = y0 - rate (x - x0)` for x in
/// `[x0, x1]`, before clipping.
struct GuideLine {
    x0: f64,
    x1: f64,
    y0: f64,
    rate: f64,
}

fn guide_line(rate: f64, prepared: &Prepared) -> Option<GuideLine> {
    // Anchor series: observed rate closest to `rate`; else the first non-empty one.
    let mut best: Option<(usize, f64)> = None;
    for (i, s) in prepared.series.iter().enumerate() {
        if let Some(slope) = ls_slope(s) {
            let d = (-slope - rate).abs();
            if best.is_none_or(|(_, bd)| d < bd) {
                best = Some((i, d));
            }
        }
    }
    let anchor = best
        .map(|(i, _)| i)
        .or_else(|| prepared.series.iter().position(|s| !s.is_empty()))?;
    let s = &prepared.series[anchor];
    let pts: Vec<&PlotPoint> = {
        let unclamped: Vec<&PlotPoint> = s.iter().filter(|p| !p.clamped).collect();
        if unclamped.is_empty() {
            s.iter().collect()
        } else {
            unclamped
        }
    };
    let first = pts.iter().min_by(|a, b| a.x.total_cmp(&b.x))?;
    let x1 = pts.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max);
    Some(GuideLine {
        x0: first.x,
        x1,
        y0: first.y + SLOPE_OFFSET.log10(),
        rate,
    })
}

/// Clip a guide line to the plot window; returns its two end points.
fn clip_guide(g: &GuideLine, x: &AxisSpec, y: &AxisSpec) -> Option<[(f64, f64); 2]> {
    let (mut a, mut b) = (g.x0.max(x.lo), g.x1.min(x.hi));
    if a == b {
        // A single anchor x: show the guide over the whole x window.
        (a, b) = (x.lo, x.hi);
    }
    if g.rate != 0.0 {
        // y(t) = y0 - rate (t - x0) in [y.lo, y.hi]
        let t_at = |yv: f64| g.x0 + (g.y0 - yv) / g.rate;
        let (t1, t2) = (t_at(y.lo), t_at(y.hi));
        a = a.max(t1.min(t2));
        b = b.min(t1.max(t2));
    } else if g.y0 < y.lo || g.y0 > y.hi {
        return None;
    }
    if a.partial_cmp(&b) != Some(std::cmp::Ordering::Less) {
        return None;
    }
    let at = |t: f64| (t, g.y0 - g.rate * (t - g.x0));
    Some([at(a), at(b)])
}

#[derive(Clone, Copy)]
enum Marker {
    Circle,
    Square,
    Triangle,
    Diamond,
    InvTriangle,
}

const MARKERS: [Marker; 5] = [
    Marker::Circle,
    Marker::Square,
    Marker::Triangle,
    Marker::Diamond,
    Marker::InvTriangle,
];

fn marker_polygon(m: Marker, (cx, cy): (i32, i32), r: i32) -> Vec<(i32, i32)> {
    match m {
        Marker::Circle => Vec::new(),
        Marker::Square => vec![(cx - r, cy - r), (cx + r, cy - r), (cx + r, cy + r), (cx - r, cy + r)],
        Marker::Triangle => vec![(cx, cy - r - 1), (cx + r + 1, cy + r), (cx - r - 1, cy + r)],
        Marker::InvTriangle => vec![(cx, cy + r + 1), (cx + r + 1, cy - r), (cx - r - 1, cy - r)],
        Marker::Diamond => vec![(cx, cy - r - 1), (cx + r + 1, cy), (cx, cy + r + 1), (cx - r - 1, cy)],
    }
}

fn draw_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    m: Marker,
    c: (i32, i32),
    color: RGBColor,
    filled: bool,
    r: i32,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let stroke = color.stroke_width(2);
    match m {
        Marker::Circle => {
            if filled {
                area.draw(&Circle::new(c, r, color.filled()))
            } else {
                area.draw(&Circle::new(c, r, WHITE.filled()))?;
                area.draw(&Circle::new(c, r, stroke))
            }
        }
        _ => {
            let poly = marker_polygon(m, c, r);
            if filled {
                area.draw(&Polygon::new(poly, color.filled()))
            } else {
                area.draw(&Polygon::new(poly.clone(), WHITE.filled()))?;
                let mut closed = poly.clone();
                closed.push(poly[0]);
                area.draw(&PathElement::new(closed, stroke))
            }
        }
    }
}

/// Rate of a reference slope in plot coordinates (`None`: invalid order, or no
/// log y axis).
fn slope_rate(axes: Axes, order: f64) -> Option<f64> {
    match axes {
        Axes::LogLog => order.is_finite().then_some(order),
        Axes::SemiLogY => (order.is_finite() && order > 0.0).then(|| order.log10()),
        Axes::SemiLogX | Axes::Linear => None,
    }
}

/// A vertical-line label placed above the plot frame.
struct VLineLabel {
    text: String,
    /// Pixel x the text is centred on.
    center: i32,
    /// 0 = the row nearest the frame.
    row: usize,
}

/// Labels centred on their lines (kept inside the image), in the lowest row where
/// they do not overlap an earlier label; lines are taken left to right.
fn layout_vline_labels(
    vlines: &[(f64, &str)],
    x_axis: &AxisSpec,
    frame_x0: i32,
    frame_w: i32,
    image_w: i32,
) -> Vec<VLineLabel> {
    let mut order: Vec<usize> = (0..vlines.len()).filter(|&i| !vlines[i].1.is_empty()).collect();
    order.sort_by(|&a, &b| vlines[a].0.total_cmp(&vlines[b].0).then(a.cmp(&b)));
    let mut row_end: Vec<i32> = Vec::new();
    let mut out = Vec::new();
    for i in order {
        let (x, label) = vlines[i];
        let text = fit_text(label, (frame_w as u32 / 2).max(60), TICK_SIZE);
        let tw = text_width(&text, TICK_SIZE) as i32;
        let cx = frame_x0 + KeyedAxis(x_axis).map(&x, (0, frame_w));
        let left = (cx - tw / 2).clamp(2, (image_w - tw - 2).max(2));
        let center = left + tw / 2;
        let row = row_end
            .iter()
            .position(|&end| left > end + 8)
            .unwrap_or(row_end.len())
            .min(VLINE_MAX_ROWS - 1);
        if row == row_end.len() {
            row_end.push(left + tw);
        } else {
            row_end[row] = row_end[row].max(left + tw);
        }
        out.push(VLineLabel { text, center, row });
    }
    out
}

/// Legend entry kinds.
enum LegendEntry {
    Series(usize, String),
    Slope(String),
    Pareto,
    Note(String),
    ClampNote,
}

fn render_error<E: std::fmt::Debug>(e: E) -> Error {
    Error::Io(format!("rendering chart: {e:?}"))
}

/// Average glyph width as a fraction of the plotters font size (which the SVG
/// backend writes as `font-size = size / 1.24`; DejaVu/Helvetica average ~0.45 em).
const GLYPH_WIDTH: f64 = 0.45;

/// Rough width in pixels of `text` at font size `size` (sans-serif), a bit generous.
fn text_width(text: &str, size: u32) -> u32 {
    (text.chars().count() as f64 * size as f64 * GLYPH_WIDTH).ceil() as u32
}

/// `text` shortened with an ellipsis to about `width` pixels at font size `size`.
fn fit_text(text: &str, width: u32, size: u32) -> String {
    let max_chars = ((width as f64 / (size as f64 * GLYPH_WIDTH)).floor() as usize).max(4);
    if text.chars().count() <= max_chars {
        text.to_string()
    } else {
        let mut s: String = text.chars().take(max_chars - 1).collect();
        s.push('\u{2026}');
        s
    }
}

impl Chart {
    /// Render to an SVG document (deterministic: same chart, same bytes).
    pub fn to_svg(&self) -> Result<String> {
        for s in &self.slopes {
            if slope_rate(self.axes, s.order).is_none() {
                return Err(Error::InvalidParameter {
                    name: "reference slope order",
                    value: s.order,
                    reason: "must be finite (and a base rho > 0 on semi-log axes); \
                             reference slopes need a log y axis (LogLog or SemiLogY)"
                        .into(),
                });
            }
        }
        let prepared = prepare(self);
        let all = || prepared.series.iter().flatten();
        // Vertical guides in plot coordinates, with their labels.
        let vlines: Vec<(f64, &str)> = self
            .vlines
            .iter()
            .filter_map(|(x, label)| {
                let px = if self.axes.log_x() {
                    (x.is_finite() && *x > 0.0).then(|| x.log10())
                } else {
                    x.is_finite().then_some(*x)
                };
                px.map(|px| (px, label.as_str()))
            })
            .collect();
        let xs = || all().map(|p| p.x).chain(vlines.iter().map(|v| v.0));
        let x_axis = if self.axes.log_x() {
            log_axis(xs(), (0.0, 3.0))
        } else {
            linear_axis(xs(), (0.0, 100.0))
        };
        let y_axis = if self.axes.log_y() {
            log_axis(all().map(|p| p.y), (-16.0, 0.0))
        } else {
            linear_axis(all().map(|p| p.y), (0.0, 1.0))
        };

        // Legend entries.
        let mut legend = Vec::new();
        for (i, s) in self.series.iter().enumerate() {
            let label = if prepared.series[i].is_empty() {
                format!("{} (no data)", s.label)
            } else {
                s.label.clone()
            };
            legend.push(LegendEntry::Series(i, label));
        }
        for s in &self.slopes {
            legend.push(LegendEntry::Slope(s.label.clone()));
        }
        if self.mark_pareto {
            legend.push(LegendEntry::Pareto);
        }
        if prepared.clamped > 0 {
            legend.push(LegendEntry::ClampNote);
        }
        if prepared.dropped > 0 {
            let what = match self.axes {
                Axes::LogLog => "x or y not positive, or not finite",
                Axes::SemiLogY => "y negative or not finite",
                Axes::SemiLogX => "x not positive, or not finite",
                Axes::Linear => "not finite",
            };
            legend.push(LegendEntry::Note(format!("{} point(s) omitted", prepared.dropped)));
            legend.push(LegendEntry::Note(format!("({what})")));
        }
        if vlines.len() < self.vlines.len() {
            let n = self.vlines.len() - vlines.len();
            legend.push(LegendEntry::Note(format!("{n} vertical line(s) omitted")));
        }
        let clamp_note = format!("hollow: error = 0, at {ZERO_FLOOR:e}");
        let entry_text = |e: &LegendEntry| -> String {
            match e {
                LegendEntry::Series(_, l) | LegendEntry::Slope(l) | LegendEntry::Note(l) => l.clone(),
                LegendEntry::Pareto => "Pareto front".into(),
                LegendEntry::ClampNote => clamp_note.clone(),
            }
        };

        let (w, h) = (self.size.0.max(320), self.size.1.max(240));
        let sample_w = 34u32;
        let legend_w = legend
            .iter()
            .map(|e| text_width(&entry_text(e), LEGEND_SIZE) + sample_w + 26)
            .max()
            .unwrap_or(0)
            .min(w * 2 / 5);

        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
            root.fill(&WHITE).map_err(render_error)?;
            let title_h = if self.title.is_empty() { 10 } else { TITLE_SIZE + 18 };
            if !self.title.is_empty() {
                root.draw(&Text::new(
                    self.title.clone(),
                    (w as i32 / 2, 10),
                    TextStyle::from((FONT, TITLE_SIZE).into_font())
                        .pos(plotters::style::text_anchor::Pos::new(
                            plotters::style::text_anchor::HPos::Center,
                            plotters::style::text_anchor::VPos::Top,
                        ))
                        .color(&BLACK),
                ))
                .map_err(render_error)?;
            }
            let body = root.margin(title_h, 0, 0, 0);
            let (plot_area, legend_area) = body.split_horizontally(w - legend_w);

            let x_range = KeyedAxis(&x_axis);
            let y_range = KeyedAxis(&y_axis);
            let y_label_w = y_axis
                .major
                .iter()
                .map(|&v| text_width(&y_axis.label(v), TICK_SIZE))
                .max()
                .unwrap_or(0);
            let y_area_w = y_label_w + AXIS_DESC_SIZE + 20;
            // Vertical-line labels go above the plot frame, in rows so they do not
            // overlap; the frame's pixel span is known before building the chart.
            let (margin_left, margin_right) = (10u32, 16u32);
            let frame_x0 = plot_area.get_base_pixel().0 + (margin_left + y_area_w) as i32;
            let frame_w = (plot_area.dim_in_pixel().0 as i32 - (margin_left + margin_right + y_area_w) as i32).max(1);
            let vlabels = layout_vline_labels(&vlines, &x_axis, frame_x0, frame_w, w as i32);
            let rows = vlabels.iter().map(|l| l.row + 1).max().unwrap_or(0) as u32;
            let mut chart = ChartBuilder::on(&plot_area)
                .margin_top(6 + rows * VLINE_ROW_H)
                .margin_right(margin_right)
                .margin_left(margin_left)
                .margin_bottom(8)
                .x_label_area_size(TICK_SIZE + AXIS_DESC_SIZE + 22)
                .y_label_area_size(y_area_w)
                .build_cartesian_2d(x_range, y_range)
                .map_err(render_error)?;
            let x_fmt = |v: &f64| x_axis.label(*v);
            let y_fmt = |v: &f64| y_axis.label(*v);
            chart
                .configure_mesh()
                .x_desc(self.x_label.as_str())
                .y_desc(self.y_label.as_str())
                .x_label_formatter(&x_fmt)
                .y_label_formatter(&y_fmt)
                .bold_line_style(GRID_MAJOR.stroke_width(1))
                .light_line_style(GRID_MINOR.stroke_width(1))
                .axis_style(BLACK.stroke_width(1))
                .label_style((FONT, TICK_SIZE))
                .axis_desc_style((FONT, AXIS_DESC_SIZE))
                .draw()
                .map_err(render_error)?;

            // Vertical guides, under the data.
            for &(x, _) in &vlines {
                chart
                    .draw_series(LineSeries::new(
                        [(x, y_axis.lo), (x, y_axis.hi)],
                        VLINE_TAG.stroke_width(2),
                    ))
                    .map_err(render_error)?;
            }
            let vlabel_style = TextStyle::from((FONT, TICK_SIZE).into_font())
                .pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Bottom,
                ))
                .color(&VLINE_TEXT);
            let frame_top = chart.backend_coord(&(x_axis.lo, y_axis.hi)).1;
            for l in &vlabels {
                let y = frame_top - 3 - l.row as i32 * VLINE_ROW_H as i32;
                root.draw(&Text::new(l.text.clone(), (l.center, y), vlabel_style.clone()))
                    .map_err(render_error)?;
            }

            // Pareto band, under everything else.
            if self.mark_pareto {
                let pts: Vec<(f64, f64)> = all().map(|p| (p.x, p.y)).collect();
                let front: Vec<(f64, f64)> = pareto_front(&pts).into_iter().map(|i| pts[i]).collect();
                if front.len() >= 2 {
                    chart
                        .draw_series(LineSeries::new(front, RGBAColor(0, 0, 0, 0.16).stroke_width(10)))
                        .map_err(render_error)?;
                } else if let Some(&p) = front.first() {
                    let c = chart.backend_coord(&p);
                    root.draw(&Circle::new(c, 9, RGBAColor(0, 0, 0, 0.16).filled()))
                        .map_err(render_error)?;
                }
            }

            // Reference slopes.
            for s in &self.slopes {
                let Some(rate) = slope_rate(self.axes, s.order) else {
                    continue;
                };
                if let Some(seg) = guide_line(rate, &prepared).and_then(|g| clip_guide(&g, &x_axis, &y_axis)) {
                    chart
                        .draw_series(LineSeries::new(seg, DASH_TAG.stroke_width(2)))
                        .map_err(render_error)?;
                }
            }

            // Series: lines, then markers on top (in pixel space, on the root area).
            for (i, pts) in prepared.series.iter().enumerate() {
                if pts.len() >= 2 && self.series[i].style != SeriesStyle::Markers {
                    chart
                        .draw_series(LineSeries::new(
                            pts.iter().map(|p| (p.x, p.y)),
                            self.color_of(i).stroke_width(2),
                        ))
                        .map_err(render_error)?;
                }
            }
            for (i, pts) in prepared.series.iter().enumerate() {
                if self.series[i].style == SeriesStyle::Line && pts.len() >= 2 {
                    continue;
                }
                let color = self.color_of(i);
                let m = MARKERS[i % MARKERS.len()];
                let r = self.marker_radius(i);
                for p in pts {
                    let c = chart.backend_coord(&(p.x, p.y));
                    draw_marker(&root, m, c, color, !p.clamped, r).map_err(render_error)?;
                }
            }

            // Legend column.
            let (lx, ly0) = (8i32, 10i32);
            let line_h = LEGEND_SIZE as i32 + 9;
            let text_style = TextStyle::from((FONT, LEGEND_SIZE).into_font())
                .pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Left,
                    plotters::style::text_anchor::VPos::Center,
                ))
                .color(&BLACK);
            let note_style = text_style.color(&RGBColor(0x55, 0x55, 0x55));
            let (ox, oy) = legend_area.get_base_pixel();
            for (k, e) in legend.iter().enumerate() {
                let y = ly0 + k as i32 * line_h;
                let (x0, x1, xm) = (lx, lx + sample_w as i32, lx + sample_w as i32 / 2);
                let text_pos = (x1 + 8, y);
                match e {
                    LegendEntry::Series(i, _) => {
                        let color = self.color_of(*i);
                        let style = self.series[*i].style;
                        if style != SeriesStyle::Markers {
                            legend_area
                                .draw(&PathElement::new(vec![(x0, y), (x1, y)], color.stroke_width(2)))
                                .map_err(render_error)?;
                        }
                        if style != SeriesStyle::Line {
                            let (m, r) = (MARKERS[i % MARKERS.len()], self.marker_radius(*i));
                            draw_marker(&root, m, (ox + xm, oy + y), color, true, r).map_err(render_error)?;
                        }
                    }
                    LegendEntry::Slope(_) => {
                        legend_area
                            .draw(&PathElement::new(vec![(x0, y), (x1, y)], DASH_TAG.stroke_width(2)))
                            .map_err(render_error)?;
                    }
                    LegendEntry::Pareto => {
                        legend_area
                            .draw(&PathElement::new(
                                vec![(x0, y), (x1, y)],
                                RGBAColor(0, 0, 0, 0.16).stroke_width(10),
                            ))
                            .map_err(render_error)?;
                    }
                    LegendEntry::ClampNote => {
                        draw_marker(&root, Marker::Circle, (ox + xm, oy + y), SLOPE_COLOR, false, MARKER_R)
                            .map_err(render_error)?;
                    }
                    LegendEntry::Note(_) => {}
                }
                let style = match e {
                    LegendEntry::Note(_) | LegendEntry::ClampNote => &note_style,
                    _ => &text_style,
                };
                let pos = if matches!(e, LegendEntry::Note(_)) {
                    (x0, y)
                } else {
                    text_pos
                };
                let room = (legend_w as i32 - pos.0 - 6).max(0) as u32;
                legend_area
                    .draw(&Text::new(
                        fit_text(&entry_text(e), room, LEGEND_SIZE),
                        pos,
                        style.clone(),
                    ))
                    .map_err(render_error)?;
            }
            root.present().map_err(render_error)?;
        }
        Ok(svg
            .replace(DASH_TAG_ATTR, DASH_ATTR)
            .replace(VLINE_TAG_ATTR, VLINE_ATTR))
    }

    /// Marker radius of series `i`: highlight points (marker-only) a little larger.
    fn marker_radius(&self, i: usize) -> i32 {
        if self.series[i].style == SeriesStyle::Markers {
            MARKER_R + 1
        } else {
            MARKER_R
        }
    }

    /// Colour of series `i`: its override, else the palette's.
    fn color_of(&self, i: usize) -> RGBColor {
        self.series[i].color.unwrap_or_else(|| series_color(i))
    }

    /// Render and write to `path`, creating parent directories.
    pub fn write(&self, path: &Path) -> Result<()> {
        let svg = self.to_svg()?;
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| Error::Io(format!("creating {}: {e}", dir.display())))?;
        }
        std::fs::write(path, svg).map_err(|e| Error::Io(format!("writing {}: {e}", path.display())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn algebraic_demo() -> Chart {
        let ns = [8.0, 16.0, 32.0, 64.0, 128.0, 256.0, 512.0];
        let fd2: Vec<(f64, f64)> = ns.iter().map(|&n: &f64| (n, 30.0 * n.powi(-2))).collect();
        let fd4: Vec<(f64, f64)> = ns.iter().map(|&n: &f64| (n, (200.0 * n.powi(-4)).max(3e-13))).collect();
        convergence_chart(
            "Convergence of eta_1 at sigma = 30",
            Axes::LogLog,
            vec![Series::new("fd2", fd2), Series::new("fd4", fd4)],
            vec![ReferenceSlope::algebraic(2.0), ReferenceSlope::algebraic(4.0)],
        )
    }

    fn text_elements(svg: &str) -> Vec<String> {
        svg.split("<text")
            .skip(1)
            .filter_map(|t| {
                let start = t.find('>')? + 1;
                let end = t.find("</text>")?;
                Some(t[start..end].trim().to_string())
            })
            .collect()
    }

    #[test]
    fn svg_has_title_axes_labels_and_series_as_text() {
        let svg = algebraic_demo().to_svg().unwrap();
        assert!(svg.starts_with("<svg"), "{}", &svg[..80.min(svg.len())]);
        assert!(svg.trim_end().ends_with("</svg>"));
        let texts = text_elements(&svg);
        for want in [
            "Convergence of eta_1 at sigma = 30",
            "N (resolution)",
            "error",
            "fd2",
            "fd4",
            "N^-2",
            "N^-4",
            "1e-8",
            "1e-1",
            "10",
            "100",
        ] {
            assert!(
                texts.iter().any(|t| t == want),
                "missing <text>{want}</text> in {texts:?}"
            );
        }
        // Balanced tags, roughly.
        assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count());
        // Dashed guides (two in the plot, two in the legend) as real SVG dashes.
        assert_eq!(svg.matches("stroke-dasharray").count(), 4);
        assert!(!svg.contains("#444445"));
    }

    #[test]
    fn deterministic() {
        let a = algebraic_demo().to_svg().unwrap();
        let b = algebraic_demo().to_svg().unwrap();
        assert_eq!(a, b);
        let wp = || {
            work_precision_chart(
                "wp",
                vec![
                    Series::new("a", vec![(1e-4, 1e-3), (1e-3, 1e-6), (1e-2, 1e-9)]),
                    Series::new("b", vec![(3e-4, 1e-8), (2e-3, 0.0)]),
                ],
                true,
            )
            .to_svg()
            .unwrap()
        };
        assert_eq!(wp(), wp());
    }

    #[test]
    fn pareto_front_hand_made() {
        let pts = [
            (1.0, 10.0), // 0 front (fastest)
            (2.0, 5.0),  // 1 front
            (2.5, 6.0),  // 2 dominated by 1
            (3.0, 1.0),  // 3 front
            (3.0, 2.0),  // 4 dominated by 3 (same time, worse error)
            (4.0, 1.0),  // 5 dominated by 3 (same error, slower)
            (5.0, 0.1),  // 6 front (most accurate)
            (f64::NAN, 0.0),
            (2.0, 5.0), // 8 duplicate of 1: kept
        ];
        assert_eq!(pareto_front(&pts), vec![0, 1, 8, 3, 6]);
        assert!(pareto_front(&[]).is_empty());
        assert_eq!(pareto_front(&[(1.0, 1.0)]), vec![0]);
    }

    #[test]
    fn non_positive_and_non_finite_values() {
        let c = convergence_chart(
            "zeros",
            Axes::LogLog,
            vec![Series::new(
                "cheb",
                vec![
                    (4.0, 1e-3),
                    (8.0, 1e-9),
                    (16.0, 0.0),
                    (32.0, -1e-16),
                    (0.0, 1e-3),
                    (64.0, f64::NAN),
                ],
            )],
            vec![ReferenceSlope::algebraic(8.0)],
        );
        let svg = c.to_svg().unwrap();
        let texts = text_elements(&svg);
        assert!(texts.iter().any(|t| t == "hollow: error = 0, at 1e-17"), "{texts:?}");
        assert!(texts.iter().any(|t| t == "3 point(s) omitted"), "{texts:?}");
        assert!(texts.iter().any(|t| t == "1e-16"), "{texts:?}");
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
    }

    #[test]
    fn empty_single_and_equal_do_not_panic() {
        for axes in [Axes::LogLog, Axes::SemiLogY, Axes::SemiLogX, Axes::Linear] {
            let cases = vec![
                vec![],
                vec![Series::new("empty", vec![])],
                vec![Series::new("one", vec![(10.0, 1e-5)])],
                vec![Series::new("flat", vec![(10.0, 1e-5), (10.0, 1e-5), (10.0, 1e-5)])],
                vec![Series::new("zeros", vec![(10.0, 0.0), (20.0, 0.0)])],
                vec![Series::new("bad", vec![(f64::INFINITY, -1.0)])],
            ];
            for series in cases {
                let slopes = if axes.log_y() {
                    vec![ReferenceSlope::new(2.0, "guide")]
                } else {
                    vec![]
                };
                let c = convergence_chart("edge", axes, series.clone(), slopes);
                let svg = c.to_svg().unwrap();
                assert!(svg.starts_with("<svg"));
                assert!(!svg.contains("NaN"), "{series:?}");
                if let Some(s) = series.first() {
                    assert!(svg.contains(&s.label));
                }
            }
        }
        let empty = Chart {
            size: (0, 0),
            ..Chart::default()
        };
        assert!(empty.to_svg().unwrap().starts_with("<svg"));
        let svg = convergence_chart("e", Axes::LogLog, vec![Series::new("x", vec![])], vec![])
            .to_svg()
            .unwrap();
        assert!(svg.contains("x (no data)"));
    }

    #[test]
    fn semilog_geometric_and_bad_slope() {
        let pts: Vec<(f64, f64)> = (1..=12).map(|k| (4.0 * k as f64, 1.8f64.powi(-4 * k))).collect();
        let c = convergence_chart(
            "geometric",
            Axes::SemiLogY,
            vec![Series::new("cheb", pts)],
            vec![ReferenceSlope::geometric(1.8)],
        );
        let svg = c.to_svg().unwrap();
        let texts = text_elements(&svg);
        assert!(texts.iter().any(|t| t == "rho^-N, rho = 1.8"), "{texts:?}");
        assert!(texts.iter().any(|t| t == "20"), "{texts:?}");
        let mut bad = c.clone();
        bad.slopes = vec![ReferenceSlope::new(-1.0, "bad")];
        assert!(matches!(bad.to_svg(), Err(Error::InvalidParameter { .. })));
        bad.slopes = vec![ReferenceSlope::new(f64::NAN, "bad")];
        assert!(bad.to_svg().is_err());
    }

    #[test]
    fn palette_is_fixed() {
        assert_eq!(series_color(0), RGBColor(0x1f, 0x77, 0xb4));
        assert_eq!(series_color(10), series_color(0));
        let svg = algebraic_demo().to_svg().unwrap();
        assert!(svg.contains("#1F77B4") || svg.contains("#1f77b4"));
    }

    #[test]
    fn guide_anchored_above_first_point_of_matching_series() {
        let c = algebraic_demo();
        let p = prepare(&c);
        let g = guide_line(4.0, &p).unwrap();
        // fd4 (index 1) matches order 4 best: anchored at N = 8, factor 2 above.
        assert!((g.x0 - 8f64.log10()).abs() < 1e-12);
        assert!((g.y0 - (2.0 * 200.0 * 8f64.powi(-4)).log10()).abs() < 1e-12);
        let g2 = guide_line(2.0, &p).unwrap();
        assert!((g2.y0 - (2.0 * 30.0 / 64.0f64).log10()).abs() < 1e-12);
    }

    #[test]
    fn write_creates_parent_dirs_and_demo() {
        let dir = std::env::temp_dir().join(format!("follower-chart-test-{}", std::process::id()));
        let path = dir.join("a/b/c.svg");
        algebraic_demo().write(&path).unwrap();
        assert!(std::fs::read_to_string(&path).unwrap().starts_with("<svg"));
        std::fs::remove_dir_all(&dir).unwrap();
        // Writing into a path whose parent is a file fails with Error::Io.
        let file = std::env::temp_dir().join(format!("follower-chart-file-{}", std::process::id()));
        std::fs::write(&file, "x").unwrap();
        assert!(matches!(algebraic_demo().write(&file.join("x.svg")), Err(Error::Io(_))));
        std::fs::remove_file(&file).unwrap();
    }

    /// SemiLogX: two curves against lambda*omega0, highlighted fold points, fold lines.
    fn semilogx_demo() -> Chart {
        let xs: Vec<f64> = (0..=200).map(|k| 10f64.powf(-2.0 + 4.0 * k as f64 / 200.0)).collect();
        let f = |x: f64| 1.0 + 0.8 * (x.log10() * 1.3).sin() - 0.1 * x.log10();
        let g = |x: f64| 0.4 * (1.0 + x.log10()).tanh() - 0.3;
        let folds = [0.3, 8.0];
        let mut c = line_chart(
            "Eigenvalue branches against lambda*omega0",
            "lambda*omega0",
            "Re eta",
            Axes::SemiLogX,
            vec![
                Series::new("branch 1", xs.iter().map(|&x| (x, f(x))).collect()).with_style(SeriesStyle::Line),
                Series::new("branch 2", xs.iter().map(|&x| (x, g(x))).collect()).with_style(SeriesStyle::Line),
                Series::new(
                    "folds and crossing",
                    vec![(folds[0], f(folds[0])), (folds[1], f(folds[1])), (1.0, g(1.0))],
                )
                .with_style(SeriesStyle::Markers)
                .with_color(series_color(3)),
            ],
        );
        c.vlines = vec![
            (folds[0], "fold A, lambda*omega0 = 0.3".into()),
            (folds[1], "fold B, lambda*omega0 = 8".into()),
        ];
        c
    }

    #[test]
    fn new_axes_deterministic() {
        for axes in [Axes::SemiLogX, Axes::Linear] {
            let mk = || {
                let mut c = semilogx_demo();
                c.axes = axes;
                c.to_svg().unwrap()
            };
            assert_eq!(mk(), mk());
        }
    }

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
        let svg = line_chart(
            "lin",
            "x",
            "y",
            Axes::Linear,
            vec![Series::new("s", vec![(0.0, 0.1), (0.3, 0.2), (0.6, 0.35)])],
        )
        .to_svg()
        .unwrap();
        let texts = text_elements(&svg);
        assert!(texts.iter().any(|t| t == "0.3"), "{texts:?}");
        assert!(!svg.contains("0000000"), "float noise in labels");
        // Log axes within 0.01..1000 are labelled plainly.
        let log = log_axis([-2.0, 2.0].into_iter(), (0.0, 1.0));
        let labels: Vec<String> = log.major.iter().map(|&v| log.label(v)).collect();
        assert_eq!(labels, ["0.01", "0.1", "1", "10", "100"]);
    }

    #[test]
    fn semilogx_drops_non_positive_x_linear_keeps_finite() {
        let series = vec![Series::new(
            "s",
            vec![(0.0, 1.0), (-1.0, 2.0), (1.0, -3.0), (10.0, 0.0), (100.0, f64::NAN)],
        )];
        let c = line_chart("semilogx", "x", "y", Axes::SemiLogX, series.clone());
        let p = prepare(&c);
        assert_eq!(p.series[0].len(), 2);
        assert_eq!((p.dropped, p.clamped), (3, 0));
        assert_eq!(p.series[0][0].x, 0.0); // log10(1)
        assert_eq!(p.series[0][0].y, -3.0); // y stays linear, negatives kept
        let texts = text_elements(&c.to_svg().unwrap());
        assert!(texts.iter().any(|t| t == "3 point(s) omitted"), "{texts:?}");
        assert!(
            texts.iter().any(|t| t == "(x not positive, or not finite)"),
            "{texts:?}"
        );
        assert!(!texts.iter().any(|t| t.starts_with("hollow")), "{texts:?}");
        let lin = line_chart("lin", "x", "y", Axes::Linear, series);
        let p = prepare(&lin);
        assert_eq!((p.series[0].len(), p.dropped), (4, 1));
        // Reference slopes need a log y axis.
        let mut bad = lin.clone();
        bad.slopes = vec![ReferenceSlope::algebraic(2.0)];
        assert!(matches!(bad.to_svg(), Err(Error::InvalidParameter { .. })));
        // Edge cases on the new axes do not panic.
        for axes in [Axes::SemiLogX, Axes::Linear] {
            for pts in [
                vec![],
                vec![(3.0, 5.0)],
                vec![(3.0, 0.0), (3.0, 0.0)],
                vec![(1e300, -1e300)],
            ] {
                let mut c = line_chart("e", "x", "y", axes, vec![Series::new("s", pts)]);
                c.vlines = vec![(-1.0, "neg".into()), (f64::NAN, "nan".into())];
                let svg = c.to_svg().unwrap();
                assert!(!svg.contains("NaN") && !svg.contains("inf"));
            }
        }
    }

    #[test]
    fn marker_only_series_has_no_polyline() {
        let color = "#D62728";
        let pts = vec![(1.0, 2.0), (2.0, 3.0), (3.0, 1.0)];
        let markers = Series::new("dots", pts.clone())
            .with_style(SeriesStyle::Markers)
            .with_color(series_color(3));
        let svg = line_chart("m", "x", "y", Axes::Linear, vec![markers]).to_svg().unwrap();
        let polylines_in = |svg: &str| {
            svg.split('<')
                .filter(|e| e.starts_with("polyline") && e.to_uppercase().contains(color))
                .count()
        };
        assert_eq!(polylines_in(&svg), 0, "{svg}");
        // Filled circles: three points and the legend sample.
        assert_eq!(
            svg.split('<')
                .filter(|e| e.starts_with("circle") && e.to_uppercase().contains(color))
                .count(),
            4
        );
        // The same series as a line: a polyline in the plot and one in the legend.
        let line = Series::new("line", pts).with_color(series_color(3));
        let svg = line_chart("m", "x", "y", Axes::Linear, vec![line]).to_svg().unwrap();
        assert_eq!(polylines_in(&svg), 2);
    }

    #[test]
    fn vlines_are_drawn_dashed_and_labelled() {
        let c = semilogx_demo();
        let svg = c.to_svg().unwrap();
        let texts = text_elements(&svg);
        for want in [
            "fold A, lambda*omega0 = 0.3",
            "fold B, lambda*omega0 = 8",
            "0.01",
            "100",
            "branch 1",
        ] {
            assert!(texts.iter().any(|t| t == want), "missing {want} in {texts:?}");
        }
        assert_eq!(svg.matches(VLINE_ATTR).count(), 2);
        assert!(!svg.contains("#99999A"));
        // A vline outside the data widens the x range; one at x <= 0 on a log axis is noted.
        let mut wide = c.clone();
        wide.vlines = vec![(1e4, "far".into()), (0.0, "zero".into())];
        let svg = wide.to_svg().unwrap();
        let texts = text_elements(&svg);
        assert!(texts.iter().any(|t| t == "1e4"), "{texts:?}");
        assert!(texts.iter().any(|t| t == "1 vertical line(s) omitted"), "{texts:?}");
        assert!(!texts.iter().any(|t| t == "zero"), "{texts:?}");
        // Close vlines: labels go to separate rows (distinct y).
        let mut close = c.clone();
        close.vlines = vec![(1.0, "first long label".into()), (1.1, "second long label".into())];
        let svg = close.to_svg().unwrap();
        let ys: Vec<&str> = svg
            .split("<text")
            .filter(|t| t.contains("long label"))
            .filter_map(|t| t.split("y=\"").nth(1)?.split('"').next())
            .collect();
        assert_eq!(ys.len(), 2);
        assert_ne!(ys[0], ys[1]);
    }

    /// Writes demo charts to /tmp for looking at (`cargo test chart -- --ignored`).
    #[test]
    #[ignore]
    fn demo_svgs() {
        algebraic_demo().write(Path::new("/tmp/chart_demo.svg")).unwrap();
        semilogx_demo().write(Path::new("/tmp/chart2_demo.svg")).unwrap();
        let mut lin = semilogx_demo();
        lin.axes = Axes::Linear;
        lin.title = "Linear axes".into();
        lin.write(Path::new("/tmp/chart2_demo_linear.svg")).unwrap();
        let pts: Vec<(f64, f64)> = (1..=12)
            .map(|k| (4.0 * k as f64, if k > 9 { 0.0 } else { 1.8f64.powi(-4 * k) }))
            .collect();
        convergence_chart(
            "Chebyshev collocation: geometric convergence",
            Axes::SemiLogY,
            vec![Series::new("cheb", pts)],
            vec![ReferenceSlope::geometric(1.8f64.powi(1))],
        )
        .write(Path::new("/tmp/chart_demo_semilog.svg"))
        .unwrap();
        let ns = [8.0, 16.0, 32.0, 64.0, 128.0, 256.0];
        let t = |n: f64, c: f64, p: i32| c * n.powi(p);
        let mk = |c: f64, p: i32, e: f64, q: i32| -> Vec<(f64, f64)> {
            ns.iter().map(|&n| (t(n, c, p), (e * n.powi(-q)).max(2e-14))).collect()
        };
        work_precision_chart(
            "Work-precision: eta_1 at sigma = 30",
            vec![
                Series::new("fd2 (dense eig)", mk(1e-7, 3, 30.0, 2)),
                Series::new("fd4 (dense eig)", mk(1.2e-7, 3, 200.0, 4)),
                Series::new("cheb", mk(3e-7, 3, 1e3, 12)),
                Series::new("shoot", vec![(2e-4, 1e-6), (5e-4, 1e-10), (1e-3, 1e-14)]),
            ],
            true,
        )
        .write(Path::new("/tmp/chart_demo_wp.svg"))
        .unwrap();
        // Crowded and small: many series, long labels, a flat series, one point.
        let mut series: Vec<Series> = (0..7)
            .map(|k| {
                let pts = (1..=8)
                    .map(|j| (2f64.powi(j + 2), 10f64.powi(-(k + 1) * j / 3)))
                    .collect();
                Series::new(format!("method {k} with a rather long label"), pts)
            })
            .collect();
        series.push(Series::new("flat", vec![(16.0, 1e-3), (64.0, 1e-3)]));
        series.push(Series::new("single", vec![(100.0, 1e-9)]));
        let mut c = convergence_chart("Crowded", Axes::LogLog, series, vec![ReferenceSlope::algebraic(2.0)]);
        c.size = (640, 420);
        c.write(Path::new("/tmp/chart_demo_crowded.svg")).unwrap();
    }
}
