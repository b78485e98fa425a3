//! The rule vocabulary of `paper_checks/claims.toml`: how a claim's computed value is
//! judged against its printed statement. A rule is data beside the printed value; the
//! scenes ([`super::scenes`]) only compute.
//!
//! The paper's approximate signs have one reading, stated in the file's `[reading]`
//! table: with `u` one unit of the printed number's last digit and `s` the slack
//! (`slack_in_last_digit`, 0.5), "~ x" holds for `|v - x| <= s u` (rounds to x),
//! "<~ x" for `v <= x + s u` and ">~ x" for `v >= x - s u`.

use super::scenes::{Num, Value};
use crate::problem::fmt_number;
use serde::Deserialize;

/// The reading of "~", "<~", ">~" (the `[reading]` table).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reading {
    /// The slack in units of the printed number's last digit.
    pub slack_in_last_digit: f64,
}

/// Strictly increasing or decreasing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Each value larger than the one before.
    Increasing,
    /// Each value smaller than the one before.
    Decreasing,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
/// The sign every value must have (strictly).
pub enum Sign {
    /// `v > 0`.
    Positive,
    /// `v < 0`.
    Negative,
}

/// Exact bounds (no printed digits involved): any subset.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    /// `v >= at_least`.
    pub at_least: Option<f64>,
    /// `v > above`.
    pub above: Option<f64>,
    /// `v <= at_most`.
    pub at_most: Option<f64>,
    /// `v < below`.
    pub below: Option<f64>,
}

/// One claim's rule.
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Rule {
    /// "~ x": every value rounds to the printed number; with several printed numbers
    /// (comma-separated) value i to number i. A value with an error bar holds if the
    /// printed number lies within the bar widened by the slack.
    Rounds,
    /// As [`Rule::Rounds`], against the numbers given here (an erratum's two forms).
    RoundsTo(Vec<String>),
    /// "<~ x" with the [`Reading`].
    AtMost(String),
    /// ">~ x" with the [`Reading`].
    AtLeast(String),
    /// Every value within exact bounds.
    Within(Bounds),
    /// The counts, exactly.
    Counts(Vec<usize>),
    /// Every sequence strictly monotone.
    Monotone(Direction),
    /// Every value of the sign.
    Sign(Sign),
    /// No violation over the random cases.
    Property,
    /// Part i of the value by rule i.
    All(Vec<Rule>),
    /// The printed statement is judged by `printed`, its corrected form by `corrected`:
    /// reproduced if the printed one holds, an erratum if only the corrected one does.
    Erratum {
        /// The rule for the statement as printed.
        printed: Box<Rule>,
        /// The rule for its corrected form.
        corrected: Box<Rule>,
    },
    /// Needs a scene that does not exist yet.
    Pending,
}

/// Half-width of "rounds to `printed`" (`slack` units of its last digit), and its value.
fn printed_number(printed: &str, slack: f64) -> Result<(f64, f64), String> {
    let p = printed.trim();
    let value: f64 = p.parse().map_err(|_| format!("'{p}' is not a printed number"))?;
    let decimals = p.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    Ok((value, slack * 10f64.powi(-decimals)))
}

/// Does `value` round to `printed` at the printed number of decimals?
pub fn rounds_to_printed(value: f64, printed: &str) -> bool {
    printed_number(printed, 0.5).is_ok_and(|(p, half)| (value - p).abs() <= half)
}

fn numbers(value: &Value) -> Result<&[Num], String> {
    match value {
        Value::Numbers(n) => Ok(n),
        other => Err(format!("the rule needs numbers, the scene gives {}", other.kind())),
    }
}

/// Value i against printed i (or every value against one printed number).
fn rounds(values: &[Num], printed: &[&str], slack: f64) -> Result<bool, String> {
    if values.is_empty() || (printed.len() != 1 && printed.len() != values.len()) {
        return Ok(false);
    }
    for (i, v) in values.iter().enumerate() {
        let (p, half) = printed_number(printed[if printed.len() == 1 { 0 } else { i }], slack)?;
        if (v.value - p).abs() > v.error + half {
            return Ok(false);
        }
    }
    Ok(true)
}

