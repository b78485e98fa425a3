//! How non-normal L is: `pseudospectra` (the L2(0,1) epsilon-pseudospectra, with each
//! eigenvalue's condition number).

use super::{args, emit, emit_json};
use clap::Args;
use follower::nonnormality::pseudospectra::{self, Options, Window, MAX_COUNT, MAX_POINTS, MIN_COUNT, MIN_POINTS};
use follower::problem::fmt_number;
use follower::report::nonnormality::pseudospectra_chart;
use follower::Error;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args)]
pub struct Pseudospectra {
    /// The follower force sigma, in [0, 1e4].
    #[arg(long, allow_hyphen_values = true, value_parser = args::sigma)]
    sigma: f64,
    /// Grid points per axis of the z grid, in [8, 400].
    #[arg(long, default_value_t = 81, allow_hyphen_values = true, value_parser = args::whole_in(MIN_POINTS, MAX_POINTS))]
    grid: usize,
    /// Leading eigenpairs K the resolvent is restricted to, in [4, 40].
    #[arg(long, default_value_t = 12, allow_hyphen_values = true, value_parser = args::whole_in(MIN_COUNT, MAX_COUNT))]
    count: usize,
    /// The window RE_MIN,RE_MAX,IM_MIN,IM_MAX (default: around the leading eigenvalues).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = args::finite)]
    window: Option<Vec<f64>>,
    /// Print JSON instead of a summary.
    #[arg(long)]
    json: bool,
    /// Also write the pseudospectra as an SVG heat map to this file.
    #[arg(long)]
    plot: Option<PathBuf>,
}

/// `path` can be created or overwritten (checked before minutes of work, not after);
/// a file the probe created is removed again.
fn check_writable(path: &Path) -> Result<(), Error> {
    let existed = path.exists();
    let probe = std::fs::OpenOptions::new().append(true).create(true).open(path);
    match probe {
        Ok(_) => {
            if !existed {
                let _ = std::fs::remove_file(path);
            }
            Ok(())
        }
        Err(e) => Err(Error::InvalidText {
            name: "plot",
            value: path.display().to_string(),
            reason: format!("cannot be written: {e}"),
        }),
    }
}

fn window(values: &[f64]) -> Result<Window, Error> {
    match values {
        &[a, b, c, d] => Ok(Window { re: (a, b), im: (c, d) }),
        _ => Err(Error::InvalidText {
            name: "window",
            value: values.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(","),
            reason: "expected four numbers RE_MIN,RE_MAX,IM_MIN,IM_MAX".into(),
        }),
    }
}

impl Pseudospectra {
    pub fn run(self) -> Result<ExitCode, Error> {
        if let Some(path) = &self.plot {
            check_writable(path)?;
        }
        let options = Options::default()
            .with_count(self.count)
            .with_points(self.grid)
            .with_window(self.window.as_deref().map(window).transpose()?);
        let p = pseudospectra::compute(self.sigma, &options)?;
        if let Some(path) = &self.plot {
            pseudospectra_chart(&p).write(path)?;
        }
        if self.json {
            return emit_json(&p).map(|()| ExitCode::SUCCESS);
        }
        let mut text = format!(
            "sigma = {}: K = {} eigenpairs (cheb N = {}), cond(G) = {:.3e}\n",
            p.sigma, p.count, p.eigenvalue_n, p.gram_condition
        );
        for (z, k) in p.eigenvalues.iter().zip(&p.kappa) {
            text.push_str(&format!("  eta = {:>14.6} {:+14.6}i   kappa = {k:.6}\n", z.re, z.im));
        }
        let all = p.log10_sigma_min.iter().flatten().copied();
        let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        text.push_str(&format!(
            "grid {} x {} on Re [{}, {}], Im [{}, {}]: log10 sigma_min from {lo:.2} to {hi:.2}\n",
            p.re.len(),
            p.im.len(),
            fmt_number(p.window.re.0),
            fmt_number(p.window.re.1),
            fmt_number(p.window.im.0),
            fmt_number(p.window.im.1)
        ));
        if let Some(path) = &self.plot {
            text.push_str(&format!("wrote {}\n", path.display()));
        }
        emit(&text)?;
        Ok(ExitCode::SUCCESS)
    }
}
