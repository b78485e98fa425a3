//! `follower`: the command line, thin over the library: parse, call, report
//! (the subcommands live in `cli/`).

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    // One thread in faer: the same inputs give the same bits whatever the core count.
    faer::set_global_parallelism(faer::Par::Seq);
    match cli::run(cli::Cli::parse()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
