//! The one place where spectral conventions are defined.
//!
//! - eigenvalues are sorted by real part, descending ("leading" = largest real part);
//! - the operator is real, so non-real eigenvalues come in conjugate pairs; both
//!   members are listed, the one with `im >= 0` first;
//! - a Hopf frequency `omega` is the positive imaginary part at the crossing.

use crate::problem::Problem;
use num_complex::Complex64 as C64;
use serde::Serialize;

/// Relative size of an imaginary part below which an eigenvalue counts as real.
/// Matrix eigensolvers return real eigenvalues of real matrices exactly real, but
/// shooting or complex arithmetic leaves ~1e-12 relative residue.
pub const REAL_TOLERANCE: f64 = 1e-9;

/// The leading part of the spectrum of L at one follower force, with its provenance.
#[derive(Debug, Clone, Serialize)]
pub struct Spectrum {
    /// The operator (base condition and load).
    pub problem: Problem,
    /// The follower force `sigma` (dimensionless, `Gamma L^2/k_b` for a tip force `Gamma`).
    pub sigma: f64,
    /// The method that computed it, as on the command line (`cheb`, `fd4`, ...).
    pub method: String,
    /// Its resolution (grid intervals or polynomial degree); `None` for `shoot`.
    pub n: Option<usize>,
    /// Sorted by the conventions above.
    #[serde(serialize_with = "serialize_complex_list")]
    pub eigenvalues: Vec<C64>,
}

impl Spectrum {
    /// Builds a spectrum from eigenvalues in any order: snaps near-real values to
    /// the real axis, sorts by the conventions, keeps the leading `count`
    /// (never splitting a conjugate pair unless `count` forces it).
    pub fn new(problem: Problem, sigma: f64, method: &str, n: Option<usize>, values: Vec<C64>, count: usize) -> Self {
        let mut eigenvalues = sort_leading(values);
        eigenvalues.truncate(count);
        Spectrum {
            problem,
            sigma,
            method: method.to_string(),
            n,
            eigenvalues,
        }
    }

    /// The eigenvalue with the largest real part (im >= 0 member of a pair).
    pub fn leading(&self) -> Option<C64> {
        self.eigenvalues.first().copied()
    }

    /// The index of the rigid rotation's eigenvalue `eta = 0` (a pinned base), if
    /// the problem has one: the listed value nearest 0, which a method resolves to
    /// its rounding level relative to the spectrum's scale.
    pub fn rigid_mode(&self) -> Option<usize> {
        if !self.problem.has_rigid_mode() {
            return None;
        }
        rigid_mode_index(&self.eigenvalues)
    }

    /// Eigenvalues with `im >= 0` only: one representative per conjugate pair.
    pub fn upper(&self) -> Vec<C64> {
        self.eigenvalues.iter().copied().filter(|z| z.im >= 0.0).collect()
    }
}

/// Largest `|eta|`, relative to `max(1, max |eta_k|)` over the listed values, at
/// which a computed eigenvalue is taken as the rigid mode's `eta = 0`: a method's
/// rounding leaves it far closer, and another eigenvalue is this close to 0 only
/// next to a real crossing (which `critical` solves by its own equation).
pub const RIGID_TOLERANCE: f64 = 1e-6;

/// The index of the value nearest 0 if it lies within [`RIGID_TOLERANCE`] of it.
pub fn rigid_mode_index(values: &[C64]) -> Option<usize> {
    let scale = values.iter().map(|z| z.norm()).fold(1.0_f64, f64::max);
    let (k, z) = values
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.norm().total_cmp(&b.1.norm()))?;
    (z.norm() <= RIGID_TOLERANCE * scale).then_some(k)
}

/// The value of `values` nearest `guess`; of two at the same distance (a real guess
/// between the members of a conjugate pair) the `im >= 0` one, by the conventions above.
pub fn nearest_to(values: impl IntoIterator<Item = C64>, guess: C64) -> Option<C64> {
    values.into_iter().min_by(|a, b| {
        let (da, db) = ((a - guess).norm(), (b - guess).norm());
        if (da - db).abs() <= 1e-12 * da.max(db) {
            b.im.total_cmp(&a.im)
        } else {
            da.total_cmp(&db)
        }
    })
}

