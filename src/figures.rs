//! The paper's figures of Sec. 3 and 4.1, redrawn from the linear analysis
//! (`follower figures`): SVG charts, the colour fields of Fig. fig_vbeta (b, c) and
//! Fig. secondroot (a, c) as heat maps with their data as CSV beside them, and a
//! gallery page.
//!
//! Every curve is evaluated through the one viscous interpolant
//! ([`ViscousBranch`]) and the algebraic map: no re-discretisation per point.

use crate::asymptotics::Asymptotics;
use crate::critical::SpectrumScan;
use crate::problem::{write_file, Result};
use crate::report::chart::{heat_map, line_chart, Axes, Chart, ColorMap, HeatMap, RGBColor, Series, SeriesStyle};
use crate::viscoelastic::{BifurcationCurve, BifurcationPoint, Fluid, ViscousBranch};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const RED: RGBColor = RGBColor(0xd6, 0x27, 0x28);
const BLUE: RGBColor = RGBColor(0x1f, 0x77, 0xb4);
const DARK: RGBColor = RGBColor(0x22, 0x22, 0x22);
const GREY: RGBColor = RGBColor(0x99, 0x99, 0x99);

fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64)).collect()
}

fn curve_series(curve: &BifurcationCurve, label: &str, pick: impl Fn(&BifurcationPoint) -> (f64, f64)) -> Series {
    // Points sorted by De trace the whole curve once, folds included.
    let mut pts: Vec<_> = curve.branches.iter().flatten().copied().collect();
    pts.sort_by(|a, b| a.de.total_cmp(&b.de));
    pts.dedup_by(|a, b| a.de == b.de);
    Series::new(label, pts.iter().map(pick).collect()).with_style(SeriesStyle::Line)
}

/// The files of one `follower figures` run, in the order written.
struct Figures {
    out: PathBuf,
    files: Vec<String>,
}

impl Figures {
    fn chart(&mut self, name: &str, chart: Chart) -> Result<()> {
        chart.write(&self.out.join(name))?;
        self.files.push(name.to_string());
        Ok(())
    }

    fn text(&mut self, name: &str, text: &str) -> Result<()> {
        write_file(self.out.join(name), text)?;
        self.files.push(name.to_string());
        Ok(())
    }
}

/// Writes every figure under `out`; returns the files written.
pub fn write_all(out: &Path) -> Result<Vec<String>> {
    crate::problem::create_dir(out)?;
    let branch = ViscousBranch::default_branch()?;
    let mut figures = Figures {
        out: out.to_path_buf(),
        files: Vec::new(),
    };
    viscous_eig(&mut figures)?;
    asym_sigma_freq(&branch, &mut figures)?;
    bif_loc(&branch, &mut figures)?;
    bif_freq_de_and_de0(&branch, &mut figures)?;
    fig_vbeta(&branch, &mut figures)?;
    secondroot(&branch, &mut figures)?;
    let page = gallery(&figures.files);
    figures.text("GALLERY.md", &page)?;
    Ok(figures.files)
}

