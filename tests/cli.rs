//! The binary: bad input gives a clear message naming the flag and the value as typed,
//! and exit 2; a claim not reproduced or a computation that did not converge exits 1;
//! never a panic; the JSON contracts hold. Every run is in a temporary directory.

use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

mod common;

thread_local! {
    /// CPU seconds of the binaries this test thread has run ([`output`]): cargo runs
    /// each test on a thread of its own, so the difference of two readings is the work
    /// of the runs between them, whatever the machine's load.
    static CHILD_CPU: std::cell::Cell<f64> = const { std::cell::Cell::new(0.0) };
}

/// CPU seconds used so far by the binaries this test ran (see `CHILD_CPU`).
fn child_cpu() -> f64 {
    CHILD_CPU.with(|c| c.get())
}

/// The temporary directory the binary runs in (one per test process).
fn workdir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("follower-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn command(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_follower"));
    c.args(args).current_dir(workdir());
    c
}

fn output(args: &[&str]) -> Output {
    let run = common::run_measured(command(args), common::Bounds::NONE);
    CHILD_CPU.with(|c| c.set(c.get() + run.cpu_seconds));
    run.output
}

fn follower(args: &[&str]) -> (bool, String, String) {
    let out = output(args);
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn fails_cleanly(args: &[&str], expect: &str) {
    let (ok, _, err) = follower(args);
    assert!(!ok, "{args:?} should fail");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    assert!(
        err.to_lowercase().contains(expect),
        "{args:?}: '{err}' lacks '{expect}'"
    );
}

/// Bad input: exit 2, no panic, every `expect` in the message (case as typed), and
/// no placeholder or 300-digit number in it.
fn bad_input(args: &[&str], expect: &[&str]) -> String {
    let out = output(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{args:?} should exit 2: {err}");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    for e in expect {
        assert!(err.contains(e), "{args:?}: '{err}' lacks '{e}'");
    }
    assert!(
        !err.contains("NaN") || args.contains(&"nan"),
        "{args:?}: placeholder in '{err}'"
    );
    let typed = args.iter().map(|a| longest_digit_run(a)).max().unwrap_or(0);
    assert!(
        longest_digit_run(&err) <= typed.max(17),
        "{args:?}: long number in '{err}'"
    );
    err
}

fn longest_digit_run(s: &str) -> usize {
    s.split(|c: char| !c.is_ascii_digit()).map(str::len).max().unwrap_or(0)
}

/// A file where a folder is expected: every write under it fails.
fn blocker() -> PathBuf {
    let path = workdir().join("blocker");
    std::fs::write(&path, "a file, not a folder").unwrap();
    path
}

#[test]
fn bad_sigma_is_rejected() {
    fails_cleanly(&["spectrum", "--sigma", "nan"], "sigma");
    fails_cleanly(&["spectrum", "--sigma", "inf"], "sigma");
    fails_cleanly(&["spectrum", "--sigma", "-3"], "sigma");
    fails_cleanly(&["spectrum", "--sigma", "abc"], "invalid value");
}

#[test]
fn bad_resolution_and_count_are_rejected() {
    for method in ["fd2", "fd4", "cheb"] {
        fails_cleanly(
            &["spectrum", "--sigma", "10", "--method", method, "--n", "2"],
            "invalid --n 2",
        );
    }
    fails_cleanly(
        &["spectrum", "--sigma", "10", "--method", "shoot", "--n", "50"],
        "invalid --n 50",
    );
    fails_cleanly(
        &[
            "spectrum", "--sigma", "10", "--method", "cheb", "--n", "20", "--count", "500",
        ],
        "eigenvalues",
    );
    fails_cleanly(&["spectrum", "--sigma", "10", "--count", "0"], "count");
    // MethodKind is a clap ValueEnum: clap lists the accepted values
    fails_cleanly(
        &["spectrum", "--sigma", "10", "--method", "magic"],
        "possible values: shoot, cheb, fd2, fd4",
    );
}

#[test]
fn bad_critical_range_is_rejected() {
    fails_cleanly(&["critical", "--sigma-max", "nan"], "sigma");
    fails_cleanly(&["critical", "--sigma-min", "50", "--sigma-max", "10"], "sigma");
    fails_cleanly(&["critical", "--step", "0"], "step");
}

/// A range narrower than the default step of 1 is scanned as one interval: it was
/// refused as "invalid --step 1", a flag the user had not typed, with a bound printed
/// as 0.010000000000005116. The least step is shown rounded.
#[test]
fn a_range_narrower_than_the_default_step_is_scanned_as_one_interval() {
    let (ok, out, err) = follower(&[
        "critical",
        "--method",
        "shoot",
        "--sigma-min",
        "37.69",
        "--sigma-max",
        "37.70",
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    // The paper's sigma0 = 37.69 (its printed precision) lies in the range.
    let hopf = v["hopf"].as_array().unwrap();
    assert_eq!(hopf.len(), 1, "{out}");
    assert!((hopf[0]["sigma"].as_f64().unwrap() - 37.695).abs() < 5e-3);
    assert!((v["scan_step"].as_f64().unwrap() - 0.01).abs() < 1e-12);
    let (ok, _, err) = follower(&["critical", "--step", "1e-9"]);
    assert!(!ok);
    assert!(err.contains("invalid --step 1e-9: must be at least 0.002 "), "{err}");
}

#[test]
fn spectrum_json_follows_the_contract() {
    let (ok, out, err) = follower(&[
        "spectrum", "--sigma", "40", "--method", "shoot", "--count", "4", "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["sigma"], 40.0);
    assert_eq!(v["method"], "shoot");
    assert!(v["n"].is_null());
    let eig = v["eigenvalues"].as_array().unwrap();
    assert_eq!(eig.len(), 4);
    let re: Vec<f64> = eig.iter().map(|z| z[0].as_f64().unwrap()).collect();
    assert!(re.windows(2).all(|w| w[0] >= w[1]), "sorted by real part descending");
    // At sigma = 40 the leading pair is unstable: upper member first.
    assert!(eig[0][1].as_f64().unwrap() > 0.0 && eig[1][1].as_f64().unwrap() < 0.0);
}

/// Issue 11: at sigma = 1e4 the argument-principle count once failed ("phase not
/// resolved"). Now it certifies the leading pair, 2.4803e7 +- 9636i as the issue
/// prints it (the 512-bit reference gives 24803352.4386 + 9636.2814i).
#[test]
fn shooting_spectrum_at_sigma_ten_thousand_is_the_complex_pair() {
    let (ok, out, err) = follower(&[
        "spectrum", "--sigma", "10000", "--method", "shoot", "--count", "2", "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let eig = v["eigenvalues"].as_array().unwrap();
    assert_eq!(eig.len(), 2);
    for (z, sign) in eig.iter().zip([1.0, -1.0]) {
        let (re, im) = (z[0].as_f64().unwrap(), z[1].as_f64().unwrap());
        assert!((re - 2.4803e7).abs() <= 1e3, "{re}");
        assert!((im - sign * 9636.0).abs() <= 1.0, "{im}");
    }
}

#[test]
fn critical_json_follows_the_contract() {
    let (ok, out, err) = follower(&["critical", "--method", "shoot", "--sigma-max", "60", "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["method"], "shoot");
    let hopf = v["hopf"].as_array().unwrap();
    assert_eq!(hopf.len(), 1);
    assert!(hopf[0]["sigma"].is_f64() && hopf[0]["omega"].is_f64());
    assert_eq!(hopf[0]["deta_dsigma"].as_array().unwrap().len(), 2);
    let ep = v["exceptional"].as_array().unwrap();
    assert_eq!(ep.len(), 1);
    assert!(ep[0]["sigma"].is_f64() && ep[0]["eta"].is_f64());
}

/// Once `critical --method cheb --sigma-max 1000` refused its default N = 24 and sent
/// the user to `spectrum` for one: without `--n` it now chooses as `spectrum` does at
/// the top of the range, and says so. The third Hopf point (near 402.4) against
/// shooting's (exact characteristic equation) within both estimates.
#[test]
fn critical_chooses_its_resolution_where_the_default_is_too_coarse() {
    let range = ["--sigma-min", "390", "--sigma-max", "410", "--json"];
    let run = |method: &str| {
        let (ok, out, err) = follower(&[&["critical", "--method", method], &range[..]].concat());
        assert!(ok, "{method}: {err}");
        serde_json::from_str::<serde_json::Value>(&out).unwrap()
    };
    let (cheb, shoot) = (run("cheb"), run("shoot"));
    assert!(cheb["n"].as_u64().unwrap() > 24, "{}", cheb["n"]);
    assert!(cheb["resolution_choice"].as_str().unwrap().starts_with("chosen"));
    assert!(
        shoot.get("resolution_choice").is_none(),
        "shooting has no resolution to choose"
    );
    let (c, s) = (&cheb["hopf"][0], &shoot["hopf"][0]);
    let difference = (c["sigma"].as_f64().unwrap() - s["sigma"].as_f64().unwrap()).abs();
    let allowed = c["sigma_error"].as_f64().unwrap() + s["sigma_error"].as_f64().unwrap();
    assert!(
        difference <= allowed,
        "cheb {} vs shoot {}: {difference:.1e} > {allowed:.1e}",
        c["sigma"],
        s["sigma"]
    );
    // A fixed --n too coarse is still refused, naming it.
    bad_input(
        &["critical", "--method", "cheb", "--n", "24", "--sigma-max", "1000"],
        &["--n '24'"],
    );
}

/// The sigmas of `critical --json`'s Hopf points, exceptional points and real
/// crossings, and its unpolished events.
fn critical_points(args: &[&str]) -> [Vec<f64>; 3] {
    let (ok, out, err) = follower(&[&["critical", "--json"], args].concat());
    assert!(ok, "{args:?}: {err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        json["unpolished"].as_array().unwrap().len(),
        0,
        "{args:?}: {}",
        json["unpolished"]
    );
    ["hopf", "exceptional", "real_crossings"].map(|key| {
        json[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["sigma"].as_f64().unwrap())
            .collect()
    })
}

/// A coarse `--step` once missed events silently or blamed a flag never typed:
/// `critical --step 100` listed no Hopf point of [0, 200] (cheb, fd4: the pair forms
/// and crosses within one step), `--step 50` listed an exceptional point at the grid
/// point 100 that is none (a jump between pairs), and shooting's Newton left the force
/// range and was reported as "invalid --sigma -73.48" (exit 2). At any step every
/// method lists the paper's two Hopf points (sigma0 = 37.7, the second crossing at
/// 174.6, as printed) and Beck's exceptional point 20.05 with the second at 127.81
/// (shooting's default scan, exact characteristic equation), and nothing else.
/// An event the textbook method cannot polish on [0, 1000] read "a exceptional event
/// ... did not converge after 0 iterations" (a check, not an iteration).
#[test]
fn an_unpolished_event_reads_as_english() {
    let out = output(&["critical", "--method", "textbook", "--sigma-max", "1000"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("error: an exceptional point seen in sigma ["), "{err}");
    assert!(
        !err.contains("after 0 iterations") && !err.contains("a exceptional"),
        "{err}"
    );
}

#[test]
fn a_coarse_step_finds_every_event_of_the_range() {
    for method in ["shoot", "cheb", "fd4"] {
        for step in ["50", "100"] {
            let [hopf, exceptional, crossings] = critical_points(&["--method", method, "--step", step]);
            let rounded = |v: &[f64], scale: f64| v.iter().map(|s| (s * scale).round() / scale).collect::<Vec<_>>();
            assert_eq!(rounded(&hopf, 10.0), [37.7, 174.6], "{method} --step {step}");
            assert_eq!(rounded(&exceptional, 100.0), [20.05, 127.81], "{method} --step {step}");
            assert!(crossings.is_empty(), "{method} --step {step}: {crossings:?}");
        }
    }
}

/// With a fixed count of 8 the scan's window filled with eigenvalues of `Re eta > 0`
/// past sigma ~ 500 and `critical --sigma-max 1000` missed every event beyond: the
/// paper's problem has 8 such values at sigma = 1000, and its fourth Hopf point (near
/// 736.1) and exceptional points near 588.7 and 939.4 were not listed, nor the pinned
/// base's real crossings past 296.6. Two independent methods, shooting (exact
/// characteristic equation) and cheb (collocation, its resolution chosen for the
/// range), now list the same points, to 1e-6 relative; the counts are what the
/// spectra say (`follower spectrum --sigma 1000 --count 12`: 4 pairs with
/// `Re eta > 0` on the clamped base, 9 real values and the rigid mode on the pinned).
#[test]
fn a_wide_range_scans_past_the_eighth_eigenvalue() {
    for (base, hopf_count, exceptional_count, crossing_count) in [("clamped", 4, 5, 0), ("pinned", 0, 0, 9)] {
        let range = ["--base", base, "--sigma-max", "1000"];
        let shoot = critical_points(&[&["--method", "shoot"], &range[..]].concat());
        let cheb = critical_points(&[&["--method", "cheb"], &range[..]].concat());
        let counts = [hopf_count, exceptional_count, crossing_count];
        for (kind, ((s, c), count)) in shoot.iter().zip(&cheb).zip(counts).enumerate() {
            assert_eq!(s.len(), count, "{base}: shoot's {kind}: {s:?}");
            assert_eq!(c.len(), count, "{base}: cheb's {kind}: {c:?}");
            for (a, b) in s.iter().zip(c) {
                assert!((a - b).abs() <= 1e-6 * a, "{base}: shoot {a} vs cheb {b}");
            }
        }
    }
}

/// cheb's trust test cannot confirm the guard values of a scan to sigma = 4000 (near
/// the exceptional point at 3884.05 it stops at the 18th of 21): once "invalid --n
/// '96'", a flag the user had not typed, after the N it chose itself.
#[test]
fn a_range_cheb_cannot_list_names_the_range_and_the_method_that_can() {
    let err = bad_input(
        &["critical", "--method", "cheb", "--sigma-max", "4000"],
        &["invalid --sigma-max 4000", "--method shoot"],
    );
    assert!(!err.contains("invalid --n"), "{err}");
}

#[test]
fn converge_json_follows_the_contract() {
    let (ok, out, err) = follower(&[
        "converge",
        "--method",
        "fd4",
        "--quantity",
        "sigma0",
        "--ladder",
        "50,100,200,400",
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["method"], "fd4");
    assert_eq!(v["quantity"], "sigma0");
    assert!(v["reference"].is_f64());
    assert_eq!(v["kind"], "algebraic");
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    for r in rows {
        assert!(r["n"].is_u64() && r["value"].is_f64() && r["error"].is_f64());
    }
    assert!(rows[0]["order"].is_null() && rows[1]["order"].is_f64());
    assert!(v["fitted_order"].is_f64());
}

/// A rung too coarse for its quantity once read "no value (--count 4: ...)", a flag
/// `converge` does not have.
#[test]
fn a_rung_too_coarse_names_no_flag_the_study_lacks() {
    let (ok, out, err) = follower(&[
        "converge",
        "--method",
        "fd2",
        "--quantity",
        "exceptional",
        "--ladder",
        "8,16,32",
    ]);
    assert!(ok, "{err}");
    assert!(
        out.contains("n = 8: no value (method fd2 at this resolution resolves only"),
        "{out}"
    );
    assert!(!out.contains("--count"), "{out}");
}

#[test]
fn converge_rejects_bad_ladders_and_quantities() {
    fails_cleanly(
        &[
            "converge",
            "--method",
            "fd2",
            "--quantity",
            "sigma0",
            "--ladder",
            "100,50",
        ],
        "increas",
    );
    fails_cleanly(
        &["converge", "--method", "fd2", "--quantity", "sigma0", "--ladder", "2,4"],
        "invalid --ladder '2'",
    );
    fails_cleanly(
        &["converge", "--method", "fd2", "--quantity", "nonsense"],
        "unknown quantity",
    );
}

/// `--lam-w0-max 1e-3` listed the peak at lambda omega0 = 0.717 as if the curve drawn
/// reached it.
#[test]
fn a_peak_past_the_curve_drawn_says_so() {
    let (ok, out, err) = follower(&["bifurcation", "--beta", "0.5", "--lam-w0-max", "1e-3"]);
    assert!(ok, "{err}");
    assert!(
        out.lines().next().unwrap_or_default().contains("past the curve drawn"),
        "{out}"
    );
    let (ok, out, err) = follower(&["bifurcation", "--beta", "0.5"]);
    assert!(ok, "{err}");
    assert!(!out.contains("past the curve drawn"), "{out}");
}

#[test]
fn bifurcation_json_follows_the_contract() {
    let (ok, out, err) = follower(&["bifurcation", "--beta", "0.1", "--points", "40", "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["beta"], 0.1);
    let branches = v["branches"].as_array().unwrap();
    assert_eq!(branches.len(), 3, "beta = 0.1 folds twice in lambda");
    for key in [
        "lam",
        "lam_w0",
        "sigma",
        "sigma_over_sigma0",
        "omega",
        "omega_over_omega0",
        "de",
    ] {
        assert!(branches[0][0][key].is_f64(), "{key}");
    }
    for key in ["lam_w0", "sigma_over_sigma0", "omega_over_omega0", "de"] {
        assert!(v["peak"][key].is_f64(), "{key}");
    }
    assert_eq!(v["folds"].as_array().unwrap().len(), 2);
}

#[test]
fn bad_viscoelastic_input_is_rejected() {
    fails_cleanly(&["bifurcation", "--beta", "0"], "beta");
    fails_cleanly(&["bifurcation", "--beta", "1.2"], "beta");
    fails_cleanly(&["bifurcation", "--beta", "nan"], "beta");
    fails_cleanly(
        &[
            "frequency",
            "--beta",
            "0.5",
            "--sigma-over-sigma0",
            "5",
            "--lam-w0",
            "1",
        ],
        "second crossing",
    );
    fails_cleanly(
        &[
            "frequency",
            "--beta",
            "0.5",
            "--sigma-over-sigma0",
            "1.1",
            "--lam-w0",
            "-1",
        ],
        "lambda",
    );
    fails_cleanly(&["asymptotics", "--beta", "-0.5"], "beta");
    let (ok, out, _) = follower(&[
        "frequency",
        "--beta",
        "0.5",
        "--sigma-over-sigma0",
        "5",
        "--lam-w0",
        "1",
        "--beyond-second-crossing",
        "--json",
    ]);
    assert!(ok && out.contains("omega_ratio"));
}

#[test]
fn simulate_linear_phase_reports_the_eigenvalue_next_to_the_linear_one() {
    let (ok, out, err) = follower(&[
        "simulate",
        "--sigma-over-sigma0",
        "1.3",
        "--ns",
        "20",
        "--dt",
        "1e-4",
        "--linear",
        "--scheme",
        "bdf2",
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["mode"], "linear");
    // Coarse N_s = 20: within a few percent of the linear analysis (the module's tests
    // measure the convergence in N_s, dt and k_s).
    assert!(v["relative_difference"].as_f64().unwrap() < 0.05);
    // Below the first exceptional point (issue 11: it ran 7-33 s, then failed on a
    // singular Prony fit): a real decay, fitted in well under a second of simulated work.
    let (ok, out, err) = follower(&["simulate", "--sigma", "10", "--linear", "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["linear_eta"][1].as_f64(), Some(0.0), "{out}");
    assert!(v["relative_difference"].as_f64().unwrap() < 2e-3, "{out}");
    fails_cleanly(&["simulate", "--sigma", "nan"], "sigma");
    fails_cleanly(&["simulate", "--sigma", "40", "--dt", "-1"], "dt");
    fails_cleanly(&["simulate", "--sigma", "40", "--scheme", "rk4"], "scheme");
    fails_cleanly(&["simulate", "--sigma", "40", "--beta", "2"], "beta");
    // the linear fit is next to the linear analysis: both as [re, im]
    assert!(v["linear_eta"].as_array().unwrap().len() == 2 && v["lsa_eta"].as_array().unwrap().len() == 2);
    assert!(v["frequency"].is_null() && v["seconds"].as_f64().unwrap() > 0.0);
}

/// A settled beat: the JSON keys, the two frequency estimates within the FFT
/// resolution of each other, and the shapes and kymograph written as SVG.
#[test]
fn simulate_beat_json_and_plots() {
    let dir = std::env::temp_dir().join(format!("follower-cli-beat-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (shapes, kymo) = (dir.join("shapes.svg"), dir.join("kymo.svg"));
    let (ok, out, err) = follower(&[
        "simulate",
        "--sigma-over-sigma0",
        "1.3",
        "--beta",
        "0.5",
        "--lam-w0",
        "3.5",
        "--ns",
        "16",
        "--dt",
        "1e-4",
        "--scheme",
        "bdf2",
        "--periods",
        "4",
        "--json",
        "--plot-shapes",
        shapes.to_str().unwrap(),
        "--plot-kymograph",
        kymo.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in ["frequency", "tip_amplitude", "max_curvature", "seconds"] {
        assert!(v[key].as_f64().unwrap() > 0.0, "{key}: {v}");
    }
    assert!(v["linear_eta"].is_null() && v["settled"] == true && v["steps"].as_u64().unwrap() > 0);
    let (w, f, r) = (
        v["frequency"].as_f64().unwrap(),
        v["frequency_fft"].as_f64().unwrap(),
        v["frequency_fft_resolution"].as_f64().unwrap(),
    );
    assert!((w - f).abs() <= r, "{w} {f} {r}");
    for path in [&shapes, &kymo] {
        assert!(
            std::fs::read_to_string(path).unwrap().starts_with("<svg"),
            "{}",
            path.display()
        );
    }
    std::fs::remove_dir_all(&dir).ok();
    // plots need a beat; too few periods; unknown sweeps; stable rest state
    fails_cleanly(
        &[
            "simulate",
            "--sigma-over-sigma0",
            "1.3",
            "--ns",
            "16",
            "--linear",
            "--plot-shapes",
            "x.svg",
        ],
        "settled beat",
    );
    fails_cleanly(&["simulate", "--sigma-over-sigma0", "1.3", "--periods", "1"], "periods");
    fails_cleanly(&["simulate", "--sigma-over-sigma0", "0.9", "--ns", "16"], "stable");
    fails_cleanly(&["sweep-sim", "spirals"], "possible values: shapes, vcc");
    fails_cleanly(&["sweep-sim", "shapes", "--ns", "4"], "segments");
    fails_cleanly(&["sweep-sim", "shapes", "--lam-w0", "nan"], "lam");
}

/// Issue 10 item 5: bad input and usage exit 2 (not 1, the code of a failed claim).
#[test]
fn bad_input_exits_2() {
    // The message is claims.rs's (`invalid --only NaN: ...` until it uses Error::InvalidText):
    // the exit code and the id are checked here; `bad_input` once the NaN has gone.
    let out = output(&["check", "--only", "nosuch"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.code() == Some(2) && err.contains("--only") && err.contains("'nosuch'"),
        "{err}"
    );
    // The valid ids are listed (an installed Python module has no claims.toml beside it).
    assert!(err.contains("the ids are sigma0, omega0,"), "{err}");
    bad_input(
        &["simulate", "--sigma", "40", "--scheme", "BE"],
        &["'BE'", "--scheme", "be, bdf2"],
    );
    bad_input(&["spectrum", "--sigma", "1e300"], &["'1e300'", "--sigma", "[0, 10000]"]);
    bad_input(&["spectrum", "--sigma", "nan"], &["'nan'", "--sigma", "finite"]);
    bad_input(&["sweep-sim", "spirals"], &["'spirals'", "shapes, vcc"]);
    bad_input(
        &["converge", "--method", "fd2", "--quantity", "nonsense"],
        &["nonsense"],
    );
}

/// Issue 10 item 6: each message names the flag and the value as typed, never the
/// library's converted quantity (lambda from lambda omega0) or an internal name.
#[test]
fn messages_name_the_flag_and_value_as_typed() {
    let lam = [
        "frequency",
        "--beta",
        "0.9",
        "--sigma-over-sigma0",
        "1.1",
        "--lam-w0",
        "-1",
    ];
    let err = bad_input(&lam, &["'-1'", "--lam-w0"]);
    assert!(!err.contains("0.0052"), "the converted lambda leaks: {err}");
    // Once "invalid --beta 4.95": the ratio (1 - beta)/(2 sqrt(beta)) the curve's peak
    // needs, not the beta typed. The least beta whose whole curve stays below the
    // second crossing's ratio 4.4546 solves (1 - beta)/(2 sqrt(beta)) = 4.4546: 0.0123.
    let err = bad_input(&["bifurcation", "--beta", "0.01"], &["--beta 0.01:", "beta >= 0.0123"]);
    assert!(!err.contains("--beta 4.95"), "the converted ratio leaks: {err}");
    // Once "invalid --n 16" (a flag not typed), after running every rung.
    let err = bad_input(
        &[
            "converge",
            "--method",
            "cheb",
            "--quantity",
            "sigma0",
            "--ladder",
            "16,16,24",
        ],
        &["--ladder '16,16,24'", "increase strictly: 16 follows 16"],
    );
    assert!(!err.contains("--n"), "{err}");
    // Once 151 digits of De = 1/sqrt(beta) = 1e150 (and 150 of the ratio), by `{:.4}`.
    let err = bad_input(&["asymptotics", "--beta", "1e-300"], &["--beta 1e-300:", "De = 1e150 "]);
    assert!(err.len() < 400, "{err}");
    assert!(
        follower(&["bifurcation", "--beta", "0.0124"]).0,
        "beta = 0.0124 is within the range"
    );
    // Once "method shoot at this resolution resolves only 60": shooting has no resolution.
    let count = ["spectrum", "--sigma", "40", "--method", "shoot", "--count", "5000"];
    let err = bad_input(&count, &["--count 5000", "shoot certifies only"]);
    assert!(!err.contains("resolution"), "{err}");
    // Once a rung of 10^-20 failed in the Newton and the message named the rung left.
    let ladder = [
        "converge",
        "--method",
        "shoot",
        "--quantity",
        "sigma0",
        "--ladder",
        "10,20",
    ];
    bad_input(&ladder, &["--ladder '20'", "[3, 16]"]);
    bad_input(&["simulate", "--sigma", "40", "--lam-w0", "-1"], &["'-1'", "--lam-w0"]);
    bad_input(&["simulate", "--sigma", "40", "--lam", "-1"], &["'-1'", "--lam <"]);
    bad_input(&["simulate", "--sigma", "40", "--dt", "1e300"], &["'1e300'", "--dt"]);
    bad_input(&["simulate", "--sigma", "40", "--dt", "nan"], &["'nan'", "--dt"]);
    // a step too coarse for the beat: named by the flag, with the period it must resolve
    bad_input(&["simulate", "--sigma", "40", "--dt", "1e-2"], &["--dt 0.01", "period"]);
    bad_input(&["simulate", "--sigma", "40", "--ns", "0"], &["--ns 0", "segments"]);
    bad_input(&["simulate", "--sigma", "40", "--ks", "0"], &["'0'", "--ks"]);
    bad_input(&["simulate", "--sigma", "40", "--ks", "1e300"], &["'1e300'", "--ks"]);
    bad_input(&["simulate", "--sigma", "40", "--beta", "inf"], &["'inf'", "--beta"]);
    bad_input(
        &["simulate", "--sigma-over-sigma0", "1e300"],
        &["--sigma-over-sigma0 1e300"],
    );
    bad_input(
        &["simulate", "--sigma-over-sigma0", "-1"],
        &["'-1'", "--sigma-over-sigma0"],
    );
    bad_input(
        &["simulate", "--sigma", "40", "--ns", "16", "--periods", "99999999999"],
        &["99999999999 periods", "--periods"],
    );
    bad_input(
        &["bifurcation", "--beta", "0.1", "--lam-w0-max", "0"],
        &["--lam-w0-max 0", "at least 1e-3"],
    );
    // It exited 0 with no branch (issue 11).
    bad_input(
        &["bifurcation", "--beta", "0.1", "--lam-w0-max", "1e-300"],
        &["--lam-w0-max 1e-300", "at least 1e-3"],
    );
    bad_input(
        &["bifurcation", "--beta", "0.1", "--lam-w0-max", "-1"],
        &["'-1'", "--lam-w0-max"],
    );
    bad_input(&["bifurcation", "--beta", "0.1", "--points", "0"], &["'0'", "--points"]);
    bad_input(
        &["bifurcation", "--beta", "0.1", "--points", "1000000000"],
        &["--points"],
    );
    bad_input(&["bifurcation", "--beta", "1"], &["--beta 1", "Newtonian"]);
    bad_input(&["asymptotics", "--beta", "nan"], &["'nan'", "--beta"]);
    bad_input(
        &["critical", "--step", "1e-300"],
        &["--step 1e-300", "at most 1e5 steps"],
    );
    bad_input(&["critical", "--step", "-1"], &["'-1'", "--step"]);
    bad_input(&["critical", "--sigma-min", "inf"], &["'inf'", "--sigma-min"]);
    bad_input(
        &["critical", "--sigma-min", "50", "--sigma-max", "10"],
        &["--sigma-max 10"],
    );
    let f = [
        "frequency",
        "--beta",
        "0.9",
        "--sigma-over-sigma0",
        "1.048",
        "--lam-w0",
        "1e300",
    ];
    bad_input(&f, &["'1e300'", "--lam-w0"]);
    bad_input(
        &[
            "frequency",
            "--beta",
            "0.9",
            "--sigma-over-sigma0",
            "1e300",
            "--lam-w0",
            "1",
        ],
        &["--sigma-over-sigma0 1e300"],
    );
    bad_input(&["reference", "--bits", "0"], &["'0'", "--bits"]);
    bad_input(&["sweep-sim", "vcc", "--c", "-1"], &["'-1'", "--c"]);
    // Once "invalid --beta 0": beta(c) underflowed, and the message named a flag not typed.
    let err = bad_input(&["sweep-sim", "vcc", "--c", "0,1e300"], &["--c 1e300", "ppm"]);
    assert!(!err.contains("--beta"), "{err}");
    bad_input(&["sweep-sim", "shapes", "--lam-w0", "1,inf"], &["'inf'", "--lam-w0"]);
    bad_input(
        &["sweep-sim", "shapes", "--extrapolate-ns", "4"],
        &["--extrapolate-ns 4"],
    );
    bad_input(&["sweep-sim", "shapes", "--dt", "0"], &["'0'", "--dt"]);
    // a text input: the path as typed, no numeric placeholder
    let plots = [
        "simulate",
        "--sigma-over-sigma0",
        "1.3",
        "--linear",
        "--plot-kymograph",
        "k.svg",
    ];
    bad_input(&plots, &["--plot-kymograph 'k.svg'", "settled beat"]);
}

/// Integers too large for their type, or for the method, are exit-2 errors.
/// Integer flags once answered `1e3` and `3.5` with clap's "invalid digit found in
/// string".
#[test]
fn integers_not_in_digits_are_asked_for_in_digits() {
    let digits = "whole number written in digits";
    bad_input(&["spectrum", "--sigma", "40", "--count", "1e3"], &["--count", digits]);
    bad_input(&["spectrum", "--sigma", "40", "--n", "3.5"], &["--n", digits]);
    bad_input(
        &["pseudospectra", "--sigma", "40", "--grid", "1e2"],
        &["--grid", digits],
    );
    bad_input(
        &["pseudospectra", "--sigma", "40", "--grid", "2"],
        &["--grid", "[8, 400]"],
    );
    bad_input(
        &["bifurcation", "--beta", "0.5", "--points", "2e2"],
        &["--points", digits],
    );
    bad_input(
        &["simulate", "--sigma", "40", "--periods", "1e9"],
        &["--periods", digits],
    );
}

#[test]
fn huge_integers_are_rejected() {
    let huge = "99999999999999999999999";
    bad_input(&["spectrum", "--sigma", "10", "--n", huge], &["--n", "too large"]);
    bad_input(
        &["spectrum", "--sigma", "10", "--n", "999999999999"],
        &["--n 999999999999"],
    );
    bad_input(
        &["spectrum", "--sigma", "10", "--count", "999999999999"],
        &["--count 999999999999"],
    );
    bad_input(
        &["bifurcation", "--beta", "0.1", "--points", huge],
        &["--points", "too large"],
    );
    bad_input(&["simulate", "--sigma", "40", "--ns", huge], &["--ns", "too large"]);
    bad_input(&["reference", "--bits", huge], &["--bits"]);
    let ladder = [
        "converge",
        "--method",
        "fd2",
        "--quantity",
        "sigma0",
        "--ladder",
        "100,999999999999",
    ];
    bad_input(&ladder, &["--ladder '999999999999'"]);
}

/// Once the summary and the not-reproduced message pointed to paper_checks/REPORT.md
/// (the committed report) when `--report` had written this run's elsewhere.
#[test]
fn check_points_to_the_report_it_wrote() {
    let only = "sigma0,simulation_peak_curvatures";
    let out = output(&["check", "--only", only, "--report", "own/checks.md"]);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    // The simulated peak curvatures are the one claim not reproduced: exit 1.
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stdout.contains("(details: own/checks.md)"), "{stdout}");
    assert!(stderr.contains("(details: own/checks.md)"), "{stderr}");
    assert!(workdir().join("own/checks.md").is_file());
    let (_, stdout, _) = follower(&["check", "--only", "sigma0"]);
    assert!(stdout.contains("(details: paper_checks/REPORT.md)"), "{stdout}");
}

/// An output path that cannot be written is an I/O error with the path, exit 2, and
/// it comes before the computation, not after it.
#[test]
fn unwritable_outputs_name_the_path() {
    let b = blocker();
    let under = |f: &str| b.join(f).to_str().unwrap().to_string();
    bad_input(&["check", "--report", "/"], &["/:"]);
    bad_input(&["check", "--only", "sigma0", "--report", &under("r.md")], &["blocker"]);
    for cmd in ["figures", "verify", "verify-sim"] {
        let start = child_cpu();
        bad_input(&[cmd, "--out", &under("out")], &["blocker"]);
        assert!(child_cpu() - start < 5.0, "{cmd} computed before failing");
    }
    bad_input(&["sweep-sim", "vcc", "--out", &under("out")], &["blocker"]);
    bad_input(&["reference", "--out", &under("r.toml")], &["blocker"]);
    let plot = [
        "converge",
        "--method",
        "fd2",
        "--quantity",
        "sigma0",
        "--ladder",
        "50,100",
        "--plot",
    ];
    bad_input(&[&plot[..], &[under("c.svg").as_str()]].concat(), &["blocker"]);
}

/// Below the exceptional point the leading viscous eigenvalue is real: the frequency
/// comparison says so instead of printing NaN.
#[test]
fn frequency_without_oscillation_says_so() {
    let (ok, out, err) = follower(&[
        "frequency",
        "--beta",
        "0.9",
        "--sigma-over-sigma0",
        "0",
        "--lam-w0",
        "4",
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("no frequency") && !out.contains("NaN"), "{out}");
}

/// `| head -1`: the reader closes the pipe; the program ends without a panic.
#[test]
fn closed_pipe_is_not_a_panic() {
    let mut child = command(&["bifurcation", "--beta", "0.1", "--csv", "--points", "5000"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(first.starts_with("branch,lam,"), "{first}");
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(out.status.code(), Some(0), "{err}");
}

/// Issue 11: `spectrum --sigma 2500` refused ("resolves only 0") without saying that
/// a larger N works. Without --n cheb now chooses its resolution; a fixed --n that
/// resolves too few says so, names --n and says to omit it.
#[test]
fn large_forces_choose_their_resolution_or_say_how() {
    let (ok, out, err) = follower(&["spectrum", "--sigma", "2500", "--count", "6", "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["resolution_choice"], "automatic");
    let n = v["n"].as_u64().unwrap() as usize;
    let tried: Vec<u64> = v["tried"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap())
        .collect();
    assert!(tried.contains(&(n as u64)) && n > 24, "n = {n}, tried {tried:?}");
    let start = child_cpu();
    bad_input(
        &["spectrum", "--sigma", "2500", "--count", "6", "--n", "24"],
        &["--n 24", "resolves only", "omit it"],
    );
    assert!(child_cpu() - start < 10.0, "{} CPU s", child_cpu() - start);
}

/// `spectrum --json` carries an error estimate and a condition number per eigenvalue,
/// in the eigenvalues' order, and says how the estimates were obtained.
#[test]
fn spectrum_json_has_errors_and_condition_numbers() {
    for method in ["shoot", "cheb", "fd4", "fd2"] {
        let (ok, out, err) = follower(&[
            "spectrum", "--sigma", "37.7", "--method", method, "--count", "4", "--json",
        ]);
        assert!(ok, "{method}: {err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let eig = v["eigenvalues"].as_array().unwrap();
        for field in ["errors", "condition", "resolved"] {
            assert_eq!(v[field].as_array().unwrap().len(), eig.len(), "{method}: {field}");
        }
        for e in v["errors"].as_array().unwrap() {
            assert!(e.as_f64().is_some_and(|e| e > 0.0 && e < 1e-2), "{method}: {e}");
        }
        assert!(v["error_method"].as_str().unwrap().len() > 10);
    }
}

/// Issue 11: `spectrum --sigma 10000 --method fd2 --n 32` printed two real eigenvalues
/// (the truth is the pair 2.4803e7 +- 9636i) with exit 0 and no warning. Now each is
/// marked NOT RESOLVED and stderr says so; with --tol the exit code is 1.
#[test]
fn an_unresolved_spectrum_says_so() {
    let args = [
        "spectrum", "--sigma", "10000", "--method", "fd2", "--n", "32", "--count", "2",
    ];
    let (ok, out, err) = follower(&args);
    assert!(ok, "{err}");
    assert_eq!(out.matches("NOT RESOLVED").count(), 2, "{out}");
    assert!(err.contains("not resolved"), "{err}");
    let mut with_tol = args.to_vec();
    with_tol.extend(["--tol", "1e-6"]);
    let out = output(&with_tol);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--tol"));
}

/// A tolerance below the method's floor is not met: exit 1 after the table, with the
/// chosen N and the estimates printed; a tolerance outside [1e-16, 0.1] is bad input.
#[test]
fn tolerances_are_checked() {
    let out = output(&["spectrum", "--sigma", "37.7", "--tol", "1e-15", "--count", "2"]);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("NOT met") && text.contains("above --tol"), "{text}");
    let (ok, _, err) = follower(&["spectrum", "--sigma", "37.7", "--tol", "1e-10", "--count", "2"]);
    assert!(ok, "{err}");
    for bad in ["nan", "0", "1", "-1e-8", "1e-20", "inf"] {
        bad_input(&["spectrum", "--sigma", "37.7", "--tol", bad], &["--tol"]);
    }
}

/// Output names match input names: methods with their resolution as `cheb N = 24`,
/// schemes as `be`/`bdf2`, merge directions as in the JSON.
#[test]
fn output_names_match_input_names() {
    let (ok, out, err) = follower(&[
        "spectrum", "--sigma", "40", "--method", "cheb", "--n", "24", "--count", "2",
    ]);
    assert!(ok && out.contains("method cheb N = 24"), "{out}{err}");
    let (ok, out, err) = follower(&["critical", "--method", "cheb", "--sigma-max", "60"]);
    assert!(
        ok && out.contains("real_to_complex") && !out.contains("RealToComplex"),
        "{out}{err}"
    );
    let (ok, out, err) = follower(&["critical", "--method", "cheb", "--sigma-max", "60", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(ok && v["exceptional"][0]["merge"] == "real_to_complex", "{out}{err}");
    let (ok, out, err) = follower(&["bifurcation", "--beta", "0.5", "--points", "8"]);
    assert!(
        ok && out.contains("cheb N = 24") && !out.contains("Some("),
        "{out}{err}"
    );
    for scheme in ["be", "bdf2"] {
        let args = [
            "simulate",
            "--sigma-over-sigma0",
            "1.3",
            "--ns",
            "16",
            "--dt",
            "1e-4",
            "--linear",
            "--json",
            "--scheme",
            scheme,
        ];
        let (ok, out, err) = follower(&args);
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert!(ok && v["scheme"] == scheme, "{out}{err}");
    }
}

/// `check`: a legend of the verdicts under the table, and on exit 1 the ids of the
/// claims not reproduced on stderr (the ids as the JSON gives them).
#[test]
fn check_names_the_claims_not_reproduced() {
    let (_, json, _) = follower(&["check", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let failed: Vec<&str> = v["claims"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["verdict"] == "not_reproduced")
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    let out = output(&["check"]);
    let (text, err) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(text.contains("erratum: ") && text.contains("pending: "), "{text}");
    assert!(text.ends_with('\n'));
    assert_eq!(out.status.code(), Some(if failed.is_empty() { 0 } else { 1 }), "{err}");
    for id in &failed {
        assert!(err.contains(id), "{id} not on stderr: {err}");
    }
}

/// Work that would run for minutes is refused before it starts, with the flag that
/// drives the cost, the estimate and the way out (issue 11: `spectrum --method fd2
/// --count 1000` ran for minutes, `simulate --ns 100000` for hours).
#[test]
fn work_past_its_bound_is_refused_at_once() {
    let start = child_cpu();
    let limit = ["past the 180 s time limit", "--no-time-limit"];
    let cases: [(&[&str], &str); 6] = [
        (
            &["spectrum", "--sigma", "10", "--method", "fd2", "--count", "1000"],
            "--count 1000",
        ),
        (&["simulate", "--sigma", "50", "--ns", "100000"], "--ns 100000"),
        (
            &["simulate", "--sigma", "50", "--ns", "100000", "--linear"],
            "--ns 100000",
        ),
        (&["simulate", "--sigma", "50", "--dt", "1e-7"], "--dt 1e-7"),
        (&["sweep-sim", "vcc", "--ns", "100000", "--out", "sw"], "--ns 100000"),
        // A scan estimated from one timed spectrum (~0.6 s at N = 32768 on an idle
        // machine): 2001 points, tracked at ~0.3 of a spectrum each (issue 13), and as
        // much again to polish (~720 s) are past the limit. (At --step 1, ~72 s, under it.)
        (
            &["critical", "--method", "fd2", "--n", "32768", "--step", "0.1"],
            "--step 0.1",
        ),
    ];
    for (args, flag) in cases {
        let err = bad_input(args, &[flag, limit[0], limit[1]]);
        assert!(err.contains("estimated ~"), "{err}");
    }
    assert!(child_cpu() - start < 10.0, "{} CPU s", child_cpu() - start);
}

/// With --no-time-limit the same work starts instead of being refused: each is still
/// running after the seconds its refusal took at most (killed then; it would run for
/// minutes).
#[test]
fn no_time_limit_starts_what_the_bound_refuses() {
    let cases: [&[&str]; 3] = [
        &[
            "spectrum",
            "--sigma",
            "10",
            "--method",
            "fd2",
            "--count",
            "1000",
            "--no-time-limit",
        ],
        &[
            "simulate",
            "--sigma",
            "50",
            "--ns",
            "100000",
            "--linear",
            "--no-time-limit",
        ],
        &["critical", "--method", "fd2", "--n", "32768", "--no-time-limit"],
    ];
    for args in cases {
        if let Some((status, err)) = ended_within(args, Duration::from_secs(4)) {
            panic!("{args:?} ended ({status}) instead of running: {err}");
        }
    }
}

/// The exit status and stderr of `follower args` if it ends within `wait`; `None`
/// (killed then) if it is still running.
fn ended_within(args: &[&str], wait: Duration) -> Option<(std::process::ExitStatus, String)> {
    let mut child = command(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while start.elapsed() < wait {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
            return Some((status, err));
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    None
}

/// A tracked scan of fifteen seconds is not refused as minutes: fd2's `critical --load
/// distributed --sigma-max 1000` was estimated at ~417 s (its polish modelled as one
/// full spectrum per grid point, and the process's first, cold spectrum timed: 0.32 s
/// against 0.09 s warm) and refused; it takes ~15 s. It must still be running after
/// the seconds a refusal takes, or have finished (killed then).
#[test]
fn a_tracked_scan_of_seconds_is_not_refused_as_minutes() {
    let args = [
        "critical",
        "--method",
        "fd2",
        "--load",
        "distributed",
        "--sigma-max",
        "1000",
    ];
    if let Some((status, err)) = ended_within(&args, Duration::from_secs(4)) {
        assert!(status.success(), "{args:?} ended ({status}) instead of running: {err}");
    }
}

/// The progress bar draws only on a terminal: a run of several seconds with stderr
/// piped leaves stderr empty (and stdout the summary alone, no control characters).
#[test]
fn no_progress_output_off_a_terminal() {
    let out = output(&["simulate", "--sigma", "50", "--ns", "40"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.is_empty(), "stderr: {err}");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.starts_with("sigma = 50") && !text.contains(['\r', '\x1b']),
        "{text}"
    );
}

/// An output folder that is a file (or a device) says so, not "File exists" (issue 11).
#[test]
fn an_output_folder_that_is_a_file_says_so() {
    bad_input(&["figures", "--out", "/dev/full"], &["/dev/full", "not a folder"]);
}

/// Found by the fuzz test: messages name what the user typed, and a measurement that
/// fails is exit 1, not a bad flag.
#[test]
fn fuzz_findings_stay_fixed() {
    // NaN in a note on stdout with exit 0 (the note of a rung shooting could not certify).
    let (_, out, _) = follower(&[
        "converge",
        "--method",
        "shoot",
        "--quantity",
        "eigenvalue-4-re@272.5665642123448",
    ]);
    assert!(!out.contains("NaN"), "{out}");
    // The ratio typed, not the sigma it was turned into.
    bad_input(
        &["simulate", "--sigma-over-sigma0", "0.5"],
        &["--sigma-over-sigma0 0.5", "linearly stable"],
    );
    // Too few periods in a window: a failed measurement (exit 1), not '--crossings'.
    let out = output(&[
        "sweep-sim",
        "shapes",
        "--ns",
        "8",
        "--periods",
        "4",
        "--lam-w0",
        "1",
        "--extrapolate-ns",
        "0",
        "--out",
        "sw",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("measurement failed") && !err.contains("--crossings"),
        "{err}"
    );
}

/// `pseudospectra --json`: the grid, log10 sigma_min on it, the eigenvalues with their
/// kappa, K and how it was computed; `--plot` writes an SVG. At sigma = 0 (self-adjoint)
/// every kappa is 1.
#[test]
fn pseudospectra_json_follows_the_contract() {
    let plot = workdir().join("ps.svg");
    let plot = plot.to_str().unwrap();
    let (ok, out, err) = follower(&[
        "pseudospectra",
        "--sigma",
        "37.7",
        "--grid",
        "16",
        "--json",
        "--plot",
        plot,
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (re, im) = (v["re"].as_array().unwrap(), v["im"].as_array().unwrap());
    assert_eq!((re.len(), im.len()), (16, 16));
    let field = v["log10_sigma_min"].as_array().unwrap();
    assert_eq!(field.len(), 16);
    assert!(field
        .iter()
        .all(|row| row.as_array().unwrap().iter().all(|x| x.as_f64().unwrap().is_finite())));
    assert_eq!(v["count"].as_u64(), Some(12));
    assert_eq!(v["eigenvalues"].as_array().unwrap().len(), 12);
    assert!(v["kappa"][0].as_f64().unwrap() > 1.0 && v["how"].as_str().unwrap().contains("Gram"));
    assert!(std::fs::read_to_string(plot).unwrap().contains("<svg"));
    let (ok, out, err) = follower(&["pseudospectra", "--sigma", "0", "--grid", "8", "--count", "4", "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for k in v["kappa"].as_array().unwrap() {
        assert!((k.as_f64().unwrap() - 1.0).abs() < 1e-12);
    }
}

/// Bad input to `pseudospectra` names the flag, exits 2, and an unwritable --plot is
/// refused before anything is computed.
/// `--window 0,1e-300,0,1e-300` once printed its ends with 300 digits each.
#[test]
fn a_tiny_pseudospectra_window_prints_in_few_digits() {
    let (ok, out, err) = follower(&[
        "pseudospectra",
        "--sigma",
        "0",
        "--grid",
        "8",
        "--window",
        "0,1e-300,0,1e-300",
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("Re [0, 1e-300]"), "{out}");
    assert!(longest_digit_run(&out) < 30, "{out}");
}

#[test]
fn bad_pseudospectra_input_is_rejected() {
    for sigma in ["nan", "-1", "1e5", "inf", "abc"] {
        bad_input(&["pseudospectra", "--sigma", sigma], &["--sigma"]);
    }
    for grid in ["2", "7", "401", "-3", "1e9"] {
        bad_input(&["pseudospectra", "--sigma", "37.7", "--grid", grid], &["--grid"]);
    }
    bad_input(&["pseudospectra", "--sigma", "37.7", "--count", "2"], &["--count"]);
    bad_input(
        &["pseudospectra", "--sigma", "37.7", "--window", "1,2,3"],
        &["--window"],
    );
    bad_input(
        &["pseudospectra", "--sigma", "37.7", "--window", "5,1,-1,1"],
        &["--window"],
    );
    bad_input(
        &["pseudospectra", "--sigma", "37.7", "--window", "nan,1,-1,1"],
        &["--window"],
    );
    // Once a grid of NaN (IM_MAX - IM_MIN overflowed) and exit 1.
    bad_input(
        &["pseudospectra", "--sigma", "37.7", "--window", "0,1e308,-1e308,1e308"],
        &["--window", "1e12"],
    );
    let b = blocker();
    let start = child_cpu();
    bad_input(
        &[
            "pseudospectra",
            "--sigma",
            "37.7",
            "--plot",
            b.join("p.svg").to_str().unwrap(),
        ],
        &["--plot", "blocker"],
    );
    assert!(child_cpu() - start < 5.0, "{} CPU s", child_cpu() - start);
    bad_input(&["pseudospectra", "--sigma", "37.7", "--plot", "/"], &["--plot"]);
}

/// Right at an exceptional point the Gram matrix is singular to working precision:
/// exit 1 with the reason, not a picture of rounding errors.
#[test]
fn pseudospectra_at_an_exceptional_point_says_why_not() {
    let sigma_ep = follower::reference::embedded().unwrap().exceptional[0]
        .sigma
        .approx
        .to_string();
    let out = output(&["pseudospectra", "--sigma", &sigma_ep, "--grid", "8"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("exceptional point"), "{err}");
}

/// A converge ladder estimated past the time limit (its dearest rung timed, the others
/// scaled linearly in N for fd) is refused at once, naming --ladder and
/// --no-time-limit: 2000 rungs near N = 31000 would run for ~10 minutes (400 of them
/// took 136 s here). The quantity is the leading eigenvalue at sigma = 1000, whose top
/// rung takes ~1 s: the estimate (~2000 s) stays far past the limit as fd gets faster.
/// With sigma0 (0.17 s, then 0.10 s after issue 13's sixth round) it came to 198 s, and
/// a faster timing of the top rung put it under the 180 s limit: the whole ladder ran.
#[test]
fn a_converge_ladder_past_the_time_limit_is_refused() {
    let ladder: Vec<String> = std::iter::once("25".to_string())
        .chain((30000..32000).map(|n| n.to_string()))
        .collect();
    let ladder = ladder.join(",");
    let start = child_cpu();
    bad_input(
        &[
            "converge",
            "--method",
            "fd2",
            "--quantity",
            "eigenvalue-1-re@1000",
            "--ladder",
            &ladder,
        ],
        &["--ladder", "--no-time-limit", "time limit"],
    );
    assert!(child_cpu() - start < 10.0, "{} CPU s", child_cpu() - start);
}

/// Issue 11: `critical --method cheb --sigma-max 1000` said "--count 8: ... resolves
/// only 2", naming a flag the user never typed. A fixed --n too coarse is named, with
/// how to find an N that resolves the range; without --n the scan now chooses one
/// (`critical_chooses_its_resolution_where_the_default_is_too_coarse`).
#[test]
fn a_scan_past_the_resolution_names_n() {
    bad_input(
        &["critical", "--method", "cheb", "--n", "24", "--sigma-max", "1000"],
        &["--n", "resolves only", "follower spectrum --sigma SIGMA_MAX"],
    );
}

/// `atlas`: a bad `--sigma-max` or an `--out` that cannot be a folder is refused with
/// the flag named, exit 2, before any solve (the atlas itself takes a minute or more).
#[test]
fn atlas_refuses_bad_input_before_computing() {
    let b = blocker();
    let under = b.join("atlas").to_str().unwrap().to_string();
    let start = child_cpu();
    bad_input(&["atlas", "--sigma-max", "nan"], &["--sigma-max"]);
    bad_input(&["atlas", "--sigma-max", "inf"], &["--sigma-max"]);
    bad_input(&["atlas", "--sigma-max", "-1"], &["--sigma-max -1", "[0, 10000]"]);
    bad_input(&["atlas", "--sigma-max", "10001"], &["--sigma-max 10001"]);
    bad_input(&["atlas", "--out", b.to_str().unwrap()], &["--out", "blocker"]);
    bad_input(&["atlas", "--out", &under], &["--out", "blocker"]);
    bad_input(&["atlas", "--sigma-max", "-1", "--out", &under], &["--sigma-max"]);
    assert!(child_cpu() - start < 5.0, "atlas computed before failing");
}

/// `atlas --sigma-max 0 --json`: one column of the grid, every method of
/// `MethodKind::ALL`, the JSON contract of issue 11 (exactly these point fields).
#[test]
fn atlas_json_contract_on_one_column() {
    let (ok, out, err) = follower(&["atlas", "--sigma-max", "0", "--json", "--out", "atlas0"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let methods = v["methods"].as_array().unwrap();
    let names: Vec<&str> = methods.iter().map(|m| m["method"].as_str().unwrap()).collect();
    let all: Vec<&str> = follower::methods::MethodKind::ALL.iter().map(|k| k.name()).collect();
    assert_eq!(names, all);
    let keys = ["error", "estimate", "n", "outcome", "seconds", "sigma"];
    for m in methods {
        let points = m["points"].as_array().unwrap();
        assert!(!points.is_empty());
        for p in points {
            let mut got: Vec<&str> = p.as_object().unwrap().keys().map(|k| k.as_str()).collect();
            got.sort();
            assert_eq!(got, keys, "{p}");
            assert_eq!(p["sigma"].as_f64(), Some(0.0));
            let outcome = p["outcome"].as_str().unwrap();
            assert!(["ok", "refused", "failed", "spurious"].contains(&outcome), "{p}");
            // An answer has an error; a refusal or failure has none.
            assert_eq!(p["error"].is_null(), outcome == "refused" || outcome == "failed", "{p}");
        }
    }
    // Shooting: one row without a resolution, and it answers at sigma = 0.
    assert_eq!(methods[0]["points"][0]["n"], serde_json::Value::Null);
    assert_eq!(methods[0]["points"][0]["outcome"], "ok");
    for f in ["atlas.json", "ATLAS.md", "shoot.svg", "cheb.svg"] {
        assert!(workdir().join("atlas0").join(f).is_file(), "{f}");
    }
}

#[test]
fn problem_flags_name_bad_choices_and_every_json_names_its_problem() {
    bad_input(
        &["spectrum", "--sigma", "10", "--base", "hinged"],
        &["--base", "hinged"],
    );
    bad_input(&["critical", "--load", "uniform"], &["--load", "uniform"]);
    // The JSON of spectrum, critical and the viscoelastic layer names the operator.
    let json = |args: &[&str]| -> serde_json::Value {
        let (ok, out, err) = follower(args);
        assert!(ok, "{args:?}: {err}");
        serde_json::from_str(&out).unwrap()
    };
    let s = json(&[
        "spectrum", "--sigma", "20", "--base", "pinned", "--count", "3", "--json",
    ]);
    assert_eq!(s["problem"]["base"], "pinned");
    let c = json(&[
        "critical",
        "--method",
        "cheb",
        "--load",
        "distributed",
        "--sigma-max",
        "80",
        "--json",
    ]);
    assert_eq!(c["problem"]["load"], "distributed");
    // Leipholz's column (literature: q L^3/EI ~ 40.05) and a Hopf point near SkellySim's ~76.
    assert_eq!(
        (c["exceptional"][0]["sigma"].as_f64().unwrap() * 100.0).round() / 100.0,
        40.05
    );
    assert_eq!(c["hopf"][0]["sigma"].as_f64().unwrap().round(), 76.0);
    // The viscoelastic layer is algebraic over the viscous spectrum of the same problem.
    let b = json(&[
        "bifurcation",
        "--beta",
        "0.5",
        "--load",
        "distributed",
        "--points",
        "16",
        "--json",
    ]);
    assert_eq!(b["problem"]["load"], "distributed");
}

#[test]
fn a_pinned_base_has_real_crossings_and_its_rigid_mode_is_marked() {
    let (ok, out, err) = follower(&["critical", "--base", "pinned", "--sigma-max", "25", "--json"]);
    assert!(ok, "{err}");
    let c: serde_json::Value = serde_json::from_str(&out).unwrap();
    let crossings = c["real_crossings"].as_array().unwrap();
    // Independent check: fd4 on the same problem (cross-validated in tests/problems_fd.rs).
    let (ok, fd, err) = follower(&[
        "critical",
        "--method",
        "fd4",
        "--base",
        "pinned",
        "--sigma-max",
        "25",
        "--json",
    ]);
    assert!(ok, "{err}");
    let fd: serde_json::Value = serde_json::from_str(&fd).unwrap();
    assert_eq!(crossings.len(), 1, "{out}");
    let (a, b) = (
        crossings[0]["sigma"].as_f64().unwrap(),
        fd["real_crossings"][0]["sigma"].as_f64().unwrap(),
    );
    assert!((a - b).abs() < 1e-8 * a, "shoot {a} vs fd4 {b}");
    assert!(c["hopf"].as_array().unwrap().is_empty() && c["exceptional"].as_array().unwrap().is_empty());
    let (ok, table, _) = follower(&["spectrum", "--sigma", "5", "--base", "pinned", "--count", "3"]);
    assert!(ok && table.contains("rigid mode"), "{table}");
}

#[test]
fn fd2_on_a_pinned_base_reports_no_false_exceptional_points() {
    // Once: fd2 at N = 6400 duplicated the leading eigenvalue of pinned/tip into a
    // false pair (58.8167 +- 1.7e-6 i at sigma = 25) and `critical` reported false
    // exceptional points at 25, 26.5, 27 and 34. Shooting finds none on [0, 40].
    let (ok, out, err) = follower(&[
        "critical",
        "--method",
        "fd2",
        "--base",
        "pinned",
        "--sigma-max",
        "40",
        "--json",
    ]);
    assert!(ok, "{err}");
    let c: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(c["exceptional"].as_array().unwrap().is_empty(), "{out}");
    assert_eq!(c["real_crossings"].as_array().unwrap().len(), 1, "{out}");
}

/// The CPU clock the refusal bounds above read (`common::run_measured`) sees the
/// child's work: `follower check` computes for a few tenths of a second, and a CPU
/// reading of 0 would let every "refused before the work" bound pass vacuously.
#[test]
fn the_child_cpu_clock_counts_the_childs_work() {
    let run = common::run_measured(command(&["check"]), common::Bounds::NONE);
    assert!(run.output.status.success() || run.output.status.code() == Some(1));
    if std::path::Path::new("/proc/self/stat").exists() {
        // check is single-threaded: its CPU time is at most its wall time.
        assert!(
            run.cpu_seconds > 0.0 && run.cpu_seconds <= run.wall_seconds + 0.02,
            "cpu {} s, wall {} s",
            run.cpu_seconds,
            run.wall_seconds
        );
    }
}
