//! The paper's closed forms (Sec. 3.3), evaluated from the viscous critical data
//! `sigma0, omega0, a + b i = d eta_v/d sigma` and checked against the numerics.

use crate::problem::{finite, Result};
use crate::viscoelastic::{validate_beta, BifurcationPoint, ViscousBranch, ViscousCritical};
use serde::Serialize;

/// The asymptotic formulas of one viscous critical point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Asymptotics {
    /// The viscous critical point (`sigma0`, `omega0`, `a + b i`) the formulas are built on.
    pub critical: ViscousCritical,
}

impl Asymptotics {
    /// The formulas of `critical`.
    pub fn new(critical: ViscousCritical) -> Asymptotics {
        Asymptotics { critical }
    }

    /// Eq. sigma_asym_small_beta (beta -> 1, all lambda):
    /// `sigma = sigma0 + (1-beta) lambda omega0^2 / (a (1 + lambda^2 omega0^2))`.
    pub fn sigma_small_polymer(&self, beta: f64, lam_w0: f64) -> Result<f64> {
        validate_beta(beta)?;
        finite("lam_w0", lam_w0)?;
        let c = self.critical;
        Ok(c.sigma0 + (1.0 - beta) * lam_w0 * c.omega0 / (c.a * (1.0 + lam_w0 * lam_w0)))
    }

    /// Eq. omega_asym_small_beta:
    /// `omega = omega0 + (1-beta) omega0 ((b/a) L + L^2)/(1 + L^2)`, `L = lambda omega0`.
    pub fn omega_small_polymer(&self, beta: f64, lam_w0: f64) -> Result<f64> {
        validate_beta(beta)?;
        finite("lam_w0", lam_w0)?;
        let c = self.critical;
        let l = lam_w0;
        Ok(c.omega0 + (1.0 - beta) * c.omega0 * ((c.b / c.a) * l + l * l) / (1.0 + l * l))
    }

    /// Eq. freq_asym_large_lambda: as `lambda -> infinity` the critical force tends to
    /// `sigma0` and the frequency to `omega0/beta`.
    pub fn omega_large_lambda(&self, beta: f64) -> Result<f64> {
        Ok(self.critical.omega0 / validate_beta(beta)?)
    }

    /// The `lambda -> 0` limit of eqs. sigma/omega_asym_near_bif at first order in
    /// lambda, valid for every beta: `sigma ~ sigma0 + (1-beta) lambda omega0^2/a`,
    /// `omega ~ omega0 + (1-beta) (b/a) lambda omega0^2`.
    pub fn small_lambda(&self, beta: f64, lam_w0: f64) -> Result<(f64, f64)> {
        validate_beta(beta)?;
        let c = self.critical;
        let e = 1.0 - beta;
        Ok((
            c.sigma0 + e * lam_w0 * c.omega0 / c.a,
            c.omega0 + e * (c.b / c.a) * lam_w0 * c.omega0,
        ))
    }

    /// The force peak of eq. sigma_asym_small_beta: at `lambda omega0 = 1`, height
    /// `sigma/sigma0 = 1 + (1-beta) omega0/(2 a sigma0)`.
    pub fn force_peak(&self, beta: f64) -> Result<(f64, f64)> {
        let c = self.critical;
        Ok((
            1.0,
            1.0 + (1.0 - validate_beta(beta)?) * c.omega0 / (2.0 * c.a * c.sigma0),
        ))
    }

    /// The frequency peak of eq. omega_asym_small_beta: `d/dL = 0` gives
    /// `L^2 - (2a/b) L - 1 = 0`, `L = a/b + sqrt(a^2/b^2 + 1)` (paper: ~ 3.07).
    pub fn frequency_peak_lam_w0(&self) -> f64 {
        let r = self.critical.a / self.critical.b;
        r + (r * r + 1.0).sqrt()
    }

    /// The upper end of the two-Hopf interval in sigma/sigma0 as printed in the paper,
    /// `1 + (1-beta)/(2 a sigma0)` (Sec. 3.3.2), next to the peak height of the same
    /// formula, `1 + (1-beta) omega0/(2 a sigma0)`: the printed form lacks `omega0`.
    pub fn two_hopf_interval_printed(&self, beta: f64) -> Result<f64> {
        let c = self.critical;
        Ok(1.0 + (1.0 - validate_beta(beta)?) / (2.0 * c.a * c.sigma0))
    }
}

/// One numerical bifurcation point next to the formulas at the same `lambda omega0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ComparisonRow {
    /// `lambda omega0` of the row (dimensionless).
    pub lam_w0: f64,
    /// The numerical critical force over `sigma0`.
    pub sigma_over_sigma0: f64,
    /// Eq. sigma_asym_small_beta's critical force over `sigma0`.
    pub sigma_over_sigma0_asym: f64,
    /// The numerical frequency over `omega0`.
    pub omega_over_omega0: f64,
    /// Eq. omega_asym_small_beta's frequency over `omega0`.
    pub omega_over_omega0_asym: f64,
}