/// Fig. viscous_eig (a, b, c): one cheb spectrum per sigma on [0, 200], and the two
/// Hopf points (from shooting) where a pair's real part changes sign.
fn viscous_eig(figures: &mut Figures) -> Result<()> {
    let cheb = crate::methods::MethodKind::Cheb.build(None)?;
    let scan = SpectrumScan::compute(cheb.as_ref(), (0.0, 200.0), 0.5, 4)?;
    let (mut re, mut im, mut real_pts, mut pair_pts) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (sigma, e) in scan.points() {
        re.push((sigma, e[0].re));
        im.push((sigma, e[0].im.abs()));
        for z in e.iter().filter(|z| z.im >= 0.0) {
            if z.im == 0.0 {
                real_pts.push((sigma, z.re));
            } else {
                pair_pts.push((sigma, z.re));
            }
        }
    }
    let shoot = crate::methods::shooting::Shooting::default();
    let [(s0, w0), (s1, w1)] = crate::critical::HOPF_SEEDS;
    let hopf = [
        crate::critical::polish_hopf(&shoot, s0, w0)?,
        crate::critical::polish_hopf(&shoot, s1, w1)?,
    ];
    let line = |title: &str, y: &str, pts| {
        let series = vec![Series::new("cheb N = 24", pts).with_style(SeriesStyle::Line)];
        line_chart(title, "sigma", y, Axes::Linear, series)
    };
    figures.chart(
        "viscous_eig_a.svg",
        line("Re of the leading viscous eigenvalue", "Re eta_v", re),
    )?;
    figures.chart(
        "viscous_eig_b.svg",
        line("Im of the leading viscous eigenvalue", "Im eta_v", im),
    )?;
    let markers = |label: &str, pts, color| {
        Series::new(label, pts)
            .with_style(SeriesStyle::Markers)
            .with_color(color)
    };
    figures.chart(
        "viscous_eig_c.svg",
        line_chart(
            "Re of the four leading viscous eigenvalues",
            "sigma",
            "Re eta_v",
            Axes::Linear,
            vec![
                markers("real eigenvalues", real_pts, BLUE),
                markers("complex pairs", pair_pts, DARK),
                markers(
                    "Re changes sign (Hopf)",
                    hopf.iter().map(|h| (h.sigma, 0.0)).collect(),
                    RED,
                ),
            ],
        ),
    )
}

/// Fig. asym_sigma_freq: beta = 0.95, numerical against asymptotic, and the two
/// bifurcation points at sigma = 1.01 sigma0 (two roots De of g(De) = r(sigma)).
fn asym_sigma_freq(branch: &ViscousBranch, figures: &mut Figures) -> Result<()> {
    let c = branch.critical;
    let asym = Asymptotics::new(c);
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
    // (panel, title, y label, the curve's y, the asymptotic curve)
    type Panel = (
        &'static str,
        &'static str,
        &'static str,
        fn(&BifurcationPoint) -> f64,
        Vec<(f64, f64)>,
    );
    let panels: [Panel; 2] = [
        (
            "a",
            "critical force",
            "sigma / sigma0",
            |p| p.sigma_over_sigma0,
            sigma_asym,
        ),
        (
            "b",
            "emergent frequency",
            "omega / omega0",
            |p| p.omega_over_omega0,
            omega_asym,
        ),
    ];
    for (panel, what, y, pick, asymptotic) in panels {
        let chart = line_chart(
            format!("{what}, beta = 0.95"),
            "lambda omega0",
            y,
            Axes::SemiLogX,
            vec![
                curve_series(&curve, "numerical", |p| (p.lam_w0, pick(p))),
                Series::new("asymptotic (beta -> 1)", asymptotic).with_style(SeriesStyle::Line),
                Series::new(
                    "sigma = 1.01 sigma0",
                    dots.iter().map(|p| (p.lam_w0, pick(p))).collect(),
                )
                .with_style(SeriesStyle::Markers)
                .with_color(RED),
            ],
        );
        figures.chart(&format!("asym_sigma_freq_{panel}.svg"), chart)?;
    }
    Ok(())
}

/// Fig. bif_loc: beta = 0.1 ... 0.9, and the beta = 0.1 inset with its folds.
fn bif_loc(branch: &ViscousBranch, figures: &mut Figures) -> Result<()> {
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
    figures.chart(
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
    figures.chart("bif_loc_inset.svg", chart)
}

/// Fig. bif_freq_de_and_de0: the bifurcation against lambda omega0 and against De.
fn bif_freq_de_and_de0(branch: &ViscousBranch, figures: &mut Figures) -> Result<()> {
    type Pick = fn(&BifurcationPoint) -> f64;
    let quantities: [(&str, &str, Pick); 2] = [
        ("sigma", "sigma / sigma0", |p| p.sigma_over_sigma0),
        ("omega", "omega / omega0", |p| p.omega_over_omega0),
    ];
    for beta in [0.5, 0.1] {
        let cv = branch.curve(beta, 100.0, 400)?;
        for (what, label, pick) in quantities {
            let chart = line_chart(
                format!("{label} at the bifurcation, beta = {beta}"),
                "lambda omega0 (red) or De = lambda omega (blue)",
                label,
                Axes::SemiLogX,
                vec![
                    curve_series(&cv, "against lambda omega0", |p| (p.lam_w0, pick(p))).with_color(RED),
                    curve_series(&cv, "against De", |p| (p.de, pick(p))).with_color(BLUE),
                ],
            );
            figures.chart(&format!("bif_freq_de_and_de0_{what}_beta{beta}.svg"), chart)?;
        }
    }
    Ok(())
}

/// A colour field sampled at the nodes `xs` (log-spaced) by `ys` (uniform):
/// `values[j][i]` at `(xs[i], ys[j])`.
struct Field<'a> {
    xs: &'a [f64],
    ys: &'a [f64],
    values: Vec<Vec<f64>>,
}

