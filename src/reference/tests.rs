//! Tests of the high-precision references. No expected value here comes from
//! this code's own output: the paper's printed values, a closed-form spectrum
//! at `sigma = 0`, and independent routes (centred differences, a third
//! precision, sign changes) are the yardsticks.

use super::hp::{self, characteristic, expm_value, Cx, Order, Real};
use super::*;
use crate::critical::{EXCEPTIONAL_SEEDS, HOPF_SEEDS};
use std::time::Instant;

fn opts() -> ReferenceOptions {
    ReferenceOptions::default()
}

/// |x - y| / |y| as a double.
fn rel(x: &Real, y: &Real) -> f64 {
    let b = x.precision().max(y.precision());
    hp::to_f64(&(hp::reprec(x, b) - y)).abs() / hp::to_f64(y).abs()
}

#[test]
fn hopf_from_paper_seeds_rounds_to_printed_values() {
    let t = Instant::now();
    let h = hopf(HOPF_SEEDS[0].0, HOPF_SEEDS[0].1, &opts()).unwrap();
    eprintln!("hopf(37.7, 191) in {:.2?}: {h:#?}", t.elapsed());
    // The paper prints sigma0 ~ 37.7 and omega0 ~ 191.
    assert_eq!((h.sigma.approx * 10.0).round() / 10.0, 37.7);
    assert_eq!(h.omega.approx.round(), 191.0);
    // The eigenvalue moves to the right as sigma grows through sigma0.
    assert!(h.a.approx > 0.0);
    for v in [&h.sigma, &h.omega, &h.a, &h.b] {
        assert!(v.agreeing_digits >= 30, "{v:?}");
        assert!(v.decimal.chars().filter(char::is_ascii_digit).count() >= 30);
        assert!(v.error_estimate < 1e-30 * v.approx.abs().max(1.0));
        assert_eq!(v.decimal.parse::<f64>().unwrap(), v.approx);
    }
    assert!(h.provenance.residual < 1e-50);
    assert!(h.provenance.iterations < 15);
}

#[test]
fn slope_matches_richardson_centred_difference_of_the_eigenvalue() {
    // Independent route to d eta/d sigma: follow the eigenvalue itself.
    let bits = 256;
    let run = hopf_run(
        Problem::PAPER,
        hp::real(37.7, bits).unwrap(),
        hp::real(191.0, bits).unwrap(),
        bits,
        40,
        "test",
    )
    .unwrap();
    let (s0, w0) = (&run.x[0], &run.x[1]);
    let eig = |ds: isize| -> Cx {
        // sigma0 + ds * 2^-30 (exact)
        let h = hp::shift(&hp::one(bits), -30);
        let s = s0 + &h * Real::from(ds as i64);
        let start = Cx::new(hp::zero(bits), w0.clone());
        let r = eigenvalue_run(Problem::PAPER, &s, start, bits, 40, "test").unwrap();
        Cx::new(r.x[0].clone(), r.x[1].clone())
    };
    let (p2, p1, m1, m2) = (eig(2), eig(1), eig(-1), eig(-2));
    // Centred differences with steps h and 2h, then Richardson: O(h^4).
    let d_h = p1.sub(&m1).shift(30 - 1);
    let d_2h = p2.sub(&m2).shift(30 - 2);
    let three = Real::from(3u8);
    let slope = Cx::new(
        (d_h.re.clone() * Real::from(4u8) - &d_2h.re) / &three,
        (d_h.im.clone() * Real::from(4u8) - &d_2h.im) / &three,
    );
    let (a, b) = (&run.derived[0], &run.derived[1]);
    eprintln!(
        "a: rel diff {:e}, b: rel diff {:e}",
        rel(&slope.re, a),
        rel(&slope.im, b)
    );
    assert!(rel(&slope.re, a) < 1e-25);
    assert!(rel(&slope.im, b) < 1e-25);
    // The plain centred difference agrees only to O(h^2) ~ 1e-18: the
    // comparison above is sensitive.
    assert!(rel(&d_h.re, a) < 1e-14);
}

#[test]
fn precisions_agree_to_30_digits_with_a_third_precision() {
    let run = |bits: usize| {
        hopf_run(
            Problem::PAPER,
            hp::real(37.7, bits).unwrap(),
            hp::real(191.0, bits).unwrap(),
            bits,
            40,
            "test",
        )
        .unwrap()
    };
    let (lo, hi) = (run(256), run(400));
    for (x, y) in lo.x.iter().chain(&lo.derived).zip(hi.x.iter().chain(&hi.derived)) {
        assert!(rel(x, y) < 1e-30, "{}", rel(x, y));
    }
}

