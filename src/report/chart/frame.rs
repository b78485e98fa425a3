//! The plot frame: where it sits in the image (title above, tick labels and axis
//! titles left and below, vertical-line labels above, the legend column right), the
//! map from plot coordinates to pixels, the grid and the axes.
//!
//! Vertical lines ([`super::Chart::vlines`]) are light-grey dashes across the frame,
//! each labelled above it, in up to three rows when labels would overlap. With equal
//! aspect the frame shrinks (centred) until one unit spans as many pixels on x as on y.

use super::legend::{fit_text, text_width};
use super::svg::{Anchor, Baseline, RGBColor, Stroke, Svg, TextStyle, BLACK};
use super::ticks::AxisSpec;
use super::{AXIS_DESC_SIZE, TICK_SIZE, TITLE_SIZE};

const GRID_MAJOR: RGBColor = RGBColor(0xd8, 0xd8, 0xd8);
const GRID_MINOR: RGBColor = RGBColor(0xf0, 0xf0, 0xf0);
const VLINE_COLOR: RGBColor = RGBColor(0x99, 0x99, 0x99);
pub(super) const VLINE_DASH: &str = "6 4";
pub(super) const NOTE_COLOR: RGBColor = RGBColor(0x55, 0x55, 0x55);
/// Height of one row of vertical-line labels above the plot.
const VLINE_ROW_H: i32 = TICK_SIZE as i32 + 5;
/// At most this many rows of vertical-line labels (later ones overlap the last row).
const VLINE_MAX_ROWS: usize = 3;
/// Space (pixels) round the frame: left of the y tick area, right of the frame,
/// above the label rows, below the x axis title.
const MARGIN: (i32, i32, i32, i32) = (10, 16, 6, 8);
/// Length of a tick mark outside the frame.
const TICK_LEN: i32 = 5;

/// The frame in pixels (`y0` at the top) and its axes in plot coordinates.
pub(super) struct Frame {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
    pub x: AxisSpec,
    pub y: AxisSpec,
}

/// A vertical line's label placed above the frame.
pub(super) struct VLineLabel {
    text: String,
    /// Pixel x the text is centred on.
    center: i32,
    /// 0 = the row nearest the frame.
    row: usize,
}

/// What the frame's position depends on besides its axes.
pub(super) struct Layout<'a> {
    pub size: (u32, u32),
    pub has_title: bool,
    pub legend_w: u32,
    /// Vertical lines in plot coordinates with their labels.
    pub vlines: &'a [(f64, &'a str)],
    pub equal_aspect: bool,
}

impl Frame {
    /// Places the frame, and the vertical-line labels above it.
    pub fn layout(x: AxisSpec, y: AxisSpec, l: &Layout) -> (Frame, Vec<VLineLabel>) {
        let (w, h) = (l.size.0 as i32, l.size.1 as i32);
        let title_h = if l.has_title { TITLE_SIZE as i32 + 18 } else { 10 };
        let y_tick_w = y.major.iter().map(|&v| text_width(&y.label(v), TICK_SIZE)).max();
        let left = MARGIN.0 + y_tick_w.unwrap_or(0) as i32 + AXIS_DESC_SIZE as i32 + 22;
        let right = w - l.legend_w as i32 - MARGIN.1;
        let bottom = h - MARGIN.3 - (TICK_SIZE + AXIS_DESC_SIZE) as i32 - 24;
        let mut frame = Frame {
            x0: left,
            y0: 0,
            x1: right.max(left + 1),
            y1: bottom,
            x,
            y,
        };
        let rows = |labels: &[VLineLabel]| labels.iter().map(|l| l.row as i32 + 1).max().unwrap_or(0);
        let mut labels = frame.vline_labels(l.vlines, w);
        frame.y0 = title_h + MARGIN.2 + rows(&labels) * VLINE_ROW_H;
        // Equal aspect: shrink, centre, lay the labels out again (twice, as their rows
        // set the frame's height).
        for _ in 0..2 * usize::from(l.equal_aspect) {
            let (fw, fh) = (
                right.max(left + 1) - left,
                bottom - (title_h + MARGIN.2 + rows(&labels) * VLINE_ROW_H),
            );
            let (pad_w, pad_h) = aspect_padding(&frame.x, &frame.y, fw, fh);
            frame.x0 = left + pad_w / 2;
            frame.x1 = left + fw - (pad_w - pad_w / 2);
            labels = frame.vline_labels(l.vlines, w);
            let top = title_h + MARGIN.2 + rows(&labels) * VLINE_ROW_H;
            frame.y0 = top + pad_h / 2;
            frame.y1 = bottom - (pad_h - pad_h / 2);
        }
        frame.y1 = frame.y1.max(frame.y0 + 1);
        (frame, labels)
    }

    pub fn x_pixel(&self, x: f64) -> i32 {
        self.x.pixel(x, (self.x0, self.x1))
    }

    pub fn y_pixel(&self, y: f64) -> i32 {
        self.y.pixel(y, (self.y1, self.y0))
    }

    /// Pixel of a point in plot coordinates.
    pub fn point(&self, (x, y): (f64, f64)) -> (i32, i32) {
        (self.x_pixel(x), self.y_pixel(y))
    }

