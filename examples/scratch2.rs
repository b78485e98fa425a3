use follower::methods::shooting::characteristic::{determinant, Formulation};
use follower::C64;
fn main() {
    for (re, im) in [(-1e3, 0.0), (-1e4, 0.), (-1e5, 0.), (-1e6, 0.0), (-1e7, 0.0), (0.0, -1e5), (0.0, -1e6), (-1e6, 1e5), (1e5, 1e4)] {
        let far = C64::new(re, im);
        let sigma = 37.7;
        let t = follower::reference::determinant(far, sigma, 256).unwrap();
        let a = determinant(far, C64::new(sigma, 0.0), Formulation::Compound).unwrap();
        let b = determinant(far, C64::new(sigma, 0.0), Formulation::FundamentalMatrix).unwrap();
        println!("{far}: |D| {:.3e} compound err {:.2e} (ro {:.2e})  naive err {:.2e} (ro {:.2e})", t.d.norm(), (a.d - t.d).norm(), a.roundoff, (b.d - t.d).norm(), b.roundoff);
    }
}
