//! The viscoelastic bifurcation curve for beta = 0.1, written as CSV: the follower
//! force sigma/sigma0 at which the filament starts to beat, and the frequency
//! omega/omega0 there, against the relaxation time lambda omega0 (and the Deborah
//! number De = lambda omega).
//!
//! Compare with the paper (Sec. 3.4, Fig. bif_loc inset): "At beta = 0.1 for
//! 0.1749 < lambda omega0 < 0.2955 ... there are three sigma values at which
//! bifurcations occur": the curve folds at those two lambda omega0 (the lower one is
//! 0.174988, printed truncated), and three of its branches cover lambda omega0 = 0.2.
//!
//! Run: `cargo run --release --example bifurcation_csv [-- OUT.csv]` (about 0.1 s;
//! OUT.csv defaults to follower-bifurcation-beta-0.1.csv in the system's temp folder).

use follower::viscoelastic::ViscousBranch;

fn main() -> follower::Result<()> {
    let beta = 0.1; // viscosity ratio mu_s/(mu_s + mu_p)
    let path = std::env::args_os()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("follower-bifurcation-beta-0.1.csv"));

    // The leading viscous eigenvalue as one interpolant in sigma (from cheb, ~1e-14);
    // every viscoelastic point then follows algebraically from eq. ve_eig_val.
    let branch = ViscousBranch::default_branch()?;
    // lambda omega0 up to 10, 400 samples on a log grid in De, split into branches
    // that are monotone in lambda (split at the folds).
    let curve = branch.curve(beta, 10.0, 400)?;

    let rows: usize = curve.branches.iter().map(Vec::len).sum();
    follower::problem::write_file(&path, follower::report::bifurcation_csv(&curve))?;
    println!(
        "wrote {} ({rows} rows in {} branches)",
        path.display(),
        curve.branches.len()
    );
    println!(
        "viscous eigenvalue: {} (interpolant's tail {:.1e})",
        curve.viscous, curve.tail
    );
    // The peak of sigma(De) is at De = 1/sqrt(beta) exactly.
    let p = &curve.peak;
    println!(
        "peak: sigma/sigma0 = {:.6} at lambda omega0 = {:.6} (De = {:.6}; 1/sqrt(beta) = {:.6})",
        p.sigma_over_sigma0,
        p.lam_w0,
        p.de,
        1.0 / beta.sqrt()
    );
    let mut folds = curve.folds.clone();
    folds.sort_by(|a, b| a.lam_w0.total_cmp(&b.lam_w0));
    for f in &folds {
        println!(
            "fold: lambda omega0 = {:.6} (sigma/sigma0 = {:.6}, De = {:.6})",
            f.lam_w0, f.sigma_over_sigma0, f.de
        );
    }
    // 0.174988 prints as 0.1749 in the paper: truncated, not rounded (an erratum in
    // paper_checks/REPORT.md, claim three_points_beta_0_1).
    println!("paper: folds at lambda omega0 = 0.1749 and 0.2955");
    println!(
        "bifurcation points at lambda omega0 = 0.2: {} (paper: three)",
        curve.points_at_lam_w0(0.2)
    );
    Ok(())
}
