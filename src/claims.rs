//! The paper's claims, checked: `follower check`, the main job.
//!
//! The claims are data (`paper_checks/claims.toml`, embedded at build time): an id, a
//! short quote, where it stands, its kind, the printed statement, and the *scene* that
//! settles it. Each scene uses the cheapest model that settles the claim at its
//! printed precision: Hopf points by polishing the printed values with two
//! independent methods (cheb, shoot); everything viscoelastic from one interpolant of
//! the viscous branch and the algebraic map; properties over a fixed pseudo-random
//! sample. A printed number holds if the computed value rounds to it at its printed
//! precision ("~ 37.7" holds if the value rounds to 37.7).

use crate::asymptotics::Asymptotics;
use crate::critical::{polish_hopf, HopfPoint, EXCEPTIONAL_SEEDS, HOPF_SEEDS};
use crate::experiments::{is_non_monotonic, Rheology};
use crate::methods::shooting::Shooting;
use crate::methods::{Method, MethodKind};
use crate::problem::{Error, Result};
use crate::simulate::scene::amplitude_scaling;
use crate::simulate::{Scheme, SimulationOptions};
use crate::stats::SplitMix64;
use crate::study::convergence::{analyse, KindHint};
use crate::viscoelastic::{direct_bifurcation, Fluid, ViscousBranch};
use serde::{Deserialize, Serialize};
use std::cell::OnceCell;
use std::fmt;

mod simulation;

pub use simulation::{SHAPES_JSON, VCC_JSON};

/// The claims file, embedded.
pub const CLAIMS_TOML: &str = include_str!("../paper_checks/claims.toml");

/// One claim as written in `paper_checks/claims.toml`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ClaimSpec {
    pub id: String,
    pub location: String,
    pub quote: String,
    pub kind: String,
    pub printed: String,
    pub scene: String,
    pub needs: Option<String>,
    /// The verdict a careful check reaches (tests fail when it changes).
    pub expected: Status,
}

#[derive(Deserialize)]
struct ClaimFile {
    claim: Vec<ClaimSpec>,
}

/// Every claim in the file.
pub fn specs() -> Result<Vec<ClaimSpec>> {
    let f: ClaimFile = toml::from_str(CLAIMS_TOML).map_err(|e| Error::data("paper_checks/claims.toml", e))?;
    Ok(f.claim)
}

/// The outcome of one claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Reproduced,
    /// The statement as printed is wrong; a corrected form is reproduced.
    Erratum,
    NotReproduced,
    /// Needs a scene that does not exist yet.
    Pending,
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Status::Reproduced => "reproduced",
            Status::Erratum => "erratum",
            Status::NotReproduced => "not_reproduced",
            Status::Pending => "pending",
        })
    }
}

/// A claim with its verdict.
#[derive(Debug, Clone, Serialize)]
pub struct Verdict {
    pub id: String,
    pub location: String,
    pub quote: String,
    pub printed: String,
    pub computed: String,
    pub verdict: Status,
    /// The methods (and resolutions) that produced the computed values.
    pub methods: Vec<String>,
    /// How it was settled: agreement between methods, the corrected form, what is needed.
    pub note: String,
    #[serde(skip)]
    pub expected: Status,
}

/// Verdict counts.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Summary {
    pub reproduced: usize,
    pub erratum: usize,
    pub not_reproduced: usize,
    pub pending: usize,
}

/// The whole check.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub claims: Vec<Verdict>,
    pub summary: Summary,
}

/// Does `value` round to `printed` at the printed number of decimals?
pub fn rounds_to_printed(value: f64, printed: &str) -> bool {
    let Ok(p) = printed.parse::<f64>() else { return false };
    let decimals = printed.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    let half_unit = 0.5 * 10f64.powi(-decimals);
    (value - p).abs() <= half_unit
}

/// What a scene found.
struct Outcome {
    computed: String,
    status: Status,
    methods: Vec<String>,
    note: String,
}

fn outcome(ok: bool, computed: String, methods: &[&str], note: String) -> Outcome {
    Outcome {
        computed,
        status: if ok { Status::Reproduced } else { Status::NotReproduced },
        methods: methods.iter().map(|m| m.to_string()).collect(),
        note,
    }
}

/// Shared, lazily computed inputs of the scenes.
#[derive(Default)]
struct Context {
    cheb: OnceCell<[HopfPoint; 2]>,
    shoot: OnceCell<[HopfPoint; 2]>,
    branch: OnceCell<ViscousBranch>,
}

const CHEB: &str = "cheb N = 24";
const SHOOT: &str = "shoot (characteristic determinant)";
const BRANCH: &str = "viscous branch: cheb N = 24 Chebyshev interpolant in sigma + eq. ve_eig_val";
const DIRECT: &str = "direct: Newton on the shooting determinant at fixed lambda";

