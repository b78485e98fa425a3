//! Plain-text tables for the terminal (JSON goes straight through serde).

use crate::accuracy::{Assessed, Choice, Stop};
use crate::claims::clamp_words;
use crate::critical::CriticalPoints;
use crate::problem::fmt_significant;
use crate::spectrum::Spectrum;
use comfy_table::{presets::UTF8_BORDERS_ONLY, ColumnConstraint, ContentArrangement, Table};

fn table(header: Vec<&str>) -> Table {
    let mut t = Table::new();
    t.load_preset(UTF8_BORDERS_ONLY).set_header(header);
    t
}

/// `cheb N = 24`, or just `shoot` for a method without a resolution.
pub fn method_label(method: &str, n: Option<usize>) -> String {
    // The foil is named for what it is, not by its flag.
    let name = if method == "textbook" {
        "the textbook approach"
    } else {
        method
    };
    n.map_or(name.to_string(), |n| format!("{name} N = {n}"))
}

fn or_dash(x: Option<f64>) -> String {
    x.map_or("-".into(), |x| format!("{x:.1e}"))
}

/// The eigenvalues of one spectrum, one per row.
pub fn spectrum_table(s: &Spectrum) -> String {
    let mut t = table(vec!["k", "Re eta", "Im eta"]);
    for (k, z) in s.eigenvalues.iter().enumerate() {
        t.add_row(vec![
            format!("{}", k + 1),
            format!("{:.12e}", z.re),
            format!("{:.12e}", z.im),
        ]);
    }
    format!("sigma = {}, method {}\n{t}\n", s.sigma, method_label(&s.method, s.n))
}

/// `--tol T not met by METHOD N = n (see the error estimates)` when a tolerance was
/// given and missed (the CLI's exit-1 message and the Python module's `NotConverged`).
pub fn tolerance_not_met(a: &Assessed) -> Option<String> {
    (a.tolerance_met == Some(false)).then(|| {
        format!(
            "--tol {:e} not met by {} (see the error estimates)",
            a.tolerance.unwrap_or_default(),
            method_label(&a.spectrum.method, a.spectrum.n)
        )
    })
}

/// A spectrum with its per-eigenvalue error estimates and condition numbers; an
/// eigenvalue whose estimate says it is not resolved (or misses the tolerance) is
/// marked next to it, and the lines below say how the numbers were obtained.
pub fn assessed_table(a: &Assessed) -> String {
    let mut t = table(vec!["k", "Re eta", "Im eta", "error est.", "kappa", ""]);
    let s = &a.spectrum;
    let rigid = s.rigid_mode();
    for (k, z) in s.eigenvalues.iter().enumerate() {
        let error = a.errors[k];
        let mark = if rigid == Some(k) {
            "rigid mode (exactly 0)"
        } else if !a.resolved[k] {
            "NOT RESOLVED"
        } else if a
            .tolerance
            .is_some_and(|t| error.is_none_or(|e| e > t * z.norm().max(1.0)))
        {
            "above --tol"
        } else {
            ""
        };
        t.add_row(vec![
            format!("{}", k + 1),
            format!("{:.12e}", z.re),
            format!("{:.12e}", z.im),
            or_dash(error),
            a.condition[k].map_or(
                "-".into(),
                |x| if x < 1e3 { format!("{x:.3}") } else { format!("{x:.2e}") },
            ),
            mark.into(),
        ]);
    }
    let choice = match a.resolution_choice {
        Choice::Fixed => String::new(),
        Choice::Automatic => format!(
            " (chosen automatically: tried N = {}; stopped at the {})",
            a.tried.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(", "),
            match a.stopped {
                Some(Stop::Tolerance) => "tolerance",
                Some(Stop::Floor) => "floor, where the estimates stop falling",
                _ => "top of its ladder",
            }
        ),
    };
    let tolerance = a.tolerance.map_or(String::new(), |t| {
        let met = if a.tolerance_met == Some(true) {
            "met"
        } else {
            "NOT met"
        };
        format!("\ntolerance {t:e} relative: {met}")
    });
    format!(
        "sigma = {}{}, method {}{choice}\nerror estimates: {}{tolerance}\n{t}\n",
        s.sigma,
        problem_label(s.problem),
        method_label(&s.method, s.n),
        a.error_method
    )
}

/// `, pinned base, tip load` for a problem other than the paper's (whose output
/// stays as it was).
fn problem_label(p: crate::problem::Problem) -> String {
    if p.is_paper() {
        String::new()
    } else {
        format!(", {p}")
    }
}

