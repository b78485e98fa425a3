//! The nonlinear filament of SI Sec. A: one run, the paper's sweeps, the verification studies.

use super::visco::sigma_from_ratio;
use super::{args, emit, emit_json, emit_written, progress_bar};
use clap::{Args, ValueEnum};
use follower::budget::TimeLimit;
use follower::report::beat;
use follower::simulate::scene::{self, SceneResult};
use follower::simulate::{studies, sweeps, Scheme, SimulationOptions};
use follower::viscoelastic::{Fluid, ViscousCritical};
use follower::{problem, Error};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct Simulate {
    /// Follower force sigma, in [0, 10000].
    #[arg(long, allow_hyphen_values = true, value_parser = args::sigma,
          conflicts_with = "sigma_over_sigma0", required_unless_present = "sigma_over_sigma0")]
    sigma: Option<f64>,
    /// Follower force over the viscous critical one, sigma/sigma0 >= 0 (sigma <= 10000).
    #[arg(long, allow_hyphen_values = true, value_parser = args::non_negative)]
    sigma_over_sigma0: Option<f64>,
    /// Viscosity ratio beta = mu_s/(mu_s + mu_p), in (0, 1] (1: Newtonian).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true, value_parser = args::finite)]
    beta: f64,
    /// Relaxation time lambda (dimensionless), in [0, 1e10]; default 0.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "lam_w0", value_parser = args::lam)]
    lam: Option<f64>,
    /// Relaxation time in units of 1/omega0, lambda omega0 in [0, 1e12]; default 0.
    #[arg(long, allow_hyphen_values = true, value_parser = args::lam_w0)]
    lam_w0: Option<f64>,
    /// Number of segments N_s, in [8, 100000].
    #[arg(long, default_value_t = 100, value_parser = args::whole)]
    ns: usize,
    /// Time step (dimensionless), in [1e-8, 1] and at most 1/16 of the beat period.
    #[arg(long, default_value_t = 1e-5, allow_hyphen_values = true, value_parser = args::dt)]
    dt: f64,
    /// Stretching penalty stiffness k_s (dimensionless), in (0, 1e12].
    #[arg(long, default_value_t = 1e4, allow_hyphen_values = true, value_parser = args::ks)]
    ks: f64,
    /// Time-stepping scheme.
    #[arg(long, value_enum, default_value_t = Scheme::BackwardEuler)]
    scheme: Scheme,
    /// Periods recorded after the beat has settled (beat mode), at least 2.
    #[arg(long, default_value_t = 10, value_parser = args::whole)]
    periods: usize,
    /// Linear phase: a 1e-9 perturbation, the fitted eigenvalue against the linear analysis.
    #[arg(long)]
    linear: bool,
    #[command(flatten)]
    problem: args::ProblemArgs,
    /// Print the summary as JSON instead of text.
    #[arg(long)]
    json: bool,
    /// Run even when the time stepping is estimated to take more than a few minutes
    /// (time steps x N_s, see the README).
    #[arg(long)]
    no_time_limit: bool,
    /// Also write the tip trajectory to this CSV file (t, x, y).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Also write the settled beat's 20 shapes over one period to this SVG file (beat mode).
    #[arg(long)]
    plot_shapes: Option<PathBuf>,
    /// Also write the curvature kymograph (normalised by its maximum) over two periods
    /// to this SVG file (beat mode).
    #[arg(long)]
    plot_kymograph: Option<PathBuf>,
}