impl Context {
    fn hopf(method: &dyn Method) -> Result<[HopfPoint; 2]> {
        Ok([
            polish_hopf(method, HOPF_SEEDS[0].0, HOPF_SEEDS[0].1)?,
            polish_hopf(method, HOPF_SEEDS[1].0, HOPF_SEEDS[1].1)?,
        ])
    }
    fn cheb(&self) -> Result<&[HopfPoint; 2]> {
        if self.cheb.get().is_none() {
            let _ = self.cheb.set(Context::hopf(MethodKind::Cheb.build(None)?.as_ref())?);
        }
        Ok(self.cheb.get().expect("set above"))
    }
    fn shoot(&self) -> Result<&[HopfPoint; 2]> {
        if self.shoot.get().is_none() {
            let _ = self.shoot.set(Context::hopf(&Shooting::default())?);
        }
        Ok(self.shoot.get().expect("set above"))
    }
    fn branch(&self) -> Result<&ViscousBranch> {
        if self.branch.get().is_none() {
            let _ = self.branch.set(ViscousBranch::default_branch()?);
        }
        Ok(self.branch.get().expect("set above"))
    }
}

/// The k_b/L^4 panels of SI Figs. fig_vcc_lsa_*: 0.1, 0.25 and 2 are printed, the
/// values in between assumed.
const KB_OVER_L4: [f64; 5] = [0.1, 0.25, 0.5, 1.0, 2.0];

/// Size of the random samples of the theorem claims.
const PROPERTY_CASES: usize = 2000;

/// Random (sigma on the branch, beta in (0, 1), lambda with lambda omega0 in [1e-3, 1e3]).
fn random_parameters(branch: &ViscousBranch, rng: &mut SplitMix64) -> (f64, f64, f64) {
    let c = branch.critical;
    let sigma = c.sigma0 + (c.sigma1 - c.sigma0) * rng.uniform();
    let beta = 1e-3 + (1.0 - 2e-3) * rng.uniform();
    let lam = 10f64.powf(-3.0 + 6.0 * rng.uniform()) / c.omega0;
    (sigma, beta, lam)
}

/// A property over the random sample: returns the number of violations.
fn violations(branch: &ViscousBranch, mut check: impl FnMut(f64, f64, f64) -> Result<bool>) -> Result<usize> {
    let mut rng = SplitMix64::new(0x5eed);
    let mut bad = 0;
    for _ in 0..PROPERTY_CASES {
        let (s, b, l) = random_parameters(branch, &mut rng);
        if !check(s, b, l)? {
            bad += 1;
        }
    }
    Ok(bad)
}

fn theorem(bad: usize, what: &str, methods: &[&str]) -> Outcome {
    outcome(
        bad == 0,
        format!("{} violations in {PROPERTY_CASES} random cases", bad),
        methods,
        format!(
            "{what}; sample: sigma uniform on [sigma0, 174.6], beta uniform on (0, 1), lambda omega0 log-uniform on [1e-3, 1e3], fixed seed"
        ),
    )
}

/// A printed number against two methods' values.
fn printed_number(printed: &str, values: &[(&str, f64)]) -> Outcome {
    let all = values.iter().all(|(_, v)| rounds_to_printed(*v, printed));
    let spread = values.iter().map(|v| v.1).fold(f64::NEG_INFINITY, f64::max)
        - values.iter().map(|v| v.1).fold(f64::INFINITY, f64::min);
    let computed = values
        .iter()
        .map(|(m, v)| format!("{v:.12} ({m})"))
        .collect::<Vec<_>>()
        .join(", ");
    let note = format!(
        "{}; the methods agree to {spread:.1e}",
        if all {
            format!("every value rounds to the printed {printed}")
        } else {
            format!("does not round to {printed}")
        }
    );
    outcome(all, computed, &values.iter().map(|v| v.0).collect::<Vec<_>>(), note)
}

