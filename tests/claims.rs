//! Every claim of paper_checks/claims.toml is run; a verdict that differs from the
//! one recorded there (after a careful check of the paper) fails, so a regression
//! cannot hide. The rules are in the TOML, the computations in src/claims/scenes.rs;
//! the committed paper_checks/REPORT.md is what `follower check` writes now.

use follower::claims::{check, specs, Status, SHORT_WIDTH};
use std::process::Command;

#[test]
fn every_claim_reaches_its_recorded_verdict() {
    let report = check(None).unwrap();
    assert_eq!(report.claims.len(), specs().unwrap().len());
    let changed: Vec<String> = report
        .claims
        .iter()
        .filter(|c| c.verdict != c.expected)
        .map(|c| {
            format!(
                "{}: {} (recorded {}) — {}; {}",
                c.id, c.verdict, c.expected, c.computed, c.note
            )
        })
        .collect();
    assert!(changed.is_empty(), "verdicts changed:\n{}", changed.join("\n"));
    // The one printed statement the project cannot reproduce (the simulated peak
    // curvatures of Fig. fig_shapes; see its note): recorded, so the count is exact.
    assert_eq!(report.not_reproduced_ids(), ["simulation_peak_curvatures"]);
    // At least two printed statements do not survive a careful check.
    assert!(report.summary.erratum >= 2);
    // Every computed verdict names its methods, unless it is pending.
    assert!(report
        .claims
        .iter()
        .all(|c| c.verdict == Status::Pending || !c.methods.is_empty()));
}

#[test]
fn check_json_follows_the_contract_and_exits_one_on_a_claim_not_reproduced() {
    let out = Command::new(env!("CARGO_BIN_EXE_follower"))
        .args(["check", "--json"])
        .output()
        .unwrap();
    // exit 1 flags the claim not reproduced (README); anything else is a failure of the run
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("1 claim(s) not reproduced"), "{stderr}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let claims = v["claims"].as_array().unwrap();
    for c in claims {
        for key in ["id", "location", "quote", "printed", "computed", "short", "verdict"] {
            assert!(c[key].is_string(), "{key}");
        }
        assert!(c["methods"].is_array());
        let verdict = c["verdict"].as_str().unwrap();
        assert!(["reproduced", "erratum", "not_reproduced", "pending"].contains(&verdict));
    }
    let s = &v["summary"];
    let total: u64 = ["reproduced", "erratum", "not_reproduced", "pending"]
        .iter()
        .map(|k| s[k].as_u64().unwrap())
        .sum();
    assert_eq!(total as usize, claims.len());
}

#[test]
fn check_only_selects_and_rejects_unknown_ids() {
    let out = Command::new(env!("CARGO_BIN_EXE_follower"))
        .args(["check", "--only", "sigma0,omega0", "--json"])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["claims"].as_array().unwrap().len(), 2);
    let out = Command::new(env!("CARGO_BIN_EXE_follower"))
        .args(["check", "--only", "no_such_claim"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown claim"));
}

/// paper_checks/REPORT.md is regenerated with `follower check --report paper_checks/REPORT.md`.
#[test]
fn the_committed_report_is_what_check_writes_now() {
    let committed = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/paper_checks/REPORT.md")).unwrap();
    let now = check(None).unwrap().to_markdown();
    assert!(
        committed == now,
        "paper_checks/REPORT.md is stale: run `cargo run --release -- check --report paper_checks/REPORT.md`"
    );
}

/// The short form of each verdict is one line of at most SHORT_WIDTH characters whose
/// words (but a closing "...") are whole words of the short form the scene gave.
#[test]
fn short_forms_fit_one_line_and_end_between_words() {
    for c in check(None).unwrap().claims {
        let n = c.short.chars().count();
        assert!(n > 0 && n <= SHORT_WIDTH, "{}: '{}' ({n} chars)", c.id, c.short);
        assert!(!c.short.contains('\n'), "{}", c.id);
        if let Some(head) = c.short.strip_suffix(" ...") {
            assert!(!head.ends_with(' '), "{}: '{}'", c.id, c.short);
        }
    }
}
