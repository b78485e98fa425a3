//! The spectrum at a large follower force, sigma = 10000 (the top of the crate's
//! range), by Chebyshev collocation choosing its own resolution: it climbs its ladder
//! N = 16, 24, 32, ... until every listed eigenvalue's error estimate meets the
//! tolerance (1e-12 relative) or stops falling (its rounding floor).
//!
//! The paper stops at sigma < 174.6, so there is no printed number here: the check is
//! shooting on the exact characteristic equation, a method that shares nothing
//! numerical with cheb. Each eigenvalue's distance from shooting's lies within cheb's
//! own estimate (the README: cheb answers to ~1e-11 at sigma = 1e4, N = 96).
//!
//! Run: `cargo run --release --example large_sigma` (about 0.3 s).

use follower::accuracy;
use follower::budget::TimeLimit;
use follower::methods::MethodKind;
use follower::problem::Problem;

fn main() -> follower::Result<()> {
    let (sigma, count) = (1e4, 6);
    // `None`: cheb's default tolerance. The same call as `follower spectrum --sigma 1e4`.
    let cheb = accuracy::automatic(MethodKind::Cheb, Problem::PAPER, sigma, count, None, TimeLimit::DEFAULT)?;
    print!("{}", follower::report::assessed_table(&cheb));
    println!(
        "resolution chosen: N = {} after trying {:?} (stopped: {:?})",
        cheb.spectrum.n.unwrap_or_default(),
        cheb.tried,
        cheb.stopped
    );

    // The independent check: shooting (no resolution), with its own rounding estimates.
    let shoot = accuracy::assess(MethodKind::Shoot.build(None)?.as_ref(), sigma, count, None)?;
    println!("\nagainst shooting on the exact characteristic equation:");
    for (k, (c, s)) in cheb
        .spectrum
        .eigenvalues
        .iter()
        .zip(&shoot.spectrum.eigenvalues)
        .enumerate()
    {
        let estimate = cheb.errors[k].unwrap_or(f64::NAN);
        let difference = (c - s).norm();
        println!(
            "  eta_{} = {:.6} {:+.6} i: |cheb - shoot| = {difference:.1e} ({:.1e} relative), cheb's estimate {estimate:.1e} ({})",
            k + 1,
            s.re,
            s.im,
            difference / s.norm(),
            if difference <= estimate { "within" } else { "OUTSIDE" }
        );
    }
    // A scale to hold the numbers against: a plane wave e^{iks} grows under L at
    // sigma k^2 - k^4, at most sigma^2/4 (at k^2 = sigma/2).
    println!(
        "Re eta_1 / (sigma^2/4) = {:.4} (sigma^2/4: the fastest growth of a plane wave under L)",
        shoot.spectrum.eigenvalues[0].re / (sigma * sigma / 4.0)
    );
    Ok(())
}