fn run_scene(spec: &ClaimSpec, ctx: &Context) -> Result<Outcome> {
    let printed = spec.printed.as_str();
    if let Some(o) = simulation::run(&spec.scene, printed)? {
        return Ok(o);
    }
    Ok(match spec.scene.as_str() {
        "sigma0" => printed_number(printed, &[(CHEB, ctx.cheb()?[0].sigma), (SHOOT, ctx.shoot()?[0].sigma)]),
        "omega0" => printed_number(printed, &[(CHEB, ctx.cheb()?[0].omega), (SHOOT, ctx.shoot()?[0].omega)]),
        "second_crossing" => printed_number(printed, &[(CHEB, ctx.cheb()?[1].sigma), (SHOOT, ctx.shoot()?[1].sigma)]),
        "single_unstable_pair" => single_unstable_pair(ctx)?,
        "viscous_eig_leading" => viscous_eig_leading(ctx)?,
        "viscous_eig_four" => viscous_eig_four(ctx)?,
        "ve_implies_viscous" => {
            let b = ctx.branch()?;
            let bad = violations(b, |s, beta, lam| {
                let eta_v = b.eval(s)?.0;
                let r = Fluid::new(beta, lam)?.to_viscoelastic(eta_v);
                let unstable = r.physical.re > 0.0 || r.second.is_some_and(|z| z.re > 0.0);
                Ok(!unstable || eta_v.re > 0.0)
            })?;
            // The algebra itself: random eta_ve with Re > 0 map to Re eta_v > 0.
            let mut rng = SplitMix64::new(7);
            let mut algebra_bad = 0;
            for _ in 0..PROPERTY_CASES {
                let eta_ve = crate::C64::new(1e3 * rng.uniform(), 1e4 * (rng.uniform() - 0.5));
                let f = Fluid::new(1e-3 + 0.998 * rng.uniform(), 10f64.powf(-4.0 + 6.0 * rng.uniform()))?;
                if f.to_viscous(eta_ve).re <= 0.0 {
                    algebra_bad += 1;
                }
            }
            theorem(
                bad + algebra_bad,
                "both roots for the leading viscous eigenvalue, and the map on random eta_ve with Re > 0",
                &[BRANCH],
            )
        }
        "more_force" => {
            let b = ctx.branch()?;
            let mut rng = SplitMix64::new(11);
            let mut bad = 0;
            for _ in 0..PROPERTY_CASES {
                let beta = 0.05 + 0.94 * rng.uniform();
                let de = 10f64.powf(-3.0 + 6.0 * rng.uniform());
                if b.point_at_de(beta, de)?.sigma <= b.critical.sigma0 {
                    bad += 1;
                }
            }
            theorem(
                bad,
                "points of the bifurcation curve at random (beta in [0.05, 0.99], De log-uniform on [1e-3, 1e3])",
                &[BRANCH],
            )
        }
        "higher_frequency" => {
            let b = ctx.branch()?;
            let bad = violations(b, |s, beta, lam| {
                let eta_v = b.eval(s)?.0;
                let eta_ve = Fluid::new(beta, lam)?.to_viscoelastic(eta_v).physical;
                Ok(eta_ve.re <= 0.0 || eta_ve.im > eta_v.im)
            })?;
            theorem(
                bad,
                "Im eta_ve > Im eta_v whenever Re eta_ve > 0 (upper members)",
                &[BRANCH],
            )
        }
        "one_root_negative" => {
            let b = ctx.branch()?;
            let bad = violations(b, |s, beta, lam| {
                let r = Fluid::new(beta, lam)?.to_viscoelastic(b.eval(s)?.0);
                Ok(r.second.is_some_and(|z| z.re < 0.0))
            })?;
            theorem(bad, "the second root of eq. ve_eig_val has Re < 0", &[BRANCH])
        }
        "second_root_below" => {
            let b = ctx.branch()?;
            let bad = violations(b, |s, beta, lam| {
                let r = Fluid::new(beta, lam)?.to_viscoelastic(b.eval(s)?.0);
                Ok(r.second.is_some_and(|z| z.re < -1.0 / lam))
            })?;
            theorem(bad, "Re(second root) < -1/lambda", &[BRANCH])
        }
        "large_lambda" => {
            let c = ctx.branch()?.critical;
            let mut worst: f64 = 0.0;
            for beta in [0.1, 0.5, 0.9] {
                let (s, w) = direct_bifurcation(Fluid::new(beta, 1e6 / c.omega0)?, c.sigma0, c.omega0 / beta)?;
                worst = worst
                    .max((s / c.sigma0 - 1.0).abs())
                    .max((w * beta / c.omega0 - 1.0).abs());
            }
            outcome(
                worst < 1e-4,
                format!("at lambda omega0 = 1e6: |sigma/sigma0 - 1|, |beta omega/omega0 - 1| <= {worst:.1e} for beta = 0.1, 0.5, 0.9"),
                &[DIRECT],
                "the O(1/lambda) remainder is visible at ~1e-6".into(),
            )
        }
        "small_polymer" => small_polymer(ctx)?,
        "force_peak" => {
            let p = ctx.branch()?.peak(0.999)?;
            let ok = rounds_to_printed(p.lam_w0, printed);
            outcome(
                ok,
                format!(
                    "lambda omega0 = {:.6} at beta = 0.999 (De = 1/sqrt(beta) exactly)",
                    p.lam_w0
                ),
                &[BRANCH],
                "the beta -> 1 statement, checked at beta = 0.999; 0.7174 at beta = 0.5".into(),
            )
        }
        "frequency_peak" => {
            let b = ctx.branch()?;
            let formula = Asymptotics::new(b.critical).frequency_peak_lam_w0();
            let grid: Vec<f64> = (0..400).map(|i| 10f64.powf(-1.0 + 3.0 * i as f64 / 399.0)).collect();
            let numerical = b.frequency_peak(0.999, &grid)?.map_or(f64::NAN, |p| p.lam_w0);
            let ok = rounds_to_printed(formula, printed) && rounds_to_printed(numerical, printed);
            outcome(
                ok,
                format!("formula {formula:.6} (a, b from the 256-bit reference); numerical peak at beta = 0.999: {numerical:.6}"),
                &[BRANCH],
                "the numerical peak tends to the formula as beta -> 1 (2.926 at 0.95, 3.045 at 0.99)".into(),
            )
        }
        "two_hopf_interval" => two_hopf_interval(ctx)?,
        "example_1_01" => {
            let b = ctx.branch()?;
            let dots = b.points_at_sigma(0.95, 1.01 * b.critical.sigma0)?;
            let desc: Vec<String> = dots
                .iter()
                .map(|p| {
                    format!(
                        "lambda omega0 = {:.4}, omega/omega0 = {:.5}",
                        p.lam_w0, p.omega_over_omega0
                    )
                })
                .collect();
            outcome(dots.len() == 2, format!("{} points: {}", dots.len(), desc.join("; ")), &[BRANCH], "the higher relaxation time has the higher frequency; note that 1.01 lies outside the printed two-Hopf interval (see two_hopf_interval)".into())
        }
        "peak_falls" => {
            let b = ctx.branch()?;
            let peaks = (1..=9)
                .map(|k| b.peak(k as f64 / 10.0).map(|p| p.lam_w0))
                .collect::<Result<Vec<_>>>()?;
            let ok = peaks.windows(2).all(|w| w[0] < w[1]);
            outcome(
                ok,
                format!(
                    "peak lambda omega0 for beta = 0.1 ... 0.9: {}",
                    peaks.iter().map(|p| format!("{p:.4}")).collect::<Vec<_>>().join(", ")
                ),
                &[BRANCH],
                "strictly increasing in beta".into(),
            )
        }
        "peak_beta_0_5" => {
            let p = ctx.branch()?.peak(0.5)?;
            outcome(
                rounds_to_printed(p.lam_w0, printed),
                format!(
                    "lambda omega0 = {:.6} (sigma/sigma0 = {:.6}, De = sqrt 2)",
                    p.lam_w0, p.sigma_over_sigma0
                ),
                &[BRANCH],
                "polished at De = 1/sqrt(beta)".into(),
            )
        }
        "three_points" => three_points(ctx)?,
        "single_valued_de" => {
            let mono = ctx.branch()?.ratio_is_monotone()?;
            outcome(
                mono,
                format!("Re/Im of the viscous eigenvalue rises monotonically on [sigma0, 174.6]: {mono}"),
                &[BRANCH],
                "with r(sigma) monotone, r(sigma) = (1-beta) De/(beta De^2 + 1) has one sigma per De for every beta"
                    .into(),
            )
        }
        "max_force" => {
            let b = ctx.branch()?;
            let peaks = (5..=9)
                .map(|k| b.peak(k as f64 / 10.0).map(|p| p.sigma_over_sigma0))
                .collect::<Result<Vec<_>>>()?;
            let top = peaks.iter().copied().fold(0.0, f64::max);
            outcome(
                top <= 1.3 + 0.05,
                format!("largest peak sigma/sigma0 over beta = 0.5 ... 0.9: {top:.5} (beta = 0.5)"),
                &[BRANCH],
                "'<~ 1.3' read as at most 1.3 at the printed precision".into(),
            )
        }
        "fixed_force_trends" => fixed_force_trends(ctx)?,
        "fixed_force_0_9" => {
            let r = fixed_ratio(ctx, 0.9, 4.0)?;
            outcome(
                rounds_to_printed(r, printed),
                format!("omega_ve/omega_v = {r:.5} at 1.01 x the peak force"),
                &[BRANCH],
                "'about 10% higher' read as a ratio rounding to 1.1".into(),
            )
        }
        "fixed_force_0_5" => {
            let r = fixed_ratio(ctx, 0.5, 4.0)?;
            outcome(
                (1.9..2.0).contains(&r),
                format!("omega_ve/omega_v = {r:.5} at 1.01 x the peak force"),
                &[BRANCH],
                "'nearly double' read as a ratio in [1.9, 2)".into(),
            )
        }
        "newtonian_scaling" => {
            let b = ctx.branch()?;
            let eta_v = b.eval(1.5 * b.critical.sigma0)?.0;
            let mut worst: f64 = 0.0;
            for lam in [0.0, 1e-3, 1.0, 1e3] {
                worst =
                    worst.max((Fluid::new(1.0, lam)?.to_viscoelastic(eta_v).physical - eta_v).norm() / eta_v.norm());
            }
            outcome(worst < 1e-14, format!("beta = 1: eta_ve = eta_v for every lambda (|difference| <= {worst:.1e}); omega_dim = omega k_b/(L^4 alpha (mu_s + mu_p))"), &[BRANCH], "in a Newtonian fluid sigma is the only dimensionless parameter and the time scale L^4 alpha (mu_s + mu_p)/k_b is proportional to the viscosity".into())
        }
        "drag_ratio" => {
            let l2a = (2.0 * 10.0 / 0.15f64).ln();
            let r = 0.5 * (l2a + 0.5) / (l2a - 0.5);
            outcome(rounds_to_printed(r, printed), format!("R = {r:.6}"), &["closed form, SI eq. for R"], "the SI calls L 'the wavelength' but uses the flagellum length L = 10 um; with the main text's xi_perp/xi_par -> 2, R -> 1/2 as L/a -> infinity, consistent".into())
        }
        "second_root_limits" => second_root_limits(ctx)?,
        "motor_model" => {
            let b = ctx.branch()?;
            let asym = Asymptotics::new(b.critical);
            let c = b.critical;
            let mut worst: f64 = 0.0;
            let mut rng = SplitMix64::new(3);
            for _ in 0..200 {
                let (beta, l) = (0.5 + 0.5 * rng.uniform(), 10f64.powf(-2.0 + 4.0 * rng.uniform()));
                // SI F at z = 0 with (a_sigma, b_sigma) = (a, b): (1 - z)^-1 = 1.
                let z = 0.0;
                let motor = c.omega0 + (1.0 - beta) * c.omega0 * ((c.b / c.a) * l + l * l) / (1.0 + l * l) / (1.0 - z);
                worst = worst.max((motor - asym.omega_small_polymer(beta, l)?).abs() / c.omega0);
            }
            outcome(worst <= 1e-15, format!("|SI F at z = 0 - eq. omega_asym_small_beta| <= {worst:.1e} omega0 on 200 random (beta, lambda omega0)"), &["closed forms"], "identical expressions at z = 0".into())
        }
        "lsa_vs_viscosity" => {
            let b = ctx.branch()?;
            let r = Rheology::default();
            let (mut exceptions, mut cases) = (Vec::new(), 0);
            for kb in KB_OVER_L4 {
                for k in 0..6 {
                    let s = 1.25 + 0.25 * k as f64;
                    cases += 1;
                    let sweep = r.sweep(b, kb, s)?;
                    if !is_non_monotonic(&sweep) {
                        let rest = sweep.iter().filter(|p| !p.unstable).count();
                        exceptions.push(format!(
                            "(k_b/L^4 = {kb}, sigma/sigma0 = {s}: at rest for {rest} of 81 concentrations)"
                        ));
                    }
                }
            }
            // "All but the smallest": every exception has the smallest k_b/L^4 or sigma/sigma0 of its row.
            let ok = exceptions.len() < cases / 4
                && exceptions
                    .iter()
                    .all(|e| e.contains("k_b/L^4 = 0.1,") || e.contains("sigma/sigma0 = 1.25"));
            outcome(
                ok,
                format!("{} of {cases} parameter pairs non-monotonic; exceptions: {}", cases - exceptions.len(), exceptions.join(", ")),
                &[BRANCH, "SI B concentration model"],
                format!("ASSUMED (not printed): mu_s = 1 mPa s (water), k_b/L^4 in mPa so that lambda(c) = tau k_b/(L^4 (mu_s + mu_p)) is dimensionless, panels k_b/L^4 = {KB_OVER_L4:?}; c = 0 ... 80 ppm; non-monotonic = an interior minimum then a rise, beating at every c"),
            )
        }
        "ve_over_newtonian" => {
            let b = ctx.branch()?;
            let sweep = Rheology::default().sweep(b, 0.25, 1.5)?;
            let ratios: Vec<f64> = sweep.iter().map(|p| p.ve_over_newtonian).collect();
            let rising = ratios.windows(2).all(|w| w[1] > w[0]);
            let last_step = ratios[80] - ratios[79];
            outcome(
                rising && last_step > 0.0,
                format!("omega_VE/omega_N from 1 to {:.4} at De = {:.2} (c = 80 ppm), still rising ({last_step:.1e} per ppm); its lambda -> infinity value 1/beta(c) itself grows with c", ratios[80], sweep[80].de),
                &[BRANCH, "SI B concentration model"],
                "sigma/sigma0 = 1.5, k_b/L^4 = 0.25 as in the paper; ASSUMED mu_s = 1 mPa s".into(),
            )
        }
        "amplitude_scaling" => {
            // The cheapest simulation that settles an exponent at one decimal: N_s = 12,
            // dt = 2e-4, BDF2, three forces above the discrete model's own onset.
            let options = SimulationOptions {
                ns: 12,
                dt: 2e-4,
                scheme: Scheme::Bdf2,
                ..Default::default()
            };
            let a = amplitude_scaling(Fluid::new(1.0, 0.0)?, options, &[0.02, 0.04, 0.08], 3)?;
            outcome(
                rounds_to_printed(a.exponent, printed),
                format!(
                    "fitted exponent {:.4} (tip amplitudes {} at sigma/sigma_c - 1 = 0.02, 0.04, 0.08; discrete onset sigma_c = {:.4})",
                    a.exponent,
                    a.runs.iter().map(|r| format!("{:.4}", r.1)).collect::<Vec<_>>().join(", "),
                    a.sigma_c
                ),
                &["nonlinear simulation N_s = 12, dt = 2e-4, BDF2 (viscous)"],
                "sigma_c of the discrete model from its fitted linear growth rate (the penalty and the coarse grid move it off sigma0); tests/simulation.rs repeats this at N_s = 20".into(),
            )
        }
        "pending" => Outcome {
            computed: "-".into(),
            status: Status::Pending,
            methods: Vec::new(),
            note: format!("needs {}", spec.needs.as_deref().unwrap_or("a scene not built yet")),
        },
        other => {
            return Err(Error::data(
                "paper_checks/claims.toml",
                format!("unknown scene '{other}' for claim {}", spec.id),
            ))
        }
    })
}

