//! The linear analysis: spectrum, critical points, the paper's claims, the references.

use super::{args, emit, emit_json, progress_bar};
use clap::Args;
use follower::budget::TimeLimit;
use follower::critical::{find_critical_for, ScanOptions};
use follower::methods::MethodKind;
use follower::{accuracy, claims, problem, reference, report, Error};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct Spectrum {
    /// Follower force sigma (dimensionless, compressive), in [0, 10000].
    #[arg(long, allow_hyphen_values = true, value_parser = args::sigma)]
    sigma: f64,
    /// Discretisation.
    #[arg(long, default_value = "cheb")]
    method: MethodKind,
    #[command(flatten)]
    problem: args::ProblemArgs,
    /// Resolution: grid intervals for fd2/fd4, polynomial degree for cheb and textbook
    /// (none for shoot); without it the method chooses (see --tol) and reports its N.
    #[arg(long, value_parser = args::whole)]
    n: Option<usize>,
    /// Number of leading eigenvalues (largest real part first), at least 1.
    #[arg(long, default_value_t = 6, value_parser = args::whole)]
    count: usize,
    /// Relative tolerance on every listed eigenvalue's error estimate, in [1e-16, 0.1]:
    /// without --n the resolution is raised until it is met (default near the
    /// method's floor: cheb 1e-12, fd4 1e-9, fd2 1e-6); exit 1 if it is not met.
    #[arg(long, allow_hyphen_values = true, value_parser = args::finite)]
    tol: Option<f64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Run even when fd2/fd4's shift-invert spectrum (N > 150) is estimated to take more
    /// than a few minutes (time ~ N count^2).
    #[arg(long)]
    no_time_limit: bool,
}

impl Spectrum {
    pub fn run(self) -> Result<ExitCode, Error> {
        let limit = TimeLimit::unless(self.no_time_limit);
        let automatic = self.n.is_none() && !accuracy::ladder(self.method).is_empty();
        let a = accuracy::spectrum_for(
            self.method,
            self.problem.problem(),
            self.sigma,
            self.n,
            self.count,
            self.tol,
            limit,
        )?;
        if self.json {
            emit_json(&a)?;
        } else {
            emit(&report::assessed_table(&a))?;
        }
        let unresolved = a.resolved.iter().filter(|r| !**r).count();
        if unresolved > 0 {
            let advice = if automatic {
                let end = if a.stopped == Some(accuracy::Stop::Ladder) {
                    "the top of its ladder"
                } else {
                    "its floor"
                };
                format!(
                    "the automatic choice ended at N = {} ({end}); pass a larger --n or use another --method",
                    a.spectrum.n.unwrap_or_default()
                )
            } else if self.n.is_some() {
                "a different --n (coarser where rounding dominates, finer otherwise), or none to let the method choose"
                    .into()
            } else {
                "see the error estimates".into()
            };
            eprintln!(
                "warning: {unresolved} of {} eigenvalues are not resolved (error estimate above {} relative, \
                 missing, or wider than the distance to a neighbour); {advice}",
                a.resolved.len(),
                accuracy::UNRESOLVED,
            );
        }
        if let Some(message) = report::table::tolerance_not_met(&a) {
            eprintln!("error: {message}");
            return Ok(ExitCode::from(1));
        }
        Ok(ExitCode::SUCCESS)
    }
}

#[derive(Args)]
pub struct Critical {
    /// Discretisation.
    #[arg(long, default_value = "shoot")]
    method: MethodKind,
    #[command(flatten)]
    problem: args::ProblemArgs,
    /// Resolution (see `spectrum --n`); default per method.
    #[arg(long, value_parser = args::whole)]
    n: Option<usize>,
    /// Lower end of the sigma range, in [0, 10000].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, value_parser = args::sigma)]
    sigma_min: f64,
    /// Upper end of the sigma range, in [0, 10000], above --sigma-min.
    #[arg(long, default_value_t = 200.0, allow_hyphen_values = true, value_parser = args::sigma)]
    sigma_max: f64,
    /// Scan step in sigma, > 0 (events closer than this may be missed); at most 1e5
    /// scan points over the range; a range narrower than the step is one interval.
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true, value_parser = args::positive)]
    step: f64,
    /// Print JSON instead of tables.
    #[arg(long)]
    json: bool,
    /// Run even when the scan and its polish are estimated to take more than a few
    /// minutes (the limit in the README).
    #[arg(long)]
    no_time_limit: bool,
}

