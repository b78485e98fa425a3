//! The critical-point scan by tracking: the leading eigenvalues followed from one grid
//! point to the next by banded shift-invert steps, instead of a fresh certified
//! spectrum per point ([`Method::scan`]).
//!
//! Each tracked eigenvalue (upper member of its pair) is predicted at the next point,
//! `eta + h eta'` (`eta' = u^T A_1 v / u^T v`), and converged there by two-sided
//! inverse iteration with a band LU of `A(sigma) - pred I` from its previous vectors
//! (two or three steps): in real arithmetic for a real value (most of them below
//! sigma = 200: the matrix and the shift are real, and so are the vectors), complex
//! for a pair. Nothing is seeded from another method: every value
//! is fd's own, from fd's own certified spectrum at the first point.
//!
//! Completeness (each list must be the `count` leading values that
//! [`Method::spectrum`] returns) is guarded: [`TRACK_EXTRA`] more values than `count`
//! are followed, and a full certified spectrum is taken instead at a point where a
//! step fails to converge, a value leaves its prediction's neighbourhood, two values
//! meet or one changes between real and complex (an exceptional point), or the
//! values beyond the `count`-th would no longer guard the window; and every
//! [`RECERTIFY_EVERY`] points regardless, where the tracked list is compared with the
//! certified one and, if they differ, the points since the last certified one are
//! recomputed by full spectra. The re-certification first holds the tracked values
//! against the certified set before its polish (the same Krylov–Schur values and
//! energy-bound certificate, without the sparse polish that costs as much again), and
//! keeps tracking where they agree to the unpolished values' rounding; the polished
//! spectrum decides otherwise. The counts are in [`ScanStats`].
//!
//! The tracked values of one step, the starts from a certified spectrum, and a
//! re-certification's Krylov–Schur set beside the steps up to the next
//! re-certification run on the cores (rayon): each is computed as it would be alone
//! and the results are judged in the sequential order, so the output is the same with
//! any number of threads (`RAYON_NUM_THREADS=1` and the default give the same bytes).
//! The steps ahead are what the loop would compute where the set agrees (the tracks go
//! on from the re-certified point); where it does not, they are dropped. The set
//! (sequential, ~30 ms at fd2 N = 6400, ~7 ms at fd4 N = 1400) was joined with one
//! step (~5 and ~1.5 ms on two cores), leaving a core idle for the difference at
//! each re-certification; beside up to 20 steps it is hidden. Its Krylov–Schur
//! operator is the band LU ([`super::KrylovLu`]): these Ritz values only decide which
//! values are leading, never polished or listed.

use super::band_lu::Scalar;
use super::{FiniteDifference, Found, KrylovLu, Steps};
use crate::budget::Progress;
use crate::methods::Method;
use crate::problem::{Error, Result};
use crate::spectrum::{close_under_conjugation, is_real, Spectrum};
use num_complex::Complex64 as C64;
use rayon::prelude::*;
use std::collections::VecDeque;

/// Values followed beyond the `count` a scan asks for: the guard band of the window.
pub const TRACK_EXTRA: usize = 4;
/// Grid points between two certified spectra.
pub const RECERTIFY_EVERY: usize = 20;
/// Inverse-iteration steps a tracking step may take before it counts as failed, and
/// the step from which a stagnated one is converged: the third, since from the
/// previous point's vectors the second step is usually already at the rounding
/// level (~1e-14 relative, not always below the `1e-14` test), so the third step's
/// change is the noise itself (the fourth, a polish's rule, cost ~25% more steps).
const TRACK_STEPS: Steps = Steps {
    max: 8,
    stagnation_from: 3,
};

/// How a tracked scan went: points solved by tracking, by a full spectrum after a
/// guard fired, by the periodic re-certification, and re-certifications that found
/// the tracked list wrong (and recomputed the points since the previous one).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ScanStats {
    /// Points whose values came from tracking alone.
    pub tracked: usize,
    /// Points where a guard fired and a full certified spectrum replaced tracking.
    pub fallbacks: usize,
    /// Periodic re-certifications by a full spectrum.
    pub recertified: usize,
    /// Re-certifications that found the tracked list wrong.
    pub misses: usize,
    /// Inverse-iteration steps of the tracked points, all values together.
    pub iterations: usize,
    /// Re-certifications settled by the unpolished certified set (the rest by the
    /// polished spectrum).
    pub recertified_unpolished: usize,
}

