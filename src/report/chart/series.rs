//! The data drawn in the frame: points in plot coordinates, lines and markers,
//! reference slopes and the Pareto band.
//!
//! - **Zeros and bad values.** On a log y axis an error of exactly `0` (the roundoff
//!   floor) is *clamped* to [`ZERO_FLOOR`] and drawn with a hollow marker; negative or
//!   non-finite values (and, on a log x axis, non-positive x) are *dropped*, and the
//!   legend says how many. On a linear axis every finite value is kept.
//! - **Reference slopes** are dashed dark-grey lines, each anchored on the series
//!   whose observed rate (least-squares fit of its unclamped points,
//!   [`crate::stats::line_fit`]) is closest to it: it passes a factor [`SLOPE_OFFSET`]
//!   above that series' first point (the one of smallest x) and runs to the series'
//!   last x, clipped to the frame.

use super::frame::Frame;
use super::svg::{RGBColor, Stroke, Svg, BLACK, WHITE};
use super::ticks::AxisSpec;
use super::{Axes, Chart, SeriesStyle, SLOPE_OFFSET, ZERO_FLOOR};

/// Marker radius in pixels (marker-only series: one more).
pub(super) const MARKER_R: i32 = 4;
pub(super) const SLOPE_COLOR: RGBColor = RGBColor(0x44, 0x44, 0x44);
pub(super) const SLOPE_DASH: &str = "9 6";
/// The Pareto band: black at this opacity, this wide.
pub(super) const PARETO_OPACITY: f64 = 0.16;
pub(super) const PARETO_W: u32 = 10;

/// A point in plot coordinates (log10 where the axis is logarithmic).
#[derive(Debug, Clone, Copy)]
pub(super) struct PlotPoint {
    pub x: f64,
    pub y: f64,
    /// An exact zero clamped to [`ZERO_FLOOR`].
    pub clamped: bool,
}

/// Every series' drawable points, and how many were clamped or dropped.
pub(super) struct Prepared {
    pub series: Vec<Vec<PlotPoint>>,
    pub clamped: usize,
    pub dropped: usize,
}

/// `v` in plot coordinates on a log or linear axis (`None`: not drawable there).
pub(super) fn to_plot(v: f64, log: bool) -> Option<f64> {
    if log {
        (v.is_finite() && v > 0.0).then(|| v.log10())
    } else {
        v.is_finite().then_some(v)
    }
}

