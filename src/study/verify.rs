//! `follower verify`: the standard studies, written to `verification/REPORT.md` with
//! charts under `verification/figures/`.
//!
//! Every method runs its ladder ([`ladder`]) on each standard quantity against the
//! 256-bit references. Everything in the report regenerates identically except the
//! work-precision sections (sigma0 and the leading eigenvalue at sigma = 1000), whose timings
//! depend on the machine (they are labelled).

use super::convergence::ConvergenceStudy;
use super::quantity::{Cache, Part, Point, Quantity};
use super::workprecision::{self, WorkPrecision};
use super::{chart, converge, default_ladder};
use crate::budget::TimeLimit;
use crate::methods::MethodKind;
use crate::problem::{Error, Problem, Result};
use crate::report::nonnormality::Gallery;
use crate::report::table::method_label;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;
use std::sync::Mutex;

/// The quantities of the standard report: the critical points, and the leading
/// eigenvalue at sigma = 40 (fixed sigma, no polish involved).
pub fn standard_quantities() -> Vec<Quantity> {
    let mut q = Quantity::STANDARD.to_vec();
    q.push(Quantity::Eigenvalue {
        k: 1,
        sigma: 40.0,
        part: Part::Re,
    });
    q.push(Quantity::Eigenvalue {
        k: 1,
        sigma: 40.0,
        part: Part::Im,
    });
    q
}

/// The quantities of the work-precision section: the Hopf point, and the leading
/// eigenvalue at sigma = 1000, where every method needs far more resolution
/// (its real part: the growth rate, and |Re eta| / |eta| = 1 - 1e-4 there, so its relative error
/// is the eigenvalue's; the imaginary part, 3352 beside |eta| = 2.3e5, would carry the
/// whole eigenvalue's rounding as a 70 times larger relative error; and the real part is the same for
/// both members of the conjugate pair).
pub fn work_quantities() -> Vec<Quantity> {
    vec![
        Quantity::Sigma0,
        Quantity::Eigenvalue {
            k: 1,
            sigma: 1000.0,
            part: Part::Re,
        },
    ]
}

/// Work-precision plan for `quantity`: each method's ladder up to its floor.
/// An eigenvalue at sigma > 500 gets the plan measured at sigma = 1000
/// ([`large_sigma_plan`]); every other quantity the plan measured on sigma0.
pub fn work_plan(quantity: Quantity) -> Vec<(MethodKind, Vec<usize>)> {
    match quantity {
        Quantity::Eigenvalue { sigma, .. } if sigma > 500.0 => large_sigma_plan(),
        _ => vec![
            (MethodKind::Shoot, vec![3, 4, 6, 8, 10, 12, 14, 15]),
            (MethodKind::Cheb, vec![8, 10, 12, 14, 16, 20, 24, 32]),
            (MethodKind::Fd4, vec![16, 32, 64, 100, 200, 400, 800, 1400]),
            (MethodKind::Fd2, vec![50, 100, 200, 400, 800, 1600, 3200, 6400]),
            (MethodKind::Textbook, vec![8, 12, 16, 20, 22, 32, 64]),
        ],
    }
}

/// The plan for the leading eigenvalue at sigma = 1000, from `follower converge
/// --quantity eigenvalue-1-re@1000` against the 256-bit reference (2026-12-15; absolute
/// errors, |eta| = 2.3e5): shoot at its floor 1.3e-7 from tolerance 1e-7; cheb from
/// N = 24 (below, it resolves no eigenvalue), floor ~4e-8 from N = 32; fd4 at order 4
/// to its floor 5.9e-7 at N = 6000 (8192, its largest N, is already worse: 1.8e-6);
/// fd2 at order 2 to its floor 3.1e-3 at N = 25600 (32768 jumps to 0.19); textbook
/// from N = 28 (N = 24 returns a wrong leading eigenvalue) to its optimum 7.8e-7 at
/// N = 36, then growing. The rungs are spaced to keep the dearest few: fd2's N = 25600
/// alone is a second per computation.
pub fn large_sigma_plan() -> Vec<(MethodKind, Vec<usize>)> {
    vec![
        (MethodKind::Shoot, vec![4, 5, 7, 10, 15]),
        (MethodKind::Cheb, vec![24, 28, 32, 40, 48, 64]),
        (MethodKind::Fd4, vec![64, 128, 256, 512, 1024, 2048, 4096, 6000]),
        (MethodKind::Fd2, vec![100, 400, 1600, 6400, 25600]),
        (MethodKind::Textbook, vec![28, 32, 36, 40, 48, 64]),
    ]
}

