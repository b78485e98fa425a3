use follower::methods::shooting::Shooting;
use follower::C64;
fn main() {
    let sh = Shooting::default();
    let refs = follower::reference::embedded().unwrap();
    for h in &refs.hopf {
        let d = sh.derivatives(C64::new(0.0, h.omega.approx), h.sigma.approx).unwrap();
        println!(
            "hopf |D|={:e} roundoff={:e} |D_e|={:e} |D_s|={:e}",
            d.d.norm(),
            d.roundoff,
            d.d_eta.norm(),
            d.d_sigma.norm()
        );
        let s = sh.hopf_point(h.sigma.approx * 1.001, h.omega.approx * 0.999).unwrap();
        println!(
            "  shoot err sigma {:e} omega {:e}  est {:e} {:e}",
            (s.sigma - h.sigma.approx) / h.sigma.approx,
            (s.omega - h.omega.approx) / h.omega.approx,
            s.sigma_uncertainty,
            s.omega_uncertainty
        );
    }
    for e in &refs.exceptional {
        let d = sh.derivatives(C64::new(e.eta.approx, 0.0), e.sigma.approx).unwrap();
        println!(
            "ep |D|={:e} |De|={:e} roundoff={:e}",
            d.d.norm(),
            d.d_eta.norm(),
            d.roundoff
        );
        let s = sh
            .exceptional_point(e.sigma.approx * 1.001, e.eta.approx * 0.999)
            .unwrap();
        println!(
            "  shoot err sigma {:e} eta {:e} est {:e} {:e}",
            (s.sigma - e.sigma.approx) / e.sigma.approx,
            (s.eta - e.eta.approx) / e.eta.approx,
            s.sigma_uncertainty,
            s.eta_uncertainty
        );
    }
}
#[allow(dead_code)]
fn x() {}
