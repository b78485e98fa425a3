//! A fuzz test of the binary: `VECTORS` argument vectors generated from a fixed seed
//! (printed; `SplitMix64`, so the same vectors on every run) over every subcommand of
//! `follower --help`, each run in a fresh temporary directory (the current directory of
//! the child) under a bound of `BOUND` CPU seconds (`common::run_measured`).
//!
//! The vectors mix cheap valid values with hostile ones: NaN, inf, -inf, 0, -0,
//! negative, huge (1e300, 99999999999999999999) and tiny (1e-300) numbers, non-numbers,
//! empty values, unknown values of closed choices (`--method`, `--scheme`, the scene,
//! `--quantity`, `--only`), missing required flags, duplicated flags, unknown flags,
//! switches given a value and flags missing their value; both `--flag value` and
//! `--flag=value` (the latter reaches the validator with negative numbers too).
//!
//! Every path-valued flag (`--out`, `--report`, `--plot`, `--csv`, `--plot-shapes`,
//! `--plot-kymograph`) is a relative path inside the temporary directory (never `/`,
//! never absolute, never `..`); hostile paths are an empty value, `.`, a folder where a
//! file is wanted (`adir`) and a file where a folder is wanted (`afile/x`), both made
//! in the directory before the run.
//!
//! Asserted for every run: no panic ("panicked" on stderr, exit 101), no signal (abort,
//! segfault), not killed by the bound; exit 0 only if stdout holds no NaN or inf as a
//! whole word (any case); otherwise exit 1 or 2 with a non-empty message on stderr.
//! All violations are collected and reported together.
//!
//! Kept cheap (about a minute on 2 cores), so some valid inputs are never generated:
//! - `verify` (18 s), `verify-sim` (4 s), `workprecision` (4 s) and `reference` (3 s at
//!   64 bits) are fuzzed only with vectors that carry a usage error (unknown or
//!   duplicated flag, switch with a value, missing value) or, for `workprecision` and
//!   `reference`, hostile `--quantity`/`--bits` values: their valid runs are too slow.
//! - `critical`: sigma-max <= 300 and at most ~15 scan points, with an explicit
//!   `--n <= 200` for fd2/fd4 (their default n over 200 points takes 7 s; shooting
//!   over [0, 10000] takes 11 s, issue 11's intro).
//! - `converge`: SIGMA of `eigenvalue-K-*@SIGMA` <= 300 and an explicit short ladder
//!   for fd2/fd4 (shooting at sigma 5000 takes 9 s, fd2's default ladder 10 s).
//! - The bounded-work gaps of issue 11 item 8, being fixed: no `simulate --linear`
//!   below the first exceptional point (so its sigma is in [25, 200] and no valid
//!   zero or tiny sigma is generated with `--linear`), `--ns <= 64`, `--count <= 20`,
//!   fd `--n <= 2000`, cheb `--n <= 500` in `spectrum`, fd without `--n` (automatic resolution) only at sigma <= 1000 with
//!   `--count <= 2` and no `--tol`, `simulate --periods <= 4`, `--dt >= 1e-5`; `sweep-sim` with
//!   `--ns <= 12`, `--periods` 5 or 6 (fewer is refused at small N_s: "need 5 upward
//!   crossings"), one `--lam-w0` value or two `--c` values and `--extrapolate-ns 0`
//!   (its extrapolation runs at the SI's resolution). The generated value ranges are
//!   in `command_args`; a hostile value may still land anywhere.
//! - `EXCLUDED` lists generated cases that fail today, each with its reason; they are
//!   run but not asserted, and the test fails if one of them starts to pass (so the
//!   list is removed with the fix).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use follower::stats::SplitMix64;

mod common;

const SEED: u64 = 0x00F0_11E4_F022;
const VECTORS: usize = 1200;
/// CPU seconds a run may take (all its threads), and a wall-clock backstop for a run
/// that blocks instead of working: CPU time, because a loaded machine stretches wall
/// time (this bound was 6 s of wall time and failed at load 10).
const BOUND: common::Bounds = common::Bounds {
    cpu: 6.0,
    wall: Duration::from_secs(120),
};

