//! The named computations behind the claims: each scene returns a typed [`Value`]
//! (what a rule of [`super::rules`] judges), the full text of what it computed, its
//! methods and a note. Scenes never decide a verdict.
//!
//! Each scene uses the cheapest model that settles its claim at the printed
//! precision: Hopf points by polishing the printed seeds with two independent methods
//! (cheb, shoot); the viscous spectrum from one cheb [`SpectrumScan`]; everything
//! viscoelastic from one interpolant of the viscous branch and the algebraic map;
//! properties over a seeded sample whose size and seeds are data (`sample` in the TOML).

use super::{literature, simulation};
use crate::asymptotics::Asymptotics;
use crate::critical::{polish_hopf, HopfPoint, SpectrumScan, EXCEPTIONAL_SEEDS, HOPF_SEEDS};
use crate::experiments::{is_non_monotonic, Rheology};
use crate::methods::shooting::Shooting;
use crate::methods::{Method, MethodKind};
use crate::problem::{Error, Result};
use crate::simulate::scene::amplitude_scaling;
use crate::simulate::studies::{amplitude_options, AMPLITUDE_EPS};
use crate::simulate::Scheme;
use crate::stats::SplitMix64;
use crate::study::convergence::{analyse, KindHint};
use crate::viscoelastic::{direct_bifurcation, Fluid, ViscousBranch};
use serde::Deserialize;
use std::cell::OnceCell;

/// A computed number with its error bar (0 where the value is exact to the claim's digits).
#[derive(Debug, Clone, PartialEq)]
pub struct Num {
    /// What the number is (a method, a quantity); empty when the claim says it.
    pub label: String,
    /// The value.
    pub value: f64,
    /// Its absolute error bar (0: exact to the claim's digits).
    pub error: f64,
}

impl Num {
    /// A value exact to the claim's digits (error bar 0).
    pub fn new(label: &str, value: f64) -> Num {
        Num::with_error(label, value, 0.0)
    }
    /// A value with an absolute error bar.
    pub fn with_error(label: &str, value: f64, error: f64) -> Num {
        Num {
            label: label.to_string(),
            value,
            error,
        }
    }
}

/// What a scene computed, typed for the rules.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// One quantity by several methods, or several quantities (paired with printed numbers).
    Numbers(Vec<Num>),
    /// Counts of things (crossings, points), judged exactly.
    Counts(Vec<usize>),
    /// Sequences in the increasing order of their parameter.
    Sequences(Vec<(String, Vec<f64>)>),
    /// A property over random (or enumerated) cases.
    Property {
        /// Cases that broke the property.
        violations: usize,
        /// Cases tried.
        cases: usize,
    },
    /// Judged part by part (rule `all`).
    Parts(Vec<Value>),
    /// An erratum's printed and corrected forms, judged by its two rules.
    Forms {
        /// The value of the statement as printed.
        printed: Box<Value>,
        /// The value of its corrected form.
        corrected: Box<Value>,
    },
    /// Nothing computed (pending claims).
    Nothing,
}

impl Value {
    /// The variant's name, for a message when a rule gets a value it cannot judge.
    pub fn kind(&self) -> &'static str {
        match self {
            Value::Numbers(_) => "numbers",
            Value::Counts(_) => "counts",
            Value::Sequences(_) => "sequences",
            Value::Property { .. } => "a property",
            Value::Parts(_) => "parts",
            Value::Forms { .. } => "forms",
            Value::Nothing => "nothing",
        }
    }

    /// Unlabelled numbers without error bars.
    pub fn numbers(values: &[f64]) -> Value {
        Value::Numbers(values.iter().map(|&v| Num::new("", v)).collect())
    }

    /// The primary value(s) in a few characters (the verdict's `short`, before clamping).
    pub fn short(&self) -> String {
        match self {
            Value::Numbers(n) => {
                let mut seen: Vec<String> = Vec::new();
                for v in n {
                    let s = match v.error {
                        e if e > 0.0 => format!("{} +- {}", short_number(v.value), short_number(e)),
                        _ => short_number(v.value),
                    };
                    if !seen.contains(&s) {
                        seen.push(s);
                    }
                }
                seen.join(", ")
            }
            Value::Counts(c) => c.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(", "),
            Value::Sequences(s) => s
                .iter()
                .map(|(_, v)| match (v.first(), v.last()) {
                    (Some(a), Some(b)) => format!("{} to {}", short_number(*a), short_number(*b)),
                    _ => "-".into(),
                })
                .collect::<Vec<_>>()
                .join("; "),
            Value::Property { violations, cases } => format!("{violations} violations in {cases}"),
            Value::Parts(p) => p.iter().map(Value::short).collect::<Vec<_>>().join("; "),
            Value::Forms { corrected, .. } => format!("corrected: {}", corrected.short()),
            Value::Nothing => "-".into(),
        }
    }
}

/// Six significant digits, scientific outside [1e-3, 1e6).
pub fn short_number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor();
    if !(-3.0..6.0).contains(&mag) {
        return format!("{v:.1e}");
    }
    let s = format!("{v:.*}", (5.0 - mag).max(0.0) as usize);
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A scene's result.
#[derive(Debug, Clone)]
pub struct Computed {
    /// The typed value the rule judges.
    pub value: Value,
    /// Everything it computed, in words (the report's "computed").
    pub text: String,
    /// A short form where [`Value::short`] would not say the primary value.
    pub short: Option<String>,
    /// The methods (and resolutions) behind the value.
    pub methods: Vec<String>,
    /// How it was computed, for the report's note.
    pub note: String,
    /// Structure the computation must find to show what its text describes (two folds,
    /// an interior minimum, ...); a failed check means not reproduced.
    pub checks: Vec<(String, bool)>,
}