/// How near, in units of `eps ||A||_inf`, a tracked value must lie to an unpolished
/// certified one to be taken as the same eigenvalue (40 times the largest distance
/// measured between the unpolished and the polished values).
const KRYLOV_AGREEMENT: f64 = 10.0;

/// The right and transposed-left vectors of a followed eigenvalue: real for a real
/// one (a real shift keeps `A - gI` real, so its LU and solves are real arithmetic,
/// about a quarter of the complex work), complex for the upper member of a pair.
#[derive(Debug, Clone)]
enum Vectors {
    Real(Vec<f64>, Vec<f64>),
    Complex(Vec<C64>, Vec<C64>),
    /// Not kept: a step ahead's point before the last (`steps_ahead`), whose tracks
    /// only list their values; a step from it fails (then a full spectrum is taken).
    Dropped,
}

/// One followed eigenvalue with its right and transposed-left vectors.
#[derive(Debug, Clone)]
struct Track {
    eta: C64,
    slope: C64,
    vectors: Vectors,
    /// `(sigma, eta, slope)` at the previous point, if tracked there too.
    before: Option<(f64, C64, C64)>,
}

impl Track {
    /// The linear prediction `eta + h eta'` at `to` (the guards' reference).
    fn linear(&self, from: f64, to: f64) -> C64 {
        self.eta + self.slope * (to - from)
    }

    /// The cubic Hermite extrapolation through `(eta, eta')` here and at the previous
    /// point, `eta + eta' x + c2 x² + c3 x³` (`x = to - from`), error `O(h⁴)` against
    /// the linear `O(h²)`: the shift of the next LU, so that its inverse iteration
    /// starts nearer the value and converges in fewer steps.
    fn cubic(&self, from: f64, to: f64) -> Option<C64> {
        let (s0, f0, d0) = self.before?;
        let big_h = from - s0;
        if big_h == 0.0 {
            return None;
        }
        // p(-H) = f0 and p'(-H) = d0 give c2 H² - c3 H³ = a, -2 c2 H + 3 c3 H² = b.
        let a = f0 - self.eta + self.slope * big_h;
        let b = d0 - self.slope;
        let c3 = (b + a * (2.0 / big_h)) / (big_h * big_h);
        let c2 = a / (big_h * big_h) + c3 * big_h;
        let x = to - from;
        Some(self.eta + x * (self.slope + x * (c2 + x * c3)))
    }
}

/// One track after its step: the converged track, the inverse-iteration steps it
/// took, and whether the guards keep it.
struct Moved {
    track: Track,
    iterations: usize,
    kept: bool,
}

