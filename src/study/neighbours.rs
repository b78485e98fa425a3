//! The filament's neighbours: every method on each of the four problems
//! ([`Problem::ALL`]), cross-validated and converged against the 256-bit reference of
//! the same problem, for the "other problems" section of verification/REPORT.md.
//!
//! Per problem:
//! - the critical points on [0, 200] (Hopf points, exceptional points, real crossings)
//!   by `shoot` and `cheb` scans and by `fd4` polished from cheb's points (a scan of
//!   its own at N = 400 costs seconds and finds the same events), each with its own
//!   error estimate, and their spread between the methods;
//! - convergence studies of every method on two quantities: the first Hopf point
//!   (`sigma0`, where the problem has one) and the real part of the leading eigenvalue
//!   at `sigma = 50` (the rigid mode of a pinned base passed over), on shortened
//!   ladders that still reach each method's floor.

use super::convergence::ConvergenceStudy;
use super::quantity::{Cache, Part, Quantity};
use super::{converge, default_ladder};
use crate::budget::TimeLimit;
use crate::critical::{estimate_errors, find_critical, polish_from, scanned_seeds, CriticalPoints, ScanOptions};
use crate::methods::MethodKind;
use crate::problem::{Problem, Result};
use crate::report::table::method_label;
use rayon::prelude::*;
use std::fmt::Write;

/// The force at which the leading eigenvalue is converged.
pub const EIGENVALUE_SIGMA: f64 = 50.0;

/// Rungs of each method on the neighbours (the default ladder up to its floor: the
/// dearest rungs, fd2 past 3200 and fd4 past 1400, add seconds and no new fact).
pub fn ladder(kind: MethodKind) -> Vec<usize> {
    let top = match kind {
        MethodKind::Fd2 => 3200,
        MethodKind::Fd4 => 1400,
        MethodKind::Cheb => 64,
        MethodKind::Textbook => 48,
        MethodKind::Shoot => 15,
    };
    default_ladder(kind).into_iter().filter(|&n| n <= top).collect()
}

/// One problem's critical points by each method and its convergence studies.
pub struct ProblemStudy {
    /// The base and load studied.
    pub problem: Problem,
    /// Its critical points on `[0, 200]` by shoot, cheb and fd4, in that order
    /// ([`critical_points`]).
    pub critical: Vec<CriticalPoints>,
    /// The convergence studies of its [`quantities`], quantity-major, methods in
    /// [`MethodKind::ALL`]'s order.
    pub studies: Vec<ConvergenceStudy>,
}

/// The critical points of `problem` by shoot, cheb, and fd4 polished from cheb's.
/// Shooting's scan runs beside cheb's (and fd4's polish from it); cheb's scan is
/// [`scanned_seeds`], the one the problem's quantities are polished from, so it runs once.
pub fn critical_points(problem: Problem) -> Result<Vec<CriticalPoints>> {
    let (shoot, rest) = rayon::join(
        || -> Result<CriticalPoints> {
            let method = MethodKind::Shoot.build_for(problem, None, TimeLimit::DEFAULT)?;
            let mut points = find_critical(method.as_ref(), &ScanOptions::default())?;
            estimate_errors(method.as_ref(), &mut points)?;
            Ok(points)
        },
        || -> Result<[CriticalPoints; 2]> {
            let method = MethodKind::Cheb.build_for(problem, None, TimeLimit::DEFAULT)?;
            let mut cheb = scanned_seeds(problem)?;
            estimate_errors(method.as_ref(), &mut cheb)?;
            let fd4 = MethodKind::Fd4.build_for(problem, None, TimeLimit::DEFAULT)?;
            let mut points = polish_from(fd4.as_ref(), &cheb)?;
            estimate_errors(fd4.as_ref(), &mut points)?;
            Ok([cheb, points])
        },
    );
    let [cheb, fd4] = rest?;
    Ok(vec![shoot?, cheb, fd4])
}

/// The quantities converged on `problem` (sigma0 only where it has a Hopf point).
pub fn quantities(critical: &[CriticalPoints]) -> Vec<Quantity> {
    let mut q = Vec::new();
    if critical.first().is_some_and(|c| !c.hopf.is_empty()) {
        q.push(Quantity::Sigma0);
    }
    q.push(Quantity::Eigenvalue {
        k: 1,
        sigma: EIGENVALUE_SIGMA,
        part: Part::Re,
    });
    q
}