impl Computed {
    /// A result without a short form or checks.
    pub fn new(value: Value, text: String, methods: &[&str], note: impl Into<String>) -> Computed {
        Computed {
            value,
            text,
            short: None,
            methods: methods.iter().map(|m| m.to_string()).collect(),
            note: note.into(),
            checks: Vec::new(),
        }
    }
    /// Sets the short form.
    pub fn short(mut self, short: String) -> Computed {
        self.short = Some(short);
        self
    }
    /// Adds a structural check `what` that must hold (`ok`).
    pub fn check(mut self, what: &str, ok: bool) -> Computed {
        self.checks.push((what.to_string(), ok));
        self
    }
}

/// The random sample of a property claim (`sample = { cases, seeds }` in the TOML).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sample {
    /// Number of random cases drawn.
    pub cases: usize,
    /// Seeds of the random streams ([`crate::stats::SplitMix64`]): a scene's stream `k` takes seed `k`.
    pub seeds: Vec<u64>,
}

/// What a scene is given from its claim.
pub struct Input<'a> {
    /// The claim's id.
    pub id: &'a str,
    /// Its printed value(s).
    pub printed: &'a str,
    /// Its random sample, if it has one.
    pub sample: Option<&'a Sample>,
}

impl Input<'_> {
    /// The sample's size and its seed number `k`.
    fn sample(&self, k: usize) -> Result<(usize, u64)> {
        let s = self.sample.ok_or_else(|| {
            Error::data(
                "paper_checks/claims.toml",
                format!("claim {}: its scene needs a sample = {{ cases, seeds }}", self.id),
            )
        })?;
        let seed = s.seeds.get(k).ok_or_else(|| {
            Error::data(
                "paper_checks/claims.toml",
                format!("claim {}: its scene needs {} seeds", self.id, k + 1),
            )
        })?;
        Ok((s.cases, *seed))
    }
}

/// Shared, lazily computed inputs of the scenes.
#[derive(Default)]
pub struct Context {
    cheb: OnceCell<[HopfPoint; 2]>,
    shoot: OnceCell<[HopfPoint; 2]>,
    branch: OnceCell<ViscousBranch>,
    scan: OnceCell<SpectrumScan>,
}

const CHEB: &str = "cheb N = 24";
const SHOOT: &str = "shoot (characteristic determinant)";
pub(super) const BRANCH: &str = "viscous branch: cheb N = 24 Chebyshev interpolant in sigma + eq. ve_eig_val";
pub(super) const DIRECT: &str = "direct: Newton on the shooting determinant at fixed lambda";

/// The cheb scan of the viscous spectrum shared by the scenes on Fig. viscous_eig.
const SCAN_RANGE: (f64, f64) = (0.0, 200.0);
const SCAN_STEP: f64 = 0.5;
const SCAN_COUNT: usize = 6;

fn once<T>(cell: &OnceCell<T>, make: impl FnOnce() -> Result<T>) -> Result<&T> {
    if cell.get().is_none() {
        let _ = cell.set(make()?);
    }
    Ok(cell.get().expect("set above"))
}

impl Context {
    fn hopf(method: &dyn Method) -> Result<[HopfPoint; 2]> {
        Ok([
            polish_hopf(method, HOPF_SEEDS[0].0, HOPF_SEEDS[0].1)?,
            polish_hopf(method, HOPF_SEEDS[1].0, HOPF_SEEDS[1].1)?,
        ])
    }
    fn cheb(&self) -> Result<&[HopfPoint; 2]> {
        once(&self.cheb, || Context::hopf(MethodKind::Cheb.build(None)?.as_ref()))
    }
    fn shoot(&self) -> Result<&[HopfPoint; 2]> {
        once(&self.shoot, || Context::hopf(&Shooting::default()))
    }
    pub(super) fn branch(&self) -> Result<&ViscousBranch> {
        once(&self.branch, ViscousBranch::default_branch)
    }
    fn scan(&self) -> Result<&SpectrumScan> {
        once(&self.scan, || {
            SpectrumScan::compute(
                MethodKind::Cheb.build(None)?.as_ref(),
                SCAN_RANGE,
                SCAN_STEP,
                SCAN_COUNT,
            )
        })
    }
    /// "cheb N = 24 scan on [0, 200], step 0.5".
    fn scan_label(&self) -> Result<String> {
        let s = self.scan()?;
        Ok(format!(
            "{} N = {} scan on [{}, {}], step {SCAN_STEP}",
            s.method,
            s.n.map_or("-".into(), |n| n.to_string()),
            SCAN_RANGE.0,
            SCAN_RANGE.1
        ))
    }
}

/// A named computation: the shared context and the claim's input in, a typed value out.
pub type Scene = fn(&Context, &Input) -> Result<Computed>;

