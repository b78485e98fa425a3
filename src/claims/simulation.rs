//! The claims settled by the nonlinear simulation (Sec. 4.2-4.3, SI Sec. C).
//!
//! Simulations take minutes, so `follower check` reads the committed results of
//! `follower sweep-sim shapes` and `follower sweep-sim vcc`
//! (verification/simulation/fig_shapes.json, fig_vcc.json, embedded at build time);
//! tests/simulation_scenes.rs re-runs one point of each at the committed resolution and
//! requires the committed numbers, so they cannot go stale silently.

use super::{outcome, Outcome};
use crate::problem::{Error, Result};
use crate::viscoelastic::{direct_bifurcation, Fluid, ViscousCritical};
use serde_json::Value;

pub const SHAPES_JSON: &str = include_str!("../../verification/simulation/fig_shapes.json");
pub const VCC_JSON: &str = include_str!("../../verification/simulation/fig_vcc.json");

fn parse(text: &str, name: &str) -> Result<Value> {
    serde_json::from_str(text).map_err(|e| Error::data(format!("verification/simulation/{name}"), e))
}

fn num(v: &Value, key: &str) -> Option<f64> {
    v.get(key).and_then(Value::as_f64)
}

fn missing(what: &str) -> Error {
    Error::data(
        "verification/simulation",
        format!("missing {what} (regenerate with follower sweep-sim)"),
    )
}

/// "N_s = 40, dt = 1e-5, k_s = 1e4, Bdf2, 6 periods" from a scene's `options`.
fn resolution(scene: &Value) -> String {
    let o = &scene["options"];
    format!(
        "N_s = {}, dt = {:e}, k_s = {:e}, {}, {} periods",
        o["ns"],
        num(o, "dt").unwrap_or(f64::NAN),
        num(o, "ks").unwrap_or(f64::NAN),
        o["scheme"].as_str().unwrap_or("?"),
        scene["periods"]
    )
}

/// `(x, simulation summary)` of the settled runs of a sweep.
fn settled(points: &[Value]) -> Vec<(f64, &Value, &Value)> {
    points
        .iter()
        .filter_map(|p| {
            let s = p.get("simulation").filter(|s| !s.is_null())?;
            (s["settled"].as_bool() == Some(true)).then(|| (num(p, "x").unwrap_or(f64::NAN), p, s))
        })
        .collect()
}

pub(super) fn run(scene: &str, printed: &str) -> Result<Option<Outcome>> {
    Ok(Some(match scene {
        "sim_peak_curvatures" => peak_curvatures(printed)?,
        "sim_curvature_follows_amplitude" => curvature_follows_amplitude()?,
        "sim_frequency_comparison" => frequency_comparison()?,
        "sim_vcc_non_monotonic" | "sim_vcc_ten_percent_higher" | "sim_vcc_above_lsa" | "sim_vcc_de_agreement" => {
            vcc(scene)?
        }
        _ => return Ok(None),
    }))
}