/// Generated vectors that fail today (a substring of the joined vector and the reason).
/// Empty when the binary passes every generated case.
const EXCLUDED: &[(&str, &str)] = &[];

/// Hostile numbers and non-numbers, valid or not for any particular flag.
const HOSTILE: &[&str] = &[
    "NaN",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "+inf",
    "infinity",
    "-Infinity",
    "0",
    "-0",
    "0.0",
    "-1",
    "-2.5",
    "1e300",
    "-1e300",
    "99999999999999999999",
    "1e-300",
    "-1e-300",
    "1e309",
    "4.9e-324",
    "abc",
    "",
    "1e",
    "0x10",
    "1,,2",
    " 3",
    "3 ",
    "1_000",
];

const PATHS_OK: &[&str] = &["o.out", "sub/o.out", "sub/deeper/o.out", "o"];
const PATHS_BAD: &[&str] = &["", ".", "adir", "afile/x", "afile"];

struct Gen {
    rng: SplitMix64,
    /// The chance of a hostile value per flag in the vector being made.
    h: f64,
}

impl Gen {
    fn chance(&mut self, p: f64) -> bool {
        self.rng.uniform() < p
    }
    fn pick<'a>(&mut self, xs: &[&'a str]) -> &'a str {
        xs[self.rng.integer(0, xs.len() - 1)]
    }
    fn hostile(&mut self) -> String {
        self.pick(HOSTILE).to_string()
    }
    /// A float in [lo, hi] (log-uniform when the range spans decades), or hostile.
    fn float(&mut self, lo: f64, hi: f64, p_hostile: f64) -> String {
        if self.chance(p_hostile) {
            return self.hostile();
        }
        let v = if lo > 0.0 && hi / lo > 100.0 {
            (self.rng.range(lo.ln(), hi.ln())).exp()
        } else {
            self.rng.range(lo, hi)
        };
        let v = v.clamp(lo, hi);
        match self.rng.integer(0, 2) {
            0 => format!("{v}"),
            1 if v.abs() >= 0.1 => format!("{v:.3}"),
            1 => format!("{v:.3e}"),
            _ => format!("{v:e}"),
        }
    }
    fn int(&mut self, lo: usize, hi: usize, p_hostile: f64) -> String {
        if self.chance(p_hostile) {
            if self.chance(0.2) {
                return self.pick(&["2.5", "1e3", "-3", "+8", "18446744073709551616"]).into();
            }
            return self.hostile();
        }
        self.rng.integer(lo, hi).to_string()
    }
    fn choice(&mut self, valid: &[&str], p_hostile: f64) -> String {
        if self.chance(p_hostile) {
            return self
                .pick(&["bogus", "", "CHEB", "fd3", "shoot,cheb", "nan", "0"])
                .into();
        }
        self.pick(valid).into()
    }
    fn path(&mut self, ext: &str) -> String {
        if self.chance(0.15) {
            return self.pick(PATHS_BAD).into();
        }
        let p = self.pick(PATHS_OK);
        p.replace(".out", ext)
    }
    /// A comma-separated list of 1..=max floats in [lo, hi], sometimes with a hostile item.
    fn float_list(&mut self, lo: f64, hi: f64, max: usize, p_hostile: f64) -> String {
        let n = self.rng.integer(1, max);
        let mut items: Vec<String> = (0..n).map(|_| self.float(lo, hi, 0.0)).collect();
        if self.chance(p_hostile) {
            let i = self.rng.integer(0, n - 1);
            items[i] = self.hostile();
        }
        items.join(",")
    }
}

/// One flag of a vector: name, value (None for a switch) and whether dropping it keeps
/// the run cheap (a required flag, or one whose default is cheap).
struct Arg {
    flag: &'static str,
    value: Option<String>,
    droppable: bool,
}

fn a(flag: &'static str, value: String, droppable: bool) -> Arg {
    Arg {
        flag,
        value: Some(value),
        droppable,
    }
}

fn switch(flag: &'static str) -> Arg {
    Arg {
        flag,
        value: None,
        droppable: true,
    }
}