/// Every scene by name.
pub const SCENES: &[(&str, Scene)] = &[
    ("sigma0", |c, _| hopf_number(c, 0, |h| h.sigma)),
    ("omega0", |c, _| hopf_number(c, 0, |h| h.omega)),
    ("second_crossing", |c, _| hopf_number(c, 1, |h| h.sigma)),
    ("single_unstable_pair", single_unstable_pair),
    ("viscous_eig_leading", viscous_eig_leading),
    ("viscous_eig_four", viscous_eig_four),
    ("ve_implies_viscous", ve_implies_viscous),
    ("more_force", more_force),
    ("higher_frequency", higher_frequency),
    ("one_root_negative", one_root_negative),
    ("second_root_below", second_root_below),
    ("large_lambda", large_lambda),
    ("small_polymer", small_polymer),
    ("force_peak", force_peak),
    ("frequency_peak", frequency_peak),
    ("two_hopf_interval", two_hopf_interval),
    ("example_1_01", example_1_01),
    ("peak_falls", peak_falls),
    ("peak_beta_0_5", peak_beta_0_5),
    ("three_points", three_points),
    ("single_valued_de", single_valued_de),
    ("max_force", max_force),
    ("fixed_force_trends", fixed_force_trends),
    ("fixed_force_0_9", |c, _| fixed_force_at(c, 0.9)),
    ("fixed_force_0_5", |c, _| fixed_force_at(c, 0.5)),
    ("newtonian_scaling", newtonian_scaling),
    ("drag_ratio", drag_ratio),
    ("second_root_limits", second_root_limits),
    ("motor_model", motor_model),
    ("lsa_vs_viscosity", lsa_vs_viscosity),
    ("ve_over_newtonian", ve_over_newtonian),
    ("amplitude_scaling", amplitude_scaling_scene),
    ("sim_peak_curvatures", |_, i| simulation::peak_curvatures(i.printed)),
    ("sim_curvature_follows_amplitude", |_, _| {
        simulation::curvature_follows_amplitude()
    }),
    ("sim_frequency_comparison", |_, _| simulation::frequency_comparison()),
    ("sim_vcc_non_monotonic", |_, _| simulation::vcc_non_monotonic()),
    ("sim_vcc_ten_percent_higher", |_, _| {
        simulation::vcc_ten_percent_higher()
    }),
    ("sim_vcc_above_lsa", |_, _| simulation::vcc_above_lsa()),
    ("sim_vcc_de_agreement", |_, _| simulation::vcc_de_agreement()),
    // paper_checks/literature.toml
    ("beck_flutter_load", |_, _| {
        literature::flutter_load(crate::problem::Problem::PAPER)
    }),
    ("leipholz_flutter_load", |_, _| {
        literature::flutter_load(crate::problem::Problem::new(
            crate::problem::Base::Clamped,
            crate::problem::Load::Distributed,
        ))
    }),
    ("skellysim_onset", literature::skellysim_onset),
    ("skellysim_bracket_linear", literature::skellysim_bracket_linear),
    ("skellysim_bracket_simulation", literature::skellysim_bracket_simulation),
];

/// The scene called `name`.
pub fn scene(name: &str) -> Option<Scene> {
    SCENES.iter().find(|(n, _)| *n == name).map(|(_, s)| *s)
}

