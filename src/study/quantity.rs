//! The quantities a study measures, how each method computes them, and their
//! reference values.
//!
//! Critical-point quantities are polished from the paper's printed values (37.7,
//! 191 for the Hopf point; 174.6 for the second crossing; 20.05 for Beck's
//! exceptional point): the seed only selects which root a method's Newton finds.
//! References come from the 256-bit characteristic equation
//! (verification/references.toml), or, for an eigenvalue at a given sigma, from the
//! same equation solved on demand.

use crate::critical::{polish_exceptional, polish_hopf, ExceptionalPoint, HopfPoint, EXCEPTIONAL_SEEDS, HOPF_SEEDS};
use crate::methods::shooting::{Shooting, ShootingOptions};
use crate::methods::{Method, MethodKind};
use crate::problem::{validate_sigma, Error, Problem, Result};
use crate::reference::{self, ReferenceOptions};
use num_complex::Complex64 as C64;
use serde::Serialize;
use std::collections::HashMap;
use std::fmt;
use std::str::FromStr;

/// Real or imaginary part of a complex eigenvalue.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Part {
    /// `Re eta` (the growth rate).
    Re,
    /// `Im eta` (the angular frequency).
    Im,
}

/// A measurable number.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Quantity {
    /// The Hopf point's follower force (paper: ~ 37.7).
    Sigma0,
    /// The Hopf frequency (paper: ~ 191).
    Omega0,
    /// The second crossing (paper: 174.6).
    SecondCrossing,
    /// `a = Re d eta/d sigma` at the Hopf point.
    A,
    /// `b = Im d eta/d sigma` at the Hopf point.
    B,
    /// Beck's exceptional point (sigma ~ 20.05).
    Exceptional,
    /// A part of the `k`-th eigenvalue (1-based, leading first) at a given sigma.
    Eigenvalue {
        /// Index in the spectrum, 1-based, leading (largest `Re eta`) first.
        k: usize,
        /// The follower force the eigenvalue is taken at.
        sigma: f64,
        /// Which part of `eta` is measured.
        part: Part,
    },
}

impl Quantity {
    /// The quantities of the standard studies (`follower verify`).
    pub const STANDARD: [Quantity; 6] = [
        Quantity::Sigma0,
        Quantity::Omega0,
        Quantity::SecondCrossing,
        Quantity::A,
        Quantity::B,
        Quantity::Exceptional,
    ];

    /// Validates an eigenvalue quantity's parameters.
    pub fn eigenvalue(k: usize, sigma: f64, part: Part) -> Result<Quantity> {
        validate_sigma(sigma)?;
        if k == 0 || k > 20 {
            return Err(Error::InvalidParameter {
                name: "k",
                value: k as f64,
                reason: "eigenvalue index must lie in 1..=20".into(),
            });
        }
        Ok(Quantity::Eigenvalue { k, sigma, part })
    }

    /// The method's value of this quantity.
    pub fn compute(&self, method: &dyn Method) -> Result<f64> {
        Ok(self.extract(&self.solve(method)?))
    }

    /// What this quantity is read from: one polished point or one eigenvalue, shared
    /// by the quantities with the same [`Point`] (sigma0, omega0, a and b are one Hopf
    /// polish; the two parts of an eigenvalue are one spectrum).
    pub fn point(&self) -> Point {
        match *self {
            Quantity::Sigma0 | Quantity::Omega0 | Quantity::A | Quantity::B => Point::FirstHopf,
            Quantity::SecondCrossing => Point::SecondHopf,
            Quantity::Exceptional => Point::Exceptional,
            Quantity::Eigenvalue { k, sigma, .. } => Point::Eigenvalue {
                k,
                sigma_bits: sigma.to_bits(),
            },
        }
    }

    /// The method's [`Point`] of this quantity (the Hopf / exceptional point polished
    /// from its seed, or the eigenvalue).
    pub fn solve(&self, method: &dyn Method) -> Result<Polished> {
        let problem = method.problem();
        let seeds = || CriticalSeeds::of(problem);
        match self.point() {
            Point::FirstHopf | Point::SecondHopf => {
                let i = usize::from(self.point() == Point::SecondHopf);
                let (s, w) = seeds()?.hopf(problem, i)?;
                polish_hopf(method, s, w).map(Polished::Hopf)
            }
            Point::Exceptional => {
                let (sigma, eta) = seeds()?.exceptional(problem)?;
                let w = 0.5;
                polish_exceptional(method, (sigma - w, sigma + w), eta, 4).map(Polished::Exceptional)
            }
            Point::Eigenvalue { k, sigma_bits } => {
                let count = if problem.has_rigid_mode() { k + 1 } else { k };
                let eta = non_rigid(&method.spectrum(f64::from_bits(sigma_bits), count)?, k)?;
                Ok(Polished::Eigenvalue(eta))
            }
        }
    }