const METHODS: &[&str] = &["shoot", "cheb", "fd2", "fd4", "textbook"];
const CLAIMS: &[&str] = &[
    "sigma0",
    "omega0",
    "second_crossing",
    "single_unstable_pair",
    "viscous_eig_leading",
    "ve_needs_more_force",
    "large_lambda_limit",
    "force_peak_at_one",
    "frequency_peak_3_07",
    "peak_at_beta_0_5",
    "max_force_1_3",
    "newtonian_scaling",
];

/// The subcommands of `follower --help` and whether their valid runs are too slow.
const COMMANDS: &[(&str, bool)] = &[
    ("spectrum", false),
    ("critical", false),
    ("check", false),
    ("converge", false),
    ("workprecision", true),
    ("verify", true),
    ("bifurcation", false),
    ("frequency", false),
    ("asymptotics", false),
    ("figures", false),
    ("simulate", false),
    ("sweep-sim", false),
    ("verify-sim", true),
    ("reference", true),
    ("pseudospectra", false),
];

fn quantity(g: &mut Gen, p_hostile: f64) -> String {
    if g.chance(p_hostile) {
        let k = g.int(0, 5, 0.5);
        let s = g.float(0.0, 300.0, 0.7);
        return match g.rng.integer(0, 3) {
            0 => g.pick(&["bogus", "", "eigenvalue", "sigma0,omega0", "SIGMA0"]).into(),
            1 => format!("eigenvalue-{k}-re@{s}"),
            2 => format!("eigenvalue-{k}-im@{s}"),
            _ => format!("eigenvalue-{k}-xx@{s}"),
        };
    }
    match g.rng.integer(0, 7) {
        0 => "sigma0".into(),
        1 => "omega0".into(),
        2 => "second-crossing".into(),
        3 => "a".into(),
        4 => "b".into(),
        5 => "exceptional".into(),
        6 => format!("eigenvalue-{}-re@{}", g.rng.integer(0, 5), g.float(0.0, 300.0, 0.0)),
        _ => format!("eigenvalue-{}-im@{}", g.rng.integer(0, 5), g.float(0.0, 300.0, 0.0)),
    }
}

/// The subcommand's own arguments: positional words and flags.
fn command_args(g: &mut Gen, cmd: &str) -> (Vec<String>, Vec<Arg>) {
    let h = g.h;
    let mut pos = Vec::new();
    let mut v = Vec::new();
    match cmd {
        "spectrum" | "critical" | "pseudospectra" | "reference" => linear_args(g, h, cmd, &mut v),
        "check" | "converge" | "workprecision" | "verify" | "verify-sim" | "figures" => study_args(g, h, cmd, &mut v),
        "bifurcation" | "frequency" | "asymptotics" => viscoelastic_args(g, h, cmd, &mut v),
        "simulate" | "sweep-sim" => simulation_args(g, h, cmd, &mut pos, &mut v),
        other => unreachable!("no generator for {other}"),
    }
    (pos, v)
}

