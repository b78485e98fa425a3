//! `follower verify`: the standard studies, written to `verification/REPORT.md` with
//! charts under `verification/figures/`.
//!
//! Every method runs its default ladder on each standard quantity against the 256-bit
//! references. Everything in the report regenerates identically except the
//! work-precision section, whose timings depend on the machine (it is labelled).

use super::convergence::ConvergenceStudy;
use super::quantity::{Cache, Part, Quantity};
use super::workprecision::{self, WorkPrecision};
use super::{chart, converge, default_ladder};
use crate::budget::TimeLimit;
use crate::methods::MethodKind;
use crate::problem::{Error, Result};
use crate::report::table::method_label;
use std::fmt::Write as _;
use std::path::Path;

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

/// Work-precision plan: each method's ladder up to just past its floor.
pub fn work_plan() -> Vec<(MethodKind, Vec<usize>)> {
    vec![
        (MethodKind::Shoot, vec![3, 4, 6, 8, 10, 12, 14, 15]),
        (MethodKind::Cheb, vec![8, 10, 12, 14, 16, 20, 24, 32]),
        (MethodKind::Fd4, vec![16, 32, 64, 100, 200, 400, 800, 1400]),
        (MethodKind::Fd2, vec![50, 100, 200, 400, 800, 1600, 3200, 6400]),
        (MethodKind::Textbook, vec![8, 12, 16, 20, 22, 32, 64]),
    ]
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
    pub studies: Vec<ConvergenceStudy>,
    pub work: WorkPrecision,
    /// The other three problems ([`super::neighbours`]).
    pub neighbours: Vec<super::neighbours::ProblemStudy>,
}

fn io(path: &Path, e: std::io::Error) -> Error {
    Error::io(path, e)
}

/// Runs every standard study; `progress(done, total)` after each computation.
pub fn run(mut progress: impl FnMut(usize, usize)) -> Result<Verification> {
    let quantities = standard_quantities();
    let rungs: usize = MethodKind::ALL.iter().map(|k| default_ladder(*k).len()).sum::<usize>() * quantities.len();
    let plan = work_plan();
    // The neighbours converge at most two quantities per problem.
    let neighbour_rungs: usize = MethodKind::ALL
        .iter()
        .map(|k| super::neighbours::ladder(*k).len())
        .sum::<usize>()
        * 2
        * 3;
    let total = rungs + plan.iter().map(|p| p.1.len()).sum::<usize>() + neighbour_rungs;
    let mut done = 0;
    let mut cache = Cache::default();
    let mut studies = Vec::new();
    for q in &quantities {
        let reference = q.reference()?;
        for kind in MethodKind::ALL {
            let study = converge(
                kind,
                *q,
                &default_ladder(kind),
                Some(reference),
                &mut cache,
                TimeLimit::NONE,
                || {
                    done += 1;
                    progress(done, total);
                },
            )?;
            studies.push(study);
        }
    }
    let neighbours = super::neighbours::run(|| {
        done += 1;
        progress(done, total);
    })?;
    let work = workprecision::run(Quantity::Sigma0, &plan, || {
        done += 1;
        progress(done, total);
    })?;
    Ok(Verification {
        studies,
        work,
        neighbours,
    })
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
        "Generated by `follower verify`. Every method runs its default ladder on each quantity; errors are \
         `|value - reference|` against the 256-bit references in `references.toml`. Everything above the \
         work-precision section regenerates identically; timings depend on the machine.\n"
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
    let (_, conditioning) = crate::report::nonnormality::write_gallery(&figures)?;
    md.push_str(&conditioning);
    // Work-precision: the only machine-dependent part.
    let w = &v.work;
    let _ = writeln!(md, "## Work-precision ({}) — machine-dependent\n", w.quantity);
    let _ = writeln!(
        md,
        "Machine: {}. Median wall time of one computation of {} (method construction included), repeated until \
         stable; spread = (p90 - p10)/median. For shoot, N is the Newton tolerance exponent (10^-N).\n",
        w.machine, w.quantity
    );
    let _ = writeln!(md, "![work-precision](figures/workprecision-{}.svg)\n", w.quantity);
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
    w.chart()
        .write(&figures.join(format!("workprecision-{}.svg", w.quantity)))?;
    let report = out.join("REPORT.md");
    std::fs::write(&report, md).map_err(|e| io(&report, e))?;
    Ok(())
}