pub(super) fn prepare(chart: &Chart) -> Prepared {
    let (log_x, log_y) = (chart.axes.log_x(), chart.axes.log_y());
    let (mut clamped, mut dropped) = (0, 0);
    let series = chart
        .series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .filter_map(|&(x, y)| {
                    let py = if log_y && y == 0.0 {
                        Some((ZERO_FLOOR.log10(), true))
                    } else {
                        to_plot(y, log_y).map(|y| (y, false))
                    };
                    match (to_plot(x, log_x), py) {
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

/// Least-squares slope of y against x over the unclamped points; `None` with fewer
/// than two distinct x.
fn ls_slope(points: &[PlotPoint]) -> Option<f64> {
    let (xs, ys): (Vec<f64>, Vec<f64>) = points.iter().filter(|p| !p.clamped).map(|p| (p.x, p.y)).unzip();
    crate::stats::line_fit(&xs, &ys).map(|f| f.slope)
}

/// A reference line in plot coordinates, `y = y0 - rate (x - x0)` for x in
/// `[x0, x1]`, before clipping.
pub(super) struct GuideLine {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub rate: f64,
}

/// Rate of a reference slope in plot coordinates (`None`: invalid order, or no
/// log y axis): `order` itself on log-log, `log10(rho)` on semi-log y.
pub(super) fn slope_rate(axes: Axes, order: f64) -> Option<f64> {
    match axes {
        Axes::LogLog => order.is_finite().then_some(order),
        Axes::SemiLogY => (order.is_finite() && order > 0.0).then(|| order.log10()),
        Axes::SemiLogX | Axes::Linear => None,
    }
}

pub(super) fn guide_line(rate: f64, prepared: &Prepared) -> Option<GuideLine> {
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
    let unclamped: Vec<&PlotPoint> = s.iter().filter(|p| !p.clamped).collect();
    let pts = if unclamped.is_empty() {
        s.iter().collect()
    } else {
        unclamped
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

/// Marker shapes, cycled by series index so lines stay distinguishable in grey.
#[derive(Clone, Copy)]
pub(super) enum Marker {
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

impl Marker {
    pub fn of_series(i: usize) -> Marker {
        MARKERS[i % MARKERS.len()]
    }

    /// Filled in `color`, or hollow (white inside, `color` outline).
    pub fn draw(self, svg: &mut Svg, (cx, cy): (i32, i32), r: i32, color: RGBColor, filled: bool) {
        let (fill, stroke) = if filled {
            (color, None)
        } else {
            (WHITE, Some(Stroke::solid(color, 2)))
        };
        let polygon = match self {
            Marker::Circle => return svg.circle((cx, cy), r, Some(fill), stroke),
            Marker::Square => vec![(cx - r, cy - r), (cx + r, cy - r), (cx + r, cy + r), (cx - r, cy + r)],
            Marker::Triangle => vec![(cx, cy - r - 1), (cx + r + 1, cy + r), (cx - r - 1, cy + r)],
            Marker::InvTriangle => vec![(cx, cy + r + 1), (cx + r + 1, cy - r), (cx - r - 1, cy - r)],
            Marker::Diamond => vec![(cx, cy - r - 1), (cx + r + 1, cy), (cx, cy + r + 1), (cx - r - 1, cy)],
        };
        svg.polygon(&polygon, Some(fill), stroke);
    }
}

impl Chart {
    /// Marker radius of series `i`: highlight points (marker-only) a little larger.
    pub(super) fn marker_radius(&self, i: usize) -> i32 {
        if self.series[i].style == SeriesStyle::Markers {
            MARKER_R + 1
        } else {
            MARKER_R
        }
    }

    /// Colour of series `i`: its override, else the palette's.
    pub(super) fn color_of(&self, i: usize) -> RGBColor {
        self.series[i].color.unwrap_or_else(|| super::series_color(i))
    }

    /// The Pareto band of all points, under the series.
    pub(super) fn draw_pareto(&self, svg: &mut Svg, frame: &Frame, prepared: &Prepared) {
        let pts: Vec<(f64, f64)> = prepared.series.iter().flatten().map(|p| (p.x, p.y)).collect();
        let front: Vec<(i32, i32)> = pareto_front(&pts).into_iter().map(|i| frame.point(pts[i])).collect();
        if front.len() >= 2 {
            let band = Stroke {
                opacity: PARETO_OPACITY,
                ..Stroke::solid(BLACK, PARETO_W)
            };
            svg.polyline(&front, band);
        } else if let Some(&p) = front.first() {
            svg.shade_circle(p, 9, BLACK, PARETO_OPACITY);
        }
    }

    /// The reference slopes, dashed.
    pub(super) fn draw_slopes(&self, svg: &mut Svg, frame: &Frame, prepared: &Prepared) {
        for s in &self.slopes {
            let Some(rate) = slope_rate(self.axes, s.order) else {
                continue;
            };
            if let Some(seg) = guide_line(rate, prepared).and_then(|g| clip_guide(&g, &frame.x, &frame.y)) {
                let stroke = Stroke::dashed(SLOPE_COLOR, 2, SLOPE_DASH);
                svg.polyline(&[frame.point(seg[0]), frame.point(seg[1])], stroke);
            }
        }
    }

    /// Every series' line, then every marker on top.
    pub(super) fn draw_series(&self, svg: &mut Svg, frame: &Frame, prepared: &Prepared) {
        for (i, pts) in prepared.series.iter().enumerate() {
            let style = self.series[i].style;
            if pts.len() >= 2 && style.has_line() {
                let pixels: Vec<(i32, i32)> = pts.iter().map(|p| frame.point((p.x, p.y))).collect();
                svg.polyline(&pixels, style.stroke(self.color_of(i)));
            }
        }
        for (i, pts) in prepared.series.iter().enumerate() {
            if !self.series[i].style.has_markers(pts.len()) {
                continue;
            }
            let (m, r, color) = (Marker::of_series(i), self.marker_radius(i), self.color_of(i));
            for p in pts {
                m.draw(svg, frame.point((p.x, p.y)), r, color, !p.clamped);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::algebraic_demo;
    use super::*;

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
}