/// Arguments of the linear analysis: spectrum, critical, pseudospectra and reference.
fn linear_args(g: &mut Gen, h: f64, cmd: &str, v: &mut Vec<Arg>) {
    match cmd {
        "spectrum" => {
            let m = g.choice(METHODS, h);
            let fd = m.starts_with("fd");
            let cheb = m == "cheb";
            let fixed = g.chance(0.6);
            // fd's automatic resolution climbs to N = 25600: keep it to sigma <= 1000 and
            // two eigenvalues at the default tolerance (about a second).
            let auto_fd = fd && !fixed;
            v.push(a(
                "--sigma",
                g.float(0.0, if auto_fd { 1000.0 } else { 10000.0 }, h),
                true,
            ));
            v.push(a("--method", m, true));
            if fixed {
                // cheb's dense solve at N ~ 900 takes 3 s alone, 6 s under CI's load.
                let hi = if cheb { 500 } else { 2000 };
                v.push(a("--n", g.int(2, hi, h), true));
            }
            if auto_fd || g.chance(0.7) {
                v.push(a("--count", g.int(1, if auto_fd { 2 } else { 20 }, h), true));
            }
            if !auto_fd && g.chance(0.3) {
                v.push(a("--tol", g.float(1e-14, 1e-2, h), true));
            }
            if g.chance(0.5) {
                v.push(switch("--json"));
            }
        }
        "critical" => {
            let m = g.choice(METHODS, h);
            let fd = m.starts_with("fd");
            v.push(a("--method", m, !fd));
            if fd || g.chance(0.4) {
                let hi = if fd { 200 } else { 100 };
                v.push(a("--n", g.int(8, hi, h), !fd));
            }
            let max: f64 = g.rng.range(1.0, 300.0);
            let step = max / g.rng.integer(1, 15) as f64;
            let max_arg = if g.chance(h) { g.hostile() } else { format!("{max}") };
            v.push(a("--sigma-max", max_arg, false));
            if g.chance(0.6) {
                let min = g.float(0.0, max, h);
                v.push(a("--sigma-min", min, true));
            }
            let step_arg = if g.chance(h) { g.hostile() } else { format!("{step}") };
            v.push(a("--step", step_arg, false));
            if g.chance(0.5) {
                v.push(switch("--json"));
            }
        }
        "pseudospectra" => {
            v.push(a("--sigma", g.float(0.0, 10000.0, h), true));
            if g.chance(0.7) {
                v.push(a("--grid", g.int(8, 40, h), true));
            } else {
                v.push(a("--grid", "12".to_string(), true));
            }
            if g.chance(0.5) {
                v.push(a("--count", g.int(4, 20, h), true));
            }
            if g.chance(0.2) {
                let w = g.pick(&[
                    "-3000,500,-800,800",
                    "1,2,3",
                    "5,1,-1,1",
                    "nan,1,2,3",
                    "-1e300,1e300,-1,1",
                ]);
                v.push(a("--window", w.to_string(), true));
            }
            if g.chance(0.5) {
                v.push(switch("--json"));
            }
            if g.chance(0.3) {
                v.push(a("--plot", g.path(".svg"), true));
            }
        }
        "reference" => {
            if g.chance(0.7) {
                v.push(a("--out", g.path(".toml"), true));
            }
            if g.chance(0.7) {
                let bits = if g.chance(0.3) {
                    g.pick(&["63", "4097", "1", "-64", "65536"]).to_string()
                } else {
                    g.hostile()
                };
                v.push(a("--bits", bits, true));
            }
        }
        other => unreachable!("no generator for {other}"),
    }
}

/// Arguments of the studies and generated pages: check, converge, workprecision, verify,
/// verify-sim and figures.
fn study_args(g: &mut Gen, h: f64, cmd: &str, v: &mut Vec<Arg>) {
    match cmd {
        "check" => {
            if g.chance(0.7) {
                let n = g.rng.integer(1, 3);
                let mut ids: Vec<String> = (0..n).map(|_| g.pick(CLAIMS).to_string()).collect();
                if g.chance(h * 2.0) {
                    ids[0] = g.pick(&["bogus", "", "nan", "SIGMA0", "sigma0 "]).into();
                }
                v.push(a("--only", ids.join(","), true));
            }
            if g.chance(0.5) {
                v.push(switch("--json"));
            }
            if g.chance(0.5) {
                v.push(a("--report", g.path(".md"), true));
            }
        }
        "converge" => {
            let m = g.choice(METHODS, h);
            // textbook's default ladder reaches N = 200, where each failing Hopf
            // Newton costs ~2 s: an explicit short ladder, as for fd.
            let fd = m.starts_with("fd") || m == "textbook";
            let shoot = m == "shoot";
            v.push(a("--method", m, true));
            v.push(a("--quantity", quantity(g, h), true));
            if fd || g.chance(0.5) {
                let ladder = if g.chance(h) {
                    g.pick(&["", "20,10", "0,8", "nan", "8,8", "-8,16", "8,,16", "abc"])
                        .to_string()
                } else if shoot {
                    let a0 = g.rng.integer(2, 8);
                    format!("{a0},{}", a0 + g.rng.integer(1, 6))
                } else {
                    let n0 = g.rng.integer(8, 60);
                    let n1 = n0 + g.rng.integer(1, 60);
                    if g.chance(0.5) {
                        format!("{n0},{n1}")
                    } else {
                        format!("{n0},{n1},{}", n1 + g.rng.integer(1, 80))
                    }
                };
                v.push(a("--ladder", ladder, !fd));
            }
            if g.chance(0.3) {
                v.push(switch("--no-reference"));
            }
            if g.chance(0.4) {
                v.push(switch("--json"));
            }
            if g.chance(0.3) {
                v.push(a("--plot", g.path(".svg"), true));
            }
        }
        "workprecision" => {
            v.push(a("--quantity", quantity(g, 0.8), true));
            if g.chance(0.4) {
                v.push(switch("--json"));
            }
            if g.chance(0.4) {
                v.push(a("--plot", g.path(".svg"), true));
            }
        }
        "verify" | "verify-sim" | "figures" => {
            if g.chance(0.8) {
                v.push(a("--out", g.path(""), true));
            }
        }
        other => unreachable!("no generator for {other}"),
    }
}