impl FiniteDifference {
    /// [`Method::scan`] by tracking, with the statistics of its guards.
    pub fn tracked_scan(
        &self,
        sigmas: &[f64],
        count: usize,
        progress: &dyn Progress,
    ) -> Result<(Vec<Vec<C64>>, ScanStats)> {
        let watch = count + TRACK_EXTRA;
        let mut stats = ScanStats::default();
        let mut out: Vec<Vec<C64>> = Vec::with_capacity(sigmas.len());
        let mut tracks: Option<Vec<Track>> = None;
        // The steps computed beside the last re-certification, for the points after
        // it: `(inverse-iteration steps, the moved tracks or None where a guard fired)`.
        let mut ahead: VecDeque<(usize, Option<Vec<Track>>)> = VecDeque::new();
        let mut certified_at = 0;
        for (k, &sigma) in sigmas.iter().enumerate() {
            let due = k > 0 && k - certified_at >= RECERTIFY_EVERY;
            // Every branch below replaces the tracks: the step may consume them.
            // At a re-certification the certified set (Krylov–Schur, one core) is
            // computed beside the steps up to the next one (the tracks, the other
            // cores, `steps_ahead`): independent, so each as alone; the set is
            // consulted, as before, only where the step succeeded, and the steps ahead
            // are used only where tracking goes on from this point's tracks, as it
            // would have computed them.
            let (stepped, certified) = match (ahead.pop_front(), tracks.take(), k) {
                (Some((taken, stepped)), _, _) => {
                    stats.iterations += taken;
                    (stepped, None)
                }
                (None, Some(t), k) if k > 0 && due => {
                    let until = (k + RECERTIFY_EVERY).min(sigmas.len());
                    let (chain, certified) = rayon::join(
                        || self.steps_ahead(t, sigmas, k..until, watch),
                        || self.certified_values(sigma, watch, KrylovLu::Band),
                    );
                    ahead = chain.into();
                    let (taken, stepped) = ahead.pop_front().expect("a step at the re-certified point");
                    stats.iterations += taken;
                    (stepped, Some(certified))
                }
                (None, Some(t), k) if k > 0 => {
                    let mut taken = 0;
                    let stepped = self.step(t, sigmas[k - 1], sigma, watch, &mut taken).ok().flatten();
                    stats.iterations += taken;
                    (stepped, None)
                }
                _ => (None, None),
            };
            let values = match stepped {
                Some(next) if !due => {
                    stats.tracked += 1;
                    let values = self.listed(sigma, &next, count);
                    tracks = Some(next);
                    values
                }
                Some(next)
                    if self.agrees_with_certified(
                        sigma,
                        &next,
                        count,
                        certified.expect("computed where due")?,
                        &mut stats,
                    ) =>
                {
                    // Re-certified by the unpolished certified set: tracking goes on.
                    let values = self.listed(sigma, &next, count);
                    tracks = Some(next);
                    certified_at = k;
                    values
                }
                _ => {
                    // The steps ahead continued the tracks this point replaces.
                    ahead.clear();
                    let full = self.spectrum(sigma, watch)?;
                    let certified = truncated(&full, count);
                    if let (true, Some(next)) = (due, &stepped) {
                        if !same_values(&self.listed(sigma, next, count), &certified) {
                            stats.misses += 1;
                            for (j, s) in sigmas.iter().enumerate().take(k).skip(certified_at + 1) {
                                out[j] = self.spectrum(*s, count)?.eigenvalues;
                            }
                        }
                    } else if k > 0 {
                        stats.fallbacks += 1;
                    }
                    // Where a start fails (an exactly singular shift), the next point
                    // takes a full spectrum too.
                    tracks = self.start_tracks(sigma, &full).ok();
                    certified_at = k;
                    certified
                }
            };
            out.push(values);
            progress.advance(1);
        }
        Ok((out, stats))
    }

    /// The periodic re-certification's first test: the tracked list against the
    /// certified set of Krylov–Schur values before their polish (the certificate of
    /// [`Method::spectrum`], `leading_set_is_certified`), value by value within
    /// [`KRYLOV_AGREEMENT`] `eps ||A||`, a bijection. The unpolished values carry the LU's
    /// rounding, measured up to 0.25 `eps ||A||_inf` (fd4 N = 1400, fd2 N = 6400, sigma
    /// in [0, 200]); the tracked ones are converged to their own rounding, so this
    /// tells which eigenvalues are listed, the question the re-certification asks. Where
    /// it fails (an ordering within that distance, or a true miss) the polished
    /// spectrum decides as before. Counts the re-certification.
    fn agrees_with_certified(
        &self,
        sigma: f64,
        tracks: &[Track],
        count: usize,
        certified: Vec<C64>,
        stats: &mut ScanStats,
    ) -> bool {
        stats.recertified += 1;
        let certified = Spectrum::new(self.problem, sigma, self.name(), Some(self.n), certified, count).eigenvalues;
        let tolerance = KRYLOV_AGREEMENT * f64::EPSILON * self.norm_inf(sigma);
        let listed = self.listed(sigma, tracks, count);
        let mut used = vec![false; certified.len()];
        let matched = listed.len() == certified.len()
            && listed.iter().all(|z| {
                let nearest = (0..certified.len())
                    .filter(|&j| !used[j])
                    .min_by(|&a, &b| (certified[a] - z).norm().total_cmp(&(certified[b] - z).norm()));
                match nearest {
                    Some(j) if (certified[j] - z).norm() <= tolerance => {
                        used[j] = true;
                        true
                    }
                    _ => false,
                }
            });
        if matched {
            stats.recertified_unpolished += 1;
        }
        matched
    }

