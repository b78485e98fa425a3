//! `follower`: the command line, thin over the library: parse, call, report.

use clap::{Parser, Subcommand};
use follower::critical::{estimate_errors, find_critical, ScanOptions};
use follower::methods::MethodKind;
use follower::simulate::{Scheme, SimulationOptions};
use follower::study::quantity::{Cache, Quantity};
use follower::study::{self, verify, workprecision};
use follower::viscoelastic::{fixed_force_from, leading_viscous, Fluid, ViscousBranch, ViscousCritical};
use follower::{claims, reference, report, Error};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "follower",
    version,
    about = "Verifies the numerics of the follower-force filament paper"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The leading eigenvalues of L = -d^4/ds^4 - sigma d^2/ds^2 at one sigma.
    Spectrum {
        #[arg(long, allow_hyphen_values = true)]
        sigma: f64,
        #[arg(long, default_value = "cheb")]
        method: MethodKind,
        /// Resolution (grid intervals for fd, polynomial degree for cheb); default per method.
        #[arg(long)]
        n: Option<usize>,
        #[arg(long, default_value_t = 6)]
        count: usize,
        #[arg(long)]
        json: bool,
    },
    /// Every Hopf and exceptional point in a sigma range, polished, with d eta/d sigma.
    Critical {
        #[arg(long, default_value = "shoot")]
        method: MethodKind,
        #[arg(long)]
        n: Option<usize>,
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        sigma_min: f64,
        #[arg(long, default_value_t = 200.0, allow_hyphen_values = true)]
        sigma_max: f64,
        /// Scan step in sigma (events closer than this may be missed).
        #[arg(long, default_value_t = 1.0)]
        step: f64,
        #[arg(long)]
        json: bool,
    },
    /// Checks the paper's published claims with every method (the main job).
    Check {
        #[arg(long)]
        json: bool,
        /// Write the markdown report (paper_checks/REPORT.md is the committed one).
        #[arg(long)]
        report: Option<PathBuf>,
        /// Comma-separated claim ids to check (default: all).
        #[arg(long, value_delimiter = ',')]
        only: Option<Vec<String>>,
    },
    /// A convergence study of one quantity for one method over a resolution ladder.
    Converge {
        #[arg(long)]
        method: MethodKind,
        /// sigma0, omega0, second-crossing, a, b, exceptional, eigenvalue-K-re@SIGMA, eigenvalue-K-im@SIGMA
        #[arg(long)]
        quantity: Quantity,
        /// Comma-separated resolutions (shooting: Newton tolerance exponents); default per method.
        #[arg(long, value_delimiter = ',')]
        ladder: Option<Vec<usize>>,
        /// Analyse by self-convergence (Richardson, GCI) instead of against the 256-bit reference.
        #[arg(long)]
        no_reference: bool,
        #[arg(long)]
        json: bool,
        /// Write the error-against-N chart as SVG.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// Error against median wall time for every method at several resolutions.
    Workprecision {
        #[arg(long)]
        quantity: Quantity,
        #[arg(long)]
        json: bool,
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// Runs the standard studies and writes REPORT.md and figures/.
    Verify {
        #[arg(long, default_value = "verification")]
        out: PathBuf,
    },
    /// The viscoelastic bifurcation curve sigma_c(lambda) for one beta, with its peak and folds.
    Bifurcation {
        #[arg(long, allow_hyphen_values = true)]
        beta: f64,
        #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
        lam_w0_max: f64,
        #[arg(long, default_value_t = 200)]
        points: usize,
        #[arg(long, conflicts_with = "csv")]
        json: bool,
        #[arg(long)]
        csv: bool,
    },
    /// The viscoelastic frequency at a fixed follower force, against the viscous one.
    Frequency {
        #[arg(long, allow_hyphen_values = true)]
        beta: f64,
        #[arg(long, allow_hyphen_values = true)]
        sigma_over_sigma0: f64,
        #[arg(long, allow_hyphen_values = true)]
        lam_w0: f64,
        /// Allow sigma at or above the second crossing (174.6), where a second pair is unstable.
        #[arg(long)]
        beyond_second_crossing: bool,
        #[arg(long)]
        json: bool,
    },
    /// The paper's asymptotic formulas next to the numerical curve for one beta.
    Asymptotics {
        #[arg(long, allow_hyphen_values = true)]
        beta: f64,
        #[arg(long)]
        json: bool,
    },
    /// Redraws the paper's figures of Sec. 3 and 4.1 from the linear analysis (SVG + CSV).
    Figures {
        #[arg(long, default_value = "verification/paper_figures")]
        out: PathBuf,
    },
    /// The nonlinear filament of SI Sec. A: linear-phase eigenvalue or settled beat.
    Simulate {
        #[arg(
            long,
            allow_hyphen_values = true,
            conflicts_with = "sigma_over_sigma0",
            required_unless_present = "sigma_over_sigma0"
        )]
        sigma: Option<f64>,
        #[arg(long, allow_hyphen_values = true)]
        sigma_over_sigma0: Option<f64>,
        #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
        beta: f64,
        #[arg(long, allow_hyphen_values = true, conflicts_with = "lam_w0")]
        lam: Option<f64>,
        #[arg(long, allow_hyphen_values = true)]
        lam_w0: Option<f64>,
        #[arg(long, default_value_t = 100)]
        ns: usize,
        #[arg(long, default_value_t = 1e-5, allow_hyphen_values = true)]
        dt: f64,
        #[arg(long, default_value_t = 1e4, allow_hyphen_values = true)]
        ks: f64,
        /// be (backward Euler) or bdf2
        #[arg(long, default_value = "be")]
        scheme: String,
        /// Periods recorded after the beat has settled (beat mode).
        #[arg(long, default_value_t = 10)]
        periods: usize,
        /// Linear phase: a 1e-9 perturbation, the fitted eigenvalue against the linear analysis.
        #[arg(long)]
        linear: bool,
        #[arg(long)]
        json: bool,
        /// Tip trajectory as CSV (t, x, y).
        #[arg(long)]
        csv: Option<PathBuf>,
        /// The settled beat's 20 shapes over one period, as SVG.
        #[arg(long)]
        plot_shapes: Option<PathBuf>,
        /// The curvature kymograph (normalised by its maximum) over two periods, as SVG.
        #[arg(long)]
        plot_kymograph: Option<PathBuf>,
    },
    /// The paper's simulation sweeps, in parallel over the cores: `shapes` (Fig.
    /// fig_shapes: beta = 0.5, sigma/sigma0 = 1.3, over lambda omega0) or `vcc` (Fig.
    /// fig_vcc: sigma/sigma0 = 1.5, k_b/L^4 = 0.25, over c = 0-80 ppm).
    SweepSim {
        /// shapes or vcc
        scene: String,
        #[arg(long, default_value_t = 40)]
        ns: usize,
        #[arg(long, default_value_t = 5e-5, allow_hyphen_values = true)]
        dt: f64,
        #[arg(long, default_value_t = 1e4, allow_hyphen_values = true)]
        ks: f64,
        /// be or bdf2
        #[arg(long, default_value = "bdf2")]
        scheme: String,
        #[arg(long, default_value_t = 6)]
        periods: usize,
        /// lambda omega0 values of the shapes sweep (the highlights 0, 0.75, 3.5 are added).
        #[arg(long, value_delimiter = ',', default_value = "0.25,0.5,1,1.5,2,2.5,3,4")]
        lam_w0: Vec<f64>,
        /// Concentrations (ppm) of the vcc sweep.
        #[arg(
            long,
            value_delimiter = ',',
            default_value = "0,2.5,5,7.5,10,15,20,30,40,50,60,70,80"
        )]
        c: Vec<f64>,
        /// Extrapolate the shapes highlights to k_s -> infinity, ds -> 0 from N_s = N, 2N
        /// (4 runs each, plus one at the SI's defaults); 0 skips it.
        #[arg(long, default_value_t = 80)]
        extrapolate_ns: usize,
        #[arg(long, default_value = "verification/simulation")]
        out: PathBuf,
    },
    /// The simulation's verification studies (orders in dt and ds, stretching against k_s,
    /// forward Euler's stability limit, linear phase against the linear analysis, amplitude
    /// exponent near onset): STUDIES.md and SVG charts.
    VerifySim {
        #[arg(long, default_value = "verification/simulation")]
        out: PathBuf,
    },
    /// Recomputes the arbitrary-precision references and writes them as TOML.
    Reference {
        #[arg(long, default_value = "verification/references.toml")]
        out: PathBuf,
        /// Working precision in bits.
        #[arg(long, default_value_t = 256)]
        bits: u32,
    },
}

