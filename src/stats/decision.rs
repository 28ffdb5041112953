//! The GO / NO-GO / INCONCLUSIVE rule of DESIGN.md ("Statistics and decision"), from the counts
//! of an ensemble: per zone the members whose flight had the zone's event, the members whose fate
//! is unknown, and the whole ensemble size. docs/decision.md explains the rule and its reasons.
//!
//! With N members, U of them unknown (left the weather data, or still aloft at the maximum time),
//! k members with the zone's event (entry for a restricted airspace, landing for a no-landing
//! zone), m thresholded events and α = (1 − confidence) × (the share of α spent at this look):
//! - bound = Clopper–Pearson upper(min(k + U, N), N, α/m): GO for the zone when bound ≤ threshold;
//! - lower = Clopper–Pearson lower(k, N, α/m): NO-GO for the zone when lower > threshold;
//! - otherwise the zone is INCONCLUSIVE.
//!
//! The flight is GO when every thresholded event is GO, NO-GO when any is NO-GO, INCONCLUSIVE
//! otherwise. N counts every member, unknown ones included; the unknowns count *for* the event in
//! the GO test (as if each had it) and *against* it in the NO-GO test (as if none had it), so
//! neither decision rests on a guess about what they did.

use std::collections::BTreeMap;

use super::binomial::{
    clopper_pearson_lower, clopper_pearson_upper, lower_continuous, upper_continuous, wilson,
};
use crate::outcome::{Decision, EventEstimate, ZoneKind};
use crate::{Error, Result};
use serde::Serialize;

/// Projections of `members_to_decide` stop here: beyond a billion members the answer is "not
/// with any ensemble one would run".
pub const MAX_PROJECTED_MEMBERS: u64 = 1_000_000_000;

/// What the ensemble counted for one zone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZoneTally {
    /// Largest acceptable probability of the zone's event (the loader fills the plan's
    /// `default_threshold` for zones that carry none), 0..=1.
    pub threshold: f64,
    pub kind: ZoneKind,
    /// Members whose path entered the zone (in its footprint and altitude band, while active).
    pub entries: u64,
    /// Members that landed inside the zone's footprint.
    pub landings: u64,
}

impl ZoneTally {
    /// k of the zone's event: entries for a restricted airspace, landings for a no-landing zone.
    pub fn events(&self) -> u64 {
        match self.kind {
            ZoneKind::RestrictedAirspace => self.entries,
            ZoneKind::NoLanding => self.landings,
        }
    }
}

/// Whole-ensemble counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MemberCounts {
    /// N: every member run, unknown ones included.
    pub members: u64,
    /// U: members whose fate is unknown (`FlightStatus::is_unknown`).
    pub unknown: u64,
    /// Members with at least one entry into any restricted airspace (the union event; it cannot be
    /// derived from the per-zone counts because one member may enter several zones).
    pub any_restricted: u64,
}

/// How strictly to decide.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DecisionRule {
    /// Confidence c of the report (0.95 by default): α = 1 − c overall, and the Wilson intervals
    /// shown are two-sided at c.
    pub confidence: f64,
    /// The fraction of α spent at this look, in (0, 1]: 1 for a single fixed-size run, 1/L for
    /// each of L pre-set sequential looks (see [`crate::stats::sequential`]).
    pub alpha_share: f64,
    /// A threshold for the union "any restricted airspace entered", if the operator gave one:
    /// then it is decided like a zone and counts in m; `None` reports only its estimate.
    pub any_restricted_threshold: Option<f64>,
}

impl DecisionRule {
    /// A single run at `confidence`, no threshold on the union event.
    pub fn single_look(confidence: f64) -> Self {
        DecisionRule {
            confidence,
            alpha_share: 1.0,
            any_restricted_threshold: None,
        }
    }
}

/// The test of one event's probability against its threshold.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ThresholdTest {
    pub threshold: f64,
    /// One-sided Clopper–Pearson upper bound at level α/m on (k + U)/N (GO needs ≤ threshold).
    pub bound: f64,
    /// One-sided Clopper–Pearson lower bound at level α/m on k/N (NO-GO when > threshold).
    pub lower_bound: f64,
    pub decision: Decision,
    /// For an INCONCLUSIVE test only: roughly how many members in total (not additional ones)
    /// would decide it if the observed proportions stayed as they are; see [`members_to_decide`].
    /// `None` when the test is decided, and also when no ensemble size would decide it (the
    /// proportion equals the threshold, or the unknowns straddle it) or it would take more than
    /// [`MAX_PROJECTED_MEMBERS`].
    pub members_to_decide: Option<u64>,
}