/// The ladder of `kind` on `quantity` in the report: the default ladder, except that
/// on the exceptional point the finite differences stop at the neighbours' tops
/// (fd2 3200, fd4 1400; [`super::neighbours::ladder`]): their floor there is at
/// N = 1600 (fd2) and 400 (fd4), so one and two rungs past it remain, and the fitted
/// order, the floor and Richardson/GCI are the same as on the default ladder. Its rungs
/// past those (fd2 6400-25600, fd4 2400, 4800) cost about 6 of the 11 CPU seconds of
/// the two studies (2026-12-15).
pub fn ladder(kind: MethodKind, quantity: Quantity) -> Vec<usize> {
    match (kind, quantity) {
        (MethodKind::Fd2 | MethodKind::Fd4, Quantity::Exceptional) => super::neighbours::ladder(kind),
        _ => default_ladder(kind),
    }
}

/// Why each method stops improving (the mechanisms; the numbers are in the tables).
const WHERE_METHODS_STOP: &str = "## Where each method stops improving, and why

- **fd2, fd4**: the matrix entries grow like N^4, so rounding in the discrete eigenvalue grows like eps N^4
  times a constant while the truncation error falls like N^-2 (N^-4); the two meet at the floor (fd2 near
  N = 12800, fd4 near N = 1400-1600). Past it the error grows. The eigenvalue is taken as a two-sided Rayleigh
  quotient with the operator applied by exact differencing, which lowers the constant (without it fd4 stalls
  at 3e-8 near N = 220).
- **cheb**: the unknowns are the fourth derivative at the Lobatto points and y is obtained by exact spectral
  integration with the boundary conditions as integration constants, so every matrix has norm O(1): the
  floor is the dense eigensolver's backward error, a few eps, reached by N = 16-20 and flat up to N = 200
  (textbook collocation with an assembled D^4, entries ~N^8, stalls near 1e-10 and then grows).
- **shoot**: no discretisation; the floor is the rounding of D, about 4 eps times the largest entry of the
  6x6 compound exponential, mapped through the Newton Jacobian. The 4x4 fundamental-matrix minor would cancel
  catastrophically for large |eta| on the negative real axis (no digit left at eta = -1e7).
- **textbook** (the textbook approach: Trefethen's `cheb`, D^2 and D^4 assembled by matrix products, the
  four boundary conditions replacing the rows nearest the ends, QZ on the pencil with B = I minus those
  rows): geometric descent to about 1e-10 near N = 20-22, then the error grows like a power of N (the
  assembled D^4 has entries ~N^8, so the rounding of the pencil and the QZ backward error grow with it),
  and from N = 71 spurious eigenvalues (|eta| ~ 1e11 and more, Re eta > 0) lead the spectrum, so the
  leading eigenvalue at sigma = 40 is wrong by ten orders of magnitude at N = 96 and 128; past N ~ 124 the
  Hopf Newton no longer converges in the noise. It is the foil that cheb's integrated basis is built to beat.
- **exceptional point**: the eigenvalues of a nearly defective pair are only O(sqrt(eps ||A||)) accurate, so
  matrix methods polish the squared gap (eta_1 - eta_2)^2, which is O(eps ||A||) accurate; with ||A|| ~ N^4 the
  finite-difference floor on the exceptional point sits far above their Hopf-point floor (fd4 about 2e-10
  relative near N = 400, fd2 about 1e-6 near N = 1600; see the exceptional tables). Shooting solves
  D = D_eta = 0 directly and keeps ~1e-14.
