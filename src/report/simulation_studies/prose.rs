//! Sentences of `STUDIES.md` that state a result, each derived from the numbers it
//! describes and the tolerance it is judged by, so that a changed number changes the
//! sentence.

use crate::study::convergence::ConvergenceStudy;

/// How far a fitted order may be from an integer order to be named by it: 0.1, the
/// tolerance of `tests/simulation_convergence.rs` (the measured local orders lie within
/// 0.05 of the theory; a defect of one order, the smallest an error in a scheme makes,
/// is ten times larger).
pub const ORDER_TOLERANCE: f64 = 0.1;

/// Whether `fitted` is `expected` to within [`ORDER_TOLERANCE`].
pub fn is_order(fitted: Option<f64>, expected: u32) -> bool {
    fitted.is_some_and(|p| (p - f64::from(expected)).abs() <= ORDER_TOLERANCE)
}

/// `first`, `second`, ...
pub fn ordinal(k: u32) -> String {
    match k {
        1 => "first".into(),
        2 => "second".into(),
        3 => "third".into(),
        4 => "fourth".into(),
        _ => format!("order-{k}"),
    }
}

/// "first order", or "not first order (fitted 1.400)" / "(no fitted order)" when the
/// fitted order is not `expected` to within [`ORDER_TOLERANCE`].
pub fn order_claim(fitted: Option<f64>, expected: u32) -> String {
    let name = format!("{} order", ordinal(expected));
    match fitted {
        _ if is_order(fitted, expected) => name,
        Some(p) => format!("not {name} (fitted {p:.3})"),
        None => format!("not {name} (no fitted order)"),
    }
}

/// The claims on two quantities joined: "first order on both quantities" when they are
/// the same, else "... on omega and ... on the tip amplitude".
pub fn on_both(omega: &str, amplitude: &str) -> String {
    if omega == amplitude {
        format!("{omega} on both quantities")
    } else {
        format!("{omega} on omega and {amplitude} on the tip amplitude")
    }
}

/// Whether a study's fit spans its whole ladder: no floor, and the asymptotic range from
/// the first rung to the last rung with an error estimate.
pub fn spans_whole_ladder(s: &ConvergenceStudy) -> bool {
    let first = s.rows.first().map(|r| r.n);
    let last = s.rows.iter().rev().find(|r| r.error.is_some()).map(|r| r.n);
    s.floor.is_none()
        && s.asymptotic_range
            .is_some_and(|(a, b)| Some(a) == first && Some(b) == last)
}

/// The number of sign changes in a sequence (zeros skipped).
pub fn sign_changes(v: &[f64]) -> usize {
    let signs: Vec<bool> = v.iter().filter(|x| **x != 0.0).map(|x| *x > 0.0).collect();
    signs.windows(2).filter(|w| w[0] != w[1]).count()
}

/// "above" / "below" / "within" for ratios to a prediction, with the spread in percent:
/// `(word, lowest %, highest %)` of `100 (ratio - 1)`.
pub fn relation_to_prediction(ratios: &[f64]) -> (&'static str, f64, f64) {
    let lo = ratios.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = ratios.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let word = if lo >= 1.0 {
        "above"
    } else if hi <= 1.0 {
        "below"
    } else {
        "on both sides of"
    };
    (word, 100.0 * (lo - 1.0), 100.0 * (hi - 1.0))
}

/// "climb from 2.0 to 3.2 instead of settling", "fall from ...", or "settle at 2.0"
/// (the ends within [`ORDER_TOLERANCE`]) for a run of local orders.
pub fn trend_of_orders(orders: &[f64]) -> String {
    match (orders.first(), orders.last()) {
        (Some(&a), Some(&b)) if b - a > ORDER_TOLERANCE => {
            format!("climb from {a:.1} to {b:.1} instead of settling")
        }
        (Some(&a), Some(&b)) if a - b > ORDER_TOLERANCE => {
            format!("fall from {a:.1} to {b:.1} instead of settling")
        }
        (Some(&a), Some(_)) => format!("settle at {a:.1}"),
        _ => "are not defined".into(),
    }
}

/// Whether a sequence is strictly decreasing.
pub fn decreasing(v: &[f64]) -> bool {
    v.windows(2).all(|w| w[1] < w[0])
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::study::convergence::{analyse, KindHint};

    /// A synthetic ladder `v(n) = 1 + 0.1 n^-p` and its self-convergence study.
    pub(in crate::report::simulation_studies) fn ladder(p: f64) -> ConvergenceStudy {
        let rungs: Vec<(usize, f64)> = [1usize, 2, 4, 8, 16]
            .iter()
            .map(|&n| (n, 1.0 + 0.1 * (n as f64).powf(-p)))
            .collect();
        analyse("synthetic", "v", &rungs, None, KindHint::Algebraic).unwrap()
    }

    #[test]
    fn an_order_is_named_only_within_the_tolerance_and_the_fitted_value_is_printed_otherwise() {
        assert_eq!(order_claim(Some(1.007), 1), "first order");
        assert_eq!(order_claim(Some(1.4), 1), "not first order (fitted 1.400)");
        assert_eq!(order_claim(Some(1.95), 2), "second order");
        assert_eq!(order_claim(None, 2), "not second order (no fitted order)");
        // a synthetic ladder's fitted order drives the sentence
        assert_eq!(order_claim(ladder(1.0).fitted_order, 1), "first order");
        let claim = order_claim(ladder(1.4).fitted_order, 1);
        assert!(claim.starts_with("not first order (fitted 1.4"), "{claim}");
    }

    #[test]
    fn two_quantities_share_a_claim_only_when_both_hold_it() {
        assert_eq!(on_both("first order", "first order"), "first order on both quantities");
        assert_eq!(
            on_both("first order", "not first order (fitted 1.400)"),
            "first order on omega and not first order (fitted 1.400) on the tip amplitude"
        );
    }

    #[test]
    fn signs_trends_and_spans_follow_the_numbers() {
        assert_eq!(sign_changes(&[-1.0, -2.0, 0.0, 3.0, 1.0, -1.0]), 2);
        assert_eq!(sign_changes(&[1.0, 2.0]), 0);
        assert_eq!(relation_to_prediction(&[1.01, 1.02]).0, "above");
        assert_eq!(relation_to_prediction(&[0.99, 1.02]).0, "on both sides of");
        assert_eq!(
            trend_of_orders(&[2.05, 2.5, 3.17]),
            "climb from 2.0 to 3.2 instead of settling"
        );
        assert_eq!(trend_of_orders(&[2.0, 2.05]), "settle at 2.0");
        assert!(decreasing(&[0.5, 0.49]) && !decreasing(&[0.49, 0.5]));
        // an exact power law is asymptotic over the whole ladder
        assert!(spans_whole_ladder(&ladder(2.0)));
    }
}