impl Field<'_> {
    /// The field as a heat map on a semi-log-x chart, each cell centred on its node,
    /// the colour bar spanning the field's range, and the bifurcation location
    /// (and any other curves) over it, kept within the field.
    fn chart(&self, title: String, y_label: &str, value_label: &str, curves: Vec<Series>) -> Chart {
        let (nx, ny) = (self.xs.len(), self.ys.len());
        let half_ratio = (self.xs[nx - 1] / self.xs[0]).powf(0.5 / (nx - 1) as f64);
        let half_step = 0.5 * (self.ys[ny - 1] - self.ys[0]) / (ny - 1) as f64;
        let x_range = (self.xs[0] / half_ratio, self.xs[nx - 1] * half_ratio);
        let y_range = (self.ys[0] - half_step, self.ys[ny - 1] + half_step);
        let (lo, hi) = self
            .values
            .iter()
            .flatten()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        let inside = |&(x, y): &(f64, f64)| x >= x_range.0 && x <= x_range.1 && y >= y_range.0 && y <= y_range.1;
        let heat = HeatMap {
            x_range,
            y_range,
            values: self.values.clone(),
            value_label: value_label.into(),
            value_range: (lo, hi),
            colors: ColorMap::Sequential,
        };
        let mut chart = heat_map(title, "lambda omega0", y_label, heat);
        chart.axes = Axes::SemiLogX;
        chart.series = curves
            .into_iter()
            .map(|mut s| {
                s.points.retain(inside);
                s
            })
            .collect();
        chart
    }

    /// `x,y,value..` rows, x outer, y inner (the CSV beside the heat map).
    fn csv(&self, header: &str, row: impl Fn(usize, usize) -> String) -> String {
        let mut csv = format!("{header}\n");
        for i in 0..self.xs.len() {
            for j in 0..self.ys.len() {
                let _ = writeln!(csv, "{},{},{}", self.xs[i], self.ys[j], row(i, j));
            }
        }
        csv
    }
}

/// The bifurcation location of `beta` in the (lambda omega0, sigma/sigma0) plane, black.
fn bifurcation_line(branch: &ViscousBranch, beta: f64, lam_w0_max: f64) -> Result<Series> {
    let curve = branch.curve(beta, lam_w0_max, 300)?;
    Ok(curve_series(&curve, "bifurcation", |p| (p.lam_w0, p.sigma_over_sigma0)).with_color(DARK))
}