/// Arguments of bifurcation, frequency and asymptotics.
fn viscoelastic_args(g: &mut Gen, h: f64, cmd: &str, v: &mut Vec<Arg>) {
    match cmd {
        "bifurcation" => {
            v.push(a("--beta", g.float(0.001, 0.999, h), true));
            if g.chance(0.7) {
                v.push(a("--lam-w0-max", g.float(1e-3, 1e12, h), true));
            }
            if g.chance(0.7) {
                v.push(a("--points", g.int(8, 400, h), true));
            }
            match g.rng.integer(0, 3) {
                0 => v.push(switch("--json")),
                1 => v.push(switch("--csv")),
                2 => {
                    v.push(switch("--json"));
                    v.push(switch("--csv"));
                }
                _ => {}
            }
        }
        "frequency" => {
            v.push(a("--beta", g.float(0.001, 1.0, h), true));
            v.push(a("--sigma-over-sigma0", g.float(0.0, 5.0, h), true));
            v.push(a("--lam-w0", g.float(1e-3, 1e12, h), true));
            if g.chance(0.3) {
                v.push(switch("--beyond-second-crossing"));
            }
            if g.chance(0.5) {
                v.push(switch("--json"));
            }
        }
        "asymptotics" => {
            v.push(a("--beta", g.float(0.001, 0.999, h), true));
            if g.chance(0.5) {
                v.push(switch("--json"));
            }
        }
        other => unreachable!("no generator for {other}"),
    }
}

