//! Charts of the non-normality of `L` ([`crate::nonnormality`]): pseudospectra as
//! banded heat maps of `log10 sigma_min(z I - L)` with the eigenvalues marked, and
//! kappa of the leading eigenvalues against sigma with the exceptional points marked;
//! the committed gallery under `verification/figures/`.

use crate::nonnormality::pseudospectra::{self, Options, Pseudospectra, Window};
use crate::nonnormality::{kappa_curve, KappaCurve};
use crate::problem::Result;
use crate::report::chart::{heat_map, line_chart, Axes, Chart, ColorMap, HeatMap, RGBColor, Series, SeriesStyle};
use rayon::prelude::*;
use std::path::Path;

/// Eigenvalue markers (visible on every viridis colour and on the legend's white).
const RED: RGBColor = RGBColor(0xd6, 0x27, 0x28);

/// Bands per decade of sigma_min: the heat map's colours step like contour levels
/// at `10^(k/2)`.
const BANDS_PER_DECADE: f64 = 2.0;

/// The pseudospectra as a heat map in bands of half a decade of `sigma_min`
/// (so colour edges are the contours `sigma_min = 10^(k/2)`), eigenvalues as markers.
pub fn pseudospectra_chart(p: &Pseudospectra) -> Chart {
    let band = |v: f64| (v * BANDS_PER_DECADE).floor() / BANDS_PER_DECADE;
    let values: Vec<Vec<f64>> = p
        .log10_sigma_min
        .iter()
        .map(|row| row.iter().map(|&v| band(v)).collect())
        .collect();
    let finite = values.iter().flatten().copied().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    let (lo, hi) = (lo.max(hi - 8.0), (hi + 1.0 / BANDS_PER_DECADE).max(lo + 1.0));
    let heat = HeatMap {
        x_range: p.window.re,
        y_range: p.window.im,
        values,
        value_label: "log10 sigma_min(z - L), half-decade bands".into(),
        value_range: (lo, hi),
        colors: ColorMap::Sequential,
    };
    let inside: Vec<(f64, f64)> = p
        .eigenvalues
        .iter()
        .filter(|z| (p.window.re.0..=p.window.re.1).contains(&z.re) && (p.window.im.0..=p.window.im.1).contains(&z.im))
        .map(|z| (z.re, z.im))
        .collect();
    let mut chart = heat_map(
        format!("Pseudospectra of L in L2(0,1), sigma = {} (K = {})", p.sigma, p.count),
        "Re z",
        "Im z",
        heat,
    );
    chart.series = vec![Series::new("eigenvalues", inside)
        .with_style(SeriesStyle::Markers)
        .with_color(RED)];
    chart
}

/// kappa of each leading eigenvalue against sigma (log y), the exceptional points as
/// labelled vertical lines.
pub fn kappa_chart(c: &KappaCurve) -> Chart {
    let modes = c.kappa.iter().map(Vec::len).max().unwrap_or(0);
    let series = (0..modes)
        .map(|m| {
            let pts = c
                .sigma
                .iter()
                .zip(&c.kappa)
                .filter_map(|(&s, k)| k.get(m).map(|&k| (s, k)))
                .collect();
            Series::new(format!("eigenvalue {} (by Re)", m + 1), pts).with_style(SeriesStyle::Line)
        })
        .collect();
    let mut chart = line_chart(
        "Eigenvalue condition numbers kappa = ||phi|| ||psi|| / |<psi, phi>| in L2(0,1)",
        "sigma",
        "kappa",
        Axes::SemiLogY,
        series,
    );
    chart.vlines = c
        .exceptional
        .iter()
        .map(|&s| (s, format!("exceptional point {s:.4}")))
        .collect();
    chart
}