/// One zone's estimates and decision.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ZoneDecision {
    pub kind: ZoneKind,
    pub threshold: f64,
    /// Entry estimate (k entries, p = k/N, two-sided Wilson at the confidence), for display.
    pub entry: EventEstimate,
    /// Landing estimate, for display.
    pub landing: EventEstimate,
    /// See [`ThresholdTest::bound`].
    pub bound: f64,
    /// See [`ThresholdTest::lower_bound`].
    pub lower_bound: f64,
    pub decision: Decision,
    /// See [`ThresholdTest::members_to_decide`].
    pub members_to_decide: Option<u64>,
}

/// The union event "entered at least one restricted airspace".
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AnyRestricted {
    pub estimate: EventEstimate,
    /// Present when the rule carried a threshold for the union.
    pub test: Option<ThresholdTest>,
}

/// Everything the rule found, in the order of the zones given.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DecisionOutcome {
    pub decision: Decision,
    pub members: u64,
    pub unknown: u64,
    pub confidence: f64,
    /// α spent at this look: (1 − confidence) × alpha_share.
    pub alpha: f64,
    /// m: the number of thresholded events (every zone, plus the union when it has a threshold).
    pub tests: usize,
    /// α/m, the level of each one-sided bound.
    pub alpha_per_test: f64,
    pub zones: Vec<ZoneDecision>,
    pub any_restricted: AnyRestricted,
}

impl DecisionOutcome {
    /// Whether every thresholded event is decided (GO or NO-GO): the sequential stopping rule.
    pub fn all_decided(&self) -> bool {
        self.zones
            .iter()
            .all(|z| z.decision != Decision::Inconclusive)
            && self
                .any_restricted
                .test
                .is_none_or(|t| t.decision != Decision::Inconclusive)
    }
}

/// Count k of N as an estimate for display: p = k/N and the two-sided Wilson interval at
/// `confidence`.
pub fn estimate(k: u64, members: u64, confidence: f64) -> Result<EventEstimate> {
    let (lo, hi) = wilson(k, members, confidence)?;
    Ok(EventEstimate {
        k,
        p: k as f64 / members as f64,
        lo,
        hi,
    })
}

/// Tests one event (k members with it, `unknown` with an unknown fate, of `members`) against
/// `threshold` with one-sided bounds at level `alpha_per_test` (the rule of the module doc).
///
/// A member that had the event and is also unknown (entered a zone, then left the weather data)
/// is counted in both k and U; k + U is capped at N. That can only raise the bound: conservative.
pub fn test_event(
    k: u64,
    unknown: u64,
    members: u64,
    threshold: f64,
    alpha_per_test: f64,
) -> Result<ThresholdTest> {
    check_threshold(threshold)?;
    let against_go = k.saturating_add(unknown).min(members);
    let bound = clopper_pearson_upper(against_go, members, alpha_per_test)?;
    let lower_bound = clopper_pearson_lower(k, members, alpha_per_test)?;
    let decision = classify(bound, lower_bound, threshold);
    let members_to_decide = if decision == Decision::Inconclusive {
        members_to_decide(k, unknown, members, threshold, alpha_per_test)?
    } else {
        None
    };
    Ok(ThresholdTest {
        threshold,
        bound,
        lower_bound,
        decision,
        members_to_decide,
    })
}

fn classify(bound: f64, lower_bound: f64, threshold: f64) -> Decision {
    if bound <= threshold {
        Decision::Go
    } else if lower_bound > threshold {
        Decision::NoGo
    } else {
        Decision::Inconclusive
    }
}

fn check_threshold(threshold: f64) -> Result<()> {
    if !(0.0..=1.0).contains(&threshold) {
        return Err(Error::Internal(format!(
            "zone threshold {threshold} is not a probability (the zone loader validates it)"
        )));
    }
    Ok(())
}

