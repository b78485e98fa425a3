//! Plain-text tables for the terminal (JSON goes straight through serde).

use crate::claims::Verdict;
use crate::critical::CriticalPoints;
use crate::spectrum::Spectrum;
use comfy_table::{presets::UTF8_BORDERS_ONLY, Table};

fn table(header: Vec<&str>) -> Table {
    let mut t = Table::new();
    t.load_preset(UTF8_BORDERS_ONLY).set_header(header);
    t
}

fn resolution(n: Option<usize>) -> String {
    n.map_or("-".into(), |n| format!("N = {n}"))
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
    format!("sigma = {}, method {} ({})\n{t}\n", s.sigma, s.method, resolution(s.n))
}

/// Hopf and exceptional points with their error estimates.
pub fn critical_table(c: &CriticalPoints) -> String {
    let mut h = table(vec!["Hopf sigma", "err", "omega", "err", "d eta/d sigma = a + b i"]);
    for p in &c.hopf {
        h.add_row(vec![
            format!("{:.14}", p.sigma),
            or_dash(p.sigma_error),
            format!("{:.14}", p.omega),
            or_dash(p.omega_error),
            format!("{:.10} {:+.10} i", p.deta_dsigma.re, p.deta_dsigma.im),
        ]);
    }
    let mut e = table(vec!["exceptional sigma", "err", "eta", "err", "merge"]);
    for p in &c.exceptional {
        e.add_row(vec![
            format!("{:.14}", p.sigma),
            or_dash(p.sigma_error),
            format!("{:.12}", p.eta),
            or_dash(p.eta_error),
            format!("{:?}", p.merge),
        ]);
    }
    format!(
        "method {} ({}), sigma in [{}, {}], scan step {}\nerror estimates: {}\n{h}\n{e}\n",
        c.method,
        resolution(c.n),
        c.sigma_min,
        c.sigma_max,
        c.scan_step,
        c.error_estimate
    )
}

/// Claim, printed value, each method's value, verdict.
pub fn claims_table(verdicts: &[Verdict]) -> String {
    let mut methods: Vec<String> = Vec::new();
    for v in verdicts {
        for m in &v.values {
            if !methods.contains(&m.method) {
                methods.push(m.method.clone());
            }
        }
    }
    let mut header = vec!["claim".to_string(), "printed".to_string()];
    header.extend(methods.iter().cloned());
    header.push("verdict".into());
    let mut t = Table::new();
    t.load_preset(UTF8_BORDERS_ONLY).set_header(header);
    for v in verdicts {
        let mut row = vec![format!("{} ({})", v.id, v.location), v.printed.clone()];
        for m in &methods {
            row.push(
                v.values
                    .iter()
                    .find(|x| &x.method == m)
                    .map_or("-".into(), |x| x.display()),
            );
        }
        row.push(v.status.to_string());
        t.add_row(row);
    }
    let mut notes = String::new();
    for v in verdicts {
        notes.push_str(&format!("- {}: \"{}\" — {}\n", v.id, v.claim, v.note));
    }
    format!("{t}\n{notes}")
}