fn within(v: f64, b: &Bounds) -> bool {
    b.at_least.is_none_or(|x| v >= x)
        && b.above.is_none_or(|x| v > x)
        && b.at_most.is_none_or(|x| v <= x)
        && b.below.is_none_or(|x| v < x)
}

impl Rule {
    /// Whether `value` satisfies the rule (`printed`: the claim's printed statement).
    /// An empty set of values never does. `Err` when rule and value do not fit.
    pub fn holds(&self, value: &Value, printed: &str, reading: Reading) -> Result<bool, String> {
        let s = reading.slack_in_last_digit;
        Ok(match self {
            Rule::Rounds => rounds(numbers(value)?, &printed.split(',').collect::<Vec<_>>(), s)?,
            Rule::RoundsTo(list) => rounds(numbers(value)?, &list.iter().map(String::as_str).collect::<Vec<_>>(), s)?,
            Rule::AtMost(x) | Rule::AtLeast(x) => {
                let (p, slack) = printed_number(x, s)?;
                let n = numbers(value)?;
                let at_most = matches!(self, Rule::AtMost(_));
                !n.is_empty()
                    && n.iter().all(|v| {
                        if at_most {
                            v.value <= p + slack
                        } else {
                            v.value >= p - slack
                        }
                    })
            }
            Rule::Within(b) => {
                let n = numbers(value)?;
                !n.is_empty() && n.iter().all(|v| within(v.value, b))
            }
            Rule::Sign(sign) => {
                let n = numbers(value)?;
                !n.is_empty()
                    && n.iter().all(|v| match sign {
                        Sign::Positive => v.value > 0.0,
                        Sign::Negative => v.value < 0.0,
                    })
            }
            Rule::Counts(want) => match value {
                Value::Counts(c) => c == want,
                other => return Err(format!("the rule needs counts, the scene gives {}", other.kind())),
            },
            Rule::Monotone(d) => match value {
                Value::Sequences(seqs) => {
                    !seqs.is_empty()
                        && seqs.iter().all(|(_, s)| {
                            s.len() >= 2
                                && s.windows(2).all(|w| match d {
                                    Direction::Increasing => w[1] > w[0],
                                    Direction::Decreasing => w[1] < w[0],
                                })
                        })
                }
                other => return Err(format!("the rule needs sequences, the scene gives {}", other.kind())),
            },
            Rule::Property => match value {
                Value::Property { violations, cases } => *cases > 0 && *violations == 0,
                other => return Err(format!("the rule needs a property, the scene gives {}", other.kind())),
            },
            Rule::All(rules) => match value {
                Value::Parts(parts) if parts.len() == rules.len() => {
                    let mut all = true;
                    for (r, p) in rules.iter().zip(parts) {
                        all &= r.holds(p, printed, reading)?;
                    }
                    all
                }
                other => {
                    return Err(format!(
                        "the rule needs {} parts, the scene gives {}",
                        rules.len(),
                        other.kind()
                    ))
                }
            },
            Rule::Erratum { .. } | Rule::Pending => {
                return Err("an erratum or pending rule has no single truth value".into())
            }
        })
    }

    /// The labelled numbers that fail a rule on numbers, one by one (for the note).
    pub fn failing(&self, value: &Value, printed: &str, reading: Reading) -> Vec<String> {
        let Value::Numbers(n) = value else { return Vec::new() };
        let printed_list: Vec<&str> = match self {
            Rule::Rounds => printed.split(',').collect(),
            Rule::RoundsTo(list) => list.iter().map(String::as_str).collect(),
            _ => Vec::new(),
        };
        let paired = printed_list.len() == n.len() && n.len() > 1;
        n.iter()
            .enumerate()
            .filter(|(_, v)| !v.label.is_empty())
            .filter(|(i, v)| {
                let one = Value::Numbers(vec![(*v).clone()]);
                let result = match self {
                    Rule::Rounds | Rule::RoundsTo(_) if paired => {
                        rounds(&[(*v).clone()], &[printed_list[*i]], reading.slack_in_last_digit)
                    }
                    _ => self.holds(&one, printed, reading),
                };
                result == Ok(false)
            })
            .map(|(_, v)| v.label.clone())
            .collect()
    }