/// The number of eigenvalues with Re > 0 changes only where one crosses Re = 0:
/// the crossings on a cheb scan, and the certified shooting counts in between.
fn single_unstable_pair(ctx: &Context) -> Result<Outcome> {
    let (s0, s1) = (ctx.shoot()?[0].sigma, ctx.shoot()?[1].sigma);
    let cheb = MethodKind::Cheb.build(None)?;
    let mut changes = Vec::new();
    let mut prev: Option<(f64, usize)> = None;
    for i in 0..=400 {
        let sigma = 0.5 * i as f64;
        let n = cheb
            .spectrum(sigma, 6)?
            .eigenvalues
            .iter()
            .filter(|z| z.re > 0.0)
            .count();
        if let Some((p, m)) = prev {
            if m != n {
                changes.push((p, sigma, m, n));
            }
        }
        prev = Some((sigma, n));
    }
    let sh = Shooting::default();
    let counts = [
        sh.count_unstable(0.5 * s0)?,
        sh.count_unstable(0.5 * (s0 + s1))?,
        sh.count_unstable(s1 + 5.0)?,
    ];
    let crossings_ok = changes.len() == 2
        && changes[0].0 < s0
        && s0 < changes[0].1
        && changes[1].0 < s1
        && s1 < changes[1].1
        && changes[0].3 == 2
        && changes[1].3 == 4;
    let ok = crossings_ok && counts == [0, 2, 4];
    Ok(outcome(
        ok,
        format!(
            "unstable eigenvalues: {} below sigma0, {} in (sigma0, {s1:.4}), {} above (certified counts); Re = 0 crossings only at {s0:.4} and {s1:.4}",
            counts[0], counts[1], counts[2]
        ),
        &[SHOOT, "cheb N = 24 scan, step 0.5"],
        "argument principle over the right-half-plane enclosure of L's numerical range; between crossings the count cannot change".into(),
    ))
}

