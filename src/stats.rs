//! Small statistics shared by every module: one least-squares line, one seeded
//! random stream. Each is defined here once and imported everywhere else.

/// The least-squares line `y ~ intercept + slope x` through some points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineFit {
    /// `d y/d x` of the fitted line.
    pub slope: f64,
    /// `y` of the fitted line at `x = 0`.
    pub intercept: f64,
    /// Sum of squared residuals.
    pub residual_ss: f64,
    /// Number of points fitted.
    pub points: usize,
}

impl LineFit {
    /// Root-mean-square residual, `sqrt(SSR / n)`.
    pub fn rms(&self) -> f64 {
        (self.residual_ss / self.points as f64).sqrt()
    }

    /// Residual standard deviation with the line's two degrees of freedom removed,
    /// `sqrt(SSR / (n - 2))` (infinite for two points).
    pub fn residual_std(&self) -> f64 {
        (self.residual_ss / (self.points as f64 - 2.0)).sqrt()
    }
}

/// Fits `y = a + b x` by least squares (centred normal equations, which are
/// accurate for the short, well-spread abscissae fitted here). `None` with fewer
/// than two points, mismatched lengths, no spread in `x`, or a non-finite result.
pub fn line_fit(xs: &[f64], ys: &[f64]) -> Option<LineFit> {
    let k = xs.len();
    if k < 2 || ys.len() != k {
        return None;
    }
    let n = k as f64;
    let mx = xs.iter().sum::<f64>() / n;
    let my = ys.iter().sum::<f64>() / n;
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    let sxy: f64 = xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    if sxx.is_nan() || sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let residual_ss: f64 = xs
        .iter()
        .zip(ys)
        .map(|(x, y)| (y - (intercept + slope * x)).powi(2))
        .sum();
    (slope.is_finite() && residual_ss.is_finite()).then_some(LineFit {
        slope,
        intercept,
        residual_ss,
        points: k,
    })
}

/// SplitMix64 (Steele, Lea & Flood 2014): a fixed seed gives the same stream on
/// every machine, which is what the random property samples and start vectors need.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl SplitMix64 {
    /// The stream that starts from `seed` (the same `seed`, the same numbers).
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The `index`-th output (from 0) of the stream seeded with `seed`, without
    /// running through the ones before it.
    pub fn nth(seed: u64, index: u64) -> u64 {
        mix(seed.wrapping_add((index + 1).wrapping_mul(GOLDEN_GAMMA)))
    }

    /// The next 64 random bits (`SplitMix64::nth(seed, k)` for the `k`-th call).
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GOLDEN_GAMMA);
        mix(self.state)
    }

    /// Uniform in `[0, 1)` with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        unit(self.next_u64())
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// An integer in `lo..=hi` (modulo bias below 2^-50 for the small ranges used here).
    pub fn integer(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next_u64() % (hi - lo + 1) as u64) as usize
    }
}

/// A 64-bit output mapped to `[0, 1)` with its top 53 bits.
pub fn unit(bits: u64) -> f64 {
    (bits >> 11) as f64 / (1u64 << 53) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_fit_recovers_an_exact_line_and_rejects_degenerate_input() {
        let xs = [0.0, 1.0, 2.0, 3.0];
        let ys: Vec<f64> = xs.iter().map(|x| 2.0 - 0.5 * x).collect();
        let f = line_fit(&xs, &ys).unwrap();
        assert!((f.slope + 0.5).abs() < 1e-15 && (f.intercept - 2.0).abs() < 1e-15);
        assert!(f.rms() < 1e-15);
        assert!(line_fit(&[1.0], &[1.0]).is_none());
        assert!(line_fit(&[1.0, 1.0], &[1.0, 2.0]).is_none());
        assert!(line_fit(&[1.0, 2.0], &[1.0]).is_none());
    }

    #[test]
    fn splitmix_matches_the_published_reference_stream() {
        // First outputs for seed 1234567 from the reference C implementation
        // (Vigna, splitmix64.c), as quoted in its test vectors.
        let mut r = SplitMix64::new(1234567);
        assert_eq!(r.next_u64(), 6457827717110365317);
        assert_eq!(r.next_u64(), 3203168211198807973);
        assert_eq!(SplitMix64::nth(1234567, 1), 3203168211198807973);
    }
}
