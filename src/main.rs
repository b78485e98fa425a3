//! `follower`: the command line, thin over the library: parse, call, report.

use clap::{Parser, Subcommand};
use follower::critical::{estimate_errors, find_critical, ScanOptions};
use follower::methods::MethodKind;
use follower::{claims, reference, report, Error};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "follower",
    version,
    about = "Verifies the numerics of the follower-force filament paper"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The leading eigenvalues of L = -d^4/ds^4 - sigma d^2/ds^2 at one sigma.
    Spectrum {
        #[arg(long, allow_hyphen_values = true)]
        sigma: f64,
        #[arg(long, default_value = "cheb")]
        method: MethodKind,
        /// Resolution (grid intervals for fd, polynomial degree for cheb); default per method.
        #[arg(long)]
        n: Option<usize>,
        #[arg(long, default_value_t = 6)]
        count: usize,
        #[arg(long)]
        json: bool,
    },
    /// Every Hopf and exceptional point in a sigma range, polished, with d eta/d sigma.
    Critical {
        #[arg(long, default_value = "shoot")]
        method: MethodKind,
        #[arg(long)]
        n: Option<usize>,
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        sigma_min: f64,
        #[arg(long, default_value_t = 200.0, allow_hyphen_values = true)]
        sigma_max: f64,
        /// Scan step in sigma (events closer than this may be missed).
        #[arg(long, default_value_t = 1.0)]
        step: f64,
        #[arg(long)]
        json: bool,
    },
    /// Checks the paper's published claims with every method (the main job).
    Check {
        #[arg(long)]
        json: bool,
    },
    /// Recomputes the arbitrary-precision references and writes them as TOML.
    Reference {
        #[arg(long, default_value = "verification/references.toml")]
        out: PathBuf,
        /// Working precision in bits.
        #[arg(long, default_value_t = 256)]
        bits: u32,
    },
}

fn run(cli: Cli) -> Result<(), Error> {
    match cli.command {
        Command::Spectrum {
            sigma,
            method,
            n,
            count,
            json,
        } => {
            let m = method.build(n)?;
            let s = m.spectrum(sigma, count)?;
            if json {
                println!("{}", serde_json::to_string_pretty(&s).expect("spectrum serialises"));
            } else {
                print!("{}", report::spectrum_table(&s));
            }
        }
        Command::Critical {
            method,
            n,
            sigma_min,
            sigma_max,
            step,
            json,
        } => {
            let m = method.build(n)?;
            let options = ScanOptions {
                sigma_min,
                sigma_max,
                step,
                ..Default::default()
            };
            let mut points = find_critical(m.as_ref(), &options)?;
            estimate_errors(m.as_ref(), &mut points)?;
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&points).expect("critical points serialise")
                );
            } else {
                print!("{}", report::critical_table(&points));
            }
        }
        Command::Check { json } => {
            let verdicts = claims::check_all()?;
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&verdicts).expect("verdicts serialise")
                );
            } else {
                print!("{}", report::claims_table(&verdicts));
            }
        }
        Command::Reference { out, bits } => {
            let refs = reference::compute_from_scan(bits)?;
            if let Some(dir) = out.parent() {
                std::fs::create_dir_all(dir).map_err(|e| Error::Io(format!("{}: {e}", dir.display())))?;
            }
            std::fs::write(&out, refs.to_toml()).map_err(|e| Error::Io(format!("{}: {e}", out.display())))?;
            println!("wrote {}", out.display());
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