/// The committed pseudospectra: just above the first exceptional point (default
/// window, then zoomed on the nearly defective pair), the Hopf point, the second
/// exceptional point.
pub const GALLERY: [(f64, Option<Window>); 4] = [
    (20.05, None),
    (
        20.05,
        Some(Window {
            re: (-171.0, -71.0),
            im: (-50.0, 50.0),
        }),
    ),
    (37.7, None),
    (127.8, None),
];

/// Grid points per axis of the committed pseudospectra (61 keeps each SVG ~200 kB).
pub const GALLERY_POINTS: usize = 61;

/// Writes the pseudospectra of [`GALLERY`] and the kappa chart into `dir`;
/// returns the file names and the markdown that shows them.
pub fn write_gallery(dir: &Path) -> Result<(Vec<String>, String)> {
    gallery()?.write(dir)
}

/// The charts of the committed gallery, computed and not yet written (so that
/// `follower verify` computes them beside its other studies).
pub struct Gallery {
    /// `(file name, chart)`, the kappa chart first.
    pub charts: Vec<(String, Chart)>,
    /// The markdown that shows them (REPORT.md's section).
    pub markdown: String,
}

impl Gallery {
    /// Writes the charts into `dir`; returns the file names and the markdown.
    pub fn write(&self, dir: &Path) -> Result<(Vec<String>, String)> {
        for (name, chart) in &self.charts {
            chart.write(&dir.join(name))?;
        }
        Ok((self.charts.iter().map(|c| c.0.clone()).collect(), self.markdown.clone()))
    }
}

/// Computes the pseudospectra of [`GALLERY`] and the kappa chart.
pub fn gallery() -> Result<Gallery> {
    let mut charts = Vec::new();
    let mut md = String::from(
        "## Conditioning and pseudospectra\n\nFrom the continuous problem (`follower::nonnormality`): exact \
         eigenfunctions of L and of its bilinear adjoint, kappa = ||phi|| ||psi|| / |<psi, phi>| in L2(0,1), and \
         the L2(0,1) pseudospectra through the Gram matrix of the K leading eigenfunctions \
         (`follower pseudospectra`). kappa blows up like |sigma - sigma_ep|^(-1/2) at the exceptional points.\n\n",
    );
    // The kappa curve and the four pseudospectra are independent: computed in parallel.
    let (curve, spectra) = rayon::join(
        || kappa_curve(200.0, 0.5, 4),
        || {
            GALLERY
                .par_iter()
                .map(|&(sigma, window)| {
                    let options = Options {
                        points: GALLERY_POINTS,
                        window,
                        ..Options::default()
                    };
                    pseudospectra::compute(sigma, &options)
                })
                .collect::<Result<Vec<_>>>()
        },
    );
    charts.push(("kappa.svg".to_string(), kappa_chart(&curve?)));
    md.push_str("![kappa of the leading eigenvalues against sigma](figures/kappa.svg)\n\n");
    for ((sigma, window), p) in GALLERY.into_iter().zip(spectra?) {
        let name = match window {
            None => format!("pseudospectra-{sigma}.svg"),
            Some(_) => format!("pseudospectra-{sigma}-zoom.svg"),
        };
        let (j, kmax) = p
            .kappa
            .iter()
            .copied()
            .enumerate()
            .fold((0, 0.0), |best, (j, k)| if k > best.1 { (j, k) } else { best });
        let zoom = if window.is_some() {
            " (zoom on the nearly defective pair)"
        } else {
            ""
        };
        md.push_str(&format!(
            "![pseudospectra at sigma = {sigma}{zoom}](figures/{name})\n\nsigma = {sigma}{zoom}: K = {}, \
             cond(G) = {:.3e}; kappa {:.4} for the leading eigenvalue, largest {:.4} at eta = {:.4}{:+.4}i.\n\n",
            p.count, p.gram_condition, p.kappa[0], kmax, p.eigenvalues[j].re, p.eigenvalues[j].im
        ));
        charts.push((name, pseudospectra_chart(&p)));
    }
    Ok(Gallery { charts, markdown: md })
}
