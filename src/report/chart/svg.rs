//! The SVG document: the few elements the charts draw, written directly.
//!
//! Coordinates are whole pixels (the charts round once, when mapping data to the
//! frame), colours upper-case hex, numbers printed by Rust's shortest round-trip
//! form: the same drawing calls give the same bytes. Dashes are the SVG
//! `stroke-dasharray` attribute; text is `<text>` in a generic font family, so no
//! font library is involved and a viewer's own sans-serif is used.

use std::fmt::Write as _;

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct RGBColor(pub u8, pub u8, pub u8);

/// `#ffffff`.
pub const WHITE: RGBColor = RGBColor(0xff, 0xff, 0xff);
/// `#000000`.
pub const BLACK: RGBColor = RGBColor(0, 0, 0);

impl std::fmt::Display for RGBColor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "#{:02X}{:02X}{:02X}", self.0, self.1, self.2)
    }
}

/// How a line is stroked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Stroke {
    pub color: RGBColor,
    pub width: u32,
    /// Below 1: translucent (the Pareto band).
    pub opacity: f64,
    /// `stroke-dasharray`, e.g. `"9 6"`.
    pub dash: Option<&'static str>,
}

impl Stroke {
    pub fn solid(color: RGBColor, width: u32) -> Self {
        Stroke {
            color,
            width,
            opacity: 1.0,
            dash: None,
        }
    }

    pub fn dashed(color: RGBColor, width: u32, dash: &'static str) -> Self {
        Stroke {
            dash: Some(dash),
            ..Stroke::solid(color, width)
        }
    }

    fn attributes(&self) -> String {
        let mut a = format!("stroke=\"{}\" stroke-width=\"{}\"", self.color, self.width);
        if self.opacity < 1.0 {
            let _ = write!(a, " stroke-opacity=\"{}\"", self.opacity);
        }
        if let Some(d) = self.dash {
            let _ = write!(a, " stroke-dasharray=\"{d}\"");
        }
        a
    }
}

/// Horizontal placement of text relative to its point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Anchor {
    Start,
    Middle,
    End,
}

/// Vertical placement of text relative to its point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Baseline {
    /// The point is the top of the capitals.
    Top,
    /// The point is the middle of the lower-case letters.
    Middle,
    /// The point is the baseline.
    Bottom,
}

/// A text element's font size, colour and placement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct TextStyle {
    pub size: u32,
    pub color: RGBColor,
    pub anchor: Anchor,
    pub baseline: Baseline,
    /// Turned 90 degrees counter-clockwise about its point (a y axis title).
    pub vertical: bool,
}

impl TextStyle {
    pub fn new(size: u32, anchor: Anchor, baseline: Baseline) -> Self {
        TextStyle {
            size,
            color: BLACK,
            anchor,
            baseline,
            vertical: false,
        }
    }

    pub fn color(self, color: RGBColor) -> Self {
        TextStyle { color, ..self }
    }
}

/// An SVG document being written.
pub(super) struct Svg {
    out: String,
}

fn points_attr(points: &[(i32, i32)]) -> String {
    let mut s = String::new();
    for (k, (x, y)) in points.iter().enumerate() {
        let _ = write!(s, "{}{x},{y}", if k == 0 { "" } else { " " });
    }
    s
}

/// `text` with the XML special characters escaped.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

impl Svg {
    /// A `w` x `h` document on a white background.
    pub fn new(w: u32, h: u32) -> Self {
        let mut svg = Svg {
            out: format!(
                "<svg width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" xmlns=\"http://www.w3.org/2000/svg\" \
                 font-family=\"sans-serif\">\n"
            ),
        };
        svg.fill_rect((0, 0), (w as i32, h as i32), WHITE);
        svg
    }

    /// A filled rectangle between two corners (in any order).
    pub fn fill_rect(&mut self, a: (i32, i32), b: (i32, i32), fill: RGBColor) {
        let (x, y) = (a.0.min(b.0), a.1.min(b.1));
        let (w, h) = ((a.0 - b.0).abs(), (a.1 - b.1).abs());
        let _ = writeln!(
            self.out,
            "<rect x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\" fill=\"{fill}\"/>"
        );
    }