    /// This quantity's number in `point` (which must be of [`Quantity::point`]'s kind).
    fn extract(&self, point: &Polished) -> f64 {
        match (*self, point) {
            (Quantity::Sigma0 | Quantity::SecondCrossing, Polished::Hopf(h)) => h.sigma,
            (Quantity::Omega0, Polished::Hopf(h)) => h.omega,
            (Quantity::A, Polished::Hopf(h)) => h.deta_dsigma.re,
            (Quantity::B, Polished::Hopf(h)) => h.deta_dsigma.im,
            (Quantity::Exceptional, Polished::Exceptional(e)) => e.sigma,
            (Quantity::Eigenvalue { part: Part::Re, .. }, Polished::Eigenvalue(eta)) => eta.re,
            (Quantity::Eigenvalue { part: Part::Im, .. }, Polished::Eigenvalue(eta)) => eta.im,
            (q, p) => unreachable!("{q} is not read from {p:?}"),
        }
    }

    /// The 256-bit reference value of `problem`'s quantity.
    pub fn reference_for(&self, problem: Problem) -> Result<f64> {
        if problem.is_paper() {
            return self.reference();
        }
        let opts = ReferenceOptions::default();
        let seeds = CriticalSeeds::of(problem)?;
        let hopf = |i: usize| -> Result<reference::HopfReference> {
            let (s, w) = seeds.hopf(problem, i)?;
            reference::hopf_for(problem, s, w, &opts)
        };
        Ok(match *self {
            Quantity::Sigma0 => hopf(0)?.sigma.approx,
            Quantity::Omega0 => hopf(0)?.omega.approx,
            Quantity::A => hopf(0)?.a.approx,
            Quantity::B => hopf(0)?.b.approx,
            Quantity::SecondCrossing => hopf(1)?.sigma.approx,
            Quantity::Exceptional => {
                let (s, e) = seeds.exceptional(problem)?;
                reference::exceptional_for(problem, s, e, &opts)?.sigma.approx
            }
            Quantity::Eigenvalue { k, sigma, part } => {
                let count = if problem.has_rigid_mode() { k + 1 } else { k };
                let seed = non_rigid(&Shooting::for_problem(problem)?.spectrum(sigma, count)?, k)?;
                let r = reference::eigenvalue_for(problem, sigma, seed, &opts)?;
                match part {
                    Part::Re => r.re.approx,
                    Part::Im => r.im.approx,
                }
            }
        })
    }

    /// The 256-bit reference value (the paper's problem).
    pub fn reference(&self) -> Result<f64> {
        let refs = reference::embedded()?;
        let hopf = |i: usize| {
            refs.hopf
                .get(i)
                .ok_or_else(|| Error::data("references.toml", format!("no Hopf point {}", i + 1)))
        };
        Ok(match *self {
            Quantity::Sigma0 => hopf(0)?.sigma.approx,
            Quantity::Omega0 => hopf(0)?.omega.approx,
            Quantity::SecondCrossing => hopf(1)?.sigma.approx,
            Quantity::A => hopf(0)?.a.approx,
            Quantity::B => hopf(0)?.b.approx,
            Quantity::Exceptional => {
                refs.exceptional
                    .first()
                    .ok_or_else(|| Error::data("references.toml", "no exceptional point"))?
                    .sigma
                    .approx
            }
            Quantity::Eigenvalue { k, sigma, part } => {
                let seed = Shooting::default().spectrum(sigma, k)?.eigenvalues[k - 1];
                let r = reference::eigenvalue(sigma, seed, &ReferenceOptions::default())?;
                match part {
                    Part::Re => r.re.approx,
                    Part::Im => r.im.approx,
                }
            }
        })
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Quantity::Sigma0 => f.write_str("sigma0"),
            Quantity::Omega0 => f.write_str("omega0"),
            Quantity::SecondCrossing => f.write_str("second-crossing"),
            Quantity::A => f.write_str("a"),
            Quantity::B => f.write_str("b"),
            Quantity::Exceptional => f.write_str("exceptional"),
            Quantity::Eigenvalue { k, sigma, part } => {
                let p = match part {
                    Part::Re => "re",
                    Part::Im => "im",
                };
                write!(f, "eigenvalue-{k}-{p}@{sigma}")
            }
        }
    }
}

