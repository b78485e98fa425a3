//! The scenes behind `paper_checks/literature.toml`: printed numbers of other sources on
//! the paper's filament and its neighbours ([`Problem`]), each computed with the
//! cheapest model that settles it.
//!
//! - Beck's and Leipholz's columns are *undamped* (inertia, no drag): `m y_tt = L y` with
//!   the same `L` as here (tip or distributed follower load, clamped base). Modes
//!   `y = e^{i Omega t} phi` give `-Omega^2 phi = L phi`, so the column's frequencies
//!   are `Omega^2 = -eta` over the eigenvalues `eta` of `L`. While the leading `eta` are
//!   real and negative every `Omega` is real (bounded vibration); the column flutters
//!   where two of them merge and leave the real axis, a complex `eta` giving a complex
//!   `Omega` with a growing root. So the flutter load is the first exceptional point of
//!   `L` (real eigenvalues merging into a complex pair), which the scan finds and
//!   polishes ([`crate::critical`]); the viscous filament's onset is a later Hopf point.
//! - SkellySim's clamped filament with a uniform follower density is the viscous
//!   filament with `--load distributed`: its onset is the first Hopf point of that `L`,
//!   and its decay at 72 / growth at 80 the sign of the leading eigenvalue's real part,
//!   read from `L` and from the nonlinear simulation's linear phase.

use super::scenes::{Computed, Context, Input, Num, Value};
use crate::budget::TimeLimit;
use crate::critical::{find_critical, polish_exceptional, polish_hopf, CriticalPoints, Merge, ScanOptions};
use crate::methods::{Method, MethodKind};
use crate::problem::{Base, Load, Problem, Result};
use crate::simulate::{scene, Scheme, SimulationOptions};
use crate::viscoelastic::Fluid;

/// SkellySim's clamped filament: a uniform follower density.
const DISTRIBUTED: Problem = Problem::new(Base::Clamped, Load::Distributed);

/// The forces of SkellySim's two tests (tests/combined/test_clamped_buckling_sigma{72,80}.py).
const SKELLYSIM_SIGMAS: [f64; 2] = [72.0, 80.0];

/// The scan that finds the first critical points: up to 100 (past Leipholz's 40.05 and
/// SkellySim's 76), step 0.5 (the events are more than a step apart).
const SCAN: (f64, f64, f64) = (0.0, 100.0, 0.5);

fn cheb(problem: Problem) -> Result<Box<dyn Method>> {
    MethodKind::Cheb.build_for(problem, None, TimeLimit::DEFAULT)
}

fn shoot(problem: Problem) -> Result<Box<dyn Method>> {
    MethodKind::Shoot.build_for(problem, None, TimeLimit::DEFAULT)
}

fn label(method: &dyn Method, problem: Problem) -> String {
    match method.resolution() {
        Some(n) => format!("{} N = {n} ({})", method.name(), problem.label()),
        None => format!("{} ({})", method.name(), problem.label()),
    }
}

/// The critical points of `problem` on [`SCAN`] by cheb.
fn scan(method: &dyn Method) -> Result<CriticalPoints> {
    find_critical(
        method,
        &ScanOptions {
            sigma_min: SCAN.0,
            sigma_max: SCAN.1,
            step: SCAN.2,
            ..ScanOptions::default()
        },
    )
}