    /// A rectangle's outline.
    pub fn stroke_rect(&mut self, a: (i32, i32), b: (i32, i32), stroke: Stroke) {
        let (x, y) = (a.0.min(b.0), a.1.min(b.1));
        let (w, h) = ((a.0 - b.0).abs(), (a.1 - b.1).abs());
        let _ = writeln!(
            self.out,
            "<rect x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\" fill=\"none\" {}/>",
            stroke.attributes()
        );
    }

    /// A straight segment.
    pub fn line(&mut self, a: (i32, i32), b: (i32, i32), stroke: Stroke) {
        let _ = writeln!(
            self.out,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" {}/>",
            a.0,
            a.1,
            b.0,
            b.1,
            stroke.attributes()
        );
    }

    /// An open path through `points`, round joins.
    pub fn polyline(&mut self, points: &[(i32, i32)], stroke: Stroke) {
        let _ = writeln!(
            self.out,
            "<polyline points=\"{}\" fill=\"none\" {} stroke-linejoin=\"round\" stroke-linecap=\"round\"/>",
            points_attr(points),
            stroke.attributes()
        );
    }

    /// A closed polygon, filled and/or outlined.
    pub fn polygon(&mut self, points: &[(i32, i32)], fill: Option<RGBColor>, stroke: Option<Stroke>) {
        let _ = writeln!(
            self.out,
            "<polygon points=\"{}\" {}/>",
            points_attr(points),
            paint(fill, stroke)
        );
    }

    /// A circle, filled and/or outlined; `opacity` below 1 makes the fill translucent.
    pub fn circle(&mut self, c: (i32, i32), r: i32, fill: Option<RGBColor>, stroke: Option<Stroke>) {
        let _ = writeln!(
            self.out,
            "<circle cx=\"{}\" cy=\"{}\" r=\"{r}\" {}/>",
            c.0,
            c.1,
            paint(fill, stroke)
        );
    }

    /// A translucent filled circle (a one-point Pareto front).
    pub fn shade_circle(&mut self, c: (i32, i32), r: i32, color: RGBColor, opacity: f64) {
        let _ = writeln!(
            self.out,
            "<circle cx=\"{}\" cy=\"{}\" r=\"{r}\" fill=\"{color}\" fill-opacity=\"{opacity}\"/>",
            c.0, c.1
        );
    }

    /// One line of text at `at`.
    pub fn text(&mut self, text: &str, at: (i32, i32), style: TextStyle) {
        let anchor = match style.anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        let dy = match style.baseline {
            Baseline::Top => " dy=\"0.76em\"",
            Baseline::Middle => " dy=\"0.35em\"",
            Baseline::Bottom => "",
        };
        let rotate = if style.vertical {
            format!(" transform=\"rotate(-90 {} {})\"", at.0, at.1)
        } else {
            String::new()
        };
        let _ = writeln!(
            self.out,
            "<text x=\"{}\" y=\"{}\"{dy} text-anchor=\"{anchor}\" font-size=\"{}\" fill=\"{}\"{rotate}>{}</text>",
            at.0,
            at.1,
            style.size,
            style.color,
            escape(text)
        );
    }

    /// The finished document.
    pub fn finish(mut self) -> String {
        self.out.push_str("</svg>\n");
        self.out
    }
}

fn paint(fill: Option<RGBColor>, stroke: Option<Stroke>) -> String {
    let fill = fill.map_or("fill=\"none\"".to_string(), |c| format!("fill=\"{c}\""));
    match stroke {
        Some(s) => format!("{fill} {}", s.attributes()),
        None => fill,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elements_are_escaped_and_closed() {
        let mut svg = Svg::new(10, 20);
        svg.text("a < b & c", (1, 2), TextStyle::new(12, Anchor::Middle, Baseline::Top));
        svg.polyline(&[(0, 0), (3, 4)], Stroke::dashed(RGBColor(0x44, 0x44, 0x44), 2, "9 6"));
        let s = svg.finish();
        assert!(s.starts_with("<svg width=\"10\" height=\"20\""));
        assert!(s.contains(">a &lt; b &amp; c</text>"), "{s}");
        assert!(s.contains("points=\"0,0 3,4\""), "{s}");
        assert!(
            s.contains("stroke=\"#444444\" stroke-width=\"2\" stroke-dasharray=\"9 6\""),
            "{s}"
        );
        assert!(s.ends_with("</svg>\n"));
    }
}
