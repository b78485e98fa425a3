//! The viscoelastic layer: bifurcation curve, fixed-force frequency, asymptotics, figures.

use super::{args, emit, emit_json, emit_written};
use clap::Args;
use follower::problem::{self, SIGMA_MAX};
use follower::viscoelastic::{fixed_force_from, leading_viscous_for, FixedForce, ViscousBranch, ViscousCritical};
use follower::{report, Error};
use std::path::PathBuf;
use std::process::ExitCode;

/// `sigma = ratio sigma0`, with the ratio named as typed when sigma leaves [0, SIGMA_MAX].
pub fn sigma_from_ratio(ratio: f64, c: &ViscousCritical) -> Result<f64, Error> {
    let sigma = ratio * c.sigma0;
    if sigma > SIGMA_MAX {
        return Err(Error::InvalidParameter {
            name: "sigma-over-sigma0",
            value: ratio,
            reason: format!(
                "sigma = {} is above the largest follower force {SIGMA_MAX} (sigma/sigma0 <= {:.4})",
                problem::fmt_number(sigma),
                SIGMA_MAX / c.sigma0
            ),
        });
    }
    Ok(sigma)
}

#[derive(Args)]
pub struct Bifurcation {
    /// Viscosity ratio beta = mu_s/(mu_s + mu_p), in (0, 1) (beta = 1 is Newtonian).
    #[arg(long, allow_hyphen_values = true, value_parser = args::finite)]
    beta: f64,
    #[command(flatten)]
    problem: args::ProblemArgs,
    /// Largest lambda omega0 (relaxation time in units of 1/omega0) of the curve, in [1e-3, 1e12] (the peak
    /// reported is the maximum over all lambda, and says so where it lies past this).
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true, value_parser = args::lam_w0)]
    lam_w0_max: f64,
    /// Samples of the log grid in De that spans the curve up to --lam-w0-max, in [8, 100000] (the grid's
    /// samples past it are dropped, so the branches list somewhat fewer; the peak and folds are added).
    #[arg(long, default_value_t = 200, value_parser = args::whole_in(8, 100_000))]
    points: usize,
    /// Print JSON instead of tables.
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// Print CSV (one row per point, with its branch).
    #[arg(long)]
    csv: bool,
}

impl Bifurcation {
    pub fn run(self) -> Result<ExitCode, Error> {
        let curve = ViscousBranch::default_branch_for(self.problem.problem())?.curve(
            self.beta,
            self.lam_w0_max,
            self.points,
        )?;
        if self.json {
            emit_json(&curve)?;
        } else if self.csv {
            emit(&report::bifurcation_csv(&curve))?;
        } else {
            emit(&report::bifurcation_table(&curve))?;
        }
        Ok(ExitCode::SUCCESS)
    }
}

#[derive(Args)]
pub struct Frequency {
    /// Viscosity ratio beta = mu_s/(mu_s + mu_p), in (0, 1].
    #[arg(long, allow_hyphen_values = true, value_parser = args::finite)]
    beta: f64,
    #[command(flatten)]
    problem: args::ProblemArgs,
    /// Follower force over the viscous critical one, sigma/sigma0 >= 0 (sigma <= 10000).
    #[arg(long, allow_hyphen_values = true, value_parser = args::non_negative)]
    sigma_over_sigma0: f64,
    /// Relaxation time in units of 1/omega0, lambda omega0 in [0, 1e12].
    #[arg(long, allow_hyphen_values = true, value_parser = args::lam_w0)]
    lam_w0: f64,
    /// Allow sigma at or above the second crossing (174.6), where a second pair is unstable.
    #[arg(long)]
    beyond_second_crossing: bool,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

impl Frequency {
    pub fn run(self) -> Result<ExitCode, Error> {
        let problem = self.problem.problem();
        let c = ViscousCritical::for_problem(problem)?;
        let sigma = sigma_from_ratio(self.sigma_over_sigma0, &c)?;
        let f = if sigma >= c.sigma1 || sigma < c.sigma0 {
            if sigma >= c.sigma1 && !self.beyond_second_crossing {
                return Err(Error::InvalidParameter {
                    name: "sigma-over-sigma0",
                    value: self.sigma_over_sigma0,
                    reason: format!(
                        "sigma = {sigma:.4} is at or above the second crossing {:.4}: a second pair is unstable there \
                         (pass --beyond-second-crossing to follow the leading pair anyway)",
                        c.sigma1
                    ),
                });
            }
            fixed_force_from(c, leading_viscous_for(problem, sigma)?, self.beta, sigma, self.lam_w0)?
        } else {
            ViscousBranch::default_branch_for(problem)?.fixed_force(self.beta, sigma, self.lam_w0)?
        };
        if self.json {
            emit_json(&f)?;
        } else {
            emit(&self.describe(&f))?;
        }
        Ok(ExitCode::SUCCESS)
    }

    fn describe(&self, f: &FixedForce) -> String {
        // A real viscous eigenvalue (below the exceptional point) has no frequency to compare.
        let ratios = if f.eta_v.im == 0.0 {
            "no frequency: the leading viscous eigenvalue is real (no oscillation)".to_string()
        } else {
            format!(
                "omega_ve/omega_v = {:.10}, omega_ve/omega0 = {:.10}",
                f.omega_ratio, f.omega_over_omega0
            )
        };
        format!(
            "beta = {}, sigma/sigma0 = {}, lambda omega0 = {}:\n  eta_v = {:.10} {:+.10} i, eta_ve = {:.10} {:+.10} i\n  \
             {ratios}, {}\n",
            problem::fmt_number(self.beta),
            problem::fmt_number(self.sigma_over_sigma0),
            problem::fmt_number(self.lam_w0),
            f.eta_v.re,
            f.eta_v.im,
            f.eta_ve.re,
            f.eta_ve.im,
            if f.unstable { "unstable (beating)" } else { "stable (at rest)" }
        )
    }
}

#[derive(Args)]
pub struct Asymptotics {
    /// Viscosity ratio beta = mu_s/(mu_s + mu_p), in (0, 1).
    #[arg(long, allow_hyphen_values = true, value_parser = args::finite)]
    beta: f64,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

impl Asymptotics {
    pub fn run(self) -> Result<ExitCode, Error> {
        let table = follower::asymptotics::compare(self.beta)?;
        if self.json {
            emit_json(&table)?;
        } else {
            emit(&report::asymptotics_table(&table))?;
        }
        Ok(ExitCode::SUCCESS)
    }
}

#[derive(Args)]
pub struct Figures {
    /// Output folder (created) for the SVG and CSV files and GALLERY.md.
    #[arg(long, default_value = "verification/paper_figures")]
    out: PathBuf,
}

impl Figures {
    pub fn run(self) -> Result<ExitCode, Error> {
        problem::create_dir(&self.out)?;
        let files = follower::figures::write_all(&self.out)?;
        emit_written(&self.out, &files)?;
        Ok(ExitCode::SUCCESS)
    }
}
