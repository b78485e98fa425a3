//! Charts of a settled beat: the filament's shapes over one period and the curvature
//! kymograph (the panels of the paper's Fig. fig_shapes).

use super::chart::{heat_map, line_chart, series_color, Axes, Chart, ColorMap, HeatMap, Series, SeriesStyle};
use crate::problem::{Error, Result};
use crate::simulate::scene::{BeatShapes, SimulationSummary};
use crate::simulate::sweeps::{ShapesScene, VccScene};
use crate::simulate::SimulationOptions;
use std::path::Path;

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
            colors: ColorMap::Diverging,
        },
    )
}

/// Writes a Fig. fig_shapes scene: `fig_shapes.json`, the frequency and amplitude
/// against `lambda omega0` (simulation beside the linear analysis), and each
/// highlight's shapes and kymograph. Returns the file names.
pub fn write_shapes_scene(scene: &ShapesScene, out: &Path) -> Result<Vec<String>> {
    let mut files = vec![write_json(out, "fig_shapes.json", scene)?];
    let sim = |f: &dyn Fn(&SimulationSummary) -> Option<f64>| -> Vec<(f64, f64)> {
        scene
            .sweep
            .iter()
            .filter_map(|p| p.simulation.as_ref().and_then(f).map(|v| (p.x, v)))
            .collect()
    };
    let lsa: Vec<(f64, f64)> = scene.sweep.iter().map(|p| (p.x, p.lsa_frequency)).collect();
    let frequency = line_chart(
        format!(
            "beta = {}, sigma/sigma0 = {}: emergent frequency",
            scene.beta, scene.sigma_over_sigma0
        ),
        "lambda omega0",
        "omega",
        Axes::Linear,
        vec![
            Series::new(resolution_label(scene), sim(&|s| s.frequency)).with_style(SeriesStyle::LineAndMarkers),
            Series::new("linear stability analysis", lsa).with_style(SeriesStyle::Line),
        ],
    );
    files.push(write_chart(out, "fig_shapes_frequency.svg", &frequency)?);
    let amplitude = line_chart(
        format!(
            "beta = {}, sigma/sigma0 = {}: tip amplitude",
            scene.beta, scene.sigma_over_sigma0
        ),
        "lambda omega0",
        "tip amplitude / L",
        Axes::Linear,
        vec![Series::new(resolution_label(scene), sim(&|s| s.tip_amplitude)).with_style(SeriesStyle::LineAndMarkers)],
    );
    files.push(write_chart(out, "fig_shapes_amplitude.svg", &amplitude)?);
    for h in &scene.highlights {
        let (Some(shapes), Some(omega)) = (&h.shapes, h.at_resolution.frequency) else {
            continue;
        };
        let title = format!("lambda omega0 = {}: omega = {omega:.1}", h.lam_w0);
        files.push(write_chart(
            out,
            &format!("fig_shapes_shapes_{}.svg", h.lam_w0),
            &shapes_chart(title.clone(), shapes),
        )?);
        let period = 2.0 * std::f64::consts::PI / omega;
        files.push(write_chart(
            out,
            &format!("fig_shapes_kymograph_{}.svg", h.lam_w0),
            &kymograph_chart(title, shapes, period),
        )?);
    }
    files.push(write_text(out, "fig_shapes.md", &shapes_markdown(scene))?);
    Ok(files)
}

fn fmt(v: Option<f64>, decimals: usize) -> String {
    v.map_or("-".into(), |v| format!("{v:.decimals$}"))
}