/// cos, sin, cosh, sinh by their Taylor series (x of moderate size).
fn trig_hyp(x: &Real, bits: usize) -> (Real, Real, Real, Real) {
    let (mut c, mut s, mut ch, mut sh) = (hp::zero(bits), hp::zero(bits), hp::zero(bits), hp::zero(bits));
    let mut term = hp::one(bits); // x^n / n!
    let mut n = 0u64;
    let tiny = 2f64.powi(-(bits as i32) - 8);
    loop {
        match n % 4 {
            0 => c += &term,
            1 => s += &term,
            2 => c -= &term,
            _ => s -= &term,
        }
        if n.is_multiple_of(2) {
            ch += &term;
        } else {
            sh += &term;
        }
        n += 1;
        term = term * x / Real::from(n);
        if n > 10 && hp::to_f64(&term).abs() < tiny {
            return (c, s, ch, sh);
        }
    }
}

#[test]
fn determinant_vanishes_on_the_clamped_free_spectrum_at_sigma_zero() {
    // sigma = 0: eta = -k^4 with 1 + cos k cosh k = 0 (Euler-Bernoulli cantilever).
    let bits = 320;
    for n in 1..=4 {
        let mut k = hp::real((n as f64 - 0.5) * std::f64::consts::PI, bits).unwrap();
        for _ in 0..60 {
            let (c, s, ch, sh) = trig_hyp(&k, bits);
            let f = hp::one(bits) + &c * &ch;
            let df = &c * &sh - &s * &ch;
            let dk = f / df;
            k -= &dk;
            if hp::to_f64(&dk).abs() < 1e-85 {
                break;
            }
        }
        let k4 = &k * &k * &k * &k;
        let eta = Cx::from_real(-k4.clone(), bits);
        let der = characteristic(&eta, &hp::zero(bits), bits, Order::First).unwrap();
        let scale = der.d_eta.mag() * hp::to_f64(&k4);
        eprintln!(
            "k_{n} = {}: |D| = {:e}, |D_eta eta| = {scale:e}",
            hp::to_f64(&k),
            der.d.mag()
        );
        assert!(der.d.mag() < 1e-60 * scale.max(1.0));
        // Imaginary part of D vanishes identically for real arguments.
        assert_eq!(hp::to_f64(&der.d.im), 0.0);
        // Not small off the spectrum.
        let off = Cx::from_real(-k4 * Real::from(101u8) / Real::from(100u8), bits);
        let d_off = characteristic(&off, &hp::zero(bits), bits, Order::Value).unwrap();
        assert!(d_off.d.mag() > 1e-4 * scale);
    }
}

#[test]
fn exponential_of_the_nilpotent_case_is_its_finite_taylor_sum() {
    // eta = sigma = 0: A^4 = 0, so expm(A) = I + A + A^2/2 + A^3/6 exactly.
    let bits = 256;
    let (phi, _) = expm_value(&Cx::zero(bits), &hp::zero(bits), bits).unwrap();
    let fact = [1.0, 1.0, 0.5, 1.0 / 6.0];
    for i in 0..4 {
        for j in 0..4 {
            let want = if j >= i { fact[j - i] } else { 0.0 };
            let got = &phi[4 * i + j];
            assert!((hp::to_f64(&got.re) - want).abs() < 1e-70, "({i},{j})");
            assert_eq!(hp::to_f64(&got.im), 0.0);
        }
    }
}

#[test]
fn exceptional_point_near_becks_load_is_a_merger_of_two_real_eigenvalues() {
    let t = Instant::now();
    let ep = exceptional(EXCEPTIONAL_SEEDS[0].0, EXCEPTIONAL_SEEDS[0].1, &opts()).unwrap();
    eprintln!("exceptional(20.05, -121) in {:.2?}: {ep:#?}", t.elapsed());
    assert_eq!((ep.sigma.approx * 100.0).round() / 100.0, 20.05);
    assert!(ep.sigma.agreeing_digits >= 30 && ep.eta.agreeing_digits >= 30);
    assert_merger(&ep);
}

