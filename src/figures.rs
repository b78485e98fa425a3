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
    std::fs::write(path, text).map_err(|e| Error::io(&path, e))
}

/// Writes every figure under `out`; returns the files written.
pub fn write_all(out: &Path) -> Result<Vec<String>> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(&out, e))?;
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

    // Fig. viscous_eig (a, b, c): one cheb spectrum per sigma on [0, 200].
    let cheb = crate::methods::MethodKind::Cheb.build(None)?;
    let (mut re, mut im, mut real_pts, mut pair_pts) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for i in 0..=400 {
        let sigma = 0.5 * i as f64;
        let e = cheb.spectrum(sigma, 4)?.eigenvalues;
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
    save(
        "viscous_eig_a.svg",
        line_chart(
            "Re of the leading viscous eigenvalue",
            "sigma",
            "Re eta_v",
            Axes::Linear,
            vec![Series::new("cheb N = 24", re).with_style(SeriesStyle::Line)],
        ),
    )?;
    save(
        "viscous_eig_b.svg",
        line_chart(
            "Im of the leading viscous eigenvalue",
            "sigma",
            "Im eta_v",
            Axes::Linear,
            vec![Series::new("cheb N = 24", im).with_style(SeriesStyle::Line)],
        ),
    )?;
    save(
        "viscous_eig_c.svg",
        line_chart(
            "Re of the four leading viscous eigenvalues",
            "sigma",
            "Re eta_v",
            Axes::Linear,
            vec![
                Series::new("real eigenvalues", real_pts)
                    .with_style(SeriesStyle::Markers)
                    .with_color(RGBColor(0x1f, 0x77, 0xb4)),
                Series::new("complex pairs", pair_pts)
                    .with_style(SeriesStyle::Markers)
                    .with_color(RGBColor(0x22, 0x22, 0x22)),
                Series::new("Re changes sign (Hopf)", hopf.iter().map(|h| (h.sigma, 0.0)).collect())
                    .with_style(SeriesStyle::Markers)
                    .with_color(RED),
            ],
        ),
    )?;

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
    write_text(&out.join("GALLERY.md"), &gallery(&files))?;
    files.push("GALLERY.md".into());
    Ok(files)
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
    ("fig_vbeta_a", "Fig. fig_vbeta (a): emergent frequency against lambda omega0 for beta >= 0.5 at a force 1% above each beta's maximum critical force. Panels (b, c), the colour fields, are the CSV files fig_vbeta_field_beta*.csv."),
    ("secondroot", "Fig. secondroot (b, d): lambda times the real part of the second viscoelastic root at sigma = 2 sigma0 for beta = 0.9 and 0.1. Panels (a, c) are secondroot_field_beta*.csv."),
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
    md.push_str("## Data (colour fields)\n\n");
    for f in csvs {
        md.push_str(&format!("- [{f}]({f})\n"));
    }
    md
}
