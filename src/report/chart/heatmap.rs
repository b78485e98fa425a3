//! Heat maps: one filled rectangle per cell of a grid uniform in the axes' own
//! scale (in log10 of the data on a log axis), drawn under everything else, and the
//! colour bar atop the legend column. Two colour maps: diverging (ColorBrewer RdBu,
//! blue-white-red, for signed quantities such as a normalised curvature) and
//! sequential (viridis, dark to light, for a quantity with no natural centre such as
//! a frequency). NaN cells are grey ([`NAN_COLOR`]), a colour of neither map.

use super::frame::Frame;
use super::svg::{Anchor, Baseline, RGBColor, Stroke, Svg, TextStyle, BLACK};
use super::ticks::AxisSpec;
use super::{check_range, Axes, TICK_SIZE};
use crate::problem::{Error, Result};

/// ColorBrewer RdBu (reversed) ends and shoulders around a pure white centre.
const DIVERGING: [(u8, u8, u8); 5] = [
    (0x21, 0x66, 0xac),
    (0x92, 0xc5, 0xde),
    (0xff, 0xff, 0xff),
    (0xf4, 0xa5, 0x82),
    (0xb2, 0x18, 0x2b),
];
/// Viridis (matplotlib) at 0, 1/4, 1/2, 3/4, 1: perceptually uniform, readable in grey.
const SEQUENTIAL: [(u8, u8, u8); 5] = [
    (0x44, 0x01, 0x54),
    (0x3b, 0x52, 0x8b),
    (0x21, 0x91, 0x8c),
    (0x5e, 0xc9, 0x62),
    (0xfd, 0xe7, 0x25),
];
/// Heat-map cells whose value is NaN (not a colour of either map).
pub const NAN_COLOR: RGBColor = RGBColor(0xa0, 0xa0, 0xa0);
/// Colour-bar width in pixels and the number of strips it is drawn with.
pub(super) const BAR_W: i32 = 18;
const BAR_STEPS: usize = 64;

/// How values map to colours.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ColorMap {
    /// Blue at the low end of the value range, white at its midpoint, red at the high end.
    #[default]
    Diverging,
    /// Dark purple at the low end through blue and green to yellow at the high end.
    Sequential,
}

/// A colour field on a uniform grid: `values[j][i]` fills cell `i` of `values[j].len()`
/// across `x_range` and `j` of `values.len()` up `y_range` (row 0 at the bottom); the
/// cells are uniform in the axes' scale (in log10 on a log axis).
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    /// `(x_min, x_max)` spanned by the cells, in data units.
    pub x_range: (f64, f64),
    /// `(y_min, y_max)` spanned by the cells, in data units.
    pub y_range: (f64, f64),
    /// `values[j][i]`: the cell in column `i`, row `j` (row 0 at the bottom); NaN cells are grey.
    pub values: Vec<Vec<f64>>,
    /// The colour bar's label (the quantity and its units).
    pub value_label: String,
    /// Values drawn at the colour bar's ends (and, diverging, white at the midpoint;
    /// a signed quantity wants it symmetric, e.g. (-1, 1)). Values beyond are clamped.
    pub value_range: (f64, f64),
    /// Sequential or diverging colours.
    pub colors: ColorMap,
}