/// Arguments of simulate and sweep-sim.
fn simulation_args(g: &mut Gen, h: f64, cmd: &str, pos: &mut Vec<String>, v: &mut Vec<Arg>) {
    match cmd {
        "simulate" => {
            let linear = g.chance(0.3);
            // Below the first exceptional point (20.05) `--linear` is a known slow case.
            let sigma = |g: &mut Gen| {
                let s = g.float(25.0, 200.0, h);
                let slow = ["0", "-0", "0.0", "1e-300", "4.9e-324", "-1e-300"];
                if linear && slow.contains(&s.as_str()) {
                    "nan".to_string()
                } else {
                    s
                }
            };
            match g.rng.integer(0, 19) {
                0 => {
                    v.push(a("--sigma", sigma(g), true));
                    let r = g.float(0.7, 4.0, h);
                    v.push(a("--sigma-over-sigma0", r, true));
                }
                1 => {}
                2..=10 => v.push(a("--sigma", sigma(g), true)),
                _ => {
                    let r = g.float(0.7, 4.0, h);
                    let slow = ["0", "-0", "0.0", "1e-300", "4.9e-324", "-1e-300"];
                    let r = if linear && slow.contains(&r.as_str()) {
                        "inf".to_string()
                    } else {
                        r
                    };
                    v.push(a("--sigma-over-sigma0", r, true));
                }
            }
            if g.chance(0.4) {
                v.push(a("--beta", g.float(0.01, 1.0, h), true));
            }
            match g.rng.integer(0, 6) {
                0 | 1 => v.push(a("--lam", g.float(1e-3, 1.0, h), true)),
                2 | 3 => v.push(a("--lam-w0", g.float(1e-3, 4.0, h), true)),
                4 => {
                    v.push(a("--lam", g.float(1e-3, 1.0, h), true));
                    v.push(a("--lam-w0", g.float(1e-3, 4.0, h), true));
                }
                _ => {}
            }
            v.push(a("--ns", g.int(8, 64, h), false));
            if g.chance(0.5) {
                v.push(a("--dt", g.float(1e-5, 2e-4, h), true));
            }
            if g.chance(0.4) {
                v.push(a("--ks", g.float(1e2, 1e6, h), true));
            }
            if g.chance(0.4) {
                v.push(a("--scheme", g.choice(&["be", "bdf2"], h), true));
            }
            v.push(a("--periods", g.int(2, 4, h), false));
            if linear {
                v.push(switch("--linear"));
            }
            if g.chance(0.4) {
                v.push(switch("--json"));
            }
            if g.chance(0.3) {
                v.push(a("--csv", g.path(".csv"), true));
            }
            if g.chance(0.2) {
                v.push(a("--plot-shapes", g.path(".svg"), true));
            }
            if g.chance(0.2) {
                v.push(a("--plot-kymograph", g.path(".svg"), true));
            }
        }
        "sweep-sim" => {
            let scene = g.choice(&["shapes", "vcc"], h);
            let shapes = scene == "shapes";
            if g.chance(0.9) {
                pos.push(scene);
            }
            v.push(a("--ns", g.int(8, 12, h), false));
            v.push(a("--periods", g.int(5, 6, h), false));
            if g.chance(0.3) {
                v.push(a("--dt", g.float(5e-5, 1e-4, h), true));
            }
            if g.chance(0.3) {
                v.push(a("--ks", g.float(1e3, 1e5, h), true));
            }
            if g.chance(0.3) {
                v.push(a("--scheme", g.choice(&["be", "bdf2"], h), true));
            }
            if shapes || g.chance(0.5) {
                v.push(a("--lam-w0", g.float_list(0.0, 4.0, 1, h), false));
            }
            if !shapes || g.chance(0.5) {
                let c = if g.chance(h) {
                    g.pick(&["", "1,2", "0,nan", "0,-1", "0,inf", "0,1e300", "abc"])
                        .to_string()
                } else {
                    format!("0,{}", g.float(0.5, 80.0, 0.0))
                };
                v.push(a("--c", c, false));
            }
            let ex = if g.chance(h) {
                g.pick(&["7", "-1", "nan", "99999999999999999999", "50001"]).to_string()
            } else {
                "0".to_string()
            };
            v.push(a("--extrapolate-ns", ex, false));
            v.push(a("--out", g.path(""), true));
        }
        other => unreachable!("no generator for {other}"),
    }
}

/// A usage error clap catches before any computation.
fn usage_error(g: &mut Gen, args: &mut Vec<String>) {
    match g.rng.integer(0, 4) {
        0 => args.push(g.pick(&["--bogus", "--sigmaa", "-x", "---"]).to_string()),
        1 => args.push("--help=yes".to_string()),
        2 => {
            // Duplicate the first flag with a value, or add a stray positional.
            if let Some(i) = args.iter().position(|s| s.starts_with("--") && !s.contains('=')) {
                let f = args[i].clone();
                args.push(f);
                args.push("1".into());
            } else {
                args.push("stray".into());
            }
        }
        3 => args.push("--out".into()), // no value (or an unknown flag)
        _ => args.push("extra-positional".into()),
    }
}