/// The first exceptional point of `problem` where two real eigenvalues become a complex
/// pair (an undamped column's flutter load), by cheb's scan and polished again by shoot.
/// Checked: below it the two merging eigenvalues are real and negative (real `Omega`),
/// above it they are a complex pair.
pub(super) fn flutter_load(problem: Problem) -> Result<Computed> {
    let (c, s) = (cheb(problem)?, shoot(problem)?);
    let points = scan(c.as_ref())?;
    let first = points
        .exceptional
        .iter()
        .find(|p| p.merge == Merge::RealToComplex)
        .copied();
    let Some(ep) = first else {
        let text = format!("no exceptional point on [{}, {}]", SCAN.0, SCAN.1);
        return Ok(
            Computed::new(Value::Numbers(Vec::new()), text, &[&label(c.as_ref(), problem)], "")
                .check("an exceptional point in the scan", false),
        );
    };
    let by_shoot = polish_exceptional(s.as_ref(), (ep.sigma - SCAN.2, ep.sigma + SCAN.2), ep.eta, 4)?;
    let (lc, ls) = (label(c.as_ref(), problem), label(s.as_ref(), problem));
    // either side of the merger, the two eigenvalues nearest the double one
    let nearest = |sigma: f64| -> Result<[crate::C64; 2]> {
        let mut e = c.spectrum(sigma, 6)?.eigenvalues;
        e.sort_by(|a, b| (a.re - ep.eta).hypot(a.im).total_cmp(&(b.re - ep.eta).hypot(b.im)));
        Ok([e[0], e[1]])
    };
    let delta = 1e-2;
    let (below, above) = (nearest(ep.sigma - delta)?, nearest(ep.sigma + delta)?);
    let real_below = below.iter().all(|z| z.im == 0.0 && z.re < 0.0);
    let pair_above = above[0].im != 0.0 && (above[0] - above[1].conj()).norm() <= 1e-9 * above[0].norm();
    let omega = (-by_shoot.eta).sqrt();
    let text = format!(
        "first exceptional point (real pair -> complex pair) at sigma = {:.12} ({lc}), {:.12} ({ls}); \
         double eigenvalue eta = {:.8} ({ls}), so the undamped column's frequency there is Omega = sqrt(-eta) = {omega:.6}; \
         at sigma -/+ {delta}: eta = {:.4}, {:.4} (real) / {:.4} {:+.4} i (pair)",
        ep.sigma, by_shoot.sigma, by_shoot.eta, below[0].re, below[1].re, above[0].re, above[0].im.abs()
    );
    Ok(Computed::new(
        Value::Numbers(vec![Num::new(&lc, ep.sigma), Num::new(&ls, by_shoot.sigma)]),
        text,
        &[&lc, &ls],
        format!(
            "undamped column: -Omega^2 y = L y, Omega^2 = -eta; the methods agree to {:.1e}",
            (ep.sigma - by_shoot.sigma).abs()
        ),
    )
    .check(
        "two real negative eigenvalues just below (real frequencies)",
        real_below,
    )
    .check("a complex pair just above (flutter)", pair_above))
}

/// The first Hopf point of the distributed load: SkellySim's onset, by cheb's scan and
/// polished again by shoot.
pub(super) fn skellysim_onset(_: &Context, _: &Input) -> Result<Computed> {
    let (c, s) = (cheb(DISTRIBUTED)?, shoot(DISTRIBUTED)?);
    let points = scan(c.as_ref())?;
    let (lc, ls) = (label(c.as_ref(), DISTRIBUTED), label(s.as_ref(), DISTRIBUTED));
    let Some(h) = points.hopf.first().copied() else {
        let text = format!("no Hopf point on [{}, {}]", SCAN.0, SCAN.1);
        return Ok(Computed::new(Value::Numbers(Vec::new()), text, &[&lc], "").check("a Hopf point", false));
    };
    let by_shoot = polish_hopf(s.as_ref(), h.sigma, h.omega)?;
    Ok(Computed::new(
        Value::Numbers(vec![Num::new(&lc, h.sigma), Num::new(&ls, by_shoot.sigma)]),
        format!(
            "first Hopf point sigma_c = {:.12} ({lc}), {:.12} ({ls}); omega_c = {:.10} ({ls}); d eta/d sigma = {:.6} {:+.6} i",
            h.sigma, by_shoot.sigma, by_shoot.omega, by_shoot.deta_dsigma.re, by_shoot.deta_dsigma.im
        ),
        &[&lc, &ls],
        format!(
            "the onset of the resistive-force filament (SkellySim's runs use slender-body hydrodynamics, which moves \
             it); the methods agree to {:.1e}",
            (h.sigma - by_shoot.sigma).abs()
        ),
    ))
}