fn list(values: &[f64], digits: usize) -> String {
    values
        .iter()
        .map(|v| format!("{v:.digits$}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Hopf point `k` by cheb and shoot.
fn hopf_number(ctx: &Context, k: usize, part: fn(&HopfPoint) -> f64) -> Result<Computed> {
    let values = [(CHEB, part(&ctx.cheb()?[k])), (SHOOT, part(&ctx.shoot()?[k]))];
    let spread = (values[0].1 - values[1].1).abs();
    Ok(Computed::new(
        Value::Numbers(values.iter().map(|(m, v)| Num::new(m, *v)).collect()),
        values
            .iter()
            .map(|(m, v)| format!("{v:.12} ({m})"))
            .collect::<Vec<_>>()
            .join(", "),
        &[CHEB, SHOOT],
        format!("the methods agree to {spread:.1e}"),
    ))
}

/// Upward and downward changes of the number of eigenvalues with Re > 0 along the scan:
/// `(sigma before, sigma after, count before, count after)`.
fn count_changes(scan: &SpectrumScan) -> Vec<(f64, f64, usize, usize)> {
    let counts: Vec<(f64, usize)> = scan
        .points()
        .map(|(s, e)| (s, e.iter().filter(|z| z.re > 0.0).count()))
        .collect();
    counts
        .windows(2)
        .filter(|w| w[0].1 != w[1].1)
        .map(|w| (w[0].0, w[1].0, w[0].1, w[1].1))
        .collect()
}

/// The number of eigenvalues with Re > 0 changes only where one crosses Re = 0:
/// the crossings on the cheb scan, and the certified shooting counts in between.
fn single_unstable_pair(ctx: &Context, _: &Input) -> Result<Computed> {
    let (s0, s1) = (ctx.shoot()?[0].sigma, ctx.shoot()?[1].sigma);
    let changes = count_changes(ctx.scan()?);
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
    Ok(Computed::new(
        Value::Counts(counts.iter().map(|&c| c.max(0) as usize).collect()),
        format!(
            "unstable eigenvalues: {} below sigma0, {} in (sigma0, {s1:.4}), {} above (certified counts); Re = 0 crossings only at {s0:.4} and {s1:.4}",
            counts[0], counts[1], counts[2]
        ),
        &[SHOOT, &ctx.scan_label()?],
        "argument principle over the right-half-plane enclosure of L's numerical range; between crossings the count cannot change",
    )
    .short(format!("{} / {} / {} unstable", counts[0], counts[1], counts[2]))
    .check("the scan's count changes (to 2, then 4) bracket the two Hopf points", crossings_ok))
}

/// The leading eigenvalue on the scan up to the second crossing: real until Beck's
/// exceptional point, then a complex pair whose real part changes sign once, at sigma0.
fn viscous_eig_leading(ctx: &Context, _: &Input) -> Result<Computed> {
    /// The panel's range: the leading pair up to the second crossing.
    const TOP: f64 = 174.5;
    let ep = {
        let (sigma, eta) = EXCEPTIONAL_SEEDS[0];
        crate::critical::polish_exceptional(&Shooting::default(), (sigma - 0.5, sigma + 0.5), eta, 4)?.sigma
    };
    let s0 = ctx.cheb()?[0].sigma;
    let mut real_then_complex = true;
    let mut sign_changes = 0;
    let mut prev_re: Option<f64> = None;
    for (sigma, e) in ctx.scan()?.points().filter(|(s, _)| *s <= TOP) {
        let lead = e[0];
        if (sigma < ep) == (lead.im != 0.0) {
            real_then_complex = false;
        }
        if prev_re.is_some_and(|p| (p > 0.0) != (lead.re > 0.0)) {
            sign_changes += 1;
        }
        prev_re = Some(lead.re);
    }
    Ok(Computed::new(
        Value::Counts(vec![sign_changes]),
        format!("leading eigenvalue real for sigma < {ep:.4} (exceptional point), a complex pair above; Re changes sign {sign_changes} time(s) in [0, {TOP}], at {s0:.4}"),
        &[&ctx.scan_label()?, SHOOT],
        "figure regenerated as verification/paper_figures/viscous_eig_{a,b}.svg",
    )
    .short(format!("{sign_changes} sign change; real below {ep:.2}"))
    .check("real below the exceptional point, complex above", real_then_complex))
}

/// The four leading eigenvalues on the scan: real ones never cross zero; pairs do,
/// at the two Hopf points.
fn viscous_eig_four(ctx: &Context, _: &Input) -> Result<Computed> {
    let hopf = ctx.cheb()?;
    let scan = ctx.scan()?;
    let real_crossing = scan
        .points()
        .any(|(_, e)| e.iter().take(4).any(|z| z.im == 0.0 && z.re > 0.0));
    let counts: Vec<(f64, usize)> = scan
        .points()
        .map(|(s, e)| (s, e.iter().take(4).filter(|z| z.re > 0.0).count()))
        .collect();
    let crossings: Vec<f64> = counts
        .windows(2)
        .filter(|w| w[0].1 != w[1].1)
        .map(|w| 0.5 * (w[0].0 + w[1].0))
        .collect();
    let near = crossings.len() == 2
        && (crossings[0] - hopf[0].sigma).abs() < 0.5
        && (crossings[1] - hopf[1].sigma).abs() < 0.5;
    Ok(Computed::new(
        Value::Counts(vec![usize::from(real_crossing), crossings.len()]),
        format!(
            "real eigenvalues stay negative; sign changes (pairs) near {} (Hopf points {:.4}, {:.4})",
            list(&crossings, 2),
            hopf[0].sigma,
            hopf[1].sigma
        ),
        &[&ctx.scan_label()?],
        "figure regenerated as verification/paper_figures/viscous_eig_c.svg; counts: real crossings, pair crossings",
    )
    .short(format!("pairs cross near {}", list(&crossings, 2)))
    .check("each pair crossing within a grid step of a Hopf point", near))
}

/// Random (sigma on the branch, beta in (0, 1), lambda with lambda omega0 in [1e-3, 1e3]).
fn random_parameters(branch: &ViscousBranch, rng: &mut SplitMix64) -> (f64, f64, f64) {
    let c = branch.critical;
    let sigma = c.sigma0 + (c.sigma1 - c.sigma0) * rng.uniform();
    let beta = 1e-3 + (1.0 - 2e-3) * rng.uniform();
    let lam = 10f64.powf(-3.0 + 6.0 * rng.uniform()) / c.omega0;
    (sigma, beta, lam)
}

const SAMPLE_NOTE: &str =
    "sample: sigma uniform on [sigma0, 174.6], beta uniform on (0, 1), lambda omega0 log-uniform on [1e-3, 1e3]";

/// A property over the sample of [`random_parameters`]: `(violations, cases)`.
fn violations(
    ctx: &Context,
    input: &Input,
    mut check: impl FnMut(&ViscousBranch, f64, f64, f64) -> Result<bool>,
) -> Result<(usize, usize)> {
    let b = ctx.branch()?;
    let (cases, seed) = input.sample(0)?;
    let mut rng = SplitMix64::new(seed);
    let mut bad = 0;
    for _ in 0..cases {
        let (s, beta, l) = random_parameters(b, &mut rng);
        if !check(b, s, beta, l)? {
            bad += 1;
        }
    }
    Ok((bad, cases))
}

fn theorem((violations, cases): (usize, usize), what: &str, sample: &str) -> Computed {
    Computed::new(
        Value::Property { violations, cases },
        format!("{violations} violations in {cases} random cases"),
        &[BRANCH],
        format!("{what}; {sample}, fixed seed"),
    )
}

fn ve_implies_viscous(ctx: &Context, input: &Input) -> Result<Computed> {
    let (bad, cases) = violations(ctx, input, |b, s, beta, lam| {
        let eta_v = b.eval(s)?.0;
        let r = Fluid::new(beta, lam)?.to_viscoelastic(eta_v);
        let unstable = r.physical.re > 0.0 || r.second.is_some_and(|z| z.re > 0.0);
        Ok(!unstable || eta_v.re > 0.0)
    })?;
    // The algebra itself: random eta_ve with Re > 0 map to Re eta_v > 0.
    let (algebra_cases, seed) = input.sample(1)?;
    let mut rng = SplitMix64::new(seed);
    let mut algebra_bad = 0;
    for _ in 0..algebra_cases {
        let eta_ve = crate::C64::new(1e3 * rng.uniform(), 1e4 * (rng.uniform() - 0.5));
        let f = Fluid::new(1e-3 + 0.998 * rng.uniform(), 10f64.powf(-4.0 + 6.0 * rng.uniform()))?;
        if f.to_viscous(eta_ve).re <= 0.0 {
            algebra_bad += 1;
        }
    }
    Ok(theorem(
        (bad + algebra_bad, cases + algebra_cases),
        "both roots for the leading viscous eigenvalue, and the map on random eta_ve with Re > 0",
        &format!("{SAMPLE_NOTE}; eta_ve: Re uniform on [0, 1e3], Im on [-5e3, 5e3]"),
    ))
}

fn more_force(ctx: &Context, input: &Input) -> Result<Computed> {
    let b = ctx.branch()?;
    let (cases, seed) = input.sample(0)?;
    let mut rng = SplitMix64::new(seed);
    let mut bad = 0;
    for _ in 0..cases {
        let beta = 0.05 + 0.94 * rng.uniform();
        let de = 10f64.powf(-3.0 + 6.0 * rng.uniform());
        if b.point_at_de(beta, de)?.sigma <= b.critical.sigma0 {
            bad += 1;
        }
    }
    Ok(theorem(
        (bad, cases),
        "points of the bifurcation curve at random",
        "sample: beta uniform on [0.05, 0.99], De log-uniform on [1e-3, 1e3]",
    ))
}

fn higher_frequency(ctx: &Context, input: &Input) -> Result<Computed> {
    let v = violations(ctx, input, |b, s, beta, lam| {
        let eta_v = b.eval(s)?.0;
        let eta_ve = Fluid::new(beta, lam)?.to_viscoelastic(eta_v).physical;
        Ok(eta_ve.re <= 0.0 || eta_ve.im > eta_v.im)
    })?;
    Ok(theorem(
        v,
        "Im eta_ve > Im eta_v whenever Re eta_ve > 0 (upper members)",
        SAMPLE_NOTE,
    ))
}

fn one_root_negative(ctx: &Context, input: &Input) -> Result<Computed> {
    let v = violations(ctx, input, |b, s, beta, lam| {
        let r = Fluid::new(beta, lam)?.to_viscoelastic(b.eval(s)?.0);
        Ok(r.second.is_some_and(|z| z.re < 0.0))
    })?;
    Ok(theorem(v, "the second root of eq. ve_eig_val has Re < 0", SAMPLE_NOTE))
}

fn second_root_below(ctx: &Context, input: &Input) -> Result<Computed> {
    let v = violations(ctx, input, |b, s, beta, lam| {
        let r = Fluid::new(beta, lam)?.to_viscoelastic(b.eval(s)?.0);
        Ok(r.second.is_some_and(|z| z.re < -1.0 / lam))
    })?;
    Ok(theorem(v, "Re(second root) < -1/lambda", SAMPLE_NOTE))
}

fn large_lambda(ctx: &Context, _: &Input) -> Result<Computed> {
    let c = ctx.branch()?.critical;
    let mut worst: f64 = 0.0;
    for beta in [0.1, 0.5, 0.9] {
        let (s, w) = direct_bifurcation(Fluid::new(beta, 1e6 / c.omega0)?, c.sigma0, c.omega0 / beta)?;
        worst = worst
            .max((s / c.sigma0 - 1.0).abs())
            .max((w * beta / c.omega0 - 1.0).abs());
    }
    Ok(Computed::new(
        Value::numbers(&[worst]),
        format!("at lambda omega0 = 1e6: |sigma/sigma0 - 1|, |beta omega/omega0 - 1| <= {worst:.1e} for beta = 0.1, 0.5, 0.9"),
        &[DIRECT],
        "the O(1/lambda) remainder is visible at ~1e-6",
    ))
}

/// The error of the beta -> 1 expansions falls like (1-beta)^2: the study harness on
/// 1 - beta = 1/n, n = 10 ... 160, against the direct route.
fn small_polymer(ctx: &Context, _: &Input) -> Result<Computed> {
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
    Ok(Computed::new(
        Value::numbers(&orders),
        format!(
            "fitted orders in (1-beta) (sigma, omega) at lambda omega0 = 0.3, 1, 3: {}",
            list(&orders, 3)
        ),
        &[DIRECT, "study harness (least-squares order)"],
        "1 - beta = 0.1, 0.05, ..., 0.00625",
    ))
}

fn force_peak(ctx: &Context, _: &Input) -> Result<Computed> {
    let p = ctx.branch()?.peak(0.999)?;
    Ok(Computed::new(
        Value::numbers(&[p.lam_w0]),
        format!(
            "lambda omega0 = {:.6} at beta = 0.999 (De = 1/sqrt(beta) exactly)",
            p.lam_w0
        ),
        &[BRANCH],
        "the beta -> 1 statement, checked at beta = 0.999; 0.7174 at beta = 0.5",
    ))
}

fn frequency_peak(ctx: &Context, _: &Input) -> Result<Computed> {
    let b = ctx.branch()?;
    let formula = Asymptotics::new(b.critical).frequency_peak_lam_w0();
    let grid: Vec<f64> = (0..400).map(|i| 10f64.powf(-1.0 + 3.0 * i as f64 / 399.0)).collect();
    let numerical = b.frequency_peak(0.999, &grid)?.map_or(f64::NAN, |p| p.lam_w0);
    Ok(Computed::new(
        Value::Numbers(vec![Num::new("formula", formula), Num::new("numerical", numerical)]),
        format!(
            "formula {formula:.6} (a, b from the 256-bit reference); numerical peak at beta = 0.999: {numerical:.6}"
        ),
        &[BRANCH],
        "the numerical peak tends to the formula as beta -> 1 (2.926 at 0.95, 3.045 at 0.99)",
    ))
}

/// Printed: `1 + (1-beta)/(2 a sigma0)`. The force peak of eq. sigma_asym_small_beta is
/// `1 + (1-beta) omega0/(2 a sigma0)`: the printed form lacks omega0. Each form's
/// misfit to the numerical peak, relative to `peak - 1` and in units of `1 - beta` (a
/// first-order expansion's error is O((1-beta)^2), so a bounded value).
fn two_hopf_interval(ctx: &Context, _: &Input) -> Result<Computed> {
    let b = ctx.branch()?;
    let asym = Asymptotics::new(b.critical);
    let mut rows = Vec::new();
    let (mut printed_misfit, mut corrected_misfit) = (Vec::new(), Vec::new());
    for beta in [0.9, 0.95, 0.99] {
        let numerical = b.peak(beta)?.sigma_over_sigma0;
        let printed = asym.two_hopf_interval_printed(beta)?;
        let corrected = asym.force_peak(beta)?.1;
        let misfit = |form: f64| ((numerical - form) / (numerical - 1.0)).abs() / (1.0 - beta);
        printed_misfit.push(misfit(printed));
        corrected_misfit.push(misfit(corrected));
        rows.push(format!(
            "beta = {beta}: printed {printed:.6}, corrected {corrected:.6}, numerical peak {numerical:.6}"
        ));
    }
    Ok(Computed::new(
        Value::Forms {
            printed: Box::new(Value::numbers(&printed_misfit)),
            corrected: Box::new(Value::numbers(&corrected_misfit)),
        },
        rows.join("; "),
        &[BRANCH, "eq. sigma_asym_small_beta"],
        "corrected: 1 < sigma/sigma0 < 1 + (1-beta) omega0/(2 a sigma0), the peak of eq. sigma_asym_small_beta at lambda omega0 = 1; the printed bound misses omega0 (a factor 191) and would exclude the paper's own example sigma = 1.01 sigma0 at beta = 0.95; judged: |peak - form|/(peak - 1) in units of 1 - beta",
    )
    .short(format!("misfit/(1-beta): corrected <= {}", short_number(corrected_misfit.iter().fold(0.0, |a: f64, &b| a.max(b))))))
}

fn example_1_01(ctx: &Context, _: &Input) -> Result<Computed> {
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
    Ok(Computed::new(
        Value::Counts(vec![dots.len()]),
        format!("{} points: {}", dots.len(), desc.join("; ")),
        &[BRANCH],
        "the higher relaxation time has the higher frequency; note that 1.01 lies outside the printed two-Hopf interval (see two_hopf_interval)",
    )
    .short(format!("{} points", dots.len())))
}

fn peak_falls(ctx: &Context, _: &Input) -> Result<Computed> {
    let b = ctx.branch()?;
    let peaks = (1..=9)
        .map(|k| b.peak(k as f64 / 10.0).map(|p| p.lam_w0))
        .collect::<Result<Vec<_>>>()?;
    Ok(Computed::new(
        Value::Sequences(vec![("peak lambda omega0 against beta".into(), peaks.clone())]),
        format!("peak lambda omega0 for beta = 0.1 ... 0.9: {}", list(&peaks, 4)),
        &[BRANCH],
        "",
    ))
}

fn peak_beta_0_5(ctx: &Context, _: &Input) -> Result<Computed> {
    let p = ctx.branch()?.peak(0.5)?;
    Ok(Computed::new(
        Value::numbers(&[p.lam_w0]),
        format!(
            "lambda omega0 = {:.6} (sigma/sigma0 = {:.6}, De = sqrt 2)",
            p.lam_w0, p.sigma_over_sigma0
        ),
        &[BRANCH],
        "polished at De = 1/sqrt(beta)",
    ))
}

/// The folds at beta = 0.1 (judged against the printed interval ends by the rule).
fn three_points(ctx: &Context, _: &Input) -> Result<Computed> {
    let b = ctx.branch()?;
    let curve = b.curve(0.1, 10.0, 400)?;
    let mut folds: Vec<f64> = curve.folds.iter().map(|f| f.lam_w0).collect();
    folds.sort_by(f64::total_cmp);
    let three = folds.len() == 2 && curve.points_at_lam_w0(0.5 * (folds[0] + folds[1])) == 3;
    Ok(Computed::new(
        Value::numbers(&folds),
        format!(
            "folds at lambda omega0 = {}; three bifurcation points between them: {three}",
            folds
                .iter()
                .map(|f| format!("{f:.6}"))
                .collect::<Vec<_>>()
                .join(" and ")
        ),
        &[BRANCH, "folds polished on d lambda/d De = 0"],
        "the printed lower end is the computed one truncated, not rounded (minor)",
    )
    .check("two folds with three bifurcation points between them", three))
}

/// `r(sigma) = Re eta_v/Im eta_v` on the branch and its derivative, on 401 points.
fn single_valued_de(ctx: &Context, _: &Input) -> Result<Computed> {
    let b = ctx.branch()?;
    let (mut r, mut dr) = (Vec::new(), Vec::new());
    for i in 0..=400 {
        let s = b.lo + (b.hi - b.lo) * i as f64 / 400.0;
        let (eta, d) = b.eval(s)?;
        r.push(eta.re / eta.im);
        dr.push((d.re * eta.im - eta.re * d.im) / (eta.im * eta.im));
    }
    let mono = r.windows(2).all(|w| w[1] > w[0]) && dr.iter().all(|&d| d > 0.0);
    Ok(Computed::new(
        Value::Parts(vec![Value::Sequences(vec![("Re/Im".into(), r)]), Value::numbers(&dr)]),
        format!("Re/Im of the viscous eigenvalue rises monotonically on [sigma0, 174.6]: {mono}"),
        &[BRANCH],
        "with r(sigma) monotone, r(sigma) = (1-beta) De/(beta De^2 + 1) has one sigma per De for every beta",
    )
    .short(format!("Re/Im rising: {mono}")))
}

fn max_force(ctx: &Context, _: &Input) -> Result<Computed> {
    let b = ctx.branch()?;
    let peaks = (5..=9)
        .map(|k| b.peak(k as f64 / 10.0).map(|p| p.sigma_over_sigma0))
        .collect::<Result<Vec<_>>>()?;
    let top = peaks.iter().copied().fold(0.0, f64::max);
    Ok(Computed::new(
        Value::numbers(&[top]),
        format!("largest peak sigma/sigma0 over beta = 0.5 ... 0.9: {top:.5} (beta = 0.5)"),
        &[BRANCH],
        "",
    ))
}

/// Frequency ratio at 1.01 x the peak force of beta.
fn fixed_ratio(ctx: &Context, beta: f64, lam_w0: f64) -> Result<f64> {
    let b = ctx.branch()?;
    Ok(b.fixed_force(beta, 1.01 * b.peak(beta)?.sigma, lam_w0)?.omega_ratio)
}

fn fixed_force_at(ctx: &Context, beta: f64) -> Result<Computed> {
    let r = fixed_ratio(ctx, beta, 4.0)?;
    Ok(Computed::new(
        Value::numbers(&[r]),
        format!("omega_ve/omega_v = {r:.5} at 1.01 x the peak force"),
        &[BRANCH],
        "",
    ))
}

/// Monotone in lambda omega0 for each beta, levelling off (the fraction of the rise
/// from 0.01 that the last half decade adds), and falling with beta at lambda omega0 = 4.
fn fixed_force_trends(ctx: &Context, _: &Input) -> Result<Computed> {
    let grid: Vec<f64> = (0..=40).map(|i| 10f64.powf(-2.0 + 3.0 * i as f64 / 40.0)).collect();
    let (mut curves, mut last_fraction, mut at4) = (Vec::new(), Vec::new(), Vec::new());
    for beta in [0.5, 0.6, 0.7, 0.8, 0.9] {
        let rs = grid
            .iter()
            .map(|&l| fixed_ratio(ctx, beta, l))
            .collect::<Result<Vec<_>>>()?;
        last_fraction.push((rs[40] - rs[33]) / (rs[40] - rs[0]));
        curves.push((format!("beta = {beta}"), rs));
        at4.push(fixed_ratio(ctx, beta, 4.0)?);
    }
    Ok(Computed::new(
        Value::Parts(vec![
            Value::Sequences(curves),
            Value::numbers(&last_fraction),
            Value::Sequences(vec![("at lambda omega0 = 4 against beta".into(), at4.clone())]),
        ]),
        format!(
            "omega_ve/omega_v at lambda omega0 = 4 for beta = 0.5 ... 0.9: {}",
            list(&at4, 4)
        ),
        &[BRANCH],
        format!(
            "on lambda omega0 in [0.01, 10], force 1.01 x each beta's peak; the last half decade adds {} of the rise",
            list(&last_fraction, 3)
        ),
    )
    .short(format!("at 4: {}", list(&at4, 3))))
}

fn newtonian_scaling(ctx: &Context, _: &Input) -> Result<Computed> {
    let b = ctx.branch()?;
    let eta_v = b.eval(1.5 * b.critical.sigma0)?.0;
    let mut worst: f64 = 0.0;
    for lam in [0.0, 1e-3, 1.0, 1e3] {
        worst = worst.max((Fluid::new(1.0, lam)?.to_viscoelastic(eta_v).physical - eta_v).norm() / eta_v.norm());
    }
    Ok(Computed::new(
        Value::numbers(&[worst]),
        format!("beta = 1: eta_ve = eta_v for every lambda (|difference| <= {worst:.1e}); omega_dim = omega k_b/(L^4 alpha (mu_s + mu_p))"),
        &[BRANCH],
        "in a Newtonian fluid sigma is the only dimensionless parameter and the time scale L^4 alpha (mu_s + mu_p)/k_b is proportional to the viscosity",
    ))
}

fn drag_ratio(_: &Context, _: &Input) -> Result<Computed> {
    let l2a = (2.0 * 10.0 / 0.15f64).ln();
    let r = 0.5 * (l2a + 0.5) / (l2a - 0.5);
    Ok(Computed::new(
        Value::numbers(&[r]),
        format!("R = {r:.6}"),
        &["closed form, SI eq. for R"],
        "the SI calls L 'the wavelength' but uses the flagellum length L = 10 um; with the main text's xi_perp/xi_par -> 2, R -> 1/2 as L/a -> infinity, consistent",
    ))
}

/// SI D's limits of the second root: printed `-(-1)/(beta lambda)` as lambda -> 0,
/// i.e. `beta lambda eta_ve -> +1`; corrected `-1`. Both forms: `lambda eta_ve -> -1`
/// as lambda -> infinity. The values judged are the distances to the limits.
fn second_root_limits(ctx: &Context, _: &Input) -> Result<Computed> {
    let b = ctx.branch()?;
    let c = b.critical;
    let eta_v = b.eval(2.0 * c.sigma0)?.0;
    let (small, large) = (1e-6 / c.omega0, 1e6 / c.omega0);
    let mut rows = Vec::new();
    let (mut printed, mut corrected) = (Vec::new(), Vec::new());
    for beta in [0.1, 0.9] {
        let root = |lam: f64| -> Result<f64> {
            Ok(Fluid::new(beta, lam)?
                .to_viscoelastic(eta_v)
                .second
                .expect("lambda > 0")
                .re)
        };
        let (s, l) = (root(small)?, root(large)?);
        let large_miss = (l * large + 1.0).abs();
        printed.extend([(s * small * beta - 1.0).abs(), large_miss]);
        corrected.extend([(s * small * beta + 1.0).abs(), large_miss]);
        rows.push(format!(
            "beta = {beta}: lambda eta_ve = {:.6} (lambda omega0 = 1e-6), {:.6} (1e6)",
            s * small,
            l * large
        ));
    }
    Ok(Computed::new(
        Value::Forms {
            printed: Box::new(Value::numbers(&printed)),
            corrected: Box::new(Value::numbers(&corrected)),
        },
        rows.join("; "),
        &[BRANCH],
        "corrected: eta_ve = -1/(beta lambda) + O(1) as lambda -> 0 (the printed '-(-1)/(beta lambda)' is +1/(beta lambda), a positive, unstable root); the lambda -> infinity limit -1/lambda holds; judged: |beta lambda eta_ve -/+ 1| at lambda omega0 = 1e-6 and |lambda eta_ve + 1| at 1e6",
    )
    .short("lambda -> 0: -1/(beta lambda)".into()))
}

fn motor_model(ctx: &Context, input: &Input) -> Result<Computed> {
    let b = ctx.branch()?;
    let asym = Asymptotics::new(b.critical);
    let c = b.critical;
    let (cases, seed) = input.sample(0)?;
    let mut worst: f64 = 0.0;
    let mut rng = SplitMix64::new(seed);
    for _ in 0..cases {
        let (beta, l) = (0.5 + 0.5 * rng.uniform(), 10f64.powf(-2.0 + 4.0 * rng.uniform()));
        // SI F at z = 0 with (a_sigma, b_sigma) = (a, b): (1 - z)^-1 = 1.
        let z = 0.0;
        let motor = c.omega0 + (1.0 - beta) * c.omega0 * ((c.b / c.a) * l + l * l) / (1.0 + l * l) / (1.0 - z);
        worst = worst.max((motor - asym.omega_small_polymer(beta, l)?).abs() / c.omega0);
    }
    Ok(Computed::new(
        Value::numbers(&[worst]),
        format!(
            "|SI F at z = 0 - eq. omega_asym_small_beta| <= {worst:.1e} omega0 on {cases} random (beta, lambda omega0)"
        ),
        &["closed forms"],
        "identical expressions at z = 0",
    ))
}

/// The k_b/L^4 panels of SI Figs. fig_vcc_lsa_*: 0.1, 0.25 and 2 are printed, the
/// values in between assumed.
const KB_OVER_L4: [f64; 5] = [0.1, 0.25, 0.5, 1.0, 2.0];

fn lsa_vs_viscosity(ctx: &Context, _: &Input) -> Result<Computed> {
    let b = ctx.branch()?;
    let r = Rheology::default();
    let (mut exceptions, mut away, mut cases) = (Vec::new(), 0, 0);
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
                // "All but the smallest": an exception has the smallest k_b/L^4 or sigma/sigma0 of its row.
                away += usize::from(kb != KB_OVER_L4[0] && k != 0);
            }
        }
    }
    Ok(Computed::new(
        Value::Parts(vec![
            Value::numbers(&[exceptions.len() as f64 / cases as f64]),
            Value::Counts(vec![away]),
        ]),
        format!("{} of {cases} parameter pairs non-monotonic; exceptions: {}", cases - exceptions.len(), exceptions.join(", ")),
        &[BRANCH, "SI B concentration model"],
        format!("ASSUMED (not printed): mu_s = 1 mPa s (water), k_b/L^4 in mPa so that lambda(c) = tau k_b/(L^4 (mu_s + mu_p)) is dimensionless, panels k_b/L^4 = {KB_OVER_L4:?}; c = 0 ... 80 ppm; non-monotonic = an interior minimum then a rise, beating at every c; judged: the fraction of exceptions, and the exceptions away from the smallest parameters"),
    )
    .short(format!("{} of {cases} non-monotonic", cases - exceptions.len())))
}

