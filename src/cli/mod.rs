//! The command line: parse (every closed set a clap `ValueEnum`, every number checked
//! at its flag), call the library, print. No numerics here.

mod args;
mod atlas;
mod linear;
mod nonlinear;
mod nonnormal;
mod studies;
mod visco;

use clap::{Parser, Subcommand};
use follower::Error;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;
use std::io::{ErrorKind, IsTerminal, Write};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "follower",
    version,
    about = "Verifies the numerics of the follower-force filament paper",
    after_help = "Exit status: 0 success; 1 a claim not reproduced or a computation that did not converge; \
                  2 bad input or usage."
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The leading eigenvalues of L = -d^4/ds^4 - sigma d^2/ds^2 at one sigma.
    Spectrum(linear::Spectrum),
    /// Every Hopf and exceptional point in a sigma range, polished, with d eta/d sigma.
    Critical(linear::Critical),
    /// Checks the paper's published claims with every method (the main job).
    Check(linear::Check),
    /// A convergence study of one quantity for one method over a resolution ladder.
    Converge(studies::Converge),
    /// Error against median wall time for every method at several resolutions.
    Workprecision(studies::Workprecision),
    /// Runs the standard studies and writes REPORT.md and figures/.
    Verify(studies::Verify),
    /// The viscoelastic bifurcation curve sigma_c(lambda) for one beta, with its peak and folds.
    Bifurcation(visco::Bifurcation),
    /// The viscoelastic frequency at a fixed follower force, against the viscous one.
    Frequency(visco::Frequency),
    /// The paper's asymptotic formulas next to the numerical curve for one beta.
    Asymptotics(visco::Asymptotics),
    /// Redraws the paper's figures of Sec. 3 and 4.1 from the linear analysis (SVG + CSV).
    Figures(visco::Figures),
    /// The nonlinear filament of SI Sec. A: linear-phase eigenvalue or settled beat.
    Simulate(nonlinear::Simulate),
    /// The paper's simulation sweeps, in parallel over the cores (Fig. fig_shapes or fig_vcc).
    SweepSim(nonlinear::SweepSim),
    /// The simulation's verification studies (orders in dt and ds, stretching against k_s,
    /// forward Euler's stability limit, linear phase against the linear analysis, amplitude
    /// exponent near onset): STUDIES.md and SVG charts.
    VerifySim(nonlinear::VerifySim),
    /// The L2(0,1) epsilon-pseudospectra of L at one sigma, with each eigenvalue's condition number.
    Pseudospectra(nonnormal::Pseudospectra),
    /// Recomputes the arbitrary-precision references and writes them as TOML.
    Reference(linear::Reference),
    /// Every method over a grid of (sigma, N) against the reference: where each works,
    /// refuses, fails or answers spuriously (ATLAS.md, heat maps, JSON).
    Atlas(atlas::Atlas),
}

/// Runs one subcommand: `Ok(SUCCESS)`, `Ok(FAILURE)` (a claim not reproduced, a beat
/// that did not settle, said on stderr) or the library's error.
pub fn run(cli: Cli) -> Result<ExitCode, Error> {
    match cli.command {
        Command::Spectrum(a) => a.run(),
        Command::Critical(a) => a.run(),
        Command::Check(a) => a.run(),
        Command::Reference(a) => a.run(),
        Command::Converge(a) => a.run(),
        Command::Workprecision(a) => a.run(),
        Command::Verify(a) => a.run(),
        Command::Bifurcation(a) => a.run(),
        Command::Frequency(a) => a.run(),
        Command::Asymptotics(a) => a.run(),
        Command::Figures(a) => a.run(),
        Command::Simulate(a) => a.run(),
        Command::SweepSim(a) => a.run(),
        Command::VerifySim(a) => a.run(),
        Command::Pseudospectra(a) => a.run(),
        Command::Atlas(a) => a.run(),
    }
}

/// Writes `text` to stdout. A reader that closed the pipe (`| head -1`) wanted no
/// more: the output ends quietly instead of panicking.
fn emit(text: &str) -> Result<(), Error> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != ErrorKind::BrokenPipe => Err(Error::io("standard output", e)),
        _ => Ok(()),
    }
}

/// `value` as pretty JSON on stdout.
fn emit_json<T: Serialize>(value: &T) -> Result<(), Error> {
    let text = serde_json::to_string_pretty(value).map_err(|e| Error::data("JSON output", e))?;
    emit(&(text + "\n"))
}

/// The files a command wrote, one `wrote PATH` line each.
fn emit_written(dir: &std::path::Path, files: &[String]) -> Result<(), Error> {
    emit(
        &files
            .iter()
            .map(|f| format!("wrote {}\n", dir.join(f).display()))
            .collect::<String>(),
    )
}

/// A progress bar on stderr, drawn once the work has run for [`Bar::DELAY`] and only when
/// stderr is a terminal and `quiet` (--json) is not set: pipes and tests see nothing.
fn progress_bar(len: usize, quiet: bool) -> Bar {
    let bar = ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::hidden());
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} [{elapsed_precise} / ~{eta}]") {
        bar.set_style(style);
    }
    Bar {
        bar,
        may_draw: !quiet && std::io::stderr().is_terminal(),
        drawn: std::sync::atomic::AtomicBool::new(false),
    }
}

/// The CLI's [`follower::budget::Progress`]: an indicatif bar that stays hidden for its
/// first second (work that ends sooner leaves no trace).
struct Bar {
    bar: ProgressBar,
    may_draw: bool,
    drawn: std::sync::atomic::AtomicBool,
}

impl Bar {
    const DELAY: std::time::Duration = std::time::Duration::from_secs(1);

    fn show_if_due(&self) {
        use std::sync::atomic::Ordering;
        if self.may_draw && !self.drawn.load(Ordering::Relaxed) && self.bar.elapsed() >= Self::DELAY {
            self.drawn.store(true, Ordering::Relaxed);
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
    }

    fn inc(&self, n: u64) {
        self.bar.inc(n);
        self.show_if_due();
    }

    fn set_length(&self, len: u64) {
        self.bar.set_length(len);
    }

    fn set_position(&self, pos: u64) {
        self.bar.set_position(pos);
        self.show_if_due();
    }

    fn finish_and_clear(&self) {
        self.bar.finish_and_clear();
    }
}

impl follower::budget::Progress for Bar {
    fn plan(&self, total: u64) {
        self.set_length(total);
    }
    fn advance(&self, done: u64) {
        self.inc(done);
    }
}

#[cfg(test)]
mod tests {
    use super::Cli;
    use clap::CommandFactory;

    /// Every option of every subcommand says what it means (clap prints bare ones).
    #[test]
    fn every_option_has_a_help_line() {
        let cli = Cli::command();
        let mut checked = 0;
        for sub in cli.get_subcommands() {
            for arg in sub.get_arguments() {
                let id = arg.get_id().as_str();
                if id == "help" || id == "version" {
                    continue;
                }
                let help = arg.get_help().map(|h| h.to_string()).unwrap_or_default();
                assert!(!help.trim().is_empty(), "{} --{id} has no help line", sub.get_name());
                checked += 1;
            }
        }
        assert!(checked > 50, "{checked} options");
    }
}
