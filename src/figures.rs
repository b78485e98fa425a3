//! The paper's figures of Sec. 3 and 4.1, redrawn from the linear analysis
//! (`follower figures`): SVG charts, and CSV files for the colour fields the chart
//! module does not draw (Fig. fig_vbeta (b, c), Fig. secondroot (a, c)).
//!
//! Every curve is evaluated through the one viscous interpolant
//! ([`ViscousBranch`]) and the algebraic map: no re-discretisation per point.

use crate::asymptotics::Asymptotics;
use crate::problem::{Error, Result};
use crate::report::chart::{line_chart, Axes, Series, SeriesStyle};
use crate::viscoelastic::{BifurcationCurve, Fluid, ViscousBranch};
use plotters::style::RGBColor;
use std::fmt::Write as _;
use std::path::Path;

const RED: RGBColor = RGBColor(0xd6, 0x27, 0x28);

fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64)).collect()
}

fn curve_series(
    curve: &BifurcationCurve,
    label: &str,
    pick: impl Fn(&crate::viscoelastic::BifurcationPoint) -> (f64, f64),
) -> Series {
    // Points sorted by De trace the whole curve once, folds included.
    let mut pts: Vec<_> = curve.branches.iter().flatten().copied().collect();
    pts.sort_by(|a, b| a.de.total_cmp(&b.de));
    pts.dedup_by(|a, b| a.de == b.de);
    Series::new(label, pts.iter().map(pick).collect()).with_style(SeriesStyle::Line)
}

fn write_text(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|e| Error::Io(format!("{}: {e}", path.display())))
}