- **over the whole range**: the failure atlas ([atlas/ATLAS.md](atlas/ATLAS.md), `follower atlas`) asks
  every method for its 6 leading eigenvalues at sigma from 0 to 1e4 over its whole ladder and records the
  true error against the 256-bit reference, the method's own estimate, and whether it answered, refused,
  failed or returned a spurious eigenvalue: where each one works, where it stops and why, with the numbers.
";

/// Everything `verify` computed.
pub struct Verification {
    /// The convergence studies of the paper's problem, quantity-major, methods in
    /// [`MethodKind::ALL`]'s order.
    pub studies: Vec<ConvergenceStudy>,
    /// One study per [`work_quantities`].
    pub work: Vec<WorkPrecision>,
    /// The other three problems ([`super::neighbours`]).
    pub neighbours: Vec<super::neighbours::ProblemStudy>,
    /// The conditioning and pseudospectra charts.
    pub gallery: Gallery,
}

fn io(path: &Path, e: std::io::Error) -> Error {
    Error::io(path, e)
}

/// Counts finished computations for a progress callback shared between threads.
struct Ticker<F> {
    state: Mutex<(usize, F)>,
    total: usize,
}

impl<F: FnMut(usize, usize) + Send> Ticker<F> {
    fn tick(&self) {
        let mut state = self.state.lock().unwrap_or_else(|e| e.into_inner());
        state.0 += 1;
        let done = state.0;
        (state.1)(done, self.total);
    }
}

/// Runs every standard study; `progress(done, total)` after each computation.
///
/// The convergence studies, the neighbours and the gallery are independent and run in
/// parallel (every number is computed by the same calls as serially, with the dense
/// algebra single-threaded, so the report does not depend on it); the work-precision
/// studies run last and alone, so their timings have the cores to themselves.
pub fn run(progress: impl FnMut(usize, usize) + Send) -> Result<Verification> {
    let quantities = standard_quantities();
    let rungs: usize = quantities
        .iter()
        .flat_map(|&q| MethodKind::ALL.iter().map(move |&k| ladder(k, q).len()))
        .sum();
    let plans: Vec<_> = work_quantities().into_iter().map(|q| (q, work_plan(q))).collect();
    // The neighbours converge at most two quantities per problem.
    let neighbour_rungs: usize = MethodKind::ALL
        .iter()
        .map(|k| super::neighbours::ladder(*k).len())
        .sum::<usize>()
        * 2
        * 3;
    let plan_rows: usize = plans.iter().flat_map(|p| &p.1).map(|p| p.1.len()).sum();
    let ticker = Ticker {
        state: Mutex::new((0, progress)),
        total: rungs + plan_rows + neighbour_rungs,
    };
    let tick = || ticker.tick();
    let ((studies, references), (neighbours, gallery)) = rayon::join(
        || {
            rayon::join(
                || paper_studies(&quantities, &tick),
                // The work-precision references (the 256-bit eigenvalue at sigma = 1000
                // takes a while) are not timed: computed here, beside the rest.
                || plans.par_iter().map(|(q, _)| q.reference()).collect::<Result<Vec<_>>>(),
            )
        },
        || rayon::join(|| super::neighbours::run(&tick), crate::report::nonnormality::gallery),
    );
    let work = plans
        .iter()
        .zip(references?)
        .map(|((q, plan), r)| workprecision::run_against(Problem::PAPER, *q, r, plan, tick))
        .collect::<Result<Vec<_>>>()?;
    Ok(Verification {
        studies: studies?,
        work,
        neighbours: neighbours?,
        gallery: gallery?,
    })
}