/// Hopf, exceptional points and real crossings with their error estimates.
pub fn critical_table(c: &CriticalPoints) -> String {
    let mut h = table(vec![
        "Hopf sigma",
        "err",
        "omega",
        "err",
        "d eta/d sigma = a + b i",
        "err",
    ]);
    for p in &c.hopf {
        h.add_row(vec![
            format!("{:.14}", p.sigma),
            or_dash(p.sigma_error),
            format!("{:.14}", p.omega),
            or_dash(p.omega_error),
            format!("{:.10} {:+.10} i", p.deta_dsigma.re, p.deta_dsigma.im),
            or_dash(p.deta_error),
        ]);
    }
    let mut e = table(vec!["exceptional sigma", "err", "eta", "err", "merge"]);
    for p in &c.exceptional {
        e.add_row(vec![
            format!("{:.14}", p.sigma),
            or_dash(p.sigma_error),
            format!("{:.12}", p.eta),
            or_dash(p.eta_error),
            p.merge.name().into(),
        ]);
    }
    let crossings = if c.real_crossings.is_empty() && !c.problem.has_rigid_mode() {
        String::new()
    } else {
        let mut r = table(vec!["real crossing sigma", "err", "d eta/d sigma"]);
        for p in &c.real_crossings {
            r.add_row(vec![
                format!("{:.14}", p.sigma),
                or_dash(p.sigma_error),
                format!("{:.10}", p.deta_dsigma),
            ]);
        }
        format!("{r}\n")
    };
    let rigid = if c.problem.has_rigid_mode() {
        "\nthe rigid rotation eta = 0 (every sigma) is left out of the search"
    } else {
        ""
    };
    let choice = c
        .resolution_choice
        .as_ref()
        .map_or(String::new(), |how| format!("\nresolution {how}"));
    format!(
        "method {}{}, sigma in [{}, {}], scan step {}{rigid}{choice}\nerror estimates: {}\n{h}\n{e}\n{crossings}",
        method_label(&c.method, c.n),
        problem_label(c.problem),
        c.sigma_min,
        c.sigma_max,
        // Twelve digits: a step of one interval is the range's width, whose last bits
        // are the subtraction's (37.70 - 37.69 = 0.010000000000005116).
        fmt_significant(c.scan_step, 12),
        c.error_estimate
    )
}

/// Longest printed text in the table (the computed column shows `Verdict::short`).
const PRINTED_SHORT: usize = 32;

/// What the verdicts mean, in one line under the table.
pub const VERDICT_LEGEND: &str = "reproduced: meets the printed value; erratum: printed statement wrong, its \
     corrected form reproduced; not_reproduced: disagrees; pending: needs a computation not built yet";

/// Claim, printed, computed (short form), verdict, in full width.
pub fn claims_table(report: &crate::claims::Report) -> String {
    claims_table_fitted(report, None, COMMITTED_REPORT)
}

/// The committed report of `follower check`, which the summary line points to unless
/// the run wrote its own.
pub const COMMITTED_REPORT: &str = "paper_checks/REPORT.md";

/// [`claims_table`] with its columns wrapped (at word boundaries) to fit `width`
/// characters (`None` prints every column in full), its summary pointing to the
/// report at `details`.
pub fn claims_table_fitted(report: &crate::claims::Report, width: Option<u16>, details: &str) -> String {
    let mut t = table(vec!["id", "printed", "computed", "verdict"]);
    if let Some(w) = width {
        t.set_content_arrangement(ContentArrangement::Dynamic).set_width(w);
    }
    for c in &report.claims {
        t.add_row(vec![
            c.id.clone(),
            clamp_words(&c.printed, PRINTED_SHORT),
            c.short.clone(),
            c.verdict.to_string(),
        ]);
    }
    // ids and verdicts are never wrapped: only the free text gives way
    for k in [0, 3] {
        if let Some(col) = t.column_mut(k) {
            col.set_constraint(ColumnConstraint::ContentWidth);
        }
    }
    let s = report.summary;
    format!(
        "{t}\n{VERDICT_LEGEND}\n{} reproduced, {} errata, {} not reproduced, {} pending (details: {details})\n",
        s.reproduced, s.erratum, s.not_reproduced, s.pending
    )
}

/// The bifurcation curve: peak, folds, then every branch.
pub fn bifurcation_table(c: &crate::viscoelastic::BifurcationCurve) -> String {
    // The peak is the curve's maximum over every lambda; past the range drawn it is
    // said so (`--lam-w0-max 1e-3` listed the peak at 0.717 as if within it).
    let reach = c.branches.iter().flatten().map(|p| p.lam_w0).fold(0.0, f64::max);
    let beyond = if c.peak.lam_w0 > reach * (1.0 + 1e-12) {
        format!(" [past the curve drawn, which ends at lambda omega0 = {reach:.6e}: the maximum over all lambda]")
    } else {
        String::new()
    };
    let mut out = format!(
        "beta = {}: peak sigma/sigma0 = {:.10} at lambda omega0 = {:.10} (De = {:.10}, omega/omega0 = {:.10}){beyond}\n",
        c.beta, c.peak.sigma_over_sigma0, c.peak.lam_w0, c.peak.de, c.peak.omega_over_omega0
    );
    for f in &c.folds {
        out.push_str(&format!(
            "fold in lambda: lambda omega0 = {:.10}, sigma/sigma0 = {:.10}\n",
            f.lam_w0, f.sigma_over_sigma0
        ));
    }
    out.push_str(&format!("viscous eigenvalue: {} (tail {:.1e})\n", c.viscous, c.tail));
    for (i, b) in c.branches.iter().enumerate() {
        let mut t = table(vec!["lambda omega0", "sigma/sigma0", "omega/omega0", "De"]);
        for p in b {
            t.add_row(vec![
                format!("{:.6e}", p.lam_w0),
                format!("{:.10}", p.sigma_over_sigma0),
                format!("{:.10}", p.omega_over_omega0),
                format!("{:.6e}", p.de),
            ]);
        }
        out.push_str(&format!("branch {}\n{t}\n", i + 1));
    }
    out
}

