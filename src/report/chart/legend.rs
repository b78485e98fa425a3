//! The legend column right of the frame (so it never hides data): a heat map's
//! colour bar first, then one entry per series, per reference slope, the Pareto
//! band, and notes on clamped or omitted points. Text that would not fit is
//! shortened with an ellipsis.

use super::frame::NOTE_COLOR;
use super::heatmap::{BAR_W, NAN_COLOR};
use super::series::{Marker, Prepared, MARKER_R, PARETO_OPACITY, PARETO_W, SLOPE_COLOR, SLOPE_DASH};
use super::svg::{Anchor, Baseline, Stroke, Svg, TextStyle, BLACK};
use super::ticks::{fixed_axis, AxisSpec};
use super::{Axes, Chart, LEGEND_SIZE, TICK_SIZE, ZERO_FLOOR};

/// Average glyph width of a sans-serif font as a fraction of its size
/// (DejaVu Sans / Helvetica average ~0.56 em over mixed text).
const GLYPH_WIDTH: f64 = 0.56;
/// Width of a legend entry's line or marker sample.
const SAMPLE_W: i32 = 34;
const LINE_H: i32 = LEGEND_SIZE as i32 + 11;
/// Left inset of the column.
const INSET: i32 = 8;

/// Rough width in pixels of `text` at font size `size` (sans-serif), a bit generous.
pub(super) fn text_width(text: &str, size: u32) -> u32 {
    (text.chars().count() as f64 * size as f64 * GLYPH_WIDTH).ceil() as u32
}

/// `text` shortened with an ellipsis to about `width` pixels at font size `size`.
pub(super) fn fit_text(text: &str, width: u32, size: u32) -> String {
    let max_chars = ((width as f64 / (size as f64 * GLYPH_WIDTH)).floor() as usize).max(4);
    if text.chars().count() <= max_chars {
        text.to_string()
    } else {
        let mut s: String = text.chars().take(max_chars - 1).collect();
        s.push('\u{2026}');
        s
    }
}

/// One row of the legend.
pub(super) enum Entry {
    Series(usize, String),
    Slope(String),
    Pareto,
    /// A hollow marker: exact zeros drawn at [`ZERO_FLOOR`].
    Clamped,
    /// Grey text, no sample.
    Note(String),
}

impl Entry {
    fn text(&self) -> String {
        match self {
            Entry::Series(_, l) | Entry::Slope(l) | Entry::Note(l) => l.clone(),
            Entry::Pareto => "Pareto front".into(),
            Entry::Clamped => format!("hollow: error = 0, at {ZERO_FLOOR:e}"),
        }
    }
}

/// The legend of `chart`: its entries, and the colour bar's ticks if it has a heat map.
pub(super) struct Legend {
    entries: Vec<Entry>,
    bar: Option<AxisSpec>,
}

impl Legend {
    /// `omitted_vlines`: vertical lines that could not be drawn (x <= 0 on a log axis).
    pub fn new(chart: &Chart, prepared: &Prepared, omitted_vlines: usize) -> Legend {
        let mut entries = Vec::new();
        for (i, s) in chart.series.iter().enumerate() {
            let label = if prepared.series[i].is_empty() {
                format!("{} (no data)", s.label)
            } else {
                s.label.clone()
            };
            entries.push(Entry::Series(i, label));
        }
        entries.extend(chart.slopes.iter().map(|s| Entry::Slope(s.label.clone())));
        if chart.mark_pareto {
            entries.push(Entry::Pareto);
        }
        if prepared.clamped > 0 {
            entries.push(Entry::Clamped);
        }
        if prepared.dropped > 0 {
            let what = match chart.axes {
                Axes::LogLog => "x or y not positive, or not finite",
                Axes::SemiLogY => "y negative or not finite",
                Axes::SemiLogX => "x not positive, or not finite",
                Axes::Linear => "not finite",
            };
            entries.push(Entry::Note(format!("{} point(s) omitted", prepared.dropped)));
            entries.push(Entry::Note(format!("({what})")));
        }
        if omitted_vlines > 0 {
            entries.push(Entry::Note(format!("{omitted_vlines} vertical line(s) omitted")));
        }
        let bar = chart
            .heat
            .as_ref()
            .map(|h| fixed_axis(h.value_range.0, h.value_range.1, false));
        Legend { entries, bar }
    }

