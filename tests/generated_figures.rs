//! The committed generated files are what their commands write now, byte for byte:
//! `follower figures` (verification/paper_figures/) and `follower verify`
//! (verification/REPORT.md and verification/figures/). A staleness guard, not a
//! verification: a failure means "regenerate and commit", e.g.
//! `cargo run --release -- figures --out verification/paper_figures` and
//! `cargo run --release -- verify --out verification`.
//!
//! The one exception is the work-precision study: its numbers are wall times, which
//! differ from run to run and machine to machine. Of it the test compares what does
//! not depend on the clock (the section heading in REPORT.md, the file's presence)
//! and checks that its chart is a well-formed SVG naming every method.
//!
//! Cost (2-core machine, release build): `follower figures` 0.2-0.4 s; `follower
//! verify` 15-17 s of CPU (every method's ladder on every standard quantity, then the
//! timings), run once here.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// A fresh, empty folder under the system's temporary directory.
fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("follower-generated-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(args: &[&str], cwd: &Path) {
    let out = Command::new(env!("CARGO_BIN_EXE_follower"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "follower {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The names of the files (not folders) directly in `dir`.
fn file_names(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.file_type().unwrap().is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every file of `committed` except `skip` equals its namesake in `fresh`, and both
/// folders hold the same files.
fn assert_same_files(committed: &Path, fresh: &Path, skip: &dyn Fn(&str) -> bool) {
    let (names, fresh_names) = (file_names(committed), file_names(fresh));
    assert_eq!(
        names,
        fresh_names,
        "{} holds other files than the command writes",
        committed.display()
    );
    let stale: Vec<&String> = names
        .iter()
        .filter(|n| !skip(n))
        .filter(|n| read(&committed.join(n)) != read(&fresh.join(n)))
        .collect();
    assert!(
        stale.is_empty(),
        "stale in {}: {stale:?} (regenerate and commit)",
        committed.display()
    );
}

/// `svg` is one `<svg>` element whose tags all close in order.
fn assert_well_formed_svg(svg: &str) {
    let mut open: Vec<&str> = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        let end = start + rest[start..].find('>').expect("unclosed tag");
        let tag = &rest[start + 1..end];
        if let Some(closing) = tag.strip_prefix('/') {
            assert_eq!(open.pop(), Some(closing.trim()), "mismatched </{closing}>");
        } else if !tag.ends_with('/') {
            open.push(tag.split_whitespace().next().unwrap_or(""));
        }
        if open.is_empty() {
            assert!(rest[end + 1..].trim().is_empty(), "content after </svg>");
            return assert!(tag == "/svg", "root element is not svg");
        }
        rest = &rest[end + 1..];
    }
    panic!("unclosed elements: {open:?}");
}

#[test]
fn committed_paper_figures_are_current() {
    let dir = temp_dir("figures");
    run(&["figures", "--out", "out"], &dir);
    assert_same_files(&repo("verification/paper_figures"), &dir.join("out"), &|_| false);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn committed_verification_report_and_figures_are_current() {
    let dir = temp_dir("verify");
    run(&["verify", "--out", "out"], &dir);
    let (committed, fresh) = (repo("verification"), dir.join("out"));
    // Timings: not comparable (see the module doc).
    let timed = |name: &str| name.starts_with("workprecision-");
    assert_same_files(&committed.join("figures"), &fresh.join("figures"), &timed);
    for name in file_names(&fresh.join("figures")).iter().filter(|n| timed(n)) {
        let svg = read(&fresh.join("figures").join(name));
        assert_well_formed_svg(&svg);
        for method in ["shoot", "cheb", "fd4", "fd2", "the textbook approach"] {
            assert!(
                svg.contains(&format!(">{method}</text>")),
                "{name}: no {method} in the legend"
            );
        }
        assert_well_formed_svg(&read(&committed.join("figures").join(name)));
    }
    // REPORT.md: identical above the machine-dependent section, whose heading is kept.
    let heading = "## Work-precision";
    let split = |text: &str| -> (String, String) {
        let at = text.find(heading).expect("the work-precision section");
        let line_end = at + text[at..].find('\n').unwrap_or(text.len() - at);
        (text[..at].to_string(), text[at..line_end].to_string())
    };
    let (now, then) = (read(&fresh.join("REPORT.md")), read(&committed.join("REPORT.md")));
    let ((above_now, heading_now), (above_then, heading_then)) = (split(&now), split(&then));
    assert!(
        above_then == above_now,
        "verification/REPORT.md is stale above \"{heading}\""
    );
    assert_eq!(heading_then, heading_now);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The conditioning gallery alone (kappa against sigma, four pseudospectra), which
/// `follower verify` also writes: regenerated by the library in ~3 s and compared byte
/// for byte, so a stale figure shows without the whole report.
#[test]
fn committed_conditioning_gallery_is_current() {
    let dir = temp_dir("conditioning");
    let (files, _) = follower::report::nonnormality::write_gallery(&dir).unwrap();
    assert!(files.len() >= 4, "{files:?}");
    for name in &files {
        let fresh = read(&dir.join(name));
        assert_well_formed_svg(&fresh);
        assert!(
            fresh == read(&repo("verification/figures").join(name)),
            "stale verification/figures/{name} (regenerate with `follower verify --out verification`)"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