/// The leading eigenvalue on a cheb scan: real until Beck's exceptional point, then a
/// complex pair whose real part changes sign once, at sigma0.
fn viscous_eig_leading(ctx: &Context) -> Result<Outcome> {
    let cheb = MethodKind::Cheb.build(None)?;
    let ep = {
        let (sigma, eta) = EXCEPTIONAL_SEEDS[0];
        crate::critical::polish_exceptional(&Shooting::default(), (sigma - 0.5, sigma + 0.5), eta, 4)?.sigma
    };
    let s0 = ctx.cheb()?[0].sigma;
    let mut ok = true;
    let mut sign_changes = 0;
    let mut prev_re: Option<f64> = None;
    for i in 0..=349 {
        let sigma = 0.5 * i as f64;
        let lead = cheb.spectrum(sigma, 2)?.eigenvalues[0];
        let complex = lead.im != 0.0;
        if (sigma < ep) == complex {
            ok = false;
        }
        if let Some(p) = prev_re {
            if (p > 0.0) != (lead.re > 0.0) {
                sign_changes += 1;
            }
        }
        prev_re = Some(lead.re);
    }
    ok &= sign_changes == 1;
    Ok(outcome(
        ok,
        format!("leading eigenvalue real for sigma < {ep:.4} (exceptional point), a complex pair above; Re changes sign {sign_changes} time(s) in [0, 174.5], at {s0:.4}"),
        &["cheb N = 24 scan, step 0.5", SHOOT],
        "figure regenerated as verification/paper_figures/viscous_eig_{a,b}.svg".into(),
    ))
}