/// The formulas against the numerical curve for one beta (`follower asymptotics`).
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// Viscosity ratio `beta = mu_s/(mu_s + mu_p)`.
    pub beta: f64,
    /// One row per point of the numerical curve.
    pub rows: Vec<ComparisonRow>,
    /// The numerical force peak (polished, `De = 1/sqrt(beta)`).
    pub force_peak: BifurcationPoint,
    /// The formula's force peak: (`lambda omega0`, `sigma/sigma0`) = `(1, 1 + (1-beta) omega0/(2 a sigma0))`.
    pub force_peak_asym: (f64, f64),
    /// The numerical frequency peak (polished, `d omega/d De = 0`), if the curve has one.
    pub frequency_peak: Option<BifurcationPoint>,
    /// The formula's frequency peak, `lambda omega0 = a/b + sqrt(a^2/b^2 + 1)`.
    pub frequency_peak_asym_lam_w0: f64,
    /// `omega/omega0` at the largest lambda of the curve.
    pub omega_large_lambda: f64,
    /// The limit `1/beta` of eq. freq_asym_large_lambda.
    pub omega_large_lambda_limit: f64,
    /// The two-Hopf interval's upper end in `sigma/sigma0`, as printed: `1 + (1-beta)/(2 a sigma0)`
    /// (the next two fields are the same end from the formula's peak and the numerical peak).
    pub two_hopf_printed: f64,
    /// The formula's peak height `1 + (1-beta) omega0/(2 a sigma0)`.
    pub two_hopf_formula_peak: f64,
    /// The numerical curve's peak `sigma/sigma0`.
    pub two_hopf_numerical: f64,
    /// Largest `|sigma - sigma_asym|/sigma0` over the rows.
    pub max_sigma_error: f64,
    /// Largest `|omega - omega_asym|/omega0` over the rows.
    pub max_omega_error: f64,
}

/// Compares every formula with the numerical curve for `beta` (lambda omega0 up to 1000).
pub fn compare(beta: f64) -> Result<Comparison> {
    let branch = ViscousBranch::default_branch()?;
    let asym = Asymptotics::new(branch.critical);
    let curve = branch.curve(beta, 1000.0, 121)?;
    let c = branch.critical;
    let mut rows = Vec::new();
    for p in curve.branches.iter().flatten() {
        rows.push(ComparisonRow {
            lam_w0: p.lam_w0,
            sigma_over_sigma0: p.sigma_over_sigma0,
            sigma_over_sigma0_asym: asym.sigma_small_polymer(beta, p.lam_w0)? / c.sigma0,
            omega_over_omega0: p.omega_over_omega0,
            omega_over_omega0_asym: asym.omega_small_polymer(beta, p.lam_w0)? / c.omega0,
        });
    }
    rows.dedup_by(|a, b| a.lam_w0 == b.lam_w0);
    let des: Vec<f64> = curve.branches.iter().flatten().map(|p| p.de).collect();
    let last = curve
        .branches
        .iter()
        .flatten()
        .max_by(|a, b| a.lam_w0.total_cmp(&b.lam_w0))
        .copied();
    let max_err = |f: fn(&ComparisonRow) -> f64| rows.iter().map(f).fold(0.0_f64, f64::max);
    Ok(Comparison {
        beta,
        force_peak: curve.peak,
        force_peak_asym: asym.force_peak(beta)?,
        frequency_peak: branch.frequency_peak(beta, &des)?,
        frequency_peak_asym_lam_w0: asym.frequency_peak_lam_w0(),
        omega_large_lambda: last.map_or(f64::NAN, |p| p.omega_over_omega0),
        omega_large_lambda_limit: 1.0 / beta,
        two_hopf_printed: asym.two_hopf_interval_printed(beta)?,
        two_hopf_formula_peak: asym.force_peak(beta)?.1,
        two_hopf_numerical: curve.peak.sigma_over_sigma0,
        max_sigma_error: max_err(|r| (r.sigma_over_sigma0 - r.sigma_over_sigma0_asym).abs()),
        max_omega_error: max_err(|r| (r.omega_over_omega0 - r.omega_over_omega0_asym).abs()),
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn asym() -> Asymptotics {
        Asymptotics::new(ViscousCritical::from_references().unwrap())
    }

    #[test]
    fn frequency_peak_is_the_papers_3_07() {
        // Paper: a/b + sqrt(a^2/b^2 + 1) ~ 3.07.
        let l = asym().frequency_peak_lam_w0();
        assert_eq!((l * 100.0).round() / 100.0, 3.07);
    }

    #[test]
    fn the_formulas_peak_where_their_derivatives_vanish() {
        let a = asym();
        let h = 1e-5;
        let ds = |l: f64| {
            (a.sigma_small_polymer(0.9, l + h).unwrap() - a.sigma_small_polymer(0.9, l - h).unwrap()) / (2.0 * h)
        };
        let dw = |l: f64| {
            (a.omega_small_polymer(0.9, l + h).unwrap() - a.omega_small_polymer(0.9, l - h).unwrap()) / (2.0 * h)
        };
        assert!(ds(1.0).abs() < 1e-6, "force peak at lambda omega0 = 1");
        assert!(dw(a.frequency_peak_lam_w0()).abs() < 1e-6);
        let (l, top) = a.force_peak(0.9).unwrap();
        assert!((a.sigma_small_polymer(0.9, l).unwrap() / a.critical.sigma0 - top).abs() < 1e-14);
    }
}
