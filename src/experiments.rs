//! The comparison with the experiments of Qin et al. (2015), Sec. 4.3 and SI Sec. B-C,
//! from the linear analysis (the paper's Fig. fig_vcc uses the simulation; SI Figs.
//! fig_vcc_lsa_vtv and fig_vcc_lsa_vde use this linear analysis).
//!
//! The polymer concentration `c` (ppm) sets the rheology through the SI Sec. B fits:
//! `tau(c) = 0.0015 c` s and `mu_p(c) = 0.026 c + 0.00024 c^2`. Then (Sec. 4.3)
//! `beta(c) = mu_s/(mu_s + mu_p(c))` and `lambda(c) = tau(c) k_b/(L^4 (mu_s + mu_p(c)))`,
//! and the dimensional frequency is the dimensionless one over the time scale
//! `L^4 (mu_s + mu_p)/k_b`, so `omega(c)/omega(0) = (omega_ve(c)/omega_v) mu_s/(mu_s + mu_p(c))`.
//!
//! **Assumptions the paper does not state** (each an explicit, overridable input):
//! - the solvent viscosity `mu_s = 1` (water, in the units of the `mu_p` fit, taken as
//!   mPa s; the paper's Newtonian curve `omega_N(c)/omega_N(0) = (mu_s + mu_p)^-1` also
//!   needs `mu_s = 1` in those units);
//! - `k_b/L^4` in the same units per second, so that `lambda(c)` is dimensionless as
//!   written (the drag factor `alpha` of Sec. 2 is absorbed, as in the paper's formula);
//! - the values of `k_b/L^4` inside "0.1 <= k_b/L^4 <= 2" other than the printed 0.1,
//!   0.25 and 2: taken as 0.1, 0.25, 0.5, 1, 2.

use crate::problem::{finite, Error, Result};
use crate::viscoelastic::ViscousBranch;
use serde::{Deserialize, Serialize};

/// The largest polymer concentration `c` (ppm) a prediction accepts.
pub const C_MAX: f64 = 1e4;

/// The rheology model and the mechanical parameters of Sec. 4.3: `Default` (the SI's fits),
/// fields changed on it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Rheology {
    /// Solvent viscosity (assumed 1: water, mPa s).
    pub mu_s: f64,
    /// `tau = tau_per_ppm c` (SI B: 0.0015 s/ppm).
    pub tau_per_ppm: f64,
    /// `mu_p = mu_p_linear c + mu_p_quadratic c^2` (SI B: 0.026 mPa s/ppm).
    pub mu_p_linear: f64,
    /// The quadratic coefficient of the same fit (SI B: 0.00024 mPa s/ppm^2).
    pub mu_p_quadratic: f64,
}

impl Default for Rheology {
    fn default() -> Self {
        Rheology {
            mu_s: 1.0,
            tau_per_ppm: 0.0015,
            mu_p_linear: 0.026,
            mu_p_quadratic: 0.00024,
        }
    }
}

/// One concentration's prediction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Prediction {
    /// Polymer concentration `c` (ppm).
    pub c: f64,
    /// `mu_s + mu_p(c)` (mPa s).
    pub total_viscosity: f64,
    /// Viscosity ratio `beta(c) = mu_s/(mu_s + mu_p(c))`.
    pub beta: f64,
    /// Dimensionless relaxation time `lambda(c) = tau(c) k_b/(L^4 (mu_s + mu_p(c)))`.
    pub lam: f64,
    /// `omega(c)/omega(0)`.
    pub omega_ratio: f64,
    /// Newtonian fluid of the same viscosity: `mu_s/(mu_s + mu_p)`.
    pub newtonian_ratio: f64,
    /// `omega_ve/omega_N` at the same total viscosity.
    pub ve_over_newtonian: f64,
    /// Deborah number `De = lambda omega_ve`.
    pub de: f64,
    /// Re eta_ve > 0: the filament beats at this concentration.
    pub unstable: bool,
}