/// Fig. fig_vbeta (a): frequency at a force 1% above each beta's maximum critical
/// force; (b, c): the frequency over the (lambda omega0, sigma/sigma0) plane for
/// beta = 0.9 and 0.5, with that force dashed.
fn fig_vbeta(branch: &ViscousBranch, figures: &mut Figures) -> Result<()> {
    let c = branch.critical;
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
    figures.chart(
        "fig_vbeta_a.svg",
        line_chart(
            "frequency at 1.01 x max critical force",
            "lambda omega0",
            "omega / omega0",
            Axes::SemiLogX,
            series,
        ),
    )?;
    let xs = log_grid(1e-2, 10.0, 60);
    let ys: Vec<f64> = (0..=40).map(|j| 1.0 + 0.5 * j as f64 / 40.0).collect();
    for (panel, beta) in [("b", 0.9), ("c", 0.5)] {
        let points = xs
            .iter()
            .map(|&l| ys.iter().map(|&r| branch.fixed_force(beta, r * c.sigma0, l)).collect())
            .collect::<Result<Vec<Vec<_>>>>()?;
        let values = (0..ys.len())
            .map(|j| (0..xs.len()).map(|i| points[i][j].omega_over_omega0).collect())
            .collect();
        let field = Field {
            xs: &xs,
            ys: &ys,
            values,
        };
        let force = 1.01 * branch.peak(beta)?.sigma / c.sigma0;
        let dashed = Series::new("1.01 x max critical force (a)", vec![(xs[0], force), (xs[59], force)])
            .with_style(SeriesStyle::DashedLine)
            .with_color(GREY);
        let chart = field.chart(
            format!("frequency, beta = {beta}"),
            "sigma / sigma0",
            "omega / omega0",
            vec![bifurcation_line(branch, beta, 10.0)?, dashed],
        );
        figures.chart(&format!("fig_vbeta_{panel}.svg"), chart)?;
        let csv = field.csv(
            "lam_w0,sigma_over_sigma0,omega_over_omega0,omega_ve_over_omega_v,unstable",
            |i, j| {
                let f = &points[i][j];
                format!("{},{},{}", f.omega_over_omega0, f.omega_ratio, f.unstable)
            },
        );
        figures.text(&format!("fig_vbeta_field_beta{beta}.csv"), &csv)?;
    }
    Ok(())
}

/// `lambda Re` of the second viscoelastic root at `sigma` (-> -1/beta as lambda -> 0,
/// -> -1 as lambda -> inf).
fn lambda_second_root(branch: &ViscousBranch, beta: f64, lam_w0: f64, sigma: f64) -> Result<f64> {
    let lam = lam_w0 / branch.critical.omega0;
    let second = Fluid::new(beta, lam)?
        .to_viscoelastic(branch.eval(sigma)?.0)
        .second
        .expect("lambda > 0");
    Ok(lam * second.re)
}

/// Fig. secondroot (b, d): lambda Re(second root) at sigma = 2 sigma0 for beta = 0.9,
/// 0.1; (a, c): over the (lambda omega0, sigma/sigma0) plane up to the second crossing.
fn secondroot(branch: &ViscousBranch, figures: &mut Figures) -> Result<()> {
    let c = branch.critical;
    let mut series = Vec::new();
    for beta in [0.9, 0.1] {
        let pts = log_grid(1e-3, 1e3, 150)
            .iter()
            .map(|&l| Ok((l, lambda_second_root(branch, beta, l, 2.0 * c.sigma0)?)))
            .collect::<Result<Vec<_>>>()?;
        series.push(Series::new(format!("beta = {beta}"), pts).with_style(SeriesStyle::Line));
    }
    let xs = log_grid(1e-3, 1e3, 60);
    let ys: Vec<f64> = (0..=40)
        .map(|j| 1.0 + (c.sigma1 / c.sigma0 - 1.0) * j as f64 / 40.0)
        .collect();
    for (panel, beta) in [("a", 0.9), ("c", 0.1)] {
        let values = ys
            .iter()
            .map(|&r| {
                xs.iter()
                    .map(|&l| lambda_second_root(branch, beta, l, r * c.sigma0))
                    .collect()
            })
            .collect::<Result<Vec<Vec<f64>>>>()?;
        let field = Field {
            xs: &xs,
            ys: &ys,
            values,
        };
        let chart = field.chart(
            format!("second viscoelastic root, beta = {beta}"),
            "sigma / sigma0",
            "lambda Re(eta_ve, second root)",
            vec![bifurcation_line(branch, beta, 1e3)?],
        );
        figures.chart(&format!("secondroot_{panel}.svg"), chart)?;
        let csv = field.csv("lam_w0,sigma_over_sigma0,lambda_re_second_root", |i, j| {
            field.values[j][i].to_string()
        });
        figures.text(&format!("secondroot_field_beta{beta}.csv"), &csv)?;
    }
    figures.chart(
        "secondroot.svg",
        line_chart(
            "second viscoelastic root at sigma = 2 sigma0 (-> -1/beta as lambda -> 0, -> -1 as lambda -> inf)",
            "lambda omega0",
            "lambda Re(eta_ve, second root)",
            Axes::SemiLogX,
            series,
        ),
    )
}