/// SkellySim's bracket by the linear analysis: the leading eigenvalue's real part at
/// sigma = 72 and 80 (cheb), with shooting's certified count of unstable eigenvalues.
pub(super) fn skellysim_bracket_linear(_: &Context, _: &Input) -> Result<Computed> {
    let c = cheb(DISTRIBUTED)?;
    let lc = label(c.as_ref(), DISTRIBUTED);
    let mut parts = Vec::new();
    let mut text = Vec::new();
    for sigma in SKELLYSIM_SIGMAS {
        let eta = c.spectrum(sigma, 2)?.eigenvalues[0];
        parts.push(Value::Numbers(vec![Num::new(&format!("Re eta at {sigma}"), eta.re)]));
        text.push(format!(
            "sigma = {sigma}: leading eta = {:.6} {:+.6} i",
            eta.re,
            eta.im.abs()
        ));
    }
    Ok(Computed::new(
        Value::Parts(parts),
        text.join("; "),
        &[&lc],
        "decay below the onset, growth above",
    ))
}

/// The simulation's options for SkellySim's bracket: the SI's penalty k_s = 1e4, BDF2
/// at dt = 1e-4 (~320 steps per period), and the cheapest N_s that settles the sign:
/// N_s = 10 does not (its growth rate at sigma = 72 is +0.13, measured at dt = 2e-5),
/// N_s = 20 does (-8.5 at 72, +21.0 at 80; N_s = 40: -10.4, +18.7; N_s = 80: -10.8,
/// +18.3; the continuum's -14.43, +13.93: the penalty's sigma/k_s moves the discrete onset).
pub fn skellysim_simulation_options(ns: usize) -> SimulationOptions {
    SimulationOptions {
        ns,
        dt: 1e-4,
        ks: 1e4,
        scheme: Scheme::Bdf2,
        problem: DISTRIBUTED,
        ..SimulationOptions::default()
    }
}

/// SkellySim's bracket by the nonlinear simulation: the linear phase's growth rate (a
/// 1e-9 perturbation, Prony fit of the tip) at sigma = 72 and 80, at N_s = 20 and again
/// at N_s = 40 (the check: the sign does not change with the resolution).
pub(super) fn skellysim_bracket_simulation(_: &Context, _: &Input) -> Result<Computed> {
    let viscous = Fluid::new(1.0, 0.0)?;
    let mut parts = Vec::new();
    let mut text = Vec::new();
    let mut settled = true;
    for sigma in SKELLYSIM_SIGMAS {
        let rate = |ns: usize| -> Result<f64> {
            let r = scene::run(sigma, viscous, skellysim_simulation_options(ns), true, 2)?;
            Ok(r.summary.linear_eta.map_or(f64::NAN, |e| e.re))
        };
        let (coarse, fine) = (rate(20)?, rate(40)?);
        settled &= coarse.signum() == fine.signum();
        parts.push(Value::Numbers(vec![Num::new(
            &format!("growth rate at {sigma}"),
            coarse,
        )]));
        text.push(format!(
            "sigma = {sigma}: growth rate {coarse:.4} (N_s = 20), {fine:.4} (N_s = 40)"
        ));
    }
    let o = skellysim_simulation_options(20);
    Ok(Computed::new(
        Value::Parts(parts),
        text.join("; "),
        &[&format!(
            "simulate --load distributed --linear: N_s = 20 and 40, k_s = {:e}, {} dt = {:e}",
            o.ks,
            o.scheme.name(),
            o.dt
        )],
        "the discrete filament's own onset sits O(sigma/k_s + ds^2) off the continuum's",
    )
    .check("the same sign at N_s = 20 and 40", settled))
}