/// The scene as a page: the sweep table, the highlights (at the sweep's resolution,
/// extrapolated, at the SI's defaults) and the charts.
fn shapes_markdown(scene: &ShapesScene) -> String {
    let mut m = format!(
        "# Fig. fig_shapes: beta = {}, sigma/sigma0 = {}\n\nGenerated by `follower sweep-sim shapes` \
         ({}); the numbers are in fig_shapes.json.\n\n\
         | lambda omega0 | linear omega | simulated omega | sim/linear - 1 | tip amplitude | max curvature | settled |\n\
         |---:|---:|---:|---:|---:|---:|---|\n",
        scene.beta,
        scene.sigma_over_sigma0,
        resolution_label(scene)
    );
    for p in &scene.sweep {
        let s = p.simulation.as_ref();
        let w = s.and_then(|s| s.frequency);
        m += &format!(
            "| {} | {:.3} | {} | {} | {} | {} | {} |\n",
            p.x,
            p.lsa_frequency,
            fmt(w, 3),
            fmt(w.map(|w| w / p.lsa_frequency - 1.0), 4),
            fmt(s.and_then(|s| s.tip_amplitude), 4),
            fmt(s.and_then(|s| s.max_curvature), 4),
            s.map_or(p.note.clone().unwrap_or_default(), |s| s.settled.to_string())
        );
    }
    m += "\n![frequency](fig_shapes_frequency.svg)\n\n![tip amplitude](fig_shapes_amplitude.svg)\n\n\
          ## Highlights: peak curvature (paper: 3.01, 1.15, 3.56)\n\n\
          | lambda omega0 | at the sweep's resolution | extrapolated (grid, penalty corrections) | SI defaults: geometric / SI discrete form |\n\
          |---:|---:|---:|---:|\n";
    for h in &scene.highlights {
        let e = h.extrapolated.as_ref().and_then(|e| e.get("max_curvature"));
        let si = h.at_si_defaults.as_ref();
        m += &format!(
            "| {} | {} | {} | {} / {} |\n",
            h.lam_w0,
            fmt(h.at_resolution.max_curvature, 4),
            e.map_or("-".into(), |(v, g, k)| format!("{v:.4} ({g:+.4}, {k:+.4})")),
            fmt(si.and_then(|s| s.max_curvature), 4),
            fmt(si.and_then(|s| s.max_curvature_si), 4)
        );
    }
    for h in &scene.highlights {
        m += &format!(
            "\n### lambda omega0 = {}\n\n![shapes](fig_shapes_shapes_{}.svg)\n\n![kymograph](fig_shapes_kymograph_{}.svg)\n",
            h.lam_w0, h.lam_w0, h.lam_w0
        );
    }
    m
}

/// Writes a Fig. fig_vcc scene: `fig_vcc.json`, the frequency ratio against the total
/// viscosity (panel a, with the Newtonian `1/viscosity`) and `omega_ve/omega_N` against
/// `De` (panel b), simulation beside the linear analysis (SI Fig. fig_vcc_simlsa).
pub fn write_vcc_scene(scene: &VccScene, out: &Path) -> Result<Vec<String>> {
    let mut files = vec![write_json(out, "fig_vcc.json", scene)?];
    let pts = |f: &dyn Fn(&crate::simulate::sweeps::VccPoint) -> Option<(f64, f64)>| -> Vec<(f64, f64)> {
        scene.points.iter().filter_map(f).collect()
    };
    let label = resolution_label_of(&scene.options, scene.periods);
    let viscosity = line_chart(
        format!(
            "sigma/sigma0 = {}, k_b/L^4 = {}: frequency against viscosity",
            scene.sigma_over_sigma0, scene.kb_over_l4
        ),
        "total viscosity (mPa s, mu_s = 1 assumed)",
        "omega(c) / omega(0)",
        Axes::Linear,
        vec![
            Series::new(
                label.clone(),
                pts(&|p| p.omega_ratio.map(|r| (p.lsa.total_viscosity, r))),
            )
            .with_style(SeriesStyle::LineAndMarkers),
            Series::new(
                "linear stability analysis",
                pts(&|p| Some((p.lsa.total_viscosity, p.lsa.omega_ratio))),
            )
            .with_style(SeriesStyle::Line),
            Series::new(
                "Newtonian, 1/viscosity",
                pts(&|p| Some((p.lsa.total_viscosity, p.lsa.newtonian_ratio))),
            )
            .with_style(SeriesStyle::Line),
        ],
    );
    files.push(write_chart(out, "fig_vcc_viscosity.svg", &viscosity)?);
    let de = line_chart(
        format!(
            "sigma/sigma0 = {}, k_b/L^4 = {}: against Newtonian",
            scene.sigma_over_sigma0, scene.kb_over_l4
        ),
        "De = lambda omega_ve",
        "omega_ve / omega_N",
        Axes::Linear,
        vec![
            Series::new(label, pts(&|p| p.de.zip(p.ve_over_newtonian))).with_style(SeriesStyle::LineAndMarkers),
            Series::new(
                "linear stability analysis",
                pts(&|p| Some((p.lsa.de, p.lsa.ve_over_newtonian))),
            )
            .with_style(SeriesStyle::Line),
        ],
    );
    files.push(write_chart(out, "fig_vcc_de.svg", &de)?);
    files.push(write_text(out, "fig_vcc.md", &vcc_markdown(scene))?);
    Ok(files)
}