/// The bifurcation curve as CSV, one row per point with its branch (0-based):
/// `branch,lam,lam_w0,sigma,sigma_over_sigma0,omega,omega_over_omega0,de`.
pub fn bifurcation_csv(c: &crate::viscoelastic::BifurcationCurve) -> String {
    let mut text = String::from("branch,lam,lam_w0,sigma,sigma_over_sigma0,omega,omega_over_omega0,de\n");
    for (i, b) in c.branches.iter().enumerate() {
        for p in b {
            text.push_str(&format!(
                "{i},{},{},{},{},{},{},{}\n",
                p.lam, p.lam_w0, p.sigma, p.sigma_over_sigma0, p.omega, p.omega_over_omega0, p.de
            ));
        }
    }
    text
}

/// The asymptotic formulas against the numerical curve.
pub fn asymptotics_table(a: &crate::asymptotics::Comparison) -> String {
    let mut t = table(vec![
        "lambda omega0",
        "sigma/sigma0",
        "asymptotic",
        "omega/omega0",
        "asymptotic",
    ]);
    for r in a.rows.iter().step_by(4) {
        t.add_row(vec![
            format!("{:.4e}", r.lam_w0),
            format!("{:.8}", r.sigma_over_sigma0),
            format!("{:.8}", r.sigma_over_sigma0_asym),
            format!("{:.8}", r.omega_over_omega0),
            format!("{:.8}", r.omega_over_omega0_asym),
        ]);
    }
    let fp = a.frequency_peak.map_or("none (monotone)".to_string(), |p| {
        format!("lambda omega0 = {:.6}", p.lam_w0)
    });
    format!(
        "beta = {}\n{t}\nforce peak: numerical lambda omega0 = {:.6} (sigma/sigma0 = {:.8}); formula 1 ({:.8})\n\
         frequency peak: numerical {fp}; formula {:.6}\n\
         large lambda: omega/omega0 = {:.8} at the largest lambda; limit 1/beta = {:.8}\n\
         two-Hopf interval upper end: printed 1 + (1-beta)/(2 a sigma0) = {:.8}; formula peak 1 + (1-beta) omega0/(2 a sigma0) = {:.8}; numerical peak {:.8}\n\
         max |error| of the formulas over the curve: sigma/sigma0 {:.3e}, omega/omega0 {:.3e}\n",
        a.beta,
        a.force_peak.lam_w0,
        a.force_peak.sigma_over_sigma0,
        a.force_peak_asym.1,
        a.frequency_peak_asym_lam_w0,
        a.omega_large_lambda,
        a.omega_large_lambda_limit,
        a.two_hopf_printed,
        a.two_hopf_formula_peak,
        a.two_hopf_numerical,
        a.max_sigma_error,
        a.max_omega_error
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::{Report, Status, Summary, Verdict};

    fn verdict(id: &str, computed: &str, status: Status) -> Verdict {
        Verdict {
            id: id.into(),
            location: String::new(),
            quote: String::new(),
            printed: "sigma0 = 37.7 (the onset of beating at the critical force)".into(),
            computed: computed.into(),
            short: clamp_words(computed, crate::claims::SHORT_WIDTH),
            verdict: status,
            methods: vec![],
            note: String::new(),
            expected: status,
        }
    }

    #[test]
    fn claims_table_fits_the_width_it_is_given() {
        let long = "simulation/linear - 1 over lambda omega0: 0: -0.016, 0.25: -0.004, 0.5: 0.012, 1: 0.035";
        let report = Report {
            claims: vec![
                verdict("simulation_frequency_comparison", long, Status::Reproduced),
                verdict("sigma0", "37.695430840318", Status::Erratum),
            ],
            summary: Summary {
                reproduced: 1,
                erratum: 1,
                not_reproduced: 0,
                pending: 0,
            },
        };
        let text = claims_table_fitted(&report, Some(80), COMMITTED_REPORT);
        let table_lines: Vec<&str> = text.lines().take_while(|l| !l.starts_with("reproduced:")).collect();
        assert!(table_lines.len() > 4, "{text}");
        for line in &table_lines {
            assert!(line.chars().count() <= 80, "{} wide: {line}", line.chars().count());
        }
        assert!(text.contains(VERDICT_LEGEND) && text.ends_with("pending (details: paper_checks/REPORT.md)\n"));
        // in full width every row is one line
        let full = claims_table(&report);
        assert!(
            full.contains("simulation_frequency_comparison")
                && full.contains(&clamp_words(long, crate::claims::SHORT_WIDTH))
        );
    }
}