/// Roughly how many members in total would decide a test, if the observed proportions held:
/// the GO side uses p̂_GO = (k + U)/N, the NO-GO side p̂ = k/N. When p̂_GO < threshold the answer
/// is the smallest N′ ≥ N (to within 0.5 %) at which the upper bound on p̂_GO·N′ events of N′ is
/// ≤ threshold; when p̂ > threshold, the smallest N′ at which the lower bound on p̂·N′ events is
/// above it. The event count p̂·N′ is kept real (the bounds are beta-function quantiles, defined
/// between integers), so the projection does not jump with the rounding of p̂·N′. Returns
/// `Some(members)` when the test is decided at N (then N itself, by the integer rule).
///
/// `None` when no ensemble size decides it: p̂ ≤ threshold ≤ p̂_GO (in particular p̂ equal to the
/// threshold, where the bounds close in on the threshold from both sides but never pass it, or
/// so many unknowns that they straddle it), or more than [`MAX_PROJECTED_MEMBERS`] are needed.
///
/// The same α per test is assumed at N′ (a single rerun of that size; a sequential run spends its
/// α over looks and needs somewhat more).
pub fn members_to_decide(
    k: u64,
    unknown: u64,
    members: u64,
    threshold: f64,
    alpha_per_test: f64,
) -> Result<Option<u64>> {
    check_threshold(threshold)?;
    if members == 0 || k > members {
        return Err(Error::Internal(format!(
            "members_to_decide: need 0 ≤ k ≤ N and N ≥ 1, got k = {k}, N = {members}"
        )));
    }
    let n = members as f64;
    let p_go = (k.saturating_add(unknown).min(members)) as f64 / n;
    let p_hat = k as f64 / n;
    // decided(N′) under the held proportions, with p̂·N′ events as a real number (the beta-function
    // form of the bounds) so that the answer moves smoothly and monotonically with N′.
    let decided = |at: u64| -> Result<bool> {
        let at = at as f64;
        if p_go < threshold {
            Ok(upper_continuous(p_go * at, at, alpha_per_test)? <= threshold)
        } else if p_hat > threshold {
            Ok(lower_continuous((p_hat * at).min(at), at, alpha_per_test)? > threshold)
        } else {
            Ok(false)
        }
    };
    if !(p_go < threshold || p_hat > threshold) {
        return Ok(None);
    }
    let decided_now = if p_go < threshold {
        clopper_pearson_upper(
            k.saturating_add(unknown).min(members),
            members,
            alpha_per_test,
        )? <= threshold
    } else {
        clopper_pearson_lower(k, members, alpha_per_test)? > threshold
    };
    if decided_now {
        return Ok(Some(members));
    }
    // Doubling to bracket, then bisection to 0.5 % (the answer is rough by nature: p̂ will move).
    let mut lo = members;
    let mut hi = members;
    loop {
        if hi >= MAX_PROJECTED_MEMBERS {
            return Ok(None);
        }
        hi = hi.saturating_mul(2).min(MAX_PROJECTED_MEMBERS);
        if decided(hi)? {
            break;
        }
        lo = hi;
    }
    while hi - lo > 1 && (hi - lo) as f64 > 0.005 * hi as f64 {
        let mid = lo + (hi - lo) / 2;
        if decided(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(Some(hi))
}

/// The value `map` holds for `key`, computed by `compute` (and kept) the first time.
fn cached<K: Ord, V: Copy>(
    map: &mut BTreeMap<K, V>,
    key: K,
    compute: impl FnOnce() -> Result<V>,
) -> Result<V> {
    if let Some(v) = map.get(&key) {
        return Ok(*v);
    }
    let v = compute()?;
    map.insert(key, v);
    Ok(v)
}

/// Decides a flight from its counts (the module doc gives the rule). Returns an internal error
/// when the counts are inconsistent (a count above N, U > N, N = 0) or a level is out of range:
/// the plan and the zone loader validate what users give, so these are bugs.
///
/// With no thresholded event at all (no zones and no union threshold) nothing can be violated and
/// the decision is GO with `tests == 0`; the caller should make sure zones were loaded.
pub fn decide(
    zones: &[ZoneTally],
    counts: MemberCounts,
    rule: &DecisionRule,
) -> Result<DecisionOutcome> {
    let MemberCounts {
        members,
        unknown,
        any_restricted,
    } = counts;
    if members == 0 {
        return Err(Error::Internal(
            "decide: the ensemble has no members".into(),
        ));
    }
    if unknown > members || any_restricted > members {
        return Err(Error::Internal(format!(
            "decide: U = {unknown} or any-restricted = {any_restricted} exceeds N = {members}"
        )));
    }
    if !(rule.confidence > 0.0 && rule.confidence < 1.0) {
        return Err(Error::Internal(format!(
            "decide: confidence {} must lie strictly between 0 and 1 (the plan validates it)",
            rule.confidence
        )));
    }
    if !(rule.alpha_share > 0.0 && rule.alpha_share <= 1.0) {
        return Err(Error::Internal(format!(
            "decide: alpha share {} must lie in (0, 1]",
            rule.alpha_share
        )));
    }
    for (i, z) in zones.iter().enumerate() {
        if z.entries > members || z.landings > members {
            return Err(Error::Internal(format!(
                "decide: zone {i} counts {} entries and {} landings of only {members} members",
                z.entries, z.landings
            )));
        }
        check_threshold(z.threshold)?;
    }
    let tests = zones.len() + usize::from(rule.any_restricted_threshold.is_some());
    let alpha = (1.0 - rule.confidence) * rule.alpha_share;
    let alpha_per_test = alpha / tests.max(1) as f64;

    // Zones share counts (most of a large zone set has none or a few events) and N, U and the
    // level are common to all: the tests and estimates are pure functions of the count (and the
    // threshold), so each distinct one is computed once. With 10 000 zones, unmemoised
    // projections (`members_to_decide`, a bisection over the beta function) were 5.7 G
    // instructions of a 500-member run (callgrind, issue 17).
    let mut tests_by_count: BTreeMap<(u64, u64), ThresholdTest> = BTreeMap::new();
    let mut estimates: BTreeMap<u64, EventEstimate> = BTreeMap::new();
    let mut zone_decisions = Vec::with_capacity(zones.len());
    for z in zones {
        let t = cached(
            &mut tests_by_count,
            (z.events(), z.threshold.to_bits()),
            || test_event(z.events(), unknown, members, z.threshold, alpha_per_test),
        )?;
        let mut estimate_of =
            |k: u64| cached(&mut estimates, k, || estimate(k, members, rule.confidence));
        zone_decisions.push(ZoneDecision {
            kind: z.kind,
            threshold: z.threshold,
            entry: estimate_of(z.entries)?,
            landing: estimate_of(z.landings)?,
            bound: t.bound,
            lower_bound: t.lower_bound,
            decision: t.decision,
            members_to_decide: t.members_to_decide,
        });
    }
    let any_test = match rule.any_restricted_threshold {
        Some(threshold) => Some(test_event(
            any_restricted,
            unknown,
            members,
            threshold,
            alpha_per_test,
        )?),
        None => None,
    };
    let decisions = zone_decisions
        .iter()
        .map(|z| z.decision)
        .chain(any_test.iter().map(|t| t.decision));
    let decision = combine(decisions);
    Ok(DecisionOutcome {
        decision,
        members,
        unknown,
        confidence: rule.confidence,
        alpha,
        tests,
        alpha_per_test,
        zones: zone_decisions,
        any_restricted: AnyRestricted {
            estimate: estimate(any_restricted, members, rule.confidence)?,
            test: any_test,
        },
    })
}

/// GO when every test is GO (vacuously with none), NO-GO when any is NO-GO, else INCONCLUSIVE.
fn combine(decisions: impl Iterator<Item = Decision>) -> Decision {
    let mut all_go = true;
    for d in decisions {
        match d {
            Decision::NoGo => return Decision::NoGo,
            Decision::Inconclusive => all_go = false,
            Decision::Go => {}
        }
    }
    if all_go {
        Decision::Go
    } else {
        Decision::Inconclusive
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combine_follows_the_design() {
        use Decision::*;
        assert_eq!(combine([Go, Go].into_iter()), Go);
        assert_eq!(combine([Go, Inconclusive].into_iter()), Inconclusive);
        assert_eq!(combine([Inconclusive, NoGo, Go].into_iter()), NoGo);
        assert_eq!(combine(std::iter::empty()), Go);
    }

    #[test]
    fn classify_is_strict_on_the_no_go_side_and_inclusive_on_go() {
        assert_eq!(classify(0.01, 0.0, 0.01), Decision::Go);
        assert_eq!(classify(0.02, 0.01, 0.01), Decision::Inconclusive);
        assert_eq!(classify(0.03, 0.011, 0.01), Decision::NoGo);
    }
}
