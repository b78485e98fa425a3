//! Every example in examples/ runs, exits 0, and prints what its header promises,
//! checked against the paper's printed value (at its printed precision), a closed form,
//! or an independent method of the project, as each test says.
//!
//! `cargo test` builds the examples beside the tests (target/PROFILE/examples/); under
//! `cargo test --test examples` alone they are not built, and the first test to need
//! one (missing, or older than its source) builds them with `cargo build --examples`
//! (the outer cargo has released its build lock by the time tests run; a build that
//! does not finish in 10 minutes fails the test instead of hanging it).

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Every example, so that a new one without a test fails here.
const EXAMPLES: [&str; 5] = [
    "hopf_point",
    "convergence",
    "bifurcation_csv",
    "large_sigma",
    "nonlinear_beat",
];

/// target/PROFILE/: this test binary lives in its deps/ folder.
fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the test's own path");
    exe.parent()
        .and_then(Path::parent)
        .expect("target/PROFILE/deps/examples-HASH")
        .to_path_buf()
}

fn example_path(name: &str) -> PathBuf {
    profile_dir()
        .join("examples")
        .join(format!("{name}{}", std::env::consts::EXE_SUFFIX))
}

/// Whether the example's binary exists and is newer than its source (under
/// `--test examples` alone nothing else rebuilds an edited example).
fn is_fresh(name: &str) -> bool {
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("examples/{name}.rs"));
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    match (modified(&example_path(name)), modified(&source)) {
        (Some(binary), Some(source)) => binary >= source,
        _ => false,
    }
}

/// Builds the examples once if any is missing or older than its source, with the
/// profile of this test binary.
fn ensure_built() {
    static BUILT: Mutex<bool> = Mutex::new(false);
    let mut built = BUILT.lock().unwrap_or_else(|e| e.into_inner());
    if *built || EXAMPLES.iter().all(|n| is_fresh(n)) {
        *built = true;
        return;
    }
    let release = profile_dir().file_name().is_some_and(|p| p == "release");
    let mut cargo = Command::new(env!("CARGO"));
    cargo
        .args(["build", "--examples", "--quiet"])
        .args(release.then_some("--release"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null());
    let status = wait_at_most(cargo, Duration::from_secs(600), "cargo build --examples").status;
    assert!(status.success(), "cargo build --examples failed: {status}");
    *built = true;
}

/// Runs `command`, killing it after `limit`.
fn wait_at_most(mut command: Command, limit: Duration, what: &str) -> Output {
    let mut child = command
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("{what}: {e}"));
    let start = Instant::now();
    while child.try_wait().expect("child status").is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("{what} did not finish in {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    child.wait_with_output().expect("child output")
}

/// Runs an example; asserts exit 0 and returns its stdout.
fn run(name: &str, args: &[&str]) -> String {
    ensure_built();
    let mut command = Command::new(example_path(name));
    command.args(args).stdin(Stdio::null());
    let out = wait_at_most(command, Duration::from_secs(120), name);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "example {name} failed ({}):\n{stdout}\n{stderr}",
        out.status
    );
    stdout
}

/// The number that follows `key` in `line` (up to the next space, comma or bracket).
fn number_after(line: &str, key: &str) -> f64 {
    let rest = &line[line.find(key).unwrap_or_else(|| panic!("no '{key}' in '{line}'")) + key.len()..];
    let token: String = rest
        .trim_start()
        .chars()
        .take_while(|c| !matches!(c, ' ' | ',' | '(' | ')' | ';'))
        .collect();
    token
        .parse()
        .unwrap_or_else(|e| panic!("'{token}' after '{key}' in '{line}': {e}"))
}

fn line_with<'a>(text: &'a str, key: &str) -> &'a str {
    text.lines()
        .find(|l| l.contains(key))
        .unwrap_or_else(|| panic!("no line with '{key}' in:\n{text}"))
}

#[test]
fn every_example_has_a_test() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut found: Vec<String> = std::fs::read_dir(&dir)
        .expect("examples/")
        .filter_map(|e| {
            let path = e.ok()?.path();
            let stem = path.file_stem()?.to_string_lossy().into_owned();
            (path.extension()? == "rs").then_some(stem)
        })
        .collect();
    found.sort();
    let mut listed: Vec<String> = EXAMPLES.iter().map(|s| s.to_string()).collect();
    listed.sort();
    assert_eq!(found, listed, "examples/ and EXAMPLES differ");
}