    /// Tracks from a certified spectrum: each non-rigid upper value converged with
    /// the band LU from seeded vectors (which also gives its vectors).
    fn start_tracks(&self, sigma: f64, full: &Spectrum) -> Result<Vec<Track>> {
        let rigid = full.rigid_mode();
        let n = self.dim();
        // Each start depends only on its value: on the cores (rayon), in order.
        let starts: Vec<Result<Option<Track>>> = full
            .eigenvalues
            .par_iter()
            .enumerate()
            .map(|(k, &z)| {
                if Some(k) == rigid || z.im < 0.0 {
                    return Ok(None);
                }
                // The polished value itself can make `A - zI` singular to the last bit
                // (an exactly zero pivot, seen on pinned fd2 at N = 400): shift off it.
                let guess = z * (1.0 + 1e-12) + 1e-12;
                let (slope, vectors) = if is_real(z) {
                    let v = (0..n).map(|i| super::seed_real(i, 0x9e37_79b9_7f4a_7c15)).collect();
                    let u = (0..n).map(|i| super::seed_real(i, 0xd1b5_4a32_d192_ed03)).collect();
                    let found = self.band_iterate(sigma, guess.re, v, u, Steps::POLISH)?;
                    (found.tracked.deta_dsigma, Vectors::Real(found.v, found.u))
                } else {
                    let v = super::seed_vector(n, 0x9e37_79b9_7f4a_7c15);
                    let u = super::seed_vector(n, 0xd1b5_4a32_d192_ed03);
                    let found = self.band_iterate(sigma, guess, v, u, Steps::POLISH)?;
                    (found.tracked.deta_dsigma, Vectors::Complex(found.v, found.u))
                };
                Ok(Some(Track {
                    eta: if is_real(z) { C64::new(z.re, 0.0) } else { z },
                    slope,
                    vectors,
                    before: None,
                }))
            })
            .collect();
        let mut tracks = Vec::new();
        for start in starts {
            tracks.extend(start?);
        }
        Ok(tracks)
    }

    /// The steps to the points `points` of `sigmas` in turn (`points.start > 0`), from
    /// `tracks` at the point before: each as [`Self::step`] computes it in the scan's
    /// loop, with its inverse-iteration steps, up to and including the first whose
    /// guard fires (the scan takes a full spectrum there, and the tracks from it).
    fn steps_ahead(
        &self,
        tracks: Vec<Track>,
        sigmas: &[f64],
        points: std::ops::Range<usize>,
        watch: usize,
    ) -> Vec<(usize, Option<Vec<Track>>)> {
        let mut out = Vec::with_capacity(points.len());
        let mut current = tracks;
        let last = points.end.saturating_sub(1);
        for j in points {
            let mut taken = 0;
            let Some(next) = self
                .step(current, sigmas[j - 1], sigmas[j], watch, &mut taken)
                .ok()
                .flatten()
            else {
                out.push((taken, None));
                break;
            };
            if j == last {
                out.push((taken, Some(next)));
                break;
            }
            // The points before the last list values only: their vectors moved on.
            let listed = next
                .iter()
                .map(|t| Track {
                    eta: t.eta,
                    slope: t.slope,
                    vectors: Vectors::Dropped,
                    before: t.before,
                })
                .collect();
            out.push((taken, Some(listed)));
            current = next;
        }
        out
    }

    /// The tracks moved from `from` to `to`, or `None` where a guard fires (module doc).
    fn step(
        &self,
        tracks: Vec<Track>,
        from: f64,
        to: f64,
        watch: usize,
        iterations: &mut usize,
    ) -> Result<Option<Vec<Track>>> {
        let predicted: Vec<C64> = tracks.iter().map(|t| t.linear(from, to)).collect();
        // Each track's inverse iteration depends only on its own track and the
        // predictions: computed on the cores (rayon) as each would be alone, then judged
        // in order, so that the first failure decides as in a sequential loop (and the
        // iteration count is that loop's).
        let moved: Vec<Result<Moved>> = tracks
            .into_par_iter()
            .enumerate()
            .map(|(i, t)| self.move_track(t, i, &predicted, from, to))
            .collect();
        let mut next = Vec::with_capacity(moved.len());
        for result in moved {
            let Moved {
                track,
                iterations: taken,
                kept,
            } = result?;
            *iterations += taken;
            if !kept {
                return Ok(None);
            }
            next.push(track);
        }
        let scale = next.iter().map(|t| t.eta.norm()).fold(1.0, f64::max);
        for i in 0..next.len() {
            for j in 0..i {
                if (next[i].eta - next[j].eta).norm() <= 1e-8 * scale {
                    return Ok(None);
                }
            }
        }
        // The guard band: at least TRACK_EXTRA - 2 listed values below the count-th.
        let listed: usize = next.iter().map(|t| if is_real(t.eta) { 1 } else { 2 }).sum::<usize>()
            + usize::from(self.problem.has_rigid_mode());
        if listed + 2 < watch {
            return Ok(None);
        }
        Ok(Some(next))
    }