    /// What the rule asks, in words (for the verdict's note).
    pub fn describe(&self, printed: &str, reading: Reading) -> String {
        let s = reading.slack_in_last_digit;
        match self {
            Rule::Rounds if printed.contains(',') => format!("value i rounds to printed number i of {printed}"),
            Rule::Rounds => format!("every value rounds to the printed {printed}"),
            Rule::RoundsTo(list) => format!("the values round to {}", list.join(", ")),
            Rule::AtMost(x) => format!("'<~ {x}' read as at most {x} + {s} unit of its last digit"),
            Rule::AtLeast(x) => format!("'>~ {x}' read as at least {x} - {s} unit of its last digit"),
            Rule::Within(b) => {
                let parts: Vec<String> = [(b.at_least, ">="), (b.above, ">"), (b.at_most, "<="), (b.below, "<")]
                    .iter()
                    .filter_map(|(x, op)| x.map(|x| format!("{op} {}", fmt_number(x))))
                    .collect();
                format!("every value {}", parts.join(" and "))
            }
            Rule::Counts(c) => format!(
                "counts exactly {}",
                c.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(", ")
            ),
            Rule::Monotone(d) => format!(
                "strictly {}",
                if *d == Direction::Increasing {
                    "increasing"
                } else {
                    "decreasing"
                }
            ),
            Rule::Sign(sign) => format!("every value {}", if *sign == Sign::Positive { "> 0" } else { "< 0" }),
            Rule::Property => "no violation in the sample".into(),
            Rule::All(rules) => rules
                .iter()
                .map(|r| r.describe(printed, reading))
                .collect::<Vec<_>>()
                .join("; "),
            Rule::Erratum { printed: p, corrected } => format!(
                "printed form: {}; corrected form: {}",
                p.describe(printed, reading),
                corrected.describe(printed, reading)
            ),
            Rule::Pending => "pending".into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HALF: Reading = Reading {
        slack_in_last_digit: 0.5,
    };

    fn nums(v: &[f64]) -> Value {
        Value::Numbers(v.iter().map(|&x| Num::new("", x)).collect())
    }

    #[test]
    fn printed_precision_rule() {
        assert!(rounds_to_printed(37.6954, "37.7"));
        assert!(!rounds_to_printed(37.64, "37.7"));
        assert!(rounds_to_printed(191.2586, "191"));
        assert!(!rounds_to_printed(191.6, "191"));
        assert!(rounds_to_printed(174.6237, "174.6"));
    }

    /// "<~ 1.3" holds up to 1.35 with the half-unit reading, not beyond.
    #[test]
    fn at_most_reads_the_printed_digit() {
        let r = Rule::AtMost("1.3".into());
        assert!(r.holds(&nums(&[1.3499]), "", HALF).unwrap());
        assert!(!r.holds(&nums(&[1.3501]), "", HALF).unwrap());
    }

    #[test]
    fn several_printed_numbers_pair_with_the_values_and_error_bars_widen_them() {
        let v = Value::Numbers(vec![Num::new("", 3.008), Num::with_error("", 1.2, 0.046)]);
        assert!(Rule::Rounds.holds(&v, "3.01, 1.15", HALF).unwrap());
        assert!(!Rule::Rounds.holds(&v, "3.01, 1.10", HALF).unwrap());
        assert!(
            !Rule::Rounds.holds(&v, "3.01", HALF).unwrap(),
            "one printed number for both values"
        );
    }

    #[test]
    fn empty_values_and_mismatched_kinds() {
        assert!(!Rule::Sign(Sign::Positive).holds(&nums(&[]), "", HALF).unwrap());
        assert!(Rule::Property.holds(&nums(&[1.0]), "", HALF).is_err());
        let seq = Value::Sequences(vec![("".into(), vec![1.0, 2.0, 2.0])]);
        assert!(!Rule::Monotone(Direction::Increasing).holds(&seq, "", HALF).unwrap());
    }
}
