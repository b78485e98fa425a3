//! SVG charts: convergence studies, work-precision diagrams, curves and heat maps.
//!
//! A [`Chart`] renders to a self-contained SVG string ([`Chart::to_svg`]) written
//! directly (`svg`): text is `<text>` elements, so no font library is needed, and
//! the output is byte-identical for identical input (no timestamps, no randomness,
//! no hash-map iteration order). The parts:
//! - `ticks`: axis ranges and tick labels (log decades, 1-2-5 linear steps);
//! - `frame`: the frame's place in the image, the grid, axes and vertical lines;
//! - `series`: lines, markers, reference slopes, the Pareto front;
//! - `legend`: the legend column right of the frame;
//! - `heatmap`: colour fields and their colour bar.
//!
//! Conventions:
//! - **Axes** ([`Axes`]): log-log, semi-log in y or in x, or linear.
//! - **Colours** come from a fixed palette (Tableau 10, as in matplotlib) by series
//!   index, cycling after ten; marker shapes cycle too, so lines stay distinguishable
//!   in grey scale. [`Series::with_color`] overrides the palette colour.
//! - **Reference slopes** ([`ReferenceSlope`]): on [`Axes::LogLog`] a slope of
//!   `order` p is `e ∝ x^-p`; on [`Axes::SemiLogY`] `order` is the base `rho` of
//!   `e ∝ rho^-x`. They need a log y axis: on [`Axes::SemiLogX`] / [`Axes::Linear`]
//!   they are an error.
//! - **Series styles** ([`SeriesStyle`]): line with markers (default), line only,
//!   dashed line, or markers only (highlighted points, drawn a little larger, on top of every
//!   line).
//! - Points of a series are connected in the order given (for a work-precision
//!   diagram: the order of the resolutions, not sorted by time).
//! - **Fixed ranges** ([`Chart::x_range`], [`Chart::y_range`]) replace the fitted ones
//!   exactly; [`Chart::equal_aspect`] shrinks the frame so x and y units match
//!   (undistorted filament shapes).
//! - **Zeros and bad values**: on a log y axis an exact `0` (the roundoff floor) is
//!   drawn hollow at [`ZERO_FLOOR`]; points a log axis cannot show, and non-finite
//!   ones, are left out, and the legend says how many.
//! - **Heat maps** ([`heat_map`], [`HeatMap`]): cells uniform in the axes' scale under
//!   everything else, [`ColorMap::Diverging`] (RdBu, white at the middle of the value
//!   range) or [`ColorMap::Sequential`] (viridis), NaN cells grey ([`NAN_COLOR`]).
//! - **Categorical axes** ([`Chart::x_categories`], [`Chart::y_categories`]): named unit
//!   cells `[i, i + 1]` labelled at their middles, for a heat map over an uneven grid.

mod frame;
mod heatmap;
mod legend;
mod series;
mod svg;
mod ticks;

use std::path::Path;

use crate::problem::{Error, Result};
use frame::{Frame, Layout};
use legend::Legend;
use series::{prepare, slope_rate, to_plot};
use ticks::{categorical_axis, fixed_axis, linear_axis, log_axis, AxisSpec};

pub use heatmap::{diverging_color, sequential_color, ColorMap, HeatMap, NAN_COLOR};
pub use series::pareto_front;
pub use svg::{RGBColor, BLACK, WHITE};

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

/// Font sizes in pixels.
const TITLE_SIZE: u32 = 18;
const AXIS_DESC_SIZE: u32 = 14;
const TICK_SIZE: u32 = 11;
const LEGEND_SIZE: u32 = 12;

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
    /// A dashed line, no markers: a guide level (e.g. a fixed force over a field).
    DashedLine,
}

impl SeriesStyle {
    /// Whether the points are joined by a line.
    fn has_line(self) -> bool {
        self != SeriesStyle::Markers
    }

    /// Whether markers are drawn (a line-only series of one point still gets one).
    fn has_markers(self, points: usize) -> bool {
        matches!(self, SeriesStyle::Markers | SeriesStyle::LineAndMarkers) || points < 2
    }

    /// The line's stroke in `color`.
    fn stroke(self, color: RGBColor) -> svg::Stroke {
        match self {
            SeriesStyle::DashedLine => svg::Stroke::dashed(color, 2, "6 4"),
            _ => svg::Stroke::solid(color, 2),
        }
    }
}

