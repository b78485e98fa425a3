//! Convergence and work-precision studies, and the standard verification run.

use super::{args, emit, emit_json, progress_bar};
use clap::Args;
use follower::budget::TimeLimit;
use follower::methods::MethodKind;
use follower::study::quantity::{Cache, Quantity};
use follower::study::{self, verify, workprecision};
use follower::{problem, Error};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct Converge {
    /// Discretisation.
    #[arg(long)]
    method: MethodKind,
    #[command(flatten)]
    problem: args::ProblemArgs,
    /// What to converge: sigma0, omega0, second-crossing, a, b, exceptional,
    /// eigenvalue-K-re@SIGMA or eigenvalue-K-im@SIGMA (K-th leading eigenvalue at SIGMA).
    #[arg(long)]
    quantity: Quantity,
    /// Comma-separated increasing resolutions (shooting: Newton tolerance exponents);
    /// default per method.
    #[arg(long, value_delimiter = ',')]
    ladder: Option<Vec<usize>>,
    /// Analyse by self-convergence (Richardson, GCI) instead of against the 256-bit reference.
    #[arg(long)]
    no_reference: bool,
    /// Print JSON instead of markdown.
    #[arg(long)]
    json: bool,
    /// Also write the error-against-N chart to this SVG file.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Run even when the ladder is estimated (from its first rung) to take more than
    /// a few minutes.
    #[arg(long)]
    no_time_limit: bool,
}

impl Converge {
    pub fn run(self) -> Result<ExitCode, Error> {
        let (method, quantity, problem) = (self.method, self.quantity, self.problem.problem());
        let ladder = self.ladder.unwrap_or_else(|| study::default_ladder(method));
        let reference = if self.no_reference {
            None
        } else {
            Some(quantity.reference_for(problem)?)
        };
        let bar = progress_bar(ladder.len(), self.json);
        let s = study::converge(
            method,
            quantity,
            &ladder,
            reference,
            &mut Cache::for_problem(problem),
            TimeLimit::unless(self.no_time_limit),
            || bar.inc(1),
        )?;
        bar.finish_and_clear();
        if let Some(path) = &self.plot {
            study::chart(&format!("{quantity}: {method}"), &[&s]).write(path)?;
        }
        if self.json {
            emit_json(&s)?;
        } else {
            emit(&s.to_markdown())?;
        }
        Ok(ExitCode::SUCCESS)
    }
}

#[derive(Args)]
pub struct Workprecision {
    /// What to measure (see `converge --quantity`).
    #[arg(long)]
    quantity: Quantity,
    #[command(flatten)]
    problem: args::ProblemArgs,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Also write the error-against-time chart to this SVG file.
    #[arg(long)]
    plot: Option<PathBuf>,
}

impl Workprecision {
    pub fn run(self) -> Result<ExitCode, Error> {
        let plan = verify::work_plan(self.quantity);
        let bar = progress_bar(plan.iter().map(|p| p.1.len()).sum(), self.json);
        let w = workprecision::run_for(self.problem.problem(), self.quantity, &plan, || bar.inc(1))?;
        bar.finish_and_clear();
        if let Some(path) = &self.plot {
            w.chart().write(path)?;
        }
        if self.json {
            return emit_json(&w).map(|()| ExitCode::SUCCESS);
        }
        let mut text = format!("machine: {}\n", w.machine);
        for r in &w.rows {
            text.push_str(&format!(
                "{:6} N = {:>6}  error {:.2e}  {:.3e} s  (spread {:.2}, {} runs)\n",
                r.method,
                r.n.map_or("-".into(), |n| n.to_string()),
                r.error,
                r.seconds,
                r.spread,
                r.repeats
            ));
        }
        for note in &w.notes {
            text.push_str(&format!("- {note}\n"));
        }
        emit(&text)?;
        Ok(ExitCode::SUCCESS)
    }
}

#[derive(Args)]
pub struct Verify {
    /// Output folder (created) for REPORT.md and figures/.
    #[arg(long, default_value = "verification")]
    out: PathBuf,
}

impl Verify {
    pub fn run(self) -> Result<ExitCode, Error> {
        // An unwritable folder is an error before minutes of studies, not after.
        problem::create_dir(&self.out)?;
        let bar = progress_bar(0, false);
        let v = verify::run(|done, total| {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        })?;
        bar.finish_and_clear();
        verify::write(&v, &self.out)?;
        emit(&format!("wrote {}\n", self.out.join("REPORT.md").display()))?;
        Ok(ExitCode::SUCCESS)
    }
}
