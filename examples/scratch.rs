use follower::methods::shooting::{Shooting, enclosure};
use follower::Method;
fn main() {
    let sh = Shooting::default();
    for s in [0.0, 0.5, 37.7, 150.0] {
        let t = std::time::Instant::now();
        for _ in 0..5 { sh.spectrum(s, 6).unwrap(); }
        let dt = t.elapsed().as_secs_f64() / 5.0;
        let t = std::time::Instant::now();
        let r = enclosure(s, 2e4);
        let n = sh.count_in(s, &r);
        println!("sigma {s}: spectrum {:.2} ms; count over {:?} = {:?} in {:.2} ms", dt * 1e3, r, n, t.elapsed().as_secs_f64() * 1e3);
    }
}