/// True when `z` is real within [`REAL_TOLERANCE`] relative to its modulus.
pub fn is_real(z: C64) -> bool {
    z.im.abs() <= REAL_TOLERANCE * z.norm().max(1.0)
}

/// Sorts by real part descending, members of a conjugate pair with `im >= 0`
/// first. Near-real values become real, and near-conjugate partners (eigensolvers
/// polish the two members separately) are made exact conjugates of the upper one,
/// so that the order is a total order on (re, im) and pairs stay adjacent.
pub fn sort_leading(values: Vec<C64>) -> Vec<C64> {
    let mut v: Vec<C64> = values
        .into_iter()
        .map(|z| if is_real(z) { C64::new(z.re, 0.0) } else { z })
        .collect();
    let n = v.len();
    let mut paired = vec![false; n];
    for i in 0..n {
        if v[i].im <= 0.0 || paired[i] {
            continue;
        }
        let scale = v[i].norm().max(1.0);
        let partner = (0..n)
            .filter(|&j| !paired[j] && v[j].im < 0.0)
            .min_by(|&a, &b| (v[a] - v[i].conj()).norm().total_cmp(&(v[b] - v[i].conj()).norm()));
        if let Some(j) = partner {
            if (v[j] - v[i].conj()).norm() <= 1e-10 * scale {
                v[j] = v[i].conj();
                paired[i] = true;
                paired[j] = true;
            }
        }
    }
    v.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    v
}

/// The upper members of a sorted list and their conjugates, re-sorted: turns a
/// list of `im >= 0` representatives into the full conjugate-closed spectrum.
pub fn close_under_conjugation(upper: &[C64]) -> Vec<C64> {
    let mut all = Vec::with_capacity(2 * upper.len());
    for &z in upper {
        if is_real(z) {
            all.push(C64::new(z.re, 0.0));
        } else {
            all.push(C64::new(z.re, z.im.abs()));
            all.push(C64::new(z.re, -z.im.abs()));
        }
    }
    sort_leading(all)
}

/// Serialises complex numbers as `[re, im]`.
pub fn serialize_complex_list<S: serde::Serializer>(v: &[C64], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(v.len()))?;
    for z in v {
        seq.serialize_element(&[z.re, z.im])?;
    }
    seq.end()
}

/// Reads one complex number written by [`serialize_complex`].
pub fn deserialize_complex<'de, D: serde::Deserializer<'de>>(d: D) -> Result<C64, D::Error> {
    let [re, im] = <[f64; 2] as serde::Deserialize>::deserialize(d)?;
    Ok(C64::new(re, im))
}

/// Reads an optional complex number (`null` or `[re, im]`).
pub fn deserialize_option_complex<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<C64>, D::Error> {
    let z = <Option<[f64; 2]> as serde::Deserialize>::deserialize(d)?;
    Ok(z.map(|[re, im]| C64::new(re, im)))
}

/// Serialises one complex number as `[re, im]`.
pub fn serialize_complex<S: serde::Serializer>(z: &C64, s: S) -> Result<S::Ok, S::Error> {
    use serde::Serialize;
    [z.re, z.im].serialize(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_are_listed_upper_first_and_sorted_by_real_part() {
        let v = vec![
            C64::new(-5.0, 0.0),
            C64::new(1.0, -3.0),
            C64::new(1.0, 3.0),
            C64::new(2.0, 1e-14),
        ];
        let s = sort_leading(v);
        assert_eq!(s[0], C64::new(2.0, 0.0));
        assert_eq!(s[1], C64::new(1.0, 3.0));
        assert_eq!(s[2], C64::new(1.0, -3.0));
        assert_eq!(s[3], C64::new(-5.0, 0.0));
    }
}