impl Critical {
    pub fn run(self) -> Result<ExitCode, Error> {
        let limit = TimeLimit::unless(self.no_time_limit);
        let options = ScanOptions::default()
            .with_range(self.sigma_min, self.sigma_max)
            .with_step(self.step)
            .with_time_limit(limit);
        let bar = progress_bar(0, self.json);
        let points = find_critical_for(self.method, self.problem.problem(), self.n, &options, &bar);
        bar.finish_and_clear();
        let points = points?;
        if self.json {
            emit_json(&points)?;
        } else {
            emit(&report::critical_table(&points))?;
        }
        if !points.unpolished.is_empty() {
            for u in &points.unpolished {
                eprintln!("error: {u}");
            }
            return Ok(ExitCode::from(1));
        }
        Ok(ExitCode::SUCCESS)
    }
}

#[derive(Args)]
pub struct Check {
    /// Print the verdicts as JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Also write the markdown report to this file (paper_checks/REPORT.md is the committed one).
    #[arg(long)]
    report: Option<PathBuf>,
    /// Comma-separated claim ids to check (default: all; the ids are in paper_checks/claims.toml).
    #[arg(long, value_delimiter = ',')]
    only: Option<Vec<String>>,
}

impl Check {
    pub fn run(self) -> Result<ExitCode, Error> {
        let report = claims::check(self.only.as_deref())?;
        if let Some(path) = &self.report {
            problem::write_file(path, report.to_markdown())?;
        }
        // The summary points to the report this run wrote, else to the committed one.
        let details = match &self.report {
            Some(path) => path.display().to_string(),
            None => report::table::COMMITTED_REPORT.to_string(),
        };
        if self.json {
            emit_json(&report)?;
        } else {
            let width = terminal_width();
            let mut text = String::new();
            if !report.claims.is_empty() {
                text.push_str(&report::table::claims_table_fitted(&report.paper(), width, &details));
            }
            if !report.literature.claims.is_empty() {
                if !text.is_empty() {
                    text.push('\n');
                }
                text.push_str("The literature (paper_checks/literature.toml):\n");
                text.push_str(&report::table::claims_table_fitted(&report.literature, width, &details));
            }
            emit(&text)?;
        }
        let failed = report.all_not_reproduced_ids();
        if failed.is_empty() {
            return Ok(ExitCode::SUCCESS);
        }
        eprintln!(
            "{} claim(s) not reproduced: {} (details: {details})",
            failed.len(),
            failed.join(", ")
        );
        Ok(ExitCode::FAILURE)
    }
}

/// The terminal's width when stdout is one (a fixed 100 columns when it reports none
/// or an unusable one, as under `script`); `None` when piped: the full table.
fn terminal_width() -> Option<u16> {
    if !std::io::stdout().is_terminal() {
        return None;
    }
    Some(comfy_table::Table::new().width().filter(|&w| w >= 60).unwrap_or(100))
}

#[derive(Args)]
pub struct Reference {
    /// Output TOML file (its folder is created).
    #[arg(long, default_value = "verification/references.toml")]
    out: PathBuf,
    /// Working precision in bits, in [64, 4096].
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(64..=4096))]
    bits: u32,
}

impl Reference {
    pub fn run(self) -> Result<ExitCode, Error> {
        if let Some(dir) = self.out.parent().filter(|d| !d.as_os_str().is_empty()) {
            problem::create_dir(dir)?;
        }
        let refs = reference::compute_from_scan(self.bits)?;
        problem::write_file(&self.out, refs.to_toml())?;
        emit(&format!("wrote {}\n", self.out.display()))?;
        Ok(ExitCode::SUCCESS)
    }
}