/// Independent check of an exceptional point: on one side of `sigma_ep`,
/// `D(., sigma)` changes sign twice around `eta_ep` (two real eigenvalues);
/// on the other side not at all (a complex pair).
fn assert_merger(ep: &ExceptionalReference) {
    let bits = 256;
    let s_ep = hp::real(ep.sigma.approx, bits).unwrap();
    let e_ep = ep.eta.approx;
    let delta = 1e-6;
    let w = 10.0 * (delta * e_ep.abs()).sqrt();
    let changes = |ds: f64| -> usize {
        let s = &s_ep + hp::real(ds, bits).unwrap();
        let signs: Vec<bool> = [-w, 0.0, w]
            .iter()
            .map(|&de| {
                let e = Cx::from_real(hp::real(e_ep + de, bits).unwrap(), bits);
                let d = characteristic(&e, &s, bits, Order::Value).unwrap().d;
                hp::to_f64(&d.re) > 0.0
            })
            .collect();
        signs.windows(2).filter(|p| p[0] != p[1]).count()
    };
    let (below, above) = (changes(-delta), changes(delta));
    assert!((below, above) == (2, 0) || (below, above) == (0, 2), "{below} {above}");
}

#[test]
fn second_hopf_point_and_second_exceptional_point() {
    // The second pair crosses near sigma = 174.6 (seed omega from a scan).
    let t = Instant::now();
    let h = hopf(HOPF_SEEDS[1].0, HOPF_SEEDS[1].1, &opts()).unwrap();
    eprintln!("hopf(174.6, 1508) in {:.2?}", t.elapsed());
    assert_eq!((h.sigma.approx * 10.0).round() / 10.0, 174.6);
    assert!(h.a.approx > 0.0);
    for v in [&h.sigma, &h.omega, &h.a, &h.b] {
        assert!(v.agreeing_digits >= 30, "{v:?}");
    }
    // The exponential at this |eta| stays cheap thanks to the balancing.
    let bits = 256;
    let eta = Cx::new(hp::zero(bits), hp::real(h.omega.approx, bits).unwrap());
    let (_, st) = expm_value(&eta, &hp::real(h.sigma.approx, bits).unwrap(), bits).unwrap();
    eprintln!("{st:?}");
    assert!(st.squarings <= 8 && st.taylor_terms <= 80 && st.balance_exponent > 0);
    let ep = exceptional(127.8, -1373.1, &opts()).unwrap();
    assert!(ep.sigma.agreeing_digits >= 30 && ep.eta.agreeing_digits >= 30);
    assert_merger(&ep);
}

#[test]
fn bad_seeds_and_options_are_errors() {
    let o = opts();
    assert!(matches!(hopf(f64::NAN, 191.0, &o), Err(Error::InvalidParameter { .. })));
    assert!(matches!(hopf(37.7, f64::NAN, &o), Err(Error::InvalidParameter { .. })));
    assert!(hopf(37.7, f64::INFINITY, &o).is_err());
    assert!(exceptional(f64::NAN, -121.0, &o).is_err());
    assert!(exceptional(20.0, f64::NAN, &o).is_err());
    assert!(eigenvalue(20.0, C64::new(f64::NAN, 0.0), &o).is_err());
    assert!(determinant(C64::new(0.0, f64::NAN), 1.0, 256).is_err());
    let seeds = Seeds {
        hopf: vec![(f64::NAN, 191.0)],
        exceptional: vec![],
    };
    assert!(compute(&seeds, &o).is_err());
    let bad = ReferenceOptions {
        check_precision_bits: 128,
        ..opts()
    };
    assert!(hopf(HOPF_SEEDS[0].0, HOPF_SEEDS[0].1, &bad).is_err());
}

#[test]
fn too_few_iterations_report_no_convergence_with_the_seed() {
    let o = ReferenceOptions {
        max_iterations: 2,
        ..opts()
    };
    match hopf(HOPF_SEEDS[0].0, HOPF_SEEDS[0].1, &o) {
        Err(Error::NoConvergence { start, .. }) => assert!(start.contains("37.7"), "{start}"),
        other => panic!("expected NoConvergence, got {other:?}"),
    }
}

#[test]
fn references_round_trip_through_toml() {
    let o = ReferenceOptions {
        precision_bits: 128,
        check_precision_bits: 160,
        digits: 30,
        ..opts()
    };
    let seeds = Seeds {
        hopf: vec![HOPF_SEEDS[0]],
        exceptional: vec![EXCEPTIONAL_SEEDS[0]],
    };
    let r = compute(&seeds, &o).unwrap();
    let text = r.to_toml();
    assert_eq!(References::from_toml(&text).unwrap(), r);
    assert!(References::from_toml("hopf = 3").is_err());
}

