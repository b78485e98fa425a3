//! The committed `verification/simulation/STUDIES.md` (above its machine-dependent
//! timings) and its `study_*.svg` charts are what `follower verify-sim` writes now,
//! byte for byte. A staleness guard, not a verification: the studies' numbers are
//! asserted by tests/simulation_convergence.rs, tests/simulation.rs and the unit tests
//! of `src/simulate/explicit.rs`, and the page's sentences are tested on synthetic
//! results in `src/report/simulation_studies/`.
//!
//! The studies run in full: ~6 s in release on two idle cores (10-17 s measured while
//! other builds shared them), well inside a CI budget of a minute, so no intermediate
//! JSON is committed. The simulation is deterministic and each run sequential (rayon
//! only spreads whole runs over the cores, collected in order), so equality is exact.

use follower::report::simulation_studies::{write, TIMINGS_HEADING};
use follower::simulate::studies::run_all;
use std::path::{Path, PathBuf};

fn committed_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("verification/simulation")
}

/// The part of a `STUDIES.md` above its timings.
fn above_timings(md: &str) -> &str {
    let at = md.find(TIMINGS_HEADING).expect("STUDIES.md has its timings section");
    &md[..at]
}

#[test]
fn committed_studies_page_and_charts_are_what_verify_sim_writes() {
    let studies = run_all(&|_| {}).unwrap();
    let out = std::env::temp_dir().join(format!("follower-studies-page-{}", std::process::id()));
    let written = write(&studies, &out).unwrap();
    let committed = committed_dir();
    for name in &written {
        let (now, then) = (out.join(name), committed.join(name));
        let now_bytes = std::fs::read(&now).unwrap();
        let then_bytes = std::fs::read(&then).unwrap_or_else(|e| panic!("{}: {e}", then.display()));
        if name == "STUDIES.md" {
            let (now_md, then_md) = (
                String::from_utf8(now_bytes).unwrap(),
                String::from_utf8(then_bytes).unwrap(),
            );
            assert!(
                above_timings(&now_md) == above_timings(&then_md),
                "STUDIES.md is stale: run `cargo run --release -- verify-sim` (new copy in {})",
                out.display()
            );
        } else {
            assert!(
                now_bytes == then_bytes,
                "{name} is stale: run `cargo run --release -- verify-sim` (new copy in {})",
                out.display()
            );
        }
    }
    // no committed chart of a study that is no longer drawn
    for entry in std::fs::read_dir(&committed).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        if name.starts_with("study_") && name.ends_with(".svg") {
            assert!(written.contains(&name), "{name} is committed but no longer written");
        }
    }
    std::fs::remove_dir_all(&out).unwrap();
}