/// Each printed peak curvature against the extrapolated (inextensible, continuous)
/// value, with the error bound `|grid correction| + |penalty correction|/10` (the
/// grid's Richardson step leaves the O(ds) term of the same size; the penalty's is
/// linear in 1/k_s to ~5%), widened by the printed rounding. The run at the SI's own
/// defaults, with the SI's discrete curvature, is shown beside it.
fn peak_curvatures(printed: &str) -> Result<Outcome> {
    let scene = parse(SHAPES_JSON, "fig_shapes.json")?;
    let highlights = scene["highlights"].as_array().ok_or_else(|| missing("highlights"))?;
    let values: Vec<&str> = printed.split(',').map(str::trim).collect();
    let mut rows = Vec::new();
    let mut all_ok = true;
    for (h, p) in highlights.iter().zip(&values) {
        let x = num(h, "lam_w0").ok_or_else(|| missing("lam_w0"))?;
        let q = h["extrapolated"]["quantities"]
            .as_array()
            .and_then(|qs| qs.iter().find(|q| q[0] == "max_curvature"))
            .ok_or_else(|| missing("extrapolated max_curvature"))?;
        let (v, grid, penalty) = (q[1].as_f64(), q[2].as_f64(), q[3].as_f64());
        let (Some(v), Some(grid), Some(penalty)) = (v, grid, penalty) else {
            return Err(missing("extrapolated max_curvature values"));
        };
        let err = grid.abs() + 0.1 * penalty.abs();
        let target: f64 = p.parse().map_err(|_| missing("printed value"))?;
        let decimals = p.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
        let ok = (v - target).abs() <= err + 0.5 * 10f64.powi(-decimals);
        all_ok &= ok;
        let si = &h["at_si_defaults"];
        rows.push(format!(
            "lambda omega0 = {x}: {v:.3} +- {err:.3} (printed {p}{}; grid correction {grid:+.4}, penalty {penalty:+.4}); \
             at the SI's defaults {:.3} (the SI's discrete curvature {:.3})",
            if ok { ", consistent" } else { ", NOT consistent" },
            num(si, "max_curvature").unwrap_or(f64::NAN),
            num(si, "max_curvature_si").unwrap_or(f64::NAN),
        ));
    }
    let runs = highlights
        .first()
        .and_then(|h| h["extrapolated"]["runs"].as_array())
        .map(|r| {
            r.iter()
                .map(|run| format!("({}, {:e})", run[0], run[1].as_f64().unwrap_or(f64::NAN)))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default();
    // How far the middle highlight is from the inextensible onset (linear analysis at
    // fixed lambda, seeded by the run's own linear frequency).
    let c = ViscousCritical::from_references()?;
    let mid = highlights
        .get(1)
        .ok_or_else(|| missing("the lambda omega0 = 0.75 highlight"))?;
    let lam_w0 = num(mid, "lam_w0").ok_or_else(|| missing("lam_w0"))?;
    let seed = mid["at_resolution"]["lsa_eta"][1].as_f64();
    let (sigma_c, _) = direct_bifurcation(
        Fluid::new(0.5, lam_w0 / c.omega0)?,
        1.3 * c.sigma0,
        seed.ok_or_else(|| missing("lsa_eta"))?,
    )?;
    let margin = 1.3 * c.sigma0 / sigma_c - 1.0;
    Ok(outcome(
        all_ok,
        rows.join("; "),
        &[
            &format!("nonlinear simulation ({}), Richardson in ds^2 and 1/k_s", resolution(&scene)),
            "committed sweep-sim shapes",
            "route (b) bifurcation point (shoot)",
        ],
        format!(
            "extrapolated from (N_s, k_s) = {runs} through the squared curvature (linear in the distance to the discrete \
             onset); lambda omega0 = {lam_w0} lies {:.2}% above the inextensible onset (sigma_c/sigma0 = {:.4} there), \
             so its amplitude is set by the O(sigma/k_s) and O(ds^2) shifts of the discrete onset (the penalty's \
             shortening raises the effective load): the printed value fits neither the SI's own discretisation nor \
             the inextensible limit",
            100.0 * margin,
            sigma_c / c.sigma0
        ),
    ))
}

/// Spearman rank correlation of `(a, b)` pairs (no ties expected).
fn rank_correlation(pairs: &[(f64, f64)]) -> f64 {
    let ranks = |k: usize| -> Vec<f64> {
        let mut idx: Vec<usize> = (0..pairs.len()).collect();
        idx.sort_by(|&i, &j| {
            let (a, b) = if k == 0 {
                (pairs[i].0, pairs[j].0)
            } else {
                (pairs[i].1, pairs[j].1)
            };
            a.total_cmp(&b)
        });
        let mut r = vec![0.0; pairs.len()];
        for (rank, &i) in idx.iter().enumerate() {
            r[i] = rank as f64;
        }
        r
    };
    let (ra, rb) = (ranks(0), ranks(1));
    let n = pairs.len() as f64;
    let d2: f64 = ra.iter().zip(&rb).map(|(a, b)| (a - b).powi(2)).sum();
    1.0 - 6.0 * d2 / (n * (n * n - 1.0))
}

fn curvature_follows_amplitude() -> Result<Outcome> {
    let scene = parse(SHAPES_JSON, "fig_shapes.json")?;
    let points = scene["sweep"].as_array().ok_or_else(|| missing("sweep"))?;
    let runs = settled(points);
    let pairs: Vec<(f64, f64)> = runs
        .iter()
        .filter_map(|(_, _, s)| Some((num(s, "tip_amplitude")?, num(s, "max_curvature")?)))
        .collect();
    if pairs.len() < 5 {
        return Err(missing("at least 5 settled runs in the shapes sweep"));
    }
    let rho = rank_correlation(&pairs);
    Ok(outcome(
        rho >= 0.95,
        format!(
            "Spearman rank correlation of tip amplitude and peak curvature over {} values of lambda omega0: {rho:.3} \
             (both dip at lambda omega0 = 0.75, nearest the onset)",
            pairs.len()
        ),
        &["nonlinear simulation", "committed sweep-sim shapes"],
        format!(
            "at {}; 'follows the same trend' read as rank correlation >= 0.95",
            resolution(&scene)
        ),
    ))
}

/// Simulation against linear analysis over `lambda omega0`: "qualitatively match" read
/// as within 15% everywhere, "slightly higher for moderate lambda omega0" as higher on
/// every run with `0.5 <= lambda omega0 <= 4`.
fn frequency_comparison() -> Result<Outcome> {
    let scene = parse(SHAPES_JSON, "fig_shapes.json")?;
    let points = scene["sweep"].as_array().ok_or_else(|| missing("sweep"))?;
    let rows: Vec<(f64, f64)> = settled(points)
        .iter()
        .filter_map(|(x, p, s)| Some((*x, num(s, "frequency")? / num(p, "lsa_frequency")? - 1.0)))
        .collect();
    let moderate: Vec<&(f64, f64)> = rows.iter().filter(|(x, _)| (0.5..=4.0).contains(x)).collect();
    let higher = !moderate.is_empty() && moderate.iter().all(|(_, d)| *d > 0.0);
    let close = rows.iter().all(|(_, d)| d.abs() <= 0.15);
    let (xmax, dmax) = rows
        .iter()
        .fold((f64::NAN, f64::NEG_INFINITY), |m, r| if r.1 > m.1 { *r } else { m });
    Ok(outcome(
        higher && close,
        format!(
            "simulation/linear - 1 over lambda omega0: {}; largest {dmax:+.3} at lambda omega0 = {xmax}",
            rows.iter()
                .map(|(x, d)| format!("{x}: {d:+.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        &[
            "nonlinear simulation",
            "linear analysis (cheb interpolant + map)",
            "committed sweep-sim shapes",
        ],
        format!(
            "beta = 0.5, sigma/sigma0 = 1.3 at {}; read as: within 15% everywhere, above on every run with \
             0.5 <= lambda omega0 <= 4 (below the linear frequency at lambda omega0 < 0.5)",
            resolution(&scene)
        ),
    ))
}

fn vcc(which: &str) -> Result<Outcome> {
    let scene = parse(VCC_JSON, "fig_vcc.json")?;
    let points = scene["points"].as_array().ok_or_else(|| missing("points"))?;
    // (c, total viscosity, sim ratio, lsa ratio, sim ve/N, sim De, lsa ve/N, lsa De)
    let rows: Vec<[f64; 8]> = points
        .iter()
        .filter_map(|p| {
            let l = &p["lsa"];
            Some([
                num(&p["run"], "x")?,
                num(l, "total_viscosity")?,
                num(p, "omega_ratio")?,
                num(l, "omega_ratio")?,
                num(p, "ve_over_newtonian")?,
                num(p, "de")?,
                num(l, "ve_over_newtonian")?,
                num(l, "de")?,
            ])
        })
        .collect();
    if rows.len() < 5 || rows.len() != points.len() {
        return Err(missing("a settled simulation at every concentration of the vcc sweep"));
    }
    let methods: &[&str] = &[
        "nonlinear simulation",
        "SI B concentration model",
        "committed sweep-sim vcc",
    ];
    let note = format!(
        "sigma/sigma0 = 1.5, k_b/L^4 = 0.25 at {}; ASSUMED mu_s = 1 mPa s (see lsa_frequency_vs_viscosity)",
        resolution(&scene)
    );
    let sim: Vec<f64> = rows.iter().map(|r| r[2]).collect();
    let last = rows.len() - 1;
    Ok(match which {
        "sim_vcc_non_monotonic" => {
            let (imin, min) = sim
                .iter()
                .enumerate()
                .fold((0, f64::INFINITY), |m, (i, &v)| if v < m.1 { (i, v) } else { m });
            let tail = &sim[last - 2..];
            let plateau = tail.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b))
                / tail.iter().fold(f64::INFINITY, |a, &b| a.min(b))
                - 1.0;
            outcome(
                imin > 0 && imin < last && sim[last] > min && plateau < 0.02,
                format!(
                    "omega(c)/omega(0): minimum {min:.4} at c = {} ppm, {:.4} at c = {} ppm; over the last three \
                     concentrations ({}-{} ppm) it varies by {:.1}%",
                    rows[imin][0],
                    sim[last],
                    rows[last][0],
                    rows[last - 2][0],
                    rows[last][0],
                    100.0 * plateau
                ),
                methods,
                format!("{note}; plateau read as < 2% variation over the last three concentrations"),
            )
        }
        "sim_vcc_ten_percent_higher" => {
            let v = sim[last];
            outcome(
                (1.05..=1.15).contains(&v),
                format!(
                    "omega(c)/omega(0) = {v:.4} at c = {} ppm ({:+.1}% above the value 1 of the large-lambda \
                     asymptotics eq. freq_asym_large_lambda)",
                    rows[last][0],
                    100.0 * (v - 1.0)
                ),
                methods,
                format!("{note}; 'about 10% higher' read as 5-15%"),
            )
        }
        "sim_vcc_above_lsa" => {
            let high: Vec<&[f64; 8]> = rows.iter().filter(|r| r[1] >= 2.0).collect();
            outcome(
                !high.is_empty() && high.iter().all(|r| r[2] > r[3]),
                format!(
                    "simulation/linear omega(c)/omega(0) at total viscosity >= 2: {}",
                    high.iter()
                        .map(|r| format!("{:.2}: {:.4}/{:.4}", r[1], r[2], r[3]))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                methods,
                format!("{note}; 'high polymer viscosity' read as total viscosity >= 2 mPa s"),
            )
        }
        _ => {
            // The linear curve omega_ve/omega_N(De), interpolated at the simulation's De.
            let lsa: Vec<(f64, f64)> = rows.iter().map(|r| (r[7], r[6])).collect();
            let at = |de: f64| -> Option<f64> {
                lsa.windows(2)
                    .find(|w| w[0].0 <= de && de <= w[1].0)
                    .map(|w| w[0].1 + (w[1].1 - w[0].1) * (de - w[0].0) / (w[1].0 - w[0].0))
            };
            let diffs: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r[0] > 0.0)
                .filter_map(|r| at(r[5]).map(|l| (r[5], r[4] / l - 1.0)))
                .collect();
            let worst_b = diffs.iter().fold(0.0f64, |m, d| m.max(d.1.abs()));
            let worst_a = rows.iter().fold(0.0f64, |m, r| m.max((r[2] / r[3] - 1.0).abs()));
            outcome(
                !diffs.is_empty() && worst_b <= 0.1 && worst_b < worst_a,
                format!(
                    "omega_VE/omega_N against De, simulation over linear at equal De: largest {:.1}% over {} points \
                     (De up to {:.2}); panel (a)'s omega(c)/omega(0) differ by up to {:.1}%",
                    100.0 * worst_b,
                    diffs.len(),
                    diffs.last().map_or(f64::NAN, |d| d.0),
                    100.0 * worst_a
                ),
                methods,
                format!("{note}; 'close agreement' read as within 10% and closer than panel (a)"),
            )
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Spearman's rho: identical orderings give 1, reversed give -1 (closed form).
    #[test]
    fn rank_correlation_of_known_orderings() {
        let up: Vec<(f64, f64)> = (0..6).map(|i| (i as f64, (i * i) as f64)).collect();
        assert!((rank_correlation(&up) - 1.0).abs() < 1e-15);
        let down: Vec<(f64, f64)> = (0..6).map(|i| (i as f64, -(i as f64))).collect();
        assert!((rank_correlation(&down) + 1.0).abs() < 1e-15);
    }
}