/// The four leading eigenvalues on [0, 200]: real ones never cross zero; pairs do, at
/// the two Hopf points.
fn viscous_eig_four(ctx: &Context) -> Result<Outcome> {
    let cheb = MethodKind::Cheb.build(None)?;
    let hopf = ctx.cheb()?;
    let mut real_crossing = false;
    let mut crossings = Vec::new();
    let mut prev: Option<(f64, Vec<crate::C64>)> = None;
    for i in 0..=400 {
        let sigma = 0.5 * i as f64;
        let e = cheb.spectrum(sigma, 4)?.eigenvalues;
        real_crossing |= e.iter().any(|z| z.im == 0.0 && z.re > 0.0);
        if let Some((p, pe)) = &prev {
            let n0 = pe.iter().filter(|z| z.re > 0.0).count();
            let n1 = e.iter().filter(|z| z.re > 0.0).count();
            if n0 != n1 {
                crossings.push(0.5 * (p + sigma));
            }
        }
        prev = Some((sigma, e));
    }
    let ok = !real_crossing
        && crossings.len() == 2
        && (crossings[0] - hopf[0].sigma).abs() < 0.5
        && (crossings[1] - hopf[1].sigma).abs() < 0.5;
    Ok(outcome(
        ok,
        format!(
            "real eigenvalues stay negative; sign changes (pairs) near {} (Hopf points {:.4}, {:.4})",
            crossings
                .iter()
                .map(|c| format!("{c:.2}"))
                .collect::<Vec<_>>()
                .join(", "),
            hopf[0].sigma,
            hopf[1].sigma
        ),
        &["cheb N = 24 scan, step 0.5"],
        "figure regenerated as verification/paper_figures/viscous_eig_c.svg".into(),
    ))
}

/// The error of the beta -> 1 expansions falls like (1-beta)^2: the study harness on
/// 1 - beta = 1/n, n = 10 ... 160, against the direct route.
fn small_polymer(ctx: &Context) -> Result<Outcome> {
    let asym = Asymptotics::new(ctx.branch()?.critical);
    let mut orders = Vec::new();
    for lam_w0 in [0.3, 1.0, 3.0] {
        let lam = lam_w0 / asym.critical.omega0;
        let (mut s_rungs, mut w_rungs) = (Vec::new(), Vec::new());
        for n in [10usize, 20, 40, 80, 160] {
            let beta = 1.0 - 1.0 / n as f64;
            let (s0, w0) = (
                asym.sigma_small_polymer(beta, lam_w0)?,
                asym.omega_small_polymer(beta, lam_w0)?,
            );
            let (s, w) = direct_bifurcation(Fluid::new(beta, lam)?, s0, w0)?;
            s_rungs.push((n, s - s0));
            w_rungs.push((n, w - w0));
        }
        for rungs in [s_rungs, w_rungs] {
            orders.push(
                analyse("asymptotic", "error", &rungs, Some(0.0), KindHint::Algebraic)?
                    .fitted_order
                    .unwrap_or(f64::NAN),
            );
        }
    }
    let ok = orders.iter().all(|p| (p - 2.0).abs() < 0.1);
    Ok(outcome(
        ok,
        format!(
            "fitted orders in (1-beta) (sigma, omega) at lambda omega0 = 0.3, 1, 3: {}",
            orders.iter().map(|p| format!("{p:.3}")).collect::<Vec<_>>().join(", ")
        ),
        &[DIRECT, "study harness (least-squares order)"],
        "1 - beta = 0.1, 0.05, ..., 0.00625".into(),
    ))
}