fn vector(g: &mut Gen, cmd: &str, expensive: bool) -> Vec<String> {
    // A third of the vectors all valid, half with about one hostile value, the rest with several.
    g.h = match g.rng.integer(0, 5) {
        0 | 1 => 0.0,
        2..=4 => 0.12,
        _ => 0.35,
    };
    let (pos, mut flags) = command_args(g, cmd);
    // Mutations: drop a droppable flag, duplicate one, unknown flag.
    if !flags.is_empty() && g.chance(0.1) {
        let i = g.rng.integer(0, flags.len() - 1);
        if flags[i].droppable {
            flags.remove(i);
        }
    }
    let mut dup = None;
    if !flags.is_empty() && g.chance(0.08) {
        dup = Some(g.rng.integer(0, flags.len() - 1));
    }
    if flags.len() > 1 && g.chance(0.3) {
        let i = g.rng.integer(0, flags.len() - 1);
        let j = g.rng.integer(0, flags.len() - 1);
        flags.swap(i, j);
    }
    let mut args = vec![cmd.to_string()];
    args.extend(pos);
    let eq = g.chance(0.5);
    for (i, f) in flags.iter().enumerate() {
        let times = if dup == Some(i) { 2 } else { 1 };
        for _ in 0..times {
            match &f.value {
                None => args.push(f.flag.into()),
                Some(v) if eq || v.starts_with('-') && g.chance(0.5) => args.push(format!("{}={v}", f.flag)),
                Some(v) => {
                    args.push(f.flag.into());
                    args.push(v.clone());
                }
            }
        }
    }
    if expensive || g.chance(0.04) {
        usage_error(g, &mut args);
    }
    args
}

struct Run {
    code: Option<i32>,
    signal: Option<i32>,
    killed: bool,
    stdout: String,
    stderr: String,
    seconds: f64,
}

fn run(dir: &Path, args: &[String]) -> Run {
    std::fs::create_dir_all(dir.join("adir")).unwrap();
    std::fs::write(dir.join("afile"), "a file\n").unwrap();
    let mut command = Command::new(env!("CARGO_BIN_EXE_follower"));
    command.args(args).current_dir(dir);
    let m = common::run_measured(command, BOUND);
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    let r = Run {
        code: m.output.status.code(),
        signal: signal(&m.output.status),
        killed: m.killed,
        stdout: text(&m.output.stdout),
        stderr: text(&m.output.stderr),
        seconds: m.cpu_seconds,
    };
    let _ = std::fs::remove_dir_all(dir);
    r
}

#[cfg(unix)]
fn signal(s: &std::process::ExitStatus) -> Option<i32> {
    use std::os::unix::process::ExitStatusExt;
    s.signal()
}

#[cfg(not(unix))]
fn signal(_: &std::process::ExitStatus) -> Option<i32> {
    None
}

/// NaN or inf as a whole word, any case.
fn non_finite_word(s: &str) -> Option<String> {
    s.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .find(|w| matches!(w.to_lowercase().as_str(), "nan" | "inf" | "infinity"))
        .map(str::to_string)
}

/// What is wrong with a run, if anything.
fn violation(r: &Run) -> Option<String> {
    if r.killed {
        return Some(format!(
            "killed by the bound ({} CPU s, {} wall s)",
            BOUND.cpu,
            BOUND.wall.as_secs()
        ));
    }
    if let Some(s) = r.signal {
        return Some(format!("killed by signal {s}"));
    }
    if r.stderr.contains("panicked") || r.code == Some(101) {
        return Some("panicked".into());
    }
    if r.stderr.contains("memory allocation of") {
        return Some("aborted".into());
    }
    match r.code {
        Some(0) => non_finite_word(&r.stdout).map(|w| format!("exit 0 with '{w}' on stdout")),
        Some(1) | Some(2) if !r.stderr.trim().is_empty() => None,
        Some(1) | Some(2) => Some("failed with an empty stderr".into()),
        c => Some(format!("exit code {c:?}")),
    }
}

fn shell(args: &[String]) -> String {
    let q: Vec<String> = args
        .iter()
        .map(|s| {
            if !s.is_empty() && s.chars().all(|c| c.is_alphanumeric() || "-_=.,/@+".contains(c)) {
                s.clone()
            } else {
                format!("'{s}'")
            }
        })
        .collect();
    format!("follower {}", q.join(" "))
}

/// The generated vectors: every subcommand in turn, so each gets its share.
fn vectors() -> Vec<(Vec<String>, bool)> {
    let mut g = Gen {
        rng: SplitMix64::new(SEED),
        h: 0.0,
    };
    (0..VECTORS)
        .map(|i| {
            let (cmd, expensive) = COMMANDS[i % COMMANDS.len()];
            (vector(&mut g, cmd, expensive), expensive)
        })
        .collect()
}