impl Rheology {
    /// Every coefficient finite and non-negative, `mu_s > 0` (flags `--mu-s`, `--tau-per-ppm`, ...).
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("mu-s", self.mu_s),
            ("tau-per-ppm", self.tau_per_ppm),
            ("mu-p-linear", self.mu_p_linear),
            ("mu-p-quadratic", self.mu_p_quadratic),
        ] {
            finite(name, v)?;
            if v < 0.0 || (name == "mu-s" && v == 0.0) {
                return Err(Error::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be positive".into(),
                });
            }
        }
        Ok(())
    }

    /// The prediction at concentration `c` for `k_b/L^4` and `sigma/sigma0`.
    pub fn predict(
        &self,
        branch: &ViscousBranch,
        c: f64,
        kb_over_l4: f64,
        sigma_over_sigma0: f64,
    ) -> Result<Prediction> {
        self.validate()?;
        finite("c", c)?;
        finite("kb-over-l4", kb_over_l4)?;
        if c < 0.0 || kb_over_l4 <= 0.0 {
            return Err(Error::InvalidParameter {
                name: "c",
                value: c,
                reason: "need c >= 0 and k_b/L^4 > 0".into(),
            });
        }
        // `sweep-sim vcc --c 1e300` once answered "invalid --beta 0" (beta(c) underflowed),
        // naming a flag the user had not typed.
        if c > C_MAX {
            return Err(Error::InvalidParameter {
                name: "c",
                value: c,
                reason: format!(
                    "the concentration must lie in [0, {C_MAX}] ppm (the SI's rheology fits are measured to 80 ppm; \
                     past 1e4 ppm, 1% polymer, a fit for dilute solutions means nothing)"
                ),
            });
        }
        let mu_p = self.mu_p_linear * c + self.mu_p_quadratic * c * c;
        let total = self.mu_s + mu_p;
        let beta = self.mu_s / total;
        let lam = self.tau_per_ppm * c * kb_over_l4 / total;
        let sigma = sigma_over_sigma0 * branch.critical.sigma0;
        let f = branch.fixed_force(beta, sigma, lam * branch.critical.omega0)?;
        Ok(Prediction {
            c,
            total_viscosity: total,
            beta,
            lam,
            omega_ratio: f.omega_ratio * beta,
            newtonian_ratio: beta,
            ve_over_newtonian: f.omega_ratio,
            de: lam * f.eta_ve.im,
            unstable: f.unstable,
        })
    }

    /// Predictions on `c = 0, 1, ..., 80` ppm.
    pub fn sweep(&self, branch: &ViscousBranch, kb_over_l4: f64, sigma_over_sigma0: f64) -> Result<Vec<Prediction>> {
        (0..=80)
            .map(|c| self.predict(branch, c as f64, kb_over_l4, sigma_over_sigma0))
            .collect()
    }
}

/// Non-monotonic in the paper's sense: the filament beats at every concentration and
/// its frequency first falls, then rises again (an interior minimum, then a rise).
pub fn is_non_monotonic(sweep: &[Prediction]) -> bool {
    let (imin, min) = sweep
        .iter()
        .enumerate()
        .map(|(i, p)| (i, p.omega_ratio))
        .fold((0, f64::INFINITY), |acc, (i, v)| if v < acc.1 { (i, v) } else { acc });
    let later_max = sweep[imin..]
        .iter()
        .map(|p| p.omega_ratio)
        .fold(f64::NEG_INFINITY, f64::max);
    imin > 0 && imin < sweep.len() - 1 && later_max - min > 1e-6 && sweep.iter().all(|p| p.unstable)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_concentration_is_the_newtonian_reference() {
        let b = ViscousBranch::default_branch().unwrap();
        let p = Rheology::default().predict(&b, 0.0, 0.25, 1.5).unwrap();
        assert_eq!((p.beta, p.lam), (1.0, 0.0));
        assert!((p.omega_ratio - 1.0).abs() < 1e-14 && (p.ve_over_newtonian - 1.0).abs() < 1e-14);
    }

    #[test]
    fn newtonian_ratio_is_inverse_total_viscosity_with_unit_solvent() {
        // With mu_s = 1 the paper's omega_N(c)/omega_N(0) = (mu_s + mu_p)^-1.
        let b = ViscousBranch::default_branch().unwrap();
        let p = Rheology::default().predict(&b, 40.0, 0.25, 1.5).unwrap();
        assert!((p.newtonian_ratio - 1.0 / p.total_viscosity).abs() < 1e-15);
    }

    #[test]
    fn bad_rheology_is_an_error() {
        let b = ViscousBranch::default_branch().unwrap();
        let bad = Rheology {
            mu_s: 0.0,
            ..Default::default()
        };
        assert!(bad.predict(&b, 10.0, 0.25, 1.5).is_err());
        assert!(Rheology::default().predict(&b, -1.0, 0.25, 1.5).is_err());
        assert!(Rheology::default().predict(&b, 10.0, f64::NAN, 1.5).is_err());
    }
}