/// One method (or curve, or set of highlighted points).
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The legend entry.
    pub label: String,
    /// The `(x, y)` points in data units, in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Line, markers or both.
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

    /// The same series drawn in `style`.
    pub fn with_style(mut self, style: SeriesStyle) -> Self {
        self.style = style;
        self
    }

    /// The same series in `color` instead of its palette colour.
    pub fn with_color(mut self, color: RGBColor) -> Self {
        self.color = Some(color);
        self
    }
}

/// A dashed guide line: `e ∝ x^-order` on [`Axes::LogLog`], `e ∝ order^-x`
/// (`order` = rho) on [`Axes::SemiLogY`]. Anchoring: see the module docs.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceSlope {
    /// The exponent (algebraic, `x^-order`) or the base `rho` (geometric, `rho^-x`).
    pub order: f64,
    /// The legend entry.
    pub label: String,
}

impl ReferenceSlope {
    /// A guide of this `order`, labelled `label`.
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

/// A chart, rendered by [`Chart::to_svg`]: `Chart::default()` with its fields set.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// The x axis' label (with its units).
    pub x_label: String,
    /// The y axis' label (with its units).
    pub y_label: String,
    /// Linear or logarithmic axes.
    pub axes: Axes,
    /// The data, coloured by index ([`series_color`]).
    pub series: Vec<Series>,
    /// Dashed guide slopes, anchored as in the module docs.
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
    /// Fixed y range, as `x_range`.
    pub y_range: Option<(f64, f64)>,
    /// One unit spans as many pixels on x as on y (in plot coordinates), the frame
    /// shrunk and centred to fit: undistorted shapes.
    pub equal_aspect: bool,
    /// A colour field drawn under everything else, its colour bar atop the legend.
    pub heat: Option<HeatMap>,
    /// Categorical axes (non-empty: linear axes over `[0, len]`, category `i` labelling
    /// the unit cell `[i, i + 1]`, e.g. a heat map over an uneven grid of parameters).
    pub x_categories: Vec<String>,
    /// Categories along y, as `x_categories`.
    pub y_categories: Vec<String>,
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
            x_categories: Vec::new(),
            y_categories: Vec::new(),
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
pub(super) fn check_range(name: &'static str, (lo, hi): (f64, f64), log: bool) -> Result<()> {
    if lo.is_finite() && hi.is_finite() && lo < hi && (!log || lo > 0.0) {
        return Ok(());
    }
    Err(Error::InvalidParameter {
        name,
        value: if lo.is_finite() { hi } else { lo },
        reason: format!("range [{lo}, {hi}] must be finite with lo < hi (and lo > 0 on a log axis)"),
    })
}

impl Chart {
    /// Render to an SVG document (deterministic: same chart, same bytes).
    pub fn to_svg(&self) -> Result<String> {
        self.check()?;
        let prepared = prepare(self);
        let vlines: Vec<(f64, &str)> = self
            .vlines
            .iter()
            .filter_map(|(x, label)| to_plot(*x, self.axes.log_x()).map(|px| (px, label.as_str())))
            .collect();
        let (x_axis, y_axis) = self.fit_axes(&prepared, &vlines);
        let legend = Legend::new(self, &prepared, self.vlines.len() - vlines.len());
        let (w, h) = (self.size.0.max(320), self.size.1.max(240));
        let legend_w = legend.width(self, w);
        let layout = Layout {
            size: (w, h),
            has_title: !self.title.is_empty(),
            legend_w,
            vlines: &vlines,
            equal_aspect: self.equal_aspect,
        };
        let (frame, vline_labels) = Frame::layout(x_axis, y_axis, &layout);

        let mut svg = svg::Svg::new(w, h);
        if !self.title.is_empty() {
            let style = svg::TextStyle::new(TITLE_SIZE, svg::Anchor::Middle, svg::Baseline::Top);
            svg.text(&self.title, (w as i32 / 2, 10), style);
        }
        match &self.heat {
            Some(hm) => hm.draw_cells(&mut svg, &frame, self.axes),
            None => frame.draw_grid(&mut svg),
        }
        frame.draw_axes(&mut svg, &self.x_label, &self.y_label);
        frame.draw_vlines(&mut svg, &vlines, &vline_labels);
        if self.mark_pareto {
            self.draw_pareto(&mut svg, &frame, &prepared);
        }
        self.draw_slopes(&mut svg, &frame, &prepared);
        self.draw_series(&mut svg, &frame, &prepared);
        let title_h = if self.title.is_empty() {
            10
        } else {
            TITLE_SIZE as i32 + 18
        };
        let origin = ((w - legend_w) as i32, title_h);
        legend.draw(&mut svg, self, origin, (legend_w, h - title_h as u32));
        Ok(svg.finish())
    }

