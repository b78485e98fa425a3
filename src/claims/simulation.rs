//! The claims settled by the nonlinear simulation (Sec. 4.2-4.3, SI Sec. C).
//!
//! Simulations take minutes, so `follower check` reads the committed results of
//! `follower sweep-sim shapes` and `follower sweep-sim vcc`
//! (verification/simulation/fig_shapes.json, fig_vcc.json, embedded at build time);
//! tests/simulation_scenes.rs re-runs one point of each at the committed resolution and
//! requires the committed numbers, so they cannot go stale silently.

use super::scenes::{Computed, Num, Value};
use crate::problem::{Error, Result};
use crate::simulate::scene::SimulationSummary;
use crate::simulate::sweeps::{ShapesScene, SweepPoint, VccScene};
use crate::simulate::SimulationOptions;
use crate::viscoelastic::{direct_bifurcation, Fluid, ViscousCritical};
use serde::de::DeserializeOwned;

/// The committed shapes scene, `verification/simulation/fig_shapes.json`, embedded.
pub const SHAPES_JSON: &str = include_str!("../../verification/simulation/fig_shapes.json");
/// The committed concentration sweep, `verification/simulation/fig_vcc.json`, embedded.
pub const VCC_JSON: &str = include_str!("../../verification/simulation/fig_vcc.json");

fn parse<T: DeserializeOwned>(text: &str, name: &str) -> Result<T> {
    serde_json::from_str(text).map_err(|e| Error::data(format!("verification/simulation/{name}"), e))
}

fn shapes() -> Result<ShapesScene> {
    parse(SHAPES_JSON, "fig_shapes.json")
}

fn missing(what: &str) -> Error {
    Error::data(
        "verification/simulation",
        format!("missing {what} (regenerate with follower sweep-sim)"),
    )
}

/// "N_s = 40, dt = 5e-5, k_s = 1e4, Bdf2, 6 periods".
fn resolution(o: &SimulationOptions, periods: usize) -> String {
    format!(
        "N_s = {}, dt = {:e}, k_s = {:e}, {:?}, {periods} periods",
        o.ns, o.dt, o.ks, o.scheme
    )
}

/// `(x, point, simulation summary)` of the settled runs of a sweep.
fn settled(points: &[SweepPoint]) -> Vec<(f64, &SweepPoint, &SimulationSummary)> {
    points
        .iter()
        .filter_map(|p| {
            let s = p.simulation.as_ref().filter(|s| s.settled)?;
            Some((p.x, p, s))
        })
        .collect()
}