/// Writes every figure under `out`; returns the files written.
pub fn write_all(out: &Path) -> Result<Vec<String>> {
    std::fs::create_dir_all(out).map_err(|e| Error::Io(format!("{}: {e}", out.display())))?;
    let branch = ViscousBranch::default_branch()?;
    let asym = Asymptotics::new(branch.critical);
    let c = branch.critical;
    let mut files = Vec::new();
    let mut csvs: Vec<(String, String)> = Vec::new();
    let mut save = |name: &str, chart: crate::report::chart::Chart| -> Result<()> {
        chart.write(&out.join(name))?;
        files.push(name.to_string());
        Ok(())
    };

    // Fig. asym_sigma_freq: beta = 0.95, numerical against asymptotic, and the two
    // bifurcation points at sigma = 1.01 sigma0 (two roots De of g(De) = r(sigma)).
    let beta = 0.95;
    let curve = branch.curve(beta, 100.0, 300)?;
    let grid = log_grid(1e-2, 100.0, 200);
    let dots = branch.points_at_sigma(beta, 1.01 * c.sigma0)?;
    let sigma_asym: Vec<(f64, f64)> = grid
        .iter()
        .map(|&l| Ok((l, asym.sigma_small_polymer(beta, l)? / c.sigma0)))
        .collect::<Result<_>>()?;
    let omega_asym: Vec<(f64, f64)> = grid
        .iter()
        .map(|&l| Ok((l, asym.omega_small_polymer(beta, l)? / c.omega0)))
        .collect::<Result<_>>()?;
    save(
        "asym_sigma_freq_a.svg",
        line_chart(
            "critical force, beta = 0.95",
            "lambda omega0",
            "sigma / sigma0",
            Axes::SemiLogX,
            vec![
                curve_series(&curve, "numerical", |p| (p.lam_w0, p.sigma_over_sigma0)),
                Series::new("asymptotic (beta -> 1)", sigma_asym).with_style(SeriesStyle::Line),
                Series::new(
                    "sigma = 1.01 sigma0",
                    dots.iter().map(|p| (p.lam_w0, p.sigma_over_sigma0)).collect(),
                )
                .with_style(SeriesStyle::Markers)
                .with_color(RED),
            ],
        ),
    )?;
    save(
        "asym_sigma_freq_b.svg",
        line_chart(
            "emergent frequency, beta = 0.95",
            "lambda omega0",
            "omega / omega0",
            Axes::SemiLogX,
            vec![
                curve_series(&curve, "numerical", |p| (p.lam_w0, p.omega_over_omega0)),
                Series::new("asymptotic (beta -> 1)", omega_asym).with_style(SeriesStyle::Line),
                Series::new(
                    "sigma = 1.01 sigma0",
                    dots.iter().map(|p| (p.lam_w0, p.omega_over_omega0)).collect(),
                )
                .with_style(SeriesStyle::Markers)
                .with_color(RED),
            ],
        ),
    )?;

    // Fig. bif_loc: beta = 0.1 ... 0.9, and the beta = 0.1 inset with its folds.
    let curves: Vec<BifurcationCurve> = (1..=9)
        .map(|k| branch.curve(k as f64 / 10.0, 10.0, 300))
        .collect::<Result<_>>()?;
    let series = curves
        .iter()
        .map(|cv| {
            curve_series(cv, &format!("beta = {:.1}", cv.beta), |p| {
                (p.lam_w0, p.sigma_over_sigma0)
            })
        })
        .collect();
    save(
        "bif_loc.svg",
        line_chart(
            "bifurcation location",
            "lambda omega0",
            "sigma / sigma0",
            Axes::SemiLogX,
            series,
        ),
    )?;
    let inset = branch.curve(0.1, 1.0, 600)?;
    let mut chart = line_chart(
        "bifurcation location, beta = 0.1 (inset)",
        "lambda omega0",
        "sigma / sigma0",
        Axes::SemiLogX,
        vec![curve_series(&inset, "beta = 0.1", |p| (p.lam_w0, p.sigma_over_sigma0))],
    );
    chart.vlines = inset
        .folds
        .iter()
        .map(|f| (f.lam_w0, format!("fold {:.4}", f.lam_w0)))
        .collect();
    save("bif_loc_inset.svg", chart)?;

    // Fig. bif_freq_de_and_de0: against lambda omega0 and against De.
    for beta in [0.5, 0.1] {
        let cv = branch.curve(beta, 100.0, 400)?;
        for (what, label, pick) in [
            (
                "sigma",
                "sigma / sigma0",
                (|p: &crate::viscoelastic::BifurcationPoint| p.sigma_over_sigma0) as fn(&_) -> f64,
            ),
            (
                "omega",
                "omega / omega0",
                |p: &crate::viscoelastic::BifurcationPoint| p.omega_over_omega0,
            ),
        ] {
            save(
                &format!("bif_freq_de_and_de0_{what}_beta{beta}.svg"),
                line_chart(
                    format!("{label} at the bifurcation, beta = {beta}"),
                    "lambda omega0 (red) or De = lambda omega (blue)",
                    label,
                    Axes::SemiLogX,
                    vec![
                        curve_series(&cv, "against lambda omega0", |p| (p.lam_w0, pick(p))).with_color(RED),
                        curve_series(&cv, "against De", |p| (p.de, pick(p))).with_color(RGBColor(0x1f, 0x77, 0xb4)),
                    ],
                ),
            )?;
        }
    }

    // Fig. fig_vbeta (a): frequency at a force 1% above each beta's maximum critical force.
    let grid = log_grid(1e-2, 10.0, 120);
    let mut series = Vec::new();
    for k in 5..=9 {
        let beta = k as f64 / 10.0;
        let sigma = 1.01 * branch.peak(beta)?.sigma;
        let pts = grid
            .iter()
            .map(|&l| Ok((l, branch.fixed_force(beta, sigma, l)?.omega_over_omega0)))
            .collect::<Result<Vec<_>>>()?;
        series.push(Series::new(format!("beta = {beta:.1}"), pts).with_style(SeriesStyle::Line));
    }
    save(
        "fig_vbeta_a.svg",
        line_chart(
            "frequency at 1.01 x max critical force",
            "lambda omega0",
            "omega / omega0",
            Axes::SemiLogX,
            series,
        ),
    )?;
    // Fig. fig_vbeta (b, c): the (lambda omega0, sigma/sigma0) field as CSV.
    for beta in [0.9, 0.5] {
        let mut csv = String::from("lam_w0,sigma_over_sigma0,omega_over_omega0,omega_ve_over_omega_v,unstable\n");
        for &l in &log_grid(1e-2, 10.0, 60) {
            for j in 0..=40 {
                let r = 1.0 + 0.5 * j as f64 / 40.0;
                let f = branch.fixed_force(beta, r * c.sigma0, l)?;
                let _ = writeln!(csv, "{l},{r},{},{},{}", f.omega_over_omega0, f.omega_ratio, f.unstable);
            }
        }
        let name = format!("fig_vbeta_field_beta{beta}.csv");
        csvs.push((name, csv));
    }

    // Fig. secondroot (b, d): lambda Re(second root) at sigma = 2 sigma0; (a, c) as CSV.
    let mut series = Vec::new();
    for beta in [0.9, 0.1] {
        let eta_v = branch.eval(2.0 * c.sigma0)?.0;
        let pts = log_grid(1e-3, 1e3, 150)
            .iter()
            .map(|&l| {
                let lam = l / c.omega0;
                let second = Fluid::new(beta, lam)?
                    .to_viscoelastic(eta_v)
                    .second
                    .expect("lambda > 0");
                Ok((l, lam * second.re))
            })
            .collect::<Result<Vec<_>>>()?;
        series.push(Series::new(format!("beta = {beta}"), pts).with_style(SeriesStyle::Line));
        let mut csv = String::from("lam_w0,sigma_over_sigma0,lambda_re_second_root\n");
        for &l in &log_grid(1e-3, 1e3, 60) {
            for j in 0..=40 {
                let r = 1.0 + (c.sigma1 / c.sigma0 - 1.0) * j as f64 / 40.0;
                let lam = l / c.omega0;
                let s = Fluid::new(beta, lam)?
                    .to_viscoelastic(branch.eval(r * c.sigma0)?.0)
                    .second
                    .expect("lambda > 0");
                let _ = writeln!(csv, "{l},{r},{}", lam * s.re);
            }
        }
        let name = format!("secondroot_field_beta{beta}.csv");
        csvs.push((name, csv));
    }
    save(
        "secondroot.svg",
        line_chart(
            "second viscoelastic root at sigma = 2 sigma0 (-> -1/beta as lambda -> 0, -> -1 as lambda -> inf)",
            "lambda omega0",
            "lambda Re(eta_ve, second root)",
            Axes::SemiLogX,
            series,
        ),
    )?;
    for (name, csv) in csvs {
        write_text(&out.join(&name), &csv)?;
        files.push(name);
    }
    Ok(files)
}