/// The convergence studies of the paper's problem, quantity-major in
/// [`MethodKind::ALL`]'s order. One task per method and per [`Quantity::point`] (the
/// quantities read from one polish share a cache; the others could not share one).
fn paper_studies(quantities: &[Quantity], tick: &(dyn Fn() + Sync)) -> Result<Vec<ConvergenceStudy>> {
    let references = quantities
        .par_iter()
        .map(|q| q.reference())
        .collect::<Result<Vec<_>>>()?;
    let mut points: Vec<Point> = Vec::new();
    for q in quantities {
        if !points.contains(&q.point()) {
            points.push(q.point());
        }
    }
    let tasks: Vec<(MethodKind, Point)> = MethodKind::ALL
        .iter()
        .flat_map(|&k| points.iter().map(move |&p| (k, p)))
        .collect();
    let mut done = tasks
        .par_iter()
        .map(|&(kind, point)| {
            let mut cache = Cache::default();
            let mut out = Vec::new();
            for (i, (q, r)) in quantities.iter().zip(&references).enumerate() {
                if q.point() == point {
                    let study = converge(kind, *q, &ladder(kind, *q), Some(*r), &mut cache, TimeLimit::NONE, tick)?;
                    out.push(((i, kind_index(kind)), study));
                }
            }
            Ok(out)
        })
        .collect::<Result<Vec<_>>>()?
        .into_iter()
        .flatten()
        .collect::<Vec<_>>();
    done.sort_by_key(|d| d.0);
    Ok(done.into_iter().map(|d| d.1).collect())
}

/// Position of `kind` in [`MethodKind::ALL`].
fn kind_index(kind: MethodKind) -> usize {
    MethodKind::ALL.iter().position(|&k| k == kind).unwrap_or(usize::MAX)
}

/// First rung whose relative error is at most `target`.
fn first_below(study: &ConvergenceStudy, target: f64) -> Option<usize> {
    let r = study.reference?;
    study
        .rows
        .iter()
        .find(|row| row.error.is_some_and(|e| e <= target * r.abs()))
        .map(|row| row.n)
}

fn fmt_opt(x: Option<f64>, digits: usize) -> String {
    x.map_or("-".into(), |x| format!("{x:.digits$e}"))
}

/// Writes REPORT.md and the figures under `out`.
pub fn write(v: &Verification, out: &Path) -> Result<()> {
    let figures = out.join("figures");
    std::fs::create_dir_all(&figures).map_err(|e| io(&figures, e))?;
    let mut md = String::new();
    let _ = writeln!(md, "# Verification report\n");
    let _ = writeln!(
        md,
        "Generated by `follower verify`. Every method runs its default ladder on each quantity (on the \
         exceptional point fd2 and fd4 stop at N = 3200 and 1400, past their floors there); errors are \
         `|value - reference|` against the 256-bit references in `references.toml`. Everything above the \
         work-precision sections regenerates identically; timings depend on the machine.\n"
    );
    let _ = writeln!(md, "## Summary (sigma0)\n");
    let _ = writeln!(md, "| method | best error | at N | N for 1e-6 rel. | N for 1e-10 rel. | floor | floor from N | fitted order / rate |");
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
    for s in v.studies.iter().filter(|s| s.quantity == Quantity::Sigma0.to_string()) {
        let best = s
            .rows
            .iter()
            .filter_map(|r| r.error.map(|e| (e, r.n)))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let fit = match (s.fitted_order, s.rate) {
            (Some(p), _) => format!("order {p:.3}"),
            (_, Some(r)) => format!("rate {r:.3}"),
            _ => "-".into(),
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            method_label(&s.method, None),
            fmt_opt(best.map(|b| b.0), 2),
            best.map_or("-".into(), |b| b.1.to_string()),
            first_below(s, 1e-6).map_or("not reached".into(), |n| n.to_string()),
            first_below(s, 1e-10).map_or("not reached".into(), |n| n.to_string()),
            fmt_opt(s.floor, 2),
            s.floor_from.map_or("-".into(), |n| n.to_string()),
            fit
        );
    }
    let _ = writeln!(
        md,
        "\nFor shooting the rung N is the Newton tolerance 10^-N: Newton converges quadratically, so the error \
         drops to the rounding floor within a few rungs.\n"
    );
    let _ = writeln!(md, "{WHERE_METHODS_STOP}");
    let quantities: Vec<String> = {
        let mut q: Vec<String> = v.studies.iter().map(|s| s.quantity.clone()).collect();
        q.dedup();
        q
    };
    for q in &quantities {
        let group: Vec<&ConvergenceStudy> = v.studies.iter().filter(|s| &s.quantity == q).collect();
        let _ = writeln!(md, "## {q}\n");
        let file = q.replace('@', "-at-");
        let fd: Vec<&ConvergenceStudy> = group.iter().copied().filter(|s| s.method.starts_with("fd")).collect();
        // The textbook collocation beside the collocation built to beat it.
        let cheb: Vec<&ConvergenceStudy> = group
            .iter()
            .copied()
            .filter(|s| s.method == "cheb" || s.method == "textbook")
            .collect();
        for (suffix, title, set, what) in [
            ("fd", "fd", &fd, "log-log"),
            ("cheb", "cheb and the textbook approach", &cheb, "semi-log"),
        ] {
            let name = format!("{file}-{suffix}.svg");
            chart(&format!("{q}: {title}"), set).write(&figures.join(&name))?;
            let _ = writeln!(md, "![{q} {suffix} ({what})](figures/{name})\n");
        }
        for s in group {
            let _ = writeln!(md, "{}\n", s.to_markdown());
        }
    }
    md.push_str(&super::neighbours::to_markdown(&v.neighbours));
    let (_, conditioning) = v.gallery.write(&figures)?;
    md.push_str(&conditioning);
    // Work-precision: the only machine-dependent part.
    for w in &v.work {
        work_section(&mut md, w, &figures)?;
    }
    let report = out.join("REPORT.md");
    std::fs::write(&report, md).map_err(|e| io(&report, e))?;
    Ok(())
}

