//! `follower atlas`: every method over a grid of (sigma, N) against the reference.

use super::{args, emit, emit_json, emit_written, progress_bar};
use clap::Args;
use follower::problem::{self, SIGMA_MAX};
use follower::report::atlas as page;
use follower::study::atlas;
use follower::Error;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args)]
pub struct Atlas {
    /// Largest follower force of the grid (the grid's points up to it; at most 1e4).
    #[arg(long, default_value_t = SIGMA_MAX, allow_hyphen_values = true, value_parser = args::finite)]
    sigma_max: f64,
    #[command(flatten)]
    problem: args::ProblemArgs,
    /// Print the atlas as JSON on stdout (the files are written as well).
    #[arg(long)]
    json: bool,
    /// Output folder (created) for ATLAS.md, atlas.json and one heat map per method.
    #[arg(long, default_value = "verification/atlas")]
    out: PathBuf,
}

impl Atlas {
    pub fn run(self) -> Result<ExitCode, Error> {
        // Bad input and an unwritable folder are errors before a minute of solves.
        let total = atlas::size(self.sigma_max)?;
        writable(&self.out)?;
        let bar = progress_bar(total, self.json);
        let result = atlas::run_for(self.problem.problem(), self.sigma_max, |done, _| {
            bar.set_position(done as u64)
        })?;
        bar.finish_and_clear();
        let files = page::write(&result, &self.out)?;
        if self.json {
            emit_json(&result)
        } else {
            emit_written(&self.out, &files)?;
            emit(&format!("atlas: {:.1} s\n", result.seconds))
        }?;
        Ok(ExitCode::SUCCESS)
    }
}

/// Creates `dir` and writes and removes a probe file in it; a failure names `--out`.
fn writable(dir: &Path) -> Result<(), Error> {
    let out = |reason: String| Error::InvalidText {
        name: "out",
        value: dir.display().to_string(),
        reason,
    };
    problem::create_dir(dir).map_err(|e| out(format!("cannot create the folder ({e})")))?;
    let probe = dir.join(".atlas-write-probe");
    std::fs::write(&probe, b"").map_err(|e| out(format!("cannot write in the folder ({e})")))?;
    std::fs::remove_file(&probe).map_err(|e| out(format!("cannot remove a file in the folder ({e})")))
}