    /// Column width: the widest entry or colour bar, at most 2/5 of the image.
    pub fn width(&self, chart: &Chart, image_w: u32) -> u32 {
        let entries = self
            .entries
            .iter()
            .map(|e| text_width(&e.text(), LEGEND_SIZE) + SAMPLE_W as u32 + 26)
            .max()
            .unwrap_or(0);
        let bar = match (&chart.heat, &self.bar) {
            (Some(h), Some(t)) => {
                let tick_w = t.major.iter().map(|&v| text_width(&t.label(v), TICK_SIZE)).max();
                (BAR_W as u32 + 12 + tick_w.unwrap_or(0)).max(text_width(&h.value_label, LEGEND_SIZE)) + 16
            }
            _ => 0,
        };
        entries.max(bar).min(image_w * 2 / 5)
    }

    /// Draws the column with its top-left corner at `origin`, `size` = (width, height).
    pub fn draw(&self, svg: &mut Svg, chart: &Chart, origin: (i32, i32), size: (u32, u32)) {
        let (ox, oy) = origin;
        let room = |x: i32| (size.0 as i32 - (x - ox) - 6).max(0) as u32;
        let text = TextStyle::new(LEGEND_SIZE, Anchor::Start, Baseline::Middle);
        let mut y = oy + 10;
        if let (Some(hm), Some(ticks)) = (&chart.heat, &self.bar) {
            svg.text(
                &fit_text(&hm.value_label, room(ox + INSET), LEGEND_SIZE),
                (ox + INSET, y),
                text,
            );
            let top = y + LINE_H;
            let height = (size.1 as i32 - (top - oy) - 3 * LINE_H).clamp(40, 320);
            hm.draw_bar(svg, (ox + INSET, top), height, ticks);
            y = top + height + LINE_H;
            if hm.has_nan() {
                svg.fill_rect((ox + INSET, y - 6), (ox + INSET + 12, y + 6), NAN_COLOR);
                svg.text("NaN", (ox + INSET + 20, y), text);
                y += LINE_H;
            }
        }
        for e in &self.entries {
            self.draw_entry(svg, chart, e, (ox + INSET, y), room);
            y += LINE_H;
        }
    }

    fn draw_entry(&self, svg: &mut Svg, chart: &Chart, e: &Entry, (x0, y): (i32, i32), room: impl Fn(i32) -> u32) {
        let (x1, xm) = (x0 + SAMPLE_W, x0 + SAMPLE_W / 2);
        match e {
            Entry::Series(i, _) => {
                let (color, style) = (chart.color_of(*i), chart.series[*i].style);
                if style.has_line() {
                    svg.line((x0, y), (x1, y), style.stroke(color));
                }
                if style.has_markers(2) {
                    Marker::of_series(*i).draw(svg, (xm, y), chart.marker_radius(*i), color, true);
                }
            }
            Entry::Slope(_) => svg.line((x0, y), (x1, y), Stroke::dashed(SLOPE_COLOR, 2, SLOPE_DASH)),
            Entry::Pareto => {
                let band = Stroke {
                    opacity: PARETO_OPACITY,
                    ..Stroke::solid(BLACK, PARETO_W)
                };
                svg.line((x0, y), (x1, y), band);
            }
            Entry::Clamped => Marker::Circle.draw(svg, (xm, y), MARKER_R, SLOPE_COLOR, false),
            Entry::Note(_) => {}
        }
        let style = TextStyle::new(LEGEND_SIZE, Anchor::Start, Baseline::Middle);
        let (x, style) = match e {
            Entry::Note(_) => (x0, style.color(NOTE_COLOR)),
            Entry::Clamped => (x1 + 8, style.color(NOTE_COLOR)),
            _ => (x1 + 8, style),
        };
        svg.text(&fit_text(&e.text(), room(x), LEGEND_SIZE), (x, y), style);
    }
}