impl Simulate {
    pub fn run(self) -> Result<ExitCode, Error> {
        if self.linear {
            if let Some(path) = self.plot_shapes.as_ref().or(self.plot_kymograph.as_ref()) {
                return Err(Error::InvalidText {
                    name: if self.plot_shapes.is_some() {
                        "plot-shapes"
                    } else {
                        "plot-kymograph"
                    },
                    value: path.display().to_string(),
                    reason: "shapes and kymograph need a settled beat: drop --linear".into(),
                });
            }
        }
        let c = ViscousCritical::from_references()?;
        let problem = self.problem.problem();
        if let (Some(ratio), false) = (self.sigma_over_sigma0, problem.is_paper()) {
            return Err(Error::InvalidParameter {
                name: "sigma-over-sigma0",
                value: ratio,
                reason: format!(
                    "sigma0 is the paper's onset (clamped/tip); for --base {} --load {} give --sigma",
                    problem.base.name(),
                    problem.load.name()
                ),
            });
        }
        let sigma = match self.sigma {
            Some(sigma) => sigma,
            None => sigma_from_ratio(self.sigma_over_sigma0.expect("clap requires one of the two"), &c)?,
        };
        let lam = self.lam.unwrap_or(self.lam_w0.unwrap_or(0.0) / c.omega0);
        let options = SimulationOptions::default()
            .with_ns(self.ns)
            .with_dt(self.dt)
            .with_ks(self.ks)
            .with_scheme(self.scheme)
            .with_time_limit(TimeLimit::unless(self.no_time_limit))
            .with_problem(problem);
        let bar = progress_bar(0, self.json);
        let result = scene::run_observed(
            sigma,
            Fluid::new(self.beta, lam)?,
            options,
            self.linear,
            self.periods,
            &bar,
        );
        bar.finish_and_clear();
        let result = result.map_err(|e| {
            // The library speaks of sigma; the user typed the ratio.
            match (e, self.sigma_over_sigma0) {
                (
                    Error::InvalidParameter {
                        name: "sigma", reason, ..
                    },
                    Some(ratio),
                ) => Error::InvalidParameter {
                    name: "sigma-over-sigma0",
                    value: ratio,
                    reason: format!("sigma = {}: {reason}", problem::fmt_number(sigma)),
                },
                (e, _) => e,
            }
        })?;
        if let Some(path) = &self.csv {
            let mut text = String::from("t,x,y\n");
            for (t, p) in result.trajectory.times.iter().zip(&result.trajectory.tip) {
                text.push_str(&format!("{t},{},{}\n", p[0], p[1]));
            }
            problem::write_file(path, text)?;
        }
        let drawn = self.plot(&result, sigma / c.sigma0, lam * c.omega0)?;
        if self.json {
            // every JSON output names its problem; the library's summary omits the paper's
            // (so the committed sweeps round-trip), which is named here in front of it
            #[derive(serde::Serialize)]
            struct Named<'a> {
                problem: follower::problem::Problem,
                #[serde(flatten)]
                summary: &'a scene::SimulationSummary,
            }
            if problem.is_paper() {
                emit_json(&Named {
                    problem,
                    summary: &result.summary,
                })?;
            } else {
                emit_json(&result.summary)?;
            }
        } else {
            emit(&format!("{}\n", result.summary.describe()))?;
        }
        if self.linear || (result.summary.settled && drawn) {
            return Ok(ExitCode::SUCCESS);
        }
        let plots = self.plot_shapes.is_some() || self.plot_kymograph.is_some();
        eprintln!(
            "the beat did not settle{}{}",
            result
                .summary
                .unsettled_reason
                .as_deref()
                .map_or(String::new(), |r| format!(" ({r})")),
            if plots { ": no shapes or kymograph written" } else { "" }
        );
        Ok(ExitCode::FAILURE)
    }

    /// Writes the requested plots of a settled beat; `false` when a plot was asked
    /// for and there is no settled beat to draw.
    fn plot(&self, result: &SceneResult, ratio: f64, lam_w0: f64) -> Result<bool, Error> {
        if self.plot_shapes.is_none() && self.plot_kymograph.is_none() {
            return Ok(true);
        }
        let (Some(shapes), Some(omega)) = (&result.shapes, result.summary.frequency) else {
            return Ok(false);
        };
        let title = format!(
            "sigma/sigma0 = {ratio:.3}, beta = {}, lambda omega0 = {lam_w0:.3}",
            problem::fmt_number(self.beta)
        );
        if let Some(path) = &self.plot_shapes {
            beat::shapes_chart(title.clone(), shapes).write(path)?;
        }
        if let Some(path) = &self.plot_kymograph {
            let period = 2.0 * std::f64::consts::PI / omega;
            beat::kymograph_chart(title, shapes, period).write(path)?;
        }
        Ok(true)
    }
}

/// The paper's simulation sweeps.
#[derive(Clone, Copy, ValueEnum)]
enum Scene {
    /// Fig. fig_shapes: beta = 0.5, sigma/sigma0 = 1.3, over lambda omega0.
    Shapes,
    /// Fig. fig_vcc: sigma/sigma0 = 1.5, k_b/L^4 = 0.25, over the concentration c.
    Vcc,
}