/// Paper Sec. 3.1: sigma0 ~ 37.7, omega0 ~ 191, reproduced by every method at the
/// printed precision; each method's error estimate covers its distance from the
/// 256-bit reference (the "true" column).
#[test]
fn hopf_point_by_every_method_rounds_to_the_papers_values() {
    let out = run("hopf_point", &[]);
    for method in ["shoot", "cheb", "fd4", "fd2", "textbook"] {
        let line = out
            .lines()
            .find(|l| l.split_whitespace().next() == Some(method))
            .unwrap_or_else(|| panic!("no row for {method} in:\n{out}"));
        // method N sigma0 estimate true omega0 estimate true rounded
        let cols: Vec<&str> = line.split_whitespace().collect();
        let num = |k: usize| -> f64 { cols[k].trim_end_matches(',').parse().unwrap() };
        assert_eq!(format!("{:.1}", num(2)), "37.7", "{line}");
        assert_eq!(format!("{:.0}", num(5)), "191", "{line}");
        assert!(
            num(4) <= num(3),
            "{method}: sigma0's estimate misses its true error: {line}"
        );
        assert!(
            num(7) <= num(6),
            "{method}: omega0's estimate misses its true error: {line}"
        );
    }
}

/// Paper Sec. 3.1: fd2 is second order, sigma0 ~ 37.7.
#[test]
fn convergence_study_of_fd2_is_second_order() {
    let out = run("convergence", &[]);
    let line = line_with(&out, "the paper's scheme");
    let order = number_after(line, "fitted order");
    assert!((order - 2.0).abs() < 0.05, "fitted order {order}: {line}");
    assert_eq!(format!("{:.1}", number_after(line, "sigma0 =")), "37.7", "{line}");
}

/// Paper Sec. 3.4: at beta = 0.1 three bifurcation points for
/// 0.1749 < lambda omega0 < 0.2955 (the lower end printed truncated: 0.174988); the
/// peak of sigma(De) at De = 1/sqrt(beta) (closed form); the CSV has its header and a
/// row per point.
#[test]
fn bifurcation_csv_folds_where_the_paper_says() {
    let dir = std::env::temp_dir().join(format!("follower-examples-{}", std::process::id()));
    let path = dir.join("beta-0.1.csv");
    let out = run("bifurcation_csv", &[path.to_str().expect("a UTF-8 temp path")]);
    let folds: Vec<f64> = out
        .lines()
        .filter(|l| l.starts_with("fold:"))
        .map(|l| number_after(l, "lambda omega0 ="))
        .collect();
    assert_eq!(folds.len(), 2, "{out}");
    assert_eq!(format!("{:.4}", (folds[0] * 1e4).floor() / 1e4), "0.1749", "{out}");
    assert_eq!(format!("{:.4}", folds[1]), "0.2955", "{out}");
    assert_eq!(number_after(&out, "lambda omega0 = 0.2:"), 3.0, "{out}");
    let de = number_after(line_with(&out, "peak:"), "(De =");
    assert!((de - 1.0 / 0.1_f64.sqrt()).abs() < 1e-6, "peak at De = {de}");

    let csv = std::fs::read_to_string(&path).expect("the CSV the example wrote");
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("branch,lam,lam_w0,sigma,sigma_over_sigma0,omega,omega_over_omega0,de")
    );
    let rows: Vec<&str> = lines.collect();
    let wrote = number_after(line_with(&out, "wrote"), "(") as usize;
    assert_eq!(rows.len(), wrote, "rows in the file against the count printed");
    assert!(rows.len() > 300, "{} rows", rows.len());
    assert!(rows.iter().all(|r| r.split(',').count() == 8));
    let _ = std::fs::remove_dir_all(&dir);
}

/// sigma = 1e4: cheb's automatic resolution agrees with shooting (the exact
/// characteristic equation, independent of cheb) within cheb's own estimate, for all
/// six eigenvalues.
#[test]
fn large_sigma_spectrum_agrees_with_shooting_within_its_estimate() {
    let out = run("large_sigma", &[]);
    assert!(out.contains("chosen automatically"), "{out}");
    let checks: Vec<&str> = out.lines().filter(|l| l.contains("|cheb - shoot|")).collect();
    assert_eq!(checks.len(), 6, "{out}");
    for line in checks {
        assert!(line.ends_with("(within)"), "{line}");
    }
}

/// Paper Sec. 4.2: peak curvature 3.01 at beta = 0.5, sigma/sigma0 = 1.3,
/// lambda omega0 = 0. The coarse run (N_s = 40, k_s = 1e5) is off the inextensible,
/// continuous filament by its grid and penalty corrections, a few hundredths
/// (verification/simulation/fig_shapes.md): within 0.05 of the printed value.
#[test]
fn nonlinear_beat_peak_curvature_near_the_papers() {
    let out = run("nonlinear_beat", &[]);
    let line = line_with(&out, "peak curvature");
    let curvature = number_after(line, "peak curvature");
    assert!((curvature - 3.01).abs() < 0.05, "{line}");
    // "the simulations qualitatively match the frequency predicted from the linear
    // stability analysis": within 5% here.
    let (sim, linear) = (
        number_after(line, "omega/omega0 ="),
        number_after(line, "(linear analysis"),
    );
    assert!((sim / linear - 1.0).abs() < 0.05, "{line}");
}
