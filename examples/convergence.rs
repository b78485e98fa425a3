//! A convergence study of sigma0 (the Hopf point's follower force) by fd2, the
//! paper's own discretisation: each rung's value, its error against the 256-bit
//! reference, the observed order, the fitted order, Richardson extrapolation and the
//! Grid Convergence Index.
//!
//! Compare with the paper (Sec. 3.1): "a second-order, centered finite-difference
//! discretization" giving "sigma0 ~ 37.7": the fitted order is 2 and every rung from
//! N = 100 up rounds to 37.7.
//!
//! Run: `cargo run --release --example convergence` (about 0.2 s).

use follower::budget::TimeLimit;
use follower::methods::MethodKind;
use follower::problem::Problem;
use follower::study::{self, quantity::Cache, quantity::Quantity};

fn main() -> follower::Result<()> {
    let quantity = Quantity::Sigma0;
    // Grid intervals, doubling; fd2 reaches its rounding floor only near N = 12800.
    let ladder = [50, 100, 200, 400, 800, 1600, 3200, 6400];
    // The 256-bit value committed in verification/references.toml (pass `None` for a
    // self-convergence study: errors from differences of successive rungs).
    let reference = quantity.reference()?;
    let study = study::converge(
        MethodKind::Fd2,
        quantity,
        &ladder,
        Some(reference),
        &mut Cache::for_problem(Problem::PAPER), // caches values across quantities
        TimeLimit::DEFAULT,                      // refuses a ladder estimated past 180 s
        || {},                                   // progress: called after each rung
    )?;
    // The same markdown as `follower converge --method fd2 --quantity sigma0`.
    print!("{}", study.to_markdown());
    println!(
        "\nfitted order {:.3} (the paper's scheme is second order); Richardson's extrapolation \
         sigma0 = {:.10} (reference {reference:.10}, paper 37.7)",
        study.fitted_order.unwrap_or(f64::NAN),
        study.richardson.unwrap_or(f64::NAN),
    );
    Ok(())
}