#[derive(Args)]
pub struct SweepSim {
    /// Which sweep.
    #[arg(value_enum)]
    scene: Scene,
    /// Number of segments N_s per run, in [8, 100000].
    #[arg(long, default_value_t = 40, value_parser = args::whole)]
    ns: usize,
    /// Time step, in [1e-8, 1] and at most 1/16 of the beat period.
    #[arg(long, default_value_t = 5e-5, allow_hyphen_values = true, value_parser = args::dt)]
    dt: f64,
    /// Stretching penalty stiffness k_s, in (0, 1e12].
    #[arg(long, default_value_t = 1e4, allow_hyphen_values = true, value_parser = args::ks)]
    ks: f64,
    /// Time-stepping scheme.
    #[arg(long, value_enum, default_value_t = Scheme::Bdf2)]
    scheme: Scheme,
    /// Periods recorded after each beat has settled, at least 2.
    #[arg(long, default_value_t = 6, value_parser = args::whole)]
    periods: usize,
    /// Comma-separated lambda omega0 values of the shapes sweep, each in [0, 1e12] (the
    /// highlights 0, 0.75, 3.5 are added).
    #[arg(long, value_delimiter = ',', default_value = "0.25,0.5,1,1.5,2,2.5,3,4",
          allow_hyphen_values = true, value_parser = args::lam_w0)]
    lam_w0: Vec<f64>,
    /// Comma-separated polymer concentrations (ppm, in [0, 1e4]) of the vcc sweep; must include 0.
    #[arg(long, value_delimiter = ',', default_value = "0,2.5,5,7.5,10,15,20,30,40,50,60,70,80",
          allow_hyphen_values = true, value_parser = args::non_negative)]
    c: Vec<f64>,
    /// Extrapolate the shapes highlights to k_s -> infinity, ds -> 0 from N_s = N, 2N
    /// (4 runs each, plus one at the SI's defaults); 0 skips it, otherwise in [8, 50000].
    #[arg(long, default_value_t = 80, value_parser = args::whole)]
    extrapolate_ns: usize,
    /// Run even when any run of the sweep is estimated to take more than a few minutes
    /// (time steps x N_s, see the README).
    #[arg(long)]
    no_time_limit: bool,
    /// Output folder (created) for the JSON, markdown and SVG files.
    #[arg(long, default_value = "verification/simulation")]
    out: PathBuf,
    #[command(flatten)]
    problem: args::ProblemArgs,
}

impl SweepSim {
    pub fn run(self) -> Result<ExitCode, Error> {
        let problem = self.problem.problem();
        if !problem.is_paper() {
            // Both sweeps are the paper's figures, parametrised by its sigma0 and omega0.
            return Err(problem.unsupported("sweep-sim (the paper's Figs. fig_shapes and fig_vcc)"));
        }
        let options = SimulationOptions::default()
            .with_ns(self.ns)
            .with_dt(self.dt)
            .with_ks(self.ks)
            .with_scheme(self.scheme)
            .with_time_limit(TimeLimit::unless(self.no_time_limit));
        options.validate()?;
        problem::create_dir(&self.out)?;
        let files = match self.scene {
            Scene::Shapes => {
                let extrapolate = (self.extrapolate_ns > 0).then_some(self.extrapolate_ns);
                if let Some(ns) = extrapolate.filter(|ns| !(8..=50_000).contains(ns)) {
                    return Err(Error::InvalidParameter {
                        name: "extrapolate-ns",
                        value: ns as f64,
                        reason: "must be 0 (no extrapolation) or lie in [8, 50000] (runs at N_s = N and 2N)".into(),
                    });
                }
                let runs = self.lam_w0.len() + 3 + if extrapolate.is_some() { 15 } else { 0 };
                let bar = progress_bar(runs, false);
                let s = sweeps::shapes_scene(options, self.periods, &self.lam_w0, extrapolate, &|| bar.inc(1))?;
                bar.finish_and_clear();
                beat::write_shapes_scene(&s, &self.out)?
            }
            Scene::Vcc => {
                let bar = progress_bar(self.c.len(), false);
                let s = sweeps::vcc_scene(options, self.periods, &self.c, &|| bar.inc(1))?;
                bar.finish_and_clear();
                beat::write_vcc_scene(&s, &self.out)?
            }
        };
        emit_written(&self.out, &files)?;
        Ok(ExitCode::SUCCESS)
    }
}

#[derive(Args)]
pub struct VerifySim {
    /// Output folder (created) for STUDIES.md and the SVG charts.
    #[arg(long, default_value = "verification/simulation")]
    out: PathBuf,
}

impl VerifySim {
    pub fn run(self) -> Result<ExitCode, Error> {
        problem::create_dir(&self.out)?;
        let s = studies::run_all(&|name| eprintln!("running the {name} study"))?;
        let files = follower::report::simulation_studies::write(&s, &self.out)?;
        emit_written(&self.out, &files)?;
        Ok(ExitCode::SUCCESS)
    }
}