/// The work-precision section of `w` (machine-dependent), its chart written to `figures`.
fn work_section(md: &mut String, w: &WorkPrecision, figures: &Path) -> Result<()> {
    let file = format!("workprecision-{}.svg", w.quantity.replace('@', "-at-"));
    w.chart().write(&figures.join(&file))?;
    let _ = writeln!(md, "## Work-precision ({}) — machine-dependent\n", w.quantity);
    let _ = writeln!(
        md,
        "Machine: {}. Median wall time of one computation of {} (method construction included), repeated until \
         stable; spread = (p90 - p10)/median. For shoot, N is the Newton tolerance exponent (10^-N).\n",
        w.machine, w.quantity
    );
    let _ = writeln!(md, "![work-precision {}](figures/{file})\n", w.quantity);
    let _ = writeln!(
        md,
        "| method | N | error | seconds | spread | repeats |\n|---|---|---|---|---|---|"
    );
    for r in &w.rows {
        let _ = writeln!(
            md,
            "| {} | {} | {:.2e} | {:.2e} | {:.2} | {} |",
            method_label(&r.method, None),
            r.n.map_or("-".into(), |n| n.to_string()),
            r.error,
            r.seconds,
            r.spread,
            r.repeats
        );
    }
    if !w.notes.is_empty() {
        let _ = writeln!(md, "\nRungs without a value:\n");
        for note in &w.notes {
            let _ = writeln!(md, "- {note}");
        }
    }
    let _ = writeln!(
        md,
        "\nCheapest computation reaching a relative error on {}:\n",
        w.quantity
    );
    let _ = writeln!(
        md,
        "| method | 1e-6: N | seconds | 1e-10: N | seconds |\n|---|---|---|---|---|"
    );
    for kind in MethodKind::ALL {
        let cheapest = |target: f64| {
            w.rows
                .iter()
                .filter(|r| r.method == kind.name() && r.error <= target * w.reference.abs())
                .min_by(|a, b| a.seconds.total_cmp(&b.seconds))
                .map_or(("not reached".to_string(), "-".to_string()), |r| {
                    (r.n.map_or("-".into(), |n| n.to_string()), format!("{:.2e}", r.seconds))
                })
        };
        let (a, b) = (cheapest(1e-6), cheapest(1e-10));
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            method_label(kind.name(), None),
            a.0,
            a.1,
            b.0,
            b.1
        );
    }
    Ok(())
}
