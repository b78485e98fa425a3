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
//! - **Fixed ranges** ([`Chart::x_range`], [`Chart::y_range`]) replace the fitted ones
//!   exactly; [`Chart::equal_aspect`] shrinks the frame so x and y units match
//!   (undistorted filament shapes).
//! - **Heat maps** ([`heat_map`], [`HeatMap`]): one filled rectangle per cell of a
//!   uniform grid, under everything else, in a diverging blue-white-red map
//!   ([`diverging_color`], ColorBrewer RdBu) with a colour bar atop the legend; NaN
//!   cells are grey ([`NAN_COLOR`]).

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
/// ColorBrewer RdBu (reversed) ends and shoulders around a pure white centre.
const DIVERGING: [(u8, u8, u8); 5] = [
    (0x21, 0x66, 0xac),
    (0x92, 0xc5, 0xde),
    (0xff, 0xff, 0xff),
    (0xf4, 0xa5, 0x82),
    (0xb2, 0x18, 0x2b),
];
/// Heat-map cells whose value is NaN (not a colour of the map).
pub const NAN_COLOR: RGBColor = RGBColor(0xa0, 0xa0, 0xa0);
/// Colour-bar width in pixels and the number of strips it is drawn with.
const BAR_W: i32 = 18;
const BAR_STEPS: usize = 64;

/// Colour of series `index` (deterministic, cycling through the palette).
pub fn series_color(index: usize) -> RGBColor {
    let (r, g, b) = PALETTE[index % PALETTE.len()];
    RGBColor(r, g, b)
}

