//! Charts of a settled beat: the filament's shapes over one period and the curvature
//! kymograph (the panels of the paper's Fig. fig_shapes).

use super::chart::{heat_map, line_chart, series_color, Axes, Chart, HeatMap, Series, SeriesStyle};
use crate::simulate::scene::BeatShapes;

/// The snapshots, undistorted (equal aspect), coloured by phase.
pub fn shapes_chart(title: impl Into<String>, shapes: &BeatShapes) -> Chart {
    let series: Vec<Series> = shapes
        .snapshots
        .iter()
        .enumerate()
        .map(|(k, (phase, nodes))| {
            Series::new(
                format!("t/T = {phase:.2}"),
                nodes.iter().map(|p| (p[0], p[1])).collect(),
            )
            .with_style(SeriesStyle::Line)
            .with_color(series_color(k))
        })
        .collect();
    let y_max = shapes
        .snapshots
        .iter()
        .flat_map(|(_, n)| n.iter().map(|p| p[1].abs()))
        .fold(0.1f64, f64::max);
    let y = (10.0 * y_max).ceil() / 10.0;
    let mut chart = line_chart(title, "x / L", "y / L", Axes::Linear, series);
    chart.x_range = Some((0.0, 1.0));
    chart.y_range = Some((-y, y));
    chart.equal_aspect = true;
    chart
}

/// Curvature over the last two periods (rows: time in periods from the first row,
/// columns: arc length), normalised by its largest |value|.
pub fn kymograph_chart(title: impl Into<String>, shapes: &BeatShapes, period: f64) -> Chart {
    let t = &shapes.kymograph_times;
    let s = &shapes.kymograph_s;
    let (t0, t1) = (t.first().copied().unwrap_or(0.0), t.last().copied().unwrap_or(1.0));
    let (s0, s1) = (s.first().copied().unwrap_or(0.0), s.last().copied().unwrap_or(1.0));
    heat_map(
        title,
        "s / L",
        "t / T",
        HeatMap {
            x_range: (s0, s1),
            y_range: (0.0, (t1 - t0) / period),
            values: shapes.kymograph.clone(),
            value_label: "curvature / max |curvature|".into(),
            value_range: (-1.0, 1.0),
        },
    )
}