/// Printed: `1 + (1-beta)/(2 a sigma0)`. The force peak of eq. sigma_asym_small_beta is
/// `1 + (1-beta) omega0/(2 a sigma0)`: the printed form lacks omega0.
fn two_hopf_interval(ctx: &Context) -> Result<Outcome> {
    let b = ctx.branch()?;
    let asym = Asymptotics::new(b.critical);
    let mut rows = Vec::new();
    let mut corrected_ok = true;
    let mut printed_ok = true;
    for beta in [0.9, 0.95, 0.99] {
        let numerical = b.peak(beta)?.sigma_over_sigma0;
        let printed = asym.two_hopf_interval_printed(beta)?;
        let corrected = asym.force_peak(beta)?.1;
        // The corrected form is a first-order expansion: its error is O((1-beta)^2).
        corrected_ok &= ((numerical - corrected) / (numerical - 1.0)).abs() < 3.0 * (1.0 - beta);
        printed_ok &= ((numerical - printed) / (numerical - 1.0)).abs() < 3.0 * (1.0 - beta);
        rows.push(format!(
            "beta = {beta}: printed {printed:.6}, corrected {corrected:.6}, numerical peak {numerical:.6}"
        ));
    }
    let status = match (printed_ok, corrected_ok) {
        (true, _) => Status::Reproduced,
        (false, true) => Status::Erratum,
        (false, false) => Status::NotReproduced,
    };
    Ok(Outcome {
        computed: rows.join("; "),
        status,
        methods: vec![BRANCH.into(), "eq. sigma_asym_small_beta".into()],
        note: "corrected: 1 < sigma/sigma0 < 1 + (1-beta) omega0/(2 a sigma0), the peak of eq. sigma_asym_small_beta at lambda omega0 = 1; the printed bound misses omega0 (a factor 191) and would exclude the paper's own example sigma = 1.01 sigma0 at beta = 0.95".into(),
    })
}

/// The folds at beta = 0.1 against the printed interval ends.
fn three_points(ctx: &Context) -> Result<Outcome> {
    let b = ctx.branch()?;
    let curve = b.curve(0.1, 10.0, 400)?;
    let mut folds: Vec<f64> = curve.folds.iter().map(|f| f.lam_w0).collect();
    folds.sort_by(f64::total_cmp);
    if folds.len() != 2 {
        return Ok(outcome(
            false,
            format!("{} folds", folds.len()),
            &[BRANCH],
            "expected two folds".into(),
        ));
    }
    let three = curve.points_at_lam_w0(0.5 * (folds[0] + folds[1])) == 3;
    let (lo_ok, hi_ok) = (
        rounds_to_printed(folds[0], "0.1749"),
        rounds_to_printed(folds[1], "0.2955"),
    );
    let status = if !three {
        Status::NotReproduced
    } else if lo_ok && hi_ok {
        Status::Reproduced
    } else {
        Status::Erratum
    };
    Ok(Outcome {
        computed: format!(
            "folds at lambda omega0 = {:.6} and {:.6}; three bifurcation points between them: {three}",
            folds[0], folds[1]
        ),
        status,
        methods: vec![BRANCH.into(), "folds polished on d lambda/d De = 0".into()],
        note: if lo_ok {
            "both ends round to the printed values".into()
        } else {
            format!(
                "corrected: {:.4} < lambda omega0 < {:.4}; the printed lower end 0.1749 is the computed {:.6} truncated, not rounded (minor)",
                folds[0], folds[1], folds[0]
            )
        },
    })
}

/// Frequency ratio at 1.01 x the peak force of beta.
fn fixed_ratio(ctx: &Context, beta: f64, lam_w0: f64) -> Result<f64> {
    let b = ctx.branch()?;
    Ok(b.fixed_force(beta, 1.01 * b.peak(beta)?.sigma, lam_w0)?.omega_ratio)
}

fn fixed_force_trends(ctx: &Context) -> Result<Outcome> {
    let grid: Vec<f64> = (0..=40).map(|i| 10f64.powf(-2.0 + 3.0 * i as f64 / 40.0)).collect();
    let mut ok = true;
    let mut at4 = Vec::new();
    for beta in [0.5, 0.6, 0.7, 0.8, 0.9] {
        let rs = grid
            .iter()
            .map(|&l| fixed_ratio(ctx, beta, l))
            .collect::<Result<Vec<_>>>()?;
        ok &= rs.windows(2).all(|w| w[1] > w[0]);
        ok &= rs[40] - rs[33] < 0.1 * (rs[40] - rs[0]);
        at4.push(fixed_ratio(ctx, beta, 4.0)?);
    }
    ok &= at4.windows(2).all(|w| w[0] > w[1]);
    Ok(outcome(
        ok,
        format!("omega_ve/omega_v at lambda omega0 = 4 for beta = 0.5 ... 0.9: {}", at4.iter().map(|r| format!("{r:.4}")).collect::<Vec<_>>().join(", ")),
        &[BRANCH],
        "monotone on lambda omega0 in [0.01, 10]; levelling off = the last half decade adds under 10% of the rise; force 1.01 x each beta's peak".into(),
    ))
}

