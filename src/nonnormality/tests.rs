use super::*;
use crate::methods::shooting::cantilever_wavenumbers;

#[test]
fn explore() {
    let k = cantilever_wavenumbers(3);
    for kk in &k {
        let c = conditioning(0.0, C64::new(-kk.powi(4), 0.0)).unwrap();
        eprintln!("sigma0 k={kk} {c:?}");
    }
    let (e, n) = pseudospectra::leading_eigenvalues(37.69543084031858, 8).unwrap();
    eprintln!("N={n} {e:?}");
    for z in &e {
        let c = conditioning(37.69543084031858, *z).unwrap();
        eprintln!("{z} {c:?}");
    }
}