/// The paper's caption (abridged) for each regenerated figure.
const CAPTIONS: &[(&str, &str)] = &[
    ("viscous_eig_a", "Fig. viscous_eig (a): real part of the eigenvalue with largest real part for a viscous fluid as a function of sigma."),
    ("viscous_eig_b", "Fig. viscous_eig (b): imaginary part of the eigenvalue with largest real part."),
    ("viscous_eig_c", "Fig. viscous_eig (c): real part of the four eigenvalues with largest real parts; real eigenvalues and complex pairs distinguished, red dots where the real part changes sign."),
    ("asym_sigma_freq_a", "Fig. asym_sigma_freq (a): asymptotic and numerical critical follower force against the relaxation time for beta = 0.95; red dots: the bifurcation points for sigma = 1.01 sigma0."),
    ("asym_sigma_freq_b", "Fig. asym_sigma_freq (b): the emergent frequency at the bifurcation, same parameters."),
    ("bif_loc", "Fig. bif_loc: location of the bifurcation in the sigma - lambda omega0 plane for beta = 0.1, 0.2, ..., 0.9."),
    ("bif_loc_inset", "Fig. bif_loc, inset: beta = 0.1; between the dashed lines there are three bifurcation points."),
    ("bif_freq_de_and_de0_sigma_beta0.5", "Fig. bif_freq_de_and_de0 (a): bifurcation location for beta = 0.5 against lambda omega0 (red) and De (blue)."),
    ("bif_freq_de_and_de0_omega_beta0.5", "Fig. bif_freq_de_and_de0 (b): frequency at the bifurcation for beta = 0.5."),
    ("bif_freq_de_and_de0_sigma_beta0.1", "Fig. bif_freq_de_and_de0 (c): bifurcation location for beta = 0.1."),
    ("bif_freq_de_and_de0_omega_beta0.1", "Fig. bif_freq_de_and_de0 (d): frequency at the bifurcation for beta = 0.1."),
    ("fig_vbeta_a", "Fig. fig_vbeta (a): emergent frequency against lambda omega0 for beta >= 0.5 at a force 1% above each beta's maximum critical force."),
    ("fig_vbeta_b", "Fig. fig_vbeta (b): colour field of the frequency omega / omega0 for beta = 0.9 (the frequency of the leading eigenvalue, emergent above the bifurcation); solid line: the bifurcation location, dashed: the fixed force of panel (a). Data: fig_vbeta_field_beta0.9.csv."),
    ("fig_vbeta_c", "Fig. fig_vbeta (c): the same for beta = 0.5. Data: fig_vbeta_field_beta0.5.csv."),
    ("secondroot_a", "Fig. secondroot (a): lambda times the real part of the second viscoelastic root (the one with smallest real part) for beta = 0.9; the black line is the bifurcation location. Data: secondroot_field_beta0.9.csv."),
    ("secondroot", "Fig. secondroot (b, d): the same quantity at sigma = 2 sigma0 against lambda omega0 for beta = 0.9 and 0.1: -> -1/beta as lambda -> 0 and -> -1 as lambda -> inf."),
    ("secondroot_c", "Fig. secondroot (c): as (a) for beta = 0.1. Data: secondroot_field_beta0.1.csv."),
];

/// A markdown page showing each figure beside its caption.
fn gallery(files: &[String]) -> String {
    let mut md = String::from("# Figures of the linear analysis\n\nRegenerated by `follower figures`; captions from the paper (abridged).\n\n");
    for (stem, caption) in CAPTIONS {
        let name = format!("{stem}.svg");
        if files.contains(&name) {
            md.push_str(&format!("## {stem}\n\n![{stem}]({name})\n\n{caption}\n\n"));
        }
    }
    let csvs: Vec<&String> = files.iter().filter(|f| f.ends_with(".csv")).collect();
    md.push_str("## Data of the colour fields\n\n");
    for f in csvs {
        md.push_str(&format!("- [{f}]({f})\n"));
    }
    md
}