/// The study of every problem but the paper's (whose studies are the report's main
/// part), the problems in parallel; `progress()` after each rung.
pub fn run(progress: &(dyn Fn() + Sync)) -> Result<Vec<ProblemStudy>> {
    Problem::ALL[1..]
        .par_iter()
        .map(|&problem| study(problem, progress))
        .collect()
}

/// One problem's critical points and its convergence studies (quantity-major, methods
/// in [`MethodKind::ALL`]'s order), each method's ladders in parallel with its own cache
/// (the cache is keyed by method, so no polish is lost by splitting it).
fn study(problem: Problem, progress: &(dyn Fn() + Sync)) -> Result<ProblemStudy> {
    let critical = critical_points(problem)?;
    let qs = quantities(&critical);
    let references = qs
        .par_iter()
        .map(|q| q.reference_for(problem))
        .collect::<Result<Vec<_>>>()?;
    let per_kind = MethodKind::ALL
        .par_iter()
        .map(|&kind| {
            let mut cache = Cache::for_problem(problem);
            qs.iter()
                .zip(&references)
                .map(|(&q, &r)| converge(kind, q, &ladder(kind), Some(r), &mut cache, TimeLimit::NONE, progress))
                .collect::<Result<Vec<_>>>()
        })
        .collect::<Result<Vec<_>>>()?;
    let studies = (0..qs.len())
        .flat_map(|i| per_kind.iter().map(move |s| s[i].clone()))
        .collect();
    Ok(ProblemStudy {
        problem,
        critical,
        studies,
    })
}

fn err(x: Option<f64>) -> String {
    x.map_or("-".into(), |e| format!("{e:.1e}"))
}

/// The section of REPORT.md.
pub fn to_markdown(studies: &[ProblemStudy]) -> String {
    let mut md = String::from("## The filament's neighbours: pinned base, distributed load\n\n");
    md.push_str(
        "The same methods on the other three problems (`--base pinned`, `--load distributed`): critical points on \
         [0, 200] by each method with its own error estimate (fd4 polished from cheb's points), and the convergence \
         of every method against the 256-bit reference of the same problem. A pinned base's rigid rotation \
         (eta = 0 at every sigma) is listed by every method and left out of the search and of the quantities.\n\n",
    );
    for p in studies {
        let _ = writeln!(md, "### {}\n", p.problem);
        let _ = writeln!(
            md,
            "| method | kind | sigma | error est. | value | error est. |\n|---|---|---|---|---|---|"
        );
        for c in &p.critical {
            let label = method_label(&c.method, c.n);
            for h in &c.hopf {
                let _ = writeln!(
                    md,
                    "| {label} | Hopf (omega) | {:.12} | {} | {:.10} | {} |",
                    h.sigma,
                    err(h.sigma_error),
                    h.omega,
                    err(h.omega_error)
                );
            }
            for e in &c.exceptional {
                let _ = writeln!(
                    md,
                    "| {label} | exceptional (eta) | {:.12} | {} | {:.10} | {} |",
                    e.sigma,
                    err(e.sigma_error),
                    e.eta,
                    err(e.eta_error)
                );
            }
            for r in &c.real_crossings {
                let _ = writeln!(
                    md,
                    "| {label} | real crossing (d eta/d sigma) | {:.12} | {} | {:.8} | - |",
                    r.sigma,
                    err(r.sigma_error),
                    r.deta_dsigma
                );
            }
        }
        let _ = writeln!(
            md,
            "\n| quantity | method | best error | at N | floor | floor from N | fitted order / rate |\n|---|---|---|---|---|---|---|"
        );
        for s in &p.studies {
            let best = s
                .rows
                .iter()
                .filter_map(|r| r.error.map(|e| (e, r.n)))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            let fit = match (s.fitted_order, s.rate) {
                (Some(o), _) => format!("order {o:.2}"),
                (_, Some(r)) => format!("rate {r:.3}"),
                _ => "-".into(),
            };
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {} | {fit} |",
                s.quantity,
                method_label(&s.method, None),
                err(best.map(|b| b.0)),
                best.map_or("-".into(), |b| b.1.to_string()),
                err(s.floor),
                s.floor_from.map_or("-".into(), |n| n.to_string()),
            );
        }
        md.push('\n');
    }
    md
}