/// Each printed peak curvature against the extrapolated (inextensible, continuous)
/// value, with the error bound `|grid correction| + |penalty correction|/10` (the
/// grid's Richardson step leaves the O(ds) term of the same size; the penalty's is
/// linear in 1/k_s to ~5%); the rule widens it by the printed rounding. The run at the
/// SI's own defaults, with the SI's discrete curvature, is shown beside it.
pub(super) fn peak_curvatures(printed: &str) -> Result<Computed> {
    let scene = shapes()?;
    let values: Vec<&str> = printed.split(',').map(str::trim).collect();
    let mut rows = Vec::new();
    let mut nums: Vec<Num> = Vec::new();
    for (h, p) in scene.highlights.iter().zip(&values) {
        let (v, grid, penalty) = h
            .extrapolated
            .as_ref()
            .and_then(|e| e.get("max_curvature"))
            .ok_or_else(|| missing("extrapolated max_curvature"))?;
        let err = grid.abs() + 0.1 * penalty.abs();
        nums.push(Num::with_error(&format!("lambda omega0 = {}", h.lam_w0), v, err));
        let si = h.at_si_defaults.as_ref();
        rows.push(format!(
            "lambda omega0 = {}: {v:.3} +- {err:.3} (printed {p}; grid correction {grid:+.4}, penalty {penalty:+.4}); \
             at the SI's defaults {:.3} (the SI's discrete curvature {:.3})",
            h.lam_w0,
            si.and_then(|s| s.max_curvature).unwrap_or(f64::NAN),
            si.and_then(|s| s.max_curvature_si).unwrap_or(f64::NAN),
        ));
    }
    let runs = scene
        .highlights
        .first()
        .and_then(|h| h.extrapolated.as_ref())
        .map(|e| {
            e.runs
                .iter()
                .map(|run| format!("({}, {:e})", run.0, run.1))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default();
    // How far the middle highlight is from the inextensible onset (linear analysis at
    // fixed lambda, seeded by the run's own linear frequency).
    let c = ViscousCritical::from_references()?;
    let mid = scene
        .highlights
        .get(1)
        .ok_or_else(|| missing("the lambda omega0 = 0.75 highlight"))?;
    let (sigma_c, _) = direct_bifurcation(
        Fluid::new(0.5, mid.lam_w0 / c.omega0)?,
        1.3 * c.sigma0,
        mid.at_resolution.lsa_eta.im,
    )?;
    let margin = 1.3 * c.sigma0 / sigma_c - 1.0;
    let short = nums
        .iter()
        .map(|n| format!("{:.3}", n.value))
        .collect::<Vec<_>>()
        .join(", ");
    Ok(Computed::new(
        Value::Numbers(nums),
        rows.join("; "),
        &[
            &format!(
                "nonlinear simulation ({}), Richardson in ds^2 and 1/k_s",
                resolution(&scene.options, scene.periods)
            ),
            "committed sweep-sim shapes",
            "route (b) bifurcation point (shoot)",
        ],
        format!(
            "extrapolated from (N_s, k_s) = {runs} through the squared curvature (linear in the distance to the discrete \
             onset); lambda omega0 = {} lies {:.2}% above the inextensible onset (sigma_c/sigma0 = {:.4} there), \
             so its amplitude is set by the O(sigma/k_s) and O(ds^2) shifts of the discrete onset (the penalty's \
             shortening raises the effective load): the printed value fits neither the SI's own discretisation nor \
             the inextensible limit",
            mid.lam_w0,
            100.0 * margin,
            sigma_c / c.sigma0
        ),
    )
    .short(short))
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

pub(super) fn curvature_follows_amplitude() -> Result<Computed> {
    let scene = shapes()?;
    let pairs: Vec<(f64, f64)> = settled(&scene.sweep)
        .iter()
        .filter_map(|(_, _, s)| Some((s.tip_amplitude?, s.max_curvature?)))
        .collect();
    if pairs.len() < 5 {
        return Err(missing("at least 5 settled runs in the shapes sweep"));
    }
    let rho = rank_correlation(&pairs);
    Ok(Computed::new(
        Value::numbers(&[rho]),
        format!(
            "Spearman rank correlation of tip amplitude and peak curvature over {} values of lambda omega0: {rho:.3} \
             (both dip at lambda omega0 = 0.75, nearest the onset)",
            pairs.len()
        ),
        &["nonlinear simulation", "committed sweep-sim shapes"],
        format!("at {}", resolution(&scene.options, scene.periods)),
    ))
}

/// Simulation against linear analysis over `lambda omega0`: `simulation/linear - 1` on
/// every run, and on the runs with `0.5 <= lambda omega0 <= 4` ("moderate").
pub(super) fn frequency_comparison() -> Result<Computed> {
    let scene = shapes()?;
    let rows: Vec<(f64, f64)> = settled(&scene.sweep)
        .iter()
        .filter_map(|(x, p, s)| Some((*x, s.frequency? / p.lsa_frequency - 1.0)))
        .collect();
    let moderate: Vec<f64> = rows
        .iter()
        .filter(|(x, _)| (0.5..=4.0).contains(x))
        .map(|r| r.1)
        .collect();
    let all: Vec<f64> = rows.iter().map(|r| r.1.abs()).collect();
    let (xmax, dmax) = rows
        .iter()
        .fold((f64::NAN, f64::NEG_INFINITY), |m, r| if r.1 > m.1 { *r } else { m });
    Ok(Computed::new(
        Value::Parts(vec![Value::numbers(&moderate), Value::numbers(&all)]),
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
            "beta = 0.5, sigma/sigma0 = 1.3 at {}; judged: the differences at 0.5 <= lambda omega0 <= 4, then all \
             of them in absolute value (below the linear frequency at lambda omega0 < 0.5)",
            resolution(&scene.options, scene.periods)
        ),
    )
    .short(format!("largest {dmax:+.3} at lambda omega0 = {xmax}")))
}

/// One concentration of the vcc sweep, simulation beside linear analysis.
struct VccRow {
    c: f64,
    total_viscosity: f64,
    sim_ratio: f64,
    lsa_ratio: f64,
    sim_ve_over_n: f64,
    sim_de: f64,
    lsa_ve_over_n: f64,
    lsa_de: f64,
}

/// The rows, the methods and the note shared by the vcc claims.
fn vcc() -> Result<(Vec<VccRow>, Vec<&'static str>, String)> {
    let scene: VccScene = parse(VCC_JSON, "fig_vcc.json")?;
    let rows: Vec<VccRow> = scene
        .points
        .iter()
        .filter_map(|p| {
            Some(VccRow {
                c: p.run.x,
                total_viscosity: p.lsa.total_viscosity,
                sim_ratio: p.omega_ratio?,
                lsa_ratio: p.lsa.omega_ratio,
                sim_ve_over_n: p.ve_over_newtonian?,
                sim_de: p.de?,
                lsa_ve_over_n: p.lsa.ve_over_newtonian,
                lsa_de: p.lsa.de,
            })
        })
        .collect();
    if rows.len() < 5 || rows.len() != scene.points.len() {
        return Err(missing("a settled simulation at every concentration of the vcc sweep"));
    }
    let methods = vec![
        "nonlinear simulation",
        "SI B concentration model",
        "committed sweep-sim vcc",
    ];
    let note = format!(
        "sigma/sigma0 = 1.5, k_b/L^4 = 0.25 at {}; ASSUMED mu_s = 1 mPa s (see lsa_frequency_vs_viscosity)",
        resolution(&scene.options, scene.periods)
    );
    Ok((rows, methods, note))
}

/// The minimum of omega(c)/omega(0) and how it rises after it: `(minimum interior,
/// last - minimum, variation over the last three concentrations)`.
pub(super) fn vcc_non_monotonic() -> Result<Computed> {
    let (rows, methods, note) = vcc()?;
    let sim: Vec<f64> = rows.iter().map(|r| r.sim_ratio).collect();
    let last = rows.len() - 1;
    let (imin, min) = sim
        .iter()
        .enumerate()
        .fold((0, f64::INFINITY), |m, (i, &v)| if v < m.1 { (i, v) } else { m });
    let tail = &sim[last - 2..];
    let plateau =
        tail.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b)) / tail.iter().fold(f64::INFINITY, |a, &b| a.min(b)) - 1.0;
    Ok(Computed::new(
        Value::Parts(vec![Value::numbers(&[sim[last] - min]), Value::numbers(&[plateau])]),
        format!(
            "omega(c)/omega(0): minimum {min:.4} at c = {} ppm, {:.4} at c = {} ppm; over the last three \
             concentrations ({}-{} ppm) it varies by {:.1}%",
            rows[imin].c,
            sim[last],
            rows[last].c,
            rows[last - 2].c,
            rows[last].c,
            100.0 * plateau
        ),
        &methods,
        format!("{note}; judged: the rise after the minimum, then the variation over the last three concentrations (the plateau)"),
    )
    .short(format!("min {min:.4} at {} ppm, plateau {:.1}%", rows[imin].c, 100.0 * plateau))
    .check("the minimum lies inside the sweep", imin > 0 && imin < last))
}

