//! The report of the simulation's verification studies ([`crate::simulate::studies`]):
//! `verification/simulation/STUDIES.md` ([`markdown`]) and its SVG charts ([`charts`]),
//! both written by [`write()`] (`follower verify-sim`).
//!
//! Every sentence that states a result (an order, a sign, an agreement, a trend) is
//! derived from the numbers it describes by the functions of [`prose`], with the
//! tolerance it is judged by stated there; only the reasoning around a result (why an
//! order is expected, where a term comes from) is fixed text.

mod charts;
mod markdown;
pub mod prose;

pub use charts::charts;
pub use markdown::markdown;

use crate::problem::{self, Result};
use crate::simulate::studies::SimulationStudies;
use std::path::Path;

/// Writes `STUDIES.md` and the charts into `out`; returns the file names written.
pub fn write(s: &SimulationStudies, out: &Path) -> Result<Vec<String>> {
    problem::create_dir(out)?;
    let mut files = Vec::new();
    for (name, chart) in charts(s) {
        chart.write(&out.join(name))?;
        files.push(name.to_string());
    }
    problem::write_file(out.join("STUDIES.md"), markdown(s)?)?;
    files.push("STUDIES.md".into());
    Ok(files)
}

/// The heading of the machine-dependent last section of `STUDIES.md`: everything above
/// it regenerates byte for byte.
pub const TIMINGS_HEADING: &str = "## Timings (machine-dependent)";

/// The scheme as the report names it.
fn scheme_name(s: crate::simulate::Scheme) -> &'static str {
    match s {
        crate::simulate::Scheme::BackwardEuler => "BE",
        crate::simulate::Scheme::Bdf2 => "BDF2",
    }
}