    /// Track `i` converged at `to` from its shift (the cubic extrapolation, or the
    /// linear prediction), the upper member of a pair kept, and whether it stays its
    /// own prediction's value of the same kind (module doc).
    fn move_track(&self, t: Track, i: usize, predicted: &[C64], from: f64, to: f64) -> Result<Moved> {
        let pred = predicted[i];
        let nearest_other = predicted
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != i)
            .flat_map(|(_, p)| [*p, p.conj()])
            .map(|p| (p - pred).norm())
            .fold(f64::INFINITY, f64::min);
        // The cubic shift where it stays well inside the linear prediction's
        // neighbourhood (near an exceptional point the higher derivatives blow up);
        // the guards below judge the value against the linear prediction as before.
        let shift = t
            .cubic(from, to)
            .filter(|c| (c - pred).norm() < 0.1 * nearest_other)
            .unwrap_or(pred);
        let (mut eta, mut slope, mut vectors, iterations) = match t.vectors {
            // A real track's prediction is real (its value and slope are).
            Vectors::Real(v, u) => {
                let found = self.band_iterate(to, shift.re, v, u, TRACK_STEPS)?;
                let (eta, slope) = (found.tracked.eta, found.tracked.deta_dsigma);
                (eta, slope, Vectors::Real(found.v, found.u), found.iterations)
            }
            Vectors::Complex(v, u) => {
                let found = self.band_iterate(to, shift, v, u, TRACK_STEPS)?;
                let (eta, slope) = (found.tracked.eta, found.tracked.deta_dsigma);
                (eta, slope, Vectors::Complex(found.v, found.u), found.iterations)
            }
            Vectors::Dropped => {
                return Err(Error::LinearAlgebra(format!(
                    "{}: a track without its vectors cannot be stepped",
                    self.name()
                )))
            }
        };
        if eta.im < 0.0 {
            // The conjugate pair's other member: follow the upper one.
            eta = eta.conj();
            slope = slope.conj();
            if let Vectors::Complex(v, u) = &mut vectors {
                v.iter_mut().for_each(|z| *z = z.conj());
                u.iter_mut().for_each(|z| *z = z.conj());
            }
        }
        // The value must be its own prediction's: nearer it than half the way
        // to any other track's prediction (or that one's conjugate).
        let moved = (eta - pred).norm();
        let changed_kind = is_real(eta) != is_real(t.eta);
        Ok(Moved {
            track: Track {
                eta,
                slope,
                vectors,
                before: Some((from, t.eta, t.slope)),
            },
            iterations,
            kept: !(moved >= 0.25 * nearest_other || changed_kind),
        })
    }

    /// Two-sided inverse iteration with the band LU of `A - g I`, in real arithmetic
    /// for a real shift: `FiniteDifference::inverse_iterate`, the polish's loop.
    fn band_iterate<T: Scalar>(&self, sigma: f64, guess: T, v: Vec<T>, u: Vec<T>, steps: Steps) -> Result<Found<T>> {
        self.inverse_iterate(sigma, guess, v, u, steps, |shift| self.band_lu(sigma, shift))
    }

    /// The `count` leading values of the tracks at `sigma`, by the post-processing of
    /// [`Method::spectrum`] (conjugates closed, the rigid value added, sorted).
    fn listed(&self, sigma: f64, tracks: &[Track], count: usize) -> Vec<C64> {
        let mut values: Vec<C64> = tracks.iter().map(|t| C64::new(t.eta.re, t.eta.im.abs())).collect();
        values.extend(self.rigid_value(sigma));
        let values = close_under_conjugation(&values);
        Spectrum::new(self.problem, sigma, self.name(), Some(self.n), values, count).eigenvalues
    }
}

/// The leading `count` of a spectrum's values.
fn truncated(s: &Spectrum, count: usize) -> Vec<C64> {
    s.eigenvalues.iter().copied().take(count).collect()
}

/// Two lists that agree value by value to `1e-9` relative (the scan's use: which
/// eigenvalues are listed, not their last digits).
fn same_values(a: &[C64], b: &[C64]) -> bool {
    let scale = a.iter().chain(b).map(|z| z.norm()).fold(1.0, f64::max);
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).norm() <= 1e-9 * scale)
}