pub(super) fn vcc_ten_percent_higher() -> Result<Computed> {
    let (rows, methods, note) = vcc()?;
    let last = &rows[rows.len() - 1];
    let v = last.sim_ratio;
    Ok(Computed::new(
        Value::numbers(&[v]),
        format!(
            "omega(c)/omega(0) = {v:.4} at c = {} ppm ({:+.1}% above the value 1 of the large-lambda \
             asymptotics eq. freq_asym_large_lambda)",
            last.c,
            100.0 * (v - 1.0)
        ),
        &methods,
        note,
    ))
}

/// Simulation minus linear omega(c)/omega(0) where the total viscosity is high.
pub(super) fn vcc_above_lsa() -> Result<Computed> {
    let (rows, methods, note) = vcc()?;
    let high: Vec<&VccRow> = rows.iter().filter(|r| r.total_viscosity >= 2.0).collect();
    Ok(Computed::new(
        Value::numbers(&high.iter().map(|r| r.sim_ratio - r.lsa_ratio).collect::<Vec<_>>()),
        format!(
            "simulation/linear omega(c)/omega(0) at total viscosity >= 2: {}",
            high.iter()
                .map(|r| format!("{:.2}: {:.4}/{:.4}", r.total_viscosity, r.sim_ratio, r.lsa_ratio))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        &methods,
        format!("{note}; judged: simulation - linear"),
    )
    .short(format!(
        "{} of {} above",
        high.iter().filter(|r| r.sim_ratio > r.lsa_ratio).count(),
        high.len()
    )))
}

/// Panel (b) against panel (a): the largest relative difference of omega_VE/omega_N at
/// equal De (the linear curve interpolated at the simulation's De), and how much
/// smaller it is than panel (a)'s largest difference of omega(c)/omega(0).
pub(super) fn vcc_de_agreement() -> Result<Computed> {
    let (rows, methods, note) = vcc()?;
    let lsa: Vec<(f64, f64)> = rows.iter().map(|r| (r.lsa_de, r.lsa_ve_over_n)).collect();
    let at = |de: f64| -> Option<f64> {
        lsa.windows(2)
            .find(|w| w[0].0 <= de && de <= w[1].0)
            .map(|w| w[0].1 + (w[1].1 - w[0].1) * (de - w[0].0) / (w[1].0 - w[0].0))
    };
    let diffs: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.c > 0.0)
        .filter_map(|r| at(r.sim_de).map(|l| (r.sim_de, r.sim_ve_over_n / l - 1.0)))
        .collect();
    let worst_b = diffs
        .iter()
        .map(|d| d.1.abs())
        .fold(None, |m: Option<f64>, d| Some(m.map_or(d, |m| m.max(d))));
    let worst_a = rows
        .iter()
        .fold(0.0f64, |m, r| m.max((r.sim_ratio / r.lsa_ratio - 1.0).abs()));
    let worst_b_or_nan = worst_b.unwrap_or(f64::NAN);
    Ok(Computed::new(
        Value::Parts(vec![
            Value::numbers(worst_b.as_slice()),
            Value::numbers(&worst_b.map(|b| worst_a - b).into_iter().collect::<Vec<_>>()),
        ]),
        format!(
            "omega_VE/omega_N against De, simulation over linear at equal De: largest {:.1}% over {} points \
             (De up to {:.2}); panel (a)'s omega(c)/omega(0) differ by up to {:.1}%",
            100.0 * worst_b_or_nan,
            diffs.len(),
            diffs.last().map_or(f64::NAN, |d| d.0),
            100.0 * worst_a
        ),
        &methods,
        format!("{note}; judged: the largest difference at equal De, then panel (a)'s largest minus it"),
    )
    .short(format!("within {:.1}% at equal De", 100.0 * worst_b_or_nan)))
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
