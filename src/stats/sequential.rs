//! Sequential decision for `--until-decided --max-members M`: the ensemble grows through looks
//! fixed before the first member runs (doubling from the plan's member count up to M), α is split
//! equally over the looks (Bonferroni over looks), and the run stops at the first look where every
//! thresholded event is decided (GO or NO-GO).
//!
//! Why the overall error stays ≤ α: at look j each of the m thresholded events is tested with
//! one-sided bounds at level α/(L·m). A wrong decision anywhere in the run means at least one of
//! the L·m (look, event) bounds failed to cover its true proportion; by the union bound
//! (Bonferroni) that has probability at most Σ α/(L·m) = α, whatever the stopping rule and however
//! strongly the looks are correlated (they share members). Because the looks are fixed in advance
//! and there are at most L of them, the data cannot choose "one more look" to buy a GO. The price
//! is conservatism: each look uses α/L instead of α. docs/decision.md says more.

use super::decision::{DecisionOutcome, DecisionRule, MemberCounts, ZoneTally, decide};
use crate::{Error, Result};

/// The pre-set ensemble sizes: `initial`, 2·`initial`, 4·`initial`, … while below `max`, then
/// `max` itself. `initial == max` gives one look. An error (bad command line) when `initial` is 0
/// or `max` is below `initial`.
///
/// ```
/// let looks = habrisk::stats::sequential::looks(1000, 5000).unwrap();
/// assert_eq!(looks, vec![1000, 2000, 4000, 5000]);
/// ```
pub fn looks(initial: u64, max: u64) -> Result<Vec<u64>> {
    if initial == 0 {
        return Err(Error::input(
            "command line",
            "--members",
            "the first look needs at least one member",
        ));
    }
    if max < initial {
        return Err(Error::input(
            "command line",
            "--max-members",
            format!(
                "{max} is below the {initial} members of the first look; give at least {initial}"
            ),
        ));
    }
    let mut out = vec![initial];
    let mut n = initial;
    while n < max {
        n = n.saturating_mul(2).min(max);
        out.push(n);
    }
    Ok(out)
}

/// A sequential run's looks and its α split.
#[derive(Clone, Debug, PartialEq)]
pub struct SequentialPlan {
    looks: Vec<u64>,
}

impl SequentialPlan {
    /// Looks from `initial` members doubling to `max` (see [`looks`]).
    pub fn new(initial: u64, max: u64) -> Result<Self> {
        Ok(SequentialPlan {
            looks: looks(initial, max)?,
        })
    }

    /// The ensemble size at each look, increasing.
    pub fn looks(&self) -> &[u64] {
        &self.looks
    }

    /// The fraction of α spent at every look: 1/L.
    pub fn alpha_share(&self) -> f64 {
        1.0 / self.looks.len() as f64
    }

    /// The α of one look at `confidence`: (1 − confidence)/L.
    pub fn alpha_per_look(&self, confidence: f64) -> f64 {
        (1.0 - confidence) * self.alpha_share()
    }

    /// The rule to apply at each look.
    pub fn rule(&self, confidence: f64, any_restricted_threshold: Option<f64>) -> DecisionRule {
        DecisionRule {
            confidence,
            alpha_share: self.alpha_share(),
            any_restricted_threshold,
        }
    }
}

/// How a sequential run ended.
#[derive(Clone, Debug, PartialEq)]
pub struct SequentialOutcome {
    /// The decision at the last look taken (the one that is reported).
    pub outcome: DecisionOutcome,
    /// Looks taken (1-based count) of the `looks_planned`.
    pub looks_taken: usize,
    pub looks_planned: usize,
    /// Members at the last look taken.
    pub members: u64,
}

/// Runs the looks of `plan` in order: `tally_at(n)` returns the counts of the first n members
/// (members 0..n; the ensemble only needs to run the new ones since the previous look, because
/// member i's draws depend on (seed, i) alone). Stops at the first look where every thresholded
/// event is decided, or after the last look. The reported decision is the one of the last look
/// taken, computed at α/L.
pub fn run_until_decided<F>(
    plan: &SequentialPlan,
    confidence: f64,
    any_restricted_threshold: Option<f64>,
    mut tally_at: F,
) -> Result<SequentialOutcome>
where
    F: FnMut(u64) -> Result<(Vec<ZoneTally>, MemberCounts)>,
{
    let rule = plan.rule(confidence, any_restricted_threshold);
    let mut last = None;
    for (j, &n) in plan.looks.iter().enumerate() {
        let (zones, counts) = tally_at(n)?;
        if counts.members != n {
            return Err(Error::Internal(format!(
                "sequential look {} asked for {n} members and got the counts of {}",
                j + 1,
                counts.members
            )));
        }
        let outcome = decide(&zones, counts, &rule)?;
        let done = outcome.all_decided();
        last = Some(SequentialOutcome {
            outcome,
            looks_taken: j + 1,
            looks_planned: plan.looks.len(),
            members: n,
        });
        if done {
            break;
        }
    }
    last.ok_or_else(|| Error::Internal("sequential plan without looks".into()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn looks_double_and_end_on_the_maximum() {
        assert_eq!(looks(100, 100).unwrap(), vec![100]);
        assert_eq!(looks(100, 150).unwrap(), vec![100, 150]);
        assert_eq!(looks(100, 800).unwrap(), vec![100, 200, 400, 800]);
        assert_eq!(looks(1, u64::MAX).unwrap().len(), 65);
        assert!(looks(0, 10).is_err());
        assert!(looks(10, 5).is_err());
    }
}