    /// Rejects slopes without a log y axis and ranges or heat maps that cannot be drawn.
    fn check(&self) -> Result<()> {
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
        if let Some(r) = self.x_range {
            check_range("x range", r, self.axes.log_x())?;
        }
        if let Some(r) = self.y_range {
            check_range("y range", r, self.axes.log_y())?;
        }
        if let Some(hm) = &self.heat {
            hm.check(self.axes)?;
        }
        Ok(())
    }

    /// The axes: a fixed range (else the heat map's extent) exactly, without padding;
    /// otherwise fitted to the data and the vertical lines.
    fn fit_axes(&self, prepared: &series::Prepared, vlines: &[(f64, &str)]) -> (AxisSpec, AxisSpec) {
        let (log_x, log_y) = (self.axes.log_x(), self.axes.log_y());
        let all = || prepared.series.iter().flatten();
        let fixed = |(lo, hi): (f64, f64), log: bool| {
            if log {
                fixed_axis(lo.log10(), hi.log10(), true)
            } else {
                fixed_axis(lo, hi, false)
            }
        };
        let xs = || all().map(|p| p.x).chain(vlines.iter().map(|v| v.0));
        let x = if !self.x_categories.is_empty() {
            categorical_axis(&self.x_categories)
        } else if let Some(r) = self.x_range.or(self.heat.as_ref().map(|h| h.x_range)) {
            fixed(r, log_x)
        } else if log_x {
            log_axis(xs(), (0.0, 3.0))
        } else {
            linear_axis(xs(), (0.0, 100.0))
        };
        let y = if !self.y_categories.is_empty() {
            categorical_axis(&self.y_categories)
        } else if let Some(r) = self.y_range.or(self.heat.as_ref().map(|h| h.y_range)) {
            fixed(r, log_y)
        } else if log_y {
            log_axis(all().map(|p| p.y), (-16.0, 0.0))
        } else {
            linear_axis(all().map(|p| p.y), (0.0, 1.0))
        };
        (x, y)
    }

    /// Render and write to `path`, creating parent directories.
    pub fn write(&self, path: &Path) -> Result<()> {
        crate::problem::write_file(path, &self.to_svg()?)
    }
}

fn fmt_num(v: f64) -> String {
    if v == v.round() && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{}", (v * 1000.0).round() / 1000.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(super) fn algebraic_demo() -> Chart {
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

    pub(super) fn text_elements(svg: &str) -> Vec<String> {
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
    fn linear_chart_labels_print_without_float_noise() {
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
        // The same series as a line: a polyline in the plot, a line sample in the legend.
        let line = Series::new("line", pts).with_color(series_color(3));
        let svg = line_chart("m", "x", "y", Axes::Linear, vec![line]).to_svg().unwrap();
        assert_eq!(polylines_in(&svg), 1);
        let samples = svg
            .split('<')
            .filter(|e| e.starts_with("line ") && e.contains(color))
            .count();
        assert_eq!(samples, 1);
    }

    #[test]
    fn dashed_series_is_a_dashed_polyline_without_markers() {
        let guide = Series::new("level", vec![(0.0, 1.0), (1.0, 1.0), (2.0, 1.0)])
            .with_style(SeriesStyle::DashedLine)
            .with_color(series_color(3));
        let svg = line_chart("d", "x", "y", Axes::Linear, vec![guide]).to_svg().unwrap();
        let dashed = "stroke=\"#D62728\" stroke-width=\"2\" stroke-dasharray=\"6 4\"";
        // The plot's polyline and the legend's sample.
        assert_eq!(svg.matches(dashed).count(), 2, "{svg}");
        assert!(!svg.contains("<circle"), "no markers");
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
        assert_eq!(
            svg.matches("stroke=\"#999999\" stroke-width=\"2\" stroke-dasharray=\"6 4\"")
                .count(),
            2
        );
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
    fn bad_fixed_range_is_an_error() {
        let mut c = shapes_demo();
        c.y_range = Some((0.6, -0.6));
        assert!(matches!(c.to_svg(), Err(Error::InvalidParameter { .. })));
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
        let mut hm = super::heatmap::tests::kymograph(40, 100);
        hm.values[20][50] = f64::NAN;
        heat_map("Curvature kymograph", "t / T", "s / L", hm)
            .write(Path::new("/tmp/chart_demo_heat.svg"))
            .unwrap();
        shapes_demo().write(Path::new("/tmp/chart_demo_shapes.svg")).unwrap();
    }
}