/// Linear interpolation in sRGB between five equally spaced stops, `s` in [0, 1].
fn interpolate(stops: &[(u8, u8, u8); 5], s: f64) -> RGBColor {
    let u = s.clamp(0.0, 1.0) * 4.0;
    let k = (u.floor() as usize).min(3);
    let (a, b, f) = (stops[k], stops[k + 1], u - k as f64);
    let mix = |p: u8, q: u8| (p as f64 + f * (q as f64 - p as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Diverging colour of `t` in [-1, 1] (clamped): blue at -1, white at 0, red at +1,
/// linear in sRGB between the ColorBrewer stops; NaN is [`NAN_COLOR`].
pub fn diverging_color(t: f64) -> RGBColor {
    if t.is_nan() {
        return NAN_COLOR;
    }
    interpolate(&DIVERGING, (t.clamp(-1.0, 1.0) + 1.0) / 2.0)
}

/// Sequential (viridis) colour of `s` in [0, 1] (clamped); NaN is [`NAN_COLOR`].
pub fn sequential_color(s: f64) -> RGBColor {
    if s.is_nan() {
        return NAN_COLOR;
    }
    interpolate(&SEQUENTIAL, s)
}

impl ColorMap {
    /// Colour at fraction `f` of the value range (0: low end, 1: high end).
    fn at(self, f: f64) -> RGBColor {
        match self {
            ColorMap::Diverging => diverging_color(2.0 * f - 1.0),
            ColorMap::Sequential => sequential_color(f),
        }
    }
}

impl HeatMap {
    /// Rejects what could not be drawn as a uniform grid on `axes`.
    pub(super) fn check(&self, axes: Axes) -> Result<()> {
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

    /// Colour of value `v` in this map's value range and colour map.
    pub(super) fn color(&self, v: f64) -> RGBColor {
        if v.is_nan() {
            return NAN_COLOR;
        }
        let (lo, hi) = self.value_range;
        self.colors.at((v - lo) / (hi - lo))
    }

    pub(super) fn has_nan(&self) -> bool {
        self.values.iter().flatten().any(|v| v.is_nan())
    }

    /// The cells, then a black frame round them. Each cell overlaps its right and
    /// upper neighbours (drawn later) by a pixel, so no seams show between cells.
    pub(super) fn draw_cells(&self, svg: &mut Svg, frame: &Frame, axes: Axes) {
        let (ny, nx) = (self.values.len(), self.values[0].len());
        let edges = |(lo, hi): (f64, f64), n: usize, log: bool| -> Vec<f64> {
            let (a, b) = if log { (lo.log10(), hi.log10()) } else { (lo, hi) };
            (0..=n).map(|i| a + (b - a) * i as f64 / n as f64).collect()
        };
        let px: Vec<i32> = edges(self.x_range, nx, axes.log_x())
            .into_iter()
            .map(|x| frame.x_pixel(x))
            .collect();
        let py: Vec<i32> = edges(self.y_range, ny, axes.log_y())
            .into_iter()
            .map(|y| frame.y_pixel(y))
            .collect();
        for (j, row) in self.values.iter().enumerate() {
            for (i, &v) in row.iter().enumerate() {
                let a = (px[i], py[j + 1] - i32::from(j + 1 < ny));
                let b = (px[i + 1] + i32::from(i + 1 < nx), py[j]);
                svg.fill_rect(a, b, self.color(v));
            }
        }
        svg.stroke_rect((px[0], py[ny]), (px[nx], py[0]), Stroke::solid(BLACK, 1));
    }

    /// The colour bar at `(x, top)`, `height` pixels tall, with ticks from `ticks`
    /// (which span exactly the value range).
    pub(super) fn draw_bar(&self, svg: &mut Svg, (x, top): (i32, i32), height: i32, ticks: &AxisSpec) {
        let x1 = x + BAR_W;
        let y_at = |f: f64| top + height - (height as f64 * f).round() as i32;
        for k in 0..BAR_STEPS {
            let f = (2 * k + 1) as f64 / (2 * BAR_STEPS) as f64;
            let upper = y_at((k + 1) as f64 / BAR_STEPS as f64) - i32::from(k + 1 < BAR_STEPS);
            svg.fill_rect((x, upper), (x1, y_at(k as f64 / BAR_STEPS as f64)), self.colors.at(f));
        }
        svg.stroke_rect((x, top), (x1, top + height), Stroke::solid(BLACK, 1));
        let (lo, hi) = self.value_range;
        let style = TextStyle::new(TICK_SIZE, Anchor::Start, Baseline::Middle);
        for &v in &ticks.major {
            let y = y_at((v - lo) / (hi - lo));
            svg.line((x1, y), (x1 + 4, y), Stroke::solid(BLACK, 1));
            svg.text(&ticks.label(v), (x1 + 8, y), style);
        }
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::super::svg::WHITE;
    use super::super::tests::text_elements;
    use super::super::{heat_map, Axes};
    use super::*;

    /// The integer attribute `name` of the first `<rect>` filled with `fill`.
    fn rect_attribute(svg: &str, fill: &str, name: &str) -> i32 {
        let rect = svg
            .split("<rect")
            .find(|e| e.contains(&format!("fill=\"{fill}\"")))
            .unwrap_or_else(|| panic!("no rect filled {fill}"));
        let value = rect
            .split(&format!(" {name}=\""))
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        value.parse().unwrap()
    }

    /// A kymograph-like field: a travelling wave of normalised curvature, `rows` x `cols`.
    pub(in super::super) fn kymograph(rows: usize, cols: usize) -> HeatMap {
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
            colors: ColorMap::Diverging,
        }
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
        let cell_y = |fill: &str| rect_attribute(&svg, fill, "y");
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
        // Non-positive extent on a log axis.
        let mut c = heat_map("log", "t", "s", kymograph(2, 2));
        c.axes = Axes::SemiLogX;
        assert!(c.to_svg().is_err());
        // Infinite values are clamped to the ends, not an error.
        let mut hm = kymograph(2, 2);
        hm.values[0][0] = f64::INFINITY;
        assert!(heat_map("inf", "t", "s", hm).to_svg().is_ok());
    }

    fn field(colors: ColorMap) -> HeatMap {
        HeatMap {
            x_range: (0.0, 1.0),
            y_range: (0.0, 1.0),
            values: vec![vec![0.0]],
            value_label: "v".into(),
            value_range: (2.0, 4.0),
            colors,
        }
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
        let hm = field(ColorMap::Diverging);
        assert_eq!(hm.color(2.0), diverging_color(-1.0));
        assert_eq!(hm.color(3.0), WHITE);
        assert_eq!(hm.color(4.0), diverging_color(1.0));
    }

    #[test]
    fn sequential_color_map_runs_dark_to_light() {
        let hm = field(ColorMap::Sequential);
        assert_eq!(hm.color(2.0), RGBColor(0x44, 0x01, 0x54));
        assert_eq!(hm.color(3.0), RGBColor(0x21, 0x91, 0x8c));
        assert_eq!(hm.color(4.0), RGBColor(0xfd, 0xe7, 0x25));
        assert_eq!(hm.color(9.0), hm.color(4.0));
        assert_eq!(hm.color(f64::NAN), NAN_COLOR);
        // Lightness (sum of channels) increases along the map.
        let light = |c: RGBColor| c.0 as u32 + c.1 as u32 + c.2 as u32;
        let ls: Vec<u32> = (0..=8).map(|k| light(sequential_color(k as f64 / 8.0))).collect();
        assert!(ls.windows(2).all(|w| w[0] < w[1]), "{ls:?}");
    }

    #[test]
    fn cells_are_uniform_in_log10_on_a_log_axis() {
        // Two columns over [1, 100] on a log x axis meet at x = 10, mid-frame.
        let hm = HeatMap {
            x_range: (1.0, 100.0),
            values: vec![vec![0.0, 1.0]],
            colors: ColorMap::Sequential,
            value_range: (0.0, 1.0),
            ..kymograph(1, 1)
        };
        let mut c = heat_map("log", "x", "y", hm.clone());
        c.axes = Axes::SemiLogX;
        let svg = c.to_svg().unwrap();
        let width = |fill: RGBColor| rect_attribute(&svg, &fill.to_string(), "width");
        let (left, right) = (width(hm.color(0.0)), width(hm.color(1.0)));
        // The left cell overlaps its neighbour by one pixel; an odd frame rounds one more.
        // (Uniform in x itself, the left cell would be a tenth of the frame.)
        assert!((left - 1 - right).abs() <= 1, "{left} {right}");
    }
}