/// SI D's limits of the second root: printed `-(-1)/(beta lambda)` as lambda -> 0.
fn second_root_limits(ctx: &Context) -> Result<Outcome> {
    let b = ctx.branch()?;
    let c = b.critical;
    let eta_v = b.eval(2.0 * c.sigma0)?.0;
    let mut rows = Vec::new();
    let (mut small_ok, mut large_ok) = (true, true);
    for beta in [0.1, 0.9] {
        let small = 1e-6 / c.omega0;
        let large = 1e6 / c.omega0;
        let s = Fluid::new(beta, small)?
            .to_viscoelastic(eta_v)
            .second
            .expect("lambda > 0");
        let l = Fluid::new(beta, large)?
            .to_viscoelastic(eta_v)
            .second
            .expect("lambda > 0");
        small_ok &= (s.re * small * beta + 1.0).abs() < 1e-3;
        large_ok &= (l.re * large + 1.0).abs() < 1e-3;
        rows.push(format!(
            "beta = {beta}: lambda eta_ve = {:.6} (lambda omega0 = 1e-6), {:.6} (1e6)",
            s.re * small,
            l.re * large
        ));
    }
    let status = if small_ok && large_ok {
        Status::Erratum
    } else {
        Status::NotReproduced
    };
    Ok(Outcome {
        computed: rows.join("; "),
        status,
        methods: vec![BRANCH.into()],
        note: "corrected: eta_ve = -1/(beta lambda) + O(1) as lambda -> 0 (the printed '-(-1)/(beta lambda)' is +1/(beta lambda), a positive, unstable root); the lambda -> infinity limit -1/lambda holds".into(),
    })
}

/// Runs every claim (or those in `only`).
pub fn check(only: Option<&[String]>) -> Result<Report> {
    let specs = specs()?;
    if let Some(ids) = only {
        for id in ids {
            if !specs.iter().any(|s| &s.id == id) {
                return Err(Error::InvalidParameter {
                    name: "only",
                    value: f64::NAN,
                    reason: format!("unknown claim id '{id}'"),
                });
            }
        }
    }
    let ctx = Context::default();
    let mut claims = Vec::new();
    let mut summary = Summary::default();
    for spec in specs.iter().filter(|s| only.is_none_or(|ids| ids.contains(&s.id))) {
        let o = run_scene(spec, &ctx)?;
        match o.status {
            Status::Reproduced => summary.reproduced += 1,
            Status::Erratum => summary.erratum += 1,
            Status::NotReproduced => summary.not_reproduced += 1,
            Status::Pending => summary.pending += 1,
        }
        claims.push(Verdict {
            id: spec.id.clone(),
            location: spec.location.clone(),
            quote: spec.quote.clone(),
            printed: spec.printed.clone(),
            computed: o.computed,
            verdict: o.status,
            methods: o.methods,
            note: o.note,
            expected: spec.expected,
        });
    }
    Ok(Report { claims, summary })
}

impl Report {
    /// paper_checks/REPORT.md.
    pub fn to_markdown(&self) -> String {
        let s = self.summary;
        let mut md = format!(
            "# Paper checks\n\nGenerated by `follower check --report paper_checks/REPORT.md` from `paper_checks/claims.toml`. \
             A printed number holds if the computed value rounds to it at its printed precision.\n\n\
             **{} reproduced, {} errata, {} not reproduced, {} pending.**\n\n\
             | id | where | printed | verdict |\n|---|---|---|---|\n",
            s.reproduced, s.erratum, s.not_reproduced, s.pending
        );
        for c in &self.claims {
            md.push_str(&format!(
                "| [{}](#{}) | {} | {} | **{}** |\n",
                c.id, c.id, c.location, c.printed, c.verdict
            ));
        }
        for c in &self.claims {
            md.push_str(&format!(
                "\n## {}\n\n> {}\n\n- where: {}\n- printed: {}\n- computed: {}\n- methods: {}\n- verdict: **{}**\n- {}\n",
                c.id,
                c.quote,
                c.location,
                c.printed,
                c.computed,
                if c.methods.is_empty() { "-".to_string() } else { c.methods.join("; ") },
                c.verdict,
                c.note
            ));
        }
        md
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printed_precision_rule() {
        assert!(rounds_to_printed(37.6954, "37.7"));
        assert!(!rounds_to_printed(37.64, "37.7"));
        assert!(rounds_to_printed(191.2586, "191"));
        assert!(!rounds_to_printed(191.6, "191"));
        assert!(rounds_to_printed(174.6237, "174.6"));
    }

    #[test]
    fn the_claims_file_parses_and_ids_are_unique() {
        let s = specs().unwrap();
        let mut ids: Vec<&str> = s.iter().map(|c| c.id.as_str()).collect();
        ids.sort();
        let n = ids.len();
        ids.dedup();
        assert_eq!(ids.len(), n);
        assert!(s.iter().filter(|c| c.scene == "pending").all(|c| c.needs.is_some()));
    }
}
