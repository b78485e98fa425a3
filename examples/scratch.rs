use follower::methods::shooting::Shooting;
use follower::Method;
fn main() {
    let sh = Shooting::default();
    for s in [0.0, 20.0, 25.0, 40.0, 127.0, 130.0, 180.0, 200.0] {
        let t = std::time::Instant::now();
        let sp = sh.spectrum(s, 8);
        let dt = t.elapsed().as_secs_f64();
        match sp {
            Ok(sp) => println!(
                "{s} {:.3}ms {:?}",
                dt * 1e3,
                sp.eigenvalues
                    .iter()
                    .map(|z| format!("{:.4}{:+.4}i", z.re, z.im))
                    .collect::<Vec<_>>()
            ),
            Err(e) => println!("{s} err {e}"),
        }
    }
    let h = sh.hopf_point(37.7, 191.0).unwrap();
    println!("{h:?}");
    let h = sh.hopf_point(174.6, 1512.0).unwrap();
    println!("{h:?}");
    let e = sh.exceptional_point(20.05, -120.0).unwrap();
    println!("{e:?}");
    let e = sh.exceptional_point(127.0, -1400.0).unwrap();
    println!("{e:?}");
}