#[test]
fn generated_argument_vectors_fail_cleanly_or_print_finite_numbers() {
    println!(
        "fuzz seed {SEED:#x}, {VECTORS} vectors, bound {} CPU s ({} wall s)",
        BOUND.cpu,
        BOUND.wall.as_secs()
    );
    let base = std::env::temp_dir().join(format!("follower-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&base).unwrap();
    let vs = vectors();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(2));
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<(usize, Run)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                s.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        if i >= vs.len() {
                            break mine;
                        }
                        let dir: PathBuf = base.join(format!("run{i}"));
                        mine.push((i, run(&dir, &vs[i].0)));
                    }
                })
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    let _ = std::fs::remove_dir_all(&base);

    let mut by_cmd: BTreeMap<&str, (usize, usize, usize, f64)> = BTreeMap::new();
    let mut failures = Vec::new();
    let mut excluded_passing = Vec::new();
    let mut slowest = (0.0, String::new());
    for (i, r) in &results {
        let args = &vs[*i].0;
        let e = by_cmd.entry(COMMANDS[i % COMMANDS.len()].0).or_default();
        e.0 += 1;
        match r.code {
            Some(0) => e.1 += 1,
            _ => e.2 += 1,
        }
        e.3 += r.seconds;
        if r.seconds > slowest.0 {
            slowest = (r.seconds, shell(args));
        }
        let line = shell(args);
        if std::env::var_os("FOLLOWER_FUZZ_LOG").is_some() {
            let first = r.stderr.lines().next().unwrap_or("");
            println!("{:?} {:.2}s {line} -- {first}", r.code, r.seconds);
        }
        let excluded = EXCLUDED.iter().find(|(pat, _)| line.contains(pat));
        match (violation(r), excluded) {
            (Some(why), None) => {
                let head: Vec<&str> = r.stderr.lines().take(3).collect();
                failures.push(format!(
                    "{line}\n    {why}; exit {:?}; stderr: {}",
                    r.code,
                    head.join(" | ")
                ));
            }
            (None, Some((pat, _))) => excluded_passing.push(format!("{pat}: {line}")),
            (Some(why), Some((_, reason))) => {
                println!("excluded: {line}\n    {why} (known: {reason})")
            }
            _ => {}
        }
    }
    for (cmd, (n, ok, err, secs)) in &by_cmd {
        println!("{cmd:>14}: {n} runs, {ok} exit 0, {err} refused/failed, {secs:.1} s");
    }
    println!("slowest run {:.2} CPU s: {}", slowest.0, slowest.1);
    assert!(by_cmd.len() == COMMANDS.len(), "not every subcommand was run");
    assert!(
        failures.is_empty(),
        "{} of {} generated vectors (seed {SEED:#x}) misbehaved:\n{}",
        failures.len(),
        results.len(),
        failures.join("\n")
    );
    assert!(
        excluded_passing.is_empty(),
        "excluded cases now pass: remove them from EXCLUDED:\n{}",
        excluded_passing.join("\n")
    );
}

#[test]
fn the_checks_catch_a_violation() {
    // The checks themselves, on hand-made runs (not on the binary's output).
    let run = |code, stdout: &str, stderr: &str| Run {
        code,
        signal: None,
        killed: false,
        stdout: stdout.into(),
        stderr: stderr.into(),
        seconds: 0.0,
    };
    assert!(violation(&run(Some(0), "omega0 = NaN\n", "")).is_some());
    assert!(violation(&run(Some(0), "x: -inf", "")).is_some());
    assert!(violation(&run(Some(0), "infinite inference nano 1.5", "")).is_none());
    assert!(violation(&run(Some(2), "", "")).is_some());
    assert!(violation(&run(Some(2), "", "error: bad --sigma")).is_none());
    assert!(violation(&run(Some(101), "", "thread 'main' panicked at")).is_some());
    assert!(violation(&run(Some(3), "", "error")).is_some());
    assert!(violation(&run(None, "", "")).is_some());
}