    /// Labels centred on their lines (kept inside the image), in the lowest row where
    /// they do not overlap an earlier label; lines are taken left to right.
    fn vline_labels(&self, vlines: &[(f64, &str)], image_w: i32) -> Vec<VLineLabel> {
        let mut order: Vec<usize> = (0..vlines.len()).filter(|&i| !vlines[i].1.is_empty()).collect();
        order.sort_by(|&a, &b| vlines[a].0.total_cmp(&vlines[b].0).then(a.cmp(&b)));
        let mut row_end: Vec<i32> = Vec::new();
        let mut out = Vec::new();
        for i in order {
            let (x, label) = vlines[i];
            let text = fit_text(label, ((self.x1 - self.x0) as u32 / 2).max(60), TICK_SIZE);
            let tw = text_width(&text, TICK_SIZE) as i32;
            let left = (self.x_pixel(x) - tw / 2).clamp(2, (image_w - tw - 2).max(2));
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
            out.push(VLineLabel {
                text,
                center: left + tw / 2,
                row,
            });
        }
        out
    }

    /// Grid lines (minor, then major), unless a heat map covers the frame.
    pub fn draw_grid(&self, svg: &mut Svg) {
        for (ticks, color) in [(&self.x.minor, GRID_MINOR), (&self.x.major, GRID_MAJOR)] {
            for &v in ticks {
                let px = self.x_pixel(v);
                svg.line((px, self.y1), (px, self.y0), Stroke::solid(color, 1));
            }
        }
        for (ticks, color) in [(&self.y.minor, GRID_MINOR), (&self.y.major, GRID_MAJOR)] {
            for &v in ticks {
                let py = self.y_pixel(v);
                svg.line((self.x0, py), (self.x1, py), Stroke::solid(color, 1));
            }
        }
    }

    /// The left and bottom axes, tick marks and labels, and the axis titles.
    pub fn draw_axes(&self, svg: &mut Svg, x_title: &str, y_title: &str) {
        let axis = Stroke::solid(BLACK, 1);
        svg.line((self.x0, self.y1), (self.x1, self.y1), axis);
        svg.line((self.x0, self.y1), (self.x0, self.y0), axis);
        let x_style = TextStyle::new(TICK_SIZE, Anchor::Middle, Baseline::Top);
        for &v in &self.x.major {
            let px = self.x_pixel(v);
            svg.line((px, self.y1), (px, self.y1 + TICK_LEN), axis);
            svg.text(&self.x.label(v), (px, self.y1 + TICK_LEN + 3), x_style);
        }
        let y_style = TextStyle::new(TICK_SIZE, Anchor::End, Baseline::Middle);
        let mut widest = 0;
        for &v in &self.y.major {
            let py = self.y_pixel(v);
            let label = self.y.label(v);
            widest = widest.max(text_width(&label, TICK_SIZE) as i32);
            svg.line((self.x0 - TICK_LEN, py), (self.x0, py), axis);
            svg.text(&label, (self.x0 - TICK_LEN - 3, py), y_style);
        }
        let bottom = self.y1 + TICK_LEN + 3 + TICK_SIZE as i32 + 8;
        let x_desc = TextStyle::new(AXIS_DESC_SIZE, Anchor::Middle, Baseline::Top);
        svg.text(x_title, ((self.x0 + self.x1) / 2, bottom), x_desc);
        let y_desc = TextStyle {
            vertical: true,
            ..TextStyle::new(AXIS_DESC_SIZE, Anchor::Middle, Baseline::Bottom)
        };
        svg.text(
            y_title,
            (self.x0 - TICK_LEN - 10 - widest, (self.y0 + self.y1) / 2),
            y_desc,
        );
    }

    /// Dashed grey vertical lines across the frame, their labels above it.
    pub fn draw_vlines(&self, svg: &mut Svg, vlines: &[(f64, &str)], labels: &[VLineLabel]) {
        for &(x, _) in vlines {
            let px = self.x_pixel(x);
            svg.line((px, self.y1), (px, self.y0), Stroke::dashed(VLINE_COLOR, 2, VLINE_DASH));
        }
        let style = TextStyle::new(TICK_SIZE, Anchor::Middle, Baseline::Bottom).color(NOTE_COLOR);
        for l in labels {
            let y = self.y0 - 3 - l.row as i32 * VLINE_ROW_H;
            svg.text(&l.text, (l.center, y), style);
        }
    }
}

/// Pixels `(width, height)` to take off a `w` x `h` frame so one unit of x spans as
/// many pixels as one of y (the longer side in pixels per unit shrinks).
fn aspect_padding(x: &AxisSpec, y: &AxisSpec, w: i32, h: i32) -> (i32, i32) {
    let (sx, sy) = (x.hi - x.lo, y.hi - y.lo);
    if !(sx > 0.0 && sy > 0.0 && sx.is_finite() && sy.is_finite()) || w < 2 || h < 2 {
        return (0, 0);
    }
    if sx / w as f64 >= sy / h as f64 {
        (0, (h - (sy * w as f64 / sx).round() as i32).max(0))
    } else {
        ((w - (sx * h as f64 / sy).round() as i32).max(0), 0)
    }
}
