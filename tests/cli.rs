//! The binary: bad input gives a clear message and a non-zero exit, never a panic;
//! the JSON contracts hold.

use std::process::Command;

fn follower(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_follower"))
        .args(args)
        .output()
        .unwrap();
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
            "resolution",
        );
    }
    fails_cleanly(
        &["spectrum", "--sigma", "10", "--method", "shoot", "--n", "50"],
        "resolution",
    );
    fails_cleanly(
        &[
            "spectrum", "--sigma", "10", "--method", "cheb", "--n", "20", "--count", "500",
        ],
        "eigenvalues",
    );
    fails_cleanly(&["spectrum", "--sigma", "10", "--count", "0"], "count");
    fails_cleanly(&["spectrum", "--sigma", "10", "--method", "magic"], "unknown method");
}

#[test]
fn bad_critical_range_is_rejected() {
    fails_cleanly(&["critical", "--sigma-max", "nan"], "sigma");
    fails_cleanly(&["critical", "--sigma-min", "50", "--sigma-max", "10"], "sigma");
    fails_cleanly(&["critical", "--step", "0"], "step");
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
        "resolution",
    );
    fails_cleanly(
        &["converge", "--method", "fd2", "--quantity", "nonsense"],
        "unknown quantity",
    );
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
    fails_cleanly(&["sweep-sim", "spirals"], "unknown sweep");
    fails_cleanly(&["sweep-sim", "shapes", "--ns", "4"], "segments");
    fails_cleanly(&["sweep-sim", "shapes", "--lam-w0", "nan"], "lam");
}
