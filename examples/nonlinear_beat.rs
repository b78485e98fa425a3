//! One settled nonlinear beat of the discrete filament (SI Sec. A): beta = 0.5,
//! sigma/sigma0 = 1.3, lambda omega0 = 0, the first highlighted run of Fig. fig_shapes,
//! on a coarse, fast discretisation (N_s = 40 segments, dt = 5e-5, BDF2, stretching
//! penalty k_s = 1e5).
//!
//! Compare with the paper (Sec. 4.2): the peak curvature "3.01" at lambda omega0 = 0
//! (this coarse run gives 3.03; the project's value extrapolated to an inextensible,
//! continuous filament is 2.995, verification/simulation/fig_shapes.md), and a
//! frequency that "qualitatively match[es] the frequency predicted from the linear
//! stability analysis" (printed beside it: 2% below it here).
//!
//! Run: `cargo run --release --example nonlinear_beat` (a few seconds).

use follower::simulate::{scene, Scheme, SimulationOptions};
use follower::viscoelastic::{Fluid, ViscousCritical};

// Options are set field by field on the defaults rather than by a struct literal:
// that form keeps compiling when the crate marks the struct #[non_exhaustive].
#[allow(clippy::field_reassign_with_default)]
fn main() -> follower::Result<()> {
    // sigma0 and omega0 from the committed 256-bit references.
    let critical = ViscousCritical::from_references()?;
    let sigma = 1.3 * critical.sigma0;
    let lam_w0 = 0.0; // relaxation time in units of 1/omega0: a viscous fluid
    let fluid = Fluid::new(0.5, lam_w0 / critical.omega0)?;

    // Built field by field from the defaults (the SI's: N_s = 100, dt = 1e-5, k_s = 1e4,
    // backward Euler). The penalty's stretching ~ sigma/k_s raises the curvature by
    // ~0.06 at k_s = 1e4, ~0.006 at 1e5, at the same cost with BDF2.
    let mut options = SimulationOptions::default();
    options.ns = 40;
    options.dt = 5e-5;
    options.scheme = Scheme::Bdf2;
    options.ks = 1e5;

    // A beat grows from a small parabola; windows of `periods` periods are recorded
    // until the periods agree to 5e-3 and the amplitude drifts by less than 1e-3.
    let periods = 6;
    let result = scene::run(sigma, fluid, options, false, periods)?;
    let s = &result.summary;
    println!("{}", s.describe());
    let (Some(omega), Some(curvature)) = (s.frequency, s.max_curvature) else {
        eprintln!(
            "the beat did not settle: {}",
            s.unsettled_reason.as_deref().unwrap_or("?")
        );
        std::process::exit(1);
    };
    println!(
        "omega/omega0 = {:.4} (linear analysis {:.4}); peak curvature {curvature:.3} (paper: 3.01)",
        omega / critical.omega0,
        s.lsa_eta.im / critical.omega0
    );
    Ok(())
}