/// Diverging colour of `t` in [-1, 1] (clamped): blue at -1, white at 0, red at +1,
/// linear in sRGB between the [`DIVERGING`] stops; NaN is [`NAN_COLOR`].
pub fn diverging_color(t: f64) -> RGBColor {
    if t.is_nan() {
        return NAN_COLOR;
    }
    let s = (t.clamp(-1.0, 1.0) + 1.0) * 2.0;
    let k = (s.floor() as usize).min(3);
    let (a, b, f) = (DIVERGING[k], DIVERGING[k + 1], s - k as f64);
    let mix = |p: u8, q: u8| (p as f64 + f * (q as f64 - p as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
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
    /// Fixed axis ranges (data units, exactly these, no padding; data outside is not
    /// clipped). `None`: fitted to the data, or to the heat map's extent.
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// One unit spans as many pixels on x as on y (in plot coordinates), the frame
    /// shrunk and centred to fit: undistorted shapes.
    pub equal_aspect: bool,
    /// A colour field drawn under everything else, its colour bar atop the legend.
    pub heat: Option<HeatMap>,
}

/// A colour field on a uniform grid: `values[j][i]` fills cell `i` of `values[j].len()`
/// across `x_range` and `j` of `values.len()` up `y_range` (row 0 at the bottom).
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub values: Vec<Vec<f64>>,
    pub value_label: String,
    /// Values drawn at the colour bar's ends (blue, red), white at the midpoint; a
    /// signed quantity wants it symmetric, e.g. (-1, 1). Values beyond are clamped.
    pub value_range: (f64, f64),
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
            x_range: None,
            y_range: None,
            equal_aspect: false,
            heat: None,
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

/// A heat map (e.g. a kymograph of normalised curvature) on linear axes spanning
/// exactly the field's extent; a diverging colour bar sits right of it. Invalid
/// fields (empty, ragged, bad ranges) are an error of [`Chart::to_svg`].
pub fn heat_map(
    title: impl Into<String>,
    x_label: impl Into<String>,
    y_label: impl Into<String>,
    heat: HeatMap,
) -> Chart {
    Chart {
        heat: Some(heat),
        ..line_chart(title, x_label, y_label, Axes::Linear, Vec::new())
    }
}

/// An axis range given in data units: finite, increasing, positive on a log axis.
fn check_range(name: &'static str, (lo, hi): (f64, f64), log: bool) -> Result<()> {
    if lo.is_finite() && hi.is_finite() && lo < hi && (!log || lo > 0.0) {
        return Ok(());
    }
    Err(Error::InvalidParameter {
        name,
        value: if lo.is_finite() { hi } else { lo },
        reason: format!("range [{lo}, {hi}] must be finite with lo < hi (and lo > 0 on a log axis)"),
    })
}

impl HeatMap {
    /// Rejects what could not be drawn as a uniform grid on `axes`.
    fn check(&self, axes: Axes) -> Result<()> {
        let cols = self.values.first().map_or(0, Vec::len);
        if cols == 0 {
            return Err(Error::InvalidParameter {
                name: "heat map grid size",
                value: 0.0,
                reason: "needs at least one row and one column".into(),
            });
        }
        if let Some((j, row)) = self.values.iter().enumerate().find(|(_, r)| r.len() != cols) {
            return Err(Error::InvalidParameter {
                name: "heat map row length",
                value: row.len() as f64,
                reason: format!("row {j} has {} cells, row 0 has {cols} (ragged grid)", row.len()),
            });
        }
        check_range("heat map x range", self.x_range, axes.log_x())?;
        check_range("heat map y range", self.y_range, axes.log_y())?;
        check_range("heat map value range", self.value_range, false)
    }

    /// Colour of value `v`: [`diverging_color`] of `v` mapped from `value_range` to [-1, 1].
    fn color(&self, v: f64) -> RGBColor {
        let (lo, hi) = self.value_range;
        diverging_color(2.0 * (v - lo) / (hi - lo) - 1.0)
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
    }
}

/// Ticks of an axis spanning exactly `[lo, hi]` (plot coordinates); an end within
/// roundoff of a tick still gets it (`0.6 / 0.2` is `2.9999999999999996`).
fn fixed_axis(lo: f64, hi: f64, log: bool) -> AxisSpec {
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
    let (xs, ys): (Vec<f64>, Vec<f64>) = points.iter().filter(|p| !p.clamped).map(|p| (p.x, p.y)).unzip();
    crate::stats::line_fit(&xs, &ys).map(|f| f.slope)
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

/// Pixels `(width, height)` to take off a `w` x `h` frame so one unit of x spans as
/// many pixels as one of y (the longer side in pixels per unit shrinks).
fn aspect_padding(x: &AxisSpec, y: &AxisSpec, w: i32, h: i32) -> (u32, u32) {
    let (sx, sy) = (x.hi - x.lo, y.hi - y.lo);
    if !(sx > 0.0 && sy > 0.0 && sx.is_finite() && sy.is_finite()) || w < 2 || h < 2 {
        return (0, 0);
    }
    if sx / w as f64 >= sy / h as f64 {
        (0, (h - (sy * w as f64 / sx).round() as i32).max(0) as u32)
    } else {
        ((w - (sx * h as f64 / sy).round() as i32).max(0) as u32, 0)
    }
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
    Error::data("rendering chart", format!("{e:?}"))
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
        let (log_x, log_y) = (self.axes.log_x(), self.axes.log_y());
        if let Some(r) = self.x_range {
            check_range("x range", r, log_x)?;
        }
        if let Some(r) = self.y_range {
            check_range("y range", r, log_y)?;
        }
        if let Some(hm) = &self.heat {
            hm.check(self.axes)?;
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
        // Fixed ranges (else the heat map's extent) are used exactly, without padding.
        let fixed = |(lo, hi): (f64, f64), log: bool| {
            if log {
                fixed_axis(lo.log10(), hi.log10(), true)
            } else {
                fixed_axis(lo, hi, false)
            }
        };
        let x_axis = if let Some(r) = self.x_range.or(self.heat.as_ref().map(|h| h.x_range)) {
            fixed(r, log_x)
        } else if log_x {
            log_axis(xs(), (0.0, 3.0))
        } else {
            linear_axis(xs(), (0.0, 100.0))
        };
        let y_axis = if let Some(r) = self.y_range.or(self.heat.as_ref().map(|h| h.y_range)) {
            fixed(r, log_y)
        } else if log_y {
            log_axis(all().map(|p| p.y), (-16.0, 0.0))
        } else {
            linear_axis(all().map(|p| p.y), (0.0, 1.0))
        };
        // Colour bar (its ticks span exactly the value range) and whether a NaN swatch is needed.
        let bar = self
            .heat
            .as_ref()
            .map(|h| (h, fixed_axis(h.value_range.0, h.value_range.1, false)));
        let has_nan = self
            .heat
            .as_ref()
            .is_some_and(|h| h.values.iter().flatten().any(|v| v.is_nan()));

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
            .max(bar.as_ref().map_or(0, |(h, t)| {
                let tick_w = t.major.iter().map(|&v| text_width(&t.label(v), TICK_SIZE)).max();
                (BAR_W as u32 + 12 + tick_w.unwrap_or(0)).max(text_width(&h.value_label, LEGEND_SIZE)) + 16
            }))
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
            let (margin_left, margin_right, margin_top, margin_bottom) = (10u32, 16u32, 6u32, 8u32);
            let x_area_h = TICK_SIZE + AXIS_DESC_SIZE + 22;
            let frame_x0 = plot_area.get_base_pixel().0 + (margin_left + y_area_w) as i32;
            let frame_w = (plot_area.dim_in_pixel().0 as i32 - (margin_left + margin_right + y_area_w) as i32).max(1);
            let mut vlabels = layout_vline_labels(&vlines, &x_axis, frame_x0, frame_w, w as i32);
            let rows_of = |l: &[VLineLabel]| l.iter().map(|l| l.row + 1).max().unwrap_or(0) as u32;
            // Equal aspect: the frame shrinks by (pad_w, pad_h), centred, and the labels are
            // laid out again over it (twice, as their rows set the frame's height).
            let (mut pad_w, mut pad_h) = (0u32, 0u32);
            for _ in 0..2 * usize::from(self.equal_aspect) {
                let taken = margin_top + rows_of(&vlabels) * VLINE_ROW_H + margin_bottom + x_area_h;
                let frame_h = plot_area.dim_in_pixel().1 as i32 - taken as i32;
                (pad_w, pad_h) = aspect_padding(&x_axis, &y_axis, frame_w, frame_h);
                let (x0, fw) = (frame_x0 + (pad_w / 2) as i32, frame_w - pad_w as i32);
                vlabels = layout_vline_labels(&vlines, &x_axis, x0, fw, w as i32);
            }
            let rows = rows_of(&vlabels);
            let mut chart = ChartBuilder::on(&plot_area)
                .margin_top(margin_top + rows * VLINE_ROW_H + pad_h / 2)
                .margin_right(margin_right + pad_w - pad_w / 2)
                .margin_left(margin_left + pad_w / 2)
                .margin_bottom(margin_bottom + pad_h - pad_h / 2)
                .x_label_area_size(x_area_h)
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

            // Heat-map cells, under everything else. Each overlaps its right and upper
            // neighbours (drawn later) by a pixel, so no seams show between cells.
            if let Some((hm, _)) = &bar {
                let (ny, nx) = (hm.values.len(), hm.values[0].len());
                let edges = |(lo, hi): (f64, f64), n: usize, log: bool| {
                    (0..=n)
                        .map(move |i| lo + (hi - lo) * i as f64 / n as f64)
                        .map(move |v| if log { v.log10() } else { v })
                };
                let px: Vec<i32> = edges(hm.x_range, nx, log_x)
                    .map(|x| chart.backend_coord(&(x, y_axis.lo)).0)
                    .collect();
                let py: Vec<i32> = edges(hm.y_range, ny, log_y)
                    .map(|y| chart.backend_coord(&(x_axis.lo, y)).1)
                    .collect();
                for (j, row) in hm.values.iter().enumerate() {
                    for (i, &v) in row.iter().enumerate() {
                        let corners = [
                            (px[i], py[j + 1] - i32::from(j + 1 < ny)),
                            (px[i + 1] + i32::from(i + 1 < nx), py[j]),
                        ];
                        root.draw(&Rectangle::new(corners, hm.color(v).filled()))
                            .map_err(render_error)?;
                    }
                }
                let frame = [(px[0], py[ny]), (px[nx], py[0])];
                root.draw(&Rectangle::new(frame, BLACK.stroke_width(1)))
                    .map_err(render_error)?;
            }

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

            // Legend column: the colour bar (label, strips, ticks, NaN swatch) above the entries.
            let (lx, mut ly0) = (8i32, 10i32);
            let line_h = LEGEND_SIZE as i32 + 9;
            let text_style = TextStyle::from((FONT, LEGEND_SIZE).into_font())
                .pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Left,
                    plotters::style::text_anchor::VPos::Center,
                ))
                .color(&BLACK);
            let note_style = text_style.color(&RGBColor(0x55, 0x55, 0x55));
            let (ox, oy) = legend_area.get_base_pixel();
            if let Some((hm, ticks)) = &bar {
                let room = (legend_w as i32 - lx - 6).max(0) as u32;
                legend_area
                    .draw(&Text::new(
                        fit_text(&hm.value_label, room, LEGEND_SIZE),
                        (lx, ly0),
                        text_style.clone(),
                    ))
                    .map_err(render_error)?;
                let (top, x1) = (ly0 + line_h, lx + BAR_W);
                let bar_h = (legend_area.dim_in_pixel().1 as i32 - top - 3 * line_h).clamp(40, 320);
                let y_at = |f: f64| top + bar_h - (bar_h as f64 * f).round() as i32;
                for k in 0..BAR_STEPS {
                    let t = -1.0 + (2 * k + 1) as f64 / BAR_STEPS as f64;
                    let upper = y_at((k + 1) as f64 / BAR_STEPS as f64) - i32::from(k + 1 < BAR_STEPS);
                    let strip = [(lx, upper), (x1, y_at(k as f64 / BAR_STEPS as f64))];
                    legend_area
                        .draw(&Rectangle::new(strip, diverging_color(t).filled()))
                        .map_err(render_error)?;
                }
                legend_area
                    .draw(&Rectangle::new([(lx, top), (x1, top + bar_h)], BLACK.stroke_width(1)))
                    .map_err(render_error)?;
                let (lo, hi) = hm.value_range;
                let tick_style = TextStyle::from((FONT, TICK_SIZE).into_font())
                    .pos(plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Left,
                        plotters::style::text_anchor::VPos::Center,
                    ))
                    .color(&BLACK);
                for &v in &ticks.major {
                    let y = y_at((v - lo) / (hi - lo));
                    legend_area
                        .draw(&PathElement::new(vec![(x1, y), (x1 + 4, y)], BLACK.stroke_width(1)))
                        .map_err(render_error)?;
                    legend_area
                        .draw(&Text::new(ticks.label(v), (x1 + 8, y), tick_style.clone()))
                        .map_err(render_error)?;
                }
                ly0 = top + bar_h + line_h;
                if has_nan {
                    let swatch = [(lx, ly0 - 6), (lx + 12, ly0 + 6)];
                    legend_area
                        .draw(&Rectangle::new(swatch, NAN_COLOR.filled()))
                        .map_err(render_error)?;
                    legend_area
                        .draw(&Text::new("NaN", (lx + 20, ly0), text_style.clone()))
                        .map_err(render_error)?;
                    ly0 += line_h;
                }
            }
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
            std::fs::create_dir_all(dir).map_err(|e| Error::io(&dir, e))?;
        }
        std::fs::write(path, svg).map_err(|e| Error::io(&path, e))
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
        assert!(matches!(
            algebraic_demo().write(&file.join("x.svg")),
            Err(Error::Io { .. })
        ));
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

    /// A kymograph-like field: a travelling wave of normalised curvature, `rows` x `cols`.
    fn kymograph(rows: usize, cols: usize) -> HeatMap {
        let values = (0..rows)
            .map(|j| {
                let s = (j as f64 + 0.5) / rows as f64;
                (0..cols)
                    .map(|i| {
                        let t = 2.0 * (i as f64 + 0.5) / cols as f64;
                        4.0 * s * (1.0 - s) * (2.0 * std::f64::consts::PI * (s - 1.5 * t)).sin()
                    })
                    .collect()
            })
            .collect();
        HeatMap {
            x_range: (0.0, 2.0),
            y_range: (0.0, 1.0),
            values,
            value_label: "kappa / max |kappa|".into(),
            value_range: (-1.0, 1.0),
        }
    }

    /// 20 filament snapshots, x in [0, 1], y in [-0.6, 0.6], on equal axes.
    fn shapes_demo() -> Chart {
        let series = (0..20)
            .map(|k| {
                let phase = k as f64 / 20.0 * 2.0 * std::f64::consts::PI;
                let pts = (0..=50)
                    .map(|i| {
                        let s = i as f64 / 50.0;
                        (s, 0.55 * s * s * (3.0 * s - phase).sin())
                    })
                    .collect();
                Series::new(format!("t = {:.2}", k as f64 / 20.0), pts).with_style(SeriesStyle::Line)
            })
            .collect();
        let mut c = line_chart("Filament shapes over one beat", "x", "y", Axes::Linear, series);
        (c.x_range, c.y_range, c.equal_aspect) = (Some((0.0, 1.0)), Some((-0.6, 0.6)), true);
        c
    }

    /// Pixel bounding box `(x0, y0, x1, y1)` of the first polyline in `color` (upper case).
    fn polyline_bbox(svg: &str, color: &str) -> (i32, i32, i32, i32) {
        let line = svg
            .split("<polyline")
            .find(|e| e.contains(&format!("stroke=\"{color}\"")))
            .unwrap();
        let pts = line.split("points=\"").nth(1).unwrap().split('"').next().unwrap();
        pts.split_whitespace()
            .map(|p| {
                let (x, y) = p.split_once(',').unwrap();
                (x.parse::<i32>().unwrap(), y.parse::<i32>().unwrap())
            })
            .fold((i32::MAX, i32::MAX, i32::MIN, i32::MIN), |b, (x, y)| {
                (b.0.min(x), b.1.min(y), b.2.max(x), b.3.max(y))
            })
    }

    #[test]
    fn diverging_color_map() {
        assert_eq!(diverging_color(-1.0), RGBColor(0x21, 0x66, 0xac));
        assert_eq!(diverging_color(0.0), WHITE);
        assert_eq!(diverging_color(1.0), RGBColor(0xb2, 0x18, 0x2b));
        // Blue below zero, red above, clamped beyond the ends, NaN grey.
        let (b, r) = (diverging_color(-0.5), diverging_color(0.5));
        assert!(b.2 > b.0 && r.0 > r.2, "{b:?} {r:?}");
        assert_eq!(diverging_color(-7.0), diverging_color(-1.0));
        assert_eq!(diverging_color(f64::INFINITY), diverging_color(1.0));
        assert_eq!(diverging_color(f64::NAN), NAN_COLOR);
        let hm = HeatMap {
            value_range: (2.0, 4.0),
            ..kymograph(1, 1)
        };
        assert_eq!(hm.color(2.0), diverging_color(-1.0));
        assert_eq!(hm.color(3.0), WHITE);
        assert_eq!(hm.color(4.0), diverging_color(1.0));
    }

    #[test]
    fn heat_map_cells_colour_bar_and_determinism() {
        let mk = || heat_map("kymo", "t", "s", kymograph(12, 30)).to_svg().unwrap();
        let svg = mk();
        assert_eq!(svg, mk());
        assert!(!svg.contains("NaN"));
        let texts = text_elements(&svg);
        for want in [
            "kymo",
            "t",
            "s",
            "kappa / max |kappa|",
            "-1.0",
            "-0.5",
            "0.0",
            "0.5",
            "1.0",
            "2.0",
        ] {
            assert!(texts.iter().any(|t| t == want), "missing {want} in {texts:?}");
        }
        // One rectangle per cell: a 12 x 30 grid has 359 more than a 1 x 1 one.
        let rects = |svg: &str| svg.matches("<rect").count();
        let one = heat_map("kymo", "t", "s", kymograph(1, 1)).to_svg().unwrap();
        assert_eq!(rects(&svg) - rects(&one), 12 * 30 - 1);
        // All-NaN grid: every cell grey, plus the legend's NaN swatch.
        let mut nan = kymograph(3, 4);
        nan.values = vec![vec![f64::NAN; 4]; 3];
        let svg = heat_map("nan", "t", "s", nan).to_svg().unwrap();
        assert_eq!(svg.matches("fill=\"#A0A0A0\"").count(), 3 * 4 + 1);
        assert!(text_elements(&svg).iter().any(|t| t == "NaN"));
        // Cells in the map's colours, row 0 at the bottom (larger pixel y).
        let mut hm = kymograph(2, 3);
        hm.values = vec![vec![-1.0, -1.0, -1.0], vec![0.0, 1.0, 1.0]];
        let svg = heat_map("ends", "t", "s", hm).to_svg().unwrap();
        let cell_y = |fill: &str| -> i32 {
            let e = svg
                .split("<rect")
                .find(|e| e.contains(&format!("fill=\"{fill}\"")))
                .unwrap();
            e.split("y=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap()
                .parse()
                .unwrap()
        };
        assert!(cell_y("#2166AC") > cell_y("#B2182B"));
        assert!(svg.contains("fill=\"#FFFFFF\""));
    }

    #[test]
    fn heat_map_bad_input_is_an_error() {
        let bad = |f: &dyn Fn(&mut HeatMap)| {
            let mut hm = kymograph(4, 5);
            f(&mut hm);
            let r = heat_map("bad", "t", "s", hm).to_svg();
            assert!(matches!(r, Err(Error::InvalidParameter { .. })), "{r:?}");
        };
        bad(&|h| h.values.clear());
        bad(&|h| h.values = vec![vec![]]);
        bad(&|h| h.values[2].pop().map(drop).unwrap());
        bad(&|h| h.x_range = (0.0, f64::NAN));
        bad(&|h| h.y_range = (f64::NEG_INFINITY, 1.0));
        bad(&|h| h.x_range = (1.0, 1.0));
        bad(&|h| h.y_range = (1.0, 0.0));
        bad(&|h| h.value_range = (1.0, 1.0));
        bad(&|h| h.value_range = (1.0, -1.0));
        bad(&|h| h.value_range = (-1.0, f64::INFINITY));
        // Non-positive extent on a log axis; a bad fixed range on a line chart.
        let mut c = heat_map("log", "t", "s", kymograph(2, 2));
        c.axes = Axes::SemiLogX;
        assert!(c.to_svg().is_err());
        let mut c = shapes_demo();
        c.y_range = Some((0.6, -0.6));
        assert!(matches!(c.to_svg(), Err(Error::InvalidParameter { .. })));
        // Infinite values are clamped to the ends, not an error.
        let mut hm = kymograph(2, 2);
        hm.values[0][0] = f64::INFINITY;
        assert!(heat_map("inf", "t", "s", hm).to_svg().is_ok());
    }

    #[test]
    fn shapes_on_fixed_ranges_with_equal_aspect() {
        let svg = shapes_demo().to_svg().unwrap();
        assert_eq!(svg, shapes_demo().to_svg().unwrap());
        let texts = text_elements(&svg);
        for want in ["t = 0.00", "t = 0.95", "-0.6", "0.6", "0.0", "1.0"] {
            assert!(texts.iter().any(|t| t == want), "missing {want} in {texts:?}");
        }
        // A unit square spans as many pixels across as up, whatever the chart size.
        for size in [(900, 600), (500, 900)] {
            let mut c = shapes_demo();
            c.size = size;
            c.series = vec![Series::new(
                "sq",
                vec![(0.0, -0.5), (1.0, -0.5), (1.0, 0.5), (0.0, 0.5)],
            )];
            let (x0, y0, x1, y1) = polyline_bbox(&c.to_svg().unwrap(), "#1F77B4");
            assert!(((x1 - x0) - (y1 - y0)).abs() <= 1, "{size:?}: {:?}", (x0, y0, x1, y1));
            c.equal_aspect = false;
            let (x0, y0, x1, y1) = polyline_bbox(&c.to_svg().unwrap(), "#1F77B4");
            assert!(((x1 - x0) - (y1 - y0)).abs() > 20, "{size:?}");
        }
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
        let mut hm = kymograph(40, 100);
        hm.values[20][50] = f64::NAN;
        heat_map("Curvature kymograph", "t / T", "s / L", hm)
            .write(Path::new("/tmp/chart_demo_heat.svg"))
            .unwrap();
        shapes_demo().write(Path::new("/tmp/chart_demo_shapes.svg")).unwrap();
    }
}