impl FromStr for Quantity {
    type Err = String;
    /// `sigma0`, `omega0`, `second-crossing`, `a`, `b`, `exceptional`, or
    /// `eigenvalue-K-re@SIGMA` / `eigenvalue-K-im@SIGMA`.
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "sigma0" => Ok(Quantity::Sigma0),
            "omega0" => Ok(Quantity::Omega0),
            "second-crossing" | "sigma1" => Ok(Quantity::SecondCrossing),
            "a" => Ok(Quantity::A),
            "b" => Ok(Quantity::B),
            "exceptional" => Ok(Quantity::Exceptional),
            other => {
                let bad = || {
                    format!(
                        "unknown quantity '{other}' (expected sigma0, omega0, second-crossing, a, b, exceptional, \
                         or eigenvalue-K-re@SIGMA / eigenvalue-K-im@SIGMA)"
                    )
                };
                let rest = other.strip_prefix("eigenvalue-").ok_or_else(bad)?;
                let (head, sigma) = rest.split_once('@').ok_or_else(bad)?;
                let (k, part) = head.split_once('-').ok_or_else(bad)?;
                let k: usize = k.parse().map_err(|_| bad())?;
                let part = match part {
                    "re" => Part::Re,
                    "im" => Part::Im,
                    _ => return Err(bad()),
                };
                let sigma: f64 = sigma.parse().map_err(|_| bad())?;
                // Said in the terms of the string the user typed (clap quotes it).
                Quantity::eigenvalue(k, sigma, part).map_err(|e| match e {
                    Error::InvalidParameter {
                        name: "sigma", reason, ..
                    } => format!("the force SIGMA after '@' {reason}"),
                    Error::InvalidParameter { name: "k", reason, .. } => format!("K = {k}: {reason}"),
                    e => e.to_string(),
                })
            }
        }
    }
}

/// The `k`-th (1-based) listed eigenvalue after a pinned base's rigid mode is passed
/// over (it is exactly 0 and converges trivially).
fn non_rigid(spectrum: &crate::spectrum::Spectrum, k: usize) -> Result<C64> {
    let rigid = spectrum.rigid_mode();
    spectrum
        .eigenvalues
        .iter()
        .enumerate()
        .filter(|(i, _)| Some(*i) != rigid)
        .map(|(_, z)| *z)
        .nth(k - 1)
        .ok_or(Error::TooManyEigenvalues {
            method: "the quantity's method",
            requested: k + 1,
            available: spectrum.eigenvalues.len(),
        })
}

/// Where a problem's critical-point quantities are polished from: the paper's printed
/// values for the paper's problem, the points of a `cheb` scan otherwise
/// ([`crate::critical::scanned_seeds`]).
struct CriticalSeeds {
    hopf: Vec<(f64, f64)>,
    exceptional: Vec<(f64, f64)>,
}

impl CriticalSeeds {
    fn of(problem: Problem) -> Result<CriticalSeeds> {
        if problem.is_paper() {
            return Ok(CriticalSeeds {
                hopf: HOPF_SEEDS.to_vec(),
                exceptional: EXCEPTIONAL_SEEDS.to_vec(),
            });
        }
        let c = crate::critical::scanned_seeds(problem)?;
        Ok(CriticalSeeds {
            hopf: c.hopf.iter().map(|h| (h.sigma, h.omega)).collect(),
            exceptional: c.exceptional.iter().map(|e| (e.sigma, e.eta)).collect(),
        })
    }

    fn hopf(&self, problem: Problem, i: usize) -> Result<(f64, f64)> {
        self.hopf.get(i).copied().ok_or_else(|| Error::InvalidText {
            name: "quantity",
            value: if i == 0 { "sigma0" } else { "second-crossing" }.into(),
            reason: format!(
                "the {problem} problem has no {}Hopf point in [0, 200]",
                if i == 0 { "" } else { "second " }
            ),
        })
    }

    fn exceptional(&self, problem: Problem) -> Result<(f64, f64)> {
        self.exceptional.first().copied().ok_or_else(|| Error::InvalidText {
            name: "quantity",
            value: "exceptional".into(),
            reason: format!("the {problem} problem has no exceptional point in [0, 200]"),
        })
    }
}