#[test]
fn embedded_references_parse_and_match_the_paper() {
    let r = embedded().unwrap();
    assert!(!r.hopf.is_empty() && !r.exceptional.is_empty());
    let h = &r.hopf[0];
    assert_eq!((h.sigma.approx * 10.0).round() / 10.0, 37.7);
    assert_eq!(h.omega.approx.round(), 191.0);
    for v in r.hopf.iter().flat_map(|h| [&h.sigma, &h.omega, &h.a, &h.b]) {
        assert!(v.agreeing_digits >= 30);
    }
    for v in r.exceptional.iter().flat_map(|e| [&e.sigma, &e.eta]) {
        assert!(v.agreeing_digits >= 30);
    }
}

/// Seeds from a double-precision scan of [0, 200] (see the module report):
/// Hopf crossings near sigma 37.7 and 174.6, exceptional points near 20.05 and 127.8.
fn development_seeds() -> Seeds {
    Seeds {
        hopf: HOPF_SEEDS.to_vec(),
        exceptional: EXCEPTIONAL_SEEDS.to_vec(),
    }
}

/// Writes `verification/references.toml`:
/// `cargo test --release --lib reference::tests::generate_references_toml -- --ignored`.
#[test]
#[ignore]
fn generate_references_toml() {
    let t = Instant::now();
    let r = compute(&development_seeds(), &opts()).unwrap();
    eprintln!("computed in {:.2?}", t.elapsed());
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/verification/references.toml");
    std::fs::write(path, r.to_toml()).unwrap();
    eprintln!("{}", r.to_toml());
}

/// Issue 11: Newton stalled above its tolerance at high modes (sigma = 20, eta ~ -5e5:
/// "eigenvalue Newton" did not converge, residual 4e-56), because the 2x2 minor loses
/// ~23 digits there. It now stops at the noise with the digits that are left. Truth:
/// the closed form at sigma = 0, eta = -k^4 with 1 + cos k cosh k = 0 (modes 10, 12).
#[test]
fn high_modes_converge_with_the_digits_the_minor_leaves() {
    let ks = crate::methods::shooting::cantilever_wavenumbers(12);
    for mode in [9, 11] {
        let exact = -ks[mode].powi(4);
        let seed = C64::new(exact * (1.0 + 1e-9), 0.0);
        let r = eigenvalue(0.0, seed, &opts()).unwrap();
        // k is a double root of a bounded function: ~1e-16 relative, 4e-16 in k^4.
        assert!(
            (r.re.approx - exact).abs() <= 1e-14 * exact.abs(),
            "mode {mode}: {} vs {exact}",
            r.re.approx
        );
        assert!(
            r.re.agreeing_digits >= 30,
            "mode {mode}: {} digits",
            r.re.agreeing_digits
        );
    }
    use crate::methods::Method;
    let shoot = crate::methods::shooting::Shooting::default()
        .spectrum(20.0, 10)
        .unwrap();
    let z = shoot.eigenvalues[9];
    let r = eigenvalue(20.0, z, &opts()).unwrap();
    assert!(
        (r.re.approx - z.re).abs() <= 1e-10 * z.norm(),
        "{} vs shooting {z}",
        r.re.approx
    );
}

/// With no load the distributed problem is the tip problem: the power series of
/// [`super::variable`] and the matrix exponential of [`hp::expm_jet`], two independent
/// routes, give the same `D` and derivatives at 256 bits (both bases; complex eta, and
/// eta large enough that the series takes many steps).
#[test]
fn the_power_series_agrees_with_the_exponential_without_load() {
    use crate::problem::{Base, Load, Problem};
    let bits = 256;
    for base in [Base::Clamped, Base::Pinned] {
        for (re, im) in [(-12.0, 0.0), (30.0, 190.0), (-2.0e4, 5.0e3)] {
            let eta = Cx::new(hp::real(re, bits).unwrap(), hp::real(im, bits).unwrap());
            let d = |load| {
                hp::characteristic_for(Problem::new(base, load), &eta, &hp::zero(bits), bits, Order::Second).unwrap()
            };
            let (a, b) = (d(Load::Tip), d(Load::Distributed));
            for (x, y) in [(&a.d, &b.d), (&a.d_eta, &b.d_eta), (&a.d_eta_eta, &b.d_eta_eta)] {
                let diff = x.sub(y).mag();
                assert!(diff <= 1e-60 * y.mag(), "{base:?} eta = {re} + {im}i: {diff:e}");
            }
            // d/d sigma differs (the load enters): at sigma = 0, D_sigma of the
            // distributed load weighs the tension 1 - s, so it is smaller.
            assert!(b.d_sigma.mag() < a.d_sigma.mag() || a.d_sigma.mag() == 0.0);
        }
    }
}
