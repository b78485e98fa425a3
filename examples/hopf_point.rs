//! The Hopf point (sigma0, omega0) of the paper's filament by every method, each with
//! its error estimate and its true error against the 256-bit reference.
//!
//! Compare with the paper (Sec. 3.1): "sigma0 ~ 37.7 ... eta ~ ±191 i", which every
//! method reproduces at the printed precision; the digits past it are where the methods
//! differ (fd2, the paper's own choice, is good to ~1e-7 relative at N = 6400).
//!
//! Run: `cargo run --release --example hopf_point` (about 0.5 s).

use follower::critical::{estimate_errors, find_critical, polish_from, ScanOptions};
use follower::methods::MethodKind;

fn main() -> follower::Result<()> {
    // Seeds: one scan of sigma in [0, 200] by shooting on the exact characteristic
    // equation (~40 ms). Every other method polishes the first Hopf point with its own
    // equations; the seed only selects which root its Newton finds.
    let shoot = MethodKind::Shoot.build(None)?;
    let mut seeds = find_critical(shoot.as_ref(), &ScanOptions::default())?;
    seeds.hopf.truncate(1); // the first crossing; the second (174.6) is not needed here
    seeds.exceptional.clear();
    seeds.real_crossings.clear();

    // The 256-bit values committed in verification/references.toml.
    let reference = &follower::reference::embedded()?.hopf[0];
    let (sigma_ref, omega_ref) = (reference.sigma.approx, reference.omega.approx);
    println!("256-bit reference: sigma0 = {sigma_ref:.13}, omega0 = {omega_ref:.10}");
    println!("paper (Sec. 3.1):  sigma0 ~ 37.7, omega0 ~ 191");
    println!("estimate: the method's own error estimate; true: its distance from the reference\n");

    println!(
        "{:8} {:>5}  {:>16} {:>8} {:>8}  {:>15} {:>8} {:>8}  rounded",
        "method", "N", "sigma0", "estimate", "true", "omega0", "estimate", "true"
    );
    let mut notes = Vec::new();
    for kind in MethodKind::ALL {
        let method = kind.build(None)?; // each method's default resolution
        let mut points = polish_from(method.as_ref(), &seeds)?;
        // Matrix methods: re-polish at a companion resolution (Richardson for fd2/fd4,
        // a finer N for cheb/textbook). Shooting keeps its Newton's rounding bound.
        estimate_errors(method.as_ref(), &mut points)?;
        let hopf = &points.hopf[0];
        let estimate = |e: Option<f64>| e.map_or("-".to_string(), |e| format!("{e:.1e}"));
        println!(
            "{:8} {:>5}  {:>16.13} {:>8} {:>8.1e}  {:>15.10} {:>8} {:>8.1e}  {:.1}, {:.0}",
            kind.name(),
            points.n.map_or("-".to_string(), |n| n.to_string()),
            hopf.sigma,
            estimate(hopf.sigma_error),
            (hopf.sigma - sigma_ref).abs(),
            hopf.omega,
            estimate(hopf.omega_error),
            (hopf.omega - omega_ref).abs(),
            hopf.sigma,
            hopf.omega,
        );
        notes.push(format!("  {}: {}", kind.name(), points.error_estimate));
    }
    println!("\nhow each estimate was obtained:\n{}", notes.join("\n"));
    Ok(())
}