/// What a quantity is read from ([`Quantity::point`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Point {
    /// The Hopf point polished from the first seed (sigma0, omega0, a, b).
    FirstHopf,
    /// The second Hopf point (the second crossing).
    SecondHopf,
    /// Beck's exceptional point.
    Exceptional,
    /// The `k`-th eigenvalue at the force whose bits are `sigma_bits`.
    Eigenvalue {
        /// Index in the spectrum, 1-based, leading first.
        k: usize,
        /// `sigma.to_bits()`, so that the point can be hashed.
        sigma_bits: u64,
    },
}

/// A method's [`Point`], as cached.
#[derive(Debug, Clone, Copy)]
pub enum Polished {
    /// A polished Hopf point ([`Point::FirstHopf`], [`Point::SecondHopf`]).
    Hopf(HopfPoint),
    /// A polished exceptional point ([`Point::Exceptional`]).
    Exceptional(ExceptionalPoint),
    /// An eigenvalue `eta` at a given sigma ([`Point::Eigenvalue`]).
    Eigenvalue(C64),
}

/// Shares one polish (or one spectrum) per (method, rung, point) between the
/// quantities derived from it; the method is built only when a point is not cached.
#[derive(Default)]
pub struct Cache {
    /// The operator every method of this cache is built for.
    problem: Problem,
    /// Failures too: a polish that did not converge (textbook past its optimum) is
    /// not repeated for each quantity derived from it.
    points: HashMap<(MethodKind, usize, Point), Result<Polished>>,
}

impl Cache {
    /// An empty cache for `problem`'s methods (`Cache::default()` is the paper's).
    pub fn for_problem(problem: Problem) -> Cache {
        Cache {
            problem,
            points: HashMap::new(),
        }
    }

    /// The problem of this cache.
    pub fn problem(&self) -> Problem {
        self.problem
    }

    /// The value of `quantity` for `kind` at rung `n`.
    pub fn value(&mut self, kind: MethodKind, n: usize, quantity: Quantity) -> Result<f64> {
        let key = (kind, n, quantity.point());
        if let Some(p) = self.points.get(&key) {
            return p.clone().map(|p| quantity.extract(&p));
        }
        // A rung the method cannot build is not cached (it is bad input, reported as such).
        let method = method_at_for(self.problem, kind, n)?;
        let p = quantity.solve(method.as_ref());
        self.points.insert(key, p.clone());
        p.map(|p| quantity.extract(&p))
    }
}

/// A method at rung `n` of a ladder. For shooting the rung is the Newton tolerance
/// `10^-n` (its only accuracy knob); for the others the resolution.
pub fn method_at(kind: MethodKind, n: usize) -> Result<Box<dyn Method>> {
    method_at_for(Problem::PAPER, kind, n)
}

/// [`method_at`] for `problem`.
pub fn method_at_for(problem: Problem, kind: MethodKind, n: usize) -> Result<Box<dyn Method>> {
    match kind {
        MethodKind::Shoot => {
            let refuse = || Error::InvalidText {
                name: "ladder",
                value: n.to_string(),
                reason: format!(
                    "shooting's rungs are Newton tolerance exponents (10^-{n}); each must lie in [3, 16] \
                     (below 1e-16 is below double rounding: the Newton cannot meet it)"
                ),
            };
            if n > 16 {
                return Err(refuse());
            }
            let tolerance = 10f64.powi(-(n as i32));
            let shooting = Shooting::new(ShootingOptions::default().with_tolerance(tolerance)).map_err(|_| refuse())?;
            // The options are the rung; the problem is checked by `for_problem`.
            let for_problem = Shooting::for_problem(problem)?;
            Ok(Box::new(Shooting {
                problem,
                options: shooting.options,
                ..for_problem
            }))
        }
        _ => kind.build_for(problem, Some(n), crate::budget::TimeLimit::DEFAULT),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantity_names_round_trip() {
        for q in Quantity::STANDARD {
            assert_eq!(q.to_string().parse::<Quantity>().unwrap(), q);
        }
        let e: Quantity = "eigenvalue-2-im@40".parse().unwrap();
        assert_eq!(
            e,
            Quantity::Eigenvalue {
                k: 2,
                sigma: 40.0,
                part: Part::Im
            }
        );
        assert!("eigenvalue-0-re@40".parse::<Quantity>().is_err());
        assert!("eigenvalue-1-re@nan".parse::<Quantity>().is_err());
        assert!("magic".parse::<Quantity>().is_err());
    }
}