fn run(cli: Cli) -> Result<ExitCode, Error> {
    match cli.command {
        Command::Spectrum {
            sigma,
            method,
            n,
            count,
            json,
        } => {
            let m = method.build(n)?;
            let s = m.spectrum(sigma, count)?;
            if json {
                println!("{}", serde_json::to_string_pretty(&s).expect("spectrum serialises"));
            } else {
                print!("{}", report::spectrum_table(&s));
            }
        }
        Command::Critical {
            method,
            n,
            sigma_min,
            sigma_max,
            step,
            json,
        } => {
            let m = method.build(n)?;
            let options = ScanOptions {
                sigma_min,
                sigma_max,
                step,
                ..Default::default()
            };
            let mut points = find_critical(m.as_ref(), &options)?;
            estimate_errors(m.as_ref(), &mut points)?;
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&points).expect("critical points serialise")
                );
            } else {
                print!("{}", report::critical_table(&points));
            }
        }
        Command::Check {
            json,
            report: path,
            only,
        } => {
            let report = claims::check(only.as_deref())?;
            if let Some(path) = path {
                std::fs::write(&path, report.to_markdown()).map_err(|e| Error::io(&path, e))?;
            }
            if json {
                println!("{}", serde_json::to_string_pretty(&report).expect("report serialises"));
            } else {
                print!("{}", report::claims_table(&report));
            }
            if report.summary.not_reproduced > 0 {
                eprintln!("{} claim(s) not reproduced", report.summary.not_reproduced);
                return Ok(ExitCode::FAILURE);
            }
        }
        Command::Converge {
            method,
            quantity,
            ladder,
            no_reference,
            json,
            plot,
        } => {
            let ladder = ladder.unwrap_or_else(|| study::default_ladder(method));
            let reference = if no_reference {
                None
            } else {
                Some(quantity.reference()?)
            };
            let bar = progress_bar(ladder.len(), json);
            let s = study::converge(method, quantity, &ladder, reference, &mut Cache::default(), || {
                bar.inc(1)
            })?;
            bar.finish_and_clear();
            if let Some(path) = plot {
                study::chart(&format!("{quantity}: {method}"), &[&s]).write(&path)?;
            }
            if json {
                println!("{}", serde_json::to_string_pretty(&s).expect("study serialises"));
            } else {
                print!("{}", s.to_markdown());
            }
        }
        Command::Workprecision { quantity, json, plot } => {
            let plan = verify::work_plan();
            let bar = progress_bar(plan.iter().map(|p| p.1.len()).sum(), json);
            let w = workprecision::run(quantity, &plan, || bar.inc(1))?;
            bar.finish_and_clear();
            if let Some(path) = plot {
                w.chart().write(&path)?;
            }
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&w).expect("work-precision serialises")
                );
            } else {
                println!("machine: {}", w.machine);
                for r in &w.rows {
                    println!(
                        "{:6} N = {:>6}  error {:.2e}  {:.3e} s  (spread {:.2}, {} runs)",
                        r.method,
                        r.n.map_or("-".into(), |n| n.to_string()),
                        r.error,
                        r.seconds,
                        r.spread,
                        r.repeats
                    );
                }
            }
        }
        Command::Verify { out } => {
            let bar = progress_bar(0, false);
            let v = verify::run(|done, total| {
                bar.set_length(total as u64);
                bar.set_position(done as u64);
            })?;
            bar.finish_and_clear();
            verify::write(&v, &out)?;
            println!("wrote {}", out.join("REPORT.md").display());
        }
        Command::Bifurcation {
            beta,
            lam_w0_max,
            points,
            json,
            csv,
        } => {
            let curve = ViscousBranch::default_branch()?.curve(beta, lam_w0_max, points)?;
            if json {
                println!("{}", serde_json::to_string_pretty(&curve).expect("curve serialises"));
            } else if csv {
                println!("branch,lam,lam_w0,sigma,sigma_over_sigma0,omega,omega_over_omega0,de");
                for (i, b) in curve.branches.iter().enumerate() {
                    for p in b {
                        println!(
                            "{i},{},{},{},{},{},{},{}",
                            p.lam, p.lam_w0, p.sigma, p.sigma_over_sigma0, p.omega, p.omega_over_omega0, p.de
                        );
                    }
                }
            } else {
                print!("{}", report::bifurcation_table(&curve));
            }
        }
        Command::Frequency {
            beta,
            sigma_over_sigma0,
            lam_w0,
            beyond_second_crossing,
            json,
        } => {
            let c = ViscousCritical::from_references()?;
            let sigma = sigma_over_sigma0 * c.sigma0;
            let f = if sigma >= c.sigma1 || sigma < c.sigma0 {
                if sigma >= c.sigma1 && !beyond_second_crossing {
                    return Err(Error::InvalidParameter {
                        name: "sigma-over-sigma0",
                        value: sigma_over_sigma0,
                        reason: format!(
                            "sigma = {sigma:.4} is at or above the second crossing {:.4}: a second pair is unstable there (pass --beyond-second-crossing to follow the leading pair anyway)",
                            c.sigma1
                        ),
                    });
                }
                fixed_force_from(c, leading_viscous(sigma)?, beta, sigma, lam_w0)?
            } else {
                ViscousBranch::default_branch()?.fixed_force(beta, sigma, lam_w0)?
            };
            if json {
                println!("{}", serde_json::to_string_pretty(&f).expect("frequency serialises"));
            } else {
                println!(
                    "beta = {beta}, sigma/sigma0 = {sigma_over_sigma0}, lambda omega0 = {lam_w0}:\n  eta_v = {:.10} {:+.10} i, eta_ve = {:.10} {:+.10} i\n  omega_ve/omega_v = {:.10}, omega_ve/omega0 = {:.10}, {}",
                    f.eta_v.re,
                    f.eta_v.im,
                    f.eta_ve.re,
                    f.eta_ve.im,
                    f.omega_ratio,
                    f.omega_over_omega0,
                    if f.unstable { "unstable (beating)" } else { "stable (at rest)" }
                );
            }
        }
        Command::Asymptotics { beta, json } => {
            let table = follower::asymptotics::compare(beta)?;
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&table).expect("asymptotics serialise")
                );
            } else {
                print!("{}", report::asymptotics_table(&table));
            }
        }
        Command::Figures { out } => {
            for f in follower::figures::write_all(&out)? {
                println!("wrote {}", out.join(f).display());
            }
        }
        Command::Simulate {
            sigma,
            sigma_over_sigma0,
            beta,
            lam,
            lam_w0,
            ns,
            dt,
            ks,
            scheme,
            periods,
            linear,
            json,
            csv,
            plot_shapes,
            plot_kymograph,
        } => {
            let c = ViscousCritical::from_references()?;
            let sigma = sigma.unwrap_or_else(|| sigma_over_sigma0.unwrap_or(f64::NAN) * c.sigma0);
            let lam = lam.unwrap_or_else(|| lam_w0.unwrap_or(0.0) / c.omega0);
            let scheme = parse_scheme(&scheme)?;
            let options = SimulationOptions {
                ns,
                dt,
                ks,
                scheme,
                ..Default::default()
            };
            let result = follower::simulate::scene::run(sigma, Fluid::new(beta, lam)?, options, linear, periods)?;
            if let Some(path) = csv {
                let mut text = String::from("t,x,y\n");
                for (t, p) in result.trajectory.times.iter().zip(&result.trajectory.tip) {
                    text.push_str(&format!("{t},{},{}\n", p[0], p[1]));
                }
                std::fs::write(&path, text).map_err(|e| Error::io(&path, e))?;
            }
            if plot_shapes.is_some() || plot_kymograph.is_some() {
                let (Some(shapes), Some(omega)) = (&result.shapes, result.summary.frequency) else {
                    return Err(Error::InvalidParameter {
                        name: "plot",
                        value: f64::NAN,
                        reason: "shapes and kymograph need a settled beat (not --linear, and the run must settle)"
                            .into(),
                    });
                };
                let title = format!(
                    "sigma/sigma0 = {:.3}, beta = {}, lambda omega0 = {:.3}",
                    sigma / c.sigma0,
                    beta,
                    lam * c.omega0
                );
                if let Some(path) = plot_shapes {
                    follower::report::beat::shapes_chart(title.clone(), shapes).write(&path)?;
                }
                if let Some(path) = plot_kymograph {
                    let period = 2.0 * std::f64::consts::PI / omega;
                    follower::report::beat::kymograph_chart(title, shapes, period).write(&path)?;
                }
            }
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&result.summary).expect("summary serialises")
                );
            } else {
                println!("{}", result.summary.describe());
            }
            if !result.summary.settled && !linear {
                return Ok(ExitCode::FAILURE);
            }
        }
        Command::SweepSim {
            scene,
            ns,
            dt,
            ks,
            scheme,
            periods,
            lam_w0,
            c,
            extrapolate_ns,
            out,
        } => {
            let options = SimulationOptions {
                ns,
                dt,
                ks,
                scheme: parse_scheme(&scheme)?,
                ..Default::default()
            };
            options.validate()?;
            let files = match scene.as_str() {
                "shapes" => {
                    let runs = lam_w0.len() + 3 + if extrapolate_ns == 0 { 0 } else { 15 };
                    let bar = progress_bar(runs, false);
                    let s = follower::simulate::sweeps::shapes_scene(
                        options,
                        periods,
                        &lam_w0,
                        (extrapolate_ns > 0).then_some(extrapolate_ns),
                        &|| bar.inc(1),
                    )?;
                    bar.finish_and_clear();
                    follower::report::beat::write_shapes_scene(&s, &out)?
                }
                "vcc" => {
                    let bar = progress_bar(c.len(), false);
                    let s = follower::simulate::sweeps::vcc_scene(options, periods, &c, &|| bar.inc(1))?;
                    bar.finish_and_clear();
                    follower::report::beat::write_vcc_scene(&s, &out)?
                }
                other => {
                    return Err(Error::InvalidParameter {
                        name: "scene",
                        value: f64::NAN,
                        reason: format!("unknown sweep '{other}' (expected shapes or vcc)"),
                    })
                }
            };
            for f in files {
                println!("wrote {}", out.join(f).display());
            }
        }
        Command::VerifySim { out } => {
            let studies = follower::simulate::studies::run_all(&|name| eprintln!("running the {name} study"))?;
            for f in follower::simulate::studies::write(&studies, &out)? {
                println!("wrote {}", out.join(f).display());
            }
        }
        Command::Reference { out, bits } => {
            let refs = reference::compute_from_scan(bits)?;
            if let Some(dir) = out.parent() {
                std::fs::create_dir_all(dir).map_err(|e| Error::io(&dir, e))?;
            }
            std::fs::write(&out, refs.to_toml()).map_err(|e| Error::io(&out, e))?;
            println!("wrote {}", out.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn parse_scheme(name: &str) -> Result<Scheme, Error> {
    match name {
        "be" => Ok(Scheme::BackwardEuler),
        "bdf2" => Ok(Scheme::Bdf2),
        other => Err(Error::InvalidParameter {
            name: "scheme",
            value: f64::NAN,
            reason: format!("unknown scheme '{other}' (expected be or bdf2)"),
        }),
    }
}

/// A progress bar on a terminal; hidden with --json or when stderr is not a terminal.
fn progress_bar(len: usize, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::hidden());
    }
    let bar = ProgressBar::new(len as u64);
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} [{elapsed_precise} / ~{eta}]") {
        bar.set_style(style);
    }
    bar
}

fn main() -> ExitCode {
    // One thread in faer: the same inputs give the same bits whatever the core count.
    faer::set_global_parallelism(faer::Par::Seq);
    match run(Cli::parse()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
