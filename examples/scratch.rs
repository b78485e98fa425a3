use follower::critical::*;
use follower::methods::MethodKind;
fn main() {
    let m = MethodKind::Cheb.build(None).unwrap();
    let c = find_critical(m.as_ref(), &ScanOptions::default()).unwrap();
    let fine = m.with_resolution(30).unwrap();
    for h in &c.hopf {
        println!(
            "hopf {:?}",
            fine.polish_hopf(h.sigma, h.omega)
                .map(|x| x.sigma)
                .map_err(|e| e.to_string())
        );
    }
    for e in &c.exceptional {
        let w = 1e-3 * e.sigma;
        println!(
            "ep {:?}",
            fine.polish_exceptional((e.sigma - w, e.sigma + w), e.eta, 6)
                .map(|x| x.sigma)
                .map_err(|e| e.to_string())
        );
    }
}