fn vcc_markdown(scene: &VccScene) -> String {
    let mut m = format!(
        "# Fig. fig_vcc and SI Fig. fig_vcc_simlsa: sigma/sigma0 = {}, k_b/L^4 = {}\n\nGenerated by `follower sweep-sim \
         vcc` ({}); concentration model of SI Sec. B with mu_s = 1 mPa s assumed; the numbers are in fig_vcc.json.\n\n\
         | c (ppm) | total viscosity | beta | lambda omega0 | omega(c)/omega(0) sim / linear | omega_VE/omega_N sim / linear | De sim / linear |\n\
         |---:|---:|---:|---:|---:|---:|---:|\n",
        scene.sigma_over_sigma0,
        scene.kb_over_l4,
        resolution_label_of(&scene.options, scene.periods)
    );
    let omega0 = crate::viscoelastic::ViscousCritical::from_references().map_or(f64::NAN, |c| c.omega0);
    for p in &scene.points {
        m += &format!(
            "| {} | {:.3} | {:.4} | {:.4} | {} / {:.4} | {} / {:.4} | {} / {:.3} |\n",
            p.run.x,
            p.lsa.total_viscosity,
            p.run.beta,
            p.run.lam * omega0,
            fmt(p.omega_ratio, 4),
            p.lsa.omega_ratio,
            fmt(p.ve_over_newtonian, 4),
            p.lsa.ve_over_newtonian,
            fmt(p.de, 3),
            p.lsa.de
        );
    }
    m + "\n![against viscosity](fig_vcc_viscosity.svg)\n\n![against De](fig_vcc_de.svg)\n"
}

fn resolution_label(scene: &ShapesScene) -> String {
    resolution_label_of(&scene.options, scene.periods)
}

fn resolution_label_of(o: &SimulationOptions, periods: usize) -> String {
    format!(
        "simulation (N_s = {}, dt = {:e}, k_s = {:e}, {:?}, {periods} periods)",
        o.ns, o.dt, o.ks, o.scheme
    )
}

fn write_json(out: &Path, name: &str, value: &impl serde::Serialize) -> Result<String> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let text = serde_json::to_string_pretty(value).map_err(|e| Error::data(name, e))?;
    let path = out.join(name);
    std::fs::write(&path, text + "\n").map_err(|e| Error::io(&path, e))?;
    Ok(name.to_string())
}

fn write_text(out: &Path, name: &str, text: &str) -> Result<String> {
    let path = out.join(name);
    std::fs::write(&path, text).map_err(|e| Error::io(&path, e))?;
    Ok(name.to_string())
}

fn write_chart(out: &Path, name: &str, chart: &Chart) -> Result<String> {
    chart.write(&out.join(name))?;
    Ok(name.to_string())
}