fn ve_over_newtonian(ctx: &Context, _: &Input) -> Result<Computed> {
    let b = ctx.branch()?;
    let sweep = Rheology::default().sweep(b, 0.25, 1.5)?;
    let ratios: Vec<f64> = sweep.iter().map(|p| p.ve_over_newtonian).collect();
    let last = ratios.len() - 1;
    let last_step = ratios[last] - ratios[last - 1];
    Ok(Computed::new(
        Value::Parts(vec![
            Value::Sequences(vec![("omega_VE/omega_N against c".into(), ratios.clone())]),
            Value::numbers(&[last_step]),
        ]),
        format!("omega_VE/omega_N from 1 to {:.4} at De = {:.2} (c = 80 ppm), still rising ({last_step:.1e} per ppm); its lambda -> infinity value 1/beta(c) itself grows with c", ratios[last], sweep[last].de),
        &[BRANCH, "SI B concentration model"],
        "sigma/sigma0 = 1.5, k_b/L^4 = 0.25 as in the paper; ASSUMED mu_s = 1 mPa s",
    )
    .short(format!("1 to {:.4}, still rising", ratios[last])))
}

/// The cheapest simulation that settles an exponent at one decimal
/// ([`amplitude_options`]: N_s = 12, dt = 2e-4, BDF2; three forces above the discrete
/// model's own onset), the setting verification/simulation/STUDIES.md also reports.
fn amplitude_scaling_scene(_: &Context, _: &Input) -> Result<Computed> {
    let options = amplitude_options();
    let a = amplitude_scaling(Fluid::new(1.0, 0.0)?, options, &AMPLITUDE_EPS, 3)?;
    let amplitudes: Vec<f64> = a.runs.iter().map(|r| r.1).collect();
    let scheme = match options.scheme {
        Scheme::Bdf2 => "BDF2",
        Scheme::BackwardEuler => "backward Euler",
    };
    let method = format!(
        "nonlinear simulation N_s = {}, dt = {:e}, {scheme} (viscous)",
        options.ns, options.dt
    );
    Ok(Computed::new(
        Value::numbers(&[a.exponent]),
        format!(
            "fitted exponent {:.4} (tip amplitudes {} at sigma/sigma_c - 1 = {}; discrete onset sigma_c = {:.4})",
            a.exponent,
            list(&amplitudes, 4),
            list(&AMPLITUDE_EPS, 2),
            a.sigma_c
        ),
        &[&method],
        "sigma_c of the discrete model from its fitted linear growth rate (the penalty and the coarse grid move it off sigma0); tests/simulation.rs repeats this at N_s = 20",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_numbers_keep_six_significant_digits() {
        assert_eq!(short_number(37.69543084), "37.6954");
        assert_eq!(short_number(0.999636), "0.999636");
        assert_eq!(short_number(2.0), "2");
        assert_eq!(short_number(1.4e-16), "1.4e-16");
    }

    #[test]
    fn scene_names_are_unique() {
        let mut names: Vec<&str> = SCENES.iter().map(|s| s.0).collect();
        names.sort();
        let n = names.len();
        names.dedup();
        assert_eq!(names.len(), n);
    }
}
